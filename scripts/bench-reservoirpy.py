#!/usr/bin/env python3
"""The peer's timings on this machine: ReservoirPy on the data of `echoleg bench`.

The same synthetic signals (8 trot-like torques, 4 rectified targets; `synthetic` in
src/esn/bench.rs), a Table 1 reservoir (leak 0.3, spectral radius 0.95,
connectivities 0.2 / 0.5, CSR weights), and three kernels timed as `echoleg bench`
times them: running the reservoir over every step, a ridge fit and an RLS fit on the
states. Median of --runs. Prints one JSON line:
{"units", "steps", "harvest_ms", "ridge_ms", "rls_ms", "reservoirpy"} (with --only, the
one kernel's key).

`www/bench/run.mjs` (make bench-wasm) runs this when ReservoirPy imports, and then
divides by the peer measured in the same script instead of FACTS.md's figures.
  pip install reservoirpy==0.4.2 && python3 scripts/bench-reservoirpy.py
"""

import argparse
import json
import statistics
import time

import numpy as np
import reservoirpy
from reservoirpy.nodes import RLS, Reservoir, Ridge


def synthetic(steps):
    """The inputs (T x 8) and targets (T x 4) of `echoleg bench`."""
    ph = np.arange(steps) * 2.0 * np.pi * 1.6 / 20.0
    off = np.array([0.0, np.pi, np.pi, 0.0])
    p = ph[:, None] + off[None, :]
    inputs = np.empty((steps, 8))
    inputs[:, 0::2] = 0.5 + 0.4 * np.sin(p)
    inputs[:, 1::2] = 0.5 + 0.3 * np.cos(2.0 * p)
    targets = np.maximum(np.sin(p - 0.3), 0.0)
    return inputs, targets


def timed(fn, runs):
    """Median wall time of `runs` calls, in ms."""
    ts = []
    for _ in range(runs):
        t0 = time.perf_counter()
        fn()
        ts.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(ts)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--units", type=int, default=100)
    ap.add_argument("--steps", type=int, default=25000)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument(
        "--only",
        choices=["harvest", "ridge", "rls"],
        help="time one kernel (run.mjs times ridge again with OPENBLAS_NUM_THREADS=1)",
    )
    a = ap.parse_args()
    x, y = synthetic(a.steps)

    def reservoir():
        return Reservoir(
            units=a.units,
            lr=0.3,
            sr=0.95,
            input_connectivity=0.2,
            rc_connectivity=0.5,
            seed=7,
        )

    res = reservoir()
    states = res.run(x)

    def harvest():
        res.reset()
        res.run(x)

    kernels = {
        "harvest": lambda: timed(harvest, a.runs),
        "ridge": lambda: timed(lambda: Ridge(ridge=1e-6).fit(states, y), a.runs),
        # RLS is slow in Python (tens of µs a step): fewer runs keep the script short.
        "rls": lambda: timed(
            lambda: RLS(alpha=1e-3, forgetting=1.0).fit(states, y), max(1, a.runs // 2)
        ),
    }
    out = {"units": a.units, "steps": a.steps}
    for name, run in kernels.items():
        if a.only in (None, name):
            out[f"{name}_ms"] = run()
    out["reservoirpy"] = reservoirpy.__version__
    print(json.dumps(out))


if __name__ == "__main__":
    main()

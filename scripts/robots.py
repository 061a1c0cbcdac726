#!/usr/bin/env python3
"""Slopes from flat-only training on robots the default data do not contain.

`make robots` (or `python3 scripts/robots.py [--seconds 300] [--out docs/robots.md]`):
for the default robot and four others (`echoleg simulate --trunk-mass / --leg-scale /
--gait-hz / --gain-scale`), simulates a flat walk and one up and one down a slope (the
steepest of 8–12° each walks),
trains on the flat one only (its first 80 %), and scores the flat tail and both slopes
with Table 1's network (`--method as-given`), echoleg's default method (`validated`: leak
rate and direct inputs chosen on the flat training rows' last 20 %) and the FIR and physics
baselines beside them, with the `distribution shift:` warnings the slopes get. Then trains on
every terrain's first run (seeds 11–13, `--terrain terrain`: leave one terrain out) and
scores a second run of each (seeds 21–23). Writes Markdown tables. Needs the release binary
(`cargo build --release`).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

# Each robot with the steepest of 15°, 12°, 10° and 8° it walks up and down at every seed
# below without falling (the long legs fall on 10° at seed 13 and on 12° at every seed).
ROBOTS = [
    ("default (Lilibot-like, 2.5 kg, 1 Hz)", [], 12),
    ("heavy: trunk 2.6 kg (3.3 kg in all)", ["--trunk-mass", "2.6"], 12),
    ("long legs: × 1.3", ["--leg-scale", "1.3"], 8),
    ("fast gait: 1.4 Hz", ["--gait-hz", "1.4"], 12),
    ("soft servos: gains × 0.6", ["--gain-scale", "0.6"], 12),
]
TERRAINS = [("flat", 11), ("uphill", 12), ("downhill", 13)]
SECOND_RUNS = [("flat", 21), ("uphill", 22), ("downhill", 23)]
EXE = os.path.join(os.path.dirname(__file__), "..", "target", "release", "echoleg")


def slope_of(terrain, slope):
    """`simulate --terrain` for a terrain at `slope` degrees."""
    return {"flat": "flat", "uphill": f"{slope:g}", "downhill": f"{-slope:g}"}[terrain]


def run(args):
    out = subprocess.run([EXE, *args], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"echoleg {' '.join(args)}: {out.stderr}")
    return out.stdout


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=300.0, help="flat walk; each slope is a third")
    ap.add_argument("--out", default="docs/robots.md")
    a = ap.parse_args()
    t0 = time.time()
    rows = []
    with tempfile.TemporaryDirectory() as d:
        for name, flags, slope in ROBOTS:
            logs = {}
            for terrain, seed in TERRAINS:
                secs = a.seconds if terrain == "flat" else a.seconds / 3
                path = os.path.join(d, f"{terrain}.csv")
                run(["simulate", "--terrain", slope_of(terrain, slope), "--seconds", str(secs), "--seed", str(seed), "--out", path, *flags])
                logs[terrain] = path
            for terrain, seed in SECOND_RUNS:
                path = os.path.join(d, f"{terrain}2.csv")
                run(["simulate", "--terrain", slope_of(terrain, slope), "--seconds", str(a.seconds / 3), "--seed", str(seed), "--out", path, *flags])
                logs[terrain + "2"] = path
            scores = {}
            for method in ["as-given", "validated"]:
                v = json.loads(run([
                    "evaluate", "--train", logs["flat"], "--test", logs["uphill"], "--test", logs["downhill"],
                    "--inputs", "*_hip2_tau,*_knee_tau", "--targets", "*_grf", "--method", method, "--json",
                ]))
                scores[method] = [r["nmse"] for r in v["results"]]
                for b in ["fir", "physics", "physics_gated"]:
                    scores[b] = [r["baselines"][b]["nmse"] for r in v["results"]]
                if method == "validated":
                    shift = [w for w in v["warnings"] if w.startswith("distribution shift:")]
                    scores["shift"] = [any(logs[t] in w for w in shift) for t in ("flat", "uphill", "downhill")]
                if method == "validated" and v.get("choice"):
                    c = v["choice"]["candidates"][v["choice"]["chosen"]]
                    scores["chosen"] = f"leak {c['leak_rate']}" + (" + inputs" if c["direct_inputs"] else "")
            v = json.loads(run([
                "evaluate", "--train", logs["flat"], "--train", logs["uphill"], "--train", logs["downhill"],
                "--test", logs["flat2"], "--test", logs["uphill2"], "--test", logs["downhill2"],
                "--inputs", "*_hip2_tau,*_knee_tau", "--targets", "*_grf", "--terrain", "terrain", "--json",
            ]))
            # The second runs only, not the training logs' held-out tails.
            tests = [next(r for r in v["results"] if r["name"] == logs[t + "2"]) for t in ("flat", "uphill", "downhill")]
            scores["all"] = {
                "esn": [r["nmse"] for r in tests],
                **{b: [r["baselines"][b]["nmse"] for r in tests] for b in ["fir", "physics", "physics_gated"]},
                "scheme": v["choice"]["scheme"] if v.get("choice") else "—",
                "shift": sum(1 for w in v["warnings"] if w.startswith("distribution shift:")),
            }
            scores["slope"] = slope
            rows.append((name, scores))
            print(f"{name}: {scores}", file=sys.stderr)
    fmt = lambda xs: " / ".join(f"{x:.4f}" for x in xs)
    lines = [
        "# Slopes from flat-only training, on other robots",
        "",
        f"Generated by `make robots` (`python3 scripts/robots.py --seconds {a.seconds:g}`; {time.time() - t0:.0f} s on the 2-core machine). "
        "Each robot walks flat (seed 11) for the training log, up (seed 12) and down (seed 13) the steepest slope it walks at every seed (column slope) for a third of that each "
        "(the shipped data's slopes are ±5°, whose joint loads the flat walk already covers); "
        "nothing of the slopes trains or chooses anything. NMSE on the flat log's held-out 20 % / uphill / downhill, 8 Hip2 + Knee inputs, "
        "mean over the four legs (one reservoir seed, 42).",
        "",
        "| robot | slope | Table 1 (`as-given`) | default method (`validated`) | chosen | FIR baseline | physics | physics gated | `distribution shift:` on |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for name, s in rows:
        warned = ", ".join(t for t, w in zip(("flat", "uphill", "downhill"), s["shift"]) if w) or "none"
        lines.append(
            f"| {name} | ±{s['slope']}° | {fmt(s['as-given'])} | {fmt(s['validated'])} | {s.get('chosen', '—')} | {fmt(s['fir'])} "
            f"| {fmt(s['physics'])} | {fmt(s['physics_gated'])} | {warned} |"
        )
    better = sum(
        1 for _, s in rows for k in (1, 2) if s["validated"][k] < s["as-given"][k]
    )
    beats_fir = sum(1 for _, s in rows for k in (1, 2) if s["validated"][k] < s["fir"][k])
    n = 2 * len(rows)
    lines += [
        "",
        f"The default method's slope NMSE is below Table 1's in {better} of {n} robot × slope cells and below the FIR's in {beats_fir} of {n}.",
        "",
    ]
    slopes_warned = sum(1 for _, s in rows for k in (1, 2) if s["shift"][k])
    lines += [
        f"Trained on flat ground only, {slopes_warned} of {n} robot × slope cells get the `distribution shift:` warning (a test NMSE over 3× the validation NMSE, or over 1 % of the samples outside the training range).",
        "",
        "## Trained on every terrain's first run",
        "",
        "Each robot's three first runs above train (`--train` × 3, `--terrain terrain`: the validated choice holds one terrain out at a time); a second run of each terrain "
        "(seeds 21–23, a third of the flat run's length each) is scored. NMSE flat / uphill / downhill.",
        "",
        "| robot | default method | FIR baseline | physics | physics gated | validation | shift warnings |",
        "|---|---|---|---|---|---|---|",
    ]
    for name, s in rows:
        al = s["all"]
        lines.append(
            f"| {name} | {fmt(al['esn'])} | {fmt(al['fir'])} | {fmt(al['physics'])} | {fmt(al['physics_gated'])} | {al['scheme'].replace('_', ' ')} | {al['shift']} |"
        )
    cells = [(s["all"], k) for _, s in rows for k in range(3)]
    below = sum(
        1 for al, k in cells
        if al["esn"][k] < min(al["fir"][k], al["physics"][k], al["physics_gated"][k])
    )
    lines += [
        "",
        f"The default method's NMSE is below the FIR's and both physics baselines' in {below} of {len(cells)} robot × terrain cells.",
        "",
    ]
    with open(a.out, "w") as f:
        f.write("\n".join(lines))
    print(f"wrote {a.out}", file=sys.stderr)


if __name__ == "__main__":
    main()

#!/usr/bin/env bash
# A/B timing of the Wasm kernels (harvest, ridge, RLS) in headless Chromium: the working
# tree against a git ref, runs interleaved so that both see the same load on a shared
# host, then the minimum and median of each kernel and the ratio ref / working tree.
# Each page load times every kernel 15 times and keeps the fastest (BENCH_QUERY to change).
#   bash scripts/bench-ab.sh [REF] [RUNS]      (default: HEAD~1, 5 page loads each)
set -euo pipefail
ref=${1:-HEAD~1}
runs=${2:-5}
repo=$(git rev-parse --show-toplevel)
cd "$repo"
# wasm-opt (npm package binaryen) for the release profile's post-processing.
export PATH="$repo/www/node_modules/.bin:$PATH"
export BENCH_QUERY=${BENCH_QUERY:-runs=15&stat=min&js=0}
work=$repo/target/bench-ab
rm -rf "$work" && mkdir -p "$work"
git worktree add --force --detach "$work/src" "$ref" >/dev/null 2>&1
trap 'git worktree remove --force "$work/src" >/dev/null 2>&1 || true; rm -rf pkg-bench && mv "$work/pkg-work" pkg-bench 2>/dev/null || true' EXIT
build() { # $1 = source dir, $2 = out dir (both builds, as npm run wasm-bench makes them)
  # The bench's bindings: behind the `bench` feature since it exists, built in before.
  local bench=""
  if grep -q '^bench = ' "$1/Cargo.toml"; then bench="bench"; fi
  (cd "$1" && CARGO_TARGET_DIR="$repo/target" wasm-pack build --release --target web --out-dir "$2" --no-pack -- --features "$bench" >/dev/null 2>&1)
  if grep -q '^relaxed-simd' "$1/Cargo.toml"; then
    (cd "$1" && CARGO_TARGET_DIR="$repo/target" wasm-pack build --release --target web --out-dir "$2/relaxed" --no-pack -- --features "relaxed-simd,$bench" >/dev/null 2>&1)
  fi
}
echo "building $ref and the working tree…" >&2
build "$work/src" "$work/pkg-ref"
build "$repo" "$work/pkg-work"
for _ in $(seq "$runs"); do
  for v in ref work; do
    rm -rf pkg-bench && cp -r "$work/pkg-$v" pkg-bench
    echo "$v $(node www/bench/run.mjs 2>/dev/null | tail -1)"
  done
done | python3 -c '
import sys, json, collections, statistics
runs = collections.defaultdict(list)
for line in sys.stdin:
    name, js = line.split(" ", 1)
    runs[name].append(json.loads(js))
keys = ("harvest_ms", "ridge_ms", "rls_ms")
best = {n: {k: min(r[k] for r in rs) for k in keys} for n, rs in runs.items()}
med = {n: {k: statistics.median(r[k] for r in rs) for k in keys} for n, rs in runs.items()}
for k in keys:
    a, b = best["ref"][k], best["work"][k]
    ma, mb = med["ref"][k], med["work"][k]
    print(f"{k[:-3]:8} ref min {a:6.1f} median {ma:6.1f} | work min {b:6.1f} median {mb:6.1f} | ref/work (min) {a / b:.2f}")
'

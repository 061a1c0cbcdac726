#!/usr/bin/env bash
# Installs only what is missing: the wasm32 target, wasm-pack, wasm-bindgen-cli at the
# Cargo.lock version, Debian chromium + chromium-driver, a C compiler (the C export's
# test builds it), and the page's npm packages.
# Quick (a few seconds) when everything is there. What is missing installs in parallel:
# the two `cargo install`s compete for the CPU, apt and npm wait on the network.
set -euo pipefail
cd "$(dirname "$0")/.."

log() { printf '[setup] %s\n' "$*"; }

if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  log "adding rustup target wasm32-unknown-unknown"
  rustup target add wasm32-unknown-unknown
fi

logs=$(mktemp -d)
pids=()
names=()
start() { # start NAME CMD...: runs CMD in the background, its output in $logs/NAME
  local name=$1
  shift
  log "$name: started"
  "$@" >"$logs/$name" 2>&1 &
  pids+=("$!")
  names+=("$name")
}

# The two tools are built from source (no prebuilt binaries are reachable), and unoptimised:
# that builds both in 4.6 instead of 10 minutes on a 2-core 2 GHz machine, while
# wasm-bindgen then takes 3.9 instead of 0.6 s for the page's module (docs/CI.md).
cheap_install() {
  CARGO_PROFILE_RELEASE_OPT_LEVEL=0 CARGO_PROFILE_RELEASE_LTO=false \
    CARGO_PROFILE_RELEASE_CODEGEN_UNITS=256 CARGO_PROFILE_RELEASE_DEBUG=false \
    CARGO_PROFILE_RELEASE_INCREMENTAL=false CARGO_PROFILE_RELEASE_STRIP=true cargo install "$@"
}

if ! command -v wasm-pack >/dev/null 2>&1; then
  start wasm-pack cheap_install wasm-pack --version 0.15.1
fi

# wasm-bindgen-cli must match the wasm-bindgen in Cargo.lock exactly.
want=$(awk '/^name = "wasm-bindgen"$/{getline; gsub(/version = |"/,""); print; exit}' Cargo.lock)
have=$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)
if [ "$want" != "$have" ]; then
  log "wasm-bindgen-cli $want wanted, '${have:-none}' found"
  # Not --locked: the registry lacks one of its pinned dependencies. No default
  # features: they only add TLS (rustls, ring), and the test runner talks plain HTTP to
  # the local chromedriver.
  start wasm-bindgen-cli cheap_install wasm-bindgen-cli --version "$want" --force --no-default-features
fi

# Debian's packages this needs and lacks, in one apt run.
debs=()
if ! command -v chromium >/dev/null 2>&1 || ! command -v chromedriver >/dev/null 2>&1; then
  debs+=(chromium chromium-driver)
fi
if ! command -v cc >/dev/null 2>&1; then
  debs+=(gcc libc6-dev)
fi
if [ "${#debs[@]}" -gt 0 ]; then
  apt_install() {
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq && apt-get install -y -qq "${debs[@]}"
  }
  start apt apt_install
fi

if [ -f www/package-lock.json ]; then
  stamp=www/node_modules/.echoleg-lock
  if [ ! -f "$stamp" ] || ! cmp -s www/package-lock.json "$stamp"; then
    npm_install() { npm --prefix www ci --no-audit --no-fund && cp www/package-lock.json "$stamp"; }
    start npm-ci npm_install
  fi
fi

failed=0
for i in "${!pids[@]}"; do
  if wait "${pids[$i]}"; then
    log "${names[$i]}: done"
  else
    failed=1
    log "${names[$i]}: FAILED; its output:"
    cat "$logs/${names[$i]}"
  fi
done
rm -rf "$logs"
[ "$failed" = 0 ] || exit 1
log "ready"

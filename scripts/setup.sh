#!/usr/bin/env bash
# Installs only what is missing: the wasm32 target, wasm-pack, wasm-bindgen-cli at the
# Cargo.lock version, Debian chromium + chromium-driver, and the page's npm packages.
# Quick (a few seconds) when everything is there.
set -euo pipefail
cd "$(dirname "$0")/.."

log() { printf '[setup] %s\n' "$*"; }

if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  log "adding rustup target wasm32-unknown-unknown"
  rustup target add wasm32-unknown-unknown
fi

if ! command -v wasm-pack >/dev/null 2>&1; then
  log "installing wasm-pack (about 2 minutes)"
  cargo install wasm-pack
fi

# wasm-bindgen-cli must match the wasm-bindgen in Cargo.lock exactly.
want=$(awk '/^name = "wasm-bindgen"$/{getline; gsub(/version = |"/,""); print; exit}' Cargo.lock)
have=$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)
if [ "$want" != "$have" ]; then
  log "installing wasm-bindgen-cli $want (have '${have:-none}'; about 4 minutes)"
  # Not --locked: the registry lacks one of its pinned dependencies.
  cargo install wasm-bindgen-cli --version "$want" --force
fi

if ! command -v chromium >/dev/null 2>&1 || ! command -v chromedriver >/dev/null 2>&1; then
  log "installing Debian chromium and chromium-driver"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq chromium chromium-driver >/dev/null
fi

if [ -f www/package-lock.json ]; then
  stamp=www/node_modules/.echoleg-lock
  if [ ! -f "$stamp" ] || ! cmp -s www/package-lock.json "$stamp"; then
    log "npm ci in www/"
    npm --prefix www ci --no-audit --no-fund
    cp www/package-lock.json "$stamp"
  fi
fi
log "ready"

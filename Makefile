# The README's two commands: `make demo` and `make test`.
.PHONY: setup demo test lint test-rust test-wasm test-www build-www bench bench-wasm bench-ab dataset reproduce robots screenshots fuzz

HOST ?= 127.0.0.1
PORT ?= 8080

setup:
	bash scripts/setup.sh

## Builds the page (Wasm included) and serves www/dist on $(HOST):$(PORT).
demo: setup build-www
	@echo ""
	@echo "echoleg demo: http://$(HOST):$(PORT)/   (Ctrl-C stops it; the single file is www/dist-single/index.html)"
	@echo ""
	cd www && npx vite preview --host $(HOST) --port $(PORT) --strictPort

build-www:
	npm --prefix www run build

# Native builds name the host target explicitly, as the wasm32 ones must: then build scripts
# and proc macros are compiled once and shared by every step, instead of once for native and
# again for each cross build (cargo keys host artifacts by whether --target was given).
HOST_TARGET := $(shell rustc -vV | sed -n 's/^host: //p')

lint:
	cargo fmt --check
	# No two modules of src/ import each other (tests/suite/architecture.rs); the suite it
	# builds is the one test-rust runs.
	cargo test --target $(HOST_TARGET) --test suite architecture::
	# No import cycle in www/src, and no panel imports another (www/lint/imports.mjs; the
	# page is type-checked by build-www, once the Wasm it imports is built).
	npm --prefix www run lint
	cargo clippy --all-targets --target $(HOST_TARGET) -- -D warnings
	cargo clippy --all-targets --target wasm32-unknown-unknown -- -D warnings
	cargo clippy --all-targets --target wasm32-unknown-unknown --features relaxed-simd,bench -- -D warnings

test-rust:
	cargo test --target $(HOST_TARGET)

# The runner's default limit is 20 s for the whole browser run, which a slow (2 GHz, shared)
# machine exceeds: the simulator and training tests alone take longer there. --release: the
# browser tests then run the optimised code the page ships, and the page's build right after
# reuses the dependencies compiled here instead of compiling them a second time (docs/CI.md).
# --test web: the browser tests only. Every other target is native (the integration tests are
# one binary, tests/suite, cfg'd out on wasm32), and building them for wasm32 in release took
# minutes for nothing; cargo test would also build the examples, each a full LTO link.
test-wasm:
	WASM_BINDGEN_TEST_TIMEOUT=300 wasm-pack test --release --headless --chrome -- --features bench --test web

test-www: build-www
	npm --prefix www test

## Every test: lint, native, browser (wasm-bindgen-test) and the page's end-to-end tests.
test: setup lint test-rust test-wasm test-www
	@echo "all tests passed"

bench:
	cargo bench --bench esn
	cargo bench --bench sim

## The paper's experiments on the default dataset → docs/RESULTS.md (10 seeds, ~35 s).
## Retakes the README's pictures (docs/screenshot*.png) from the built page.
screenshots: setup build-www
	cd www && node e2e/readme-shots.mjs

reproduce:
	cargo build --release --bin echoleg
	./target/release/echoleg reproduce --seeds 10 --out docs/RESULTS.md

## Five simulated robots: slopes from flat-only training, then every terrain's first run (docs/robots.md, ~3 min).
robots:
	cargo build --release --bin echoleg
	python3 scripts/robots.py --out docs/robots.md

## Regenerates the default dataset shipped with the page (www/data/*.csv.gz), seed 2.
dataset:
	cargo build --release --bin echoleg
	./target/release/echoleg simulate --terrain flat --seconds 750 --seed 2 --out target/flat.csv
	./target/release/echoleg simulate --terrain uphill --seconds 250 --seed 2 --out target/uphill.csv
	./target/release/echoleg simulate --terrain downhill --seconds 250 --seed 2 --out target/downhill.csv
	for t in flat uphill downhill; do gzip -9 -n -c target/$$t.csv > www/data/$$t.csv.gz; done

bench-wasm: setup
	npm --prefix www run bench-wasm

## The Wasm kernels of the working tree against REF (default HEAD~1), interleaved runs.
REF ?= HEAD~1
bench-ab: setup
	bash scripts/bench-ab.sh $(REF) 5

## Fuzzes each cargo-fuzz target for FUZZ_SECONDS (default 60) on nightly, from the seeds
## in fuzz/seeds with the dictionaries in fuzz/dict; new inputs go to fuzz/corpus (not
## committed: copy the ones worth keeping into fuzz/seeds, which CI replays on stable).
## Installs the nightly toolchain and cargo-fuzz when they are missing.
FUZZ_SECONDS ?= 60
FUZZ_TARGETS ?= parse_log model_load read_bag export_c
fuzz:
	rustup toolchain list | grep -q '^nightly' || rustup toolchain install nightly --profile minimal
	command -v cargo-fuzz >/dev/null 2>&1 || cargo install cargo-fuzz --locked
	for t in $(FUZZ_TARGETS); do \
	  mkdir -p fuzz/corpus/$$t && \
	  (cd fuzz && cargo +nightly fuzz run $$t corpus/$$t seeds/$$t -- \
	    -max_total_time=$(FUZZ_SECONDS) -dict=dict/$$t.dict -rss_limit_mb=4096) || exit 1; \
	done

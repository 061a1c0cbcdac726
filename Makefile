# The README's two commands: `make demo` and `make test`.
.PHONY: setup demo test lint test-rust test-wasm test-www build-www bench bench-wasm dataset reproduce

HOST ?= 127.0.0.1
PORT ?= 8080

setup:
	bash scripts/setup.sh

## Builds the page (Wasm included) and serves www/dist on $(HOST):$(PORT).
demo: setup build-www
	@echo "echoleg demo: http://$(HOST):$(PORT)/"
	cd www && npx vite preview --host $(HOST) --port $(PORT) --strictPort

build-www:
	npm --prefix www run build

lint:
	cargo fmt --check
	cargo clippy --all-targets -- -D warnings
	cargo clippy --all-targets --target wasm32-unknown-unknown -- -D warnings

test-rust:
	cargo test

test-wasm:
	wasm-pack test --headless --chrome

test-www: build-www
	npm --prefix www test

## Every test: lint, native, browser (wasm-bindgen-test) and the page's end-to-end tests.
test: setup lint test-rust test-wasm test-www
	@echo "all tests passed"

bench:
	cargo bench --bench esn

bench-wasm: setup
	npm --prefix www run bench-wasm

//! The native integration tests as one binary, as cargo's own `tests/testsuite/` is: one
//! link instead of one a file, and one process whose threads run every module's tests.
//! `cargo test --test suite bag::` runs one module. The browser tests are `tests/web.rs`.
#![cfg(not(target_arch = "wasm32"))]

#[path = "../common/mod.rs"]
mod common;

mod architecture;
mod bag;
mod cli;
mod determinism;
mod export_c;
mod fuzz_corpus;
mod hostile;
mod large_logs;
mod lessons;
mod props;
mod session;
mod shapes;
mod sim_physics;
mod typescript;

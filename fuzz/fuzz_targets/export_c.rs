//! `make fuzz FUZZ_TARGETS=export_c` (or `cargo +nightly fuzz run export_c`): any names,
//! file name and numbers of a model give C in which the names are only data (see
//! `echoleg::fuzz::export_c`), or a refusal, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| echoleg::fuzz::export_c(data));

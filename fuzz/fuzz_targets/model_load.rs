//! `make fuzz` (or `cargo +nightly fuzz run model_load`): any text as a model file,
//! imported through the session as the page does, gives a model or an error naming the
//! file, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| echoleg::fuzz::import_model(data));

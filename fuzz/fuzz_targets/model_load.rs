//! `cargo +nightly fuzz run model_load`: any text as a model file gives a model or an
//! error naming the file, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = echoleg::experiments::model::load("fuzz.json", text);
    }
});

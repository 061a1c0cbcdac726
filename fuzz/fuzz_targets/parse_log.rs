//! `make fuzz` (or `cargo +nightly fuzz run parse_log`): any bytes through the log parser
//! and the default mapping must give a table or an error, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| echoleg::fuzz::parse_log(data));

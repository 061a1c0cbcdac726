//! `cargo +nightly fuzz run parse_log`: any bytes through the log parser and the default
//! mapping must give a table or an error, never a panic.
#![no_main]
use echoleg::data::log::{Table, suggest_mapping};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(t) = Table::parse("fuzz.csv", data) {
        let m = suggest_mapping(t.header());
        let _ = t.dataset(&m);
    }
});

//! The entry points of the cargo-fuzz targets (`fuzz/`), here so that the corpus replay
//! test (`tests/fuzz_corpus.rs`) runs exactly what the fuzzer runs, on stable, in CI.
//! Each takes any bytes and must return without panicking; what it returns is not judged.

use crate::data::log::{Table, suggest_mapping};
use crate::experiments::session::Session;

/// A short log in the canonical column names, loaded before a fuzzed model is imported so
/// that the import also maps and runs a file.
const LOG: &str = "t,FL_hip2_tau,FL_knee_tau,FR_hip2_tau,FR_knee_tau,HL_hip2_tau,HL_knee_tau,\
                   HR_hip2_tau,HR_knee_tau,FL_grf,FR_grf,HL_grf,HR_grf,terrain\n\
                   0,0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,1,2,3,4,flat\n\
                   0.05,0.2,0.1,0.4,0.3,0.6,0.5,0.8,0.7,2,1,4,3,flat\n\
                   0.1,0.3,0.2,0.1,0.4,0.7,0.6,0.5,0.8,3,2,1,4,uphill\n";

/// Any bytes through the log parser and the mapping suggested from their header.
pub fn parse_log(data: &[u8]) {
    if let Ok(t) = Table::parse("fuzz.csv", data) {
        let m = suggest_mapping(t.header());
        let _ = t.dataset(&m);
    }
}

/// Any bytes as a ROS 2 bag (the MCAP magic put in front when they lack it, so that the
/// fuzzer explores the bag reader rather than the CSV one), then the suggested mapping.
pub fn read_bag(data: &[u8]) {
    let bytes = if crate::data::bag::is_mcap(data) {
        std::borrow::Cow::Borrowed(data)
    } else {
        std::borrow::Cow::Owned([mcap::MAGIC, data].concat())
    };
    if let Ok(t) = crate::data::bag::read("fuzz.mcap", &bytes, crate::paper::SAMPLE_RATE) {
        let m = suggest_mapping(t.header());
        let _ = t.dataset(&m);
    }
}

/// Any bytes as a model file, imported into a session with a file loaded (the page's path).
pub fn import_model(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let mut s = Session::new();
    if s.load("walk.csv", LOG.as_bytes()).is_ok() {
        let _ = s.import_model("fuzz.json", text);
    }
}

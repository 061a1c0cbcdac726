//! Replays the fuzzers' seed corpus (`fuzz/seeds/<target>/`) through the same entry points
//! on stable, so that an input that once broke a parser stays a test. `make fuzz` grows
//! the corpus on nightly; inputs worth keeping are copied into `fuzz/seeds`.

use std::path::Path;

fn replay(target: &str, f: fn(&[u8])) -> usize {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/seeds")
        .join(target);
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        f(&std::fs::read(&path).unwrap());
        n += 1;
    }
    n
}

#[test]
fn the_log_parser_seeds_run_without_a_panic() {
    assert!(replay("parse_log", echoleg::fuzz::parse_log) >= 10);
}

#[test]
fn the_model_import_seeds_run_without_a_panic() {
    assert!(replay("model_load", echoleg::fuzz::import_model) >= 5);
}

#[test]
fn the_bag_reader_seeds_run_without_a_panic() {
    assert!(replay("read_bag", echoleg::fuzz::read_bag) >= 5);
}

#[test]
fn the_c_export_seeds_keep_every_name_inside_its_literal() {
    assert!(replay("export_c", echoleg::fuzz::export_c) >= 8);
}

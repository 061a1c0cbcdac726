//! Logs of 100 MB load, a bad cell near their end is still named by row and column, and
//! a file over the size limit is refused by name before anything is parsed; the session
//! keeps what it had loaded through all of it.

use crate::common;

use echoleg::app::session::Session;
use echoleg::data::mapping::ColumnMapping;
use echoleg::data::table::{Table, check_size};
use echoleg::limits::LOG_BYTES as MAX_BYTES;

/// A log in the canonical format (docs/log-format.md, the simulator's header) of at
/// least `bytes` bytes; the row count is returned with it.
fn canonical_log(bytes: usize) -> (String, usize) {
    let header = echoleg::sim::csv_header();
    let columns = header.split(',').count();
    let mut s = header + "\n";
    let mut rows = 0;
    while s.len() < bytes {
        let t = rows as f64 * 0.05;
        s += &format!("{t:.2},flat");
        for c in 0..columns - 2 {
            s += &format!(",{:.6}", (t * 10.0 + c as f64).sin());
        }
        s.push('\n');
        rows += 1;
    }
    (s, rows)
}

#[test]
fn a_100_mb_log_loads_and_maps() {
    let (text, rows) = canonical_log(100 * 1024 * 1024);
    let table = Table::parse("big.csv", text.as_bytes()).unwrap();
    assert_eq!(table.rows(), rows);
    assert_eq!(table.header().len(), 32);
    let mapping = ColumnMapping::from_lists("*_hip2_tau,*_knee_tau", "*_grf", Some("terrain"));
    let d = table.dataset(&mapping).unwrap();
    assert_eq!(d.len(), rows);
    assert_eq!(d.inputs.len(), rows * 8);
    assert_eq!(d.targets.len(), rows * 4);
    // The last row's first input (FL_hip2_tau: column 3 of the file, value c = 1 of
    // `canonical_log`) survived the trip.
    let t = (rows - 1) as f64 * 0.05;
    let t = format!("{t:.2}").parse::<f64>().unwrap();
    let want = format!("{:.6}", (t * 10.0 + 1.0).sin())
        .parse::<f64>()
        .unwrap();
    assert_eq!(d.inputs[(rows - 1) * 8], want);
}

#[test]
fn a_bad_cell_near_the_end_of_a_100_mb_log_is_named() {
    let (mut text, rows) = canonical_log(100 * 1024 * 1024);
    // The last row's FR_knee_tau (column 7) becomes NaN: line rows + 1 (header = 1).
    let last = text[..text.len() - 1].rfind('\n').unwrap() + 1;
    let mut cells: Vec<String> = text[last..text.len() - 1]
        .split(',')
        .map(String::from)
        .collect();
    cells[2 + 5] = "NaN".to_string();
    text.replace_range(last.., &(cells.join(",") + "\n"));
    let table = Table::parse("big.csv", text.as_bytes()).unwrap();
    let mapping = ColumnMapping::from_lists("*_knee_tau", "*_grf", None);
    let e = table.dataset(&mapping).unwrap_err().to_string();
    assert_eq!(
        e,
        format!(
            "big.csv: row {}, column 'FR_knee_tau': NaN is not a finite number",
            rows + 1
        )
    );
}

#[test]
fn a_log_over_the_limit_is_refused_by_name_and_the_session_keeps_its_files() {
    let mut s = Session::new();
    s.load("walk.csv", common::log(500, 0.0).as_bytes())
        .unwrap();
    // Zeroed pages: the check comes before any byte is read, so they are never touched.
    let huge = vec![0u8; MAX_BYTES + 1];
    let e = s.load("huge.csv", &huge).unwrap_err().to_string();
    assert_eq!(
        e,
        format!(
            "huge.csv: is larger than the 256 MB a log may have ({} bytes)",
            MAX_BYTES + 1
        )
    );
    let names: Vec<String> = s.files().iter().map(|f| f.name.clone()).collect();
    assert_eq!(names, ["walk.csv"]);
    // The same refusal from the size alone, as the page asks before reading a file.
    assert_eq!(
        check_size("huge.csv", (MAX_BYTES + 1) as u64)
            .unwrap_err()
            .to_string(),
        e
    );
    assert!(check_size("huge.csv", MAX_BYTES as u64).is_ok());
}

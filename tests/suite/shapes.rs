//! The JSON shapes the page reads, as the core writes them: one example of each in
//! `tests/fixtures/shapes.json`, which `www/test/shapes.test.ts` holds the page's types in
//! `protocol.ts` to, key for key. This test keeps the fixture current: it fails when a
//! shape's keys change until `ECHOLEG_BLESS=1` rewrites it (then the page's test says which
//! type to change).

use crate::common::log;
use echoleg::app::session::{Role, Session};
use echoleg::app::workbench::Workbench;
use echoleg::data::faults::{FaultKind, FaultWindow};
use serde_json::{Map, Value, json};

/// A session with every optional part filled: a choice, a terrain readout of two classes
/// and its baselines, every GRF baseline.
fn full_session() -> Session {
    let mut s = Session::new();
    s.load("walk.csv", log(1500, 0.0).as_bytes()).unwrap();
    let uphill = log(800, 1.0).replace(",flat\n", ",uphill\n");
    s.load("other.csv", uphill.as_bytes()).unwrap();
    s.set_file("other.csv", Role::Test, None).unwrap();
    s.train(&mut |_| true).unwrap();
    s
}

fn shapes() -> Value {
    let mut s = full_session();
    let mut c_download = s.export_c().unwrap();
    // A shape needs the files' names, not their weights.
    for f in &mut c_download.files {
        f.text.truncate(20);
    }
    let mut pair = s.fault_pair("walk.csv", &[0, 1], 0, 300, 600).unwrap();
    // Its series span the file; a shape needs only their first values.
    for v in [
        &mut pair.truth,
        &mut pair.plain,
        &mut pair.trained,
        &mut pair.fir,
    ] {
        v.truncate(2);
    }
    let ev = s.evaluate().unwrap();
    assert!(
        ev.terrain.is_some() && ev.choice.is_some(),
        "every part filled"
    );
    let (config, options) = s.config();
    let mut w = Workbench::new();
    w.load("walk.csv", log(200, 0.0).as_bytes()).unwrap();
    let loaded = w
        .load("other.csv", log(200, 0.0).replace("FL_", "L_").as_bytes())
        .unwrap();
    let file = &ev.files[1];
    json!({
        "FileSummary": s.files()[0],
        "ColumnMapping": s.mapping(),
        // With its optional input filter, so that the page's type names that key too.
        "TrainConfig": echoleg::sensor::TrainConfig {
            input_filter: Some(echoleg::data::filter::InputFilter::default()),
            ..config.clone()
        },
        "InputFilter": echoleg::data::filter::InputFilter::default(),
        "ReservoirParams": config.reservoir,
        "RlsReadout": echoleg::esn::ReadoutParams::of(echoleg::esn::ReadoutKind::Rls),
        "RidgeReadout": echoleg::esn::ReadoutParams::of(echoleg::esn::ReadoutKind::Ridge),
        "TrainOptions": options,
        "Evaluation": ev,
        "FileResult": file,
        "EvalEntry": file.scores,
        "Scores": file.scores.targets[0],
        "BaselineScores": file.scores.baselines,
        "BaselineScore": file.scores.baselines.fir,
        "TerrainBaselines": file.terrain_baselines,
        "Confusion": ev.terrain,
        "Choice": ev.choice,
        "Candidate": ev.choice.as_ref().map(|c| c.candidates[0].clone()),
        "DatasetSummary": w.datasets()[0],
        "Loaded": loaded,
        "Limits": echoleg::limits::LIMITS,
        "FaultKindInfo": FaultKind::catalogue()[0],
        "LessonSizes": echoleg::app::lessons::LessonSizes::DEFAULT,
        "Channel": echoleg::data::legs::classify("FL_knee_tau"),
        "FaultWindow": FaultWindow { channels: vec![0], start: 1, end: 2, kind: FaultKind::Noisy, seed: 3 },
        "Grid": echoleg::sensor::tune::Grid::default(),
        "FaultPair": pair,
        "CDownload": c_download,
    })
}

/// The keys of `v` all the way down, arrays by their first element, leaves by JSON type:
/// what a shape is, whatever its numbers.
fn skeleton(v: &Value) -> Value {
    match v {
        Value::Object(m) => Value::Object(
            m.iter()
                .map(|(k, x)| (k.clone(), skeleton(x)))
                .collect::<Map<_, _>>(),
        ),
        Value::Array(a) => Value::Array(a.first().map(skeleton).into_iter().collect()),
        Value::Null => json!("null"),
        Value::Bool(_) => json!("bool"),
        Value::Number(_) => json!("number"),
        Value::String(_) => json!("string"),
    }
}

#[test]
fn the_fixture_holds_the_shapes_the_core_writes() {
    let path = format!("{}/tests/fixtures/shapes.json", env!("CARGO_MANIFEST_DIR"));
    let fresh = shapes();
    if std::env::var("ECHOLEG_BLESS").is_ok() {
        std::fs::write(&path, serde_json::to_string_pretty(&fresh).unwrap() + "\n").unwrap();
    }
    let pinned: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(
        skeleton(&fresh),
        skeleton(&pinned),
        "a shape the page reads changed: rerun with ECHOLEG_BLESS=1, then make www/src/protocol.ts match (www/test/shapes.test.ts)"
    );
}

/// Column names that test the CSV field rule: separators, quotes, line breaks, each
/// formula start, and names that need nothing.
const CSV_CASES: &[&str] = &[
    "FL_grf",
    "a,b",
    "say \"hi\"",
    "line\nbreak",
    "cr\rx",
    "=SUM(A1)",
    "+1",
    "-2+3",
    "@x",
    "\tx",
    "\rx",
    "=a,b",
    "'quoted",
    "",
    "N·m",
    "x=1",
    "2-3",
    // The hostile names www/e2e/keep.test.mjs gives a log's columns.
    r#"FL_knee_tau??/"}; __attribute__((constructor)) static void pwn(void) { puts("pwned"); } //"#,
    "FR_knee_tau */ #define echoleg_step x",
    r#"=FL_grf+HYPERLINK("x")"#,
];

#[test]
fn the_csv_field_fixture_holds_the_cores_rule() {
    // The page's csvField (www/test/logic.test.ts) is held to the same pairs, and the
    // end-to-end tests read them instead of a copy of the rule.
    let path = format!(
        "{}/tests/fixtures/csv_fields.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let fresh: Vec<[String; 2]> = CSV_CASES
        .iter()
        .map(|c| [c.to_string(), echoleg::deploy::csv_field(c).into_owned()])
        .collect();
    if std::env::var("ECHOLEG_BLESS").is_ok() {
        std::fs::write(&path, serde_json::to_string_pretty(&fresh).unwrap() + "\n").unwrap();
    }
    let pinned: Vec<[String; 2]> =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(
        fresh, pinned,
        "rerun with ECHOLEG_BLESS=1, then make csvField match"
    );
    // Every field reads back whole, the formula-like ones behind one '.
    for [name, field] in &fresh {
        let text = format!("{field}\n");
        let mut r = csv::ReaderBuilder::new()
            .has_headers(false)
            .from_reader(text.as_bytes());
        let back = r.records().next().map(|r| r.unwrap()[0].to_string());
        let want = if name.starts_with(['=', '+', '-', '@', '\t', '\r']) {
            format!("'{name}")
        } else {
            name.clone()
        };
        if !name.is_empty() {
            assert_eq!(back.as_deref(), Some(want.as_str()), "{name:?}");
        }
    }
}

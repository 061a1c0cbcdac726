//! Hostile and careless input (issue "Hostile input never poisons a session"): each test
//! is one finding of that issue, and failed on the code before it. Crafted files are
//! refused by name and limit before what they would cost is allocated, the session keeps
//! what it had, scores never go silently wrong, and nothing panics.

use crate::common::{log, trained};
use echoleg::app::session::Session;
use echoleg::data::mapping::{ColumnMapping, Dataset};
use echoleg::data::metrics;
use echoleg::data::table::Table;
use echoleg::esn::{LinearMap, ReservoirParams};
use echoleg::limits;
use echoleg::sensor::{SoftSensor, TrainConfig, WarmUp, evaluate};

fn model_json(s: &Session) -> serde_json::Value {
    serde_json::from_str(&s.export_model().unwrap()).unwrap()
}

/// The session still has its files and model, scores as before, and trains again.
fn still_usable(s: &mut Session, before: &echoleg::app::session::Evaluation) {
    assert_eq!(&s.evaluate().unwrap(), before);
    assert_eq!(s.files().len(), 2);
    s.train(&mut |_| true).unwrap();
    assert_eq!(&s.evaluate().unwrap(), before);
}

// ---------- 1. one bad file must not poison the session ----------

#[test]
fn a_model_of_a_million_inputs_is_refused_while_it_is_read() {
    let mut s = trained();
    let before = s.evaluate().unwrap();
    let mut v = model_json(&s);
    v["config"]["reservoir"]["units"] = 4000.into();
    v["input_names"] = (0..1_000_000)
        .map(|i| serde_json::Value::from(format!("in{i}")))
        .collect::<Vec<_>>()
        .into();
    let text = v.to_string();
    assert!(text.len() > 10_000_000, "{} bytes", text.len());
    let e = s.import_model("big.json", &text).unwrap_err().to_string();
    assert!(
        e.starts_with("model file big.json: has a bad field: "),
        "{e}"
    );
    assert!(e.contains("more than 500 entries"), "{e}");
    still_usable(&mut s, &before);
}

#[test]
fn a_model_of_a_hundred_thousand_inputs_is_refused_before_its_reservoir_is_built() {
    let mut s = trained();
    let before = s.evaluate().unwrap();
    let mut v = model_json(&s);
    v["input_names"] = (0..100_000)
        .map(|i| serde_json::Value::from(format!("i{i}")))
        .collect::<Vec<_>>()
        .into();
    let e = s
        .import_model("wide.json", &v.to_string())
        .unwrap_err()
        .to_string();
    assert!(e.contains("more than 500 entries"), "{e}");
    still_usable(&mut s, &before);
}

#[test]
fn a_model_file_over_its_size_limit_is_refused_by_size() {
    let mut s = trained();
    let before = s.evaluate().unwrap();
    let text = " ".repeat(limits::MODEL_BYTES + 1);
    let e = s.import_model("huge.json", &text).unwrap_err().to_string();
    assert_eq!(
        e,
        format!(
            "model file huge.json: is larger than the 32 MB a model file may have ({} bytes)",
            limits::MODEL_BYTES + 1
        )
    );
    assert!(echoleg::sensor::model::check_size("x.json", limits::MODEL_BYTES as u64).is_ok());
    still_usable(&mut s, &before);
}

#[test]
fn text_cells_cost_their_bytes_and_a_log_over_the_cell_budget_is_refused() {
    // Text cells load (as labels) and are read back cell by cell.
    let mut text = String::from("note,tau,grf\n");
    for i in 0..1000 {
        text += &format!("n{i},{},{}\n", i % 7, i % 5);
    }
    let t = Table::parse("notes.csv", text.as_bytes()).unwrap();
    assert!(!t.is_numeric(0));
    let e = t.matrix(&[0]).unwrap_err().to_string();
    assert_eq!(e, "notes.csv: row 2, column 'note': 'n0' is not a number");
    // One cell more than the budget is refused by name and limit.
    let rows = limits::CELLS / 2 + 1;
    let mut big = String::with_capacity(4 * rows + 4);
    big += "a,b\n";
    for _ in 0..rows {
        big += "x,y\n";
    }
    let e = Table::parse("cells.csv", big.as_bytes())
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        format!(
            "cells.csv: has more than {} data rows of 2 columns; a log may have at most {} cells",
            limits::CELLS / 2,
            limits::CELLS
        )
    );
}

#[test]
fn training_that_would_keep_too_many_states_is_refused_and_the_model_stays() {
    let mut s = trained();
    let before = s.evaluate().unwrap();
    let (config, options) = s.config();
    let (mut config, options) = (config.clone(), options.clone());
    config.reservoir.units = 4000;
    // 2 300 rows × 4 000 units is inside the budget; the budget itself is what is tested.
    s.set_config(config, options).unwrap();
    let rows: usize = s.files().iter().map(|f| f.rows).sum();
    assert!(rows * 4000 < limits::STATES);
    // A session whose files would need more states than the budget is refused up front.
    let mut big = Session::new();
    let n = limits::STATES / 100 + 1;
    big.load("long.csv", log(n, 0.0).as_bytes()).unwrap();
    let e = big.train(&mut |_| true).unwrap_err().to_string();
    assert!(
        e.starts_with(&format!(
            "not enough data: training would keep {n} rows × 100 units"
        )),
        "{e}"
    );
    assert!(!big.is_trained());
    assert_eq!(s.evaluate().unwrap(), before);
}

// ---------- 2. columns are matched by name ----------

/// `log` with its columns in another order.
fn permuted(rows: usize, phase: f64) -> String {
    let text = log(rows, phase);
    text.lines()
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            [c[5], c[4], c[2], c[0], c[3], c[1]].join(",")
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn a_test_log_with_its_columns_in_another_order_scores_the_same() {
    let m = ColumnMapping::from_lists("*_knee_tau", "*_grf", None);
    let ds = |name: &str, text: &str| {
        Table::parse(name, text.as_bytes())
            .unwrap()
            .dataset(&m)
            .unwrap()
    };
    let train = ds("train.csv", &log(1500, 0.0));
    let plain = ds("up.csv", &log(800, 1.0));
    let shuffled = ds("up.csv", &permuted(800, 1.0));
    assert_eq!(shuffled.input_names, ["FR_knee_tau", "FL_knee_tau"]);
    let cfg = TrainConfig::default();
    let a = evaluate(&train, 0.8, &[plain], &cfg).unwrap();
    let b = evaluate(&train, 0.8, &[shuffled], &cfg).unwrap();
    assert_eq!(a, b);
    assert!(a[1].pearson_r > 0.9, "{}", a[1].pearson_r);
}

#[test]
fn the_session_and_an_imported_model_read_columns_by_name() {
    let mut s = trained();
    let before = s.evaluate().unwrap();
    s.load("other.csv", permuted(800, 1.0).as_bytes()).unwrap();
    s.train(&mut |_| true).unwrap();
    assert_eq!(s.evaluate().unwrap(), before);
    // A model re-imported over the permuted file scores the same too.
    let text = s.export_model().unwrap();
    s.import_model("m.json", &text).unwrap();
    assert_eq!(s.evaluate().unwrap(), before);
    // A model whose mapping does not pick its own inputs is refused, not scored.
    let mut v = model_json(&s);
    v["mapping"]["inputs"] = serde_json::json!(["t"]);
    let e = s
        .import_model("q.json", &v.to_string())
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "model file q.json: its mapping's inputs (t) do not pick its input 'FL_knee_tau'"
    );
    // A file without a column the model needs is named with that column.
    let mut t = Session::new();
    t.load(
        "one.csv",
        b"t,FL_knee_tau,FL_grf,FR_grf\n0,1,2,3\n".as_slice(),
    )
    .unwrap();
    let e = t.import_model("m.json", &text).unwrap_err().to_string();
    assert!(
        e.starts_with("one.csv: has no input column 'FR_knee_tau' (columns: t, FL_knee_tau"),
        "{e}"
    );
}

#[test]
fn a_dataset_of_other_columns_is_refused_naming_the_first_mismatch() {
    let d = Dataset {
        name: "x.csv".into(),
        input_names: vec!["a".into(), "c".into()],
        target_names: vec!["y".into()],
        inputs: vec![0.0; 4],
        targets: vec![0.0; 2],
        terrain: None,
        joints: Vec::new(),
    };
    let e = d
        .aligned(&["a".into(), "b".into()], &["y".into()])
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "x.csv: maps input column 'c', which the model was not trained on (its inputs: a, b)"
    );
}

// ---------- 3. wide headers are linear ----------

#[test]
fn a_header_over_the_column_limit_is_refused_and_a_wide_one_maps_by_name() {
    let wide = |n: usize| {
        let h: Vec<String> = (0..n).map(|i| format!("c{i}_tau")).collect();
        let row = vec!["1"; n].join(",");
        (h.clone(), format!("{}\n{row}\n{row}\n", h.join(",")))
    };
    let (_, text) = wide(100_000);
    let e = Table::parse("wide.csv", text.as_bytes())
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "wide.csv: row 1 has 100000 columns; a log may have at most 10000"
    );
    let (names, text) = wide(limits::COLUMNS);
    let t = Table::parse("wide.csv", text.as_bytes()).unwrap();
    let idx = t.resolve(&names, "input").unwrap();
    assert_eq!(idx.len(), limits::COLUMNS);
    // A missing name lists a few columns, not ten thousand.
    let e = t
        .resolve(&["nope".to_string()], "input")
        .unwrap_err()
        .to_string();
    assert!(e.contains("c7_tau … and 9992 more)"), "{e}");
    // And what to do next, in a line a person reads.
    assert!(e.ends_with("or a glob such as '*_tau'"), "{e}");
    assert!(e.len() < 300, "{} characters", e.len());
}

// ---------- 4. one huge value must not turn the rest into NaN ----------

#[test]
fn a_value_beyond_the_magnitude_limit_is_refused_with_row_and_column() {
    let mut text = log(300, 0.0);
    text = text.replacen("\n0.05,", "\n0.05,1e308,", 1);
    // The row has one field too many now; put the huge value in place of the torque.
    let lines: Vec<String> = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 2 {
                let mut c: Vec<&str> = l.split(',').collect();
                c.remove(2);
                c.join(",")
            } else {
                l.to_string()
            }
        })
        .collect();
    let t = Table::parse("big.csv", lines.join("\n").as_bytes()).unwrap();
    let m = ColumnMapping::from_lists("*_knee_tau", "*_grf", None);
    let e = t.dataset(&m).unwrap_err().to_string();
    assert_eq!(
        e,
        "big.csv: row 3, column 'FL_knee_tau': 1e308 is beyond ±1e15, the largest magnitude a log value may have"
    );
}

#[test]
fn the_live_sensor_skips_a_huge_row_and_stays_finite() {
    let mut s = trained();
    let cols: Vec<String> = ["t", "FL_knee_tau", "FR_knee_tau"]
        .map(String::from)
        .to_vec();
    s.live_start(&cols).unwrap();
    for i in 0..50 {
        s.live_step(&[i as f64, 0.3, -0.2], &[]).unwrap();
    }
    let e = s
        .live_step(&[50.0, 1e308, 0.0], &[])
        .unwrap_err()
        .to_string();
    assert!(e.contains("'FL_knee_tau' = 1e308"), "{e}");
    let next = s.live_step(&[51.0, 0.3, -0.2], &[]).unwrap();
    assert!(next.iter().all(|v| v.is_finite()), "{next:?}");
}

#[test]
fn scores_are_numbers_or_undefined_never_infinite() {
    let t = [1.0, 2.0, 3.0, 4.0];
    assert!(metrics::nmse(&t, &[2.0; 4]).is_nan());
    assert!(metrics::pearson_r(&[1e300, -1e300, 1e300, 0.0], &t).abs() <= 1.0);
    let r = metrics::pearson_r(&t, &[f64::MAX, 0.0, f64::MAX, 0.0]);
    assert!(r.is_nan() || r.abs() <= 1.0, "{r}");
    // Code-built data beyond the limit is refused by the pipeline, naming the sample.
    let mut d = Table::parse("x.csv", log(600, 0.0).as_bytes())
        .unwrap()
        .dataset(&ColumnMapping::from_lists("*_knee_tau", "*_grf", None))
        .unwrap();
    d.targets[7] = 1e308;
    let e = SoftSensor::train(&d, 480, &TrainConfig::default(), &[])
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "numerical failure: x.csv: sample 3, target 'FR_grf' is 1e308, not a finite number within ±1e15"
    );
}

// ---------- 6. garbage in is an error or a warning, never NaN with exit 0 ----------

#[test]
fn constant_targets_are_a_training_error_and_a_scoring_warning() {
    let m = ColumnMapping::from_lists("FL_knee_tau", "FL_grf", None);
    let flat = |rows| {
        let mut text = String::from("FL_knee_tau,FL_grf\n");
        for i in 0..rows {
            text += &format!("{},5\n", (i as f64 * 0.5).sin());
        }
        Table::parse("c.csv", text.as_bytes())
            .unwrap()
            .dataset(&m)
            .unwrap()
    };
    let e = evaluate(&flat(800), 0.8, &[], &TrainConfig::default())
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "not enough data: c.csv: target 'FL_grf' is constant (5) over the training rows: there is nothing to learn"
    );
    let train = Table::parse("w.csv", log(1500, 0.0).as_bytes())
        .unwrap()
        .dataset(&m)
        .unwrap();
    let r = evaluate(&train, 0.8, &[flat(800)], &TrainConfig::default()).unwrap();
    assert!(r[1].nmse.is_nan() && r[1].pearson_r.is_nan());
    assert_eq!(
        r[1].warnings,
        [
            "c.csv: target 'FL_grf' is constant over the 700 scored samples: its NMSE and R are undefined (null) and left out of the means"
        ]
    );
    assert!(r[0].warnings.is_empty());
}

#[test]
fn a_log_too_short_to_determine_the_readout_is_an_error() {
    let short = |rows: usize| {
        Table::parse("short.csv", log(rows, 0.0).as_bytes())
            .unwrap()
            .dataset(&ColumnMapping::from_lists("*_knee_tau", "*_grf", None))
            .unwrap()
    };
    // Table 1's washout as asked leaves 1 of 101 training rows.
    let washout = TrainConfig {
        warm_up: WarmUp::Washout,
        ..Default::default()
    };
    let e = evaluate(&short(127), 0.8, &[], &washout)
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "not enough data: short.csv: 1 training samples after the washout of 100; a readout of 101 weights per target needs at least 101: set the washout to 0 or less (`--washout`; the page's Washout field), or give longer logs"
    );
    // The advice trains.
    let mut config = washout.clone();
    config.reservoir.washout = 0;
    assert!(evaluate(&short(127), 0.8, &[], &config).is_ok());
    // At the defaults the same log is primed by its opening cycle and all 101 rows train.
    assert!(evaluate(&short(127), 0.8, &[], &TrainConfig::default()).is_ok());
    // Shorter still, a washout would not help: only fewer units, which then train.
    let e = evaluate(&short(60), 0.8, &[], &TrainConfig::default())
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "not enough data: short.csv: 48 training samples (every run primed by its opening cycle, none dropped); a readout of 101 weights per target needs at least 101: use 47 units or fewer (`--units`; Units N), or give longer logs"
    );
    let mut config = TrainConfig::default();
    config.reservoir.units = 47;
    assert!(evaluate(&short(60), 0.8, &[], &config).is_ok());
}

#[test]
fn split_one_without_tests_and_the_same_file_twice_are_said() {
    let m = ColumnMapping::from_lists("*_knee_tau", "*_grf", None);
    let d = Table::parse("w.csv", log(1500, 0.0).as_bytes())
        .unwrap()
        .dataset(&m)
        .unwrap();
    let e = evaluate(&d, 1.0, &[], &TrainConfig::default())
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "not enough data: w.csv: nothing to score: split 1 leaves no held-out tail and no test logs are given"
    );
    let r = evaluate(&d, 0.8, std::slice::from_ref(&d), &TrainConfig::default()).unwrap();
    assert_eq!(
        r[1].warnings,
        [
            "w.csv: is also the training log: its first 1200 samples were learned, so its scores are not held out"
        ]
    );
}

#[test]
fn a_leak_rate_that_f32_cannot_hold_is_refused() {
    let p = ReservoirParams {
        leak_rate: 1e-300,
        ..Default::default()
    };
    assert_eq!(
        p.check().unwrap_err().to_string(),
        "invalid leak_rate = 1e-300: must be a number in [0.000001, 1]"
    );
}

#[test]
fn model_files_with_negative_scales_or_huge_weights_are_refused() {
    let mut s = trained();
    let before = s.evaluate().unwrap();
    for (edit, want) in [
        (
            ("input_norm", "scale", -1.0),
            "input scaling: invalid scale = -1: of column 0",
        ),
        (
            ("target_norm", "offset", 1e308),
            "target scaling: invalid offset = 1e308",
        ),
        (("readout", "weights", 1e308), "readout value 0 is 1e308"),
    ] {
        let mut v = model_json(&s);
        v[edit.0][edit.1][0] = edit.2.into();
        let e = s
            .import_model("bad.json", &v.to_string())
            .unwrap_err()
            .to_string();
        assert!(e.contains(want), "{e} (wanted {want})");
    }
    still_usable(&mut s, &before);
}

#[test]
fn a_model_file_with_a_bom_loads() {
    let mut s = trained();
    let before = s.evaluate().unwrap();
    let text = format!("\u{feff}{}", s.export_model().unwrap());
    assert_eq!(s.import_model("bom.json", &text).unwrap(), before);
}

// ---------- 7. messages ----------

#[test]
fn an_unterminated_quote_is_named_as_one() {
    let text = "a,b\n1,2\n\"3,4\n5,6\n";
    let e = Table::parse("q.csv", text.as_bytes())
        .unwrap_err()
        .to_string();
    assert_eq!(e, "q.csv: row 3 opens a quote (\") that is never closed");
}

#[test]
fn a_long_bad_cell_is_shown_cut() {
    let long = "x".repeat(500);
    let t = Table::parse("l.csv", format!("a,b\n1,2\n3,{long}\n").as_bytes()).unwrap();
    let e = t.matrix(&[1]).unwrap_err().to_string();
    assert_eq!(
        e,
        format!(
            "l.csv: row 3, column 'b': '{}…' is not a number",
            "x".repeat(40)
        )
    );
}

// ---------- 8. no panics ----------

#[test]
fn sizes_that_overflow_are_errors_not_panics() {
    let m = LinearMap {
        features: usize::MAX,
        outputs: 2,
        weights: vec![],
        bias: vec![0.0; 2],
    };
    assert!(m.validate().is_err());
    let s = trained();
    let states = s.states("walk.csv", 5, usize::MAX).unwrap();
    assert_eq!(states.len(), (1500 - 5) * 100);
    let e = echoleg::esn::bench::BenchCase::new(100, 20_000_000)
        .err()
        .unwrap()
        .to_string();
    assert_eq!(e, "invalid steps = 20000000: must be at most 2000000");
}

#[test]
fn rls_divergence_names_the_file_and_its_row() {
    // Constant inputs drive the reservoir to a fixed point: one direction of feature space,
    // so with forgetting 0.9 RLS's P grows without bound until it is caught.
    let t = 12_000;
    let d = Dataset {
        name: "still.csv".into(),
        input_names: vec!["tau".into()],
        target_names: vec!["grf".into()],
        inputs: vec![1.0; t],
        targets: (0..t).map(|i| (i as f64 * 0.3).sin()).collect(),
        terrain: None,
        joints: Vec::new(),
    };
    let mut cfg = TrainConfig::default();
    cfg.readout.rule = echoleg::esn::Rule::Rls {
        forgetting: 0.9,
        delta: 1e12,
    };
    let e = SoftSensor::train(&d, t, &cfg, &[]).unwrap_err().to_string();
    assert!(e.starts_with("still.csv: RLS diverged at sample "), "{e}");
    assert!(e.contains("(data row "), "{e}");
}

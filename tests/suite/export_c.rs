//! The C export, compiled with the system's C compiler and run on the shipped logs, agrees
//! with the core's per-sample prediction to 1e-4 in normalised units on every sample: at
//! the page's default network (with the terrain readout and direct inputs), at the paper's
//! real-robot size (15 units) and at 400 units.

use crate::common;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use echoleg::data::table::Table;
use echoleg::deploy::{self, c};
use echoleg::sensor::{Method, SoftSensor, model};

fn gunzip(name: &str) -> Vec<u8> {
    common::shipped(name)
}

/// The page's default session with `units` units, trained by `method`; its model as the
/// page exports it.
fn exported_model(units: usize, method: Method) -> SoftSensor {
    let s = common::page_session(units, method);
    model::load("model.json", &s.export_model().unwrap())
        .unwrap()
        .0
}

/// Writes the export into a fresh folder and builds its demo with warnings as errors.
fn build(export: &c::CExport, name: &str) -> PathBuf {
    build_with(export, name, &[])
}

/// [`build`] with `flags` beside the usual warnings.
fn build_with(export: &c::CExport, name: &str, flags: &[&str]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("echoleg-c-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for (file, text) in [
        ("echoleg_model.h", &export.header),
        ("echoleg_model.c", &export.source),
        ("echoleg_demo.c", &export.demo),
    ] {
        std::fs::write(dir.join(file), text).unwrap();
    }
    let exe = dir.join("echoleg_demo");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let out = Command::new(&cc)
        .args([
            "-std=c99",
            "-O2",
            "-Wall",
            "-Wextra",
            "-pedantic",
            "-Werror",
        ])
        .args(flags)
        .arg(dir.join("echoleg_model.c"))
        .arg(dir.join("echoleg_demo.c"))
        .arg("-o")
        .arg(&exe)
        .arg("-lm")
        .output()
        .unwrap_or_else(|e| {
            panic!("the C compiler '{cc}' did not run ({e}): make setup installs gcc")
        });
    assert!(
        out.status.success(),
        "{cc} failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    exe
}

/// The demo's stdout on `input`.
fn run(exe: &Path, input: &[u8]) -> (bool, String, String) {
    let mut child = Command::new(exe)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let input = input.to_vec();
    let writer = std::thread::spawn(move || {
        let _ = stdin.write_all(&input);
    });
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap();
    (
        out.status.success(),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

/// CSV text as its header and rows of numbers.
fn parse(csv: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = csv.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// The largest difference between the C outputs and the core's over every sample of every
/// shipped log, in normalised units (targets divided by their training scale).
fn worst_difference(sensor: &SoftSensor, exe: &Path) -> f64 {
    let nt = sensor.target_names.len();
    let mut worst = 0.0f64;
    for name in ["flat", "uphill", "downhill"] {
        let bytes = gunzip(name);
        let (ok, out, err) = run(exe, &bytes);
        assert!(ok, "{name}: {err}");
        let (header, rows) = parse(&out);
        let table = Table::parse(&format!("{name}.csv"), &bytes).unwrap();
        let core = deploy::predict(sensor, &table, 20.0).unwrap();
        let mut names = vec!["t".to_string()];
        names.extend(core.names.iter().cloned());
        assert_eq!(header, names, "{name}");
        assert_eq!(rows.len(), table.rows(), "{name}");
        let width = core.names.len();
        // The contact and flags columns are decisions: the C step's float inputs and
        // reservoir may fall on the other side of a threshold on a rare sample.
        let decisions = width - 1 - sensor.contact.iter().flatten().count();
        let mut flipped = 0;
        for (i, (row, want)) in rows.iter().zip(core.values.chunks_exact(width)).enumerate() {
            assert!((row[0] - core.time[i]).abs() < 1e-4, "{name} row {i}: t");
            for (k, (got, want)) in row[1..].iter().zip(want).enumerate() {
                if k >= decisions {
                    flipped += usize::from(got != want);
                    continue;
                }
                let scale = if k < nt {
                    sensor.target_norm.scale[k]
                } else {
                    1.0
                };
                worst = worst.max((got - want).abs() / scale);
            }
        }
        assert!(
            flipped * 2000 <= rows.len() * (width - decisions),
            "{name}: {flipped} contact or flag decisions differ from the core's"
        );
        // The warm-up flag is exact: the first washout samples and no others.
        let washout = sensor.config.reservoir.washout;
        for (i, row) in rows.iter().enumerate() {
            let warm = (*row.last().unwrap() as u8) & echoleg::deploy::FLAG_WARMUP != 0;
            assert_eq!(warm, i < washout, "{name} row {i}");
        }
    }
    worst
}

#[test]
fn the_default_model_in_c_agrees_with_the_core_on_every_sample() {
    // The page's default: leak rate and direct inputs chosen, a terrain readout.
    let sensor = exported_model(100, Method::Validated);
    assert!(sensor.terrain.is_some());
    let export = c::export(&sensor, "model.json", 20.0).unwrap();
    // No allocation and no libm in the model itself.
    for banned in ["malloc", "free(", "tanhf", "expf", "#include <math.h>"] {
        assert!(!export.source.contains(banned), "{banned}");
    }
    let exe = build(&export, "default");
    let worst = worst_difference(&sensor, &exe);
    println!(
        "N = 100: worst difference {worst:.2e}; {}",
        export.cost.summary()
    );
    assert!(worst < 1e-4, "{worst}");
}

#[test]
fn the_real_robot_size_and_a_large_reservoir_agree_too() {
    // The paper's real-robot network (15 units) and a large one, as the paper trains them.
    for units in [15, 400] {
        let sensor = exported_model(units, Method::AsGiven);
        let export = c::export(&sensor, "model.json", 20.0).unwrap();
        let exe = build(&export, &units.to_string());
        let worst = worst_difference(&sensor, &exe);
        println!(
            "N = {units}: worst difference {worst:.2e}; {}",
            export.cost.summary()
        );
        assert!(worst < 1e-4, "N = {units}: {worst}");
        // The cost grows with the stored weights: about N × N × 50 % + the inputs' 20 %.
        let expected = units * units / 2 + units * 8 / 5;
        let w = export.cost.reservoir_weights as f64;
        assert!(
            (0.8 * expected as f64..1.2 * expected as f64).contains(&w),
            "N = {units}: {w} weights, about {expected} expected"
        );
    }
}

#[test]
fn the_demo_names_a_missing_column_and_a_bad_cell() {
    let sensor = exported_model(15, Method::AsGiven);
    let exe = build(&c::export(&sensor, "model.json", 20.0).unwrap(), "errors");
    let (ok, _, err) = run(&exe, b"t,FL_hip2_tau\n0,1\n");
    assert!(!ok);
    assert!(err.contains("no column 'FL_knee_tau'"), "{err}");
    // The core names the same column, and the file.
    let t = Table::parse("short.csv", b"t,FL_hip2_tau\n0,1\n").unwrap();
    let e = deploy::predict(&sensor, &t, 20.0).unwrap_err().to_string();
    assert!(
        e.contains("short.csv") && e.contains("no model input column 'FL_knee_tau'"),
        "{e}"
    );
    // Row 3 of the file (the header is row 1): FL_hip2_tau reads "oops".
    let text = String::from_utf8(gunzip("flat")).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let col = lines[0]
        .split(',')
        .position(|c| c == "FL_hip2_tau")
        .unwrap();
    let mut cells: Vec<&str> = lines[2].split(',').collect();
    cells[col] = "oops";
    lines[2] = cells.join(",");
    let csv = lines.join("\n") + "\n";
    let table = Table::parse("flat.csv", csv.as_bytes());
    let (ok, _, err) = run(&exe, csv.as_bytes());
    assert!(!ok);
    assert!(
        err.contains("row 3") && err.contains("is not a number"),
        "{err}"
    );
    // The core refuses the same cell, naming its row too.
    assert!(table.is_err() || deploy::predict(&sensor, &table.unwrap(), 20.0).is_err());
}

#[test]
fn the_demo_refuses_a_log_at_another_rate_naming_both() {
    let sensor = exported_model(15, Method::AsGiven);
    let exe = build(&c::export(&sensor, "model.json", 20.0).unwrap(), "rates");
    let text = String::from_utf8(gunzip("flat")).unwrap();
    // The shipped log with its time column rewritten to `hz`.
    let at = |hz: f64| {
        let mut lines = text.lines();
        let header = lines.next().unwrap().to_string();
        let tc = header.split(',').position(|c| c == "t").unwrap();
        let rows = lines.take(40).enumerate().map(|(r, l)| {
            let mut cells: Vec<String> = l.split(',').map(String::from).collect();
            cells[tc] = format!("{}", r as f64 / hz);
            cells.join(",")
        });
        std::iter::once(header)
            .chain(rows)
            .collect::<Vec<_>>()
            .join("\n")
            + "\n"
    };
    // 100 Hz: the first step is five times short, refused at once (row 3 of the input).
    let (ok, out, err) = run(&exe, at(100.0).as_bytes());
    assert!(!ok, "{out}");
    assert!(
        err.contains("row 3") && err.contains("says 100 Hz") && err.contains("called at 20 Hz"),
        "{err}"
    );
    // 20.5 Hz: each step within a quarter, the median of the first eight 2.5 % off.
    let (ok, _, err) = run(&exe, at(20.5).as_bytes());
    assert!(
        !ok && err.contains("row 10") && err.contains("20.5 Hz"),
        "{err}"
    );
    // 20.1 Hz is within 1 %, as predict reads it too.
    let (ok, out, err) = run(&exe, at(20.1).as_bytes());
    assert!(ok, "{err}");
    assert_eq!(out.lines().count(), 41);
}

#[test]
fn predict_matches_the_batch_run_of_the_same_model() {
    // `predict` steps one sample at a time, as the robot and the C code do; the page
    // scores a whole run at once. They are the same model.
    let sensor = exported_model(100, Method::Validated);
    assert_predict_is_the_batch_run(
        &sensor,
        &Table::parse("uphill.csv", &gunzip("uphill")).unwrap(),
    );
}

/// `predict` over `table` (one sample at a time) equals the batch run of the same model, in
/// original units, to 1e-9; returns the prediction.
fn assert_predict_is_the_batch_run(sensor: &SoftSensor, table: &Table) -> deploy::Prediction {
    let p = deploy::predict(sensor, table, 20.0).unwrap();
    let d = table
        .dataset_named(&sensor.input_names, &sensor.target_names, None)
        .unwrap();
    let run = sensor.clone().run(&d, &[]).unwrap();
    let nt = sensor.target_names.len();
    let width = p.names.len();
    for (i, row) in p.values.chunks_exact(width).enumerate() {
        for (k, got) in row[..nt].iter().enumerate() {
            let batch = run.prediction[i * nt + k] * sensor.target_norm.scale[k]
                + sensor.target_norm.offset[k];
            assert!((got - batch).abs() < 1e-9, "row {i}, target {k}");
        }
    }
    p
}

/// The first `rows` data lines of a shipped log, with a `run` column of `run` in front.
fn run_lines(name: &str, rows: usize, run: &str) -> Vec<String> {
    let text = String::from_utf8(gunzip(name)).unwrap();
    let mut lines = text.lines();
    let header = format!("run,{}", lines.next().unwrap());
    std::iter::once(header)
        .chain(lines.take(rows).map(|l| format!("{run},{l}")))
        .collect()
}

#[test]
fn predict_and_the_c_demo_restart_at_each_run_of_a_log() {
    let sensor = exported_model(100, Method::Validated);
    let exe = build(&c::export(&sensor, "runs", 20.0).unwrap(), "runs");
    // Two runs by a run column, then the same two by a time that starts again.
    let first = run_lines("uphill", 600, "a");
    let second = run_lines("downhill", 500, "b");
    let by_column = [first.clone(), second[1..].to_vec()].concat().join("\n") + "\n";
    let strip = |l: &String| l.split_once(',').unwrap().1.to_string();
    let by_time = [
        first.iter().map(strip).collect::<Vec<_>>(),
        second[1..].iter().map(strip).collect(),
    ]
    .concat()
    .join("\n")
        + "\n";
    let alone = second.iter().map(strip).collect::<Vec<_>>().join("\n") + "\n";
    let alone = deploy::predict(
        &sensor,
        &Table::parse("b.csv", alone.as_bytes()).unwrap(),
        20.0,
    )
    .unwrap();
    let width = alone.names.len();
    for (what, csv) in [("run column", by_column), ("time going back", by_time)] {
        let table = Table::parse("runs.csv", csv.as_bytes()).unwrap();
        assert_eq!(table.runs().len(), 2, "{what}");
        let core = deploy::predict(&sensor, &table, 20.0).unwrap();
        // The second run from a zero state: as if it were a log of its own.
        assert_eq!(core.values[600 * width..], alone.values[..], "{what}");
        assert_eq!(core.time[600], 0.0, "{what}");
        let (ok, out, err) = run(&exe, csv.as_bytes());
        assert!(ok, "{what}: {err}");
        let (_, rows) = parse(&out);
        assert_eq!(rows.len(), 1100, "{what}");
        assert_eq!(rows[600][0], 0.0, "{what}: t restarts");
        let mut worst = 0.0f64;
        for (row, want) in rows.iter().zip(core.values.chunks_exact(width)) {
            for (k, (got, want)) in row[1..].iter().zip(want).enumerate() {
                let scale = sensor.target_norm.scale.get(k).copied().unwrap_or(1.0);
                worst = worst.max((got - want).abs() / scale);
            }
        }
        assert!(worst < 1e-4, "{what}: C and core differ by {worst}");
    }
}

#[test]
fn an_input_low_pass_is_in_the_model_file_the_live_step_and_the_c_code() {
    use echoleg::data::filter::InputFilter;
    let filter = InputFilter::default();
    let s = common::page_session_with(100, Method::Validated, |c| c.input_filter = Some(filter));
    let text = s.export_model().unwrap();
    assert!(
        text.contains("\"input_filter\""),
        "the model file records the filter"
    );
    let sensor = model::load("model.json", &text).unwrap().0;
    assert_eq!(sensor.config.input_filter, Some(filter));
    // One sample at a time (the live step) is the batch run of the filtered inputs.
    let table = Table::parse("uphill.csv", &gunzip("uphill")).unwrap();
    let p = assert_predict_is_the_batch_run(&sensor, &table);
    // Filtering changes what the reservoir reads: not the unfiltered model's estimates.
    let plain = exported_model(100, Method::Validated);
    let q = deploy::predict(&plain, &table, 20.0).unwrap();
    assert!(
        p.values
            .iter()
            .zip(&q.values)
            .any(|(a, b)| (a - b).abs() > 1e-3)
    );
    // The C code filters as the core does.
    let export = c::export(&sensor, "filtered", 20.0).unwrap();
    assert!(
        export
            .header
            .contains("#define ECHOLEG_INPUT_FILTER_SECTIONS 3")
    );
    let exe = build(&export, "filtered");
    let worst = worst_difference(&sensor, &exe);
    eprintln!(
        "input low-pass: largest difference {worst:.1e}; {:?}",
        export.cost
    );
    assert!(worst < 1e-4, "C and core differ by {worst}");
}

#[test]
fn the_demo_reads_a_real_log_as_the_core_does_comments_and_units_row_skipped() {
    let sensor = exported_model(15, Method::AsGiven);
    let exe = build(&c::export(&sensor, "model.json", 20.0).unwrap(), "real");
    let text = String::from_utf8(gunzip("uphill")).unwrap();
    let lines: Vec<&str> = text.lines().take(301).collect();
    let width = lines[0].split(',').count();
    let units = vec!["-"; width].join(",");
    // A BOM, a recorder's comments before the header, a units row, an operator's pause.
    let mut log = format!(
        "\u{feff}# recorded 2026-12-21\n# robot: sim\n{}\n{units}\n",
        lines[0]
    );
    for (i, l) in lines[1..].iter().enumerate() {
        if i == 150 {
            log += "# paused for 2 s\n";
        }
        log += l;
        log += "\n";
    }
    let table = Table::parse("real.csv", log.as_bytes()).unwrap();
    assert_eq!(table.rows(), 300);
    let core = deploy::predict(&sensor, &table, 20.0).unwrap();
    let (ok, out, err) = run(&exe, log.as_bytes());
    assert!(ok, "{err}");
    let (_, rows) = parse(&out);
    assert_eq!(rows.len(), 300);
    let nt = sensor.target_names.len();
    for (row, want) in rows.iter().zip(core.values.chunks_exact(core.names.len())) {
        for (k, (got, want)) in row[1..].iter().zip(want).enumerate().take(nt) {
            assert!(
                (got - want).abs() / sensor.target_norm.scale[k] < 1e-4,
                "{got} vs {want}"
            );
        }
    }
    // A bad cell after the comments is named by its line in the file, as the core names it.
    let col = lines[0]
        .split(',')
        .position(|c| c == sensor.input_names[0])
        .unwrap();
    let bad_line = log.lines().nth(200).unwrap().to_string();
    let mut cells: Vec<&str> = bad_line.split(',').collect();
    cells[col] = "oops";
    let bad = log.replacen(&bad_line, &cells.join(","), 1);
    let (ok, _, err) = run(&exe, bad.as_bytes());
    assert!(!ok && err.contains("row 201,"), "{err}");
    let core_err = Table::parse("real.csv", bad.as_bytes())
        .and_then(|t| deploy::predict(&sensor, &t, 20.0).map(|_| ()))
        .unwrap_err()
        .to_string();
    assert!(core_err.contains("row 201"), "{core_err}");
}

/// Column names an attacker would give a log, so that exported C would run them: every
/// trigraph (`??/` turns the `\"` after it into `\\"`, ending the literal), comment and
/// preprocessor openers, quotes and backslashes (a trailing one splices lines), line
/// breaks, controls and DEL, a bidi override (U+202E), printf conversions, a spreadsheet
/// formula, a comma, non-ASCII text, and 64 KiB of question marks.
fn hostile_names() -> Vec<String> {
    let mut names: Vec<String> = [
        r#"FL_knee_tau??/"}; __attribute__((constructor)) static void pwn(void) { puts("pwned"); } //"#,
        "a??=b", "a??(b", "a??/b", "a??)b", "a??'b", "a??<b", "a??!b", "a??>b", "a??-b",
        "x */ int evil; /* y", "// rest of line", "\"quoted\"", r"back\slash\",
        "#define echoleg_step evil", "line\nbreak", "cr\r\nlf", "tab\there", "\u{7f}del\u{1}ctl",
        "bidi \u{202e}lave\u{202c} name", "%s%n%x", "=HYPERLINK(\"http://x\",\"y\")", "a,b",
        "漢字 N·m 🦿", "x?", r"\?", "\\\nspliced", "'single'", "??",
    ]
    .map(String::from)
    .to_vec();
    names.push("?".repeat(64 * 1024));
    names
}

/// A log whose input columns are `inputs` and whose two force targets are `targets`
/// (quoted as a CSV writer quotes them): `rows` samples of a gait-like drive.
fn log_with(inputs: &[String], targets: &[String; 2], rows: usize) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["t".to_string()];
    header.extend(inputs.iter().cloned());
    header.extend(targets.iter().cloned());
    w.write_record(&header).unwrap();
    for i in 0..rows {
        let t = i as f64 * 0.05;
        let mut row = vec![format!("{t:.2}")];
        let drive: Vec<f64> = (0..inputs.len())
            .map(|k| (t * (2.0 + 0.1 * k as f64) + k as f64).sin())
            .collect();
        row.extend(drive.iter().map(|v| format!("{v:.6}")));
        let (a, b) = (drive[0] + 0.5 * drive[1], drive[2] - 0.3 * drive[3]);
        row.extend([a, b].map(|v| format!("{:.6}", 10.0 * v.max(0.0))));
        w.write_record(&row).unwrap();
    }
    w.into_inner().unwrap()
}

/// The model file of a small network trained on `log` with `inputs` and `targets`, as the
/// page saves it.
fn model_of_log(log: &[u8], inputs: &[String], targets: &[String; 2]) -> String {
    use echoleg::app::session::Session;
    use echoleg::data::mapping::ColumnMapping;
    let mut s = Session::new();
    s.load("hostile.csv", log).unwrap();
    s.set_mapping(ColumnMapping {
        inputs: inputs.to_vec(),
        targets: targets.to_vec(),
        terrain: None,
    })
    .unwrap();
    let (config, options) = s.config();
    let (mut config, mut options) = (config.clone(), options.clone());
    config.reservoir.units = 12;
    config.reservoir.washout = 20;
    options.method = Method::AsGiven;
    s.set_config(config, options).unwrap();
    s.train(&mut |_| true).unwrap();
    s.export_model().unwrap()
}

/// The compilers and modes a controller may build the export with.
const MODES: [(&str, &[&str]); 5] = [
    ("cc", &["-std=c89", "-trigraphs"]),
    ("cc", &["-std=c99"]),
    ("cc", &["-std=c11"]),
    ("cc", &["-std=gnu11"]),
    ("c++", &["-x", "c++"]),
];

/// A test program, not part of the export: every name of the tables, each followed by a
/// NUL, so that the test sees the bytes the controller sees.
const NAMES_C: &str = r#"#include <stdio.h>
#include "echoleg_model.h"
int main(void) {
  int i;
  for (i = 0; i < ECHOLEG_N_IN; i++) { fputs(echoleg_input_names[i], stdout); putchar(0); }
  for (i = 0; i < ECHOLEG_N_OUT; i++) { fputs(echoleg_output_names[i], stdout); putchar(0); }
  fputs(echoleg_model_name, stdout);
  putchar(0);
  return 0;
}
"#;

/// Compiles `dir`'s export and the names program in `mode`: (demo, names program, the
/// symbols of the three objects as `nm -P` lists them, name and type).
fn compile_mode(dir: &Path, (compiler, flags): (&str, &[&str])) -> (PathBuf, PathBuf, Vec<String>) {
    std::fs::write(dir.join("names.c"), NAMES_C).unwrap();
    let tag = flags.join("").replace(['-', '='], "");
    let mut symbols = Vec::new();
    let mut objects = Vec::new();
    for file in ["echoleg_model", "echoleg_demo", "names"] {
        let obj = dir.join(format!("{file}-{tag}.o"));
        let out = Command::new(compiler)
            .args(flags)
            // Names past C89's 509 bytes exceed the least a compiler must support, which
            // GCC and Clang do not enforce; everything else -pedantic says is an error.
            .args([
                "-O1",
                "-Wall",
                "-Wextra",
                "-pedantic",
                "-Werror",
                "-Wno-overlength-strings",
            ])
            .arg("-c")
            .arg(dir.join(format!("{file}.c")))
            .arg("-o")
            .arg(&obj)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{compiler} {flags:?} {file}.c:\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let nm = Command::new("nm").arg("-P").arg(&obj).output().unwrap();
        assert!(nm.status.success());
        for line in String::from_utf8(nm.stdout).unwrap().lines() {
            let mut parts = line.split_whitespace();
            let (name, kind) = (parts.next().unwrap(), parts.next().unwrap());
            symbols.push(format!("{file}: {kind} {name}"));
        }
        objects.push(obj);
    }
    let link = |exe: &Path, objs: &[&PathBuf]| {
        let out = Command::new(compiler)
            .args(objs.iter().map(|p| p.as_os_str()))
            .arg("-o")
            .arg(exe)
            .arg("-lm")
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    };
    let demo = dir.join(format!("demo-{tag}"));
    let names = dir.join(format!("names-{tag}"));
    link(&demo, &[&objects[0], &objects[1]]);
    link(&names, &[&objects[0], &objects[2]]);
    symbols.sort();
    (demo, names, symbols)
}

/// A fresh folder for one test's files.
fn fresh_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("echoleg-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes `model` as `file` in `dir` and exports it with `echoleg export-c` into `dir/c`.
fn export_with_cli(dir: &Path, file: &str, model: &str) -> PathBuf {
    let path = dir.join(file);
    std::fs::write(&path, model).unwrap();
    let out = dir.join("c");
    let (ok, _, err) = common::echoleg(&[
        "export-c",
        "--model",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    out
}

#[test]
fn hostile_column_names_stay_data_in_the_c_export_under_every_c_mode() {
    let mut names = hostile_names();
    // Two of them name the targets, so that they reach the output table and the demo's
    // header too.
    let targets: [String; 2] = [names.remove(21), names.remove(15)];
    assert_eq!(targets[1], "line\nbreak");
    let log = log_with(&names, &targets, 300);
    let dir = fresh_dir("c-hostile");
    // The same network and data with plain names: the symbols every build must have.
    let plain: Vec<String> = (0..names.len()).map(|i| format!("in{i}")).collect();
    let plain_targets = ["FL_grf".to_string(), "FR_grf".to_string()];
    let plain_log = log_with(&plain, &plain_targets, 300);
    let reference = export_with_cli(
        &fresh_dir("c-plain"),
        "plain.json",
        &model_of_log(&plain_log, &plain, &plain_targets),
    );
    // The model file's own name is hostile too: it is written into the C as well.
    let file = "model??=\" #x \u{202e}.json";
    let c = export_with_cli(&dir, file, &model_of_log(&log, &names, &targets));
    let table = Table::parse("hostile.csv", &log).unwrap();
    let sensor = model::load(file, &std::fs::read_to_string(dir.join(file)).unwrap())
        .unwrap()
        .0;
    assert_eq!(sensor.input_names, names, "the core reads every name whole");
    assert_eq!(sensor.target_names, targets);
    let core = deploy::predict(&sensor, &table, 20.0).unwrap();
    let core_csv = core.to_csv();
    // The outputs: the targets, each one's contact, the flags.
    let outputs = deploy::output_names(&sensor);
    assert_eq!(outputs.len(), 5);
    assert_eq!(outputs[2], format!("{}_contact", targets[0]));
    let header = format!(
        "t,{}\n",
        outputs
            .iter()
            .map(|n| deploy::csv_field(n))
            .collect::<Vec<_>>()
            .join(",")
    );
    assert!(core_csv.starts_with(&header), "{}", &core_csv[..200]);
    let mut expected_names = Vec::new();
    for n in names.iter().chain(&outputs) {
        expected_names.extend_from_slice(n.as_bytes());
        expected_names.push(0);
    }
    expected_names.extend_from_slice(file.as_bytes());
    expected_names.push(0);
    let mut listed = String::from("kind,name\n");
    for n in &names {
        listed += &format!("input,{}\n", deploy::csv_field(n));
    }
    for n in &outputs {
        listed += &format!("output,{}\n", deploy::csv_field(n));
    }
    for mode in MODES {
        let (_, _, want) = compile_mode(&reference, mode);
        let (demo, names_exe, got) = compile_mode(&c, mode);
        assert_eq!(
            got, want,
            "{mode:?}: the objects hold other symbols than echoleg's"
        );
        let out = Command::new(&names_exe).output().unwrap();
        assert!(
            out.stdout == expected_names,
            "{mode:?}: the C tables do not hold the names byte for byte"
        );
        // The demo maps the log's hostile columns by name and writes what predict writes.
        let (ok, out, err) = run(&demo, &log);
        assert!(ok, "{mode:?}: {err}");
        let body = out.strip_prefix(&header).unwrap_or_else(|| {
            panic!(
                "{mode:?}: the demo's header is not predict's: {:?}",
                &out[..100]
            )
        });
        let rows: Vec<&str> = body.lines().collect();
        assert_eq!(rows.len(), table.rows(), "{mode:?}");
        let width = core.names.len();
        for (row, want) in rows.iter().zip(core.values.chunks_exact(width)) {
            let cells: Vec<f64> = row.split(',').skip(1).map(|v| v.parse().unwrap()).collect();
            for (k, (got, want)) in cells.iter().zip(want).take(targets.len()).enumerate() {
                let scale = sensor.target_norm.scale[k];
                assert!(
                    (got - want).abs() / scale < 1e-4,
                    "{mode:?}: {got} vs {want}"
                );
            }
        }
        // `--names` lists them as CSV, each as echoleg writes a CSV field.
        let out = Command::new(&demo).arg("--names").output().unwrap();
        assert_eq!(String::from_utf8(out.stdout).unwrap(), listed, "{mode:?}");
    }
    // A CSV reader gives predict's names back whole; a formula-like name keeps the ' that
    // makes a spreadsheet show it as text.
    let mut r = csv::Reader::from_reader(core_csv.as_bytes());
    let read: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(
        read,
        [
            "t".to_string(),
            format!("'{}", targets[0]),
            targets[1].clone(),
            format!("'{}_contact", targets[0]),
            format!("{}_contact", targets[1]),
            "flags".to_string()
        ]
    );
}

#[test]
fn a_name_the_c_cannot_carry_is_refused_naming_the_column() {
    let sensor = exported_model(15, Method::AsGiven);
    let mut bad = sensor.clone();
    bad.input_names[2] = "FR\0_knee_tau".into();
    let e = c::export(&bad, "shared.json", 20.0)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("shared.json") && e.contains("input 3") && e.contains("NUL"),
        "{e}"
    );
    let mut bad = sensor.clone();
    bad.readout.weights[1] = f64::NAN;
    let e = c::export(&bad, "shared.json", 20.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("readout weight 2 is NaN"), "{e}");
}

/// Whether `probe`, a C file that includes `header` as echoleg_model.h, compiles (C99,
/// warnings as errors); the compiler's message when not.
fn compiles(name: &str, header: &str, probe: &str) -> Result<(), String> {
    let dir = fresh_dir(name);
    std::fs::write(dir.join("echoleg_model.h"), header).unwrap();
    std::fs::write(dir.join("probe.c"), probe).unwrap();
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let out = Command::new(cc)
        .args(["-std=c99", "-Wall", "-Werror", "-c"])
        .arg(dir.join("probe.c"))
        .arg("-o")
        .arg(dir.join("probe.o"))
        .output()
        .unwrap();
    if out.status.success() {
        Ok(())
    } else {
        Err(String::from_utf8_lossy(&out.stderr).into_owned())
    }
}

#[test]
fn the_sample_rate_macros_work_in_preprocessor_conditions() {
    let sensor = exported_model(15, Method::AsGiven);
    for (rate, hz, mhz) in [(20.0, "20", 20_000), (62.5, "6.25e1", 62_500)] {
        let export = c::export(&sensor, "model.json", rate).unwrap();
        assert!(
            export
                .header
                .contains(&format!("#define ECHOLEG_SAMPLE_RATE_HZ {hz}\n"))
        );
        // A controller choosing its timer by the model's rate, as firmware does.
        let probe = format!(
            "#include \"echoleg_model.h\"\n#if ECHOLEG_SAMPLE_RATE_MHZ != {mhz}\n#error wrong rate\n#endif\nint period_us = (int)(1e6 / ECHOLEG_SAMPLE_RATE_HZ);\n"
        );
        compiles(&format!("c-rate-{mhz}"), &export.header, &probe).unwrap();
    }
    // An integral rate is an integer in Hz too, so `#if ECHOLEG_SAMPLE_RATE_HZ == 20` works.
    let header = c::export(&sensor, "model.json", 20.0).unwrap().header;
    let probe = "#include \"echoleg_model.h\"\n#if ECHOLEG_SAMPLE_RATE_HZ != 20\n#error wrong rate\n#endif\nint x;\n";
    compiles("c-rate-hz", &header, probe).unwrap();
}

/// The same walk logged at `rate` Hz (each sample the mean of its 2 ms physics steps).
fn walk_at(rate: f64) -> String {
    use echoleg::sim::{SimParams, Simulator, to_csv};
    let p = SimParams {
        sample_period: 1.0 / rate,
        seed: 5,
        ..Default::default()
    };
    to_csv(&Simulator::new(p).unwrap().run(30.0).unwrap(), "flat")
}

#[test]
fn a_500_hz_loop_gives_what_predict_gives_at_20_hz_a_block_later_and_holds_it() {
    // The simulator's 20 Hz samples are the means of its 500 Hz steps, as the loop's blocks
    // are: the exported loop run on the 500 Hz log steps the model on the 20 Hz log's rows.
    let (slow, fast) = (walk_at(20.0), walk_at(500.0));
    let sensor = exported_model(100, Method::Validated);
    let options = c::COptions {
        sample_rate: 20.0,
        loop_rate: Some(500.0),
        float_only: false,
    };
    let export = c::export_with(&sensor, "model.json", &options).unwrap();
    assert!(export.header.contains("#define ECHOLEG_DECIMATION 25"));
    let exe = build(&export, "loop500");
    let (ok, out, err) = run(&exe, fast.as_bytes());
    assert!(ok, "{err}");
    let (_, rows) = parse(&out);
    let table = Table::parse("slow.csv", slow.as_bytes()).unwrap();
    let core = deploy::predict(&sensor, &table, 20.0).unwrap();
    let (width, nt) = (core.names.len(), sensor.target_names.len());
    let blocks = core.values.len() / width;
    assert_eq!(rows.len(), 25 * blocks, "every 500 Hz row has its outputs");
    // Block j's estimate is out at its last loop sample, 25 j + 24, and held until the next
    // block's: before the first, the outputs read 0 and the warm-up flag.
    let mut worst = 0.0f64;
    for (i, row) in rows.iter().enumerate() {
        let out = &row[1..];
        if i < 24 {
            assert!(out[..nt].iter().all(|v| *v == 0.0), "row {i}");
            assert_eq!(*out.last().unwrap() as u8, echoleg::deploy::FLAG_WARMUP);
            continue;
        }
        let j = (i + 1) / 25 - 1;
        let want = &core.values[j * width..(j + 1) * width];
        for k in 0..nt {
            worst = worst.max((out[k] - want[k]).abs() / sensor.target_norm.scale[k]);
        }
    }
    println!("500 Hz loop against predict at 20 Hz: worst difference {worst:.2e} (normalised)");
    assert!(worst < 1e-3, "{worst}");
    // End to end: the held estimate against the force measured at 500 Hz lags by the
    // block's half (12 samples), its hold (12 on average) and the model's own delay.
    let measured = Table::parse("fast.csv", fast.as_bytes()).unwrap();
    let lag_ms = |k: usize| {
        let column = measured.column(&sensor.target_names[k], "target").unwrap();
        let force = measured.matrix(&[column]).unwrap();
        let estimate: Vec<f64> = rows.iter().map(|r| r[1 + k]).collect();
        let from = 25 * sensor.config.reservoir.washout;
        let r_at = |lag: usize| {
            echoleg::data::metrics::pearson_r(
                &estimate[from + lag..],
                &force[from..force.len() - lag],
            )
        };
        let best = (0..100)
            .max_by(|&a, &b| r_at(a).total_cmp(&r_at(b)))
            .unwrap();
        best as f64 * 2.0
    };
    for k in 0..nt {
        let ms = lag_ms(k);
        println!(
            "{}: the loop's estimate lags the 500 Hz force by {ms} ms",
            sensor.target_names[k]
        );
        // At least the block's half and its mean hold (48 ms), well under a stride.
        assert!(
            (40.0..=120.0).contains(&ms),
            "{}: {ms} ms",
            sensor.target_names[k]
        );
    }
}

/// `text` without its C comments.
fn code_of(text: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(at) = rest.find("/*") {
        out.push_str(&rest[..at]);
        rest = rest[at..]
            .find("*/")
            .map_or("", |end| &rest[at + end + 2..]);
    }
    out + rest
}

#[test]
fn a_float_only_export_has_no_double_compiles_with_double_promotion_an_error_and_agrees() {
    let sensor = exported_model(100, Method::Validated);
    let options = c::COptions {
        float_only: true,
        ..c::COptions::at(20.0)
    };
    let export = c::export_with(&sensor, "model.json", &options).unwrap();
    for (name, text) in [("header", &export.header), ("source", &export.source)] {
        let code = code_of(text);
        assert!(!code.contains("double"), "{name} holds a double");
    }
    // A float promoted to double anywhere is an error, in the model and its demo.
    let exe = build_with(
        &export,
        "float-only",
        &["-Wdouble-promotion", "-Wfloat-conversion"],
    );
    // Against the core's double sums, on every sample of the shipped logs.
    let worst = worst_difference(&sensor, &exe);
    println!(
        "float-only: worst difference {worst:.2e} (normalised); {}",
        export.cost.summary()
    );
    assert!(worst < 1e-4, "{worst}");
}

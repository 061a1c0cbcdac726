//! The command line against hostile files and arguments: refused by name and limit before
//! the file is read, warnings printed and carried by `--json`, no panic on a closed pipe.

use crate::common;

use crate::common::echoleg;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// A fresh folder under the target directory for this test's files.
fn dir(test: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(test);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn p(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// The first `rows` rows of a shipped log (and its header), written to `<dir>/<name>.csv`.
fn shipped_head(dir: &Path, name: &str, rows: usize) -> PathBuf {
    let text = String::from_utf8(common::shipped(name)).unwrap();
    let head: Vec<&str> = text.lines().take(rows + 1).collect();
    let path = dir.join(format!("{name}.csv"));
    std::fs::write(&path, head.join("\n") + "\n").unwrap();
    path
}

const MAP: [&str; 4] = ["--inputs", "*_knee_tau", "--targets", "*_grf"];

#[test]
fn a_2_gb_file_is_refused_by_its_size_before_it_is_read() {
    let d = dir("sparse");
    let big = d.join("big.csv");
    let f = std::fs::File::create(&big).unwrap();
    f.set_len(2 << 30).unwrap(); // sparse: no disk, no time
    let (ok, _, err) = echoleg(&[&["evaluate", "--train", p(&big)][..], &MAP].concat());
    assert!(!ok);
    assert_eq!(
        err.trim(),
        format!(
            "echoleg: {}: is larger than the 256 MB a log may have (2147483648 bytes)",
            big.display()
        )
    );
}

#[test]
fn a_log_of_one_row_is_refused_naming_the_file() {
    let d = dir("one_row");
    let one = d.join("one_row.csv");
    std::fs::write(&one, "t,FL_knee_tau,FL_grf\n0,0.5,10\n").unwrap();
    for method in ["validated", "as-given"] {
        let args = ["evaluate", "--train", p(&one), "--method", method];
        let (ok, _, err) = echoleg(&[&args[..], &MAP].concat());
        assert!(!ok, "{method}");
        assert!(err.contains("one_row.csv"), "{method}: {err}");
    }
}

#[test]
fn a_gzip_bomb_is_refused_by_what_it_unpacks_to() {
    let d = dir("bomb");
    let gz = d.join("flat.csv.gz");
    let mut enc = flate2::write::GzEncoder::new(
        std::fs::File::create(&gz).unwrap(),
        flate2::Compression::fast(),
    );
    let zeros = vec![b'0'; 1 << 20];
    for _ in 0..257 {
        enc.write_all(&zeros).unwrap();
    }
    enc.finish().unwrap();
    assert!(std::fs::metadata(&gz).unwrap().len() < 2 << 20);
    let (ok, _, err) = echoleg(&["reproduce", "--seeds", "1", "--data", p(&d)]);
    assert!(!ok);
    assert_eq!(
        err.trim(),
        format!(
            "echoleg: {}: is larger than the 256 MB a log may have (268435457 bytes)",
            gz.display()
        )
    );
}

#[test]
fn warnings_are_printed_and_carried_by_json() {
    let d = dir("warn");
    let log = d.join("walk.csv");
    std::fs::write(&log, common::log(1500, 0.0)).unwrap();
    let args = [
        &["evaluate", "--train", p(&log), "--test", p(&log)][..],
        &MAP,
    ]
    .concat();
    let (ok, _, err) = echoleg(&args);
    assert!(ok, "{err}");
    assert!(
        err.contains("echoleg: warning: ") && err.contains("is also the training log"),
        "{err}"
    );
    let (ok, out, _) = echoleg(&[&args[..], &["--json"]].concat());
    assert!(ok);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["warnings"].as_array().unwrap().len(), 1);
    assert_eq!(v["results"][1]["warnings"], v["warnings"]);
    // --split 1 and no test logs: nothing to score is an error, not an empty table.
    let (ok, out, err) =
        echoleg(&[&["evaluate", "--train", p(&log), "--split", "1"][..], &MAP].concat());
    assert!(!ok && out.is_empty(), "{out}");
    assert!(err.contains("nothing to score"), "{err}");
}

#[test]
fn every_score_has_its_baselines_beside_it() {
    let d = dir("baselines");
    let (train, test) = (d.join("walk.csv"), d.join("other.csv"));
    std::fs::write(&train, common::log(1500, 0.0)).unwrap();
    std::fs::write(&test, common::log(600, 0.4)).unwrap();
    let args = [
        &["evaluate", "--train", p(&train), "--test", p(&test)][..],
        &MAP,
    ]
    .concat();
    let (ok, out, err) = echoleg(&[&args[..], &["--json"]].concat());
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let results = v["results"].as_array().unwrap();
    assert_eq!(results.len(), 2, "the held-out tail and the test log");
    for r in results {
        // Each target's errors in its own units beside the normalised ones.
        for target in r["targets"].as_array().unwrap() {
            let (rmse, p95, peak) = (
                target["rmse"].as_f64().unwrap(),
                target["p95_abs_error"].as_f64().unwrap(),
                target["peak_abs_error"].as_f64().unwrap(),
            );
            assert!(0.0 < rmse && rmse <= peak && p95 <= peak, "{target}");
        }
        let b = &r["baselines"];
        let lags = b["fir"]["lags"].as_u64().unwrap();
        assert!([2, 5, 10, 20].contains(&lags), "{b}");
        assert_eq!(b["linear"]["lags"], 1);
        // The log has each leg's knee torque: the static knee model applies.
        assert_eq!(b["static_knee"]["lags"], 1);
        for name in ["fir", "linear", "static_knee"] {
            let targets = b[name]["targets"].as_array().unwrap();
            assert_eq!(targets.len(), 2, "{name}");
            assert!(b[name]["nmse"].as_f64().unwrap().is_finite(), "{name}");
        }
    }
    let (ok, table, _) = echoleg(&args);
    assert!(ok);
    assert_eq!(
        table.matches(" p95 ").count(),
        4,
        "both targets of both results:\n{table}"
    );
    for line in [
        "baseline fir (",
        "baseline linear ",
        "baseline static_knee ",
    ] {
        assert_eq!(table.matches(line).count(), 2, "{line} in\n{table}");
    }
    // The log has no joint angles: no physics baseline, rather than one made up.
    assert!(!table.contains("physics"), "{table}");
}

#[test]
fn a_log_with_joint_angles_gets_the_physics_baselines_with_lengths_fitted_or_given() {
    let d = dir("physics");
    let log = shipped_head(&d, "flat", 3000);
    let args = [
        &["evaluate", "--train", p(&log)][..],
        &["--inputs", "*_hip2_tau,*_knee_tau", "--targets", "*_grf"],
    ]
    .concat();
    let json = |extra: &[&str]| -> serde_json::Value {
        let (ok, out, err) = echoleg(&[&args[..], extra, &["--json"]].concat());
        assert!(ok, "{err}");
        serde_json::from_str(&out).unwrap()
    };
    let v = json(&[]);
    let b = &v["results"][0]["baselines"];
    for name in ["physics", "physics_gated"] {
        assert_eq!(b[name]["targets"].as_array().unwrap().len(), 4, "{name}");
        let r = b[name]["pearson_r"].as_f64().unwrap();
        // Statics follow the force without learning but two lengths; the ESN does better.
        assert!(r > 0.85, "{name}: R {r}");
        assert!(v["results"][0]["pearson_r"].as_f64().unwrap() > r, "{name}");
    }
    let st = &b["physics"]["statics"];
    assert_eq!(st["fitted"], true, "{st}");
    let thigh = st["geometry"]["thigh"].as_f64().unwrap();
    assert!((0.01..1.0).contains(&thigh), "{st}");
    // The gate holds swing at 0, which the ungated statics read as force.
    assert!(
        b["physics_gated"]["nmse"].as_f64().unwrap() < b["physics"]["nmse"].as_f64().unwrap(),
        "{b}"
    );
    let given = json(&["--leg-lengths", "0.09,0.102"]);
    let st = &given["results"][0]["baselines"]["physics"]["statics"];
    assert_eq!(st["fitted"], false, "{st}");
    assert_eq!(st["geometry"]["shank"], 0.102, "{st}");
    let (ok, table, _) = echoleg(&[&args[..], &["--leg-lengths", "0.09,0.102"]].concat());
    assert!(
        ok && table.contains("baseline physics (0.090+0.102 m, given)"),
        "{table}"
    );
    for bad in ["0.09", "0.09,-1", "a,b", "0.09,1e9"] {
        let (ok, _, err) = echoleg(&[&args[..], &["--leg-lengths", bad]].concat());
        assert!(
            !ok && err.contains("--leg-lengths") && err.contains(bad),
            "{bad}: {err}"
        );
    }
}

#[test]
fn a_ridge_beta_for_an_rls_readout_is_refused_not_ignored() {
    let d = dir("beta");
    let log = d.join("walk.csv");
    std::fs::write(&log, common::log(1500, 0.0)).unwrap();
    let base = [&["evaluate", "--train", p(&log)][..], &MAP].concat();
    let (ok, out, err) = echoleg(&[&base[..], &["--ridge", "0.01"]].concat());
    assert!(!ok && out.is_empty(), "{out}");
    assert_eq!(
        err.trim(),
        "echoleg: invalid --ridge = 0.01: is the ridge readout's β, and the readout is RLS \
         (add --readout ridge)"
    );
    let (ok, _, err) = echoleg(&[&base[..], &["--ridge", "0.01", "--readout", "ridge"]].concat());
    assert!(ok, "{err}");
}

#[test]
fn arguments_beyond_the_limits_are_refused_not_aborted() {
    let (ok, _, err) = echoleg(&["bench", "--steps", "20000000"]);
    assert!(!ok);
    assert_eq!(
        err.trim(),
        "echoleg: invalid steps = 20000000: must be at most 2000000"
    );
    let out = dir("sim").join("day.csv");
    let (ok, _, err) = echoleg(&["simulate", "--seconds", "86400", "--out", p(&out)]);
    assert!(!ok);
    assert!(
        err.starts_with("echoleg: invalid seconds = 86400: must be in (0, 36000]"),
        "{err}"
    );
    assert!(!out.exists());
}

#[test]
fn a_closed_pipe_ends_the_output_quietly() {
    let d = dir("pipe");
    let log = d.join("walk.csv");
    std::fs::write(&log, common::log(1500, 0.0)).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_echoleg"))
        .args([&["evaluate", "--train", p(&log)][..], &MAP].concat())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // as `| head -0` would
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert!(out.status.success(), "{:?}: {err}", out.status);
}

#[test]
fn evaluate_chooses_the_leak_rate_unless_told_to_train_as_given() {
    let d = dir("method");
    let log = d.join("walk.csv");
    std::fs::write(&log, common::log(1500, 0.0)).unwrap();
    let args = [&["evaluate", "--train", p(&log), "--json"][..], &MAP].concat();
    let (ok, out, err) = echoleg(&args);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let c = &v["choice"];
    assert_eq!(c["candidates"].as_array().unwrap().len(), 6, "{c}");
    let plain: Vec<&str> = args.iter().copied().filter(|a| *a != "--json").collect();
    let (ok, table, _) = echoleg(&plain);
    assert!(ok);
    assert_eq!(table.matches("chosen leak ").count(), 1, "{table}");
    // The FIR baseline on the same validation rows, beside the candidates.
    assert!(c["fir_nmse"].as_f64().unwrap() > 0.0, "{c}");
    assert!(table.contains("baseline fir"), "{table}");
    let (ok, out, err) = echoleg(&[&args[..], &["--method", "as-given"]].concat());
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v["choice"].is_null(), "{v}");
}

#[test]
fn tune_prints_its_contract_and_evaluate_tune_trains_the_best() {
    let d = dir("tune");
    let (log, other) = (d.join("walk.csv"), d.join("other.csv"));
    std::fs::write(&log, common::log(1500, 0.0)).unwrap();
    std::fs::write(&other, common::log(800, 1.0)).unwrap();
    let grid = "spectral_radius=0.5|1,leak_rate=0.3|1,units=30,seeds=2";
    let args = [
        &[
            "tune",
            "--train",
            p(&log),
            "--test",
            p(&other),
            "--grid",
            grid,
            "--json",
        ][..],
        &MAP,
    ]
    .concat();
    let (ok, out, err) = echoleg(&args);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for key in ["spectral_radius", "leak_rate", "units", "seed"] {
        assert!(v["best"][key].is_number(), "best.{key}: {v}");
    }
    let trials = v["trials"].as_array().unwrap();
    assert_eq!(trials.len(), 8);
    let least = trials
        .iter()
        .map(|t| t["validation_nmse"].as_f64().unwrap())
        .fold(f64::INFINITY, f64::min);
    assert_eq!(v["validation_nmse"].as_f64().unwrap(), least);
    assert!(v["elapsed_ms"].as_f64().unwrap() > 0.0);
    // The FIR baseline on the same validation rows, and beside each test log's scores.
    let fir = v["fir_validation_nmse"].as_f64().unwrap();
    assert!(fir.is_finite() && fir > 0.0, "{v}");
    for t in v["tests"].as_array().unwrap() {
        assert!(t["fir_nmse"].as_f64().unwrap() > 0.0, "{t}");
        // The physics baselines' keys are there, null: this log has no joint angles.
        assert!(
            t["physics_nmse"].is_null() && t.get("physics_gated_nmse").is_some(),
            "{t}"
        );
    }
    // The same search, the same best: the trials run on several threads, in any order.
    let (_, again, _) = echoleg(&args);
    let w: serde_json::Value = serde_json::from_str(&again).unwrap();
    assert_eq!((&w["best"], &w["trials"]), (&v["best"], &v["trials"]));
    // The test logs chose nothing: the best is the same without them.
    let no_tests: Vec<&str> = args
        .iter()
        .copied()
        .filter(|a| *a != "--test" && *a != p(&other))
        .collect();
    let (ok, out, err) = echoleg(&no_tests);
    assert!(ok, "{err}");
    let u: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(u["best"], v["best"]);
    let eval = [
        &[
            "evaluate",
            "--train",
            p(&log),
            "--tune",
            "--grid",
            grid,
            "--json",
        ][..],
        &MAP,
    ]
    .concat();
    let (ok, out, err) = echoleg(&eval);
    assert!(ok, "{err}");
    let e: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(e["tuned"], v["best"], "{e}");
    assert!(e["results"].is_array() && e["choice"].is_null());
    let (ok, _, err) = echoleg(&[&args[..3], &["--grid", "rho=1"], &MAP].concat());
    assert!(!ok && err.contains("grid"), "{err}");
}

#[test]
fn reproduce_json_keeps_its_keys_and_adds_every_fault_kind() {
    // The contract, not the figures (make reproduce checks those): the shipped logs cut to
    // 150 s flat and 50 s of each slope, which is long enough for every part of the report.
    let d = dir("reproduce_short");
    for (name, rows) in [("flat", 3000), ("uphill", 1000), ("downhill", 1000)] {
        shipped_head(&d, name, rows);
    }
    let (ok, out, err) = echoleg(&["reproduce", "--seeds", "1", "--data", p(&d), "--json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for key in ["table2", "terrain", "inputs", "baselines", "fault_kinds"] {
        assert!(v[key].is_array(), "{key}");
    }
    assert_eq!(v["default_fault_kind"], "zero");
    let kinds: Vec<&str> = v["by_fault_kind"]
        .as_array()
        .unwrap()
        .iter()
        .map(|k| k["kind"].as_str().unwrap())
        .collect();
    assert_eq!(kinds, ["zero", "minimum", "frozen", "noisy", "missing"]);
    // echoleg's default method, under the default kind.
    assert_eq!(v["validated"]["method"], "validated");
    assert_eq!(v["validated"]["faults"]["kind"], "zero");
    assert_eq!(
        v["validated"]["faults"]["table2"].as_array().unwrap().len(),
        4
    );
    assert_eq!(
        v["validated"]["chosen_with_faults"]
            .as_array()
            .unwrap()
            .len(),
        1
    );
    // The terrain cases of the baselines that can classify (no static knee: no leg).
    let cases: Vec<(&str, &str)> = v["baselines_terrain"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| (b["name"].as_str().unwrap(), b["case"].as_str().unwrap()))
        .collect();
    for case in ["no_faults", "test_faults", "trained_with_faults"] {
        assert!(cases.contains(&("fir", case)), "{cases:?}");
        assert!(!cases.contains(&("static_knee", case)), "{cases:?}");
    }
    // The first terrain variant is the paper's readout: it gives the fault-trained result.
    let variants = v["terrain_variants"].as_array().unwrap();
    let names: Vec<&str> = variants
        .iter()
        .map(|x| x["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "paper",
            "ridge",
            "one_hot",
            "class_balanced",
            "direct_inputs",
            "majority_vote",
            "fault_weighted",
            "ridge_validated",
            "mask",
            "missing",
            "missing_mask"
        ]
    );
    assert_eq!(variants[0]["accuracy"], v["terrain"][2]["accuracy"]);
    assert_eq!(variants[0]["confusion"], v["terrain"][2]["confusion"]);
    // The fault-robustness study: each network at each β, then the FIR; a fault it never
    // saw costs every one of them, most on the faulty leg.
    let robust = v["fault_robustness"].as_array().unwrap();
    let nets: Vec<&str> = robust
        .iter()
        .map(|e| e["network"].as_str().unwrap())
        .collect();
    assert_eq!(nets.iter().filter(|&&n| n == "table1").count(), 3);
    assert_eq!(nets.iter().filter(|&&n| n == "default").count(), 3);
    assert_eq!(nets.last(), Some(&"fir"));
    for e in robust {
        let f = |k: &str| e[k].as_f64().unwrap();
        assert!(
            f("fault_mse_fr") > f("fault_mse_others") && f("fault_mse_others") > f("healthy_mse"),
            "{e}"
        );
    }
    // The top-level fault tables are the default kind's.
    assert_eq!(v["table2"], v["by_fault_kind"][0]["table2"]);
    assert_eq!(v["terrain"], v["by_fault_kind"][0]["terrain"]);
    for k in v["by_fault_kind"].as_array().unwrap() {
        assert_eq!(k["table2"].as_array().unwrap().len(), 4);
        assert_eq!(k["terrain"].as_array().unwrap().len(), 3);
        let legs: Vec<&str> = k["fig6"]
            .as_array()
            .unwrap()
            .iter()
            .map(|e| e["leg"].as_str().unwrap())
            .collect();
        assert_eq!(legs, ["FL", "FR", "HL", "HR"]);
        for e in k["fig6"].as_array().unwrap() {
            let (a, b) = (
                e["mse_trained_without"].as_f64(),
                e["mse_trained_with"].as_f64(),
            );
            assert!(
                a.is_some_and(|x| x > 0.0) && b.is_some_and(|x| x > 0.0),
                "{e}"
            );
        }
        // The healthy case does not depend on the kind.
        assert_eq!(k["table2"][0], v["table2"][0]);
        // Beside every fault table, the baselines' (five models, two of them physics: the
        // logs have joint angles): Table 2's four cases,
        // Fig. 6's four legs, Fig. 7's three faults fitted without and with faults.
        let b = &k["baselines"];
        let len = |key: &str| b[key].as_array().map_or(0, Vec::len);
        assert_eq!(
            (len("table2"), len("fig6"), len("fig7")),
            (20, 20, 30),
            "{b}"
        );
        for e in b["fig7"].as_array().unwrap() {
            assert!(e["nmse"].as_f64().is_some_and(|x| x > 0.0), "{e}");
        }
    }
    // The top-level baselines' Table 2 is the default kind's; the validated method's report
    // carries no second copy.
    assert_eq!(
        v["baselines_table2"],
        v["by_fault_kind"][0]["baselines"]["table2"]
    );
    assert!(v["validated"]["faults"].get("baselines").is_none());
}

/// Trains on the shipped flat log (8 Hip2 + Knee inputs to the four GRFs) with `extra`
/// arguments and saves the model to `model`.
fn save_flat_model(model: &Path, extra: &[&str]) {
    let flat = format!("{}/www/data/flat.csv.gz", env!("CARGO_MANIFEST_DIR"));
    let mut args = vec![
        "evaluate",
        "--train",
        &flat,
        "--inputs",
        "*_hip2_tau,*_knee_tau",
        "--targets",
        "*_grf",
        "--save-model",
        p(model),
    ];
    args.extend_from_slice(extra);
    let (ok, _, err) = echoleg(&args);
    assert!(ok, "{err}");
}

#[test]
fn a_saved_model_predicts_and_its_c_export_builds_and_agrees() {
    // The deploy contract: evaluate --save-model, predict, export-c, then the documented
    // `cc -std=c99 -O2 DIR/*.c -lm` and the demo on the same log as predict.
    let d = dir("deploy");
    let data = format!("{}/www/data", env!("CARGO_MANIFEST_DIR"));
    let (model, c) = (d.join("m.json"), d.join("c"));
    save_flat_model(&model, &[]);
    let uphill = format!("{data}/uphill.csv.gz");
    let (ok, predicted, err) = echoleg(&["predict", "--model", p(&model), "--data", &uphill]);
    assert!(ok, "{err}");
    assert!(
        predicted.starts_with(
            "t,FL_grf,FR_grf,HL_grf,HR_grf,FL_grf_contact,FR_grf_contact,HL_grf_contact,HR_grf_contact,flags\n"
        ),
        "{predicted:.200}"
    );
    assert_eq!(predicted.lines().count(), 5001);
    let (ok, _, err) = echoleg(&["export-c", "--model", p(&model), "--out", p(&c)]);
    assert!(ok, "{err}");
    assert!(err.contains("multiply-adds per sample"), "{err}");
    let exe = d.join("demo");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let built = Command::new(&cc)
        .args(["-std=c99", "-O2"])
        .args(["echoleg_model.c", "echoleg_demo.c"].map(|f| c.join(f)))
        .arg("-o")
        .arg(&exe)
        .arg("-lm")
        .output()
        .unwrap();
    assert!(
        built.status.success(),
        "{}",
        String::from_utf8_lossy(&built.stderr)
    );
    let mut csv = Vec::new();
    std::io::Read::read_to_end(
        &mut flate2::read::GzDecoder::new(std::fs::File::open(&uphill).unwrap()),
        &mut csv,
    )
    .unwrap();
    let mut child = Command::new(&exe)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let writer = std::thread::spawn(move || stdin.write_all(&csv));
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap().unwrap();
    assert!(out.status.success());
    let from_c = String::from_utf8(out.stdout).unwrap();
    assert_eq!(from_c.lines().next(), predicted.lines().next());
    let mut flipped = 0;
    for (a, b) in from_c.lines().zip(predicted.lines()).skip(1) {
        for (k, (x, y)) in a.split(',').zip(b.split(',')).enumerate() {
            let (x, y): (f64, f64) = (x.parse().unwrap(), y.parse().unwrap());
            // Contact and flags are decisions, which a float input may tip at a threshold.
            if k > 4 {
                flipped += usize::from(x != y);
                continue;
            }
            // Newtons: the GRFs' scale is several N, so this is well inside 1e-4 normalised.
            assert!((x - y).abs() < 1e-3, "{a} vs {b}");
        }
    }
    assert!(flipped * 2000 <= 5000 * 5, "{flipped} decisions differ");
}

#[test]
fn comment_lines_and_a_units_row_are_skipped_and_said() {
    let d = dir("comments");
    let log = d.join("recorded.csv");
    let mut text = common::log(1500, 0.0);
    text = text.replacen(
        "t,FL_knee_tau,FR_knee_tau,FL_grf,FR_grf,terrain\n",
        "# bench run 3\nt,FL_knee_tau,FR_knee_tau,FL_grf,FR_grf,terrain\ns,N·m,N·m,N,N,\n",
        1,
    );
    std::fs::write(&log, text).unwrap();
    let (ok, _, err) = echoleg(&[&["evaluate", "--train", p(&log)][..], &MAP].concat());
    assert!(ok, "{err}");
    assert!(
        err.contains("note:")
            && err.contains("skipped 1 comment line")
            && err.contains("skipped row 3 as a units row (s, N·m, N·m, N, …)"),
        "{err}"
    );
}

#[test]
fn a_training_log_of_several_runs_is_scored_run_by_run() {
    let d = dir("runs");
    let log = d.join("two.csv");
    let (first, second) = (common::log(1500, 0.0), common::log(1000, 1.0));
    std::fs::write(
        &log,
        format!("{first}{}", second.split_once('\n').unwrap().1),
    )
    .unwrap();
    let (ok, out, err) = echoleg(&[&["evaluate", "--train", p(&log), "--json"][..], &MAP].concat());
    assert!(ok, "{err}");
    assert!(err.contains("2 runs"), "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let names: Vec<&str> = v["results"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["name"].as_str().unwrap())
        .collect();
    assert_eq!(names.len(), 2);
    assert!(
        names[0].ends_with("two.csv · run 1 (held-out tail)"),
        "{names:?}"
    );
    assert!(
        names[1].ends_with("two.csv · run 2 (held-out tail)"),
        "{names:?}"
    );
    assert_eq!(v["results"][1]["samples"], 200);
}

#[test]
fn an_input_low_pass_is_asked_for_by_order_and_cutoff_and_kept_in_the_model() {
    let d = dir("lowpass");
    let data = format!("{}/www/data/uphill.csv.gz", env!("CARGO_MANIFEST_DIR"));
    let model = d.join("m.json");
    let train = |spec: &str| {
        echoleg(&[
            "evaluate",
            "--train",
            &data,
            "--inputs",
            "*_knee_tau",
            "--targets",
            "*_grf",
            "--units",
            "30",
            "--input-lowpass",
            spec,
            "--save-model",
            p(&model),
        ])
    };
    let (ok, _, err) = train("5:1.5");
    assert!(ok, "{err}");
    let saved: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&model).unwrap()).unwrap();
    assert_eq!(
        saved["config"]["input_filter"],
        serde_json::json!({ "order": 5, "cutoff_hz": 1.5, "sample_rate_hz": 20.0 })
    );
    assert_eq!(saved["version"], 5);
    for (spec, says) in [
        ("5", "invalid --input-lowpass = 5: must be ORDER:HZ"),
        ("five:1", "invalid --input-lowpass = five:1"),
        (
            "5:12",
            "invalid input_filter.cutoff_hz = 12: must be above 0 and below half the sample rate (10 Hz)",
        ),
        ("0:1", "invalid input_filter.order = 0"),
    ] {
        let (ok, _, err) = train(spec);
        assert!(!ok && err.contains(says), "{spec}: {err}");
    }
}

#[test]
fn predict_resamples_a_log_at_another_rate_to_the_models() {
    let d = dir("rates");
    let model = d.join("m.json");
    save_flat_model(&model, &["--units", "40"]);
    let saved: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&model).unwrap()).unwrap();
    assert_eq!(saved["sample_rate_hz"], 20.0);
    // The first 400 rows of uphill.csv, and the same signal at 100 Hz (linear between them).
    let text = String::from_utf8(common::shipped("uphill")).unwrap();
    let lines: Vec<&str> = text.lines().take(401).collect();
    let rows: Vec<Vec<&str>> = lines[1..].iter().map(|l| l.split(',').collect()).collect();
    let mut fast = format!("{}\n", lines[0]);
    for k in 0..(rows.len() - 1) * 5 + 1 {
        let (i, f) = (k / 5, (k % 5) as f64 / 5.0);
        let cells: Vec<String> = rows[i]
            .iter()
            .enumerate()
            .map(|(c, v)| match (v.parse::<f64>(), rows.get(i + 1)) {
                (Ok(a), Some(next)) if c != 1 => {
                    let b: f64 = next[c].parse().unwrap();
                    format!("{}", a + (b - a) * f)
                }
                _ => v.to_string(),
            })
            .collect();
        fast += &(cells.join(",") + "\n");
    }
    let (slow_csv, fast_csv) = (d.join("slow.csv"), d.join("fast.csv"));
    std::fs::write(&slow_csv, lines.join("\n") + "\n").unwrap();
    std::fs::write(&fast_csv, fast).unwrap();
    let (ok, slow_out, err) = echoleg(&["predict", "--model", p(&model), "--data", p(&slow_csv)]);
    assert!(ok, "{err}");
    assert!(!err.contains("resampled"), "{err}");
    let (ok, fast_out, err) = echoleg(&["predict", "--model", p(&model), "--data", p(&fast_csv)]);
    assert!(ok, "{err}");
    assert!(
        err.contains("resampled from 100.0 Hz (its t column) to 20 Hz: 400 rows"),
        "{err}"
    );
    let parse = |s: &str| -> Vec<Vec<f64>> {
        s.lines()
            .skip(1)
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect()
    };
    let (a, b) = (parse(&slow_out), parse(&fast_out));
    assert_eq!(a.len(), b.len());
    let worst = a
        .iter()
        .zip(&b)
        .flat_map(|(x, y)| x.iter().zip(y).map(|(p, q)| (p - q).abs()))
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "the resampled log predicts {worst} N apart");
    // Asked to run at another rate than it was trained at, predict says what that changes.
    let (ok, _, err) = echoleg(&[
        "predict",
        "--model",
        p(&model),
        "--data",
        p(&slow_csv),
        "--rate",
        "50",
    ]);
    assert!(ok, "{err}");
    assert!(
        err.contains("the model was trained at 20 Hz and runs at 50 Hz"),
        "{err}"
    );
}

#[test]
fn evaluate_trains_on_several_logs_chooses_on_validation_logs_and_pools_the_tests() {
    let d = dir("several");
    let path = |n: &str| d.join(n);
    let logs = [
        ("a.csv", common::log(1200, 0.0)),
        ("b.csv", common::log(1200, 0.7)),
        ("v.csv", common::log(500, 1.3)),
        ("t1.csv", common::log(600, 0.4)),
        ("t2.csv", common::log(400, 2.1)),
    ];
    for (n, text) in &logs {
        std::fs::write(path(n), text).unwrap();
    }
    let (a, b, v, t1, t2) = (
        path("a.csv"),
        path("b.csv"),
        path("v.csv"),
        path("t1.csv"),
        path("t2.csv"),
    );
    let args = [
        &[
            "evaluate",
            "--train",
            p(&a),
            "--train",
            p(&b),
            "--validate",
            p(&v),
        ][..],
        &["--test", p(&t1), "--test", p(&t2)],
        &MAP,
    ]
    .concat();
    let (ok, out, err) = echoleg(&[&args[..], &["--json"]].concat());
    assert!(ok, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    let names: Vec<&str> = j["results"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["name"].as_str().unwrap())
        .collect();
    // Both training logs' tails, then both tests; the validation log is never scored.
    assert_eq!(names.len(), 4, "{names:?}");
    assert!(
        names[0].contains("a.csv") && names[1].contains("b.csv"),
        "{names:?}"
    );
    assert!(!names.iter().any(|n| n.contains("v.csv")), "{names:?}");
    // The choice was made on the validation log's rows after the washout.
    assert_eq!(j["choice"]["rows"], 500 - 100);
    // The tests pooled: their samples summed, the squared RMSE their sample-weighted mean.
    let pooled = &j["pooled"];
    let (s1, s2) = (
        j["results"][2]["samples"].as_f64().unwrap(),
        j["results"][3]["samples"].as_f64().unwrap(),
    );
    assert_eq!(pooled["samples"].as_f64().unwrap(), s1 + s2);
    for k in 0..2 {
        let rmse = |r: &serde_json::Value| r["targets"][k]["rmse"].as_f64().unwrap();
        let want = ((rmse(&j["results"][2]).powi(2) * s1 + rmse(&j["results"][3]).powi(2) * s2)
            / (s1 + s2))
            .sqrt();
        assert!(
            (rmse(pooled) - want).abs() < 1e-9,
            "{} vs {want}",
            rmse(pooled)
        );
    }
    assert!(
        pooled["baselines"]["fir"]["nmse"]
            .as_f64()
            .unwrap()
            .is_finite()
    );
    // The text says where the choice was made and prints the pooled row.
    let (ok, table, _) = echoleg(&args);
    assert!(ok);
    assert!(
        table.contains("validation rows: the validation logs;"),
        "{table}"
    );
    assert!(table.contains("all test logs"), "{table}");
    // A validation log with a method that chooses nothing is refused, not ignored.
    let (ok, _, err) = echoleg(&[&args[..], &["--method", "as-given"]].concat());
    assert!(!ok && err.contains("--validate"), "{err}");
}

#[test]
fn ten_five_second_runs_train_at_the_defaults_and_a_refused_washout_advises_what_trains() {
    // A walkway's trials: ten 5 s runs at 20 Hz (100 samples each), one file with a run column.
    let d = dir("short_runs");
    let flat = String::from_utf8(common::shipped("flat")).unwrap();
    let mut lines = flat.lines();
    let mut text = format!("run,{}\n", lines.next().unwrap());
    for (i, l) in lines.take(1000).enumerate() {
        text += &format!("{},{l}\n", i / 100);
    }
    let path = d.join("trials.csv");
    std::fs::write(&path, text).unwrap();
    let args = [&["evaluate", "--train", p(&path)][..], &MAP].concat();
    // At the defaults each trial is primed by its opening cycle: every sample trains or
    // scores, and each trial's held-out tail (its last 20 samples) is scored whole.
    let (ok, out, err) = echoleg(&[&args[..], &["--json"]].concat());
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let results = v["results"].as_array().unwrap();
    assert_eq!(results.len(), 10, "each trial's held-out tail");
    for r in results {
        assert_eq!(r["samples"], 20, "{r}");
        assert!(r["pearson_r"].as_f64().unwrap() > 0.5, "{r}");
    }
    // Table 1's washout as asked eats every trial; the advice names a washout and the
    // replay, and following either trains and scores every trial.
    let washout = [&args[..], &["--warm-up", "washout"]].concat();
    let (ok, _, err) = echoleg(&washout);
    assert!(!ok, "the washout of 100 eats every 100-sample trial");
    assert!(err.contains("--warm-up replay"), "{err}");
    let n: String = err
        .split("et the washout to ")
        .nth(1)
        .unwrap_or_else(|| panic!("no washout advice in: {err}"))
        .chars()
        .take_while(char::is_ascii_digit)
        .collect();
    for advice in [
        &["--warm-up", "washout", "--washout", &n][..],
        &["--warm-up", "replay"],
    ] {
        let (ok, out, err) = echoleg(&[&args[..], advice, &["--json"]].concat());
        assert!(ok, "{advice:?}: {err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["results"].as_array().unwrap().len(), 10, "{advice:?}");
        // As given trains too.
        let (ok, _, err) = echoleg(&[&args[..], advice, &["--method", "as-given"]].concat());
        assert!(ok, "{advice:?} as given: {err}");
    }
}

#[test]
fn a_test_log_the_training_range_does_not_cover_gets_a_distribution_shift_warning() {
    // A heavier robot's walk: the same log with every knee torque 1.5 times larger, so its
    // stances load the joints past anything the flat training run saw.
    let d = dir("shift");
    let flat = String::from_utf8(common::shipped("flat")).unwrap();
    let mut lines = flat.lines();
    let header = lines.next().unwrap();
    let knees: Vec<usize> = (header.split(','))
        .enumerate()
        .filter(|(_, c)| c.ends_with("_knee_tau"))
        .map(|(i, _)| i)
        .collect();
    let rows: Vec<&str> = lines.take(4000).collect();
    let heavy: String = rows[2000..]
        .iter()
        .map(|l| {
            let cells: Vec<String> = (l.split(','))
                .enumerate()
                .map(|(i, c)| match c.parse::<f64>() {
                    Ok(v) if knees.contains(&i) => format!("{}", 1.5 * v),
                    _ => c.to_string(),
                })
                .collect();
            cells.join(",") + "\n"
        })
        .collect();
    let (train, same, shifted) = (d.join("train.csv"), d.join("same.csv"), d.join("heavy.csv"));
    std::fs::write(&train, format!("{header}\n{}\n", rows[..2000].join("\n"))).unwrap();
    std::fs::write(&same, format!("{header}\n{}\n", rows[2000..].join("\n"))).unwrap();
    std::fs::write(&shifted, format!("{header}\n{heavy}")).unwrap();
    let args = [
        &[
            "evaluate",
            "--train",
            p(&train),
            "--test",
            p(&same),
            "--test",
            p(&shifted),
        ][..],
        &MAP,
    ]
    .concat();
    let (ok, out, err) = echoleg(&[&args[..], &["--json"]].concat());
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let entry = |name: &str| {
        v["results"]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["name"].as_str().unwrap().ends_with(name))
            .unwrap()
            .clone()
    };
    // The same robot's next walk stays inside the training range and is not warned about.
    let s = entry("same.csv");
    assert!(s["out_of_range"].as_f64().unwrap() < 0.01, "{s}");
    assert_eq!(s["warnings"], serde_json::json!([]));
    let h = entry("heavy.csv");
    let share = h["out_of_range"].as_f64().unwrap();
    assert!(share > 0.01, "{h}");
    let w = h["warnings"].as_array().unwrap();
    assert_eq!(w.len(), 1, "{h}");
    let w = w[0].as_str().unwrap();
    assert!(w.starts_with("distribution shift: "), "{w}");
    assert!(
        w.contains("heavy.csv")
            && w.contains("on validation")
            && w.contains("% of its samples have an input beyond the training range"),
        "{w}"
    );
    // Printed by the CLI too.
    let model = d.join("model.json");
    let (_, _, err) = echoleg(&[&args[..], &["--save-model", p(&model)]].concat());
    assert!(err.contains("distribution shift: "), "{err}");
    // Sample by sample, predict flags the warm-up and the samples out of range: the same
    // share the evaluation reported for the rows after the washout.
    let flags = |log: &Path| -> Vec<u8> {
        let (ok, out, err) = echoleg(&["predict", "--model", p(&model), "--data", p(log)]);
        assert!(ok, "{err}");
        let mut lines = out.lines();
        assert!(lines.next().unwrap().ends_with(",flags"));
        lines
            .map(|l| l.rsplit(',').next().unwrap().parse().unwrap())
            .collect()
    };
    let heavy = flags(&shifted);
    let warm = echoleg::deploy::FLAG_WARMUP;
    let outside = echoleg::deploy::FLAG_OUT_OF_RANGE;
    assert!(heavy[..100].iter().all(|f| f & warm != 0));
    assert!(heavy[100..].iter().all(|f| f & warm == 0));
    let flagged = heavy[100..].iter().filter(|f| *f & outside != 0).count();
    assert_eq!(flagged as f64 / (heavy.len() - 100) as f64, share);
    let same_flags = flags(&same);
    let same_share = same_flags[100..]
        .iter()
        .filter(|f| *f & outside != 0)
        .count() as f64
        / (same_flags.len() - 100) as f64;
    assert_eq!(same_share, s["out_of_range"].as_f64().unwrap());
}

#[test]
fn several_training_logs_validate_one_run_or_one_terrain_at_a_time_and_say_so() {
    let d = dir("leave_one_out");
    let logs: Vec<PathBuf> = ["flat", "uphill", "downhill"]
        .map(|name| shipped_head(&d, name, 1500))
        .to_vec();
    let model = d.join("model.json");
    let mut args: Vec<&str> = vec!["evaluate"];
    for l in &logs {
        args.extend(["--train", p(l)]);
    }
    args.extend(MAP);
    let (ok, out, err) = echoleg(&[&args[..], &["--json"]].concat());
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["choice"]["scheme"], "leave_one_run_out");
    assert_eq!(v["choice"]["folds"], 3);
    // Each held-out log's rows after its washout: 3 × (1200 − 100).
    assert_eq!(v["choice"]["rows"], 3300);
    // With their terrain column, one terrain at a time; named in the text and the model file.
    let terrain = [&args[..], &["--terrain", "terrain"]].concat();
    let (ok, out, err) = echoleg(&[&terrain[..], &["--save-model", p(&model)]].concat());
    assert!(ok, "{err}");
    assert!(
        out.contains("validation rows: leave one terrain out, 3 terrains;"),
        "{out}"
    );
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&model).unwrap()).unwrap();
    assert_eq!(m["choice"]["scheme"], "leave_one_terrain_out");
    assert_eq!(m["choice"]["folds"], 3);
    // One training log validates on its tail, as before.
    let (ok, out, err) =
        echoleg(&[&["evaluate", "--train", p(&logs[0])][..], &MAP, &["--json"]].concat());
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["choice"]["scheme"], "tails");
}

#[test]
fn each_force_target_scores_its_stance_and_swing_and_the_model_keeps_its_trigger() {
    let d = dir("contact");
    let paths = ["flat", "uphill"].map(|name| shipped_head(&d, name, 3000));
    let model = d.join("model.json");
    let args = [
        &["evaluate", "--train", p(&paths[0]), "--test", p(&paths[1])][..],
        &[
            "--inputs",
            "*_hip2_tau,*_knee_tau",
            "--targets",
            "*_grf",
            "--json",
        ],
        &["--save-model", p(&model)],
    ]
    .concat();
    let (ok, out, err) = echoleg(&args);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let test = &v["results"][1];
    assert!(test["name"].as_str().unwrap().ends_with("uphill.csv"));
    for t in test["targets"].as_array().unwrap() {
        let c = &t["contact"];
        assert!(c["f1"].as_f64().unwrap() > 0.9, "{t}");
        assert!(c["touchdown_ms"].as_f64().unwrap() < 100.0, "{t}");
        assert!(c["liftoff_ms"].as_f64().unwrap() < 100.0, "{t}");
        // About one stride a second over 145 scored seconds, nearly all matched.
        let (n, m) = (
            c["touchdowns"].as_u64().unwrap(),
            c["matched"].as_u64().unwrap(),
        );
        assert!((100..300).contains(&n) && m * 100 >= n * 95, "{t}");
        // The trigger is in newtons, with its hysteresis.
        let th = &c["threshold"];
        assert!(
            th["off"].as_f64().unwrap() < th["on"].as_f64().unwrap(),
            "{t}"
        );
    }
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&model).unwrap()).unwrap();
    assert_eq!(m["contact"].as_array().unwrap().len(), 4);
    assert_eq!(m["contact"][0], test["targets"][0]["contact"]["threshold"]);
}

#[test]
fn evaluate_trains_with_the_papers_fault_schedule_and_records_it() {
    let d = dir("train_faults");
    let path = shipped_head(&d, "flat", 3000);
    let model = d.join("faulty.json");
    let args = [
        &[
            "evaluate",
            "--train",
            p(&path),
            "--method",
            "as-given",
            "--json",
        ][..],
        &["--inputs", "*_hip2_tau,*_knee_tau", "--targets", "*_grf"],
    ]
    .concat();
    let (ok, plain, err) = echoleg(&args);
    assert!(ok, "{err}");
    let (ok, faulty, err) = echoleg(
        &[
            &args[..],
            &["--train-faults", "zero", "--save-model", p(&model)],
        ]
        .concat(),
    );
    assert!(ok, "{err}");
    // The schedule changed what was learned; the healthy tail still scores well.
    let nmse = |out: &str| {
        let v: serde_json::Value = serde_json::from_str(out).unwrap();
        v["results"][0]["nmse"].as_f64().unwrap()
    };
    assert_ne!(nmse(&plain), nmse(&faulty));
    assert!(nmse(&faulty) < 0.1, "{faulty}");
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&model).unwrap()).unwrap();
    assert_eq!(
        m["training_faults"],
        serde_json::json!({"schedule": "paper", "kind": "zero", "period": 500, "length": 100})
    );
    let (ok, _, err) = echoleg(&[&args[..], &["--train-faults", "broken"]].concat());
    assert!(
        !ok && err
            .contains("'broken' is not a fault kind: one of zero, minimum, frozen, noisy, missing"),
        "{err}"
    );
}

#[test]
fn with_a_terrain_column_evaluate_trains_the_terrain_readout_and_scores_each_log() {
    let d = dir("terrain_readout");
    let (mut train, mut test) = (Vec::new(), Vec::new());
    for name in ["flat", "uphill", "downhill"] {
        let text = String::from_utf8(common::shipped(name)).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        let (a, b) = (
            d.join(format!("{name}_a.csv")),
            d.join(format!("{name}_b.csv")),
        );
        std::fs::write(&a, lines[..2001].join("\n") + "\n").unwrap();
        std::fs::write(
            &b,
            format!("{}\n{}\n", lines[0], lines[2001..4001].join("\n")),
        )
        .unwrap();
        train.extend(["--train".to_string(), p(&a).to_string()]);
        test.extend(["--test".to_string(), p(&b).to_string()]);
    }
    let mut args: Vec<&str> = vec!["evaluate", "--terrain", "terrain", "--json"];
    args.extend(train.iter().chain(&test).map(String::as_str));
    args.extend(["--inputs", "*_hip2_tau,*_knee_tau", "--targets", "*_grf"]);
    let (ok, out, err) = echoleg(&args);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for r in v["results"].as_array().unwrap() {
        // Tails: the last 400 rows, 4 windows; tests: 2000 rows after the washout, 19.
        let t = &r["terrain"];
        let windows = t["windows"].as_u64().unwrap();
        assert!(windows == 4 || windows == 19, "{r}");
        assert!(t["accuracy"].as_f64().unwrap() >= 0.9, "{r}");
    }
    assert_eq!(v["pooled"]["terrain"]["windows"], 57);
    // Without the column, no terrain readout and no terrain scores.
    let plain: Vec<&str> = args
        .iter()
        .copied()
        .filter(|a| !["--terrain", "terrain"].contains(a))
        .collect();
    let (ok, out, err) = echoleg(&plain);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v["results"][0]["terrain"].is_null(), "{}", v["results"][0]);
}

#[test]
fn foot_forces_in_counts_are_calibrated_to_newtons_from_the_robots_mass() {
    // The shipped walk with each foot's force written as a Go1's raw counts would be.
    let d = dir("counts");
    let newtons = shipped_head(&d, "flat", 4000);
    let text = std::fs::read_to_string(&newtons).unwrap();
    let truth = [(20.0, 0.011), (35.0, 0.009), (12.0, 0.013), (28.0, 0.010)];
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let feet: Vec<usize> = (0..header.len())
        .filter(|&i| header[i].ends_with("_grf"))
        .collect();
    let mut out = header
        .iter()
        .map(|h| h.replace("_grf", "_foot_force"))
        .collect::<Vec<_>>()
        .join(",");
    out.push('\n');
    for line in text.lines().skip(1) {
        let mut cells: Vec<String> = line.split(',').map(String::from).collect();
        for (k, &i) in feet.iter().enumerate() {
            let (o, s) = truth[k];
            cells[i] = format!("{:.2}", cells[i].parse::<f64>().unwrap() / s + o);
        }
        out += &(cells.join(",") + "\n");
    }
    let counts = d.join("counts.csv");
    std::fs::write(&counts, out).unwrap();
    let mass = echoleg::sim::SimParams::default().robot.total_mass();
    let run = |log: &Path, targets: &str, extra: &[&str]| {
        let args = [
            &[
                "evaluate",
                "--train",
                p(log),
                "--inputs",
                "*_hip2_tau,*_knee_tau",
            ][..],
            &["--targets", targets, "--json"],
            extra,
        ]
        .concat();
        let (ok, out, err) = echoleg(&args);
        assert!(ok, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        let rmse: Vec<f64> = v["results"][0]["targets"]
            .as_array()
            .unwrap()
            .iter()
            .map(|t| t["rmse"].as_f64().unwrap())
            .collect();
        (rmse, err)
    };
    let (want, _) = run(&newtons, "*_grf", &[]);
    let m = format!("{mass}");
    let (got, said) = run(&counts, "*_foot_force", &["--foot-force-mass", &m]);
    // Each foot's calibration is said, and the errors are newtons again, as if logged so.
    assert_eq!(
        said.matches("(fitted on the training logs)").count(),
        4,
        "{said}"
    );
    for (g, w) in got.iter().zip(&want) {
        assert!(
            (g / w - 1.0).abs() < 0.1,
            "RMSE {g} N calibrated against {w} N"
        );
    }
    // Uncalibrated, the same errors are in counts: about 1 / scale times larger.
    let (raw, _) = run(&counts, "*_foot_force", &[]);
    assert!(raw[0] > 50.0 * want[0], "{raw:?} against {want:?}");
    // Given, each foot's own.
    let spec = truth.map(|(o, s)| format!("{o}:{s}")).join(",");
    let (given, said) = run(
        &counts,
        "*_foot_force",
        &["--foot-force-calibration", &spec],
    );
    assert_eq!(said.matches("(given)").count(), 4, "{said}");
    for (g, w) in given.iter().zip(&want) {
        assert!((g / w - 1.0).abs() < 0.02, "RMSE {g} N given against {w} N");
    }
    let (ok, _, err) = echoleg(&[
        "evaluate",
        "--train",
        p(&counts),
        "--inputs",
        "*_knee_tau",
        "--targets",
        "*_foot_force",
        "--foot-force-calibration",
        "20:0.01",
    ]);
    assert!(
        !ok && err.contains("--foot-force-calibration") && err.contains("4 foot force"),
        "{err}"
    );
}

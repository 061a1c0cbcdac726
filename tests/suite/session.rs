//! The page's session natively: scores are kept between requests and follow the settings;
//! a corrupted model file is refused and the model stays.

use crate::common::{log, trained};
use echoleg::app::session::Session;
use echoleg::data::faults::{FaultKind, FaultWindow, TrainingFaults};

/// Input 0's sensor reads zero over samples `start .. end`.
fn zero_on_input_0(start: usize, end: usize) -> FaultWindow {
    FaultWindow {
        channels: vec![0],
        start,
        end,
        kind: FaultKind::Zero,
        seed: 0,
    }
}

#[test]
fn evaluation_is_kept_and_equals_a_fresh_scoring() {
    let mut s = trained();
    let first = s.evaluate().unwrap();
    assert_eq!(s.evaluate().unwrap(), first);
    assert!(first.pearson_r > 0.9, "R = {}", first.pearson_r);
    // A fault changes the runs: the kept scores follow.
    let faulted = s.set_faults(vec![zero_on_input_0(1300, 1450)]).unwrap();
    assert_ne!(faulted, first);
    assert_eq!(s.evaluate().unwrap(), faulted);
    // Clearing the faults gives back the first scores exactly.
    assert_eq!(s.set_faults(vec![]).unwrap(), first);
}

#[test]
fn a_new_washout_rescores_without_retraining() {
    let mut s = trained();
    let before = s.evaluate().unwrap();
    let other = |e: &echoleg::app::session::Evaluation| {
        e.files
            .iter()
            .find(|f| f.name == "other.csv")
            .unwrap()
            .scored_from
    };
    assert_eq!(other(&before), 100);
    let (config, options) = s.config();
    let (mut config, options) = (config.clone(), options.clone());
    config.reservoir.washout = 300;
    config.warm_up = echoleg::sensor::WarmUp::Washout;
    s.set_config(config.clone(), options.clone()).unwrap();
    let after = s.evaluate().unwrap();
    assert_eq!(other(&after), 300);
    let file = |e: &echoleg::app::session::Evaluation| {
        e.files
            .iter()
            .find(|f| f.name == "other.csv")
            .unwrap()
            .clone()
    };
    assert_eq!(file(&after).warm_up_lost, 300);
    assert_eq!(file(&after).warm_up_cycle, None);
    // Under `auto` the 800-row file is shorter than four washouts of 300: it is primed by
    // its opening cycle instead, and loses no sample.
    config.warm_up = echoleg::sensor::WarmUp::Auto;
    s.set_config(config, options).unwrap();
    let auto = file(&s.evaluate().unwrap());
    assert_eq!((auto.scored_from, auto.warm_up_lost), (0, 0));
    // The log's sinusoid advances 0.5 rad a sample: a cycle of 4π, 12.6 samples.
    assert!(matches!(auto.warm_up_cycle, Some(12 | 13)), "{auto:?}");
}

#[test]
fn the_terrain_filter_runs_over_the_whole_file() {
    // The second half of the walk is labelled uphill, so there is a terrain readout.
    let text: String = log(1500, 0.0)
        .lines()
        .enumerate()
        .map(|(i, l)| {
            let l = if i > 750 {
                l.replace(",flat", ",uphill")
            } else {
                l.to_string()
            };
            l + "\n"
        })
        .collect();
    let mut s = Session::new();
    s.load("walk.csv", text.as_bytes()).unwrap();
    s.train(&mut |_| true).unwrap();
    let [raw, filtered, truth, decided] = s.terrain_series("walk.csv").unwrap();
    assert_eq!(filtered.len(), raw.len());
    assert!(
        filtered.iter().all(|v| v.is_finite()),
        "no gap before the scored rows"
    );
    assert_eq!(truth[0], 0.5);
    assert_eq!(truth[1499], 1.0);
    assert!(
        decided.iter().any(|v| v.is_finite()),
        "some windows are decided"
    );
    // The baselines that can classify are scored on the same windows, per file and pooled.
    let e = s.evaluate().unwrap();
    let (f, pooled) = (&e.files[0].terrain_baselines, &e.terrain_baselines);
    assert!(e.files[0].terrain_accuracy.is_some());
    for acc in [f.fir, f.linear, pooled.fir, pooled.linear] {
        assert!(acc.is_some_and(|a| (0.0..=1.0).contains(&a)), "{e:?}");
    }
    assert_eq!(f, pooled, "one file: its windows are all the windows");
}

#[test]
fn live_steps_follow_the_trained_model_and_need_a_start() {
    let mut s = trained();
    assert!(s.live_step(&[0.0; 3], &[]).is_err());
    let columns = ["t", "FL_knee_tau", "FR_knee_tau"].map(String::from);
    s.live_start(&columns).unwrap();
    let text = log(300, 2.0);
    let mut last = Vec::new();
    let mut stance = 0;
    for (i, line) in text.lines().skip(1).enumerate() {
        let v: Vec<f64> = line
            .split(',')
            .take(3)
            .map(|x| x.parse().unwrap())
            .collect();
        last = s.live_step(&v, &[]).unwrap();
        // Flagged while inside the washout, then not; the log's forces are in range.
        let status = s.live_status().unwrap();
        assert_eq!(status.warmup, i < 100, "sample {i}");
        assert!(!status.out_of_range, "sample {i}");
        stance += usize::from(status.contact[0] == Some(true));
        assert!(status.measured_above.iter().all(|m| m.is_some()));
    }
    // The rectified sinusoid pushes half the time.
    assert!((100..200).contains(&stance), "{stance} of 300 in stance");
    assert_eq!(last.len(), 2);
    assert!(last.iter().all(|v| v.is_finite()));
    // A new training ends the live run.
    s.train(&mut |_| true).unwrap();
    assert!(s.live_step(&[0.0; 3], &[]).is_err());
}

#[test]
fn live_baselines_estimate_what_their_batch_runs_do_on_the_same_rows() {
    // Run over a whole file live, each baseline gives at every row what the same baseline
    // gives over the file in one batch (the page's plots), from the same inputs.
    use echoleg::sensor::baselines::BaselineKind;
    let mut s = trained();
    let columns = ["t", "FL_knee_tau", "FR_knee_tau"].map(String::from);
    s.live_start(&columns).unwrap();
    assert!(
        s.live_baselines()
            .unwrap()
            .iter()
            .all(|(_, v)| v.is_empty()),
        "nothing before the first step"
    );
    let text = log(800, 1.0);
    let kinds = [
        BaselineKind::Fir,
        BaselineKind::Linear,
        BaselineKind::StaticKnee,
    ];
    let batch: Vec<Vec<Vec<f64>>> = kinds
        .iter()
        .map(|&k| {
            (0..2)
                .map(|t| s.baseline_series("other.csv", t, k).unwrap())
                .collect()
        })
        .collect();
    for (i, line) in text.lines().skip(1).enumerate() {
        let v: Vec<f64> = line
            .split(',')
            .take(3)
            .map(|x| x.parse().unwrap())
            .collect();
        s.live_step(&v, &[]).unwrap();
        let live = s.live_baselines().unwrap();
        assert_eq!(live.iter().map(|(k, _)| *k).collect::<Vec<_>>(), kinds);
        for ((_, est), want) in live.iter().zip(&batch) {
            for t in 0..2 {
                assert!(
                    (est[t] - want[t][i]).abs() < 1e-9,
                    "row {i} target {t}: {} live, {} batch",
                    est[t],
                    want[t][i]
                );
            }
        }
    }
}

#[test]
fn a_file_summary_says_whether_the_mapping_fits_it() {
    let mut s = Session::new();
    let walk = s.load("walk.csv", log(300, 0.0).as_bytes()).unwrap();
    assert!(walk.fits_mapping, "the first file sets the mapping");
    let foreign = "time;fl_calf_effort;fr_calf_effort;fl_fz;fr_fz\n0;1;2;3;4\n0.05;1;2;3;4\n";
    let other = s.load("robot.csv", foreign.as_bytes()).unwrap();
    assert!(!other.fits_mapping);
    let files = s.files();
    assert_eq!(
        files.iter().map(|f| f.fits_mapping).collect::<Vec<_>>(),
        [true, false]
    );
}

/// An edit of a model file's JSON.
type Edit = Box<dyn FnOnce(&mut serde_json::Value)>;

/// The session's model file, edited by `edit` (a JSON value), imported under `bad.json`:
/// the error message, after checking that the session still predicts what it did.
fn import_edited(edit: impl FnOnce(&mut serde_json::Value)) -> String {
    let mut s = trained();
    let before = s.series("walk.csv", 0, true).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&s.export_model().unwrap()).unwrap();
    edit(&mut v);
    let e = s
        .import_model("bad.json", &v.to_string())
        .unwrap_err()
        .to_string();
    assert_eq!(s.series("walk.csv", 0, true).unwrap(), before, "{e}");
    e
}

#[test]
fn a_corrupted_model_file_is_refused_by_name_and_the_model_stays() {
    // Truncated text: not JSON, with the place it stops.
    let mut s = trained();
    let text = s.export_model().unwrap();
    let e = s
        .import_model("cut.json", &text[..text.len() / 2])
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("model file cut.json: is not JSON (line "),
        "{e}"
    );
    let cases: Vec<(Edit, &str)> = vec![
        (
            Box::new(|v| v["format"] = "something-else".into()),
            "is not an echoleg model (no \"format\": \"echoleg-model\")",
        ),
        (
            Box::new(|v| v["version"] = 6.into()),
            "has version 6; this echoleg reads versions 1 to 5",
        ),
        (
            Box::new(|v| {
                v.as_object_mut().unwrap().remove("version");
            }),
            "has no version; this echoleg reads versions 1 to 5",
        ),
        (
            Box::new(|v| v["config"]["reservoir"]["units"] = 0.into()),
            "invalid units = 0: must be between 1 and 4000",
        ),
        (
            Box::new(|v| v["input_norm"]["scale"][0] = 0.0.into()),
            "input scaling: invalid scale = 0: of column 0 must be between 1e-12",
        ),
        (
            Box::new(|v| {
                v["target_norm"]["offset"].as_array_mut().unwrap().pop();
            }),
            "target scaling has 1 columns, expected 2",
        ),
        (
            Box::new(|v| {
                v["readout"]["weights"].as_array_mut().unwrap().pop();
            }),
            "readout: shape mismatch: readout of 2 outputs × 102 features has 203 weights",
        ),
        (
            Box::new(|v| v["readout"]["bias"][0] = "x".into()),
            "has a bad field: invalid type: string \"x\", expected f64",
        ),
        (
            Box::new(|v| {
                let seed = v["config"]["reservoir"]["seed"].as_u64().unwrap();
                v["config"]["reservoir"]["seed"] = (seed + 1).into();
            }),
            "its reservoir weights do not match the ones rebuilt from its seed",
        ),
    ];
    for (edit, want) in cases {
        let e = import_edited(edit);
        assert!(e.starts_with("model file bad.json: "), "{e}");
        assert!(e.contains(want), "{e} (wanted {want})");
    }
}

#[test]
fn removing_a_file_takes_its_predictions_and_scores_away() {
    let mut s = trained();
    assert_eq!(s.evaluate().unwrap().files.len(), 2);
    s.remove("other.csv").unwrap();
    let e = s.evaluate().unwrap();
    assert_eq!(
        e.files.iter().map(|f| f.name.as_str()).collect::<Vec<_>>(),
        ["walk.csv"]
    );
    assert!(s.series("other.csv", 0, true).is_err());
    assert!(s.is_trained());
    assert!(s.remove("other.csv").is_err());
}

#[test]
fn a_training_stopped_by_its_progress_callback_is_cancelled_and_the_model_stays() {
    let mut s = trained();
    let before = s.evaluate().unwrap();
    let (config, options) = s.config();
    let (mut config, options) = (config.clone(), options.clone());
    config.reservoir.units = 300;
    s.set_config(config, options).unwrap();
    let e = s.train(&mut |f| f < 0.5).unwrap_err();
    assert_eq!(e, echoleg::Error::Cancelled);
    assert_eq!(e.kind(), "cancelled");
    assert_eq!(s.evaluate().unwrap(), before);
    let e = s.remove("nope.csv").unwrap_err();
    assert_eq!(e.to_string(), "no file named 'nope.csv' is loaded");
    assert_eq!(e.kind(), "unknown_file");
}

#[test]
fn a_model_trained_at_another_rate_is_refused_by_name_and_the_session_keeps_its_model() {
    let mut s = trained();
    let before = s.evaluate().unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&s.export_model().unwrap()).unwrap();
    assert_eq!(v["sample_rate_hz"], 20.0);
    v["sample_rate_hz"] = 100.0.into();
    let e = s
        .import_model("fast.json", &v.to_string())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("fast.json")
            && e.contains(
                "was trained on logs at 100 Hz, and this session reads its logs at 20 Hz"
            ),
        "{e}"
    );
    assert_eq!(s.evaluate().unwrap(), before);
}

#[test]
fn a_version_1_model_file_loads_and_predicts_as_before() {
    let s = trained();
    let healthy = s.evaluate().unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&s.export_model().unwrap()).unwrap();
    assert_eq!(v["version"], 5);
    assert_eq!(v["training_faults"]["schedule"], "none");
    // What a version-1 file holds: no training statistics, no training-fault record, and
    // every readout parameter whatever the rule.
    v["version"] = 1.into();
    v["config"]["readout"]["ridge"] = 1e-6.into();
    v.as_object_mut().unwrap().remove("training_faults");
    v.as_object_mut().unwrap().remove("choice");
    v["input_norm"].as_object_mut().unwrap().remove("stats");
    v["target_norm"].as_object_mut().unwrap().remove("stats");
    let old = v.to_string();
    let mut fresh = trained();
    // It predicts as before; it cannot say how its leak rate was chosen, nor its training
    // range (so no sample is out of it).
    let mut healthy = echoleg::app::session::Evaluation {
        choice: None,
        ..healthy
    };
    for f in &mut healthy.files {
        f.scores.out_of_range = None;
    }
    assert_eq!(fresh.import_model("old.json", &old).unwrap(), healthy);
    // Its faults read what they read then: "minimum" is normalised 0, and "zero" too,
    // since the file does not say where 0 N·m lies.
    let window = |kind| FaultWindow {
        channels: vec![0],
        start: 1300,
        end: 1450,
        kind,
        seed: 0,
    };
    let minimum = fresh.set_faults(vec![window(FaultKind::Minimum)]).unwrap();
    assert_eq!(
        fresh.set_faults(vec![window(FaultKind::Zero)]).unwrap(),
        minimum
    );
    assert_ne!(minimum, healthy);
    let saved: serde_json::Value = serde_json::from_str(&fresh.export_model().unwrap()).unwrap();
    assert_eq!(saved["training_faults"]["schedule"], "unrecorded");
}

#[test]
fn model_files_hold_only_their_readout_rules_parameters() {
    let s = trained();
    let text = s.export_model().unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(
        v["config"]["readout"],
        serde_json::json!({"kind": "rls", "forgetting": 1.0, "delta": 1000.0,
            "bias": true, "direct_inputs": true})
    );
    // A version-2 file wrote the ridge β beside an RLS readout's parameters: it loads.
    v["version"] = 2.into();
    v["config"]["readout"]["ridge"] = 1e-6.into();
    let mut fresh = trained();
    fresh.import_model("v2.json", &v.to_string()).unwrap();
    assert_eq!(fresh.export_model().unwrap(), text);
    // Since version 3 a parameter of the other rule is refused, by name.
    v["version"] = 4.into();
    let e = fresh
        .import_model("v4.json", &v.to_string())
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("model file v4.json: has a bad field: ")
            && e.contains(r#""ridge" is a parameter of the ridge readout, not of a "rls" one"#),
        "{e}"
    );
    assert_eq!(fresh.export_model().unwrap(), text, "what was loaded stays");
}

#[test]
fn a_model_trained_with_faults_records_them_and_its_import_shows_them() {
    let mut s = trained();
    let (config, options) = s.config();
    let (config, mut options) = (config.clone(), options.clone());
    options.train_with_faults = true;
    options.fault_kind = FaultKind::Frozen;
    options.fault_period = 400;
    s.set_config(config, options).unwrap();
    s.train(&mut |_| true).unwrap();
    let text = s.export_model().unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(
        v["training_faults"],
        serde_json::json!({"schedule": "paper", "kind": "frozen", "period": 400, "length": 100})
    );
    // A session whose controls say "no training faults" shows the model's after import.
    let mut fresh = trained();
    assert!(!fresh.config().1.train_with_faults);
    fresh.import_model("faulty.json", &text).unwrap();
    let shown = fresh.config().1;
    assert!(shown.train_with_faults);
    assert_eq!(
        (shown.fault_kind, shown.fault_period),
        (FaultKind::Frozen, 400)
    );
    // Training again without faults records that, too.
    let (config, options) = fresh.config();
    let (config, mut options) = (config.clone(), options.clone());
    options.train_with_faults = false;
    fresh.set_config(config, options).unwrap();
    fresh.train(&mut |_| true).unwrap();
    let (sensor, _) =
        echoleg::sensor::model::load("again.json", &fresh.export_model().unwrap()).unwrap();
    assert_eq!(sensor.training_faults, TrainingFaults::None);
}

#[test]
fn each_file_is_scored_beside_the_baselines_also_after_an_import() {
    let mut s = trained();
    let healthy = s.evaluate().unwrap();
    for f in &healthy.files {
        let b = &f.scores.baselines;
        let fir = b.fir.as_ref().unwrap();
        assert_eq!(fir.targets.len(), 2, "{}", f.name);
        assert!(b.linear.is_some() && b.static_knee.is_some(), "{}", f.name);
        assert!(fir.nmse.is_finite());
    }
    // A broken sensor reaches the baselines too: they read the same faulty inputs.
    let e = s.set_faults(vec![zero_on_input_0(0, 1500)]).unwrap();
    let nmse = |e: &echoleg::app::session::Evaluation| {
        e.files[1].scores.baselines.linear.as_ref().unwrap().nmse
    };
    assert!(
        nmse(&e) > nmse(&healthy),
        "{} vs {}",
        nmse(&e),
        nmse(&healthy)
    );
    // An imported model's baselines are fitted on the session's training rows as
    // training fits them: the same scores as after training.
    let text = s.export_model().unwrap();
    let mut fresh = trained();
    assert_eq!(fresh.import_model("m.json", &text).unwrap(), healthy);
}

#[test]
fn training_chooses_the_leak_rate_on_validation_and_the_config_shows_it() {
    use echoleg::sensor::Method;
    let s = trained();
    let e = s.evaluate().unwrap();
    let choice = e.choice.as_ref().expect("the default method chooses");
    let best = &choice.candidates[choice.chosen];
    assert!(choice.candidates.iter().all(|c| best.nmse <= c.nmse));
    // The session's configuration is the trained model's, with the choice in it.
    let (config, options) = s.config();
    assert_eq!(options.method, Method::Validated);
    assert_eq!(config.reservoir.leak_rate, best.leak_rate);
    assert_eq!(config.readout.direct_inputs, best.direct_inputs);
    // The model file records the choice, and its import repeats the method.
    let mut fresh = trained();
    let (config, mut options) = (config.clone(), options.clone());
    options.method = Method::AsGiven;
    fresh.set_config(config.clone(), options).unwrap();
    fresh
        .import_model("m.json", &s.export_model().unwrap())
        .unwrap();
    assert_eq!(fresh.evaluate().unwrap(), e);
    assert_eq!(fresh.config().1.method, Method::Validated);
    // As given: the configuration trains unchanged and nothing is chosen.
    let mut given = trained();
    let (mut config, mut options) = (config, given.config().1.clone());
    config.reservoir.leak_rate = 0.3;
    config.readout.direct_inputs = false;
    options.method = Method::AsGiven;
    given.set_config(config.clone(), options).unwrap();
    let e = given.train(&mut |_| true).unwrap();
    assert_eq!(e.choice, None);
    assert_eq!(given.config().0, &config);
}

#[test]
fn a_baselines_estimate_follows_the_faults_as_the_esns_does() {
    use echoleg::sensor::baselines::BaselineKind;
    let mut s = trained();
    let fitted = s.baselines();
    assert!(fitted.contains(&(BaselineKind::Linear, 1)), "{fitted:?}");
    let fir = s
        .baseline_series("other.csv", 0, BaselineKind::Fir)
        .unwrap();
    assert_eq!(fir.len(), 800);
    // In original units: its error over the scored rows is the RMSE the table reports.
    let truth = s.series("other.csv", 0, false).unwrap();
    let rmse = (fir[100..]
        .iter()
        .zip(&truth[100..])
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        / 700.0)
        .sqrt();
    let e = s.evaluate().unwrap();
    let reported = e.files[1].scores.baselines.fir.as_ref().unwrap().targets[0].rmse;
    assert!(
        (rmse - reported).abs() < 1e-9 * reported,
        "{rmse} vs {reported}"
    );
    // A broken sensor changes the FIR's estimate over its window only.
    s.set_faults(vec![zero_on_input_0(300, 400)]).unwrap();
    let faulty = s
        .baseline_series("other.csv", 0, BaselineKind::Fir)
        .unwrap();
    assert_eq!(faulty[..300], fir[..300]);
    assert_ne!(faulty[300..400], fir[300..400]);
    assert!(
        s.baseline_series("other.csv", 2, BaselineKind::Fir)
            .is_err()
    );
    assert!(s.baseline_series("nope.csv", 0, BaselineKind::Fir).is_err());
}

#[test]
fn the_pooled_baseline_scores_weigh_each_file_by_its_scored_rows() {
    // Over all files, an MSE is the files' MSEs weighted by their scored samples: for the
    // ESN's "All legs" line and for each baseline's beside it.
    let s = trained();
    let e = s.evaluate().unwrap();
    let weighted = |of: &dyn Fn(&echoleg::sensor::pipeline::EvalEntry) -> f64| {
        let n: usize = e.files.iter().map(|f| f.scores.samples).sum();
        e.files
            .iter()
            .map(|f| f.scores.samples as f64 * of(&f.scores))
            .sum::<f64>()
            / n as f64
    };
    assert!((e.mse - weighted(&|s| s.mse)).abs() < 1e-12 * e.mse.max(1.0));
    let pooled = [
        &e.baselines.fir,
        &e.baselines.linear,
        &e.baselines.static_knee,
    ];
    for (k, b) in pooled.iter().enumerate() {
        let b = b.as_ref().expect("every baseline fits these logs");
        let want = weighted(&|s| {
            [
                &s.baselines.fir,
                &s.baselines.linear,
                &s.baselines.static_knee,
            ][k]
                .as_ref()
                .unwrap()
                .mse
        });
        assert!(
            (b.mse - want).abs() < 1e-12,
            "baseline {k}: pooled MSE {} vs {want}",
            b.mse
        );
        assert_eq!(b.targets.len(), 2);
        assert!(b.nmse.is_finite() && b.pearson_r.is_finite());
    }
}

/// walk.csv trains, other.csv tests, and (when `val`) val.csv validates, under `method`.
fn with_validation(val: bool, method: echoleg::sensor::Method) -> Session {
    use echoleg::app::session::Role;
    let mut s = Session::new();
    s.load("walk.csv", log(1500, 0.0).as_bytes()).unwrap();
    s.load("other.csv", log(800, 1.0).as_bytes()).unwrap();
    s.set_file("other.csv", Role::Test, None).unwrap();
    if val {
        s.load("val.csv", log(600, 2.0).as_bytes()).unwrap();
        s.set_file("val.csv", Role::Validation, None).unwrap();
    }
    let (config, mut options) = {
        let (c, o) = s.config();
        (c.clone(), o.clone())
    };
    options.method = method;
    s.set_config(config, options).unwrap();
    s.train(&mut |_| true).unwrap();
    s
}

#[test]
fn a_validation_file_chooses_the_leak_rate_and_stays_out_of_the_test_scores() {
    use echoleg::sensor::Method;
    // Chosen on the validation file's rows after the washout, not on walk.csv's tail.
    let s = with_validation(true, Method::Validated);
    let ev = s.evaluate().unwrap();
    let washout = s.config().0.reservoir.washout;
    assert_eq!(ev.choice.as_ref().unwrap().rows, 600 - washout);
    assert_eq!(ev.files.len(), 3, "it is scored, per file");
    // With the parameters as given it changes nothing: no readout learns on it, and the
    // pooled scores are of the test data (walk.csv's tail and other.csv) only.
    let with = with_validation(true, Method::AsGiven).evaluate().unwrap();
    let without = with_validation(false, Method::AsGiven).evaluate().unwrap();
    assert_eq!(with.target_r, without.target_r);
    assert_eq!((with.mse, with.nmse), (without.mse, without.nmse));
    assert_eq!(with.files[1], without.files[1]);
    assert!(with.files.iter().any(|f| f.name == "val.csv"));
}

#[test]
fn a_log_of_several_runs_trains_each_from_zero_with_its_own_washout() {
    // Two recordings in one file: the time restarts at the second.
    let first = log(1500, 0.0);
    let second = log(1000, 1.0);
    let text = format!("{first}{}", second.split_once('\n').unwrap().1);
    let mut s = Session::new();
    let summary = s.load("two_runs.csv", text.as_bytes()).unwrap();
    assert_eq!(summary.name, "two_runs.csv · run 1");
    assert_eq!(summary.rows, 1500);
    let files = s.files();
    let names: Vec<&str> = files.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(names, ["two_runs.csv · run 1", "two_runs.csv · run 2"]);
    // Both runs train (each its first part), as the file would have.
    assert!(
        files
            .iter()
            .all(|f| f.role == echoleg::app::session::Role::Train)
    );
    s.train(&mut |_| true).unwrap();
    let ev = s.evaluate().unwrap();
    assert_eq!(ev.files.len(), 2);
    // Each run's held-out tail is scored on its own and pooled; the second run's 1000
    // samples split 800 / 200, its washout inside its own rows.
    assert_eq!(ev.files[1].scores.samples, 200);
    assert!(ev.pearson_r > 0.9 && ev.files.iter().all(|f| f.scores.pearson_r > 0.9));
    // The same rows as two files give the same model: the runs are files in all but name.
    let mut apart = Session::new();
    apart.load("a.csv", first.as_bytes()).unwrap();
    apart.load("b.csv", second.as_bytes()).unwrap();
    apart
        .set_file("b.csv", echoleg::app::session::Role::Train, None)
        .unwrap();
    apart.train(&mut |_| true).unwrap();
    let (a, b) = (apart.evaluate().unwrap(), ev);
    assert_eq!(a.files[1].scores.nmse, b.files[1].scores.nmse);
}

#[test]
fn each_targets_pooled_errors_are_in_its_own_units_and_agree_with_the_files() {
    let s = trained();
    let ev = s.evaluate().unwrap();
    let nt = ev.target_r.len();
    assert_eq!(ev.targets.len(), nt);
    for (i, t) in ev.targets.iter().enumerate() {
        // Pooled R is the one the page already shows beside it.
        assert!((t.pearson_r - ev.target_r[i]).abs() < 1e-12);
        assert!(t.rmse > 0.0 && t.rmse <= t.peak_abs_error && t.p95_abs_error <= t.peak_abs_error);
        // Pooled over files, the squared RMSE is the files' weighted by their samples.
        let (mut sum, mut n) = (0.0, 0usize);
        for f in &ev.files {
            sum += f.scores.targets[i].rmse.powi(2) * f.scores.samples as f64;
            n += f.scores.samples;
        }
        let pooled = (sum / n as f64).sqrt();
        assert!(
            (pooled - t.rmse).abs() < 1e-9 * t.rmse.max(1.0),
            "{pooled} vs {}",
            t.rmse
        );
        // No file's worst error is beyond the pooled peak.
        let worst = ev
            .files
            .iter()
            .map(|f| f.scores.targets[i].peak_abs_error)
            .fold(0.0, f64::max);
        assert_eq!(worst, t.peak_abs_error);
    }
}

#[test]
fn live_physics_baselines_estimate_what_their_batch_runs_do_on_a_simulated_log() {
    // The physics baselines read each leg's joint angles from the live row beside the
    // torques the ESN reads; stepped over a whole file they give its batch series.
    use echoleg::sensor::baselines::BaselineKind;
    use echoleg::sim::{SimParams, Simulator, csv_header, to_csv};
    let samples = Simulator::new(SimParams::default())
        .unwrap()
        .run(40.0)
        .unwrap();
    let text = to_csv(&samples, "flat");
    let mut s = Session::new();
    s.load("sim.csv", text.as_bytes()).unwrap();
    s.train(&mut |_| true).unwrap();
    let header: Vec<String> = csv_header().split(',').map(String::from).collect();
    // The live rows: every numeric column of the log (the terrain label left out).
    let columns: Vec<String> = header.iter().filter(|c| *c != "terrain").cloned().collect();
    s.live_start(&columns).unwrap();
    let kinds = [BaselineKind::Physics, BaselineKind::PhysicsGated];
    let targets = 4;
    let batch: Vec<Vec<Vec<f64>>> = kinds
        .iter()
        .map(|&k| {
            (0..targets)
                .map(|t| s.baseline_series("sim.csv", t, k).unwrap())
                .collect()
        })
        .collect();
    let mut gated_zero = 0;
    for (i, line) in text.lines().skip(1).enumerate() {
        let v: Vec<f64> = line
            .split(',')
            .zip(&header)
            .filter(|(_, h)| *h != "terrain")
            .map(|(x, _)| x.parse().unwrap())
            .collect();
        s.live_step(&v, &[]).unwrap();
        let live = s.live_baselines().unwrap();
        for (kind, series) in kinds.iter().zip(&batch) {
            let (_, est) = live.iter().find(|(k, _)| k == kind).expect("stepped live");
            for t in 0..targets {
                assert!(
                    (est[t] - series[t][i]).abs() < 1e-9 * (1.0 + series[t][i].abs()),
                    "{kind:?} target {t} row {i}: live {} batch {}",
                    est[t],
                    series[t][i]
                );
            }
            if *kind == BaselineKind::PhysicsGated {
                gated_zero += est.iter().filter(|v| **v == 0.0).count();
            }
        }
    }
    // The gate holds the swing legs at 0: about half of a trot's leg-samples.
    let all = samples.len() * targets;
    assert!(
        (all / 5..all * 4 / 5).contains(&gated_zero),
        "{gated_zero} of {all} gated to 0"
    );
}

#[test]
fn a_serial_csv_stream_steps_the_model_as_the_live_robot_does_and_names_a_bad_cell() {
    // The lines of a log as a microcontroller sends them, cut anywhere: each row's estimate
    // is the live robot's on the same row.
    let mut s = trained();
    let text = log(300, 2.0);
    s.live_start(&["t", "FL_knee_tau", "FR_knee_tau"].map(String::from))
        .unwrap();
    let want: Vec<Vec<f64>> = (text.lines().skip(1))
        .map(|line| {
            let v: Vec<f64> = line
                .split(',')
                .take(3)
                .map(|x| x.parse().unwrap())
                .collect();
            s.live_step(&v, &[]).unwrap()
        })
        .collect();
    let plan = s.serial_start("serial").unwrap();
    assert_eq!(plan.targets, ["FL_grf", "FR_grf"]);
    let mut rows = 0;
    let bytes = text.as_bytes();
    for chunk in bytes.chunks(29) {
        let update = s
            .link_serial(std::str::from_utf8(chunk).unwrap(), &[])
            .unwrap();
        assert!(update.errors.is_empty(), "{:?}", update.errors);
        rows += update.rows;
    }
    // The last row waits for the line after it.
    assert!(rows >= 299, "{rows} rows");
    let window = s.link_window().unwrap();
    let n = window[0].len();
    for (i, t) in window[0].iter().enumerate() {
        let k = (t / 0.05).round() as usize;
        assert_eq!(k, rows - n + i);
        for target in 0..2 {
            assert!(
                (window[1 + target][i] - want[k][target]).abs() < 1e-9,
                "row {k}: {} vs {}",
                window[1 + target][i],
                want[k][target]
            );
            // The measured force rides along from the same line.
            let measured: f64 = text
                .lines()
                .nth(1 + k)
                .unwrap()
                .split(',')
                .nth(3 + target)
                .unwrap()
                .parse()
                .unwrap();
            assert!((window[3 + target][i] - measured).abs() < 1e-9);
        }
    }
    // A model input that is not a number is named by line and column; the stream goes on.
    let update = s.link_serial("15.0,oops,0.5,1,1,flat\n", &[]).unwrap();
    assert_eq!(update.errors.len(), 1);
    assert!(
        update.errors[0].contains("serial: line 302: column 'FL_knee_tau'"),
        "{}",
        update.errors[0]
    );
    assert_eq!(update.counts.errors, 1);
    // No server to publish to.
    assert!(
        s.link_publish(true)
            .unwrap_err()
            .to_string()
            .contains("serial")
    );
}

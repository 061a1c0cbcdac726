//! Browser tests of the Wasm API (`wasm-pack test --headless --chrome`).
#![cfg(target_arch = "wasm32")]

#[cfg(feature = "bench")]
use echoleg::wasm::{Bench, ridge_sums};
use echoleg::wasm::{Simulation, WasmWorkbench, determinism_probe};
use wasm_bindgen::JsValue;
use wasm_bindgen_test::*;

mod common;
use common::log;

wasm_bindgen_test_configure!(run_in_browser);

fn get(v: &JsValue, key: &str) -> JsValue {
    js_sys::Reflect::get(v, &JsValue::from_str(key)).unwrap()
}

#[wasm_bindgen_test]
fn same_seed_same_model_as_native() {
    let pinned: Vec<f64> = serde_json::from_str(include_str!("fixtures/determinism.json")).unwrap();
    let v = determinism_probe(7, 2000).unwrap().to_vec();
    assert_eq!(v.len(), pinned.len());
    // Not just close: the kernels round the same operations the same way on both
    // targets, so every value has the same bits.
    for (i, (a, b)) in v.iter().zip(&pinned).enumerate() {
        assert_eq!(
            a.to_bits(),
            b.to_bits(),
            "value {i}: wasm {a} vs native {b}"
        );
    }
}

#[wasm_bindgen_test]
fn the_lessons_numbers_are_the_natives() {
    // Echo distances, memory capacity, the β curve and the heatmap's order on the shared
    // session, against the fixture tests/suite/lessons.rs pins natively.
    let pinned: Vec<f64> = serde_json::from_str(include_str!("fixtures/lessons.json")).unwrap();
    let v = common::lesson_numbers(&mut common::trained());
    common::assert_close(&v, &pinned);
}

/// The bench's clock is the browser's: each timed run is a finite, non-negative time.
#[cfg(feature = "bench")]
#[wasm_bindgen_test]
fn the_bench_times_its_kernels_by_the_browsers_clock() {
    let mut b = Bench::new(20, 300).unwrap();
    let t = b.timed("harvest", 3).unwrap().to_vec();
    assert_eq!(t.len(), 3);
    assert!(t.iter().all(|ms| ms.is_finite() && *ms >= 0.0), "{t:?}");
    assert_eq!(b.timed("ridge", 2).unwrap().length(), 2);
    assert!(b.timed("gemm", 1).is_err());
}

// The bench's bindings exist with `--features bench` (as `make test-wasm` builds them).
#[cfg(feature = "bench")]
#[wasm_bindgen_test]
fn ridge_in_two_halves_through_the_bindings_has_the_bits_of_one_worker() {
    // What www/bench does with a second worker, here in one: half 1 copied out, summed by
    // `ridgeSums`, added to half 0 by `ridgeFinish`.
    let mut b = Bench::new(30, 900).unwrap();
    assert!(
        b.half_states(1).is_err(),
        "before a harvest: an error, not a panic"
    );
    b.harvest().unwrap();
    let one = b.ridge_values().unwrap().to_vec();
    let (x, y) = (
        b.half_states(1).unwrap().to_vec(),
        b.half_targets(1).unwrap().to_vec(),
    );
    assert_eq!(
        (x.len(), y.len(), b.half_first_row(1).unwrap()),
        (450 * 30, 450 * 4, 450)
    );
    let sums = ridge_sums(&x, &y, 30, b.half_first_row(1).unwrap())
        .unwrap()
        .to_vec();
    assert!(
        b.ridge_finish(&sums).is_err(),
        "finish before the own half is an error"
    );
    b.ridge_half(0).unwrap();
    let two = b.ridge_finish(&sums).unwrap().to_vec();
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&one), bits(&two));
    b.ridge_half(0).unwrap();
    assert!(b.ridge_finish(&sums[..sums.len() - 1]).is_err());
}

#[wasm_bindgen_test]
fn session_trains_predicts_and_fault_changes_prediction() {
    let mut s = WasmWorkbench::new();
    let loaded = s.load_log("walk.csv", log(2000, 0.0).as_bytes()).unwrap();
    assert_eq!(get(&get(&loaded, "file"), "rows").as_f64(), Some(2000.0));
    let eval = s.train(None).unwrap();
    let r = get(&eval, "pearson_r").as_f64().unwrap();
    assert!(r > 0.95, "R = {r}");
    let pred = s.series("walk.csv", 0, true).unwrap();
    assert_eq!(pred.length(), 2000);
    // The FIR baseline's estimate, by its core name; an unknown name is an error.
    let fir = s
        .baseline_series("walk.csv", 0, JsValue::from_str("fir"))
        .unwrap();
    assert_eq!(fir.length(), 2000);
    assert!(
        s.baseline_series("walk.csv", 0, JsValue::from_str("arima"))
            .is_err()
    );
    let faults = js_sys::JSON::parse(r#"[{"channels": [0], "start": 1600, "end": 1800}]"#).unwrap();
    let faulted = s.set_faults(faults).unwrap();
    let r2 = get(&get(&faulted, "target_r"), "0").as_f64().unwrap();
    let r1 = get(&get(&eval, "target_r"), "0").as_f64().unwrap();
    assert!(r2 < r1, "fault on FL knee must hurt FL: {r2} vs {r1}");
}

#[wasm_bindgen_test]
fn a_log_of_other_columns_starts_a_dataset_and_the_first_keeps_its_model() {
    let mut s = WasmWorkbench::new();
    s.load_log("walk.csv", log(1500, 0.0).as_bytes()).unwrap();
    s.train(None).unwrap();
    let other = log(1500, 0.0).replace("FL_knee_tau", "front_left_knee_effort");
    let loaded = s.load_log("other.csv", other.as_bytes()).unwrap();
    assert_eq!(get(&loaded, "created").as_bool(), Some(true));
    assert_eq!(get(&loaded, "dataset").as_f64(), Some(1.0));
    // The new dataset is active, untrained, and holds only its own file.
    let snap = s.snapshot().unwrap();
    assert!(get(&snap, "evaluation").is_null());
    assert!(get(&snap, "inputNames").is_null());
    assert_eq!(js_sys::Array::from(&get(&snap, "files")).length(), 1);
    assert_eq!(get(&snap, "dataset").as_f64(), Some(1.0));
    s.select_dataset(0).unwrap();
    let snap = s.snapshot().unwrap();
    let datasets = js_sys::Array::from(&get(&snap, "datasets"));
    assert_eq!(datasets.length(), 2);
    assert_eq!(get(&datasets.get(0), "trained").as_bool(), Some(true));
    assert_eq!(get(&datasets.get(0), "active").as_bool(), Some(true));
    assert!(
        get(&snap, "evaluation").is_object(),
        "the first dataset's model stays"
    );
    // Every name the snapshot holds is classified, as the fault schedule reads it.
    let channels = get(&snap, "channels");
    assert_eq!(
        get(&get(&channels, "FL_knee_tau"), "leg")
            .as_string()
            .as_deref(),
        Some("FL")
    );
    assert!(s.select_dataset(7).is_err());
}

#[wasm_bindgen_test]
fn bad_file_is_a_js_error_and_keeps_state() {
    let mut s = WasmWorkbench::new();
    s.load_log("good.csv", log(500, 0.0).as_bytes()).unwrap();
    let bad = "t,FL_knee_tau,FR_knee_tau,FL_grf,FR_grf\n0,1,1,1,1\n1,NaN,1,1,1\n";
    let e: JsValue = s.load_log("bad.csv", bad.as_bytes()).unwrap_err().into();
    // The page tells errors apart by their kind, not their text.
    assert_eq!(get(&e, "kind").as_string().as_deref(), Some("cell"));
    let files = get(&s.snapshot().unwrap(), "files");
    let arr = js_sys::Array::from(&files);
    assert_eq!(arr.length(), 1);
    assert_eq!(
        get(&arr.get(0), "name").as_string().as_deref(),
        Some("good.csv")
    );
    assert!(s.load_log("empty.csv", b"").is_err());
    assert_eq!(
        js_sys::Array::from(&get(&s.snapshot().unwrap(), "files")).length(),
        arr.length()
    );
    // The page asks with a file's size before reading it: 5 GB does not fit in a u32.
    assert!(s.check_size("walk.csv", 100e6).is_ok());
    let e: JsValue = s.check_size("huge.csv", 5e9).unwrap_err().into();
    assert_eq!(
        get(&e, "message").as_string().as_deref(),
        Some("huge.csv: is larger than the 256 MB a log may have (5000000000 bytes)")
    );
    // Model files have their own limit, read by the page from the core as every limit is.
    let e: JsValue = s.check_model_size("m.json", 5e9).unwrap_err().into();
    assert_eq!(
        get(&e, "message").as_string().as_deref(),
        Some(
            "model file m.json: is larger than the 32 MB a model file may have (5000000000 bytes)"
        )
    );
    // The page classifies columns with the core's one classifier.
    let names: Vec<String> = ["front_left_knee_tau", "RR_calf_joint", "x"]
        .map(String::from)
        .to_vec();
    let ch = js_sys::Array::from(&WasmWorkbench::classify_columns(names).unwrap());
    assert_eq!(get(&ch.get(0), "leg").as_string().as_deref(), Some("FL"));
    assert_eq!(
        get(&ch.get(0), "joint").as_string().as_deref(),
        Some("knee")
    );
    assert_eq!(get(&ch.get(1), "leg").as_string().as_deref(), Some("HR"));
    assert!(get(&ch.get(2), "leg").is_null());
    let limits = WasmWorkbench::limits().unwrap();
    assert_eq!(
        get(&limits, "model_bytes").as_f64(),
        Some(32.0 * 1024.0 * 1024.0)
    );
    assert_eq!(get(&limits, "inputs").as_f64(), Some(500.0));
}

#[wasm_bindgen_test]
fn model_round_trip_gives_same_predictions() {
    let mut s = WasmWorkbench::new();
    s.load_log("walk.csv", log(1500, 0.0).as_bytes()).unwrap();
    s.train(None).unwrap();
    let text = s.export_model().unwrap();
    let mut t = WasmWorkbench::new();
    t.load_log("walk.csv", log(1500, 0.0).as_bytes()).unwrap();
    t.import_model("m.json", &text).unwrap();
    let a = s.series("walk.csv", 1, true).unwrap().to_vec();
    let b = t.series("walk.csv", 1, true).unwrap().to_vec();
    assert_eq!(a, b);
    assert!(
        t.import_model("broken.json", "{\"format\": \"echoleg-model\"")
            .is_err()
    );
    assert_eq!(t.series("walk.csv", 1, true).unwrap().to_vec(), b);
}

#[wasm_bindgen_test]
fn eigenvalues_lie_within_the_spectral_radius() {
    let s = WasmWorkbench::new();
    let ev = s.eigenvalues().unwrap().to_vec();
    assert_eq!(ev.len(), 200);
    let rmax = ev.chunks(2).map(|c| c[0].hypot(c[1])).fold(0.0, f64::max);
    assert!((rmax - 0.95).abs() < 1e-9, "{rmax}");
}

/// The simulator in Wasm gives the same first 200 samples, byte for byte, as natively
/// (the fixture is written by `tests/suite/sim_physics.rs`).
#[wasm_bindgen_test]
fn simulator_matches_native_first_200_samples() {
    let mut sim = Simulation::new(0.0, 1).unwrap();
    let csv = sim.csv(200).unwrap();
    assert_eq!(csv, include_str!("fixtures/sim_flat_seed1_200.csv"));
}

/// The live API: one tick gives the 31 logged numbers; the pose 27 (43 in 3D), the feet on
/// the ground.
#[wasm_bindgen_test]
fn simulator_ticks_and_poses_for_the_page() {
    let mut sim = Simulation::new(5.0, 3).unwrap();
    assert_eq!(Simulation::header().len(), 32);
    let row = sim.tick().unwrap().to_vec();
    assert_eq!(row.len(), 31);
    let grf: f64 = row[25..29].iter().sum();
    assert!(grf > 5.0 && grf < 60.0, "ΣGRF {grf}");
    let pose = sim.pose().to_vec();
    assert_eq!(pose.len(), 27);
    let lowest_foot = (0..4)
        .map(|l| pose[3 + l * 6 + 5])
        .fold(f64::INFINITY, f64::min);
    assert!(lowest_foot.abs() < 0.03, "lowest foot at y = {lowest_foot}");
    // The 3D pose is the same points with z, after the trunk's centre and rotation.
    let pose3d = sim.pose3d().to_vec();
    assert_eq!(pose3d.len(), 43);
    for k in 0..12 {
        assert_eq!(pose[3 + 2 * k..5 + 2 * k], pose3d[7 + 3 * k..9 + 3 * k]);
    }
    assert_eq!(sim.body().to_vec(), [0.30, 0.06, 0.175, 0.012]);
}

#[wasm_bindgen_test]
fn live_estimates_follow_the_simulated_robot() {
    let mut sim = Simulation::new(0.0, 4).unwrap();
    let csv = sim.csv(600).unwrap();
    let mut s = WasmWorkbench::new();
    s.load_log("sim.csv", csv.as_bytes()).unwrap();
    s.train(None).unwrap();
    let none = || JsValue::from(js_sys::Array::new());
    assert!(s.live_step(&[0.0; 31], none()).is_err(), "not started yet");
    s.live_start(Simulation::tick_columns()).unwrap();
    let (mut err, mut n) = (0.0, 0.0);
    for k in 0..200 {
        let row = sim.tick().unwrap().to_vec();
        let est = s.live_step(&row, none()).unwrap().to_vec();
        assert_eq!(
            est.len(),
            4,
            "four GRFs (the log is all flat: no terrain readout)"
        );
        // The sample's flags as the page reads them: warming up for the washout's 100.
        let status = s.live_status().unwrap();
        assert_eq!(
            get(&status, "warmup").as_bool(),
            Some(k < 100),
            "sample {k}"
        );
        assert_eq!(js_sys::Array::from(&get(&status, "contact")).length(), 4);
        if k >= 100 {
            for l in 0..4 {
                err += (est[l] - row[25 + l]).abs();
                n += 1.0;
            }
        }
    }
    let mae = err / n;
    assert!(mae < 2.5, "mean |ESN − physics| = {mae} N");
    // A broken sensor, named as the page names it, moves the estimate; an unknown kind is
    // refused by name.
    let row = sim.tick().unwrap().to_vec();
    let fault = |kind: &str| -> JsValue {
        let pair = js_sys::Array::of2(&JsValue::from(3), &JsValue::from_str(kind));
        js_sys::Array::of1(&pair).into()
    };
    assert!(s.live_step(&row, fault("zero")).is_ok());
    let e: JsValue = s.live_step(&row, fault("broken")).unwrap_err().into();
    let msg = get(&e, "message").as_string().unwrap();
    assert!(msg.contains("broken"), "{msg}");
    let kinds = WasmWorkbench::fault_kinds().unwrap();
    assert_eq!(js_sys::Array::from(&kinds).length(), 5);
}

#[wasm_bindgen_test]
fn a_readout_config_from_javascript_holds_only_its_rules_parameters() {
    // What the page sends: each rule's defaults from the core, a rule's own fields only.
    let defaults = js_sys::Array::from(&WasmWorkbench::readout_defaults().unwrap());
    let kinds: Vec<_> = defaults
        .iter()
        .map(|d| get(&d, "kind").as_string().unwrap())
        .collect();
    assert_eq!(kinds, ["rls", "ridge"]);
    assert_eq!(get(&defaults.get(1), "ridge").as_f64(), Some(1e-6));
    assert!(get(&defaults.get(1), "forgetting").is_undefined());
    let options =
        serde_wasm_bindgen::to_value(&echoleg::app::session::TrainOptions::default()).unwrap();
    let config =
        |readout: &str| js_sys::JSON::parse(&format!(r#"{{"readout": {readout}}}"#)).unwrap();
    let mut s = WasmWorkbench::new();
    s.set_config(
        config(r#"{"kind": "ridge", "ridge": 0.01}"#),
        options.clone(),
    )
    .unwrap();
    let e: JsValue = s
        .set_config(
            config(r#"{"kind": "ridge", "ridge": 0.01, "forgetting": 1}"#),
            options,
        )
        .unwrap_err()
        .into();
    let msg = get(&e, "message").as_string().unwrap();
    assert!(
        msg.contains(r#""forgetting" is a parameter of the RLS readout"#),
        "{msg}"
    );
}

/// A JointState of `names` with efforts `tau`, stamped `ns`, as CDR (little-endian).
fn joint_state(ns: u64, names: &[String], tau: &[f64]) -> Vec<u8> {
    use re_cdr::{CdrWriter, LittleEndian};
    let mut body = Vec::new();
    {
        let mut w: CdrWriter<'_, LittleEndian> = CdrWriter::new(&mut body);
        w.write_i32((ns / 1_000_000_000) as i32);
        w.write_u32((ns % 1_000_000_000) as u32);
        w.write_string("base");
        w.write_sequence_length(names.len());
        for n in names {
            w.write_string(n);
        }
        for x in [&[][..], &[], tau] {
            w.write_sequence_length(x.len());
            for &v in x {
                w.write_f64(v);
            }
        }
    }
    let mut p = vec![0, 1, 0, 0];
    p.extend(body);
    p
}

#[wasm_bindgen_test]
fn a_robot_link_steps_the_model_as_the_live_robot_does() {
    // The simulated robot's torques as a foxglove_bridge would stream them: one JointState
    // topic at 20 Hz, joints named so that their efforts are the model's input columns.
    let mut sim = Simulation::new(0.0, 4).unwrap();
    let csv = sim.csv(600).unwrap();
    let mut s = WasmWorkbench::new();
    s.load_log("sim.csv", csv.as_bytes()).unwrap();
    s.train(None).unwrap();
    let columns = Simulation::tick_columns();
    let joints: Vec<String> = columns
        .iter()
        .filter_map(|c| c.strip_suffix("_tau").map(String::from))
        .collect();
    let tau_at: Vec<usize> = joints
        .iter()
        .map(|j| {
            columns
                .iter()
                .position(|c| *c == format!("{j}_tau"))
                .unwrap()
        })
        .collect();
    s.link_start().unwrap();
    let schema = "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort\n================================================================================\nMSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id";
    let advertise = serde_json::json!({ "op": "advertise", "channels": [{ "id": 4, "topic": "/joint_states", "encoding": "cdr", "schemaName": "sensor_msgs/msg/JointState", "schema": schema }] });
    s.link_text(&advertise.to_string()).unwrap();
    let sub = s.link_subscribe().unwrap().unwrap();
    assert!(sub.contains(r#""channelId":4"#), "{sub}");
    assert!(s.link_subscribe().unwrap().is_none(), "subscribed once");
    let none = || JsValue::from(js_sys::Array::new());
    let rows: Vec<Vec<f64>> = (0..200).map(|_| sim.tick().unwrap().to_vec()).collect();
    let mut streamed = Vec::new();
    for (k, row) in rows.iter().enumerate() {
        let tau: Vec<f64> = tau_at.iter().map(|&i| row[i]).collect();
        let mut frame = vec![0x01];
        frame.extend(0u32.to_le_bytes());
        frame.extend((k as u64 * 50_000_000).to_le_bytes());
        frame.extend(joint_state(
            1_000_000_000 + k as u64 * 50_000_000,
            &joints,
            &tau,
        ));
        streamed.extend(s.link_binary(&frame, none()).unwrap().to_vec());
    }
    // Each message completes its row: [t, 4 estimates, 4 measured (none streamed: NaN)].
    assert_eq!(streamed.len(), 200 * 9);
    let counts = s.link_counts().unwrap();
    assert_eq!(get(&counts, "rows").as_f64(), Some(200.0));
    // The same rows through the simulated robot's live step give the same estimates.
    s.live_start(columns).unwrap();
    for (k, row) in rows.iter().enumerate() {
        let est = s.live_step(row, none()).unwrap().to_vec();
        let link = &streamed[k * 9..(k + 1) * 9];
        assert!(
            (link[0] - k as f64 * 0.05).abs() < 1e-9,
            "row {k} at {}",
            link[0]
        );
        for l in 0..4 {
            assert!(
                (link[1 + l] - est[l]).abs() < 1e-9,
                "row {k} leg {l}: {} vs {}",
                link[1 + l],
                est[l]
            );
            assert!(link[5 + l].is_nan());
        }
    }
    // A hostile frame is a JS error naming it, and the link goes on.
    let e: JsValue = s.link_binary(&[0x09], none()).unwrap_err().into();
    assert!(
        get(&e, "message")
            .as_string()
            .unwrap()
            .contains("opcode 0x09")
    );
    s.link_stop();
    assert!(s.link_counts().is_err());
}

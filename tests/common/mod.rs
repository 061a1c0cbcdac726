//! Helpers shared by the native and the browser tests.

/// A small gait-like log: two legs' torques drive rectified GRFs.
pub fn log(rows: usize, phase: f64) -> String {
    let mut s = String::from("t,FL_knee_tau,FR_knee_tau,FL_grf,FR_grf,terrain\n");
    for i in 0..rows {
        let p = i as f64 * 0.5 + phase;
        let (a, b) = (p.sin(), (p + std::f64::consts::PI).sin());
        s += &format!(
            "{},{:.6},{:.6},{:.6},{:.6},flat\n",
            i as f64 * 0.05,
            a,
            b,
            10.0 * a.max(0.0),
            10.0 * b.max(0.0)
        );
    }
    s
}

/// A session trained on `walk.csv` (1 500 rows) with `other.csv` (800 rows) as a test file.
// Not every test crate that includes this module trains a session.
#[allow(dead_code)]
pub fn trained() -> echoleg::app::session::Session {
    use echoleg::app::session::{Role, Session};
    let mut s = Session::new();
    s.load("walk.csv", log(1500, 0.0).as_bytes()).unwrap();
    s.load("other.csv", log(800, 1.0).as_bytes()).unwrap();
    s.set_file("other.csv", Role::Test, None).unwrap();
    s.train(&mut |_| true).unwrap();
    s
}

/// The lessons' numbers on the [`trained`] session, for the native fixture and the browser:
/// echo distances, memory capacity, the β curve and the heatmap's unit order.
// Not every test crate that includes this module uses it.
#[allow(dead_code)]
pub fn lesson_numbers(s: &mut echoleg::app::session::Session) -> Vec<f64> {
    let mut v: Vec<f64> = s
        .echo_distance("walk.csv", 0.95, 0.3, 300, 1)
        .unwrap()
        .into_iter()
        .step_by(10)
        .collect();
    let mc = s.memory_capacity(0.95, 0.3, 0, 20, 1000, 1).unwrap();
    v.extend(&mc.by_delay);
    v.push(mc.total);
    let c = s.beta_curve(&[1e-6, 1e-2, 1.0]).unwrap();
    v.extend(c.train_nmse.iter().chain(&c.test_nmse));
    v.extend(
        s.rhythm_view("walk.csv", 100, 120)
            .unwrap()
            .order
            .iter()
            .take(10)
            .map(|&u| u as f64),
    );
    v
}

/// Checks `v` against the pinned values in `tests/fixtures/<name>` to 1e-12 (relative,
/// absolute below 1); `ECHOLEG_BLESS=1` rewrites the fixture first. `tests/web.rs` checks
/// the browser's values against the same files.
#[cfg(not(target_arch = "wasm32"))]
#[allow(dead_code)]
pub fn assert_pinned(name: &str, v: &[f64]) {
    let path = format!("{}/tests/fixtures/{name}", env!("CARGO_MANIFEST_DIR"));
    if std::env::var("ECHOLEG_BLESS").is_ok() {
        std::fs::write(&path, serde_json::to_string(v).unwrap()).unwrap();
    }
    let pinned: Vec<f64> = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_close(v, &pinned);
}

/// `v` equals `pinned` value by value to 1e-12 (relative, absolute below 1).
#[allow(dead_code)]
pub fn assert_close(v: &[f64], pinned: &[f64]) {
    assert_eq!(v.len(), pinned.len());
    for (i, (a, b)) in v.iter().zip(pinned).enumerate() {
        assert!(
            (a - b).abs() <= 1e-12 * b.abs().max(1.0),
            "value {i}: {a} vs pinned {b}"
        );
    }
}

/// A shipped log (`www/data/<name>.csv.gz`), unpacked.
#[cfg(not(target_arch = "wasm32"))]
#[allow(dead_code)]
pub fn shipped(name: &str) -> Vec<u8> {
    use std::io::Read;
    let path = format!("{}/www/data/{name}.csv.gz", env!("CARGO_MANIFEST_DIR"));
    let mut out = Vec::new();
    flate2::read::GzDecoder::new(std::fs::File::open(path).unwrap())
        .read_to_end(&mut out)
        .unwrap();
    out
}

/// The page's default session: the three shipped logs (flat trains, the slopes test), the
/// 8 Hip2 + Knee inputs in the files' column order, `units` units, trained by `method`.
#[cfg(not(target_arch = "wasm32"))]
#[allow(dead_code)]
pub fn page_session(
    units: usize,
    method: echoleg::sensor::Method,
) -> echoleg::app::session::Session {
    page_session_with(units, method, |_| {})
}

/// [`page_session`] with `change` applied to its configuration before training.
#[cfg(not(target_arch = "wasm32"))]
#[allow(dead_code)]
pub fn page_session_with(
    units: usize,
    method: echoleg::sensor::Method,
    change: impl FnOnce(&mut echoleg::sensor::pipeline::TrainConfig),
) -> echoleg::app::session::Session {
    use echoleg::app::session::{Role, Session};
    let mut s = Session::new();
    for name in ["flat", "uphill", "downhill"] {
        s.load(&format!("{name}.csv"), &shipped(name)).unwrap();
    }
    let mut mapping = s.mapping().clone();
    mapping.inputs = ["FL", "FR", "HL", "HR"]
        .iter()
        .flat_map(|leg| [format!("{leg}_hip2_tau"), format!("{leg}_knee_tau")])
        .collect();
    s.set_mapping(mapping).unwrap();
    s.set_file("uphill.csv", Role::Test, None).unwrap();
    s.set_file("downhill.csv", Role::Test, None).unwrap();
    let (config, options) = s.config();
    let (mut config, mut options) = (config.clone(), options.clone());
    config.reservoir.units = units;
    change(&mut config);
    options.method = method;
    s.set_config(config, options).unwrap();
    s.train(&mut |_| true).unwrap();
    s
}

/// Runs the echoleg binary: (success, stdout, stderr).
#[cfg(not(target_arch = "wasm32"))]
#[allow(dead_code)]
pub fn echoleg(args: &[&str]) -> (bool, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_echoleg"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

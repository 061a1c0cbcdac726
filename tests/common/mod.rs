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

//! Diagnostic: how far the trunk moves and the feet slip in stance over 20 s.
//! `cargo run --release --example slip -- SLOPE_DEG [STRIDE_M]`
use echoleg::sim::{SimParams, Simulator};
fn main() {
    let arg = |i: usize, d: f64| {
        std::env::args()
            .nth(i)
            .and_then(|s| s.parse().ok())
            .unwrap_or(d)
    };
    let mut p = SimParams {
        slope_deg: arg(1, 5.0),
        ..Default::default()
    };
    p.gait.stride = arg(2, p.gait.stride);
    let mut sim = Simulator::new(p).expect("simulator");
    let mut last: [Option<f64>; 4] = [None; 4];
    let mut slip = [0.0; 4];
    let x0 = sim.pose().trunk[0];
    for _ in 0..400 {
        let s = sim.sample().expect("sample");
        let pose = sim.pose();
        for l in 0..4 {
            let fx = pose.legs[l][2][0];
            if s.grf[l] > 3.0 {
                if let Some(lx) = last[l] {
                    slip[l] += fx - lx;
                }
                last[l] = Some(fx);
            } else {
                last[l] = None;
            }
        }
    }
    println!(
        "trunk moved {:.3} m, yaw {:.3} rad; stance foot slip (m) {:.3?}",
        sim.pose().trunk[0] - x0,
        sim.yaw(),
        slip
    );
}

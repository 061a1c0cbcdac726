//! Writes `docs/gait.svg`: 4 s of flat trotting (after settling), the four legs' GRFs and
//! the front right leg's torques, straight from the simulator, drawn with the same
//! chart as `echoleg reproduce` (`reproduction::report::line_svg`), one above the other.
//! `cargo run --release --example gait_svg -- [OUT.svg]`
use echoleg::reproduction::report::line_svg;
use echoleg::sim::{SimParams, Simulator};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out_path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "docs/gait.svg".into());
    let params = SimParams::default();
    let seed = params.seed;
    let mut sim = Simulator::new(params)?;
    sim.run(10.0)?; // stand up and settle into the trot
    let s = sim.run(4.0)?;
    let dt = s.get(1).map_or(0.05, |b| b.t - s[0].t);
    let grf: Vec<Vec<f64>> = (0..4)
        .map(|l| s.iter().map(|x| x.grf[l]).collect())
        .collect();
    let tau: Vec<Vec<f64>> = (0..3)
        .map(|j| s.iter().map(|x| x.tau[1][j]).collect())
        .collect();
    let legs = ["FL", "FR", "HL", "HR"];
    let colors = ["#0072B2", "#E69F00", "#009E73", "#D55E00"];
    let grf_series: Vec<(&str, &str, &[f64])> = (0..4)
        .map(|l| (legs[l], colors[l], grf[l].as_slice()))
        .collect();
    let joints = ["FR hip1", "FR hip2", "FR knee"];
    let tau_series: Vec<(&str, &str, &[f64])> = (0..3)
        .map(|j| {
            (
                joints[j],
                ["#999999", "#CC79A7", "#D55E00"][j],
                tau[j].as_slice(),
            )
        })
        .collect();
    let title =
        format!("Simulated trot on flat ground (echoleg simulate, seed {seed}): 4 s, 20 Hz");
    let top = line_svg(&title, "normal GRF (N)", &grf_series, None, dt);
    let bottom = line_svg(
        "Front right leg's joint torques",
        "torque (N·m)",
        &tau_series,
        None,
        dt,
    );
    // The two 760 × 300 charts stacked, each a nested <svg> placed by its y.
    let svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"760\" height=\"600\">\n{}{}</svg>\n",
        top.replacen("<svg ", "<svg y=\"0\" ", 1),
        bottom.replacen("<svg ", "<svg y=\"300\" ", 1)
    );
    std::fs::write(&out_path, svg).map_err(|e| format!("{out_path}: {e}"))?;
    println!("wrote {out_path}");
    Ok(())
}

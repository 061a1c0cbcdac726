//! `echoleg simulate`: Simulate the quadruped trotting and write a canonical gait log.

use std::path::PathBuf;

use echoleg::Result;
use echoleg::sim::{SimParams, Simulator};

use crate::io::write_file;

/// Simulate the quadruped trotting and write a canonical gait log.
#[derive(clap::Args)]
pub struct Args {
    /// flat, uphill (+5°), downhill (−5°) or a slope in degrees.
    #[arg(long, default_value = "flat", allow_hyphen_values = true)]
    pub terrain: String,
    /// Seconds of logged walking.
    #[arg(long, default_value_t = 60.0)]
    pub seconds: f64,
    /// Seed of the run.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output CSV file.
    #[arg(long)]
    pub out: PathBuf,
    /// Sensor noise on logged torques (N·m, sd).
    #[arg(long, default_value_t = 0.0)]
    pub torque_noise: f64,
    /// Solver substeps per 2 ms physics step (4 is rapier's default: slower, a little
    /// more accurate; docs/simulator.md measures both).
    #[arg(long, default_value_t = 2)]
    pub substeps: usize,
    /// Another robot: the trunk's mass in kg (default robot's: 1.78).
    #[arg(long)]
    pub trunk_mass: Option<f64>,
    /// Another robot: leg lengths (and standing height, stride, lift) × this.
    #[arg(long)]
    pub leg_scale: Option<f64>,
    /// Another robot: the gait's frequency in Hz (default 1).
    #[arg(long)]
    pub gait_hz: Option<f64>,
    /// Another robot: the servos' PD gains × this.
    #[arg(long)]
    pub gain_scale: Option<f64>,
}

/// Walks the robot and writes its log.
pub fn run(args: Args) -> Result<()> {
    let Args {
        terrain,
        seconds,
        seed,
        out,
        torque_noise,
        substeps,
        trunk_mass,
        leg_scale,
        gait_hz,
        gain_scale,
    } = args;
    let d = echoleg::sim::RobotVariant::default();
    let variant = echoleg::sim::RobotVariant {
        trunk_mass: trunk_mass.unwrap_or(d.trunk_mass),
        leg_scale: leg_scale.unwrap_or(d.leg_scale),
        gait_hz: gait_hz.unwrap_or(d.gait_hz),
        gain_scale: gain_scale.unwrap_or(d.gain_scale),
    };
    let slope = echoleg::sim::slope_of(&terrain)?;
    let params = variant.apply(SimParams {
        slope_deg: slope,
        seed,
        torque_noise,
        substeps,
        ..Default::default()
    })?;
    let mut sim = Simulator::new(params)?;
    let samples = sim.run(seconds)?;
    let text = echoleg::sim::to_csv(&samples, echoleg::sim::terrain_label(slope));
    write_file(&out, &text)?;
    eprintln!(
        "wrote {} samples ({seconds} s, slope {slope}°) to {}",
        samples.len(),
        out.display()
    );
    Ok(())
}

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
    /// Samples a second: each is the mean of its 2 ms physics steps, so 500 logs every step
    /// (a controller's loop) and 20, the default, their means over 50 ms.
    #[arg(long, default_value_t = 20.0)]
    pub sample_rate: f64,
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

/// The simulator's parameters the arguments ask for: the default robot with the variant's
/// changes, on the terrain named; out-of-range values are refused by the core's checks.
impl TryFrom<&Args> for SimParams {
    type Error = echoleg::Error;

    fn try_from(args: &Args) -> Result<Self> {
        let d = echoleg::sim::RobotVariant::default();
        let variant = echoleg::sim::RobotVariant {
            trunk_mass: args.trunk_mass.unwrap_or(d.trunk_mass),
            leg_scale: args.leg_scale.unwrap_or(d.leg_scale),
            gait_hz: args.gait_hz.unwrap_or(d.gait_hz),
            gain_scale: args.gain_scale.unwrap_or(d.gain_scale),
        };
        variant.apply(SimParams {
            slope_deg: echoleg::sim::slope_of(&args.terrain)?,
            seed: args.seed,
            torque_noise: args.torque_noise,
            substeps: args.substeps,
            sample_period: 1.0 / args.sample_rate,
            ..Default::default()
        })
    }
}

/// Walks the robot and writes its log.
pub fn run(args: Args) -> Result<()> {
    let params = SimParams::try_from(&args)?;
    let (seconds, out, slope) = (args.seconds, args.out, params.slope_deg);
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

//! The paper's protocol, each number once: how data are split, how faults are scheduled,
//! how the terrain output is filtered and windowed. Table 1's network itself is the default
//! of [`crate::esn::ReservoirParams`] and [`crate::esn::ReadoutParams`]; everything else
//! that `echoleg reproduce`, the session and the page take from the paper is here.
//!
//! | Name | Value | Where in the paper |
//! |---|---|---|
//! | [`SAMPLE_RATE`] | 20 Hz | data every 50 ms |
//! | [`TRAIN_SPLIT`] | 0.8 | train on 80 % of the flat log |
//! | [`FAULT_PERIOD`], [`FAULT_LENGTH`] | 500, 100 samples | training faults: 100 samples once every 500, legs in turn |
//! | [`TEST_FAULT_LENGTH`] | 200 samples | test fault: the front right leg, ~6 steps |
//! | [`TERRAIN_FILTER_ORDER`], [`TERRAIN_FILTER_HZ`] | 5, 0.5 Hz | Butterworth low-pass on the terrain output |
//! | [`TERRAIN_WINDOW`] | 100 samples | each window gets the class nearest its mean output |
//! | [`REAL_ROBOT_FILTER_ORDER`], [`REAL_ROBOT_FILTER_HZ`] | 5, 1.5 Hz | §3.2: Butterworth on the motor currents |
//! | [`REAL_ROBOT_UNITS`] | 15 | §3.2: the real robot's network |
//! | [`SLOPE_DEG`] | 5° | the uphill and downhill logs' slope |

// A leaf: constants and their checks, imported by everything that follows the paper.
use crate::error::Result;

/// Samples per second of the paper's logs (and the simulator's).
pub const SAMPLE_RATE: f64 = 20.0;
/// Fraction of a training log that trains; the rest is held out.
pub const TRAIN_SPLIT: f64 = 0.8;
/// Training faults: one every this many samples.
pub const FAULT_PERIOD: usize = 500;
/// Training faults: each this many samples long.
pub const FAULT_LENGTH: usize = 100;
/// The test fault's length (front right leg).
pub const TEST_FAULT_LENGTH: usize = 200;
/// Order of the Butterworth low-pass on the terrain output.
pub const TERRAIN_FILTER_ORDER: usize = 5;
/// Cutoff of that low-pass.
pub const TERRAIN_FILTER_HZ: f64 = 0.5;
/// Samples in one terrain classification window.
pub const TERRAIN_WINDOW: usize = 100;
/// §3.2: order of the Butterworth on the real robot's motor currents.
pub const REAL_ROBOT_FILTER_ORDER: usize = 5;
/// §3.2: cutoff of that Butterworth.
pub const REAL_ROBOT_FILTER_HZ: f64 = 1.5;
/// §3.2: units of the real robot's network.
pub const REAL_ROBOT_UNITS: usize = 15;
/// The slope of the uphill (+) and downhill (−) logs, degrees.
pub const SLOPE_DEG: f64 = 5.0;

/// Refuses a sample rate the terrain filter cannot be designed for: at most four times
/// its cutoff, or not a finite number.
pub fn check_sample_rate(fs: f64) -> Result<()> {
    let floor = 4.0 * TERRAIN_FILTER_HZ;
    if fs.is_finite() && fs > floor {
        return Ok(());
    }
    Err(crate::error::Error::param(
        "sample_rate",
        fs,
        format!("must be above {floor} Hz (the terrain filter cuts at {TERRAIN_FILTER_HZ} Hz)"),
    ))
}

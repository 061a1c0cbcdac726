//! What running a sensor over a sequence gives ([`Run`]), and where a split fraction cuts
//! a sequence ([`split_point`]): the two things the baselines and the validated choice
//! need of a run, below the pipeline that makes them.

use crate::error::{Error, Result};

/// The outcome of running a sensor over one sequence.
#[derive(Debug, Clone, Default)]
pub struct Run {
    /// Reservoir states, T × N.
    pub states: Vec<f32>,
    /// Readout features, T × F (f32 values, see [`crate::esn::Feature`]).
    pub features: Vec<f32>,
    /// Normalised inputs after faults, T × inputs.
    pub inputs: Vec<f64>,
    /// Predictions in normalised units, T × targets.
    pub prediction: Vec<f64>,
    /// Truth in normalised units, T × targets.
    pub truth: Vec<f64>,
    /// Each target's leg's sagittal joints in original units, T × targets × 4 (Hip2 τ,
    /// Knee τ, Hip2 q, Knee q; a torque that is an input as the sensor read it, faults
    /// included): what the physics baseline reads. Empty where a target's leg has none.
    pub joints: Vec<f64>,
}

/// Number of training rows for a split fraction.
pub fn split_point(len: usize, split: f64) -> Result<usize> {
    if !(split.is_finite() && split > 0.0 && split <= 1.0) {
        return Err(Error::param("split", split, "must be in (0, 1]"));
    }
    Ok(((len as f64) * split).floor() as usize)
}

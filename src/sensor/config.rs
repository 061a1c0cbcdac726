//! [`TrainConfig`]: every hyperparameter of a trained model, apart from the data.

use serde::{Deserialize, Serialize};
use ts_rs::TS;

use super::physics::LegGeometry;
use super::warm_up::{WarmUp, WarmUpRule};
use crate::data::filter::InputFilter;
use crate::data::normalize::Scaling;
use crate::esn::{ReadoutParams, ReservoirParams};

/// Everything that decides a trained model apart from the data.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default, TS)]
#[serde(default)]
pub struct TrainConfig {
    /// Reservoir hyperparameters.
    pub reservoir: ReservoirParams,
    /// Readout hyperparameters.
    pub readout: ReadoutParams,
    /// Input and target scaling (min–max to [0, 1] as in the paper).
    pub scaling: Scaling,
    /// A causal low-pass on every input before it is scaled (none: the inputs as logged).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub input_filter: Option<InputFilter>,
    /// How each run starts: its washout dropped, or its opening cycle replayed first
    /// ([`WarmUp`]; model files before it read `auto`, which drops the washout of every
    /// run at least four washouts long, as they did).
    pub warm_up: WarmUp,
    /// The legs' segments the physics baseline reads the joints with (none: fitted on the
    /// training rows, [`super::physics`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[ts(optional)]
    pub leg_lengths: Option<LegGeometry>,
}

impl TrainConfig {
    /// The warm-up applied to each run ([`WarmUpRule`]).
    pub fn warm_up_rule(&self) -> WarmUpRule {
        WarmUpRule {
            mode: self.warm_up,
            washout: self.reservoir.washout,
        }
    }
}

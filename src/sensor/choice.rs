//! echoleg's default method: Table 1's network with its leak rate and direct
//! input-to-readout connections chosen on validation rows of the training part, as the FIR
//! baseline's window is. The paper fixes leak 0.3 and reads the states only (its eq. 2);
//! against a linear filter of equal memory that network loses on the simulator's slopes
//! (docs/RESULTS.md), while the chosen one wins. The test data never choose anything.
//!
//! This module is the record: the [`Method`] asked for and the [`Choice`] made, which a
//! trained sensor and its model file carry. The search that makes it is
//! [`super::validation`].

use serde::{Deserialize, Serialize};
use ts_rs::TS;

use super::config::TrainConfig;

/// How a training run sets the leak rate and the direct inputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Chosen from [`CHOICE_LEAKS`] × {off, on} on validation rows (echoleg's default).
    #[default]
    Validated,
    /// As the configuration gives them (Table 1's by default: the paper's network).
    AsGiven,
}

/// The leak rates the validated method chooses from, Table 1's first (a tie keeps it):
/// its memory, half of it, and none (the states follow the input at once).
pub const CHOICE_LEAKS: [f64; 3] = [0.3, 0.6, 1.0];

/// One configuration tried on the validation rows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
pub struct Candidate {
    /// Its leak rate.
    pub leak_rate: f64,
    /// Whether the normalised inputs were readout features beside the states.
    pub direct_inputs: bool,
    /// Mean NMSE over targets on the validation rows (normalised units).
    pub nmse: f64,
}

/// Which rows validated the candidates: named in the output and kept in the model file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum Scheme {
    /// The last 20 % of each training log's rows after its warm-up (one training log;
    /// model files before the scheme was recorded).
    #[default]
    Tails,
    /// Logs set aside for validation, never trained on.
    Files,
    /// Each training run (or group of runs) held out in turn, the others trained on.
    LeaveOneRunOut,
    /// Each terrain's training runs held out in turn, the other terrains trained on.
    LeaveOneTerrainOut,
}

impl Scheme {
    /// The scheme in words, with its number of folds.
    pub fn describe(self, folds: usize) -> String {
        match self {
            Scheme::Tails => "the last 20 % of each training log".into(),
            Scheme::Files => "the validation logs".into(),
            Scheme::LeaveOneRunOut => format!("leave one run out, {folds} folds"),
            Scheme::LeaveOneTerrainOut => format!("leave one terrain out, {folds} terrains"),
        }
    }
}

/// The outcome of [`choose`](super::validation::choose): every candidate in the order
/// tried, and the one kept.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
pub struct Choice {
    /// Candidates in the order tried.
    pub candidates: Vec<Candidate>,
    /// Index of the kept one (least NMSE; the first on a tie).
    pub chosen: usize,
    /// Validation rows scored, over all parts.
    pub rows: usize,
    /// The FIR baseline's NMSE on the same rows
    /// ([`ValidationSplit::fir_nmse`](super::validation::ValidationSplit::fir_nmse)), what
    /// the candidates are worth against; absent in model files before it was recorded.
    #[serde(default)]
    pub fir_nmse: Option<f64>,
    /// Which rows validated.
    #[serde(default)]
    pub scheme: Scheme,
    /// How many times a candidate was trained and scored (1 but for the leave-one-out
    /// schemes).
    #[serde(default = "one")]
    pub folds: usize,
}

fn one() -> usize {
    1
}

impl Choice {
    /// The kept candidate.
    pub fn best(&self) -> Option<&Candidate> {
        self.candidates.get(self.chosen)
    }

    /// `config` with the kept leak rate and direct inputs.
    pub fn apply(&self, config: &TrainConfig) -> TrainConfig {
        let mut c = config.clone();
        if let Some(b) = self.best() {
            c.reservoir.leak_rate = b.leak_rate;
            c.readout.direct_inputs = b.direct_inputs;
        }
        c
    }
}

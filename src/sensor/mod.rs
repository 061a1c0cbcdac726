//! The soft sensor: a reservoir with its scalings and readouts, trained on logs and run on
//! them ([`pipeline`]), the baselines every score is shown beside ([`baselines`]), the
//! validated choice of leak rate and direct inputs ([`choice`]), the grid search
//! ([`tune`]) and the model file ([`model`]). Above `esn` and `data`, below the page's
//! state (`app`) and the reproduction of the paper (`reproduction`).

pub mod baselines;
pub mod choice;
pub mod model;
pub mod pipeline;
pub mod tune;

pub use choice::{Choice, Method};
pub use pipeline::{EvalEntry, SoftSensor, TrainConfig, evaluate, evaluate_runs, evaluate_with};

//! The soft sensor: its configuration ([`config`]), a reservoir with its scalings and
//! readouts, trained on logs and run on them ([`pipeline`], giving a [`run::Run`]), the
//! baselines every score is shown beside ([`baselines`]), the validated choice of leak rate
//! and direct inputs (the record in [`choice`], the search in [`validation`]), the
//! evaluation that joins them ([`evaluate`](mod@evaluate)), the grid search ([`tune`]), the
//! model file ([`model`]), how a run starts ([`warm_up`]) and what training did not cover
//! ([`shift`]). Above `esn` and `data`, below the page's state (`app`) and the reproduction
//! of the paper (`reproduction`).

pub mod baselines;
pub mod choice;
pub mod config;
pub mod evaluate;
pub mod model;
pub mod physics;
pub mod pipeline;
pub mod run;
pub mod shift;
#[cfg(test)]
mod toy;
pub mod tune;
pub mod validation;
pub mod warm_up;

pub use choice::{Choice, Method};
pub use config::TrainConfig;
pub use evaluate::{Evaluated, Logs, evaluate, evaluate_logs, evaluate_runs, evaluate_with};
pub use pipeline::{EvalEntry, SoftSensor};
pub use warm_up::WarmUp;

//! The paper's experiments built from the core: training, evaluation, model files.

pub mod baselines;
pub mod bench;
pub mod choice;
pub mod lessons;
pub mod model;
pub mod pipeline;
pub mod report;
pub mod reproduce;
pub mod session;
pub mod tune;
pub mod workbench;

pub use choice::{Choice, Method};
pub use pipeline::{EvalEntry, SoftSensor, TrainConfig, evaluate, evaluate_runs, evaluate_with};

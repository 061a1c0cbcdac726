//! The page's long-lived state, as plain Rust: loaded logs, the mapping, the
//! configuration, the trained sensor and the harvested runs. The Wasm handle wraps one
//! [`Session`]; every method either succeeds or leaves the session as it was.
//!
//! This file holds the state and its types; its methods live by concern: `files` (logs,
//! roles, mapping, configuration), `training` (train, faults, scores), `views` (the plots'
//! series), `teaching` (the lessons' numbers), `live` (the simulated robot) and
//! `model_file` (export and import).

mod files;
pub mod link;
mod live;
mod model_file;
mod teaching;
mod training;
mod views;

use serde::{Deserialize, Serialize};
use ts_rs::TS;

use super::lessons::{self, BetaCurve, BetaPath, FaultPair};
use crate::data::faults::{self, FaultKind, FaultWindow, TrainingFaults};
use crate::data::mapping::{ColumnMapping, Dataset, suggest_mapping};
use crate::data::metrics::{Confusion, Scores};
use crate::data::table::Table;
use crate::data::terrain::Terrain;
use crate::error::{Error, Result};
use crate::esn::{probe, spectral};
use crate::paper;
use crate::sensor::baselines::{Baseline, BaselineKind};
use crate::sensor::choice::{Choice, Method};
use crate::sensor::model;
use crate::sensor::pipeline::{
    BaselineScores, EvalEntry, FilterMode, LiveSensor, Run, SoftSensor, TerrainBaselines,
    TrainConfig, TrainPart, as_parts, classify_terrain_from, fit_baselines, fit_fir,
    fit_terrain_baselines, pool, pooled_scores, score_baseline_runs, split_point,
};
use crate::sensor::tune::{Grid, OwnedPart, TuneData};
use crate::sensor::validation::{ValidationSplit, choose_on};

/// What a loaded file is used for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, TS)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// Its first `split` trains the GRF readout; its tail is held out.
    #[default]
    Train,
    /// Only scored (from a zero state, after washout).
    Test,
    /// Chooses the leak rate and direct inputs (when training chooses them) in place of
    /// the training files' held-out tails: never learned, scored apart from the test data.
    Validation,
    /// Kept loaded but not used (and not checked against the mapping).
    Off,
}

/// A loaded log and how it is used.
#[derive(Debug, Clone)]
struct LoadedFile {
    table: Table,
    role: Role,
    /// Terrain of the whole file, when the log has no terrain column.
    terrain: Option<Terrain>,
}

/// What the page shows of a loaded file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
pub struct FileSummary {
    /// File name.
    pub name: String,
    /// Data rows.
    pub rows: usize,
    /// Header.
    pub columns: Vec<String>,
    /// Which columns hold numbers.
    pub numeric: Vec<bool>,
    /// Role.
    pub role: Role,
    /// Whole-file terrain, if set.
    pub terrain: Option<Terrain>,
    /// A mapping suggested from this file's header.
    pub suggested: ColumnMapping,
    /// Whether the session's mapping finds all its input and target columns here.
    pub fits_mapping: bool,
    /// What the reader skipped and why (comment lines, a units row), a sentence each.
    pub notes: Vec<String>,
    /// The log file it came from: its own name, or for one run of a log of several the
    /// log's ([`Table::source`]).
    pub source: String,
}

/// Training options beyond the hyperparameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
#[serde(default)]
pub struct TrainOptions {
    /// Fraction of each training file (and of each labelled file, for the terrain
    /// readout) used for training.
    pub split: f64,
    /// Inject the paper's fault schedule into the training inputs.
    pub train_with_faults: bool,
    /// Fault period (samples).
    pub fault_period: usize,
    /// Fault length (samples).
    pub fault_length: usize,
    /// What the training faults read.
    pub fault_kind: FaultKind,
    /// Terrain classification window (samples).
    pub terrain_window: usize,
    /// Sampling rate of the logs (Hz), for the terrain filter.
    pub sample_rate: f64,
    /// Whether training chooses the leak rate and direct inputs on validation rows
    /// (echoleg's default) or takes them from the configuration (the paper's network).
    pub method: Method,
}

impl Default for TrainOptions {
    fn default() -> Self {
        Self {
            split: paper::TRAIN_SPLIT,
            train_with_faults: false,
            fault_period: paper::FAULT_PERIOD,
            fault_length: paper::FAULT_LENGTH,
            fault_kind: FaultKind::default(),
            terrain_window: paper::TERRAIN_WINDOW,
            sample_rate: paper::SAMPLE_RATE,
            method: Method::default(),
        }
    }
}

/// Scores and series of one file after prediction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
pub struct FileResult {
    /// File name.
    pub name: String,
    /// First scored sample.
    pub scored_from: usize,
    /// Its first samples neither learned nor scored while the reservoir forgot its zero
    /// start (the washout; 0 where the file was primed).
    #[serde(default)]
    pub warm_up_lost: usize,
    /// Where the file was primed instead ([`crate::sensor::warm_up`]): the samples of its
    /// opening cycle that were replayed into the reservoir before its first sample.
    #[serde(default)]
    pub warm_up_cycle: Option<usize>,
    /// Scores over the scored rows.
    pub scores: EvalEntry,
    /// The terrain readout is scored from this row on; the rows before it are its
    /// training part (training fits it there), whatever the file's role: a labelled test
    /// file lends it its first `split`. 0 without a terrain readout.
    #[serde(default)]
    pub terrain_scored_from: usize,
    /// Terrain accuracy over the file's terrain test windows, if any.
    pub terrain_accuracy: Option<f64>,
    /// The terrain baselines' accuracy over the same windows.
    #[serde(default)]
    pub terrain_baselines: TerrainBaselines,
}

/// The last live sample's flags and contact ([`Session::live_status`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
pub struct LiveStatus {
    /// The reservoir is still inside its washout since the live robot started.
    pub warmup: bool,
    /// An input was beyond the training range by more than 10 % of it.
    pub out_of_range: bool,
    /// Each target's contact from its estimate (`null`: the target has no trigger).
    pub contact: Vec<Option<bool>>,
    /// The force above which each target's measured value is in contact (training units).
    pub measured_above: Vec<Option<f64>>,
}

/// Summary of the last evaluation. The pooled scores are of the test data: every scored
/// row of every file but the validation files (which chose the model), scored per file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
pub struct Evaluation {
    /// One entry per file.
    pub files: Vec<FileResult>,
    /// Mean Pearson R per target over all scored rows of the test data.
    pub target_r: Vec<f64>,
    /// Each target's scores over all scored rows of the test data pooled, with its errors
    /// in its own units (RMSE, 95th-percentile and peak |error|: newtons for a force).
    #[serde(default)]
    pub targets: Vec<Scores>,
    /// Mean MSE / NMSE / R over targets and files (weighted by samples).
    pub mse: f64,
    /// See `mse`.
    pub nmse: f64,
    /// See `mse`.
    pub pearson_r: f64,
    /// Terrain confusion over the terrain test windows of the test data.
    pub terrain: Option<Confusion>,
    /// How the last training chose the leak rate and direct inputs, if it did.
    #[serde(default)]
    pub choice: Option<Choice>,
    /// The terrain baselines' accuracy over the terrain test windows of the test data.
    #[serde(default)]
    pub terrain_baselines: TerrainBaselines,
    /// The baselines' scores over all scored rows of the test data, pooled as `mse`, `nmse`
    /// and `pearson_r` are.
    #[serde(default)]
    pub baselines: BaselineScores,
}

/// The fault lesson's two networks and the FIR baseline fitted beside each.
#[derive(Debug, Clone)]
struct FaultNetworks {
    plain: SoftSensor,
    trained: SoftSensor,
    plain_fir: Baseline,
    trained_fir: Baseline,
}

/// Per-file cached state after training.
#[derive(Debug, Clone)]
struct Harvested {
    data: Dataset,
    run: Run,
    /// Rows of this file the GRF readout learned (0 for test files).
    train_end: usize,
    /// Rows of this file the terrain readout learned.
    terrain_end: usize,
    /// Its role when it was harvested: validation files stay out of the pooled scores.
    role: Role,
}

impl Harvested {
    /// Its first rows neither learned nor scored under `rule` (none where it was primed).
    fn skipped(&self, rule: crate::sensor::warm_up::WarmUpRule) -> usize {
        rule.skipped(self.data.len())
    }
}

/// The whole state behind the page.
#[derive(Debug, Clone, Default)]
pub struct Session {
    files: Vec<LoadedFile>,
    mapping: ColumnMapping,
    config: TrainConfig,
    options: TrainOptions,
    sensor: Option<SoftSensor>,
    harvested: Vec<Harvested>,
    faults: Vec<FaultWindow>,
    /// The scores of the current runs, kept so that every plot request does not re-score
    /// every file; cleared whenever the runs or the scoring settings change.
    scores: Option<Evaluation>,
    /// The model stepped live on the page's simulated robot, if started.
    live: Option<LiveSensor>,
    /// The model stepped on a live robot's stream, if connected.
    link: Option<Box<link::LinkState>>,
    /// Models without a reservoir fitted on the rows the GRF readout learned (with the
    /// same training faults), scored beside it; after a model import, on the session's
    /// training rows with the faults the model file records.
    baselines: Vec<Baseline>,
    /// The terrain readout's baselines, fitted on the rows it learned.
    terrain_baselines: Vec<Baseline>,
    /// The β lesson's ridge path on the current runs, built when first asked for and
    /// cleared with the scores.
    beta_path: Option<BetaPath>,
    /// The fault lesson's two networks (trained without and with the paper's faults on the
    /// lab's configuration), built when first asked for and cleared by a new model.
    fault_pair: Option<Box<FaultNetworks>>,
}

impl Session {
    /// An empty session with Table 1 defaults.
    pub fn new() -> Self {
        Self::default()
    }
}

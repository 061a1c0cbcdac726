//! Arguments more than one subcommand takes, and their conversion to the core's types.

use std::path::PathBuf;

use clap::ValueEnum;

use echoleg::Result;
use echoleg::data::mapping::{ColumnMapping, Dataset};
use echoleg::sensor::{Method, WarmUp};

use crate::io::read_datasets;

#[derive(Clone, Copy, ValueEnum)]
pub enum ReadoutArg {
    Ridge,
    Rls,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum MethodArg {
    /// Choose the leak rate (0.3, 0.6, 1) and direct inputs on the last 20 % of the
    /// training rows (echoleg's default).
    Validated,
    /// Table 1's network as the paper trains it (leak 0.3, the states only).
    AsGiven,
}

/// How each run starts (`echoleg::sensor::WarmUp`).
#[derive(Clone, Copy, ValueEnum)]
pub enum WarmUpArg {
    /// Drop the washout where it takes at most a quarter of the run, else replay.
    Auto,
    /// Drop each run's first `--washout` samples (Table 1).
    Washout,
    /// Play each run's opening gait cycle into the reservoir for `--washout` steps, then
    /// learn and score every sample.
    Replay,
}

impl From<WarmUpArg> for WarmUp {
    fn from(w: WarmUpArg) -> Self {
        match w {
            WarmUpArg::Auto => WarmUp::Auto,
            WarmUpArg::Washout => WarmUp::Washout,
            WarmUpArg::Replay => WarmUp::Replay,
        }
    }
}

impl From<MethodArg> for Method {
    fn from(m: MethodArg) -> Self {
        match m {
            MethodArg::Validated => Method::Validated,
            MethodArg::AsGiven => Method::AsGiven,
        }
    }
}

/// The logs of `evaluate` and `tune` and how their columns are read.
#[derive(clap::Args)]
pub struct Logs {
    /// Training log (CSV, .csv.gz, or a ROS 2 bag in MCAP); repeat it for several logs,
    /// each (and each run of one) from a zero state.
    #[arg(long, required = true)]
    pub train: Vec<PathBuf>,
    /// Fraction of the training log used for training (the rest is held out; `tune`, and
    /// the validated method with one training run, validate on the last 20 % of that
    /// fraction; with several runs the validated method holds one run out at a time).
    #[arg(long, default_value_t = echoleg::paper::TRAIN_SPLIT)]
    pub split: f64,
    /// Test logs, each run from a zero state; they choose nothing.
    #[arg(long)]
    pub test: Vec<PathBuf>,
    /// Input columns: names or globs, comma-separated.
    #[arg(long)]
    pub inputs: String,
    /// Target columns: names or globs, comma-separated.
    #[arg(long)]
    pub targets: String,
    /// A column of terrain labels (downhill / flat / uphill, or 0 / 0.5 / 1): where the
    /// training logs hold two terrains or more, the terrain readout is trained on the same
    /// states and each log's accuracy over its 100-sample windows reported, and the
    /// validated method holds one terrain out at a time.
    #[arg(long, value_name = "COLUMN")]
    pub terrain: Option<String>,
    /// The rate the model runs at, in Hz: a ROS 2 bag is resampled to it, and a CSV log
    /// whose time column says it is faster (up to 50 times).
    #[arg(long, default_value_t = echoleg::paper::SAMPLE_RATE)]
    pub rate: f64,
}

impl Logs {
    /// Every training log's runs (one a log, unless it holds several) and every test log's,
    /// mapped.
    pub fn read(&self) -> Result<(Vec<Dataset>, Vec<Dataset>)> {
        Ok((self.read_all(&self.train)?, self.read_all(&self.test)?))
    }

    /// Every run of the logs at `paths`, mapped as the others are.
    pub fn read_all(&self, paths: &[PathBuf]) -> Result<Vec<Dataset>> {
        let mapping =
            ColumnMapping::from_lists(&self.inputs, &self.targets, self.terrain.as_deref());
        let mut out = Vec::new();
        for p in paths {
            out.extend(read_datasets(p, &mapping, self.rate)?);
        }
        Ok(out)
    }
}

//! Arguments more than one subcommand takes, and their conversion to the core's types.

use std::path::PathBuf;

use clap::ValueEnum;

use echoleg::data::calibration::{self, FootCalibration};
use echoleg::data::mapping::{ColumnMapping, Dataset};
use echoleg::sensor::{Method, WarmUp};
use echoleg::{Error, Result};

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
    /// The robot's mass in kg, to bring foot force targets in raw counts (`*_foot_force`,
    /// a Go1's LowState) to newtons: each foot's offset and scale fitted on the training
    /// logs so that the feet carry the robot (printed on stderr), applied to every log.
    #[arg(long, value_name = "KG")]
    pub foot_force_mass: Option<f64>,
    /// The foot force targets' calibration given instead, OFFSET:SCALE for each
    /// `*_foot_force` target in target order (N = SCALE · (counts − OFFSET)).
    #[arg(long, value_name = "O:S,…", conflicts_with = "foot_force_mass")]
    pub foot_force_calibration: Option<String>,
}

impl Logs {
    /// Every training log's runs (one a log, unless it holds several) and every test log's,
    /// mapped.
    pub fn read(&self) -> Result<(Vec<Dataset>, Vec<Dataset>)> {
        let (train, _, test) = self.read_with(&[])?;
        Ok((train, test))
    }

    /// The training, `validate` and test logs, their foot forces in counts calibrated
    /// alike where the arguments ask (fitted on the training logs).
    pub fn read_with(
        &self,
        validate: &[PathBuf],
    ) -> Result<(Vec<Dataset>, Vec<Dataset>, Vec<Dataset>)> {
        let mut train = self.read_all(&self.train)?;
        let mut checks = self.read_all(validate)?;
        let mut test = self.read_all(&self.test)?;
        if let Some(cal) = self.foot_calibration(&train)? {
            for d in train.iter_mut().chain(&mut checks).chain(&mut test) {
                d.calibrate(&cal);
            }
        }
        Ok((train, checks, test))
    }

    /// The foot force calibration the arguments ask for, fitted on `train` or given; said
    /// on stderr.
    pub fn foot_calibration(
        &self,
        train: &[Dataset],
    ) -> Result<Option<Vec<(String, FootCalibration)>>> {
        let cal = match (&self.foot_force_mass, &self.foot_force_calibration) {
            (Some(mass), _) => calibration::fit_targets(train, *mass)?,
            (None, Some(spec)) => given_calibration(spec, train)?,
            (None, None) => return Ok(None),
        };
        let how = if self.foot_force_mass.is_some() {
            "fitted on the training logs"
        } else {
            "given"
        };
        for (name, c) in &cal {
            eprintln!(
                "echoleg: {name}: N = {:.6} · (counts − {:.3}) ({how})",
                c.scale, c.offset
            );
        }
        Ok(Some(cal))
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

/// `OFFSET:SCALE,…` for each counts target of `train`'s first log, in target order.
fn given_calibration(spec: &str, train: &[Dataset]) -> Result<Vec<(String, FootCalibration)>> {
    let names: Vec<String> = train
        .first()
        .map(|d| {
            d.target_names
                .iter()
                .filter(|n| calibration::is_counts(n))
                .cloned()
                .collect()
        })
        .unwrap_or_default();
    let bad = |why: String| Error::param("--foot-force-calibration", spec, why);
    let parts: Vec<&str> = spec.split(',').map(str::trim).collect();
    if parts.len() != names.len() {
        return Err(bad(format!(
            "gives {} calibrations for the {} foot force targets in counts ({})",
            parts.len(),
            names.len(),
            names.join(", ")
        )));
    }
    names
        .into_iter()
        .zip(parts)
        .map(|(name, p)| {
            let (o, s) = p
                .split_once(':')
                .ok_or_else(|| bad(format!("'{p}' is not OFFSET:SCALE")))?;
            let num = |v: &str| {
                v.trim()
                    .parse::<f64>()
                    .map_err(|_| bad(format!("'{v}' is not a number")))
            };
            let c = FootCalibration {
                offset: num(o)?,
                scale: num(s)?,
            };
            c.check().map_err(|e| bad(e.to_string()))?;
            Ok((name, c))
        })
        .collect()
}

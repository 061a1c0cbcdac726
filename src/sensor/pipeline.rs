//! Train / evaluate pipelines shared by the CLI, the page and the report: normalise,
//! harvest once, train one or more readouts on the same states, predict with faults.

use serde::{Deserialize, Serialize};
use ts_rs::TS;

use super::baselines::{Baseline, BaselineKind, LiveBaseline};
use super::choice::Choice;
pub use super::config::TrainConfig;
use super::physics::{JOINT_COLUMNS, Statics};
pub use super::run::{Run, split_point};
use crate::data::contact::{self, ContactThreshold};
use crate::data::faults::{self, FaultKind, FaultLevels, FaultReader, FaultWindow, TrainingFaults};
use crate::data::filter::{InputFilter, InputFilterState};
use crate::data::legs;
use crate::data::mapping::Dataset;
use crate::data::metrics::{self, Confusion, Scores};
use crate::data::normalize::Normalizer;
use crate::data::terrain::Terrain;
use crate::error::{Error, Result};
use crate::esn::{self, Feature, LinearMap, Readout, Reservoir};

/// A trained soft sensor: reservoir, scalings and the GRF readout (and optionally the
/// terrain readout, trained on the same states).
#[derive(Debug, Clone)]
pub struct SoftSensor {
    /// The reservoir (its state is reset before each sequence).
    pub reservoir: Reservoir,
    /// The configuration it was trained with.
    pub config: TrainConfig,
    /// Input column names.
    pub input_names: Vec<String>,
    /// Target column names.
    pub target_names: Vec<String>,
    /// Input scaling fitted on the training rows.
    pub input_norm: Normalizer,
    /// Target scaling fitted on the training rows.
    pub target_norm: Normalizer,
    /// Target readout.
    pub readout: LinearMap,
    /// Terrain readout (one output: 0 downhill, 0.5 flat, 1 uphill), if trained.
    pub terrain: Option<LinearMap>,
    /// The faults injected in training, as the caller that chose them records them
    /// ([`SoftSensor::train_parts`] sets `None`).
    pub training_faults: TrainingFaults,
    /// How its leak rate and direct inputs were chosen, when they were
    /// ([`SoftSensor::train_parts`] sets `None`).
    pub choice: Option<Choice>,
    /// The rate its training logs were sampled at, Hz, as the caller records it
    /// ([`SoftSensor::train_parts`] sets `None`; model files before version 5 have none).
    /// What `predict` resamples a log to.
    pub sample_rate: Option<f64>,
    /// Each target's contact trigger, fitted on the training rows
    /// ([`crate::data::contact::fit`]); `None` for a target that goes below 0 (not a
    /// force a foot can only push with), and empty in model files before it was recorded.
    pub contact: Vec<Option<ContactThreshold>>,
}

/// One training sequence: rows `washout .. train_end` of `data` are learned.
#[derive(Debug, Clone, Copy)]
pub struct TrainPart<'a> {
    /// The sequence.
    pub data: &'a Dataset,
    /// One past the last training row.
    pub train_end: usize,
    /// Faults injected into the training inputs (clipped to the training rows).
    pub faults: &'a [FaultWindow],
}

impl TrainPart<'_> {
    /// Its faults clipped to rows before `end`.
    pub fn faults_before(&self, end: usize) -> Vec<FaultWindow> {
        self.faults
            .iter()
            .filter(|w| w.start < end)
            .map(|w| FaultWindow {
                end: w.end.min(end),
                ..w.clone()
            })
            .collect()
    }
}

/// Scores of one evaluated sequence (the CLI's `--json` entry).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
pub struct EvalEntry {
    /// Which data.
    pub name: String,
    /// Scored samples.
    pub samples: usize,
    /// Mean MSE over targets (normalised units).
    pub mse: f64,
    /// Mean NMSE over targets.
    pub nmse: f64,
    /// Mean Pearson R over targets.
    pub pearson_r: f64,
    /// Per-target scores (RMSE in original units).
    pub targets: Vec<Scores>,
    /// The share of its scored samples with an input beyond the training range by more
    /// than [`super::shift::OUT_OF_RANGE_MARGIN`] of it; absent where the model records no
    /// training range (model files before version 2).
    #[serde(default)]
    pub out_of_range: Option<f64>,
    /// What makes these scores less than they seem (a constant target, scored rows that
    /// were also trained on), each one sentence; printed by the CLI, carried by `--json`.
    #[serde(default)]
    pub warnings: Vec<String>,
    /// The same rows scored by models without a reservoir ([`super::baselines`]), where
    /// they were fitted (`echoleg evaluate`).
    #[serde(default)]
    pub baselines: BaselineScores,
    /// The terrain readout's accuracy over the log's 100-sample windows after the rows it
    /// learned, where it was trained and the log has labels (`echoleg evaluate
    /// --terrain`; the page keeps its own per file).
    #[serde(default)]
    pub terrain: Option<TerrainScore>,
}

/// A terrain readout's accuracy over windows.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, TS)]
pub struct TerrainScore {
    /// Share of the windows decided right.
    pub accuracy: f64,
    /// Windows of one terrain scored.
    pub windows: usize,
}

/// One baseline's scores of an [`EvalEntry`]'s rows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
pub struct BaselineScore {
    /// Samples of each input the model reads (1: instantaneous).
    pub lags: usize,
    /// Mean MSE over targets (normalised units).
    pub mse: f64,
    /// Mean NMSE over targets.
    pub nmse: f64,
    /// Mean Pearson R over targets.
    pub pearson_r: f64,
    /// Per-target scores.
    pub targets: Vec<Scores>,
    /// The statics a physics baseline read the joints with: the geometry, given or fitted.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[ts(optional)]
    pub statics: Option<Statics>,
}

/// Each baseline's scores; absent where it was not fitted (a static knee model needs a
/// knee torque of every target's leg; the physics baselines each target's leg's Hip2 and
/// Knee torques and angles).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default, TS)]
pub struct BaselineScores {
    /// Ridge on the inputs and their recent past.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[ts(optional)]
    pub fir: Option<BaselineScore>,
    /// Ridge on the instantaneous inputs.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[ts(optional)]
    pub linear: Option<BaselineScore>,
    /// Each leg's target from its own knee torque.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[ts(optional)]
    pub static_knee: Option<BaselineScore>,
    /// Each leg's vertical force from its joints' statics.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[ts(optional)]
    pub physics: Option<BaselineScore>,
    /// The statics, 0 where its contact trigger says swing.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[ts(optional)]
    pub physics_gated: Option<BaselineScore>,
}

/// Refuses a value a log could not have held (non-finite, or beyond
/// [`limits::MAGNITUDE`](crate::limits::MAGNITUDE)), naming the data, sample and column:
/// datasets built in code skip the parser's checks.
fn check_values(data: &Dataset, values: &[f64], names: &[String], role: &str) -> Result<()> {
    let w = names.len().max(1);
    match values
        .iter()
        .position(|v| !(v.is_finite() && v.abs() <= crate::limits::MAGNITUDE))
    {
        Some(i) => Err(Error::Numerical(format!(
            "{}: sample {}, {role} '{}' is {}, not a finite number within ±{:e}",
            data.name,
            i / w,
            names[i % w],
            crate::error::number(values[i]),
            crate::limits::MAGNITUDE
        ))),
        None => Ok(()),
    }
}

/// The first column of T × `width` rows whose values are all equal.
fn constant_column(values: &[f64], width: usize) -> Option<usize> {
    let first = values.get(..width)?;
    (0..width).find(|&c| values.iter().skip(c).step_by(width).all(|v| *v == first[c]))
}

/// Fault windows applied to a copy of normalised `inputs`, reading `levels`.
fn faulted(
    inputs: &[f64],
    width: usize,
    windows: &[FaultWindow],
    levels: &FaultLevels,
) -> Result<Vec<f64>> {
    let mut v = inputs.to_vec();
    faults::apply(&mut v, width, windows, levels)?;
    Ok(v)
}

/// `data` with its inputs low-passed by `filter` (causal, from its first row), or as it is.
fn filtered<'a>(
    filter: Option<&InputFilter>,
    data: std::borrow::Cow<'a, Dataset>,
) -> Result<std::borrow::Cow<'a, Dataset>> {
    let Some(f) = filter else {
        return Ok(data);
    };
    let mut d = data.into_owned();
    d.inputs = f.apply(&d.inputs, d.input_names.len())?;
    Ok(std::borrow::Cow::Owned(d))
}

impl SoftSensor {
    /// Trains on rows `washout .. train_end` of `data` (the scalings are fitted on
    /// `0 .. train_end`), with `train_faults` applied to the training inputs.
    /// Returns the sensor and the run over the *whole* of `data` without faults after
    /// `train_end` (so the held-out tail continues from the training state).
    pub fn train(
        data: &Dataset,
        train_end: usize,
        config: &TrainConfig,
        train_faults: &[FaultWindow],
    ) -> Result<(SoftSensor, Run)> {
        let (sensor, mut runs) = Self::train_parts(
            &[TrainPart {
                data,
                train_end,
                faults: train_faults,
            }],
            config,
        )?;
        Ok((sensor, runs.remove(0)))
    }

    /// Trains one readout on several sequences: each is run from a zero state (primed by
    /// its opening cycle where its [`WarmUp`](super::warm_up::WarmUp) says so), its rows
    /// after the washout (all of a primed one) up to `train_end` are learned (RLS in
    /// order, sequence after sequence). The scalings are fitted on all training rows
    /// together. Returns one [`Run`] per part, over the whole sequence (faults only where
    /// given, and only before `train_end`).
    pub fn train_parts(
        parts: &[TrainPart<'_>],
        config: &TrainConfig,
    ) -> Result<(SoftSensor, Vec<Run>)> {
        config.reservoir.check()?;
        config.readout.check()?;
        if let Some(f) = &config.input_filter {
            f.check()?;
        }
        let washout = config.reservoir.washout;
        let first = parts
            .first()
            .ok_or_else(|| Error::NotEnoughData("no training data".into()))?
            .data;
        let ni = first.input_names.len();
        let nt = first.target_names.len();
        // Aligned, and low-passed when asked: the scalings are fitted on what the reservoir
        // will be fed.
        let parts: Vec<(TrainPart<'_>, std::borrow::Cow<'_, Dataset>)> = parts
            .iter()
            .map(|p| {
                let aligned = p.data.aligned(&first.input_names, &first.target_names)?;
                Ok((*p, filtered(config.input_filter.as_ref(), aligned)?))
            })
            .collect::<Result<_>>()?;
        let rule = config.warm_up_rule();
        // Each part's first learned row: after its washout, or 0 where it is primed.
        let skips: Vec<usize> = parts
            .iter()
            .map(|(p, _)| rule.skipped(p.data.len()))
            .collect();
        let mut learned = 0;
        for ((p, _), &skip) in parts.iter().zip(&skips) {
            if p.train_end <= skip || p.train_end > p.data.len() {
                let has = p.train_end.min(p.data.len());
                return Err(Error::NotEnoughData(format!(
                    "{}: training needs more than washout = {washout} samples, has {has} of {}: \
                     set the washout to {} or less (`--washout`; the page's Washout field), \
                     which leaves three quarters of them to learn, or replay each run's \
                     opening cycle instead of dropping its washout (`--warm-up replay`; the \
                     page's Warm-up field), or give a longer log",
                    p.data.name,
                    p.data.len(),
                    has / 4
                )));
            }
            learned += p.train_end - skip;
        }
        let features = config.reservoir.units
            + if config.readout.direct_inputs { ni } else { 0 }
            + usize::from(config.readout.bias);
        if learned < features {
            // Ways that work: units to fit the rows there are, or a washout that leaves
            // enough rows for these weights; more data always does.
            let others = features - config.reservoir.units;
            let total: usize = parts.iter().map(|(p, _)| p.train_end).sum();
            let mut ways = Vec::new();
            if learned > others {
                ways.push(format!(
                    "use {} units or fewer (`--units`; Units N)",
                    learned - others
                ));
            }
            if total >= features && skips.iter().any(|&s| s > 0) {
                let w = (total - features) / parts.len();
                ways.push(format!(
                    "set the washout to {w} or less (`--washout`; the page's Washout field)"
                ));
            }
            ways.push("give longer logs".to_string());
            let after = if skips.iter().all(|&s| s == 0) {
                "(every run primed by its opening cycle, none dropped)".to_string()
            } else {
                format!("after the washout of {washout}")
            };
            return Err(Error::NotEnoughData(format!(
                "{}: {learned} training samples {after}; a readout of \
                 {features} weights per target needs at least {features}: {}",
                first.name,
                ways.join(", or ")
            )));
        }
        let mut train_inputs = Vec::new();
        let mut train_targets = Vec::new();
        for (p, d) in &parts {
            train_inputs.extend_from_slice(&d.inputs[..p.train_end * ni]);
            train_targets.extend_from_slice(&d.targets[..p.train_end * nt]);
        }
        check_values(first, &train_inputs, &first.input_names, "input")?;
        check_values(first, &train_targets, &first.target_names, "target")?;
        let input_norm = Normalizer::fit(&train_inputs, ni, config.scaling)?;
        let target_norm = Normalizer::fit(&train_targets, nt, config.scaling)?;
        if let Some(c) = constant_column(&train_targets, nt) {
            return Err(Error::NotEnoughData(format!(
                "{}: target '{}' is constant ({}) over the training rows: there is nothing to learn",
                first.name, first.target_names[c], train_targets[c]
            )));
        }
        drop((train_inputs, train_targets));
        let reservoir = Reservoir::new(&config.reservoir, ni)?;
        let mut sensor = SoftSensor {
            reservoir,
            config: config.clone(),
            input_names: first.input_names.clone(),
            target_names: first.target_names.clone(),
            input_norm,
            target_norm,
            readout: LinearMap {
                features: 0,
                outputs: nt,
                weights: vec![],
                bias: vec![0.0; nt],
            },
            terrain: None,
            training_faults: TrainingFaults::None,
            choice: None,
            sample_rate: None,
            contact: Vec::new(),
        };
        let f = sensor.feature_count();
        let mut readout = Readout::checked(&config.readout, f, nt);
        let mut runs = Vec::with_capacity(parts.len());
        let mut before = 0;
        for ((p, d), &skip) in parts.iter().zip(&skips) {
            let windows = p.faults_before(p.train_end);
            // The aligned, filtered copy: harvested as it is.
            let run = sensor.harvest_prepared(d, &windows)?;
            readout
                .partial_fit(
                    &run.features[skip * f..p.train_end * f],
                    &run.truth[skip * nt..p.train_end * nt],
                )
                .map_err(|e| match e {
                    // The readout counts samples over every part; the user counts rows.
                    Error::RlsDiverged { step, reason } => Error::File {
                        file: p.data.name.clone(),
                        message: format!(
                            "RLS diverged at sample {} (data row {}): {reason}",
                            skip + step - before,
                            skip + step - before + 2
                        ),
                    },
                    other => other,
                })?;
            before += p.train_end - skip;
            runs.push(run);
        }
        sensor.readout = readout.finish()?;
        for run in runs.iter_mut() {
            run.prediction = sensor.readout.predict(&run.features)?;
        }
        let learned: Vec<(&Run, usize, usize)> = (runs.iter().zip(&parts).zip(&skips))
            .map(|((r, (p, _)), &skip)| (r, skip, p.train_end))
            .collect();
        sensor.contact = sensor.fit_contact(&learned);
        Ok((sensor, runs))
    }

    /// Each target's contact trigger from the rows `from .. to` of `learned` runs: for a
    /// target never below 0 over them, its estimate's threshold chosen there for the best
    /// F1 against the measured force's contact.
    fn fit_contact(&self, learned: &[(&Run, usize, usize)]) -> Vec<Option<ContactThreshold>> {
        let nt = self.target_names.len();
        (0..nt)
            .map(|k| {
                let orig = |v: f64| self.target_norm.invert_one(k, v);
                let (mut est, mut truth) = (Vec::new(), Vec::new());
                for (r, a, z) in learned {
                    for i in *a..*z {
                        est.push(orig(r.prediction[i * nt + k]));
                        truth.push(orig(r.truth[i * nt + k]));
                    }
                }
                contact::fit_force(&est, &truth)
            })
            .collect()
    }

    /// Number of readout features F.
    pub fn feature_count(&self) -> usize {
        self.reservoir.units()
            + if self.config.readout.direct_inputs {
                self.input_names.len()
            } else {
                0
            }
    }

    /// Resets the reservoir, primes it where the run is too short for its washout
    /// ([`super::warm_up`]) and runs it over `data` (its inputs low-passed first when the
    /// model has an input filter) with `windows` applied to the normalised inputs; fills
    /// everything but the prediction.
    pub fn harvest(&mut self, data: &Dataset, windows: &[FaultWindow]) -> Result<Run> {
        let aligned = data.aligned(&self.input_names, &self.target_names)?;
        let data = filtered(self.config.input_filter.as_ref(), aligned)?;
        self.harvest_prepared(&data, windows)
    }

    /// [`SoftSensor::harvest`] of data already aligned and filtered.
    fn harvest_prepared(&mut self, data: &Dataset, windows: &[FaultWindow]) -> Result<Run> {
        let ni = self.input_names.len();
        let levels = self.input_norm.fault_levels();
        let inputs = faulted(
            &self.input_norm.transform(&data.inputs),
            ni,
            windows,
            &levels,
        )?;
        // The reservoir runs in f32: a value beyond its range would turn every later state
        // into NaN. Parsed logs and checked model files cannot get here; data built in
        // code can.
        if let Some(i) = inputs
            .iter()
            .position(|v| !(v.is_finite() && v.abs() <= f64::from(f32::MAX)))
        {
            return Err(Error::Numerical(format!(
                "{}: sample {}, input '{}' normalises to {}, beyond what the reservoir's f32 can hold",
                data.name,
                i / ni.max(1),
                self.input_names[i % ni.max(1)],
                crate::error::number(inputs[i])
            )));
        }
        let truth = self.target_norm.transform(&data.targets);
        self.reservoir.reset();
        // A run too short for its washout starts where its opening cycle leaves the state.
        let priming = self.config.warm_up_rule().priming(&inputs, ni);
        self.reservoir.run(&priming, |_, _| {})?;
        let states = self.reservoir.harvest(&inputs)?;
        let features = esn::features(
            &states,
            self.reservoir.units(),
            &inputs,
            ni,
            self.config.readout.direct_inputs,
        );
        let joints = self.joint_rows(data, &inputs);
        Ok(Run {
            states,
            features,
            inputs,
            prediction: Vec::new(),
            truth,
            joints,
        })
    }

    /// Each target's leg's joints for [`Run::joints`], rows of `data`: a torque that is an
    /// input is read back from `inputs` (normalised, faulted), so the physics baseline
    /// sees what the sensor saw. Empty where a target's leg has no joints in the log.
    fn joint_rows(&self, data: &Dataset, inputs: &[f64]) -> Vec<f64> {
        let ni = self.input_names.len();
        let t = data.len();
        let legs = self.target_legs(|leg| data.joints.iter().find(|j| j.leg == leg));
        let Some(legs) = legs.filter(|l| l.iter().all(|j| j.values.len() == t * JOINT_COLUMNS))
        else {
            return Vec::new();
        };
        let as_input: Vec<[Option<usize>; 2]> = legs
            .iter()
            .map(|j| self.torque_inputs([&j.names[0], &j.names[1]]))
            .collect();
        let mut out = Vec::with_capacity(t * legs.len() * JOINT_COLUMNS);
        for i in 0..t {
            let u = &inputs[i * ni..(i + 1) * ni];
            for (j, as_input) in legs.iter().zip(&as_input) {
                let mut row = [0.0; JOINT_COLUMNS];
                row.copy_from_slice(&j.values[i * JOINT_COLUMNS..(i + 1) * JOINT_COLUMNS]);
                out.extend(self.as_sensed(row, as_input, u));
            }
        }
        out
    }

    /// For each target, `find` of its leg; none where a target has no leg or `find` none.
    fn target_legs<T>(&self, find: impl Fn(crate::data::legs::Leg) -> Option<T>) -> Option<Vec<T>> {
        (self.target_names.iter())
            .map(|name| find(legs::classify(name).leg?))
            .collect()
    }

    /// The model inputs, where they are ones, of a leg's Hip2 and Knee torque columns.
    fn torque_inputs(&self, torques: [&str; 2]) -> [Option<usize>; 2] {
        torques.map(|name| self.input_names.iter().position(|n| n == name))
    }

    /// A leg's joints (Hip2 τ, Knee τ, Hip2 q, Knee q) with each torque that is a model
    /// input replaced by what the sensor read of it in `u` (normalised, faulted).
    fn as_sensed(
        &self,
        mut joints: [f64; JOINT_COLUMNS],
        as_input: &[Option<usize>; 2],
        u: &[f64],
    ) -> [f64; JOINT_COLUMNS] {
        for (j, input) in as_input.iter().enumerate() {
            if let Some(at) = *input {
                joints[j] = self.input_norm.invert_one(at, u[at]);
            }
        }
        joints
    }

    /// Runs over `data` from a zero state (primed where its warm-up says so) and predicts
    /// the targets (normalised units).
    pub fn run(&mut self, data: &Dataset, windows: &[FaultWindow]) -> Result<Run> {
        let mut run = self.harvest(data, windows)?;
        run.prediction = self.readout.predict(&run.features)?;
        Ok(run)
    }

    /// Scores rows `from .. to` of a run.
    pub fn score(&self, name: &str, run: &Run, from: usize, to: usize) -> EvalEntry {
        let nt = self.target_names.len();
        let to = to.min(run.truth.len() / nt.max(1));
        let from = from.min(to);
        let targets = metrics::score_columns(
            &run.prediction[from * nt..to * nt],
            &run.truth[from * nt..to * nt],
            &self.target_names,
            &self.target_norm.offset,
            &self.target_norm.scale,
        );
        let mut targets = targets;
        let rate = self.sample_rate.unwrap_or(crate::paper::SAMPLE_RATE);
        for (k, t) in targets.iter_mut().enumerate() {
            if let Some(Some(th)) = self.contact.get(k) {
                let orig = |v: &[f64]| -> Vec<f64> {
                    (from..to)
                        .map(|i| self.target_norm.invert_one(k, v[i * nt + k]))
                        .collect()
                };
                t.contact = Some(contact::score(
                    &orig(&run.prediction),
                    &orig(&run.truth),
                    *th,
                    rate,
                ));
            }
        }
        let warnings = targets
            .iter()
            .filter(|t| !(t.nmse.is_finite() && t.pearson_r.is_finite()))
            .map(|t| {
                format!(
                    "{name}: target '{}' is constant over the {} scored samples: its NMSE and R are undefined (null) and left out of the means",
                    t.name,
                    to - from
                )
            })
            .collect();
        EvalEntry {
            name: name.to_string(),
            samples: to - from,
            out_of_range: super::shift::out_of_range_share(&self.input_norm, &run.inputs, from, to),
            warnings,
            baselines: BaselineScores::default(),
            terrain: None,
            mse: metrics::mean_of(&targets, |s| s.mse),
            nmse: metrics::mean_of(&targets, |s| s.nmse),
            pearson_r: metrics::mean_of(&targets, |s| s.pearson_r),
            targets,
        }
    }

    /// Trains the terrain readout on rows `rows` of runs' features with their labels.
    pub fn train_terrain(
        &mut self,
        parts: &[(&Run, &[Terrain], std::ops::Range<usize>)],
    ) -> Result<()> {
        let f = self.feature_count();
        let mut readout = Readout::new(&self.config.readout, f, 1)?;
        let mut seen = 0;
        for (run, labels, rows) in parts {
            let rows = rows.start..rows.end.min(labels.len());
            if rows.is_empty() {
                continue;
            }
            let y: Vec<f64> = labels[rows.clone()].iter().map(|t| t.target()).collect();
            readout.partial_fit(&run.features[rows.start * f..rows.end * f], &y)?;
            seen += rows.len();
        }
        if seen == 0 {
            return Err(Error::NotEnoughData(
                "the terrain readout has no labelled training rows".into(),
            ));
        }
        self.terrain = Some(readout.finish()?);
        Ok(())
    }

    /// Raw terrain readout output for a run.
    pub fn terrain_output(&self, run: &Run) -> Result<Vec<f64>> {
        let t = self
            .terrain
            .as_ref()
            .ok_or_else(|| Error::NotReady("the terrain readout is not trained".into()))?;
        t.predict(&run.features)
    }
}

/// A trained sensor stepped one sample at a time, as on the robot: the page's live
/// simulation feeds it each new 20 Hz sample.
#[derive(Debug, Clone)]
pub struct LiveSensor {
    sensor: SoftSensor,
    /// For each model input, its column in the live rows.
    input_cols: Vec<usize>,
    u: Vec<f64>,
    /// The current feature row in f64 (a buffer kept between steps).
    features: Vec<f64>,
    levels: FaultLevels,
    /// Each input's last healthy normalised reading, which a frozen sensor holds.
    held: Vec<f64>,
    reader: FaultReader,
    /// Models without a reservoir fed the same inputs, and their last estimates (original units).
    baselines: Vec<(LiveBaseline, Vec<f64>)>,
    /// The physics baselines, stepped on the live rows' joints, and their last estimates.
    physics: Vec<(LivePhysics, Vec<f64>)>,
    /// The live rows' column names, where the physics baselines find each leg's joints.
    columns: Vec<String>,
    /// The model's input low-pass, started at the first row.
    filter: Option<InputFilterState>,
    /// Samples stepped since the start.
    steps: usize,
    /// Each input's training bounds, normalised ([`super::shift::bounds`]).
    bounds: Option<Vec<(f64, f64)>>,
    /// The last sample's flags ([`super::shift::FLAG_WARMUP`], …).
    flags: u8,
    /// Each target's contact after the last sample (false without a trigger).
    contact: Vec<bool>,
}

impl LiveSensor {
    /// Starts from a zero state; `columns` names the values of every live row. Each model
    /// input must be one of them (the error names the first that is not).
    pub fn new(sensor: &SoftSensor, columns: &[String]) -> Result<Self> {
        let input_cols = sensor
            .input_names
            .iter()
            .map(|name| {
                columns
                    .iter()
                    .position(|c| c == name)
                    .ok_or_else(|| Error::Mapping {
                        file: "live simulation".into(),
                        message: format!("has no column '{name}', an input of the model"),
                    })
            })
            .collect::<Result<Vec<_>>>()?;
        let mut sensor = sensor.clone();
        sensor.reservoir.reset();
        let ni = input_cols.len();
        let levels = sensor.input_norm.fault_levels();
        let filter = match &sensor.config.input_filter {
            Some(f) => Some(InputFilterState::new(f)?),
            None => None,
        };
        Ok(Self {
            filter,
            features: vec![0.0; sensor.feature_count()],
            u: vec![0.0; ni],
            held: levels.mean.clone(),
            levels,
            reader: FaultReader::new(0),
            input_cols,
            steps: 0,
            bounds: super::shift::bounds(&sensor.input_norm),
            flags: 0,
            contact: vec![false; sensor.target_names.len()],
            sensor,
            baselines: Vec::new(),
            physics: Vec::new(),
            columns: columns.to_vec(),
        })
    }

    /// Samples stepped since the start.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The last sample's flags: [`super::shift::FLAG_WARMUP`] while the reservoir is inside
    /// its washout, [`super::shift::FLAG_OUT_OF_RANGE`] when an input (as the reservoir
    /// read it, faults included) was beyond the training range.
    pub fn flags(&self) -> u8 {
        self.flags
    }

    /// Each target's contact after the last sample: its estimate through the model's
    /// trigger with hysteresis (false for a target without one).
    pub fn contact(&self) -> &[bool] {
        &self.contact
    }

    /// Runs `baselines` beside the ESN on the same (faulted) inputs, each sample.
    pub fn with_baselines(mut self, baselines: &[Baseline]) -> Self {
        self.baselines = baselines
            .iter()
            .filter(|b| b.statics().is_none())
            .map(|b| (LiveBaseline::new(b.clone()), Vec::new()))
            .collect();
        // A physics baseline steps only where the live rows name every target's leg joints.
        self.physics = baselines
            .iter()
            .filter_map(|b| LivePhysics::new(b, &self.sensor, &self.columns))
            .map(|p| (p, Vec::new()))
            .collect();
        self
    }

    /// Each baseline's estimate of the targets at the last step, original units (empty
    /// before the first).
    pub fn baseline_estimates(&self) -> Vec<(BaselineKind, &[f64])> {
        let learned = self.baselines.iter().map(|(b, last)| (b.kind(), last));
        let physics = self.physics.iter().map(|(p, last)| (p.kind, last));
        learned
            .chain(physics)
            .map(|(k, v)| (k, v.as_slice()))
            .collect()
    }

    /// One sample: `row` holds the live columns, `faults` lists model inputs whose sensors
    /// are broken and what they read (as [`faults::apply`] reads them in a batch run).
    /// Returns the targets in original units, then the raw terrain output if the model has
    /// a terrain readout.
    pub fn step(&mut self, row: &[f64], faults: &[(usize, FaultKind)]) -> Result<Vec<f64>> {
        for (ui, &c) in self.u.iter_mut().zip(&self.input_cols) {
            *ui = *row.get(c).ok_or_else(|| {
                Error::Shape(format!(
                    "live row of {} values, column {c} is missing",
                    row.len()
                ))
            })?;
        }
        // Refused before the step, so that one bad row cannot leave the state NaN for good.
        if let Some((i, v)) = self
            .u
            .iter()
            .enumerate()
            .find(|(_, v)| !(v.is_finite() && v.abs() <= crate::limits::MAGNITUDE))
        {
            return Err(Error::Numerical(format!(
                "live input '{}' = {} is not a finite number within ±{:e}; the sample is skipped",
                self.sensor.input_names[i],
                crate::error::number(*v),
                crate::limits::MAGNITUDE
            )));
        }
        if let Some(f) = &mut self.filter {
            f.step(&mut self.u);
        }
        self.sensor.input_norm.apply(&mut self.u);
        if let Some(&(c, _)) = faults.iter().find(|(c, _)| *c >= self.u.len()) {
            return Err(Error::param(
                "fault channel",
                c,
                format!("the model has {} inputs", self.u.len()),
            ));
        }
        for (c, (u, h)) in self.u.iter().zip(self.held.iter_mut()).enumerate() {
            if !faults.iter().any(|f| f.0 == c) {
                *h = *u;
            }
        }
        for &(c, kind) in faults {
            self.u[c] = self.reader.read(kind, &self.levels, c, self.held[c]);
        }
        let units = self.sensor.reservoir.units();
        let direct = self.sensor.config.readout.direct_inputs;
        let x = self.sensor.reservoir.step(&self.u)?;
        // The one row as `esn::features` makes a whole run's, so that live and batch
        // predictions agree.
        let feature_row = esn::features(x, units, &self.u, self.u.len(), direct);
        let features = f32::widen(&feature_row, &mut self.features);
        let mut result = vec![0.0; self.sensor.target_names.len()];
        self.sensor.readout.predict_into(features, &mut result);
        self.sensor.target_norm.invert(&mut result);
        if let Some(t) = &self.sensor.terrain {
            let mut y = [0.0];
            t.predict_into(features, &mut y);
            result.push(y[0]);
        }
        for (b, last) in &mut self.baselines {
            *last = b.step(&self.u)?;
            self.sensor.target_norm.invert(last);
        }
        for (p, last) in &mut self.physics {
            *last = p.step(row, &self.u, &self.sensor);
        }
        let warmup = self.steps < self.sensor.config.reservoir.washout;
        let outside = (self.bounds.as_deref()).is_some_and(|b| super::shift::outside(&self.u, b));
        self.flags = if warmup { super::shift::FLAG_WARMUP } else { 0 }
            | if outside {
                super::shift::FLAG_OUT_OF_RANGE
            } else {
                0
            };
        for (k, c) in self.contact.iter_mut().enumerate() {
            if let Some(Some(t)) = self.sensor.contact.get(k) {
                *c = t.next(*c, result[k]);
            }
        }
        self.steps += 1;
        Ok(result)
    }
}

/// A physics baseline stepped one live row at a time, as [`Baseline::predict`] runs a
/// whole log: each target's leg joints read from the row, a torque that is a model input
/// as the sensor read it (faults included), the gate's contact kept between rows.
#[derive(Debug, Clone)]
struct LivePhysics {
    kind: BaselineKind,
    statics: Statics,
    gates: Option<Vec<ContactThreshold>>,
    /// Each target's leg joints' columns in the live rows ([`crate::data::joints`] order).
    cols: Vec<[usize; 4]>,
    /// Each target's Hip2 and Knee torque as a model input, where it is one.
    inputs: Vec<[Option<usize>; 2]>,
    /// Each target's gate state.
    contact: Vec<bool>,
}

impl LivePhysics {
    /// `baseline` on rows named `columns`, if it is a physics one and they name every
    /// target's leg joints.
    fn new(baseline: &Baseline, sensor: &SoftSensor, columns: &[String]) -> Option<Self> {
        let statics = *baseline.statics()?;
        let found = crate::data::joints::find(columns);
        let cols: Vec<[usize; 4]> =
            sensor.target_legs(|leg| found.iter().find(|(l, _)| *l == leg).map(|(_, c)| *c))?;
        let inputs = cols
            .iter()
            .map(|c| sensor.torque_inputs([&columns[c[0]], &columns[c[1]]]))
            .collect();
        Some(Self {
            kind: baseline.kind,
            statics,
            gates: baseline.gates().map(<[_]>::to_vec),
            contact: vec![false; cols.len()],
            cols,
            inputs,
        })
    }

    /// Each target's estimate from one live row, original units; `u` holds the model's
    /// normalised (faulted) inputs of the same row.
    fn step(&mut self, row: &[f64], u: &[f64], sensor: &SoftSensor) -> Vec<f64> {
        let mut out = Vec::with_capacity(self.cols.len());
        for (k, (cols, inputs)) in self.cols.iter().zip(&self.inputs).enumerate() {
            let raw = cols.map(|c| row.get(c).copied().unwrap_or(f64::NAN));
            let f = self
                .statics
                .vertical_force(&sensor.as_sensed(raw, inputs, u));
            out.push(match &self.gates {
                Some(g) => {
                    self.contact[k] = g[k].next(self.contact[k], f);
                    if self.contact[k] { f } else { 0.0 }
                }
                None => f,
            });
        }
        out
    }
}

/// Per-target (MSE, NMSE, R) over row ranges `from .. to` of several runs pooled together.
pub fn pooled_scores(parts: &[(&Run, usize, usize)], nt: usize) -> Vec<(f64, f64, f64)> {
    (0..nt)
        .map(|c| {
            let mut p = Vec::new();
            let mut y = Vec::new();
            for (run, a, b) in parts {
                for i in *a..*b {
                    p.push(run.prediction[i * nt + c]);
                    y.push(run.truth[i * nt + c]);
                }
            }
            (
                metrics::mse(&p, &y),
                metrics::nmse(&p, &y),
                metrics::pearson_r(&p, &y),
            )
        })
        .collect()
}

/// Terrain classification of a sequence.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TerrainResult {
    /// Low-passed readout output, one per sample.
    pub filtered: Vec<f64>,
    /// Predicted class per window.
    pub decisions: Vec<usize>,
    /// Fraction of windows classified right.
    pub accuracy: f64,
    /// Number of windows.
    pub windows: usize,
    /// 3 × 3 confusion (downhill, flat, uphill).
    pub confusion: Confusion,
}

/// How the terrain output is low-passed before windows are classified.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum FilterMode {
    /// Causal, as a robot would run it live (default).
    #[default]
    Causal,
    /// Forward–backward (zero phase), offline only.
    ZeroPhase,
}

/// The paper's classifier: its Butterworth low-pass ([`crate::data::filter::terrain_filter`]), then each
/// `window`-sample window gets the class whose target is nearest to its mean output.
/// Only whole windows whose samples share one true label are scored.
pub fn classify_terrain(
    output: &[f64],
    labels: &[Terrain],
    window: usize,
    fs: f64,
    mode: FilterMode,
) -> Result<TerrainResult> {
    classify_terrain_from(output, labels, 0, window, fs, mode)
}

/// As [`classify_terrain`], but the filter runs over the whole `output` (so it has settled)
/// and only the windows from sample `from` on are classified.
pub fn classify_terrain_from(
    output: &[f64],
    labels: &[Terrain],
    from: usize,
    window: usize,
    fs: f64,
    mode: FilterMode,
) -> Result<TerrainResult> {
    if window == 0 {
        return Err(Error::param("window", 0, "must be at least 1 sample"));
    }
    let sos = crate::data::filter::terrain_filter(fs)?;
    let filtered = match mode {
        FilterMode::Causal => sos.filter(output),
        FilterMode::ZeroPhase => sos.filtfilt(output),
    };
    let mut pairs = Vec::new();
    let mut decisions = Vec::new();
    let n = output.len().min(labels.len());
    let mut start = from;
    while start + window <= n {
        let w = &filtered[start..start + window];
        let mean = w.iter().sum::<f64>() / window as f64;
        let predicted = Terrain::nearest(mean).index();
        decisions.push(predicted);
        let truth = labels[start];
        if labels[start..start + window].iter().all(|&l| l == truth) {
            pairs.push((truth.index(), predicted));
        }
        start += window;
    }
    let confusion = Confusion::from_pairs(&Terrain::LABELS, pairs);
    Ok(TerrainResult {
        filtered,
        decisions,
        accuracy: confusion.accuracy(),
        windows: confusion.total(),
        confusion,
    })
}

/// Every baseline that fits the sensor's columns, fitted on the rows the sensor learned
/// (a static knee model is left out where a target's leg has no knee torque; the physics
/// baselines where the runs have no joints, their geometry `config.leg_lengths` or fitted).
pub fn fit_baselines(
    sensor: &SoftSensor,
    parts: &[(&Run, std::ops::Range<usize>)],
) -> Result<Vec<Baseline>> {
    let mut out = Baseline::fit_all(parts, &sensor.input_names, &sensor.target_names)?;
    out.extend(Baseline::fit_physics(
        parts,
        sensor.input_names.len(),
        &sensor.target_norm,
        sensor.config.leg_lengths,
    )?);
    Ok(out)
}

/// The FIR baseline of [`fit_baselines`] alone, for a score that compares with it only.
pub fn fit_fir(sensor: &SoftSensor, parts: &[(&Run, std::ops::Range<usize>)]) -> Result<Baseline> {
    // The learned ones only: the physics fit's geometry search is no use here.
    Baseline::fit_all(parts, &sensor.input_names, &sensor.target_names)?
        .into_iter()
        .find(|b| b.kind == BaselineKind::Fir)
        .ok_or_else(|| Error::Internal("no FIR baseline was fitted".into()))
}

/// The baselines of the terrain readout: fitted, as it is, on rows of runs (their inputs,
/// with the training faults they hold) to the class targets 0 / 0.5 / 1. A baseline's
/// output is then filtered and decided as the readout's is ([`classify_terrain_from`]).
/// The static knee model needs a leg to read, and the terrain has none: it is left out.
pub fn fit_terrain_baselines(
    sensor: &SoftSensor,
    parts: &[(&Run, &[Terrain], std::ops::Range<usize>)],
) -> Result<Vec<Baseline>> {
    let runs: Vec<(Run, std::ops::Range<usize>)> = parts
        .iter()
        .map(|(run, labels, rows)| {
            let labelled = Run {
                states: Vec::new(),
                features: Vec::new(),
                inputs: run.inputs.clone(),
                prediction: Vec::new(),
                truth: labels.iter().map(|t| t.target()).collect(),
                joints: Vec::new(),
            };
            let end = rows.end.min(labels.len());
            (labelled, rows.start.min(end)..end)
        })
        .collect();
    let refs: Vec<(&Run, std::ops::Range<usize>)> =
        runs.iter().map(|(r, rows)| (r, rows.clone())).collect();
    Baseline::fit_all(&refs, &sensor.input_names, &["terrain".to_string()])
}

/// Each baseline's terrain accuracy over some windows; absent where it was not fitted.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default, TS)]
pub struct TerrainBaselines {
    /// Ridge on the inputs and their recent past.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[ts(optional)]
    pub fir: Option<f64>,
    /// Ridge on the instantaneous inputs.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[ts(optional)]
    pub linear: Option<f64>,
}

impl TerrainBaselines {
    /// Sets the accuracy of `kind`.
    pub fn set(&mut self, kind: BaselineKind, accuracy: f64) {
        match kind {
            BaselineKind::Fir => self.fir = Some(accuracy),
            BaselineKind::Linear => self.linear = Some(accuracy),
            BaselineKind::StaticKnee | BaselineKind::Physics | BaselineKind::PhysicsGated => {}
        }
    }
}

/// The baselines' scores of rows `from .. to` of a run, as [`SoftSensor::score`] scores
/// the ESN's.
pub fn score_baselines(
    sensor: &SoftSensor,
    fitted: &[Baseline],
    run: &Run,
    from: usize,
    to: usize,
) -> Result<BaselineScores> {
    let runs = fitted
        .iter()
        .map(|b| b.run(run))
        .collect::<Result<Vec<_>>>()?;
    Ok(score_baseline_runs(sensor, fitted, &runs, from, to))
}

/// Rows `from .. to` of each baseline's run (`runs[k]` is `fitted[k]`'s), scored as the
/// ESN's rows are.
pub fn score_baseline_runs(
    sensor: &SoftSensor,
    fitted: &[Baseline],
    runs: &[Run],
    from: usize,
    to: usize,
) -> BaselineScores {
    let mut out = BaselineScores::default();
    for (b, run) in fitted.iter().zip(runs) {
        let e = sensor.score("", run, from, to);
        let score = Some(BaselineScore {
            lags: b.window,
            mse: e.mse,
            nmse: e.nmse,
            pearson_r: e.pearson_r,
            targets: e.targets,
            statics: b.statics().copied(),
        });
        match b.kind {
            BaselineKind::Fir => out.fir = score,
            BaselineKind::Linear => out.linear = score,
            BaselineKind::StaticKnee => out.static_knee = score,
            BaselineKind::Physics => out.physics = score,
            BaselineKind::PhysicsGated => out.physics_gated = score,
        }
    }
    out
}

/// Owned scored runs (run, from, to) borrowed as [`pool`] and [`pooled_scores`] take them.
pub fn as_parts(runs: &[(Run, usize, usize)]) -> Vec<(&Run, usize, usize)> {
    runs.iter().map(|(r, a, b)| (r, *a, *b)).collect()
}

/// Rows `from .. to` of several runs' predictions and truth (`targets` wide), one after
/// another: one run to score pooled, as [`pooled_scores`] pools the ESN's.
pub fn pool(parts: &[(&Run, usize, usize)], targets: usize) -> Run {
    let mut out = Run {
        states: Vec::new(),
        features: Vec::new(),
        inputs: Vec::new(),
        prediction: Vec::new(),
        truth: Vec::new(),
        joints: Vec::new(),
    };
    for (run, a, b) in parts {
        let rows = a * targets..b * targets;
        out.prediction
            .extend_from_slice(&run.prediction[rows.clone()]);
        out.truth.extend_from_slice(&run.truth[rows]);
    }
    // The inputs too where every run has them alike: what the pooled out-of-range share reads.
    let width = |run: &Run| {
        let len = run.truth.len() / targets.max(1);
        (len > 0 && run.inputs.len().is_multiple_of(len)).then(|| run.inputs.len() / len)
    };
    let widths: Vec<Option<usize>> = parts.iter().map(|(r, _, _)| width(r)).collect();
    if let Some(Some(w)) = widths.first()
        && widths.iter().all(|x| *x == Some(*w))
    {
        for (run, a, b) in parts {
            out.inputs.extend_from_slice(&run.inputs[a * w..b * w]);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sensor::toy::toy;

    #[test]
    fn live_steps_give_the_batch_predictions_under_every_fault_kind() {
        // The live step starts from zero as the robot does: the batch run alike, unprimed.
        let cfg = TrainConfig {
            warm_up: crate::sensor::warm_up::WarmUp::Washout,
            ..Default::default()
        };
        let (mut sensor, _) = SoftSensor::train(&toy(2000, 0.0), 1600, &cfg, &[]).unwrap();
        let test = toy(300, 0.7);
        let mut run = sensor.run(&test, &[]).unwrap();
        sensor.target_norm.invert(&mut run.prediction);
        // Live rows carry an extra column first and the inputs in the other order.
        let columns: Vec<String> = ["t", "b", "a"].map(String::from).to_vec();
        let mut live = LiveSensor::new(&sensor, &columns).unwrap();
        for (i, u) in test.inputs.chunks(2).enumerate() {
            let out = live.step(&[i as f64, u[1], u[0]], &[]).unwrap();
            assert_eq!(out, vec![run.prediction[i]], "sample {i}");
        }
        // Every fault kind reads live as it does in a batch run (noise seed 0 from sample 0).
        for kind in FaultKind::ALL {
            let window = FaultWindow {
                channels: vec![0],
                start: 0,
                end: test.len(),
                kind,
                seed: 0,
            };
            let mut batch = sensor.run(&test, &[window]).unwrap();
            sensor.target_norm.invert(&mut batch.prediction);
            let mut live = LiveSensor::new(&sensor, &columns).unwrap();
            let mut moved = 0.0f64;
            for (i, u) in test.inputs.chunks(2).enumerate() {
                let out = live.step(&[0.0, u[1], u[0]], &[(0, kind)]).unwrap();
                assert!(
                    (out[0] - batch.prediction[i]).abs() < 1e-9,
                    "{kind:?} sample {i}"
                );
                moved = moved.max((out[0] - run.prediction[i]).abs());
            }
            assert!(
                moved > 0.01,
                "a {kind:?} input changes the estimate ({moved})"
            );
        }
        assert!(
            live.step(&[0.0, 1.0, 2.0], &[(2, FaultKind::Zero)])
                .is_err()
        );
        let e = LiveSensor::new(&sensor, &["t".to_string(), "a".to_string()]).unwrap_err();
        assert!(e.to_string().contains("'b'"), "{e}");
    }

    #[test]
    fn windows_vote_for_the_nearest_target() {
        let mut out = vec![0.02; 300];
        out.extend(vec![0.55; 300]);
        out.extend(vec![0.9; 300]);
        let mut labels = vec![Terrain::Downhill; 300];
        labels.extend(vec![Terrain::Flat; 300]);
        labels.extend(vec![Terrain::Uphill; 300]);
        let r = classify_terrain(&out, &labels, 100, 20.0, FilterMode::ZeroPhase).unwrap();
        assert_eq!(r.windows, 9);
        assert!(r.accuracy > 0.99);
        assert_eq!(r.confusion.counts[1][1], 3);
    }
}

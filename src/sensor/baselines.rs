//! What the reservoir buys: linear models of the same inputs without a reservoir, fitted on
//! the ESN's training rows and scored on its test rows.
//!
//! Each baseline reads a [`Run`]'s normalised inputs (`Run::inputs`, with whatever faults
//! the run had, so a fault-trained ESN is compared with baselines trained on the same
//! faults) and its normalised truth, and fits ridge regression with β = [`BETA`].
//!
//! | Name | Model | Memory |
//! |---|---|---|
//! | `fir` | every input and its last k − 1 samples (k from [`FIR_WINDOWS`], chosen on validation rows of the training part) | k samples |
//! | `linear` | every input, instantaneous | none |
//! | `static_knee` | each leg's target from its own knee torque (Sun et al. 2020, the paper's reference) | none |
//! | `physics` | each leg's vertical force from its joints' statics, F = −J(q)⁻ᵀ τ ([`super::physics`]; the log's Hip2 and Knee torques and angles) | none |
//! | `physics_gated` | `physics`, 0 wherever its own contact trigger says swing | its contact state |
//!
//! The FIR's window is chosen on the training part alone: each training part's last
//! 1 − [`paper::TRAIN_SPLIT`] of rows validate windows fitted on the rows before them; the
//! window with the least validation MSE (the shorter on a tie) is refitted on all training rows. Lagged rows never
//! reach across a run's start (the samples before it read 0, as the reservoir's state
//! starts at 0).

use std::ops::Range;

use serde::{Deserialize, Serialize};
use ts_rs::TS;

use super::physics::{self, LegGeometry, Statics};
use super::run::{Run, split_point};
use crate::data::contact::{self, ContactThreshold};
use crate::data::legs::{self, Joint};
use crate::data::metrics;
use crate::data::normalize::Normalizer;
use crate::error::{Error, Result};
use crate::esn::LinearMap;
use crate::esn::readout::{Cross, Gram, solve};
use crate::paper;

/// Ridge β of every baseline (their features are normalised inputs, as the ESN's are).
pub const BETA: f64 = 1e-9;

/// The FIR windows tried, in samples (the current one included): 0.1 to 1 s at 20 Hz.
pub const FIR_WINDOWS: [usize; 4] = [2, 5, 10, 20];

/// Which baseline.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum BaselineKind {
    /// Ridge on the inputs and their recent past.
    Fir,
    /// Ridge on the instantaneous inputs.
    Linear,
    /// Each leg from its own knee torque.
    StaticKnee,
    /// Each leg's vertical force from its joints' statics.
    Physics,
    /// [`BaselineKind::Physics`] set to 0 in swing.
    PhysicsGated,
}

impl BaselineKind {
    /// The name reports and JSON use.
    pub fn name(self) -> &'static str {
        match self {
            Self::Fir => "fir",
            Self::Linear => "linear",
            Self::StaticKnee => "static_knee",
            Self::Physics => "physics",
            Self::PhysicsGated => "physics_gated",
        }
    }
}

/// Some targets predicted from some input columns.
#[derive(Debug, Clone)]
struct Group {
    cols: Vec<usize>,
    targets: Vec<usize>,
    map: LinearMap,
}

/// A fitted baseline.
#[derive(Debug, Clone)]
pub struct Baseline {
    /// Which baseline.
    pub kind: BaselineKind,
    /// Samples each prediction reads per input (1: instantaneous).
    pub window: usize,
    inputs: usize,
    outputs: usize,
    groups: Vec<Group>,
    /// The physics baselines' model and where it reads: none for the learned ones.
    physics: Option<PhysicsModel>,
}

/// A physics baseline's statics, its gate and the targets' scaling.
#[derive(Debug, Clone)]
struct PhysicsModel {
    statics: Statics,
    /// Each target's contact trigger, for the gated variant.
    gates: Option<Vec<ContactThreshold>>,
    target_norm: Normalizer,
}

/// Rows lagged at a time: the lagged features of a block (rows × inputs × window) stay
/// small whatever the log's length.
const BLOCK: usize = 512;

/// Rows `rows` of a run, lagged: row t holds, for each lag 0 .. window and each column of
/// `cols`, the input at t − lag (0 before the run's start). Lag-major, so the features of a
/// shorter window are a prefix of a longer one's.
fn lagged(run: &Run, inputs: usize, cols: &[usize], window: usize, rows: Range<usize>) -> Vec<f64> {
    let mut out = Vec::with_capacity(rows.len() * cols.len() * window);
    for t in rows {
        for lag in 0..window {
            match t.checked_sub(lag) {
                Some(s) => out.extend(cols.iter().map(|&c| run.inputs[s * inputs + c])),
                None => out.extend(std::iter::repeat_n(0.0, cols.len())),
            }
        }
    }
    out
}

/// Sums of the lagged rows of runs against some of their targets, a block at a time.
struct Sums {
    gram: Gram,
    cross: Cross,
}

impl Sums {
    fn of(
        parts: &[(&Run, Range<usize>)],
        (inputs, outputs): (usize, usize),
        cols: &[usize],
        targets: &[usize],
        window: usize,
    ) -> Self {
        let f = cols.len() * window;
        let mut s = Sums {
            gram: Gram::new(f),
            cross: Cross::new(f, targets.len()),
        };
        for (run, rows) in parts {
            for start in rows.clone().step_by(BLOCK) {
                let block = start..(start + BLOCK).min(rows.end);
                let x = lagged(run, inputs, cols, window, block.clone());
                let y: Vec<f64> = block
                    .flat_map(|t| targets.iter().map(move |&k| run.truth[t * outputs + k]))
                    .collect();
                s.gram.add(&x);
                s.cross.add(&x, &y);
            }
        }
        s
    }

    /// The ridge map of the first `window` lags (a prefix of the features).
    fn solve(&self, cols: usize, window: usize) -> Result<LinearMap> {
        let k = cols * window;
        solve(&self.gram.leading(k), &self.cross.leading(k), BETA, true)
    }
}

impl Baseline {
    /// Every baseline that fits these columns, on rows of training runs (`Run::inputs`,
    /// `Run::truth`): the FIR with its window chosen on validation rows (module doc), the
    /// linear model, and the static knee model where every target's leg has a knee torque.
    /// The FIR's and the linear model's sums are taken once, at the longest window: a
    /// shorter window's are their leading block.
    pub fn fit_all(
        parts: &[(&Run, Range<usize>)],
        input_names: &[String],
        target_names: &[String],
    ) -> Result<Vec<Self>> {
        let shape = (input_names.len(), target_names.len());
        if parts.iter().all(|(_, r)| r.is_empty()) {
            return Err(Error::NotEnoughData(
                "the baselines have no training rows".into(),
            ));
        }
        let all: Vec<usize> = (0..shape.0).collect();
        let outs: Vec<usize> = (0..shape.1).collect();
        let longest = FIR_WINDOWS.iter().copied().max().unwrap_or(1);
        // Each part's last rows validate the FIR's windows.
        let mut fit = Vec::with_capacity(parts.len());
        let mut check = Vec::with_capacity(parts.len());
        for (run, rows) in parts {
            let cut = rows.start + split_point(rows.len(), paper::TRAIN_SPLIT)?;
            fit.push((*run, rows.start..cut));
            check.push((*run, cut..rows.end));
        }
        let mut sums = Sums::of(&fit, shape, &all, &outs, longest);
        let held = Sums::of(&check, shape, &all, &outs, longest);
        let mut window = longest;
        if held.gram.count() > 0 && sums.gram.count() > 0 {
            let mut best: Option<(f64, usize)> = None;
            for w in FIR_WINDOWS {
                let b = Self::with_map(BaselineKind::Fir, w, shape, &all, sums.solve(shape.0, w)?);
                let mse = b.mse(&check)?;
                // A longer window must be better by more than rounding: on a tie the
                // shorter one stays (windows are tried shortest first).
                if best.is_none_or(|(m, _)| mse < m - (1e-9 * m + 1e-15)) {
                    best = Some((mse, w));
                }
            }
            window = best.map_or(longest, |(_, w)| w);
        }
        sums.gram.merge(&held.gram);
        sums.cross.merge(&held.cross);
        let mut out = vec![
            Self::with_map(
                BaselineKind::Fir,
                window,
                shape,
                &all,
                sums.solve(shape.0, window)?,
            ),
            Self::with_map(
                BaselineKind::Linear,
                1,
                shape,
                &all,
                sums.solve(shape.0, 1)?,
            ),
        ];
        let knees: Option<Vec<Vec<usize>>> = target_names
            .iter()
            .map(|name| {
                let leg = legs::classify(name).leg?;
                let knee = legs::channels(input_names, leg, &[Joint::Knee]);
                (!knee.is_empty()).then_some(knee)
            })
            .collect();
        if let Some(knees) = knees {
            let groups = knees
                .into_iter()
                .enumerate()
                .map(|(k, cols)| {
                    let map = Sums::of(parts, shape, &cols, &[k], 1).solve(cols.len(), 1)?;
                    Ok(Group {
                        cols,
                        targets: vec![k],
                        map,
                    })
                })
                .collect::<Result<Vec<_>>>()?;
            out.push(Self {
                kind: BaselineKind::StaticKnee,
                window: 1,
                inputs: shape.0,
                outputs: shape.1,
                groups,
                physics: None,
            });
        }
        Ok(out)
    }

    /// A baseline of one map from `cols` (lagged `window` samples) to every target.
    fn with_map(
        kind: BaselineKind,
        window: usize,
        (inputs, outputs): (usize, usize),
        cols: &[usize],
        map: LinearMap,
    ) -> Self {
        Self {
            kind,
            window,
            inputs,
            outputs,
            groups: vec![Group {
                cols: cols.to_vec(),
                targets: (0..outputs).collect(),
                map,
            }],
            physics: None,
        }
    }

    /// The physics baselines ([`super::physics`]) on rows of training runs: `physics`, and
    /// `physics_gated` where every target is a force never below 0 there. None where the
    /// runs have no joints. The geometry is `given`, or fitted on the rows.
    pub fn fit_physics(
        parts: &[(&Run, Range<usize>)],
        inputs: usize,
        target_norm: &Normalizer,
        given: Option<LegGeometry>,
    ) -> Result<Vec<Self>> {
        let outputs = target_norm.offset.len();
        let rows: Vec<(&Run, usize, usize)> = parts
            .iter()
            .map(|(r, rows)| (*r, rows.start, rows.end))
            .collect();
        let orig = |k: usize, v: f64| target_norm.invert_one(k, v);
        let Some(statics) = physics::fit(&rows, outputs, orig, given)? else {
            return Ok(Vec::new());
        };
        let model = |gates| PhysicsModel {
            statics,
            gates,
            target_norm: target_norm.clone(),
        };
        let of = |kind, physics| Self {
            kind,
            window: 1,
            inputs,
            outputs,
            groups: Vec::new(),
            physics: Some(physics),
        };
        let mut out = vec![of(BaselineKind::Physics, model(None))];
        // Each target's gate from the estimate against the measured force on the same rows;
        // each run's estimate made once for every target.
        let estimates: Vec<Vec<f64>> = rows
            .iter()
            .map(|(run, _, _)| physics::estimate(&statics, run))
            .collect();
        let gates: Option<Vec<ContactThreshold>> = (0..outputs)
            .map(|k| {
                let (mut est, mut truth) = (Vec::new(), Vec::new());
                for ((run, a, z), e) in rows.iter().zip(&estimates) {
                    if e.len() != run.truth.len() {
                        continue;
                    }
                    for t in *a..*z {
                        est.push(e[t * outputs + k]);
                        truth.push(orig(k, run.truth[t * outputs + k]));
                    }
                }
                contact::fit_force(&est, &truth)
            })
            .collect();
        if let Some(g) = gates {
            out.push(of(BaselineKind::PhysicsGated, model(Some(g))));
        }
        Ok(out)
    }

    /// The statics a physics baseline reads the joints with (none for the learned ones).
    pub fn statics(&self) -> Option<&Statics> {
        self.physics.as_ref().map(|p| &p.statics)
    }

    /// Each target's contact trigger of the gated physics baseline (none for the others).
    pub fn gates(&self) -> Option<&[ContactThreshold]> {
        self.physics.as_ref().and_then(|p| p.gates.as_deref())
    }

    /// Mean squared error over rows of runs, every target.
    fn mse(&self, parts: &[(&Run, Range<usize>)]) -> Result<f64> {
        let (mut pred, mut truth) = (Vec::new(), Vec::new());
        for (run, rows) in parts {
            pred.extend(self.predict_rows(run, rows.clone())?);
            truth.extend_from_slice(&run.truth[rows.start * self.outputs..rows.end * self.outputs]);
        }
        Ok(metrics::mse(&pred, &truth))
    }

    /// Predictions for rows of a run (normalised units, rows × targets), a block at a time.
    fn predict_rows(&self, run: &Run, rows: Range<usize>) -> Result<Vec<f64>> {
        let m = self.outputs;
        let mut out = vec![0.0; rows.len() * m];
        for start in rows.clone().step_by(BLOCK) {
            let block = start..(start + BLOCK).min(rows.end);
            for g in &self.groups {
                let x = lagged(run, self.inputs, &g.cols, self.window, block.clone());
                let p = g.map.predict(&x)?;
                for (r, values) in p.chunks_exact(g.targets.len()).enumerate() {
                    let row = block.start - rows.start + r;
                    for (&k, v) in g.targets.iter().zip(values) {
                        out[row * m + k] = *v;
                    }
                }
            }
        }
        Ok(out)
    }

    /// Predictions for every row of a run (normalised units, T × targets).
    pub fn predict(&self, run: &Run) -> Result<Vec<f64>> {
        if let Some(p) = &self.physics {
            let est = physics::estimate(&p.statics, run);
            if est.len() != run.truth.len() {
                return Err(Error::Shape(format!(
                    "the {} baseline reads each target's leg joints, which this run has not",
                    self.kind.name()
                )));
            }
            let mut est = match &p.gates {
                Some(g) => physics::gated(&est, self.outputs, g),
                None => est,
            };
            p.target_norm.apply(&mut est);
            return Ok(est);
        }
        self.predict_rows(run, 0..run.inputs.len() / self.inputs.max(1))
    }

    /// A copy of `run` whose predictions are this baseline's, for scoring as the ESN's are.
    pub fn run(&self, run: &Run) -> Result<Run> {
        Ok(Run {
            states: Vec::new(),
            features: Vec::new(),
            inputs: Vec::new(),
            prediction: self.predict(run)?,
            truth: run.truth.clone(),
            joints: Vec::new(),
        })
    }
}

/// A baseline run one sample at a time on the normalised (faulted) inputs a live ESN reads,
/// as [`Baseline::predict`] runs a whole log: it keeps the last `window` input rows, which
/// read 0 before the first sample as before a run's start.
#[derive(Debug, Clone)]
pub struct LiveBaseline {
    baseline: Baseline,
    /// The last `window` input rows, newest first (window × inputs).
    recent: Vec<f64>,
    /// One group's lagged features (a buffer kept between steps).
    x: Vec<f64>,
}

impl LiveBaseline {
    /// Starts `baseline` with no samples seen.
    pub fn new(baseline: Baseline) -> Self {
        let recent = vec![0.0; baseline.window * baseline.inputs];
        Self {
            baseline,
            recent,
            x: Vec::new(),
        }
    }

    /// Which baseline.
    pub fn kind(&self) -> BaselineKind {
        self.baseline.kind
    }

    /// One sample: `u` holds the normalised inputs; returns every target, normalised.
    pub fn step(&mut self, u: &[f64]) -> Result<Vec<f64>> {
        let b = &self.baseline;
        let n = b.inputs;
        if u.len() != n {
            return Err(Error::Shape(format!(
                "{} baseline: a live row of {} inputs for {n}",
                b.kind.name(),
                u.len()
            )));
        }
        self.recent.copy_within(..(b.window - 1) * n, n);
        self.recent[..n].copy_from_slice(u);
        let mut out = vec![0.0; b.outputs];
        for g in &b.groups {
            self.x.clear();
            for lag in 0..b.window {
                let row = &self.recent[lag * n..(lag + 1) * n];
                self.x.extend(g.cols.iter().map(|&c| row[c]));
            }
            for (&k, v) in g.targets.iter().zip(g.map.predict(&self.x)?) {
                out[k] = v;
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    /// Two white-noise inputs (a sinusoid's past would be two of its own samples, so any
    /// window would hold a delay); target 0 = input 0 three samples back, target 1 = input
    /// 1 now.
    fn run(t: usize) -> Run {
        let mut state = 0x9E37_79B9_7F4A_7C15_u64;
        let mut noise = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let inputs: Vec<f64> = (0..2 * t).map(|_| noise()).collect();
        let truth = (0..t)
            .flat_map(|i| {
                let past = if i >= 3 { inputs[(i - 3) * 2] } else { 0.0 };
                [past, inputs[i * 2 + 1]]
            })
            .collect();
        Run {
            states: vec![],
            features: vec![],
            inputs,
            prediction: vec![],
            truth,
            joints: Vec::new(),
        }
    }

    fn fit(
        kind: BaselineKind,
        parts: &[(&Run, Range<usize>)],
        ni: &[String],
        nt: &[String],
    ) -> Option<Baseline> {
        Baseline::fit_all(parts, ni, nt)
            .unwrap()
            .into_iter()
            .find(|b| b.kind == kind)
    }

    #[test]
    fn the_fir_finds_a_delay_the_instantaneous_models_cannot() {
        let r = run(1000);
        let (ni, nt) = (
            names(&["FR_hip2_tau", "FR_knee_tau"]),
            names(&["FR_grf", "FL_grf"]),
        );
        let parts = [(&r, 10..800)];
        let fir = fit(BaselineKind::Fir, &parts, &ni, &nt).unwrap();
        // The smallest window that holds the delay of 3.
        assert_eq!(fir.window, 5);
        let lin = fit(BaselineKind::Linear, &parts, &ni, &nt).unwrap();
        let err = |b: &Baseline| {
            let p = b.predict(&r).unwrap();
            (800..1000)
                .map(|t| (p[t * 2] - r.truth[t * 2]).powi(2))
                .sum::<f64>()
                / 200.0
        };
        assert!(err(&fir) < 1e-12, "fir {}", err(&fir));
        assert!(err(&lin) > 0.05, "linear {}", err(&lin)); // the variance of the noise, 1/12
        // Lags never reach before the run's start.
        assert_eq!(
            lagged(&r, 2, &[0, 1], 3, 0..1),
            [r.inputs[0], r.inputs[1], 0.0, 0.0, 0.0, 0.0]
        );
    }

    #[test]
    fn a_live_baseline_step_by_step_predicts_what_the_batch_run_does() {
        let r = run(300);
        let ni = names(&["FR_hip2_tau", "FR_knee_tau"]);
        let nt = names(&["FR_grf", "FL_grf"]);
        for b in Baseline::fit_all(&[(&r, 0..250)], &ni, &nt).unwrap() {
            let batch = b.predict(&r).unwrap();
            let mut live = LiveBaseline::new(b.clone());
            for (t, u) in r.inputs.chunks_exact(2).enumerate() {
                let p = live.step(u).unwrap();
                for k in 0..2 {
                    let want = batch[t * 2 + k];
                    assert!(
                        (p[k] - want).abs() < 1e-12,
                        "{:?} row {t} target {k}: {} vs {want}",
                        b.kind,
                        p[k]
                    );
                }
            }
            assert!(live.step(&[0.0]).is_err());
        }
    }

    #[test]
    fn the_static_knee_model_reads_its_own_legs_knee_only() {
        let r = run(600);
        let ni = names(&["FR_knee_tau", "FL_knee_tau"]);
        let nt = names(&["FL_grf", "FR_grf"]);
        let b = fit(BaselineKind::StaticKnee, &[(&r, 0..600)], &ni, &nt).unwrap();
        // Each target reads its own leg's knee column, whatever the order of the names.
        assert_eq!(b.groups[0].cols, [1]);
        assert_eq!(b.groups[1].cols, [0]);
        // Without a knee torque of each target's leg there is no static knee model.
        let none = names(&["FR_hip2_tau", "FL_hip2_tau"]);
        assert!(fit(BaselineKind::StaticKnee, &[(&r, 0..600)], &none, &nt).is_none());
    }
}

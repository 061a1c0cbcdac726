//! `echoleg reproduce`: the paper's experiments on echoleg's own simulated robot, each
//! figure as mean ± sd over reservoir seeds. Pure: takes the three terrain logs as
//! [`Table`]s and returns a [`Report`]; the CLI reads files, times and writes.
//!
//! How the data are split (the paper's protocol, made explicit):
//! - The **GRF readout** learns rows `washout .. 80 %` of the flat log. Test sets: the
//!   other 20 % of flat (reservoir state continuing from training), all of uphill and all
//!   of downhill (each from a zero state, its first `washout` rows not scored).
//! - The **terrain readout** needs all three classes, so it learns rows `washout .. 80 %` of
//!   *each* log, from the same harvested states; its test windows are the last 20 % of each.
//! - **Test faults** (Table 2, Fig. 6, Fig. 7): the front right leg's channels fail for
//!   200 samples in each GRF test set, starting 500 scored samples in. Both the faulty and
//!   the healthy case are scored over those same windows (600 samples, all legs), so the
//!   two numbers compare like with like.
//! - **Terrain under a fault**: the front right leg's Hip2 + Knee fail over the terrain
//!   test rows of uphill and downhill (1 000 + 1 000 = 2 000 samples).
//! - **Training faults**: the paper's schedule (Hip2 + Knee of one leg, 100 of every 500
//!   samples, legs in turn) on every training row, for both readouts.
//! - **Fault kinds**: every fault experiment runs once per [`FaultKind`], the same kind in
//!   training and test; the report's top-level fault tables are the default kind's.

use serde::Serialize;

use crate::data::faults::{FaultKind, FaultWindow, TrainingFaults};
use crate::data::legs::{self, Joint, Leg};
use crate::data::mapping::{ColumnMapping, Dataset};
use crate::data::metrics::Confusion;
use crate::data::table::Table;
use crate::data::terrain::Terrain;
use crate::error::{Error, Result};
use crate::esn::{LinearMap, ReadoutKind, ReadoutParams, Rule};
use crate::paper;
use crate::sensor::baselines::{Baseline, BaselineKind};
use crate::sensor::choice::Method;
use crate::sensor::pipeline::{
    FilterMode, Run, SoftSensor, TrainConfig, TrainPart, as_parts, classify_terrain_from,
    fit_baselines, fit_terrain_baselines, pooled_scores, score_baselines, split_point,
};
use crate::sensor::validation::choose;

pub use super::stat::Stat;

/// Table 2: one train × test fault case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Table2Entry {
    /// Trained with the fault schedule.
    pub train_faults: bool,
    /// Tested with the front right fault.
    pub test_faults: bool,
    /// MSE mean over seeds (normalised units, all legs).
    pub mse_mean: f64,
    /// MSE sd over seeds.
    pub mse_std: f64,
    /// Pearson R, mean over seeds.
    pub pearson_r: f64,
    /// Pearson R, sd over seeds.
    pub pearson_r_std: f64,
}

/// Terrain accuracy of one case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TerrainEntry {
    /// `no_faults`, `test_faults` or `trained_with_faults`.
    pub case: String,
    /// Accuracy, mean over seeds.
    pub accuracy: f64,
    /// Accuracy, sd over seeds.
    pub accuracy_std: f64,
    /// Windows per seed.
    pub windows: usize,
    /// Confusion summed over seeds (rows true, columns decided: downhill, flat, uphill).
    pub confusion: Vec<Vec<usize>>,
}

/// NMSE per terrain.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PerTerrain {
    /// Held-out flat.
    pub flat: f64,
    /// Uphill.
    pub uphill: f64,
    /// Downhill.
    pub downhill: f64,
}

/// Fig. 3: one input set.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InputsEntry {
    /// 12 (Hip1 + Hip2 + Knee), 8 (Hip2 + Knee), 4 (Knee) torques, or [`ANGLES`] (the 8
    /// torques and their joints' angles).
    pub joints: usize,
    /// NMSE mean over seeds, per terrain.
    pub nmse: PerTerrain,
    /// NMSE sd over seeds, per terrain.
    pub nmse_std: PerTerrain,
}

/// Fig. 7: NMSE under one choice of front right joints failing.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fig7Entry {
    /// `hip2`, `knee` or `both`.
    pub fault: String,
    /// Trained with the fault schedule.
    pub train_faults: bool,
    /// NMSE over the fault windows, mean over seeds.
    pub nmse_mean: f64,
    /// sd over seeds.
    pub nmse_std: f64,
}

/// Fig. 6: one leg's MSE over the front right fault windows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fig6Entry {
    /// The leg of the target (`FL`, `FR`, `HL`, `HR`), or the target's name.
    pub leg: String,
    /// MSE (normalised units), mean over seeds, of the network trained without faults.
    pub mse_trained_without: f64,
    /// The same, trained with the fault schedule.
    pub mse_trained_with: f64,
}

/// Table 2, Fig. 6, Fig. 7 and terrain under one fault kind.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FaultKindReport {
    /// The kind, in training and test.
    pub kind: FaultKind,
    /// What it means physically.
    pub meaning: String,
    /// Table 2.
    pub table2: Vec<Table2Entry>,
    /// Terrain classification.
    pub terrain: Vec<TerrainEntry>,
    /// Fig. 6.
    pub fig6: Vec<Fig6Entry>,
    /// Fig. 7.
    pub fig7: Vec<Fig7Entry>,
    /// The same tables for the baselines, fitted with and without this kind's training
    /// faults (absent where the report is of another method's networks).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub baselines: Option<BaselineFaults>,
}

/// The terrain accuracy of one way to train or decide the terrain readout.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TerrainVariantEntry {
    /// Short name.
    pub name: String,
    /// What changes against the paper's readout, and why it is a fair thing to try.
    pub description: String,
    /// Accuracy under the FR fault, mean over seeds.
    pub accuracy: f64,
    /// sd over seeds.
    pub accuracy_std: f64,
    /// Confusion summed over seeds.
    pub confusion: Vec<Vec<usize>>,
}

/// One change to the ESN within the paper's frame, scored against the FIR baseline: NMSE
/// per test set without faults (8 joints), mean and sd over seeds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EsnVariantEntry {
    /// Short name.
    pub name: String,
    /// What changes against Table 1, and why it might buy memory a linear filter lacks.
    pub description: String,
    /// NMSE per test set, mean over seeds.
    pub nmse: PerTerrain,
    /// sd over seeds.
    pub nmse_std: PerTerrain,
    /// What each seed chose, for a variant chosen on validation rows (empty otherwise).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub chosen: Vec<String>,
}

/// One network trained without faults, scored healthy and under the FR fault (default
/// kind): how far an untrained fault throws it, on the faulty leg and on the others.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FaultRobustnessEntry {
    /// `table1`, `default` (the validated choice) or `fir`.
    pub network: String,
    /// The ridge readout's β (the FIR's own β for `fir`).
    pub beta: f64,
    /// MSE over the fault windows' rows without the fault, mean over seeds and legs.
    pub healthy_mse: f64,
    /// FR's MSE over the FR fault windows.
    pub fault_mse_fr: f64,
    /// The other legs' mean MSE over the same windows.
    pub fault_mse_others: f64,
}

/// A model scored on the no-fault GRF test sets.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelEntry {
    /// `static_knee`, `linear_8`, `fir`, `esn` (baselines) or `rls`, `ridge` (readouts).
    pub name: String,
    /// Samples of each input a baseline reads (the FIR's chosen window; 1: instantaneous);
    /// absent for the ESN's entries.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lags: Option<usize>,
    /// MSE (normalised units, all legs), mean over seeds.
    pub mse: f64,
    /// Pearson R, mean over seeds.
    pub pearson_r: f64,
}

/// Table 2 for one baseline: trained on the same rows as the ESN, with or without the
/// same training faults, scored over the same fault windows (default fault kind).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BaselineTable2Entry {
    /// `static_knee`, `linear_8` or `fir`.
    pub name: String,
    /// Samples of each input it reads.
    pub lags: usize,
    /// Trained with the paper's fault schedule.
    pub train_faults: bool,
    /// FR fault in the test windows.
    pub test_faults: bool,
    /// MSE over the fault windows.
    pub mse: f64,
    /// Pearson R over the fault windows.
    pub pearson_r: f64,
}

/// Fig. 6 for one baseline: one leg's MSE over the FR fault windows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BaselineFig6Entry {
    /// `static_knee`, `linear_8` or `fir`.
    pub name: String,
    /// Samples of each input it reads.
    pub lags: usize,
    /// The leg of the target, as in [`Fig6Entry`].
    pub leg: String,
    /// MSE (normalised units), fitted without training faults.
    pub mse_trained_without: f64,
    /// The same, fitted with the kind's training faults.
    pub mse_trained_with: f64,
}

/// Fig. 7 for one baseline: NMSE under one choice of front right joints failing.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BaselineFig7Entry {
    /// `static_knee`, `linear_8` or `fir`.
    pub name: String,
    /// Samples of each input it reads.
    pub lags: usize,
    /// `hip2`, `knee` or `both`.
    pub fault: String,
    /// Fitted with the kind's training faults.
    pub train_faults: bool,
    /// NMSE over the fault windows.
    pub nmse: f64,
}

/// Table 2, Fig. 6 and Fig. 7 for every baseline under one fault kind. They do not
/// depend on the reservoir's seed: fitted once per kind.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BaselineFaults {
    /// Table 2.
    pub table2: Vec<BaselineTable2Entry>,
    /// Fig. 6.
    pub fig6: Vec<BaselineFig6Entry>,
    /// Fig. 7.
    pub fig7: Vec<BaselineFig7Entry>,
}

/// A baseline's terrain accuracy in one of the terrain table's cases (it does not depend on
/// the reservoir's seed).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BaselineClassifyEntry {
    /// `fir` or `linear_8`.
    pub name: String,
    /// Samples of each input it reads.
    pub lags: usize,
    /// `no_faults`, `test_faults` or `trained_with_faults`, as in `terrain`.
    pub case: String,
    /// Accuracy over the test windows.
    pub accuracy: f64,
    /// Confusion (rows true, columns decided: downhill, flat, uphill).
    pub confusion: Vec<Vec<usize>>,
}

/// A baseline's NMSE per test set (it does not depend on the reservoir's seed).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BaselineTerrainEntry {
    /// `static_knee`, `linear_8` or `fir`.
    pub name: String,
    /// Samples of each input it reads.
    pub lags: usize,
    /// NMSE per test set.
    pub nmse: PerTerrain,
}

/// §3.2's small network: 15 units, front right leg only, noisy and filtered inputs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SmallEntry {
    /// Reservoir units.
    pub units: usize,
    /// Patterns (the first ones of the flat log), split 80 / 20.
    pub samples: usize,
    /// Sensor noise added to the two torques (N·m, sd).
    pub noise_sd: f64,
    /// MSE on the held-out 20 % (z-score units), mean over seeds.
    pub mse: f64,
    /// Pearson R there, mean over seeds.
    pub pearson_r: f64,
    /// The FIR baseline on the same noisy, filtered inputs and rows (its window chosen on
    /// the training rows' validation tail): MSE, mean over seeds.
    pub fir_mse: f64,
    /// Its Pearson R, mean over seeds.
    pub fir_pearson_r: f64,
}

/// Everything `echoleg reproduce` reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// Reservoir seeds used.
    pub seeds: Vec<u64>,
    /// Samples per terrain log.
    pub samples: PerTerrainCount,
    /// Table 2 (default fault kind).
    pub table2: Vec<Table2Entry>,
    /// Terrain classification (default fault kind).
    pub terrain: Vec<TerrainEntry>,
    /// Fig. 3.
    pub inputs: Vec<InputsEntry>,
    /// Fig. 7 (default fault kind).
    pub fault_kinds: Vec<Fig7Entry>,
    /// The fault kind of `table2`, `terrain` and `fault_kinds`.
    pub default_fault_kind: FaultKind,
    /// Every fault experiment for each fault kind, the default first.
    pub by_fault_kind: Vec<FaultKindReport>,
    /// The fault experiments of echoleg's default method (Table 1 with its leak rate and
    /// direct inputs chosen on validation), the default fault kind.
    pub validated: ValidatedReport,
    /// Ways to train and decide the terrain readout, under the default kind's FR fault
    /// after fault training; the first is the paper's (`terrain[2]`).
    pub terrain_variants: Vec<TerrainVariantEntry>,
    /// Baselines against the ESN.
    pub baselines: Vec<ModelEntry>,
    /// Table 2's four cases for each baseline (default fault kind).
    pub baselines_table2: Vec<BaselineTable2Entry>,
    /// The terrain table's three cases for each baseline that can classify.
    pub baselines_terrain: Vec<BaselineClassifyEntry>,
    /// The baselines' NMSE per test set (no faults), beside Fig. 3's 8-joint ESN row.
    pub baselines_by_terrain: Vec<BaselineTerrainEntry>,
    /// Changes to the ESN against the FIR baseline (no faults, 8 joints); the first is
    /// Table 1's network (Fig. 3's 8-joint row).
    pub esn_variants: Vec<EsnVariantEntry>,
    /// Networks trained without faults under the FR fault, by the readout's β, beside the
    /// FIR: why an untrained fault hurts the ESN more than the FIR.
    pub fault_robustness: Vec<FaultRobustnessEntry>,
    /// RLS against ridge (accuracy; the CLI adds training times).
    pub readouts: Vec<ModelEntry>,
    /// (g) §3.2's small network.
    pub small_network: SmallEntry,
    /// The logs cut into 5 s runs: what each warm-up costs against the logs uncut.
    pub short_runs: Vec<super::short_runs::ShortRunsEntry>,
    /// A bank of readouts on one reservoir under the FR fault.
    pub readout_bank: BankEntry,
    /// Series for the figures, from the first seed.
    pub figures: Figures,
}

/// The fault experiments of echoleg's default method, beside Table 1's.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ValidatedReport {
    /// The method ([`Method::Validated`]).
    pub method: Method,
    /// Table 2, Fig. 6, Fig. 7 and terrain, each network trained as chosen.
    pub faults: FaultKindReport,
    /// Per seed, the choice for the network trained without faults.
    pub chosen_without_faults: Vec<String>,
    /// Per seed, the choice for the network trained with faults.
    pub chosen_with_faults: Vec<String>,
}

/// Rows per log.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PerTerrainCount {
    /// Flat.
    pub flat: usize,
    /// Uphill.
    pub uphill: usize,
    /// Downhill.
    pub downhill: usize,
}

/// Series behind the report's figures (first seed), in original units.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Figures {
    /// First and one-past-last sample of the FR fault window in the flat tail.
    pub fault_window: [usize; 2],
    /// Flat log rows shown (around the fault window).
    pub rows: [usize; 2],
    /// Actual FR GRF (N) over `rows`.
    pub fr_actual: Vec<f64>,
    /// FR GRF predicted by the ESN trained without faults, FR fault on.
    pub fr_untrained: Vec<f64>,
    /// FR GRF predicted by the ESN trained with faults, FR fault on.
    pub fr_trained: Vec<f64>,
    /// Terrain test rows of downhill, flat, uphill one after the other: filtered output.
    pub terrain_filtered: Vec<f64>,
    /// Their targets.
    pub terrain_target: Vec<f64>,
}

const FAULT_LEN: usize = paper::TEST_FAULT_LENGTH;
const FAULT_OFFSET: usize = 500;
const WINDOW: usize = paper::TERRAIN_WINDOW;
const FS: f64 = paper::SAMPLE_RATE;

struct Logs {
    flat: Dataset,
    uphill: Dataset,
    downhill: Dataset,
}

fn mapping(joints: usize) -> ColumnMapping {
    let inputs = match joints {
        12 => "*_hip1_tau,*_hip2_tau,*_knee_tau",
        ANGLES => "*_hip2_tau,*_knee_tau,*_hip2_q,*_knee_q",
        4 => "*_knee_tau",
        _ => "*_hip2_tau,*_knee_tau",
    };
    ColumnMapping::from_lists(inputs, "*_grf", Some("terrain"))
}

/// Fig. 3's input set of the 8 Hip2 + Knee torques with their joints' 8 angles beside
/// them: what the physics baseline reads, given to the ESN.
pub const ANGLES: usize = 16;

fn logs(tables: [&Table; 3], joints: usize) -> Result<Logs> {
    // Inputs in the canonical leg-major order (FL hip2, FL knee, FR hip2, …), whatever the
    // glob order, so channel groups are per leg.
    let m = mapping(joints);
    let [flat, uphill, downhill] = tables.map(|t| t.dataset(&m));
    let out = Logs {
        flat: flat?,
        uphill: uphill?,
        downhill: downhill?,
    };
    for ds in [&out.flat, &out.uphill, &out.downhill] {
        if ds.terrain.is_none() {
            return Err(Error::Mapping {
                file: ds.name.clone(),
                message: "needs a terrain column".into(),
            });
        }
    }
    Ok(out)
}

fn schedule(d: &Dataset, end: usize, faults: Option<FaultKind>) -> Result<Vec<FaultWindow>> {
    let training = match faults {
        None => TrainingFaults::None,
        Some(kind) => TrainingFaults::Paper {
            kind,
            period: paper::FAULT_PERIOD,
            length: paper::FAULT_LENGTH,
        },
    };
    training.windows(end, &d.input_names)
}

/// A trained sensor with its runs over the three logs (no test faults).
struct Trained {
    sensor: SoftSensor,
    flat_end: usize,
    /// The flat log's training run (inputs after the training faults), for baselines.
    flat_run: Run,
}

/// Trains on the flat log (and the terrain readout on all three when `terrain`), with the
/// paper's fault schedule reading `faults` when given.
fn train(
    logs: &Logs,
    config: &TrainConfig,
    faults: Option<FaultKind>,
    terrain: bool,
) -> Result<Trained> {
    train_with(logs, config, &|d, end| schedule(d, end, faults), terrain)
}

/// [`train`] with each log's training faults from `faults(log, training rows)`.
fn train_with(
    logs: &Logs,
    config: &TrainConfig,
    faults: &dyn Fn(&Dataset, usize) -> Result<Vec<FaultWindow>>,
    terrain: bool,
) -> Result<Trained> {
    let flat_end = split_point(logs.flat.len(), paper::TRAIN_SPLIT)?;
    let fs = faults(&logs.flat, flat_end)?;
    let (mut sensor, mut runs) = SoftSensor::train_parts(
        &[TrainPart {
            data: &logs.flat,
            train_end: flat_end,
            faults: &fs,
        }],
        config,
    )?;
    let flat_run = runs.remove(0);
    if terrain {
        let washout = config.reservoir.washout;
        let mut slopes: Vec<(Run, &Dataset, usize)> = Vec::new();
        for d in [&logs.uphill, &logs.downhill] {
            let end = split_point(d.len(), paper::TRAIN_SPLIT)?;
            let r = sensor.run(d, &faults(d, end)?)?;
            slopes.push((r, d, end));
        }
        let parts: Vec<(&Run, &[Terrain], std::ops::Range<usize>)> =
            std::iter::once((&flat_run, &logs.flat, flat_end))
                .chain(slopes.iter().map(|(r, d, end)| (r, *d, *end)))
                .map(|(r, d, end)| {
                    (
                        r,
                        d.terrain.as_deref().unwrap_or(&[]),
                        washout.min(end)..end,
                    )
                })
                .collect();
        sensor.train_terrain(&parts)?;
    }
    Ok(Trained {
        sensor,
        flat_end,
        flat_run,
    })
}

/// Scored rows of the three GRF test sets: (dataset, first row, end row).
fn test_sets<'a>(logs: &'a Logs, t: &Trained, washout: usize) -> [(&'a Dataset, usize, usize); 3] {
    [
        (&logs.flat, t.flat_end, logs.flat.len()),
        (&logs.uphill, washout, logs.uphill.len()),
        (&logs.downhill, washout, logs.downhill.len()),
    ]
}

/// Pooled scores over row ranges of runs: (MSE, NMSE, R), each the mean over targets.
fn pooled(parts: &[(&Run, usize, usize)], nt: usize) -> (f64, f64, f64) {
    let per = pooled_scores(parts, nt);
    let k = nt.max(1) as f64;
    let sum = |f: fn(&(f64, f64, f64)) -> f64| per.iter().map(f).sum::<f64>() / k;
    (sum(|p| p.0), sum(|p| p.1), sum(|p| p.2))
}

/// (MSE, R) over the three GRF test sets without faults.
fn healthy(t: &mut Trained, logs: &Logs, washout: usize) -> Result<(f64, f64)> {
    let nt = t.sensor.target_names.len();
    let mut runs = Vec::new();
    for (d, from, to) in test_sets(logs, t, washout) {
        runs.push((t.sensor.run(d, &[])?, from, to));
    }
    let (mse, _, r) = pooled(&as_parts(&runs), nt);
    Ok((mse, r))
}

/// Runs the sensor over the three test sets with `fault` channels reading `kind` for 200
/// samples, 500 scored samples in; returns the runs and the windows' rows.
fn fault_runs(
    t: &mut Trained,
    logs: &Logs,
    washout: usize,
    fault: &[usize],
    kind: FaultKind,
) -> Result<Vec<(Run, usize, usize)>> {
    let sets = test_sets(logs, t, washout);
    let mut out = Vec::new();
    for (d, from, _) in sets {
        let start = from + FAULT_OFFSET;
        let w = FaultWindow {
            channels: fault.to_vec(),
            start,
            end: start + FAULT_LEN,
            kind,
            seed: start as u64,
        };
        let windows = if fault.is_empty() { vec![] } else { vec![w] };
        out.push((
            t.sensor.run(d, &windows)?,
            start,
            (start + FAULT_LEN).min(d.len()),
        ));
    }
    Ok(out)
}

/// The terrain test's fault: `fault` channels read `kind` over the test rows (from `end`) of
/// the uphill and downhill logs (2 × 1 000 samples); flat stays healthy.
fn slope_test_fault(
    d: &Dataset,
    logs: &Logs,
    fault: &[usize],
    kind: FaultKind,
    end: usize,
) -> Vec<FaultWindow> {
    if fault.is_empty() || d.name == logs.flat.name {
        return Vec::new();
    }
    vec![FaultWindow {
        channels: fault.to_vec(),
        start: end,
        end: d.len(),
        kind,
        seed: end as u64,
    }]
}

/// Terrain decisions over the test windows of the three logs, with `fault` channels
/// reading `kind` over the slope logs' test rows.
struct TerrainSeed {
    confusion: Confusion,
    /// Filtered output over the test rows (downhill, flat, uphill), for the figure.
    filtered: Vec<f64>,
    /// Their targets.
    target: Vec<f64>,
}

fn terrain_accuracy(
    t: &mut Trained,
    logs: &Logs,
    fault: &[usize],
    kind: FaultKind,
) -> Result<TerrainSeed> {
    terrain_accuracy_by(logs, fault, kind, t, None)
}

/// [`terrain_accuracy`] with `under_fault`, where given, on the logs whose test rows are
/// faulted and `t` on the others: a bank's readout for the fault where it is.
fn terrain_accuracy_by(
    logs: &Logs,
    fault: &[usize],
    kind: FaultKind,
    t: &mut Trained,
    mut under_fault: Option<&mut Trained>,
) -> Result<TerrainSeed> {
    let mut pairs = Vec::new();
    let (mut filtered_all, mut target_all) = (Vec::new(), Vec::new());
    for d in [&logs.downhill, &logs.flat, &logs.uphill] {
        let end = split_point(d.len(), paper::TRAIN_SPLIT)?;
        let windows = slope_test_fault(d, logs, fault, kind, end);
        let t = match under_fault.as_deref_mut() {
            Some(f) if !windows.is_empty() => f,
            _ => &mut *t,
        };
        let run = t.sensor.run(d, &windows)?;
        let out = t.sensor.terrain_output(&run)?;
        // Causal filter over the whole run (as live), windows over the test rows only.
        let labels = d.terrain.as_deref().unwrap_or(&[]);
        let tr = classify_terrain_from(&out, labels, end, WINDOW, FS, FilterMode::Causal)?;
        pairs.extend(tr.confusion.pairs());
        filtered_all.extend_from_slice(&tr.filtered[end..]);
        target_all.extend(labels[end..].iter().map(|l| l.target()));
    }
    Ok(TerrainSeed {
        confusion: Confusion::from_pairs(&Terrain::LABELS, pairs),
        filtered: filtered_all,
        target: target_all,
    })
}

/// A bank of readouts on one reservoir under the FR fault (issue 34, item 9): besides the
/// healthy network's readouts, a GRF and a terrain readout trained on a harvest with FR's
/// Hip2 and Knee out for every training row, chosen wherever the fault mask says FR is out.
/// Against the same reservoir's readouts trained without faults and with the paper's
/// schedule, over the same FR fault windows. Each entry is a mean over seeds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BankEntry {
    /// The targets' legs, in target order.
    pub legs: Vec<String>,
    /// Per-leg MSE over the FR fault windows (normalised): trained without faults.
    pub mse_plain: Vec<f64>,
    /// … trained with the paper's schedule.
    pub mse_trained: Vec<f64>,
    /// … the bank's FR readout.
    pub mse_bank: Vec<f64>,
    /// Terrain accuracy with FR out over the slopes' test rows: trained without faults,
    /// with the paper's schedule, the bank (its FR readout on the faulted logs, the healthy
    /// one on flat).
    pub terrain: [f64; 3],
}

/// One seed's [`BankEntry`]: ([plain, trained, bank] per-leg MSE, terrain accuracies).
type BankSeed = ([Vec<f64>; 3], [f64; 3]);

/// The seeds' [`BankSeed`]s averaged.
fn bank_entry(seeds: &[BankSeed], targets: &[String]) -> BankEntry {
    let n = seeds.len().max(1) as f64;
    let legs = targets.iter().map(|t| leg_of(t)).collect();
    let mean_mse = |i: usize| -> Vec<f64> {
        (0..targets.len())
            .map(|k| {
                seeds
                    .iter()
                    .map(|(m, _)| m[i].get(k).copied().unwrap_or(f64::NAN))
                    .sum::<f64>()
                    / n
            })
            .collect()
    };
    let terrain = [0, 1, 2].map(|i| seeds.iter().map(|(_, t)| t[i]).sum::<f64>() / n);
    BankEntry {
        legs,
        mse_plain: mean_mse(0),
        mse_trained: mean_mse(1),
        mse_bank: mean_mse(2),
        terrain,
    }
}

fn bank_seed(
    logs: &Logs,
    config: &TrainConfig,
    plain: &mut Trained,
    default_kind: &FaultSeed,
    fr: &FrontRight,
) -> Result<BankSeed> {
    let kind = FaultKind::default();
    let washout = config.reservoir.washout;
    // FR out over every training row of every log.
    let out = |_: &Dataset, end: usize| -> Result<Vec<FaultWindow>> {
        Ok(vec![FaultWindow {
            channels: fr.both.clone(),
            start: 0,
            end,
            kind,
            seed: 0,
        }])
    };
    let mut bank = train_with(logs, config, &out, true)?;
    let runs = fault_runs(&mut bank, logs, washout, &fr.both, kind)?;
    let nt = bank.sensor.target_names.len();
    let bank_mse = pooled_scores(&as_parts(&runs), nt)
        .iter()
        .map(|p| p.0)
        .collect();
    // The plain and the fault-trained networks' figures under the same fault are the
    // default kind's Fig. 6 and terrain cases, already scored.
    let [plain_mse, trained_mse] = default_kind.fig6.clone();
    let accuracy = |s: &TerrainSeed| s.confusion.accuracy();
    let terrain = [
        accuracy(&default_kind.terrain[1]),
        accuracy(&default_kind.terrain[2]),
        accuracy(&terrain_accuracy_by(
            logs,
            &fr.both,
            kind,
            plain,
            Some(&mut bank),
        )?),
    ];
    Ok(([plain_mse, trained_mse, bank_mse], terrain))
}

/// A change to Table 1's network, to find what memory the reservoir lacks against a
/// linear filter (the paper's first).
#[derive(Debug, Clone, Copy, PartialEq)]
enum EsnVariant {
    Paper,
    DirectInputs,
    SlowLeak,
    FastLeak,
    InputScalingHalf,
    InputScalingDouble,
    Ridge,
    Validated,
}

/// echoleg's default method ([`Method::Validated`]) on the flat training part, with the
/// paper's training faults of `faults` where given: the configuration it trains and a name
/// for the choice ("leak 0.6 + inputs").
fn validated_config(
    logs: &Logs,
    config: &TrainConfig,
    faults: Option<FaultKind>,
) -> Result<(TrainConfig, String)> {
    let flat_end = split_point(logs.flat.len(), paper::TRAIN_SPLIT)?;
    let fs = schedule(&logs.flat, flat_end, faults)?;
    let part = TrainPart {
        data: &logs.flat,
        train_end: flat_end,
        faults: &fs,
    };
    let choice = choose(&[part], config, &mut |_| true)?;
    let best = choice
        .best()
        .ok_or_else(|| Error::Internal("no validated configuration was tried".into()))?;
    let name = format!(
        "leak {}{}",
        best.leak_rate,
        if best.direct_inputs { " + inputs" } else { "" }
    );
    Ok((choice.apply(config), name))
}

impl EsnVariant {
    const ALL: [EsnVariant; 8] = [
        EsnVariant::Paper,
        EsnVariant::DirectInputs,
        EsnVariant::SlowLeak,
        EsnVariant::FastLeak,
        EsnVariant::InputScalingHalf,
        EsnVariant::InputScalingDouble,
        EsnVariant::Ridge,
        EsnVariant::Validated,
    ];

    fn name(self) -> &'static str {
        match self {
            EsnVariant::Paper => "paper",
            EsnVariant::DirectInputs => "direct_inputs",
            EsnVariant::SlowLeak => "leak_0.1",
            EsnVariant::FastLeak => "leak_0.6",
            EsnVariant::InputScalingHalf => "input_scaling_0.5",
            EsnVariant::InputScalingDouble => "input_scaling_2",
            EsnVariant::Ridge => "ridge",
            EsnVariant::Validated => "validated",
        }
    }

    fn description(self) -> &'static str {
        match self {
            EsnVariant::Paper => "Table 1's network",
            EsnVariant::DirectInputs => {
                "the normalised inputs beside the states at the readout: the FIR's instantaneous term, which the reservoir only passes through tanh"
            }
            EsnVariant::SlowLeak => "leak rate 0.1 instead of 0.3: longer memory, slower states",
            EsnVariant::FastLeak => "leak rate 0.6: shorter memory, states that follow the torques",
            EsnVariant::InputScalingHalf => {
                "input weights halved: states nearer tanh's linear range, more linear memory"
            }
            EsnVariant::InputScalingDouble => "input weights doubled: more nonlinear states",
            EsnVariant::Ridge => "the readout by ridge (β = 1e-6) instead of RLS",
            EsnVariant::Validated => {
                "echoleg's default: leak rate (0.3, 0.6 or 1) and direct inputs (off or on) chosen per seed on the last 20 % of the flat training rows, as the FIR's window is"
            }
        }
    }

    fn apply(self, config: &TrainConfig) -> TrainConfig {
        let mut c = config.clone();
        let r = &mut c.reservoir;
        match self {
            EsnVariant::Paper => {}
            EsnVariant::DirectInputs => c.readout.direct_inputs = true,
            EsnVariant::SlowLeak => r.leak_rate = 0.1,
            EsnVariant::FastLeak => r.leak_rate = 0.6,
            EsnVariant::InputScalingHalf => r.input_scaling *= 0.5,
            EsnVariant::InputScalingDouble => r.input_scaling *= 2.0,
            EsnVariant::Ridge => c.readout.rule = Rule::of(ReadoutKind::Ridge),
            // Chosen from the data: see `validated_config`.
            EsnVariant::Validated => {}
        }
        c
    }
}

/// How the terrain readout is trained and decided (the paper's first).
#[derive(Debug, Clone, Copy, PartialEq)]
enum TerrainVariant {
    /// One output to the levels 0 / 0.5 / 1, RLS, nearest level of the window mean.
    Paper,
    /// The same with ridge.
    Ridge,
    /// One output per class (one-hot targets), the largest window mean wins.
    OneHot,
    /// As the paper's, with the flat rows thinned to the slopes' count (flat has 3× the
    /// rows, so least squares mostly fits flat).
    Balanced,
    /// As the paper's, with the normalised inputs beside the states (ReservoirPy's
    /// `input_to_readout`): the other legs' torques reach the readout directly.
    DirectInputs,
    /// As the paper's, but each window takes the class most of its filtered samples are
    /// nearest to, instead of the class nearest to its mean.
    MajorityVote,
    /// As the paper's, with the rows under a training fault learned [`FAULT_WEIGHT`] times:
    /// a quarter of the fault slots silence FR, so the readout rarely sees the test's fault.
    FaultWeighted,
    /// As the paper's but by ridge, its β chosen from [`TERRAIN_BETAS`] on the last 20 % of
    /// each log's training rows (never the test rows).
    RidgeValidated,
    /// As the paper's, with a mask per input beside the states (1 while the channel reads
    /// nothing): the readout is told which sensors are out, as a fault detector would.
    Mask,
    /// The network fault-trained with the `missing` kind (a channel out reads its training
    /// mean), its terrain readout as the paper's.
    Missing,
    /// [`TerrainVariant::Missing`] with the mask of [`TerrainVariant::Mask`]: the input is
    /// absent and the readout knows it.
    MissingMask,
}

/// How many times [`TerrainVariant::FaultWeighted`] learns a row under a training fault.
const FAULT_WEIGHT: usize = 4;

/// The β values [`TerrainVariant::RidgeValidated`] chooses from.
const TERRAIN_BETAS: [f64; 5] = [1e-8, 1e-6, 1e-4, 1e-2, 1.0];

impl TerrainVariant {
    const ALL: [TerrainVariant; 11] = [
        TerrainVariant::Paper,
        TerrainVariant::Ridge,
        TerrainVariant::OneHot,
        TerrainVariant::Balanced,
        TerrainVariant::DirectInputs,
        TerrainVariant::MajorityVote,
        TerrainVariant::FaultWeighted,
        TerrainVariant::RidgeValidated,
        TerrainVariant::Mask,
        TerrainVariant::Missing,
        TerrainVariant::MissingMask,
    ];

    /// The fault kind of the network whose states it reads (trained and tested with).
    fn kind(self) -> FaultKind {
        match self {
            TerrainVariant::Missing | TerrainVariant::MissingMask => FaultKind::Missing,
            _ => FaultKind::default(),
        }
    }

    /// Whether its readout reads the fault mask beside the states.
    fn masked(self) -> bool {
        matches!(self, TerrainVariant::Mask | TerrainVariant::MissingMask)
    }

    fn name(self) -> &'static str {
        match self {
            TerrainVariant::Paper => "paper",
            TerrainVariant::Ridge => "ridge",
            TerrainVariant::OneHot => "one_hot",
            TerrainVariant::Balanced => "class_balanced",
            TerrainVariant::DirectInputs => "direct_inputs",
            TerrainVariant::MajorityVote => "majority_vote",
            TerrainVariant::FaultWeighted => "fault_weighted",
            TerrainVariant::RidgeValidated => "ridge_validated",
            TerrainVariant::Mask => "mask",
            TerrainVariant::Missing => "missing",
            TerrainVariant::MissingMask => "missing_mask",
        }
    }

    fn description(self) -> &'static str {
        match self {
            TerrainVariant::Paper => {
                "one output to 0 / 0.5 / 1 by RLS, nearest level to each window's mean (the paper)"
            }
            TerrainVariant::Ridge => "the same readout by ridge (β = 1e-6) instead of RLS",
            TerrainVariant::OneHot => {
                "three outputs, one per class (one-hot targets, RLS); the largest window mean wins: a classifier readout instead of a regression to ordered levels"
            }
            TerrainVariant::Balanced => {
                "flat training rows thinned to every 3rd, so each class has as many rows as each slope (flat has 3× the rows)"
            }
            TerrainVariant::DirectInputs => {
                "the normalised torques beside the reservoir states as readout features (input-to-readout connections)"
            }
            TerrainVariant::MajorityVote => {
                "each window decided by the majority of its samples' nearest levels instead of the level nearest its mean"
            }
            TerrainVariant::FaultWeighted => {
                "training rows under a fault learned 4 times: a quarter of the fault slots silence FR, so the readout rarely sees the fault it is tested with"
            }
            TerrainVariant::RidgeValidated => {
                "ridge with β chosen from 1e-8…1 on the last 20 % of each log's training rows (the test rows never choose)"
            }
            TerrainVariant::Mask => {
                "a mask per input beside the states (1 while that sensor reads nothing), as a fault detector would give the readout"
            }
            TerrainVariant::Missing => {
                "the network trained and tested with the `missing` kind (a sensor out reads its training mean) instead of `zero`, the paper's readout"
            }
            TerrainVariant::MissingMask => {
                "`missing` with the mask: the input is absent and the readout is told so"
            }
        }
    }
}

/// The terrain readout's training rows and the test runs under the FR fault, harvested
/// once for every variant.
struct TerrainHarvest {
    /// Reservoir features per row (states and bias).
    features: usize,
    /// Model inputs per row.
    inputs: usize,
    /// (run with training faults, labels, training rows) per log.
    train: Vec<(Run, Vec<Terrain>, std::ops::Range<usize>)>,
    /// Per log of `train`, whether each row is under a training fault.
    faulty: Vec<Vec<bool>>,
    /// (run with the FR fault over the slope test rows, labels, first test row) per log.
    test: Vec<(Run, Vec<Terrain>, usize)>,
    /// Per log of `train` and of `test`: rows × inputs, 1 where the channel is faulted.
    train_masks: Vec<Vec<f64>>,
    test_masks: Vec<Vec<f64>>,
}

/// Rows × `ni` of 1 where `windows` fault a channel, 0 elsewhere.
fn fault_mask(rows: usize, ni: usize, windows: &[FaultWindow]) -> Vec<f64> {
    let mut m = vec![0.0; rows * ni];
    for w in windows {
        for r in w.start.min(rows)..w.end.min(rows) {
            for &c in w.channels.iter().filter(|&&c| c < ni) {
                m[r * ni + c] = 1.0;
            }
        }
    }
    m
}

fn terrain_harvest(
    t: &mut Trained,
    logs: &Logs,
    kind: FaultKind,
    fault: &[usize],
    washout: usize,
) -> Result<TerrainHarvest> {
    let mut h = TerrainHarvest {
        features: t.sensor.feature_count(),
        inputs: t.sensor.input_names.len(),
        train: Vec::new(),
        faulty: Vec::new(),
        test: Vec::new(),
        train_masks: Vec::new(),
        test_masks: Vec::new(),
    };
    // The order the paper's readout learns them in (`train`): RLS depends on it.
    for d in [&logs.flat, &logs.uphill, &logs.downhill] {
        let end = split_point(d.len(), paper::TRAIN_SPLIT)?;
        let labels = d.terrain.clone().unwrap_or_default();
        let windows = schedule(d, end, Some(kind))?;
        let mut faulty = vec![false; d.len()];
        for w in &windows {
            faulty[w.start.min(d.len())..w.end.min(d.len())].fill(true);
        }
        let run = t.sensor.run(d, &windows)?;
        h.train.push((run, labels.clone(), washout.min(end)..end));
        h.faulty.push(faulty);
        h.train_masks.push(fault_mask(d.len(), h.inputs, &windows));
        let windows = slope_test_fault(d, logs, fault, kind, end);
        h.test.push((t.sensor.run(d, &windows)?, labels, end));
        h.test_masks.push(fault_mask(d.len(), h.inputs, &windows));
    }
    Ok(h)
}

/// Row `i` of a run's features for a variant (states and bias, plus the inputs, plus the
/// fault mask's row).
fn variant_row(
    run: &Run,
    i: usize,
    f: usize,
    ni: usize,
    direct: bool,
    mask: Option<&[f64]>,
    out: &mut Vec<f64>,
) {
    out.extend(
        run.features[i * f..(i + 1) * f]
            .iter()
            .map(|&v| f64::from(v)),
    );
    if direct {
        out.extend_from_slice(&run.inputs[i * ni..(i + 1) * ni]);
    }
    if let Some(m) = mask {
        out.extend_from_slice(&m[i * ni..(i + 1) * ni]);
    }
}

/// Fits the terrain readout as `variant` says, by `params`, on the rows `rows_of` picks
/// from each log's training rows.
fn fit_terrain(
    h: &TerrainHarvest,
    params: &ReadoutParams,
    variant: TerrainVariant,
    rows_of: &dyn Fn(&std::ops::Range<usize>) -> std::ops::Range<usize>,
) -> Result<LinearMap> {
    let (f, ni) = (h.features, h.inputs);
    let direct = variant == TerrainVariant::DirectInputs;
    let one_hot = variant == TerrainVariant::OneHot;
    let outputs = if one_hot { 3 } else { 1 };
    let width = f + if direct { ni } else { 0 } + if variant.masked() { ni } else { 0 };
    let mut readout = crate::esn::Readout::new(params, width, outputs)?;
    let slope_rows = h
        .train
        .iter()
        .filter(|(_, l, r)| l.get(r.start) != Some(&Terrain::Flat))
        .map(|(_, _, r)| rows_of(r).len())
        .max()
        .unwrap_or(1);
    for (((run, labels, all), faulty), mask) in h.train.iter().zip(&h.faulty).zip(&h.train_masks) {
        let mask = variant.masked().then_some(mask.as_slice());
        let rows = rows_of(all);
        let stride = if variant == TerrainVariant::Balanced
            && labels.get(rows.start) == Some(&Terrain::Flat)
        {
            (rows.len() / slope_rows.max(1)).max(1)
        } else {
            1
        };
        let (mut x, mut y) = (Vec::new(), Vec::new());
        for i in rows.step_by(stride) {
            let times = if variant == TerrainVariant::FaultWeighted && faulty[i] {
                FAULT_WEIGHT
            } else {
                1
            };
            for _ in 0..times {
                variant_row(run, i, f, ni, direct, mask, &mut x);
                if one_hot {
                    y.extend(Terrain::ALL.map(|c| f64::from(u8::from(c == labels[i]))));
                } else {
                    y.push(labels[i].target());
                }
            }
        }
        readout.partial_fit(&x, &y)?;
    }
    readout.finish()
}

/// The β of [`TERRAIN_BETAS`] whose ridge readout, fitted on the first 80 % of each log's
/// training rows, is nearest the levels (MSE) on the last 20 %.
fn validated_beta(h: &TerrainHarvest) -> Result<f64> {
    let cut = |r: &std::ops::Range<usize>| r.start + (r.len() * 4) / 5;
    let mut best = (f64::INFINITY, TERRAIN_BETAS[0]);
    for beta in TERRAIN_BETAS {
        let map = fit_terrain(
            h,
            &ReadoutParams::ridge(beta),
            TerrainVariant::Paper,
            &|r| r.start..cut(r),
        )?;
        let (mut sum, mut count) = (0.0, 0usize);
        for (run, labels, rows) in &h.train {
            let mut x = Vec::new();
            for i in cut(rows)..rows.end {
                variant_row(run, i, h.features, h.inputs, false, None, &mut x);
            }
            let y = map.predict(&x)?;
            for (p, i) in y.iter().zip(cut(rows)..rows.end) {
                sum += (p - labels[i].target()).powi(2);
                count += 1;
            }
        }
        let mse = sum / count.max(1) as f64;
        if mse < best.0 {
            best = (mse, beta);
        }
    }
    Ok(best.1)
}

/// Trains the terrain readout as `variant` says on `h` and decides the test windows.
fn terrain_variant(
    h: &TerrainHarvest,
    config: &TrainConfig,
    variant: TerrainVariant,
) -> Result<Confusion> {
    let (f, ni) = (h.features, h.inputs);
    let direct = variant == TerrainVariant::DirectInputs;
    let outputs = if variant == TerrainVariant::OneHot {
        3
    } else {
        1
    };
    let width = f + if direct { ni } else { 0 } + if variant.masked() { ni } else { 0 };
    let mut params = config.readout.clone();
    match variant {
        TerrainVariant::Ridge => params.rule = Rule::of(ReadoutKind::Ridge),
        TerrainVariant::RidgeValidated => {
            params.rule = Rule::Ridge {
                beta: validated_beta(h)?,
            }
        }
        _ => {}
    }
    let map = fit_terrain(h, &params, variant, &|r| r.clone())?;
    let sos = crate::data::filter::terrain_filter(FS)?;
    let mut pairs = Vec::new();
    for ((run, labels, from), mask) in h.test.iter().zip(&h.test_masks) {
        let mask = variant.masked().then_some(mask.as_slice());
        let n = labels.len();
        let mut x = Vec::with_capacity(n * width);
        for i in 0..n {
            variant_row(run, i, f, ni, direct, mask, &mut x);
        }
        let y = map.predict(&x)?;
        // Each output filtered over the whole run (as live), windows over the test rows.
        let filtered: Vec<Vec<f64>> = (0..outputs)
            .map(|k| {
                sos.filter(
                    &y.iter()
                        .skip(k)
                        .step_by(outputs)
                        .copied()
                        .collect::<Vec<_>>(),
                )
            })
            .collect();
        let mut start = *from;
        while start + WINDOW <= n {
            let truth = labels[start];
            if labels[start..start + WINDOW].iter().all(|&l| l == truth) {
                let mean = |k: usize| {
                    filtered[k][start..start + WINDOW].iter().sum::<f64>() / WINDOW as f64
                };
                let decided = match variant {
                    TerrainVariant::OneHot => (0..3)
                        .max_by(|&a, &b| mean(a).total_cmp(&mean(b)))
                        .unwrap_or(1),
                    TerrainVariant::MajorityVote => {
                        let mut votes = [0usize; 3];
                        for v in &filtered[0][start..start + WINDOW] {
                            votes[Terrain::nearest(*v).index()] += 1;
                        }
                        (0..3).max_by_key(|&k| votes[k]).unwrap_or(1)
                    }
                    _ => Terrain::nearest(mean(0)).index(),
                };
                pairs.push((truth.index(), decided));
            }
            start += WINDOW;
        }
    }
    Ok(Confusion::from_pairs(&Terrain::LABELS, pairs))
}

/// The front right leg's channels and target.
struct FrontRight {
    hip2: Vec<usize>,
    knee: Vec<usize>,
    both: Vec<usize>,
    target: Option<usize>,
}

/// One seed's fault experiments under one kind.
struct FaultSeed {
    /// Table 2's (MSE, R): `[trained without, with][tested without, with]`.
    table2: [[(f64, f64); 2]; 2],
    /// Fig. 6: per-target MSE over the FR fault windows, `[trained without, with]`.
    fig6: [Vec<f64>; 2],
    /// Fig. 7's NMSE: `[trained without, with][hip2, knee, both]`.
    fig7: [[f64; 3]; 2],
    /// Terrain: no faults, test faults, trained with faults.
    terrain: [TerrainSeed; 3],
    /// The figures' series (kept from the first seed of the default kind).
    figures: Figures,
}

/// Table 2, Fig. 6, Fig. 7 and terrain for one seed and kind; `plain` is the network of
/// this seed trained without faults (shared by every kind).
fn fault_seed(
    logs: &Logs,
    config: &TrainConfig,
    plain: &mut Trained,
    kind: FaultKind,
    fr: &FrontRight,
) -> Result<(FaultSeed, Trained)> {
    let washout = config.reservoir.washout;
    let mut trained = train(logs, config, Some(kind), true)?;
    let mut table2 = [[(0.0, 0.0); 2]; 2];
    let mut fig6 = [Vec::new(), Vec::new()];
    let mut fig7 = [[0.0; 3]; 2];
    let mut fr_series = [Vec::new(), Vec::new()];
    let mut figures = None;
    for (ti, t) in [&mut *plain, &mut trained].into_iter().enumerate() {
        let nt = t.sensor.target_names.len();
        for (fi, fault) in [&[][..], &fr.both[..]].into_iter().enumerate() {
            let runs = fault_runs(t, logs, washout, fault, kind)?;
            let parts = as_parts(&runs);
            let (mse, _, r) = pooled(&parts, nt);
            table2[ti][fi] = (mse, r);
            if fi == 0 {
                continue;
            }
            fig6[ti] = pooled_scores(&parts, nt).iter().map(|p| p.0).collect();
            let (flat_run, from, to) = &runs[0];
            let (a, b) = (from.saturating_sub(100), (to + 100).min(logs.flat.len()));
            let fig = figures.get_or_insert_with(|| Figures {
                fault_window: [*from, *to],
                rows: [a, b],
                fr_actual: vec![],
                fr_untrained: vec![],
                fr_trained: vec![],
                terrain_filtered: vec![],
                terrain_target: vec![],
            });
            if let Some(c) = fr.target {
                let s = &t.sensor.target_norm;
                let orig = |v: &[f64]| -> Vec<f64> {
                    (a..b)
                        .map(|i| v[i * nt + c] * s.scale[c] + s.offset[c])
                        .collect()
                };
                fig.fr_actual = orig(&flat_run.truth);
                fr_series[ti] = orig(&flat_run.prediction);
            }
        }
        for (ki, fault) in [&fr.hip2, &fr.knee, &fr.both].into_iter().enumerate() {
            let runs = fault_runs(t, logs, washout, fault, kind)?;
            fig7[ti][ki] = pooled(&as_parts(&runs), nt).1;
        }
    }
    let terrain = [
        terrain_accuracy(plain, logs, &[], kind)?,
        terrain_accuracy(plain, logs, &fr.both, kind)?,
        terrain_accuracy(&mut trained, logs, &fr.both, kind)?,
    ];
    let mut figures =
        figures.ok_or_else(|| Error::Internal("reproduce made no fault figure".into()))?;
    let [untrained, with] = fr_series;
    figures.fr_untrained = untrained;
    figures.fr_trained = with;
    figures.terrain_filtered = terrain[0].filtered.clone();
    figures.terrain_target = terrain[0].target.clone();
    let seed = FaultSeed {
        table2,
        fig6,
        fig7,
        terrain,
        figures,
    };
    Ok((seed, trained))
}

/// Means and sds over seeds of one kind's fault experiments.
fn summarize(kind: FaultKind, seeds: &[FaultSeed], targets: &[String]) -> Result<FaultKindReport> {
    let stat = |f: &dyn Fn(&FaultSeed) -> f64| Stat::of(&seeds.iter().map(f).collect::<Vec<_>>());
    let table2 = (0..4)
        .map(|i| {
            let (ti, fi) = (i / 2, i % 2);
            let mse = stat(&|s| s.table2[ti][fi].0);
            let r = stat(&|s| s.table2[ti][fi].1);
            Table2Entry {
                train_faults: ti == 1,
                test_faults: fi == 1,
                mse_mean: mse.mean,
                mse_std: mse.std,
                pearson_r: r.mean,
                pearson_r_std: r.std,
            }
        })
        .collect();
    let mut terrain = Vec::new();
    for (i, case) in ["no_faults", "test_faults", "trained_with_faults"]
        .into_iter()
        .enumerate()
    {
        let mut confusion = Confusion::from_pairs(&Terrain::LABELS, []);
        for s in seeds {
            confusion.merge(&s.terrain[i].confusion)?;
        }
        let acc = stat(&|s| s.terrain[i].confusion.accuracy());
        terrain.push(TerrainEntry {
            case: case.into(),
            accuracy: acc.mean,
            accuracy_std: acc.std,
            windows: seeds.first().map_or(0, |s| s.terrain[i].confusion.total()),
            confusion: confusion.counts,
        });
    }
    let fig6 = targets
        .iter()
        .enumerate()
        .map(|(c, name)| Fig6Entry {
            leg: leg_of(name),
            mse_trained_without: stat(&|s| s.fig6[0].get(c).copied().unwrap_or(f64::NAN)).mean,
            mse_trained_with: stat(&|s| s.fig6[1].get(c).copied().unwrap_or(f64::NAN)).mean,
        })
        .collect();
    let fig7 = (0..6)
        .map(|i| {
            let n = stat(&|s| s.fig7[i / 3][i % 3]);
            Fig7Entry {
                fault: ["hip2", "knee", "both"][i % 3].into(),
                train_faults: i >= 3,
                nmse_mean: n.mean,
                nmse_std: n.std,
            }
        })
        .collect();
    Ok(FaultKindReport {
        kind,
        meaning: kind.meaning().into(),
        table2,
        terrain,
        fig6,
        fig7,
        baselines: None,
    })
}

/// A baseline fitted on the flat training rows (no faults), scored on the three test sets.
struct BaselineResult {
    kind: BaselineKind,
    lags: usize,
    /// Over all three test sets.
    score: Score,
    nmse: PerTerrain,
}

/// Every baseline ([`crate::sensor::baselines`]) on the 8-joint logs, without faults: `fitted`, the
/// baselines of `t` (a network trained without faults, whose inputs they read). The
/// normalised inputs do not depend on the reservoir's seed: fitted once.
fn baselines_healthy(
    logs: &Logs,
    config: &TrainConfig,
    t: &mut Trained,
    fitted: &[Baseline],
) -> Result<Vec<BaselineResult>> {
    let washout = config.reservoir.washout;
    let nt = t.sensor.target_names.len();
    let mut tests = Vec::new();
    for (d, from, to) in test_sets(logs, t, washout) {
        tests.push((t.sensor.run(d, &[])?, from, to));
    }
    fitted
        .iter()
        .map(|b| {
            let runs = baseline_runs(b, &tests)?;
            let parts = as_parts(&runs);
            let (mse, _, pearson_r) = pooled(&parts, nt);
            let nmse = |i: usize| pooled(&parts[i..=i], nt).1;
            Ok(BaselineResult {
                kind: b.kind,
                lags: b.window,
                score: Score { mse, pearson_r },
                nmse: PerTerrain {
                    flat: nmse(0),
                    uphill: nmse(1),
                    downhill: nmse(2),
                },
            })
        })
        .collect()
}

/// The baseline's predictions of the ESN's scored runs, over the same rows.
/// The ridge readout's β values of the fault-robustness study.
const ROBUSTNESS_BETAS: [f64; 3] = [1e-6, 1e-3, 1.0];

/// (healthy MSE, FR's MSE under the FR fault, the other legs' mean MSE under it) of runs
/// `healthy` and `faulty`, or of a baseline's predictions from them.
fn robustness(
    healthy: &[(Run, usize, usize)],
    faulty: &[(Run, usize, usize)],
    nt: usize,
    fr: usize,
) -> [f64; 3] {
    let (mse, _, _) = pooled(&as_parts(healthy), nt);
    let per = pooled_scores(&as_parts(faulty), nt);
    let others: Vec<f64> = (0..nt).filter(|&c| c != fr).map(|c| per[c].0).collect();
    [
        mse,
        per.get(fr).map_or(f64::NAN, |p| p.0),
        others.iter().sum::<f64>() / others.len().max(1) as f64,
    ]
}

/// [`robustness`] of `config` with a ridge readout at each of [`ROBUSTNESS_BETAS`],
/// trained without faults.
fn robustness_seed(logs: &Logs, config: &TrainConfig, fr: &FrontRight) -> Result<Vec<[f64; 3]>> {
    let washout = config.reservoir.washout;
    let target = fr
        .target
        .ok_or_else(|| Error::Internal("no FR target".into()))?;
    ROBUSTNESS_BETAS
        .iter()
        .map(|&beta| {
            let mut c = config.clone();
            c.readout.rule = Rule::Ridge { beta };
            let mut t = train(logs, &c, None, false)?;
            let nt = t.sensor.target_names.len();
            let healthy = fault_runs(&mut t, logs, washout, &[], FaultKind::default())?;
            let faulty = fault_runs(&mut t, logs, washout, &fr.both, FaultKind::default())?;
            Ok(robustness(&healthy, &faulty, nt, target))
        })
        .collect()
}

fn baseline_runs(b: &Baseline, runs: &[(Run, usize, usize)]) -> Result<Vec<(Run, usize, usize)>> {
    runs.iter()
        .map(|(r, from, to)| Ok((b.run(r)?, *from, *to)))
        .collect()
}

/// Table 2, Fig. 6 and Fig. 7 for the baselines under fault kind `kind`: fitted on the
/// flat training rows of `plain` (no training faults; `plain_fits` are its baselines) and of
/// `trained` (trained with `kind`'s faults: its inputs carry the same faults), scored over
/// the same FR fault windows as the ESN.
fn baseline_faults(
    logs: &Logs,
    config: &TrainConfig,
    fr: &FrontRight,
    plain: &mut Trained,
    plain_fits: &[Baseline],
    trained: &mut Trained,
    kind: FaultKind,
) -> Result<BaselineFaults> {
    let washout = config.reservoir.washout;
    let trained_fits = fit_baselines(
        &trained.sensor,
        &[(&trained.flat_run, washout..trained.flat_end)],
    )?;
    let (mut table2, mut fig7) = (Vec::new(), Vec::new());
    // Per baseline, the per-target MSE under the FR fault: [fitted without, with].
    let mut fig6: Vec<[Vec<f64>; 2]> = vec![[Vec::new(), Vec::new()]; plain_fits.len()];
    for (train_faults, t, fitted) in [
        (false, &mut *plain, plain_fits),
        (true, &mut *trained, &trained_fits[..]),
    ] {
        let nt = t.sensor.target_names.len();
        for (test_faults, fault) in [(false, &[][..]), (true, &fr.both[..])] {
            let runs = fault_runs(t, logs, washout, fault, kind)?;
            for (i, b) in fitted.iter().enumerate() {
                let own = baseline_runs(b, &runs)?;
                let (mse, _, pearson_r) = pooled(&as_parts(&own), nt);
                table2.push(BaselineTable2Entry {
                    name: baseline_name(b.kind).into(),
                    lags: b.window,
                    train_faults,
                    test_faults,
                    mse,
                    pearson_r,
                });
                if test_faults && let Some(f) = fig6.get_mut(i) {
                    f[usize::from(train_faults)] = pooled_scores(&as_parts(&own), nt)
                        .iter()
                        .map(|p| p.0)
                        .collect();
                }
            }
        }
        for (name, fault) in [("hip2", &fr.hip2), ("knee", &fr.knee), ("both", &fr.both)] {
            let runs = fault_runs(t, logs, washout, fault, kind)?;
            for b in fitted {
                fig7.push(BaselineFig7Entry {
                    name: baseline_name(b.kind).into(),
                    lags: b.window,
                    fault: name.into(),
                    train_faults,
                    nmse: pooled(&as_parts(&baseline_runs(b, &runs)?), nt).1,
                });
            }
        }
    }
    let targets = &logs.flat.target_names;
    let fig6 = plain_fits
        .iter()
        .zip(&fig6)
        .flat_map(|(b, [without, with])| {
            targets
                .iter()
                .enumerate()
                .map(move |(c, name)| BaselineFig6Entry {
                    name: baseline_name(b.kind).into(),
                    lags: b.window,
                    leg: leg_of(name),
                    mse_trained_without: without.get(c).copied().unwrap_or(f64::NAN),
                    mse_trained_with: with.get(c).copied().unwrap_or(f64::NAN),
                })
        })
        .collect();
    Ok(BaselineFaults { table2, fig6, fig7 })
}

/// The leg of a target as Fig. 6 names it (`FR`), or the target's name.
fn leg_of(name: &str) -> String {
    legs::classify(name)
        .leg
        .map_or_else(|| name.to_string(), |l| format!("{l:?}"))
}

/// The terrain cases for each baseline that can classify (default fault kind): each fitted,
/// as the terrain readout is, on the three logs' training rows (with the paper's training
/// faults for the last case), its output filtered and decided as the readout's is.
fn baselines_terrain(
    logs: &Logs,
    config: &TrainConfig,
    fr: &FrontRight,
    [plain, faulty]: [&mut Trained; 2],
) -> Result<Vec<BaselineClassifyEntry>> {
    let washout = config.reservoir.washout;
    let kind = FaultKind::default();
    let mut out = Vec::new();
    for (train_faults, t) in [(false, plain), (true, faulty)] {
        let faults = train_faults.then_some(kind);
        let mut learned = Vec::new();
        for d in [&logs.flat, &logs.uphill, &logs.downhill] {
            let end = split_point(d.len(), paper::TRAIN_SPLIT)?;
            learned.push((t.sensor.run(d, &schedule(d, end, faults)?)?, d, end));
        }
        let parts: Vec<(&Run, &[Terrain], std::ops::Range<usize>)> = learned
            .iter()
            .map(|(r, d, end)| {
                let labels = d.terrain.as_deref().unwrap_or(&[]);
                (r, labels, washout.min(*end)..*end)
            })
            .collect();
        let fitted = fit_terrain_baselines(&t.sensor, &parts)?;
        let cases: &[(&str, &[usize])] = if train_faults {
            &[("trained_with_faults", &fr.both)]
        } else {
            &[("no_faults", &[]), ("test_faults", &fr.both)]
        };
        for &(case, fault) in cases {
            let mut tested = Vec::new();
            for d in [&logs.downhill, &logs.flat, &logs.uphill] {
                let end = split_point(d.len(), paper::TRAIN_SPLIT)?;
                let run = t
                    .sensor
                    .run(d, &slope_test_fault(d, logs, fault, kind, end))?;
                tested.push((run, d, end));
            }
            for b in &fitted {
                let mut pairs = Vec::new();
                for (run, d, end) in &tested {
                    let labels = d.terrain.as_deref().unwrap_or(&[]);
                    let tr = classify_terrain_from(
                        &b.predict(run)?,
                        labels,
                        *end,
                        WINDOW,
                        FS,
                        FilterMode::Causal,
                    )?;
                    pairs.extend(tr.confusion.pairs());
                }
                let c = Confusion::from_pairs(&Terrain::LABELS, pairs);
                out.push(BaselineClassifyEntry {
                    name: baseline_name(b.kind).into(),
                    lags: b.window,
                    case: case.into(),
                    accuracy: c.accuracy(),
                    confusion: c.counts,
                });
            }
        }
    }
    Ok(out)
}

/// The report's name of a baseline (`linear_8`: the 8 instantaneous torques).
fn baseline_name(kind: BaselineKind) -> &'static str {
    match kind {
        BaselineKind::Linear => "linear_8",
        k => k.name(),
    }
}

const SMALL_UNITS: usize = paper::REAL_ROBOT_UNITS;
const SMALL_SAMPLES: usize = 3000;
const SMALL_NOISE: f64 = 0.1;

/// (g) §3.2: [`SMALL_UNITS`] units, the front right leg's Hip2 + Knee torques with seeded
/// Gaussian-like sensor noise (sd [`SMALL_NOISE`] N·m), low-passed by §3.2's Butterworth
/// (causal; [`paper::REAL_ROBOT_FILTER_ORDER`], [`paper::REAL_ROBOT_FILTER_HZ`]), z-scored,
/// to its GRF; the first [`SMALL_SAMPLES`] flat samples split as [`paper::TRAIN_SPLIT`].
/// Returns the network's (MSE, R) and the FIR baseline's on the same rows.
fn small_network(flat: &Table, seed: u64) -> Result<[Score; 2]> {
    use rand::SeedableRng;
    let m = ColumnMapping::from_lists("FR_hip2_tau,FR_knee_tau", "FR_grf", None);
    let mut d = flat.dataset(&m)?;
    let n = d.len().min(SMALL_SAMPLES);
    d = d.slice(0, n);
    let mut rng = rand_chacha::ChaCha12Rng::seed_from_u64(seed ^ 0x5EED);
    for c in 0..2 {
        for i in 0..n {
            d.inputs[i * 2 + c] += crate::sim::sensor_noise(&mut rng, SMALL_NOISE);
        }
    }
    // The model's own input low-pass: what the real robot's network reads (§3.2).
    let mut config = TrainConfig {
        input_filter: Some(crate::data::filter::InputFilter {
            sample_rate_hz: FS,
            ..Default::default()
        }),
        ..Default::default()
    };
    config.reservoir.units = SMALL_UNITS;
    config.reservoir.seed = seed;
    config.scaling = crate::data::normalize::Scaling::ZScore;
    let end = split_point(n, paper::TRAIN_SPLIT)?;
    let (sensor, run) = SoftSensor::train(&d, end, &config, &[])?;
    let e = sensor.score("small", &run, end, n);
    let fitted = fit_baselines(&sensor, &[(&run, config.reservoir.washout..end)])?;
    let fir = score_baselines(&sensor, &fitted, &run, end, n)?
        .fir
        .ok_or_else(|| Error::Internal("no FIR baseline for the small network".into()))?;
    Ok([(e.mse, e.pearson_r).into(), (fir.mse, fir.pearson_r).into()])
}

/// A healthy score: MSE and R, each the mean over targets.
#[derive(Debug, Clone, Copy)]
struct Score {
    mse: f64,
    pearson_r: f64,
}

impl From<(f64, f64)> for Score {
    fn from((mse, pearson_r): (f64, f64)) -> Self {
        Self { mse, pearson_r }
    }
}

/// The mean of seeds' scores, as the report lists a model.
fn model_entry(name: &str, scores: impl Iterator<Item = Score> + Clone) -> ModelEntry {
    let of = |f: fn(&Score) -> f64| Stat::of(&scores.clone().map(|s| f(&s)).collect::<Vec<_>>());
    ModelEntry {
        name: name.into(),
        lags: None,
        mse: of(|s| s.mse).mean,
        pearson_r: of(|s| s.pearson_r).mean,
    }
}

/// Fig. 3 for one seed and one input set: test NMSE per terrain, no faults.
fn inputs_seed(logs: &Logs, config: &TrainConfig) -> Result<PerTerrain> {
    let mut t = train(logs, config, None, false)?;
    let washout = config.reservoir.washout;
    let [flat, uphill, downhill] = test_sets(logs, &t, washout).map(|(d, from, to)| {
        let run = t.sensor.run(d, &[])?;
        Ok(pooled(&[(&run, from, to)], run.truth.len() / d.len()).1)
    });
    Ok(PerTerrain {
        flat: flat?,
        uphill: uphill?,
        downhill: downhill?,
    })
}

/// One seed's healthy scores of the networks the report compares: the paper's RLS
/// readout (`plain`, trained without faults), a ridge readout on the same reservoir and
/// data, and the small single-leg network.
struct ModelsSeed {
    rls: Score,
    ridge: Score,
    small: Score,
    small_fir: Score,
}

fn models_seed(
    l8: &Logs,
    flat: &Table,
    config: &TrainConfig,
    plain: &mut Trained,
) -> Result<ModelsSeed> {
    let washout = config.reservoir.washout;
    let [small, small_fir] = small_network(flat, config.reservoir.seed)?;
    let mut ridge_cfg = config.clone();
    ridge_cfg.readout.rule = Rule::of(ReadoutKind::Ridge);
    let mut ridge = train(l8, &ridge_cfg, None, false)?;
    Ok(ModelsSeed {
        rls: healthy(plain, l8, washout)?.into(),
        ridge: healthy(&mut ridge, l8, washout)?.into(),
        small,
        small_fir,
    })
}

/// Runs every experiment for `seeds` reservoir seeds (`first_seed`, `first_seed + 1`, …).
/// `progress(done, total)` is called after each seed.
pub fn reproduce(
    flat: &Table,
    uphill: &Table,
    downhill: &Table,
    seeds: usize,
    first_seed: u64,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Report> {
    if seeds == 0 {
        return Err(Error::param("seeds", 0, "must be at least 1"));
    }
    let tables = [flat, uphill, downhill];
    let by_joints = [12, 8, 4, ANGLES].map(|j| logs(tables, j));
    let [l12, l8, l4, l16] = by_joints;
    let (l12, l8, l4, l16) = (l12?, l8?, l4?, l16?);
    let seed_list: Vec<u64> = (0..seeds as u64).map(|k| first_seed + k).collect();
    let channels = |joints: &[Joint]| legs::channels(&l8.flat.input_names, Leg::FR, joints);
    let fr = FrontRight {
        hip2: channels(&[Joint::Hip2]),
        knee: channels(&[Joint::Knee]),
        both: channels(&[Joint::Hip2, Joint::Knee]),
        target: l8
            .flat
            .target_names
            .iter()
            .position(|n| legs::classify(n).leg == Some(Leg::FR)),
    };

    let joint_sets = [(12, &l12), (8, &l8), (4, &l4), (ANGLES, &l16)];
    let mut inputs: Vec<Vec<PerTerrain>> = joint_sets.iter().map(|_| Vec::new()).collect();
    let mut by_kind: Vec<Vec<FaultSeed>> = FaultKind::ALL.iter().map(|_| Vec::new()).collect();
    let mut variants: Vec<Vec<Confusion>> =
        TerrainVariant::ALL.iter().map(|_| Vec::new()).collect();
    let mut models: Vec<ModelsSeed> = Vec::new();
    let mut esn_variants: Vec<Vec<PerTerrain>> =
        EsnVariant::ALL.iter().map(|_| Vec::new()).collect();
    let mut chosen: Vec<String> = Vec::new();
    let mut validated_seeds: Vec<FaultSeed> = Vec::new();
    let mut bank: Vec<BankSeed> = Vec::new();
    let mut chosen_with_faults: Vec<String> = Vec::new();
    // [table1, default][seed][β]: healthy, FR and the other legs' MSE under the FR fault.
    let mut robust: [Vec<Vec<[f64; 3]>>; 2] = [Vec::new(), Vec::new()];
    let eight = joint_sets
        .iter()
        .position(|&(joints, _)| joints == 8)
        .ok_or_else(|| Error::Internal("no 8-joint input set".into()))?;

    for (k, &seed) in seed_list.iter().enumerate() {
        let mut config = TrainConfig::default();
        config.reservoir.seed = seed;
        let washout = config.reservoir.washout;
        // (a) inputs 12 / 8 / 4, no faults.
        for ((_, logs), out) in joint_sets.iter().zip(inputs.iter_mut()) {
            out.push(inputs_seed(logs, &config)?);
        }
        // The ESN's variants against the FIR (8 joints; the paper's is Fig. 3's row).
        let mut validated_plain = None;
        for (v, out) in EsnVariant::ALL.into_iter().zip(esn_variants.iter_mut()) {
            out.push(match v {
                EsnVariant::Paper => inputs[eight].last().cloned().ok_or_else(|| {
                    Error::Internal("no 8-joint Fig. 3 result for this seed".into())
                })?,
                EsnVariant::Validated => {
                    let (c, name) = validated_config(&l8, &config, None)?;
                    chosen.push(name);
                    let scores = inputs_seed(&l8, &c)?;
                    validated_plain = Some(c);
                    scores
                }
                _ => inputs_seed(&l8, &v.apply(&config))?,
            });
        }
        // Table 2, Fig. 6, Fig. 7, terrain: 8 joints, for every fault kind.
        let mut plain = train(&l8, &config, None, true)?;
        let mut default_trained = None;
        let mut missing_trained = None;
        for (kind, seeds) in FaultKind::ALL.into_iter().zip(by_kind.iter_mut()) {
            let (seed, trained) = fault_seed(&l8, &config, &mut plain, kind, &fr)?;
            seeds.push(seed);
            if kind == FaultKind::default() {
                default_trained = Some(trained);
            } else if kind == FaultKind::Missing {
                missing_trained = Some(trained);
            }
        }
        // echoleg's default method under the default kind: each network is chosen with the
        // faults it is trained with.
        let plain_c = validated_plain
            .ok_or_else(|| Error::Internal("no validated configuration for this seed".into()))?;
        robust[0].push(robustness_seed(&l8, &config, &fr)?);
        robust[1].push(robustness_seed(&l8, &plain_c, &fr)?);
        let (fault_c, fault_name) = validated_config(&l8, &config, Some(FaultKind::default()))?;
        let mut plain_v = train(&l8, &plain_c, None, true)?;
        let (v_seed, _) = fault_seed(&l8, &fault_c, &mut plain_v, FaultKind::default(), &fr)?;
        validated_seeds.push(v_seed);
        chosen_with_faults.push(fault_name);
        // Terrain variants: the default kind's fault-trained network, under the FR fault.
        let mut faulty = default_trained
            .ok_or_else(|| Error::Internal("no network of the default fault kind".into()))?;
        // A bank of readouts on the same reservoir, against it and the plain network.
        let default_seed = FaultKind::ALL
            .iter()
            .position(|k| *k == FaultKind::default())
            .and_then(|i| by_kind[i].last())
            .ok_or_else(|| Error::Internal("no fault results of the default kind".into()))?;
        bank.push(bank_seed(&l8, &config, &mut plain, default_seed, &fr)?);
        let h = terrain_harvest(&mut faulty, &l8, FaultKind::default(), &fr.both, washout)?;
        let mut missing = missing_trained
            .ok_or_else(|| Error::Internal("no network of the missing fault kind".into()))?;
        let hm = terrain_harvest(&mut missing, &l8, FaultKind::Missing, &fr.both, washout)?;
        for (v, out) in TerrainVariant::ALL.into_iter().zip(variants.iter_mut()) {
            let harvest = if v.kind() == FaultKind::Missing {
                &hm
            } else {
                &h
            };
            out.push(terrain_variant(harvest, &config, v)?);
        }
        // (e) the ESN entry, (f) RLS vs ridge, the small network: no faults.
        models.push(models_seed(&l8, flat, &config, &mut plain)?);
        progress(k + 1, seeds);
    }
    // (e) baselines do not depend on the seed. One network trained without faults and
    // one per kind with them give their inputs (and so their faults) to every baseline table.
    let config = TrainConfig::default();
    let mut plain = train(&l8, &config, None, false)?;
    let plain_fits = fit_baselines(
        &plain.sensor,
        &[(&plain.flat_run, config.reservoir.washout..plain.flat_end)],
    )?;
    let baselines = baselines_healthy(&l8, &config, &mut plain, &plain_fits)?;
    let mut baseline_by_kind = Vec::new();
    let mut default_faulty = None;
    for kind in FaultKind::ALL {
        let mut trained = train(&l8, &config, Some(kind), false)?;
        baseline_by_kind.push(baseline_faults(
            &l8,
            &config,
            &fr,
            &mut plain,
            &plain_fits,
            &mut trained,
            kind,
        )?);
        if kind == FaultKind::default() {
            default_faulty = Some(trained);
        }
    }
    let mut faulty = default_faulty
        .ok_or_else(|| Error::Internal("no baseline network of the default fault kind".into()))?;
    let baselines_terrain = baselines_terrain(&l8, &config, &fr, [&mut plain, &mut faulty])?;
    let fault_robustness = {
        let washout = config.reservoir.washout;
        let target = fr
            .target
            .ok_or_else(|| Error::Internal("no FR target".into()))?;
        let nt = plain.sensor.target_names.len();
        let healthy = fault_runs(&mut plain, &l8, washout, &[], FaultKind::default())?;
        let faulty = fault_runs(&mut plain, &l8, washout, &fr.both, FaultKind::default())?;
        let fir = plain_fits
            .iter()
            .find(|b| b.kind == BaselineKind::Fir)
            .ok_or_else(|| Error::Internal("no FIR baseline".into()))?;
        let [h, f, o] = robustness(
            &baseline_runs(fir, &healthy)?,
            &baseline_runs(fir, &faulty)?,
            nt,
            target,
        );
        let mut out = Vec::new();
        for (name, seeds) in [("table1", &robust[0]), ("default", &robust[1])] {
            for (bi, &beta) in ROBUSTNESS_BETAS.iter().enumerate() {
                let mean =
                    |j: usize| Stat::of(&seeds.iter().map(|s| s[bi][j]).collect::<Vec<_>>()).mean;
                out.push(FaultRobustnessEntry {
                    network: name.into(),
                    beta,
                    healthy_mse: mean(0),
                    fault_mse_fr: mean(1),
                    fault_mse_others: mean(2),
                });
            }
        }
        out.push(FaultRobustnessEntry {
            network: "fir".into(),
            beta: crate::sensor::baselines::BETA,
            healthy_mse: h,
            fault_mse_fr: f,
            fault_mse_others: o,
        });
        out
    };
    let baseline_entry = |kind: BaselineKind| {
        baselines
            .iter()
            .find(|b| b.kind == kind)
            .map(|b| ModelEntry {
                lags: Some(b.lags),
                ..model_entry(baseline_name(kind), std::iter::once(b.score))
            })
    };
    let esn = || models.iter().map(|m| m.rls);
    let small = model_entry("small", models.iter().map(|m| m.small));
    let small_fir = model_entry("fir", models.iter().map(|m| m.small_fir));
    // Mean (or sample SD) over seeds, terrain by terrain.
    let per = |seeds: &[PerTerrain], sd: bool| {
        let f = |g: fn(&PerTerrain) -> f64| {
            let s = Stat::of(&seeds.iter().map(g).collect::<Vec<_>>());
            if sd { s.std } else { s.mean }
        };
        PerTerrain {
            flat: f(|p| p.flat),
            uphill: f(|p| p.uphill),
            downhill: f(|p| p.downhill),
        }
    };
    let by_fault_kind = FaultKind::ALL
        .into_iter()
        .zip(&by_kind)
        .zip(baseline_by_kind)
        .map(|((kind, seeds), baselines)| {
            Ok(FaultKindReport {
                baselines: Some(baselines),
                ..summarize(kind, seeds, &l8.flat.target_names)?
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let default = by_fault_kind
        .iter()
        .find(|r| r.kind == FaultKind::default())
        .ok_or_else(|| Error::Internal("no report of the default fault kind".into()))?
        .clone();
    let validated = ValidatedReport {
        method: Method::Validated,
        faults: summarize(
            FaultKind::default(),
            &validated_seeds,
            &l8.flat.target_names,
        )?,
        chosen_without_faults: chosen.clone(),
        chosen_with_faults,
    };
    let figures = by_kind
        .iter()
        .zip(FaultKind::ALL)
        .find(|(_, kind)| *kind == FaultKind::default())
        .and_then(|(seeds, _)| seeds.first())
        .map(|s| s.figures.clone())
        .ok_or_else(|| Error::Internal("reproduce made no figures".into()))?;
    let terrain_variants = TerrainVariant::ALL
        .into_iter()
        .zip(&variants)
        .map(|(v, seeds)| {
            let mut confusion = Confusion::from_pairs(&Terrain::LABELS, []);
            for c in seeds {
                confusion.merge(c)?;
            }
            let acc = Stat::of(&seeds.iter().map(Confusion::accuracy).collect::<Vec<_>>());
            Ok(TerrainVariantEntry {
                name: v.name().into(),
                description: v.description().into(),
                accuracy: acc.mean,
                accuracy_std: acc.std,
                confusion: confusion.counts,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let short_runs =
        super::short_runs::short_runs([&l8.flat, &l8.uphill, &l8.downhill], &seed_list)?;
    Ok(Report {
        fault_robustness,
        terrain_variants,
        short_runs,
        readout_bank: bank_entry(&bank, &l8.flat.target_names),
        seeds: seed_list,
        samples: PerTerrainCount {
            flat: l8.flat.len(),
            uphill: l8.uphill.len(),
            downhill: l8.downhill.len(),
        },
        table2: default.table2.clone(),
        terrain: default.terrain.clone(),
        inputs: joint_sets
            .iter()
            .zip(&inputs)
            .map(|(&(joints, _), seeds)| InputsEntry {
                joints,
                nmse: per(seeds, false),
                nmse_std: per(seeds, true),
            })
            .collect(),
        fault_kinds: default.fig7.clone(),
        default_fault_kind: FaultKind::default(),
        figures,
        by_fault_kind,
        validated,
        baselines: [
            BaselineKind::StaticKnee,
            BaselineKind::Physics,
            BaselineKind::PhysicsGated,
            BaselineKind::Linear,
            BaselineKind::Fir,
        ]
        .into_iter()
        .filter_map(baseline_entry)
        .chain(std::iter::once(model_entry("esn", esn())))
        .collect(),
        baselines_table2: default
            .baselines
            .as_ref()
            .map(|b| b.table2.clone())
            .unwrap_or_default(),
        baselines_terrain,
        esn_variants: EsnVariant::ALL
            .into_iter()
            .zip(&esn_variants)
            .map(|(v, seeds)| EsnVariantEntry {
                name: v.name().into(),
                description: v.description().into(),
                nmse: per(seeds, false),
                nmse_std: per(seeds, true),
                chosen: if v == EsnVariant::Validated {
                    chosen.clone()
                } else {
                    Vec::new()
                },
            })
            .collect(),
        baselines_by_terrain: baselines
            .iter()
            .map(|b| BaselineTerrainEntry {
                name: baseline_name(b.kind).into(),
                lags: b.lags,
                nmse: b.nmse.clone(),
            })
            .collect(),
        readouts: vec![
            model_entry("rls", esn()),
            model_entry("ridge", models.iter().map(|m| m.ridge)),
        ],
        small_network: SmallEntry {
            units: SMALL_UNITS,
            samples: SMALL_SAMPLES.min(l8.flat.len()),
            noise_sd: SMALL_NOISE,
            mse: small.mse,
            pearson_r: small.pearson_r,
            fir_mse: small_fir.mse,
            fir_pearson_r: small_fir.pearson_r,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A harvest of three logs (flat, uphill, downhill) of `rows` rows and `f` features
    /// from `row(log, i)`, rows `fault` of each under a training fault.
    fn harvest(
        rows: usize,
        f: usize,
        fault: std::ops::Range<usize>,
        row: &dyn Fn(usize, usize) -> Vec<f32>,
    ) -> TerrainHarvest {
        let mut h = TerrainHarvest {
            features: f,
            inputs: 1,
            train: Vec::new(),
            faulty: Vec::new(),
            test: Vec::new(),
            train_masks: Vec::new(),
            test_masks: Vec::new(),
        };
        for (k, t) in [Terrain::Flat, Terrain::Uphill, Terrain::Downhill]
            .into_iter()
            .enumerate()
        {
            let run = Run {
                states: Vec::new(),
                features: (0..rows).flat_map(|i| row(k, i)).collect(),
                inputs: Vec::new(),
                prediction: Vec::new(),
                truth: Vec::new(),
                joints: Vec::new(),
            };
            h.train.push((run, vec![t; rows], 0..rows));
            h.faulty
                .push((0..rows).map(|i| fault.contains(&i)).collect());
            h.train_masks.push(
                (0..rows)
                    .map(|i| f64::from(u8::from(fault.contains(&i))))
                    .collect(),
            );
        }
        h
    }

    #[test]
    fn a_mask_lets_the_readout_undo_what_a_fault_shifts() {
        // The feature is the level, shifted by 0.3 under the fault: one weight and a bias
        // cannot fit both, a weight on the mask can.
        let level = |k: usize| [0.5, 1.0, 0.0][k];
        let h = harvest(100, 1, 0..20, &|k, i| {
            vec![(level(k) + if i < 20 { 0.3 } else { 0.0 }) as f32]
        });
        let worst = |v: TerrainVariant| {
            let map = fit_terrain(&h, &ReadoutParams::ridge(1e-9), v, &|r| r.clone()).unwrap();
            let mut worst = 0.0f64;
            for ((run, labels, rows), mask) in h.train.iter().zip(&h.train_masks) {
                let mut x = Vec::new();
                for i in rows.clone() {
                    variant_row(run, i, 1, 1, false, v.masked().then_some(mask), &mut x);
                }
                for (y, l) in map.predict(&x).unwrap().iter().zip(labels) {
                    worst = worst.max((y - l.target()).abs());
                }
            }
            worst
        };
        assert!(worst(TerrainVariant::Mask) < 1e-6);
        assert!(worst(TerrainVariant::Paper) > 0.05);
    }

    #[test]
    fn fault_weighting_pulls_the_fit_towards_the_fault_rows() {
        // One feature x: the level is x on healthy rows and x / 2 under the fault, so the
        // least-squares slope lies between 1 and 0.5, nearer 0.5 when fault rows weigh more.
        let level = |k: usize| [0.5, 1.0, 0.0][k];
        let h = harvest(100, 1, 0..20, &|k, i| {
            let x = level(k) as f32 * if i < 20 { 2.0 } else { 1.0 };
            vec![x]
        });
        let slope = |v: TerrainVariant| {
            let map = fit_terrain(&h, &ReadoutParams::ridge(1e-9), v, &|r| r.clone()).unwrap();
            map.predict(&[1.0f32]).unwrap()[0] - map.predict(&[0.0f32]).unwrap()[0]
        };
        let (plain, weighted) = (
            slope(TerrainVariant::Paper),
            slope(TerrainVariant::FaultWeighted),
        );
        assert!(
            0.5 < weighted && weighted < plain && plain < 1.0,
            "{plain} {weighted}"
        );
    }

    #[test]
    fn the_validated_beta_shrinks_a_readout_that_fits_noise() {
        // 60 noise features over 100 rows a log: an unregularised fit learns the noise of
        // its 80 rows, which the 20 validation rows punish; a clean feature wants little β.
        let noise = |k: usize, i: usize, j: usize| {
            let h = (k * 7919 + i * 104_729 + j * 1_299_709) as u64;
            let h = h.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 40;
            (h as f64 / (1u64 << 24) as f64 - 0.5) as f32
        };
        let noisy = harvest(100, 60, 0..0, &|k, i| {
            (0..60).map(|j| noise(k, i, j)).collect()
        });
        assert!(validated_beta(&noisy).unwrap() >= 1e-2);
        let level = |k: usize| [0.5, 1.0, 0.0][k] as f32;
        let clean = harvest(100, 1, 0..0, &|k, _| vec![level(k)]);
        assert!(validated_beta(&clean).unwrap() <= 1e-4);
    }
}

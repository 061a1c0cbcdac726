//! What a run too short for Table 1's washout costs: the default logs cut into runs of
//! [`RUN_SECONDS`] (a force-plate trial), trained and scored under each warm-up, against the
//! same rows of the logs uncut (the state carried from one run into the next).
//!
//! Protocol: the flat log's first 80 % trains (cut: each run whole, from a zero state;
//! uncut: one sequence after Table 1's washout). The test rows are the flat log's last 20 %
//! and every row of uphill and downhill after their first run (which the uncut model spends
//! on its washout), cut into runs likewise. Each warm-up's NMSE is over the rows it scores;
//! the uncut model is scored on the same rows. Table 1's network as given, RLS.

use serde::Serialize;

use super::stat::Stat;
use crate::data::mapping::Dataset;
use crate::error::{Error, Result};
use crate::paper;
use crate::sensor::pipeline::{SoftSensor, TrainConfig, TrainPart, as_parts, split_point};
use crate::sensor::validation::pooled_nmse;
use crate::sensor::warm_up::WarmUp;

/// The length of a cut run, s.
pub const RUN_SECONDS: f64 = 5.0;

/// One warm-up on the cut logs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShortRunsEntry {
    /// The warm-up (`washout 25`, `replay`, …).
    pub warm_up: String,
    /// Samples of each run it neither learns nor scores.
    pub lost_per_run: usize,
    /// Why it cannot train, where it cannot (then the figures below are NaN).
    pub refused: Option<String>,
    /// Share of the test rows it scores.
    pub scored_share: f64,
    /// Mean NMSE over targets on the rows it scores, over seeds.
    pub nmse: Stat,
    /// The uncut model's on the same rows.
    pub uncut_nmse: Stat,
}

/// The warm-ups compared: Table 1's washout, a quarter of a run, none, and a replay of the
/// opening cycle.
fn warm_ups(run: usize, washout: usize) -> Vec<(String, WarmUp, usize)> {
    vec![
        (
            format!("washout {washout} (Table 1)"),
            WarmUp::Washout,
            washout,
        ),
        (
            format!("washout {} (a quarter of a run)", run / 4),
            WarmUp::Washout,
            run / 4,
        ),
        (
            "washout 0 (every sample, cold start)".into(),
            WarmUp::Washout,
            0,
        ),
        (
            format!("replay the opening cycle for {washout} steps"),
            WarmUp::Replay,
            washout,
        ),
    ]
}

/// Cuts rows `from .. to` of `d` into runs of `len` (the last may be shorter), each named
/// for where it starts.
fn cut(d: &Dataset, from: usize, to: usize, len: usize) -> Vec<(usize, Dataset)> {
    (from..to)
        .step_by(len.max(1))
        .map(|a| {
            let mut run = d.slice(a, (a + len).min(to));
            run.name = format!("{} rows {a}..", d.name);
            (a, run)
        })
        .collect()
}

/// What one warm-up gathered over the seeds.
#[derive(Default)]
struct Tally {
    nmse: Vec<f64>,
    uncut: Vec<f64>,
    scored: usize,
    refused: Option<String>,
}

/// Every warm-up for each seed on `flat`, `uphill`, `downhill` (8 joints, GRF targets).
pub fn short_runs(logs: [&Dataset; 3], seeds: &[u64]) -> Result<Vec<ShortRunsEntry>> {
    let [flat, uphill, downhill] = logs;
    let run = (RUN_SECONDS * paper::SAMPLE_RATE).round() as usize;
    let flat_end = split_point(flat.len(), paper::TRAIN_SPLIT)?;
    let washout = TrainConfig::default().reservoir.washout;
    // Test rows: (log, first row, end); the slopes from their second run on.
    let tests = [
        (flat, flat_end, flat.len()),
        (uphill, run.min(uphill.len()), uphill.len()),
        (downhill, run.min(downhill.len()), downhill.len()),
    ];
    if tests.iter().any(|(_, a, z)| a >= z) {
        return Err(Error::NotEnoughData(format!(
            "short runs: every log needs more than one {RUN_SECONDS} s run"
        )));
    }
    let train_runs = cut(flat, 0, flat_end, run);
    let parts: Vec<TrainPart<'_>> = train_runs
        .iter()
        .map(|(_, d)| TrainPart {
            data: d,
            train_end: d.len(),
            faults: &[],
        })
        .collect();
    // Each test run: which log (as `tests` orders them), its first row there, the run.
    let test_runs: Vec<(usize, usize, Dataset)> = (tests.iter().enumerate())
        .flat_map(|(k, &(d, a, z))| cut(d, a, z, run).into_iter().map(move |(s, r)| (k, s, r)))
        .collect();
    let test_rows: usize = tests.iter().map(|(_, a, z)| z - a).sum();
    let modes = warm_ups(run, washout);
    let mut tallies: Vec<Tally> = modes.iter().map(|_| Tally::default()).collect();
    for &seed in seeds {
        // The uncut model, once a seed: Table 1's washout on one flat sequence, the flat
        // tail continuing from training, each slope whole.
        let mut uncut_config = TrainConfig {
            warm_up: WarmUp::Washout,
            ..Default::default()
        };
        uncut_config.reservoir.seed = seed;
        let (mut uncut, mut flat_runs) = SoftSensor::train_parts(
            &[TrainPart {
                data: flat,
                train_end: flat_end,
                faults: &[],
            }],
            &uncut_config,
        )?;
        let whole = [
            flat_runs.remove(0),
            uncut.run(uphill, &[])?,
            uncut.run(downhill, &[])?,
        ];
        let nt = uncut.target_names.len();
        for ((_, mode, w), tally) in modes.iter().zip(&mut tallies) {
            if tally.refused.is_some() {
                continue;
            }
            let mut config = TrainConfig {
                warm_up: *mode,
                ..Default::default()
            };
            config.reservoir.seed = seed;
            config.reservoir.washout = *w;
            let mut sensor = match SoftSensor::train_parts(&parts, &config) {
                Ok((s, _)) => s,
                Err(Error::NotEnoughData(why)) => {
                    tally.refused = Some(why);
                    continue;
                }
                Err(e) => return Err(e),
            };
            let rule = config.warm_up_rule();
            let mut cut_runs = Vec::with_capacity(test_runs.len());
            // Each test run's scored rows, and the same rows of its whole log's run.
            let mut same_rows = Vec::with_capacity(test_runs.len());
            for (log, start, r) in &test_runs {
                let skip = rule.skipped(r.len());
                cut_runs.push((sensor.run(r, &[])?, skip, r.len()));
                same_rows.push((&whole[*log], start + skip, start + r.len()));
            }
            tally.scored = same_rows.iter().map(|(_, a, z)| z - a).sum();
            tally.nmse.push(pooled_nmse(&as_parts(&cut_runs), nt));
            tally.uncut.push(pooled_nmse(&same_rows, nt));
        }
    }
    let nan = Stat {
        mean: f64::NAN,
        std: f64::NAN,
    };
    Ok(modes
        .into_iter()
        .zip(tallies)
        .map(|((name, mode, w), t)| ShortRunsEntry {
            warm_up: name,
            lost_per_run: if mode == WarmUp::Replay { 0 } else { w },
            scored_share: if t.refused.is_some() {
                0.0
            } else {
                t.scored as f64 / test_rows as f64
            },
            nmse: if t.refused.is_some() {
                nan
            } else {
                Stat::of(&t.nmse)
            },
            uncut_nmse: if t.refused.is_some() {
                nan
            } else {
                Stat::of(&t.uncut)
            },
            refused: t.refused,
        })
        .collect())
}

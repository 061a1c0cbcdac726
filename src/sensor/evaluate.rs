//! `echoleg evaluate`: train on logs, with the leak rate and direct inputs as given or
//! chosen on validation rows, and score the held-out tails and the test logs beside the
//! baselines. Above the pipeline and the validated choice, which it joins.

use super::baselines::Baseline;
use super::choice::{Choice, Method};
use super::pipeline::{
    EvalEntry, FilterMode, SoftSensor, TerrainScore, TrainConfig, TrainPart, classify_terrain_from,
    fit_baselines, pool, score_baseline_runs, score_baselines,
};
use super::run::{Run, split_point};
use super::shift;
use super::validation::{ValidationSplit, choose, choose_on, promised_nmse};
use super::warm_up::WarmUpRule;
use crate::data::faults::{FaultWindow, TrainingFaults};
use crate::data::mapping::Dataset;
use crate::data::metrics::Confusion;
use crate::data::terrain::Terrain;
use crate::error::{Error, Result};
use crate::paper;

/// Train on the first `split` of `train` (after washout) with `config` as given, score
/// its remaining tail (state continuing from training), then each test set from a zero
/// state with its first `washout` samples left out (or primed, [`super::warm_up`]).
pub fn evaluate(
    train: &Dataset,
    split: f64,
    tests: &[Dataset],
    config: &TrainConfig,
) -> Result<Vec<EvalEntry>> {
    Ok(evaluate_with(train, split, tests, config, Method::AsGiven)?.0)
}

/// `echoleg evaluate`: [`evaluate`], with the leak rate and direct inputs set by `method`
/// (chosen on the training rows' validation tail, which the test logs never see), the
/// choice made, if any, and the trained sensor (for a model file).
pub fn evaluate_with(
    train: &Dataset,
    split: f64,
    tests: &[Dataset],
    config: &TrainConfig,
    method: Method,
) -> Result<(Vec<EvalEntry>, Option<Choice>, SoftSensor)> {
    evaluate_runs(std::slice::from_ref(train), split, tests, config, method)
}

/// [`evaluate_with`] on a training log of several runs (or several training logs): each
/// run from a zero state, its first `split` learned after its washout, its tail scored
/// with the state continuing from training; then each test log (or run) from a zero state.
pub fn evaluate_runs(
    train: &[Dataset],
    split: f64,
    tests: &[Dataset],
    config: &TrainConfig,
    method: Method,
) -> Result<(Vec<EvalEntry>, Option<Choice>, SoftSensor)> {
    let e = evaluate_logs(
        &Logs {
            train,
            validate: &[],
            tests,
        },
        config,
        &Protocol {
            split,
            method,
            ..Default::default()
        },
    )?;
    Ok((e.results, e.choice, e.sensor))
}

/// The logs of an evaluation, by role.
#[derive(Debug, Clone, Copy)]
pub struct Logs<'a> {
    /// Training logs (or runs): their first `split` is learned, their tails scored.
    pub train: &'a [Dataset],
    /// Validation logs: with [`Method::Validated`] they choose the leak rate and direct
    /// inputs in place of the training logs' tails; never learned, never in the scores.
    pub validate: &'a [Dataset],
    /// Test logs: scored only, each from a zero state.
    pub tests: &'a [Dataset],
}

/// What an evaluation gives: each scored log's entry, the test logs' pooled, the choice
/// made and the trained sensor.
#[derive(Debug, Clone)]
pub struct Evaluated {
    /// Each training log's held-out tail, then each test log.
    pub results: Vec<EvalEntry>,
    /// The test logs' scored rows pooled, as the page's "all test data" (none without test
    /// logs), with the baselines pooled alike.
    pub pooled: Option<EvalEntry>,
    /// How the leak rate and direct inputs were chosen, when they were.
    pub choice: Option<Choice>,
    /// The trained sensor.
    pub sensor: SoftSensor,
}

/// How an evaluation trains and scores, beside the configuration: what `echoleg
/// evaluate`'s flags say.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Protocol {
    /// Share of each training log learned; the rest is its held-out tail.
    pub split: f64,
    /// How the leak rate and direct inputs are set.
    pub method: Method,
    /// The faults injected into the training rows (the paper's schedule over each training
    /// log's legs, as the page trains with; recorded in the sensor).
    pub training_faults: TrainingFaults,
    /// The logs' sample rate, Hz: the terrain filter's design rate, recorded in the sensor.
    pub sample_rate: f64,
}

impl Default for Protocol {
    /// The paper's: 80 % learned, the validated method, no training faults, 20 Hz.
    fn default() -> Self {
        Self {
            split: paper::TRAIN_SPLIT,
            method: Method::Validated,
            training_faults: TrainingFaults::None,
            sample_rate: paper::SAMPLE_RATE,
        }
    }
}

/// [`evaluate_runs`] with validation logs, training faults, the terrain readout where the
/// training logs carry labels of two terrains or more (each log's terrain accuracy over
/// its windows after the rows the readout learned), and the test logs' scores pooled.
pub fn evaluate_logs(
    logs: &Logs<'_>,
    config: &TrainConfig,
    protocol: &Protocol,
) -> Result<Evaluated> {
    let Protocol {
        split,
        method,
        training_faults,
        sample_rate,
    } = *protocol;
    let Logs {
        train,
        validate,
        tests,
    } = *logs;
    let first = train
        .first()
        .ok_or_else(|| Error::NotEnoughData("no training log".into()))?;
    let ends = train
        .iter()
        .map(|d| split_point(d.len(), split))
        .collect::<Result<Vec<_>>>()?;
    if ends.iter().zip(train).all(|(e, d)| *e >= d.len()) && tests.is_empty() {
        return Err(Error::NotEnoughData(format!(
            "{}: nothing to score: split {split} leaves no held-out tail and no test logs are given",
            first.name
        )));
    }
    let schedules: Vec<Vec<FaultWindow>> = train
        .iter()
        .map(|d| training_faults.windows(d.len(), &d.input_names))
        .collect::<Result<_>>()?;
    let parts: Vec<TrainPart<'_>> = train
        .iter()
        .zip(&ends)
        .zip(&schedules)
        .map(|((data, &train_end), faults)| TrainPart {
            data,
            train_end,
            faults,
        })
        .collect();
    let (choice, config) = match method {
        Method::Validated => {
            let c = if validate.is_empty() {
                choose(&parts, config, &mut |_| true)?
            } else {
                let held: Vec<&Dataset> = validate.iter().collect();
                let split = ValidationSplit::on_files(&parts, &held, config.warm_up_rule())?;
                choose_on(&split, config, &mut |_| true)?
            };
            let config = c.apply(config);
            (Some(c), config)
        }
        Method::AsGiven => (None, config.clone()),
    };
    let config = &config;
    let (mut sensor, runs) = SoftSensor::train_parts(&parts, config)?;
    let rule = config.warm_up_rule();
    let learned: Vec<(&Run, std::ops::Range<usize>)> = runs
        .iter()
        .zip(train.iter().zip(&ends))
        .map(|(r, (d, &end))| (r, rule.skipped(d.len()).min(end)..end))
        .collect();
    let fitted = fit_baselines(&sensor, &learned)?;
    sensor.sample_rate = Some(sample_rate);
    // The terrain readout on the same states, where the training logs hold two terrains.
    let labelled: Vec<(&Run, &[Terrain], std::ops::Range<usize>)> = learned
        .iter()
        .zip(train)
        .filter_map(|((r, rows), d)| d.terrain.as_deref().map(|t| (*r, t, rows.clone())))
        .collect();
    let classes: std::collections::BTreeSet<usize> = (labelled.iter())
        .flat_map(|(_, t, rows)| t[rows.start.min(t.len())..rows.end.min(t.len())].iter())
        .map(|t| t.index())
        .collect();
    if classes.len() >= 2 {
        sensor.train_terrain(&labelled)?;
    }
    let mut out = Vec::new();
    for ((d, run), &end) in train.iter().zip(&runs).zip(&ends) {
        if end < d.len() {
            let mut e = sensor.score(&format!("{} (held-out tail)", d.name), run, end, d.len());
            e.baselines = score_baselines(&sensor, &fitted, run, end, d.len())?;
            e.terrain = terrain_rows(&sensor, run, d, end, sample_rate)?.map(|t| t.score);
            out.push(e);
        }
    }
    // What validation promised, which each test log's NMSE is held against: the chosen
    // candidate's NMSE, else the held-out tails'.
    let tails: Vec<(&Run, usize, usize)> = runs
        .iter()
        .zip(train.iter().zip(&ends))
        .filter(|(_, (d, end))| **end < d.len())
        .map(|(r, (d, &end))| (r, end, d.len()))
        .collect();
    let validation = promised_nmse(choice.as_ref(), &tails, sensor.target_names.len());
    let mut test_pairs = Vec::new();
    // Each test log's run and its baselines' runs, kept to be pooled after.
    let mut test_runs = Vec::with_capacity(tests.len());
    for t in tests {
        let r = sensor.run(t, &[])?;
        let from = rule.skipped(t.len());
        let mut e = sensor.score(&t.name, &r, from, t.len());
        let baseline_runs = fitted
            .iter()
            .map(|b| b.run(&r))
            .collect::<Result<Vec<_>>>()?;
        e.baselines = score_baseline_runs(&sensor, &fitted, &baseline_runs, from, t.len());
        if let Some(tr) = terrain_rows(&sensor, &r, t, from, sample_rate)? {
            e.terrain = Some(tr.score);
            test_pairs.extend(tr.pairs);
        }
        if let Some((d, end)) = train
            .iter()
            .zip(&ends)
            .find(|(d, _)| t.name == d.name || (t.inputs == d.inputs && t.targets == d.targets))
        {
            e.warnings.push(format!(
                "{}: is also the training log{}: its first {end} samples were learned, so its scores are not held out",
                t.name,
                if d.name == t.name { String::new() } else { format!(" {}", d.name) }
            ));
        }
        e.warnings
            .extend(shift::warning(&t.name, e.nmse, e.out_of_range, validation));
        out.push(e);
        test_runs.push((r, baseline_runs));
    }
    let mut pooled = pooled_tests(&sensor, &fitted, &test_runs, tests, rule);
    if let Some(p) = pooled.as_mut().filter(|_| !test_pairs.is_empty()) {
        let c = Confusion::from_pairs(&Terrain::LABELS, test_pairs);
        p.terrain = Some(TerrainScore {
            accuracy: c.accuracy(),
            windows: c.total(),
        });
    }
    sensor.choice = choice.clone();
    sensor.training_faults = training_faults;
    Ok(Evaluated {
        results: out,
        pooled,
        choice,
        sensor,
    })
}

/// A log's terrain accuracy over its windows from `from` (the causal filter run over the
/// whole log), and their decisions; `None` without a terrain readout, labels or windows.
fn terrain_rows(
    sensor: &SoftSensor,
    run: &Run,
    d: &Dataset,
    from: usize,
    sample_rate: f64,
) -> Result<Option<TerrainRows>> {
    let (Some(_), Some(labels)) = (&sensor.terrain, &d.terrain) else {
        return Ok(None);
    };
    let output = sensor.terrain_output(run)?;
    let r = classify_terrain_from(
        &output,
        labels,
        from,
        paper::TERRAIN_WINDOW,
        sample_rate,
        FilterMode::Causal,
    )?;
    Ok((r.windows > 0).then(|| TerrainRows {
        score: TerrainScore {
            accuracy: r.accuracy,
            windows: r.windows,
        },
        pairs: r.confusion.pairs().collect(),
    }))
}

/// A log's terrain score and its windows' (true, decided) pairs, to be pooled.
struct TerrainRows {
    score: TerrainScore,
    pairs: Vec<(usize, usize)>,
}

/// The test logs' scored rows (after the washout, or all of a primed log) pooled into one
/// entry, the baselines' alike, from each log's run and its baselines' runs.
fn pooled_tests(
    sensor: &SoftSensor,
    fitted: &[Baseline],
    runs: &[(Run, Vec<Run>)],
    tests: &[Dataset],
    rule: WarmUpRule,
) -> Option<EvalEntry> {
    if runs.is_empty() {
        return None;
    }
    let nt = sensor.target_names.len();
    // The rows each test log's own entry scores.
    let rows: Vec<(usize, usize)> = tests
        .iter()
        .map(|d| (rule.skipped(d.len()), d.len()))
        .collect();
    let pool_of = |each: Vec<&Run>| {
        let parts: Vec<(&Run, usize, usize)> = each
            .into_iter()
            .zip(&rows)
            .map(|(r, &(a, z))| (r, a, z))
            .collect();
        pool(&parts, nt)
    };
    let esn = pool_of(runs.iter().map(|(r, _)| r).collect());
    let mut e = sensor.score("all test logs", &esn, 0, usize::MAX);
    let baselines: Vec<Run> = (0..fitted.len())
        .map(|k| pool_of(runs.iter().map(|(_, b)| &b[k]).collect()))
        .collect();
    e.baselines = score_baseline_runs(sensor, fitted, &baselines, 0, usize::MAX);
    Some(e)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sensor::toy::toy;

    #[test]
    fn evaluate_learns_a_delayed_nonlinear_map() {
        let cfg = TrainConfig::default();
        let res = evaluate(&toy(3000, 0.0), 0.8, &[toy(1000, 0.5)], &cfg).unwrap();
        assert_eq!(res.len(), 2);
        assert_eq!(res[0].samples, 600);
        assert_eq!(res[1].samples, 900);
        for r in &res {
            assert!(r.pearson_r > 0.95, "{r:?}");
        }
    }

    #[test]
    fn evaluate_scores_the_baselines_on_the_esns_rows() {
        let cfg = TrainConfig::default();
        let res = evaluate(&toy(3000, 0.0), 0.8, &[toy(1000, 0.5)], &cfg).unwrap();
        for r in &res {
            let b = &r.baselines;
            let (fir, lin) = (b.fir.as_ref().unwrap(), b.linear.as_ref().unwrap());
            assert_eq!(fir.targets.len(), 1);
            assert_eq!(lin.lags, 1);
            // The toy's target is the input 3 samples back, rectified: memory beats the
            // instantaneous map (a sinusoid's past is two of its samples, so any window does).
            assert!(
                crate::sensor::baselines::FIR_WINDOWS.contains(&fir.lags) && fir.mse < lin.mse,
                "{fir:?} vs {lin:?}"
            );
            // Its columns name no leg's knee: no static knee model.
            assert!(b.static_knee.is_none());
        }
    }

    #[test]
    fn too_little_data_is_an_error_not_a_panic() {
        let cfg = TrainConfig::default();
        let e = evaluate(&toy(50, 0.0), 0.8, &[], &cfg)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("training samples") && e.contains("units or fewer"),
            "{e}"
        );
        assert!(evaluate(&toy(500, 0.0), 1.5, &[], &cfg).is_err());
    }
}

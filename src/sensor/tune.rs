//! The hyperparameter search behind `echoleg tune`, `echoleg evaluate --tune` and the page's
//! sweep: a grid of spectral radius × leak rate × units, a few reservoir seeds each, every
//! trial a ridge readout trained on the first 80 % of the training rows and scored on the
//! rest ([`ValidationSplit`]). The test files never choose anything.
//!
//! A trial is one reservoir: one harvest of the training parts and one ridge fit. Trials are
//! independent, so callers spread them over cores (rayon natively, workers in the page) and
//! gather the scores with [`Tuned::from_scores`].

use serde::{Deserialize, Serialize};
use ts_rs::TS;

use super::pipeline::{TrainConfig, TrainPart};
use super::validation::ValidationSplit;
use crate::data::faults::FaultWindow;
use crate::data::mapping::Dataset;
use crate::error::{Error, Result};
use crate::esn::ReadoutParams;
use crate::esn::params::{DEFAULT_BETA, MAX_UNITS, MIN_LEAK_RATE};

/// The grid searched: every combination of the axes, `seeds` reservoirs each.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
pub struct Grid {
    /// Spectral radii tried.
    pub spectral_radius: Vec<f64>,
    /// Leak rates tried.
    pub leak_rate: Vec<f64>,
    /// Unit counts tried.
    pub units: Vec<usize>,
    /// Reservoir seeds per point: the configuration's seed and the next ones.
    pub seeds: usize,
}

/// The default grid: [`Grid::DEFAULT_SPEC`].
impl Default for Grid {
    fn default() -> Self {
        Self {
            spectral_radius: spaced(0.5, 1.5, 5),
            leak_rate: spaced(0.1, 0.9, 5),
            units: vec![100],
            seeds: 3,
        }
    }
}

/// `n` evenly spaced values from `a` to `b` inclusive (one value: `a`).
fn spaced(a: f64, b: f64, n: usize) -> Vec<f64> {
    if n <= 1 {
        return vec![a];
    }
    // The last value is `b` itself: rounding must not push it past a bound (leak 1); the
    // others are rounded to 12 decimals, so that 0.1:0.9:5 gives 0.7, not 0.7000000000000001.
    (0..n)
        .map(|i| {
            if i + 1 == n {
                b
            } else {
                let v = a + (b - a) * i as f64 / (n - 1) as f64;
                (v * 1e12).round() / 1e12
            }
        })
        .collect()
}

/// Most trials one search runs (each is a harvest and a ridge fit).
pub const MAX_TRIALS: usize = 2000;

impl Grid {
    /// The grid of the page sweep, as `--grid` spells it.
    pub const DEFAULT_SPEC: &'static str =
        "spectral_radius=0.5:1.5:5,leak_rate=0.1:0.9:5,units=100,seeds=3";

    /// Parses `name=spec,…` where each axis is `from:to:count` (evenly spaced, inclusive),
    /// `a|b|c` or one value; `seeds=k`. Axes not named keep [`Grid::default`]'s values.
    /// Bad names, values out of range or more than [`MAX_TRIALS`] trials are errors naming
    /// what is wrong.
    pub fn parse(spec: &str) -> Result<Self> {
        let mut g = Self::default();
        for part in spec.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let (name, value) = part
                .split_once('=')
                .ok_or_else(|| Error::param("grid", part, "each axis is name=values"))?;
            let values = |name: &'static str| -> Result<Vec<f64>> {
                let num = |v: &str| -> Result<f64> {
                    v.trim()
                        .parse::<f64>()
                        .ok()
                        .filter(|x| x.is_finite())
                        .ok_or_else(|| Error::param(name, v, "is not a finite number"))
                };
                let parts: Vec<&str> = value.split(':').collect();
                match parts.as_slice() {
                    [a, b, n] => {
                        let n: usize = n.trim().parse().map_err(|_| {
                            Error::param(name, value, "from:to:count needs a whole count")
                        })?;
                        if n == 0 {
                            return Err(Error::param(name, value, "count must be at least 1"));
                        }
                        Ok(spaced(num(a)?, num(b)?, n))
                    }
                    [_] => value.split('|').map(num).collect(),
                    _ => Err(Error::param(
                        name,
                        value,
                        "use from:to:count, a|b|c or one value",
                    )),
                }
            };
            match name.trim() {
                "spectral_radius" => g.spectral_radius = values("spectral_radius")?,
                "leak_rate" => g.leak_rate = values("leak_rate")?,
                "units" => {
                    g.units = values("units")?
                        .into_iter()
                        .map(|u| u.round() as usize)
                        .collect()
                }
                "seeds" => {
                    g.seeds = value
                        .trim()
                        .parse()
                        .map_err(|_| Error::param("seeds", value, "is not a whole number"))?
                }
                other => {
                    return Err(Error::param(
                        "grid",
                        other,
                        "axes are spectral_radius, leak_rate, units and seeds",
                    ));
                }
            }
        }
        g.check()?;
        Ok(g)
    }

    /// Rejects empty axes, values out of range and grids of more than [`MAX_TRIALS`].
    pub fn check(&self) -> Result<()> {
        if let Some(r) = self
            .spectral_radius
            .iter()
            .find(|r| !(r.is_finite() && **r > 0.0))
        {
            return Err(Error::param("spectral_radius", r, "must be > 0"));
        }
        if let Some(l) = self
            .leak_rate
            .iter()
            .find(|l| !(**l >= MIN_LEAK_RATE && **l <= 1.0))
        {
            return Err(Error::param("leak_rate", l, "must be in (0, 1]"));
        }
        if let Some(u) = self.units.iter().find(|u| **u == 0 || **u > MAX_UNITS) {
            return Err(Error::param("units", u, format!("must be 1 … {MAX_UNITS}")));
        }
        let n = self.trial_count();
        if n == 0 {
            return Err(Error::param(
                "grid",
                n,
                "has no trials: every axis needs a value and seeds ≥ 1",
            ));
        }
        if n > MAX_TRIALS {
            return Err(Error::param(
                "grid",
                n,
                format!("trials; a search runs at most {MAX_TRIALS}"),
            ));
        }
        Ok(())
    }

    /// Trials in the grid.
    pub fn trial_count(&self) -> usize {
        self.spectral_radius.len() * self.leak_rate.len() * self.units.len() * self.seeds
    }

    /// Every trial, spectral radius slowest, then leak rate, units and seed; seeds count up
    /// from `base_seed`.
    pub fn trials(&self, base_seed: u64) -> Vec<Trial> {
        let mut out = Vec::with_capacity(self.trial_count());
        for &spectral_radius in &self.spectral_radius {
            for &leak_rate in &self.leak_rate {
                for &units in &self.units {
                    for k in 0..self.seeds as u64 {
                        out.push(Trial {
                            spectral_radius,
                            leak_rate,
                            units,
                            seed: base_seed.wrapping_add(k),
                        });
                    }
                }
            }
        }
        out
    }
}

/// One point of the grid with one reservoir seed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, TS)]
pub struct Trial {
    /// Spectral radius.
    pub spectral_radius: f64,
    /// Leak rate.
    pub leak_rate: f64,
    /// Units.
    pub units: usize,
    /// Reservoir seed.
    pub seed: u64,
}

impl Trial {
    /// `config` with this trial's reservoir and a ridge readout (β = [`DEFAULT_BETA`],
    /// the configuration's bias and direct inputs): what the trial trains.
    pub fn config(&self, config: &TrainConfig) -> TrainConfig {
        let mut c = config.clone();
        c.reservoir.spectral_radius = self.spectral_radius;
        c.reservoir.leak_rate = self.leak_rate;
        c.reservoir.units = self.units;
        c.reservoir.seed = self.seed;
        c.readout = ReadoutParams {
            bias: config.readout.bias,
            direct_inputs: config.readout.direct_inputs,
            ..ReadoutParams::ridge(DEFAULT_BETA)
        };
        c
    }

    /// Its validation NMSE on `split` (mean over targets).
    pub fn score(&self, split: &ValidationSplit<'_>, config: &TrainConfig) -> Result<f64> {
        split.nmse(&self.config(config))
    }
}

/// One trial and its score.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, TS)]
pub struct TrialScore {
    /// The trial.
    #[serde(flatten)]
    pub trial: Trial,
    /// Mean NMSE over targets on the validation rows.
    pub validation_nmse: f64,
}

/// The outcome of a search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Tuned {
    /// The trial of least validation NMSE (the first on a tie).
    pub best: Trial,
    /// Its validation NMSE.
    pub validation_nmse: f64,
    /// Every trial, in grid order.
    pub trials: Vec<TrialScore>,
}

impl Tuned {
    /// The best of `trials`; none that could be scored is an error.
    pub fn from_scores(trials: Vec<TrialScore>) -> Result<Self> {
        let best = trials
            .iter()
            .filter(|t| t.validation_nmse.is_finite())
            .fold(None::<&TrialScore>, |b, t| match b {
                Some(b) if b.validation_nmse <= t.validation_nmse => Some(b),
                _ => Some(t),
            })
            .copied()
            .ok_or_else(|| {
                Error::NotEnoughData(
                    "no trial could be scored: every target is constant over the validation rows"
                        .into(),
                )
            })?;
        Ok(Self {
            best: best.trial,
            validation_nmse: best.validation_nmse,
            trials,
        })
    }

    /// `config` with the best trial's spectral radius, leak rate, units and seed (its
    /// readout as it was: the search's ridge only ranks reservoirs).
    pub fn apply(&self, config: &TrainConfig) -> TrainConfig {
        let mut c = config.clone();
        c.reservoir.spectral_radius = self.best.spectral_radius;
        c.reservoir.leak_rate = self.best.leak_rate;
        c.reservoir.units = self.best.units;
        c.reservoir.seed = self.best.seed;
        c
    }

    /// The mean validation NMSE over seeds at each (spectral radius, leak rate) of `grid`
    /// (the first unit count), spectral radius slowest: the page's heat map cells. A cell
    /// none of whose trials is in `trials` yet is NaN.
    pub fn cells(grid: &Grid, trials: &[TrialScore]) -> Vec<f64> {
        let units = grid.units.first().copied().unwrap_or(0);
        let mut out = Vec::with_capacity(grid.spectral_radius.len() * grid.leak_rate.len());
        for &r in &grid.spectral_radius {
            for &l in &grid.leak_rate {
                let v: Vec<f64> = trials
                    .iter()
                    .filter(|t| {
                        t.trial.spectral_radius == r
                            && t.trial.leak_rate == l
                            && t.trial.units == units
                    })
                    .map(|t| t.validation_nmse)
                    .collect();
                out.push(if v.is_empty() {
                    f64::NAN
                } else {
                    v.iter().sum::<f64>() / v.len() as f64
                });
            }
        }
        out
    }
}

/// Scores every trial of `grid` on `parts` one after the other (the CLI spreads
/// [`Trial::score`] over cores instead); `progress(f)` returns false to cancel.
pub fn tune(
    parts: &[TrainPart<'_>],
    config: &TrainConfig,
    grid: &Grid,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<Tuned> {
    grid.check()?;
    let split = ValidationSplit::new(parts, config.warm_up_rule())?;
    let trials = grid.trials(config.reservoir.seed);
    let mut scores = Vec::with_capacity(trials.len());
    for (i, t) in trials.iter().enumerate() {
        if !progress(i as f64 / trials.len() as f64) {
            return Err(Error::Cancelled);
        }
        scores.push(TrialScore {
            trial: *t,
            validation_nmse: t.score(&split, config)?,
        });
    }
    Tuned::from_scores(scores)
}

/// [`tune`] with every trial on a core of its own (rayon; native only: the page spreads
/// trials over its workers instead), without progress; and the FIR baseline's NMSE on the
/// same validation rows, what the best trial must beat to be worth a reservoir.
#[cfg(not(target_arch = "wasm32"))]
pub fn tune_on_every_core(
    parts: &[TrainPart<'_>],
    config: &TrainConfig,
    grid: &Grid,
) -> Result<(Tuned, f64)> {
    use rayon::prelude::*;
    grid.check()?;
    let split = ValidationSplit::new(parts, config.warm_up_rule())?;
    let scores = (grid.trials(config.reservoir.seed).par_iter())
        .map(|t| {
            Ok(TrialScore {
                trial: *t,
                validation_nmse: t.score(&split, config)?,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok((Tuned::from_scores(scores)?, split.fir_nmse(config)?))
}

/// One training part, owned: what the page's sweep workers receive instead of the logs
/// (no second parse of any file).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OwnedPart {
    /// The mapped log.
    pub name: String,
    /// Its input columns.
    pub input_names: Vec<String>,
    /// Its target columns.
    pub target_names: Vec<String>,
    /// T × inputs, original units.
    pub inputs: Vec<f64>,
    /// T × targets, original units.
    pub targets: Vec<f64>,
    /// One past its last training row.
    pub train_end: usize,
    /// The training faults.
    pub faults: Vec<FaultWindow>,
}

/// Everything a search needs, owned: the configuration, the grid and the training parts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TuneData {
    /// The configuration each trial changes.
    pub config: TrainConfig,
    /// The grid.
    pub grid: Grid,
    /// The training parts.
    pub parts: Vec<OwnedPart>,
}

impl TuneData {
    /// Checks what arrived (sizes, values, the grid and the configuration) and makes the
    /// datasets; anything inconsistent is an error naming the part.
    pub fn datasets(&self) -> Result<Vec<Dataset>> {
        self.grid.check()?;
        self.config.reservoir.check()?;
        self.parts
            .iter()
            .map(|p| {
                let (ni, nt) = (p.input_names.len(), p.target_names.len());
                let t = p.inputs.len() / ni.max(1);
                if ni == 0 || nt == 0 || p.inputs.len() != t * ni || p.targets.len() != t * nt {
                    return Err(Error::Shape(format!(
                        "tune data '{}': {} input and {} target values for {ni} inputs and {nt} targets",
                        p.name,
                        p.inputs.len(),
                        p.targets.len()
                    )));
                }
                if p.train_end > t || p.inputs.iter().chain(&p.targets).any(|v| !v.is_finite()) {
                    return Err(Error::Shape(format!(
                        "tune data '{}': training ends at {} of {t} rows, or a value is not finite",
                        p.name, p.train_end
                    )));
                }
                Ok(Dataset {
                    name: p.name.clone(),
                    input_names: p.input_names.clone(),
                    target_names: p.target_names.clone(),
                    inputs: p.inputs.clone(),
                    targets: p.targets.clone(),
                    terrain: None,
                    joints: Vec::new(),
                })
            })
            .collect()
    }
}

/// A search in progress in one worker: the datasets made once, any trial scored on demand.
#[derive(Debug, Clone)]
pub struct Sweeper {
    data: TuneData,
    datasets: Vec<Dataset>,
    trials: Vec<Trial>,
}

impl Sweeper {
    /// Checks `data` and makes its datasets.
    pub fn new(data: TuneData) -> Result<Self> {
        let datasets = data.datasets()?;
        let trials = data.grid.trials(data.config.reservoir.seed);
        Ok(Self {
            data,
            datasets,
            trials,
        })
    }

    /// The grid's trials, in order.
    pub fn trials(&self) -> &[Trial] {
        &self.trials
    }

    /// Trial `i`'s validation NMSE.
    pub fn score(&self, i: usize) -> Result<TrialScore> {
        let trial = *self.trials.get(i).ok_or_else(|| {
            Error::param(
                "trial",
                i,
                format!("the grid has {} trials", self.trials.len()),
            )
        })?;
        let parts = self.parts();
        let split = ValidationSplit::new(&parts, self.data.config.warm_up_rule())?;
        Ok(TrialScore {
            trial,
            validation_nmse: trial.score(&split, &self.data.config)?,
        })
    }

    /// The FIR baseline's NMSE on the trials' validation rows
    /// ([`ValidationSplit::fir_nmse`]): what a cell must beat to be worth a reservoir.
    pub fn fir_nmse(&self) -> Result<f64> {
        let parts = self.parts();
        ValidationSplit::new(&parts, self.data.config.warm_up_rule())?.fir_nmse(&self.data.config)
    }

    fn parts(&self) -> Vec<TrainPart<'_>> {
        self.datasets
            .iter()
            .zip(&self.data.parts)
            .map(|(d, p)| TrainPart {
                data: d,
                train_end: p.train_end,
                faults: &p.faults,
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_parses_and_names_what_is_wrong() {
        let g = Grid::parse(Grid::DEFAULT_SPEC).unwrap();
        assert_eq!(g, Grid::default());
        assert_eq!(g.trial_count(), 75);
        assert_eq!(g.spectral_radius, vec![0.5, 0.75, 1.0, 1.25, 1.5]);
        let g = Grid::parse("leak_rate=0.3|1, units=50:150:3, seeds=1").unwrap();
        assert_eq!(g.leak_rate, vec![0.3, 1.0]);
        assert_eq!(g.units, vec![50, 100, 150]);
        assert_eq!(g.trials(7)[0].seed, 7);
        for (bad, says) in [
            ("rho=1", "grid"),
            ("leak_rate=0:1:3", "leak_rate"),
            ("spectral_radius=1:2", "spectral_radius"),
            ("units=0", "units"),
            ("seeds=many", "seeds"),
            ("spectral_radius=0.1:3:100,leak_rate=0.1:1:100", "grid"),
            ("leak_rate=nan", "leak_rate"),
        ] {
            let e = Grid::parse(bad).unwrap_err().to_string();
            assert!(e.contains(says), "{bad}: {e}");
        }
    }

    #[test]
    fn the_search_keeps_the_least_validation_nmse_and_its_cells_average_seeds() {
        let t = 900;
        let mut inputs = Vec::new();
        let mut targets = Vec::new();
        for i in 0..t {
            let s = (i as f64 * 0.31).sin();
            inputs.push(s);
            targets.push(if i > 0 { inputs[i - 1] } else { 0.0 } * 2.0 + 1.0);
        }
        let d = Dataset {
            name: "delay".into(),
            input_names: vec!["u".into()],
            target_names: vec!["y".into()],
            inputs,
            targets,
            terrain: None,
            joints: Vec::new(),
        };
        let parts = [TrainPart {
            data: &d,
            train_end: 800,
            faults: &[],
        }];
        let mut config = TrainConfig::default();
        config.reservoir.units = 20;
        let grid = Grid::parse("spectral_radius=0.5|0.9,leak_rate=0.2|1,units=20,seeds=2").unwrap();
        let tuned = tune(&parts, &config, &grid, &mut |_| true).unwrap();
        assert_eq!(tuned.trials.len(), 8);
        let least = tuned
            .trials
            .iter()
            .map(|t| t.validation_nmse)
            .fold(f64::INFINITY, f64::min);
        assert_eq!(tuned.validation_nmse, least);
        let cells = Tuned::cells(&grid, &tuned.trials);
        assert_eq!(cells.len(), 4);
        let first = (tuned.trials[0].validation_nmse + tuned.trials[1].validation_nmse) / 2.0;
        assert_eq!(cells[0], first);
        assert!(Tuned::cells(&grid, &tuned.trials[..2])[1].is_nan());
        // The same search, the same numbers; cancelling stops it.
        assert_eq!(tune(&parts, &config, &grid, &mut |_| true).unwrap(), tuned);
        assert!(matches!(
            tune(&parts, &config, &grid, &mut |f| f < 0.5),
            Err(Error::Cancelled)
        ));
        // A sweeper (the page's workers) scores each trial as the search did.
        let data = TuneData {
            config: config.clone(),
            grid: grid.clone(),
            parts: vec![OwnedPart {
                name: d.name.clone(),
                input_names: d.input_names.clone(),
                target_names: d.target_names.clone(),
                inputs: d.inputs.clone(),
                targets: d.targets.clone(),
                train_end: 800,
                faults: vec![],
            }],
        };
        let sweeper = Sweeper::new(data.clone()).unwrap();
        for (i, t) in tuned.trials.iter().enumerate() {
            assert_eq!(sweeper.score(i).unwrap(), *t);
        }
        assert!(sweeper.score(8).is_err());
        let mut bad = data;
        bad.parts[0].targets.pop();
        assert!(Sweeper::new(bad).unwrap_err().to_string().contains("delay"));
        let applied = tuned.apply(&config);
        assert_eq!(
            applied.reservoir.spectral_radius,
            tuned.best.spectral_radius
        );
        assert_eq!(applied.readout, config.readout);
    }
}

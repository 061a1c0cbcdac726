//! `echoleg tune`: Search a grid of reservoirs on the training part's validation rows.

use std::time::Instant;

use echoleg::Result;
use echoleg::data::mapping::Dataset;
use echoleg::sensor::tune::{Grid, Tuned};
use echoleg::sensor::{Method, TrainConfig, evaluate_runs};

use crate::args::Logs;
use crate::outln;

/// Search spectral radius × leak rate × units (several reservoir seeds each) on a
/// validation split of the training part, every core at once; the test logs choose
/// nothing and are scored with Table 1's network and the best one.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub logs: Logs,
    /// Axes `from:to:count`, `a|b|c` or one value; `seeds=k` reservoirs per point.
    #[arg(long, default_value = Grid::DEFAULT_SPEC)]
    pub grid: String,
    /// First reservoir seed.
    #[arg(long, default_value_t = 42)]
    pub seed: u64,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Searches the grid and prints every trial, the best and the test logs' scores.
pub fn run(args: Args) -> Result<()> {
    let Args {
        logs,
        grid,
        seed,
        json,
    } = args;
    tune(&logs, &grid, seed, json)
}

/// The grid searched on the training part `0 .. split` of each training log (its last
/// 20 % validates), on every core, and the FIR baseline's NMSE on the same rows.
pub fn search(
    train: &[Dataset],
    split: f64,
    config: &TrainConfig,
    grid: &Grid,
) -> Result<(Tuned, f64)> {
    use echoleg::sensor::pipeline::{TrainPart, split_point};
    let parts = (train.iter())
        .map(|data| {
            Ok(TrainPart {
                data,
                train_end: split_point(data.len(), split)?,
                faults: &[],
            })
        })
        .collect::<Result<Vec<_>>>()?;
    echoleg::sensor::tune::tune_on_every_core(&parts, config, grid)
}

/// One test log's NMSE of a configuration trained as given, with the FIR's and the physics
/// baselines' on the same rows (absent where not fitted).
struct TestNmse {
    name: String,
    nmse: f64,
    fir: Option<f64>,
    physics: Option<f64>,
    physics_gated: Option<f64>,
}

/// [`TestNmse`] of each test log (and the held-out tail) of `config` trained as given.
fn test_nmse(
    train: &[Dataset],
    split: f64,
    tests: &[Dataset],
    config: &TrainConfig,
) -> Result<Vec<TestNmse>> {
    let (results, _, _) = evaluate_runs(train, split, tests, config, Method::AsGiven)?;
    Ok(results
        .into_iter()
        .map(|r| {
            let b = &r.baselines;
            let nmse =
                |s: &Option<echoleg::sensor::pipeline::BaselineScore>| s.as_ref().map(|b| b.nmse);
            TestNmse {
                fir: nmse(&b.fir),
                physics: nmse(&b.physics),
                physics_gated: nmse(&b.physics_gated),
                name: r.name,
                nmse: r.nmse,
            }
        })
        .collect())
}

fn tune(logs: &Logs, grid: &str, seed: u64, json: bool) -> Result<()> {
    let grid = Grid::parse(grid)?;
    let split = logs.split;
    let (train_set, tests) = logs.read()?;
    let mut config = TrainConfig::default();
    config.reservoir.seed = seed;
    let t0 = Instant::now();
    let (tuned, fir_nmse) = search(&train_set, split, &config, &grid)?;
    let elapsed_ms = t0.elapsed().as_secs_f64() * 1e3;
    // The test logs, with Table 1's network and the best one (both as given, RLS).
    let table1 = test_nmse(&train_set, split, &tests, &config)?;
    let best = test_nmse(&train_set, split, &tests, &tuned.apply(&config))?;
    let compared: Vec<serde_json::Value> = table1
        .iter()
        .zip(&best)
        .map(|(a, b)| {
            serde_json::json!({
                "name": a.name,
                "table1_nmse": a.nmse,
                "tuned_nmse": b.nmse,
                "fir_nmse": a.fir,
                "physics_nmse": a.physics,
                "physics_gated_nmse": a.physics_gated,
            })
        })
        .collect();
    if json {
        outln!(
            "{}",
            serde_json::json!({
                "best": tuned.best,
                "validation_nmse": tuned.validation_nmse,
                "fir_validation_nmse": fir_nmse,
                "trials": tuned.trials,
                "elapsed_ms": elapsed_ms,
                "tests": compared,
            })
        );
        return Ok(());
    }
    outln!(
        "{} trials in {:.1} s on {} cores (validation: the last 20 % of the training part)",
        tuned.trials.len(),
        elapsed_ms / 1e3,
        rayon::current_num_threads()
    );
    outln!(
        "{:>15} {:>9} {:>6} {:>6} {:>15}",
        "spectral_radius",
        "leak_rate",
        "units",
        "seed",
        "validation_nmse"
    );
    for t in &tuned.trials {
        let mark = if t.trial == tuned.best {
            "  ← best"
        } else {
            ""
        };
        outln!(
            "{:>15.3} {:>9.3} {:>6} {:>6} {:>15.5}{mark}",
            t.trial.spectral_radius,
            t.trial.leak_rate,
            t.trial.units,
            t.trial.seed,
            t.validation_nmse
        );
    }
    outln!(
        "best: spectral_radius {:.4} leak_rate {:.4} units {} seed {} (validation NMSE {:.5})",
        tuned.best.spectral_radius,
        tuned.best.leak_rate,
        tuned.best.units,
        tuned.best.seed,
        tuned.validation_nmse
    );
    outln!(
        "baseline fir on the same validation rows: NMSE {fir_nmse:.5} (the best trial {} it)",
        if tuned.validation_nmse < fir_nmse {
            "beats"
        } else {
            "does not beat"
        }
    );
    for (a, b) in table1.iter().zip(&best) {
        let text = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{v:.4}"));
        outln!(
            "{}: NMSE {:.4} with Table 1, {:.4} with the best (both RLS, as given), {} for the FIR baseline, {} / {} for the physics one (gated)",
            a.name,
            a.nmse,
            b.nmse,
            text(a.fir),
            text(a.physics),
            text(a.physics_gated)
        );
    }
    Ok(())
}

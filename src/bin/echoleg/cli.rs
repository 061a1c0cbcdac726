//! The command line's subcommands: evaluate, tune, simulate, reproduce, bench.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use clap::{Parser, Subcommand, ValueEnum};

use echoleg::data::log::{ColumnMapping, Dataset, Table, check_size};
use echoleg::data::read::read_table;
use echoleg::esn::{ReadoutKind, ReadoutParams, ReservoirParams};
use echoleg::experiments::bench::BenchCase;
use echoleg::experiments::tune::{Grid, TrialScore, Tuned};
use echoleg::experiments::{Choice, EvalEntry, Method, TrainConfig, evaluate_runs};
use echoleg::limits::LOG_BYTES;
use echoleg::sim::{SimParams, Simulator};
use echoleg::{Error, Result};

#[derive(Parser)]
#[command(
    name = "echoleg",
    version,
    about = "Echo state network soft sensors for legged robots"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum ReadoutArg {
    Ridge,
    Rls,
}

#[derive(Clone, Copy, ValueEnum)]
enum MethodArg {
    /// Choose the leak rate (0.3, 0.6, 1) and direct inputs on the last 20 % of the
    /// training rows (echoleg's default).
    Validated,
    /// Table 1's network as the paper trains it (leak 0.3, the states only).
    AsGiven,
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
struct Logs {
    /// Training log (CSV, .csv.gz, or a ROS 2 bag in MCAP).
    #[arg(long)]
    train: PathBuf,
    /// Fraction of the training log used for training (the rest is held out; `tune` and
    /// the validated method also validate on the last 20 % of that fraction).
    #[arg(long, default_value_t = echoleg::paper::TRAIN_SPLIT)]
    split: f64,
    /// Test logs, each run from a zero state; they choose nothing.
    #[arg(long)]
    test: Vec<PathBuf>,
    /// Input columns: names or globs, comma-separated.
    #[arg(long)]
    inputs: String,
    /// Target columns: names or globs, comma-separated.
    #[arg(long)]
    targets: String,
    /// The rate the model runs at, in Hz: a ROS 2 bag is resampled to it, and a CSV log
    /// whose time column says it is faster (up to 50 times).
    #[arg(long, default_value_t = echoleg::paper::SAMPLE_RATE)]
    rate: f64,
}

impl Logs {
    /// The training log and the test logs, mapped.
    /// The training log's runs (one, unless it holds several) and every test log's.
    fn read(&self) -> Result<(Vec<Dataset>, Vec<Dataset>)> {
        let mapping = ColumnMapping::from_lists(&self.inputs, &self.targets, None);
        let train = read_datasets(&self.train, &mapping, self.rate)?;
        let mut tests = Vec::new();
        for p in &self.test {
            tests.extend(read_datasets(p, &mapping, self.rate)?);
        }
        Ok((train, tests))
    }
}

#[derive(Subcommand)]
enum Command {
    /// Train on the first part of a log, score its tail and any test logs.
    Evaluate {
        #[command(flatten)]
        logs: Logs,
        /// Readout learning rule.
        #[arg(long, value_enum, default_value_t = ReadoutArg::Rls)]
        readout: ReadoutArg,
        /// Reservoir units.
        #[arg(long, default_value_t = 100)]
        units: usize,
        /// Reservoir seed.
        #[arg(long, default_value_t = 42)]
        seed: u64,
        /// Ridge β (ridge readout only; default 1e-6).
        #[arg(long)]
        ridge: Option<f64>,
        /// How the leak rate and direct inputs are set.
        #[arg(long, value_enum, default_value_t = MethodArg::Validated)]
        method: MethodArg,
        /// Low-pass every input before it is scaled: a causal Butterworth of this order and
        /// cutoff (`5:1.5` is the paper's real robot, §3.2), at the logs' `--rate`. Kept in
        /// the model file, so predict, the page and the exported C filter alike.
        #[arg(long, value_name = "ORDER:HZ")]
        input_lowpass: Option<String>,
        /// Search the grid (`echoleg tune`) on the training part first and train the best
        /// reservoir; the grid then sets the leak rate, so `--method` is as-given.
        #[arg(long)]
        tune: bool,
        /// The grid `--tune` searches.
        #[arg(long, default_value = Grid::DEFAULT_SPEC)]
        grid: String,
        /// Print one JSON object instead of a table.
        #[arg(long)]
        json: bool,
        /// Write the trained model file (the page's format) here.
        #[arg(long)]
        save_model: Option<PathBuf>,
    },
    /// Apply a model file to a log, one sample at a time as on the robot, and write CSV
    /// `t,<target 1>,…` (original units; then the terrain output, raw and low-passed).
    Predict {
        /// Model file (`evaluate --save-model`, or the page's export).
        #[arg(long)]
        model: PathBuf,
        /// Log with the model's input columns (CSV, .csv.gz, or a ROS 2 bag in MCAP).
        #[arg(long)]
        data: PathBuf,
        /// Output CSV (stdout when absent).
        #[arg(long)]
        out: Option<PathBuf>,
        /// The rate to run the model at, Hz: the model's own (its training logs') when
        /// absent, else 20. A bag is resampled to it on reading, and so is a CSV whose time
        /// column says it is faster (up to 50 times).
        #[arg(long)]
        rate: Option<f64>,
    },
    /// Write a model file as C99 for a robot's controller: echoleg_model.h, echoleg_model.c
    /// and echoleg_demo.c (`cc -std=c99 -O2 DIR/*.c -lm` builds the demo).
    ExportC {
        /// Model file.
        #[arg(long)]
        model: PathBuf,
        /// Folder to write the three files in (made if missing).
        #[arg(long)]
        out: PathBuf,
        /// The rate the controller calls echoleg_step at, in Hz (the model's own when
        /// absent, else 20).
        #[arg(long)]
        rate: Option<f64>,
    },
    /// Search spectral radius × leak rate × units (several reservoir seeds each) on a
    /// validation split of the training part, every core at once; the test logs choose
    /// nothing and are scored with Table 1's network and the best one.
    Tune {
        #[command(flatten)]
        logs: Logs,
        /// Axes `from:to:count`, `a|b|c` or one value; `seeds=k` reservoirs per point.
        #[arg(long, default_value = Grid::DEFAULT_SPEC)]
        grid: String,
        /// First reservoir seed.
        #[arg(long, default_value_t = 42)]
        seed: u64,
        /// Print one JSON object instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Simulate the quadruped trotting and write a canonical gait log.
    Simulate {
        /// flat, uphill (+5°), downhill (−5°) or a slope in degrees.
        #[arg(long, default_value = "flat", allow_hyphen_values = true)]
        terrain: String,
        /// Seconds of logged walking.
        #[arg(long, default_value_t = 60.0)]
        seconds: f64,
        /// Seed of the run.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Output CSV file.
        #[arg(long)]
        out: PathBuf,
        /// Sensor noise on logged torques (N·m, sd).
        #[arg(long, default_value_t = 0.0)]
        torque_noise: f64,
        /// Solver substeps per 2 ms physics step (4 is rapier's default: slower, a little
        /// more accurate; docs/simulator.md measures both).
        #[arg(long, default_value_t = 2)]
        substeps: usize,
        /// Another robot: the trunk's mass in kg (default robot's: 1.78).
        #[arg(long)]
        trunk_mass: Option<f64>,
        /// Another robot: leg lengths (and standing height, stride, lift) × this.
        #[arg(long)]
        leg_scale: Option<f64>,
        /// Another robot: the gait's frequency in Hz (default 1).
        #[arg(long)]
        gait_hz: Option<f64>,
        /// Another robot: the servos' PD gains × this.
        #[arg(long)]
        gain_scale: Option<f64>,
    },
    /// Reproduce the paper's experiments on the default simulated dataset.
    Reproduce {
        /// Reservoir seeds (each number is mean ± sd over them).
        #[arg(long, default_value_t = 10)]
        seeds: usize,
        /// First seed.
        #[arg(long, default_value_t = 1)]
        first_seed: u64,
        /// Folder with flat, uphill and downhill logs (`.csv` or `.csv.gz`).
        #[arg(long, default_value = "www/data")]
        data: PathBuf,
        /// Print the report as JSON.
        #[arg(long)]
        json: bool,
        /// Write the Markdown report (and its SVG figures beside it).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Time harvest, ridge and RLS on synthetic data (8 inputs, 4 outputs).
    Bench {
        /// Reservoir units.
        #[arg(long, default_value_t = 100)]
        units: usize,
        /// Time steps.
        #[arg(long, default_value_t = 25_000)]
        steps: usize,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
}

/// `println!` that ends the program quietly when stdout is closed (`echoleg … | head`),
/// where `println!` would panic.
macro_rules! outln {
    ($($t:tt)*) => { out(format_args!($($t)*)) };
}

fn out(args: std::fmt::Arguments) {
    use std::io::Write;
    let mut o = std::io::stdout().lock();
    if let Err(e) = o.write_fmt(args).and_then(|()| o.write_all(b"\n")) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("echoleg: cannot write the output: {e}");
        std::process::exit(1);
    }
}

/// The error for a file that cannot be read or written.
fn io_error(path: &Path, verb: &str, e: std::io::Error) -> Error {
    Error::File {
        file: path.display().to_string(),
        message: format!("cannot be {verb}: {e}"),
    }
}

/// Reads at most `limit` bytes of `reader`; more is refused by `check` (which names the
/// file and the limit), so a huge file or stream never costs more than the limit.
fn read_capped(
    path: &Path,
    reader: impl Read,
    limit: usize,
    check: fn(&str, u64) -> Result<()>,
) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    reader
        .take(limit as u64 + 1)
        .read_to_end(&mut out)
        .map_err(|e| io_error(path, "read", e))?;
    check(&path.display().to_string(), out.len() as u64)?;
    Ok(out)
}

/// A file's bytes, refused by its size before it is read when it is a plain file (a pipe
/// or a device is read up to the limit).
fn read_limited(path: &Path, limit: usize, check: fn(&str, u64) -> Result<()>) -> Result<Vec<u8>> {
    let f = std::fs::File::open(path).map_err(|e| io_error(path, "read", e))?;
    let meta = f.metadata().map_err(|e| io_error(path, "read", e))?;
    if meta.is_file() {
        check(&path.display().to_string(), meta.len())?;
    }
    read_capped(path, f, limit, check)
}

/// A log's bytes, unpacked when its name ends in `.gz` (what it unpacks to counts).
fn read_file(path: &Path) -> Result<Vec<u8>> {
    if path.extension().is_some_and(|e| e == "gz") {
        let packed = read_limited(path, LOG_BYTES, check_size)?;
        read_capped(
            path,
            flate2::read::GzDecoder::new(packed.as_slice()),
            LOG_BYTES,
            check_size,
        )
    } else {
        read_limited(path, LOG_BYTES, check_size)
    }
}

/// A model file, checked as the page checks an import.
fn read_model(path: &Path) -> Result<echoleg::experiments::SoftSensor> {
    let bytes = read_limited(
        path,
        echoleg::limits::MODEL_BYTES,
        echoleg::experiments::model::check_size,
    )?;
    let name = path.display().to_string();
    let text = std::str::from_utf8(&bytes).map_err(|e| Error::Model {
        file: name.clone(),
        message: format!("is not UTF-8 text ({e})"),
    })?;
    Ok(echoleg::experiments::model::load(&name, text)?.0)
}

fn write_file(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).map_err(|e| io_error(path, "written", e))
}

/// A log's runs ([`Table::runs`]) as datasets: one, unless it holds several.
fn read_datasets(path: &Path, mapping: &ColumnMapping, rate: f64) -> Result<Vec<Dataset>> {
    let runs = read_log_file(path, rate)?.split_runs();
    if runs.len() > 1 {
        eprintln!(
            "echoleg: note: {}: {} runs (a run column, or a time that jumps back): each starts from a zero state with its own washout",
            path.display(),
            runs.len()
        );
    }
    runs.iter().map(|t| t.dataset(mapping)).collect()
}

/// A log's table (a bag resampled at `rate` Hz), with what the reader skipped or did
/// said on stderr.
fn read_log_file(path: &Path, rate: f64) -> Result<Table> {
    let name = path.display().to_string();
    let table = read_table(&name, &read_file(path)?, rate)?;
    for note in table.notes() {
        eprintln!("echoleg: note: {name}: {note}");
    }
    Ok(table)
}

/// Reads `dir/{name}.csv`, or `dir/{name}.csv.gz` decompressed.
fn read_log(dir: &Path, name: &str) -> Result<Table> {
    let plain = dir.join(format!("{name}.csv"));
    let gz = dir.join(format!("{name}.csv.gz"));
    let path = if plain.exists() { plain } else { gz };
    read_table(
        &path.display().to_string(),
        &read_file(&path)?,
        echoleg::paper::SAMPLE_RATE,
    )
}

fn reproduce(
    seeds: usize,
    first_seed: u64,
    data: PathBuf,
    json: bool,
    out: Option<PathBuf>,
) -> Result<()> {
    use echoleg::experiments::{report, reproduce};
    let t0 = Instant::now();
    let [flat, up, down] = ["flat", "uphill", "downhill"].map(|n| read_log(&data, n));
    let (flat, up, down) = (flat?, up?, down?);
    let report = reproduce::reproduce(&flat, &up, &down, seeds, first_seed, &mut |k, n| {
        eprintln!("seed {k}/{n} done ({:.1} s)", t0.elapsed().as_secs_f64())
    })?;
    // (f) training time: one RLS and one ridge training on the flat training rows.
    let m = ColumnMapping::from_lists("*_hip2_tau,*_knee_tau", "*_grf", None);
    let flat_ds = flat.dataset(&m)?;
    let end =
        echoleg::experiments::pipeline::split_point(flat_ds.len(), echoleg::paper::TRAIN_SPLIT)?;
    let time_kind = |kind| -> Result<f64> {
        let mut c = TrainConfig::default();
        c.reservoir.seed = first_seed;
        c.readout.rule = echoleg::esn::Rule::of(kind);
        let t = Instant::now();
        echoleg::experiments::SoftSensor::train(&flat_ds, end, &c, &[])?;
        Ok(t.elapsed().as_secs_f64() * 1e3)
    };
    let rls_ms = time_kind(ReadoutKind::Rls)?;
    let ridge_ms = time_kind(ReadoutKind::Ridge)?;
    let timings = report::Timings {
        rls_ms,
        ridge_ms,
        total_s: t0.elapsed().as_secs_f64(),
    };
    if let Some(path) = &out {
        let command = format!(
            "echoleg reproduce --seeds {seeds} --first-seed {first_seed} --out {}",
            path.display()
        );
        write_file(path, &report::markdown(&report, &timings, &command))?;
        let dir = path.parent().unwrap_or(std::path::Path::new("."));
        for (name, svg) in report::figures(&report) {
            write_file(&dir.join(name), &svg)?;
        }
        eprintln!("wrote {} and its figures", path.display());
    }
    if json {
        let mut v = serde_json::to_value(&report).map_err(|e| Error::Serialize(e.to_string()))?;
        v["timings"] = serde_json::json!({ "rls_ms": rls_ms, "ridge_ms": ridge_ms, "total_s": timings.total_s });
        outln!("{v}");
    } else {
        for e in &report.table2 {
            outln!(
                "table2 train_faults={} test_faults={}: mse {:.4} ± {:.4}, R {:.3}",
                e.train_faults,
                e.test_faults,
                e.mse_mean,
                e.mse_std,
                e.pearson_r
            );
        }
        for e in &report.terrain {
            outln!(
                "terrain {}: accuracy {:.3} ({} windows)",
                e.case,
                e.accuracy,
                e.windows
            );
        }
        for e in &report.inputs {
            outln!(
                "inputs {} joints: nmse flat {:.4}, uphill {:.4}, downhill {:.4}",
                e.joints,
                e.nmse.flat,
                e.nmse.uphill,
                e.nmse.downhill
            );
        }
        for e in &report.baselines {
            outln!(
                "baseline {}: mse {:.4}, R {:.3}",
                e.name,
                e.mse,
                e.pearson_r
            );
        }
        outln!(
            "rls {rls_ms:.0} ms, ridge {ridge_ms:.0} ms; total {:.1} s",
            timings.total_s
        );
    }
    Ok(())
}

/// The leak rate and direct inputs training chose, and what each candidate scored.
fn print_choice(c: &Choice) {
    for (i, x) in c.candidates.iter().enumerate() {
        outln!(
            "{} leak {:<4} direct inputs {:<3}  validation nmse {:.5}",
            if i == c.chosen { "chosen" } else { "      " },
            x.leak_rate,
            if x.direct_inputs { "on" } else { "off" },
            x.nmse
        );
    }
    if let Some(fir) = c.fir_nmse {
        outln!("baseline fir                    validation nmse {fir:.5}");
    }
    outln!(
        "(on {} validation rows of the training log; --method as-given trains Table 1's network)\n",
        c.rows
    );
}

fn print_table(results: &[EvalEntry]) {
    outln!(
        "{:<48} {:>8} {:>10} {:>10} {:>8}",
        "data",
        "samples",
        "mse",
        "nmse",
        "R"
    );
    for r in results {
        outln!(
            "{:<48} {:>8} {:>10.5} {:>10.5} {:>8.4}",
            r.name,
            r.samples,
            r.mse,
            r.nmse,
            r.pearson_r
        );
        for t in &r.targets {
            outln!(
                "  {:<46} {:>8} {:>10.5} {:>10.5} {:>8.4}   rmse {:.4}",
                t.name,
                "",
                t.mse,
                t.nmse,
                t.pearson_r,
                t.rmse
            );
        }
        let b = &r.baselines;
        for (name, score) in [
            ("fir", &b.fir),
            ("linear", &b.linear),
            ("static_knee", &b.static_knee),
        ] {
            if let Some(s) = score {
                let label = if s.lags > 1 {
                    format!("baseline {name} ({} samples)", s.lags)
                } else {
                    format!("baseline {name}")
                };
                outln!(
                    "  {:<46} {:>8} {:>10.5} {:>10.5} {:>8.4}",
                    label,
                    "",
                    s.mse,
                    s.nmse,
                    s.pearson_r
                );
            }
        }
    }
}

fn median_ms(runs: usize, mut f: impl FnMut() -> Result<()>) -> Result<f64> {
    let mut v = Vec::with_capacity(runs);
    for _ in 0..runs {
        let t0 = Instant::now();
        f()?;
        v.push(t0.elapsed().as_secs_f64() * 1e3);
    }
    v.sort_by(f64::total_cmp);
    Ok(v[v.len() / 2])
}

fn bench(units: usize, steps: usize, json: bool) -> Result<()> {
    let mut case = BenchCase::new(units, steps)?;
    let runs = if units * units * steps > 4_000_000_000 {
        3
    } else {
        5
    };
    let harvest_ms = median_ms(runs, || case.harvest())?;
    let case = &case;
    let ridge_ms = median_ms(runs, || case.fit(ReadoutKind::Ridge))?;
    // The same fit with its two halves on two threads (the split is fixed, so the bits
    // are those of the one-thread fit; see `Ridge::partial_fit`).
    let ridge_two_ms = median_ms(runs, || case.ridge_map_two_threads().map(|_| ()))?;
    let rls_ms = median_ms(runs, || case.fit(ReadoutKind::Rls))?;
    // The β lesson: one decomposition, then each β from it (baseline: the fresh fit above).
    let beta_path_ms = median_ms(runs, || case.beta_path().map(|_| ()))?;
    let path = case.beta_path()?;
    let beta_ms = median_ms(runs, || BenchCase::beta_point(&path, 1e-3).map(|_| ()))?;
    let out = serde_json::json!({
        "units": units, "steps": steps,
        "harvest_ms": harvest_ms, "ridge_ms": ridge_ms, "rls_ms": rls_ms,
        "beta_ms": beta_ms, "beta_path_ms": beta_path_ms,
    });
    if json {
        outln!("{out}");
    } else {
        // ReservoirPy 0.4.2 on this machine (FACTS.md), N = 100, 25 000 steps.
        outln!("N = {units}, T = {steps} (median of {runs})");
        outln!("harvest {harvest_ms:9.2} ms   (ReservoirPy, N=100/25k: 320 ms)");
        outln!("ridge   {ridge_ms:9.2} ms   (ReservoirPy, N=100/25k: 15 ms)");
        outln!("ridge   {ridge_two_ms:9.2} ms   on two threads");
        outln!("rls     {rls_ms:9.2} ms   (ReservoirPy, N=100/25k: 1100 ms)");
        outln!(
            "beta    {beta_ms:9.3} ms   per β from the kept decomposition ({beta_path_ms:.2} ms once); a fresh ridge fit / one β = {:.0}×",
            ridge_ms / beta_ms
        );
        outln!("{out}");
    }
    Ok(())
}

/// Searches `grid` on the training part `0 .. split` of `train` (its last 20 % validates),
/// every trial on a core of its own (rayon).
/// The grid searched on the training part's validation rows, and the FIR baseline's NMSE
/// on the same rows (what a cell must beat to be worth a reservoir).
fn search(
    train: &[Dataset],
    split: f64,
    config: &TrainConfig,
    grid: &Grid,
) -> Result<(Tuned, f64)> {
    use echoleg::experiments::choice::ValidationSplit;
    use echoleg::experiments::pipeline::{TrainPart, split_point};
    use rayon::prelude::*;
    let parts = train
        .iter()
        .map(|data| {
            Ok(TrainPart {
                data,
                train_end: split_point(data.len(), split)?,
                faults: &[],
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let validation = ValidationSplit::new(&parts, config.reservoir.washout)?;
    let scores = grid
        .trials(config.reservoir.seed)
        .par_iter()
        .map(|t| {
            Ok(TrialScore {
                trial: *t,
                validation_nmse: t.score(&validation, config)?,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok((Tuned::from_scores(scores)?, validation.fir_nmse(config)?))
}

/// Mean NMSE over the test logs' rows (and the held-out tail) of `config` trained as given,
/// and the FIR baseline's on the same rows.
fn test_nmse(
    train: &[Dataset],
    split: f64,
    tests: &[Dataset],
    config: &TrainConfig,
) -> Result<Vec<(String, f64, Option<f64>)>> {
    let (results, _, _) = evaluate_runs(train, split, tests, config, Method::AsGiven)?;
    Ok(results
        .into_iter()
        .map(|r| {
            let fir = r.baselines.fir.as_ref().map(|b| b.nmse);
            (r.name, r.nmse, fir)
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
        .map(|((name, a, fir), (_, b, _))| serde_json::json!({ "name": name, "table1_nmse": a, "tuned_nmse": b, "fir_nmse": fir }))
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
    for ((name, a, fir), (_, b, _)) in table1.iter().zip(&best) {
        let fir = fir.map_or("—".to_string(), |v| format!("{v:.4}"));
        outln!(
            "{name}: NMSE {a:.4} with Table 1, {b:.4} with the best (both RLS, as given), {fir} for the FIR baseline"
        );
    }
    Ok(())
}

/// The rate asked for, else the model's own, else the paper's. A rate other than the one
/// the model was trained at is said: its leak rate, washout and filters count samples.
fn model_rate(asked: Option<f64>, sensor: &echoleg::experiments::SoftSensor) -> f64 {
    let rate = asked
        .or(sensor.sample_rate)
        .unwrap_or(echoleg::paper::SAMPLE_RATE);
    if let Some(trained) = sensor.sample_rate
        && (rate - trained).abs() > 0.01 * trained
    {
        eprintln!(
            "echoleg: note: the model was trained at {trained} Hz and runs at {rate} Hz: its leak rate, washout and filters count samples, so its time scales change by {:.2}×",
            trained / rate
        );
    }
    rate
}

/// `ORDER:HZ` as an input low-pass at `rate` Hz.
fn input_filter(spec: &str, rate: f64) -> Result<echoleg::data::filter::InputFilter> {
    let bad = || {
        Error::param(
            "--input-lowpass",
            spec,
            "must be ORDER:HZ, a filter order and a cutoff in Hz (5:1.5 is the paper's real robot)",
        )
    };
    let (order, hz) = spec.split_once(':').ok_or_else(bad)?;
    let filter = echoleg::data::filter::InputFilter {
        order: order.trim().parse().map_err(|_| bad())?,
        cutoff_hz: hz.trim().parse().map_err(|_| bad())?,
        sample_rate_hz: rate,
    };
    filter.check()?;
    Ok(filter)
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Evaluate {
            logs,
            readout,
            units,
            seed,
            ridge,
            method,
            input_lowpass,
            tune,
            grid,
            json,
            save_model,
        } => {
            let split = logs.split;
            let input_filter = input_lowpass
                .map(|spec| input_filter(&spec, logs.rate))
                .transpose()?;
            let (train_set, tests) = logs.read()?;
            let config = TrainConfig {
                reservoir: ReservoirParams {
                    units,
                    seed,
                    ..Default::default()
                },
                readout: match (readout, ridge) {
                    (ReadoutArg::Ridge, beta) => {
                        ReadoutParams::ridge(beta.unwrap_or(echoleg::esn::params::DEFAULT_BETA))
                    }
                    (ReadoutArg::Rls, None) => ReadoutParams::of(ReadoutKind::Rls),
                    (ReadoutArg::Rls, Some(beta)) => {
                        return Err(echoleg::Error::param(
                            "--ridge",
                            beta,
                            "is the ridge readout's β, and the readout is RLS (add --readout ridge)",
                        ));
                    }
                },
                input_filter,
                ..Default::default()
            };
            let (tuned, config, method) = if tune {
                let (t, _) = search(&train_set, split, &config, &Grid::parse(&grid)?)?;
                let c = t.apply(&config);
                (Some(t.best), c, Method::AsGiven)
            } else {
                (None, config, method.into())
            };
            let (results, choice, mut sensor) =
                evaluate_runs(&train_set, split, &tests, &config, method)?;
            sensor.sample_rate = Some(logs.rate);
            if let Some(path) = &save_model {
                let mapping = ColumnMapping::from_lists(&logs.inputs, &logs.targets, None);
                write_file(path, &echoleg::experiments::model::save(&sensor, &mapping)?)?;
                eprintln!("wrote the model to {}", path.display());
            }
            let warnings: Vec<&String> = results.iter().flat_map(|r| &r.warnings).collect();
            if json {
                outln!(
                    "{}",
                    serde_json::json!({ "results": results, "warnings": warnings, "choice": choice, "tuned": tuned })
                );
            } else {
                if let Some(t) = &tuned {
                    outln!(
                        "tuned on the training part: spectral_radius {} leak_rate {} units {} seed {}",
                        t.spectral_radius,
                        t.leak_rate,
                        t.units,
                        t.seed
                    );
                }
                if let Some(c) = &choice {
                    print_choice(c);
                }
                print_table(&results);
            }
            for w in &warnings {
                eprintln!("echoleg: warning: {w}");
            }
            Ok(())
        }
        Command::Tune {
            logs,
            grid,
            seed,
            json,
        } => tune(&logs, &grid, seed, json),
        Command::Predict {
            model,
            data,
            out,
            rate,
        } => {
            let sensor = read_model(&model)?;
            let rate = model_rate(rate, &sensor);
            let table = read_log_file(&data, rate)?;
            let csv = echoleg::deploy::predict(&sensor, &table, rate)?.to_csv();
            match out {
                Some(path) => {
                    write_file(&path, &csv)?;
                    eprintln!("wrote {} rows to {}", table.rows(), path.display());
                }
                None => {
                    use std::io::Write;
                    // A closed stdout (`| head`) ends the program quietly.
                    let _ = std::io::stdout().lock().write_all(csv.as_bytes());
                }
            }
            Ok(())
        }
        Command::ExportC { model, out, rate } => {
            let sensor = read_model(&model)?;
            let name = model
                .file_name()
                .map_or_else(|| "a model".into(), |n| n.to_string_lossy().into_owned());
            let export = echoleg::deploy::c::export(&sensor, &name, model_rate(rate, &sensor))?;
            std::fs::create_dir_all(&out).map_err(|e| io_error(&out, "made", e))?;
            for f in export.files() {
                write_file(&out.join(f.name), &f.text)?;
            }
            eprintln!(
                "wrote echoleg_model.h, echoleg_model.c and echoleg_demo.c to {}: {}",
                out.display(),
                export.cost.summary()
            );
            Ok(())
        }
        Command::Bench { units, steps, json } => bench(units, steps, json),
        Command::Reproduce {
            seeds,
            first_seed,
            data,
            json,
            out,
        } => reproduce(seeds, first_seed, data, json, out),
        Command::Simulate {
            terrain,
            seconds,
            seed,
            out,
            torque_noise,
            substeps,
            trunk_mass,
            leg_scale,
            gait_hz,
            gain_scale,
        } => {
            let d = echoleg::sim::RobotVariant::default();
            let variant = echoleg::sim::RobotVariant {
                trunk_mass: trunk_mass.unwrap_or(d.trunk_mass),
                leg_scale: leg_scale.unwrap_or(d.leg_scale),
                gait_hz: gait_hz.unwrap_or(d.gait_hz),
                gain_scale: gain_scale.unwrap_or(d.gain_scale),
            };
            let slope = match terrain.as_str() {
                "flat" => 0.0,
                "uphill" => 5.0,
                "downhill" => -5.0,
                other => other.parse::<f64>().map_err(|_| {
                    Error::param(
                        "terrain",
                        other,
                        "must be flat, uphill, downhill or a slope in degrees",
                    )
                })?,
            };
            let params = variant.apply(SimParams {
                slope_deg: slope,
                seed,
                torque_noise,
                substeps,
                ..Default::default()
            })?;
            let mut sim = Simulator::new(params)?;
            let samples = sim.run(seconds)?;
            let text = echoleg::sim::to_csv(&samples, echoleg::sim::terrain_label(slope));
            write_file(&out, &text)?;
            eprintln!(
                "wrote {} samples ({seconds} s, slope {slope}°) to {}",
                samples.len(),
                out.display()
            );
            Ok(())
        }
    }
}

/// Parses the arguments, runs the subcommand, and reports an error on stderr.
pub fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("echoleg: {e}");
            ExitCode::FAILURE
        }
    }
}

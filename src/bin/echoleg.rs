//! The `echoleg` command line: evaluate, bench (simulate and reproduce come with their issues).

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::{Parser, Subcommand, ValueEnum};

use echoleg::data::log::{ColumnMapping, Dataset, Table};
use echoleg::esn::{ReadoutKind, ReadoutParams, Reservoir, ReservoirParams};
use echoleg::experiments::{EvalEntry, TrainConfig, evaluate};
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

#[derive(Subcommand)]
enum Command {
    /// Train on the first part of a log, score its tail and any test logs.
    Evaluate {
        /// Training log (CSV).
        #[arg(long)]
        train: PathBuf,
        /// Fraction of the training log used for training.
        #[arg(long, default_value_t = 0.8)]
        split: f64,
        /// Test logs, each run from a zero state.
        #[arg(long)]
        test: Vec<PathBuf>,
        /// Input columns: names or globs, comma-separated.
        #[arg(long)]
        inputs: String,
        /// Target columns: names or globs, comma-separated.
        #[arg(long)]
        targets: String,
        /// Readout learning rule.
        #[arg(long, value_enum, default_value_t = ReadoutArg::Rls)]
        readout: ReadoutArg,
        /// Reservoir units.
        #[arg(long, default_value_t = 100)]
        units: usize,
        /// Reservoir seed.
        #[arg(long, default_value_t = 42)]
        seed: u64,
        /// Ridge β (ridge readout only).
        #[arg(long, default_value_t = 1e-6)]
        ridge: f64,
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

fn read_dataset(path: &PathBuf, mapping: &ColumnMapping) -> Result<Dataset> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| Error::File {
        file: name.clone(),
        message: format!("cannot be read: {e}"),
    })?;
    Table::parse(&name, &bytes)?.dataset(mapping)
}

fn print_table(results: &[EvalEntry]) {
    println!(
        "{:<48} {:>8} {:>10} {:>10} {:>8}",
        "data", "samples", "mse", "nmse", "R"
    );
    for r in results {
        println!(
            "{:<48} {:>8} {:>10.5} {:>10.5} {:>8.4}",
            r.name, r.samples, r.mse, r.nmse, r.pearson_r
        );
        for t in &r.targets {
            println!(
                "  {:<46} {:>8} {:>10.5} {:>10.5} {:>8.4}   rmse {:.4}",
                t.name, "", t.mse, t.nmse, t.pearson_r, t.rmse
            );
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
    let data = echoleg::experiments::bench::synthetic(steps);
    let p = ReservoirParams {
        units,
        ..Default::default()
    };
    let mut r = Reservoir::new(&p, 8)?;
    let runs = if units * units * steps > 4_000_000_000 {
        3
    } else {
        5
    };
    let mut states = Vec::new();
    let harvest_ms = median_ms(runs, || {
        r.reset();
        states = r.harvest(&data.inputs)?;
        Ok(())
    })?;
    let fit = |kind| {
        let rp = ReadoutParams {
            kind,
            ..Default::default()
        };
        let states = &states;
        let targets = &data.targets;
        move || echoleg::esn::Readout::fit(&rp, states, targets, 4).map(|_| ())
    };
    let ridge_ms = median_ms(runs, fit(ReadoutKind::Ridge))?;
    let rls_ms = median_ms(runs, fit(ReadoutKind::Rls))?;
    let out = serde_json::json!({
        "units": units, "steps": steps,
        "harvest_ms": harvest_ms, "ridge_ms": ridge_ms, "rls_ms": rls_ms,
    });
    if json {
        println!("{out}");
    } else {
        // ReservoirPy 0.4.2 on this machine (FACTS.md), N = 100, 25 000 steps.
        println!("N = {units}, T = {steps} (median of {runs})");
        println!("harvest {harvest_ms:9.2} ms   (ReservoirPy, N=100/25k: 320 ms)");
        println!("ridge   {ridge_ms:9.2} ms   (ReservoirPy, N=100/25k: 15 ms)");
        println!("rls     {rls_ms:9.2} ms   (ReservoirPy, N=100/25k: 1100 ms)");
        println!("{out}");
    }
    Ok(())
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Evaluate {
            train,
            split,
            test,
            inputs,
            targets,
            readout,
            units,
            seed,
            ridge,
            json,
        } => {
            let mapping = ColumnMapping::from_lists(&inputs, &targets, None);
            let train_set = read_dataset(&train, &mapping)?;
            let tests = test
                .iter()
                .map(|p| read_dataset(p, &mapping))
                .collect::<Result<Vec<_>>>()?;
            let config = TrainConfig {
                reservoir: ReservoirParams {
                    units,
                    seed,
                    ..Default::default()
                },
                readout: ReadoutParams {
                    kind: match readout {
                        ReadoutArg::Ridge => ReadoutKind::Ridge,
                        ReadoutArg::Rls => ReadoutKind::Rls,
                    },
                    ridge,
                    ..Default::default()
                },
                ..Default::default()
            };
            let results = evaluate(&train_set, split, &tests, &config)?;
            if json {
                println!("{}", serde_json::json!({ "results": results }));
            } else {
                print_table(&results);
            }
            Ok(())
        }
        Command::Bench { units, steps, json } => bench(units, steps, json),
        Command::Simulate {
            terrain,
            seconds,
            seed,
            out,
            torque_noise,
        } => {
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
            let params = SimParams {
                slope_deg: slope,
                seed,
                torque_noise,
                ..Default::default()
            };
            let mut sim = Simulator::new(params)?;
            let samples = sim.run(seconds)?;
            let text = echoleg::sim::to_csv(&samples, echoleg::sim::terrain_label(slope));
            std::fs::write(&out, text).map_err(|e| Error::File {
                file: out.display().to_string(),
                message: format!("cannot be written: {e}"),
            })?;
            eprintln!(
                "wrote {} samples ({seconds} s, slope {slope}°) to {}",
                samples.len(),
                out.display()
            );
            Ok(())
        }
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("echoleg: {e}");
            ExitCode::FAILURE
        }
    }
}

//! The command line: its arguments, one module a subcommand, and the entry point. Each
//! subcommand turns its arguments into the core's types and calls the core; what the page
//! or the tests would need lives in the library.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::{bench, evaluate, export_c, predict, reproduce, simulate, tune};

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

#[derive(Subcommand)]
enum Command {
    /// Train on the first part of a log, score its tail and any test logs.
    Evaluate(evaluate::Args),
    /// Apply a model file to a log, one sample at a time as on the robot, and write CSV
    /// `t,<target 1>,…` (original units; then the terrain output, raw and low-passed).
    Predict(predict::Args),
    /// Write a model file as C99 for a robot's controller: echoleg_model.h, echoleg_model.c
    /// and echoleg_demo.c (`cc -std=c99 -O2 DIR/*.c -lm` builds the demo).
    ExportC(export_c::Args),
    /// Search spectral radius × leak rate × units (several reservoir seeds each) on a
    /// validation split of the training part, every core at once; the test logs choose
    /// nothing and are scored with Table 1's network and the best one.
    Tune(tune::Args),
    /// Simulate the quadruped trotting and write a canonical gait log.
    Simulate(simulate::Args),
    /// Reproduce the paper's experiments on the default simulated dataset.
    Reproduce(reproduce::Args),
    /// Time harvest, ridge and RLS on synthetic data (8 inputs, 4 outputs).
    Bench(bench::Args),
}

/// Parses the arguments, runs the subcommand, and reports an error on stderr.
pub fn main() -> ExitCode {
    let result = match Cli::parse().command {
        Command::Evaluate(a) => evaluate::run(a),
        Command::Predict(a) => predict::run(a),
        Command::ExportC(a) => export_c::run(a),
        Command::Tune(a) => tune::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Reproduce(a) => reproduce::run(a),
        Command::Bench(a) => bench::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("echoleg: {e}");
            ExitCode::FAILURE
        }
    }
}

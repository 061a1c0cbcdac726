//! `echoleg predict`: Apply a model file to a log, one sample at a time as on the robot.

use std::path::PathBuf;

use echoleg::Result;

use crate::io::{model_rate, read_log_file, read_model, write_file};

/// Apply a model file to a log, one sample at a time as on the robot, and write CSV
/// `t,<target 1>,…` (original units; then the terrain output, raw and low-passed).
#[derive(clap::Args)]
pub struct Args {
    /// Model file (`evaluate --save-model`, or the page's export).
    #[arg(long)]
    pub model: PathBuf,
    /// Log with the model's input columns (CSV, .csv.gz, or a ROS 2 bag in MCAP).
    #[arg(long)]
    pub data: PathBuf,
    /// Output CSV (stdout when absent).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The rate to run the model at, Hz: the model's own (its training logs') when
    /// absent, else 20. A bag is resampled to it on reading, and so is a CSV whose time
    /// column says it is faster (up to 50 times).
    #[arg(long)]
    pub rate: Option<f64>,
}

/// Writes the model's outputs over the log as CSV.
pub fn run(args: Args) -> Result<()> {
    let Args {
        model,
        data,
        out,
        rate,
    } = args;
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

//! `echoleg export-c`: Write a model file as C99 for a robot's controller.

use std::path::PathBuf;

use echoleg::Result;

use crate::io::{io_error, model_rate, read_model, write_file};

/// Write a model file as C99 for a robot's controller: echoleg_model.h, echoleg_model.c
/// and echoleg_demo.c (`cc -std=c99 -O2 DIR/*.c -lm` builds the demo).
#[derive(clap::Args)]
pub struct Args {
    /// Model file.
    #[arg(long)]
    pub model: PathBuf,
    /// Folder to write the three files in (made if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// The rate the controller calls echoleg_step at, in Hz (the model's own when
    /// absent, else 20).
    #[arg(long)]
    pub rate: Option<f64>,
    /// The controller's loop rate in Hz, a whole multiple of the model's: the export's
    /// echoleg_loop_step averages each input over the loop's calls in one model step and
    /// holds the outputs between (the demo reads a log at this rate).
    #[arg(long)]
    pub loop_rate: Option<f64>,
    /// Every table, sum and filter in float: no double in the model's code (for an FPU
    /// without double, such as a Cortex-M4F's).
    #[arg(long)]
    pub float_only: bool,
}

/// Writes the three C files and says what the model costs on the robot.
pub fn run(args: Args) -> Result<()> {
    let Args {
        model,
        out,
        rate,
        loop_rate,
        float_only,
    } = args;
    let sensor = read_model(&model)?;
    let name = model
        .file_name()
        .map_or_else(|| "a model".into(), |n| n.to_string_lossy().into_owned());
    let options = echoleg::deploy::c::COptions {
        sample_rate: model_rate(rate, &sensor),
        loop_rate,
        float_only,
    };
    let export = echoleg::deploy::c::export_with(&sensor, &name, &options)?;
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

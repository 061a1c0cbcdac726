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
}

/// Writes the three C files and says what the model costs on the robot.
pub fn run(args: Args) -> Result<()> {
    let Args { model, out, rate } = args;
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

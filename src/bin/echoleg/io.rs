//! What every subcommand reads and writes: files within the core's limits, logs with
//! their notes on stderr, model files, and stdout that ends quietly when closed.

use std::io::Read;
use std::path::Path;

use echoleg::data::mapping::{ColumnMapping, Dataset};
use echoleg::data::read::read_table;
use echoleg::data::table::{Table, check_size};
use echoleg::limits::LOG_BYTES;
use echoleg::{Error, Result};

/// `println!` that ends the program quietly when stdout is closed (`echoleg … | head`),
/// where `println!` would panic.
#[macro_export]
macro_rules! outln {
    ($($t:tt)*) => { $crate::io::out(format_args!($($t)*)) };
}

/// What `outln!` calls: writes a line to stdout, and ends the program on a closed pipe.
pub fn out(args: std::fmt::Arguments) {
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
pub fn io_error(path: &Path, verb: &str, e: std::io::Error) -> Error {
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
pub fn read_model(path: &Path) -> Result<echoleg::sensor::SoftSensor> {
    let bytes = read_limited(
        path,
        echoleg::limits::MODEL_BYTES,
        echoleg::sensor::model::check_size,
    )?;
    let name = path.display().to_string();
    let text = std::str::from_utf8(&bytes).map_err(|e| Error::Model {
        file: name.clone(),
        message: format!("is not UTF-8 text ({e})"),
    })?;
    Ok(echoleg::sensor::model::load(&name, text)?.0)
}

pub fn write_file(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).map_err(|e| io_error(path, "written", e))
}

/// A log's runs ([`Table::runs`]) as datasets: one, unless it holds several.
pub fn read_datasets(path: &Path, mapping: &ColumnMapping, rate: f64) -> Result<Vec<Dataset>> {
    let runs = read_log_file(path, rate)?.split_runs();
    if runs.len() > 1 {
        eprintln!(
            "echoleg: note: {}: {} runs (a run column, or a time that jumps back): each starts from a zero state with its own warm-up (`--warm-up`)",
            path.display(),
            runs.len()
        );
    }
    runs.iter().map(|t| t.dataset(mapping)).collect()
}

/// A log's table (a bag resampled at `rate` Hz), with what the reader skipped or did
/// said on stderr.
pub fn read_log_file(path: &Path, rate: f64) -> Result<Table> {
    let name = path.display().to_string();
    let table = read_table(&name, &read_file(path)?, rate)?;
    for note in table.notes() {
        eprintln!("echoleg: note: {name}: {note}");
    }
    Ok(table)
}

/// Reads `dir/{name}.csv`, or `dir/{name}.csv.gz` decompressed.
pub fn read_log(dir: &Path, name: &str) -> Result<Table> {
    let plain = dir.join(format!("{name}.csv"));
    let gz = dir.join(format!("{name}.csv.gz"));
    let path = if plain.exists() { plain } else { gz };
    read_table(
        &path.display().to_string(),
        &read_file(&path)?,
        echoleg::paper::SAMPLE_RATE,
    )
}

/// The rate asked for, else the model's own, else the paper's. A rate other than the one
/// the model was trained at is said: its leak rate, washout and filters count samples.
pub fn model_rate(asked: Option<f64>, sensor: &echoleg::sensor::SoftSensor) -> f64 {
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

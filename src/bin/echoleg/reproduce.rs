//! `echoleg reproduce`: Reproduce the paper's experiments on the default simulated dataset.

use std::path::PathBuf;
use std::time::Instant;

use echoleg::data::mapping::ColumnMapping;
use echoleg::esn::ReadoutKind;
use echoleg::sensor::TrainConfig;
use echoleg::{Error, Result};

use crate::io::{read_log, write_file};
use crate::outln;

/// Reproduce the paper's experiments on the default simulated dataset.
#[derive(clap::Args)]
pub struct Args {
    /// Reservoir seeds (each number is mean ± sd over them).
    #[arg(long, default_value_t = 10)]
    pub seeds: usize,
    /// First seed.
    #[arg(long, default_value_t = 1)]
    pub first_seed: u64,
    /// Folder with flat, uphill and downhill logs (`.csv` or `.csv.gz`).
    #[arg(long, default_value = "www/data")]
    pub data: PathBuf,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
    /// Write the Markdown report (and its SVG figures beside it).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs the experiments and prints (or writes) the report.
pub fn run(args: Args) -> Result<()> {
    let Args {
        seeds,
        first_seed,
        data,
        json,
        out,
    } = args;
    report(seeds, first_seed, data, json, out)
}

fn report(
    seeds: usize,
    first_seed: u64,
    data: PathBuf,
    json: bool,
    out: Option<PathBuf>,
) -> Result<()> {
    use echoleg::reproduction::{report, reproduce};
    let t0 = Instant::now();
    let [flat, up, down] = ["flat", "uphill", "downhill"].map(|n| read_log(&data, n));
    let (flat, up, down) = (flat?, up?, down?);
    let report = reproduce::reproduce(&flat, &up, &down, seeds, first_seed, &mut |k, n| {
        eprintln!("seed {k}/{n} done ({:.1} s)", t0.elapsed().as_secs_f64())
    })?;
    // (f) training time: one RLS and one ridge training on the flat training rows.
    let m = ColumnMapping::from_lists("*_hip2_tau,*_knee_tau", "*_grf", None);
    let flat_ds = flat.dataset(&m)?;
    let end = echoleg::sensor::pipeline::split_point(flat_ds.len(), echoleg::paper::TRAIN_SPLIT)?;
    let time_kind = |kind| -> Result<f64> {
        let mut c = TrainConfig::default();
        c.reservoir.seed = first_seed;
        c.readout.rule = echoleg::esn::Rule::of(kind);
        let t = Instant::now();
        echoleg::sensor::SoftSensor::train(&flat_ds, end, &c, &[])?;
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

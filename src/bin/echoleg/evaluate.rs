//! `echoleg evaluate`: Train on the first part of a log, score its tail and any test logs.

use std::path::PathBuf;

use echoleg::data::faults::{FaultKind, TrainingFaults};
use echoleg::data::mapping::ColumnMapping;
use echoleg::esn::{ReadoutKind, ReadoutParams, ReservoirParams};
use echoleg::sensor::evaluate::Protocol;
use echoleg::sensor::physics::LegGeometry;
use echoleg::sensor::tune::Grid;
use echoleg::sensor::{Choice, EvalEntry, Evaluated, Logs, Method, TrainConfig, evaluate_logs};
use echoleg::{Error, Result};

use crate::args::{Logs as LogArgs, MethodArg, ReadoutArg, WarmUpArg};
use crate::io::write_file;
use crate::outln;
use crate::tune::search;

/// Train on the first part of a log, score its tail and any test logs.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub logs: LogArgs,
    /// Validation log, repeatable: with `--method validated` it chooses the leak rate and
    /// direct inputs in place of the training logs' last 20 %; never learned or scored.
    #[arg(long)]
    pub validate: Vec<PathBuf>,
    /// Readout learning rule.
    #[arg(long, value_enum, default_value_t = ReadoutArg::Rls)]
    pub readout: ReadoutArg,
    /// Reservoir units.
    #[arg(long, default_value_t = 100)]
    pub units: usize,
    /// Reservoir seed.
    #[arg(long, default_value_t = 42)]
    pub seed: u64,
    /// Samples at the start of each log (and run) neither learned nor scored while the
    /// state forgets its zero start (Table 1: 100 = 5 s at 20 Hz).
    #[arg(long, default_value_t = echoleg::esn::ReservoirParams::default().washout)]
    pub washout: usize,
    /// What a run's first samples are for: `auto` drops the washout of a run at least four
    /// washouts long and replays the opening gait cycle of a shorter one.
    #[arg(long, value_enum, default_value_t = WarmUpArg::Auto)]
    pub warm_up: WarmUpArg,
    /// Train with the paper's fault schedule (Hip2 + Knee of one leg at a time, 100 of
    /// every 500 samples, legs in turn), the faulty channels reading this kind: zero,
    /// minimum, frozen, noisy or missing. Recorded in the model file.
    #[arg(long, value_name = "KIND", value_parser = fault_kind)]
    pub train_faults: Option<FaultKind>,
    /// Ridge β (ridge readout only; default 1e-6).
    #[arg(long)]
    pub ridge: Option<f64>,
    /// How the leak rate and direct inputs are set.
    #[arg(long, value_enum, default_value_t = MethodArg::Validated)]
    pub method: MethodArg,
    /// Low-pass every input before it is scaled: a causal Butterworth of this order and
    /// cutoff (`5:1.5` is the paper's real robot, §3.2), at the logs' `--rate`. Kept in
    /// the model file, so predict, the page and the exported C filter alike.
    #[arg(long, value_name = "ORDER:HZ")]
    pub input_lowpass: Option<String>,
    /// Search the grid (`echoleg tune`) on the training part first and train the best
    /// reservoir; the grid then sets the leak rate, so `--method` is as-given.
    #[arg(long)]
    pub tune: bool,
    /// The grid `--tune` searches.
    #[arg(long, default_value = Grid::DEFAULT_SPEC)]
    pub grid: String,
    /// The legs' thigh and shank lengths in m that the physics baseline reads the joints
    /// with (hip to knee, knee to the foot's contact); without it they are fitted on the
    /// training rows by least squares, and the output says which.
    #[arg(long, value_name = "THIGH,SHANK")]
    pub leg_lengths: Option<String>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Write the trained model file (the page's format) here.
    #[arg(long)]
    pub save_model: Option<PathBuf>,
}

/// The configuration the arguments ask for: Table 1 with their units, seed, readout and
/// input low-pass; a parameter of the other readout rule is refused.
impl TryFrom<&Args> for TrainConfig {
    type Error = Error;

    fn try_from(args: &Args) -> Result<Self> {
        let readout = match (args.readout, args.ridge) {
            (ReadoutArg::Ridge, beta) => {
                ReadoutParams::ridge(beta.unwrap_or(echoleg::esn::params::DEFAULT_BETA))
            }
            (ReadoutArg::Rls, None) => ReadoutParams::of(ReadoutKind::Rls),
            (ReadoutArg::Rls, Some(beta)) => {
                return Err(Error::param(
                    "--ridge",
                    beta,
                    "is the ridge readout's β, and the readout is RLS (add --readout ridge)",
                ));
            }
        };
        let input_filter = (args.input_lowpass.as_deref())
            .map(|spec| input_filter(spec, args.logs.rate))
            .transpose()?;
        Ok(TrainConfig {
            reservoir: ReservoirParams {
                units: args.units,
                seed: args.seed,
                washout: args.washout,
                ..Default::default()
            },
            readout,
            input_filter,
            warm_up: args.warm_up.into(),
            leg_lengths: args.leg_lengths.as_deref().map(leg_lengths).transpose()?,
            ..Default::default()
        })
    }
}

/// `THIGH,SHANK` in m, checked.
fn leg_lengths(spec: &str) -> Result<LegGeometry> {
    let bad = || {
        Error::param(
            "--leg-lengths",
            spec,
            "must be two lengths in m, THIGH,SHANK (for example 0.09,0.1)",
        )
    };
    let (thigh, shank) = spec.split_once(',').ok_or_else(bad)?;
    let parse = |v: &str| v.trim().parse::<f64>().map_err(|_| bad());
    let g = LegGeometry {
        thigh: parse(thigh)?,
        shank: parse(shank)?,
    };
    g.check()
        .map_err(|e| Error::param("--leg-lengths", spec, e.to_string()))?;
    Ok(g)
}

/// A fault kind by its name (`zero`, `minimum`, …).
fn fault_kind(name: &str) -> std::result::Result<FaultKind, String> {
    FaultKind::ALL
        .into_iter()
        .find(|k| k.name() == name)
        .ok_or_else(|| {
            let names: Vec<&str> = FaultKind::ALL.iter().map(|k| k.name()).collect();
            format!("'{name}' is not a fault kind: one of {}", names.join(", "))
        })
}

/// Trains, scores and prints (or writes) what `args` ask for.
pub fn run(args: Args) -> Result<()> {
    let config = TrainConfig::try_from(&args)?;
    let Args {
        logs,
        validate,
        method,
        tune,
        grid,
        json,
        save_model,
        train_faults,
        ..
    } = args;
    let training_faults = match train_faults {
        Some(kind) => TrainingFaults::Paper {
            kind,
            period: echoleg::paper::FAULT_PERIOD,
            length: echoleg::paper::FAULT_LENGTH,
        },
        None => TrainingFaults::None,
    };
    if !validate.is_empty() && (tune || matches!(method, MethodArg::AsGiven)) {
        return Err(Error::param(
            "--validate",
            validate[0].display(),
            "chooses the leak rate and direct inputs, which --method as-given and --tune do not: drop one",
        ));
    }
    let split = logs.split;
    let (train_set, validate, tests) = logs.read_with(&validate)?;
    let (tuned, config, method) = if tune {
        let (t, _) = search(&train_set, split, &config, &Grid::parse(&grid)?)?;
        let c = t.apply(&config);
        (Some(t.best), c, Method::AsGiven)
    } else {
        (None, config, method.into())
    };
    let sets = Logs {
        train: &train_set,
        validate: &validate,
        tests: &tests,
    };
    let Evaluated {
        results,
        pooled,
        choice,
        sensor,
    } = evaluate_logs(
        &sets,
        &config,
        &Protocol {
            split,
            method,
            training_faults,
            sample_rate: logs.rate,
        },
    )?;
    if let Some(path) = &save_model {
        let mapping =
            ColumnMapping::from_lists(&logs.inputs, &logs.targets, logs.terrain.as_deref());
        write_file(path, &echoleg::sensor::model::save(&sensor, &mapping)?)?;
        eprintln!("wrote the model to {}", path.display());
    }
    let warnings: Vec<&String> = results.iter().flat_map(|r| &r.warnings).collect();
    if json {
        outln!(
            "{}",
            serde_json::json!({ "results": results, "pooled": pooled, "warnings": warnings, "choice": choice, "tuned": tuned })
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
        // The test logs pooled, when there are several to pool.
        if let Some(p) = pooled.as_ref().filter(|_| tests.len() > 1) {
            print_table(std::slice::from_ref(p));
        }
    }
    for w in &warnings {
        eprintln!("echoleg: warning: {w}");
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
        "(on {} validation rows: {}; --method as-given trains Table 1's network)\n",
        c.rows,
        c.scheme.describe(c.folds)
    );
}

/// Each result's scores, per target, with its baselines on the same rows.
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
            "{:<48} {:>8} {:>10.5} {:>10.5} {:>8.4}{}",
            r.name,
            r.samples,
            r.mse,
            r.nmse,
            r.pearson_r,
            r.terrain
                .map(|t| format!(
                    "   terrain {:.1} % of {} windows",
                    100.0 * t.accuracy,
                    t.windows
                ))
                .unwrap_or_default()
        );
        for t in &r.targets {
            // Errors in the target's own units (newtons for a force), beside the normalised.
            outln!(
                "  {:<46} {:>8} {:>10.5} {:>10.5} {:>8.4}   rmse {:.4} p95 {:.4} peak {:.4}",
                t.name,
                "",
                t.mse,
                t.nmse,
                t.pearson_r,
                t.rmse,
                t.p95_abs_error,
                t.peak_abs_error
            );
        }
        let b = &r.baselines;
        for (name, score) in [
            ("fir", &b.fir),
            ("linear", &b.linear),
            ("static_knee", &b.static_knee),
            ("physics", &b.physics),
            ("physics_gated", &b.physics_gated),
        ] {
            if let Some(s) = score {
                let label = if s.lags > 1 {
                    format!("baseline {name} ({} samples)", s.lags)
                } else if let Some(st) = &s.statics {
                    format!(
                        "baseline {name} ({:.3}+{:.3} m, {})",
                        st.geometry.thigh,
                        st.geometry.shank,
                        if st.fitted { "fitted" } else { "given" }
                    )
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

//! `echoleg bench`: Time harvest, ridge and RLS on synthetic data.

use std::time::Instant;

use echoleg::Result;
use echoleg::esn::ReadoutKind;
use echoleg::esn::bench::BenchCase;

use crate::outln;

/// Time harvest, ridge and RLS on synthetic data (8 inputs, 4 outputs).
#[derive(clap::Args)]
pub struct Args {
    /// Reservoir units.
    #[arg(long, default_value_t = 100)]
    pub units: usize,
    /// Time steps.
    #[arg(long, default_value_t = 25_000)]
    pub steps: usize,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// Times each kernel and prints the medians.
pub fn run(args: Args) -> Result<()> {
    let Args { units, steps, json } = args;
    time(units, steps, json)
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

fn time(units: usize, steps: usize, json: bool) -> Result<()> {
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

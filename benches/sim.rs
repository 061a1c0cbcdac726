//! Criterion benchmark of the simulator: 5 s of walking (plus the 2 s of standing up)
//! with echoleg's default of 2 solver substeps, and as the baseline in the same process
//! rapier's default of 4. Prints the ratio and each one's real-time factor.
#![cfg_attr(target_arch = "wasm32", allow(unused))]

#[cfg(not(target_arch = "wasm32"))]
mod common;

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    use criterion::{BenchmarkId, Criterion};
    use echoleg::sim::{SimParams, Simulator};
    use std::hint::black_box;

    const SECONDS: f64 = 5.0;
    let mut c = Criterion::default().configure_from_args();
    let mut g = c.benchmark_group("simulate_5s");
    g.sample_size(10);
    for substeps in [2usize, 4] {
        g.bench_with_input(
            BenchmarkId::new("substeps", substeps),
            &substeps,
            |b, &substeps| {
                b.iter(|| {
                    let mut sim = Simulator::new(SimParams {
                        substeps,
                        ..Default::default()
                    })
                    .expect("sim");
                    black_box(sim.run(SECONDS).expect("run"))
                })
            },
        );
    }
    g.finish();
    c.final_summary();
    let mean = |n: usize| common::mean_ns("simulate_5s", "substeps", n);
    if let (Some(a), Some(b)) = (mean(2), mean(4)) {
        let simulated = SECONDS + SimParams::default().settle;
        println!(
            "\nsimulate {simulated} s: 2 substeps {:.0} ms ({:.1}× real time), 4 substeps (baseline, rapier's default) {:.0} ms ({:.1}×), ratio {:.2}",
            a / 1e6,
            simulated / (a / 1e9),
            b / 1e6,
            simulated / (b / 1e9),
            b / a
        );
    }
}

#[cfg(target_arch = "wasm32")]
fn main() {}

//! Criterion benchmarks: harvest, ridge and RLS at N = 100, 500, 1000. Each group also
//! times a naive baseline in the same process (nalgebra dense gemv for the harvest,
//! per-row rank-1 updates for ridge, the textbook full-matrix update for RLS) so the
//! printed ratio is measured, not quoted. Ridge on two threads has the one-thread fit as its
//! baseline.
#![cfg_attr(target_arch = "wasm32", allow(unused))]

#[cfg(not(target_arch = "wasm32"))]
mod common;

#[cfg(not(target_arch = "wasm32"))]
mod native {
    use criterion::{BenchmarkId, Criterion};
    use echoleg::esn::bench::{ridge_two_threads, synthetic};
    use echoleg::esn::{Readout, ReadoutKind, ReadoutParams, Reservoir, ReservoirParams};
    use nalgebra::{DMatrix, DVector};
    use std::hint::black_box;

    const STEPS: usize = 5_000;

    fn naive_harvest(
        w: &DMatrix<f64>,
        w_in: &DMatrix<f64>,
        bias: &DVector<f64>,
        inputs: &[f64],
        lr: f64,
    ) -> f64 {
        let n = w.nrows();
        let mut x = DVector::<f64>::zeros(n);
        let mut acc = 0.0;
        for u in inputs.chunks_exact(8) {
            let u = DVector::from_column_slice(u);
            let pre = w * &x + w_in * u + bias;
            x = pre.map(f64::tanh) * lr + x * (1.0 - lr);
            acc += x[0];
        }
        acc
    }

    pub fn benches(c: &mut Criterion) {
        let data = synthetic(STEPS);
        let mut g = c.benchmark_group("harvest_5000_steps");
        g.sample_size(10);
        for units in [100usize, 500, 1000] {
            let p = ReservoirParams {
                units,
                ..Default::default()
            };
            let mut r = Reservoir::new(&p, 8).expect("reservoir");
            g.bench_with_input(BenchmarkId::new("echoleg", units), &units, |b, _| {
                b.iter(|| {
                    r.reset();
                    black_box(r.harvest(&data.inputs).expect("harvest"))
                })
            });
            let w = DMatrix::from_row_slice(units, units, &r.w_dense());
            let w_in = DMatrix::from_row_slice(units, 8, r.w_in());
            let bias = DVector::from_column_slice(r.bias());
            g.bench_with_input(
                BenchmarkId::new("naive_nalgebra_gemv", units),
                &units,
                |b, _| b.iter(|| black_box(naive_harvest(&w, &w_in, &bias, &data.inputs, 0.3))),
            );
        }
        g.finish();
        let mut g = c.benchmark_group("readout_5000_steps");
        g.sample_size(10);
        for units in [100usize, 500, 1000] {
            let p = ReservoirParams {
                units,
                ..Default::default()
            };
            let mut r = Reservoir::new(&p, 8).expect("reservoir");
            let states = r.harvest(&data.inputs).expect("harvest");
            // The baselines work in f64 throughout, as a textbook implementation would.
            let states64: Vec<f64> = states.iter().map(|&v| f64::from(v)).collect();
            for kind in [ReadoutKind::Ridge, ReadoutKind::Rls] {
                if kind == ReadoutKind::Rls && units > 500 {
                    continue; // O(N²) per step: 1000 units × 5000 steps is minutes under criterion.
                }
                let rp = ReadoutParams::of(kind);
                g.bench_with_input(
                    BenchmarkId::new(format!("{kind:?}"), units),
                    &units,
                    |b, _| {
                        b.iter(|| {
                            black_box(Readout::fit(&rp, &states, &data.targets, 4).expect("fit"))
                        })
                    },
                );
            }
            // Ridge with its second half on a second thread; its baseline is the
            // one-thread fit above.
            g.bench_with_input(
                BenchmarkId::new("RidgeTwoThreads", units),
                &units,
                |b, _| {
                    b.iter(|| {
                        black_box(ridge_two_threads(&states, &data.targets, units).expect("fit"))
                    })
                },
            );
            // Baseline for RLS: the textbook update on the full P with nalgebra,
            // k = P·x, P ← P − k·kᵀ/(1 + xᵀk) (λ = 1, no bias), W ← W + k·eᵀ/(1 + xᵀk).
            if units <= 500 {
                g.bench_with_input(
                    BenchmarkId::new("naive_nalgebra_rls", units),
                    &units,
                    |b, _| {
                        b.iter(|| {
                            let mut p = DMatrix::<f64>::identity(units, units) * 1e3;
                            let mut w = DMatrix::<f64>::zeros(units, 4);
                            for (x, y) in states64
                                .chunks_exact(units)
                                .zip(data.targets.chunks_exact(4))
                            {
                                let x = DVector::from_column_slice(x);
                                let k = &p * &x;
                                let d = 1.0 + x.dot(&k);
                                let e = DVector::from_column_slice(y) - w.transpose() * &x;
                                w += &k * e.transpose() / d;
                                p -= &k * k.transpose() / d;
                            }
                            black_box(w)
                        })
                    },
                );
            }
            // Baseline for ridge: XᵀX by one rank-1 update per row.
            g.bench_with_input(
                BenchmarkId::new("naive_rank1_gram", units),
                &units,
                |b, _| {
                    b.iter(|| {
                        let mut g = vec![0.0; units * units];
                        for x in states64.chunks_exact(units) {
                            for i in 0..units {
                                for j in 0..units {
                                    g[i * units + j] += x[i] * x[j];
                                }
                            }
                        }
                        black_box(g)
                    })
                },
            );
        }
        g.finish();
    }
}

/// Runs the groups, then prints each echoleg kernel's ratio to the baseline measured in
/// this same run (criterion's mean estimates).
#[cfg(not(target_arch = "wasm32"))]
fn main() {
    let mut c = criterion::Criterion::default().configure_from_args();
    native::benches(&mut c);
    c.final_summary();
    let mean = common::mean_ns;
    println!("\nratios (baseline time / echoleg time, same run; > 1 = echoleg faster):");
    for n in [100, 500, 1000] {
        let pairs = [
            ("harvest_5000_steps", "echoleg", "naive_nalgebra_gemv"),
            ("readout_5000_steps", "Ridge", "naive_rank1_gram"),
            ("readout_5000_steps", "RidgeTwoThreads", "Ridge"),
            ("readout_5000_steps", "Rls", "naive_nalgebra_rls"),
        ];
        for (g, ours, base) in pairs {
            if let (Some(a), Some(b)) = (mean(g, ours, n), mean(g, base, n)) {
                println!(
                    "  {g} N = {n}: {ours} {:.2} ms, {base} {:.2} ms, ratio {:.2}",
                    a / 1e6,
                    b / 1e6,
                    b / a
                );
            }
        }
    }
}

#[cfg(target_arch = "wasm32")]
fn main() {}

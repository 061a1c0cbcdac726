//! Synthetic benchmark data: 8 inputs, 4 outputs, the paper's sizes.

/// Inputs and targets of the benchmark.
#[derive(Debug, Clone)]
pub struct BenchData {
    /// T × 8.
    pub inputs: Vec<f64>,
    /// T × 4.
    pub targets: Vec<f64>,
}

/// Deterministic trot-like signals: two anti-phase pairs of torques at 1.6 Hz (20 Hz
/// sampling) with harmonics; targets are rectified mixtures.
pub fn synthetic(steps: usize) -> BenchData {
    let mut inputs = Vec::with_capacity(steps * 8);
    let mut targets = Vec::with_capacity(steps * 4);
    for t in 0..steps {
        let ph = t as f64 * 2.0 * std::f64::consts::PI * 1.6 / 20.0;
        for leg in 0..4 {
            let off = if leg == 0 || leg == 3 {
                0.0
            } else {
                std::f64::consts::PI
            };
            inputs.push(0.5 + 0.4 * libm::sin(ph + off));
            inputs.push(0.5 + 0.3 * libm::cos(2.0 * (ph + off)));
        }
        for leg in 0..4 {
            let off = if leg == 0 || leg == 3 {
                0.0
            } else {
                std::f64::consts::PI
            };
            targets.push(libm::sin(ph + off - 0.3).max(0.0));
        }
    }
    BenchData { inputs, targets }
}

use crate::error::Result;
use crate::esn::readout::RidgeSums;
use crate::esn::{
    ErrorSums, LinearMap, Readout, ReadoutKind, ReadoutParams, Reservoir, ReservoirParams, Ridge,
    RidgePath,
};

/// Outputs of the benchmark's targets.
const OUTPUTS: usize = 4;

/// Where the two-worker ridge fit splits T rows: the first worker sums rows
/// `0..half_point(T)`, the second the rest.
fn half_point(rows: usize) -> usize {
    rows.div_ceil(2)
}

/// The two halves of `features` (rows of `f`) and `targets` (rows of `m`): each half's
/// features, targets and first row. Rows that do not match are an error.
type Halves<'a, X> = [(&'a [X], &'a [f64], usize); 2];

fn halves<'a, X>(
    features: &'a [X],
    targets: &'a [f64],
    f: usize,
    m: usize,
) -> Result<Halves<'a, X>> {
    let rows = crate::esn::readout::check_shape(features, targets, f, m)?;
    let h = half_point(rows);
    let ((x0, x1), (y0, y1)) = (features.split_at(h * f), targets.split_at(h * m));
    Ok([(x0, y0, 0), (x1, y1, h)])
}

/// One benchmark set-up: data, a reservoir and its harvested states.
#[derive(Debug, Clone)]
pub struct BenchCase {
    /// The synthetic data.
    pub data: BenchData,
    /// The reservoir.
    pub reservoir: Reservoir,
    /// States of the last harvest.
    pub states: Vec<f32>,
}

impl BenchCase {
    /// Table 1 defaults but `units`; `steps` samples.
    pub fn new(units: usize, steps: usize) -> Result<Self> {
        let p = ReservoirParams {
            units,
            ..Default::default()
        };
        p.check()?;
        if steps > crate::limits::STEPS {
            return Err(crate::Error::param(
                "steps",
                steps,
                format!("must be at most {}", crate::limits::STEPS),
            ));
        }
        if steps.saturating_mul(units) > crate::limits::STATES {
            return Err(crate::Error::param(
                "steps",
                steps,
                format!(
                    "× units = {} states; at most {} are kept",
                    steps.saturating_mul(units),
                    crate::limits::STATES
                ),
            ));
        }
        Ok(Self {
            data: synthetic(steps),
            reservoir: Reservoir::new(&p, 8)?,
            states: Vec::new(),
        })
    }
    /// Runs the reservoir over the data from a zero state.
    pub fn harvest(&mut self) -> Result<()> {
        self.reservoir.reset();
        self.states = self.reservoir.harvest(&self.data.inputs)?;
        Ok(())
    }
    /// Fits a readout on the kept states.
    pub fn fit(&self, kind: ReadoutKind) -> Result<()> {
        let rp = ReadoutParams::of(kind);
        Readout::fit(&rp, &self.states, &self.data.targets, OUTPUTS).map(|_| ())
    }

    /// A ridge trainer for the kept states (default parameters).
    fn ridge_trainer(&self) -> Result<Ridge> {
        ridge_trainer(self.reservoir.units())
    }

    /// The rows of half `k` (0 or 1) of a two-worker ridge fit on the kept states: features, targets and the first row's index. Half 1 is what the
    /// bench posts to its second worker.
    ///
    /// Before a harvest (no states) this is an error.
    pub fn ridge_half_rows(&self, k: usize) -> Result<(&[f32], &[f64], usize)> {
        let h = halves(
            &self.states,
            &self.data.targets,
            self.reservoir.units(),
            OUTPUTS,
        )?;
        Ok(h[k.min(1)])
    }

    /// The ridge sums of half `k` of the kept states (one worker's share).
    pub fn ridge_half(&self, k: usize) -> Result<RidgeSums> {
        let (x, y, first) = self.ridge_half_rows(k)?;
        self.ridge_trainer()?.sums(x, y, first)
    }

    /// The two-worker ridge fit done by one worker: both halves' sums here, added in row
    /// order. The bits the two workers must reproduce.
    pub fn ridge_map(&self) -> Result<LinearMap> {
        self.ridge_finish([&self.ridge_half(0)?, &self.ridge_half(1)?])
    }

    /// The two-worker ridge fit with its second half on a second thread (native only):
    /// the bits of [`BenchCase::ridge_map`].
    #[cfg(not(target_arch = "wasm32"))]
    pub fn ridge_map_two_threads(&self) -> Result<LinearMap> {
        ridge_two_threads(&self.states, &self.data.targets, self.reservoir.units())
    }

    /// The β lesson's set-up on the kept states: their sums (with Σy²) and one
    /// eigendecomposition of XᵀX.
    pub fn beta_path(&self) -> Result<RidgePath> {
        let sums = ErrorSums::new(
            &self.states,
            &self.data.targets,
            self.reservoir.units(),
            OUTPUTS,
        )?;
        RidgePath::new(sums, true)
    }

    /// One point of the β lesson's curve: the readout at β and its training NMSE (mean
    /// over targets), from the path alone.
    pub fn beta_point(path: &RidgePath, beta: f64) -> Result<f64> {
        let e = path.train_nmse(&path.solve(beta)?)?;
        Ok(e.iter().sum::<f64>() / e.len().max(1) as f64)
    }

    /// Solves from both halves' sums, given in either order (they are added in row
    /// order): the same map, to the bit, as [`BenchCase::ridge_map`].
    pub fn ridge_finish(&self, mut halves: [&RidgeSums; 2]) -> Result<LinearMap> {
        halves.sort_by_key(|s| s.first_row());
        let mut r = self.ridge_trainer()?;
        r.add_sums(&halves)?;
        r.finish()
    }
}

/// The ridge sums of rows from another worker (a half of [`BenchCase::ridge_half_rows`]):
/// `features` of `units` values a row, 4 targets a row, `first_row` for error messages.
pub fn ridge_sums(
    features: &[f32],
    targets: &[f64],
    units: usize,
    first_row: usize,
) -> Result<RidgeSums> {
    ridge_trainer(units)?.sums(features, targets, first_row)
}

/// A ridge fit (default parameters) of `features` (rows of `units`) to the bench's
/// targets with the second half summed on a second thread (native only; in the browser a
/// second worker does this: `www/bench/half-worker.js`).
#[cfg(not(target_arch = "wasm32"))]
pub fn ridge_two_threads(features: &[f32], targets: &[f64], units: usize) -> Result<LinearMap> {
    let mut r = ridge_trainer(units)?;
    let [(x0, y0, r0), (x1, y1, r1)] = halves(features, targets, units, OUTPUTS)?;
    let this = &r;
    let (first, second) = std::thread::scope(|s| {
        let second = s.spawn(|| this.sums(x1, y1, r1));
        let first = this.sums(x0, y0, r0);
        let second = second.join().unwrap_or_else(|_| {
            Err(crate::Error::Numerical(
                "the second ridge thread panicked".into(),
            ))
        });
        (first, second)
    });
    r.add_sums(&[&first?, &second?])?;
    r.finish()
}

/// A ridge trainer with default parameters for `units` features and the bench's outputs.
fn ridge_trainer(units: usize) -> Result<Ridge> {
    Ok(Ridge::new(
        crate::esn::params::DEFAULT_BETA,
        ReadoutParams::default().bias,
        units,
        OUTPUTS,
    ))
}

/// A compact fingerprint of a default model with `seed` trained (RLS) on `steps`
/// synthetic samples: W_in, the bias, every 37th entry of W, the RLS and the ridge
/// readouts' weights and biases, and the last state. Compared natively and in Wasm.
pub fn determinism_probe(seed: u64, steps: usize) -> Result<Vec<f64>> {
    let p = ReservoirParams {
        seed,
        ..Default::default()
    };
    let data = synthetic(steps);
    let mut r = Reservoir::new(&p, 8)?;
    let states = r.harvest(&data.inputs)?;
    let rls = Readout::fit(&ReadoutParams::default(), &states, &data.targets, 4)?;
    let ridge_params = ReadoutParams::of(ReadoutKind::Ridge);
    let ridge = Readout::fit(&ridge_params, &states, &data.targets, 4)?;
    let mut out = r.w_in().to_vec();
    out.extend_from_slice(r.bias());
    out.extend(r.w_dense().iter().step_by(37));
    for map in [&rls, &ridge] {
        out.extend_from_slice(&map.weights);
        out.extend_from_slice(&map.bias);
    }
    out.extend(r.state().iter().map(|&v| f64::from(v)));
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_workers_solve_to_the_bits_of_one_worker_doing_both_halves() {
        let mut b = BenchCase::new(20, 700).unwrap();
        b.harvest().unwrap();
        let one = b.ridge_map().unwrap();
        let h0 = b.ridge_half(0).unwrap();
        assert!(BenchCase::new(20, 700).unwrap().ridge_half_rows(1).is_err());
        let (x, y, first) = b.ridge_half_rows(1).unwrap();
        assert_eq!(first, 350);
        let posted = ridge_sums(x, y, 20, first).unwrap().to_vec();
        let h1 = RidgeSums::from_slice(&posted).unwrap();
        for halves in [[&h0, &h1], [&h1, &h0]] {
            let two = b.ridge_finish(halves).unwrap();
            let bits = |m: &LinearMap| {
                m.weights
                    .iter()
                    .chain(&m.bias)
                    .map(|v| v.to_bits())
                    .collect::<Vec<_>>()
            };
            assert_eq!(bits(&one), bits(&two));
        }
        #[cfg(not(target_arch = "wasm32"))]
        assert_eq!(b.ridge_map_two_threads().unwrap(), one);
        // A plain fit is one running sum: the halves' fitted values to rounding, not to
        // the bit.
        let fitted = Readout::fit(
            &ReadoutParams::of(ReadoutKind::Ridge),
            &b.states,
            &b.data.targets,
            OUTPUTS,
        )
        .unwrap();
        let (p1, p2) = (
            fitted.predict(&b.states).unwrap(),
            one.predict(&b.states).unwrap(),
        );
        for (u, v) in p1.iter().zip(&p2) {
            assert!((u - v).abs() <= 1e-9, "{u} vs {v}");
        }
    }
}

//! Linear readouts y = W·f + b on the reservoir's features f (the state, optionally
//! followed by the inputs). Two learning rules produce the same [`LinearMap`]:
//! [`Ridge`] (batch, from accumulated XᵀX and XᵀY) and [`Rls`] (online, the paper's).

pub mod path;
mod ridge;
mod rls;

pub use path::{ErrorSums, RidgePath};
pub(crate) use ridge::{Cross, Gram, solve};
pub use ridge::{Ridge, RidgeSums};
pub use rls::Rls;

use serde::{Deserialize, Serialize};

use super::Feature;
use super::params::{ReadoutParams, Rule};
use crate::error::{Error, Result};

/// A trained linear map from F features to M outputs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinearMap {
    /// Number of features F.
    pub features: usize,
    /// Number of outputs M.
    pub outputs: usize,
    /// Weights, M × F row-major (one row per output).
    pub weights: Vec<f64>,
    /// Output bias, M values (zeros when no bias was learned).
    pub bias: Vec<f64>,
}

impl LinearMap {
    /// Checks sizes and finiteness (used when a model file is read).
    pub fn validate(&self) -> Result<()> {
        let size = self.features.checked_mul(self.outputs);
        if size != Some(self.weights.len()) || self.bias.len() != self.outputs {
            return Err(Error::Shape(format!(
                "readout of {} outputs × {} features has {} weights and {} biases",
                self.outputs,
                self.features,
                self.weights.len(),
                self.bias.len()
            )));
        }
        if let Some(i) = self
            .weights
            .iter()
            .chain(&self.bias)
            .position(|v| !(v.is_finite() && v.abs() <= crate::limits::MAGNITUDE))
        {
            let v = self
                .weights
                .iter()
                .chain(&self.bias)
                .nth(i)
                .copied()
                .unwrap_or(f64::NAN);
            return Err(Error::Numerical(format!(
                "readout value {i} is {}, not a finite number within ±{:e}",
                crate::error::number(v),
                crate::limits::MAGNITUDE
            )));
        }
        Ok(())
    }

    /// y = W·f + b for one feature row.
    pub fn predict_into(&self, f: &[f64], y: &mut [f64]) {
        for (o, yo) in y.iter_mut().enumerate().take(self.outputs) {
            let row = &self.weights[o * self.features..(o + 1) * self.features];
            *yo = crate::esn::kernel::dot(row, f) + self.bias[o];
        }
    }

    /// Predictions for T feature rows (T × F, f32 or f64) as T × M.
    pub fn predict<X: Feature>(&self, features: &[X]) -> Result<Vec<f64>> {
        if self.features == 0 || !features.len().is_multiple_of(self.features) {
            return Err(Error::Shape(format!(
                "{} feature values do not make rows of {}",
                features.len(),
                self.features
            )));
        }
        let t = features.len() / self.features;
        let mut out = vec![0.0; t * self.outputs];
        let mut buf = Vec::with_capacity(self.features);
        for (f, y) in features
            .chunks_exact(self.features)
            .zip(out.chunks_exact_mut(self.outputs))
        {
            self.predict_into(X::widen(f, &mut buf), y);
        }
        Ok(out)
    }
}

/// A readout trainer: ridge or RLS, chosen by [`ReadoutParams::rule`].
#[derive(Debug, Clone)]
pub enum Readout {
    /// Ridge regression.
    Ridge(Ridge),
    /// Recursive least squares.
    Rls(Rls),
}

impl Readout {
    /// A trainer for F features and M outputs; out-of-range parameters are an error
    /// naming the value.
    pub fn new(params: &ReadoutParams, features: usize, outputs: usize) -> Result<Self> {
        params.check()?;
        Ok(Self::checked(params, features, outputs))
    }

    /// [`Readout::new`] for parameters the caller has checked (once per training, however
    /// many readouts it trains).
    pub(crate) fn checked(params: &ReadoutParams, features: usize, outputs: usize) -> Self {
        match params.rule {
            Rule::Ridge { beta } => {
                Readout::Ridge(Ridge::new(beta, params.bias, features, outputs))
            }
            Rule::Rls { forgetting, delta } => {
                Readout::Rls(Rls::new(forgetting, delta, params.bias, features, outputs))
            }
        }
    }

    /// Feeds T rows of features (T × F, f32 or f64) and targets (T × M).
    pub fn partial_fit<X: Feature>(&mut self, features: &[X], targets: &[f64]) -> Result<()> {
        match self {
            Readout::Ridge(r) => r.partial_fit(features, targets),
            Readout::Rls(r) => r.partial_fit(features, targets),
        }
    }

    /// The trained map.
    pub fn finish(&self) -> Result<LinearMap> {
        match self {
            Readout::Ridge(r) => r.finish(),
            Readout::Rls(r) => r.finish(),
        }
    }

    /// One-shot training on all rows.
    pub fn fit<X: Feature>(
        params: &ReadoutParams,
        features: &[X],
        targets: &[f64],
        outputs: usize,
    ) -> Result<LinearMap> {
        let t = targets.len().checked_div(outputs).unwrap_or(0);
        if t == 0 {
            return Err(Error::NotEnoughData("no training rows".into()));
        }
        if !features.len().is_multiple_of(t) {
            return Err(Error::Shape(format!(
                "{} feature values for {t} target rows",
                features.len()
            )));
        }
        let mut r = Readout::new(params, features.len() / t, outputs)?;
        r.partial_fit(features, targets)?;
        r.finish()
    }
}

/// The number of rows of `features` (rows of f) and `targets` (rows of m), all finite.
pub(crate) fn check_rows<X: Feature>(
    features: &[X],
    targets: &[f64],
    f: usize,
    m: usize,
) -> Result<usize> {
    let t = check_shape(features, targets, f, m)?;
    check_finite(features, targets, f, m, 0)?;
    Ok(t)
}

/// The number of rows of `features` (rows of f) and `targets` (rows of m).
pub(crate) fn check_shape<X>(features: &[X], targets: &[f64], f: usize, m: usize) -> Result<usize> {
    if f == 0 || m == 0 || !features.len().is_multiple_of(f) || !targets.len().is_multiple_of(m) {
        return Err(Error::Shape(format!(
            "{} features / {} targets do not make rows of {f} / {m}",
            features.len(),
            targets.len()
        )));
    }
    let t = features.len() / f;
    if targets.len() / m != t {
        return Err(Error::Shape(format!(
            "{t} feature rows but {} target rows",
            targets.len() / m
        )));
    }
    Ok(t)
}

/// Whether every value is finite: a branch-free scan (it vectorises).
pub(crate) fn all_finite<X: Feature>(v: &[X]) -> bool {
    v.iter().fold(true, |ok, x| ok & x.finite())
}

/// Rejects a non-finite value among `features` (rows of f) and `targets` (rows of m),
/// naming its row (counted from `first_row`) and column.
pub(crate) fn check_finite<X: Feature>(
    features: &[X],
    targets: &[f64],
    f: usize,
    m: usize,
    first_row: usize,
) -> Result<()> {
    // A branch-free scan first; the position only when something is bad.
    if all_finite(features) && all_finite(targets) {
        return Ok(());
    }
    fn bad<X: Feature>(v: &[X], w: usize) -> Option<(usize, usize)> {
        v.iter().position(|x| !x.finite()).map(|i| (i / w, i % w))
    }
    let (what, (r, c)) = match bad(features, f) {
        Some(at) => ("feature", at),
        None => ("target", bad(targets, m).unwrap_or((0, 0))),
    };
    Err(Error::Numerical(format!(
        "training row {}, {what} {c} is not finite",
        first_row + r
    )))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::esn::ReadoutKind;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha12Rng as StdRng;

    fn linear_data(
        t: usize,
        f: usize,
        m: usize,
        noise: f64,
        seed: u64,
    ) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
        let mut rng = StdRng::seed_from_u64(seed);
        let w: Vec<f64> = (0..m * f).map(|_| rng.random_range(-2.0..2.0)).collect();
        let b: Vec<f64> = (0..m).map(|_| rng.random_range(-1.0..1.0)).collect();
        let x: Vec<f64> = (0..t * f).map(|_| rng.random_range(-1.0..1.0)).collect();
        let mut y = vec![0.0; t * m];
        for r in 0..t {
            for o in 0..m {
                let mut s = b[o];
                for k in 0..f {
                    s += w[o * f + k] * x[r * f + k];
                }
                y[r * m + o] = s + noise * rng.random_range(-1.0..1.0);
            }
        }
        (x, y, w, b)
    }

    #[test]
    fn both_recover_a_known_linear_map() {
        let (x, y, w, b) = linear_data(2000, 12, 3, 0.0, 3);
        for kind in [ReadoutKind::Ridge, ReadoutKind::Rls] {
            let p = ReadoutParams {
                rule: match kind {
                    ReadoutKind::Ridge => Rule::Ridge { beta: 1e-12 },
                    ReadoutKind::Rls => Rule::Rls {
                        forgetting: 1.0,
                        delta: 1e8,
                    },
                },
                ..Default::default()
            };
            let map = Readout::fit(&p, &x, &y, 3).unwrap();
            for (a, e) in map.weights.iter().zip(&w) {
                assert!((a - e).abs() < 1e-6, "{kind:?}: {a} vs {e}");
            }
            for (a, e) in map.bias.iter().zip(&b) {
                assert!((a - e).abs() < 1e-6, "{kind:?}: {a} vs {e}");
            }
        }
    }

    #[test]
    fn ridge_and_rls_converge_to_the_same_weights() {
        let (x, y, _, _) = linear_data(5000, 20, 4, 0.3, 4);
        let ridge = Readout::fit(&ReadoutParams::ridge(1e-9), &x, &y, 4).unwrap();
        let rls = Readout::fit(
            &ReadoutParams {
                rule: Rule::Rls {
                    forgetting: 1.0,
                    delta: 1e6,
                },
                ..Default::default()
            },
            &x,
            &y,
            4,
        )
        .unwrap();
        for (a, b) in ridge
            .weights
            .iter()
            .zip(&rls.weights)
            .chain(ridge.bias.iter().zip(&rls.bias))
        {
            assert!((a - b).abs() < 1e-6, "{a} vs {b}");
        }
    }

    #[test]
    fn streaming_equals_one_shot() {
        let (x, y, _, _) = linear_data(999, 7, 2, 0.1, 5);
        for kind in [ReadoutKind::Ridge, ReadoutKind::Rls] {
            let p = ReadoutParams::of(kind);
            let whole = Readout::fit(&p, &x, &y, 2).unwrap();
            let mut r = Readout::new(&p, 7, 2).unwrap();
            r.partial_fit(&x[..7 * 300], &y[..2 * 300]).unwrap();
            r.partial_fit(&x[7 * 300..], &y[2 * 300..]).unwrap();
            let parts = r.finish().unwrap();
            for (a, b) in whole.weights.iter().zip(&parts.weights) {
                assert!((a - b).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn f32_and_f64_features_of_the_same_values_give_the_same_bits() {
        // Reservoir states come as f32; readouts widen them exactly, so training and
        // predicting on them equals doing it on the same values in f64, bit for bit
        // (ridge over several blocks of its Gram, RLS over several finiteness checks).
        let (x, y, _, _) = linear_data(700, 11, 3, 0.2, 6);
        let x32: Vec<f32> = x.iter().map(|&v| v as f32).collect();
        let x64: Vec<f64> = x32.iter().map(|&v| f64::from(v)).collect();
        for kind in [ReadoutKind::Ridge, ReadoutKind::Rls] {
            let p = ReadoutParams::of(kind);
            let a = Readout::fit(&p, &x32, &y, 3).unwrap();
            let b = Readout::fit(&p, &x64, &y, 3).unwrap();
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&a.weights), bits(&b.weights), "{kind:?}");
            assert_eq!(bits(&a.bias), bits(&b.bias), "{kind:?}");
            let (pa, pb) = (a.predict(&x32).unwrap(), a.predict(&x64).unwrap());
            assert_eq!(bits(&pa), bits(&pb), "{kind:?}");
        }
        // A non-finite f32 is named like an f64 one.
        let mut bad = x32.clone();
        bad[5 * 11 + 2] = f32::NAN;
        for kind in [ReadoutKind::Ridge, ReadoutKind::Rls] {
            let p = ReadoutParams::of(kind);
            let e = Readout::fit(&p, &bad, &y, 3).unwrap_err().to_string();
            assert!(e.contains("row 5, feature 2"), "{kind:?}: {e}");
        }
    }

    #[test]
    fn bad_shapes_and_values_are_errors() {
        let p = ReadoutParams::default();
        assert!(Readout::fit(&p, &[1.0, 2.0, 3.0], &[1.0, 2.0], 1).is_err());
        assert!(Readout::fit(&p, &[1.0, f64::NAN], &[1.0, 2.0], 1).is_err());
        let map = Readout::fit(&p, &[1.0, 2.0, 3.0, 4.0], &[1.0, 2.0], 1).unwrap();
        assert!(map.predict(&[1.0, 2.0, 3.0]).is_err());
    }
}

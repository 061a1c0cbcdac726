//! Ridge regression at every β from one eigendecomposition of the centred XᵀX.
//!
//! With C = Cxx = V·Λ·Vᵀ (centred sums, as [`super::Ridge`] solves) and Z = Vᵀ·Cxy, the
//! weights at β are W(β) = V·diag(1 / (λᵢ + β))·Z and the bias ȳ − W(β)ᵀ·x̄: a rescale of Z
//! and one F × F product, with no pass over the rows. The mean squared error of any rows
//! follows from their sums alone (XᵀX, XᵀY, Σx, Σy, Σy² and the count), so the training
//! and test errors of a β cost O(F²·M) each.

use nalgebra::{DMatrix, SymmetricEigen};

use super::ridge::{Cross, Gram};
use super::{LinearMap, RidgeSums};
use crate::error::{Error, Result};
use crate::esn::Feature;

/// The sums a [`RidgePath`] scores rows from: [`RidgeSums`] and Σy² per output.
#[derive(Debug, Clone, PartialEq)]
pub struct ErrorSums {
    sums: RidgeSums,
    yy: Vec<f64>,
}

impl ErrorSums {
    /// The sums of T rows of features (T × F, f32 or f64) and targets (T × M); a
    /// non-finite value is an error naming its row and column.
    pub fn new<X: Feature>(
        features: &[X],
        targets: &[f64],
        features_per_row: usize,
        outputs: usize,
    ) -> Result<Self> {
        let mut s = Self::empty(features_per_row, outputs);
        s.add(features, targets)?;
        Ok(s)
    }

    /// No rows yet, F features and M outputs.
    pub fn empty(features: usize, outputs: usize) -> Self {
        Self {
            sums: RidgeSums::empty(features, outputs),
            yy: vec![0.0; outputs],
        }
    }

    /// Adds T more rows.
    pub fn add<X: Feature>(&mut self, features: &[X], targets: &[f64]) -> Result<()> {
        let (f, m) = (self.features(), self.outputs());
        let r = super::Ridge::new(0.0, true, f, m);
        let s = r.sums(features, targets, self.count())?;
        self.sums.merge(&s);
        for row in targets.chunks_exact(m.max(1)) {
            for (a, y) in self.yy.iter_mut().zip(row) {
                *a += y * y;
            }
        }
        Ok(())
    }

    /// Rows summed.
    pub fn count(&self) -> usize {
        self.sums.count()
    }
    /// Features F.
    pub fn features(&self) -> usize {
        self.sums.gram().features()
    }
    /// Outputs M.
    pub fn outputs(&self) -> usize {
        self.yy.len()
    }
}

/// Ridge solutions for every β from one set of training sums.
#[derive(Debug, Clone)]
pub struct RidgePath {
    /// Eigenvectors of the (centred, when `bias`) XᵀX, column-major F × F.
    vectors: DMatrix<f64>,
    /// Their eigenvalues, clamped at 0 (rounding can make the smallest slightly negative).
    values: Vec<f64>,
    /// Vᵀ·XᵀY, F × M.
    z: DMatrix<f64>,
    /// Σx / n and Σy / n (zeros without a bias).
    mean_x: Vec<f64>,
    mean_y: Vec<f64>,
    train: ErrorSums,
    bias: bool,
}

impl RidgePath {
    /// Decomposes the training sums once. `bias`: learn an unregularised output bias,
    /// as [`super::Ridge`] does.
    pub fn new(train: ErrorSums, bias: bool) -> Result<Self> {
        let (f, m) = (train.features(), train.outputs());
        let n = train.count();
        if n == 0 || f == 0 || m == 0 {
            return Err(Error::NotEnoughData(format!(
                "a ridge path needs rows, features and outputs ({n} rows, {f} features, {m} outputs)"
            )));
        }
        let (gram, cross) = (train.sums.gram(), train.sums.cross());
        let (a, b) = centred(gram, cross, bias);
        let eig = SymmetricEigen::new(a);
        if eig.eigenvalues.iter().any(|v| !v.is_finite()) {
            return Err(Error::Numerical(
                "the eigendecomposition of XᵀX is not finite".into(),
            ));
        }
        let z = eig.eigenvectors.transpose() * b;
        let nf = n as f64;
        let (mean_x, mean_y) = if bias {
            (
                gram.sx().iter().map(|s| s / nf).collect(),
                cross.sy().iter().map(|s| s / nf).collect(),
            )
        } else {
            (vec![0.0; f], vec![0.0; m])
        };
        Ok(Self {
            values: eig.eigenvalues.iter().map(|v| v.max(0.0)).collect(),
            vectors: eig.eigenvectors,
            z,
            mean_x,
            mean_y,
            train,
            bias,
        })
    }

    /// Features F.
    pub fn features(&self) -> usize {
        self.values.len()
    }
    /// Outputs M.
    pub fn outputs(&self) -> usize {
        self.mean_y.len()
    }

    /// The readout at β ≥ 0 (β = 0 drops directions of zero eigenvalue: minimum-norm
    /// least squares).
    pub fn solve(&self, beta: f64) -> Result<LinearMap> {
        if !(beta.is_finite() && beta >= 0.0) {
            return Err(Error::param("ridge", beta, "must be finite and ≥ 0"));
        }
        let (f, m) = (self.features(), self.outputs());
        let top = self.values.iter().fold(0.0f64, |a, &b| a.max(b));
        let floor = 1e-12 * top.max(f64::MIN_POSITIVE);
        let mut scaled = self.z.clone();
        for (i, &l) in self.values.iter().enumerate() {
            let d = l + beta;
            let k = if d > floor { 1.0 / d } else { 0.0 };
            for o in 0..m {
                scaled[(i, o)] *= k;
            }
        }
        let w = &self.vectors * scaled;
        let mut weights = vec![0.0; m * f];
        let mut bias = vec![0.0; m];
        for o in 0..m {
            let mut s = 0.0;
            for i in 0..f {
                weights[o * f + i] = w[(i, o)];
                s += w[(i, o)] * self.mean_x[i];
            }
            if self.bias {
                bias[o] = self.mean_y[o] - s;
            }
        }
        if weights.iter().chain(&bias).any(|v| !v.is_finite()) {
            return Err(Error::Numerical(format!(
                "the ridge solution at β = {beta} is not finite"
            )));
        }
        Ok(LinearMap {
            features: f,
            outputs: m,
            weights,
            bias,
        })
    }

    /// The training rows' NMSE per output of `map`.
    pub fn train_nmse(&self, map: &LinearMap) -> Result<Vec<f64>> {
        nmse(map, &self.train)
    }
}

/// The NMSE per output (MSE over the variance of the rows' targets) of `map` on the rows
/// summed in `rows`, from the sums alone.
pub fn nmse(map: &LinearMap, rows: &ErrorSums) -> Result<Vec<f64>> {
    let (f, m, n) = (rows.features(), rows.outputs(), rows.count());
    if (map.features, map.outputs) != (f, m) {
        return Err(Error::Shape(format!(
            "a readout of {} features and {} outputs scored on sums of {f} and {m}",
            map.features, map.outputs
        )));
    }
    if n == 0 {
        return Err(Error::NotEnoughData("no rows to score".into()));
    }
    let (gram, cross) = (rows.sums.gram(), rows.sums.cross());
    let (xtx, sx, xty, sy) = (gram.xtx(), gram.sx(), cross.xty(), cross.sy());
    let nf = n as f64;
    let mut out = Vec::with_capacity(m);
    for o in 0..m {
        let w = &map.weights[o * f..(o + 1) * f];
        let b = map.bias[o];
        // Σ(y − wᵀx − b)² = Σy² − 2(wᵀXᵀy + bΣy) + wᵀXᵀXw + 2b·wᵀΣx + n·b².
        let mut wxy = 0.0;
        let mut wsx = 0.0;
        let mut quad = 0.0;
        for i in 0..f {
            wxy += w[i] * xty[i * m + o];
            wsx += w[i] * sx[i];
            // Upper triangle only: the diagonal once, each pair above it twice.
            let mut row = w[i] * xtx[i * f + i];
            for j in i + 1..f {
                row += 2.0 * w[j] * xtx[i * f + j];
            }
            quad += w[i] * row;
        }
        let sse = rows.yy[o] - 2.0 * (wxy + b * sy[o]) + quad + 2.0 * b * wsx + nf * b * b;
        let var = rows.yy[o] - sy[o] * sy[o] / nf;
        out.push(if var > 0.0 {
            sse.max(0.0) / var
        } else {
            f64::NAN
        });
    }
    Ok(out)
}

/// The full (centred when `bias`) XᵀX and XᵀY of the sums.
fn centred(gram: &Gram, cross: &Cross, bias: bool) -> (DMatrix<f64>, DMatrix<f64>) {
    let (f, m) = (gram.features(), cross.sy().len());
    let xtx = gram.xtx();
    let mut a = DMatrix::from_fn(f, f, |i, j| {
        let (r, c) = if i <= j { (i, j) } else { (j, i) };
        xtx[r * f + c]
    });
    let mut b = DMatrix::from_row_slice(f, m, cross.xty());
    if bias {
        let n = gram.count() as f64;
        let (sx, sy) = (gram.sx(), cross.sy());
        for i in 0..f {
            for j in 0..f {
                a[(i, j)] -= sx[i] * sx[j] / n;
            }
            for o in 0..m {
                b[(i, o)] -= sx[i] * sy[o] / n;
            }
        }
    }
    (a, b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::esn::Ridge;

    fn data(t: usize, f: usize, m: usize, seed: u64) -> (Vec<f64>, Vec<f64>) {
        let x: Vec<f64> = (0..t * f)
            .map(|i| ((i as u64 * 7919 + seed * 104_729) % 1000) as f64 / 500.0 - 1.0)
            .collect();
        let y: Vec<f64> = (0..t)
            .flat_map(|r| {
                let row = &x[r * f..(r + 1) * f];
                (0..m).map(move |o| {
                    row.iter()
                        .enumerate()
                        .map(|(i, v)| v * ((i + o) as f64 * 0.3).sin())
                        .sum::<f64>()
                        + 0.5
                        + 0.1 * ((r * (o + 1)) as f64).sin()
                })
            })
            .collect();
        (x, y)
    }

    #[test]
    fn every_beta_equals_a_fresh_ridge_fit() {
        let (f, m, t) = (12, 3, 400);
        let (x, y) = data(t, f, m, 1);
        let path = RidgePath::new(ErrorSums::new(&x, &y, f, m).unwrap(), true).unwrap();
        for beta in [1e-6, 1e-2, 1.0, 30.0, 1e4] {
            let mut fresh = Ridge::new(beta, true, f, m);
            fresh.partial_fit(&x, &y).unwrap();
            let want = fresh.finish().unwrap();
            let got = path.solve(beta).unwrap();
            for (a, b) in got
                .weights
                .iter()
                .chain(&got.bias)
                .zip(want.weights.iter().chain(&want.bias))
            {
                assert!(
                    (a - b).abs() <= 1e-9 * b.abs().max(1.0),
                    "β {beta}: {a} vs {b}"
                );
            }
        }
    }

    #[test]
    fn nmse_from_sums_equals_nmse_of_the_predictions() {
        let (f, m) = (9, 2);
        let (x, y) = data(300, f, m, 2);
        let (xt, yt) = data(200, f, m, 3);
        let path = RidgePath::new(ErrorSums::new(&x, &y, f, m).unwrap(), true).unwrap();
        let test = ErrorSums::new(&xt, &yt, f, m).unwrap();
        let map = path.solve(0.5).unwrap();
        let pred = map.predict(&xt).unwrap();
        let got = nmse(&map, &test).unwrap();
        for o in 0..m {
            let p: Vec<f64> = pred.iter().skip(o).step_by(m).copied().collect();
            let a: Vec<f64> = yt.iter().skip(o).step_by(m).copied().collect();
            let want = crate::data::metrics::nmse(&p, &a);
            assert!(
                (got[o] - want).abs() < 1e-9,
                "output {o}: {} vs {want}",
                got[o]
            );
        }
        // Training error grows with β; the path's own training sums score it.
        let lo = path.train_nmse(&path.solve(1e-6).unwrap()).unwrap();
        let hi = path.train_nmse(&path.solve(1e3).unwrap()).unwrap();
        assert!(lo.iter().zip(&hi).all(|(a, b)| a < b), "{lo:?} vs {hi:?}");
    }

    #[test]
    fn bad_beta_and_empty_sums_are_errors() {
        let (x, y) = data(50, 3, 1, 4);
        let path = RidgePath::new(ErrorSums::new(&x, &y, 3, 1).unwrap(), true).unwrap();
        for beta in [-1.0, f64::NAN, f64::INFINITY] {
            let e = path.solve(beta).unwrap_err().to_string();
            assert!(e.contains("ridge"), "{e}");
        }
        assert!(RidgePath::new(ErrorSums::empty(3, 1), true).is_err());
        let map = path.solve(1.0).unwrap();
        assert!(nmse(&map, &ErrorSums::empty(3, 1)).is_err());
        assert!(nmse(&map, &ErrorSums::empty(2, 1)).is_err());
    }
}

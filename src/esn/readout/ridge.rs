//! Ridge regression from streamed sums: memory O(F²) whatever the number of samples.
//!
//! XᵀX, Σx and the count live in a [`Gram`]; XᵀY and Σy in a [`Cross`]. Several readouts
//! share one `Gram` (the states are the same), each with its own `Cross`. With a bias the
//! sums are centred, so the bias is never regularised:
//! (Cxx + βI)·W = Cxy, b = ȳ − Wᵀ·x̄, solved by Cholesky, falling back to an SVD
//! least-squares solve when the system is numerically singular.

use nalgebra::DMatrix;

use super::{LinearMap, check_rows};
use crate::error::{Error, Result};
use crate::esn::params::ReadoutParams;

/// Rows accumulated per block: blocks go through one matrix product, not T rank-1 updates.
const BLOCK: usize = 256;

/// Σ xxᵀ, Σ x and the count of F-dimensional feature rows.
#[derive(Debug, Clone)]
pub struct Gram {
    xtx: DMatrix<f64>,
    sx: Vec<f64>,
    count: usize,
}

impl Gram {
    /// An empty accumulator for F features.
    pub fn new(features: usize) -> Self {
        Self {
            xtx: DMatrix::zeros(features, features),
            sx: vec![0.0; features],
            count: 0,
        }
    }
    /// Number of features F.
    pub fn features(&self) -> usize {
        self.sx.len()
    }
    /// Rows accumulated so far.
    pub fn count(&self) -> usize {
        self.count
    }
    /// Adds T rows (T × F row-major).
    pub fn add(&mut self, rows: &[f64]) {
        let f = self.features();
        for block in rows.chunks(BLOCK * f) {
            let b = block.len() / f;
            // A row-major B × F block is a column-major F × B matrix: Xᵀ without a copy loop.
            let xt = DMatrix::from_column_slice(f, b, &block[..b * f]);
            self.xtx.gemm(1.0, &xt, &xt.transpose(), 1.0);
            for r in block.chunks_exact(f) {
                self.sx.iter_mut().zip(r).for_each(|(s, v)| *s += v);
            }
            self.count += b;
        }
    }
}

/// Σ xyᵀ and Σ y for F features and M outputs.
#[derive(Debug, Clone)]
pub struct Cross {
    xty: DMatrix<f64>,
    sy: Vec<f64>,
    count: usize,
}

impl Cross {
    /// An empty accumulator.
    pub fn new(features: usize, outputs: usize) -> Self {
        Self {
            xty: DMatrix::zeros(features, outputs),
            sy: vec![0.0; outputs],
            count: 0,
        }
    }
    /// Adds T rows of features (T × F) and targets (T × M).
    pub fn add(&mut self, rows: &[f64], targets: &[f64]) {
        let f = self.xty.nrows();
        let m = self.xty.ncols();
        for (xb, yb) in rows.chunks(BLOCK * f).zip(targets.chunks(BLOCK * m)) {
            let b = xb.len() / f;
            let xt = DMatrix::from_column_slice(f, b, &xb[..b * f]);
            let yt = DMatrix::from_column_slice(m, b, &yb[..b * m]);
            self.xty.gemm(1.0, &xt, &yt.transpose(), 1.0);
            for r in yb.chunks_exact(m) {
                self.sy.iter_mut().zip(r).for_each(|(s, v)| *s += v);
            }
            self.count += b;
        }
    }
}

/// Solves the ridge system for accumulated sums.
pub fn solve(gram: &Gram, cross: &Cross, beta: f64, bias: bool) -> Result<LinearMap> {
    let f = gram.features();
    let m = cross.sy.len();
    if cross.xty.nrows() != f || gram.count != cross.count {
        return Err(Error::Shape(format!(
            "Gram of {} rows × {f} features and cross sums of {} rows × {} features",
            gram.count,
            cross.count,
            cross.xty.nrows()
        )));
    }
    if gram.count == 0 {
        return Err(Error::NotEnoughData(
            "ridge readout has no training rows".into(),
        ));
    }
    let n = gram.count as f64;
    let mut a = gram.xtx.clone();
    let mut b = cross.xty.clone();
    if bias {
        for i in 0..f {
            for j in 0..f {
                a[(i, j)] -= gram.sx[i] * gram.sx[j] / n;
            }
            for o in 0..m {
                b[(i, o)] -= gram.sx[i] * cross.sy[o] / n;
            }
        }
    }
    for i in 0..f {
        a[(i, i)] += beta;
    }
    let w = match a.clone().cholesky() {
        Some(ch) => ch.solve(&b),
        None => {
            // Near-singular (β ≈ 0 and collinear features): minimum-norm least squares.
            let eps = 1e-12 * a.diagonal().amax().max(f64::MIN_POSITIVE);
            a.svd(true, true)
                .solve(&b, eps)
                .map_err(|e| Error::Numerical(format!("ridge solve failed: {e}")))?
        }
    };
    if w.iter().any(|v| !v.is_finite()) {
        return Err(Error::Numerical(
            "ridge solve produced non-finite weights".into(),
        ));
    }
    let mut weights = vec![0.0; m * f];
    let mut out_bias = vec![0.0; m];
    for o in 0..m {
        let mut s = 0.0;
        for i in 0..f {
            weights[o * f + i] = w[(i, o)];
            s += w[(i, o)] * gram.sx[i];
        }
        if bias {
            out_bias[o] = (cross.sy[o] - s) / n;
        }
    }
    Ok(LinearMap {
        features: f,
        outputs: m,
        weights,
        bias: out_bias,
    })
}

/// A streaming ridge trainer: one [`Gram`] and one [`Cross`].
#[derive(Debug, Clone)]
pub struct Ridge {
    beta: f64,
    bias: bool,
    gram: Gram,
    cross: Cross,
}

impl Ridge {
    /// A trainer for F features and M outputs.
    pub fn new(params: &ReadoutParams, features: usize, outputs: usize) -> Result<Self> {
        params.check()?;
        Ok(Self {
            beta: params.ridge,
            bias: params.bias,
            gram: Gram::new(features),
            cross: Cross::new(features, outputs),
        })
    }
    /// Adds rows.
    pub fn partial_fit(&mut self, features: &[f64], targets: &[f64]) -> Result<()> {
        check_rows(features, targets, self.gram.features(), self.cross.sy.len())?;
        self.gram.add(features);
        self.cross.add(features, targets);
        Ok(())
    }
    /// Solves for the weights.
    pub fn solve(&self) -> Result<LinearMap> {
        solve(&self.gram, &self.cross, self.beta, self.bias)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn collinear_features_fall_back_gracefully() {
        // Feature 1 = 2 × feature 0: XᵀX is singular with β = 0.
        let x: Vec<f64> = (0..200)
            .flat_map(|i| {
                let v = (i as f64 * 0.1).sin();
                [v, 2.0 * v]
            })
            .collect();
        let y: Vec<f64> = (0..200)
            .map(|i| 3.0 * (i as f64 * 0.1).sin() + 1.0)
            .collect();
        let p = ReadoutParams {
            ridge: 0.0,
            ..Default::default()
        };
        let mut r = Ridge::new(&p, 2, 1).unwrap();
        r.partial_fit(&x, &y).unwrap();
        let map = r.solve().unwrap();
        let pred = map.predict(&x).unwrap();
        for (a, b) in pred.iter().zip(&y) {
            assert!((a - b).abs() < 1e-8);
        }
    }

    #[test]
    fn one_gram_serves_two_readouts() {
        let x: Vec<f64> = (0..300)
            .flat_map(|i| [(i as f64).sin(), (i as f64 * 0.3).cos()])
            .collect();
        let mut gram = Gram::new(2);
        gram.add(&x);
        let y1: Vec<f64> = x.chunks(2).map(|r| r[0] - r[1]).collect();
        let y2: Vec<f64> = x.chunks(2).map(|r| 0.5 * r[1] + 2.0).collect();
        let mut c1 = Cross::new(2, 1);
        c1.add(&x, &y1);
        let mut c2 = Cross::new(2, 1);
        c2.add(&x, &y2);
        let m1 = solve(&gram, &c1, 1e-12, true).unwrap();
        let m2 = solve(&gram, &c2, 1e-12, true).unwrap();
        assert!((m1.weights[0] - 1.0).abs() < 1e-8 && (m1.weights[1] + 1.0).abs() < 1e-8);
        assert!((m2.weights[1] - 0.5).abs() < 1e-8 && (m2.bias[0] - 2.0).abs() < 1e-8);
    }
}

//! Recursive least squares with forgetting, the paper's readout rule.
//!
//! P starts at δ·I (δ = 10³ as in the authors' `ESNetwork`); each sample:
//! k = P·x, d = λ + xᵀk, W ← W + (k/d)·eᵀ, P ← (P − k·kᵀ/d)/λ. P is kept symmetric by
//! computing only its upper triangle; a non-positive or non-finite d, a non-positive
//! diagonal of P, or a non-finite weight stops training with [`Error::RlsDiverged`].

use super::{LinearMap, check_rows};
use crate::error::{Error, Result};
use crate::esn::params::ReadoutParams;

/// An online RLS trainer for F features (plus an optional bias) and M outputs.
#[derive(Debug, Clone)]
pub struct Rls {
    features: usize,
    outputs: usize,
    bias: bool,
    lambda: f64,
    /// Augmented dimension: F, plus 1 for the bias.
    dim: usize,
    /// Upper triangle of P (row-major dim × dim; the lower part is not kept up to date).
    p: Vec<f64>,
    /// W, dim × M row-major.
    w: Vec<f64>,
    k: Vec<f64>,
    x: Vec<f64>,
    seen: usize,
}

impl Rls {
    /// A trainer with P = δ·I and W = 0.
    pub fn new(params: &ReadoutParams, features: usize, outputs: usize) -> Result<Self> {
        params.check()?;
        let dim = features + usize::from(params.bias);
        let mut p = vec![0.0; dim * dim];
        for i in 0..dim {
            p[i * dim + i] = params.delta;
        }
        Ok(Self {
            features,
            outputs,
            bias: params.bias,
            lambda: params.forgetting,
            dim,
            p,
            w: vec![0.0; dim * outputs],
            k: vec![0.0; dim],
            x: vec![0.0; dim],
            seen: 0,
        })
    }

    /// Samples learned so far.
    pub fn seen(&self) -> usize {
        self.seen
    }

    /// Learns T rows of features (T × F) and targets (T × M), in order.
    pub fn partial_fit(&mut self, features: &[f64], targets: &[f64]) -> Result<()> {
        check_rows(features, targets, self.features, self.outputs)?;
        for (f, y) in features
            .chunks_exact(self.features)
            .zip(targets.chunks_exact(self.outputs))
        {
            self.update(f, y)?;
        }
        self.check_p()
    }

    /// One RLS step.
    pub fn update(&mut self, f: &[f64], y: &[f64]) -> Result<()> {
        let d = self.dim;
        let m = self.outputs;
        self.x[..self.features].copy_from_slice(f);
        if self.bias {
            self.x[d - 1] = 1.0;
        }
        // k = P·x from the upper triangle only: row i gives k[i] its part right of the
        // diagonal (a dot) and, by symmetry, adds P[i][j]·x[i] to every k[j] below.
        self.k.iter_mut().for_each(|v| *v = 0.0);
        for i in 0..d {
            let row = &self.p[i * d + i + 1..(i + 1) * d];
            let xi = self.x[i];
            let s = self.p[i * d + i] * xi + crate::esn::reservoir::dot(row, &self.x[i + 1..]);
            for (kj, &pij) in self.k[i + 1..].iter_mut().zip(row) {
                *kj += pij * xi;
            }
            self.k[i] += s;
        }
        let denom = self.lambda + crate::esn::reservoir::dot(&self.x, &self.k);
        if !(denom.is_finite() && denom > 0.0) {
            return Err(Error::RlsDiverged {
                step: self.seen,
                reason: format!("λ + xᵀPx = {denom} (P is no longer positive definite)"),
            });
        }
        let inv = 1.0 / denom;
        // Error before the update: e = y − Wᵀx.
        for o in 0..m {
            let mut s = 0.0;
            for i in 0..d {
                s += self.w[i * m + o] * self.x[i];
            }
            let e = y[o] - s;
            let ge = e * inv;
            for i in 0..d {
                self.w[i * m + o] += self.k[i] * ge;
            }
        }
        let inv_lambda = 1.0 / self.lambda;
        for i in 0..d {
            let gi = self.k[i] * inv;
            let row = &mut self.p[i * d + i..(i + 1) * d];
            let k = &self.k[i..];
            if self.lambda == 1.0 {
                // No forgetting (the paper's case): skip the multiply by 1.
                for (p, &kj) in row.iter_mut().zip(k) {
                    *p -= gi * kj;
                }
            } else {
                for (p, &kj) in row.iter_mut().zip(k) {
                    *p = (*p - gi * kj) * inv_lambda;
                }
            }
        }
        self.seen += 1;
        if self.seen % 1024 == 0 {
            self.check_p()?;
        }
        Ok(())
    }

    fn check_p(&self) -> Result<()> {
        let d = self.dim;
        for i in 0..d {
            let v = self.p[i * d + i];
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::RlsDiverged {
                    step: self.seen,
                    reason: format!("P[{i},{i}] = {v}"),
                });
            }
        }
        if let Some(i) = self.w.iter().position(|v| !v.is_finite()) {
            return Err(Error::RlsDiverged {
                step: self.seen,
                reason: format!("weight {i} is not finite"),
            });
        }
        Ok(())
    }

    /// The current map.
    pub fn map(&self) -> Result<LinearMap> {
        self.check_p()?;
        let f = self.features;
        let m = self.outputs;
        let mut weights = vec![0.0; m * f];
        let mut bias = vec![0.0; m];
        for o in 0..m {
            for i in 0..f {
                weights[o * f + i] = self.w[i * m + o];
            }
            if self.bias {
                bias[o] = self.w[f * m + o];
            }
        }
        Ok(LinearMap {
            features: f,
            outputs: m,
            weights,
            bias,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn divergence_is_reported_not_hidden() {
        // λ < 1 with inputs that excite one direction only lets P blow up along the others
        // until it overflows; RLS must stop with an error, not return garbage.
        let p = ReadoutParams {
            forgetting: 0.9,
            delta: 1e12,
            ..Default::default()
        };
        let mut r = Rls::new(&p, 3, 1).unwrap();
        let x: Vec<f64> = (0..30_000).flat_map(|_| [1.0, 0.0, 0.0]).collect();
        let y = vec![1.0; 30_000];
        let err = r.partial_fit(&x, &y).unwrap_err();
        assert!(matches!(err, Error::RlsDiverged { .. }), "{err}");
    }

    #[test]
    fn forgetting_tracks_a_change() {
        let p = ReadoutParams {
            forgetting: 0.99,
            ..Default::default()
        };
        let mut r = Rls::new(&p, 1, 1).unwrap();
        for i in 0..2000 {
            let x = (i as f64 * 0.7).sin();
            let gain = if i < 1000 { 1.0 } else { -2.0 };
            r.update(&[x], &[gain * x]).unwrap();
        }
        let m = r.map().unwrap();
        // Data before the change weigh 0.99^1000 ≈ 4e-5 of the recent ones.
        assert!((m.weights[0] + 2.0).abs() < 1e-3, "{}", m.weights[0]);
    }
}

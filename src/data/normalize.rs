//! Per-column scaling fitted on training data and applied to everything else.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::limits::MAGNITUDE;

/// How columns are scaled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Scaling {
    /// (v − min) / (max − min): the training data span [0, 1] (the paper's choice).
    #[default]
    MinMax,
    /// (v − mean) / sd.
    ZScore,
}

/// The smallest scale a column gets, relative to its offset (at least 1): below it the
/// column is taken as constant and scaled by 1. It keeps normalised values of any log value
/// (at most [`MAGNITUDE`] in size) finite in f32.
pub const MIN_SCALE: f64 = 1e-12;

/// A fitted per-column affine map v ↦ (v − offset) / scale.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Normalizer {
    /// Which scaling was fitted.
    pub scaling: Scaling,
    /// Subtracted from each column.
    pub offset: Vec<f64>,
    /// Divides each column (never 0: a constant column gets 1).
    pub scale: Vec<f64>,
}

impl Normalizer {
    /// Fits on T × width row-major data.
    pub fn fit(data: &[f64], width: usize, scaling: Scaling) -> Result<Self> {
        if width == 0 || !data.len().is_multiple_of(width) || data.is_empty() {
            return Err(Error::NotEnoughData(format!(
                "cannot fit a normaliser on {} values in rows of {width}",
                data.len()
            )));
        }
        let t = (data.len() / width) as f64;
        let mut offset = vec![0.0; width];
        let mut scale = vec![1.0; width];
        for c in 0..width {
            let col = data.iter().skip(c).step_by(width);
            let (o, s) = match scaling {
                Scaling::MinMax => {
                    let (lo, hi) = col.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                        (lo.min(v), hi.max(v))
                    });
                    (lo, hi - lo)
                }
                Scaling::ZScore => {
                    let mean = col.clone().sum::<f64>() / t;
                    let var = col.map(|v| (v - mean) * (v - mean)).sum::<f64>() / t;
                    (mean, var.sqrt())
                }
            };
            if !(o.is_finite() && s.is_finite()) {
                return Err(Error::Numerical(format!(
                    "column {c} has non-finite values"
                )));
            }
            offset[c] = o;
            scale[c] = if s > MIN_SCALE * o.abs().max(1.0) {
                s
            } else {
                1.0
            };
        }
        Ok(Self {
            scaling,
            offset,
            scale,
        })
    }

    /// Checks a normaliser read from a file: `width` columns, offsets within
    /// [`MAGNITUDE`], scales positive and between [`MIN_SCALE`] and twice [`MAGNITUDE`].
    pub fn validate(&self, width: usize) -> Result<()> {
        if self.offset.len() != width || self.scale.len() != width {
            return Err(Error::Shape(format!(
                "scaling has {} offsets and {} scales, expected {width}",
                self.offset.len(),
                self.scale.len()
            )));
        }
        for (c, (&o, &s)) in self.offset.iter().zip(&self.scale).enumerate() {
            if !(o.is_finite() && o.abs() <= MAGNITUDE) {
                return Err(Error::param(
                    "offset",
                    crate::error::number(o),
                    format!("of column {c} must be finite and within ±{MAGNITUDE:e}"),
                ));
            }
            if !(MIN_SCALE..=2.0 * MAGNITUDE).contains(&s) {
                return Err(Error::param(
                    "scale",
                    crate::error::number(s),
                    format!(
                        "of column {c} must be between {MIN_SCALE:e} and {:e}",
                        2.0 * MAGNITUDE
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Number of columns.
    pub fn width(&self) -> usize {
        self.offset.len()
    }

    /// Scales rows in place.
    pub fn apply(&self, data: &mut [f64]) {
        let w = self.width();
        for row in data.chunks_exact_mut(w) {
            for ((v, o), s) in row.iter_mut().zip(&self.offset).zip(&self.scale) {
                *v = (*v - o) / s;
            }
        }
    }

    /// A scaled copy.
    pub fn transform(&self, data: &[f64]) -> Vec<f64> {
        let mut out = data.to_vec();
        self.apply(&mut out);
        out
    }

    /// Back to original units, in place.
    pub fn invert(&self, data: &mut [f64]) {
        let w = self.width();
        for row in data.chunks_exact_mut(w) {
            for ((v, o), s) in row.iter_mut().zip(&self.offset).zip(&self.scale) {
                *v = *v * s + o;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn minmax_maps_training_to_unit_interval_and_inverts() {
        let d = vec![1.0, 10.0, 3.0, 20.0, 2.0, 30.0];
        let n = Normalizer::fit(&d, 2, Scaling::MinMax).unwrap();
        let t = n.transform(&d);
        assert_eq!(t, vec![0.0, 0.0, 1.0, 0.5, 0.5, 1.0]);
        let mut back = t.clone();
        n.invert(&mut back);
        for (a, b) in back.iter().zip(&d) {
            assert!((a - b).abs() < 1e-12);
        }
    }

    #[test]
    fn zscore_has_zero_mean_unit_sd_and_constant_columns_are_safe() {
        let d = vec![1.0, 5.0, 2.0, 5.0, 3.0, 5.0, 4.0, 5.0];
        let n = Normalizer::fit(&d, 2, Scaling::ZScore).unwrap();
        let t = n.transform(&d);
        let c0: Vec<f64> = t.iter().step_by(2).copied().collect();
        let mean = c0.iter().sum::<f64>() / 4.0;
        let var = c0.iter().map(|v| v * v).sum::<f64>() / 4.0;
        assert!(mean.abs() < 1e-12 && (var - 1.0).abs() < 1e-12);
        assert!(t.iter().skip(1).step_by(2).all(|v| *v == 0.0));
    }
}

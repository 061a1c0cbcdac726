//! Per-column scaling fitted on training data and applied to everything else.

use serde::{Deserialize, Serialize};
use ts_rs::TS;

use crate::data::faults::FaultLevels;
use crate::error::{Error, Result};
use crate::limits::MAGNITUDE;

/// How columns are scaled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, TS)]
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
    /// Each column's training minimum, maximum and mean (original units), from which the
    /// [`FaultLevels`] come. Empty in model files before version 2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stats: Option<ColumnStats>,
}

/// Per-column summary of the training data (original units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ColumnStats {
    /// Minimum.
    pub min: Vec<f64>,
    /// Maximum.
    pub max: Vec<f64>,
    /// Mean.
    pub mean: Vec<f64>,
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
        let mut stats = ColumnStats {
            min: vec![0.0; width],
            max: vec![0.0; width],
            mean: vec![0.0; width],
        };
        for c in 0..width {
            let col = data.iter().skip(c).step_by(width);
            let (lo, hi) = col
                .clone()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                    (lo.min(v), hi.max(v))
                });
            let mean = col.clone().sum::<f64>() / t;
            (stats.min[c], stats.max[c], stats.mean[c]) = (lo, hi, mean);
            let (o, s) = match scaling {
                Scaling::MinMax => (lo, hi - lo),
                Scaling::ZScore => {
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
            stats: Some(stats),
        })
    }

    /// What a faulty channel reads, normalised. Without stats (model files before
    /// version 2) the minimum and the physical 0 are normalised 0, as those files were
    /// trained, the maximum 1 and the mean ½ (min–max) or 0 (z-score).
    pub fn fault_levels(&self) -> FaultLevels {
        let norm = |v: &[f64]| -> Vec<f64> {
            v.iter()
                .zip(self.offset.iter().zip(&self.scale))
                .map(|(v, (o, s))| (v - o) / s)
                .collect()
        };
        match &self.stats {
            Some(st) => FaultLevels {
                zero: norm(&vec![0.0; self.width()]),
                minimum: norm(&st.min),
                maximum: norm(&st.max),
                mean: norm(&st.mean),
            },
            None => {
                let w = self.width();
                let mut l = FaultLevels::unit(w);
                if self.scaling == Scaling::ZScore {
                    l.mean = vec![0.0; w];
                }
                l
            }
        }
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
        if let Some(st) = &self.stats {
            for (name, v) in [("min", &st.min), ("max", &st.max), ("mean", &st.mean)] {
                if v.len() != width {
                    return Err(Error::Shape(format!(
                        "scaling has {} training {name} values, expected {width}",
                        v.len()
                    )));
                }
                if let Some((c, &x)) = v
                    .iter()
                    .enumerate()
                    .find(|(_, x)| !(x.is_finite() && x.abs() <= MAGNITUDE))
                {
                    return Err(Error::param(
                        name,
                        crate::error::number(x),
                        format!("of column {c} must be finite and within ±{MAGNITUDE:e}"),
                    ));
                }
            }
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

    /// Column `c`'s normalised value `v` in original units.
    pub fn invert_one(&self, c: usize, v: f64) -> f64 {
        v * self.scale.get(c).copied().unwrap_or(1.0) + self.offset.get(c).copied().unwrap_or(0.0)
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

    #[test]
    fn fault_levels_put_physical_zero_and_the_mean_in_normalised_units() {
        // Torques of −2 … 6 N·m: 0 N·m is a quarter up the min–max range.
        let d = vec![-2.0, 6.0, 2.0, 2.0];
        let n = Normalizer::fit(&d, 1, Scaling::MinMax).unwrap();
        let l = n.fault_levels();
        assert_eq!((l.zero[0], l.minimum[0], l.maximum[0]), (0.25, 0.0, 1.0));
        assert!((l.mean[0] - 0.5).abs() < 1e-12);
        let z = Normalizer::fit(&d, 1, Scaling::ZScore)
            .unwrap()
            .fault_levels();
        assert!(z.mean[0].abs() < 1e-12 && z.zero[0] < 0.0 && z.minimum[0] < z.zero[0]);
        let old = Normalizer { stats: None, ..n };
        assert_eq!(old.fault_levels(), FaultLevels::unit(1));
    }
}

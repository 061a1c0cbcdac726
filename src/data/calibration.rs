//! Foot force sensors that report raw counts (a Unitree Go1's `foot_force`) brought to
//! newtons: each foot N = scale · (counts − offset).
//!
//! | Name | Default | Meaning | Range |
//! |---|---|---|---|
//! | `offset` | fitted | counts of the foot unloaded | finite |
//! | `scale` | fitted | newtons a count | > 0, finite |
//!
//! Fitted from a walk of a robot of known mass m: a foot in swing reads its offset, so each
//! foot's offset is the [`SWING_QUANTILE`] of its counts (the trot keeps every foot off the
//! ground for about half of each stride); the scales then make the four feet carry the
//! robot, Σ scaleₗ · (countsₗ − offsetₗ) = m · g on every sample, by least squares, held
//! towards their common value by a ridge of [`SCALE_RIDGE`] (on level ground the feet of a
//! trot alternate in diagonal pairs, so the four scales are told apart by how the load
//! shifts between front and hind). Dynamics average out over strides: what is exact is the
//! mean, Σ over feet of the mean force = m · g.

use super::mapping::Dataset;
use crate::error::{Error, Result};

/// Standard gravity, m/s².
pub const G: f64 = 9.80665;

/// The quantile of a foot's counts taken as its unloaded reading.
pub const SWING_QUANTILE: f64 = 0.02;

/// The ridge holding the four scales to their common value, as a share of the mean diagonal
/// of the least squares' normal matrix.
pub const SCALE_RIDGE: f64 = 1e-6;

/// Whether a column holds a foot sensor's raw counts as the bag reader names them
/// (`FR_foot_force`, Unitree's LowState).
pub fn is_counts(name: &str) -> bool {
    name.to_ascii_lowercase().ends_with("foot_force")
}

/// One foot's map from counts to newtons.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootCalibration {
    /// Counts of the foot unloaded.
    pub offset: f64,
    /// Newtons a count.
    pub scale: f64,
}

impl FootCalibration {
    /// Refuses an offset that is not finite or a scale that is not positive, naming it.
    pub fn check(&self) -> Result<()> {
        if !self.offset.is_finite() {
            return Err(Error::param(
                "offset",
                self.offset,
                "must be a finite count",
            ));
        }
        if !(self.scale.is_finite() && self.scale > 0.0) {
            return Err(Error::param(
                "scale",
                self.scale,
                "must be a positive number of newtons a count",
            ));
        }
        Ok(())
    }

    /// Newtons of `counts`.
    pub fn newtons(&self, counts: f64) -> f64 {
        self.scale * (counts - self.offset)
    }
}

/// The [`SWING_QUANTILE`] of `v` (sorted copy, nearest rank).
fn quantile(v: &[f64], q: f64) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let at = ((s.len() - 1) as f64 * q).round() as usize;
    s[at]
}

/// Each foot's calibration from `feet` (each foot's counts over the same samples) of a
/// robot of `mass_kg` walking (module doc).
pub fn fit(feet: &[Vec<f64>], mass_kg: f64) -> Result<Vec<FootCalibration>> {
    if !(mass_kg.is_finite() && mass_kg > 0.0) {
        return Err(Error::param(
            "mass",
            mass_kg,
            "must be a positive mass in kg",
        ));
    }
    let n = feet.first().map_or(0, Vec::len);
    if feet.is_empty() || n < 10 * feet.len() || feet.iter().any(|f| f.len() != n) {
        return Err(Error::NotEnoughData(format!(
            "calibrating {} foot sensors needs at least {} samples of each, alike in number ({n} given)",
            feet.len(),
            10 * feet.len().max(1)
        )));
    }
    if let Some((k, _)) = feet
        .iter()
        .enumerate()
        .find(|(_, f)| f.iter().any(|v| !v.is_finite()))
    {
        return Err(Error::Numerical(format!(
            "foot sensor {} holds a value that is not a finite count",
            k + 1
        )));
    }
    let offsets: Vec<f64> = feet.iter().map(|f| quantile(f, SWING_QUANTILE)).collect();
    let m = feet.len();
    let weight = mass_kg * G;
    // Normal equations of Σ_l s_l x_lt = m g, x = counts − offset.
    let mut a = vec![0.0; m * m];
    let mut b = vec![0.0; m];
    let mut total = 0.0;
    for t in 0..n {
        let x: Vec<f64> = (0..m).map(|l| feet[l][t] - offsets[l]).collect();
        total += x.iter().sum::<f64>();
        for i in 0..m {
            b[i] += x[i] * weight;
            for j in 0..m {
                a[i * m + j] += x[i] * x[j];
            }
        }
    }
    if total <= 0.0 {
        return Err(Error::Numerical(
            "the foot sensors never read above their unloaded counts: no load to calibrate on"
                .into(),
        ));
    }
    let common = weight * n as f64 / total;
    let lambda = SCALE_RIDGE * (0..m).map(|i| a[i * m + i]).sum::<f64>() / m as f64;
    for i in 0..m {
        a[i * m + i] += lambda;
        b[i] += lambda * common;
    }
    let scales = solve(&a, &b, m).ok_or_else(|| {
        Error::Numerical("the foot sensors' counts do not tell their scales apart".into())
    })?;
    let out: Vec<FootCalibration> = offsets
        .into_iter()
        .zip(scales)
        .map(|(offset, scale)| FootCalibration { offset, scale })
        .collect();
    for c in &out {
        c.check()?;
    }
    Ok(out)
}

/// Solves the m × m system `a x = b` (nalgebra's LU); none where it is singular.
fn solve(a: &[f64], b: &[f64], m: usize) -> Option<Vec<f64>> {
    let a = nalgebra::DMatrix::from_row_slice(m, m, a);
    let b = nalgebra::DVector::from_column_slice(b);
    let x = a.lu().solve(&b)?;
    x.iter()
        .all(|v| v.is_finite())
        .then(|| x.iter().copied().collect())
}

/// Each counts target of `datasets` (by [`is_counts`], in target order), fitted on all of
/// their samples together from a robot of `mass_kg`: (column, calibration).
pub fn fit_targets(datasets: &[Dataset], mass_kg: f64) -> Result<Vec<(String, FootCalibration)>> {
    let Some(first) = datasets.first() else {
        return Ok(Vec::new());
    };
    let names: Vec<&String> = first.target_names.iter().filter(|n| is_counts(n)).collect();
    if names.is_empty() {
        return Err(Error::Mapping {
            file: first.name.clone(),
            message: format!(
                "has no foot force target in counts to calibrate (a target named *_foot_force; its targets: {})",
                crate::limits::list_names(&first.target_names)
            ),
        });
    }
    let mut feet = vec![Vec::new(); names.len()];
    for d in datasets {
        let nt = d.target_names.len();
        for (foot, name) in feet.iter_mut().zip(&names) {
            let k = d
                .target_names
                .iter()
                .position(|n| n == *name)
                .ok_or_else(|| Error::Mapping {
                    file: d.name.clone(),
                    message: format!("has no target '{name}' to calibrate"),
                })?;
            foot.extend(d.targets.iter().skip(k).step_by(nt.max(1)));
        }
    }
    let cal = fit(&feet, mass_kg)?;
    Ok(names.into_iter().cloned().zip(cal).collect())
}

impl Dataset {
    /// Its targets named in `cal` brought from counts to newtons.
    pub fn calibrate(&mut self, cal: &[(String, FootCalibration)]) {
        let nt = self.target_names.len().max(1);
        for (name, c) in cal {
            if let Some(k) = self.target_names.iter().position(|n| n == name) {
                for v in self.targets.iter_mut().skip(k).step_by(nt) {
                    *v = c.newtons(*v);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Four feet of a trot: diagonal pairs alternating, the front carrying a share that
    /// drifts, every foot unloaded for half of each stride.
    fn trot(n: usize, weight: f64) -> Vec<[f64; 4]> {
        (0..n)
            .map(|t| {
                let phase = (t as f64 * 0.05 * std::f64::consts::TAU).sin();
                let front = 0.5 + 0.08 * (t as f64 * 0.013).sin();
                let (a, b) = if phase > 0.0 { (1.0, 0.0) } else { (0.0, 1.0) };
                // FL + HR, then FR + HL.
                [
                    a * front * weight,
                    b * front * weight,
                    b * (1.0 - front) * weight,
                    a * (1.0 - front) * weight,
                ]
            })
            .collect()
    }

    #[test]
    fn a_trot_of_counts_is_brought_back_to_its_newtons() {
        let mass = 12.0;
        let forces = trot(2000, mass * G);
        let truth = [(20.0, 0.11), (35.0, 0.09), (12.0, 0.13), (28.0, 0.1)];
        let feet: Vec<Vec<f64>> = (0..4)
            .map(|l| {
                let (o, s) = truth[l];
                forces.iter().map(|f| f[l] / s + o).collect()
            })
            .collect();
        let cal = fit(&feet, mass).unwrap();
        for (c, (o, s)) in cal.iter().zip(truth) {
            assert!((c.offset - o).abs() < 1e-9, "{c:?}");
            assert!((c.scale - s).abs() < 1e-3 * s, "{c:?} against {s}");
        }
    }

    #[test]
    fn bad_masses_and_too_few_samples_are_refused_by_name() {
        let feet = vec![vec![1.0; 100]; 4];
        assert!(fit(&feet, -1.0).unwrap_err().to_string().contains("mass"));
        let short = vec![vec![1.0; 5]; 4];
        assert!(
            fit(&short, 12.0)
                .unwrap_err()
                .to_string()
                .contains("samples")
        );
        // Never above the unloaded reading: nothing to scale.
        assert!(
            fit(&feet, 12.0)
                .unwrap_err()
                .to_string()
                .contains("no load")
        );
    }
}

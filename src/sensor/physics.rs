//! The estimate a roboticist writes first: the leg's statics. With the foot at
//! p(q) = (l₁ sin h + l₂ sin(h + k), −l₁ cos h − l₂ cos(h + k)) from the hip (Hip2 angle h
//! from the downward vertical, Knee angle k relative to the thigh, the simulator's
//! convention, `crate::sim::cpg::leg_fk`), the joint torques hold the force the foot puts on
//! the ground: τ = J(q)ᵀ F. So F = J⁻ᵀ τ, and the ground reaction on the foot is −F; its
//! vertical component is the estimate. Dynamics (the leg's own weight and inertia) are left
//! out: that is what makes it static.
//!
//! | Name | Default | Meaning | Range |
//! |---|---|---|---|
//! | `thigh` | fitted | hip-to-knee length, m | > 0, ≤ [`MAX_LENGTH`] |
//! | `shank` | fitted | knee-to-contact length, m (the foot's radius included) | > 0, ≤ [`MAX_LENGTH`] |
//!
//! - **Near a straight knee** J is singular (det J = l₁ l₂ sin k); the inverse is damped
//!   least squares, F = (J Jᵀ + λ² I)⁻¹ J τ with λ = [`DAMPING`] · l₁ l₂ / (l₁ + l₂), J's
//!   smaller singular value at |sin k| = [`DAMPING`] (within 6° of straight).
//! - **Geometry**: given (`--leg-lengths THIGH,SHANK`), or fitted on the training rows: for
//!   each ratio l₂ / l₁ of [`RATIOS`] and each direction of the Knee's axis against the
//!   Hip2's (a robot that measures an angle the other way round measures its torque so
//!   too; both turned is the same leg seen from its other side, which reads the same
//!   vertical force, so only the Knee's turns), the overall
//!   length has a least-squares closed form (the estimate scales as 1 / length), its sign
//!   the torque's; the fit with the least squared error over every leg is kept.
//! - **Contact gate**: `physics_gated` sets the estimate to 0 where the estimate's own
//!   contact trigger ([`crate::data::contact`], fitted on the training rows) says swing,
//!   where the swing leg's torques (accelerating the leg, not holding the body) would read
//!   as force.

use serde::{Deserialize, Serialize};
use ts_rs::TS;

use super::run::Run;
use crate::data::contact::{self, ContactThreshold};
use crate::error::{Error, Result};

/// Damping of the inverse near a straight knee, as a share of l₁ l₂ / (l₁ + l₂).
pub const DAMPING: f64 = 0.1;

/// The longest leg segment a geometry may have, m.
pub const MAX_LENGTH: f64 = 10.0;

/// The shank / thigh ratios a fitted geometry tries: 0.25 to 4 in 81 log steps.
pub const RATIOS: usize = 81;

/// At most this many (row, target) pairs, evenly spread, fit a geometry: the least
/// squares' sums settle long before (the shipped flat log's 48 000 give the same lengths to
/// 3 digits).
pub const FIT_ROWS: usize = 20_000;

/// Each joint's four columns in a run's `joints`: Hip2 τ, Knee τ, Hip2 q, Knee q.
pub const JOINT_COLUMNS: usize = 4;

/// A leg's two sagittal segments, m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, TS)]
pub struct LegGeometry {
    /// Hip-to-knee length.
    pub thigh: f64,
    /// Knee-to-contact length.
    pub shank: f64,
}

impl LegGeometry {
    /// Refuses a length that is not a positive number up to [`MAX_LENGTH`].
    pub fn check(&self) -> Result<()> {
        for (name, v) in [("thigh", self.thigh), ("shank", self.shank)] {
            if !(v.is_finite() && v > 0.0 && v <= MAX_LENGTH) {
                return Err(Error::param(
                    name,
                    v,
                    format!("must be a length in m in (0, {MAX_LENGTH}]"),
                ));
            }
        }
        Ok(())
    }
}

/// The static model of a log's robot: its geometry and how its joints count.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, TS)]
pub struct Statics {
    /// The legs' segments.
    pub geometry: LegGeometry,
    /// Whether the geometry was fitted on the training rows (else given).
    pub fitted: bool,
    /// +1 where the Knee's angle and torque count the way the Hip2's do (the simulator's
    /// convention), −1 the other way.
    pub knee_axis: f64,
    /// −1 where the logged torque is the reaction (so τ = −Jᵀ F).
    pub torque_sign: f64,
}

impl Statics {
    /// The vertical ground reaction force on the foot for one row of joints (Hip2 τ, Knee
    /// τ, Hip2 q, Knee q).
    pub fn vertical_force(&self, row: &[f64]) -> f64 {
        let (th, tk) = (
            self.torque_sign * row[0],
            self.torque_sign * self.knee_axis * row[1],
        );
        let (h, k) = (row[2], self.knee_axis * row[3]);
        unit_force(self.geometry, th, tk, h, k)
    }
}

/// The ground's vertical force on the foot of a leg of `g` at angles (h, k) holding torques
/// (th, tk) (module doc: damped J⁻ᵀ).
fn unit_force(g: LegGeometry, th: f64, tk: f64, h: f64, k: f64) -> f64 {
    let (l1, l2) = (g.thigh, g.shank);
    let (c1, s1) = (libm::cos(h), libm::sin(h));
    let (c12, s12) = (libm::cos(h + k), libm::sin(h + k));
    // J = [[a, b], [c, d]]: rows ∂x/∂(h, k) and ∂y/∂(h, k).
    let (a, b) = (l1 * c1 + l2 * c12, l2 * c12);
    let (c, d) = (l1 * s1 + l2 * s12, l2 * s12);
    let lambda = DAMPING * l1 * l2 / (l1 + l2);
    // (J Jᵀ + λ² I) F = J τ, solved by Cramer's rule.
    let (m11, m12, m22) = (
        a * a + b * b + lambda * lambda,
        a * c + b * d,
        c * c + d * d + lambda * lambda,
    );
    let (r1, r2) = (a * th + b * tk, c * th + d * tk);
    let det = m11 * m22 - m12 * m12;
    let fy = (m11 * r2 - m12 * r1) / det;
    -fy
}

/// Rows of runs a fit reads: (run, first row, one past the last).
pub type Rows<'a> = [(&'a Run, usize, usize)];

/// Fits the statics on rows of runs (their `joints`, and their truth back in original
/// units by `truth`): the geometry given, or fitted (module doc). `None` where no row has
/// joints.
pub fn fit(
    parts: &Rows<'_>,
    targets: usize,
    truth: impl Fn(usize, f64) -> f64,
    given: Option<LegGeometry>,
) -> Result<Option<Statics>> {
    if let Some(g) = given {
        g.check()?;
    }
    let mut rows: Vec<(&[f64], f64)> = Vec::new();
    for (run, a, z) in parts {
        if run.joints.is_empty() {
            continue;
        }
        for t in *a..*z {
            for k in 0..targets {
                let at = (t * targets + k) * JOINT_COLUMNS;
                rows.push((
                    &run.joints[at..at + JOINT_COLUMNS],
                    truth(k, run.truth[t * targets + k]),
                ));
            }
        }
    }
    if rows.is_empty() {
        return Ok(None);
    }
    // The search's sums need no more than FIT_ROWS evenly spread rows (the given geometry
    // reads them all: it only picks signs).
    let step = if given.is_none() {
        rows.len().div_ceil(FIT_ROWS)
    } else {
        1
    };
    let rows: Vec<(&[f64], f64)> = rows.into_iter().step_by(step.max(1)).collect();
    let ratios: Vec<f64> = match given {
        Some(g) => vec![g.shank / g.thigh],
        None => (0..RATIOS)
            .map(|i| 0.25 * 16f64.powf(i as f64 / (RATIOS - 1) as f64))
            .collect(),
    };
    let mut best: Option<(f64, Statics)> = None;
    for knee_axis in [1.0, -1.0] {
        for &ratio in &ratios {
            let unit = Statics {
                geometry: LegGeometry {
                    thigh: 1.0,
                    shank: ratio,
                },
                fitted: given.is_none(),
                knee_axis,
                torque_sign: 1.0,
            };
            let (mut ey, mut ee) = (0.0, 0.0);
            for (row, y) in &rows {
                let e = unit.vertical_force(row);
                ey += e * y;
                ee += e * e;
            }
            if !(ee > 0.0 && ey.is_finite() && ee.is_finite()) {
                continue;
            }
            // The estimate at a thigh of s is the unit one over s: least squares in 1/s.
            let inv = ey / ee;
            let (statics, sse_drop) = match given {
                Some(g) => {
                    let inv_given = 1.0 / g.thigh;
                    let sign = if inv < 0.0 { -1.0 } else { 1.0 };
                    // With the length given, only the signs are chosen: the error drop
                    // of the given scale, 2·c·ey − c²·ee.
                    let c = sign * inv_given;
                    (
                        Statics {
                            geometry: g,
                            torque_sign: sign,
                            ..unit
                        },
                        2.0 * c * ey - c * c * ee,
                    )
                }
                None => {
                    if inv == 0.0 {
                        continue;
                    }
                    let thigh = 1.0 / inv.abs();
                    (
                        Statics {
                            geometry: LegGeometry {
                                thigh,
                                shank: ratio * thigh,
                            },
                            torque_sign: inv.signum(),
                            ..unit
                        },
                        ey * ey / ee,
                    )
                }
            };
            if statics.geometry.check().is_ok() && best.is_none_or(|(d, _)| sse_drop > d) {
                best = Some((sse_drop, statics));
            }
        }
    }
    Ok(best.map(|(_, s)| s))
}

/// Each target's estimate in original units, rows of a run (T × targets); empty where the
/// run has no joints.
pub fn estimate(statics: &Statics, run: &Run) -> Vec<f64> {
    run.joints
        .chunks_exact(JOINT_COLUMNS)
        .map(|row| statics.vertical_force(row))
        .collect()
}

/// The estimate gated by its contact trigger: 0 wherever the trigger says swing.
pub fn gated(estimate: &[f64], targets: usize, gates: &[ContactThreshold]) -> Vec<f64> {
    let mut out = estimate.to_vec();
    for (k, g) in gates.iter().enumerate() {
        let column: Vec<f64> = estimate.iter().skip(k).step_by(targets).copied().collect();
        for (i, on) in contact::trigger(&column, g).into_iter().enumerate() {
            if !on {
                out[i * targets + k] = 0.0;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::cpg::leg_fk;

    /// Joint torques holding a vertical ground force `f` on the foot at (h, k): τ = Jᵀ F with
    /// the foot pushing the ground down by `f`, from a numerical Jacobian of `leg_fk`.
    fn torques(h: f64, k: f64, l1: f64, l2: f64, f: f64) -> (f64, f64) {
        let e = 1e-7;
        let dy_dh = (leg_fk(h + e, k, l1, l2).1 - leg_fk(h - e, k, l1, l2).1) / (2.0 * e);
        let dy_dk = (leg_fk(h, k + e, l1, l2).1 - leg_fk(h, k - e, l1, l2).1) / (2.0 * e);
        // The foot pushes the ground with (0, −f); τ = Jᵀ (0, −f).
        (-f * dy_dh, -f * dy_dk)
    }

    fn sim_statics(l1: f64, l2: f64) -> Statics {
        Statics {
            geometry: LegGeometry {
                thigh: l1,
                shank: l2,
            },
            fitted: false,
            knee_axis: 1.0,
            torque_sign: 1.0,
        }
    }

    #[test]
    fn a_bent_leg_holding_a_vertical_force_reads_it_back() {
        let s = sim_statics(0.09, 0.1);
        for (h, k, f) in [(0.6, -1.6, 12.0), (0.2, -1.1, 5.0), (-0.3, -0.9, 30.0)] {
            let (th, tk) = torques(h, k, 0.09, 0.1, f);
            let got = s.vertical_force(&[th, tk, h, k]);
            // Damping shrinks the estimate by less than 1 % this far from a straight knee.
            assert!((got - f).abs() < 0.01 * f, "{h} {k}: {got} for {f}");
        }
    }

    #[test]
    fn a_straight_knee_gives_a_bounded_estimate() {
        let s = sim_statics(0.09, 0.09);
        let got = s.vertical_force(&[0.3, 0.2, 0.0, 0.0]);
        assert!(got.is_finite() && got.abs() < 100.0, "{got}");
    }

    fn run_of(rows: &[(f64, f64, f64)], l1: f64, l2: f64, axes: (f64, f64, f64)) -> Run {
        let mut joints = Vec::new();
        let mut truth = Vec::new();
        for &(h, k, f) in rows {
            let (th, tk) = torques(h, k, l1, l2, f);
            let (ha, ka, ts) = axes;
            joints.extend([ts * ha * th, ts * ka * tk, ha * h, ka * k]);
            truth.push(f);
        }
        Run {
            truth,
            joints,
            ..Run::default()
        }
    }

    fn gait() -> Vec<(f64, f64, f64)> {
        (0..200)
            .map(|i| {
                let p = i as f64 * 0.1;
                (
                    0.7 + 0.3 * p.sin(),
                    -1.6 + 0.25 * (1.3 * p).cos(),
                    8.0 + 6.0 * p.sin().max(0.0),
                )
            })
            .collect()
    }

    #[test]
    fn the_fit_finds_the_lengths_and_the_axes_of_a_leg_that_counts_the_other_way() {
        let run = run_of(&gait(), 0.12, 0.15, (-1.0, 1.0, -1.0));
        let s = fit(&[(&run, 0, 200)], 1, |_, v| v, None).unwrap().unwrap();
        assert!(s.fitted);
        // The hip counted the other way and the knee not: seen from the leg's other side,
        // the knee is the one that counts the other way.
        assert_eq!((s.knee_axis, s.torque_sign), (-1.0, -1.0));
        // The ratio grid's step is 2.3 %: the lengths land within it.
        assert!((s.geometry.thigh - 0.12).abs() < 0.03 * 0.12, "{s:?}");
        assert!((s.geometry.shank - 0.15).abs() < 0.03 * 0.15, "{s:?}");
    }

    #[test]
    fn given_lengths_are_kept_and_checked() {
        let run = run_of(&gait(), 0.09, 0.09, (1.0, 1.0, 1.0));
        let g = LegGeometry {
            thigh: 0.09,
            shank: 0.09,
        };
        let s = fit(&[(&run, 0, 200)], 1, |_, v| v, Some(g))
            .unwrap()
            .unwrap();
        assert_eq!((s.geometry, s.fitted, s.torque_sign), (g, false, 1.0));
        let bad = LegGeometry {
            thigh: -0.1,
            shank: 0.09,
        };
        let e = fit(&[(&run, 0, 200)], 1, |_, v| v, Some(bad)).unwrap_err();
        assert!(
            e.to_string().contains("thigh") && e.to_string().contains("-0.1"),
            "{e}"
        );
    }

    #[test]
    fn runs_without_joints_fit_nothing() {
        let run = Run {
            truth: vec![1.0; 10],
            ..Run::default()
        };
        assert!(fit(&[(&run, 0, 10)], 1, |_, v| v, None).unwrap().is_none());
    }
}

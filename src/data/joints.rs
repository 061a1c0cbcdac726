//! Each leg's sagittal joints as a log names them: the Hip2 and Knee torque and angle
//! columns the physics baseline reads (`crate::sensor::physics`), found by name whatever
//! the mapping chose as inputs.
//!
//! A column is a leg's joint by [`legs::classify`]; it is a torque when one of its tokens is
//! `tau`, `torque`, `effort` or `tauest`, an angle when one is `q`, `pos`, `position`,
//! `angle` or `theta` (so `FL_hip2_q`, `FR_thigh_q`, `LF_HFE_position`, but not `FL_knee_dq`).
//! A motor current is not a torque in N·m and is not read.

use super::legs::{self, Joint, Leg};
use super::table::Table;
use crate::error::Result;

/// What a column measures, for the physics baseline.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Quantity {
    Torque,
    Angle,
}

fn quantity(name: &str) -> Option<Quantity> {
    let lower = name.to_lowercase();
    let tokens = lower.split(|c: char| !c.is_alphanumeric());
    let mut out = None;
    for t in tokens {
        match t {
            "tau" | "torque" | "effort" | "tauest" => out = Some(Quantity::Torque),
            "q" | "pos" | "position" | "angle" | "theta" => out = Some(Quantity::Angle),
            _ => {}
        }
    }
    out
}

/// One leg's Hip2 and Knee torques and angles, raw (N·m, rad).
#[derive(Debug, Clone, PartialEq)]
pub struct LegJoints {
    /// The leg.
    pub leg: Leg,
    /// The columns: Hip2 torque, Knee torque, Hip2 angle, Knee angle.
    pub names: [String; 4],
    /// T × 4, in the order of `names`.
    pub values: Vec<f64>,
}

impl LegJoints {
    /// Rows `start .. end`.
    pub fn slice(&self, start: usize, end: usize) -> Self {
        Self {
            leg: self.leg,
            names: self.names.clone(),
            values: self.values[start * 4..end * 4].to_vec(),
        }
    }
}

/// For each leg whose four columns the header names (exactly one each), their indices in
/// the order of [`LegJoints::names`].
pub fn find(header: &[String]) -> Vec<(Leg, [usize; 4])> {
    let wanted = [
        (Joint::Hip2, Quantity::Torque),
        (Joint::Knee, Quantity::Torque),
        (Joint::Hip2, Quantity::Angle),
        (Joint::Knee, Quantity::Angle),
    ];
    Leg::ALL
        .iter()
        .filter_map(|&leg| {
            let mut cols = [0; 4];
            for (slot, (joint, q)) in cols.iter_mut().zip(wanted) {
                let mut hits = header.iter().enumerate().filter(|(_, n)| {
                    let c = legs::classify(n);
                    c.leg == Some(leg) && c.joint == Some(joint) && quantity(n) == Some(q)
                });
                let (first, _) = hits.next()?;
                if hits.next().is_some() {
                    return None;
                }
                *slot = first;
            }
            Some((leg, cols))
        })
        .collect()
}

impl Table {
    /// The legs whose sagittal joints this table names ([`find`]), with their values.
    pub fn leg_joints(&self) -> Result<Vec<LegJoints>> {
        find(&self.header)
            .into_iter()
            .map(|(leg, cols)| {
                Ok(LegJoints {
                    leg,
                    names: cols.map(|c| self.header[c].clone()),
                    values: self.matrix(&cols)?,
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn the_simulators_and_unitrees_names_are_found_and_a_velocity_is_not_an_angle() {
        let h = names(&[
            "t",
            "FL_hip2_tau",
            "FL_knee_tau",
            "FL_hip2_q",
            "FL_knee_dq",
            "FL_knee_q",
            "RR_thigh_tau",
            "RR_calf_tau",
            "RR_thigh_q",
            "RR_calf_q",
            "FR_knee_tau",
        ]);
        let found = find(&h);
        assert_eq!(
            found,
            vec![(Leg::FL, [1, 2, 3, 5]), (Leg::HR, [6, 7, 8, 9])]
        );
    }

    #[test]
    fn a_leg_with_two_candidates_for_a_joint_is_left_out() {
        let h = names(&[
            "FL_hip2_tau",
            "FL_knee_tau",
            "FL_hip2_q",
            "FL_knee_q",
            "FL_knee_angle",
        ]);
        assert!(find(&h).is_empty());
    }
}

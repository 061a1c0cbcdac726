//! The gait: four coupled phase oscillators locked into a trot, foot trajectories in the
//! sagittal plane, and two-link inverse kinematics to Hip2 / Knee targets.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Phase offsets of the trot, legs FL, FR, HL, HR: diagonals (FL+HR, FR+HL) in phase,
/// the two pairs half a cycle apart.
pub const TROT: [f64; 4] = [0.0, PI, PI, 0.0];

/// Gait parameters.
///
/// | Name | Default | Meaning |
/// |---|---|---|
/// | `frequency` | 1.0 Hz | stepping frequency (gait cycles per second) |
/// | `stride` | 0.06 m | foot travel during stance |
/// | `lift` | 0.025 m | foot lift at mid-swing |
/// | `duty` | 0.65 | commanded fraction of a cycle in stance |
/// | `height` | 0.13 m | hip height above the ground in stance |
/// | `coupling` | 4.0 1/s | oscillator coupling strength |
/// | `variation` | 0.03 | seeded per-run relative spread of frequency and stride |
/// | `drift` | 0.03 | relative amplitude of the slow drift within a run |
/// | `drift_period` | 45 s | period of that drift |
/// | `steering` | 6.0 /rad | left/right stride asymmetry per radian of yaw (heading keeping) |
/// | `lean` | 0.7 | fraction of the slope compensated by stepping the feet back uphill (forward downhill) |
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct GaitParams {
    /// Gait cycles per second.
    pub frequency: f64,
    /// Stance stroke (m).
    pub stride: f64,
    /// Swing lift (m).
    pub lift: f64,
    /// Commanded duty factor.
    pub duty: f64,
    /// Hip height (m).
    pub height: f64,
    /// Oscillator coupling (1/s).
    pub coupling: f64,
    /// Per-run relative variation.
    pub variation: f64,
    /// Relative drift amplitude.
    pub drift: f64,
    /// Drift period (s).
    pub drift_period: f64,
    /// Stride asymmetry per radian of yaw, for keeping the heading.
    pub steering: f64,
    /// Fraction of the slope's lean compensated by stepping the feet back uphill.
    pub lean: f64,
}

impl Default for GaitParams {
    fn default() -> Self {
        Self {
            frequency: 1.0,
            stride: 0.06,
            lift: 0.025,
            duty: 0.65,
            height: 0.13,
            coupling: 4.0,
            variation: 0.03,
            drift: 0.03,
            drift_period: 45.0,
            lean: 0.7,
            steering: 6.0,
        }
    }
}

/// Four phase oscillators, dφᵢ/dt = 2πf + k Σⱼ sin(φⱼ − φᵢ − (Δⱼ − Δᵢ)).
#[derive(Debug, Clone, PartialEq)]
pub struct Cpg {
    /// Phases (rad), wrapped to [0, 2π).
    pub phase: [f64; 4],
}

impl Cpg {
    /// Starts at the trot pattern perturbed by `jitter` (rad per leg).
    pub fn new(jitter: [f64; 4]) -> Self {
        let mut phase = [0.0; 4];
        for i in 0..4 {
            phase[i] = (TROT[i] + jitter[i]).rem_euclid(2.0 * PI);
        }
        Self { phase }
    }

    /// Euler step of `dt` at frequency `f` with coupling `k`.
    pub fn step(&mut self, dt: f64, f: f64, k: f64) {
        let old = self.phase;
        for i in 0..4 {
            let mut c = 0.0;
            for j in 0..4 {
                if i != j {
                    c += libm::sin(old[j] - old[i] - (TROT[j] - TROT[i]));
                }
            }
            self.phase[i] = (old[i] + dt * (2.0 * PI * f + k * c)).rem_euclid(2.0 * PI);
        }
    }
}

/// Foot target (x forward, y up) relative to the hip for a phase in [0, 2π).
/// Stance (first `duty` of the cycle): the foot slides back from +stride/2 to −stride/2
/// on the ground; swing: it returns forward on a smooth arc.
pub fn foot_target(phase: f64, stride: f64, lift: f64, duty: f64, height: f64) -> (f64, f64) {
    let s = phase / (2.0 * PI);
    if s < duty {
        let u = s / duty;
        (stride * (0.5 - u), -height)
    } else {
        let u = (s - duty) / (1.0 - duty);
        let smooth = u * u * (3.0 - 2.0 * u);
        (stride * (smooth - 0.5), -height + lift * libm::sin(PI * u))
    }
}

/// Two-link IK in the sagittal plane: (Hip2, Knee) angles placing the foot at (x, y)
/// relative to the hip, knee pointing forward (Knee ≤ 0). Unreachable targets are pulled
/// onto the workspace boundary.
pub fn leg_ik(x: f64, y: f64, l1: f64, l2: f64) -> (f64, f64) {
    let d = libm::sqrt(x * x + y * y).clamp((l1 - l2).abs() + 1e-6, l1 + l2 - 1e-6);
    let c = ((d * d - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)).clamp(-1.0, 1.0);
    let knee = -libm::acos(c);
    let phi = libm::atan2(x, -y);
    let hip = phi - libm::atan2(l2 * libm::sin(knee), l1 + l2 * libm::cos(knee));
    (hip, knee)
}

/// Forward kinematics of [`leg_ik`]'s convention.
pub fn leg_fk(hip: f64, knee: f64, l1: f64, l2: f64) -> (f64, f64) {
    (
        l1 * libm::sin(hip) + l2 * libm::sin(hip + knee),
        -l1 * libm::cos(hip) - l2 * libm::cos(hip + knee),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ik_inverts_fk() {
        for (x, y) in [(0.0, -0.13), (0.03, -0.12), (-0.03, -0.14), (0.01, -0.1)] {
            let (h, k) = leg_ik(x, y, 0.09, 0.09);
            assert!(k <= 0.0);
            let (fx, fy) = leg_fk(h, k, 0.09, 0.09);
            assert!(
                (fx - x).abs() < 1e-12 && (fy - y).abs() < 1e-12,
                "{x} {y}: {fx} {fy}"
            );
        }
    }

    #[test]
    fn cpg_locks_into_a_trot() {
        let mut c = Cpg::new([0.3, -0.4, 0.2, 0.5]);
        for _ in 0..20_000 {
            c.step(0.002, 1.0, 4.0);
        }
        let d = |a: f64, b: f64| libm::sin(a - b).abs() + (1.0 - libm::cos(a - b)).abs();
        assert!(d(c.phase[0], c.phase[3]) < 1e-6, "diagonal FL/HR");
        assert!(d(c.phase[1], c.phase[2]) < 1e-6, "diagonal FR/HL");
        assert!(
            (libm::cos(c.phase[0] - c.phase[1]) + 1.0).abs() < 1e-6,
            "pairs anti-phase"
        );
    }

    #[test]
    fn stance_is_on_the_ground_and_moves_back() {
        let (x0, y0) = foot_target(0.0, 0.06, 0.02, 0.6, 0.13);
        let (x1, y1) = foot_target(0.59 * 2.0 * PI, 0.06, 0.02, 0.6, 0.13);
        assert_eq!(y0, -0.13);
        assert_eq!(y1, -0.13);
        assert!(x0 > x1);
        let (_, ym) = foot_target(0.8 * 2.0 * PI, 0.06, 0.02, 0.6, 0.13);
        assert!(ym > -0.13);
    }
}

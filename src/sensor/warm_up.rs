//! What a run's first samples are for: dropped while the reservoir forgets its zero start
//! (Table 1's washout), or scored after the run's opening gait cycle was played into the
//! reservoir first (a run too short to spare a washout: a force-plate trial of 5 s).

use serde::{Deserialize, Serialize};
use ts_rs::TS;

/// How each run (a log, or one run of a log) starts.
///
/// | Name | Meaning |
/// |---|---|
/// | `auto` (default) | `washout` where it takes at most a quarter of the run, `replay` where it would take more |
/// | `washout` | the first `washout` samples of each run are stepped but neither learned nor scored (Table 1) |
/// | `replay` | the run's opening gait cycle is played into the reservoir until `washout` steps have run; every sample is learned and scored |
///
/// Replay is offline only: on the robot the reservoir runs on from its start, and
/// `predict` and the C step start from a zero state as the robot does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, TS)]
#[serde(rename_all = "snake_case")]
pub enum WarmUp {
    /// `Washout` where the washout takes at most a quarter of the run, else `Replay`.
    #[default]
    Auto,
    /// The first `washout` samples of each run are dropped.
    Washout,
    /// The run's opening cycle primes the reservoir; no sample is dropped.
    Replay,
}

/// A run shorter than this many washouts is primed under [`WarmUp::Auto`].
pub const AUTO_RUNS_PER_WASHOUT: usize = 4;

/// The warm-up of a configuration, applied to runs of a given length.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WarmUpRule {
    /// The mode.
    pub mode: WarmUp,
    /// Steps before a state counts (dropped samples, or replayed ones).
    pub washout: usize,
}

impl WarmUpRule {
    /// Whether a run of `len` samples is primed by replaying its opening cycle.
    pub fn primes(&self, len: usize) -> bool {
        self.washout > 0
            && match self.mode {
                WarmUp::Washout => false,
                WarmUp::Replay => true,
                WarmUp::Auto => len < AUTO_RUNS_PER_WASHOUT * self.washout,
            }
    }

    /// The first rows of a run of `len` samples that are neither learned nor scored.
    pub fn skipped(&self, len: usize) -> usize {
        if self.primes(len) {
            0
        } else {
            self.washout.min(len)
        }
    }

    /// What is played into the reservoir before a run whose (normalised) inputs are
    /// `inputs`, `width` a row: its opening cycle ([`opening_cycle`]) repeated until at
    /// least `washout` steps, ending on a whole cycle so the run starts at the phase it
    /// opened with. Empty where the run is not primed.
    pub fn priming(&self, inputs: &[f64], width: usize) -> Vec<f64> {
        let len = inputs.len() / width.max(1);
        if width == 0 || len == 0 || !self.primes(len) {
            return Vec::new();
        }
        let cycle = opening_cycle(inputs, width);
        let reps = self.washout.div_ceil(cycle);
        inputs[..cycle * width].repeat(reps)
    }
}

/// The length of a run's opening cycle, in samples: the lag at which its inputs best repeat
/// (the first peak of their mean autocorrelation, after its first dip below zero, within
/// 80 % of the highest), searched up to half the run. A run with no such lag (too short,
/// or not periodic) plays its first half.
pub fn opening_cycle(inputs: &[f64], width: usize) -> usize {
    let len = inputs.len() / width.max(1);
    let half = len / 2;
    if width == 0 || half < 2 {
        return len.max(1);
    }
    let mut mean = vec![0.0; width];
    for row in inputs.chunks_exact(width) {
        for (m, v) in mean.iter_mut().zip(row) {
            *m += v / len as f64;
        }
    }
    let mut var = vec![0.0; width];
    for row in inputs.chunks_exact(width) {
        for ((s, v), m) in var.iter_mut().zip(row).zip(&mean) {
            *s += (v - m) * (v - m);
        }
    }
    let varying: Vec<usize> = (0..width).filter(|&c| var[c] > 0.0).collect();
    if varying.is_empty() {
        return half;
    }
    // Mean over varying columns of the normalised autocorrelation at `lag`.
    let r = |lag: usize| {
        let mut sum = 0.0;
        for &c in &varying {
            let mut s = 0.0;
            for t in 0..len - lag {
                s += (inputs[t * width + c] - mean[c]) * (inputs[(t + lag) * width + c] - mean[c]);
            }
            sum += s / var[c] * len as f64 / (len - lag) as f64;
        }
        sum / varying.len() as f64
    };
    let rs: Vec<f64> = (0..=half)
        .map(|lag| if lag == 0 { 1.0 } else { r(lag) })
        .collect();
    let Some(dip) = rs.iter().position(|&v| v < 0.0) else {
        return half;
    };
    let best = rs[dip..].iter().copied().fold(f64::NEG_INFINITY, f64::max);
    // Repeating at all: the best lag correlates clearly.
    if best <= 0.3 {
        return half;
    }
    // The fundamental, not a multiple of it: the first peak nearly as high as the best.
    (dip..=half)
        .find(|&l| {
            rs[l] >= 0.8 * best && rs[l] >= rs[l - 1] && rs.get(l + 1).is_none_or(|&n| rs[l] >= n)
        })
        .unwrap_or(half)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gait(len: usize, period: f64) -> Vec<f64> {
        (0..len)
            .flat_map(|t| {
                let p = std::f64::consts::TAU * t as f64 / period;
                [p.sin(), (p + 1.0).sin().max(0.0), (2.0 * p).cos()]
            })
            .collect()
    }

    #[test]
    fn the_opening_cycle_is_the_gait_period() {
        assert_eq!(opening_cycle(&gait(100, 20.0), 3), 20);
        assert_eq!(opening_cycle(&gait(300, 37.0), 3), 37);
    }

    #[test]
    fn a_run_without_a_cycle_plays_its_first_half() {
        let ramp: Vec<f64> = (0..60).map(|t| t as f64).collect();
        assert_eq!(opening_cycle(&ramp, 1), 30);
        assert_eq!(opening_cycle(&[1.0; 40], 2), 10);
        assert_eq!(opening_cycle(&[1.0, 2.0, 3.0], 1), 3);
    }

    #[test]
    fn auto_drops_the_washout_of_long_runs_and_primes_short_ones() {
        let rule = WarmUpRule {
            mode: WarmUp::Auto,
            washout: 100,
        };
        assert_eq!(rule.skipped(400), 100);
        assert_eq!(rule.skipped(399), 0);
        assert_eq!(rule.skipped(50), 0);
        let washout = WarmUpRule {
            mode: WarmUp::Washout,
            ..rule
        };
        assert_eq!(washout.skipped(50), 50);
        let none = WarmUpRule { washout: 0, ..rule };
        assert!(!none.primes(10));
        assert!(none.priming(&gait(10, 5.0), 3).is_empty());
    }

    #[test]
    fn priming_repeats_whole_cycles_up_to_the_washout() {
        let rule = WarmUpRule {
            mode: WarmUp::Replay,
            washout: 100,
        };
        let run = gait(100, 20.0);
        let p = rule.priming(&run, 3);
        assert_eq!(p.len(), 100 * 3);
        assert_eq!(&p[..60], &run[..60]);
        assert_eq!(&p[60..120], &run[..60]);
        let odd = gait(90, 30.0);
        let p = WarmUpRule {
            washout: 100,
            ..rule
        }
        .priming(&odd, 3);
        assert_eq!(p.len(), 4 * 30 * 3, "four whole cycles cover 100 steps");
    }
}

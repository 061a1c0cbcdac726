//! Sensor faults: input channels that read nothing over a range of samples.
//!
//! The default [`FaultMode::Dead`] sets the *normalised* input to 0, the paper's
//! "unavailability of the sensory signals": with min–max scaling 0 is the bottom of the
//! training range, what a disconnected current sensor reads, and it carries no
//! information about the gait.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha12Rng as StdRng;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// What a failed channel reads.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case", tag = "mode")]
pub enum FaultMode {
    /// Reads 0 (normalised units).
    #[default]
    Dead,
    /// Holds the last value before the fault.
    Stuck,
    /// Reads uniform noise in [0, 1] (normalised units), seeded.
    Noisy {
        /// Seed of the noise.
        seed: u64,
    },
}

/// Channels `channels` fail over samples `start .. end`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FaultWindow {
    /// Input column indices.
    pub channels: Vec<usize>,
    /// First faulty sample.
    pub start: usize,
    /// One past the last faulty sample.
    pub end: usize,
    /// What the channels read.
    #[serde(default)]
    pub mode: FaultMode,
}

/// Applies faults to T × width row-major inputs, in place.
pub fn apply(inputs: &mut [f64], width: usize, windows: &[FaultWindow]) -> Result<()> {
    if width == 0 {
        return Ok(());
    }
    let t = inputs.len() / width;
    for w in windows {
        if let Some(&c) = w.channels.iter().find(|&&c| c >= width) {
            return Err(Error::param(
                "fault channel",
                c,
                format!("inputs have {width} channels"),
            ));
        }
        if w.start > w.end {
            return Err(Error::param(
                "fault start",
                w.start,
                format!("is after its end {}", w.end),
            ));
        }
        let (s, e) = (w.start.min(t), w.end.min(t));
        let mut rng = match w.mode {
            FaultMode::Noisy { seed } => Some(StdRng::seed_from_u64(seed)),
            _ => None,
        };
        for &c in &w.channels {
            let held = if s > 0 {
                inputs[(s - 1) * width + c]
            } else {
                0.0
            };
            for r in s..e {
                inputs[r * width + c] = match (&w.mode, rng.as_mut()) {
                    (FaultMode::Dead, _) => 0.0,
                    (FaultMode::Stuck, _) => held,
                    (FaultMode::Noisy { .. }, Some(g)) => g.random(),
                    (FaultMode::Noisy { .. }, None) => 0.0,
                };
            }
        }
    }
    Ok(())
}

/// The paper's training schedule: every `period` samples the channel group of the next
/// leg in turn fails for `length` samples, never two groups at once. The first fault
/// starts at `period − length`, so every sequence begins healthy.
pub fn schedule(
    samples: usize,
    groups: &[Vec<usize>],
    period: usize,
    length: usize,
    mode: FaultMode,
) -> Result<Vec<FaultWindow>> {
    if period == 0 || length == 0 || length > period {
        return Err(Error::param(
            "fault length",
            length,
            format!("must be between 1 and the period ({period})"),
        ));
    }
    if groups.is_empty() {
        return Ok(Vec::new());
    }
    let mut out = Vec::new();
    let mut k = 0;
    let mut start = period - length;
    while start < samples {
        out.push(FaultWindow {
            channels: groups[k % groups.len()].clone(),
            start,
            end: (start + length).min(samples),
            mode,
        });
        k += 1;
        start += period;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn modes_do_what_they_say() {
        let mut x: Vec<f64> = (0..20).map(|v| v as f64).collect(); // 10 rows × 2
        apply(
            &mut x,
            2,
            &[FaultWindow {
                channels: vec![1],
                start: 3,
                end: 6,
                mode: FaultMode::Dead,
            }],
        )
        .unwrap();
        assert_eq!(&x[6..12], &[6.0, 0.0, 8.0, 0.0, 10.0, 0.0]);
        let mut y: Vec<f64> = (0..20).map(|v| v as f64).collect();
        apply(
            &mut y,
            2,
            &[FaultWindow {
                channels: vec![0],
                start: 3,
                end: 5,
                mode: FaultMode::Stuck,
            }],
        )
        .unwrap();
        assert_eq!(y[6], 4.0);
        assert_eq!(y[8], 4.0);
        assert_eq!(y[10], 10.0);
        let mut z = vec![5.0; 20];
        apply(
            &mut z,
            2,
            &[FaultWindow {
                channels: vec![0],
                start: 0,
                end: 10,
                mode: FaultMode::Noisy { seed: 1 },
            }],
        )
        .unwrap();
        assert!(z.iter().step_by(2).all(|v| (0.0..1.0).contains(v)));
        assert!(
            apply(
                &mut z,
                2,
                &[FaultWindow {
                    channels: vec![2],
                    start: 0,
                    end: 1,
                    mode: FaultMode::Dead
                }]
            )
            .is_err()
        );
    }

    #[test]
    fn schedule_takes_legs_in_turn_never_overlapping() {
        let groups = vec![vec![0, 1], vec![2, 3], vec![4, 5], vec![6, 7]];
        let s = schedule(2600, &groups, 500, 100, FaultMode::Dead).unwrap();
        assert_eq!(s.len(), 5);
        assert_eq!((s[0].start, s[0].end), (400, 500));
        assert_eq!(s[1].channels, vec![2, 3]);
        assert_eq!(s[4].channels, vec![0, 1]);
        for w in s.windows(2) {
            assert!(w[0].end <= w[1].start);
        }
        assert!(schedule(10, &groups, 100, 200, FaultMode::Dead).is_err());
    }
}

//! Sensor faults: input channels that stop telling the truth over a range of samples.
//!
//! Each [`FaultKind`] is one physical story of a broken sensor. The values a faulty channel
//! reads are given in the reservoir's *normalised* units by [`FaultLevels`], which the
//! fitted input scaling provides ([`Normalizer::fault_levels`]), so "reads zero" means
//! 0 N·m (or 0 mA) whatever the scaling.
//!
//! [`Normalizer::fault_levels`]: crate::data::normalize::Normalizer::fault_levels

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha12Rng as StdRng;
use serde::{Deserialize, Serialize};
use ts_rs::TS;

use crate::error::{Error, Result};

/// What a failed channel reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default, TS)]
#[serde(rename_all = "snake_case")]
pub enum FaultKind {
    /// The physical value 0 (0 N·m, 0 mA): what a disconnected torque or current sensor
    /// reports. echoleg's default.
    #[default]
    Zero,
    /// The bottom of the training range (normalised 0 under min–max scaling): a sensor
    /// pinned at its rail. echoleg's only kind before model-file version 2.
    #[serde(alias = "dead")]
    Minimum,
    /// Holds the last value read before the fault: a stalled bus or a frozen driver.
    #[serde(alias = "stuck")]
    Frozen,
    /// Uniform noise over the training range, seeded: a loose connector.
    Noisy,
    /// No reading at all: the channel is imputed with its training mean, so it carries no
    /// gait information and no false signal.
    Missing,
}

impl FaultKind {
    /// Every kind, the default first.
    pub const ALL: [FaultKind; 5] = [
        FaultKind::Zero,
        FaultKind::Minimum,
        FaultKind::Frozen,
        FaultKind::Noisy,
        FaultKind::Missing,
    ];

    /// The name used in files, the CLI and the page.
    pub fn name(self) -> &'static str {
        match self {
            FaultKind::Zero => "zero",
            FaultKind::Minimum => "minimum",
            FaultKind::Frozen => "frozen",
            FaultKind::Noisy => "noisy",
            FaultKind::Missing => "missing",
        }
    }

    /// One line on what the kind means physically (shown by the page and the CLI).
    pub fn meaning(self) -> &'static str {
        match self {
            FaultKind::Zero => "reads 0 N·m, as a disconnected torque or current sensor does",
            FaultKind::Minimum => "reads the lowest training value, as a sensor stuck at its rail",
            FaultKind::Frozen => "holds its last reading, as a stalled bus or driver",
            FaultKind::Noisy => "reads random values over its training range (loose connector)",
            FaultKind::Missing => "gives no reading; the input is replaced by its training mean",
        }
    }

    /// Every kind with its meaning, the default first.
    pub fn catalogue() -> Vec<FaultKindInfo> {
        Self::ALL
            .map(|k| FaultKindInfo {
                name: k,
                meaning: k.meaning(),
                default: k == Self::default(),
            })
            .to_vec()
    }
}

/// A fault kind as the page and the CLI list it.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct FaultKindInfo {
    /// The kind; its JSON is [`FaultKind::name`].
    pub name: FaultKind,
    /// [`FaultKind::meaning`].
    pub meaning: &'static str,
    /// Whether it is the default.
    pub default: bool,
}

/// What each input channel reads under a fault, in normalised units.
#[derive(Debug, Clone, PartialEq)]
pub struct FaultLevels {
    /// The physical value 0.
    pub zero: Vec<f64>,
    /// The training minimum.
    pub minimum: Vec<f64>,
    /// The training maximum (the top of the noise).
    pub maximum: Vec<f64>,
    /// The training mean.
    pub mean: Vec<f64>,
}

impl FaultLevels {
    /// Min–max levels for `width` channels whose training data span [0, 1] and whose
    /// physical 0 is unknown: 0 is taken as the minimum (tests and code-built data).
    pub fn unit(width: usize) -> Self {
        Self {
            zero: vec![0.0; width],
            minimum: vec![0.0; width],
            maximum: vec![1.0; width],
            mean: vec![0.5; width],
        }
    }

    fn width(&self) -> usize {
        self.zero.len()
    }
}

/// A seeded source of what faulty channels read, one value at a time (batch and live
/// alike, so that both give the same readings).
#[derive(Debug, Clone)]
pub struct FaultReader {
    noise: StdRng,
}

impl FaultReader {
    /// Noise seeded by `seed`.
    pub fn new(seed: u64) -> Self {
        Self {
            noise: StdRng::seed_from_u64(seed),
        }
    }

    /// What channel `c` reads under `kind`, with `held` the last healthy reading.
    pub fn read(&mut self, kind: FaultKind, levels: &FaultLevels, c: usize, held: f64) -> f64 {
        match kind {
            FaultKind::Zero => levels.zero[c],
            FaultKind::Minimum => levels.minimum[c],
            FaultKind::Frozen => held,
            FaultKind::Noisy => {
                let u: f64 = self.noise.random();
                levels.minimum[c] + u * (levels.maximum[c] - levels.minimum[c])
            }
            FaultKind::Missing => levels.mean[c],
        }
    }
}

/// What faults a model saw in training, as its file records it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case", tag = "schedule")]
pub enum TrainingFaults {
    /// Healthy inputs only.
    #[default]
    None,
    /// The paper's schedule ([`schedule`]) with channels reading `kind`.
    Paper {
        /// What the faulty channels read.
        kind: FaultKind,
        /// Samples from one fault to the next.
        period: usize,
        /// Samples each fault lasts.
        length: usize,
    },
    /// Not recorded: a model file before version 2 (whose faults, if any, read the
    /// training minimum).
    Unrecorded,
}

impl TrainingFaults {
    /// The windows this record puts on the first `samples` rows of a log with these input
    /// columns: the paper's schedule over their legs ([`crate::data::legs::fault_groups`]),
    /// or none.
    pub fn windows(&self, samples: usize, input_names: &[String]) -> Result<Vec<FaultWindow>> {
        match *self {
            TrainingFaults::Paper {
                kind,
                period,
                length,
            } => schedule(
                samples,
                &crate::data::legs::fault_groups(input_names),
                period,
                length,
                kind,
            ),
            TrainingFaults::None | TrainingFaults::Unrecorded => Ok(Vec::new()),
        }
    }
}

/// Channels `channels` fail over samples `start .. end`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
pub struct FaultWindow {
    /// Input column indices.
    pub channels: Vec<usize>,
    /// First faulty sample.
    pub start: usize,
    /// One past the last faulty sample.
    pub end: usize,
    /// What the channels read.
    #[serde(default)]
    pub kind: FaultKind,
    /// Seed of the noise ([`FaultKind::Noisy`] only).
    #[serde(default)]
    pub seed: u64,
}

/// Applies faults to T × width row-major normalised inputs, in place, reading the levels
/// of `levels`. A frozen channel holds the value before its window (its training mean when
/// the window starts at sample 0).
pub fn apply(
    inputs: &mut [f64],
    width: usize,
    windows: &[FaultWindow],
    levels: &FaultLevels,
) -> Result<()> {
    if width == 0 {
        return Ok(());
    }
    if levels.width() != width {
        return Err(Error::Shape(format!(
            "fault levels for {} channels, inputs have {width}",
            levels.width()
        )));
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
        let mut reader = FaultReader::new(w.seed);
        let held: Vec<f64> = w
            .channels
            .iter()
            .map(|&c| match s {
                0 => levels.mean[c],
                _ => inputs[(s - 1) * width + c],
            })
            .collect();
        for r in s..e {
            for (&c, &h) in w.channels.iter().zip(&held) {
                inputs[r * width + c] = reader.read(w.kind, levels, c, h);
            }
        }
    }
    Ok(())
}

/// The paper's training schedule: every `period` samples the channel group of the next
/// leg in turn fails for `length` samples, never two groups at once. The first fault
/// starts at `period − length`, so every sequence begins healthy. Window k's noise has
/// seed k.
pub fn schedule(
    samples: usize,
    groups: &[Vec<usize>],
    period: usize,
    length: usize,
    kind: FaultKind,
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
            kind,
            seed: k as u64,
        });
        k += 1;
        start += period;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn window(channels: Vec<usize>, start: usize, end: usize, kind: FaultKind) -> FaultWindow {
        FaultWindow {
            channels,
            start,
            end,
            kind,
            seed: 1,
        }
    }

    #[test]
    fn kinds_read_what_they_say() {
        let levels = FaultLevels {
            zero: vec![0.3, 0.6],
            minimum: vec![0.0, 0.1],
            maximum: vec![1.0, 0.2],
            mean: vec![0.5, 0.15],
        };
        let rows = || -> Vec<f64> { (0..20).map(|v| v as f64).collect() }; // 10 rows × 2
        let mut x = rows();
        apply(
            &mut x,
            2,
            &[window(vec![1], 3, 6, FaultKind::Zero)],
            &levels,
        )
        .unwrap();
        assert_eq!(&x[6..14], &[6.0, 0.6, 8.0, 0.6, 10.0, 0.6, 12.0, 13.0]);
        let mut x = rows();
        apply(
            &mut x,
            2,
            &[window(vec![1], 3, 4, FaultKind::Minimum)],
            &levels,
        )
        .unwrap();
        assert_eq!(x[7], 0.1);
        let mut x = rows();
        apply(
            &mut x,
            2,
            &[window(vec![0], 3, 5, FaultKind::Frozen)],
            &levels,
        )
        .unwrap();
        assert_eq!((x[6], x[8], x[10]), (4.0, 4.0, 10.0));
        let mut x = rows();
        apply(
            &mut x,
            2,
            &[window(vec![0], 0, 2, FaultKind::Frozen)],
            &levels,
        )
        .unwrap();
        assert_eq!((x[0], x[2]), (0.5, 0.5));
        let mut x = rows();
        apply(
            &mut x,
            2,
            &[window(vec![1], 0, 10, FaultKind::Missing)],
            &levels,
        )
        .unwrap();
        assert!(x.iter().skip(1).step_by(2).all(|v| *v == 0.15));
        let mut z = vec![5.0; 20];
        apply(
            &mut z,
            2,
            &[window(vec![1], 0, 10, FaultKind::Noisy)],
            &levels,
        )
        .unwrap();
        let noise: Vec<f64> = z.iter().skip(1).step_by(2).copied().collect();
        assert!(noise.iter().all(|v| (0.1..0.2).contains(v)));
        assert!(noise.windows(2).any(|p| p[0] != p[1]));
        let mut again = vec![5.0; 20];
        apply(
            &mut again,
            2,
            &[window(vec![1], 0, 10, FaultKind::Noisy)],
            &levels,
        )
        .unwrap();
        assert_eq!(z, again, "the same seed reads the same noise");
        assert!(
            apply(
                &mut z,
                2,
                &[window(vec![2], 0, 1, FaultKind::Zero)],
                &levels
            )
            .is_err()
        );
        assert!(apply(&mut z, 2, &[], &FaultLevels::unit(3)).is_err());
    }

    #[test]
    fn names_round_trip_and_old_names_load() {
        let parse = |name: &str| serde_json::from_str::<FaultKind>(&format!("\"{name}\""));
        for k in FaultKind::ALL {
            assert_eq!(parse(k.name()).unwrap(), k);
            let json = serde_json::to_string(&k).unwrap();
            assert_eq!(json, format!("\"{}\"", k.name()));
        }
        assert_eq!(parse("dead").unwrap(), FaultKind::Minimum);
        let old: FaultWindow =
            serde_json::from_str(r#"{"channels":[0],"start":1,"end":2,"kind":"stuck"}"#).unwrap();
        assert_eq!(old.kind, FaultKind::Frozen);
        let e = parse("broken").unwrap_err().to_string();
        assert!(e.contains("broken") && e.contains("missing"), "{e}");
    }

    #[test]
    fn schedule_takes_legs_in_turn_never_overlapping() {
        let groups = vec![vec![0, 1], vec![2, 3], vec![4, 5], vec![6, 7]];
        let s = schedule(2600, &groups, 500, 100, FaultKind::Frozen).unwrap();
        assert_eq!(s.len(), 5);
        assert_eq!((s[0].start, s[0].end), (400, 500));
        assert_eq!(s[1].channels, vec![2, 3]);
        assert_eq!(s[4].channels, vec![0, 1]);
        assert!(s.iter().all(|w| w.kind == FaultKind::Frozen));
        for w in s.windows(2) {
            assert!(w[0].end <= w[1].start);
        }
        assert!(schedule(10, &groups, 100, 200, FaultKind::Zero).is_err());
    }
}

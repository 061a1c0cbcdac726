//! Stance and swing from a force: what controllers and state estimators consume. The
//! measured force is in contact above a fixed share of its training span; the estimate
//! through a threshold with hysteresis chosen on training rows. Scored per sample
//! (precision, recall, F1) and per event (touchdown and lift-off timing).

use serde::{Deserialize, Serialize};
use ts_rs::TS;

/// The measured force is in contact above this share of its training span over its
/// training minimum: a foot resting, not the noise of one in the air.
pub const MEASURED_SHARE: f64 = 0.1;

/// Half the hysteresis band of the estimate's trigger, as a share of the training span:
/// an estimate that wavers about the threshold does not chatter.
pub const HYSTERESIS_SHARE: f64 = 0.025;

/// The estimate's thresholds tried on the training rows, as shares of the training span.
pub const THRESHOLD_SHARES: [f64; 8] = [0.05, 0.075, 0.1, 0.125, 0.15, 0.2, 0.25, 0.3];

/// A measured event is matched to the estimate's nearest like event within this many
/// samples (0.5 s at 20 Hz: half a stride), else it counts as missed.
pub const MATCH_SAMPLES: usize = 10;

/// A target's contact trigger, in its own units (newtons for a force).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, TS)]
pub struct ContactThreshold {
    /// The measured force is in contact above this.
    pub measured: f64,
    /// The estimate enters contact above this …
    pub on: f64,
    /// … and leaves it below this.
    pub off: f64,
}

/// How well the estimate's contact follows the measured force's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
pub struct ContactScores {
    /// Share of the samples the estimate calls contact that are.
    pub precision: f64,
    /// Share of the contact samples the estimate calls contact.
    pub recall: f64,
    /// Harmonic mean of precision and recall.
    pub f1: f64,
    /// Mean |estimated − measured| touchdown time over matched touchdowns, ms.
    pub touchdown_ms: Option<f64>,
    /// Mean |estimated − measured| lift-off time over matched lift-offs, ms.
    pub liftoff_ms: Option<f64>,
    /// Measured touchdowns, and how many the estimate matched within
    /// [`MATCH_SAMPLES`].
    pub touchdowns: usize,
    /// Of them, matched.
    pub matched: usize,
    /// The trigger used (original units).
    pub threshold: ContactThreshold,
}

impl ContactThreshold {
    /// The estimate's contact after a sample of value `v`, from contact `now`: on above
    /// `on`, off below `off`, held between.
    pub fn next(&self, now: bool, v: f64) -> bool {
        if now { v >= self.off } else { v > self.on }
    }
}

/// Contact of each sample by `t`'s trigger ([`ContactThreshold::next`]), starting off.
pub fn trigger(values: &[f64], t: &ContactThreshold) -> Vec<bool> {
    let mut state = false;
    values
        .iter()
        .map(|&v| {
            state = t.next(state, v);
            state
        })
        .collect()
}

/// The thresholds of a target whose training values span `lo ..= hi`, with the estimate's
/// chosen from [`THRESHOLD_SHARES`] for the best F1 of `estimate` against `truth` (the
/// training rows, original units); the first on a tie.
pub fn fit(estimate: &[f64], truth: &[f64], lo: f64, hi: f64) -> ContactThreshold {
    let span = (hi - lo).max(0.0);
    let measured = lo + MEASURED_SHARE * span;
    let contact: Vec<bool> = truth.iter().map(|&v| v > measured).collect();
    let mut best: Option<(f64, ContactThreshold)> = None;
    for share in THRESHOLD_SHARES {
        let t = ContactThreshold {
            measured,
            on: lo + (share + HYSTERESIS_SHARE) * span,
            off: lo + (share - HYSTERESIS_SHARE) * span,
        };
        let f1 = counts(&trigger(estimate, &t), &contact).2;
        if best.is_none_or(|(b, _)| f1 > b) {
            best = Some((f1, t));
        }
    }
    best.map_or(
        ContactThreshold {
            measured,
            on: measured,
            off: measured,
        },
        |(_, t)| t,
    )
}

/// [`fit`] for a target that is a force over its training rows (never below 0, not
/// constant), else none: the one rule for which targets get a contact trigger.
pub fn fit_force(estimate: &[f64], truth: &[f64]) -> Option<ContactThreshold> {
    let lo = truth.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = truth.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (lo >= 0.0 && hi > lo).then(|| fit(estimate, truth, lo, hi))
}

/// (precision, recall, F1) of `est` against `truth`; NaN where undefined.
fn counts(est: &[bool], truth: &[bool]) -> (f64, f64, f64) {
    let (mut tp, mut fp, mut fneg) = (0usize, 0usize, 0usize);
    for (&e, &t) in est.iter().zip(truth) {
        match (e, t) {
            (true, true) => tp += 1,
            (true, false) => fp += 1,
            (false, true) => fneg += 1,
            (false, false) => {}
        }
    }
    let ratio = |a: usize, b: usize| {
        if b == 0 {
            f64::NAN
        } else {
            a as f64 / b as f64
        }
    };
    let (p, r) = (ratio(tp, tp + fp), ratio(tp, tp + fneg));
    let f1 = if tp == 0 {
        if fp + fneg == 0 { f64::NAN } else { 0.0 }
    } else {
        2.0 * p * r / (p + r)
    };
    (p, r, f1)
}

/// Where `c` turns to `to` (sample indices).
fn edges(c: &[bool], to: bool) -> Vec<usize> {
    (1..c.len())
        .filter(|&i| c[i] == to && c[i - 1] != to)
        .collect()
}

/// Mean |offset| of each of `truth`'s edges to the nearest of `est`'s within
/// [`MATCH_SAMPLES`], in samples, and how many matched.
fn timing(est: &[usize], truth: &[usize]) -> (Option<f64>, usize) {
    let mut sum = 0usize;
    let mut n = 0usize;
    for &t in truth {
        if let Some(d) = est
            .iter()
            .map(|&e| e.abs_diff(t))
            .min()
            .filter(|&d| d <= MATCH_SAMPLES)
        {
            sum += d;
            n += 1;
        }
    }
    ((n > 0).then(|| sum as f64 / n as f64), n)
}

/// The estimate's contact against the measured force's over the same samples (original
/// units), at `sample_rate` Hz.
pub fn score(
    estimate: &[f64],
    truth: &[f64],
    t: ContactThreshold,
    sample_rate: f64,
) -> ContactScores {
    let est = trigger(estimate, &t);
    let meas: Vec<bool> = truth.iter().map(|&v| v > t.measured).collect();
    let (precision, recall, f1) = counts(&est, &meas);
    let ms = 1000.0 / sample_rate;
    let down = edges(&meas, true);
    let (touchdown, matched) = timing(&edges(&est, true), &down);
    let (liftoff, _) = timing(&edges(&est, false), &edges(&meas, false));
    ContactScores {
        precision,
        recall,
        f1,
        touchdown_ms: touchdown.map(|s| s * ms),
        liftoff_ms: liftoff.map(|s| s * ms),
        touchdowns: down.len(),
        matched,
        threshold: t,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A trot's vertical force: stance half of each 20-sample stride, a half sine of
    /// `peak` N.
    fn gait(n: usize, shift: usize, peak: f64) -> Vec<f64> {
        (0..n)
            .map(|i| {
                let ph = ((i + 20 - shift % 20) % 20) as f64 / 10.0;
                if ph < 1.0 {
                    peak * (std::f64::consts::PI * ph).sin()
                } else {
                    0.0
                }
            })
            .collect()
    }

    #[test]
    fn the_trigger_holds_between_its_thresholds() {
        let v = [0.0, 0.6, 0.45, 0.5, 0.3, 0.55, 0.7];
        let t = ContactThreshold {
            measured: 0.5,
            on: 0.55,
            off: 0.4,
        };
        assert_eq!(
            trigger(&v, &t),
            [false, true, true, true, false, false, true]
        );
    }

    #[test]
    fn an_estimate_late_by_two_samples_scores_its_delay_in_ms() {
        let truth = gait(200, 0, 20.0);
        let late = gait(200, 2, 20.0);
        let t = fit(&truth, &truth, 0.0, 20.0);
        let s = score(&late, &truth, t, 20.0);
        // Each stance starts at 0 N, so its touchdown is the sample after.
        assert_eq!((s.touchdowns, s.matched), (10, 10));
        assert_eq!(s.touchdown_ms, Some(100.0));
        assert_eq!(s.liftoff_ms, Some(100.0));
        assert!(s.f1 > 0.7 && s.f1 < 0.9, "{s:?}");
        // The estimate itself: perfect.
        let own = score(&truth, &truth, t, 20.0);
        assert_eq!((own.precision, own.recall, own.f1), (1.0, 1.0, 1.0));
        assert!(own.touchdown_ms.unwrap() <= 50.0);
    }

    #[test]
    fn the_threshold_is_chosen_for_the_best_f1_on_training_rows() {
        // An estimate that reads 3 N in the air: a low threshold would call it stance.
        let truth = gait(400, 0, 20.0);
        let est: Vec<f64> = truth.iter().map(|&v| v.max(3.0)).collect();
        let t = fit(&est, &truth, 0.0, 20.0);
        assert!(t.off > 3.0, "{t:?}");
        assert_eq!(t.measured, 2.0);
        assert!(score(&est, &truth, t, 20.0).f1 > 0.9);
    }
}

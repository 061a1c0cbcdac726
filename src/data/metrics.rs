//! Regression and classification scores.

use serde::{Deserialize, Serialize};
use ts_rs::TS;

/// Mean squared error.
pub fn mse(pred: &[f64], truth: &[f64]) -> f64 {
    let n = pred.len().min(truth.len());
    if n == 0 {
        return f64::NAN;
    }
    pred.iter()
        .zip(truth)
        .map(|(p, t)| (p - t) * (p - t))
        .sum::<f64>()
        / n as f64
}

/// Variance (population) of `v`.
pub fn variance(v: &[f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / n
}

/// MSE divided by the variance of the truth; NaN (undefined) when the truth is constant.
pub fn nmse(pred: &[f64], truth: &[f64]) -> f64 {
    ratio(mse(pred, truth), variance(truth))
}

/// a / b, NaN unless b is positive and the quotient finite: a score is a number or undefined,
/// never ±inf.
fn ratio(a: f64, b: f64) -> f64 {
    let q = a / b;
    if b > 0.0 && q.is_finite() {
        q
    } else {
        f64::NAN
    }
}

/// Pearson correlation coefficient; NaN when either side is constant.
pub fn pearson_r(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    if n < 2 {
        return f64::NAN;
    }
    let (a, b) = (&a[..n], &b[..n]);
    let ma = a.iter().sum::<f64>() / n as f64;
    let mb = b.iter().sum::<f64>() / n as f64;
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    // Rounding can carry |r| a hair past 1.
    ratio(sab, (saa * sbb).sqrt()).clamp(-1.0, 1.0)
}

/// Scores of one output channel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
pub struct Scores {
    /// Channel name.
    pub name: String,
    /// MSE in normalised units.
    pub mse: f64,
    /// NMSE (MSE / variance of the truth).
    pub nmse: f64,
    /// Pearson R.
    pub pearson_r: f64,
    /// RMSE in original units (e.g. newtons).
    pub rmse: f64,
    /// The 95th percentile of |estimate − truth| in original units (nearest rank): the
    /// error a controller must expect on one sample in twenty.
    #[serde(default)]
    pub p95_abs_error: f64,
    /// The largest |estimate − truth| in original units.
    #[serde(default)]
    pub peak_abs_error: f64,
    /// The share of estimates below [`Scores::below_zero_threshold`] when no measured
    /// value is below 0: a ground reaction force cannot pull. `None` for a target that does
    /// go below 0.
    #[serde(default)]
    pub below_zero: Option<f64>,
    /// −[`BELOW_ZERO_MARGIN`] × the largest measured value (original units), under which
    /// an estimate of a never-negative target is flagged; `None` as for `below_zero`.
    #[serde(default)]
    pub below_zero_threshold: Option<f64>,
    /// Stance and swing from the estimate against the measured force's, where the model
    /// has a contact trigger for this target ([`super::contact`]).
    #[serde(default)]
    pub contact: Option<super::contact::ContactScores>,
}

/// How far below 0, as a share of the measured peak, an estimate of a never-negative
/// target (a GRF) must be to be flagged: a foot in the air estimated at −0.3 N of a 25 N
/// peak is noise about 0, at −12 N it is a force that cannot be.
pub const BELOW_ZERO_MARGIN: f64 = 0.05;

/// Scores of T × M predictions against truth, per column, both normalised by
/// v ↦ (v − offset) / scale, which converts them back to original units (for RMSE and
/// `below_zero`).
pub fn score_columns(
    pred: &[f64],
    truth: &[f64],
    names: &[String],
    offset: &[f64],
    scale: &[f64],
) -> Vec<Scores> {
    let m = names.len();
    (0..m)
        .map(|c| {
            let p: Vec<f64> = pred.iter().skip(c).step_by(m).copied().collect();
            let t: Vec<f64> = truth.iter().skip(c).step_by(m).copied().collect();
            let e = mse(&p, &t);
            let (o, s) = (
                offset.get(c).copied().unwrap_or(0.0),
                scale.get(c).copied().unwrap_or(1.0),
            );
            let orig = |v: f64| v * s + o;
            let nonnegative = !t.is_empty() && t.iter().all(|&v| orig(v) >= 0.0);
            let peak = t.iter().map(|&v| orig(v)).fold(0.0, f64::max);
            let below_zero_threshold = nonnegative.then_some(-BELOW_ZERO_MARGIN * peak);
            let below_zero = below_zero_threshold.map(|th| {
                p.iter().filter(|&&v| orig(v) < th).count() as f64 / p.len().max(1) as f64
            });
            let (p95_abs_error, peak_abs_error) = abs_error_tail(&p, &t, s);
            Scores {
                name: names[c].clone(),
                mse: e,
                nmse: ratio(e, variance(&t)),
                pearson_r: pearson_r(&p, &t),
                rmse: e.sqrt() * s,
                p95_abs_error,
                peak_abs_error,
                below_zero,
                below_zero_threshold,
                contact: None,
            }
        })
        .collect()
}

/// The 95th percentile (nearest rank) and the largest of |p − t| × `scale`: normalised
/// errors in original units. NaN for no samples.
pub fn abs_error_tail(pred: &[f64], truth: &[f64], scale: f64) -> (f64, f64) {
    let mut e: Vec<f64> = pred
        .iter()
        .zip(truth)
        .map(|(p, t)| ((p - t) * scale).abs())
        .collect();
    if e.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let n = e.len();
    let rank = ((0.95 * n as f64).ceil() as usize).clamp(1, n);
    let (_, p95, _) = e.select_nth_unstable_by(rank - 1, f64::total_cmp);
    let p95 = *p95;
    let peak = e.iter().copied().fold(0.0, f64::max);
    (p95, peak)
}

/// Mean of `f` over scores, ignoring NaN.
pub fn mean_of(scores: &[Scores], f: impl Fn(&Scores) -> f64) -> f64 {
    let v: Vec<f64> = scores.iter().map(f).filter(|v| v.is_finite()).collect();
    if v.is_empty() {
        f64::NAN
    } else {
        v.iter().sum::<f64>() / v.len() as f64
    }
}

/// A k × k confusion matrix, rows = true class, columns = predicted class.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
pub struct Confusion {
    /// Class labels.
    pub labels: Vec<String>,
    /// Counts, `counts[true][predicted]`.
    pub counts: Vec<Vec<usize>>,
}

impl Confusion {
    /// Counts pairs of (true, predicted) class indices.
    pub fn from_pairs(labels: &[&str], pairs: impl IntoIterator<Item = (usize, usize)>) -> Self {
        let k = labels.len();
        let mut counts = vec![vec![0; k]; k];
        for (t, p) in pairs {
            if t < k && p < k {
                counts[t][p] += 1;
            }
        }
        Self {
            labels: labels.iter().map(|s| s.to_string()).collect(),
            counts,
        }
    }
    /// Adds another matrix's counts (of the same labels) to this one's.
    pub fn merge(&mut self, other: &Confusion) -> crate::error::Result<()> {
        if other.labels != self.labels {
            return Err(crate::error::Error::Shape(format!(
                "confusion over [{}] merged with one over [{}]",
                self.labels.join(", "),
                other.labels.join(", ")
            )));
        }
        for (row, o) in self.counts.iter_mut().zip(&other.counts) {
            for (n, m) in row.iter_mut().zip(o) {
                *n += m;
            }
        }
        Ok(())
    }
    /// Its items as (true, predicted) pairs, for pooling matrices that are not yet built.
    pub fn pairs(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.counts.iter().enumerate().flat_map(|(t, row)| {
            row.iter()
                .enumerate()
                .flat_map(move |(p, &n)| std::iter::repeat_n((t, p), n))
        })
    }
    /// Number of items.
    pub fn total(&self) -> usize {
        self.counts.iter().flatten().sum()
    }
    /// Fraction on the diagonal.
    pub fn accuracy(&self) -> f64 {
        let diag: usize = (0..self.counts.len()).map(|i| self.counts[i][i]).sum();
        diag as f64 / self.total().max(1) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_error_tail_is_in_original_units_by_nearest_rank() {
        // Errors 1 … 20 (normalised), scale 2: the 19th of 20 is the 95th percentile.
        let truth = vec![0.0; 20];
        let pred: Vec<f64> = (1..=20).map(f64::from).collect();
        assert_eq!(abs_error_tail(&pred, &truth, 2.0), (38.0, 40.0));
        // The sign of an error does not matter, and one sample is its own tail.
        assert_eq!(abs_error_tail(&[-3.0], &[0.0], 1.0), (3.0, 3.0));
        assert!(abs_error_tail(&[], &[], 1.0).0.is_nan());
        let s = &score_columns(&pred, &truth, &["y".to_string()], &[5.0], &[2.0])[0];
        assert_eq!((s.p95_abs_error, s.peak_abs_error), (38.0, 40.0));
        assert!(s.rmse <= s.peak_abs_error && s.p95_abs_error <= s.peak_abs_error);
    }

    #[test]
    fn textbook_values() {
        let t = [1.0, 2.0, 3.0, 4.0];
        let p = [1.5, 2.0, 2.5, 4.0];
        assert!((mse(&p, &t) - 0.125).abs() < 1e-15);
        assert!((nmse(&p, &t) - 0.1).abs() < 1e-15);
        assert!((pearson_r(&t, &t) - 1.0).abs() < 1e-15);
        let neg: Vec<f64> = t.iter().map(|v| -2.0 * v + 1.0).collect();
        assert!((pearson_r(&t, &neg) + 1.0).abs() < 1e-15);
        assert!(pearson_r(&t, &[1.0; 4]).is_nan());
    }

    #[test]
    fn estimates_below_zero_are_counted_only_for_targets_that_never_are() {
        let names = ["grf".to_string(), "fx".to_string()];
        // grf in newtons (offset 0, scale 1): a foot in the air, then on the ground. fx is
        // normalised by (v − 10) / 5 and reaches 10 + 5 × (−3) = −5 N.
        let grf_truth = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 10.0];
        let grf_pred = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -0.5, -3.0, 10.0];
        let fx_truth = [-3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let zip = |a: &[f64], b: &[f64]| -> Vec<f64> {
            a.iter().zip(b).flat_map(|(x, y)| [*x, *y]).collect()
        };
        let s = score_columns(
            &zip(&grf_pred, &fx_truth),
            &zip(&grf_truth, &fx_truth),
            &names,
            &[0.0, 10.0],
            &[1.0, 5.0],
        );
        // The peak is 10 N, so the threshold −0.5 N: −0.5 N is noise about 0, −3 N is not.
        assert!((s[0].rmse - 0.925f64.sqrt()).abs() < 1e-12);
        assert_eq!(s[0].below_zero_threshold, Some(-0.5));
        assert_eq!(s[0].below_zero, Some(0.1));
        assert_eq!((s[1].below_zero, s[1].below_zero_threshold), (None, None));
    }

    #[test]
    fn confusion_counts_and_accuracy() {
        let c = Confusion::from_pairs(&["a", "b"], [(0, 0), (0, 1), (1, 1), (1, 1)]);
        assert_eq!(c.counts, vec![vec![1, 1], vec![0, 2]]);
        assert_eq!(c.total(), 4);
        assert!((c.accuracy() - 0.75).abs() < 1e-15);
        let mut sum = c.clone();
        sum.merge(&c).unwrap();
        assert_eq!(sum.counts, vec![vec![2, 2], vec![0, 4]]);
        assert!(sum.merge(&Confusion::from_pairs(&["a", "c"], [])).is_err());
    }
}

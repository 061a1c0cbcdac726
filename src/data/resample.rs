//! One column's samples onto a time grid: what a ROS 2 bag's topics and a CSV log at
//! another rate share, so that both interpolate alike.

/// A contact flag is held, not interpolated: 0.5 contact is no state a foot is in.
pub fn holds(column: &str) -> bool {
    column.to_ascii_lowercase().contains("contact")
}

/// The value at time `t` of samples `values` at `times` (sorted), for `t` non-decreasing
/// over calls (`j` is the cursor, starting at 0): linear between the samples around `t`,
/// or the last one at or before it when `hold`. Before the first sample, the first.
pub fn at(times: &[f64], values: &[f64], j: &mut usize, t: f64, hold: bool) -> f64 {
    let n = times.len().min(values.len());
    if n == 0 {
        return f64::NAN;
    }
    while *j + 1 < n && times[*j + 1] <= t {
        *j += 1;
    }
    let (t0, v0) = (times[*j], values[*j]);
    if *j + 1 >= n || hold {
        return v0;
    }
    let (t1, v1) = (times[*j + 1], values[*j + 1]);
    if t1 <= t0 {
        return v1;
    }
    v0 + (v1 - v0) * ((t - t0) / (t1 - t0)).clamp(0.0, 1.0)
}

/// The grid `from, from + 1/rate, …` up to `to` (within a nanosecond), as a count.
pub fn grid_len(from: f64, to: f64, rate: f64) -> f64 {
    ((to - from) * rate + 1e-9).floor() + 1.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_between_samples_and_holds_when_asked() {
        let (t, v) = ([0.0, 1.0, 3.0], [0.0, 10.0, 30.0]);
        let mut j = 0;
        let got: Vec<f64> = [0.0, 0.5, 1.0, 2.0, 3.0, 4.0]
            .iter()
            .map(|&x| at(&t, &v, &mut j, x, false))
            .collect();
        assert_eq!(got, [0.0, 5.0, 10.0, 20.0, 30.0, 30.0]);
        let mut j = 0;
        assert_eq!(at(&t, &v, &mut j, 2.5, true), 10.0);
        assert_eq!(grid_len(0.0, 1.0, 20.0), 21.0);
        assert!(holds("FL_Contact") && !holds("FL_grf"));
    }
}

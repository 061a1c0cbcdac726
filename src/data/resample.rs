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

/// Samples a column of [`OnlineResampler`] keeps at most (a column that floods drops its
/// oldest).
pub const ONLINE_HISTORY: usize = 4096;

/// Columns arriving one message at a time (a live stream) onto the grid of a model's rate,
/// causally: the row at time T is made once every column has a sample at or after T
/// (linear between the two around T, as [`at`] does for a log; held where [`holds`]), or,
/// where a column has gone quiet, once another column's samples are one grid step past T
/// (then the quiet column's last value is held and the row counted as late). So no row
/// waits for the future more than one grid step. A sample older than its column's last is
/// dropped and counted.
#[derive(Debug, Clone)]
pub struct OnlineResampler {
    names: Vec<String>,
    period: f64,
    /// Each column's samples from the one at or before the next row on (time, value),
    /// oldest first, at most [`ONLINE_HISTORY`].
    last: Vec<std::collections::VecDeque<(f64, f64)>>,
    /// The first row's time and the next row's index.
    start: Option<f64>,
    row: u64,
    newest: f64,
    /// The first `required` columns must have a sample for a row; the others are NaN until
    /// they have one, and hold rows back only from then on.
    required: usize,
    /// Rows made with a quiet column's value held.
    pub late_rows: usize,
    /// Samples dropped as older than their column's last.
    pub dropped: usize,
}

impl OnlineResampler {
    /// Rows of `names` at `rate` Hz, the first at the first sample's time.
    pub fn new(names: &[String], rate: f64) -> crate::error::Result<Self> {
        Self::with_optional(names, names.len(), rate)
    }

    /// As [`OnlineResampler::new`], but only the first `required` columns hold a row
    /// back before they come; the others (a measured force a stream may not carry) are NaN
    /// until their first sample, and from then on hold rows back as the required do.
    pub fn with_optional(
        names: &[String],
        required: usize,
        rate: f64,
    ) -> crate::error::Result<Self> {
        crate::limits::check_rate("rate", rate)?;
        Ok(Self {
            required: required.min(names.len()),
            names: names.to_vec(),
            period: 1.0 / rate,
            last: vec![std::collections::VecDeque::new(); names.len()],
            start: None,
            row: 0,
            newest: f64::NEG_INFINITY,
            late_rows: 0,
            dropped: 0,
        })
    }

    /// One sample of column `name` at `t` seconds; a column not wanted is ignored.
    pub fn push(&mut self, name: &str, t: f64, v: f64) {
        let Some(k) = self.names.iter().position(|n| n == name) else {
            return;
        };
        let h = &mut self.last[k];
        if h.back().is_some_and(|&(t0, _)| t < t0) || !t.is_finite() {
            self.dropped += 1;
            return;
        }
        if h.len() == ONLINE_HISTORY {
            h.pop_front();
            self.dropped += 1;
        }
        h.push_back((t, v));
        self.newest = self.newest.max(t);
        self.start.get_or_insert(t);
    }

    fn next(&self) -> Option<f64> {
        self.start.map(|s| s + self.row as f64 * self.period)
    }

    /// The next row (its time and one value a column) where it can be made, else none.
    pub fn pop(&mut self) -> Option<(f64, Vec<f64>)> {
        let t = self.next()?;
        // Within a nanosecond of the grid counts as on it (a 40 Hz sample at 0.15 s).
        let reached = |tl: f64| tl >= t - 1e-9;
        // An optional column holds rows back once it has come, as a required one does.
        let needed = |k: usize, h: &std::collections::VecDeque<(f64, f64)>| {
            k < self.required || !h.is_empty()
        };
        let ready = (self.last.iter().enumerate())
            .filter(|(k, h)| needed(*k, h))
            .all(|(_, h)| h.back().is_some_and(|&(tl, _)| reached(tl)));
        let quiet = !ready && self.newest >= t + self.period;
        if !(ready || quiet) || self.last[..self.required].iter().any(|h| h.is_empty()) {
            return None;
        }
        let row = (self.last.iter().zip(&self.names))
            .map(|(h, name)| {
                // The samples around t: the last at or before it and the one after.
                let j = h.iter().rposition(|(ts, _)| *ts <= t);
                match j {
                    Some(j) if j + 1 < h.len() && !holds(name) => {
                        let ((t0, v0), (t1, v1)) = (h[j], h[j + 1]);
                        if t1 > t0 {
                            v0 + (v1 - v0) * ((t - t0) / (t1 - t0)).clamp(0.0, 1.0)
                        } else {
                            v1
                        }
                    }
                    Some(j) => h[j].1,
                    // A column that started after t: its first sample.
                    None => h.front().map_or(f64::NAN, |s| s.1),
                }
            })
            .collect();
        if quiet {
            self.late_rows += 1;
        }
        self.row += 1;
        // Keep from the last sample at or before the next row on.
        if let Some(next) = self.next() {
            for h in &mut self.last {
                while h.len() > 1 && h[1].0 <= next {
                    h.pop_front();
                }
            }
        }
        Some((t, row))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stream_at_two_rates_comes_out_on_the_models_grid_causally() {
        let names = vec!["a".to_string(), "b".to_string()];
        let mut r = OnlineResampler::new(&names, 20.0).unwrap();
        let f = |t: f64| (3.0 * t).sin();
        let mut rows = Vec::new();
        // a at 100 Hz, b at 40 Hz, interleaved in time order, each popped as it comes.
        let mut events: Vec<(f64, &str)> = (0..300).map(|i| (i as f64 / 100.0, "a")).collect();
        events.extend((0..120).map(|i| (i as f64 / 40.0, "b")));
        events.sort_by(|x, y| x.0.total_cmp(&y.0));
        for (t, name) in events {
            r.push(name, t, f(t));
            while let Some((tr, row)) = r.pop() {
                // Causal: a row is out only once its time has been reached.
                assert!(tr <= t + 1e-12, "row {tr} before data at {t}");
                rows.push((tr, row));
            }
        }
        assert_eq!(rows.len(), 60);
        for (t, row) in &rows {
            assert!(
                (t * 20.0 - (t * 20.0).round()).abs() < 1e-9,
                "{t} on the grid"
            );
            for v in row {
                // Linear between samples 10 or 25 ms apart: within 3 · (0.025)² / 8 · 9.
                assert!((v - f(*t)).abs() < 1e-3, "{t}: {v} against {}", f(*t));
            }
        }
        assert_eq!((r.late_rows, r.dropped), (0, 0));
    }

    #[test]
    fn a_quiet_column_is_held_one_step_late_and_old_samples_are_dropped() {
        let names = vec!["a".to_string(), "b".to_string()];
        let mut r = OnlineResampler::new(&names, 20.0).unwrap();
        r.push("a", 0.0, 1.0);
        r.push("b", 0.0, 5.0);
        assert_eq!(r.pop(), Some((0.0, vec![1.0, 5.0])));
        // b goes quiet: a's samples up to 0.05 are not enough, one step more is.
        r.push("a", 0.05, 2.0);
        assert_eq!(r.pop(), None);
        r.push("a", 0.1, 3.0);
        assert_eq!(r.pop(), Some((0.05, vec![2.0, 5.0])));
        assert_eq!(r.late_rows, 1);
        r.push("a", 0.01, 9.0);
        assert_eq!(r.dropped, 1);
        r.push("ignored", 0.2, 1.0);
        assert_eq!(r.dropped, 1);
        // An optional column never holds a row back, and reads NaN until it comes.
        let mut o = OnlineResampler::with_optional(&names, 1, 20.0).unwrap();
        o.push("a", 0.0, 1.0);
        let (t, row) = o.pop().unwrap();
        assert_eq!((t, row[0]), (0.0, 1.0));
        assert!(row[1].is_nan());
    }

    #[test]
    fn a_flood_while_an_input_never_comes_keeps_a_bounded_history_and_counts_the_drops() {
        // 10 kHz of one column for 2 s, the other required column silent: no row can be
        // made, and the flood's oldest samples go rather than the memory growing.
        let names = vec!["a".to_string(), "b".to_string()];
        let mut r = OnlineResampler::new(&names, 20.0).unwrap();
        for k in 0..20_000 {
            r.push("a", k as f64 * 1e-4, k as f64);
            assert_eq!(r.pop(), None);
        }
        assert_eq!(r.last[0].len(), ONLINE_HISTORY);
        assert_eq!(r.dropped, 20_000 - ONLINE_HISTORY);
        // The silent column comes: rows resume from the history kept.
        r.push("b", 2.0, 1.0);
        assert!(r.pop().is_some());
    }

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

//! Butterworth low-pass filters as second-order sections (SOS), designed by the bilinear
//! transform with pre-warped cutoff, like SciPy's `butter(..., output='sos')`.
//!
//! Written here rather than taken from a crate: the design is ~60 lines and the one
//! maintained candidate (sci-rs) pulls in a second nalgebra version. The tests check the
//! response against the closed form |H|² = 1 / (1 + (tan(πf/fs) / tan(πfc/fs))^(2n)).

use serde::{Deserialize, Serialize};
use ts_rs::TS;

use crate::error::{Error, Result};

/// One biquad: b0 + b1 z⁻¹ + b2 z⁻² over 1 + a1 z⁻¹ + a2 z⁻².
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Section {
    /// Numerator.
    pub b: [f64; 3],
    /// Denominator a1, a2 (a0 = 1).
    pub a: [f64; 2],
}

/// A cascade of sections.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sos {
    /// Sections in order.
    pub sections: Vec<Section>,
}

impl Sos {
    /// Designs an order-`order` Butterworth low-pass at `cutoff` Hz for data sampled at `fs` Hz.
    pub fn butterworth_lowpass(order: usize, cutoff: f64, fs: f64) -> Result<Self> {
        if order == 0 || order > 20 {
            return Err(Error::param("order", order, "must be between 1 and 20"));
        }
        if !(fs.is_finite() && fs > 0.0) {
            return Err(Error::param("fs", fs, "must be a positive sampling rate"));
        }
        if !(cutoff.is_finite() && cutoff > 0.0 && cutoff < fs / 2.0) {
            return Err(Error::param(
                "cutoff",
                cutoff,
                format!("must lie in (0, {}) Hz", fs / 2.0),
            ));
        }
        let n = order as f64;
        // Pre-warped analog cutoff so the digital −3 dB point lands exactly at `cutoff`.
        let k = 2.0 * fs;
        let wc = k * libm::tan(std::f64::consts::PI * cutoff / fs);
        let mut sections = Vec::new();
        // Conjugate pairs: analog poles wc·exp(iθ), θ = π(2j + n + 1) / (2n), upper half.
        for j in 0..order / 2 {
            let theta = std::f64::consts::PI * (2.0 * j as f64 + n + 1.0) / (2.0 * n);
            let (sr, si) = (wc * libm::cos(theta), wc * libm::sin(theta));
            // z = (k + s) / (k − s)
            let (nr, ni) = (k + sr, si);
            let (dr, di) = (k - sr, -si);
            let den = dr * dr + di * di;
            let zr = (nr * dr + ni * di) / den;
            let zi = (ni * dr - nr * di) / den;
            let a1 = -2.0 * zr;
            let a2 = zr * zr + zi * zi;
            let g = (1.0 + a1 + a2) / 4.0;
            sections.push(Section {
                b: [g, 2.0 * g, g],
                a: [a1, a2],
            });
        }
        if order % 2 == 1 {
            // The real pole s = −wc.
            let z = (k - wc) / (k + wc);
            let g = (1.0 - z) / 2.0;
            sections.push(Section {
                b: [g, g, 0.0],
                a: [-z, 0.0],
            });
        }
        Ok(Self { sections })
    }

    /// |H(e^{i 2π f / fs})|.
    pub fn magnitude(&self, f: f64, fs: f64) -> f64 {
        let w = 2.0 * std::f64::consts::PI * f / fs;
        let (c1, s1, c2, s2) = (w.cos(), -w.sin(), (2.0 * w).cos(), -(2.0 * w).sin());
        self.sections.iter().fold(1.0, |acc, s| {
            let nr = s.b[0] + s.b[1] * c1 + s.b[2] * c2;
            let ni = s.b[1] * s1 + s.b[2] * s2;
            let dr = 1.0 + s.a[0] * c1 + s.a[1] * c2;
            let di = s.a[0] * s1 + s.a[1] * s2;
            acc * ((nr * nr + ni * ni) / (dr * dr + di * di)).sqrt()
        })
    }

    /// A causal filter whose state starts at the steady state of a constant `x0`.
    pub fn filter_state(&self, x0: f64) -> SosState {
        let z = self
            .sections
            .iter()
            .scan(x0, |x, s| {
                // Each section has unit DC gain, so its steady output equals its input.
                let y = *x;
                let z2 = s.b[2] * *x - s.a[1] * y;
                let z1 = y - s.b[0] * *x;
                Some([z1, z2])
            })
            .collect();
        SosState { z }
    }

    /// Causal filtering (for live use), starting at the steady state of the first sample.
    pub fn filter(&self, x: &[f64]) -> Vec<f64> {
        let Some(&x0) = x.first() else {
            return Vec::new();
        };
        let mut st = self.filter_state(x0);
        x.iter().map(|&v| st.step(self, v)).collect()
    }

    /// Zero-phase forward–backward filtering (squared magnitude, no delay), with the ends
    /// padded by odd reflection like SciPy's `sosfiltfilt`.
    pub fn filtfilt(&self, x: &[f64]) -> Vec<f64> {
        let n = x.len();
        if n == 0 {
            return Vec::new();
        }
        let pad = (6 * self.sections.len() + 1).min(n - 1);
        let mut ext = Vec::with_capacity(n + 2 * pad);
        for i in (1..=pad).rev() {
            ext.push(2.0 * x[0] - x[i]);
        }
        ext.extend_from_slice(x);
        for i in 1..=pad {
            ext.push(2.0 * x[n - 1] - x[n - 1 - i]);
        }
        let mut fwd = self.filter(&ext);
        fwd.reverse();
        let mut back = self.filter(&fwd);
        back.reverse();
        back[pad..pad + n].to_vec()
    }
}

/// The delay-line state of a cascade (DF-II transposed), for sample-by-sample use.
#[derive(Debug, Clone, PartialEq)]
pub struct SosState {
    z: Vec<[f64; 2]>,
}

impl SosState {
    /// Filters one sample.
    pub fn step(&mut self, sos: &Sos, x: f64) -> f64 {
        let mut v = x;
        for (s, z) in sos.sections.iter().zip(self.z.iter_mut()) {
            let y = s.b[0] * v + z[0];
            z[0] = s.b[1] * v - s.a[0] * y + z[1];
            z[1] = s.b[2] * v - s.a[1] * y;
            v = y;
        }
        v
    }
}

/// A causal Butterworth low-pass applied to every input of a model before it is
/// normalised: in training, testing, the live robot, `echoleg predict` and the exported C
/// alike, each run's filter starting at the steady state of its first sample. The paper's
/// real robot filters its motor currents so (§3.2: 5th order, 1.5 Hz). Recorded in the
/// model file (`config.input_filter`); absent, the inputs are used as logged.
///
/// | Name | Default | Meaning | Range |
/// |---|---|---|---|
/// | `order` | 5 | filter order (§3.2) | 1 ..= 8 |
/// | `cutoff_hz` | 1.5 | −3 dB frequency, Hz (§3.2) | above 0, below half the sample rate |
/// | `sample_rate_hz` | 20 | the rate the inputs are sampled at, Hz (the logs', the controller's) | above 0, at most [`crate::limits::SAMPLE_RATE_MAX`] |
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, TS)]
pub struct InputFilter {
    /// Filter order.
    pub order: usize,
    /// Cutoff (−3 dB), Hz.
    pub cutoff_hz: f64,
    /// Sample rate of the inputs, Hz.
    pub sample_rate_hz: f64,
}

/// The paper's low-pass of the terrain output ([`crate::paper::TERRAIN_FILTER_ORDER`] at
/// [`crate::paper::TERRAIN_FILTER_HZ`]) for data sampled at `fs` Hz
/// ([`crate::paper::check_sample_rate`]).
pub fn terrain_filter(fs: f64) -> Result<Sos> {
    crate::paper::check_sample_rate(fs)?;
    Sos::butterworth_lowpass(
        crate::paper::TERRAIN_FILTER_ORDER,
        crate::paper::TERRAIN_FILTER_HZ,
        fs,
    )
}

impl Default for InputFilter {
    fn default() -> Self {
        Self {
            order: crate::paper::REAL_ROBOT_FILTER_ORDER,
            cutoff_hz: crate::paper::REAL_ROBOT_FILTER_HZ,
            sample_rate_hz: crate::paper::SAMPLE_RATE,
        }
    }
}

impl InputFilter {
    /// Refuses values the filter cannot be designed for, naming the value.
    pub fn check(&self) -> Result<()> {
        if !(1..=8).contains(&self.order) {
            return Err(Error::param(
                "input_filter.order",
                self.order,
                "must be between 1 and 8",
            ));
        }
        let fs = self.sample_rate_hz;
        crate::limits::check_rate("input_filter.sample_rate_hz", fs)?;
        let fc = self.cutoff_hz;
        if !(fc.is_finite() && fc > 0.0 && fc < fs / 2.0) {
            return Err(Error::param(
                "input_filter.cutoff_hz",
                fc,
                format!(
                    "must be above 0 and below half the sample rate ({} Hz)",
                    fs / 2.0
                ),
            ));
        }
        Ok(())
    }

    /// The filter's sections.
    pub fn sos(&self) -> Result<Sos> {
        self.check()?;
        Sos::butterworth_lowpass(self.order, self.cutoff_hz, self.sample_rate_hz)
    }

    /// Filters `t × channels` row-major values column by column, causally from the first
    /// row (where each channel's filter starts at its steady state).
    pub fn apply(&self, values: &[f64], channels: usize) -> Result<Vec<f64>> {
        let mut live = InputFilterState::new(self)?;
        let mut out = values.to_vec();
        for row in out.chunks_exact_mut(channels.max(1)) {
            live.step(row);
        }
        Ok(out)
    }
}

/// An [`InputFilter`] sample by sample, one state per channel, started at the first row.
#[derive(Debug, Clone, PartialEq)]
pub struct InputFilterState {
    sos: Sos,
    states: Vec<SosState>,
}

impl InputFilterState {
    /// A filter that starts at the first row it is given.
    pub fn new(filter: &InputFilter) -> Result<Self> {
        Ok(Self {
            sos: filter.sos()?,
            states: Vec::new(),
        })
    }

    /// Filters one row in place.
    pub fn step(&mut self, row: &mut [f64]) {
        if self.states.len() != row.len() {
            self.states = row.iter().map(|&x| self.sos.filter_state(x)).collect();
        }
        for (x, st) in row.iter_mut().zip(&mut self.states) {
            *x = st.step(&self.sos, *x);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn db(v: f64) -> f64 {
        20.0 * v.log10()
    }

    #[test]
    fn the_input_filter_runs_alike_in_a_batch_and_row_by_row() {
        let f = InputFilter::default();
        let x: Vec<f64> = (0..400)
            .flat_map(|i| [(i as f64 * 0.9).sin() + 3.0, (i as f64 * 0.05).cos()])
            .collect();
        let batch = f.apply(&x, 2).unwrap();
        let sos = f.sos().unwrap();
        let col = |v: &[f64], c: usize| v.iter().skip(c).step_by(2).copied().collect::<Vec<_>>();
        for c in 0..2 {
            assert_eq!(col(&batch, c), sos.filter(&col(&x, c)));
        }
        // 0.9 rad a sample at 20 Hz is 2.9 Hz, above the 1.5 Hz cutoff: strongly damped.
        let tail = &col(&batch, 0)[200..];
        let swing = tail.iter().fold(f64::MIN, |a, &b| a.max(b))
            - tail.iter().fold(f64::MAX, |a, &b| a.min(b));
        assert!(swing < 0.5, "{swing}");
    }

    #[test]
    fn an_input_filter_it_cannot_design_is_refused_by_name() {
        let bad = |f: InputFilter| f.check().unwrap_err().to_string();
        let d = InputFilter::default();
        assert!(bad(InputFilter { order: 0, ..d }).contains("input_filter.order"));
        assert!(
            bad(InputFilter {
                cutoff_hz: 10.0,
                ..d
            })
            .contains("input_filter.cutoff_hz = 10")
        );
        assert!(
            bad(InputFilter {
                sample_rate_hz: f64::NAN,
                ..d
            })
            .contains("input_filter.sample_rate_hz")
        );
    }

    #[test]
    fn matches_the_closed_form_butterworth_response() {
        for (order, fc, fs) in [
            (5, 0.5, 20.0),
            (5, 1.5, 20.0),
            (2, 3.0, 50.0),
            (1, 1.0, 10.0),
        ] {
            let sos = Sos::butterworth_lowpass(order, fc, fs).unwrap();
            assert_eq!(sos.sections.len(), order.div_ceil(2));
            for k in 1..200 {
                let f = fs / 2.0 * k as f64 / 200.0;
                let r =
                    (std::f64::consts::PI * f / fs).tan() / (std::f64::consts::PI * fc / fs).tan();
                let expected = 1.0 / (1.0 + r.powi(2 * order as i32)).sqrt();
                let got = sos.magnitude(f, fs);
                assert!(
                    (got - expected).abs() < 1e-9 * expected.max(1e-12) + 1e-13,
                    "{order} {f}: {got} vs {expected}"
                );
            }
        }
    }

    #[test]
    fn paper_filter_is_minus_3_db_at_cutoff_and_100_db_a_decade() {
        let sos = Sos::butterworth_lowpass(5, 0.5, 20.0).unwrap();
        assert!((db(sos.magnitude(0.5, 20.0)) + 3.0103).abs() < 1e-3);
        assert!(db(sos.magnitude(0.0, 20.0)).abs() < 1e-9);
        // From 1 to 2 Hz (an octave well past the cutoff) the roll-off is ≥ 30 dB (6 dB × order).
        let oct = db(sos.magnitude(2.0, 20.0)) - db(sos.magnitude(1.0, 20.0));
        assert!(oct < -30.0, "{oct}");
        assert!(db(sos.magnitude(5.0, 20.0)) < -100.0);
    }

    #[test]
    fn causal_filter_passes_dc_without_transient_and_kills_fast_tones() {
        let sos = Sos::butterworth_lowpass(5, 0.5, 20.0).unwrap();
        let flat = sos.filter(&[0.5; 300]);
        assert!(flat.iter().all(|v| (v - 0.5).abs() < 1e-12));
        let x: Vec<f64> = (0..2000)
            .map(|i| (2.0 * std::f64::consts::PI * 4.0 * i as f64 / 20.0).sin())
            .collect();
        let y = sos.filter(&x);
        assert!(y[500..].iter().all(|v| v.abs() < 1e-3));
        let z = sos.filtfilt(&x);
        // Both ends carry a start-up transient of a few time constants (~20 samples each).
        assert!(z[300..1700].iter().all(|v| v.abs() < 1e-3));
    }

    #[test]
    fn bad_designs_are_rejected() {
        assert!(Sos::butterworth_lowpass(5, 10.0, 20.0).is_err());
        assert!(Sos::butterworth_lowpass(0, 1.0, 20.0).is_err());
        assert!(Sos::butterworth_lowpass(3, 1.0, f64::NAN).is_err());
    }
}

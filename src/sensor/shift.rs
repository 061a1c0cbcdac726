//! What the training data did not cover: samples whose inputs lie outside the training
//! range, and test scores far worse than validation promised. Each becomes a warning that
//! begins `distribution shift:`, beside the scores it qualifies.

use crate::data::normalize::Normalizer;

/// An input is out of range when it lies beyond its training minimum or maximum by more
/// than this share of that span: a stance on a slope the flat runs never loaded, not the
/// jitter of a new run of the same gait.
pub const OUT_OF_RANGE_MARGIN: f64 = 0.1;

/// A test file's share of out-of-range samples above which it is warned about.
pub const OUT_OF_RANGE_WARNING: f64 = 0.01;

/// A test file's NMSE over the validation NMSE above which it is warned about.
pub const NMSE_WARNING_RATIO: f64 = 3.0;

/// A sample's flag: the reservoir is still inside its washout since the run began (its
/// state still remembers the zero start).
pub const FLAG_WARMUP: u8 = 1;

/// A sample's flag: an input lies outside the training range by more than
/// [`OUT_OF_RANGE_MARGIN`] of it.
pub const FLAG_OUT_OF_RANGE: u8 = 2;

/// Each input's bounds in normalised units, (min − m·span − offset) / scale and the max
/// alike; `None` where the normaliser has no training range (model files before version 2).
pub fn bounds(norm: &Normalizer) -> Option<Vec<(f64, f64)>> {
    let stats = norm.stats.as_ref()?;
    let w = norm.offset.len();
    if w == 0 {
        return None;
    }
    Some(
        (0..w)
            .map(|c| {
                let span = stats.max[c] - stats.min[c];
                let to = |v: f64| (v - norm.offset[c]) / norm.scale[c];
                (
                    to(stats.min[c] - OUT_OF_RANGE_MARGIN * span),
                    to(stats.max[c] + OUT_OF_RANGE_MARGIN * span),
                )
            })
            .collect(),
    )
}

/// Whether a row of normalised inputs lies outside `bounds` ([`bounds`]).
pub fn outside(row: &[f64], bounds: &[(f64, f64)]) -> bool {
    row.iter().zip(bounds).any(|(v, (lo, hi))| v < lo || v > hi)
}

/// Per row of `inputs` (normalised by `norm`, T × its width), whether any input lies
/// outside the training range by more than [`OUT_OF_RANGE_MARGIN`]. `None` where the
/// normaliser has no training range (model files before version 2).
pub fn out_of_range_rows(norm: &Normalizer, inputs: &[f64]) -> Option<Vec<bool>> {
    let bounds = bounds(norm)?;
    Some(
        inputs
            .chunks_exact(bounds.len())
            .map(|row| outside(row, &bounds))
            .collect(),
    )
}

/// The share of rows `from .. to` of `inputs` that are out of range ([`out_of_range_rows`]).
pub fn out_of_range_share(
    norm: &Normalizer,
    inputs: &[f64],
    from: usize,
    to: usize,
) -> Option<f64> {
    let w = norm.offset.len().max(1);
    let to = to.min(inputs.len() / w);
    let from = from.min(to);
    if from == to {
        return None;
    }
    let rows = out_of_range_rows(norm, &inputs[from * w..to * w])?;
    Some(rows.iter().filter(|&&o| o).count() as f64 / rows.len() as f64)
}

/// The `distribution shift:` warning for a test file scored `nmse` with `out_of_range` of
/// its samples out of range, against `validation` (the NMSE validation promised), if either
/// figure is past its threshold. Both figures are named either way.
pub fn warning(
    name: &str,
    nmse: f64,
    out_of_range: Option<f64>,
    validation: Option<f64>,
) -> Option<String> {
    let worse = matches!(validation, Some(v) if v > 0.0 && nmse > NMSE_WARNING_RATIO * v);
    let outside = matches!(out_of_range, Some(o) if o > OUT_OF_RANGE_WARNING);
    if !(worse || outside) {
        return None;
    }
    let against = match validation {
        Some(v) if v > 0.0 => format!(
            "NMSE {} against {} on validation ({:.1}×{})",
            fig(nmse),
            fig(v),
            nmse / v,
            if worse { ", over 3×" } else { "" }
        ),
        _ => format!("NMSE {} (no validation NMSE to compare)", fig(nmse)),
    };
    let range = match out_of_range {
        Some(o) => format!(
            "{:.1} % of its samples have an input beyond the training range by more than {:.0} % of it{}",
            100.0 * o,
            100.0 * OUT_OF_RANGE_MARGIN,
            if outside { ", over 1 %" } else { "" }
        ),
        None => "the model records no training range".to_string(),
    };
    Some(format!(
        "distribution shift: {name}: {against}; {range}: the training data may not cover it (another terrain, speed or robot); add such runs to training"
    ))
}

/// Four decimals, or three significant figures below 0.01: NMSE spans 1e-4 … 1.
fn fig(v: f64) -> String {
    if v.is_finite() && v != 0.0 && v.abs() < 1e-2 {
        format!("{v:.2e}")
    } else {
        format!("{v:.4}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::normalize::Scaling;

    #[test]
    fn a_sample_beyond_the_margin_is_out_of_range_whatever_the_scaling() {
        let train = [0.0, 10.0, 1.0, 20.0, 2.0, 30.0];
        for scaling in [Scaling::MinMax, Scaling::ZScore] {
            let n = Normalizer::fit(&train, 2, scaling).unwrap();
            // Column 0 spans 0 … 2 (margin 0.2), column 1 10 … 30 (margin 2).
            let test = [-0.19, 31.9, 2.21, 20.0, 1.0, 7.9];
            let rows = out_of_range_rows(&n, &n.transform(&test)).unwrap();
            assert_eq!(rows, [false, true, true], "{scaling:?}");
            let share = out_of_range_share(&n, &n.transform(&test), 1, 3).unwrap();
            assert_eq!(share, 1.0);
        }
    }

    #[test]
    fn the_warning_names_both_figures_and_only_comes_past_a_threshold() {
        assert_eq!(warning("a.csv", 0.02, Some(0.0), Some(0.01)), None);
        let w = warning("up.csv", 0.12, Some(0.004), Some(0.0012)).unwrap();
        assert!(w.starts_with("distribution shift: up.csv: NMSE 0.1200 against 1.20e-3 on validation (100.0×, over 3×); 0.4 % of its samples"), "{w}");
        let w = warning("up.csv", 0.02, Some(0.25), Some(0.01)).unwrap();
        assert!(w.contains("(2.0×); 25.0 % of its samples have an input beyond the training range by more than 10 % of it, over 1 %"), "{w}");
        assert!(warning("up.csv", 0.5, Some(0.0), None).is_none());
    }
}

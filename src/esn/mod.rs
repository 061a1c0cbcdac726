//! The method: reservoir, spectral radius and readouts. Knows nothing of files or robots.

pub mod bench;
pub mod kernel;
pub mod params;
pub mod probe;
pub mod readout;
pub mod reservoir;
pub(crate) mod simd;
pub mod spectral;

pub use params::{ReadoutKind, ReadoutParams, ReservoirParams, Rule, SparsityConvention};
pub use readout::{ErrorSums, LinearMap, Readout, Ridge, RidgePath, Rls};
pub use reservoir::Reservoir;

mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

/// The type of a readout feature value: `f32`, what [`Reservoir::harvest`] and
/// [`features`] produce (half the memory, and half the memory traffic, of f64 in the
/// readouts' passes over 25 000 × 100 states), or `f64` for any other data. Readouts widen
/// every value to f64, which is exact, and do all their arithmetic in f64: the same values
/// give the same bits whichever type carries them.
pub trait Feature: Copy + Into<f64> + sealed::Sealed + core::fmt::Debug + 'static {
    /// Whether the product of two values is exact in f64 (true for f32: 24 + 24
    /// significant bits fit in 53), so that a fused multiply-add rounds as an unfused one.
    const EXACT_PRODUCTS: bool;
    /// Whether the value is finite.
    fn finite(self) -> bool;
    /// `src` as f64: itself when it already is, otherwise widened into `buf`.
    fn widen<'a>(src: &'a [Self], buf: &'a mut Vec<f64>) -> &'a [f64];
    /// [`Feature::widen`] of rows of `sums.len()` values that also adds each row to
    /// `sums`, in row order, in the same pass.
    fn widen_and_sum<'a>(src: &'a [Self], sums: &mut [f64], buf: &'a mut Vec<f64>) -> &'a [f64];
}

/// Adds the rows of `rows` (each `sums.len()` values) to `sums`, in row order.
pub(crate) fn add_rows(rows: &[f64], sums: &mut [f64]) {
    if sums.is_empty() {
        return;
    }
    for r in rows.chunks_exact(sums.len()) {
        sums.iter_mut().zip(r).for_each(|(s, v)| *s += v);
    }
}

impl Feature for f64 {
    const EXACT_PRODUCTS: bool = false;
    #[inline]
    fn finite(self) -> bool {
        self.is_finite()
    }
    #[inline]
    fn widen<'a>(src: &'a [f64], _: &'a mut Vec<f64>) -> &'a [f64] {
        src
    }
    #[inline]
    fn widen_and_sum<'a>(src: &'a [f64], sums: &mut [f64], _: &'a mut Vec<f64>) -> &'a [f64] {
        add_rows(src, sums);
        src
    }
}

impl Feature for f32 {
    const EXACT_PRODUCTS: bool = true;
    #[inline]
    fn finite(self) -> bool {
        self.is_finite()
    }
    #[inline]
    fn widen<'a>(src: &'a [f32], buf: &'a mut Vec<f64>) -> &'a [f64] {
        buf.clear();
        buf.extend(src.iter().map(|&v| f64::from(v)));
        buf
    }
    #[inline]
    fn widen_and_sum<'a>(src: &'a [f32], sums: &mut [f64], buf: &'a mut Vec<f64>) -> &'a [f64] {
        let f = sums.len();
        if f == 0 {
            return Self::widen(src, buf);
        }
        let rows = src.len() / f;
        buf.resize(rows * f, 0.0);
        for (r, out) in src.chunks_exact(f).zip(buf.chunks_exact_mut(f)) {
            for ((s, o), v) in sums.iter_mut().zip(out.iter_mut()).zip(r) {
                let w = f64::from(*v);
                *o = w;
                *s += w;
            }
        }
        buf
    }
}

/// Readout features for T samples: each state row, followed by its input row when
/// `direct_inputs` is set. The inputs are rounded to f32, as the reservoir itself takes
/// them: every feature is an f32 value, whose products are exact in f64, so the ridge
/// readout's fused (relaxed-SIMD Wasm) and unfused XᵀX have the same bits.
pub fn features(
    states: &[f32],
    units: usize,
    inputs: &[f64],
    width: usize,
    direct_inputs: bool,
) -> Vec<f32> {
    if !direct_inputs {
        return states.to_vec();
    }
    let mut out = Vec::with_capacity(states.len() + inputs.len());
    for (x, u) in states.chunks_exact(units).zip(inputs.chunks_exact(width)) {
        out.extend_from_slice(x);
        out.extend(u.iter().map(|&v| v as f32));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn widening_with_sums_equals_widening_then_summing() {
        let x32: Vec<f32> = (0..21).map(|i| (i as f32 * 0.37).sin()).collect();
        let x64: Vec<f64> = x32.iter().map(|&v| f64::from(v)).collect();
        let (mut s32, mut s64, mut buf) = (vec![0.5; 3], vec![0.5; 3], Vec::new());
        let wide = f32::widen_and_sum(&x32, &mut s32, &mut buf).to_vec();
        assert_eq!(wide, x64);
        assert_eq!(f64::widen_and_sum(&x64, &mut s64, &mut buf), &x64[..]);
        let mut naive = vec![0.5; 3];
        add_rows(&x64, &mut naive);
        assert_eq!(s32, naive);
        assert_eq!(s64, naive);
        // No columns: nothing to sum, and no panic.
        assert_eq!(f32::widen_and_sum(&x32, &mut [], &mut buf), &x64[..]);
        assert_eq!(f64::widen_and_sum(&x64, &mut [], &mut buf), &x64[..]);
    }
}

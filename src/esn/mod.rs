//! The method: reservoir, spectral radius and readouts. Knows nothing of files or robots.

pub mod kernel;
pub mod params;
pub mod readout;
pub mod reservoir;
pub(crate) mod simd;
pub mod spectral;

pub use params::{ReadoutKind, ReadoutParams, ReservoirParams, SparsityConvention};
pub use readout::{LinearMap, Readout, Ridge, Rls};
pub use reservoir::Reservoir;

/// Readout features for T samples: each state row, followed by its input row when
/// `direct_inputs` is set. The inputs are rounded to f32, as the reservoir itself takes
/// them: every feature is then an f32 value, whose products are exact in f64, so the ridge
/// readout's fused (relaxed-SIMD Wasm) and unfused XᵀX have the same bits.
pub fn features(
    states: &[f64],
    units: usize,
    inputs: &[f64],
    width: usize,
    direct_inputs: bool,
) -> Vec<f64> {
    if !direct_inputs {
        return states.to_vec();
    }
    let mut out = Vec::with_capacity(states.len() + inputs.len());
    for (x, u) in states.chunks_exact(units).zip(inputs.chunks_exact(width)) {
        out.extend_from_slice(x);
        out.extend(u.iter().map(|&v| f64::from(v as f32)));
    }
    out
}

//! Synthetic benchmark data: 8 inputs, 4 outputs, the paper's sizes.

/// Inputs and targets of the benchmark.
#[derive(Debug, Clone)]
pub struct BenchData {
    /// T × 8.
    pub inputs: Vec<f64>,
    /// T × 4.
    pub targets: Vec<f64>,
}

/// Deterministic trot-like signals: two anti-phase pairs of torques at 1.6 Hz (20 Hz
/// sampling) with harmonics; targets are rectified mixtures.
pub fn synthetic(steps: usize) -> BenchData {
    let mut inputs = Vec::with_capacity(steps * 8);
    let mut targets = Vec::with_capacity(steps * 4);
    for t in 0..steps {
        let ph = t as f64 * 2.0 * std::f64::consts::PI * 1.6 / 20.0;
        for leg in 0..4 {
            let off = if leg == 0 || leg == 3 {
                0.0
            } else {
                std::f64::consts::PI
            };
            inputs.push(0.5 + 0.4 * libm::sin(ph + off));
            inputs.push(0.5 + 0.3 * libm::cos(2.0 * (ph + off)));
        }
        for leg in 0..4 {
            let off = if leg == 0 || leg == 3 {
                0.0
            } else {
                std::f64::consts::PI
            };
            targets.push(libm::sin(ph + off - 0.3).max(0.0));
        }
    }
    BenchData { inputs, targets }
}

use crate::error::Result;
use crate::esn::{Readout, ReadoutKind, ReadoutParams, Reservoir, ReservoirParams};

/// One benchmark set-up: data, a reservoir and its harvested states.
#[derive(Debug, Clone)]
pub struct BenchCase {
    /// The synthetic data.
    pub data: BenchData,
    /// The reservoir.
    pub reservoir: Reservoir,
    /// States of the last harvest.
    pub states: Vec<f32>,
}

impl BenchCase {
    /// Table 1 defaults but `units`; `steps` samples.
    pub fn new(units: usize, steps: usize) -> Result<Self> {
        let p = ReservoirParams {
            units,
            ..Default::default()
        };
        Ok(Self {
            data: synthetic(steps),
            reservoir: Reservoir::new(&p, 8)?,
            states: Vec::new(),
        })
    }
    /// Runs the reservoir over the data from a zero state.
    pub fn harvest(&mut self) -> Result<()> {
        self.reservoir.reset();
        self.states = self.reservoir.harvest(&self.data.inputs)?;
        Ok(())
    }
    /// Fits a readout on the kept states.
    pub fn fit(&self, kind: ReadoutKind) -> Result<()> {
        let rp = ReadoutParams {
            kind,
            ..Default::default()
        };
        Readout::fit(&rp, &self.states, &self.data.targets, 4).map(|_| ())
    }
}

/// A compact fingerprint of a default model with `seed` trained (RLS) on `steps`
/// synthetic samples: W_in, the bias, every 37th entry of W, the RLS and the ridge
/// readouts' weights and biases, and the last state. Compared natively and in Wasm.
pub fn determinism_probe(seed: u64, steps: usize) -> Result<Vec<f64>> {
    let p = ReservoirParams {
        seed,
        ..Default::default()
    };
    let data = synthetic(steps);
    let mut r = Reservoir::new(&p, 8)?;
    let states = r.harvest(&data.inputs)?;
    let rls = Readout::fit(&ReadoutParams::default(), &states, &data.targets, 4)?;
    let ridge_params = ReadoutParams {
        kind: ReadoutKind::Ridge,
        ..Default::default()
    };
    let ridge = Readout::fit(&ridge_params, &states, &data.targets, 4)?;
    let mut out = r.w_in().to_vec();
    out.extend_from_slice(r.bias());
    out.extend(r.w_dense().iter().step_by(37));
    for map in [&rls, &ridge] {
        out.extend_from_slice(&map.weights);
        out.extend_from_slice(&map.bias);
    }
    out.extend(r.state().iter().map(|&v| f64::from(v)));
    Ok(out)
}

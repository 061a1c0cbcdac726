//! Test data for the sensor's unit tests.

use crate::data::mapping::Dataset;

/// A toy "gait": targets are a delayed, rectified mix of the inputs, which needs memory.
pub(crate) fn toy(t: usize, phase: f64) -> Dataset {
    let mut inputs = Vec::new();
    let mut targets = Vec::new();
    for i in 0..t {
        let s = (i as f64 * 0.31 + phase).sin();
        let c = (i as f64 * 0.31 * 2.0 + phase).cos();
        inputs.extend([s * 2.0 + 1.0, c]);
        let lag = ((i as f64 - 3.0) * 0.31 + phase).sin();
        targets.push(10.0 * lag.max(0.0));
    }
    Dataset {
        name: "toy".into(),
        input_names: vec!["a".into(), "b".into()],
        target_names: vec!["y".into()],
        inputs,
        targets,
        terrain: None,
        joints: Vec::new(),
    }
}

//! The bench's bindings (cargo feature `bench`): the kernels `make bench-wasm` times in the
//! browser, timed by the caller (the core has no clock). Not in the page's module.

use js_sys::Float64Array;
use wasm_bindgen::prelude::*;

use super::js_err;

/// The performance clock of the page or of the worker the bench runs in.
fn performance() -> Result<web_sys::Performance, JsError> {
    let global = js_sys::global();
    let clock = match global.dyn_ref::<web_sys::Window>() {
        Some(w) => w.performance(),
        None => global
            .dyn_ref::<web_sys::WorkerGlobalScope>()
            .and_then(web_sys::WorkerGlobalScope::performance),
    };
    clock.ok_or_else(|| JsError::new("no performance clock in this context"))
}

/// Benchmark kernels, timed by the caller (the core has no clock).
#[wasm_bindgen]
pub struct Bench {
    inner: crate::esn::bench::BenchCase,
    /// This worker's half of a two-worker ridge fit, between `ridgeHalf` and `ridgeFinish`.
    half: Option<crate::esn::readout::RidgeSums>,
    /// The β lesson's path on the kept states, from `betaPath`.
    path: Option<crate::esn::RidgePath>,
}

fn map_values(m: &crate::esn::LinearMap) -> Float64Array {
    let v: Vec<f64> = m.weights.iter().chain(&m.bias).copied().collect();
    Float64Array::from(v.as_slice())
}

/// The ridge sums (flat, see `RidgeSums::to_vec`) of rows posted by the bench's first
/// worker: `features` of `units` f32 values a row, 4 targets a row.
#[wasm_bindgen(js_name = ridgeSums)]
pub fn ridge_sums(
    features: &[f32],
    targets: &[f64],
    units: usize,
    first_row: usize,
) -> Result<Float64Array, JsError> {
    let s = crate::esn::bench::ridge_sums(features, targets, units, first_row).map_err(js_err)?;
    Ok(Float64Array::from(s.to_vec().as_slice()))
}

#[wasm_bindgen]
impl Bench {
    /// Synthetic data of `steps` samples and a reservoir of `units`.
    #[wasm_bindgen(constructor)]
    pub fn new(units: usize, steps: usize) -> Result<Bench, JsError> {
        Ok(Bench {
            inner: crate::esn::bench::BenchCase::new(units, steps).map_err(js_err)?,
            half: None,
            path: None,
        })
    }
    /// Runs the reservoir over all steps (keeps the states).
    pub fn harvest(&mut self) -> Result<(), JsError> {
        self.inner.harvest().map_err(js_err)
    }
    /// Sums the kept states for the β lesson and decomposes their XᵀX once (kept).
    #[wasm_bindgen(js_name = betaPath)]
    pub fn beta_path(&mut self) -> Result<(), JsError> {
        self.path = Some(self.inner.beta_path().map_err(js_err)?);
        Ok(())
    }
    /// One point of the β curve from the kept path: the readout at β and its training NMSE.
    #[wasm_bindgen(js_name = betaPoint)]
    pub fn beta_point(&self, beta: f64) -> Result<f64, JsError> {
        let path = self
            .path
            .as_ref()
            .ok_or_else(|| JsError::new("call betaPath first"))?;
        crate::esn::bench::BenchCase::beta_point(path, beta).map_err(js_err)
    }
    /// Fits a ridge readout on the kept states.
    pub fn ridge(&self) -> Result<(), JsError> {
        self.inner
            .fit(crate::esn::ReadoutKind::Ridge)
            .map_err(js_err)
    }
    /// Weights (M × F) then biases of the two-worker ridge fit done in this worker alone:
    /// the bits `ridgeFinish` must give.
    #[wasm_bindgen(js_name = ridgeValues)]
    pub fn ridge_values(&self) -> Result<Float64Array, JsError> {
        Ok(map_values(&self.inner.ridge_map().map_err(js_err)?))
    }
    /// States (T_k × N, f32) of half `k` (0 or 1) of a two-worker ridge fit.
    #[wasm_bindgen(js_name = halfStates)]
    pub fn half_states(&self, k: usize) -> Result<js_sys::Float32Array, JsError> {
        let (x, _, _) = self.inner.ridge_half_rows(k).map_err(js_err)?;
        Ok(js_sys::Float32Array::from(x))
    }
    /// Targets (T_k × 4) of half `k`.
    #[wasm_bindgen(js_name = halfTargets)]
    pub fn half_targets(&self, k: usize) -> Result<Float64Array, JsError> {
        let (_, y, _) = self.inner.ridge_half_rows(k).map_err(js_err)?;
        Ok(Float64Array::from(y))
    }
    /// Copies half `k`'s states and targets into arrays the caller keeps from one fit to
    /// the next (a fresh 5 MB array costs its page faults every time); their lengths must be
    /// those of `halfStates` and `halfTargets`.
    #[wasm_bindgen(js_name = copyHalf)]
    pub fn copy_half(
        &self,
        k: usize,
        states: &js_sys::Float32Array,
        targets: &Float64Array,
    ) -> Result<(), JsError> {
        let (x, y, _) = self.inner.ridge_half_rows(k).map_err(js_err)?;
        if states.length() as usize != x.len() || targets.length() as usize != y.len() {
            return Err(JsError::new(&format!(
                "copyHalf: arrays of {} and {} values for half {k} of {} and {}",
                states.length(),
                targets.length(),
                x.len(),
                y.len()
            )));
        }
        states.copy_from(x);
        targets.copy_from(y);
        Ok(())
    }
    /// Index of the first row of half `k`.
    #[wasm_bindgen(js_name = halfFirstRow)]
    pub fn half_first_row(&self, k: usize) -> Result<usize, JsError> {
        Ok(self.inner.ridge_half_rows(k).map_err(js_err)?.2)
    }
    /// Sums half `k` here and keeps them for `ridgeFinish`.
    #[wasm_bindgen(js_name = ridgeHalf)]
    pub fn ridge_half(&mut self, k: usize) -> Result<(), JsError> {
        self.half = Some(self.inner.ridge_half(k).map_err(js_err)?);
        Ok(())
    }
    /// Adds the other worker's sums (from `ridgeSums`) to the kept half, in row order, and
    /// solves: weights then biases, the bits of `ridgeValues`.
    #[wasm_bindgen(js_name = ridgeFinish)]
    pub fn ridge_finish(&mut self, other: &[f64]) -> Result<Float64Array, JsError> {
        let other = crate::esn::readout::RidgeSums::from_slice(other).map_err(js_err)?;
        let mine = self
            .half
            .take()
            .ok_or_else(|| JsError::new("ridgeFinish before ridgeHalf"))?;
        Ok(map_values(
            &self.inner.ridge_finish([&mine, &other]).map_err(js_err)?,
        ))
    }
    /// Fits an RLS readout on the kept states.
    pub fn rls(&self) -> Result<(), JsError> {
        self.inner.fit(crate::esn::ReadoutKind::Rls).map_err(js_err)
    }
    /// Runs kernel `name` (`harvest`, `ridge` or `rls`) `runs` times and returns each run's
    /// milliseconds by the browser's performance clock, read here: no call into JavaScript
    /// between the two clock reads but the kernel's.
    pub fn timed(&mut self, name: &str, runs: usize) -> Result<Float64Array, JsError> {
        let clock = performance()?;
        let mut out = Vec::with_capacity(runs);
        for _ in 0..runs {
            let t0 = clock.now();
            match name {
                "harvest" => self.harvest()?,
                "ridge" => self.ridge()?,
                "rls" => self.rls()?,
                other => {
                    return Err(JsError::new(&format!(
                        "no kernel '{other}': harvest, ridge or rls"
                    )));
                }
            }
            out.push(clock.now() - t0);
        }
        Ok(Float64Array::from(out.as_slice()))
    }
    /// Reservoir inputs (T × 8) for a JavaScript baseline.
    pub fn inputs(&self) -> Float64Array {
        Float64Array::from(self.inner.data.inputs.as_slice())
    }
    /// Dense W (N × N) for a JavaScript baseline.
    pub fn w(&self) -> Float64Array {
        Float64Array::from(self.inner.reservoir.w_dense().as_slice())
    }
    /// W_in (N × 8) for a JavaScript baseline.
    pub fn w_in(&self) -> Float64Array {
        Float64Array::from(self.inner.reservoir.w_in())
    }
}

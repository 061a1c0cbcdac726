//! The only module that knows about JavaScript: thin `#[wasm_bindgen]` wrappers over
//! [`crate::app::session::Session`] and the simulator. No logic lives here:
//! values are converted with serde-wasm-bindgen, errors become `JsError`s carrying the
//! core's message, series come back as `Float64Array`s.

use js_sys::{Float64Array, Function, Uint32Array};
use serde::Serialize;
use wasm_bindgen::prelude::*;

use crate::app::session::{Role, TrainOptions};
use crate::app::workbench::Workbench;
use crate::data::faults::{FaultKind, FaultWindow};
use crate::data::mapping::ColumnMapping;
use crate::data::terrain::Terrain;
use crate::sensor::TrainConfig;
use crate::sensor::baselines::BaselineKind;

// The bench's kernels, built only for `make bench-wasm` and the browser tests: the page's
// module exports none of them.
#[cfg(feature = "bench")]
mod bench;
#[cfg(feature = "bench")]
pub use bench::{Bench, ridge_sums};

/// The core's error as a JavaScript `Error` with its message, and its variant in `kind`
/// (`crate::Error::kind`), so that the page can tell a bad cell from a cancelled training
/// without matching text.
fn js_err(e: crate::Error) -> JsError {
    let err = JsError::new(&e.to_string());
    let obj: JsValue = err.clone().into();
    // Setting a property on a fresh Error object cannot fail; if it did, the message stays.
    let _ = js_sys::Reflect::set(
        &obj,
        &JsValue::from_str("kind"),
        &JsValue::from_str(e.kind()),
    );
    err
}

fn to_js<T: Serialize>(v: &T) -> Result<JsValue, JsError> {
    v.serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsError::new(&e.to_string()))
}

fn from_js<T: serde::de::DeserializeOwned>(v: JsValue, what: &str) -> Result<T, JsError> {
    serde_wasm_bindgen::from_value(v).map_err(|e| JsError::new(&format!("{what}: {e}")))
}

/// The page's workbench (`crate::app::workbench::Workbench`): datasets, one per
/// robot's column layout, each an ESN session of loaded logs, mapping, parameters, trained
/// readouts and predictions. Every method but the dataset ones acts on the active dataset.
#[wasm_bindgen(js_name = Workbench)]
pub struct WasmWorkbench {
    inner: Workbench,
}

impl Default for WasmWorkbench {
    fn default() -> Self {
        Self::new()
    }
}

#[wasm_bindgen(js_class = Workbench)]
impl WasmWorkbench {
    /// An empty session with the paper's Table 1 defaults.
    #[wasm_bindgen(constructor)]
    pub fn new() -> WasmWorkbench {
        WasmWorkbench {
            inner: Workbench::new(),
        }
    }

    /// Parses a CSV log from bytes and adds it to the dataset of its column layout (a new
    /// one for a new layout), which becomes the active one; returns where it went
    /// (`crate::app::workbench::Loaded`). On error nothing changes.
    #[wasm_bindgen(js_name = loadLog)]
    pub fn load_log(&mut self, name: &str, bytes: &[u8]) -> Result<JsValue, JsError> {
        to_js(&self.inner.load(name, bytes).map_err(js_err)?)
    }

    /// The page's view of the workbench (`crate::app::workbench::Snapshot`): the datasets,
    /// and the active one's files, mapping, parameters and model.
    pub fn snapshot(&self) -> Result<JsValue, JsError> {
        to_js(&self.inner.snapshot())
    }

    /// Makes dataset `id` the active one.
    #[wasm_bindgen(js_name = selectDataset)]
    pub fn select_dataset(&mut self, id: u32) -> Result<(), JsError> {
        self.inner.select(id).map_err(js_err)
    }

    /// Names dataset `id`; an empty name goes back to its first file's.
    #[wasm_bindgen(js_name = renameDataset)]
    pub fn rename_dataset(&mut self, id: u32, name: &str) -> Result<(), JsError> {
        self.inner.rename(id, name).map_err(js_err)
    }

    /// Refuses, with the message `loadLog` would give, a log of `bytes` bytes that is over
    /// the size limit; call it with a file's size before reading the file.
    #[wasm_bindgen(js_name = checkSize)]
    pub fn check_size(&self, name: &str, bytes: f64) -> Result<(), JsError> {
        crate::data::table::check_size(name, bytes as u64).map_err(js_err)
    }

    /// Refuses, with the message `importModel` would give, a model file of `bytes` bytes
    /// that is over the size limit; call it with a file's size before reading the file.
    #[wasm_bindgen(js_name = checkModelSize)]
    pub fn check_model_size(&self, name: &str, bytes: f64) -> Result<(), JsError> {
        crate::sensor::model::check_size(name, bytes as u64).map_err(js_err)
    }

    /// Every budget the core enforces (`crate::limits::Limits`), for the page's fields.
    pub fn limits() -> Result<JsValue, JsError> {
        to_js(&crate::limits::LIMITS)
    }

    /// Each readout rule with its default parameters, RLS (the default) first
    /// (`crate::esn::ReadoutParams::of`), for the page's fields of the rule not in use.
    #[wasm_bindgen(js_name = readoutDefaults)]
    pub fn readout_defaults() -> Result<JsValue, JsError> {
        use crate::esn::{ReadoutKind, ReadoutParams};
        to_js(&[ReadoutKind::Rls, ReadoutKind::Ridge].map(ReadoutParams::of))
    }

    /// Every fault kind with its physical meaning, the default first
    /// (`crate::data::faults::FaultKind::catalogue`).
    #[wasm_bindgen(js_name = faultKinds)]
    pub fn fault_kinds() -> Result<JsValue, JsError> {
        to_js(&crate::data::faults::FaultKind::catalogue())
    }

    /// The leg and joint of each column name (`crate::data::legs::classify`), so that the
    /// page groups channels exactly as the fault schedule does.
    #[wasm_bindgen(js_name = classifyColumns)]
    pub fn classify_columns(names: Vec<String>) -> Result<JsValue, JsError> {
        let channels: Vec<_> = names
            .iter()
            .map(|n| crate::data::legs::classify(n))
            .collect();
        to_js(&channels)
    }

    /// Removes a loaded file.
    #[wasm_bindgen(js_name = removeFile)]
    pub fn remove_file(&mut self, name: &str) -> Result<(), JsError> {
        self.inner.session_mut().remove(name).map_err(js_err)
    }

    /// Sets a file's role (`"train"` or `"test"`) and whole-file terrain (or undefined).
    #[wasm_bindgen(js_name = setFile)]
    pub fn set_file(&mut self, name: &str, role: JsValue, terrain: JsValue) -> Result<(), JsError> {
        let role: Role = from_js(role, "role")?;
        let terrain: Option<Terrain> = from_js(terrain, "terrain")?;
        self.inner
            .session_mut()
            .set_file(name, role, terrain)
            .map_err(js_err)
    }

    /// Sets the column mapping; checked against every loaded file.
    #[wasm_bindgen(js_name = setMapping)]
    pub fn set_mapping(&mut self, mapping: JsValue) -> Result<(), JsError> {
        let m: ColumnMapping = from_js(mapping, "mapping")?;
        self.inner.session_mut().set_mapping(m).map_err(js_err)
    }

    /// The configuration `{config: {reservoir, readout, scaling}, options}`.
    pub fn config(&self) -> Result<JsValue, JsError> {
        let (c, o) = self.inner.session().config();
        to_js(&serde_json::json!({ "config": c, "options": o }))
    }

    /// Sets hyperparameters (missing fields take their defaults) and options.
    #[wasm_bindgen(js_name = setConfig)]
    pub fn set_config(&mut self, config: JsValue, options: JsValue) -> Result<(), JsError> {
        let c: TrainConfig = from_js(config, "config")?;
        let o: TrainOptions = from_js(options, "options")?;
        self.inner.session_mut().set_config(c, o).map_err(js_err)
    }

    /// Trains the readouts. `progress(fraction)` is called along the way; returning
    /// `false` from it cancels. Returns the evaluation.
    pub fn train(&mut self, progress: Option<Function>) -> Result<JsValue, JsError> {
        let mut cb = |f: f64| match &progress {
            Some(p) => p
                .call1(&JsValue::NULL, &JsValue::from_f64(f))
                .map(|v| v.as_bool() != Some(false))
                .unwrap_or(true),
            None => true,
        };
        to_js(&self.inner.session_mut().train(&mut cb).map_err(js_err)?)
    }

    /// Sets test faults `[{channels, start, end, kind?, seed?}]` and re-predicts; returns the
    /// evaluation.
    #[wasm_bindgen(js_name = setFaults)]
    pub fn set_faults(&mut self, faults: JsValue) -> Result<JsValue, JsError> {
        let f: Vec<FaultWindow> = from_js(faults, "faults")?;
        to_js(&self.inner.session_mut().set_faults(f).map_err(js_err)?)
    }

    /// Starts live estimation for rows named by `columns` (e.g. `Simulation.header()`).
    #[wasm_bindgen(js_name = liveStart)]
    pub fn live_start(&mut self, columns: Vec<String>) -> Result<(), JsError> {
        self.inner
            .session_mut()
            .live_start(&columns)
            .map_err(js_err)
    }

    /// One live row; `faults` = `[[input, kind], …]`, model inputs whose sensors are broken
    /// and what they read (`"zero"`, `"minimum"`, …). Returns the targets (original units),
    /// then the raw terrain output if trained.
    #[wasm_bindgen(js_name = liveStep)]
    pub fn live_step(&mut self, row: &[f64], faults: JsValue) -> Result<Float64Array, JsError> {
        let faults: Vec<(usize, FaultKind)> = from_js(faults, "faults")?;
        let out = self
            .inner
            .session_mut()
            .live_step(row, &faults)
            .map_err(js_err)?;
        Ok(Float64Array::from(out.as_slice()))
    }

    /// Starts a robot link for the current model (`crate::data::link`), from a zero state:
    /// the columns it reads and the topics it would publish (`LinkPlan`).
    #[wasm_bindgen(js_name = linkStart)]
    pub fn link_start(&mut self) -> Result<JsValue, JsError> {
        to_js(&self.inner.session_mut().link_start().map_err(js_err)?)
    }

    /// Starts a link that reads a CSV stream (a serial port's lines), named `name` in
    /// errors: the columns it reads (`LinkPlan`).
    #[wasm_bindgen(js_name = serialStart)]
    pub fn serial_start(&mut self, name: &str) -> Result<JsValue, JsError> {
        to_js(
            &self
                .inner
                .session_mut()
                .serial_start(name)
                .map_err(js_err)?,
        )
    }

    /// A piece of the serial link's CSV stream, `faults` as for `liveStep`: what its
    /// complete lines did (`LinkUpdate`).
    #[wasm_bindgen(js_name = linkSerial)]
    pub fn link_serial(&mut self, text: &str, faults: JsValue) -> Result<JsValue, JsError> {
        let faults: Vec<(usize, FaultKind)> = from_js(faults, "faults")?;
        to_js(
            &self
                .inner
                .session_mut()
                .link_serial(text, &faults)
                .map_err(js_err)?,
        )
    }

    /// Starts or stops publishing the estimates back: the text frame to send, or null.
    #[wasm_bindgen(js_name = linkPublish)]
    pub fn link_publish(&mut self, on: bool) -> Result<Option<String>, JsError> {
        self.inner.session_mut().link_publish(on).map_err(js_err)
    }

    /// A batch of binary frames (an array of `Uint8Array`), `faults` as for `liveStep`:
    /// what they did (`LinkUpdate`); a frame refused is named there, the rest still read.
    #[wasm_bindgen(js_name = linkFrames)]
    pub fn link_frames(
        &mut self,
        frames: js_sys::Array,
        faults: JsValue,
    ) -> Result<JsValue, JsError> {
        let faults: Vec<(usize, FaultKind)> = from_js(faults, "faults")?;
        let frames: Vec<Vec<u8>> = frames
            .iter()
            .map(|f| js_sys::Uint8Array::new(&f).to_vec())
            .collect();
        to_js(
            &self
                .inner
                .session_mut()
                .link_frames(&frames, &faults)
                .map_err(js_err)?,
        )
    }

    /// What the link holds now (`LinkUpdate`): the window's scores, latency, counts.
    #[wasm_bindgen(js_name = linkUpdate)]
    pub fn link_update(&self) -> Result<JsValue, JsError> {
        to_js(&self.inner.session().link_update().map_err(js_err)?)
    }

    /// The frames to send since the last call (an array of `Uint8Array`): the estimates
    /// published back.
    #[wasm_bindgen(js_name = linkOutbox)]
    pub fn link_outbox(&mut self) -> Result<js_sys::Array, JsError> {
        let out = self.inner.session_mut().link_outbox().map_err(js_err)?;
        Ok(out
            .iter()
            .map(|f| JsValue::from(js_sys::Uint8Array::from(f.as_slice())))
            .collect())
    }

    /// The latencies (ms) the page measured for its last batch's rows.
    #[wasm_bindgen(js_name = linkLatencies)]
    pub fn link_latencies(&mut self, ms: &[f64]) -> Result<(), JsError> {
        self.inner.session_mut().link_latencies(ms).map_err(js_err)
    }

    /// The last 10 s as columns (an array of `Float64Array`): time, each output's
    /// estimate, each target's measured force.
    #[wasm_bindgen(js_name = linkWindow)]
    pub fn link_window(&self) -> Result<js_sys::Array, JsError> {
        let cols = self.inner.session().link_window().map_err(js_err)?;
        Ok(cols
            .iter()
            .map(|c| JsValue::from(Float64Array::from(c.as_slice())))
            .collect())
    }

    /// Starts recording what arrives.
    #[wasm_bindgen(js_name = linkRecord)]
    pub fn link_record(&mut self) -> Result<(), JsError> {
        self.inner.session_mut().link_record().map_err(js_err)
    }

    /// The recording so far as an MCAP bag of the stream's messages (a Foxglove link's).
    #[wasm_bindgen(js_name = linkRecordingMcap)]
    pub fn link_recording_mcap(&self) -> Result<Vec<u8>, JsError> {
        self.inner.session().link_recording_mcap().map_err(js_err)
    }

    /// Ends the recording: a CSV log of it, to load as a file.
    #[wasm_bindgen(js_name = linkRecording)]
    pub fn link_recording(&mut self) -> Result<String, JsError> {
        self.inner.session_mut().link_recording().map_err(js_err)
    }

    /// A text frame of the robot's server: what it said (`LinkEvent`).
    #[wasm_bindgen(js_name = linkText)]
    pub fn link_text(&mut self, frame: &str) -> Result<JsValue, JsError> {
        to_js(&self.inner.session_mut().link_text(frame).map_err(js_err)?)
    }

    /// The subscribe request for every channel echoleg reads and has not subscribed to:
    /// the text frame to send, or null.
    #[wasm_bindgen(js_name = linkSubscribe)]
    pub fn link_subscribe(&mut self) -> Result<Option<String>, JsError> {
        self.inner.session_mut().link_subscribe().map_err(js_err)
    }

    /// A binary frame of the robot's server, `faults` as for `liveStep`: the rows it
    /// completes, one after another, each `[t, outputs…, measured targets…]`.
    #[wasm_bindgen(js_name = linkBinary)]
    pub fn link_binary(&mut self, frame: &[u8], faults: JsValue) -> Result<Float64Array, JsError> {
        let faults: Vec<(usize, FaultKind)> = from_js(faults, "faults")?;
        let rows = self
            .inner
            .session_mut()
            .link_binary(frame, &faults)
            .map_err(js_err)?;
        Ok(Float64Array::from(rows.concat().as_slice()))
    }

    /// What the link has done since it started (`LinkCounts`).
    #[wasm_bindgen(js_name = linkCounts)]
    pub fn link_counts(&self) -> Result<JsValue, JsError> {
        to_js(&self.inner.session().link_counts().map_err(js_err)?)
    }

    /// Ends the link; the model and the files stay.
    #[wasm_bindgen(js_name = linkStop)]
    pub fn link_stop(&mut self) {
        self.inner.session_mut().link_stop();
    }

    /// The last live step's flags and contact (`LiveStatus`).
    #[wasm_bindgen(js_name = liveStatus)]
    pub fn live_status(&self) -> Result<JsValue, JsError> {
        to_js(&self.inner.session().live_status().map_err(js_err)?)
    }

    /// The baselines' estimates at the last live step: `[[kind, values], …]`, original units.
    #[wasm_bindgen(js_name = liveBaselines)]
    pub fn live_baselines(&self) -> Result<JsValue, JsError> {
        to_js(&self.inner.session().live_baselines().map_err(js_err)?)
    }

    /// A file's stretches of samples with an input out of the training range: `[first, end,
    /// first, end, …]`.
    #[wasm_bindgen(js_name = outOfRangeSpans)]
    pub fn out_of_range_spans(&self, file: &str) -> Result<Uint32Array, JsError> {
        let v = self
            .inner
            .session()
            .out_of_range_spans(file)
            .map_err(js_err)?;
        let v: Vec<u32> = v.into_iter().map(|x| x as u32).collect();
        Ok(Uint32Array::from(v.as_slice()))
    }

    /// Predicted or actual values of one target for one file, in original units.
    pub fn series(
        &self,
        file: &str,
        target: usize,
        predicted: bool,
    ) -> Result<Float64Array, JsError> {
        let v = self
            .inner
            .session()
            .series(file, target, predicted)
            .map_err(js_err)?;
        Ok(Float64Array::from(v.as_slice()))
    }

    /// One baseline's (`"fir"`, `"linear"`, `"static_knee"`) estimate of one target for
    /// one file, in original units, under the current faults.
    #[wasm_bindgen(js_name = baselineSeries)]
    pub fn baseline_series(
        &self,
        file: &str,
        target: usize,
        kind: JsValue,
    ) -> Result<Float64Array, JsError> {
        let kind: BaselineKind = from_js(kind, "baseline")?;
        let v = self
            .inner
            .session()
            .baseline_series(file, target, kind)
            .map_err(js_err)?;
        Ok(Float64Array::from(v.as_slice()))
    }

    /// The baselines fitted for the model: `[[kind, samples read], …]`.
    pub fn baselines(&self) -> Result<JsValue, JsError> {
        to_js(&self.inner.session().baselines())
    }

    /// Terrain output of a file: `kind` 0 = raw, 1 = filtered, 2 = true target,
    /// 3 = window decisions (see the core's `Session::terrain_series`).
    #[wasm_bindgen(js_name = terrainSeries)]
    pub fn terrain_series(&self, file: &str, kind: usize) -> Result<Float64Array, JsError> {
        let s = self.inner.session().terrain_series(file).map_err(js_err)?;
        let v = s
            .get(kind)
            .ok_or_else(|| JsError::new("kind must be 0, 1, 2 or 3"))?;
        Ok(Float64Array::from(v.as_slice()))
    }

    /// Reservoir states of a file, rows `from .. from + count`, row-major.
    pub fn states(&self, file: &str, from: usize, count: usize) -> Result<Float64Array, JsError> {
        let v = self
            .inner
            .session()
            .states(file, from, count)
            .map_err(js_err)?;
        Ok(Float64Array::from(v.as_slice()))
    }

    /// The mean |x(n) − x(n − 1)| of `states` (T × `units`, row-major): how fast they move.
    #[wasm_bindgen(js_name = meanStepChange)]
    pub fn mean_step_change(states: &[f64], units: usize) -> f64 {
        crate::esn::probe::mean_step_change(states, units)
    }

    /// Lesson 1: the states of a reservoir like the model's at `leak_rate` over a file,
    /// rows `from .. from + count`, row-major.
    #[wasm_bindgen(js_name = statesAtLeak)]
    pub fn states_at_leak(
        &self,
        file: &str,
        leak_rate: f64,
        from: usize,
        count: usize,
    ) -> Result<Float64Array, JsError> {
        let v = self
            .inner
            .session()
            .states_at_leak(file, leak_rate, from, count)
            .map_err(js_err)?;
        Ok(Float64Array::from(v.as_slice()))
    }

    /// A file's states as the teaching heatmap draws them (`RhythmView`: `order`,
    /// `deviation`, `scale`).
    #[wasm_bindgen(js_name = rhythmView)]
    pub fn rhythm_view(&self, file: &str, from: usize, count: usize) -> Result<JsValue, JsError> {
        to_js(
            &self
                .inner
                .session()
                .rhythm_view(file, from, count)
                .map_err(js_err)?,
        )
    }

    /// Eigenvalues of W, interleaved `[re0, im0, re1, im1, …]`.
    pub fn eigenvalues(&self) -> Result<Float64Array, JsError> {
        let ev = self.inner.session().eigenvalues().map_err(js_err)?;
        let flat: Vec<f64> = ev.iter().flat_map(|&(r, i)| [r, i]).collect();
        Ok(Float64Array::from(flat.as_slice()))
    }

    /// Normalised inputs of a file after the current faults, rows `from .. from + count`,
    /// row-major.
    pub fn inputs(&self, file: &str, from: usize, count: usize) -> Result<Float64Array, JsError> {
        let v = self
            .inner
            .session()
            .inputs(file, from, count)
            .map_err(js_err)?;
        Ok(Float64Array::from(v.as_slice()))
    }

    /// Train and test NMSE of a ridge readout at each β (`BetaCurve`).
    #[wasm_bindgen(js_name = betaCurve)]
    pub fn beta_curve(&mut self, betas: &[f64]) -> Result<JsValue, JsError> {
        to_js(&self.inner.session_mut().beta_curve(betas).map_err(js_err)?)
    }

    /// The ridge readout's weights at β, targets × features row-major.
    #[wasm_bindgen(js_name = betaWeights)]
    pub fn beta_weights(&mut self, beta: f64) -> Result<Float64Array, JsError> {
        let v = self
            .inner
            .session_mut()
            .beta_weights(beta)
            .map_err(js_err)?;
        Ok(Float64Array::from(v.as_slice()))
    }

    /// The largest |weight| of the β lesson's readout over the slider's range: the bars' scale.
    #[wasm_bindgen(js_name = betaWeightScale)]
    pub fn beta_weight_scale(&mut self) -> Result<f64, JsError> {
        self.inner.session_mut().beta_weight_scale().map_err(js_err)
    }

    /// The distance between two copies of a reservoir like the model's at each step.
    #[wasm_bindgen(js_name = echoDistance)]
    pub fn echo_distance(
        &self,
        file: &str,
        spectral_radius: f64,
        leak_rate: f64,
        steps: usize,
        seed: u32,
    ) -> Result<Float64Array, JsError> {
        let v = self
            .inner
            .session()
            .echo_distance(file, spectral_radius, leak_rate, steps, seed.into())
            .map_err(js_err)?;
        Ok(Float64Array::from(v.as_slice()))
    }

    /// How far an impulse on input `channel` at step `at` moves the states, per step.
    #[wasm_bindgen(js_name = impulseResponse)]
    pub fn impulse_response(
        &self,
        file: &str,
        spectral_radius: f64,
        leak_rate: f64,
        channel: usize,
        at: usize,
        steps: usize,
    ) -> Result<Float64Array, JsError> {
        let v = self
            .inner
            .session()
            .impulse_response(file, spectral_radius, leak_rate, channel, at, steps)
            .map_err(js_err)?;
        Ok(Float64Array::from(v.as_slice()))
    }

    /// The memory capacity of a reservoir like the model's on input `channel`
    /// (`MemoryCapacity`).
    #[wasm_bindgen(js_name = memoryCapacity)]
    pub fn memory_capacity(
        &self,
        spectral_radius: f64,
        leak_rate: f64,
        channel: usize,
        max_delay: usize,
        steps: usize,
        seed: u32,
    ) -> Result<JsValue, JsError> {
        to_js(
            &self
                .inner
                .session()
                .memory_capacity(
                    spectral_radius,
                    leak_rate,
                    channel,
                    max_delay,
                    steps,
                    seed.into(),
                )
                .map_err(js_err)?,
        )
    }

    /// The FIR baseline's NMSE on the validation rows the sweep scores.
    #[wasm_bindgen(js_name = tuneFirNmse)]
    pub fn tune_fir_nmse(&self) -> Result<f64, JsError> {
        self.inner.session().tune_fir_nmse().map_err(js_err)
    }

    /// What the sweep workers need to search the grid `spec` (`Grid::parse`; empty: the
    /// default grid) on the training rows (`TuneData`).
    #[wasm_bindgen(js_name = tuneData)]
    pub fn tune_data(&self, spec: &str) -> Result<JsValue, JsError> {
        let grid = if spec.is_empty() {
            crate::sensor::tune::Grid::default()
        } else {
            crate::sensor::tune::Grid::parse(spec).map_err(js_err)?
        };
        to_js(&self.inner.session().tune_data(&grid).map_err(js_err)?)
    }

    /// How many trials `grid` (`Grid`) holds: its cells times its seeds.
    #[wasm_bindgen(js_name = trialCount)]
    pub fn trial_count(grid: JsValue) -> Result<usize, JsError> {
        let grid: crate::sensor::tune::Grid = from_js(grid, "grid")?;
        Ok(grid.trial_count())
    }

    /// The heat map's cells of `grid` (`Grid`) from the trial scores so far
    /// (`TrialScore[]`): the mean over seeds, NaN where none has come.
    #[wasm_bindgen(js_name = sweepCells)]
    pub fn sweep_cells(grid: JsValue, scores: JsValue) -> Result<Float64Array, JsError> {
        let grid: crate::sensor::tune::Grid = from_js(grid, "grid")?;
        let scores: Vec<crate::sensor::tune::TrialScore> = from_js(scores, "scores")?;
        let cells = crate::sensor::tune::Tuned::cells(&grid, &scores);
        Ok(Float64Array::from(cells.as_slice()))
    }

    /// The fault lesson (`FaultPair`): target `target` of `file` with model inputs
    /// `channels` reading zero over rows `start .. end`, by the lab's network trained
    /// without faults and with the paper's schedule.
    #[wasm_bindgen(js_name = faultPair)]
    pub fn fault_pair(
        &mut self,
        file: &str,
        channels: &[u32],
        target: usize,
        start: usize,
        end: usize,
    ) -> Result<JsValue, JsError> {
        let channels: Vec<usize> = channels.iter().map(|&c| c as usize).collect();
        to_js(
            &self
                .inner
                .session_mut()
                .fault_pair(file, &channels, target, start, end)
                .map_err(js_err)?,
        )
    }

    /// The sizes of the lessons' figures (`LessonSizes`).
    #[wasm_bindgen(js_name = lessonSizes)]
    pub fn lesson_sizes() -> Result<JsValue, JsError> {
        to_js(&crate::app::lessons::LessonSizes::DEFAULT)
    }

    /// Input names of the trained model.
    #[wasm_bindgen(js_name = inputNames)]
    pub fn input_names(&self) -> Result<JsValue, JsError> {
        to_js(&self.inner.session().input_names().map_err(js_err)?)
    }

    /// Target names of the trained model.
    #[wasm_bindgen(js_name = targetNames)]
    pub fn target_names(&self) -> Result<JsValue, JsError> {
        to_js(&self.inner.session().target_names().map_err(js_err)?)
    }

    /// The trained model as a versioned JSON text.
    #[wasm_bindgen(js_name = exportModel)]
    pub fn export_model(&self) -> Result<String, JsError> {
        self.inner.session().export_model().map_err(js_err)
    }

    /// The trained model as C99 for a robot's controller: its files and what it costs.
    #[wasm_bindgen(js_name = exportC)]
    pub fn export_c(&self) -> Result<JsValue, JsError> {
        to_js(&self.inner.session().export_c().map_err(js_err)?)
    }

    /// Loads a model file; on error the current model stays.
    #[wasm_bindgen(js_name = importModel)]
    pub fn import_model(&mut self, name: &str, text: &str) -> Result<JsValue, JsError> {
        to_js(
            &self
                .inner
                .session_mut()
                .import_model(name, text)
                .map_err(js_err)?,
        )
    }
}

/// Readout weights and reservoir weights of a default model trained on given inputs,
/// for the native-vs-Wasm determinism test: `[W (N×N), W_in, readout weights]`.
#[wasm_bindgen(js_name = determinismProbe)]
pub fn determinism_probe(seed: u64, steps: usize) -> Result<Float64Array, JsError> {
    let v = crate::esn::bench::determinism_probe(seed, steps).map_err(js_err)?;
    Ok(Float64Array::from(v.as_slice()))
}

/// One sweep worker's share of a search: the training parts made once, any trial scored.
#[wasm_bindgen]
pub struct Sweeper {
    inner: crate::sensor::tune::Sweeper,
}

#[wasm_bindgen]
impl Sweeper {
    /// Checks the `TuneData` the page's worker sent and makes its datasets.
    #[wasm_bindgen(constructor)]
    pub fn new(data: JsValue) -> Result<Sweeper, JsError> {
        let data = from_js(data, "tune data")?;
        Ok(Sweeper {
            inner: crate::sensor::tune::Sweeper::new(data).map_err(js_err)?,
        })
    }
    /// Trials in the grid.
    #[wasm_bindgen(js_name = trialCount)]
    pub fn trial_count(&self) -> usize {
        self.inner.trials().len()
    }
    /// Trial `i` and its validation NMSE (`TrialScore`).
    pub fn score(&self, i: usize) -> Result<JsValue, JsError> {
        to_js(&self.inner.score(i).map_err(js_err)?)
    }
}

/// The simulated quadruped, stepped live by the page: one 50 ms tick at a time.
#[wasm_bindgen]
pub struct Simulation {
    inner: crate::sim::Simulator,
}

#[wasm_bindgen]
impl Simulation {
    /// Stands the robot up on a slope of `slope_deg` (+ uphill) with a seed.
    #[wasm_bindgen(constructor)]
    pub fn new(slope_deg: f64, seed: u64) -> Result<Simulation, JsError> {
        let params = crate::sim::SimParams {
            slope_deg,
            seed,
            ..Default::default()
        };
        Ok(Simulation {
            inner: crate::sim::Simulator::new(params).map_err(js_err)?,
        })
    }

    /// The canonical column names of a log (`t, terrain, …`).
    pub fn header() -> Vec<String> {
        crate::sim::csv_header()
            .split(',')
            .map(str::to_string)
            .collect()
    }

    /// The names of the values `tick` returns: the header without `terrain`.
    #[wasm_bindgen(js_name = tickColumns)]
    pub fn tick_columns() -> Vec<String> {
        crate::sim::tick_columns()
    }

    /// Simulates one sample; returns `t`, 12 torques, 12 angles, 4 GRFs, base_x, base_z.
    pub fn tick(&mut self) -> Result<Float64Array, JsError> {
        let s = self.inner.sample().map_err(js_err)?;
        Ok(Float64Array::from(s.to_row().as_slice()))
    }

    /// Side-view poses: trunk x, y, pitch, then per leg hip, knee, foot (x, y).
    pub fn pose(&self) -> Float64Array {
        Float64Array::from(self.inner.pose().side_view().as_slice())
    }

    /// The 3D pose: trunk centre (x, y, z), rotation quaternion (x, y, z, w), then per leg
    /// hip, knee, foot (x, y, z); x forward, y up from the ground, z to the right.
    pub fn pose3d(&self) -> Float64Array {
        Float64Array::from(self.inner.pose().to_flat().as_slice())
    }

    /// The drawn body's sizes (m): trunk length, height, width, then the foot radius.
    pub fn body(&self) -> Float64Array {
        let r = &self.inner.params().robot;
        let [l, h, w] = r.trunk_size;
        Float64Array::from([l, h, w, r.foot_radius].as_slice())
    }

    /// Simulates `samples` samples and returns them as canonical CSV text.
    pub fn csv(&mut self, samples: usize) -> Result<String, JsError> {
        let slope = self.inner.params().slope_deg;
        let s = (0..samples)
            .map(|_| self.inner.sample())
            .collect::<crate::Result<Vec<_>>>()
            .map_err(js_err)?;
        Ok(crate::sim::to_csv(&s, crate::sim::terrain_label(slope)))
    }
}

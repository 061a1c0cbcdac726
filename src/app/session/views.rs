//! The series the page's plots and the reservoir view draw, from the harvested runs.

use super::*;

impl Session {
    pub(super) fn harvested(&self, name: &str) -> Result<&Harvested> {
        self.harvested
            .iter()
            .find(|h| h.data.name == name)
            .ok_or_else(|| Error::NotReady(format!("'{name}' has no predictions; train first")))
    }

    /// Predicted (`predicted` = true) or actual values of target `target` for a file, in
    /// original units.
    pub fn series(&self, name: &str, target: usize, predicted: bool) -> Result<Vec<f64>> {
        let sensor = self.sensor()?;
        let h = self.harvested(name)?;
        check_target(sensor, target)?;
        let src = if predicted {
            &h.run.prediction
        } else {
            &h.run.truth
        };
        Ok(original_units(sensor, src, target))
    }

    /// The file's stretches of samples with an input beyond the training range
    /// ([`crate::sensor::shift::out_of_range_rows`]), as (first, one past the last) pairs
    /// flattened; empty where none is, or the model records no training range.
    pub fn out_of_range_spans(&self, name: &str) -> Result<Vec<usize>> {
        let sensor = self.sensor()?;
        let h = self.harvested(name)?;
        let rows = crate::sensor::shift::out_of_range_rows(&sensor.input_norm, &h.run.inputs)
            .unwrap_or_default();
        let mut out = Vec::new();
        let mut start = None;
        for (i, &o) in rows.iter().chain(std::iter::once(&false)).enumerate() {
            match (o, start) {
                (true, None) => start = Some(i),
                (false, Some(a)) => {
                    out.extend([a, i]);
                    start = None;
                }
                _ => {}
            }
        }
        Ok(out)
    }

    /// One baseline's estimate of one target for one file, in original units, from the
    /// same (faulted) inputs as the ESN's: what a filter without a reservoir makes of them.
    pub fn baseline_series(
        &self,
        name: &str,
        target: usize,
        kind: BaselineKind,
    ) -> Result<Vec<f64>> {
        let sensor = self.sensor()?;
        let h = self.harvested(name)?;
        check_target(sensor, target)?;
        let b = self
            .baselines
            .iter()
            .find(|b| b.kind == kind)
            .ok_or_else(|| {
                Error::NotReady(format!(
                    "no {} baseline was fitted for this model",
                    kind.name()
                ))
            })?;
        Ok(original_units(sensor, &b.run(&h.run)?.prediction, target))
    }

    /// The baselines fitted for the current model, with the samples each reads.
    pub fn baselines(&self) -> Vec<(BaselineKind, usize)> {
        self.baselines.iter().map(|b| (b.kind, b.window)).collect()
    }

    /// Terrain series of a file, one value per sample: the raw readout output, the
    /// output low-passed exactly as the classifier sees it (over the whole file), the true
    /// target (NaN when unlabelled) and the class target decided for
    /// each window (NaN outside windows).
    pub fn terrain_series(&self, name: &str) -> Result<[Vec<f64>; 4]> {
        let sensor = self.sensor()?;
        let h = self.harvested(name)?;
        let raw = sensor.terrain_output(&h.run)?;
        let n = raw.len();
        let mut filtered = vec![f64::NAN; n];
        let mut decided = vec![f64::NAN; n];
        let mut truth = vec![f64::NAN; n];
        if let Some(labels) = &h.data.terrain {
            for (t, l) in truth.iter_mut().zip(labels) {
                *t = l.target();
            }
            let from = h.terrain_end.min(n);
            let tr = self.classify(h, &raw, labels)?;
            filtered = tr.filtered;
            let w = self.options.terrain_window;
            for (k, &d) in tr.decisions.iter().enumerate() {
                let a = from + k * w;
                decided[a..a + w].fill(Terrain::ALL[d].target());
            }
        } else {
            let sos = crate::data::filter::terrain_filter(self.options.sample_rate)?;
            filtered = sos.filter(&raw);
        }
        Ok([raw, filtered, truth, decided])
    }

    /// Reservoir states of a file, rows `from .. from + count`, T × N row-major.
    pub fn states(&self, name: &str, from: usize, count: usize) -> Result<Vec<f64>> {
        let n = self.sensor()?.reservoir.units();
        let states = rows(&self.harvested(name)?.run.states, n, from, count);
        Ok(states.iter().map(|&v| f64::from(v)).collect())
    }

    /// Lesson 1's traces: the states a reservoir like the model's but with `leak_rate`
    /// takes over file `name` from its start, rows `from .. from + count`, T × units
    /// row-major (see [`probe::mean_step_change`] for how fast they move). At the model's
    /// leak rate these are the model's states.
    pub fn states_at_leak(
        &self,
        name: &str,
        leak_rate: f64,
        from: usize,
        count: usize,
    ) -> Result<Vec<f64>> {
        let sensor = self.sensor()?;
        let mut r = lessons::like(sensor, sensor.reservoir.params().spectral_radius, leak_rate)?;
        let states = r.harvest(self.inputs_of(name, from.saturating_add(count))?)?;
        Ok(rows(&states, r.units(), from, count)
            .iter()
            .map(|&v| f64::from(v))
            .collect())
    }

    /// A file's states, rows `from .. from + count`, as the teaching heatmap draws them
    /// ([`probe::rhythm_view`]: deviations from each unit's mean, units by gait phase).
    pub fn rhythm_view(&self, name: &str, from: usize, count: usize) -> Result<probe::RhythmView> {
        let n = self.sensor()?.reservoir.units();
        let states = rows(&self.harvested(name)?.run.states, n, from, count);
        Ok(probe::rhythm_view(states, n, self.options.sample_rate))
    }

    /// Eigenvalues of the trained (or, untrained, of a freshly built) reservoir's W.
    pub fn eigenvalues(&self) -> Result<Vec<(f64, f64)>> {
        let r = match &self.sensor {
            Some(s) => s.reservoir.clone(),
            None => crate::esn::Reservoir::new(&self.config.reservoir, 1)?,
        };
        spectral::eigenvalues(&r.w_dense(), r.units())
    }

    /// The first `steps` rows (fewer if the file is shorter) of a file's normalised inputs
    /// after the current faults, T × inputs.
    pub(super) fn inputs_of(&self, name: &str, steps: usize) -> Result<&[f64]> {
        let width = self.sensor()?.input_names.len();
        Ok(rows(&self.harvested(name)?.run.inputs, width, 0, steps))
    }

    /// Normalised inputs of a file after the current faults, rows `from .. from + count`,
    /// T × inputs row-major.
    pub fn inputs(&self, name: &str, from: usize, count: usize) -> Result<Vec<f64>> {
        let width = self.sensor()?.input_names.len();
        Ok(rows(&self.harvested(name)?.run.inputs, width, from, count).to_vec())
    }
}

/// Refuses a target index the model does not have.
pub(super) fn check_target(sensor: &SoftSensor, target: usize) -> Result<()> {
    let nt = sensor.target_names.len();
    if target >= nt {
        return Err(Error::param(
            "target",
            target,
            format!("the model has {nt} targets"),
        ));
    }
    Ok(())
}

/// Target `target` of T × targets normalised `values`, in original units.
pub(super) fn original_units(sensor: &SoftSensor, values: &[f64], target: usize) -> Vec<f64> {
    let nt = sensor.target_names.len().max(1);
    let (o, s) = (
        sensor.target_norm.offset[target],
        sensor.target_norm.scale[target],
    );
    values
        .iter()
        .skip(target)
        .step_by(nt)
        .map(|v| v * s + o)
        .collect()
}

/// Rows `from .. from + count` of a T × `width` row-major matrix, clipped to its rows.
pub(super) fn rows<T>(values: &[T], width: usize, from: usize, count: usize) -> &[T] {
    let t = values.len() / width.max(1);
    let (a, b) = (from.min(t), from.saturating_add(count).min(t));
    &values[a * width..b * width]
}

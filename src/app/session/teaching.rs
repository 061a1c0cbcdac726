//! The lessons' numbers on the session's model: the β path, echoes, memory, faults.

use super::views::{check_target, original_units};
use super::*;

impl Session {
    /// The β lesson's path, built on first use from the runs as they are: the rows the GRF
    /// readout learned and the scored rows.
    pub(super) fn beta_path(&mut self) -> Result<&BetaPath> {
        if self.beta_path.is_none() {
            let sensor = self.sensor()?;
            let rule = self.config.warm_up_rule();
            let train: Vec<(&Run, std::ops::Range<usize>)> = self
                .harvested
                .iter()
                .filter(|h| h.train_end > 0)
                .map(|h| (&h.run, h.skipped(rule).min(h.train_end)..h.train_end))
                .collect();
            let test: Vec<(&Run, std::ops::Range<usize>)> = self
                .harvested
                .iter()
                .map(|h| {
                    let from = if h.train_end > 0 {
                        h.train_end
                    } else {
                        h.skipped(rule)
                    };
                    (&h.run, from.min(h.data.len())..h.data.len())
                })
                .collect();
            self.beta_path = Some(BetaPath::new(sensor, &train, &test)?);
        }
        self.beta_path
            .as_ref()
            .ok_or_else(|| Error::Internal("the ridge path was not kept".into()))
    }

    /// A ridge readout's mean NMSE over targets on the training and on the scored rows at
    /// each β, from one eigendecomposition of the training rows' XᵀX (no re-run).
    pub fn beta_curve(&mut self, betas: &[f64]) -> Result<BetaCurve> {
        self.beta_path()?.curve(betas)
    }

    /// The ridge readout's weights at β, targets × features row-major (the states' first,
    /// then the direct inputs').
    pub fn beta_weights(&mut self, beta: f64) -> Result<Vec<f64>> {
        Ok(self.beta_path()?.weights(beta)?.weights)
    }

    /// The largest |weight| of the β lesson's readout over the slider's range (at its least β).
    pub fn beta_weight_scale(&mut self) -> Result<f64> {
        Ok(self.beta_path()?.largest_weight())
    }

    /// The distance between two copies of a reservoir like the model's (with
    /// `spectral_radius` and `leak_rate`), one from state 0 and one from a random state
    /// drawn from `seed`, both driven by the first `steps` normalised inputs of file `name`.
    pub fn echo_distance(
        &self,
        name: &str,
        spectral_radius: f64,
        leak_rate: f64,
        steps: usize,
        seed: u64,
    ) -> Result<Vec<f64>> {
        let r = lessons::like(self.sensor()?, spectral_radius, leak_rate)?;
        let inputs = self.inputs_of(name, steps)?;
        probe::echo_distance(&r, inputs, &probe::random_state(r.units(), seed))
    }

    /// How far one impulse of +1 (normalised) on input `channel` at step `at` of file
    /// `name` moves the states of a reservoir like the model's, at each later step up to `steps`.
    pub fn impulse_response(
        &self,
        name: &str,
        spectral_radius: f64,
        leak_rate: f64,
        channel: usize,
        at: usize,
        steps: usize,
    ) -> Result<Vec<f64>> {
        let r = lessons::like(self.sensor()?, spectral_radius, leak_rate)?;
        let inputs = self.inputs_of(name, steps)?;
        probe::impulse_response(&r, inputs, channel, at, 1.0)
    }

    /// The memory capacity of a reservoir like the model's on input `channel`
    /// ([`probe::memory_capacity`], white noise from `seed` over `steps` steps).
    pub fn memory_capacity(
        &self,
        spectral_radius: f64,
        leak_rate: f64,
        channel: usize,
        max_delay: usize,
        steps: usize,
        seed: u64,
    ) -> Result<probe::MemoryCapacity> {
        let r = lessons::like(self.sensor()?, spectral_radius, leak_rate)?;
        probe::memory_capacity(&r, channel, max_delay, steps, seed)
    }

    /// The fault lesson: the lab model's configuration trained on the same rows without
    /// faults and with the paper's schedule (sensors reading zero), both run over file
    /// `name` with model inputs `channels` reading zero over rows `start .. end`; target
    /// `target` in original units, and each network's NMSE over the window. Beside them, the
    /// FIR baseline fitted on each network's training rows (with its faults), so the lesson
    /// shows what the reservoir adds over a linear filter with memory. The networks are
    /// trained on first use and kept until the next model.
    pub fn fault_pair(
        &mut self,
        name: &str,
        channels: &[usize],
        target: usize,
        start: usize,
        end: usize,
    ) -> Result<FaultPair> {
        check_target(self.sensor()?, target)?;
        if self.fault_pair.is_none() {
            let datasets = self.training_datasets()?;
            let schedule = TrainingFaults::Paper {
                kind: FaultKind::Zero,
                period: self.options.fault_period,
                length: self.options.fault_length,
            };
            let schedules: Vec<Vec<FaultWindow>> = datasets
                .iter()
                .map(|(d, _)| schedule.windows(d.len(), &d.input_names))
                .collect::<Result<_>>()?;
            let parts = |faulted: bool| -> Vec<TrainPart<'_>> {
                datasets
                    .iter()
                    .zip(&schedules)
                    .map(|((d, train_end), s)| TrainPart {
                        data: d,
                        train_end: *train_end,
                        faults: if faulted { s } else { &[] },
                    })
                    .collect()
            };
            let config = &self.sensor()?.config;
            let rule = config.warm_up_rule();
            // The FIR on the rows its network learned, after the same training faults.
            let fir = |sensor: &SoftSensor, runs: &[Run]| -> Result<Baseline> {
                let rows: Vec<(&Run, std::ops::Range<usize>)> = runs
                    .iter()
                    .zip(&datasets)
                    .map(|(r, (d, end))| (r, rule.skipped(d.len()).min(*end)..*end))
                    .collect();
                fit_fir(sensor, &rows)
            };
            let (plain, plain_runs) = SoftSensor::train_parts(&parts(false), config)?;
            let (trained, trained_runs) = SoftSensor::train_parts(&parts(true), config)?;
            self.fault_pair = Some(Box::new(FaultNetworks {
                plain_fir: fir(&plain, &plain_runs)?,
                trained_fir: fir(&trained, &trained_runs)?,
                plain,
                trained,
            }));
        }
        let data = self.harvested(name)?.data.clone();
        let pair = self
            .fault_pair
            .as_mut()
            .ok_or_else(|| Error::Internal("the fault lesson's networks were not kept".into()))?;
        let window = [FaultWindow {
            channels: channels.to_vec(),
            start,
            end,
            kind: FaultKind::Zero,
            seed: 0,
        }];
        let plain_run = pair.plain.run(&data, &window)?;
        let trained_run = pair.trained.run(&data, &window)?;
        let plain = original_units(&pair.plain, &plain_run.prediction, target);
        let trained = original_units(&pair.trained, &trained_run.prediction, target);
        let fir = original_units(
            &pair.trained,
            &pair.trained_fir.predict(&trained_run)?,
            target,
        );
        let plain_fir = original_units(&pair.plain, &pair.plain_fir.predict(&plain_run)?, target);
        let truth = original_units(&pair.plain, &plain_run.truth, target);
        let (a, b) = (start.min(truth.len()), end.min(truth.len()));
        let nmse = |x: &[f64]| crate::data::metrics::nmse(&x[a..b], &truth[a..b]);
        Ok(FaultPair {
            plain_nmse: nmse(&plain),
            trained_nmse: nmse(&trained),
            fir_nmse: nmse(&fir),
            plain_fir_nmse: nmse(&plain_fir),
            truth,
            plain,
            trained,
            fir,
        })
    }
}

//! The model out (JSON, C) and in: an imported model scored on the session's files.

use super::*;

impl Session {
    /// The trained model as a JSON model file.
    pub fn export_model(&self) -> Result<String> {
        model::save(self.sensor()?, &self.mapping)
    }

    /// The trained model as C99 for a robot's controller ([`crate::deploy::c::export`]),
    /// at the session's sample rate.
    pub fn export_c(&self) -> Result<crate::deploy::c::CDownload> {
        let export =
            crate::deploy::c::export(self.sensor()?, "the page's model", self.options.sample_rate)?;
        Ok(export.download())
    }

    /// Loads a model file and re-runs every loaded file with it. On error nothing changes.
    pub fn import_model(&mut self, name: &str, text: &str) -> Result<Evaluation> {
        let (mut sensor, mapping) = model::load(name, text)?;
        // Its leak rate, washout and filters count samples: at another rate they mean
        // other times, and the session's logs are read at its own.
        if let Some(trained) = sensor.sample_rate
            && (trained - self.options.sample_rate).abs() > 0.01 * self.options.sample_rate
        {
            return Err(Error::Model {
                file: name.to_string(),
                message: format!(
                    "was trained on logs at {trained} Hz, and this session reads its logs at {} Hz; train it again here, or run it with `echoleg predict --model {name}`",
                    self.options.sample_rate
                ),
            });
        }
        let mut harvested = Vec::new();
        for f in self.files.iter().filter(|f| f.role != Role::Off) {
            // The columns the model was trained on, by name, whatever order a file has.
            let mut d = f.table.dataset_named(
                &sensor.input_names,
                &sensor.target_names,
                mapping.terrain.as_deref(),
            )?;
            if d.terrain.is_none() {
                d.terrain = f.terrain.map(|t| vec![t; d.len()]);
            }
            let run = sensor.run(&d, &[])?;
            // The same rows are held out as after training, so the scores compare.
            let (train_end, terrain_end) = self.held_out(&d, f.role)?;
            harvested.push(Harvested {
                data: d,
                run,
                train_end,
                terrain_end,
                role: f.role,
            });
        }
        // Fitted before anything changes: on error the session stays as it was.
        let (baselines, terrain_baselines) = imported_baselines(&mut sensor, &harvested)?;
        self.config = sensor.config.clone();
        // A retrain repeats the model's method: its choice, or its leak rate and direct
        // inputs as they are.
        self.options.method = if sensor.choice.is_some() {
            Method::Validated
        } else {
            Method::AsGiven
        };
        // The training-fault controls show what the imported model was trained with.
        match sensor.training_faults {
            TrainingFaults::Paper {
                kind,
                period,
                length,
            } => {
                self.options.train_with_faults = true;
                self.options.fault_kind = kind;
                self.options.fault_period = period;
                self.options.fault_length = length;
            }
            TrainingFaults::None => self.options.train_with_faults = false,
            TrainingFaults::Unrecorded => {}
        }
        self.baselines = baselines;
        self.terrain_baselines = terrain_baselines;
        self.mapping = mapping;
        self.sensor = Some(sensor);
        self.fault_pair = None;
        self.harvested = harvested;
        self.live = None;
        self.link = None;
        self.faults.clear();
        self.rescore()
    }
}

/// The baselines of an imported model, GRF and terrain: fitted on the rows training would
/// have fitted them on (the training files' rows before their held-out tails, each labelled
/// file's terrain rows), with the training faults the model file records (none when it
/// does not say), as training would have fitted them.
fn imported_baselines(
    sensor: &mut SoftSensor,
    harvested: &[Harvested],
) -> Result<(Vec<Baseline>, Vec<Baseline>)> {
    let rule = sensor.config.warm_up_rule();
    let mut faulty = Vec::new();
    for h in harvested {
        let schedule = if h.train_end > 0 {
            sensor
                .training_faults
                .windows(h.data.len(), &h.data.input_names)?
        } else {
            Vec::new()
        };
        let run = if schedule.is_empty() {
            None
        } else {
            Some(sensor.run(&h.data, &schedule)?)
        };
        faulty.push((h, run));
    }
    let parts: Vec<(&Run, std::ops::Range<usize>)> = faulty
        .iter()
        .filter(|(h, _)| h.train_end > 0)
        .map(|(h, run)| {
            (
                run.as_ref().unwrap_or(&h.run),
                h.skipped(rule).min(h.train_end)..h.train_end,
            )
        })
        .collect();
    let grf = if parts.is_empty() {
        Vec::new()
    } else {
        fit_baselines(sensor, &parts)?
    };
    let terrain_parts: Vec<(&Run, &[Terrain], std::ops::Range<usize>)> = faulty
        .iter()
        .filter_map(|(h, run)| {
            h.data.terrain.as_deref().map(|t| {
                (
                    run.as_ref().unwrap_or(&h.run),
                    t,
                    h.skipped(rule).min(h.terrain_end)..h.terrain_end,
                )
            })
        })
        .collect();
    let terrain = if sensor.terrain.is_some() && !terrain_parts.is_empty() {
        fit_terrain_baselines(sensor, &terrain_parts)?
    } else {
        Vec::new()
    };
    Ok((grf, terrain))
}

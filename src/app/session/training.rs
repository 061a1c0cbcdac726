//! Training, fault changes and scoring: what makes and re-scores the model.

use super::*;

impl Session {
    /// What the page's sweep workers need to search `grid` (the lab's units and seed
    /// replace its units and first seed) on the rows training would learn: the
    /// configuration, the grid and each training part, owned.
    pub fn tune_data(&self, grid: &Grid) -> Result<TuneData> {
        let training_faults = self.training_faults();
        let parts = self
            .training_datasets()?
            .into_iter()
            .map(|(d, train_end)| {
                Ok(OwnedPart {
                    faults: training_faults.windows(d.len(), &d.input_names)?,
                    name: d.name,
                    input_names: d.input_names,
                    target_names: d.target_names,
                    inputs: d.inputs,
                    targets: d.targets,
                    train_end,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let grid = Grid {
            units: vec![self.config.reservoir.units],
            ..grid.clone()
        };
        grid.check()?;
        Ok(TuneData {
            config: self.config.clone(),
            grid,
            parts,
        })
    }

    /// The FIR baseline's NMSE on the validation rows a search of this session scores
    /// ([`crate::sensor::tune::Sweeper::fir_nmse`]).
    pub fn tune_fir_nmse(&self) -> Result<f64> {
        crate::sensor::tune::Sweeper::new(self.tune_data(&crate::sensor::tune::Grid::default())?)?
            .fir_nmse()
    }

    /// Trains the GRF readout (and the terrain readout when labels exist) and harvests
    /// every file once. On error the previous model stays.
    pub fn train(&mut self, progress: &mut dyn FnMut(f64) -> bool) -> Result<Evaluation> {
        let data = self.datasets()?;
        if data.is_empty() {
            return Err(Error::NotReady("load a log first".into()));
        }
        let rows: usize = data.iter().map(|(d, _)| d.len()).sum();
        let units = self.config.reservoir.units;
        if rows.saturating_mul(units) > crate::limits::STATES {
            return Err(Error::NotEnoughData(format!(
                "training would keep {rows} rows × {units} units = {} reservoir states; a session keeps at most {}: use fewer rows (turn files off) or fewer units",
                rows.saturating_mul(units),
                crate::limits::STATES
            )));
        }
        let ends: Vec<(usize, usize)> = data
            .iter()
            .map(|(d, r)| self.held_out(d, *r))
            .collect::<Result<_>>()?;
        let train_ends: Vec<usize> = ends.iter().map(|e| e.0).collect();
        let training_faults = self.training_faults();
        let schedules: Vec<Vec<FaultWindow>> = data
            .iter()
            .map(|(d, _)| training_faults.windows(d.len(), &d.input_names))
            .collect::<Result<_>>()?;
        let parts: Vec<TrainPart> = data
            .iter()
            .zip(&train_ends)
            .zip(&schedules)
            .filter(|((_, end), _)| **end > 0)
            .map(|(((d, _), &train_end), s)| TrainPart {
                data: d,
                train_end,
                faults: s,
            })
            .collect();
        if parts.is_empty() {
            return Err(Error::NotReady(
                "mark at least one file as training data".into(),
            ));
        }
        if !progress(0.05) {
            return Err(Error::Cancelled);
        }
        let (choice, config) = match self.options.method {
            Method::Validated => {
                let held: Vec<&Dataset> = data
                    .iter()
                    .filter(|(_, r)| *r == Role::Validation)
                    .map(|(d, _)| d)
                    .collect();
                let rule = self.config.warm_up_rule();
                let split = if held.is_empty() {
                    ValidationSplit::auto(&parts, rule)?
                } else {
                    ValidationSplit::on_files(&parts, &held, rule)?
                };
                let c = choose_on(&split, &self.config, &mut |f| progress(0.05 + 0.75 * f))?;
                let config = c.apply(&self.config);
                (Some(c), config)
            }
            Method::AsGiven => (None, self.config.clone()),
        };
        let (mut sensor, train_runs) = SoftSensor::train_parts(&parts, &config)?;
        sensor.training_faults = training_faults;
        sensor.choice = choice;
        sensor.sample_rate = Some(self.options.sample_rate);
        if !progress(0.9) {
            return Err(Error::Cancelled);
        }
        let mut harvested = Vec::with_capacity(data.len());
        let mut train_runs = train_runs.into_iter();
        for ((d, role), &(end, terrain_end)) in data.iter().zip(&ends) {
            let run = if end > 0 {
                train_runs
                    .next()
                    .ok_or_else(|| Error::Internal("a training file has no run".into()))?
            } else {
                sensor.run(d, &[])?
            };
            harvested.push(Harvested {
                data: d.clone(),
                run,
                train_end: end,
                terrain_end,
                role: *role,
            });
        }
        let rule = self.config.warm_up_rule();
        let terrain_parts: Vec<(&Run, &[Terrain], std::ops::Range<usize>)> = harvested
            .iter()
            .filter_map(|h| {
                h.data
                    .terrain
                    .as_deref()
                    .map(|t| (&h.run, t, h.skipped(rule).min(h.terrain_end)..h.terrain_end))
            })
            .collect();
        let labels: std::collections::BTreeSet<usize> = terrain_parts
            .iter()
            .flat_map(|(_, t, r)| t[r.clone()].iter().map(|x| x.index()))
            .collect();
        let mut terrain_baselines = Vec::new();
        if labels.len() >= 2 {
            sensor.train_terrain(&terrain_parts)?;
            terrain_baselines = fit_terrain_baselines(&sensor, &terrain_parts)?;
        }
        let learned: Vec<(&Run, std::ops::Range<usize>)> = harvested
            .iter()
            .filter(|h| h.train_end > 0)
            .map(|h| (&h.run, h.skipped(rule).min(h.train_end)..h.train_end))
            .collect();
        self.baselines = fit_baselines(&sensor, &learned)?;
        self.terrain_baselines = terrain_baselines;
        self.sensor = Some(sensor);
        self.fault_pair = None;
        self.config = config;
        self.harvested = harvested;
        self.live = None;
        self.link = None;
        self.faults.clear();
        progress(1.0);
        self.rescore()
    }

    /// Whether a model is trained.
    pub fn is_trained(&self) -> bool {
        self.sensor.is_some()
    }

    pub(super) fn sensor(&self) -> Result<&SoftSensor> {
        self.sensor
            .as_ref()
            .ok_or_else(|| Error::NotReady("train a model first".into()))
    }

    /// Sets the test faults (input channel indices over sample ranges, applied to every
    /// file's scored rows) and re-runs the predictions.
    pub fn set_faults(&mut self, windows: Vec<FaultWindow>) -> Result<Evaluation> {
        let mut sensor = self.sensor()?.clone();
        // Checked before any run: applied to no rows, `apply` still refuses a bad channel or
        // range, so a bad window changes nothing.
        let width = sensor.input_names.len();
        faults::apply(&mut [], width, &windows, &sensor.input_norm.fault_levels())?;
        let mut runs = Vec::with_capacity(self.harvested.len());
        for h in &self.harvested {
            // Faults hit only the scored rows: training rows stay as they were learned.
            let from = if h.train_end > 0 { h.train_end } else { 0 };
            let shifted: Vec<FaultWindow> = windows
                .iter()
                .map(|w| FaultWindow {
                    start: w.start.max(from),
                    end: w.end.max(from),
                    ..w.clone()
                })
                .collect();
            runs.push(sensor.run(&h.data, &shifted)?);
        }
        for (h, r) in self.harvested.iter_mut().zip(runs) {
            h.run = r;
        }
        self.faults = windows;
        self.rescore()
    }

    /// Scores every file with the current runs (kept from the last training, fault change
    /// or model import unless the settings changed since).
    pub fn evaluate(&self) -> Result<Evaluation> {
        match &self.scores {
            Some(e) => Ok(e.clone()),
            None => self.score(),
        }
    }

    /// Scores the current runs and keeps the result.
    pub(super) fn rescore(&mut self) -> Result<Evaluation> {
        self.scores = None;
        self.beta_path = None;
        let e = self.score()?;
        self.scores = Some(e.clone());
        Ok(e)
    }

    pub(super) fn score(&self) -> Result<Evaluation> {
        let sensor = self.sensor()?;
        let rule = self.config.warm_up_rule();
        let nt = sensor.target_names.len();
        let mut files = Vec::new();
        let mut scored = Vec::with_capacity(self.harvested.len());
        let mut pairs = Vec::new();
        let mut baseline_pairs = vec![Vec::new(); self.terrain_baselines.len()];
        // Each GRF baseline's run of each file, with its scored rows, for the pooled scores.
        let mut baseline_runs: Vec<Vec<(Run, usize, usize)>> =
            vec![Vec::new(); self.baselines.len()];
        // What validation promised, which each test file's NMSE is held against.
        let tails: Vec<(&Run, usize, usize)> = (self.harvested.iter())
            .filter(|h| h.train_end > 0 && h.train_end < h.data.len())
            .map(|h| (&h.run, h.train_end, h.data.len()))
            .collect();
        let promised = crate::sensor::validation::promised_nmse(sensor.choice.as_ref(), &tails, nt);
        for h in &self.harvested {
            let from = if h.train_end > 0 {
                h.train_end
            } else {
                h.skipped(rule)
            };
            let mut scores = sensor.score(&h.data.name, &h.run, from, h.data.len());
            let runs = self
                .baselines
                .iter()
                .map(|b| b.run(&h.run))
                .collect::<Result<Vec<_>>>()?;
            scores.baselines =
                score_baseline_runs(sensor, &self.baselines, &runs, from, h.data.len());
            if h.role == Role::Test {
                scores.warnings.extend(crate::sensor::shift::warning(
                    &h.data.name,
                    scores.nmse,
                    scores.out_of_range,
                    promised,
                ));
            }
            let rows = (from.min(h.data.len()), h.data.len());
            // Validation rows chose the model: they are scored per file, not as test data.
            let test = h.role != Role::Validation;
            if test {
                for (all, run) in baseline_runs.iter_mut().zip(runs) {
                    all.push((run, rows.0, rows.1));
                }
                scored.push((&h.run, rows.0, rows.1));
            }
            let mut terrain_accuracy = None;
            let mut terrain_baselines = TerrainBaselines::default();
            let terrain_scored_from = if sensor.terrain.is_some() {
                h.terrain_end
            } else {
                0
            };
            if let (Some(_), Some(labels)) = (&sensor.terrain, &h.data.terrain) {
                let out = sensor.terrain_output(&h.run)?;
                let tr = self.classify(h, &out, labels)?;
                if tr.windows > 0 {
                    terrain_accuracy = Some(tr.accuracy);
                }
                if test {
                    pairs.extend(tr.confusion.pairs());
                }
                for (b, all) in self.terrain_baselines.iter().zip(&mut baseline_pairs) {
                    let tb = self.classify(h, &b.predict(&h.run)?, labels)?;
                    if tb.windows > 0 {
                        terrain_baselines.set(b.kind, tb.accuracy);
                    }
                    if test {
                        all.extend(tb.confusion.pairs());
                    }
                }
            }
            let primed = rule.primes(h.data.len());
            files.push(FileResult {
                name: h.data.name.clone(),
                scored_from: from,
                warm_up_lost: h.skipped(rule),
                warm_up_cycle: primed.then(|| {
                    crate::sensor::warm_up::opening_cycle(&h.run.inputs, sensor.input_names.len())
                }),
                scores,
                terrain_scored_from,
                terrain_accuracy,
                terrain_baselines,
            });
        }
        let per = pooled_scores(&scored, nt);
        let target_r: Vec<f64> = per.iter().map(|p| p.2).collect();
        let pooled = pool(&scored, nt);
        let targets = sensor
            .score("all test data", &pooled, 0, usize::MAX)
            .targets;
        let pooled_baselines: Vec<Run> = baseline_runs
            .iter()
            .map(|parts| pool(&as_parts(parts), nt))
            .collect();
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
        Ok(Evaluation {
            files,
            mse: mean(&per.iter().map(|p| p.0).collect::<Vec<_>>()),
            nmse: mean(&per.iter().map(|p| p.1).collect::<Vec<_>>()),
            pearson_r: mean(&target_r),
            target_r,
            targets,
            terrain: sensor
                .terrain
                .as_ref()
                .map(|_| Confusion::from_pairs(&Terrain::LABELS, pairs)),
            choice: sensor.choice.clone(),
            baselines: score_baseline_runs(
                sensor,
                &self.baselines,
                &pooled_baselines,
                0,
                usize::MAX,
            ),
            terrain_baselines: {
                let mut t = TerrainBaselines::default();
                for (b, p) in self.terrain_baselines.iter().zip(baseline_pairs) {
                    let c = Confusion::from_pairs(&Terrain::LABELS, p);
                    if c.total() > 0 {
                        t.set(b.kind, c.accuracy());
                    }
                }
                t
            },
        })
    }

    /// A terrain output of a file (the readout's or a baseline's), filtered and decided.
    pub(super) fn classify(
        &self,
        h: &Harvested,
        out: &[f64],
        labels: &[Terrain],
    ) -> Result<crate::sensor::pipeline::TerrainResult> {
        // The filter runs over the whole file, as on the robot (and in `echoleg
        // reproduce`); only the windows after the rows the readout learned are scored.
        classify_terrain_from(
            out,
            labels,
            h.terrain_end.min(out.len()),
            self.options.terrain_window,
            self.options.sample_rate,
            FilterMode::Causal,
        )
    }

    /// Input names of the trained model.
    pub fn input_names(&self) -> Result<Vec<String>> {
        Ok(self.sensor()?.input_names.clone())
    }

    /// Target names of the trained model.
    pub fn target_names(&self) -> Result<Vec<String>> {
        Ok(self.sensor()?.target_names.clone())
    }
}

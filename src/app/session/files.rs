//! The session's logs: loading (one file a run), roles and terrains, the mapping, the
//! configuration, and the datasets training and scoring read from them.

use super::*;

impl Session {
    /// Parses and adds (or replaces) a log. On error nothing changes. The first file
    /// loaded sets the mapping to the one suggested by its header.
    pub fn load(&mut self, name: &str, bytes: &[u8]) -> Result<FileSummary> {
        let rate = self.options.sample_rate;
        self.load_table(crate::data::read::read_table(name, bytes, rate)?)
    }

    /// Adds (or replaces) a parsed log, as [`Session::load`] does. A log of several runs
    /// ([`Table::runs`]) becomes one file per run, all in the role its first run takes: the
    /// reservoir starts from zero and the washout applies in each, and each is scored on its
    /// own and pooled. The first run's summary is returned; on error nothing changes.
    pub fn load_table(&mut self, table: Table) -> Result<FileSummary> {
        let mut runs = table.split_runs().into_iter();
        let first = runs
            .next()
            .ok_or_else(|| Error::Internal("a table of no runs".into()))?;
        let rest: Vec<Table> = runs.collect();
        if rest.is_empty() {
            return self.load_one(first);
        }
        let (files, mapping) = (self.files.clone(), self.mapping.clone());
        let result = (|| {
            let summary = self.load_one(first)?;
            let role = self.files[self.index(&summary.name)?].role;
            for t in rest {
                let name = t.name().to_string();
                self.load_one(t)?;
                let i = self.index(&name)?;
                self.files[i].role = role;
            }
            Ok(summary)
        })();
        if result.is_err() {
            (self.files, self.mapping) = (files, mapping);
        }
        result
    }

    pub(super) fn load_one(&mut self, table: Table) -> Result<FileSummary> {
        let name = table.name().to_string();
        let name = name.as_str();
        let role = if self
            .files
            .iter()
            .any(|f| f.role == Role::Train && f.table.name() != name)
        {
            Role::Test
        } else {
            Role::Train
        };
        let file = LoadedFile {
            table,
            role,
            terrain: None,
        };
        let mapping = if self.mapping.inputs.is_empty() {
            suggest_mapping(file.table.header())
        } else {
            self.mapping.clone()
        };
        // A file that has the mapped columns must have clean cells in them; one with
        // other columns is accepted and waits for the user to map it.
        let t = &file.table;
        if let (Ok(i), Ok(o)) = (
            t.resolve(&mapping.inputs, "input"),
            t.resolve(&mapping.targets, "target"),
        ) {
            t.matrix(&i)?;
            t.matrix(&o)?;
        }
        if let Some(Ok(c)) = mapping
            .terrain
            .as_ref()
            .map(|c| t.resolve(std::slice::from_ref(c), "terrain"))
        {
            t.terrain(c[0])?;
        }
        let summary = summarize(&file, &mapping);
        self.mapping = mapping;
        match self.files.iter_mut().find(|f| f.table.name() == name) {
            Some(f) => {
                *f = LoadedFile {
                    role: f.role,
                    terrain: f.terrain,
                    ..file
                }
            }
            None => self.files.push(file),
        }
        Ok(summary)
    }

    /// Removes a file, with its predictions and scores: what the page shows afterwards
    /// is only of the files still loaded. The model stays.
    pub fn remove(&mut self, name: &str) -> Result<()> {
        let i = self.index(name)?;
        self.files.remove(i);
        let before = self.harvested.len();
        self.harvested.retain(|h| h.data.name != name);
        if self.harvested.len() != before {
            self.rescore()?;
        }
        Ok(())
    }

    /// Whether any loaded file has the columns of `header`, in any order: the test by which
    /// a workbench keeps one robot's logs together.
    pub fn has_layout(&self, header: &[String]) -> bool {
        self.files
            .iter()
            .any(|f| same_layout(f.table.header(), header))
    }

    /// How many files are loaded.
    pub fn file_count(&self) -> usize {
        self.files.len()
    }

    /// The name of the first file loaded, if any.
    pub fn first_file(&self) -> Option<&str> {
        self.files.first().map(|f| f.table.name())
    }

    /// Loaded files.
    pub fn files(&self) -> Vec<FileSummary> {
        self.files
            .iter()
            .map(|f| summarize(f, &self.mapping))
            .collect()
    }

    pub(super) fn index(&self, name: &str) -> Result<usize> {
        self.files
            .iter()
            .position(|f| f.table.name() == name)
            .ok_or_else(|| Error::UnknownFile {
                name: name.to_string(),
            })
    }

    /// Sets a file's role and whole-file terrain.
    pub fn set_file(&mut self, name: &str, role: Role, terrain: Option<Terrain>) -> Result<()> {
        let i = self.index(name)?;
        self.files[i].role = role;
        self.files[i].terrain = terrain;
        Ok(())
    }

    /// Sets the mapping after checking it against every loaded file (kept on error).
    pub fn set_mapping(&mut self, mapping: ColumnMapping) -> Result<()> {
        for f in self.files.iter().filter(|f| f.role != Role::Off) {
            f.table.dataset(&mapping)?;
        }
        self.mapping = mapping;
        Ok(())
    }

    /// The current mapping.
    pub fn mapping(&self) -> &ColumnMapping {
        &self.mapping
    }

    /// Sets hyperparameters after checking them (kept on error).
    pub fn set_config(&mut self, config: TrainConfig, options: TrainOptions) -> Result<()> {
        config.reservoir.check()?;
        config.readout.check()?;
        split_point(1, options.split)?;
        if options.fault_length == 0 || options.fault_length > options.fault_period {
            return Err(Error::param(
                "fault_length",
                options.fault_length,
                "must be between 1 and fault_period",
            ));
        }
        if options.terrain_window == 0 {
            return Err(Error::param("terrain_window", 0, "must be at least 1"));
        }
        paper::check_sample_rate(options.sample_rate)?;
        if let Some(f) = &config.input_filter {
            f.check()?;
            if f.sample_rate_hz != options.sample_rate {
                return Err(Error::param(
                    "input_filter.sample_rate_hz",
                    f.sample_rate_hz,
                    format!(
                        "must be the logs' sample rate, {} Hz: the filter is designed for it",
                        options.sample_rate
                    ),
                ));
            }
        }
        self.config = config;
        self.options = options;
        // Washout and terrain window decide the scores of the runs already made.
        self.scores = None;
        self.beta_path = None;
        Ok(())
    }

    /// The current configuration.
    pub fn config(&self) -> (&TrainConfig, &TrainOptions) {
        (&self.config, &self.options)
    }

    pub(super) fn datasets(&self) -> Result<Vec<(Dataset, Role)>> {
        self.files
            .iter()
            .filter(|f| f.role != Role::Off)
            .map(|f| {
                let mut d = f.table.dataset(&self.mapping)?;
                if d.terrain.is_none() {
                    d.terrain = f.terrain.map(|t| vec![t; d.len()]);
                }
                Ok((d, f.role))
            })
            .collect()
    }

    /// Rows `0 .. train_end` of a file train the GRF readout (none unless its role is
    /// train), rows `0 .. terrain_end` the terrain readout (none without labels).
    pub(super) fn held_out(&self, d: &Dataset, role: Role) -> Result<(usize, usize)> {
        let train_end = match role {
            Role::Train => split_point(d.len(), self.options.split)?,
            Role::Test | Role::Validation | Role::Off => 0,
        };
        let terrain_end = if d.terrain.is_some() {
            split_point(d.len(), self.options.split)?
        } else {
            0
        };
        Ok((train_end, terrain_end))
    }

    /// The faults training injects, as the options say.
    pub(super) fn training_faults(&self) -> TrainingFaults {
        if self.options.train_with_faults {
            TrainingFaults::Paper {
                kind: self.options.fault_kind,
                period: self.options.fault_period,
                length: self.options.fault_length,
            }
        } else {
            TrainingFaults::None
        }
    }

    /// The files that train the GRF readout, mapped, each with the end of its training rows;
    /// none is an error.
    pub(super) fn training_datasets(&self) -> Result<Vec<(Dataset, usize)>> {
        let mut out = Vec::new();
        for (d, role) in self.datasets()? {
            let (train_end, _) = self.held_out(&d, role)?;
            if train_end > 0 {
                out.push((d, train_end));
            }
        }
        if out.is_empty() {
            return Err(Error::NotReady(
                "mark at least one file as training data".into(),
            ));
        }
        Ok(out)
    }
}

/// Whether two headers name the same columns, in any order.
pub(super) fn same_layout(a: &[String], b: &[String]) -> bool {
    let set = |h: &[String]| h.iter().cloned().collect::<std::collections::BTreeSet<_>>();
    a.len() == b.len() && set(a) == set(b)
}

pub(super) fn summarize(f: &LoadedFile, mapping: &ColumnMapping) -> FileSummary {
    let t = &f.table;
    FileSummary {
        fits_mapping: t.resolve(&mapping.inputs, "input").is_ok()
            && t.resolve(&mapping.targets, "target").is_ok(),
        name: t.name().to_string(),
        rows: t.rows(),
        columns: t.header().to_vec(),
        numeric: (0..t.header().len()).map(|c| t.is_numeric(c)).collect(),
        role: f.role,
        terrain: f.terrain,
        suggested: suggest_mapping(t.header()),
        notes: t.notes().to_vec(),
        source: t.source().to_string(),
    }
}

//! The page's long-lived state, as plain Rust: loaded logs, the mapping, the
//! configuration, the trained sensor and the harvested runs. The Wasm handle wraps one
//! [`Session`]; every method either succeeds or leaves the session as it was.

use serde::{Deserialize, Serialize};
use ts_rs::TS;

use super::lessons::{self, BetaCurve, BetaPath, FaultPair};
use crate::data::faults::{self, FaultKind, FaultWindow, TrainingFaults};
use crate::data::mapping::{ColumnMapping, Dataset, suggest_mapping};
use crate::data::metrics::Confusion;
use crate::data::table::Table;
use crate::data::terrain::Terrain;
use crate::error::{Error, Result};
use crate::esn::{probe, spectral};
use crate::paper;
use crate::sensor::baselines::{Baseline, BaselineKind};
use crate::sensor::choice::{Choice, Method};
use crate::sensor::model;
use crate::sensor::pipeline::{
    BaselineScores, EvalEntry, FilterMode, LiveSensor, Run, SoftSensor, TerrainBaselines,
    TrainConfig, TrainPart, as_parts, classify_terrain_from, fit_baselines, fit_fir,
    fit_terrain_baselines, pool, pooled_scores, score_baseline_runs, split_point,
};
use crate::sensor::tune::{Grid, OwnedPart, TuneData};
use crate::sensor::validation::{ValidationSplit, choose_on};

/// What a loaded file is used for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, TS)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// Its first `split` trains the GRF readout; its tail is held out.
    #[default]
    Train,
    /// Only scored (from a zero state, after washout).
    Test,
    /// Chooses the leak rate and direct inputs (when training chooses them) in place of
    /// the training files' held-out tails: never learned, scored apart from the test data.
    Validation,
    /// Kept loaded but not used (and not checked against the mapping).
    Off,
}

/// A loaded log and how it is used.
#[derive(Debug, Clone)]
struct LoadedFile {
    table: Table,
    role: Role,
    /// Terrain of the whole file, when the log has no terrain column.
    terrain: Option<Terrain>,
}

/// What the page shows of a loaded file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
pub struct FileSummary {
    /// File name.
    pub name: String,
    /// Data rows.
    pub rows: usize,
    /// Header.
    pub columns: Vec<String>,
    /// Which columns hold numbers.
    pub numeric: Vec<bool>,
    /// Role.
    pub role: Role,
    /// Whole-file terrain, if set.
    pub terrain: Option<Terrain>,
    /// A mapping suggested from this file's header.
    pub suggested: ColumnMapping,
    /// Whether the session's mapping finds all its input and target columns here.
    pub fits_mapping: bool,
    /// What the reader skipped and why (comment lines, a units row), a sentence each.
    pub notes: Vec<String>,
    /// The log file it came from: its own name, or for one run of a log of several the
    /// log's ([`Table::source`]).
    pub source: String,
}

/// Training options beyond the hyperparameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
#[serde(default)]
pub struct TrainOptions {
    /// Fraction of each training file (and of each labelled file, for the terrain
    /// readout) used for training.
    pub split: f64,
    /// Inject the paper's fault schedule into the training inputs.
    pub train_with_faults: bool,
    /// Fault period (samples).
    pub fault_period: usize,
    /// Fault length (samples).
    pub fault_length: usize,
    /// What the training faults read.
    pub fault_kind: FaultKind,
    /// Terrain classification window (samples).
    pub terrain_window: usize,
    /// Sampling rate of the logs (Hz), for the terrain filter.
    pub sample_rate: f64,
    /// Whether training chooses the leak rate and direct inputs on validation rows
    /// (echoleg's default) or takes them from the configuration (the paper's network).
    pub method: Method,
}

impl Default for TrainOptions {
    fn default() -> Self {
        Self {
            split: paper::TRAIN_SPLIT,
            train_with_faults: false,
            fault_period: paper::FAULT_PERIOD,
            fault_length: paper::FAULT_LENGTH,
            fault_kind: FaultKind::default(),
            terrain_window: paper::TERRAIN_WINDOW,
            sample_rate: paper::SAMPLE_RATE,
            method: Method::default(),
        }
    }
}

/// Scores and series of one file after prediction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
pub struct FileResult {
    /// File name.
    pub name: String,
    /// First scored sample.
    pub scored_from: usize,
    /// Scores over the scored rows.
    pub scores: EvalEntry,
    /// The terrain readout is scored from this row on; the rows before it are its
    /// training part (training fits it there), whatever the file's role: a labelled test
    /// file lends it its first `split`. 0 without a terrain readout.
    #[serde(default)]
    pub terrain_scored_from: usize,
    /// Terrain accuracy over the file's terrain test windows, if any.
    pub terrain_accuracy: Option<f64>,
    /// The terrain baselines' accuracy over the same windows.
    #[serde(default)]
    pub terrain_baselines: TerrainBaselines,
}

/// Summary of the last evaluation. The pooled scores are of the test data: every scored
/// row of every file but the validation files (which chose the model), scored per file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
pub struct Evaluation {
    /// One entry per file.
    pub files: Vec<FileResult>,
    /// Mean Pearson R per target over all scored rows of the test data.
    pub target_r: Vec<f64>,
    /// Mean MSE / NMSE / R over targets and files (weighted by samples).
    pub mse: f64,
    /// See `mse`.
    pub nmse: f64,
    /// See `mse`.
    pub pearson_r: f64,
    /// Terrain confusion over the terrain test windows of the test data.
    pub terrain: Option<Confusion>,
    /// How the last training chose the leak rate and direct inputs, if it did.
    #[serde(default)]
    pub choice: Option<Choice>,
    /// The terrain baselines' accuracy over the terrain test windows of the test data.
    #[serde(default)]
    pub terrain_baselines: TerrainBaselines,
    /// The baselines' scores over all scored rows of the test data, pooled as `mse`, `nmse`
    /// and `pearson_r` are.
    #[serde(default)]
    pub baselines: BaselineScores,
}

/// The fault lesson's two networks and the FIR baseline fitted beside each.
#[derive(Debug, Clone)]
struct FaultNetworks {
    plain: SoftSensor,
    trained: SoftSensor,
    plain_fir: Baseline,
    trained_fir: Baseline,
}

/// Per-file cached state after training.
#[derive(Debug, Clone)]
struct Harvested {
    data: Dataset,
    run: Run,
    /// Rows of this file the GRF readout learned (0 for test files).
    train_end: usize,
    /// Rows of this file the terrain readout learned.
    terrain_end: usize,
    /// Its role when it was harvested: validation files stay out of the pooled scores.
    role: Role,
}

/// The baselines of an imported model, GRF and terrain: fitted on the rows training would
/// have fitted them on (the training files' rows before their held-out tails, each labelled
/// file's terrain rows), with the training faults the model file records (none when it
/// does not say), as training would have fitted them.
fn imported_baselines(
    sensor: &mut SoftSensor,
    harvested: &[Harvested],
) -> Result<(Vec<Baseline>, Vec<Baseline>)> {
    let washout = sensor.config.reservoir.washout;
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
                washout.min(h.train_end)..h.train_end,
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
                    washout.min(h.terrain_end)..h.terrain_end,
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

/// Refuses a target index the model does not have.
fn check_target(sensor: &SoftSensor, target: usize) -> Result<()> {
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
fn original_units(sensor: &SoftSensor, values: &[f64], target: usize) -> Vec<f64> {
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
fn rows<T>(values: &[T], width: usize, from: usize, count: usize) -> &[T] {
    let t = values.len() / width.max(1);
    let (a, b) = (from.min(t), from.saturating_add(count).min(t));
    &values[a * width..b * width]
}

/// The whole state behind the page.
#[derive(Debug, Clone, Default)]
pub struct Session {
    files: Vec<LoadedFile>,
    mapping: ColumnMapping,
    config: TrainConfig,
    options: TrainOptions,
    sensor: Option<SoftSensor>,
    harvested: Vec<Harvested>,
    faults: Vec<FaultWindow>,
    /// The scores of the current runs, kept so that every plot request does not re-score
    /// every file; cleared whenever the runs or the scoring settings change.
    scores: Option<Evaluation>,
    /// The model stepped live on the page's simulated robot, if started.
    live: Option<LiveSensor>,
    /// Models without a reservoir fitted on the rows the GRF readout learned (with the
    /// same training faults), scored beside it; after a model import, on the session's
    /// training rows with the faults the model file records.
    baselines: Vec<Baseline>,
    /// The terrain readout's baselines, fitted on the rows it learned.
    terrain_baselines: Vec<Baseline>,
    /// The β lesson's ridge path on the current runs, built when first asked for and
    /// cleared with the scores.
    beta_path: Option<BetaPath>,
    /// The fault lesson's two networks (trained without and with the paper's faults on the
    /// lab's configuration), built when first asked for and cleared by a new model.
    fault_pair: Option<Box<FaultNetworks>>,
}

impl Session {
    /// An empty session with Table 1 defaults.
    pub fn new() -> Self {
        Self::default()
    }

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

    fn load_one(&mut self, table: Table) -> Result<FileSummary> {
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

    fn index(&self, name: &str) -> Result<usize> {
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

    fn datasets(&self) -> Result<Vec<(Dataset, Role)>> {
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
    fn held_out(&self, d: &Dataset, role: Role) -> Result<(usize, usize)> {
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
    fn training_faults(&self) -> TrainingFaults {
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
    fn training_datasets(&self) -> Result<Vec<(Dataset, usize)>> {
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
                let washout = self.config.reservoir.washout;
                let split = if held.is_empty() {
                    ValidationSplit::new(&parts, washout)?
                } else {
                    ValidationSplit::on_files(&parts, &held, washout)?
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
        let washout = self.config.reservoir.washout;
        let terrain_parts: Vec<(&Run, &[Terrain], std::ops::Range<usize>)> = harvested
            .iter()
            .filter_map(|h| {
                h.data
                    .terrain
                    .as_deref()
                    .map(|t| (&h.run, t, washout.min(h.terrain_end)..h.terrain_end))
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
            .map(|h| (&h.run, washout.min(h.train_end)..h.train_end))
            .collect();
        self.baselines = fit_baselines(&sensor, &learned)?;
        self.terrain_baselines = terrain_baselines;
        self.sensor = Some(sensor);
        self.fault_pair = None;
        self.config = config;
        self.harvested = harvested;
        self.live = None;
        self.faults.clear();
        progress(1.0);
        self.rescore()
    }

    /// Whether a model is trained.
    pub fn is_trained(&self) -> bool {
        self.sensor.is_some()
    }

    fn sensor(&self) -> Result<&SoftSensor> {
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

    /// Starts estimating live from rows whose values are named by `columns` (the
    /// simulator's canonical header), from a zero reservoir state.
    pub fn live_start(&mut self, columns: &[String]) -> Result<()> {
        self.live = Some(LiveSensor::new(self.sensor()?, columns)?.with_baselines(&self.baselines));
        Ok(())
    }

    /// The baselines' estimates of the targets at the last live step, original units, from
    /// the same (faulted) inputs as the ESN's.
    pub fn live_baselines(&self) -> Result<Vec<(BaselineKind, Vec<f64>)>> {
        let live = self
            .live
            .as_ref()
            .ok_or_else(|| Error::NotReady("start the live robot after training".into()))?;
        Ok(live
            .baseline_estimates()
            .into_iter()
            .map(|(k, v)| (k, v.to_vec()))
            .collect())
    }

    /// One live sample; `faults` lists model inputs whose sensors are broken and what they
    /// read. Returns the targets in original units, then the raw terrain output if there is
    /// a terrain readout.
    pub fn live_step(&mut self, row: &[f64], faults: &[(usize, FaultKind)]) -> Result<Vec<f64>> {
        self.live
            .as_mut()
            .ok_or_else(|| Error::NotReady("start the live robot after training".into()))?
            .step(row, faults)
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
    fn rescore(&mut self) -> Result<Evaluation> {
        self.scores = None;
        self.beta_path = None;
        let e = self.score()?;
        self.scores = Some(e.clone());
        Ok(e)
    }

    fn score(&self) -> Result<Evaluation> {
        let sensor = self.sensor()?;
        let washout = self.config.reservoir.washout;
        let nt = sensor.target_names.len();
        let mut files = Vec::new();
        let mut scored = Vec::with_capacity(self.harvested.len());
        let mut pairs = Vec::new();
        let mut baseline_pairs = vec![Vec::new(); self.terrain_baselines.len()];
        // Each GRF baseline's run of each file, with its scored rows, for the pooled scores.
        let mut baseline_runs: Vec<Vec<(Run, usize, usize)>> =
            vec![Vec::new(); self.baselines.len()];
        for h in &self.harvested {
            let from = if h.train_end > 0 {
                h.train_end
            } else {
                washout
            };
            let mut scores = sensor.score(&h.data.name, &h.run, from, h.data.len());
            let runs = self
                .baselines
                .iter()
                .map(|b| b.run(&h.run))
                .collect::<Result<Vec<_>>>()?;
            scores.baselines =
                score_baseline_runs(sensor, &self.baselines, &runs, from, h.data.len());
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
            files.push(FileResult {
                name: h.data.name.clone(),
                scored_from: from,
                scores,
                terrain_scored_from,
                terrain_accuracy,
                terrain_baselines,
            });
        }
        let per = pooled_scores(&scored, nt);
        let target_r: Vec<f64> = per.iter().map(|p| p.2).collect();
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
    fn classify(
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

    fn harvested(&self, name: &str) -> Result<&Harvested> {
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

    /// The β lesson's path, built on first use from the runs as they are: the rows the GRF
    /// readout learned and the scored rows.
    fn beta_path(&mut self) -> Result<&BetaPath> {
        if self.beta_path.is_none() {
            let sensor = self.sensor()?;
            let washout = self.config.reservoir.washout;
            let train: Vec<(&Run, std::ops::Range<usize>)> = self
                .harvested
                .iter()
                .filter(|h| h.train_end > 0)
                .map(|h| (&h.run, washout.min(h.train_end)..h.train_end))
                .collect();
            let test: Vec<(&Run, std::ops::Range<usize>)> = self
                .harvested
                .iter()
                .map(|h| {
                    let from = if h.train_end > 0 {
                        h.train_end
                    } else {
                        washout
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

    /// The first `steps` rows (fewer if the file is shorter) of a file's normalised inputs
    /// after the current faults, T × inputs.
    fn inputs_of(&self, name: &str, steps: usize) -> Result<&[f64]> {
        let width = self.sensor()?.input_names.len();
        Ok(rows(&self.harvested(name)?.run.inputs, width, 0, steps))
    }

    /// Normalised inputs of a file after the current faults, rows `from .. from + count`,
    /// T × inputs row-major.
    pub fn inputs(&self, name: &str, from: usize, count: usize) -> Result<Vec<f64>> {
        let width = self.sensor()?.input_names.len();
        Ok(rows(&self.harvested(name)?.run.inputs, width, from, count).to_vec())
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
            let washout = config.reservoir.washout;
            // The FIR on the rows its network learned, after the same training faults.
            let fir = |sensor: &SoftSensor, runs: &[Run]| -> Result<Baseline> {
                let rows: Vec<(&Run, std::ops::Range<usize>)> = runs
                    .iter()
                    .zip(&datasets)
                    .map(|(r, (_, end))| (r, washout.min(*end)..*end))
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
        self.faults.clear();
        self.rescore()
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

/// Whether two headers name the same columns, in any order.
fn same_layout(a: &[String], b: &[String]) -> bool {
    let set = |h: &[String]| h.iter().cloned().collect::<std::collections::BTreeSet<_>>();
    a.len() == b.len() && set(a) == set(b)
}

fn summarize(f: &LoadedFile, mapping: &ColumnMapping) -> FileSummary {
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

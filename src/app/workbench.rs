//! Several robots side by side: a [`Workbench`] holds one [`Session`] per dataset, and a
//! dataset is the logs that share one column layout. A log of a new layout starts a
//! dataset of its own instead of fighting the mapping of the others, and every dataset
//! keeps its own files, mapping, roles, parameters and model.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use ts_rs::TS;

use super::session::{Evaluation, FileSummary, Session, TrainOptions};
use crate::data::legs::{self, Channel, Spelling};
use crate::data::mapping::ColumnMapping;
use crate::data::read::read_table;
use crate::error::{Error, Result};
use crate::limits::{self, DATASETS};
use crate::sensor::TrainConfig;

/// One dataset: its session and the name the user gave it, if any.
#[derive(Debug, Clone)]
struct Entry {
    id: u32,
    name: Option<String>,
    session: Session,
}

/// What the page lists of a dataset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
pub struct DatasetSummary {
    /// Stable identifier (the order of creation, from 0).
    pub id: u32,
    /// The user's name for it, or its first file's name without the extension.
    pub name: String,
    /// Loaded files.
    pub files: usize,
    /// Whether it holds a trained model.
    pub trained: bool,
    /// Whether every call but the dataset ones acts on it.
    pub active: bool,
}

/// Where a loaded log went.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
pub struct Loaded {
    /// The file as its dataset's session summarises it.
    pub file: FileSummary,
    /// The dataset that holds it, now the active one.
    pub dataset: u32,
    /// Whether its layout started a new dataset.
    pub created: bool,
}

/// What the page mirrors after every request: the datasets, and the active one's files,
/// mapping, parameters and model. One call, so the page never assembles it from pieces
/// that could disagree.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct Snapshot {
    /// Every dataset, in the order they were made.
    pub datasets: Vec<DatasetSummary>,
    /// The active dataset's id.
    pub dataset: u32,
    /// The active dataset's files.
    pub files: Vec<FileSummary>,
    /// Its column mapping.
    pub mapping: ColumnMapping,
    /// Its hyperparameters.
    pub config: TrainConfig,
    /// Its options.
    pub options: TrainOptions,
    /// The trained model's inputs, or null before training.
    #[serde(rename = "inputNames")]
    pub input_names: Option<Vec<String>>,
    /// The trained model's targets, or null before training.
    #[serde(rename = "targetNames")]
    pub target_names: Option<Vec<String>>,
    /// The model's scores on every file, or null before training.
    pub evaluation: Option<Evaluation>,
    /// The leg and joint of every name above (files' columns, the model's inputs and targets).
    pub channels: BTreeMap<String, Channel>,
    /// The first input of the model that the simulated robot does not produce (then the
    /// live robot cannot run), or null.
    #[serde(rename = "liveMissing")]
    pub live_missing: Option<String>,
    /// How the data name each leg and joint (the model's columns first, then the files'):
    /// the page's labels.
    pub spelling: Spelling,
}

/// Datasets, one active: the workbench behind the page.
#[derive(Debug, Clone)]
pub struct Workbench {
    datasets: Vec<Entry>,
    active: usize,
    next_id: u32,
}

impl Default for Workbench {
    fn default() -> Self {
        Self::new()
    }
}

impl Workbench {
    /// One empty dataset with Table 1 defaults.
    pub fn new() -> Self {
        Self {
            datasets: vec![Entry {
                id: 0,
                name: None,
                session: Session::new(),
            }],
            active: 0,
            next_id: 1,
        }
    }

    /// The active dataset's session.
    pub fn session(&self) -> &Session {
        &self.datasets[self.active].session
    }

    /// The active dataset's session, to change.
    pub fn session_mut(&mut self) -> &mut Session {
        &mut self.datasets[self.active].session
    }

    /// Parses a log and adds it to the dataset of its layout: the one holding a file with
    /// the same columns, else the active one while it is empty, else a new dataset with the
    /// active one's parameters. That dataset becomes the active one. On error nothing
    /// changes.
    pub fn load(&mut self, name: &str, bytes: &[u8]) -> Result<Loaded> {
        // A bag is resampled at the active dataset's rate: a new dataset copies its options.
        let table = read_table(name, bytes, self.session().config().1.sample_rate)?;
        let home = self
            .datasets
            .iter()
            .position(|d| d.session.has_layout(table.header()))
            .or_else(|| (self.session().file_count() == 0).then_some(self.active));
        let Some(i) = home else {
            if self.datasets.len() >= DATASETS {
                return Err(Error::File {
                    file: name.to_string(),
                    message: format!(
                        "its columns match no loaded dataset, and {DATASETS} datasets are open, the most one page holds ({}); remove the files of one you no longer need",
                        limits::list_names(&self.names())
                    ),
                });
            }
            let mut session = Session::new();
            let (config, options) = self.session().config();
            session.set_config(config.clone(), options.clone())?;
            let file = session.load_table(table)?;
            let id = self.next_id;
            self.next_id += 1;
            self.datasets.push(Entry {
                id,
                name: None,
                session,
            });
            self.active = self.datasets.len() - 1;
            return Ok(Loaded {
                file,
                dataset: id,
                created: true,
            });
        };
        let file = self.datasets[i].session.load_table(table)?;
        self.active = i;
        Ok(Loaded {
            file,
            dataset: self.datasets[i].id,
            created: false,
        })
    }

    /// Makes dataset `id` the active one.
    pub fn select(&mut self, id: u32) -> Result<()> {
        self.active = self.index(id)?;
        Ok(())
    }

    /// Names dataset `id` (an empty name goes back to its first file's).
    pub fn rename(&mut self, id: u32, name: &str) -> Result<()> {
        let i = self.index(id)?;
        let name = name.trim();
        self.datasets[i].name = (!name.is_empty()).then(|| name.to_string());
        Ok(())
    }

    /// The active dataset's identifier.
    pub fn active(&self) -> u32 {
        self.datasets[self.active].id
    }

    /// The page's view of the workbench; see [`Snapshot`].
    pub fn snapshot(&self) -> Snapshot {
        let s = self.session();
        let trained = s.is_trained();
        let input_names = if trained { s.input_names().ok() } else { None };
        let target_names = if trained { s.target_names().ok() } else { None };
        // A model that cannot be scored is shown as untrained rather than failing the
        // request that asked for the snapshot; the request's own error says why.
        let evaluation = if trained { s.evaluate().ok() } else { None };
        let files = s.files();
        let mut channels = BTreeMap::new();
        let names = files.iter().flat_map(|f| f.columns.iter());
        for n in names
            .chain(input_names.iter().flatten())
            .chain(target_names.iter().flatten())
        {
            channels
                .entry(n.clone())
                .or_insert_with(|| legs::classify(n));
        }
        let spelling = legs::spelling(
            (input_names.iter().flatten())
                .chain(target_names.iter().flatten())
                .chain(files.iter().flat_map(|f| f.columns.iter()))
                .map(String::as_str),
        );
        let live = crate::sim::tick_columns();
        let live_missing = input_names
            .iter()
            .flatten()
            .find(|n| !live.contains(n))
            .cloned();
        let (config, options) = s.config();
        Snapshot {
            datasets: self.datasets(),
            dataset: self.active(),
            files,
            mapping: s.mapping().clone(),
            config: config.clone(),
            options: options.clone(),
            input_names,
            target_names,
            evaluation,
            channels,
            live_missing,
            spelling,
        }
    }

    /// Every dataset, in the order they were made.
    pub fn datasets(&self) -> Vec<DatasetSummary> {
        self.datasets
            .iter()
            .enumerate()
            .map(|(i, d)| DatasetSummary {
                id: d.id,
                name: Self::name_of(d),
                files: d.session.file_count(),
                trained: d.session.is_trained(),
                active: i == self.active,
            })
            .collect()
    }

    fn names(&self) -> Vec<String> {
        self.datasets.iter().map(Self::name_of).collect()
    }

    fn name_of(d: &Entry) -> String {
        match (&d.name, d.session.first_file()) {
            (Some(n), _) => n.clone(),
            (None, Some(f)) => f
                .rsplit_once('.')
                .map_or(f, |(stem, _)| stem)
                .trim_end_matches(".csv")
                .to_string(),
            (None, None) => format!("dataset {}", d.id + 1),
        }
    }

    fn index(&self, id: u32) -> Result<usize> {
        self.datasets
            .iter()
            .position(|d| d.id == id)
            .ok_or_else(|| {
                Error::NotReady(format!(
                    "no dataset {id}: the open ones are {}",
                    limits::list_names(
                        &self
                            .datasets
                            .iter()
                            .map(|d| d.id.to_string())
                            .collect::<Vec<_>>()
                    )
                ))
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn csv(cols: &[&str], rows: usize) -> String {
        let mut s = cols.join(",") + "\n";
        for r in 0..rows {
            // The time counts up: one that jumped back would start a new run.
            let row: Vec<String> = (0..cols.len())
                .map(|c| format!("{}", if cols[c] == "t" { r } else { (r * (c + 1)) % 7 }))
                .collect();
            s += &(row.join(",") + "\n");
        }
        s
    }

    #[test]
    fn logs_of_one_layout_share_a_dataset_and_another_layout_starts_one() {
        let mut w = Workbench::new();
        let a = w
            .load("a.csv", csv(&["t", "x", "y"], 20).as_bytes())
            .unwrap();
        assert_eq!(
            (a.dataset, a.created),
            (0, false),
            "the empty first dataset takes it"
        );
        // The same columns in another order: the same robot.
        let b = w
            .load("b.csv", csv(&["y", "t", "x"], 20).as_bytes())
            .unwrap();
        assert_eq!((b.dataset, b.created), (0, false));
        let c = w
            .load("c.csv", csv(&["t", "q", "f"], 20).as_bytes())
            .unwrap();
        assert_eq!((c.dataset, c.created), (1, true));
        assert_eq!(w.active(), 1);
        // Each dataset keeps its own files and mapping.
        assert_eq!(w.session().file_count(), 1);
        assert!(w.session().mapping().inputs.iter().all(|n| n != "x"));
        w.select(0).unwrap();
        assert_eq!(w.session().file_count(), 2);
        // A file of the first layout goes home, whichever dataset is active.
        w.select(1).unwrap();
        let d = w
            .load("d.csv", csv(&["t", "x", "y"], 20).as_bytes())
            .unwrap();
        assert_eq!((d.dataset, d.created, w.active()), (0, false, 0));
        let names: Vec<_> = w
            .datasets()
            .into_iter()
            .map(|d| (d.name, d.files))
            .collect();
        assert_eq!(names, [("a".to_string(), 3), ("c".to_string(), 1)]);
    }

    #[test]
    fn a_new_dataset_starts_from_the_active_ones_parameters() {
        let mut w = Workbench::new();
        w.load("a.csv", csv(&["t", "x", "y"], 20).as_bytes())
            .unwrap();
        let (mut config, options) = {
            let (c, o) = w.session().config();
            (c.clone(), o.clone())
        };
        config.reservoir.units = 37;
        w.session_mut().set_config(config, options).unwrap();
        w.load("c.csv", csv(&["t", "q", "f"], 20).as_bytes())
            .unwrap();
        assert_eq!(w.session().config().0.reservoir.units, 37);
    }

    #[test]
    fn a_bad_file_changes_nothing_and_the_dataset_limit_names_the_open_ones() {
        let mut w = Workbench::new();
        w.load("a.csv", csv(&["t", "x"], 20).as_bytes()).unwrap();
        assert!(w.load("empty.csv", b"").is_err());
        assert_eq!(w.datasets().len(), 1);
        assert_eq!(w.active(), 0);
        for k in 1..DATASETS {
            let col = format!("c{k}");
            w.load(&format!("r{k}.csv"), csv(&["t", &col], 20).as_bytes())
                .unwrap();
        }
        let e = w
            .load("one_more.csv", csv(&["t", "other"], 20).as_bytes())
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("one_more.csv: its columns match no loaded dataset"),
            "{e}"
        );
        assert!(e.contains("a, r1, r2"), "{e}");
        assert_eq!(w.datasets().len(), DATASETS);
    }

    #[test]
    fn select_and_rename_refuse_an_unknown_dataset() {
        let mut w = Workbench::new();
        assert!(
            w.select(3)
                .unwrap_err()
                .to_string()
                .contains("no dataset 3")
        );
        w.rename(0, "  Demo robot ").unwrap();
        assert_eq!(w.datasets()[0].name, "Demo robot");
        w.rename(0, "").unwrap();
        assert_eq!(w.datasets()[0].name, "dataset 1");
    }

    #[test]
    fn the_snapshot_says_untrained_with_nulls_and_names_what_the_live_robot_lacks() {
        let mut w = Workbench::new();
        let cols = ["t", "FL_knee_tau", "gripper_tau", "FL_grf"];
        w.load("a.csv", csv(&cols, 400).as_bytes()).unwrap();
        let s = w.snapshot();
        assert_eq!((s.dataset, s.files.len()), (0, 1));
        assert!(s.evaluation.is_none() && s.input_names.is_none() && s.live_missing.is_none());
        assert_eq!(s.channels["FL_knee_tau"], legs::classify("FL_knee_tau"));
        w.session_mut()
            .set_mapping(ColumnMapping {
                inputs: vec!["FL_knee_tau".into(), "gripper_tau".into()],
                targets: vec!["FL_grf".into()],
                terrain: None,
            })
            .unwrap();
        w.session_mut().train(&mut |_| true).unwrap();
        let s = w.snapshot();
        assert!(s.evaluation.is_some() && s.datasets[0].trained);
        assert_eq!(s.target_names, Some(vec!["FL_grf".to_string()]));
        // The simulated robot has a knee torque but no gripper.
        assert_eq!(s.live_missing.as_deref(), Some("gripper_tau"));
        // Its JSON names are the page's.
        let json = serde_json::to_value(&s).unwrap();
        for key in [
            "inputNames",
            "targetNames",
            "liveMissing",
            "channels",
            "evaluation",
        ] {
            assert!(json.get(key).is_some(), "{key}");
        }
    }
}

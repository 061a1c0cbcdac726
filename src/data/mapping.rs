//! From a table to matrices: the [`ColumnMapping`] (which columns are inputs, targets and
//! the terrain label), one suggested from a header, and the [`Dataset`] a mapping makes.

use std::borrow::Cow;

use serde::{Deserialize, Serialize};
use ts_rs::TS;

use super::joints::LegJoints;
use super::table::Table;
use super::terrain::Terrain;
use crate::error::{Error, Result};
use crate::limits::{self, COLUMNS, list_names};

impl Table {
    /// Turns the table into a [`Dataset`] with `mapping`.
    pub fn dataset(&self, mapping: &ColumnMapping) -> Result<Dataset> {
        let inputs = self.resolve(&mapping.inputs, "input")?;
        let targets = self.resolve(&mapping.targets, "target")?;
        self.dataset_of(&inputs, &targets, mapping.terrain.as_deref())
    }

    /// The [`Dataset`] of the columns named exactly `inputs` and `targets`, in that
    /// order: how a trained model reads a log, whatever order its columns are in.
    pub fn dataset_named(
        &self,
        inputs: &[String],
        targets: &[String],
        terrain: Option<&str>,
    ) -> Result<Dataset> {
        let find = |names: &[String], role| {
            names
                .iter()
                .map(|n| self.column(n, role))
                .collect::<Result<Vec<_>>>()
        };
        let (i, t) = (find(inputs, "input")?, find(targets, "target")?);
        self.dataset_of(&i, &t, terrain)
    }

    fn dataset_of(
        &self,
        inputs: &[usize],
        targets: &[usize],
        terrain: Option<&str>,
    ) -> Result<Dataset> {
        if inputs.len() > limits::INPUTS || targets.len() > limits::TARGETS {
            return Err(Error::Mapping {
                file: self.name.clone(),
                message: format!(
                    "maps {} inputs and {} targets; a model may have at most {} and {}",
                    inputs.len(),
                    targets.len(),
                    limits::INPUTS,
                    limits::TARGETS
                ),
            });
        }
        if let Some(&c) = inputs.iter().find(|c| targets.contains(c)) {
            return Err(Error::Mapping {
                file: self.name.clone(),
                message: format!(
                    "column '{}' is mapped as both input and target",
                    self.header[c]
                ),
            });
        }
        let terrain = match terrain.map(str::trim) {
            None | Some("") => None,
            Some(t) => {
                let idx = self.resolve(&[t.to_string()], "terrain")?;
                Some(self.terrain(idx[0])?)
            }
        };
        let names = |idx: &[usize]| idx.iter().map(|&i| self.header[i].clone()).collect();
        Ok(Dataset {
            name: self.name.clone(),
            input_names: names(inputs),
            target_names: names(targets),
            inputs: self.matrix(inputs)?,
            targets: self.matrix(targets)?,
            terrain,
            joints: self.leg_joints()?,
        })
    }
}

/// Which columns are inputs, which are targets, which (if any) holds the terrain label.
/// Entries are column names or globs (`*_knee_tau`), case-insensitive.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, Default, TS)]
pub struct ColumnMapping {
    /// Input columns.
    #[serde(deserialize_with = "crate::limits::bounded::<_, _, COLUMNS>")]
    pub inputs: Vec<String>,
    /// Target columns.
    #[serde(deserialize_with = "crate::limits::bounded::<_, _, COLUMNS>")]
    pub targets: Vec<String>,
    /// Terrain label column.
    #[serde(default)]
    pub terrain: Option<String>,
}

impl ColumnMapping {
    /// Parses comma-separated lists.
    pub fn from_lists(inputs: &str, targets: &str, terrain: Option<&str>) -> Self {
        let split = |s: &str| {
            s.split(',')
                .map(|p| p.trim().to_string())
                .filter(|p| !p.is_empty())
                .collect()
        };
        Self {
            inputs: split(inputs),
            targets: split(targets),
            terrain: terrain.map(str::to_string),
        }
    }
}

/// Suggests a mapping from header names: tau/torque/effort/current → input;
/// grf/force/fz/contact → target; terrain/slope/surface → terrain label.
pub fn suggest_mapping(header: &[String]) -> ColumnMapping {
    let has = |h: &str, keys: &[&str]| {
        let l = h.to_ascii_lowercase();
        keys.iter().any(|k| l.contains(k))
    };
    let mut m = ColumnMapping::default();
    for h in header {
        // A wrench log's sideways forces and torques are neither a GRF nor a joint torque.
        if crate::data::legs::is_off_axis_wrench(h) {
            continue;
        }
        if has(h, &["terrain", "slope", "surface"]) && m.terrain.is_none() {
            m.terrain = Some(h.clone());
        } else if has(h, &["grf", "force", "fz", "contact"]) {
            m.targets.push(h.clone());
        } else if has(h, &["tau", "torque", "effort", "current"]) {
            m.inputs.push(h.clone());
        }
    }
    m
}

/// A mapped log: inputs, targets and optional terrain labels, in original units.
#[derive(Debug, Clone, PartialEq)]
pub struct Dataset {
    /// File name.
    pub name: String,
    /// Input column names.
    pub input_names: Vec<String>,
    /// Target column names.
    pub target_names: Vec<String>,
    /// T × inputs row-major.
    pub inputs: Vec<f64>,
    /// T × targets row-major.
    pub targets: Vec<f64>,
    /// Terrain label per sample, if mapped.
    pub terrain: Option<Vec<Terrain>>,
    /// The sagittal joints of every leg the log names them for, whatever the mapping
    /// chose (the physics baseline's data); empty where it names none.
    pub joints: Vec<LegJoints>,
}

impl Dataset {
    /// Number of samples T.
    pub fn len(&self) -> usize {
        self.inputs.len() / self.input_names.len().max(1)
    }
    /// Whether T = 0.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// This dataset with its columns in the order of `inputs` and `targets`, matched by
    /// name, so that a log whose columns come in another order is read as the one the
    /// model learned from. Borrowed when the order is already right; an error names the
    /// first name that is missing or extra.
    pub fn aligned(&self, inputs: &[String], targets: &[String]) -> Result<Cow<'_, Dataset>> {
        if self.input_names == inputs && self.target_names == targets {
            return Ok(Cow::Borrowed(self));
        }
        let order = |have: &[String], want: &[String], role: &str| -> Result<Vec<usize>> {
            if let Some(extra) = have.iter().find(|h| !want.contains(h)) {
                return Err(Error::Mapping {
                    file: self.name.clone(),
                    message: format!(
                        "maps {role} column '{extra}', which the model was not trained on (its {role}s: {})",
                        list_names(want)
                    ),
                });
            }
            want.iter()
                .map(|w| {
                    have.iter().position(|h| h == w).ok_or_else(|| Error::Mapping {
                        file: self.name.clone(),
                        message: format!(
                            "has no {role} column '{w}', which the model was trained on (mapped: {})",
                            list_names(have)
                        ),
                    })
                })
                .collect()
        };
        let oi = order(&self.input_names, inputs, "input")?;
        let ot = order(&self.target_names, targets, "target")?;
        let pick = |data: &[f64], width: usize, order: &[usize]| -> Vec<f64> {
            data.chunks_exact(width.max(1))
                .flat_map(|row| order.iter().map(move |&c| row[c]))
                .collect()
        };
        Ok(Cow::Owned(Dataset {
            name: self.name.clone(),
            input_names: inputs.to_vec(),
            target_names: targets.to_vec(),
            inputs: pick(&self.inputs, self.input_names.len(), &oi),
            targets: pick(&self.targets, self.target_names.len(), &ot),
            terrain: self.terrain.clone(),
            joints: self.joints.clone(),
        }))
    }

    /// Rows `start .. end` as a new dataset.
    pub fn slice(&self, start: usize, end: usize) -> Dataset {
        let (ni, nt) = (self.input_names.len(), self.target_names.len());
        let end = end.min(self.len());
        let start = start.min(end);
        Dataset {
            name: self.name.clone(),
            input_names: self.input_names.clone(),
            target_names: self.target_names.clone(),
            inputs: self.inputs[start * ni..end * ni].to_vec(),
            targets: self.targets[start * nt..end * nt].to_vec(),
            terrain: self.terrain.as_ref().map(|t| t[start..end].to_vec()),
            joints: self.joints.iter().map(|j| j.slice(start, end)).collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mapping_with_globs_in_file_order_and_text_columns_ignored() {
        let text = "t,note,FR_knee_tau,FL_knee_tau,FL_hip2_tau,FL_grf,FR_grf,terrain\n\
                    0,ok,1,2,3,4,5,flat\n1,fine,6,7,8,9,10,uphill\n";
        let t = Table::parse("a.csv", text.as_bytes()).unwrap();
        let m = ColumnMapping::from_lists("*_knee_tau, FL_HIP2_TAU", "*_grf", Some("terrain"));
        let d = t.dataset(&m).unwrap();
        assert_eq!(d.input_names, ["FR_knee_tau", "FL_knee_tau", "FL_hip2_tau"]);
        assert_eq!(d.inputs, vec![1.0, 2.0, 3.0, 6.0, 7.0, 8.0]);
        assert_eq!(d.target_names, ["FL_grf", "FR_grf"]);
        assert_eq!(d.terrain, Some(vec![Terrain::Flat, Terrain::Uphill]));
        let bad = ColumnMapping::from_lists("*_ankle_tau", "*_grf", None);
        assert!(
            t.dataset(&bad)
                .unwrap_err()
                .to_string()
                .contains("input column '*_ankle_tau' is not in the header")
        );
        let text_as_input = ColumnMapping::from_lists("note", "*_grf", None);
        assert!(
            t.dataset(&text_as_input)
                .unwrap_err()
                .to_string()
                .contains("row 2, column 'note'")
        );
    }

    #[test]
    fn bad_terrain_label_is_located() {
        let t = Table::parse("a.csv", b"tau,grf,terrain\n1,2,flat\n1,2,hilly\n").unwrap();
        let e = t.terrain(2).unwrap_err().to_string();
        assert!(
            e.starts_with("a.csv: row 3, column 'terrain': 'hilly'"),
            "{e}"
        );
    }

    #[test]
    fn suggestion_from_foreign_names() {
        let h: Vec<String> = [
            "time",
            "LF_KFE_effort",
            "RF_motor_current",
            "lf_foot_force_z",
            "RH_contact",
            "surface",
            "x",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let m = suggest_mapping(&h);
        assert_eq!(m.inputs, ["LF_KFE_effort", "RF_motor_current"]);
        assert_eq!(m.targets, ["lf_foot_force_z", "RH_contact"]);
        assert_eq!(m.terrain.as_deref(), Some("surface"));
    }

    #[test]
    fn a_wrench_logs_vertical_forces_are_the_suggested_targets() {
        // A bag of four WrenchStamped topics named for the feet's force sensors.
        let mut h = vec!["t".to_string()];
        for leg in ["fl", "fr", "rl", "rr"] {
            h.push(format!("{leg}_calf_tau"));
            for (_, _, s) in crate::data::legs::WRENCH_COMPONENTS {
                h.push(format!("{leg}_foot_force_{s}"));
            }
        }
        let m = suggest_mapping(&h);
        assert_eq!(
            m.targets,
            [
                "fl_foot_force_fz",
                "fr_foot_force_fz",
                "rl_foot_force_fz",
                "rr_foot_force_fz"
            ]
        );
        assert_eq!(
            m.inputs.len(),
            4,
            "the torques, not the wrench's: {:?}",
            m.inputs
        );
    }
}

//! Versioned JSON model files: configuration (with seeds), scalings, readout weights and
//! the column mapping. The reservoir is rebuilt from its seed and checked against a
//! fingerprint of its weights, so a file is small and cannot silently load wrong.

use serde::{Deserialize, Serialize};

use super::choice::Choice;
use super::pipeline::{SoftSensor, TrainConfig};
use crate::data::contact::ContactThreshold;
use crate::data::faults::TrainingFaults;
use crate::data::mapping::ColumnMapping;
use crate::data::normalize::Normalizer;
use crate::error::{Error, Result};
use crate::esn::{LinearMap, Reservoir};
use crate::limits::{INPUTS, MODEL_BYTES, TARGETS, list_names};
use wildmatch::WildMatch;

/// The `format` field of every model file.
pub const FORMAT: &str = "echoleg-model";
/// The current file version. Version 2 added the input scaling's training statistics
/// (for the fault levels) and `training_faults`; version 3 writes only the readout rule's
/// own parameters (`ridge` for ridge, `forgetting` and `delta` for RLS); version 4 adds
/// `choice`, how training chose the leak rate and direct inputs; version 5 adds
/// `config.input_filter`, the inputs' low-pass (written only when there is one), and
/// `sample_rate_hz`, the training logs' rate. Versions 1 to 4 still load.
pub const VERSION: u32 = 5;
/// The oldest version read.
pub const OLDEST_VERSION: u32 = 1;

/// Sum and sum of squares of W and W_in: equal to rounding on every platform.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Fingerprint {
    /// Σ W + Σ W_in.
    pub sum: f64,
    /// Σ W² + Σ W_in².
    pub sum_sq: f64,
}

impl Fingerprint {
    /// Of a reservoir.
    pub fn of(r: &Reservoir) -> Self {
        let w = r.w_dense();
        let all = w.iter().chain(r.w_in());
        let (sum, sum_sq) = all.fold((0.0, 0.0), |(s, q), v| (s + v, q + v * v));
        Self { sum, sum_sq }
    }
    fn matches(&self, other: &Self) -> bool {
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0);
        close(self.sum, other.sum) && close(self.sum_sq, other.sum_sq)
    }
}

/// The file's contents.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelFile {
    /// Always [`FORMAT`].
    pub format: String,
    /// File version, [`VERSION`].
    pub version: u32,
    /// Hyperparameters and seed.
    pub config: TrainConfig,
    /// How the columns of a log were mapped when the model was trained.
    pub mapping: ColumnMapping,
    /// Input names, in order.
    #[serde(deserialize_with = "crate::limits::bounded::<_, _, INPUTS>")]
    pub input_names: Vec<String>,
    /// Target names, in order.
    #[serde(deserialize_with = "crate::limits::bounded::<_, _, TARGETS>")]
    pub target_names: Vec<String>,
    /// Input scaling.
    pub input_norm: Normalizer,
    /// Target scaling.
    pub target_norm: Normalizer,
    /// Target readout.
    pub readout: LinearMap,
    /// Terrain readout.
    pub terrain: Option<LinearMap>,
    /// Checks the rebuilt reservoir.
    pub reservoir_fingerprint: Fingerprint,
    /// The faults injected in training (absent before version 2: unrecorded).
    #[serde(default = "unrecorded")]
    pub training_faults: TrainingFaults,
    /// The candidates training tried and the one kept, when it chose the leak rate and
    /// direct inputs on validation (absent: as given, or before version 4).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub choice: Option<Choice>,
    /// The training logs' sample rate, Hz (absent before version 5: unrecorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sample_rate_hz: Option<f64>,
    /// Each target's contact trigger, `null` for a target without one (absent in files
    /// written before contact was recorded: no contact scores).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub contact: Vec<Option<ContactThreshold>>,
}

fn unrecorded() -> TrainingFaults {
    TrainingFaults::Unrecorded
}

/// Serialises a sensor.
pub fn save(sensor: &SoftSensor, mapping: &ColumnMapping) -> Result<String> {
    let file = ModelFile {
        format: FORMAT.into(),
        version: VERSION,
        config: sensor.config.clone(),
        mapping: mapping.clone(),
        input_names: sensor.input_names.clone(),
        target_names: sensor.target_names.clone(),
        input_norm: sensor.input_norm.clone(),
        target_norm: sensor.target_norm.clone(),
        readout: sensor.readout.clone(),
        terrain: sensor.terrain.clone(),
        reservoir_fingerprint: Fingerprint::of(&sensor.reservoir),
        training_faults: sensor.training_faults,
        choice: sensor.choice.clone(),
        sample_rate_hz: sensor.sample_rate,
        contact: sensor.contact.clone(),
    };
    serde_json::to_string_pretty(&file).map_err(|e| Error::Serialize(e.to_string()))
}

/// The two fields read before the rest, so that a file of another kind or version gets a
/// message saying so; every other field is skipped unparsed.
#[derive(Deserialize)]
struct Head {
    format: Option<serde_json::Value>,
    version: Option<serde_json::Value>,
}

/// Reads and validates a model file; `name` is used in errors. Every size in it is checked
/// against [`crate::limits`] before the reservoir it describes is built.
pub fn load(name: &str, text: &str) -> Result<(SoftSensor, ColumnMapping)> {
    let err = |message: String| Error::Model {
        file: name.to_string(),
        message,
    };
    check_size(name, text.len() as u64)?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let json_err = |e: serde_json::Error| {
        if e.is_syntax() || e.is_eof() {
            err(format!(
                "is not JSON (line {}, column {}): {e}",
                e.line(),
                e.column()
            ))
        } else {
            err(format!("has a bad field: {e}"))
        }
    };
    let head: Head = serde_json::from_str(text).map_err(json_err)?;
    match head.format.as_ref().and_then(|v| v.as_str()) {
        Some(FORMAT) => {}
        _ => {
            return Err(err(format!(
                "is not an echoleg model (no \"format\": \"{FORMAT}\")"
            )));
        }
    }
    let readable = format!("this echoleg reads versions {OLDEST_VERSION} to {VERSION}");
    let version = match head.version {
        Some(v) => match v.as_u64() {
            Some(n) if (u64::from(OLDEST_VERSION)..=u64::from(VERSION)).contains(&n) => n,
            _ => return Err(err(format!("has version {v}; {readable}"))),
        },
        None => return Err(err(format!("has no version; {readable}"))),
    };
    let f: ModelFile = if version < 3 {
        let mut v: serde_json::Value = serde_json::from_str(text).map_err(json_err)?;
        drop_other_rules_fields(&mut v);
        serde_json::from_value(v).map_err(json_err)?
    } else {
        serde_json::from_str(text).map_err(json_err)?
    };
    f.config.reservoir.check().map_err(|e| err(e.to_string()))?;
    f.config.readout.check().map_err(|e| err(e.to_string()))?;
    if let Some(filter) = &f.config.input_filter {
        filter.check().map_err(|e| err(e.to_string()))?;
    }
    if let Some(fs) = f.sample_rate_hz {
        crate::limits::check_rate("sample_rate_hz", fs).map_err(|e| err(e.to_string()))?;
    }
    let (ni, nt) = (f.input_names.len(), f.target_names.len());
    if ni == 0 || nt == 0 {
        return Err(err("names no inputs or no targets".into()));
    }
    for (what, n, norm) in [("input", ni, &f.input_norm), ("target", nt, &f.target_norm)] {
        if norm.offset.len() != n || norm.scale.len() != n {
            return Err(err(format!(
                "{what} scaling has {} columns, expected {n}",
                norm.offset.len()
            )));
        }
        norm.validate(n)
            .map_err(|e| err(format!("{what} scaling: {e}")))?;
    }
    // The mapping is what the session maps the next files with: it must pick the columns
    // the model was trained on.
    for (role, patterns, names) in [
        ("input", &f.mapping.inputs, &f.input_names),
        ("target", &f.mapping.targets, &f.target_names),
    ] {
        let globs: Vec<WildMatch> = patterns
            .iter()
            .map(|p| WildMatch::new_case_insensitive(p.trim()))
            .collect();
        if let Some(n) = names.iter().find(|n| !globs.iter().any(|g| g.matches(n))) {
            return Err(err(format!(
                "its mapping's {role}s ({}) do not pick its {role} '{n}'",
                list_names(patterns)
            )));
        }
    }
    let feats = f.config.reservoir.units
        + if f.config.readout.direct_inputs {
            ni
        } else {
            0
        };
    for (what, map, outs) in [
        ("readout", Some(&f.readout), nt),
        ("terrain readout", f.terrain.as_ref(), 1),
    ] {
        if let Some(m) = map {
            m.validate().map_err(|e| err(format!("{what}: {e}")))?;
            if m.features != feats || m.outputs != outs {
                return Err(err(format!(
                    "{what} maps {} features to {} outputs, expected {feats} to {outs}",
                    m.features, m.outputs
                )));
            }
        }
    }
    if !f.contact.is_empty() && f.contact.len() != nt {
        return Err(err(format!(
            "it has {} contact triggers for {nt} targets",
            f.contact.len()
        )));
    }
    for (k, t) in f.contact.iter().enumerate() {
        if let Some(t) = t
            && !(t.measured.is_finite() && t.on.is_finite() && t.off.is_finite() && t.off <= t.on)
        {
            return Err(err(format!(
                "target '{}': its contact trigger ({} on, {} off, {} measured) is not finite numbers with off ≤ on",
                f.target_names[k],
                crate::error::number(t.on),
                crate::error::number(t.off),
                crate::error::number(t.measured)
            )));
        }
    }
    let reservoir = Reservoir::new(&f.config.reservoir, ni).map_err(|e| err(e.to_string()))?;
    if !Fingerprint::of(&reservoir).matches(&f.reservoir_fingerprint) {
        return Err(err(
            "its reservoir weights do not match the ones rebuilt from its seed".into(),
        ));
    }
    Ok((
        SoftSensor {
            reservoir,
            config: f.config,
            input_names: f.input_names,
            target_names: f.target_names,
            input_norm: f.input_norm,
            target_norm: f.target_norm,
            readout: f.readout,
            terrain: f.terrain,
            training_faults: f.training_faults,
            choice: f.choice,
            sample_rate: f.sample_rate_hz,
            contact: f.contact,
        },
        f.mapping,
    ))
}

/// Versions 1 and 2 wrote every readout parameter whatever the rule (`ridge` beside an RLS
/// readout's `forgetting` and `delta`); version 3 refuses a parameter of the other rule, so
/// the old files' unused ones are dropped before they are read.
fn drop_other_rules_fields(v: &mut serde_json::Value) {
    let Some(readout) = v
        .get_mut("config")
        .and_then(|c| c.get_mut("readout"))
        .and_then(|r| r.as_object_mut())
    else {
        return;
    };
    let unused: &[&str] = match readout.get("kind").and_then(|k| k.as_str()) {
        Some("ridge") => &["forgetting", "delta"],
        Some("rls") | None => &["ridge"],
        Some(_) => &[],
    };
    for name in unused {
        readout.remove(*name);
    }
}

/// Refuses a model file of more than [`MODEL_BYTES`] by name, before it is read.
pub fn check_size(name: &str, bytes: u64) -> Result<()> {
    match crate::limits::too_large("a model file", bytes, MODEL_BYTES) {
        Some(message) => Err(Error::Model {
            file: name.to_string(),
            message,
        }),
        None => Ok(()),
    }
}

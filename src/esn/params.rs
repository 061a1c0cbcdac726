//! Hyperparameters of the reservoir and the readouts, with the paper's Table 1 as defaults.

use serde::{Deserialize, Serialize};
use ts_rs::TS;

use crate::error::{Error, Result};

/// How the two connectivity numbers of [`ReservoirParams`] are read.
///
/// The paper's text calls the 20 % "the probability of connections from the input to the
/// network"; the authors' `ESNetwork` code treats "sparsity" as the percentage of
/// connections that are *absent* (`rand() % 100 >= sparsity` keeps a weight). The two
/// readings agree for the recurrent 50 % and differ for the input 20 % (20 % vs 80 % of
/// input weights present). echoleg's default is [`SparsityConvention::Connectivity`], the
/// paper's own words.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, TS)]
#[serde(rename_all = "snake_case")]
pub enum SparsityConvention {
    /// The number is the probability that a connection exists (paper's text; default).
    #[default]
    Connectivity,
    /// The number is the fraction of connections that are absent (authors' code).
    Sparsity,
}

/// Hyperparameters of an echo state network reservoir.
///
/// | Name | Default | Meaning | Range |
/// |---|---|---|---|
/// | `units` | 100 | reservoir neurons N | 1 ..= 4000 |
/// | `leak_rate` | 0.3 | λ in x(n) = λ·tanh(·) + (1−λ)·x(n−1) | [1e-6, 1] |
/// | `spectral_radius` | 0.95 | largest eigenvalue modulus of W after scaling | (0, 10] |
/// | `input_scaling` | 1.0 | W_in entries uniform in ±input_scaling | (0, 100] |
/// | `input_connectivity` | 0.2 | input → reservoir density, read per `sparsity_convention` | [0, 1] |
/// | `recurrent_connectivity` | 0.5 | reservoir → reservoir density, read per `sparsity_convention` | [0, 1] |
/// | `sparsity_convention` | `connectivity` | how the two densities above are read | `connectivity`, `sparsity` |
/// | `bias_range` | 0.001 | fixed per-neuron bias uniform in ±bias_range (Table 1's "noise bias") | [0, 10] |
/// | `state_noise` | 0.0 | uniform noise in ±state_noise added inside tanh every step | [0, 1] |
/// | `washout` | 100 | samples at the start of each sequence left out of training and scores | 0 ..= 100 000 |
/// | `seed` | 42 | seeds W_in, W, the bias and the noise stream | any u64 |
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
#[serde(default)]
pub struct ReservoirParams {
    /// Reservoir neurons N.
    pub units: usize,
    /// Leak rate λ of eq. (1).
    pub leak_rate: f64,
    /// Target spectral radius of W.
    pub spectral_radius: f64,
    /// Scale of the input weights.
    pub input_scaling: f64,
    /// Input density (see [`SparsityConvention`]).
    pub input_connectivity: f64,
    /// Recurrent density (see [`SparsityConvention`]).
    pub recurrent_connectivity: f64,
    /// How the densities are read.
    pub sparsity_convention: SparsityConvention,
    /// Half-width of the fixed per-neuron bias.
    pub bias_range: f64,
    /// Half-width of the per-step state noise (0 = none).
    pub state_noise: f64,
    /// Samples dropped at the start of each sequence.
    pub washout: usize,
    /// Seed of every random draw of the reservoir.
    pub seed: u64,
}

impl Default for ReservoirParams {
    fn default() -> Self {
        Self {
            units: 100,
            leak_rate: 0.3,
            spectral_radius: 0.95,
            input_scaling: 1.0,
            input_connectivity: 0.2,
            recurrent_connectivity: 0.5,
            sparsity_convention: SparsityConvention::Connectivity,
            bias_range: 0.001,
            state_noise: 0.0,
            washout: 100,
            seed: 42,
        }
    }
}

/// Maximum reservoir size accepted by [`ReservoirParams::check`].
pub const MAX_UNITS: usize = crate::limits::UNITS;

/// The smallest leak rate: below it 1 − λ rounds to 1 in the reservoir's f32, and the
/// state would never move.
pub const MIN_LEAK_RATE: f64 = 1e-6;

fn in_range(name: &'static str, v: f64, lo: f64, hi: f64, lo_open: bool) -> Result<()> {
    let ok = v.is_finite() && (if lo_open { v > lo } else { v >= lo }) && v <= hi;
    if ok {
        Ok(())
    } else {
        let l = if lo_open { "(" } else { "[" };
        Err(Error::param(
            name,
            crate::error::number(v),
            format!("must be a number in {l}{lo}, {hi}]"),
        ))
    }
}

impl ReservoirParams {
    /// Rejects values out of range, naming the value.
    pub fn check(&self) -> Result<()> {
        if self.units == 0 || self.units > MAX_UNITS {
            return Err(Error::param(
                "units",
                self.units,
                format!("must be between 1 and {MAX_UNITS}"),
            ));
        }
        in_range("leak_rate", self.leak_rate, MIN_LEAK_RATE, 1.0, false)?;
        in_range("spectral_radius", self.spectral_radius, 0.0, 10.0, true)?;
        in_range("input_scaling", self.input_scaling, 0.0, 100.0, true)?;
        in_range(
            "input_connectivity",
            self.input_connectivity,
            0.0,
            1.0,
            false,
        )?;
        in_range(
            "recurrent_connectivity",
            self.recurrent_connectivity,
            0.0,
            1.0,
            false,
        )?;
        in_range("bias_range", self.bias_range, 0.0, 10.0, false)?;
        in_range("state_noise", self.state_noise, 0.0, 1.0, false)?;
        if self.washout > 100_000 {
            return Err(Error::param(
                "washout",
                self.washout,
                "must be at most 100000",
            ));
        }
        if self.recurrent_density() == 0.0 {
            return Err(Error::param(
                "recurrent_connectivity",
                self.recurrent_connectivity,
                "leaves the reservoir without recurrent weights",
            ));
        }
        if self.input_density() == 0.0 {
            return Err(Error::param(
                "input_connectivity",
                self.input_connectivity,
                "leaves the reservoir without input weights",
            ));
        }
        Ok(())
    }

    /// Probability that an input weight exists, after applying the convention.
    pub fn input_density(&self) -> f64 {
        self.density(self.input_connectivity)
    }

    /// Probability that a recurrent weight exists, after applying the convention.
    pub fn recurrent_density(&self) -> f64 {
        self.density(self.recurrent_connectivity)
    }

    fn density(&self, v: f64) -> f64 {
        match self.sparsity_convention {
            SparsityConvention::Connectivity => v,
            SparsityConvention::Sparsity => 1.0 - v,
        }
    }
}

/// Which learning rule trains a readout (the name of a [`Rule`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ReadoutKind {
    /// Recursive least squares, one pass over the data (the paper's choice).
    #[default]
    Rls,
    /// Ridge regression from accumulated XᵀX and XᵀY.
    Ridge,
}

/// RLS's initial P = δ·I when none is given (the authors' `autocorr`).
pub const DEFAULT_DELTA: f64 = 1e3;
/// RLS's forgetting factor λ when none is given (1: no forgetting).
pub const DEFAULT_FORGETTING: f64 = 1.0;
/// Ridge β when none is given.
pub const DEFAULT_BETA: f64 = 1e-6;

/// A readout's learning rule with the parameters only it has.
///
/// | Rule | Name | Default | Meaning | Range |
/// |---|---|---|---|---|
/// | `rls` | `forgetting` | 1.0 | forgetting factor λ (Table 1's "learning rate"; 1 = none) | [0.9, 1] |
/// | `rls` | `delta` | 1000 | initial P = δ·I (authors' `autocorr`) | (0, 1e12] |
/// | `ridge` | `ridge` | 1e-6 | β on the weights (never on the bias) | [0, 1e6] |
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rule {
    /// Recursive least squares (the paper's).
    Rls {
        /// Forgetting factor λ.
        forgetting: f64,
        /// Initial inverse-correlation scale δ.
        delta: f64,
    },
    /// Ridge regression.
    Ridge {
        /// Regularisation β.
        beta: f64,
    },
}

impl Rule {
    /// The rule of `kind` with its default parameters.
    pub fn of(kind: ReadoutKind) -> Self {
        match kind {
            ReadoutKind::Rls => Rule::Rls {
                forgetting: DEFAULT_FORGETTING,
                delta: DEFAULT_DELTA,
            },
            ReadoutKind::Ridge => Rule::Ridge { beta: DEFAULT_BETA },
        }
    }
    /// Its name.
    pub fn kind(&self) -> ReadoutKind {
        match self {
            Rule::Rls { .. } => ReadoutKind::Rls,
            Rule::Ridge { .. } => ReadoutKind::Ridge,
        }
    }
    /// Rejects values out of range, naming the value.
    pub fn check(&self) -> Result<()> {
        match *self {
            Rule::Rls { forgetting, delta } => {
                in_range("forgetting", forgetting, 0.9, 1.0, false)?;
                in_range("delta", delta, 0.0, 1e12, true)
            }
            Rule::Ridge { beta } => in_range("ridge", beta, 0.0, 1e6, false),
        }
    }
}

/// Hyperparameters of a linear readout.
///
/// | Name | Default | Meaning | Range |
/// |---|---|---|---|
/// | `rule` | RLS, λ = 1, δ = 1000 | learning rule and its own parameters ([`Rule`]) | — |
/// | `bias` | true | learn an output bias | — |
/// | `direct_inputs` | false | feed the inputs straight to the readout beside the states | — |
///
/// In JSON (model files, the page) the rule is flattened with its name under `kind`:
/// `{"kind": "rls", "forgetting": 1, "delta": 1000, "bias": true, "direct_inputs": false}`
/// or `{"kind": "ridge", "ridge": 1e-6, …}`. A parameter of the other rule is an error (it
/// would be silently ignored); missing ones take their defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
#[serde(try_from = "ReadoutWire", into = "ReadoutWire")]
#[ts(as = "ReadoutJson")]
pub struct ReadoutParams {
    /// Learning rule and its parameters.
    pub rule: Rule,
    /// Learn a bias term.
    pub bias: bool,
    /// Also use the raw inputs as readout features.
    pub direct_inputs: bool,
}

impl Default for ReadoutParams {
    fn default() -> Self {
        Self::of(ReadoutKind::Rls)
    }
}

impl ReadoutParams {
    /// The defaults with the rule of `kind` at its default parameters.
    pub fn of(kind: ReadoutKind) -> Self {
        Self {
            rule: Rule::of(kind),
            bias: true,
            direct_inputs: false,
        }
    }
    /// The defaults with ridge regression of β = `beta`.
    pub fn ridge(beta: f64) -> Self {
        Self {
            rule: Rule::Ridge { beta },
            ..Self::default()
        }
    }
    /// The learning rule's name.
    pub fn kind(&self) -> ReadoutKind {
        self.rule.kind()
    }
    /// Rejects values out of range, naming the value.
    pub fn check(&self) -> Result<()> {
        self.rule.check()
    }
}

/// [`ReadoutParams`] as JSON writes it: the rule's name and its parameters beside the
/// common fields, each rule's own fields optional.
#[derive(Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct ReadoutWire {
    kind: ReadoutKind,
    #[serde(skip_serializing_if = "Option::is_none")]
    ridge: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    forgetting: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    delta: Option<f64>,
    bias: bool,
    direct_inputs: bool,
}

/// [`ReadoutParams`]' JSON as TypeScript reads it (the generated `www/src/core.ts`): one
/// shape per rule, each with only its own parameters. Never built: the wire form above is
/// what serde writes, and the shapes test holds the two to each other.
#[derive(TS)]
#[ts(rename = "ReadoutParams", untagged)]
#[allow(dead_code)]
pub enum ReadoutJson {
    /// An RLS readout.
    Rls(RlsReadout),
    /// A ridge readout.
    Ridge(RidgeReadout),
}

/// An RLS readout's JSON: forgetting factor λ, initial P = δI.
#[derive(TS)]
#[allow(dead_code)]
pub struct RlsReadout {
    #[ts(type = "'rls'")]
    kind: (),
    /// Forgetting factor λ.
    forgetting: f64,
    /// Initial inverse-correlation scale δ.
    delta: f64,
    /// Learn a bias term.
    bias: bool,
    /// Also use the raw inputs as readout features.
    direct_inputs: bool,
}

/// A ridge readout's JSON: β on the weights.
#[derive(TS)]
#[allow(dead_code)]
pub struct RidgeReadout {
    #[ts(type = "'ridge'")]
    kind: (),
    /// Regularisation β.
    ridge: f64,
    /// Learn a bias term.
    bias: bool,
    /// Also use the raw inputs as readout features.
    direct_inputs: bool,
}

/// A missing field of the wire form: the rule's own parameters absent (each takes its
/// rule's default), the common fields at [`ReadoutParams::default`]'s.
impl Default for ReadoutWire {
    fn default() -> Self {
        let d = ReadoutParams::default();
        Self {
            kind: d.kind(),
            ridge: None,
            forgetting: None,
            delta: None,
            bias: d.bias,
            direct_inputs: d.direct_inputs,
        }
    }
}

impl From<ReadoutParams> for ReadoutWire {
    fn from(p: ReadoutParams) -> Self {
        let (ridge, forgetting, delta) = match p.rule {
            Rule::Rls { forgetting, delta } => (None, Some(forgetting), Some(delta)),
            Rule::Ridge { beta } => (Some(beta), None, None),
        };
        Self {
            kind: p.rule.kind(),
            ridge,
            forgetting,
            delta,
            bias: p.bias,
            direct_inputs: p.direct_inputs,
        }
    }
}

impl TryFrom<ReadoutWire> for ReadoutParams {
    type Error = String;
    fn try_from(w: ReadoutWire) -> std::result::Result<Self, String> {
        let kind = match w.kind {
            ReadoutKind::Rls => "rls",
            ReadoutKind::Ridge => "ridge",
        };
        let foreign = |name: &str, of: &str| {
            format!("\"{name}\" is a parameter of the {of} readout, not of a \"{kind}\" one")
        };
        let rule = match w.kind {
            ReadoutKind::Rls => {
                if w.ridge.is_some() {
                    return Err(foreign("ridge", "ridge"));
                }
                Rule::Rls {
                    forgetting: w.forgetting.unwrap_or(DEFAULT_FORGETTING),
                    delta: w.delta.unwrap_or(DEFAULT_DELTA),
                }
            }
            ReadoutKind::Ridge => {
                if let Some(name) = [("forgetting", w.forgetting), ("delta", w.delta)]
                    .iter()
                    .find_map(|(n, v)| v.map(|_| n))
                {
                    return Err(foreign(name, "RLS"));
                }
                Rule::Ridge {
                    beta: w.ridge.unwrap_or(DEFAULT_BETA),
                }
            }
        };
        Ok(Self {
            rule,
            bias: w.bias,
            direct_inputs: w.direct_inputs,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_table_1_and_valid() {
        let p = ReservoirParams::default();
        assert_eq!(p.units, 100);
        assert_eq!(p.leak_rate, 0.3);
        assert_eq!(p.spectral_radius, 0.95);
        assert_eq!(p.washout, 100);
        assert_eq!(p.bias_range, 0.001);
        assert!((p.input_density() - 0.2).abs() < 1e-15);
        assert!((p.recurrent_density() - 0.5).abs() < 1e-15);
        p.check().unwrap();
        ReadoutParams::default().check().unwrap();
    }

    #[test]
    fn sparsity_convention_flips_density() {
        let p = ReservoirParams {
            sparsity_convention: SparsityConvention::Sparsity,
            ..Default::default()
        };
        assert!((p.input_density() - 0.8).abs() < 1e-15);
        assert!((p.recurrent_density() - 0.5).abs() < 1e-15);
    }

    #[test]
    fn check_names_the_bad_value() {
        let p = ReservoirParams {
            leak_rate: 1.5,
            ..Default::default()
        };
        let msg = p.check().unwrap_err().to_string();
        assert!(msg.contains("leak_rate") && msg.contains("1.5"), "{msg}");
        let p = ReservoirParams {
            units: 0,
            ..Default::default()
        };
        assert!(p.check().unwrap_err().to_string().contains("units = 0"));
        let p = ReservoirParams {
            spectral_radius: f64::NAN,
            ..Default::default()
        };
        assert!(
            p.check()
                .unwrap_err()
                .to_string()
                .contains("spectral_radius")
        );
        let r = ReadoutParams {
            rule: Rule::Rls {
                forgetting: 0.5,
                delta: DEFAULT_DELTA,
            },
            ..Default::default()
        };
        assert!(
            r.check()
                .unwrap_err()
                .to_string()
                .contains("forgetting = 0.5")
        );
    }

    #[test]
    fn readout_json_has_the_rule_flattened_and_refuses_foreign_fields() {
        let rls = serde_json::to_value(ReadoutParams::default()).unwrap();
        assert_eq!(
            rls,
            serde_json::json!({"kind": "rls", "forgetting": 1.0, "delta": 1000.0,
                "bias": true, "direct_inputs": false})
        );
        let ridge = ReadoutParams::ridge(0.5);
        let v = serde_json::to_value(&ridge).unwrap();
        assert_eq!(
            v,
            serde_json::json!({"kind": "ridge", "ridge": 0.5,
            "bias": true, "direct_inputs": false})
        );
        assert_eq!(serde_json::from_value::<ReadoutParams>(v).unwrap(), ridge);
        // Missing fields take their defaults.
        let p: ReadoutParams = serde_json::from_str(r#"{"kind": "ridge"}"#).unwrap();
        assert_eq!(p, ReadoutParams::of(ReadoutKind::Ridge));
        let p: ReadoutParams = serde_json::from_str("{}").unwrap();
        assert_eq!(p, ReadoutParams::default());
        for (json, want) in [
            (
                r#"{"kind": "ridge", "delta": 5}"#,
                r#""delta" is a parameter of the RLS readout, not of a "ridge" one"#,
            ),
            (
                r#"{"kind": "rls", "ridge": 1}"#,
                r#""ridge" is a parameter of the ridge"#,
            ),
            (r#"{"kind": "rls", "beta": 1}"#, "unknown field `beta`"),
        ] {
            let e = serde_json::from_str::<ReadoutParams>(json)
                .unwrap_err()
                .to_string();
            assert!(e.contains(want), "{json}: {e}");
        }
    }
}

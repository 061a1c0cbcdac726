//! A trained model as C99 for a robot's controller: `echoleg_model.h` / `echoleg_model.c`
//! (no malloc, no libm, every weight a `static const float`) and `echoleg_demo.c`, which
//! runs the model over a CSV on stdin as `echoleg predict` does.
//!
//! One call of `echoleg_step` per sample does what [`super::predict`] does: normalise the
//! inputs, advance the reservoir (its sparse rows of [W | W_in], the core's own rational
//! tanh, so that the states match the core's to rounding), both readouts, the targets back
//! to original units, and the terrain output's causal Butterworth low-pass. The reservoir
//! and the weights are single precision as in the core; the readouts' sums, the
//! normalisation and the filter are double, as in the core (docs/deploy.md measures the
//! agreement, and the float alternatives).

use std::fmt::Write as _;

use serde::Serialize;
use ts_rs::TS;

use crate::data::contact::ContactThreshold;
use crate::data::filter::Sos;
use crate::error::{Error, Result};
use crate::esn::LinearMap;
use crate::esn::reservoir::Weights;
use crate::sensor::pipeline::SoftSensor;

/// The three files and what the model costs on the robot.
#[derive(Debug, Clone, PartialEq)]
pub struct CExport {
    /// `echoleg_model.h`.
    pub header: String,
    /// `echoleg_model.c`.
    pub source: String,
    /// `echoleg_demo.c`.
    pub demo: String,
    /// What it costs.
    pub cost: CCost,
}

/// One file of an export.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct CFile {
    /// Its name.
    pub name: &'static str,
    /// Its text.
    pub text: String,
}

/// The export as the page downloads it: the files and what the model costs.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct CDownload {
    /// `echoleg_model.h`, `echoleg_model.c`, `echoleg_demo.c`.
    pub files: Vec<CFile>,
    /// [`CCost::summary`].
    pub summary: String,
}

impl CExport {
    /// The three files by name (the names are the C code's: the demo includes the header).
    pub fn files(&self) -> Vec<CFile> {
        [
            ("echoleg_model.h", &self.header),
            ("echoleg_model.c", &self.source),
            ("echoleg_demo.c", &self.demo),
        ]
        .into_iter()
        .map(|(name, text)| CFile {
            name,
            text: text.clone(),
        })
        .collect()
    }

    /// The files and the cost, for a download.
    pub fn download(&self) -> CDownload {
        CDownload {
            files: self.files(),
            summary: self.cost.summary(),
        }
    }
}

/// The exported model's memory and arithmetic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CCost {
    /// Bytes of constant tables (weights, indices, scalings, filter): flash on a
    /// microcontroller.
    pub table_bytes: usize,
    /// Bytes of `echoleg_state`: RAM that lives between samples.
    pub state_bytes: usize,
    /// Bytes `echoleg_step` keeps on the stack.
    pub stack_bytes: usize,
    /// Multiply-adds per sample (reservoir, readouts, filter).
    pub macs_per_step: usize,
    /// Stored weights of [W | W_in].
    pub reservoir_weights: usize,
}

impl CCost {
    /// One line for a person: the memory and the cost of a sample.
    pub fn summary(&self) -> String {
        format!(
            "{} B of tables (flash), {} B of state (RAM), {} B of stack; {} multiply-adds per sample ({} reservoir weights)",
            self.table_bytes,
            self.state_bytes,
            self.stack_bytes,
            self.macs_per_step,
            self.reservoir_weights
        )
    }
}

/// An f32 as a C literal that reads back to the same bits (Rust prints the shortest
/// digits that round-trip; C's strtof rounds them to the nearest float, the same one).
fn float(v: f32) -> String {
    if v == 0.0 {
        return "0.0f".into();
    }
    format!("{v:e}f")
}

/// An f64 as a C literal that reads back to the same bits.
fn double(v: f64) -> String {
    if v == 0.0 {
        return "0.0".into();
    }
    format!("{v:e}")
}

/// A C string literal that means exactly `s`'s UTF-8 bytes under every C standard and
/// mode (C89 to C23, trigraphs on or off, `gnu*`) and in C++: only letters, digits, space
/// and punctuation other than `"`, `\` and `?` stand for themselves; `?` is `\?`, so that
/// no `??x` trigraph can form; every other byte (controls, DEL, each byte of a non-ASCII
/// character, bidi controls included) is a three-digit octal escape, which no following
/// character can extend. The file stays plain ASCII. A NUL is refused by [`c_name`].
fn string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for b in s.bytes() {
        match b {
            b'"' => out.push_str("\\\""),
            b'\\' => out.push_str("\\\\"),
            b'?' => out.push_str("\\?"),
            b' '..=b'~' => out.push(char::from(b)),
            b => {
                let _ = write!(out, "\\{b:03o}");
            }
        }
    }
    out.push('"');
    out
}

/// [`string`] of a column name of the model, refused when the name holds a NUL: a C
/// string ends there, so the controller would see another name. `what` says where the
/// name is ("input 3").
fn c_name(file: &str, what: &str, name: &str) -> Result<String> {
    if name.contains('\0') {
        return Err(Error::Model {
            file: file.to_string(),
            message: format!(
                "{what} is named {name:?}, which holds a NUL character: a C string ends there, so the exported controller would read another name (rename the column)"
            ),
        });
    }
    Ok(string(name))
}

/// C literals as the body of an array initialiser, eight to a line; `{0}` when there are
/// none (C has no empty initialiser, and a zero-length table still needs one element).
fn list(items: impl IntoIterator<Item = String>) -> String {
    let mut s = String::new();
    let mut any = false;
    for (i, v) in items.into_iter().enumerate() {
        s.push_str(if i % 8 == 0 { "\n    " } else { " " });
        s.push_str(&v);
        s.push(',');
        any = true;
    }
    if !any {
        s.push_str("\n    0,");
    }
    s.push('\n');
    s
}

/// Writes `static const <declaration> = { <items> };` and a blank line after it when `gap`.
fn table(c: &mut String, declaration: &str, items: impl IntoIterator<Item = String>, gap: bool) {
    let _ = writeln!(
        c,
        "static const {declaration} = {{{}}};{}",
        list(items),
        if gap { "\n" } else { "" }
    );
}

/// The rows of [W | W_in] over z = [x; u] as CSR, the weights in f32 as the core computes
/// with them: (row starts, columns, values).
fn rows(sensor: &SoftSensor) -> (Vec<usize>, Vec<usize>, Vec<f32>) {
    let r = &sensor.reservoir;
    let (n, m) = (r.units(), r.inputs());
    let (mut indptr, mut cols, mut vals) = (vec![0], Vec::new(), Vec::new());
    let w_in = r.w_in();
    for i in 0..n {
        let mut push = |c: usize, v: f64| {
            let v = v as f32;
            if v != 0.0 {
                cols.push(c);
                vals.push(v);
            }
        };
        match r.weights() {
            Weights::Dense(w) => (0..n).for_each(|j| push(j, w[i * n + j])),
            Weights::Csr {
                indptr: p,
                indices,
                values,
            } => (p[i] as usize..p[i + 1] as usize)
                .for_each(|k| push(indices[k] as usize, values[k])),
        }
        (0..m).for_each(|j| push(n + j, w_in[i * m + j]));
        indptr.push(cols.len());
    }
    (indptr, cols, vals)
}

/// Refuses a model with a number that C cannot be given as a literal: NaN, an infinity,
/// or a value past f32's range in a table written as float. Loaded model files are
/// finite already; this holds for any [`SoftSensor`].
fn finite_numbers(sensor: &SoftSensor, model: &str, float_only: bool) -> Result<()> {
    let r = &sensor.reservoir;
    let weights = match r.weights() {
        Weights::Dense(w) => w.as_slice(),
        Weights::Csr { values, .. } => values.as_slice(),
    };
    // (what, values, written as float): a float table must also fit f32's range.
    let leak = [r.params().leak_rate];
    let mut tables: Vec<(&str, &[f64], bool)> = vec![
        ("reservoir weight", weights, true),
        ("input weight", r.w_in(), true),
        ("bias", r.bias(), true),
        ("leak rate", &leak, true),
        ("readout weight", &sensor.readout.weights, true),
        ("readout bias", &sensor.readout.bias, true),
        ("input offset", &sensor.input_norm.offset, false),
        ("input scale", &sensor.input_norm.scale, false),
        ("target offset", &sensor.target_norm.offset, false),
        ("target scale", &sensor.target_norm.scale, false),
    ];
    if let Some(t) = &sensor.terrain {
        tables.push(("terrain weight", &t.weights, true));
        tables.push(("terrain bias", &t.bias, true));
    }
    for (what, values, float) in tables {
        let float = float || float_only;
        let bad = |v: &f64| !v.is_finite() || (float && !(*v as f32).is_finite());
        if let Some((i, &v)) = values.iter().enumerate().find(|(_, v)| bad(v)) {
            return Err(Error::Model {
                file: model.to_string(),
                message: format!(
                    "{what} {} is {}, which C cannot hold as a literal: the model is not finite",
                    i + 1,
                    crate::error::number(v)
                ),
            });
        }
    }
    Ok(())
}

/// Writes `map`'s weights as `static const float <name>_w[outputs][features]` and its
/// biases as `<name>_b[outputs]` (f32 tables for a controller's flash; the sums are double).
fn readout(s: &mut String, name: &str, map: &LinearMap) {
    let (m, f) = (map.outputs, map.features);
    let rows = map
        .weights
        .chunks_exact(f.max(1))
        .map(|row| format!("{{{}  }}", list(row.iter().map(|&v| float(v as f32)))));
    table(s, &format!("float {name}_w[{m}][{f}]"), rows, false);
    let bias = map.bias.iter().map(|&v| float(v as f32));
    table(s, &format!("float {name}_b[{m}]"), bias, true);
}

/// The core's tanh ([`crate::esn::kernel::tanh`]) in C, constant for constant.
const TANH: &str = r#"/* The core's tanh: Eigen's rational approximation, +, x and / only, so that the
   states match echoleg's to rounding. */
static float echoleg_tanh(float x) {
  const float clamp = 7.905311f;
  float x2, p, q;
  if (x > clamp) x = clamp;
  if (x < -clamp) x = -clamp;
  x2 = x * x;
  p = x2 * -2.7607685e-16f + 2.000188e-13f;
  p = x2 * p + -8.604672e-11f;
  p = x2 * p + 5.122297e-8f;
  p = x2 * p + 1.4857224e-5f;
  p = x2 * p + 6.3726193e-4f;
  p = x2 * p + 4.8935246e-3f;
  p = p * x;
  q = x2 * 1.1982584e-6f + 1.1853471e-4f;
  q = x2 * q + 2.2684347e-3f;
  q = x2 * q + 4.893525e-3f;
  return p / q;
}
"#;

/// The model as C99 for a controller sampling at `sample_rate` Hz (the terrain filter's
/// rate). `model` names the model (its file) in errors and in the string
/// `echoleg_model_name`.
///
/// Whatever the model holds is data in the C it gives: column names and `model` reach
/// only string literals, never a comment, an identifier or a preprocessor
/// line; a name with a NUL and a weight that is not a finite number are refused, naming
/// them.
pub fn export(sensor: &SoftSensor, model: &str, sample_rate: f64) -> Result<CExport> {
    export_with(sensor, model, &COptions::at(sample_rate))
}

/// How the exported code is called and what it computes in.
///
/// | Name | Default | Meaning | Range |
/// |---|---|---|---|
/// | `sample_rate` | the model's (20 Hz) | the rate `echoleg_step` runs at: the model's, and the terrain filter's design rate | (0, 10 000] Hz |
/// | `loop_rate` | `sample_rate` | the controller's rate `echoleg_loop_step` is called at: each input is averaged over `loop_rate / sample_rate` calls (a block mean, the anti-alias low-pass whose zeros fall on every alias of 0 Hz, and how the simulator's 20 Hz samples are made of its 500 Hz steps), then one model step runs and its outputs are held until the next | a whole multiple of `sample_rate`, ≤ 10 000 Hz |
/// | `float_only` | false | every table, sum and filter in `float` instead of `double`, for a controller whose FPU has no double (a Cortex-M4F): no `double` in the model's code | |
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct COptions {
    /// Hz of `echoleg_step`.
    pub sample_rate: f64,
    /// Hz of `echoleg_loop_step` (`None`: the sample rate).
    pub loop_rate: Option<f64>,
    /// `float` instead of `double`.
    pub float_only: bool,
}

impl COptions {
    /// `echoleg_step` at `sample_rate`, called at that rate, in double.
    pub fn at(sample_rate: f64) -> Self {
        Self {
            sample_rate,
            loop_rate: None,
            float_only: false,
        }
    }

    /// Checks both rates and gives the decimation: loop calls per model step.
    pub fn check(&self) -> Result<usize> {
        // Bounded to 10 kHz, so their mHz fit an i64 and a C long.
        crate::limits::check_rate("sample_rate", self.sample_rate)?;
        let Some(loop_rate) = self.loop_rate else {
            return Ok(1);
        };
        crate::limits::check_rate("loop_rate", loop_rate)?;
        let k = loop_rate / self.sample_rate;
        let whole = k.round();
        if whole < 1.0 || (k - whole).abs() > 1e-9 * k {
            return Err(Error::param(
                "loop_rate",
                loop_rate,
                format!(
                    "must be a whole multiple of the model's {} Hz (the loop averages a whole number of its calls into one model step)",
                    self.sample_rate
                ),
            ));
        }
        Ok(whole as usize)
    }
}

/// [`export`] with a controller loop rate and a float-only build ([`COptions`]).
pub fn export_with(sensor: &SoftSensor, model: &str, options: &COptions) -> Result<CExport> {
    let decimation = options.check()?;
    let sample_rate = options.sample_rate;
    let loop_rate = options.loop_rate.unwrap_or(sample_rate);
    let float_only = options.float_only;
    // A number of the model's code in its type: double, or float (rounded to f32).
    let real = |v: f64| {
        if float_only {
            float(v as f32)
        } else {
            double(v)
        }
    };
    let r = &sensor.reservoir;
    let (n, ni) = (r.units(), r.inputs());
    let nt = sensor.target_names.len();
    let direct = sensor.config.readout.direct_inputs;
    let features = n + if direct { ni } else { 0 };
    if sensor.readout.features != features || sensor.readout.outputs != nt {
        return Err(Error::Shape(format!(
            "readout of {} × {} for {nt} targets of {features} features",
            sensor.readout.outputs, sensor.readout.features
        )));
    }
    if r.params().state_noise > 0.0 {
        return Err(Error::param(
            "state_noise",
            r.params().state_noise,
            "the exported step is deterministic; train with state_noise = 0 to export",
        ));
    }
    let sos = match &sensor.terrain {
        Some(_) => Some(crate::data::filter::terrain_filter(sample_rate)?),
        None => None,
    };
    let sections = sos.as_ref().map_or(0, |s| s.sections.len());
    let input_sos = match &sensor.config.input_filter {
        Some(f) => Some(f.sos()?),
        None => None,
    };
    let in_sections = input_sos.as_ref().map_or(0, |s| s.sections.len());
    let names = super::output_names(sensor);
    let nout = names.len();
    let input_names = (sensor.input_names.iter().enumerate())
        .map(|(i, n)| c_name(model, &format!("input {}", i + 1), n))
        .collect::<Result<Vec<_>>>()?;
    let output_names = (names.iter().enumerate())
        .map(|(i, n)| c_name(model, &format!("output {}", i + 1), n))
        .collect::<Result<Vec<_>>>()?;
    finite_numbers(sensor, model, float_only)?;
    let (indptr, cols, vals) = rows(sensor);
    let nnz = vals.len();
    let index_type = if n + ni <= usize::from(u16::MAX) {
        ("unsigned short", 2)
    } else {
        ("unsigned int", 4)
    };
    // Nothing from the model file in a comment: its name is the string echoleg_model_name.
    let first = format!(
        "/* Generated by echoleg {}: {n} units, {ni} inputs, {nt} targets{}. Do not edit. */",
        env!("CARGO_PKG_VERSION"),
        if sos.is_some() { ", terrain" } else { "" }
    );

    let rate_mhz = (sample_rate * 1000.0).round() as i64;
    let mut h = String::new();
    let _ = writeln!(h, "{first}");
    let _ = write!(
        h,
        r#"#ifndef ECHOLEG_MODEL_H
#define ECHOLEG_MODEL_H

#ifdef __cplusplus
extern "C" {{
#endif

/* Inputs, in this order, in the units of the training log. */
#define ECHOLEG_N_IN {ni}
/* Outputs: each target in its training units{terrain_note}. */
#define ECHOLEG_N_OUT {nout}
#define ECHOLEG_N_TARGETS {nt}
#define ECHOLEG_UNITS {n}
#define ECHOLEG_HAS_TERRAIN {has_terrain}
/* After the terrain outputs: each target with a contact trigger's stance (1) or swing (0),
   ECHOLEG_N_CONTACT of them, then the sample's flags (a sum of the bits below) as a
   number; both also in echoleg_state (contact[], flags). */
#define ECHOLEG_N_CONTACT {ncontact}
/* The reservoir is still inside its washout of ECHOLEG_WARMUP_STEPS samples since
   echoleg_reset: its state still remembers the zero start. */
#define ECHOLEG_FLAG_WARMUP 1u
/* An input (after the low-pass) lies beyond the training range by more than 10 % of it. */
#define ECHOLEG_FLAG_OUT_OF_RANGE 2u
#define ECHOLEG_WARMUP_STEPS {washout}ul
/* The rate echoleg_step must be called at (the terrain filter's design rate): in mHz,
   rounded, an integer for #if; in Hz, exact (an integer where the rate is one). */
#define ECHOLEG_SAMPLE_RATE_MHZ {rate_mhz}
#define ECHOLEG_SAMPLE_RATE_HZ {rate}

/* The type of the normalisation, the readout's sums and the filters: double, as the core
   computes them, or float in a float-only export (no double anywhere in the model). */
typedef {real_type} echoleg_real;

/* The controller's loop: echoleg_loop_step is called at ECHOLEG_LOOP_RATE_HZ with each new
   sample; it averages each input over ECHOLEG_DECIMATION calls (a block mean: the
   anti-alias low-pass, as the simulator's 20 Hz samples are the means of its 500 Hz
   steps), runs echoleg_step once a block, and holds its outputs until the next. An
   estimate is out at the last call of its block: its block's centre lies
   (ECHOLEG_DECIMATION - 1) / 2 loop samples before, and it is held ECHOLEG_DECIMATION
   samples more. */
#define ECHOLEG_LOOP_RATE_HZ {loop_rate}
#define ECHOLEG_DECIMATION {decimation}

/* Everything that lives between samples. Set it with echoleg_reset before the first. */
/* The inputs' low-pass before normalisation (order {in_order}, {in_cutoff} Hz; 0: none). */
#define ECHOLEG_INPUT_FILTER_SECTIONS {in_sections}

typedef struct {{
  float x[ECHOLEG_UNITS];
  echoleg_real terrain_z[{zlen}][2];
{input_state}  int started;
  unsigned long steps;
  unsigned char contact[ECHOLEG_N_TARGETS];
  unsigned flags;
}} echoleg_state;

/* The column names, exactly as the training log spelled them (UTF-8). */
extern const char *const echoleg_input_names[ECHOLEG_N_IN];
extern const char *const echoleg_output_names[ECHOLEG_N_OUT];
/* The model file this was exported from, as echoleg was given it. */
extern const char echoleg_model_name[];

/* A zero reservoir state and a filter that starts at its first input. */
void echoleg_reset(echoleg_state *s);
/* One sample: in[] the raw inputs, out[] the outputs (see echoleg_output_names). */
void echoleg_step(echoleg_state *s, const float in[ECHOLEG_N_IN], float out[ECHOLEG_N_OUT]);

/* The loop's state: the model's, the block's sums so far, the held outputs. */
typedef struct {{
  echoleg_state model;
  echoleg_real sum[ECHOLEG_N_IN];
  unsigned phase;
  float out[ECHOLEG_N_OUT];
}} echoleg_loop_state;

/* As echoleg_reset; until the first block ends the outputs read 0, flagged warm-up. */
void echoleg_loop_reset(echoleg_loop_state *s);
/* One loop sample (see ECHOLEG_LOOP_RATE_HZ): in[] the raw inputs, out[] the held
   outputs. Returns 1 where this call ran the model, else 0. */
int echoleg_loop_step(echoleg_loop_state *s, const float in[ECHOLEG_N_IN], float out[ECHOLEG_N_OUT]);

#ifdef __cplusplus
}}
#endif

#endif
"#,
        terrain_note = if sos.is_some() {
            ", then the terrain output (0 downhill, 0.5 flat, 1 uphill) raw and low-passed"
        } else {
            ""
        },
        has_terrain = u8::from(sos.is_some()),
        real_type = if float_only { "float" } else { "double" },
        loop_rate = if loop_rate.fract() == 0.0 {
            format!("{loop_rate}")
        } else {
            double(loop_rate)
        },
        decimation = decimation,
        ncontact = sensor.contact.iter().flatten().count(),
        washout = sensor.config.reservoir.washout,
        rate_mhz = rate_mhz,
        rate = if sample_rate.fract() == 0.0 {
            format!("{sample_rate}")
        } else {
            double(sample_rate)
        },
        zlen = sections.max(1),
        input_state = if in_sections > 0 {
            format!("  echoleg_real input_z[ECHOLEG_N_IN][{in_sections}][2];\n")
        } else {
            String::new()
        },
        in_order = sensor.config.input_filter.map_or(0, |f| f.order),
        in_cutoff = sensor
            .config
            .input_filter
            .map_or("0".to_string(), |f| double(f.cutoff_hz)),
    );

    let mut c = String::new();
    let _ = writeln!(c, "{first}");
    let _ = writeln!(c, "#include \"echoleg_model.h\"\n");
    let _ = writeln!(
        c,
        "const char *const echoleg_input_names[ECHOLEG_N_IN] = {{{}}};",
        list(input_names)
    );
    let _ = writeln!(
        c,
        "const char *const echoleg_output_names[ECHOLEG_N_OUT] = {{{}}};",
        list(output_names)
    );
    let _ = writeln!(
        c,
        "const char echoleg_model_name[] = {};\n",
        c_name(model, "the model file", model)?
    );
    let _ = writeln!(
        c,
        "/* Normalisation fitted on the training rows: u = (in - offset) / scale. */"
    );
    let doubles = |v: &[f64]| v.iter().map(|&x| real(x)).collect::<Vec<_>>();
    table(
        &mut c,
        &format!("echoleg_real in_offset[{ni}]"),
        doubles(&sensor.input_norm.offset),
        false,
    );
    table(
        &mut c,
        &format!("echoleg_real in_scale[{ni}]"),
        doubles(&sensor.input_norm.scale),
        false,
    );
    table(
        &mut c,
        &format!("echoleg_real out_offset[{nt}]"),
        doubles(&sensor.target_norm.offset),
        false,
    );
    table(
        &mut c,
        &format!("echoleg_real out_scale[{nt}]"),
        doubles(&sensor.target_norm.scale),
        true,
    );
    // A model without a training range (a file before version 2) flags nothing out of it.
    let wide = f64::from(f32::MAX);
    let bounds =
        crate::sensor::shift::bounds(&sensor.input_norm).unwrap_or_else(|| vec![(-wide, wide); ni]);
    let _ = writeln!(
        c,
        "/* Each normalised input's training range widened by 10 % of it: beyond, a sample is flagged. */"
    );
    table(
        &mut c,
        &format!("echoleg_real in_lo[{ni}]"),
        bounds.iter().map(|b| real(b.0)),
        false,
    );
    table(
        &mut c,
        &format!("echoleg_real in_hi[{ni}]"),
        bounds.iter().map(|b| real(b.1)),
        true,
    );
    let _ = writeln!(
        c,
        "/* Each target's contact trigger (training units): stance above on, swing below off. */"
    );
    let trigger = |f: fn(&ContactThreshold) -> f64| -> Vec<String> {
        (0..nt)
            .map(|k| match sensor.contact.get(k).copied().flatten() {
                Some(t) => real(f(&t)),
                None => real(0.0),
            })
            .collect()
    };
    table(
        &mut c,
        &format!("unsigned char contact_has[{nt}]"),
        (0..nt).map(|k| u8::from(matches!(sensor.contact.get(k), Some(Some(_)))).to_string()),
        false,
    );
    table(
        &mut c,
        &format!("echoleg_real contact_on[{nt}]"),
        trigger(|t| t.on),
        false,
    );
    table(
        &mut c,
        &format!("echoleg_real contact_off[{nt}]"),
        trigger(|t| t.off),
        true,
    );
    // One pair of section tables per low-pass: `{name}_b`, `{name}_a`.
    let sos_tables = |c: &mut String, name: &str, what: &str, sos: &Sos| {
        let section = |v: &[f64]| format!("{{{}}}", doubles(v).join(", "));
        let n = sos.sections.len();
        let _ = writeln!(
            c,
            "/* {what}'s Butterworth low-pass, second-order sections (b0 b1 b2, a1 a2). */"
        );
        table(
            c,
            &format!("echoleg_real {name}_b[{n}][3]"),
            sos.sections.iter().map(|s| section(&s.b)),
            false,
        );
        table(
            c,
            &format!("echoleg_real {name}_a[{n}][2]"),
            sos.sections.iter().map(|s| section(&s.a)),
            true,
        );
    };
    if let Some(sos) = &input_sos {
        sos_tables(&mut c, "in_sos", "The inputs", sos);
    }
    let _ = writeln!(
        c,
        "/* The reservoir: rows of [W | W_in] over z = [x; u], compressed (CSR). */\n#define NNZ {}",
        nnz.max(1)
    );
    table(
        &mut c,
        &format!("unsigned int w_row[{}]", n + 1),
        indptr.iter().map(|v| v.to_string()),
        false,
    );
    table(
        &mut c,
        &format!("{} w_col[NNZ]", index_type.0),
        cols.iter().map(|v| v.to_string()),
        false,
    );
    table(
        &mut c,
        "float w_val[NNZ]",
        vals.iter().map(|&v| float(v)),
        false,
    );
    table(
        &mut c,
        &format!("float bias[{n}]"),
        r.bias().iter().map(|&v| float(v as f32)),
        false,
    );
    let leak = r.params().leak_rate as f32;
    let _ = writeln!(c, "static const float leak = {};\n", float(leak));
    readout(&mut c, "grf", &sensor.readout);
    if let Some(t) = &sensor.terrain {
        readout(&mut c, "terrain", t);
    }
    if let Some(sos) = &sos {
        sos_tables(&mut c, "sos", "The terrain output", sos);
    }
    c.push_str(TANH);
    let zlen = sections.max(1);
    let direct_feature = if direct {
        "f < ECHOLEG_UNITS ? (echoleg_real)s->x[f] : (echoleg_real)z[f]"
    } else {
        "(echoleg_real)s->x[f]"
    };
    // One cascade routine for both low-passes, written only when one is used (-Wall would
    // refuse an unused static function).
    let cascade = if input_sos.is_some() || sos.is_some() {
        r#"/* One sample v through n second-order sections (DF-II transposed) with state z,
   started at the steady state of v when start is set: each section has unit DC gain. */
static echoleg_real echoleg_sos(int n, const echoleg_real b[][3], const echoleg_real a[][2],
                                echoleg_real z[][2], echoleg_real v, int start) {
  int j;
  if (start)
    for (j = 0; j < n; j++) {
      z[j][1] = b[j][2] * v - a[j][1] * v;
      z[j][0] = v - b[j][0] * v;
    }
  for (j = 0; j < n; j++) {
    echoleg_real y = b[j][0] * v + z[j][0];
    z[j][0] = b[j][1] * v - a[j][0] * y + z[j][1];
    z[j][1] = b[j][2] * v - a[j][1] * y;
    v = y;
  }
  return v;
}
"#
    } else {
        ""
    };
    let input_filter = if input_sos.is_some() {
        format!(
            r#"{cascade}
/* Input i's low-pass, started at the steady state of its first sample. */
static echoleg_real echoleg_input(echoleg_state *s, int i, echoleg_real v) {{
  return echoleg_sos({in_sections}, in_sos_b, in_sos_a, s->input_z[i], v, !s->started);
}}
"#
        )
    } else {
        format!(
            "{cascade}/* No input filter: the inputs as they come. */\nstatic echoleg_real echoleg_input(echoleg_state *s, int i, echoleg_real v) {{\n  (void)s;\n  (void)i;\n  return v;\n}}\n"
        )
    };
    let input_reset = if in_sections > 0 {
        format!(
            "  for (i = 0; i < ECHOLEG_N_IN; i++) {{\n    int j;\n    for (j = 0; j < {in_sections}; j++) s->input_z[i][j][0] = s->input_z[i][j][1] = 0.0;\n  }}\n"
        )
    } else {
        String::new()
    };
    let _ = write!(
        c,
        r#"
void echoleg_reset(echoleg_state *s) {{
  int i;
  for (i = 0; i < ECHOLEG_UNITS; i++) s->x[i] = 0.0f;
  for (i = 0; i < {zlen}; i++) s->terrain_z[i][0] = s->terrain_z[i][1] = 0.0;
{input_reset}  for (i = 0; i < ECHOLEG_N_TARGETS; i++) s->contact[i] = 0;
  s->started = 0;
  s->steps = 0;
  s->flags = 0u;
}}

/* Row o of a readout over the features [x; u] (u only when the model reads its inputs
   directly), summed in echoleg_real (double as the core sums, unless float-only). */
#define FEATURES {features}
#define READOUT(w, b, o, acc) do {{ int f; acc = (echoleg_real)(b)[o]; \
  for (f = 0; f < FEATURES; f++) acc += (echoleg_real)(w)[o][f] * ({direct_feature}); }} while (0)

{input_filter}
void echoleg_step(echoleg_state *s, const float in[ECHOLEG_N_IN], float out[ECHOLEG_N_OUT]) {{
  float z[ECHOLEG_UNITS + ECHOLEG_N_IN];
  float pre[ECHOLEG_UNITS];
  const float keep = 1.0f - leak;
  echoleg_real acc;
  int i, k, outside = 0;
  for (i = 0; i < ECHOLEG_UNITS; i++) z[i] = s->x[i];
  for (i = 0; i < ECHOLEG_N_IN; i++) {{
    echoleg_real u = (echoleg_input(s, i, (echoleg_real)in[i]) - in_offset[i]) / in_scale[i];
    if (u < in_lo[i] || u > in_hi[i]) outside = 1;
    z[ECHOLEG_UNITS + i] = (float)u;
  }}
  for (i = 0; i < ECHOLEG_UNITS; i++) {{
    float sum = 0.0f;
    for (k = (int)w_row[i]; k < (int)w_row[i + 1]; k++) sum += w_val[k] * z[w_col[k]];
    pre[i] = sum;
  }}
  for (i = 0; i < ECHOLEG_UNITS; i++) s->x[i] = leak * echoleg_tanh(pre[i] + bias[i]) + keep * s->x[i];
  for (i = 0; i < ECHOLEG_N_TARGETS; i++) {{
    echoleg_real v;
    READOUT(grf_w, grf_b, i, acc);
    v = acc * out_scale[i] + out_offset[i];
    out[i] = (float)v;
    if (contact_has[i]) s->contact[i] = (unsigned char)(s->contact[i] ? v >= contact_off[i] : v > contact_on[i]);
  }}
  s->flags = (s->steps < ECHOLEG_WARMUP_STEPS ? ECHOLEG_FLAG_WARMUP : 0u) |
             (outside ? ECHOLEG_FLAG_OUT_OF_RANGE : 0u);
  if (s->steps + 1ul != 0ul) s->steps++;
"#
    );
    if sos.is_some() {
        let _ = write!(
            c,
            r#"#if ECHOLEG_HAS_TERRAIN
  {{
    READOUT(terrain_w, terrain_b, 0, acc);
    out[ECHOLEG_N_TARGETS] = (float)acc;
    /* Started at the steady state of the first output. */
    out[ECHOLEG_N_TARGETS + 1] =
        (float)echoleg_sos({sections}, sos_b, sos_a, s->terrain_z, acc, !s->started);
  }}
#endif
"#
        );
    }
    let after_terrain = if sos.is_some() {
        "ECHOLEG_N_TARGETS + 2"
    } else {
        "ECHOLEG_N_TARGETS"
    };
    let _ = write!(
        c,
        "  k = {after_terrain};\n  for (i = 0; i < ECHOLEG_N_TARGETS; i++)\n    if (contact_has[i]) out[k++] = (float)s->contact[i];\n  out[k] = (float)s->flags;\n"
    );
    c.push_str("  s->started = 1;\n}\n");
    let zero = real(0.0);
    let _ = write!(
        c,
        r#"
void echoleg_loop_reset(echoleg_loop_state *s) {{
  int i;
  echoleg_reset(&s->model);
  for (i = 0; i < ECHOLEG_N_IN; i++) s->sum[i] = {zero};
  for (i = 0; i < ECHOLEG_N_OUT; i++) s->out[i] = 0.0f;
  s->out[ECHOLEG_N_OUT - 1] = (float)ECHOLEG_FLAG_WARMUP;
  s->phase = 0u;
}}

int echoleg_loop_step(echoleg_loop_state *s, const float in[ECHOLEG_N_IN], float out[ECHOLEG_N_OUT]) {{
  int i, stepped = 0;
  for (i = 0; i < ECHOLEG_N_IN; i++) s->sum[i] += (echoleg_real)in[i];
  if (++s->phase == ECHOLEG_DECIMATION) {{
    float mean[ECHOLEG_N_IN];
    for (i = 0; i < ECHOLEG_N_IN; i++) {{
      mean[i] = (float)(s->sum[i] / (echoleg_real)ECHOLEG_DECIMATION);
      s->sum[i] = {zero};
    }}
    echoleg_step(&s->model, mean, s->out);
    s->phase = 0u;
    stepped = 1;
  }}
  for (i = 0; i < ECHOLEG_N_OUT; i++) out[i] = s->out[i];
  return stepped;
}}
"#
    );

    let real_bytes = if float_only { 4 } else { 8 };
    // The loop's block mean beside the step's own.
    let stack = 4 * (n + ni) + 4 * n + real_bytes * 3 + 4 * 2 + 4 * ni;
    let readout_bytes = |m: &LinearMap| 4 * m.outputs * (m.features + 1);
    let table_bytes = index_type.1 * nnz
        + 4 * nnz
        + 4 * (n + 1)
        + 4 * n
        + 4
        + real_bytes * 2 * (ni + nt)
        + real_bytes * 2 * ni
        + (1 + 2 * real_bytes) * nt
        + readout_bytes(&sensor.readout)
        + sensor.terrain.as_ref().map_or(0, readout_bytes)
        + real_bytes * 5 * sections
        + real_bytes * 5 * in_sections;
    let cost = CCost {
        table_bytes,
        state_bytes: {
            let model = 4 * n
                + 2 * real_bytes * sections.max(1)
                + 2 * real_bytes * ni * in_sections
                + 4
                + 8
                + nt
                + 4;
            model + real_bytes * ni + 4 + 4 * nout
        },
        stack_bytes: stack,
        macs_per_step: nnz
            + features * (nt + usize::from(sensor.terrain.is_some()))
            + 5 * sections
            + 5 * ni * in_sections,
        reservoir_weights: nnz,
    };
    Ok(CExport {
        header: h,
        source: c,
        demo: demo(),
        cost,
    })
}

/// The demo program with the core's names of run and time columns, so that it cuts a log
/// into runs as [`crate::data::table::Table::runs`] does.
fn demo() -> String {
    use crate::data::runs::RUN_COLUMNS;
    use crate::data::table::TIME_COLUMNS;
    let names = |v: &[&str]| list(v.iter().map(|s| string(s)).chain(["0".to_string()]));
    DEMO.replace(
        "/* RUN AND TIME COLUMNS */",
        &format!(
            "static const char *const run_columns[] = {{{}}};\nstatic const char *const time_columns[] = {{{}}};",
            names(RUN_COLUMNS),
            names(TIME_COLUMNS)
        ),
    )
}

/// The demo program: a CSV with a header on stdin, the model's inputs taken by name, the
/// outputs as CSV on stdout (`t,<output 1>,…`, as `echoleg predict` writes them), the
/// model restarted where a new run starts.
const DEMO: &str = r#"/* echoleg_demo: runs the exported model over a CSV log on stdin, one row per sample
   at ECHOLEG_LOOP_RATE_HZ (the model's rate, or the controller loop's the model was
   exported for: echoleg_loop_step each row), and writes t,<outputs> as CSV on stdout, a
   line at a time, as `echoleg predict` does. The log is read as the core reads it: fields may be quoted
   (commas, doubled quotes and line breaks inside), comment lines (#), blank lines and a
   units row under the header are skipped, and errors name the row as a line of the input.
   A log of several runs (a run column, or a time column that jumps back by more than half
   the run so far) restarts the model at each: zero state, terrain filter started again,
   t from 0. `echoleg_demo --names` lists the model's inputs and outputs as CSV.
   Build: cc -std=c99 -O2 echoleg_*.c -o echoleg_demo -lm */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "echoleg_model.h"

#define MAX_LINE (1 << 20)
#define MAX_COLS 8192

static char line[MAX_LINE];
static char *cell[MAX_COLS];
static char last_run[256];
static long lines_read = 0;

/* RUN AND TIME COLUMNS */

/* The first header column named (in any case) as one of names, or -1. */
static int find(int width, const char *const *names) {
  int j, k;
  for (j = 0; j < width; j++)
    for (k = 0; names[k]; k++) {
      const char *a = cell[j], *b = names[k];
      while (*a && *b && (*a | 32) == (*b | 32)) a++, b++;
      if (!*a && !*b) return j;
    }
  return -1;
}

/* Whether two run cells differ: as numbers when both are, else as text. */
static int differ(const char *a, const char *b) {
  char *ea, *eb;
  double x = strtod(a, &ea), y = strtod(b, &eb);
  if (ea != a && !*ea && eb != b && !*eb) return x != y;
  return strncmp(a, b, sizeof last_run - 1) != 0;
}

/* Reads one record into line: a line, or several where a quoted field holds line breaks.
   1 when it read one, 0 at the end of the input, -1 when it is longer than MAX_LINE. */
static int read_record(void) {
  /* at_start: only spaces since the last comma; a quote opens a field only there, or
     right after a closing quote (a doubled quote inside a quoted field). */
  int c, quoted = 0, at_start = 1, closed = 0;
  size_t n = 0;
  while ((c = getchar()) != EOF) {
    if (n + 1 >= sizeof line) return -1;
    line[n++] = (char)c;
    if (quoted) {
      if (c == '"') quoted = 0, closed = 1;
    } else {
      if (c == '"' && (at_start || closed)) quoted = 1;
      closed = 0;
      at_start = c == ',' || (at_start && c == ' ');
    }
    if (c == '\n') {
      lines_read++;
      if (!quoted) break;
    }
  }
  if (n > 0 && line[n - 1] != '\n') lines_read++;
  line[n] = '\0';
  return n > 0;
}

/* Whether c is ASCII white space, which the core trims from both ends of a cell. */
static int blank(char c) { return c == ' ' || (c >= '\t' && c <= '\r'); }

/* Splits the record in line into cells, in place. A field in double quotes may hold
   commas, line breaks and doubled quotes; white space at both ends of a cell (and so the
   line break that ends the record) is dropped, as the core drops it. -1 past MAX_COLS. */
static int split(char *r) {
  int n = 0;
  for (;;) {
    char *w, *start, sep;
    while (*r == ' ') r++;
    w = start = r;
    if (*r == '"') {
      r++;
      while (*r) {
        if (*r == '"') {
          if (r[1] != '"') break;
          r++;
        }
        *w++ = *r++;
      }
      if (*r == '"') r++;
      while (*r && *r != ',') r++;
    } else {
      while (*r && *r != ',') *w++ = *r++;
    }
    sep = *r;
    while (w > start && blank(w[-1])) w--;
    *w = '\0';
    while (blank(*start)) start++;
    if (n == MAX_COLS) return -1;
    cell[n++] = start;
    if (sep != ',') return n;
    r++;
  }
}

/* A CSV field as echoleg writes one: quoted when it holds a comma, a quote or a line
   break, and after a ' when it starts as a spreadsheet formula would (= + - @ tab CR),
   so that a spreadsheet shows a column name as text instead of running it. */
static void put_field(const char *s) {
  int quote = strpbrk(s, ",\"\r\n") != NULL;
  if (quote) putchar('"');
  if (*s && strchr("=+-@\t\r", *s)) putchar('\'');
  for (; *s; s++) {
    if (*s == '"') putchar('"');
    putchar(*s);
  }
  if (quote) putchar('"');
}

/* The log's rate from the median of its first RATE_STEPS time steps, checked against the
   model's: a log at another rate would be stepped a row a sample, each step the wrong
   length of time, so it is refused, naming both rates (echoleg predict resamples it). */
#define RATE_STEPS 8
static double steps[RATE_STEPS];
static char rate_name[256];
static int n_steps = 0, rate_checked = 0;

/* 0 while the steps seen agree with the model's rate, or 1 after saying why not. A step
   a quarter off is refused at once; the median of the first RATE_STEPS within 1 %. */
static int wrong_rate(long row, const char *column, double step) {
  const double want = 1.0 / (double)ECHOLEG_LOOP_RATE_HZ;
  double said = 0, off;
  int a, b;
  if (rate_checked) return 0;
  if (step > 1.25 * want || step < 0.8 * want) {
    said = 1.0 / step;
  } else {
    steps[n_steps++] = step;
    if (n_steps < RATE_STEPS) return 0;
    for (a = 1; a < RATE_STEPS; a++)
      for (b = a; b > 0 && steps[b - 1] > steps[b]; b--) {
        double x = steps[b];
        steps[b] = steps[b - 1];
        steps[b - 1] = x;
      }
    rate_checked = 1;
    off = (steps[RATE_STEPS / 2] - want) / want;
    if (off < 0.01 && off > -0.01) return 0;
    said = 1.0 / steps[RATE_STEPS / 2];
  }
  fprintf(stderr, "echoleg_demo: stdin: row %ld: the time column '%s' says %.4g Hz, and the exported model is called at %.4g Hz: resample the log to %.4g Hz first (echoleg predict does), or export for a %.4g Hz loop\n", row, column, said, (double)ECHOLEG_LOOP_RATE_HZ, (double)ECHOLEG_LOOP_RATE_HZ, said);
  return 1;
}

int main(int argc, char **argv) {
  int col[ECHOLEG_N_IN];
  int i, j, width, run_col, time_col, rate_col, have_run = 0, have_t, got;
  long row, rows = 0, in_run = 0;
  double t = 0, t_prev = 0, t_start = 0;
  echoleg_loop_state s;
  float in[ECHOLEG_N_IN], out[ECHOLEG_N_OUT];
  char *head;
  if (argc > 1 && strcmp(argv[1], "--names") == 0) {
    printf("kind,name\n");
    for (i = 0; i < ECHOLEG_N_IN; i++) {
      printf("input,");
      put_field(echoleg_input_names[i]);
      printf("\n");
    }
    for (i = 0; i < ECHOLEG_N_OUT; i++) {
      printf("output,");
      put_field(echoleg_output_names[i]);
      printf("\n");
    }
    return 0;
  }
  /* The header: the first record that is neither blank nor a comment, a UTF-8 BOM
     dropped. Rows are counted as lines of the file, comments included, as the core
     counts them. */
  do {
    row = lines_read + 1;
    got = read_record();
    if (got <= 0) {
      fprintf(stderr, got < 0 ? "echoleg_demo: stdin: the header is longer than %d bytes\n"
                              : "echoleg_demo: stdin: no header line\n", MAX_LINE);
      return 2;
    }
    head = strncmp(line, "\xEF\xBB\xBF", 3) == 0 ? line + 3 : line;
  } while (head[0] == '#' || head[0] == '\n' || head[0] == '\r');
  memmove(line, head, strlen(head) + 1);
  width = split(line);
  if (width < 0) {
    fprintf(stderr, "echoleg_demo: stdin: more than %d columns\n", MAX_COLS);
    return 2;
  }
  for (i = 0; i < ECHOLEG_N_IN; i++) {
    col[i] = -1;
    for (j = 0; j < width; j++)
      if (strcmp(cell[j], echoleg_input_names[i]) == 0) col[i] = j;
    if (col[i] < 0) {
      fprintf(stderr, "echoleg_demo: stdin has no column '%s', an input of the model\n", echoleg_input_names[i]);
      return 2;
    }
  }
  run_col = find(width, run_columns);
  rate_col = find(width, time_columns);
  time_col = run_col < 0 ? rate_col : -1;
  if (rate_col >= 0) strncpy(rate_name, cell[rate_col], sizeof rate_name - 1);
  printf("t");
  for (i = 0; i < ECHOLEG_N_OUT; i++) {
    putchar(',');
    put_field(echoleg_output_names[i]);
  }
  printf("\n");
  fflush(stdout);
  for (;;) {
    int n;
    row = lines_read + 1;
    got = read_record();
    if (got == 0) break;
    if (got < 0) {
      fprintf(stderr, "echoleg_demo: stdin: row %ld is longer than %d bytes\n", row, MAX_LINE);
      return 1;
    }
    if (line[0] == '#') continue;
    n = split(line);
    if (n < 0) {
      fprintf(stderr, "echoleg_demo: stdin: row %ld has more than %d columns\n", row, MAX_COLS);
      return 1;
    }
    if (n == 1 && cell[0][0] == '\0') continue;
    /* A units row right under the header (s,N·m,…): no input cell is a number. */
    if (rows++ == 0) {
      int numbers = 0;
      for (i = 0; i < ECHOLEG_N_IN; i++) {
        char *end;
        if (col[i] < n) {
          (void)strtod(cell[col[i]], &end);
          numbers += end != cell[col[i]] && *end == '\0';
        }
      }
      if (numbers == 0) continue;
    }
    /* The row's time, read once: it cuts runs (without a run column) and checks the rate. */
    have_t = 0;
    if (rate_col >= 0 && rate_col < n) {
      char *end;
      t = strtod(cell[rate_col], &end);
      have_t = end != cell[rate_col] && !*end;
    }
    if (run_col >= 0 && run_col < n) {
      if (have_run && differ(cell[run_col], last_run)) in_run = 0;
      strncpy(last_run, cell[run_col], sizeof last_run - 1);
      have_run = 1;
    } else if (time_col >= 0 && have_t) {
      if (in_run == 0) t_start = t;
      else if (t_prev - t > 0 && t_prev - t > 0.5 * (t_prev - t_start)) {
        in_run = 0;
        t_start = t;
      }
    }
    if (have_t) {
      if (in_run > 0 && t > t_prev && wrong_rate(row, rate_name, t - t_prev)) return 1;
      t_prev = t;
    }
    if (in_run == 0) echoleg_loop_reset(&s);
    for (i = 0; i < ECHOLEG_N_IN; i++) {
      char *end;
      double v;
      if (col[i] >= n) {
        fprintf(stderr, "echoleg_demo: stdin: row %ld has no column '%s'\n", row, echoleg_input_names[i]);
        return 1;
      }
      v = strtod(cell[col[i]], &end);
      if (end == cell[col[i]] || *end != '\0' || v != v) {
        fprintf(stderr, "echoleg_demo: stdin: row %ld, column '%s': '%s' is not a number\n", row, echoleg_input_names[i], cell[col[i]]);
        return 1;
      }
      in[i] = (float)v;
    }
    (void)echoleg_loop_step(&s, in, out);
    printf("%.4f", (double)in_run++ / ECHOLEG_LOOP_RATE_HZ);
    for (i = 0; i < ECHOLEG_N_OUT; i++) printf(",%.9g", (double)out[i]);
    printf("\n");
    fflush(stdout);
  }
  return 0;
}
"#;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn literals_read_back_to_the_same_bits() {
        for v in [1.0f32 / 3.0, -7.905_311, 1e-38, 3.4e38, 0.1, -0.0] {
            let s = float(v);
            let back: f32 = s.trim_end_matches('f').parse().unwrap();
            assert_eq!(
                back.to_bits(),
                if v == 0.0 { 0 } else { v.to_bits() },
                "{s}"
            );
        }
        for v in [1.0 / 3.0, 1e-300, -2.5e17] {
            let back: f64 = double(v).parse().unwrap();
            assert_eq!(back.to_bits(), v.to_bits());
        }
    }

    #[test]
    fn a_column_name_of_any_text_is_a_valid_c_string() {
        assert_eq!(string("FL_knee_tau"), "\"FL_knee_tau\"");
        assert_eq!(string("a\"b\\c\nd"), "\"a\\\"b\\\\c\\012d\"");
        // "N·m": the middle dot as its two UTF-8 bytes.
        assert_eq!(string("N·m"), "\"N\\302\\267m\"");
        // No trigraph can form, and an escape is never extended by what follows it.
        assert_eq!(string("a??/\"b"), "\"a\\?\\?/\\\"b\"");
        assert_eq!(string("\u{1}7"), "\"\\0017\"");
        assert!(string("bidi \u{202e}x").is_ascii());
    }

    #[test]
    fn the_tanh_in_c_has_the_cores_constants() {
        // The C text is written by hand beside the core's; a changed constant would make
        // the states differ, which tests/suite/export_c.rs measures. Here: the same digits.
        for c in [
            "7.905311f",
            "4.8935246e-3f",
            "-2.7607685e-16f",
            "1.1982584e-6f",
        ] {
            assert!(TANH.contains(c), "{c}");
        }
        let x = 0.7f32;
        assert!((crate::esn::kernel::tanh(x) - x.tanh()).abs() < 1e-6);
    }
}

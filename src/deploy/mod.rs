//! The trained soft sensor away from echoleg: applied to a log sample by sample, as it
//! runs on a robot ([`predict`]), and written out as C99 source for the robot's controller
//! ([`c::export`]). Both take the model and return values; the CLI writes the files.

pub mod c;

use crate::data::table::Table;
use crate::error::Result;
use crate::sensor::pipeline::{LiveSensor, SoftSensor};
pub use crate::sensor::shift::{FLAG_OUT_OF_RANGE, FLAG_WARMUP};

/// The names of a model's outputs, one per sample: each target (original units), then,
/// when the model has a terrain readout, its raw output and the output after the paper's
/// causal Butterworth low-pass (both on the 0 downhill / 0.5 flat / 1 uphill scale), then
/// `<target>_contact` (1 stance, 0 swing) for each target with a contact trigger, then
/// `flags` (a sum of bits: [`FLAG_WARMUP`], [`FLAG_OUT_OF_RANGE`]).
pub fn output_names(sensor: &SoftSensor) -> Vec<String> {
    let mut names = sensor.target_names.clone();
    if sensor.terrain.is_some() {
        names.extend(["terrain".to_string(), "terrain_filtered".to_string()]);
    }
    for (name, t) in sensor.target_names.iter().zip(&sensor.contact) {
        if t.is_some() {
            names.push(format!("{name}_contact"));
        }
    }
    names.push("flags".to_string());
    names
}

/// A text cell of a CSV that echoleg writes (a column name from a log): quoted, with its
/// quotes doubled, when it holds a comma, a quote or a line break, so that a CSV reader
/// gives it back whole; and after a `'` when it starts as a spreadsheet formula does (`=`,
/// `+`, `-`, `@`, tab, CR; OWASP's advice on CSV injection), so that a spreadsheet shows a
/// name from a foreign log as text instead of running it. Numbers are written as numbers:
/// a negative value is not a formula. The page's `csvField` follows the same rule
/// (`tests/fixtures/csv_fields.json` holds both to it), and so does the C demo.
pub fn csv_field(s: &str) -> std::borrow::Cow<'_, str> {
    let formula = s.starts_with(['=', '+', '-', '@', '\t', '\r']);
    let quote = s.contains([',', '"', '\n', '\r']);
    if !formula && !quote {
        return s.into();
    }
    let mut out = String::with_capacity(s.len() + 3);
    if quote {
        out.push('"');
    }
    if formula {
        out.push('\'');
    }
    for c in s.chars() {
        if quote && c == '"' {
            out.push('"');
        }
        out.push(c);
    }
    if quote {
        out.push('"');
    }
    out.into()
}

/// A model's outputs over a log.
#[derive(Debug, Clone, PartialEq)]
pub struct Prediction {
    /// [`output_names`].
    pub names: Vec<String>,
    /// Seconds from the first sample of the row's run, one per row.
    pub time: Vec<f64>,
    /// T × names, row-major.
    pub values: Vec<f64>,
}

impl Prediction {
    /// As CSV: `t,<output 1>,…`, one row per sample; the names as [`csv_field`] writes
    /// them.
    pub fn to_csv(&self) -> String {
        let mut s = String::from("t");
        for n in &self.names {
            s.push(',');
            s.push_str(&csv_field(n));
        }
        s.push('\n');
        let width = self.names.len().max(1);
        for (t, row) in self.time.iter().zip(self.values.chunks_exact(width)) {
            s.push_str(&format!("{t:.4}"));
            for v in row {
                s.push_str(&format!(",{v}"));
            }
            s.push('\n');
        }
        s
    }
}

/// Runs the model over every row of `table` from a zero state, one sample at a time as a
/// robot would (the model's inputs are taken from the table's columns by name); the log
/// is sampled at `sample_rate` Hz. A log of several runs ([`Table::runs`]: a run column,
/// or a time that jumps back) restarts at each: zero state, the terrain filter started
/// again, and `t` from 0. The error names the first input the table lacks, or the row and
/// column of a value that is not a number.
pub fn predict(sensor: &SoftSensor, table: &Table, sample_rate: f64) -> Result<Prediction> {
    let cols = sensor
        .input_names
        .iter()
        .map(|n| table.column(n, "model input"))
        .collect::<Result<Vec<_>>>()?;
    let inputs = table.matrix(&cols)?;
    let sos = match sensor.terrain {
        Some(_) => Some(crate::data::filter::terrain_filter(sample_rate)?),
        None => None,
    };
    let names = output_names(sensor);
    let nt = sensor.target_names.len();
    let width = cols.len().max(1);
    let mut values = Vec::with_capacity(table.rows() * names.len());
    let mut time = Vec::with_capacity(table.rows());
    for run in table.runs() {
        let mut live = LiveSensor::new(sensor, &sensor.input_names)?;
        let mut state = None;
        for (i, row) in inputs[run.start * width..run.end * width]
            .chunks_exact(width)
            .enumerate()
        {
            let y = live.step(row, &[])?;
            values.extend_from_slice(&y[..nt]);
            if let (Some(sos), Some(&raw)) = (&sos, y.get(nt)) {
                let st = state.get_or_insert_with(|| sos.filter_state(raw));
                let filtered = st.step(sos, raw);
                values.extend([raw, filtered]);
            }
            for (c, t) in live.contact().iter().zip(&sensor.contact) {
                if t.is_some() {
                    values.push(f64::from(u8::from(*c)));
                }
            }
            values.push(f64::from(live.flags()));
            time.push(i as f64 / sample_rate);
        }
    }
    Ok(Prediction {
        names,
        time,
        values,
    })
}

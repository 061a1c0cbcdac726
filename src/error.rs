//! The one error type of echoleg. Every fallible function returns [`Result`];
//! the Wasm bindings turn an [`Error`] into a `JsError` carrying the same message.

use thiserror::Error as ThisError;

/// Where a record of a log came from, as an error names it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Place {
    /// A line of a text file (1-based; the header is row 1), as an editor shows it.
    Row(usize),
    /// A sample of a log resampled onto a time grid (a ROS 2 bag, a CSV at another rate):
    /// 1-based within its run, and its time in seconds where the log has a time column.
    Sample {
        /// 1-based sample.
        index: usize,
        /// Its time, s.
        seconds: Option<f64>,
    },
}

impl std::fmt::Display for Place {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Place::Row(r) => write!(f, "row {r}"),
            Place::Sample {
                index,
                seconds: Some(s),
            } => write!(f, "sample {index} (t = {s:.3} s)"),
            Place::Sample {
                index,
                seconds: None,
            } => write!(f, "sample {index}"),
        }
    }
}

/// Everything that can go wrong in echoleg, each with enough context for a user
/// to find the cause: the parameter and its value, or the file, row and column.
#[derive(Debug, Clone, PartialEq, ThisError)]
pub enum Error {
    /// A hyperparameter or option is out of range.
    #[error("invalid {name} = {value}: {reason}")]
    InvalidParam {
        /// The parameter's name, as spelled in the params struct.
        name: &'static str,
        /// The offending value, printed.
        value: String,
        /// What the value must be.
        reason: String,
    },
    /// A cell in a log file is unusable, named by where its record came from: a line of a
    /// text file as an editor shows it, or a sample of a log resampled onto a grid.
    #[error("{file}: {place}, column '{column}': {message}")]
    Cell {
        /// File name as the user gave it.
        file: String,
        /// Where the cell's record came from.
        place: Place,
        /// Column name from the header.
        column: String,
        /// What is wrong with the cell.
        message: String,
    },
    /// A problem with a whole file or one of its rows (empty, no header, ragged row).
    #[error("{file}: {message}")]
    File {
        /// File name as the user gave it.
        file: String,
        /// What is wrong.
        message: String,
    },
    /// A column mapping names columns that are not there, or none at all.
    #[error("{file}: {message}")]
    Mapping {
        /// File name as the user gave it.
        file: String,
        /// What is wrong.
        message: String,
    },
    /// Arrays of incompatible sizes were passed.
    #[error("shape mismatch: {0}")]
    Shape(String),
    /// Not enough samples for what was asked.
    #[error("not enough data: {0}")]
    NotEnoughData(String),
    /// A readout or reservoir was used before it was trained or built.
    #[error("{0}")]
    NotReady(String),
    /// A file was asked for by a name that is not loaded.
    #[error("no file named '{name}' is loaded")]
    UnknownFile {
        /// The name asked for.
        name: String,
    },
    /// Training was stopped by its progress callback; the previous model stays.
    #[error("training cancelled")]
    Cancelled,
    /// A value could not be written as JSON.
    #[error("cannot be written as JSON: {0}")]
    Serialize(String),
    /// A broken invariant of echoleg itself (a bug): please report it.
    #[error("internal error: {0}")]
    Internal(String),
    /// RLS lost positive definiteness or produced a non-finite value.
    #[error("RLS diverged at training sample {step}: {reason}")]
    RlsDiverged {
        /// Index of the sample at which it was detected.
        step: usize,
        /// What was detected.
        reason: String,
    },
    /// A linear algebra routine did not converge.
    #[error("numerical failure: {0}")]
    Numerical(String),
    /// A saved model could not be read.
    #[error("model file {file}: {message}")]
    Model {
        /// File name as the user gave it.
        file: String,
        /// What is wrong.
        message: String,
    },
    /// The physics simulation failed (robot fell, invalid set-up).
    #[error("simulation: {0}")]
    Simulation(String),
    /// A live robot's stream sent something it should not (`crate::data::link`).
    #[error("robot link: {0}")]
    Link(String),
}

/// `Result` with echoleg's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

/// A number as messages show it: plainly in the usual range, in exponent form when very
/// large or small (`1e308`, not three hundred digits).
pub fn number(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && a.is_finite() && !(1e-4..1e15).contains(&a) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

impl Error {
    /// The variant's name in snake case (`"cell"`, `"unknown_file"`, …): what the page's
    /// error classes and a script reading `--json` errors switch on.
    pub fn kind(&self) -> &'static str {
        match self {
            Error::InvalidParam { .. } => "invalid_param",
            Error::Cell { .. } => "cell",
            Error::File { .. } => "file",
            Error::Mapping { .. } => "mapping",
            Error::Shape(_) => "shape",
            Error::NotEnoughData(_) => "not_enough_data",
            Error::NotReady(_) => "not_ready",
            Error::UnknownFile { .. } => "unknown_file",
            Error::Cancelled => "cancelled",
            Error::Serialize(_) => "serialize",
            Error::Internal(_) => "internal",
            Error::RlsDiverged { .. } => "rls_diverged",
            Error::Numerical(_) => "numerical",
            Error::Model { .. } => "model",
            Error::Simulation(_) => "simulation",
            Error::Link(_) => "link",
        }
    }

    /// Shorthand for [`Error::InvalidParam`].
    pub fn param(name: &'static str, value: impl ToString, reason: impl Into<String>) -> Self {
        Error::InvalidParam {
            name,
            value: value.to_string(),
            reason: reason.into(),
        }
    }
}

//! Gait-log import: any CSV with a header, turned into input and target matrices by a
//! [`ColumnMapping`]. Parsing is done by the `csv` crate (quotes, CRLF, ragged rows);
//! this module adds delimiter sniffing, BOM removal and errors that name the file, the
//! row (1-based line, header = 1) and the column.

use std::borrow::Cow;
use std::collections::{HashMap, HashSet};

use serde::{Deserialize, Serialize};
use ts_rs::TS;
use wildmatch::WildMatch;

use crate::data::resample;
use crate::error::{Error, Result};
use crate::limits::{self, CELLS, COLUMNS, LOG_BYTES, MAGNITUDE, list_names};

/// Terrain classes and their readout targets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum Terrain {
    /// Target 0.
    Downhill,
    /// Target 0.5.
    Flat,
    /// Target 1.
    Uphill,
}

impl Terrain {
    /// All three, in target order.
    pub const ALL: [Terrain; 3] = [Terrain::Downhill, Terrain::Flat, Terrain::Uphill];
    /// Labels in target order.
    pub const LABELS: [&'static str; 3] = ["downhill", "flat", "uphill"];
    /// The readout target: 0, 0.5, 1.
    pub fn target(self) -> f64 {
        match self {
            Terrain::Downhill => 0.0,
            Terrain::Flat => 0.5,
            Terrain::Uphill => 1.0,
        }
    }
    /// Index 0, 1, 2.
    pub fn index(self) -> usize {
        match self {
            Terrain::Downhill => 0,
            Terrain::Flat => 1,
            Terrain::Uphill => 2,
        }
    }
    /// The lowercase label.
    pub fn label(self) -> &'static str {
        Self::LABELS[self.index()]
    }
    /// The class whose target is nearest to `v`.
    pub fn nearest(v: f64) -> Terrain {
        if v < 0.25 {
            Terrain::Downhill
        } else if v < 0.75 {
            Terrain::Flat
        } else {
            Terrain::Uphill
        }
    }
    /// Parses a label: `flat`/`level`, `uphill`/`up`, `downhill`/`down`, or 0 / 0.5 / 1.
    pub fn parse(s: &str) -> Option<Terrain> {
        match s.trim().to_ascii_lowercase().as_str() {
            "flat" | "level" | "0.5" => Some(Terrain::Flat),
            "uphill" | "up" | "1" | "1.0" => Some(Terrain::Uphill),
            "downhill" | "down" | "0" | "0.0" => Some(Terrain::Downhill),
            _ => None,
        }
    }
}

/// One column of a parsed log.
#[derive(Debug, Clone, PartialEq)]
enum Column {
    /// Numbers; `bad` holds the first unusable cell (record index, message).
    Numeric {
        values: Vec<f64>,
        bad: Option<(usize, String)>,
    },
    /// A column whose first cell is not a number (labels, notes): kept as text, all cells
    /// in one buffer with their end offsets, so that a cell costs its bytes and four more
    /// (a `String` per cell cost about 22 times the file's size).
    Text { text: String, ends: Vec<u32> },
}

impl Column {
    /// Cell `r` of a text column.
    fn text_cell<'a>(text: &'a str, ends: &[u32], r: usize) -> &'a str {
        let a = if r == 0 { 0 } else { ends[r - 1] as usize };
        let b = ends.get(r).map_or(a, |&e| e as usize);
        &text[a..b]
    }

    fn len(&self) -> usize {
        match self {
            Column::Numeric { values, .. } => values.len(),
            Column::Text { ends, .. } => ends.len(),
        }
    }
}

/// A parsed CSV log: header and columns, not yet mapped.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    name: String,
    header: Vec<String>,
    columns: Vec<Column>,
    /// 1-based file line of each record.
    lines: Vec<u32>,
    /// Column indices by lower-cased name, for exact-name lookups in linear time.
    by_name: HashMap<String, Vec<usize>>,
    /// What the reader skipped and why (comment lines, a units row), a sentence each.
    notes: Vec<String>,
    /// The log file a run was cut from ([`Table::split_runs`]); `None` for a whole file.
    source: Option<String>,
}

/// The byte that starts a comment line, before or among the records.
const COMMENT: u8 = b'#';

/// Column names (any case) whose change of value starts a new run of a log.
pub const RUN_COLUMNS: &[&str] = &[
    "run",
    "trial",
    "episode",
    "run_id",
    "trial_id",
    "episode_id",
];

/// Column names (any case) of a log's time: where it jumps back, a new run starts.
pub const TIME_COLUMNS: &[&str] = &["t", "time", "timestamp", "stamp", "time_s", "seconds"];

/// The offset of the first line at or after byte `b` that is neither blank nor a comment:
/// where the csv crate says a record starts, it may still have line ends and comment
/// lines to skip.
fn past_comments(text: &str, mut b: usize) -> usize {
    let bytes = text.as_bytes();
    loop {
        match bytes.get(b) {
            // The rest of a CRLF, or blank lines, which the csv crate skips too.
            Some(b'\r' | b'\n') => b += 1,
            Some(&COMMENT) => match bytes[b..].iter().position(|&c| c == b'\n') {
                Some(n) => b += n + 1,
                None => return text.len(),
            },
            _ => return b,
        }
    }
}

fn sniff_delimiter(text: &str) -> u8 {
    let first = text
        .lines()
        .find(|l| !l.as_bytes().starts_with(&[COMMENT]))
        .unwrap_or("");
    let mut best = (b',', 0usize);
    for d in [b',', b';', b'\t'] {
        let mut n = 0;
        let mut quoted = false;
        for c in first.bytes() {
            if c == b'"' {
                quoted = !quoted;
            } else if c == d && !quoted {
                n += 1;
            }
        }
        if n > best.1 {
            best = (d, n);
        }
    }
    best.0
}

/// A cell as messages show it: at most 40 characters.
fn shown(cell: &str) -> String {
    let mut it = cell.chars();
    let head: String = it.by_ref().take(40).collect();
    if it.next().is_some() {
        format!("{head}…")
    } else {
        head
    }
}

fn csv_error(file: &str, text: &str, e: &csv::Error) -> Error {
    // The line from the byte offset: the csv crate's count leaves out comment lines.
    let row = e.position().map(|p| {
        let b = past_comments(text, (p.byte() as usize).min(text.len()));
        bytecount(&text.as_bytes()[..b], b'\n') + 1
    });
    let message = match e.kind() {
        csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => {
            // A quote that is never closed swallows the rest of the file into one field.
            let line = row.and_then(|r| text.lines().nth(r.saturating_sub(1)));
            if line.is_some_and(|l| l.bytes().filter(|&b| b == b'"').count() % 2 == 1) {
                "opens a quote (\") that is never closed".to_string()
            } else {
                format!("has {len} fields, the header has {expected_len}")
            }
        }
        csv::ErrorKind::Utf8 { .. } => "is not valid UTF-8 text".to_string(),
        other => format!("{other:?}"),
    };
    match row {
        Some(r) => Error::File {
            file: file.to_string(),
            message: format!("row {r} {message}"),
        },
        None => Error::File {
            file: file.to_string(),
            message: format!("cannot be read as CSV: {message}"),
        },
    }
}

/// Refuses a log of more than [`LOG_BYTES`] by name, before it is read: the page and the
/// CLI ask this of a file's size so that they need not read a file it would refuse.
pub fn check_size(name: &str, bytes: u64) -> Result<()> {
    match limits::too_large("a log", bytes, LOG_BYTES) {
        Some(message) => Err(Error::File {
            file: name.to_string(),
            message,
        }),
        None => Ok(()),
    }
}

/// The value of a numeric cell, or what is wrong with it.
fn number(
    cell: &str,
    parsed: &std::result::Result<f64, std::num::ParseFloatError>,
) -> std::result::Result<f64, String> {
    match parsed {
        Ok(v) if v.is_finite() && v.abs() <= MAGNITUDE => Ok(*v),
        Ok(v) if v.is_finite() => Err(format!(
            "{} is beyond ±{MAGNITUDE:e}, the largest magnitude a log value may have",
            crate::error::number(*v)
        )),
        Ok(v) => Err(format!("{v} is not a finite number")),
        Err(_) if cell.is_empty() => Err("is blank".into()),
        Err(_) => Err(format!("'{}' is not a number", shown(cell))),
    }
}

/// Builds a [`Table`] one record at a time: what a reader of a log format pushes, so that
/// every format gets the same budgets ([`crate::limits`]), column kinds (a column whose
/// first cell is not a number is text) and errors naming file, row and column as CSV.
///
/// ```
/// use echoleg::data::log::TableBuilder;
/// let mut b = TableBuilder::new("run.bag", vec!["t".into(), "FR_knee_tau".into()], 2).unwrap();
/// b.push_values(None, &[0.0, 1.5]).unwrap();
/// b.push_cells(None, ["0.05", "1.7"]).unwrap();
/// let table = b.finish().unwrap();
/// assert_eq!(table.rows(), 2);
/// ```
#[derive(Debug)]
pub struct TableBuilder {
    name: String,
    header: Vec<String>,
    columns: Vec<Option<Column>>,
    lines: Vec<u32>,
    /// Records the cell budget allows for this width.
    max_rows: usize,
    /// Records reserved for at the first cell of each column.
    capacity: usize,
}

impl TableBuilder {
    /// A table named `name` (errors name it) with these column names, which must be
    /// non-empty, distinct and at most [`COLUMNS`]; `expected_rows` (a hint, capped by the
    /// cell budget) is reserved for so that columns need not grow by doubling.
    pub fn new(name: &str, header: Vec<String>, expected_rows: usize) -> Result<Self> {
        let file = || name.to_string();
        if header.len() > COLUMNS {
            return Err(Self::too_wide(name, header.len()));
        }
        let mut seen = HashSet::with_capacity(header.len());
        for (i, h) in header.iter().enumerate() {
            if h.is_empty() {
                return Err(Error::File {
                    file: file(),
                    message: format!("row 1: column {} has no name in the header", i + 1),
                });
            }
            if !seen.insert(h.as_str()) {
                return Err(Error::File {
                    file: file(),
                    message: format!("row 1: column name '{h}' appears twice in the header"),
                });
            }
        }
        let width = header.len();
        // The csv crate strips a second BOM itself, which can leave a header of nothing.
        if width == 0 {
            return Err(Error::File {
                file: file(),
                message: "row 1: the header has no columns".into(),
            });
        }
        let max_rows = CELLS / width;
        Ok(Self {
            name: file(),
            columns: vec![None; width],
            header,
            lines: Vec::with_capacity(expected_rows.min(max_rows)),
            max_rows,
            capacity: expected_rows.min(max_rows),
        })
    }

    fn too_wide(name: &str, width: usize) -> Error {
        Error::File {
            file: name.to_string(),
            message: format!("row 1 has {width} columns; a log may have at most {COLUMNS}"),
        }
    }

    /// Number of columns.
    pub fn width(&self) -> usize {
        self.header.len()
    }

    /// Starts record r at source line `line` (1-based; the header is line 1; `None`: the
    /// record's place, r + 2), after checking its width and the row budget.
    fn start(&mut self, line: Option<u32>, cells: usize) -> Result<()> {
        let (r, width) = (self.lines.len(), self.width());
        let line = line.unwrap_or(r as u32 + 2);
        if cells != width {
            return Err(Error::File {
                file: self.name.clone(),
                message: format!("row {line} has {cells} fields, the header has {width}"),
            });
        }
        if r >= self.max_rows {
            return Err(Error::File {
                file: self.name.clone(),
                message: format!(
                    "has more than {} data rows of {width} columns; a log may have at most {CELLS} cells",
                    self.max_rows
                ),
            });
        }
        self.lines.push(line);
        Ok(())
    }

    /// Adds one record of text cells (trimmed; a cell that is not a number is an error
    /// kept for the column, reported when a mapping uses it, as CSV's are).
    pub fn push_cells<'a>(
        &mut self,
        line: Option<u32>,
        cells: impl IntoIterator<Item = &'a str, IntoIter: Clone>,
    ) -> Result<()> {
        let cells = cells.into_iter();
        self.start(line, cells.clone().count())?;
        let (r, capacity) = (self.lines.len() - 1, self.capacity);
        for (col, cell) in self.columns.iter_mut().zip(cells) {
            let cell = cell.trim();
            let parsed = cell.parse::<f64>();
            let col = col.get_or_insert_with(|| match parsed {
                Err(_) if !cell.is_empty() => Column::Text {
                    text: String::new(),
                    ends: Vec::with_capacity(capacity),
                },
                _ => Column::Numeric {
                    values: Vec::with_capacity(capacity),
                    bad: None,
                },
            });
            match col {
                Column::Text { text, ends } => {
                    text.push_str(cell);
                    ends.push(text.len() as u32);
                }
                Column::Numeric { values, bad } => match number(cell, &parsed) {
                    Ok(v) => values.push(v),
                    Err(m) => {
                        bad.get_or_insert((r, m));
                        values.push(f64::NAN);
                    }
                },
            }
        }
        Ok(())
    }

    /// Adds one record of numbers (a binary format's decoded values): each is checked as a
    /// CSV cell is (finite, within [`MAGNITUDE`]); a text column gets the number's text.
    pub fn push_values(&mut self, line: Option<u32>, values: &[f64]) -> Result<()> {
        self.start(line, values.len())?;
        let (r, capacity) = (self.lines.len() - 1, self.capacity);
        for (col, &v) in self.columns.iter_mut().zip(values) {
            let col = col.get_or_insert_with(|| Column::Numeric {
                values: Vec::with_capacity(capacity),
                bad: None,
            });
            match col {
                Column::Text { text, ends } => {
                    text.push_str(&v.to_string());
                    ends.push(text.len() as u32);
                }
                Column::Numeric { values, bad } => match number("", &Ok(v)) {
                    Ok(v) => values.push(v),
                    Err(m) => {
                        bad.get_or_insert((r, m));
                        values.push(f64::NAN);
                    }
                },
            }
        }
        Ok(())
    }

    /// The table; one without records is an error.
    pub fn finish(self) -> Result<Table> {
        if self.lines.is_empty() {
            return Err(Error::File {
                file: self.name,
                message: "has a header but no data rows".into(),
            });
        }
        let columns: Vec<Column> = self
            .columns
            .into_iter()
            .map(|c| {
                c.unwrap_or(Column::Numeric {
                    values: Vec::new(),
                    bad: None,
                })
            })
            .collect();
        let mut by_name: HashMap<String, Vec<usize>> = HashMap::with_capacity(columns.len());
        for (i, h) in self.header.iter().enumerate() {
            by_name.entry(h.to_lowercase()).or_default().push(i);
        }
        Ok(Table {
            name: self.name,
            header: self.header,
            columns,
            lines: self.lines,
            by_name,
            notes: Vec::new(),
            source: None,
        })
    }
}

impl Table {
    /// Parses CSV bytes. `name` is used in every error message. Every budget of
    /// [`crate::limits`] that a log has is checked before what it bounds is allocated.
    pub fn parse(name: &str, bytes: &[u8]) -> Result<Table> {
        check_size(name, bytes.len() as u64)?;
        let file = name.to_string();
        let bytes = bytes
            .strip_prefix(b"\xEF\xBB\xBF".as_slice())
            .unwrap_or(bytes);
        let text = std::str::from_utf8(bytes).map_err(|e| {
            let line = bytes[..e.valid_up_to()]
                .iter()
                .filter(|&&b| b == b'\n')
                .count()
                + 1;
            Error::File {
                file: file.clone(),
                message: format!("row {line} is not valid UTF-8 text"),
            }
        })?;
        if text.trim().is_empty() {
            return Err(Error::File {
                file,
                message: "is empty".into(),
            });
        }
        let mut rdr = csv::ReaderBuilder::new()
            .delimiter(sniff_delimiter(text))
            .has_headers(true)
            .flexible(false)
            .comment(Some(COMMENT))
            .from_reader(text.as_bytes());
        let raw = rdr.headers().map_err(|e| csv_error(name, text, &e))?;
        if raw.len() > COLUMNS {
            return Err(TableBuilder::too_wide(name, raw.len()));
        }
        // Lines bound the records: reserving for them (within the cell budget) avoids
        // the doubling of growing vectors, which would briefly need twice the memory.
        let mut table = TableBuilder::new(
            name,
            raw.iter().map(|h| h.trim().to_string()).collect(),
            bytecount(text.as_bytes(), b'\n'),
        )?;
        let width = table.width();
        let mut notes = Vec::new();
        let comments = text
            .lines()
            .filter(|l| l.as_bytes().starts_with(&[COMMENT]))
            .count();
        if comments > 0 {
            notes.push(format!(
                "skipped {comments} comment line{} (starting with '#')",
                if comments == 1 { "" } else { "s" }
            ));
        }
        let mut record = csv::StringRecord::new();
        // The first record waits for the second when none of its cells is a number: it may
        // be a units row (`s,N·m,…`) under the header.
        let mut first: Option<(Option<u32>, csv::StringRecord)> = None;
        let mut records = 0usize;
        // (byte, 1-based line) of the last record's start.
        let mut at = (0usize, 1u32);
        loop {
            match rdr.read_record(&mut record) {
                Ok(false) => break,
                Ok(true) => {}
                Err(e) => return Err(csv_error(name, text, &e)),
            }
            // A trailing blank line in a one-column file reads as a record with one empty field.
            if record.len() == 1 && record[0].trim().is_empty() && width > 1 {
                continue;
            }
            // The record's line in the file, counted from its byte offset: the csv crate's
            // own line count leaves out comment lines among the records.
            let line = record.position().map(|p| {
                let b = past_comments(text, (p.byte() as usize).min(text.len()));
                at.1 += bytecount(&text.as_bytes()[at.0.min(b)..b], b'\n') as u32;
                at.0 = b;
                at.1
            });
            records += 1;
            let numeric = |c: &str| c.trim().parse::<f64>().is_ok();
            if records == 1 && !record.iter().any(numeric) {
                first = Some((line, record.clone()));
                continue;
            }
            if let Some((at, units)) = first.take() {
                // A units row: text where the next row has numbers.
                if record.len() == units.len()
                    && units
                        .iter()
                        .zip(record.iter())
                        .any(|(u, v)| !u.trim().is_empty() && numeric(v))
                {
                    let shown_units: Vec<String> =
                        units.iter().take(4).map(|u| shown(u.trim())).collect();
                    notes.push(format!(
                        "skipped row {} as a units row ({}{})",
                        at.unwrap_or(2),
                        shown_units.join(", "),
                        if units.len() > 4 { ", …" } else { "" }
                    ));
                } else {
                    table.push_cells(at, units.iter())?;
                }
            }
            table.push_cells(line, record.iter())?;
        }
        if let Some((at, only)) = first {
            table.push_cells(at, only.iter())?;
        }
        let mut t = table.finish()?;
        t.notes = notes;
        Ok(t)
    }

    /// The table with `notes` as what its reader says (a bag's resampling, say).
    pub(crate) fn with_notes(mut self, notes: Vec<String>) -> Table {
        self.notes = notes;
        self
    }

    /// What the reader skipped and why (comment lines, a units row), a sentence each.
    pub fn notes(&self) -> &[String] {
        &self.notes
    }

    /// The log file the rows came from: its own name, or for a run the file it was cut
    /// from (what a page must load again to get it back).
    pub fn source(&self) -> &str {
        self.source.as_deref().unwrap_or(&self.name)
    }

    /// Where each run of the log starts and ends, when it holds several: a run column
    /// ([`RUN_COLUMNS`]) starts a run at each change of its value; without one, a time
    /// column ([`TIME_COLUMNS`]) that jumps back by more than half the run so far starts
    /// one (a stamp a hair out of order does not). One range (all rows) otherwise.
    pub fn runs(&self) -> Vec<std::ops::Range<usize>> {
        let n = self.rows();
        let find = |names: &[&str]| {
            self.header
                .iter()
                .position(|h| names.iter().any(|n| h.eq_ignore_ascii_case(n)))
        };
        let starts: Vec<usize> = if let Some(c) = find(RUN_COLUMNS) {
            // Compared in place: a run column of a long log costs no string per row.
            let same = |a: usize, b: usize| match &self.columns[c] {
                Column::Numeric { values, .. } => {
                    values.get(a).map(|v| v.to_bits()) == values.get(b).map(|v| v.to_bits())
                }
                Column::Text { text, ends } => {
                    Column::text_cell(text, ends, a) == Column::text_cell(text, ends, b)
                }
            };
            (1..n).filter(|&r| !same(r, r - 1)).collect()
        } else if let Some((_, values, _)) = self.time_column() {
            // A restart goes back more than half the run so far; a stamp's jitter does not.
            let mut starts = Vec::new();
            let mut run_start = 0;
            for r in 1..values.len().min(n) {
                let back = values[r - 1] - values[r];
                if back > 0.0 && back > 0.5 * (values[r - 1] - values[run_start]) {
                    starts.push(r);
                    run_start = r;
                }
            }
            starts
        } else {
            Vec::new()
        };
        let mut out = Vec::with_capacity(starts.len() + 1);
        let mut from = 0;
        for s in starts {
            out.push(from..s);
            from = s;
        }
        out.push(from..n);
        out
    }

    /// The log's time column: the first column named as one ([`TIME_COLUMNS`], any case),
    /// when it holds numbers: its index, its values, and whether every cell was a number
    /// (a bad cell reads NaN). Runs are cut by it; resampling needs it clean.
    fn time_column(&self) -> Option<(usize, &[f64], bool)> {
        let c = self
            .header
            .iter()
            .position(|h| TIME_COLUMNS.iter().any(|n| h.eq_ignore_ascii_case(n)))?;
        match &self.columns[c] {
            Column::Numeric { values, bad } => Some((c, values.as_slice(), bad.is_none())),
            Column::Text { .. } => None,
        }
    }

    /// [`Table::time_column`] when every cell of it is a number.
    fn clean_time_column(&self) -> Option<(usize, &[f64])> {
        self.time_column()
            .and_then(|(c, t, clean)| clean.then_some((c, t)))
    }

    /// The rate its time column says it was sampled at (one over the median interval
    /// within its runs, Hz), if it has a time column of increasing seconds.
    pub fn time_rate(&self) -> Option<f64> {
        let (_, t) = self.clean_time_column()?;
        let mut dt: Vec<f64> = self
            .runs()
            .into_iter()
            .flat_map(|r| t[r].windows(2).map(|w| w[1] - w[0]).collect::<Vec<_>>())
            .filter(|d| *d > 0.0)
            .collect();
        if dt.is_empty() {
            return None;
        }
        let mid = dt.len() / 2;
        let (_, median, _) = dt.select_nth_unstable_by(mid, f64::total_cmp);
        Some(1.0 / *median)
    }

    /// The log at `rate` Hz by its time column: each run ([`Table::runs`]) on a grid from
    /// its first time, every numeric column linear between the samples around each grid
    /// time (a column named `contact` held), a text column held. The time column then
    /// holds the grid times; rows are numbered from 2 as a file's would be.
    pub fn resampled(&self, rate: f64) -> Result<Table> {
        let file = |message: String| Error::File {
            file: self.name.clone(),
            message,
        };
        limits::check_rate("rate", rate)?;
        let Some((tc, t)) = self.clean_time_column() else {
            return Err(file(format!(
                "has no time column ({}) of numbers to resample by",
                TIME_COLUMNS.join(", ")
            )));
        };
        // Each run's rows in time order, and its grid.
        let runs: Vec<(Vec<usize>, usize)> = self
            .runs()
            .into_iter()
            .filter(|r| !r.is_empty())
            .map(|r| {
                let mut rows: Vec<usize> = r.collect();
                rows.sort_by(|&a, &b| t[a].total_cmp(&t[b]));
                let (first, last) = (t[rows[0]], t[rows[rows.len() - 1]]);
                (
                    rows,
                    resample::grid_len(first, last, rate).max(1.0) as usize,
                )
            })
            .collect();
        let total: usize = runs.iter().map(|(_, n)| n).sum();
        let width = self.header.len();
        if total.saturating_mul(width) > CELLS {
            return Err(file(format!(
                "at {rate} Hz by its {} column would have {total} rows of {width} columns, more than the {CELLS} cells a log may have (is '{}' in seconds?)",
                self.header[tc], self.header[tc]
            )));
        }
        let mut b = TableBuilder::new(&self.name, self.header.clone(), total)?;
        let mut cells: Vec<String> = vec![String::new(); width];
        let holds: Vec<bool> = self.header.iter().map(|h| resample::holds(h)).collect();
        for (rows, n) in &runs {
            let times: Vec<f64> = rows.iter().map(|&r| t[r]).collect();
            let series: Vec<Option<Vec<f64>>> = self
                .columns
                .iter()
                .map(|c| match c {
                    Column::Numeric { values, .. } => {
                        Some(rows.iter().map(|&r| values[r]).collect())
                    }
                    Column::Text { .. } => None,
                })
                .collect();
            let mut cursors = vec![0usize; width];
            let mut held = 0usize;
            for k in 0..*n {
                let at = times[0] + k as f64 / rate;
                while held + 1 < times.len() && times[held + 1] <= at {
                    held += 1;
                }
                for (c, cell) in cells.iter_mut().enumerate() {
                    cell.clear();
                    match (&series[c], &self.columns[c]) {
                        (_, _) if c == tc => cell.push_str(&at.to_string()),
                        (Some(v), _) => {
                            let x = resample::at(&times, v, &mut cursors[c], at, holds[c]);
                            if x.is_finite() {
                                cell.push_str(&x.to_string());
                            } else {
                                cell.push_str("NaN");
                            }
                        }
                        (None, Column::Text { text, ends }) => {
                            cell.push_str(Column::text_cell(text, ends, rows[held]));
                        }
                        (None, Column::Numeric { .. }) => {}
                    }
                }
                b.push_cells(None, cells.iter().map(String::as_str))?;
            }
        }
        let mut notes = self.notes.clone();
        notes.push(format!(
            "resampled from {:.1} Hz (its {} column) to {rate} Hz: {total} rows",
            self.time_rate().unwrap_or(f64::NAN),
            self.header[tc]
        ));
        Ok(b.finish()?.with_notes(notes))
    }

    /// The log cut into its [`Table::runs`], each a table named `<name> · run k` (k counted
    /// from one) with the rows of its run and the notes of the file; the log itself when it
    /// holds a single run.
    pub fn split_runs(self) -> Vec<Table> {
        let runs = self.runs();
        if runs.len() < 2 {
            return vec![self];
        }
        let count = runs.len();
        runs.into_iter()
            .enumerate()
            .map(|(k, rows)| {
                let mut t = self.rows_of(rows.clone(), &format!("{} · run {}", self.name, k + 1));
                t.notes.push(format!(
                    "run {} of {count} in {} (rows {} to {} of the file's data)",
                    k + 1,
                    self.name,
                    rows.start + 1,
                    rows.end
                ));
                t
            })
            .collect()
    }

    /// Rows `rows` of the table as a table named `name`.
    fn rows_of(&self, rows: std::ops::Range<usize>, name: &str) -> Table {
        let columns = self
            .columns
            .iter()
            .map(|c| match c {
                Column::Numeric { values, bad } => {
                    let part = values
                        .get(rows.clone())
                        .map_or_else(Vec::new, <[f64]>::to_vec);
                    // The file's first bad cell, or this run's (a bad cell reads NaN).
                    let bad = bad
                        .as_ref()
                        .filter(|(r, _)| rows.contains(r))
                        .map(|(r, m)| (r - rows.start, m.clone()))
                        .or_else(|| {
                            part.iter()
                                .position(|v| !v.is_finite())
                                .map(|r| (r, "is not a finite number".to_string()))
                        });
                    Column::Numeric { values: part, bad }
                }
                Column::Text { text, ends } => {
                    let mut t = String::new();
                    let mut e = Vec::with_capacity(rows.len());
                    for r in rows.clone() {
                        t.push_str(Column::text_cell(text, ends, r));
                        e.push(t.len() as u32);
                    }
                    Column::Text { text: t, ends: e }
                }
            })
            .collect();
        Table {
            name: name.to_string(),
            header: self.header.clone(),
            columns,
            lines: self.lines.get(rows).map_or_else(Vec::new, <[u32]>::to_vec),
            by_name: self.by_name.clone(),
            notes: self.notes.clone(),
            source: Some(self.name.clone()),
        }
    }

    /// The file name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Column names in file order.
    pub fn header(&self) -> &[String] {
        &self.header
    }
    /// Number of data rows.
    pub fn rows(&self) -> usize {
        self.lines.len()
    }
    /// Whether column `c` holds numbers.
    pub fn is_numeric(&self, c: usize) -> bool {
        matches!(self.columns.get(c), Some(Column::Numeric { .. }))
    }

    /// Indices of the columns matched by `patterns` (names or globs, case-insensitive), in
    /// file order. A pattern that matches nothing is an error. Plain names are looked up
    /// by hash, so a mapping of every column of a wide log stays linear.
    pub fn resolve(&self, patterns: &[String], role: &str) -> Result<Vec<usize>> {
        let mut hit = vec![false; self.header.len()];
        for p in patterns {
            let p = p.trim();
            if p.is_empty() {
                continue;
            }
            let any = if p.contains(['*', '?']) {
                let m = WildMatch::new_case_insensitive(p);
                let mut any = false;
                for (i, h) in self.header.iter().enumerate() {
                    if m.matches(h) {
                        hit[i] = true;
                        any = true;
                    }
                }
                any
            } else {
                match self.by_name.get(&p.to_lowercase()) {
                    Some(idx) => {
                        idx.iter().for_each(|&i| hit[i] = true);
                        true
                    }
                    None => false,
                }
            };
            if !any {
                return Err(Error::Mapping {
                    file: self.name.clone(),
                    message: format!(
                        "{role} column '{p}' is not in the header (columns: {}): map one of its columns by name, or a glob such as '*_tau'",
                        list_names(&self.header)
                    ),
                });
            }
        }
        let idx: Vec<usize> = (0..hit.len()).filter(|&i| hit[i]).collect();
        if idx.is_empty() {
            return Err(Error::Mapping {
                file: self.name.clone(),
                message: format!("no {role} columns are mapped"),
            });
        }
        Ok(idx)
    }

    /// The index of the column named exactly `name` (or, if none is, the one column that
    /// matches it ignoring case); an error names the role and the first few columns.
    pub fn column(&self, name: &str, role: &str) -> Result<usize> {
        let exact = self.by_name.get(&name.to_lowercase()).and_then(|idx| {
            idx.iter()
                .find(|&&i| self.header[i] == name)
                .or((idx.len() == 1).then(|| &idx[0]))
        });
        exact.copied().ok_or_else(|| Error::Mapping {
            file: self.name.clone(),
            message: format!(
                "has no {role} column '{name}' (columns: {})",
                list_names(&self.header)
            ),
        })
    }

    /// The numeric columns `idx` as T × k row-major; the first blank, NaN, Inf or
    /// non-numeric cell is an error naming its row and column.
    pub fn matrix(&self, idx: &[usize]) -> Result<Vec<f64>> {
        let t = self.rows();
        let mut cols = Vec::with_capacity(idx.len());
        for &c in idx {
            match &self.columns[c] {
                Column::Numeric { values, bad } => {
                    if let Some((r, msg)) = bad {
                        return Err(self.cell_error(*r, c, msg));
                    }
                    if values.len() != t {
                        return Err(self.cell_error(
                            values.len().min(t.saturating_sub(1)),
                            c,
                            "is missing",
                        ));
                    }
                    cols.push(values.as_slice());
                }
                Column::Text { text, ends } => {
                    let cell = Column::text_cell(text, ends, 0);
                    return Err(self.cell_error(
                        0,
                        c,
                        &format!("'{}' is not a number", shown(cell)),
                    ));
                }
            }
        }
        let k = idx.len();
        let mut out = vec![0.0; t * k];
        for (j, col) in cols.iter().enumerate() {
            for (r, v) in col.iter().enumerate() {
                out[r * k + j] = *v;
            }
        }
        Ok(out)
    }

    /// Terrain labels of column `c`.
    pub fn terrain(&self, c: usize) -> Result<Vec<Terrain>> {
        let parse = |r: usize, s: &str| {
            Terrain::parse(s).ok_or_else(|| {
                self.cell_error(
                    r,
                    c,
                    &format!(
                        "'{}' is not a terrain (flat, uphill, downhill, or 0, 0.5, 1)",
                        shown(s)
                    ),
                )
            })
        };
        let col = &self.columns[c];
        if col.len() != self.rows() {
            return Err(self.cell_error(col.len(), c, "is missing"));
        }
        match col {
            Column::Text { text, ends } => (0..ends.len())
                .map(|r| parse(r, Column::text_cell(text, ends, r)))
                .collect(),
            Column::Numeric { values, bad } => {
                if let Some((r, msg)) = bad {
                    return Err(self.cell_error(*r, c, msg));
                }
                values
                    .iter()
                    .enumerate()
                    .map(|(r, v)| parse(r, &v.to_string()))
                    .collect()
            }
        }
    }

    fn cell_error(&self, record: usize, c: usize, msg: &str) -> Error {
        Error::Cell {
            file: self.name.clone(),
            row: self.lines.get(record).copied().unwrap_or(record as u32 + 2) as usize,
            column: self.header.get(c).cloned().unwrap_or_default(),
            message: msg.to_string(),
        }
    }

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
        })
    }
}

/// How many times `b` occurs in `bytes`.
fn bytecount(bytes: &[u8], b: u8) -> usize {
    bytes.iter().filter(|&&x| x == b).count()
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
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(name: &str, text: &str) -> String {
        Table::parse(name, text.as_bytes()).unwrap_err().to_string()
    }

    #[test]
    fn parses_delimiters_bom_crlf_quotes() {
        for text in [
            "a,b,\"c\"\n1,2,3\n4,5,6\n",
            "\u{feff}a;b;c\r\n1;2;3\r\n4;5;6\r\n",
            "a\tb\tc\n1\t2\t3\n4\t5\t6",
            "\"a\",\"b\",c\n\"1\",2,3\n4,\"5\",6\n\n",
        ] {
            let t = Table::parse("x.csv", text.as_bytes()).unwrap();
            assert_eq!(t.header(), ["a", "b", "c"]);
            assert_eq!(t.rows(), 2);
            assert_eq!(t.matrix(&[0, 2]).unwrap(), vec![1.0, 3.0, 4.0, 6.0]);
        }
    }

    #[test]
    fn bad_cells_name_file_row_and_column() {
        let t = Table::parse("log.csv", b"t,tau,grf\n0,1,2\n1,NaN,3\n2,,4\n").unwrap();
        let e = t.matrix(&[1]).unwrap_err().to_string();
        assert_eq!(
            e,
            "log.csv: row 3, column 'tau': NaN is not a finite number"
        );
        let t = Table::parse("log.csv", b"t,tau,grf\n0,1,2\n1,1,\n").unwrap();
        assert_eq!(
            t.matrix(&[2]).unwrap_err().to_string(),
            "log.csv: row 3, column 'grf': is blank"
        );
        let t = Table::parse("log.csv", b"t,tau\n0,1\n1,abc\n2,inf\n").unwrap();
        assert!(
            t.matrix(&[1])
                .unwrap_err()
                .to_string()
                .contains("row 3, column 'tau': 'abc'")
        );
        // An unmapped bad column is no error.
        assert_eq!(t.matrix(&[0]).unwrap(), vec![0.0, 1.0, 2.0]);
    }

    #[test]
    fn a_built_table_is_the_parsed_one_and_checks_what_csv_checks() {
        let header = || vec!["t".to_string(), "tau".to_string(), "terrain".to_string()];
        let mut b = TableBuilder::new("run.bag", header(), 2).unwrap();
        b.push_cells(Some(2), ["0", "1.5", "flat"]).unwrap();
        b.push_values(Some(3), &[0.05, 1.75, 0.5]).unwrap();
        let built = b.finish().unwrap();
        let parsed =
            Table::parse("run.bag", b"t,tau,terrain\n0,1.5,flat\n0.05,1.75,0.5\n").unwrap();
        assert_eq!(built, parsed);
        // Values are checked as cells are, and named by the record's line when mapped.
        let mut b = TableBuilder::new("run.bag", header(), 0).unwrap();
        b.push_values(Some(7), &[0.0, f64::NAN, 0.5]).unwrap();
        b.push_values(None, &[0.1, 1e300, 0.5]).unwrap();
        let t = b.finish().unwrap();
        assert_eq!(
            t.matrix(&[1]).unwrap_err().to_string(),
            "run.bag: row 7, column 'tau': NaN is not a finite number"
        );
        // A record of the wrong width, a bad header, an empty table: errors, not panics.
        let mut b = TableBuilder::new("run.bag", header(), 0).unwrap();
        let e = b.push_values(Some(4), &[1.0]).unwrap_err().to_string();
        assert_eq!(e, "run.bag: row 4 has 1 fields, the header has 3");
        let e = b.push_cells(None, ["1", "2"]).unwrap_err().to_string();
        assert_eq!(e, "run.bag: row 2 has 2 fields, the header has 3");
        assert_eq!(
            b.finish().unwrap_err().to_string(),
            "run.bag: has a header but no data rows"
        );
        let twice = vec!["a".to_string(), "a".to_string()];
        assert!(
            TableBuilder::new("x", twice, 0)
                .unwrap_err()
                .to_string()
                .contains("column name 'a' appears twice")
        );
        let wide = (0..=COLUMNS).map(|i| format!("c{i}")).collect();
        assert!(
            TableBuilder::new("x", wide, 0)
                .unwrap_err()
                .to_string()
                .contains(&format!("a log may have at most {COLUMNS}"))
        );
    }

    #[test]
    fn whole_file_problems_are_clear() {
        assert_eq!(err("e.csv", ""), "e.csv: is empty");
        // Found by `make fuzz` (parse_log): two BOMs leave the csv crate an empty header.
        assert_eq!(
            err("b.csv", "\u{feff}\u{feff}"),
            "b.csv: row 1: the header has no columns"
        );
        assert_eq!(err("e.csv", " \n\n"), "e.csv: is empty");
        assert_eq!(
            err("h.csv", "a,b\n"),
            "h.csv: has a header but no data rows"
        );
        assert_eq!(
            err("r.csv", "a,b\n1,2\n3\n"),
            "r.csv: row 3 has 1 fields, the header has 2"
        );
        assert!(err("d.csv", "a,a\n1,2\n").contains("'a' appears twice"));
        assert!(err("n.csv", "a,,b\n1,2,3\n").contains("column 2 has no name"));
        assert!(
            Table::parse("u.csv", b"a,b\n1,\xff\n")
                .unwrap_err()
                .to_string()
                .contains("row 2 is not valid UTF-8")
        );
    }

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
    fn comment_lines_and_a_units_row_are_skipped_and_said() {
        let text = "# robot: go1\n# rate: 20 Hz\nt,FL_knee_tau,terrain\ns,N·m,\n0.05,1.5,flat\n# a pause\n0.10,2.5,flat\n";
        let t = Table::parse("real.csv", text.as_bytes()).unwrap();
        assert_eq!(t.header(), ["t", "FL_knee_tau", "terrain"]);
        assert_eq!(t.rows(), 2);
        assert_eq!(t.matrix(&[1]).unwrap(), [1.5, 2.5]);
        assert_eq!(
            t.notes(),
            [
                "skipped 3 comment lines (starting with '#')",
                "skipped row 4 as a units row (s, N·m, )"
            ]
        );
        // Rows keep their lines in the file: an error names the line a person sees.
        let bad = text.replace("0.10,2.5", "0.10,x");
        let e = Table::parse("real.csv", bad.as_bytes())
            .unwrap()
            .matrix(&[1])
            .unwrap_err()
            .to_string();
        assert!(e.contains("row 7"), "{e}");
        // The same with CRLF line ends.
        let crlf = text.replace('\n', "\r\n");
        let t = Table::parse("real.csv", crlf.as_bytes()).unwrap();
        assert_eq!(t.notes()[1], "skipped row 4 as a units row (s, N·m, )");
        // And a malformed row after a comment line.
        let short = text.replace("0.10,2.5,flat", "0.10,2.5");
        let e = Table::parse("real.csv", short.as_bytes())
            .unwrap_err()
            .to_string();
        assert!(e.contains("row 7 has 2 fields"), "{e}");
    }

    #[test]
    fn a_log_at_another_rate_is_resampled_by_its_time_column_run_by_run() {
        // 100 Hz, linear between 20 Hz knots; two runs by a trial column; a text column and
        // a contact flag that must be held.
        let mut csv = String::from("trial,t,tau,FL_contact,ground\n");
        for (trial, n) in [("a", 41), ("b", 21)] {
            for k in 0..n {
                let t = k as f64 * 0.01;
                let knot = (k / 5) as f64;
                let tau = knot + (k % 5) as f64 / 5.0;
                let contact = u8::from((k / 10) % 2 == 1);
                let ground = if k < 20 { "flat" } else { "uphill" };
                csv += &format!("{trial},{t:.2},{tau},{contact},{ground}\n");
            }
        }
        let t = Table::parse("fast.csv", csv.as_bytes()).unwrap();
        assert!((t.time_rate().unwrap() - 100.0).abs() < 1e-6);
        let r = t.resampled(20.0).unwrap();
        assert_eq!(r.rows(), 9 + 5);
        assert_eq!(r.runs(), [0..9, 9..14]);
        assert!((r.time_rate().unwrap() - 20.0).abs() < 1e-6);
        let tau = r.matrix(&[2]).unwrap();
        for (k, v) in tau[..9].iter().enumerate() {
            assert!((v - k as f64).abs() < 1e-9, "row {k}: {v}");
        }
        let contact = r.matrix(&[3]).unwrap();
        assert_eq!(&contact[..5], &[0.0, 0.0, 1.0, 1.0, 0.0]);
        assert_eq!(r.terrain(4).unwrap()[3], Terrain::Flat);
        assert_eq!(r.terrain(4).unwrap()[4], Terrain::Uphill);
        assert!(
            r.notes()
                .last()
                .unwrap()
                .contains("resampled from 100.0 Hz (its t column) to 20 Hz: 14 rows")
        );
        // What every reader does with it: the session's and the CLI's entry point.
        use crate::data::read::read_table;
        let read = read_table("fast.csv", csv.as_bytes(), 20.0).unwrap();
        assert_eq!(read.rows(), 14);
        let slow = read_table("slow.csv", b"t,tau\n0,1\n0.1,2\n0.2,3\n", 20.0).unwrap();
        assert_eq!(slow.rows(), 3);
        assert!(
            slow.notes()[0].contains(
                "read a row a sample, though its time column says 10.000 Hz, slower than the 20 Hz"
            ),
            "{:?}",
            slow.notes()
        );
        let ms = read_table("ms.csv", b"t,tau\n0,1\n50,2\n100,3\n", 20.0).unwrap();
        assert_eq!(ms.rows(), 3);
        assert!(
            ms.notes()[0].contains("0.020 Hz, more than 50 times off 20 Hz: is it in seconds?"),
            "{:?}",
            ms.notes()
        );
        let fastest = read_table("us.csv", b"t,tau\n0,1\n0.00001,2\n0.00002,3\n", 20.0).unwrap();
        assert!(
            fastest.notes()[0].contains("more than 50 times off 20 Hz"),
            "{:?}",
            fastest.notes()
        );
        let at = read_table("at.csv", b"t,tau\n0,1\n0.0501,2\n0.1,3\n", 20.0).unwrap();
        assert!(at.notes().is_empty());
        // No time column, or one that would give more rows than a log may have.
        let bare = Table::parse("bare.csv", b"tau\n1\n2\n").unwrap();
        assert!(
            bare.resampled(20.0)
                .unwrap_err()
                .to_string()
                .contains("has no time column")
        );
        let ms = Table::parse("ms.csv", b"t,tau\n0,1\n50000000,2\n").unwrap();
        let e = ms.resampled(20.0).unwrap_err().to_string();
        assert!(e.contains("is 't' in seconds?"), "{e}");
    }

    #[test]
    fn runs_start_where_the_run_column_changes_or_time_jumps_back() {
        let by_column = Table::parse(
            "trials.csv",
            b"trial,t,tau\na,0.0,1\na,0.05,2\nb,0.0,3\nb,0.05,4\nb,0.10,5\n",
        )
        .unwrap();
        assert_eq!(by_column.runs(), [0..2, 2..5]);
        let numbered = Table::parse("runs.csv", b"run_id,tau\n1,1\n1,2\n2,3\n3,4\n3,5\n").unwrap();
        assert_eq!(numbered.runs(), [0..2, 2..3, 3..5]);
        let by_time =
            Table::parse("t.csv", b"time,tau\n0.0,1\n0.05,2\n0.10,3\n0.0,4\n0.05,x\n").unwrap();
        assert_eq!(by_time.runs(), [0..3, 3..5]);
        // Jitter in the stamps is no restart.
        let jitter = Table::parse(
            "j.csv",
            b"t,tau\n0.0,1\n0.05,2\n0.0999,3\n0.0998,4\n0.15,5\n",
        )
        .unwrap();
        assert_eq!(jitter.runs().len(), 1);
        let runs = by_time.split_runs();
        assert_eq!(runs.len(), 2);
        assert_eq!(runs[1].name(), "t.csv · run 2");
        assert_eq!(runs[1].rows(), 2);
        assert_eq!(runs[0].matrix(&[1]).unwrap(), [1.0, 2.0, 3.0]);
        assert!(runs[1].notes()[0].starts_with("run 2 of 2 in t.csv (rows 4 to 5"));
        // A bad cell of run 2 is still an error there, naming its line in the file.
        let e = runs[1].matrix(&[1]).unwrap_err().to_string();
        assert!(e.contains("row 6") && e.contains("'x'"), "{e}");
        // One run: the table as it was.
        let one = Table::parse("one.csv", b"t,tau\n0,1\n0.05,2\n").unwrap();
        assert_eq!(one.split_runs()[0].name(), "one.csv");
    }

    #[test]
    fn a_first_row_of_text_is_data_when_the_next_is_text_too() {
        let t = Table::parse("labels.csv", b"terrain\nflat\nuphill\n").unwrap();
        assert_eq!(t.rows(), 2);
        assert!(t.notes().is_empty());
        // And a one-row file of text stays one row.
        assert_eq!(Table::parse("one.csv", b"a,b\nx,y\n").unwrap().rows(), 1);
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
}

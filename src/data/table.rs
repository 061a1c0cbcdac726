//! The table every log format reads into: its header, numeric and text columns, the line
//! each record came from and what the reader said; and [`TableBuilder`], the one way a
//! reader makes one, so that every format gets the same budgets, column kinds and errors.
//! Formats ([`super::csv`], [`super::bag`]) depend on this module and on nothing else of
//! each other.

use std::collections::{HashMap, HashSet};

use wildmatch::WildMatch;

use super::terrain::Terrain;
use crate::error::{Error, Place, Result};
use crate::limits::{self, CELLS, COLUMNS, LOG_BYTES, MAGNITUDE, list_names};

/// Column names (any case) of a log's time: where it jumps back, a new run starts.
pub const TIME_COLUMNS: &[&str] = &["t", "time", "timestamp", "stamp", "time_s", "seconds"];

/// Whether `name` names a log's time ([`TIME_COLUMNS`], any case).
pub fn is_time_column(name: &str) -> bool {
    TIME_COLUMNS.iter().any(|n| name.eq_ignore_ascii_case(n))
}

/// One column of a parsed log.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Column {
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
    pub(super) fn text_cell<'a>(text: &'a str, ends: &[u32], r: usize) -> &'a str {
        let a = if r == 0 { 0 } else { ends[r - 1] as usize };
        let b = ends.get(r).map_or(a, |&e| e as usize);
        &text[a..b]
    }

    pub(super) fn len(&self) -> usize {
        match self {
            Column::Numeric { values, .. } => values.len(),
            Column::Text { ends, .. } => ends.len(),
        }
    }
}

/// A log's header and columns, not yet mapped: what every reader (CSV, a ROS 2 bag) builds
/// through a [`TableBuilder`].
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub(super) name: String,
    pub(super) header: Vec<String>,
    pub(super) columns: Vec<Column>,
    /// 1-based file line of each record.
    pub(super) lines: Vec<u32>,
    /// Column indices by lower-cased name, for exact-name lookups in linear time.
    pub(super) by_name: HashMap<String, Vec<usize>>,
    /// What the reader skipped and why (comment lines, a units row), a sentence each.
    pub(super) notes: Vec<String>,
    /// The log file a run was cut from ([`Table::split_runs`]); `None` for a whole file.
    pub(super) source: Option<String>,
    /// Its records are samples on a time grid (a reader pushed every one with no line),
    /// not lines of a file: errors name a sample and its time, not an invented row.
    pub(super) grid: bool,
    /// Where the reader said a new run starts (a bag's gap): records, ascending, none at 0.
    /// When any, they are the runs ([`Table::runs`]).
    pub(super) run_starts: Vec<usize>,
}

/// A cell as messages show it: at most 40 characters.
pub(super) fn shown(cell: &str) -> String {
    let mut it = cell.chars();
    let head: String = it.by_ref().take(40).collect();
    if it.next().is_some() {
        format!("{head}…")
    } else {
        head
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

/// One cell of a record pushed by a reader: a decoded number, or text as the file had it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cell<'a> {
    /// A number (checked as a CSV cell is: finite, within [`MAGNITUDE`]).
    Number(f64),
    /// Text, trimmed; a number if it parses as one.
    Text(&'a str),
}

/// Builds a [`Table`] one record at a time: what a reader of a log format pushes, so that
/// every format gets the same budgets ([`crate::limits`]), column kinds (a column whose
/// first cell is not a number is text) and errors naming file, row and column as CSV.
///
/// ```
/// use echoleg::data::table::TableBuilder;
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
    /// A record was pushed with its line: the table's records are lines of a file, not
    /// samples of a grid.
    lined: bool,
    /// Where the reader said a new run starts.
    run_starts: Vec<usize>,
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
            lined: false,
            run_starts: Vec::new(),
        })
    }

    pub(super) fn too_wide(name: &str, width: usize) -> Error {
        Error::File {
            file: name.to_string(),
            message: format!("row 1 has {width} columns; a log may have at most {COLUMNS}"),
        }
    }

    /// Number of columns.
    pub fn width(&self) -> usize {
        self.header.len()
    }

    /// Starts record r at source line `line` (1-based; the header is line 1; `None`: a
    /// sample of a grid, kept as r + 2), after checking its width and the row budget.
    fn start(&mut self, line: Option<u32>, cells: usize) -> Result<()> {
        let (r, width) = (self.lines.len(), self.width());
        self.lined |= line.is_some();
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
        self.push_row(line, cells.clone().count(), cells.map(Cell::Text))
    }

    /// Adds one record of numbers (a binary format's decoded values): each is checked as a
    /// CSV cell is (finite, within [`MAGNITUDE`]); a text column gets the number's text.
    pub fn push_values(&mut self, line: Option<u32>, values: &[f64]) -> Result<()> {
        self.push_row(line, values.len(), values.iter().map(|&v| Cell::Number(v)))
    }

    /// Adds one record of `width` cells, each a number or text: what a reader that has both
    /// pushes (a resampled log's interpolated numbers beside its held labels), so that no
    /// number is written as text to be parsed back. A column's kind is its first cell's: text
    /// that is not a number makes a text column.
    pub fn push_row<'a>(
        &mut self,
        line: Option<u32>,
        width: usize,
        cells: impl IntoIterator<Item = Cell<'a>>,
    ) -> Result<()> {
        self.start(line, width)?;
        let (r, capacity) = (self.lines.len() - 1, self.capacity);
        for (col, cell) in self.columns.iter_mut().zip(cells) {
            let (value, text) = match cell {
                Cell::Number(v) => (Ok(v), None),
                Cell::Text(s) => {
                    let s = s.trim();
                    (s.parse::<f64>(), Some(s))
                }
            };
            let col = col.get_or_insert_with(|| match (&value, text) {
                (Err(_), Some(s)) if !s.is_empty() => Column::Text {
                    text: String::new(),
                    ends: Vec::with_capacity(capacity),
                },
                _ => Column::Numeric {
                    values: Vec::with_capacity(capacity),
                    bad: None,
                },
            });
            match col {
                Column::Text { text: buf, ends } => {
                    match (text, &value) {
                        (Some(s), _) => buf.push_str(s),
                        (None, Ok(v)) => buf.push_str(&v.to_string()),
                        (None, Err(_)) => {}
                    }
                    ends.push(buf.len() as u32);
                }
                Column::Numeric { values, bad } => match number(text.unwrap_or(""), &value) {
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

    /// Starts a new run at the next record (a reader that knows where its log breaks, as a
    /// bag at a gap in its messages); nothing before the first record.
    pub fn start_run(&mut self) {
        let r = self.lines.len();
        if r > 0 && self.run_starts.last() != Some(&r) {
            self.run_starts.push(r);
        }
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
            grid: !self.lined,
            run_starts: self.run_starts,
        })
    }
}

impl Table {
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

    pub(super) fn cell_error(&self, record: usize, c: usize, msg: &str) -> Error {
        let place = if self.grid {
            let seconds = self.time_column().map(|(_, t, _)| t.get(record).copied());
            Place::Sample {
                index: record + 1,
                seconds: seconds.flatten().filter(|s| s.is_finite()),
            }
        } else {
            let line = self.lines.get(record).copied();
            Place::Row(line.map_or(record + 2, |l| l as usize))
        };
        Error::Cell {
            file: self.name.clone(),
            place,
            column: self.header.get(c).cloned().unwrap_or_default(),
            message: msg.to_string(),
        }
    }

    /// The log's time column: the first column named as one ([`TIME_COLUMNS`], any case),
    /// when it holds numbers: its index, its values, and whether every cell was a number
    /// (a bad cell reads NaN). Runs are cut by it; resampling needs it clean.
    pub(super) fn time_column(&self) -> Option<(usize, &[f64], bool)> {
        let c = self.header.iter().position(|h| is_time_column(h))?;
        match &self.columns[c] {
            Column::Numeric { values, bad } => Some((c, values.as_slice(), bad.is_none())),
            Column::Text { .. } => None,
        }
    }

    /// [`Table::time_column`] when every cell of it is a number.
    pub(super) fn clean_time_column(&self) -> Option<(usize, &[f64])> {
        self.time_column()
            .and_then(|(c, t, clean)| clean.then_some((c, t)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
        // Records with no line are samples of a grid: named by sample and time, not by a
        // row no file has.
        let mut b = TableBuilder::new("run.bag", header(), 0).unwrap();
        b.push_values(None, &[0.0, 1.0, 0.5]).unwrap();
        b.push_values(None, &[0.05, f64::NAN, 0.5]).unwrap();
        let t = b.finish().unwrap();
        assert_eq!(
            t.matrix(&[1]).unwrap_err().to_string(),
            "run.bag: sample 2 (t = 0.050 s), column 'tau': NaN is not a finite number"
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
}

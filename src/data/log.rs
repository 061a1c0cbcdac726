//! Gait-log import: any CSV with a header, turned into input and target matrices by a
//! [`ColumnMapping`]. Parsing is done by the `csv` crate (quotes, CRLF, ragged rows);
//! this module adds delimiter sniffing, BOM removal and errors that name the file, the
//! row (1-based line, header = 1) and the column.

use serde::{Deserialize, Serialize};
use wildmatch::WildMatch;

use crate::error::{Error, Result};

/// Largest log accepted, in bytes.
pub const MAX_BYTES: usize = 256 * 1024 * 1024;

/// Terrain classes and their readout targets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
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
    /// A column whose first cell is not a number (labels, notes): kept as text.
    Text(Vec<String>),
}

/// A parsed CSV log: header and columns, not yet mapped.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    name: String,
    header: Vec<String>,
    columns: Vec<Column>,
    /// 1-based file line of each record.
    lines: Vec<u32>,
}

fn sniff_delimiter(text: &str) -> u8 {
    let first = text.lines().next().unwrap_or("");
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

fn csv_error(file: &str, e: &csv::Error) -> Error {
    let row = e.position().map(|p| p.line() as usize);
    let message = match e.kind() {
        csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => {
            format!("has {len} fields, the header has {expected_len}")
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

/// Refuses a log of more than [`MAX_BYTES`] by name, before it is read: the page asks this
/// of a file's size so that it need not copy a file it would refuse.
pub fn check_size(name: &str, bytes: u64) -> Result<()> {
    if bytes > MAX_BYTES as u64 {
        return Err(Error::File {
            file: name.to_string(),
            message: format!(
                "is larger than the {} MB a log may have ({bytes} bytes)",
                MAX_BYTES / (1024 * 1024)
            ),
        });
    }
    Ok(())
}

impl Table {
    /// Parses CSV bytes. `name` is used in every error message.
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
            .from_reader(text.as_bytes());
        let header: Vec<String> = rdr
            .headers()
            .map_err(|e| csv_error(name, &e))?
            .iter()
            .map(|h| h.trim().to_string())
            .collect();
        for (i, h) in header.iter().enumerate() {
            if h.is_empty() {
                return Err(Error::File {
                    file,
                    message: format!("row 1: column {} has no name in the header", i + 1),
                });
            }
            if header[..i].contains(h) {
                return Err(Error::File {
                    file,
                    message: format!("row 1: column name '{h}' appears twice in the header"),
                });
            }
        }
        let mut columns: Vec<Option<Column>> = vec![None; header.len()];
        let mut lines = Vec::new();
        let mut record = csv::StringRecord::new();
        loop {
            match rdr.read_record(&mut record) {
                Ok(false) => break,
                Ok(true) => {}
                Err(e) => return Err(csv_error(name, &e)),
            }
            // A trailing blank line in a one-column file reads as a record with one empty field.
            if record.len() == 1 && record[0].trim().is_empty() && header.len() > 1 {
                continue;
            }
            let r = lines.len();
            lines.push(
                record
                    .position()
                    .map(|p| p.line() as u32)
                    .unwrap_or(r as u32 + 2),
            );
            for (c, cell) in record.iter().enumerate() {
                let cell = cell.trim();
                let parsed = cell.parse::<f64>();
                let col = columns[c].get_or_insert_with(|| match parsed {
                    Err(_) if !cell.is_empty() => Column::Text(Vec::new()),
                    _ => Column::Numeric {
                        values: Vec::new(),
                        bad: None,
                    },
                });
                match col {
                    Column::Text(v) => v.push(cell.to_string()),
                    Column::Numeric { values, bad } => {
                        let v = match &parsed {
                            Ok(v) if v.is_finite() => *v,
                            Ok(v) => {
                                bad.get_or_insert((r, format!("{v} is not a finite number")));
                                f64::NAN
                            }
                            Err(_) if cell.is_empty() => {
                                bad.get_or_insert((r, "is blank".into()));
                                f64::NAN
                            }
                            Err(_) => {
                                bad.get_or_insert((r, format!("'{cell}' is not a number")));
                                f64::NAN
                            }
                        };
                        values.push(v);
                    }
                }
            }
        }
        if lines.is_empty() {
            return Err(Error::File {
                file,
                message: "has a header but no data rows".into(),
            });
        }
        let columns = columns
            .into_iter()
            .map(|c| {
                c.unwrap_or(Column::Numeric {
                    values: Vec::new(),
                    bad: None,
                })
            })
            .collect();
        Ok(Table {
            name: file,
            header,
            columns,
            lines,
        })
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
    /// file order. A pattern that matches nothing is an error.
    pub fn resolve(&self, patterns: &[String], role: &str) -> Result<Vec<usize>> {
        let mut hit = vec![false; self.header.len()];
        for p in patterns {
            let p = p.trim();
            if p.is_empty() {
                continue;
            }
            let m = WildMatch::new_case_insensitive(p);
            let mut any = false;
            for (i, h) in self.header.iter().enumerate() {
                if m.matches(h) {
                    hit[i] = true;
                    any = true;
                }
            }
            if !any {
                return Err(Error::Mapping {
                    file: self.name.clone(),
                    message: format!(
                        "{role} column '{p}' is not in the header (columns: {})",
                        self.header.join(", ")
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
                Column::Text(v) => {
                    let cell = v.first().map(String::as_str).unwrap_or("");
                    return Err(self.cell_error(0, c, &format!("'{cell}' is not a number")));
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
                    &format!("'{s}' is not a terrain (flat, uphill, downhill, or 0, 0.5, 1)"),
                )
            })
        };
        match &self.columns[c] {
            Column::Text(v) => v.iter().enumerate().map(|(r, s)| parse(r, s)).collect(),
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
        if let Some(&c) = inputs.iter().find(|c| targets.contains(c)) {
            return Err(Error::Mapping {
                file: self.name.clone(),
                message: format!(
                    "column '{}' is mapped as both input and target",
                    self.header[c]
                ),
            });
        }
        let terrain = match mapping.terrain.as_deref().map(str::trim) {
            None | Some("") => None,
            Some(t) => {
                let idx = self.resolve(&[t.to_string()], "terrain")?;
                Some(self.terrain(idx[0])?)
            }
        };
        let names = |idx: &[usize]| idx.iter().map(|&i| self.header[i].clone()).collect();
        Ok(Dataset {
            name: self.name.clone(),
            input_names: names(&inputs),
            target_names: names(&targets),
            inputs: self.matrix(&inputs)?,
            targets: self.matrix(&targets)?,
            terrain,
        })
    }
}

/// Which columns are inputs, which are targets, which (if any) holds the terrain label.
/// Entries are column names or globs (`*_knee_tau`), case-insensitive.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, Default)]
pub struct ColumnMapping {
    /// Input columns.
    pub inputs: Vec<String>,
    /// Target columns.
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
    fn whole_file_problems_are_clear() {
        assert_eq!(err("e.csv", ""), "e.csv: is empty");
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

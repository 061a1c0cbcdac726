//! The CSV reader: any CSV with a header, read into a [`Table`]. Parsing is done by the
//! `csv` crate (quotes, CRLF, ragged rows); this module adds delimiter sniffing, BOM
//! removal, comment lines and a units row skipped and said, and errors that name the file,
//! the row (1-based line, header = 1) and the column.

use super::table::{Table, TableBuilder, check_size, shown};
use crate::error::{Error, Result};
use crate::limits::COLUMNS;

/// The byte that starts a comment line, before or among the records.
const COMMENT: u8 = b'#';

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

/// How many times `b` occurs in `bytes`.
fn bytecount(bytes: &[u8], b: u8) -> usize {
    bytes.iter().filter(|&&x| x == b).count()
}

/// The table of CSV bytes; see [`Table::parse`].
pub fn read(name: &str, bytes: &[u8]) -> Result<Table> {
    Table::parse(name, bytes)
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
}

/// Most bytes a line of a streamed CSV may have before its end comes: a row of
/// [`COLUMNS`] numbers is far shorter.
pub const LINE_BYTES: usize = 1024 * 1024;

/// A CSV that arrives a piece at a time (a microcontroller's lines over a serial port): the
/// first line that is neither blank nor a comment is the header (its delimiter sniffed as a
/// log's is), every later line a record parsed by the same `csv` crate, each cell a number
/// or NaN. A line that is not CSV or has another count of cells than the header is an
/// error naming the stream and the line; the lines after it still read.
#[derive(Debug, Clone)]
pub struct CsvLines {
    name: String,
    header: Option<Vec<String>>,
    delimiter: u8,
    partial: String,
    line: u32,
}

/// One record of a [`CsvLines`]: its 1-based line and each header's value.
pub type CsvRecord = (u32, Vec<f64>);

impl CsvLines {
    /// A stream named `name` in errors, before its header.
    pub fn new(name: &str) -> Self {
        Self {
            name: name.to_string(),
            header: None,
            delimiter: b',',
            partial: String::new(),
            line: 0,
        }
    }

    /// The stream's name in errors.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The header, once its line came.
    pub fn header(&self) -> Option<&[String]> {
        self.header.as_deref()
    }

    /// Reads `chunk`: the records its complete lines hold, in order, and an error for each
    /// line that does not read (the others are kept).
    pub fn push(&mut self, chunk: &str) -> (Vec<CsvRecord>, Vec<Error>) {
        let (mut records, mut errors) = (Vec::new(), Vec::new());
        self.partial.push_str(chunk);
        while let Some(end) = self.partial.find('\n') {
            let line: String = self.partial.drain(..=end).collect();
            self.line = self.line.saturating_add(1);
            match self.line_of(line.trim_end_matches(['\n', '\r'])) {
                Ok(Some(r)) => records.push((self.line, r)),
                Ok(None) => {}
                Err(e) => errors.push(e),
            }
        }
        if self.partial.len() > LINE_BYTES {
            self.partial.clear();
            errors.push(Error::File {
                file: self.name.clone(),
                message: format!(
                    "line {} runs past {} MiB without an end; it is dropped",
                    self.line + 1,
                    LINE_BYTES / (1024 * 1024)
                ),
            });
        }
        (records, errors)
    }

    fn line_of(&mut self, text: &str) -> Result<Option<Vec<f64>>> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        if text.trim().is_empty() || text.as_bytes().starts_with(&[COMMENT]) {
            return Ok(None);
        }
        let delimiter = match &self.header {
            Some(_) => self.delimiter,
            None => sniff_delimiter(text),
        };
        let mut rdr = csv::ReaderBuilder::new()
            .delimiter(delimiter)
            .has_headers(false)
            .flexible(true)
            .from_reader(text.as_bytes());
        let mut record = csv::StringRecord::new();
        let at = |message: String| Error::File {
            file: self.name.clone(),
            message: format!("line {}: {message}", self.line),
        };
        rdr.read_record(&mut record)
            .map_err(|e| at(format!("is not CSV ({e})")))?;
        let Some(header) = &self.header else {
            if record.len() > COLUMNS {
                return Err(at(format!(
                    "has {} columns, more than the {COLUMNS} a log may have",
                    record.len()
                )));
            }
            self.header = Some(record.iter().map(|h| h.trim().to_string()).collect());
            self.delimiter = delimiter;
            return Ok(None);
        };
        if record.len() != header.len() {
            return Err(at(format!(
                "has {} cells where the header has {}",
                record.len(),
                header.len()
            )));
        }
        // A cell that is not a number (a label, a status word) is NaN: only the columns a
        // model reads must be numbers, and their reader says so by name.
        Ok(Some(
            record
                .iter()
                .map(|cell| {
                    cell.trim()
                        .parse::<f64>()
                        .ok()
                        .filter(|v| v.is_finite() && v.abs() <= crate::limits::MAGNITUDE)
                        .unwrap_or(f64::NAN)
                })
                .collect(),
        ))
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
    fn a_first_row_of_text_is_data_when_the_next_is_text_too() {
        let t = Table::parse("labels.csv", b"terrain\nflat\nuphill\n").unwrap();
        assert_eq!(t.rows(), 2);
        assert!(t.notes().is_empty());
        // And a one-row file of text stays one row.
        assert_eq!(Table::parse("one.csv", b"a,b\nx,y\n").unwrap().rows(), 1);
    }

    #[test]
    fn a_streamed_csv_reads_its_lines_as_they_complete_and_names_a_bad_one() {
        let mut lines = CsvLines::new("serial");
        let (r, e) = lines.push("# booted\nt;a_tau;");
        assert!(r.is_empty() && e.is_empty());
        assert_eq!(lines.header(), None);
        let (r, e) = lines.push("b_tau\r\n0;1.5;2\n0.05;1.");
        assert!(e.is_empty(), "{e:?}");
        assert_eq!(lines.header().unwrap(), ["t", "a_tau", "b_tau"]);
        assert_eq!(r, vec![(3, vec![0.0, 1.5, 2.0])]);
        let (r, e) = lines.push("75;2.5\n0.1;x;3\n0.1;1\n0.15;1;1\n");
        assert_eq!(r.len(), 3);
        assert_eq!(r[0], (4, vec![0.05, 1.75, 2.5]));
        assert_eq!(r[1].0, 5);
        assert!(r[1].1[1].is_nan(), "a cell that is no number is NaN");
        assert_eq!(r[2], (7, vec![0.15, 1.0, 1.0]));
        let msgs: Vec<String> = e.iter().map(ToString::to_string).collect();
        assert_eq!(msgs.len(), 1, "{msgs:?}");
        let said = &msgs[0];
        assert!(said.contains("serial") && said.contains("line 6"), "{said}");
        assert!(said.contains("2 cells where the header has 3"), "{said}");
        // A line that never ends is dropped at its limit, not kept growing.
        let (_, e) = lines.push(&"9".repeat(LINE_BYTES + 1));
        assert!(e[0].to_string().contains("without an end"), "{}", e[0]);
        let (r, e) = lines.push("\n0.2;1;2\n");
        assert_eq!(e.len(), 0);
        assert_eq!(r, vec![(9, vec![0.2, 1.0, 2.0])]);
    }
}

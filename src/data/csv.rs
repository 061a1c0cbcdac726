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
}

//! The runs of a log (a run column's changes, or time jumping back) and a log brought to
//! another rate by its time column, run by run.

use super::resample;
use super::table::{Cell, Column, TIME_COLUMNS, Table, TableBuilder};
use crate::error::{Error, Result};
use crate::limits::{self, CELLS};

/// Column names (any case) whose change of value starts a new run of a log.
pub const RUN_COLUMNS: &[&str] = &[
    "run",
    "trial",
    "episode",
    "run_id",
    "trial_id",
    "episode_id",
];

impl Table {
    /// Where each run of the log starts and ends, when it holds several: where its reader
    /// said so (a bag cut at a gap, [`TableBuilder::start_run`]); else a run column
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
        let starts: Vec<usize> = if !self.run_starts.is_empty() {
            // The reader knew where the log breaks.
            self.run_starts.iter().copied().filter(|&s| s < n).collect()
        } else if let Some(c) = find(RUN_COLUMNS) {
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
                let cells = (0..width).map(|c| match (&series[c], &self.columns[c]) {
                    _ if c == tc => Cell::Number(at),
                    (Some(v), _) => {
                        Cell::Number(resample::at(&times, v, &mut cursors[c], at, holds[c]))
                    }
                    (None, Column::Text { text, ends }) => {
                        Cell::Text(Column::text_cell(text, ends, rows[held]))
                    }
                    (None, Column::Numeric { .. }) => Cell::Text(""),
                });
                b.push_row(None, width, cells)?;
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
                    "took run {} of {count} in {} (rows {} to {} of the file's data)",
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
            grid: self.grid,
            run_starts: Vec::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::terrain::Terrain;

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
        assert!(runs[1].notes()[0].starts_with("took run 2 of 2 in t.csv (rows 4 to 5"));
        // A bad cell of run 2 is still an error there, naming its line in the file.
        let e = runs[1].matrix(&[1]).unwrap_err().to_string();
        assert!(e.contains("row 6") && e.contains("'x'"), "{e}");
        // One run: the table as it was.
        let one = Table::parse("one.csv", b"t,tau\n0,1\n0.05,2\n").unwrap();
        assert_eq!(one.split_runs()[0].name(), "one.csv");
    }

    #[test]
    fn a_bad_cell_of_a_resampled_log_is_named_by_its_sample_and_time() {
        // 40 Hz, resampled to 20 Hz: row 5 of the file (t = 0.075 s) is blank, and the
        // grid sample at 0.05 s, interpolated towards it, reads NaN.
        let mut text = "t,tau\n".to_string();
        for r in 0..40 {
            let tau = if r == 3 {
                String::new()
            } else {
                format!("{r}")
            };
            text += &format!("{},{tau}\n", r as f64 / 40.0);
        }
        let t = Table::parse("fast.csv", text.as_bytes()).unwrap();
        let e = t.matrix(&[1]).unwrap_err().to_string();
        assert_eq!(e, "fast.csv: row 5, column 'tau': is blank");
        let r = t.resampled(20.0).unwrap();
        let e = r.matrix(&[1]).unwrap_err().to_string();
        assert_eq!(
            e,
            "fast.csv: sample 2 (t = 0.050 s), column 'tau': NaN is not a finite number"
        );
    }
}

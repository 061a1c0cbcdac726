//! Any log as a [`Table`] at the model's rate: the reader chosen from the file's first
//! bytes (a ROS 2 bag by MCAP's magic, else CSV), a CSV brought to the rate. The one entry
//! point of the session and the CLI, above the formats, which know only the table: a new
//! format is added here once.

use crate::data::table::Table;
use crate::error::Result;

/// The table of a log in a format echoleg reads, the reader chosen from the bytes: a ROS 2
/// bag in MCAP ([`crate::data::bag`], resampled at `rate` Hz), else CSV, brought to `rate`
/// by [`at_rate`]. The one entry point of the session and the CLI, so that a new format is
/// added here once.
pub fn read_table(name: &str, bytes: &[u8], rate: f64) -> Result<Table> {
    if crate::data::bag::is_mcap(bytes) {
        crate::data::bag::read(name, bytes, rate)
    } else {
        at_rate(crate::data::csv::read(name, bytes)?, rate)
    }
}

/// Most times faster than the model's rate a log is resampled from: beyond, its time
/// column is more likely in other units than seconds.
const RESAMPLE_FROM_AT_MOST: f64 = 50.0;

/// A CSV log brought to the `rate` Hz the model runs at. A log whose time column says it
/// is faster (up to `RESAMPLE_FROM_AT_MOST`, 50, times) is resampled ([`Table::resampled`]);
/// one at `rate` within 1 %, or without a time column, is read as it is. A slower one, or
/// one far faster, is read a row a sample, with a note saying so: upsampling would invent
/// samples, and a time column 50 times off is likelier in milliseconds or sample counts.
pub fn at_rate(table: Table, rate: f64) -> Result<Table> {
    let Some(found) = table.time_rate() else {
        return Ok(table);
    };
    if (found - rate).abs() <= 0.01 * rate {
        return Ok(table);
    }
    if found > rate && found <= RESAMPLE_FROM_AT_MOST * rate {
        return table.resampled(rate);
    }
    let far = RESAMPLE_FROM_AT_MOST;
    let why = if found > far * rate || found * far < rate {
        format!("more than {far} times off {rate} Hz: is it in seconds?")
    } else {
        format!(
            "slower than the {rate} Hz the model runs at: resample it to {rate} Hz first, or set the rate to its own"
        )
    };
    let mut notes = table.notes().to_vec();
    notes.push(format!(
        "read a row a sample, though its time column says {found:.3} Hz, {why}"
    ));
    Ok(table.with_notes(notes))
}

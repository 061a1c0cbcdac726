//! Every budget echoleg enforces on what it is given, in one place. Each is checked before
//! the memory it bounds is allocated, and a refusal names the file and the limit. The CLI
//! and the page read these values (the page through `Workbench.limits()`), never copies.
//!
//! | Name | Value | What it bounds |
//! |---|---|---|
//! | [`LOG_BYTES`] | 256 MiB | size of one log file (after decompression) |
//! | [`MODEL_BYTES`] | 32 MiB | size of one model file |
//! | [`COLUMNS`] | 10 000 | columns in a log's header |
//! | [`CELLS`] | 32 Mi | cells (rows × columns) of one log, 8 bytes each once parsed |
//! | [`INPUTS`] | 500 | inputs of a model (mapped input columns) |
//! | [`TARGETS`] | 64 | targets of a model |
//! | [`UNITS`] | 4 000 | reservoir units N |
//! | [`STATES`] | 64 Mi | reservoir states kept by one training (Σ rows × N), 4 bytes each |
//! | [`STEPS`] | 2 000 000 | time steps of a synthetic benchmark |
//! | [`SIM_SAMPLES`] | 720 000 | samples of one simulated log (10 h at 20 Hz, about 190 MB of CSV) |
//! | [`MAGNITUDE`] | 1e15 | absolute value of any number in a log or a model file |
//! | [`NAMES_SHOWN`] | 8 | names listed in one error message before "… and N more" |
//! | [`DATASETS`] | 8 | datasets (robots' column layouts) side by side in one workbench |
//! | [`SAMPLE_RATE_MAX`] | 10 000 | Hz a ROS 2 bag may be resampled to |
//! | [`BAG_RECORD_BYTES`] | 32 MiB | one record of a bag, inflated (any message, a camera image too) |
//! | [`BAG_MESSAGE_BYTES`] | 1 MiB | one message of a type echoleg reads |
//! | [`BAG_WINDOW_BYTES`] | 32 MiB | the window of a zstd frame in a bag's chunk |
//! | [`BAG_SAMPLES`] | 16 Mi | samples a bag's columns hold before resampling, 16 bytes each |

/// Largest log accepted, in bytes (a gzip file counts what it unpacks to).
pub const LOG_BYTES: usize = 256 * 1024 * 1024;
/// Largest model file accepted, in bytes. Table 1's model is about 20 kB; one of
/// [`UNITS`] units and [`TARGETS`] targets about 8 MB.
pub const MODEL_BYTES: usize = 32 * 1024 * 1024;
/// Most columns a log's header may have.
pub const COLUMNS: usize = 10_000;
/// Most cells (data rows × columns) a log may have: 256 MiB once parsed to f64.
pub const CELLS: usize = 32 * 1024 * 1024;
/// Most inputs a model may have.
pub const INPUTS: usize = 500;
/// Most targets a model may have.
pub const TARGETS: usize = 64;
/// Most reservoir units.
pub const UNITS: usize = 4000;
/// Most reservoir states (rows × units over every harvested file) one training keeps:
/// 256 MiB as f32, and as much again for the readout features.
pub const STATES: usize = 64 * 1024 * 1024;
/// Most time steps of `echoleg bench`'s synthetic case.
pub const STEPS: usize = 2_000_000;
/// Most samples of one simulated log: at about 260 bytes a row its CSV stays within
/// [`LOG_BYTES`], so that what `echoleg simulate` writes can be read back.
pub const SIM_SAMPLES: usize = 720_000;
/// Largest magnitude of a number in a log or a model file. Far above any physical value a
/// robot logs, and low enough that normalised values, their squares and their sums stay
/// finite in f32 and f64.
pub const MAGNITUDE: f64 = 1e15;
/// How many names an error message lists before it says how many more there are.
pub const NAMES_SHOWN: usize = 8;
/// Most datasets one workbench holds: each keeps its logs and model in memory.
pub const DATASETS: usize = 8;
/// Highest rate a ROS 2 bag is resampled to, in Hz: above a robot's fastest bus, and the
/// cell budget bounds the rows anyway.
pub const SAMPLE_RATE_MAX: f64 = 10_000.0;

/// Largest record of a ROS 2 bag, in bytes once inflated: a message of any topic (a 4K
/// camera image is about 25 MB), a schema, an attachment. Checked against the length a
/// record declares, before it is inflated or read; a bag with a larger one is refused.
pub const BAG_RECORD_BYTES: usize = 32 * 1024 * 1024;
/// Largest message of a type echoleg reads, in bytes: a JointState of 12 joints is under
/// 1 KB, a Unitree LowState about 1 KB, and a MultiArray of [`COLUMNS`] doubles 80 KB.
pub const BAG_MESSAGE_BYTES: usize = 1024 * 1024;
/// Largest window of a zstd frame in a bag's chunk: what the decoder keeps while it
/// inflates (zstd's levels up to 19 use at most 8 MiB).
pub const BAG_WINDOW_BYTES: usize = 32 * 1024 * 1024;
/// Most samples (a time and a value, 16 bytes) a bag's columns hold before they are
/// resampled: as many bytes as the table they become may have.
pub const BAG_SAMPLES: usize = CELLS / 2;

// A log of LOG_BYTES whose cells average 8 bytes ("0.12345,") has CELLS cells, and Table
// 1's network on the paper's 25 000 samples keeps a small share of STATES.
const _: () = assert!(LOG_BYTES / 8 == CELLS && 25_000 * 100 < STATES / 10);

/// All limits, as the page reads them.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, ts_rs::TS)]
pub struct Limits {
    /// [`LOG_BYTES`].
    pub log_bytes: usize,
    /// [`MODEL_BYTES`].
    pub model_bytes: usize,
    /// [`COLUMNS`].
    pub columns: usize,
    /// [`CELLS`].
    pub cells: usize,
    /// [`INPUTS`].
    pub inputs: usize,
    /// [`TARGETS`].
    pub targets: usize,
    /// [`UNITS`].
    pub units: usize,
    /// [`STATES`].
    pub states: usize,
    /// [`MAGNITUDE`].
    pub magnitude: f64,
    /// [`DATASETS`].
    pub datasets: usize,
}

/// The limits in force.
pub const LIMITS: Limits = Limits {
    log_bytes: LOG_BYTES,
    model_bytes: MODEL_BYTES,
    columns: COLUMNS,
    cells: CELLS,
    inputs: INPUTS,
    targets: TARGETS,
    units: UNITS,
    states: STATES,
    magnitude: MAGNITUDE,
    datasets: DATASETS,
};

/// `names` joined by ", ", at most [`NAMES_SHOWN`] of them, then "… and N more".
pub fn list_names<S: AsRef<str>>(names: &[S]) -> String {
    let shown: Vec<&str> = names.iter().take(NAMES_SHOWN).map(AsRef::as_ref).collect();
    let mut s = shown.join(", ");
    if names.len() > NAMES_SHOWN {
        s += &format!(" … and {} more", names.len() - NAMES_SHOWN);
    }
    s
}

/// Refuses a sample rate (Hz) that is not above 0 and at most [`SAMPLE_RATE_MAX`], naming
/// it as `name`: the one check of every rate a log is read, resampled or filtered at.
pub fn check_rate(name: &'static str, hz: f64) -> crate::error::Result<()> {
    if hz.is_finite() && hz > 0.0 && hz <= SAMPLE_RATE_MAX {
        return Ok(());
    }
    Err(crate::error::Error::InvalidParam {
        name,
        value: crate::error::number(hz),
        reason: format!("must be above 0 and at most {SAMPLE_RATE_MAX} Hz"),
    })
}

/// What a refusal of `bytes` says when `limit` is exceeded: "is larger than the 256 MB a
/// log may have (N bytes)", `what` naming the kind of file; `None` within the limit.
pub fn too_large(what: &str, bytes: u64, limit: usize) -> Option<String> {
    (bytes > limit as u64).then(|| {
        format!(
            "is larger than the {} MB {what} may have ({bytes} bytes)",
            limit / (1024 * 1024)
        )
    })
}

/// A list of at most `N` entries, refused while it is read (before a longer one is held in
/// memory).
pub(crate) fn bounded<'de, D, T, const N: usize>(d: D) -> std::result::Result<Vec<T>, D::Error>
where
    D: serde::Deserializer<'de>,
    T: serde::Deserialize<'de>,
{
    struct V<T, const N: usize>(std::marker::PhantomData<T>);
    impl<'de, T: serde::Deserialize<'de>, const N: usize> serde::de::Visitor<'de> for V<T, N> {
        type Value = Vec<T>;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            write!(f, "a list of at most {N} entries")
        }
        fn visit_seq<A: serde::de::SeqAccess<'de>>(
            self,
            mut seq: A,
        ) -> std::result::Result<Vec<T>, A::Error> {
            let mut out = Vec::new();
            while let Some(v) = seq.next_element()? {
                if out.len() == N {
                    return Err(serde::de::Error::custom(format!(
                        "a list of more than {N} entries (at most {N} are allowed)"
                    )));
                }
                out.push(v);
            }
            Ok(out)
        }
    }
    d.deserialize_seq(V::<T, N>(std::marker::PhantomData))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_lists_are_cut_with_a_count() {
        let names: Vec<String> = (0..5000).map(|i| format!("c{i}")).collect();
        let s = list_names(&names);
        assert_eq!(s, "c0, c1, c2, c3, c4, c5, c6, c7 … and 4992 more");
        assert_eq!(list_names(&["a", "b"]), "a, b");
    }
}

//! ROS 2 bags in MCAP (rosbag2's default storage since Iron) as a [`Table`], so that a bag
//! is mapped, checked and trained on exactly as a CSV log is.
//!
//! - The container is read by the `mcap` crate's sans-I/O reader, every chunk, message and
//!   summary CRC checked; compressed chunks (zstd, lz4) are decoded by pure-Rust crates, so
//!   the page reads the same bags as the CLI.
//! - Payloads are CDR, decoded by each channel's own `ros2msg` schema ([`cdr`]).
//! - The message types below become columns ([`COLUMN_NAMES`]); other topics are skipped
//!   and named in the notes.
//! - Topics come at their own rates and clocks, so every column is resampled onto one time
//!   base at the rate asked for: linear interpolation, or zero-order hold for a column
//!   whose name says `contact`. A message's header stamp is its time where the channel's
//!   first message has one, its log time otherwise. `t` counts seconds from the bag's
//!   first message; the rows span the time every column has data.
//!
//! Errors name the file, the topic and the message's index in its topic (1-based); the
//! notes say what was read, at which rate each topic came, the gaps, and what was skipped.

pub mod cdr;
mod inflate;
pub mod publish;

use std::collections::HashMap;

use mcap::McapError;
use mcap::records::Record;
use mcap::sans_io::linear_reader::{LinearReadEvent, LinearReader, LinearReaderOptions};

use crate::data::resample::{self, holds};
use crate::data::table::{Table, TableBuilder, check_size};
use crate::error::{Error, Result};
use crate::limits::{
    self, BAG_MESSAGE_BYTES, BAG_RECORD_BYTES, BAG_SAMPLES, CELLS, COLUMNS, MAGNITUDE,
};
use cdr::{Decoder, Value};

/// The message types read, and the columns each gives: the import's contract.
pub const COLUMN_NAMES: &[(&str, &str)] = &[
    (
        "sensor_msgs/msg/JointState",
        "<joint name>_q, <joint name>_dq, <joint name>_tau (position, velocity, effort)",
    ),
    (
        "geometry_msgs/msg/WrenchStamped",
        "<topic>_fx, _fy, _fz, _tx, _ty, _tz (topic without its leading /, / as _); Wrench too",
    ),
    (
        "geometry_msgs/msg/Vector3Stamped",
        "<topic>_x, _y, _z; Vector3 too",
    ),
    (
        "std_msgs/msg/Float64MultiArray",
        "<topic>_0, <topic>_1, …; every numeric std_msgs MultiArray too",
    ),
    (
        "std_msgs/msg/Float64",
        "<topic>; Float32, Int8 … UInt64 and Bool too (a contact flag: 0 or 1)",
    ),
    (
        "unitree_go/msg/LowState",
        "FR/FL/RR/RL_foot_force (raw counts), FR_hip_q … RL_calf_tau from motor_state[0..12]; any type with a LowState's fields (foot_force, motor_state[].q/dq/tau_est), the Go1's ros2_unitree_legged_msgs/msg/LowState too",
    ),
];

/// Unitree's leg order in `foot_force` and in `motor_state` (three motors a leg).
const UNITREE_LEGS: [&str; 4] = ["FR", "FL", "RR", "RL"];
const UNITREE_JOINTS: [&str; 3] = ["hip", "thigh", "calf"];

/// Whether `bytes` start as an MCAP file does.
pub fn is_mcap(bytes: &[u8]) -> bool {
    bytes.starts_with(mcap::MAGIC)
}

/// The message types echoleg reads from a bag, as a list for messages.
fn readable() -> String {
    let names: Vec<&str> = COLUMN_NAMES.iter().map(|(t, _)| *t).collect();
    names.join(", ")
}

/// One column's samples as they came, before resampling.
#[derive(Debug)]
struct Series {
    name: String,
    channel: u16,
    times: Vec<f64>,
    values: Vec<f64>,
}

/// What a channel is and how far its messages have been read.
#[derive(Debug)]
struct Topic {
    topic: String,
    schema: String,
    /// `None`: a type echoleg does not read (said in the notes).
    reader: Option<TopicReader>,
    messages: usize,
    /// Header stamps (decided at the first message) or log time.
    stamped: Option<bool>,
    first: f64,
    last: f64,
    /// The longest interval between two messages, and where it starts.
    gap: (f64, f64),
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    JointState,
    Wrench,
    Vector3,
    MultiArray,
    Scalar,
    UnitreeLowState,
    Skipped,
}

/// std_msgs' numeric element types, as their messages name them.
const STD_NUMBERS: &[&str] = &[
    "Float32", "Float64", "Int8", "Int16", "Int32", "Int64", "UInt8", "UInt16", "UInt32", "UInt64",
];

fn kind_of(schema: &str) -> Kind {
    let name = schema.replace("/msg/", "/");
    let std = name.strip_prefix("std_msgs/");
    match name.as_str() {
        "sensor_msgs/JointState" => Kind::JointState,
        "geometry_msgs/WrenchStamped" | "geometry_msgs/Wrench" => Kind::Wrench,
        "geometry_msgs/Vector3Stamped" | "geometry_msgs/Vector3" => Kind::Vector3,
        "unitree_go/LowState" => Kind::UnitreeLowState,
        _ if std
            .and_then(|t| t.strip_suffix("MultiArray"))
            .is_some_and(|t| STD_NUMBERS.contains(&t)) =>
        {
            Kind::MultiArray
        }
        _ if std.is_some_and(|t| t == "Bool" || STD_NUMBERS.contains(&t)) => Kind::Scalar,
        _ => Kind::Skipped,
    }
}

/// A pause of a column longer than this many of the model's samples (and five of its own
/// intervals) cuts the bag into runs there instead of being interpolated across: a robot
/// that stopped sending for 0.8 s did not walk 16 samples in a straight line.
const GAP_SAMPLES: f64 = 5.0;

/// The longest pause still interpolated across at `rate` Hz, for a column whose messages
/// come every `typical` seconds.
fn gap_limit(typical: f64, rate: f64) -> f64 {
    (GAP_SAMPLES / rate).max(5.0 * typical)
}

/// Every pause of any column longer than its [`gap_limit`], as (start, end) times.
fn gaps(series: &[Series], rate: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for s in series {
        let typical = match s.times.as_slice() {
            [first, .., last] => (last - first) / (s.times.len() - 1) as f64,
            _ => 0.0,
        };
        let limit = gap_limit(typical, rate);
        for w in s.times.windows(2) {
            if w[1] - w[0] > limit {
                out.push((w[0], w[1]));
            }
        }
    }
    out
}

/// Whether a message has a Unitree LowState's fields: `foot_force` numbers and a
/// `motor_state` list of motors with `q`, `dq` and `tau_est`.
fn is_low_state(d: &Decoder) -> bool {
    d.has_numbers("foot_force") && d.has_list_of("motor_state", &["q", "dq", "tau_est"])
}

/// `/a/b` → `a_b`.
fn topic_prefix(topic: &str) -> String {
    topic.trim_start_matches('/').replace('/', "_")
}

/// One message read: its header stamp (ns) where it has one, and its columns.
pub type Message = (Option<i64>, Vec<(String, f64)>);

/// One topic's messages read into columns named as a bag's are: the one decoder for a bag
/// and for a live stream's channel ([`crate::data::link`]).
#[derive(Debug, Clone)]
pub struct TopicReader {
    kind: Kind,
    decoder: Decoder,
    /// The topic as a column prefix (`/fl/wrench` → `fl_wrench`).
    prefix: String,
}

impl TopicReader {
    /// The reader of `topic`, whose messages are `message_encoding` of the schema `schema`
    /// (`schema_encoding`, its text `data`); none for a type echoleg does not read, an error
    /// for one it reads in another encoding or whose schema does not parse.
    pub fn new(
        topic: &str,
        schema: &str,
        schema_encoding: &str,
        message_encoding: &str,
        data: &[u8],
    ) -> std::result::Result<Option<Self>, String> {
        let mut kind = kind_of(schema);
        let ros2 = schema_encoding == "ros2msg" && message_encoding == "cdr";
        if kind == Kind::Skipped {
            // A Unitree LowState is known by its fields, whatever its package calls it:
            // the Go2's unitree_go, the Go1's ros2_unitree_legged_msgs, a fork's own.
            let low_state = ros2
                && std::str::from_utf8(data)
                    .ok()
                    .and_then(|text| Decoder::new(schema, text).ok())
                    .is_some_and(|d| is_low_state(&d));
            if !low_state {
                return Ok(None);
            }
            kind = Kind::UnitreeLowState;
        }
        if !ros2 {
            return Err(format!(
                "topic {topic} ({schema}) is encoded as {message_encoding} with a '{schema_encoding}' schema; echoleg reads ROS 2 messages (cdr messages, ros2msg schemas)"
            ));
        }
        let text = std::str::from_utf8(data)
            .map_err(|_| format!("topic {topic}: its schema {schema} is not UTF-8 text"))?;
        let decoder = Decoder::new(schema, text)
            .map_err(|e| format!("topic {topic}: its schema {schema} cannot be parsed: {e}"))?;
        Ok(Some(Self {
            kind,
            decoder,
            prefix: topic_prefix(topic),
        }))
    }

    /// One message: its header stamp (ns) where it has a non-zero one, and its columns,
    /// each a finite number within ±[`MAGNITUDE`] (else an error naming the column).
    pub fn read(&self, payload: &[u8]) -> std::result::Result<Message, String> {
        let value = self.decoder.decode(payload)?;
        let stamp = match (
            value.num("header.stamp.sec"),
            value.num("header.stamp.nanosec"),
        ) {
            (Some(s), Some(ns)) if s != 0.0 || ns != 0.0 => {
                Some(s as i64 * 1_000_000_000 + ns as i64)
            }
            _ => None,
        };
        let columns = columns(self.kind, &self.prefix, &value)?;
        if let Some((column, v)) = columns
            .iter()
            .find(|(_, v)| !(v.is_finite() && v.abs() <= MAGNITUDE))
        {
            return Err(format!(
                "has {column} = {}, not a finite number within ±{MAGNITUDE:e}",
                crate::error::number(*v)
            ));
        }
        Ok((stamp, columns))
    }
}

/// Decoded bag: the columns' samples and what was read.
#[derive(Debug, Default)]
struct Bag {
    series: Vec<Series>,
    by_name: HashMap<String, usize>,
    topics: HashMap<u16, Topic>,
    /// Channel ids in the order their first message came.
    order: Vec<u16>,
    schemas: HashMap<u16, (String, String, Vec<u8>)>,
    channels: HashMap<u16, mcap::records::Channel>,
    /// The last message read, for container errors: (topic, index).
    last: Option<(String, usize)>,
    messages: usize,
    /// The first message's time (ns): times are kept as seconds after it, since f64
    /// seconds since 1970 resolve only about 0.2 µs.
    origin: Option<i64>,
    /// Samples held over every column, against [`BAG_SAMPLES`].
    samples: usize,
}

/// The byte offsets of the file's chunk records, found by walking its top-level records:
/// what a container error is placed by (the reader asks for a chunk's bytes as it reads
/// them, so the bytes fed so far end inside the chunk being read).
fn chunk_starts(bytes: &[u8]) -> Vec<usize> {
    let mut starts = Vec::new();
    let mut at = mcap::MAGIC.len();
    while let Some(head) = bytes.get(at..at + 9) {
        let len = u64::from_le_bytes([
            head[1], head[2], head[3], head[4], head[5], head[6], head[7], head[8],
        ]);
        if head[0] == 0x06 {
            starts.push(at);
        }
        match usize::try_from(len)
            .ok()
            .and_then(|l| at.checked_add(9 + l))
        {
            Some(next) if next <= bytes.len() => at = next,
            _ => break,
        }
    }
    starts
}

/// A bag's table, resampled at `rate` Hz. `name` is used in every error message.
pub fn read(name: &str, bytes: &[u8], rate: f64) -> Result<Table> {
    check_size(name, bytes.len() as u64)?;
    limits::check_rate("rate", rate)?;
    let file = |message: String| Error::File {
        file: name.to_string(),
        message,
    };
    let mut bag = Bag::default();
    // Chunks are read record by record, their CRC checked at their end, and no record is
    // inflated past BAG_RECORD_BYTES: a chunk costs the record being read, not its size.
    let mut reader = LinearReader::new_with_options(
        LinearReaderOptions::default()
            .with_validate_chunk_crcs(true)
            .with_validate_data_section_crc(true)
            .with_validate_summary_section_crc(true)
            .with_record_length_limit(BAG_RECORD_BYTES),
    );
    (reader.add_decompressor(inflate::Zstd::new()))
        .and_then(|()| reader.add_decompressor(inflate::Lz4::new()))
        .map_err(|e| file(e.to_string()))?;
    let chunks = chunk_starts(bytes);
    let mut fed = 0;
    while let Some(event) = reader.next_event() {
        match event.map_err(|e| file(bag.container_error(&e, &chunks, fed)))? {
            LinearReadEvent::ReadRequest(n) => {
                let n = n.min(bytes.len() - fed);
                reader.insert(n).copy_from_slice(&bytes[fed..fed + n]);
                reader.notify_read(n);
                fed += n;
            }
            LinearReadEvent::Record { opcode, data } => {
                let record = mcap::parse_record(opcode, data)
                    .map_err(|e| file(bag.container_error(&e, &chunks, fed)))?;
                bag.record(record).map_err(file)?;
            }
        }
    }
    bag.table(name, rate)
}

impl Bag {
    /// What went wrong in the container, placed by the chunk being read (`fed` bytes of
    /// the file read, `chunks` its chunks' offsets) and the last message read.
    fn container_error(&self, e: &McapError, chunks: &[usize], fed: usize) -> String {
        let chunk = chunks
            .iter()
            .rposition(|&c| c < fed)
            .map(|k| (k + 1, chunks[k]));
        let name = match chunk {
            Some((k, at)) => format!("chunk {k} of {} (at byte {at})", chunks.len()),
            None => "a chunk".to_string(),
        };
        let place = if chunk.is_some() {
            format!(" in {name}")
        } else {
            String::new()
        };
        let what = match e {
            McapError::RecordTooLarge { opcode, len } => format!(
                "holds {} of {len} bytes{place}, more than the {} MiB a record of a bag may have: refused before it was inflated",
                record_kind(*opcode),
                BAG_RECORD_BYTES / (1024 * 1024)
            ),
            McapError::ChunkTooLarge(len) => format!(
                "has {name} that declares a part of {len} bytes, more than the {} MiB a record of a bag may have: refused before it was inflated",
                BAG_RECORD_BYTES / (1024 * 1024)
            ),
            McapError::DecompressionError(m) => format!("cannot inflate {name}: {m}"),
            McapError::BadChunkCrc { .. } | McapError::BadDataCrc { .. } => {
                format!("is damaged{place}: a checksum does not match ({e})")
            }
            McapError::UnexpectedEof | McapError::UnexpectedEoc => {
                "ends in the middle of a record (truncated?)".to_string()
            }
            McapError::BadMagic => "does not start as an MCAP file does".to_string(),
            McapError::UnsupportedCompression(c) => {
                format!("has chunks compressed with '{c}'; echoleg reads zstd, lz4 and none")
            }
            e => format!("cannot be read as MCAP: {e}"),
        };
        match &self.last {
            Some((topic, k)) => format!(
                "{what}, after message {k} of topic {topic} ({} messages read)",
                self.messages
            ),
            None => format!("{what}, before any message was read"),
        }
    }

    fn record(&mut self, record: Record<'_>) -> std::result::Result<(), String> {
        match record {
            Record::Schema { header, data } => {
                self.schemas
                    .insert(header.id, (header.name, header.encoding, data.into_owned()));
            }
            Record::Channel(channel) => {
                self.channels.insert(channel.id, channel);
            }
            Record::Message { header, data } => {
                self.message(header.channel_id, header.log_time, &data)?;
            }
            _ => {}
        }
        Ok(())
    }

    /// The topic of a channel's first message: its schema compiled, or marked skipped.
    fn topic(&self, id: u16) -> std::result::Result<Topic, String> {
        let channel = self.channels.get(&id).ok_or_else(|| {
            format!(
                "has a message on channel {id}, which the bag never declares (message {} of the bag)",
                self.messages + 1
            )
        })?;
        let mut topic = Topic {
            topic: channel.topic.clone(),
            schema: String::new(),
            reader: None,
            messages: 0,
            stamped: None,
            first: f64::INFINITY,
            last: f64::NEG_INFINITY,
            gap: (0.0, 0.0),
        };
        if channel.schema_id == 0 {
            topic.schema = "no schema".into();
            return Ok(topic);
        }
        let (schema, encoding, data) = self.schemas.get(&channel.schema_id).ok_or_else(|| {
            format!(
                "topic {}: its schema (id {}) is not in the bag",
                channel.topic, channel.schema_id
            )
        })?;
        topic.schema = schema.clone();
        topic.reader = TopicReader::new(
            &channel.topic,
            schema,
            encoding,
            &channel.message_encoding,
            data,
        )?;
        Ok(topic)
    }

    fn message(&mut self, id: u16, log_time: u64, data: &[u8]) -> std::result::Result<(), String> {
        if !self.topics.contains_key(&id) {
            let topic = self.topic(id)?;
            self.topics.insert(id, topic);
            self.order.push(id);
        }
        self.messages += 1;
        let Some(topic) = self.topics.get_mut(&id) else {
            return Ok(());
        };
        topic.messages += 1;
        let k = topic.messages;
        self.last = Some((topic.topic.clone(), k));
        let Some(reader) = &topic.reader else {
            return Ok(());
        };
        // Owned, so that the error path does not hold the topic borrowed.
        let label = format!("message {k} of topic {} ({})", topic.topic, topic.schema);
        let at = |e: String| format!("{label} {e}");
        if data.len() > BAG_MESSAGE_BYTES {
            return Err(at(format!(
                "is refused: it is {} bytes, more than the {} MiB a message of a type echoleg reads may have",
                data.len(),
                BAG_MESSAGE_BYTES / (1024 * 1024)
            )));
        }
        let (stamp, columns) = reader.read(data).map_err(at)?;
        let stamped = *topic.stamped.get_or_insert(stamp.is_some());
        let t = match (stamped, stamp) {
            (true, Some(t)) => t,
            (true, None) => {
                return Err(at(
                    "has no header stamp, though the topic's first message had one".into(),
                ));
            }
            (false, _) => i64::try_from(log_time).unwrap_or(i64::MAX),
        };
        let origin = *self.origin.get_or_insert(t);
        let t = t.saturating_sub(origin) as f64 * 1e-9;
        if t > topic.last && topic.last.is_finite() && t - topic.last > topic.gap.0 {
            topic.gap = (t - topic.last, topic.last);
        }
        topic.first = topic.first.min(t);
        topic.last = topic.last.max(t);
        let prefix = reader.prefix.clone();
        self.samples += columns.len();
        if self.samples > BAG_SAMPLES {
            return Err(at(format!(
                "is refused: the bag's columns would hold more than {BAG_SAMPLES} samples before resampling ({} MiB); cut the bag, or record fewer topics",
                BAG_SAMPLES * 16 / (1024 * 1024)
            )));
        }
        for (column, v) in columns {
            self.push(id, &prefix, column, t, v).map_err(at)?;
        }
        Ok(())
    }

    fn push(
        &mut self,
        channel: u16,
        prefix: &str,
        column: String,
        t: f64,
        v: f64,
    ) -> std::result::Result<(), String> {
        let i = match self.by_name.get(&column) {
            Some(&i) if self.series[i].channel == channel => i,
            // The same name from another topic (two JointState topics): the topic says which.
            Some(_) => {
                let named = format!("{prefix}_{column}");
                match self.by_name.get(&named) {
                    Some(&i) => i,
                    None => self.add(channel, named)?,
                }
            }
            None => self.add(channel, column)?,
        };
        self.series[i].times.push(t);
        self.series[i].values.push(v);
        Ok(())
    }

    /// A new column; refused past [`COLUMNS`] (less the time), before its samples cost memory.
    fn add(&mut self, channel: u16, name: String) -> std::result::Result<usize, String> {
        if self.series.len() + 1 >= COLUMNS {
            return Err(format!(
                "gives column '{name}', past the {COLUMNS} columns a log may have"
            ));
        }
        self.by_name.insert(name.clone(), self.series.len());
        self.series.push(Series {
            name,
            channel,
            times: Vec::new(),
            values: Vec::new(),
        });
        Ok(self.series.len() - 1)
    }

    /// What was read and what was not, a sentence a topic; gaps are placed in seconds
    /// after `t0`, the first message read.
    fn notes(&self, rate: f64, t0: f64) -> (Vec<String>, Vec<String>) {
        let mut read = Vec::new();
        let mut skipped = Vec::new();
        for id in &self.order {
            let t = &self.topics[id];
            if t.reader.is_none() {
                skipped.push(format!("{} ({})", t.topic, t.schema));
                continue;
            }
            let span = t.last - t.first;
            let hz = if span > 0.0 {
                format!("{:.1} Hz", (t.messages - 1) as f64 / span)
            } else {
                "one instant".to_string()
            };
            let clock = if t.stamped == Some(true) {
                "header stamps"
            } else {
                "log time"
            };
            let mut s = format!(
                "{} ({}): {} messages at {hz}, {clock}",
                t.topic, t.schema, t.messages
            );
            let typical = if t.messages > 1 {
                span / (t.messages - 1) as f64
            } else {
                0.0
            };
            let limit = gap_limit(typical, rate);
            if t.gap.0 > limit {
                s.push_str(&format!(
                    "; longest gap {:.3} s at {:.3} s, longer than {limit:.3} s: the log is cut into runs at its gaps",
                    t.gap.0,
                    t.gap.1 - t0
                ));
            } else if t.gap.0 > (3.0 * typical).max(1.0 / rate) {
                s.push_str(&format!(
                    "; longest gap {:.3} s at {:.3} s, interpolated across",
                    t.gap.0,
                    t.gap.1 - t0
                ));
            }
            read.push(s);
        }
        (read, skipped)
    }

    /// The bag's first message time among the columns read.
    fn start(&self) -> f64 {
        self.series
            .iter()
            .filter_map(|s| s.times.iter().copied().reduce(f64::min))
            .fold(f64::INFINITY, f64::min)
    }

    fn table(mut self, name: &str, rate: f64) -> Result<Table> {
        let file = |message: String| Error::File {
            file: name.to_string(),
            message,
        };
        let t0 = self.start();
        let (read, skipped) = self.notes(rate, t0);
        if self.series.is_empty() {
            let found = if skipped.is_empty() {
                "no messages".to_string()
            } else {
                format!("only {}", skipped.join(", "))
            };
            return Err(file(format!(
                "is a bag with {found}; echoleg reads the topics of {}",
                readable()
            )));
        }
        for s in &mut self.series {
            sort_by_time(s);
        }
        let from = self
            .series
            .iter()
            .map(|s| s.times[0])
            .fold(f64::NEG_INFINITY, f64::max);
        let to = self
            .series
            .iter()
            .map(|s| s.times[s.times.len() - 1])
            .fold(f64::INFINITY, f64::min);
        if to < from {
            let late = self
                .series
                .iter()
                .max_by(|a, b| a.times[0].total_cmp(&b.times[0]));
            let early = self
                .series
                .iter()
                .min_by(|a, b| a.times[a.times.len() - 1].total_cmp(&b.times[b.times.len() - 1]));
            return Err(file(match (early, late) {
                (Some(e), Some(l)) => format!(
                    "has no time when every column has data: {} ends at {:.3} s, before {} starts at {:.3} s",
                    e.name,
                    e.times[e.times.len() - 1] - t0,
                    l.name,
                    l.times[0] - t0
                ),
                _ => "has no time when every column has data".into(),
            }));
        }
        let width = self.series.len() + 1;
        let rows = resample::grid_len(from, to, rate);
        let max_rows = (CELLS / width) as f64;
        if rows > max_rows {
            return Err(file(format!(
                "spans {:.1} s: at {rate} Hz that is {rows:.0} rows of {width} columns, more than the {CELLS} cells a log may have (resample at a lower rate, or cut the bag)",
                to - from
            )));
        }
        let rows = rows as usize;
        let mut header = vec!["t".to_string()];
        header.extend(self.series.iter().map(|s| s.name.clone()));
        if self.by_name.contains_key("t") {
            return Err(file(
                "has a column named 't', the name of the resampled time".into(),
            ));
        }
        let mut builder = TableBuilder::new(name, header, rows)?;
        let mut cursors = vec![0usize; self.series.len()];
        let held: Vec<bool> = self.series.iter().map(|s| holds(&s.name)).collect();
        let mut row = vec![0.0; width];
        let gaps = gaps(&self.series, rate);
        let mut in_gap = false;
        for k in 0..rows {
            let t = from + k as f64 / rate;
            // No sample is invented inside a gap: the run ends before it, the next starts
            // after it.
            // A microsecond of slack: times are epoch seconds, a grid time on a message's
            // stamp may round either side of it.
            if gaps.iter().any(|&(a, b)| a + 1e-6 < t && t < b - 1e-6) {
                in_gap = true;
                continue;
            }
            if in_gap {
                builder.start_run();
                in_gap = false;
            }
            row[0] = t - t0;
            let columns = self.series.iter().zip(&held).zip(&mut cursors);
            for (((s, &hold), j), cell) in columns.zip(&mut row[1..]) {
                *cell = resample::at(&s.times, &s.values, j, t, hold);
            }
            builder.push_values(None, &row)?;
        }
        // Verb phrases, as the CSV reader's notes are ("skipped 2 comment lines").
        let mut notes = vec![format!(
            "resampled {} columns of a ROS 2 bag's {} to {rate} Hz ({}): {rows} rows from {:.3} s to {:.3} s after its first message",
            self.series.len(),
            if read.len() == 1 {
                "topic".to_string()
            } else {
                format!("{} topics", read.len())
            },
            if held.iter().any(|&h| h) {
                "linear; zero-order hold for contact columns"
            } else {
                "linear interpolation"
            },
            from - t0,
            from - t0 + (rows - 1) as f64 / rate
        )];
        notes.extend(read.into_iter().map(|r| format!("took {r}")));
        if !skipped.is_empty() {
            notes.push(format!(
                "left out {}: echoleg reads {}",
                skipped.join(", "),
                readable()
            ));
        }
        Ok(builder.finish()?.with_notes(notes))
    }
}

fn sort_by_time(s: &mut Series) {
    if s.times.is_sorted() {
        return;
    }
    let mut order: Vec<usize> = (0..s.times.len()).collect();
    order.sort_by(|&a, &b| s.times[a].total_cmp(&s.times[b]));
    s.times = order.iter().map(|&i| s.times[i]).collect();
    s.values = order.iter().map(|&i| s.values[i]).collect();
}

/// The columns one decoded message gives, by its kind.
fn columns(kind: Kind, prefix: &str, v: &Value) -> std::result::Result<Vec<(String, f64)>, String> {
    let num = |path: &str| {
        v.num(path)
            .ok_or_else(|| format!("has no number at {path}: its schema is not the standard one"))
    };
    let nums = |path: &str| match v.path(path) {
        Some(Value::Nums(x)) => Ok(x.as_slice()),
        _ => Err(format!(
            "has no number array at {path}: its schema is not the standard one"
        )),
    };
    let mut out = Vec::new();
    match kind {
        Kind::JointState => {
            let Some(Value::Texts(names)) = v.get("name") else {
                return Err("has no name[] of strings: its schema is not the standard one".into());
            };
            for (field, suffix) in [("position", "q"), ("velocity", "dq"), ("effort", "tau")] {
                let x = nums(field)?;
                if x.is_empty() {
                    continue;
                }
                if x.len() != names.len() {
                    return Err(format!(
                        "has {} names but {} values in {field}[]",
                        names.len(),
                        x.len()
                    ));
                }
                for (n, &x) in names.iter().zip(x) {
                    out.push((format!("{n}_{suffix}"), x));
                }
            }
        }
        Kind::Wrench => {
            // Stamped, the wrench is a field; unstamped, the message.
            let base = if v.get("wrench").is_some() {
                "wrench."
            } else {
                ""
            };
            for (part, axis, suffix) in crate::data::legs::WRENCH_COMPONENTS {
                out.push((
                    format!("{prefix}_{suffix}"),
                    num(&format!("{base}{part}.{axis}"))?,
                ));
            }
        }
        Kind::Vector3 => {
            let base = if v.get("vector").is_some() {
                "vector."
            } else {
                ""
            };
            for axis in ["x", "y", "z"] {
                out.push((format!("{prefix}_{axis}"), num(&format!("{base}{axis}"))?));
            }
        }
        Kind::Scalar => out.push((prefix.to_string(), num("data")?)),
        Kind::MultiArray => {
            for (i, &x) in nums("data")?.iter().enumerate() {
                out.push((format!("{prefix}_{i}"), x));
            }
        }
        Kind::UnitreeLowState => {
            let force = nums("foot_force")?;
            if force.len() != 4 {
                return Err(format!("has {} foot_force values, not 4", force.len()));
            }
            for (leg, &f) in UNITREE_LEGS.iter().zip(force) {
                out.push((format!("{leg}_foot_force"), f));
            }
            if let Some(Value::List(motors)) = v.get("motor_state") {
                let names = UNITREE_LEGS
                    .iter()
                    .flat_map(|l| UNITREE_JOINTS.iter().map(move |j| format!("{l}_{j}")));
                for (m, joint) in motors.iter().zip(names) {
                    for (field, suffix) in [("q", "q"), ("dq", "dq"), ("tau_est", "tau")] {
                        if let Some(x) = m.num(field) {
                            out.push((format!("{joint}_{suffix}"), x));
                        }
                    }
                }
            }
        }
        Kind::Skipped => {}
    }
    Ok(out)
}

/// A record's kind by its MCAP opcode, for messages.
fn record_kind(opcode: u8) -> &'static str {
    match opcode {
        0x03 => "a schema",
        0x04 => "a channel",
        0x05 => "a message",
        0x07 => "a message index",
        0x09 => "an attachment",
        0x0C => "a metadata record",
        _ => "a record",
    }
}

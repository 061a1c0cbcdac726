//! The model stepped on a live robot's stream ([`crate::data::link`]): frames in, the
//! rows the online resampler completes stepped through the same live sensor as the
//! simulated robot, each row's estimate out beside the measured force where the stream
//! carries it; the scores of the last [`WINDOW_SECONDS`], the latency the page measured,
//! the estimates published back as ROS 2 messages, and what arrived recorded as a file.

use std::collections::VecDeque;

use super::*;
use crate::data::bag::publish;
use crate::data::csv::CsvLines;
use crate::data::legs;
use crate::data::link::{Link, LinkEvent, LinkFrame};
use crate::data::metrics;
use crate::data::resample::OnlineResampler;
use crate::data::table::is_time_column;

/// The span the live scores and the scrolling plot cover (s).
pub const WINDOW_SECONDS: f64 = 10.0;

/// Latencies kept for the quantiles: the last this many rows'.
pub const LATENCIES: usize = 2000;

/// Errors a batch reports by text (each names its channel); past these, only counted.
const ERRORS_SHOWN: usize = 4;

/// A link's state: the protocol, the resampler onto the model's rate, the live sensor.
#[derive(Debug, Clone)]
pub(super) struct LinkState {
    link: Link,
    /// The CSV stream's reader, for a serial link (whose `link` then stays silent).
    serial: Option<CsvLines>,
    /// Records of a serial stream read so far: their time where it has no time column.
    serial_rows: u64,
    resampler: OnlineResampler,
    /// The model stepped on the rows; none where the link only records (no model yet).
    live: Option<LiveSensor>,
    /// The first message's time (ns): rows are timed in seconds after it.
    origin: Option<i64>,
    /// The resampled columns: the model's inputs, then its targets.
    names: Vec<String>,
    inputs: usize,
    /// The last [`WINDOW_SECONDS`] of rows: `[t, outputs…, measured targets…]`.
    window: VecDeque<Vec<f64>>,
    /// Whether a sensor was broken at each of the window's rows.
    faulted: VecDeque<bool>,
    window_rows: usize,
    latencies: VecDeque<f64>,
    /// Each target's topic and frame, then the terrain's topic: fixed by the model, so
    /// worked out once rather than at every message.
    topics: (Vec<(String, String)>, Option<String>),
    /// Each target's client channel, then the terrain's, while publishing.
    published: Option<Vec<u32>>,
    outbox: Vec<Vec<u8>>,
    /// The rows as they arrived (before faults), while recording.
    recording: Option<Vec<Vec<f64>>>,
    /// The messages as they arrived, while recording a Foxglove link.
    raw: Option<RawRecording>,
    errors: usize,
    published_count: usize,
}

/// A Foxglove link's messages as they arrived: what an MCAP of the stream holds.
#[derive(Debug, Clone, Default)]
struct RawRecording {
    /// Each channel recorded: topic, message type, schema encoding, schema, message encoding.
    channels: std::collections::BTreeMap<u32, [String; 5]>,
    /// (channel, the server's receive time in ns, the payload).
    messages: Vec<(u32, u64, Vec<u8>)>,
    bytes: usize,
}

/// What a link has done since it started: the page's status.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, TS)]
pub struct LinkCounts {
    /// Rows stepped.
    pub rows: usize,
    /// Rows made with a quiet input's last value held.
    pub late_rows: usize,
    /// Samples dropped (older than their column's last, or past a column's history).
    pub dropped: usize,
    /// Frames refused (a truncated frame, a message that does not decode, …).
    pub errors: usize,
    /// Messages published back.
    pub published: usize,
}

/// One target's scores over the last [`WINDOW_SECONDS`] (null where the stream carries no
/// measured force, or it is constant).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, TS)]
pub struct WindowScore {
    /// Pearson's r of estimate and measured force.
    pub r: Option<f64>,
    /// RMSE in the target's own units.
    pub rmse: Option<f64>,
    /// Rows with a measured force in the window.
    pub samples: usize,
}

/// The latency from a message's arrival on the page to its estimate back on the page,
/// over the last [`LATENCIES`] rows.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, TS)]
pub struct LinkLatency {
    /// Median (ms).
    pub p50_ms: f64,
    /// 99th percentile (ms).
    pub p99_ms: f64,
    /// The largest (ms).
    pub max_ms: f64,
    /// Rows measured.
    pub rows: usize,
}

/// What a batch of binary frames did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
pub struct LinkUpdate {
    /// Rows the batch completed.
    pub rows: usize,
    /// For each of those rows, the index (in the batch) of the frame that completed it: the
    /// page times each row's latency from that frame's arrival.
    pub completed_by: Vec<u32>,
    /// The last row, `[t, outputs…, measured targets…]` (none before the first).
    #[ts(type = "number[] | null")]
    pub last: Option<Vec<f64>>,
    /// Each target's scores over the window.
    pub scores: Vec<WindowScore>,
    /// The latency the page reported, once it has.
    pub latency: Option<LinkLatency>,
    /// What the link has done since it started.
    pub counts: LinkCounts,
    /// The first few frames this batch refused, each naming what and where.
    pub errors: Vec<String>,
    /// Rows recorded, while recording.
    pub recorded: Option<usize>,
}

/// What the page shows of a link before any data: the columns and the topics it would
/// publish.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
pub struct LinkPlan {
    /// The model's inputs, which every row needs.
    pub inputs: Vec<String>,
    /// The model's targets: the measured forces, where the stream carries them.
    pub targets: Vec<String>,
    /// The topic each target's estimate is published on, then the terrain's (if trained).
    pub topics: Vec<String>,
    /// The window's length (s).
    pub window_seconds: f64,
    /// The WebSocket subprotocol to ask the server for.
    pub subprotocol: String,
}

/// A ROS name's token: letters, digits and `_` kept, anything else `_` (a column's name is
/// data, never part of the protocol's syntax).
fn ros_token(s: &str) -> String {
    let t: String = s
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    match t.chars().next() {
        Some(c) if c.is_ascii_alphabetic() => t,
        _ => format!("t_{t}"),
    }
}

/// Each target's topic and frame (`/echoleg/FR/grf`, `FR_foot`, the leg as the data spell
/// it), then the terrain's topic if the model has a terrain readout.
fn topics(sensor: &SoftSensor) -> (Vec<(String, String)>, Option<String>) {
    let spelling = legs::spelling(
        (sensor.input_names.iter())
            .chain(&sensor.target_names)
            .map(String::as_str),
    );
    let mut out: Vec<(String, String)> = Vec::new();
    for name in &sensor.target_names {
        let leg = legs::classify(name)
            .leg
            .and_then(|l| legs::Leg::ALL.iter().position(|x| *x == l))
            .map(|i| ros_token(&spelling.legs[i]));
        let token = match leg {
            Some(l) if !out.iter().any(|(t, _)| *t == format!("/echoleg/{l}/grf")) => l,
            _ => ros_token(name),
        };
        out.push((format!("/echoleg/{token}/grf"), format!("{token}_foot")));
    }
    let terrain = sensor
        .terrain
        .is_some()
        .then(|| "/echoleg/terrain".to_string());
    (out, terrain)
}

/// The error of a link call before the link started.
fn not_linked() -> Error {
    Error::NotReady("connect to the robot after training".into())
}

/// The name a serial link's errors give its stream.
fn lines_name(state: &LinkState) -> &str {
    state.serial.as_ref().map_or("serial", CsvLines::name)
}

/// The `q`-quantile of sorted values (nearest rank).
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let k = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    sorted[k - 1]
}

impl LinkState {
    fn scores(&self) -> Vec<WindowScore> {
        let targets = self.targets();
        (0..targets)
            .map(|k| {
                // A row ends with the measured targets, whatever outputs come before.
                let (est, meas): (Vec<f64>, Vec<f64>) = (self.window.iter())
                    .filter_map(|r| Some((*r.get(1 + k)?, *r.get(r.len() - targets + k)?)))
                    .filter(|(_, m)| m.is_finite())
                    .unzip();
                let finite = |x: f64| x.is_finite().then_some(x);
                WindowScore {
                    r: finite(metrics::pearson_r(&est, &meas)),
                    rmse: finite(metrics::mse(&est, &meas).sqrt()),
                    samples: meas.len(),
                }
            })
            .collect()
    }

    /// Steps every row the resampler can make: recorded, estimated (with `faults`),
    /// published where asked, kept in the window.
    fn drain(&mut self, faults: &[(usize, FaultKind)]) -> Result<Vec<Vec<f64>>> {
        let mut out = Vec::new();
        while let Some((t, row)) = self.resampler.pop() {
            if let Some(rec) = &mut self.recording
                && (rec.len() + 1) * (row.len() + 1) <= crate::limits::CELLS
            {
                let mut r = Vec::with_capacity(row.len() + 1);
                r.push(t);
                r.extend_from_slice(&row);
                rec.push(r);
            }
            let Some(live) = &mut self.live else {
                continue;
            };
            let estimate = live.step(&row, faults)?;
            if let Some(ids) = &self.published {
                let stamp = self
                    .origin
                    .unwrap_or(0)
                    .saturating_add((t * 1e9).round() as i64);
                for (k, id) in ids.iter().enumerate() {
                    let payload = match (self.topics.0.get(k), estimate.get(k)) {
                        (Some((_, frame_id)), Some(&v)) => {
                            publish::wrench_stamped(stamp, frame_id, v)
                        }
                        (None, Some(&v)) => publish::float32(v),
                        _ => continue,
                    };
                    self.outbox.push(self.link.message(*id, &payload)?);
                    self.published_count += 1;
                }
            }
            let mut r = Vec::with_capacity(1 + estimate.len() + row.len() - self.inputs);
            r.push(t);
            r.extend(estimate);
            r.extend_from_slice(&row[self.inputs..]);
            if self.window.len() == self.window_rows {
                self.window.pop_front();
                self.faulted.pop_front();
            }
            self.window.push_back(r.clone());
            self.faulted.push_back(!faults.is_empty());
            out.push(r);
        }
        Ok(out)
    }

    /// The targets: the resampled columns after the inputs.
    fn targets(&self) -> usize {
        self.names.len() - self.inputs
    }

    fn counts(&self) -> LinkCounts {
        LinkCounts {
            rows: self.live.as_ref().map_or(0, LiveSensor::steps),
            late_rows: self.resampler.late_rows,
            dropped: self.resampler.dropped,
            errors: self.errors,
            published: self.published_count,
        }
    }

    /// A [`LinkUpdate`] of `rows` rows (completed by `completed_by`'s frames, where frames
    /// made them), the last of them `last` (else the window's), and `errors`.
    fn update(
        &self,
        rows: usize,
        completed_by: Vec<u32>,
        last: Option<Vec<f64>>,
        errors: Vec<String>,
    ) -> LinkUpdate {
        LinkUpdate {
            rows,
            completed_by,
            last: last.or_else(|| self.window.back().cloned()),
            scores: self.scores(),
            latency: self.latency(),
            counts: self.counts(),
            errors,
            recorded: self.recording.as_ref().map(Vec::len),
        }
    }

    fn latency(&self) -> Option<LinkLatency> {
        if self.latencies.is_empty() {
            return None;
        }
        let mut v: Vec<f64> = self.latencies.iter().copied().collect();
        v.sort_by(f64::total_cmp);
        Some(LinkLatency {
            p50_ms: quantile(&v, 0.5),
            p99_ms: quantile(&v, 0.99),
            max_ms: v[v.len() - 1],
            rows: v.len(),
        })
    }
}

impl Session {
    /// Starts a link for the current model, from a zero reservoir state: its rows carry
    /// the model's inputs, which hold a row back until they come, then its targets (the
    /// measured force, NaN where the stream has none). Without a model the link reads and
    /// records the robot's messages ([`Session::link_recording_mcap`]) and estimates
    /// nothing. What replaces a link before stops it (its recording is lost;
    /// [`Session::link_record`] keeps one).
    pub fn link_start(&mut self) -> Result<LinkPlan> {
        self.start_link(None)
    }

    /// Starts a link that reads a CSV stream (a microcontroller's lines over a serial
    /// port, named `name` in errors): a header line, then rows, each column named as in a
    /// log. A row's time is its time column's ([`crate::data::table::TIME_COLUMNS`], in
    /// seconds) where the header has one, else the row's index at the model's rate.
    pub fn serial_start(&mut self, name: &str) -> Result<LinkPlan> {
        self.start_link(Some(CsvLines::new(name)))
    }

    fn start_link(&mut self, serial: Option<CsvLines>) -> Result<LinkPlan> {
        let rate = self.options.sample_rate;
        // Without a model a Foxglove link still reads and records the robot's messages:
        // the bag to train the first model on.
        let sensor = match (&self.sensor, &serial) {
            (Some(s), _) => Some(s),
            (None, None) => None,
            (None, Some(_)) => Some(self.sensor()?),
        };
        let (mut names, inputs) = match sensor {
            Some(s) => (s.input_names.clone(), s.input_names.len()),
            None => (Vec::new(), 0),
        };
        if let Some(s) = sensor {
            names.extend(s.target_names.iter().cloned());
        }
        let live = sensor.map(|s| LiveSensor::new(s, &names)).transpose()?;
        let (targets, terrain) = sensor.map(topics).unwrap_or_default();
        let plan = LinkPlan {
            inputs: sensor.map(|s| s.input_names.clone()).unwrap_or_default(),
            targets: sensor.map(|s| s.target_names.clone()).unwrap_or_default(),
            topics: (targets.iter().map(|(t, _)| t.clone()))
                .chain(terrain.clone())
                .collect(),
            window_seconds: WINDOW_SECONDS,
            subprotocol: crate::data::link::SUBPROTOCOL.to_string(),
        };
        self.link = Some(Box::new(LinkState {
            link: Link::new(),
            serial,
            serial_rows: 0,
            resampler: OnlineResampler::with_optional(&names, inputs, rate)?,
            live,
            origin: None,
            names,
            inputs,
            window: VecDeque::new(),
            faulted: VecDeque::new(),
            window_rows: (WINDOW_SECONDS * rate).round().max(2.0) as usize,
            latencies: VecDeque::new(),
            topics: (targets, terrain),
            published: None,
            outbox: Vec::new(),
            recording: None,
            raw: None,
            errors: 0,
            published_count: 0,
        }));
        Ok(plan)
    }

    fn link_state(&mut self) -> Result<&mut LinkState> {
        self.link.as_deref_mut().ok_or_else(not_linked)
    }

    fn link_ref(&self) -> Result<&LinkState> {
        self.link.as_deref().ok_or_else(not_linked)
    }

    /// A text frame of the server's.
    pub fn link_text(&mut self, frame: &str) -> Result<LinkEvent> {
        self.link_state()?.link.text(frame)
    }

    /// Subscribes to every advertised channel echoleg reads and is not subscribed to yet:
    /// the text frame to send, none where there is no such channel.
    pub fn link_subscribe(&mut self) -> Result<Option<String>> {
        let link = &mut self.link_state()?.link;
        let ids: Vec<u32> = (link.channels().into_iter())
            .filter(|c| c.unread.is_none() && !link.is_subscribed(c.id))
            .map(|c| c.id)
            .collect();
        if ids.is_empty() {
            return Ok(None);
        }
        link.subscribe(&ids).map(Some)
    }

    /// Starts (`on`) or stops publishing each estimate back: the advertise or unadvertise
    /// frame to send (none where nothing changes). Refused where the server does not take
    /// client messages.
    pub fn link_publish(&mut self, on: bool) -> Result<Option<String>> {
        self.sensor()?;
        let state = self.link_state()?;
        if !on {
            state.published = None;
            state.outbox.clear();
            return Ok(state.link.unadvertise());
        }
        if state.published.is_some() {
            return Ok(None);
        }
        if state.serial.is_some() {
            return Err(Error::Link(
                "a serial link has no server to publish the estimates to".into(),
            ));
        }
        let wrench = publish::wrench_stamped_schema();
        let (targets, terrain) = &state.topics;
        let mut list: Vec<(String, &str, String)> = (targets.iter())
            .map(|(t, _)| (t.clone(), publish::WRENCH_STAMPED, wrench.clone()))
            .collect();
        list.extend(
            (terrain.iter()).map(|t| (t.clone(), publish::FLOAT32, publish::float32_schema())),
        );
        let (frame, ids) = state.link.advertise(&list)?;
        state.published = Some(ids);
        Ok(Some(frame))
    }

    /// The frames to send since the last call: each estimate published back.
    pub fn link_outbox(&mut self) -> Result<Vec<Vec<u8>>> {
        Ok(std::mem::take(&mut self.link_state()?.outbox))
    }

    /// A binary frame, with `faults` (model inputs and what they read) applied as on the
    /// simulated robot: each row it completes, `[t, outputs…, measured targets…]` (outputs
    /// as [`LiveSensor::step`] gives them). A frame that is not a sample gives none.
    pub fn link_binary(
        &mut self,
        frame: &[u8],
        faults: &[(usize, FaultKind)],
    ) -> Result<Vec<Vec<f64>>> {
        let state = self.link_state()?;
        let LinkFrame::Sample(sample) = state.link.binary(frame)? else {
            return Ok(Vec::new());
        };
        if let Some(raw) = &mut state.raw {
            let payload = &frame[crate::data::link::MESSAGE_HEADER..];
            // Past a log's size the recording stops growing; the rows' CSV goes on.
            if raw.bytes + payload.len() <= crate::limits::LOG_BYTES {
                if let Some((info, schema_encoding, schema)) = state.link.channel(sample.channel) {
                    raw.channels.entry(sample.channel).or_insert_with(|| {
                        [
                            info.topic.clone(),
                            info.schema_name.clone(),
                            schema_encoding.to_string(),
                            schema.to_string(),
                            info.encoding.clone(),
                        ]
                    });
                }
                raw.messages
                    .push((sample.channel, sample.receive_ns, payload.to_vec()));
                raw.bytes += payload.len();
            }
        }
        let ns = sample
            .stamp_ns
            .unwrap_or_else(|| i64::try_from(sample.receive_ns).unwrap_or(i64::MAX));
        let origin = *state.origin.get_or_insert(ns);
        let t = ns.saturating_sub(origin) as f64 * 1e-9;
        for (name, v) in &sample.columns {
            state.resampler.push(name, t, *v);
        }
        state.drain(faults)
    }

    /// A batch of binary frames, as [`Session::link_binary`] each: a frame it refuses is
    /// counted and named (the first few) and the rest still read, so one bad message does
    /// not stop the stream.
    pub fn link_frames(
        &mut self,
        frames: &[Vec<u8>],
        faults: &[(usize, FaultKind)],
    ) -> Result<LinkUpdate> {
        self.link_state()?;
        let mut completed_by = Vec::new();
        let mut errors = Vec::new();
        let mut last = None;
        for (i, f) in frames.iter().enumerate() {
            match self.link_binary(f, faults) {
                Ok(rows) => {
                    completed_by.extend(std::iter::repeat_n(i as u32, rows.len()));
                    if let Some(r) = rows.into_iter().last() {
                        last = Some(r);
                    }
                }
                Err(e) => {
                    self.link_state()?.errors += 1;
                    if errors.len() < ERRORS_SHOWN {
                        errors.push(e.to_string());
                    }
                }
            }
        }
        let rows = completed_by.len();
        Ok(self.link_ref()?.update(rows, completed_by, last, errors))
    }

    /// A piece of a serial link's CSV stream, `faults` as for [`Session::link_binary`]: what
    /// its complete lines did (a line that does not read is named in `errors`, counted,
    /// and the lines after it still read).
    pub fn link_serial(&mut self, text: &str, faults: &[(usize, FaultKind)]) -> Result<LinkUpdate> {
        self.sensor()?;
        let rate = self.options.sample_rate;
        let state = self.link_state()?;
        let lines = state
            .serial
            .as_mut()
            .ok_or_else(|| Error::Link("this link is not a serial one".into()))?;
        let (records, refused) = lines.push(text);
        let header = lines.header().map(<[String]>::to_vec).unwrap_or_default();
        let time = header.iter().position(|h| is_time_column(h));
        let mut errors: Vec<String> = refused.iter().map(ToString::to_string).collect();
        state.errors += refused.len();
        let mut rows = 0usize;
        let mut last = None;
        for (line, values) in records {
            let t = match time {
                Some(c) => values[c],
                None => state.serial_rows as f64 / rate,
            };
            state.serial_rows += 1;
            for (name, v) in header.iter().zip(&values) {
                if v.is_nan() && state.names.contains(name) {
                    // A column the model reads: named, and the cell left out (its last
                    // value holds).
                    state.errors += 1;
                    errors.push(format!(
                        "{}: line {line}: column '{name}' is not a finite number",
                        lines_name(state)
                    ));
                    continue;
                }
                state.resampler.push(name, t, *v);
            }
            match state.drain(faults) {
                Ok(out) => {
                    rows += out.len();
                    last = out.into_iter().last().or(last);
                }
                Err(e) => {
                    state.errors += 1;
                    errors.push(e.to_string());
                }
            }
        }
        errors.truncate(ERRORS_SHOWN);
        Ok(state.update(rows, Vec::new(), last, errors))
    }

    /// What the link holds now: its window's scores, the latency, the counts, the last
    /// row (no rows or errors of its own: those come with the frames that make them).
    pub fn link_update(&self) -> Result<LinkUpdate> {
        Ok(self.link_ref()?.update(0, Vec::new(), None, Vec::new()))
    }

    /// The latencies (ms) the page measured for the rows of its last batch.
    pub fn link_latencies(&mut self, ms: &[f64]) -> Result<()> {
        let state = self.link_state()?;
        for &v in ms.iter().filter(|v| v.is_finite() && **v >= 0.0) {
            if state.latencies.len() == LATENCIES {
                state.latencies.pop_front();
            }
            state.latencies.push_back(v);
        }
        Ok(())
    }

    /// The window's rows as columns: time (s), then each output's estimate, then each
    /// target's measured force (NaN where none came), then 1 where a sensor was broken
    /// (0 elsewhere), each [`WINDOW_SECONDS`] long at most; none before the first row.
    pub fn link_window(&self) -> Result<Vec<Vec<f64>>> {
        let s = self.link_ref()?;
        let width = s.window.front().map_or(0, Vec::len);
        let mut cols: Vec<Vec<f64>> = (0..width)
            .map(|c| {
                s.window
                    .iter()
                    .map(|r| r.get(c).copied().unwrap_or(f64::NAN))
                    .collect()
            })
            .collect();
        if width > 0 {
            cols.push(s.faulted.iter().map(|&f| f64::from(u8::from(f))).collect());
        }
        Ok(cols)
    }

    /// Starts recording what arrives: the resampled rows (before faults), and on a
    /// Foxglove link the messages themselves.
    pub fn link_record(&mut self) -> Result<()> {
        let state = self.link_state()?;
        state.recording = Some(Vec::new());
        state.raw = state.serial.is_none().then(RawRecording::default);
        Ok(())
    }

    /// The recording so far as an MCAP bag (ROS 2 profile, uncompressed chunks): every
    /// message of a subscribed channel as it arrived, with its channel's schema, logged at
    /// the server's receive time; it reads back as any bag. Call it before
    /// [`Session::link_recording`], which ends the recording.
    pub fn link_recording_mcap(&self) -> Result<Vec<u8>> {
        let state = self.link_ref()?;
        let raw = state.raw.as_ref().ok_or_else(|| {
            Error::NotReady(if state.serial.is_some() {
                "a serial link's recording is kept as CSV only".into()
            } else {
                "press Record before keeping a recording".into()
            })
        })?;
        let fail = |e: mcap::McapError| Error::Serialize(format!("the recording as MCAP: {e}"));
        let mut w = mcap::WriteOptions::new()
            .compression(None)
            .profile("ros2")
            .library("echoleg")
            .create(std::io::Cursor::new(Vec::with_capacity(raw.bytes + 4096)))
            .map_err(fail)?;
        let mut ids = std::collections::BTreeMap::new();
        for (&id, [topic, schema_name, schema_encoding, schema, encoding]) in &raw.channels {
            let schema_id = w
                .add_schema(schema_name, schema_encoding, schema.as_bytes())
                .map_err(fail)?;
            let channel = w
                .add_channel(schema_id, topic, encoding, &Default::default())
                .map_err(fail)?;
            ids.insert(id, channel);
        }
        for (sequence, (id, ns, payload)) in raw.messages.iter().enumerate() {
            let Some(&channel_id) = ids.get(id) else {
                continue;
            };
            let header = mcap::records::MessageHeader {
                channel_id,
                sequence: sequence as u32,
                log_time: *ns,
                publish_time: *ns,
            };
            w.write_to_known_channel(&header, payload).map_err(fail)?;
        }
        w.finish().map_err(fail)?;
        Ok(w.into_inner().into_inner())
    }

    /// Ends the recording: a CSV log of it, the model's inputs and measured targets at its
    /// rate, `t` first, so that it loads and trains as any log (target columns the stream
    /// never carried left out, as are the rows before a late target's first sample).
    pub fn link_recording(&mut self) -> Result<String> {
        let state = self.link_state()?;
        if state.live.is_none() {
            return Err(Error::NotReady(
                "without a model the recording is the bag of the robot's messages (MCAP) only"
                    .into(),
            ));
        }
        let rows = state
            .recording
            .take()
            .ok_or_else(|| Error::NotReady("press Record before keeping a recording".into()))?;
        state.raw = None;
        let columns: Vec<usize> = (0..=state.names.len())
            .filter(|&c| c <= state.inputs || rows.iter().any(|r| r[c].is_finite()))
            .collect();
        let mut csv = String::from("t");
        for &c in &columns[1..] {
            csv.push(',');
            csv.push_str(&crate::deploy::csv_field(&state.names[c - 1]));
        }
        csv.push('\n');
        for r in rows
            .iter()
            .filter(|r| columns.iter().all(|&c| r[c].is_finite()))
        {
            csv.push_str(&format!("{:.6}", r[0]));
            for &c in &columns[1..] {
                csv.push_str(&format!(",{}", r[c]));
            }
            csv.push('\n');
        }
        Ok(csv)
    }

    /// What the link has done since it started.
    pub fn link_counts(&self) -> Result<LinkCounts> {
        Ok(self.link_ref()?.counts())
    }

    /// Ends the link (the model and files stay).
    pub fn link_stop(&mut self) {
        self.link = None;
    }
}

//! The model stepped on a live robot's stream ([`crate::data::link`]): frames in, the
//! rows the online resampler completes stepped through the same live sensor as the
//! simulated robot, each row's estimate out beside the measured force where the stream
//! carries it.

use super::*;
use crate::data::link::{Link, LinkEvent, LinkFrame};
use crate::data::resample::OnlineResampler;

/// A link's state: the protocol, the resampler onto the model's rate, the live sensor.
#[derive(Debug, Clone)]
pub(super) struct LinkState {
    link: Link,
    resampler: OnlineResampler,
    live: LiveSensor,
    /// The first message's time (ns): rows are timed in seconds after it.
    origin: Option<i64>,
    inputs: usize,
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
}

impl Session {
    /// Starts a link for the current model, from a zero reservoir state: its rows carry
    /// the model's inputs, which hold a row back until they come, then its targets (the
    /// measured force, NaN where the stream has none).
    pub fn link_start(&mut self) -> Result<()> {
        let sensor = self.sensor()?;
        let mut names = sensor.input_names.clone();
        names.extend(sensor.target_names.iter().cloned());
        let inputs = sensor.input_names.len();
        let rate = self.options.sample_rate;
        let live = LiveSensor::new(sensor, &names)?;
        self.link = Some(Box::new(LinkState {
            link: Link::new(),
            resampler: OnlineResampler::with_optional(&names, inputs, rate)?,
            live,
            origin: None,
            inputs,
        }));
        Ok(())
    }

    fn link_state(&mut self) -> Result<&mut LinkState> {
        self.link
            .as_deref_mut()
            .ok_or_else(|| Error::NotReady("connect to the robot after training".into()))
    }

    /// A text frame of the server's.
    pub fn link_text(&mut self, frame: &str) -> Result<LinkEvent> {
        self.link_state()?.link.text(frame)
    }

    /// Subscribes to every advertised channel echoleg reads: the text frame to send.
    pub fn link_subscribe(&mut self) -> Result<String> {
        let link = &mut self.link_state()?.link;
        let ids: Vec<u32> = (link.channels().into_iter())
            .filter(|c| c.unread.is_none())
            .map(|c| c.id)
            .collect();
        link.subscribe(&ids)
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
        let ns = sample
            .stamp_ns
            .unwrap_or_else(|| i64::try_from(sample.receive_ns).unwrap_or(i64::MAX));
        let origin = *state.origin.get_or_insert(ns);
        let t = ns.saturating_sub(origin) as f64 * 1e-9;
        for (name, v) in &sample.columns {
            state.resampler.push(name, t, *v);
        }
        let mut out = Vec::new();
        while let Some((t, row)) = state.resampler.pop() {
            let estimate = state.live.step(&row, faults)?;
            let mut r = Vec::with_capacity(1 + estimate.len() + row.len() - state.inputs);
            r.push(t);
            r.extend(estimate);
            r.extend_from_slice(&row[state.inputs..]);
            out.push(r);
        }
        Ok(out)
    }

    /// What the link has done since it started.
    pub fn link_counts(&self) -> Result<LinkCounts> {
        let s = self
            .link
            .as_deref()
            .ok_or_else(|| Error::NotReady("connect to the robot after training".into()))?;
        Ok(LinkCounts {
            rows: s.live.steps(),
            late_rows: s.resampler.late_rows,
            dropped: s.resampler.dropped,
        })
    }

    /// Ends the link (the model and files stay).
    pub fn link_stop(&mut self) {
        self.link = None;
    }
}

//! A live robot's stream as the Foxglove WebSocket protocol (`foxglove.websocket.v1`, what
//! ROS 2's `foxglove_bridge` serves) delivers it, read without I/O: the page's socket hands
//! each frame to a [`Link`], which says what the server announced and turns each message
//! into columns named exactly as a bag's ([`TopicReader`]: one decoder for bags and
//! streams), so a model trained on a bag of the robot maps its live stream as it is.
//!
//! Text frames are JSON objects with an `op`: `serverInfo`, `advertise`, `unadvertise` and
//! `status` are read, any other is ignored (the protocol grows). Binary frames start with
//! an opcode byte, integers little-endian: 0x01 message data (u32 subscription id, u64
//! receive time in ns, the payload), 0x02 time (u64 ns). Anything else, a truncated frame,
//! a channel or subscription never announced, a payload past
//! [`BAG_MESSAGE_BYTES`] or more channels than
//! [`COLUMNS`] is an error naming what and where, and changes
//! nothing the link holds.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use ts_rs::TS;

use super::bag::TopicReader;
use crate::error::{Error, Result};
use crate::limits::{BAG_MESSAGE_BYTES, COLUMNS};

/// The WebSocket subprotocol the page asks the server for.
pub const SUBPROTOCOL: &str = "foxglove.websocket.v1";

/// Bytes of a binary message data frame before its payload: opcode, subscription, time.
pub const MESSAGE_HEADER: usize = 1 + 4 + 8;

/// A channel the server advertised, and whether echoleg reads it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
pub struct ChannelInfo {
    /// The server's channel id.
    pub id: u32,
    /// The topic.
    pub topic: String,
    /// The message type (`sensor_msgs/msg/JointState`).
    pub schema_name: String,
    /// The message encoding (`cdr` for ROS 2).
    pub encoding: String,
    /// Why echoleg does not read it (a type it does not know, another encoding, a schema
    /// that does not parse); absent where it reads it.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[ts(optional)]
    pub unread: Option<String>,
}

/// What a text frame said.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS)]
#[serde(tag = "kind", rename_all = "camelCase")]
pub enum LinkEvent {
    /// The server's name and whether it lets a client publish (`clientPublish`).
    ServerInfo {
        /// The server's name.
        name: String,
        /// Whether the server takes client messages.
        publish: bool,
    },
    /// Channels announced (all of them so far, in id order).
    Channels {
        /// Every channel known, with whether it is read.
        channels: Vec<ChannelInfo>,
    },
    /// A status message (0 info, 1 warning, 2 error).
    Status {
        /// Its level.
        level: u8,
        /// Its text.
        message: String,
    },
    /// An operation this client has no use for, by its name.
    Ignored {
        /// The `op`.
        op: String,
    },
}

/// One message's columns.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkSample {
    /// The server's channel id.
    pub channel: u32,
    /// The channel's topic.
    pub topic: String,
    /// When the server received it (ns, the server's clock).
    pub receive_ns: u64,
    /// Its header stamp (ns) where it has one.
    pub stamp_ns: Option<i64>,
    /// Its columns, named as a bag's.
    pub columns: Vec<(String, f64)>,
}

/// What a binary frame held.
#[derive(Debug, Clone, PartialEq)]
pub enum LinkFrame {
    /// A message of a subscribed channel echoleg reads.
    Sample(LinkSample),
    /// The server's time (ns).
    Time(u64),
}

#[derive(Debug, Clone)]
struct Channel {
    info: ChannelInfo,
    reader: Option<TopicReader>,
    /// Its schema's encoding and text, as advertised: what a recording of it keeps.
    schema: (String, String),
}

/// A connection's state: what the server announced and what this client subscribed to.
#[derive(Debug, Clone, Default)]
pub struct Link {
    server: Option<String>,
    /// Whether the server takes client messages (`clientPublish`).
    publish: bool,
    /// Client channel id → the topic this client advertised on it.
    advertised: BTreeMap<u32, String>,
    channels: BTreeMap<u32, Channel>,
    /// Subscription id → channel id.
    subscriptions: BTreeMap<u32, u32>,
    next_subscription: u32,
}

fn field<'a>(v: &'a serde_json::Value, name: &str, op: &str) -> Result<&'a serde_json::Value> {
    v.get(name)
        .ok_or_else(|| Error::Link(format!("the server's {op} has no '{name}'")))
}

fn text_of(v: &serde_json::Value, name: &str, op: &str) -> Result<String> {
    field(v, name, op)?
        .as_str()
        .map(str::to_string)
        .ok_or_else(|| Error::Link(format!("the server's {op}: '{name}' is not text")))
}

fn id_of(v: &serde_json::Value, name: &str, op: &str) -> Result<u32> {
    field(v, name, op)?
        .as_u64()
        .and_then(|n| u32::try_from(n).ok())
        .ok_or_else(|| Error::Link(format!("the server's {op}: '{name}' is not a 32-bit id")))
}

impl Link {
    /// A link before the server said anything.
    pub fn new() -> Self {
        Self::default()
    }

    /// The server's name, once its `serverInfo` came.
    pub fn server(&self) -> Option<&str> {
        self.server.as_deref()
    }

    /// Every channel announced, in id order.
    pub fn channels(&self) -> Vec<ChannelInfo> {
        self.channels.values().map(|c| c.info.clone()).collect()
    }

    /// Reads a text frame. An error leaves the link as it was.
    pub fn text(&mut self, frame: &str) -> Result<LinkEvent> {
        let v: serde_json::Value = serde_json::from_str(frame)
            .map_err(|e| Error::Link(format!("a text frame is not JSON: {e}")))?;
        let op = v
            .get("op")
            .and_then(|o| o.as_str())
            .ok_or_else(|| Error::Link("a text frame has no 'op'".into()))?
            .to_string();
        match op.as_str() {
            "serverInfo" => {
                let name = text_of(&v, "name", &op)?;
                let publish = v
                    .get("capabilities")
                    .and_then(|c| c.as_array())
                    .is_some_and(|c| c.iter().any(|x| x.as_str() == Some("clientPublish")));
                self.server = Some(name.clone());
                self.publish = publish;
                Ok(LinkEvent::ServerInfo { name, publish })
            }
            "advertise" => {
                let list = field(&v, "channels", &op)?.as_array().ok_or_else(|| {
                    Error::Link("the server's advertise: 'channels' is not a list".into())
                })?;
                let mut added = Vec::with_capacity(list.len().min(COLUMNS));
                for c in list {
                    let id = id_of(c, "id", &op)?;
                    let topic = text_of(c, "topic", &op)?;
                    let encoding = text_of(c, "encoding", &op)?;
                    let schema_name = text_of(c, "schemaName", &op)?;
                    let schema = text_of(c, "schema", &op)?;
                    let schema_encoding = match c.get("schemaEncoding").and_then(|e| e.as_str()) {
                        Some(e) => e.to_string(),
                        // ROS 2's bridge names the message encoding only.
                        None if encoding == "cdr" => "ros2msg".to_string(),
                        None => encoding.clone(),
                    };
                    let (reader, unread) = match TopicReader::new(
                        &topic,
                        &schema_name,
                        &schema_encoding,
                        &encoding,
                        schema.as_bytes(),
                    ) {
                        Ok(Some(r)) => (Some(r), None),
                        Ok(None) => (None, Some(format!("echoleg does not read {schema_name}"))),
                        Err(e) => (None, Some(e)),
                    };
                    let info = ChannelInfo {
                        id,
                        topic,
                        schema_name,
                        encoding,
                        unread,
                    };
                    added.push((
                        id,
                        Channel {
                            info,
                            reader,
                            schema: (schema_encoding, schema),
                        },
                    ));
                }
                let known = self.channels.len()
                    + added
                        .iter()
                        .filter(|(id, _)| !self.channels.contains_key(id))
                        .count();
                if known > COLUMNS {
                    return Err(Error::Link(format!(
                        "the server advertises {known} channels, more than the {COLUMNS} a link holds"
                    )));
                }
                for (id, c) in added {
                    // A channel advertised again replaces the old one; its subscriptions end.
                    self.subscriptions.retain(|_, ch| *ch != id);
                    self.channels.insert(id, c);
                }
                Ok(LinkEvent::Channels {
                    channels: self.channels(),
                })
            }
            "unadvertise" => {
                let ids = field(&v, "channelIds", &op)?
                    .as_array()
                    .ok_or_else(|| {
                        Error::Link("the server's unadvertise: 'channelIds' is not a list".into())
                    })?
                    .iter()
                    .map(|x| {
                        x.as_u64()
                            .and_then(|n| u32::try_from(n).ok())
                            .ok_or_else(|| {
                                Error::Link(
                                    "the server's unadvertise: a channel id is not a 32-bit id"
                                        .into(),
                                )
                            })
                    })
                    .collect::<Result<Vec<_>>>()?;
                for id in ids {
                    self.channels.remove(&id);
                    self.subscriptions.retain(|_, ch| *ch != id);
                }
                Ok(LinkEvent::Channels {
                    channels: self.channels(),
                })
            }
            "status" => {
                let level = field(&v, "level", &op)?
                    .as_u64()
                    .and_then(|l| u8::try_from(l).ok())
                    .ok_or_else(|| {
                        Error::Link("the server's status: 'level' is not 0, 1 or 2".into())
                    })?;
                Ok(LinkEvent::Status {
                    level,
                    message: text_of(&v, "message", &op)?,
                })
            }
            _ => Ok(LinkEvent::Ignored { op }),
        }
    }

    /// Subscribes to `channels` (ids the server advertised, each read by echoleg): the
    /// text frame to send. A channel already subscribed is not again.
    pub fn subscribe(&mut self, channels: &[u32]) -> Result<String> {
        let mut subs = Vec::new();
        let mut next = self.next_subscription;
        let mut taken: Vec<u32> = Vec::new();
        for &id in channels {
            let c = self.channels.get(&id).ok_or_else(|| {
                Error::Link(format!("channel {id} was never advertised by the server"))
            })?;
            if let Some(why) = &c.info.unread {
                return Err(Error::Link(format!("topic {}: {why}", c.info.topic)));
            }
            if self.subscriptions.values().any(|ch| *ch == id) || taken.contains(&id) {
                continue;
            }
            subs.push(serde_json::json!({ "id": next, "channelId": id }));
            taken.push(id);
            next = next.wrapping_add(1);
        }
        for (k, id) in taken.into_iter().enumerate() {
            self.subscriptions
                .insert(self.next_subscription.wrapping_add(k as u32), id);
        }
        self.next_subscription = next;
        Ok(serde_json::json!({ "op": "subscribe", "subscriptions": subs }).to_string())
    }

    /// Channel `id` as a recording keeps it: its info, its schema's encoding and text.
    pub fn channel(&self, id: u32) -> Option<(&ChannelInfo, &str, &str)> {
        self.channels
            .get(&id)
            .map(|c| (&c.info, c.schema.0.as_str(), c.schema.1.as_str()))
    }

    /// Whether this client subscribed to channel `id`.
    pub fn is_subscribed(&self, id: u32) -> bool {
        self.subscriptions.values().any(|ch| *ch == id)
    }

    /// Whether the server said it takes client messages.
    pub fn can_publish(&self) -> bool {
        self.publish
    }

    /// Advertises `topics` (topic, message type, `ros2msg` schema) as client channels, CDR
    /// encoded, ids from 1: the text frame to send, and each topic's channel id. Refused
    /// where the server did not offer `clientPublish`, and while topics are advertised.
    pub fn advertise(&mut self, topics: &[(String, &str, String)]) -> Result<(String, Vec<u32>)> {
        if !self.publish {
            return Err(Error::Link(format!(
                "the server {} does not take client messages (no 'clientPublish' capability)",
                self.server.as_deref().unwrap_or("(not yet introduced)")
            )));
        }
        if !self.advertised.is_empty() {
            return Err(Error::Link(
                "this client's topics are advertised already".into(),
            ));
        }
        let ids: Vec<u32> = (1..=topics.len() as u32).collect();
        let channels: Vec<serde_json::Value> = (topics.iter().zip(&ids))
            .map(|((topic, schema_name, schema), id)| {
                serde_json::json!({
                    "id": id,
                    "topic": topic,
                    "encoding": "cdr",
                    "schemaName": schema_name,
                    "schema": schema,
                    "schemaEncoding": "ros2msg",
                })
            })
            .collect();
        self.advertised = (ids.iter().copied())
            .zip(topics.iter().map(|(t, _, _)| t.clone()))
            .collect();
        let frame = serde_json::json!({ "op": "advertise", "channels": channels }).to_string();
        Ok((frame, ids))
    }

    /// Withdraws what [`Link::advertise`] announced: the text frame to send, none where
    /// nothing was.
    pub fn unadvertise(&mut self) -> Option<String> {
        if self.advertised.is_empty() {
            return None;
        }
        let ids: Vec<u32> = std::mem::take(&mut self.advertised).into_keys().collect();
        Some(serde_json::json!({ "op": "unadvertise", "channelIds": ids }).to_string())
    }

    /// A client message data frame (opcode 0x01, u32 channel id, the payload) on a channel
    /// this client advertised.
    pub fn message(&self, channel: u32, payload: &[u8]) -> Result<Vec<u8>> {
        if !self.advertised.contains_key(&channel) {
            return Err(Error::Link(format!(
                "client channel {channel} was never advertised"
            )));
        }
        let mut frame = Vec::with_capacity(5 + payload.len());
        frame.push(0x01);
        frame.extend_from_slice(&channel.to_le_bytes());
        frame.extend_from_slice(payload);
        Ok(frame)
    }

    /// Reads a binary frame. An error names what was wrong and leaves the link as it was.
    pub fn binary(&mut self, frame: &[u8]) -> Result<LinkFrame> {
        let Some((&opcode, rest)) = frame.split_first() else {
            return Err(Error::Link("an empty binary frame".into()));
        };
        match opcode {
            0x01 => {
                if frame.len() < MESSAGE_HEADER {
                    return Err(Error::Link(format!(
                        "a message data frame of {} bytes, shorter than its {MESSAGE_HEADER}-byte header",
                        frame.len()
                    )));
                }
                let sub = u32::from_le_bytes([rest[0], rest[1], rest[2], rest[3]]);
                let mut t = [0u8; 8];
                t.copy_from_slice(&rest[4..12]);
                let receive_ns = u64::from_le_bytes(t);
                let payload = &rest[12..];
                let id = *self.subscriptions.get(&sub).ok_or_else(|| {
                    Error::Link(format!(
                        "a message for subscription {sub}, which this client never made"
                    ))
                })?;
                let c = self.channels.get(&id).ok_or_else(|| {
                    Error::Link(format!(
                        "a message on channel {id}, which the server no longer advertises"
                    ))
                })?;
                if payload.len() > BAG_MESSAGE_BYTES {
                    return Err(Error::Link(format!(
                        "topic {}: a message of {} bytes, more than the {} MiB a message may have",
                        c.info.topic,
                        payload.len(),
                        BAG_MESSAGE_BYTES / (1024 * 1024)
                    )));
                }
                let reader = c.reader.as_ref().ok_or_else(|| {
                    Error::Link(format!("topic {}: not read by echoleg", c.info.topic))
                })?;
                let (stamp_ns, columns) = reader.read(payload).map_err(|e| {
                    Error::Link(format!(
                        "topic {} ({}): a message {e}",
                        c.info.topic, c.info.schema_name
                    ))
                })?;
                Ok(LinkFrame::Sample(LinkSample {
                    channel: id,
                    topic: c.info.topic.clone(),
                    receive_ns,
                    stamp_ns,
                    columns,
                }))
            }
            0x02 => {
                if rest.len() < 8 {
                    return Err(Error::Link(format!(
                        "a time frame of {} bytes, shorter than its 9",
                        frame.len()
                    )));
                }
                let mut t = [0u8; 8];
                t.copy_from_slice(&rest[..8]);
                Ok(LinkFrame::Time(u64::from_le_bytes(t)))
            }
            op => Err(Error::Link(format!(
                "a binary frame with opcode 0x{op:02x}, which this client does not read"
            ))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const WRENCH: &str = "std_msgs/Header header\ngeometry_msgs/Wrench wrench\n================================================================================\nMSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n================================================================================\nMSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n================================================================================\nMSG: geometry_msgs/Wrench\nVector3 force\nVector3 torque\n================================================================================\nMSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z";

    fn advertise(id: u32, topic: &str, schema_name: &str, schema: &str) -> String {
        serde_json::json!({
            "op": "advertise",
            "channels": [{ "id": id, "topic": topic, "encoding": "cdr", "schemaName": schema_name, "schema": schema }]
        })
        .to_string()
    }

    /// A WrenchStamped as CDR (little-endian): stamp, frame id, force, torque.
    fn wrench_payload(sec: i32, fz: f64) -> Vec<u8> {
        let mut p = vec![0x00, 0x01, 0x00, 0x00];
        p.extend(sec.to_le_bytes());
        p.extend(5u32.to_le_bytes());
        p.extend(2u32.to_le_bytes()); // "a\0"
        p.extend(b"a\0");
        while (p.len() - 4) % 8 != 0 {
            p.push(0);
        }
        for v in [1.0, 2.0, fz, 0.1, 0.2, 0.3f64] {
            p.extend(v.to_le_bytes());
        }
        p
    }

    fn message(sub: u32, t: u64, payload: &[u8]) -> Vec<u8> {
        let mut f = vec![0x01];
        f.extend(sub.to_le_bytes());
        f.extend(t.to_le_bytes());
        f.extend(payload);
        f
    }

    #[test]
    fn a_wrench_stream_reads_as_a_bags_columns() {
        let mut link = Link::new();
        let info = link
            .text(r#"{"op":"serverInfo","name":"foxglove_bridge","capabilities":["clientPublish","time"]}"#)
            .unwrap();
        assert_eq!(
            info,
            LinkEvent::ServerInfo {
                name: "foxglove_bridge".into(),
                publish: true
            }
        );
        let LinkEvent::Channels { channels } = link
            .text(&advertise(
                7,
                "/fl/wrench",
                "geometry_msgs/msg/WrenchStamped",
                WRENCH,
            ))
            .unwrap()
        else {
            panic!("channels");
        };
        assert_eq!(channels[0].unread, None, "{channels:?}");
        let sub = link.subscribe(&[7]).unwrap();
        assert_eq!(
            sub,
            r#"{"op":"subscribe","subscriptions":[{"channelId":7,"id":0}]}"#
        );
        // Subscribing again asks nothing more.
        assert!(
            link.subscribe(&[7])
                .unwrap()
                .contains(r#""subscriptions":[]"#)
        );
        let LinkFrame::Sample(s) = link
            .binary(&message(0, 99, &wrench_payload(3, 12.5)))
            .unwrap()
        else {
            panic!("sample");
        };
        assert_eq!(s.receive_ns, 99);
        assert_eq!(s.stamp_ns, Some(3_000_000_005));
        assert!(
            s.columns.contains(&("fl_wrench_fz".to_string(), 12.5)),
            "{:?}",
            s.columns
        );
    }

    #[test]
    fn hostile_frames_are_named_and_change_nothing() {
        let mut link = Link::new();
        link.text(&advertise(
            1,
            "/fl/wrench",
            "geometry_msgs/msg/WrenchStamped",
            WRENCH,
        ))
        .unwrap();
        link.subscribe(&[1]).unwrap();
        let cases: Vec<(Vec<u8>, &str)> = vec![
            (vec![], "empty"),
            (vec![0x07, 1, 2], "opcode 0x07"),
            (vec![0x01, 0, 0], "shorter than its 13-byte header"),
            (message(5, 0, &[]), "subscription 5"),
            (
                message(0, 0, &wrench_payload(1, 1.0)[..20]),
                "topic /fl/wrench",
            ),
            (vec![0x02, 1, 2], "time frame"),
        ];
        for (frame, said) in cases {
            let e = link.binary(&frame).unwrap_err().to_string();
            assert!(e.contains(said), "{said}: {e}");
        }
        // A payload past the limit is refused before it is decoded.
        let big = message(0, 0, &vec![0u8; BAG_MESSAGE_BYTES + 1]);
        assert!(link.binary(&big).unwrap_err().to_string().contains("MiB"));
        for (text, said) in [
            ("not json", "not JSON"),
            (r#"{"no":"op"}"#, "no 'op'"),
            (r#"{"op":"advertise"}"#, "'channels'"),
            (r#"{"op":"advertise","channels":[{"id":-1}]}"#, "32-bit id"),
            (r#"{"op":"status","level":9000,"message":"x"}"#, "'level'"),
        ] {
            let e = link.text(text).unwrap_err().to_string();
            assert!(e.contains(said), "{said}: {e}");
        }
        // Nothing above changed what the link holds: the subscription still reads.
        assert!(matches!(
            link.binary(&message(0, 1, &wrench_payload(1, 2.0)))
                .unwrap(),
            LinkFrame::Sample(_)
        ));
        // An unknown op is ignored; a schema that does not parse is said per channel.
        assert!(matches!(
            link.text(r#"{"op":"connectionGraphUpdate"}"#).unwrap(),
            LinkEvent::Ignored { .. }
        ));
        let LinkEvent::Channels { channels } = link
            .text(&advertise(
                2,
                "/bad",
                "geometry_msgs/msg/WrenchStamped",
                "float64[ x",
            ))
            .unwrap()
        else {
            panic!("channels");
        };
        let bad = channels.iter().find(|c| c.id == 2).unwrap();
        assert!(
            bad.unread
                .as_deref()
                .is_some_and(|w| w.contains("cannot be parsed")),
            "{bad:?}"
        );
        assert!(
            link.subscribe(&[2])
                .unwrap_err()
                .to_string()
                .contains("/bad")
        );
        let skipped = link
            .text(&advertise(
                3,
                "/cam",
                "sensor_msgs/msg/Image",
                "uint8[] data",
            ))
            .unwrap();
        let LinkEvent::Channels { channels } = skipped else {
            panic!()
        };
        assert!(channels.iter().any(|c| c.id == 3
            && c.unread.as_deref() == Some("echoleg does not read sensor_msgs/msg/Image")));
    }

    #[test]
    fn a_flood_of_channels_is_refused_whole() {
        let mut link = Link::new();
        let many: Vec<serde_json::Value> = (0..=COLUMNS as u32)
            .map(|id| serde_json::json!({ "id": id, "topic": format!("/t{id}"), "encoding": "cdr", "schemaName": "sensor_msgs/msg/Image", "schema": "" }))
            .collect();
        let e = link
            .text(&serde_json::json!({ "op": "advertise", "channels": many }).to_string())
            .unwrap_err();
        assert!(e.to_string().contains("more than the"), "{e}");
        assert!(link.channels().is_empty());
    }

    #[test]
    fn publishing_needs_the_servers_client_publish_and_frames_follow_the_spec() {
        let topics = vec![(
            "/echoleg/FR/grf".to_string(),
            "geometry_msgs/msg/WrenchStamped",
            WRENCH.to_string(),
        )];
        let mut link = Link::new();
        link.text(r#"{"op":"serverInfo","name":"bridge","capabilities":["time"]}"#)
            .unwrap();
        let e = link.advertise(&topics).unwrap_err().to_string();
        assert!(e.contains("bridge") && e.contains("clientPublish"), "{e}");
        link.text(r#"{"op":"serverInfo","name":"bridge","capabilities":["clientPublish"]}"#)
            .unwrap();
        let (frame, ids) = link.advertise(&topics).unwrap();
        assert_eq!(ids, vec![1]);
        let v: serde_json::Value = serde_json::from_str(&frame).unwrap();
        assert_eq!(v["op"], "advertise");
        assert_eq!(v["channels"][0]["topic"], "/echoleg/FR/grf");
        assert_eq!(v["channels"][0]["encoding"], "cdr");
        assert_eq!(v["channels"][0]["schemaEncoding"], "ros2msg");
        assert!(link.advertise(&topics).is_err(), "advertised twice");
        let m = link.message(1, &[9, 8]).unwrap();
        assert_eq!(m, vec![0x01, 1, 0, 0, 0, 9, 8]);
        assert!(link.message(2, &[]).is_err());
        let un: serde_json::Value = serde_json::from_str(&link.unadvertise().unwrap()).unwrap();
        assert_eq!(
            un,
            serde_json::json!({ "op": "unadvertise", "channelIds": [1] })
        );
        assert!(link.unadvertise().is_none());
        assert!(link.message(1, &[]).is_err());
    }
}

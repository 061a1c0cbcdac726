//! ROS 2 bags in MCAP: written with the `mcap` crate's own writer (chunked and not,
//! zstd / lz4 / no compression) and CDR payloads, read back as a table, trained on by the
//! CLI as the CSV they came from is, and refused by topic and message when damaged.

use crate::common;

use crate::common::echoleg;

use std::collections::BTreeMap;
use std::io::Cursor;
use std::path::Path;

use echoleg::app::session::Session;
use echoleg::data::read::read_table;
use echoleg::data::table::Table;
use mcap::records::MessageHeader;
use mcap::{WriteOptions, Writer};
use proptest::prelude::*;
use re_cdr::{CdrWriter, LittleEndian};

const SEP: &str =
    "\n================================================================================\n";

fn header_deps(with_time: bool) -> String {
    let mut s =
        format!("{SEP}MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id");
    if with_time {
        s += &format!("{SEP}MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec");
    }
    s
}

fn joint_state_schema() -> String {
    "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort"
        .to_string()
        + &header_deps(true)
}

fn wrench_schema() -> String {
    "std_msgs/Header header\ngeometry_msgs/Wrench wrench".to_string()
        + &header_deps(false)
        + &format!("{SEP}MSG: geometry_msgs/Wrench\nVector3  force\nVector3  torque")
        + &format!("{SEP}MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z")
}

/// One topic of a bag to write: its messages as (log time ns, CDR payload).
struct Topic {
    topic: String,
    schema: (&'static str, String),
    messages: Vec<(u64, Vec<u8>)>,
}

fn cdr(write: impl FnOnce(&mut CdrWriter<'_, LittleEndian>)) -> Vec<u8> {
    let mut body = Vec::new();
    write(&mut CdrWriter::new(&mut body));
    let mut p = vec![0, 1, 0, 0];
    p.extend(body);
    p
}

fn stamp(w: &mut CdrWriter<'_, LittleEndian>, ns: u64) {
    w.write_i32((ns / 1_000_000_000) as i32);
    w.write_u32((ns % 1_000_000_000) as u32);
    w.write_string("base_link");
}

fn joint_state(ns: u64, names: &[String], q: &[f64], tau: &[f64]) -> Vec<u8> {
    cdr(|w| {
        stamp(w, ns);
        w.write_sequence_length(names.len());
        for n in names {
            w.write_string(n);
        }
        for x in [q, &[], tau] {
            w.write_sequence_length(x.len());
            for &v in x {
                w.write_f64(v);
            }
        }
    })
}

fn wrench(ns: u64, f: [f64; 3]) -> Vec<u8> {
    cdr(|w| {
        stamp(w, ns);
        for v in f.into_iter().chain([0.0, 0.0, 0.0]) {
            w.write_f64(v);
        }
    })
}

/// Writes `topics` as one bag, messages in log-time order across topics.
fn write_bag(options: WriteOptions, topics: &[Topic]) -> Vec<u8> {
    let mut w: Writer<Cursor<Vec<u8>>> = options.create(Cursor::new(Vec::new())).unwrap();
    let mut all = Vec::new();
    for t in topics {
        let schema = w
            .add_schema(t.schema.0, "ros2msg", t.schema.1.as_bytes())
            .unwrap();
        let channel = w
            .add_channel(schema, &t.topic, "cdr", &BTreeMap::new())
            .unwrap();
        all.extend(t.messages.iter().map(|(ns, p)| (*ns, channel, p)));
    }
    all.sort_by_key(|(ns, c, _)| (*ns, *c));
    for (i, (ns, channel, p)) in all.into_iter().enumerate() {
        let header = MessageHeader {
            channel_id: channel,
            sequence: i as u32,
            log_time: ns,
            publish_time: ns,
        };
        w.write_to_known_channel(&header, p).unwrap();
    }
    w.finish().unwrap();
    w.into_inner().into_inner()
}

const LEGS: [&str; 4] = ["FL", "FR", "HL", "HR"];
const JOINTS: [&str; 3] = ["hip1", "hip2", "knee"];
/// The shipped logs' first sample, as a robot's clock would stamp it.
const T0_NS: u64 = 1_734_000_000_000_000_000;

/// The shipped log as a robot would record it: one JointState topic of 12 joints at 200 Hz
/// and four WrenchStamped topics at 40 Hz, foreign names, each upsampled linearly from
/// the 20 Hz log, so that resampling at 20 Hz gives the log back.
fn robot_bag(csv: &Table, options: WriteOptions) -> Vec<u8> {
    write_bag(options, &robot_topics(csv))
}

/// [`robot_bag`]'s topics.
fn robot_topics(csv: &Table) -> Vec<Topic> {
    let col = |name: &str| {
        let i = csv.column(name, "test").unwrap();
        csv.matrix(&[i]).unwrap()
    };
    let names: Vec<String> = LEGS
        .iter()
        .flat_map(|l| {
            JOINTS
                .iter()
                .map(move |j| format!("{}_{j}_joint", l.to_lowercase()))
        })
        .collect();
    let tau: Vec<Vec<f64>> = LEGS
        .iter()
        .flat_map(|l| JOINTS.iter().map(move |j| format!("{l}_{j}_tau")))
        .map(|n| col(&n))
        .collect();
    let q: Vec<Vec<f64>> = LEGS
        .iter()
        .flat_map(|l| JOINTS.iter().map(move |j| format!("{l}_{j}_q")))
        .map(|n| col(&n))
        .collect();
    let grf: Vec<Vec<f64>> = LEGS.iter().map(|l| col(&format!("{l}_grf"))).collect();
    let rows = csv.rows();
    // The log's value at fractional sample s, linear between samples.
    let at = |x: &[f64], s: f64| {
        let i = (s.floor() as usize).min(rows - 2);
        x[i] + (x[i + 1] - x[i]) * (s - i as f64)
    };
    let mut topics = vec![Topic {
        topic: "/lowlevel/joint_states".into(),
        schema: ("sensor_msgs/msg/JointState", joint_state_schema()),
        messages: (0..=(rows - 1) * 10)
            .map(|k| {
                let ns = T0_NS + k as u64 * 5_000_000;
                let s = k as f64 / 10.0;
                let q: Vec<f64> = q.iter().map(|x| at(x, s)).collect();
                let tau: Vec<f64> = tau.iter().map(|x| at(x, s)).collect();
                // Logged a little after it was stamped, as a bus delivers it.
                (
                    ns + 700_000 + (k as u64 % 3) * 100_000,
                    joint_state(ns, &names, &q, &tau),
                )
            })
            .collect(),
    }];
    for (l, g) in LEGS.iter().zip(&grf) {
        topics.push(Topic {
            topic: format!("/feet/{}/wrench", l.to_lowercase()),
            schema: ("geometry_msgs/msg/WrenchStamped", wrench_schema()),
            messages: (0..=(rows - 1) * 2)
                .map(|k| {
                    let ns = T0_NS + k as u64 * 25_000_000;
                    let fz = at(g, k as f64 / 2.0);
                    (ns + 1_000_000, wrench(ns, [0.1 * fz, -0.05 * fz, fz]))
                })
                .collect(),
        });
    }
    topics
}

fn uphill() -> Table {
    Table::parse("uphill.csv", &common::shipped("uphill")).unwrap()
}

fn values(t: &Table, name: &str) -> Vec<f64> {
    t.matrix(&[t.column(name, "test").unwrap()]).unwrap()
}

fn options() -> [(&'static str, WriteOptions); 4] {
    [
        (
            "chunked, zstd",
            WriteOptions::new().compression(Some(mcap::Compression::Zstd)),
        ),
        (
            "chunked, lz4",
            WriteOptions::new().compression(Some(mcap::Compression::Lz4)),
        ),
        (
            "chunked, uncompressed",
            WriteOptions::new().compression(None),
        ),
        (
            "unchunked",
            WriteOptions::new().compression(None).use_chunks(false),
        ),
    ]
}

#[test]
fn a_robots_bag_reads_back_as_the_log_it_was_recorded_from() {
    let csv = uphill();
    for (what, options) in options() {
        let bytes = robot_bag(&csv, options);
        let bag = read_table("walk.mcap", &bytes, 20.0).unwrap();
        assert_eq!(bag.rows(), csv.rows(), "{what}");
        let t = values(&bag, "t");
        assert!(
            (t[1] - t[0] - 0.05).abs() < 1e-9 && t[0].abs() < 1e-9,
            "{what}: {:?}",
            &t[..2]
        );
        for l in LEGS {
            for j in JOINTS {
                let name = format!("{}_{j}_joint", l.to_lowercase());
                for (suffix, log) in [("tau", "tau"), ("q", "q")] {
                    let got = values(&bag, &format!("{name}_{suffix}"));
                    let want = values(&csv, &format!("{l}_{j}_{log}"));
                    let worst = got
                        .iter()
                        .zip(&want)
                        .map(|(a, b)| (a - b).abs())
                        .fold(0.0, f64::max);
                    assert!(worst < 1e-6, "{what}: {name}_{suffix} differs by {worst}");
                }
            }
            let got = values(&bag, &format!("feet_{}_wrench_fz", l.to_lowercase()));
            let want = values(&csv, &format!("{l}_grf"));
            let worst = got
                .iter()
                .zip(&want)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(worst < 1e-6, "{what}: {l} fz differs by {worst}");
        }
        let notes = bag.notes().join("\n");
        for said in [
            "resampled 48 columns of a ROS 2 bag's 5 topics to 20 Hz (linear interpolation): 5000 rows from 0.000 s to 249.950 s",
            "/lowlevel/joint_states (sensor_msgs/msg/JointState): 49991 messages at 200.0 Hz, header stamps",
            "/feet/hr/wrench (geometry_msgs/msg/WrenchStamped): 9999 messages at 40.0 Hz, header stamps",
        ] {
            assert!(notes.contains(said), "{what}: {notes}");
        }
    }
}

#[test]
fn a_bag_is_resampled_at_the_rate_asked_for_with_contact_flags_held() {
    let contact = Topic {
        topic: "/foot_contact".into(),
        schema: ("std_msgs/msg/Float64MultiArray", multi_array_schema()),
        // 0 then 1 at 10 Hz: held, never 0.5.
        messages: (0..20u64)
            .map(|k| (T0_NS + k * 100_000_000, multi_array(&[(k % 2) as f64])))
            .collect(),
    };
    let ramp = Topic {
        topic: "/ramp".into(),
        schema: ("std_msgs/msg/Float64MultiArray", multi_array_schema()),
        messages: (0..20u64)
            .map(|k| (T0_NS + k * 100_000_000, multi_array(&[k as f64])))
            .collect(),
    };
    let bag = read_table(
        "c.mcap",
        &write_bag(WriteOptions::new(), &[contact, ramp]),
        40.0,
    )
    .unwrap();
    assert_eq!(bag.rows(), 77);
    let held = values(&bag, "foot_contact_0");
    assert!(held.iter().all(|&v| v == 0.0 || v == 1.0), "{held:?}");
    assert_eq!(&held[..6], &[0.0, 0.0, 0.0, 0.0, 1.0, 1.0]);
    let ramp = values(&bag, "ramp_0");
    assert!(
        (ramp[1] - 0.25).abs() < 1e-9 && (ramp[76] - 19.0).abs() < 1e-9,
        "{ramp:?}"
    );
    // Log time, as these messages have no header.
    assert!(
        bag.notes().join(" ").contains("log time"),
        "{:?}",
        bag.notes()
    );
}

fn multi_array_schema() -> String {
    format!(
        "MultiArrayLayout layout\nfloat64[] data{SEP}MSG: std_msgs/MultiArrayLayout\nMultiArrayDimension[] dim\nuint32 data_offset{SEP}MSG: std_msgs/MultiArrayDimension\nstring label\nuint32 size\nuint32 stride"
    )
}

fn multi_array(data: &[f64]) -> Vec<u8> {
    cdr(|w| {
        w.write_sequence_length(0);
        w.write_u32(0);
        w.write_sequence_length(data.len());
        for &v in data {
            w.write_f64(v);
        }
    })
}

#[test]
fn unitree_foot_force_and_motor_torques_get_leg_names() {
    // Abridged LowState: the fields echoleg reads, with others around them.
    let schema = format!(
        "uint8[2] head\nuint32 tick\nMotorState[20] motor_state\nint16[4] foot_force\nint16[4] foot_force_est{SEP}MSG: unitree_go/MotorState\nuint8 mode\nfloat32 q\nfloat32 dq\nfloat32 ddq\nfloat32 tau_est\nint8 temperature"
    );
    let low_state = |k: u64| {
        cdr(|w| {
            w.write_u8(0xFE);
            w.write_u8(0xEF);
            w.write_u32(k as u32);
            for m in 0..20 {
                w.write_u8(1);
                w.write_f32(m as f32);
                w.write_f32(0.0);
                w.write_f32(0.0);
                w.write_f32(0.5 * m as f32);
                w.write_i8(30);
            }
            for f in [10, 20, 30, 40] {
                w.write_i16(f + k as i16);
            }
            for _ in 0..4 {
                w.write_i16(0);
            }
        })
    };
    let topic = Topic {
        topic: "/lowstate".into(),
        schema: ("unitree_go/msg/LowState", schema),
        messages: (0..50u64)
            .map(|k| (T0_NS + k * 2_000_000, low_state(k)))
            .collect(),
    };
    let bag = read_table("go2.mcap", &write_bag(WriteOptions::new(), &[topic]), 500.0).unwrap();
    assert_eq!(values(&bag, "RL_foot_force")[0], 40.0);
    assert_eq!(values(&bag, "FR_foot_force")[3], 13.0);
    assert_eq!(values(&bag, "FL_calf_tau")[0], 2.5);
    assert_eq!(values(&bag, "RL_hip_q")[0], 9.0);
    // The suggested mapping takes the torques as inputs and the foot forces as targets.
    let m = echoleg::data::mapping::suggest_mapping(bag.header());
    assert_eq!(m.inputs.len(), 12, "{m:?}");
    assert_eq!(
        m.targets,
        [
            "FR_foot_force",
            "FL_foot_force",
            "RR_foot_force",
            "RL_foot_force"
        ]
    );
}

#[test]
fn a_go1_low_state_is_read_by_its_fields_whatever_its_type_is_called() {
    // The Go1's ROS 2 message: another package, and fields around the ones echoleg reads.
    let schema = format!(
        "uint8[2] head\nuint8 level_flag\nMotorState[20] motor_state\nint16[4] foot_force\nint16[4] foot_force_est\nuint32 tick{SEP}MSG: ros2_unitree_legged_msgs/MotorState\nuint8 mode\nfloat32 q\nfloat32 dq\nfloat32 ddq\nfloat32 tau_est\nfloat32 q_raw\nint8 temperature"
    );
    let low_state = |k: u64| {
        cdr(|w| {
            w.write_u8(0xFE);
            w.write_u8(0xEF);
            w.write_u8(0xFF);
            for m in 0..20 {
                w.write_u8(10);
                w.write_f32(m as f32);
                w.write_f32(0.1);
                w.write_f32(0.0);
                w.write_f32(-0.25 * m as f32);
                w.write_f32(0.0);
                w.write_i8(35);
            }
            for f in [100, 200, 300, 400] {
                w.write_i16(f + k as i16);
            }
            for _ in 0..4 {
                w.write_i16(0);
            }
            w.write_u32(k as u32);
        })
    };
    let topic = Topic {
        topic: "/low_state".into(),
        schema: ("ros2_unitree_legged_msgs/msg/LowState", schema),
        messages: (0..50u64)
            .map(|k| (T0_NS + k * 2_000_000, low_state(k)))
            .collect(),
    };
    let bag = read_table("go1.mcap", &write_bag(WriteOptions::new(), &[topic]), 500.0).unwrap();
    assert_eq!(values(&bag, "FR_foot_force")[0], 100.0);
    assert_eq!(values(&bag, "RL_foot_force")[2], 402.0);
    assert_eq!(values(&bag, "FL_calf_tau")[0], -1.25);
    assert_eq!(values(&bag, "RL_calf_q")[0], 11.0);
    // A message without a LowState's fields is still skipped, and said so.
    let other = Topic {
        topic: "/status".into(),
        schema: (
            "acme_msgs/msg/Status",
            "int16[4] foot_force\nuint8 mode".into(),
        ),
        messages: vec![(
            T0_NS,
            cdr(|w| {
                for _ in 0..4 {
                    w.write_i16(0);
                }
                w.write_u8(0);
            }),
        )],
    };
    let e = read_table(
        "other.mcap",
        &write_bag(WriteOptions::new(), &[other]),
        20.0,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("acme_msgs/msg/Status"), "{e}");
}

#[test]
fn a_gap_in_a_bag_cuts_it_into_runs_instead_of_being_interpolated() {
    // One joint at 100 Hz for 4 s, silent for 0.8 s from 1.5 s (a dropped bus), and for
    // 0.1 s from 3.0 s (two samples at 20 Hz, interpolated as before).
    let names = vec!["fl_knee_joint".to_string()];
    let silent = |s: f64| (1.5 < s && s < 2.3) || (3.0 < s && s < 3.1);
    let messages: Vec<(u64, Vec<u8>)> = (0..=400u64)
        .filter(|&k| !silent(k as f64 / 100.0))
        .map(|k| {
            let ns = T0_NS + k * 10_000_000;
            let s = k as f64 / 100.0;
            (ns, joint_state(ns, &names, &[s.sin()], &[s]))
        })
        .collect();
    let topic = Topic {
        topic: "/joint_states".into(),
        schema: ("sensor_msgs/msg/JointState", joint_state_schema()),
        messages,
    };
    let bag = read_table("gap.mcap", &write_bag(WriteOptions::new(), &[topic]), 20.0).unwrap();
    let runs = bag.runs();
    assert_eq!(runs.len(), 2, "{runs:?}");
    let t = values(&bag, "t");
    // No sample is invented inside the long gap; each run's rows are from its own messages.
    assert!(t.iter().all(|&s| !(1.5 < s && s < 2.3)), "{t:?}");
    assert!(
        (t[runs[0].end - 1] - 1.5).abs() < 1e-9 && (t[runs[1].start] - 2.3).abs() < 1e-9,
        "{} {}",
        t[runs[0].end - 1],
        t[runs[1].start]
    );
    // The short gap is interpolated across: 3.05 s is there, its torque on the line.
    let tau = values(&bag, "fl_knee_joint_tau");
    let k = t.iter().position(|&s| (s - 3.05).abs() < 1e-9).unwrap();
    assert!((tau[k] - 3.05).abs() < 1e-9);
    assert!(
        bag.notes().iter().any(|n| n.contains("cut into runs")),
        "{:?}",
        bag.notes()
    );
    // The session loads it as one file a run, each from a zero state.
    let mut s = echoleg::app::session::Session::new();
    s.load_table(bag).unwrap();
    let files: Vec<String> = s.files().into_iter().map(|f| f.name).collect();
    assert_eq!(files, ["gap.mcap · run 1", "gap.mcap · run 2"]);
}

fn small_bag(options: WriteOptions) -> Vec<u8> {
    let csv = Table::parse("u.csv", common::log(200, 0.0).as_bytes()).unwrap();
    let names = vec!["FL_knee".to_string(), "FR_knee".to_string()];
    let a = values(&csv, "FL_knee_tau");
    let b = values(&csv, "FR_knee_tau");
    let topic = Topic {
        topic: "/joint_states".into(),
        schema: ("sensor_msgs/msg/JointState", joint_state_schema()),
        messages: (0..200)
            .map(|k| {
                let ns = T0_NS + k as u64 * 50_000_000;
                (ns, joint_state(ns, &names, &[0.0, 0.0], &[a[k], b[k]]))
            })
            .collect(),
    };
    write_bag(options, &[topic])
}

fn error(bytes: &[u8]) -> String {
    read_table("bad.mcap", bytes, 20.0).unwrap_err().to_string()
}

#[test]
fn a_damaged_bag_is_refused_by_topic_and_message_and_the_session_keeps_its_files() {
    let mut s = Session::new();
    s.load("walk.csv", common::log(300, 0.0).as_bytes())
        .unwrap();
    let before = s.file_count();

    // Truncated in the middle of a chunk.
    let whole = small_bag(WriteOptions::new().compression(Some(mcap::Compression::Zstd)));
    let cut = &whole[..whole.len() / 2];
    let e = error(cut);
    assert!(
        e.starts_with("bad.mcap: ") && e.contains("truncated"),
        "{e}"
    );
    assert!(s.load("bad.mcap", cut).is_err());

    // A flipped byte inside an uncompressed chunk: its CRC no longer matches.
    let mut flipped = small_bag(WriteOptions::new().compression(None));
    let at = flipped.len() / 3;
    flipped[at] ^= 0x40;
    let e = error(&flipped);
    assert!(e.contains("checksum does not match"), "{e}");

    // Unchunked, a payload cut short: the message is named by topic and index.
    let names = vec!["FL_knee".to_string()];
    let mut messages: Vec<(u64, Vec<u8>)> = (0..10u64)
        .map(|k| {
            (
                T0_NS + k * 50_000_000,
                joint_state(T0_NS + k * 50_000_000, &names, &[0.0], &[1.0]),
            )
        })
        .collect();
    messages[6].1.truncate(30);
    let bad = Topic {
        topic: "/joint_states".into(),
        schema: ("sensor_msgs/msg/JointState", joint_state_schema()),
        messages,
    };
    let e = error(&write_bag(WriteOptions::new().use_chunks(false), &[bad]));
    assert!(
        e.contains("message 7 of topic /joint_states (sensor_msgs/msg/JointState)")
            && e.contains("ends before"),
        "{e}"
    );

    // A message whose layout is not JointState's: more efforts than names.
    let wrong = Topic {
        topic: "/joint_states".into(),
        schema: ("sensor_msgs/msg/JointState", joint_state_schema()),
        messages: vec![(T0_NS, joint_state(T0_NS, &names, &[], &[1.0, 2.0]))],
    };
    let e = error(&write_bag(WriteOptions::new(), &[wrong]));
    assert!(
        e.contains("message 1 of topic /joint_states")
            && e.contains("1 names but 2 values in effort[]"),
        "{e}"
    );

    // A schema that cannot be parsed.
    let garbled = Topic {
        topic: "/joint_states".into(),
        schema: ("sensor_msgs/msg/JointState", "float64[x] position".into()),
        messages: vec![(T0_NS, vec![0, 1, 0, 0])],
    };
    let e = error(&write_bag(WriteOptions::new(), &[garbled]));
    assert!(
        e.contains("topic /joint_states: its schema sensor_msgs/msg/JointState cannot be parsed"),
        "{e}"
    );

    // Only topics echoleg does not read.
    let tf = Topic {
        topic: "/tf".into(),
        schema: (
            "tf2_msgs/msg/TFMessage",
            "geometry_msgs/TransformStamped[] transforms".into(),
        ),
        messages: vec![(T0_NS, vec![0, 1, 0, 0, 0, 0, 0, 0])],
    };
    let e = error(&write_bag(WriteOptions::new(), &[tf]));
    assert!(
        e.contains("only /tf (tf2_msgs/msg/TFMessage)") && e.contains("sensor_msgs/msg/JointState"),
        "{e}"
    );

    // Not a bag at all past its magic.
    let mut junk = mcap::MAGIC.to_vec();
    junk.extend([0xAB; 64]);
    assert!(error(&junk).starts_with("bad.mcap: "));

    assert_eq!(s.file_count(), before);
    // A good bag then loads beside the CSV (its own columns: a second layout's session).
    let good = small_bag(WriteOptions::new().compression(Some(mcap::Compression::Lz4)));
    let mut wb = echoleg::app::workbench::Workbench::new();
    wb.load("walk.csv", common::log(300, 0.0).as_bytes())
        .unwrap();
    wb.load("walk.mcap", &good).unwrap();
    assert_eq!(wb.datasets().len(), 2);
}

#[test]
fn topics_that_never_overlap_in_time_are_an_error_naming_both() {
    let early = Topic {
        topic: "/a".into(),
        schema: ("std_msgs/msg/Float64MultiArray", multi_array_schema()),
        messages: (0..10u64)
            .map(|k| (T0_NS + k * 100_000_000, multi_array(&[1.0])))
            .collect(),
    };
    let late = Topic {
        topic: "/b".into(),
        schema: ("std_msgs/msg/Float64MultiArray", multi_array_schema()),
        messages: (0..10u64)
            .map(|k| (T0_NS + 5_000_000_000 + k * 100_000_000, multi_array(&[2.0])))
            .collect(),
    };
    let e = error(&write_bag(WriteOptions::new(), &[early, late]));
    assert!(
        e.contains("a_0 ends at 0.900 s, before b_0 starts at 5.000 s"),
        "{e}"
    );
}

#[test]
fn the_cli_trains_on_a_bag_as_on_the_csv_it_was_recorded_from() {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("bag_cli");
    std::fs::create_dir_all(&d).unwrap();
    let bag = d.join("walk.mcap");
    let csv = d.join("walk.csv");
    std::fs::write(&bag, robot_bag(&uphill(), WriteOptions::new())).unwrap();
    std::fs::write(&csv, common::shipped("uphill")).unwrap();
    let p = |x: &Path| x.to_str().unwrap().to_string();
    let run = |train: &Path, inputs: &str, targets: &str, model: &Path| {
        let (ok, out, err) = echoleg(&[
            "evaluate",
            "--train",
            &p(train),
            "--inputs",
            inputs,
            "--targets",
            targets,
            "--units",
            "50",
            "--json",
            "--save-model",
            &p(model),
        ]);
        assert!(ok, "{err}");
        (
            serde_json::from_str::<serde_json::Value>(&out).unwrap(),
            err,
        )
    };
    let (from_bag, said) = run(
        &bag,
        "*_hip2_joint_tau,*_knee_joint_tau",
        "feet_*_wrench_fz",
        &d.join("bag.json"),
    );
    let (from_csv, _) = run(&csv, "*_hip2_tau,*_knee_tau", "*_grf", &d.join("csv.json"));
    assert!(
        said.contains("echoleg: note:") && said.contains("topics to 20 Hz"),
        "{said}"
    );
    let nmse = |v: &serde_json::Value| -> Vec<f64> {
        v["results"][0]["targets"]
            .as_array()
            .unwrap_or_else(|| panic!("{v}"))
            .iter()
            .map(|x| x["nmse"].as_f64().unwrap())
            .collect()
    };
    let (a, b) = (nmse(&from_bag), nmse(&from_csv));
    assert_eq!(a.len(), 4);
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() < 1e-4, "bag {a:?} vs csv {b:?}");
    }
    // The bag's model applies to the bag, one sample at a time.
    let (ok, out, err) = echoleg(&[
        "predict",
        "--model",
        &p(&d.join("bag.json")),
        "--data",
        &p(&bag),
    ]);
    assert!(ok, "{err}");
    assert!(
        out.starts_with("t,feet_fl_wrench_fz,"),
        "{}",
        &out[..80.min(out.len())]
    );
    assert_eq!(out.lines().count(), uphill().rows() + 1);
}

/// Small bags of every layout and compression these tests write: the fuzz target's seeds
/// (`fuzz/seeds/read_bag`, rewritten with ECHOLEG_BLESS=1) and the mutation test's inputs.
fn seeds() -> &'static [(String, Vec<u8>)] {
    static SEEDS: std::sync::OnceLock<Vec<(String, Vec<u8>)>> = std::sync::OnceLock::new();
    SEEDS.get_or_init(|| {
        let text = String::from_utf8(common::shipped("uphill")).unwrap();
        let head: Vec<&str> = text.lines().take(9).collect();
        let short = Table::parse("short.csv", head.join("\n").as_bytes()).unwrap();
        let mut seeds: Vec<(String, Vec<u8>)> = options()
            .into_iter()
            .map(|(what, o)| (format!("robot, {what}"), robot_bag(&short, o)))
            .collect();
        seeds.push((
            "joint states".into(),
            small_bag(WriteOptions::new().use_chunks(false)),
        ));
        seeds
    })
}

#[test]
fn the_fuzz_seeds_are_the_bags_these_tests_write() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/seeds/read_bag");
    for (what, bytes) in seeds() {
        let file = dir.join(format!(
            "{}.mcap",
            what.replace([',', ' '], "_").replace("__", "_")
        ));
        read_table("seed.mcap", bytes, 20.0).unwrap();
        if std::env::var_os("ECHOLEG_BLESS").is_some() {
            std::fs::create_dir_all(&dir).unwrap();
            std::fs::write(&file, bytes).unwrap();
        }
        assert!(
            file.exists(),
            "{} is missing: run with ECHOLEG_BLESS=1",
            file.display()
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(600))]
    /// A flipped byte, a cut, a length field overwritten or bytes spliced in anywhere in a
    /// good bag: a table or an error naming the file, never a panic.
    #[test]
    fn a_mutated_bag_is_read_or_refused_by_name(
        seed in 0usize..5,
        at in any::<prop::sample::Index>(),
        kind in 0u8..4,
        x in any::<u32>(),
    ) {
        let mut bytes = seeds()[seed].1.clone();
        let i = at.index(bytes.len());
        match kind {
            0 => bytes[i] ^= (x as u8) | 1,
            1 => bytes.truncate(i),
            2 => {
                let end = (i + 4).min(bytes.len());
                bytes[i..end].copy_from_slice(&x.to_le_bytes()[..end - i]);
            }
            _ => {
                let splice = x.to_le_bytes();
                bytes.splice(i..i, splice);
            }
        }
        if let Err(e) = read_table("m.mcap", &bytes, 20.0) {
            prop_assert!(e.to_string().starts_with("m.mcap: "), "{}", e);
        }
    }
}

#[test]
fn a_message_of_more_joints_than_a_log_may_have_columns_is_refused_by_topic() {
    // 6 000 joints with a position and an effort each: 12 000 columns.
    let names: Vec<String> = (0..6000).map(|i| format!("j{i}")).collect();
    let q = vec![0.0; names.len()];
    let wide = Topic {
        topic: "/joint_states".into(),
        schema: ("sensor_msgs/msg/JointState", joint_state_schema()),
        messages: vec![(T0_NS, joint_state(T0_NS, &names, &q, &q))],
    };
    let e = error(&write_bag(WriteOptions::new(), &[wide]));
    assert!(
        e.contains("message 1 of topic /joint_states")
            && e.contains("past the 10000 columns a log may have"),
        "{e}"
    );
}

#[test]
fn scalars_flags_other_arrays_and_unstamped_wrenches_read_too() {
    let at = |k: u64| T0_NS + k * 50_000_000;
    let topics = [
        Topic {
            topic: "/fl_contact".into(),
            schema: ("std_msgs/msg/Bool", "bool data".into()),
            messages: (0..20)
                .map(|k| (at(k), cdr(|w| w.write_bool(k % 4 >= 2))))
                .collect(),
        },
        Topic {
            topic: "/battery/current".into(),
            schema: ("std_msgs/msg/Float32", "float32 data".into()),
            messages: (0..20)
                .map(|k| (at(k), cdr(|w| w.write_f32(k as f32 * 0.5))))
                .collect(),
        },
        Topic {
            topic: "/motor_currents".into(),
            schema: (
                "std_msgs/msg/Int16MultiArray",
                format!(
                    "MultiArrayLayout layout\nint16[] data{SEP}MSG: std_msgs/MultiArrayLayout\nMultiArrayDimension[] dim\nuint32 data_offset{SEP}MSG: std_msgs/MultiArrayDimension\nstring label\nuint32 size\nuint32 stride"
                ),
            ),
            messages: (0..20)
                .map(|k| {
                    (
                        at(k),
                        cdr(|w| {
                            w.write_sequence_length(0);
                            w.write_u32(0);
                            w.write_sequence_length(2);
                            w.write_i16(k as i16);
                            w.write_i16(-(k as i16));
                        }),
                    )
                })
                .collect(),
        },
        Topic {
            topic: "/fl_foot/force".into(),
            schema: (
                "geometry_msgs/msg/Wrench",
                format!(
                    "Vector3 force\nVector3 torque{SEP}MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z"
                ),
            ),
            messages: (0..20)
                .map(|k| {
                    (
                        at(k),
                        cdr(|w| {
                            for v in [0.0, 0.0, k as f64, 0.0, 0.0, 0.0] {
                                w.write_f64(v);
                            }
                        }),
                    )
                })
                .collect(),
        },
    ];
    let bag = read_table("misc.mcap", &write_bag(WriteOptions::new(), &topics), 20.0).unwrap();
    assert_eq!(values(&bag, "fl_contact")[..5], [0.0, 0.0, 1.0, 1.0, 0.0]);
    let near = |name: &str, i: usize, want: f64| {
        let got = values(&bag, name)[i];
        assert!((got - want).abs() < 1e-9, "{name}[{i}] = {got}, not {want}");
    };
    near("battery_current", 3, 1.5);
    near("motor_currents_1", 4, -4.0);
    near("fl_foot_force_fz", 7, 7.0);
    let notes = bag.notes().join("\n");
    assert!(
        notes.contains("zero-order hold for contact columns"),
        "{notes}"
    );
    assert!(
        notes.contains(
            "/fl_foot/force (geometry_msgs/msg/Wrench): 20 messages at 20.0 Hz, log time"
        ),
        "{notes}"
    );
}

/// MCAP's string and byte-array fields: a u32 length, then the bytes.
fn mcap_bytes(out: &mut Vec<u8>, b: &[u8]) {
    out.extend((b.len() as u32).to_le_bytes());
    out.extend(b);
}

/// One MCAP record: opcode, u64 length, content.
fn record(out: &mut Vec<u8>, opcode: u8, content: &[u8]) {
    out.push(opcode);
    out.extend((content.len() as u64).to_le_bytes());
    out.extend(content);
}

/// A compression bomb, written by hand as an attacker would: a bag whose one chunk holds
/// one `std_msgs/msg/Float64MultiArray` message of `payload` bytes of zeros on /bomb, the
/// chunk compressed as `compression` ("zstd": RLE blocks of 128 KiB, 4 bytes each; "lz4":
/// blocks of 4 MiB of zeros, about 16 KiB each). The chunk's CRC is left unset (0), as the
/// format allows.
fn bomb(compression: &str, payload: usize) -> Vec<u8> {
    let mut message = Vec::new();
    message.extend(1u16.to_le_bytes()); // channel
    message.extend(0u32.to_le_bytes()); // sequence
    message.extend(T0_NS.to_le_bytes()); // log time
    message.extend(T0_NS.to_le_bytes()); // publish time
    // The CDR of a MultiArray: encapsulation, no dimensions, offset 0, the data's count.
    let count = ((payload - 16) / 8) as u32;
    for v in [0u32, 0, 0, count] {
        message.extend(v.to_le_bytes());
    }
    message[22..26].copy_from_slice(&[0, 1, 0, 0]);
    let zeros = payload - 16;
    let mut head = Vec::new();
    head.push(0x05);
    head.extend(((message.len() + zeros) as u64).to_le_bytes());
    head.extend(&message);
    let uncompressed = head.len() + zeros;
    let compressed = match compression {
        "zstd" => {
            // Frame header: magic, descriptor (no size, no checksum), window 2^17.
            let mut z = vec![0x28, 0xB5, 0x2F, 0xFD, 0x00, 0x38];
            let raw = (head.len() as u32) << 3; // a raw block of the record's head
            z.extend(&raw.to_le_bytes()[..3]);
            z.extend(&head);
            let mut left = zeros;
            while left > 0 {
                let n = left.min(128 * 1024);
                left -= n;
                let word = (n as u32) << 3 | 1 << 1 | u32::from(left == 0);
                z.extend(&word.to_le_bytes()[..3]);
                z.push(0);
            }
            z
        }
        _ => {
            // Frame header: magic, independent blocks, 4 MiB blocks, its checksum byte.
            let mut z = vec![0x04, 0x22, 0x4D, 0x18, 0x60, 0x70];
            z.push(0x73);
            z.extend(((head.len() as u32) | 1 << 31).to_le_bytes());
            z.extend(&head);
            let block = lz4_flex::block::compress(&vec![0u8; 4 * 1024 * 1024]);
            let mut left = zeros;
            while left > 0 {
                let n = left.min(4 * 1024 * 1024);
                left -= n;
                let b = if n == 4 * 1024 * 1024 {
                    block.clone()
                } else {
                    lz4_flex::block::compress(&vec![0u8; n])
                };
                z.extend((b.len() as u32).to_le_bytes());
                z.extend(b);
            }
            z.extend(0u32.to_le_bytes());
            z
        }
    };
    let mut bag = mcap::MAGIC.to_vec();
    let mut c = Vec::new();
    mcap_bytes(&mut c, b"ros2");
    mcap_bytes(&mut c, b"bomb");
    record(&mut bag, 0x01, &c);
    let mut c = 1u16.to_le_bytes().to_vec();
    mcap_bytes(&mut c, b"std_msgs/msg/Float64MultiArray");
    mcap_bytes(&mut c, b"ros2msg");
    mcap_bytes(&mut c, multi_array_schema().as_bytes());
    record(&mut bag, 0x03, &c);
    let mut c = [1u16.to_le_bytes(), 1u16.to_le_bytes()].concat();
    mcap_bytes(&mut c, b"/bomb");
    mcap_bytes(&mut c, b"cdr");
    c.extend(0u32.to_le_bytes()); // no metadata
    record(&mut bag, 0x04, &c);
    let mut c = Vec::new();
    c.extend(T0_NS.to_le_bytes());
    c.extend(T0_NS.to_le_bytes());
    c.extend((uncompressed as u64).to_le_bytes());
    c.extend(0u32.to_le_bytes()); // CRC not set
    mcap_bytes(&mut c, compression.as_bytes());
    c.extend((compressed.len() as u64).to_le_bytes());
    c.extend(&compressed);
    record(&mut bag, 0x06, &c);
    record(&mut bag, 0x0F, &0u32.to_le_bytes());
    record(&mut bag, 0x02, &[0u8; 20]);
    bag.extend(mcap::MAGIC);
    bag
}

/// Counts the bytes this thread has allocated and not freed, and the most it has held
/// since [`peak_bytes`] began: what a read costs, counted rather than timed. Per thread, so
/// that the tests running beside it do not count.
struct Peak;

thread_local! {
    static LIVE: std::cell::Cell<isize> = const { std::cell::Cell::new(0) };
    static HIGH: std::cell::Cell<isize> = const { std::cell::Cell::new(0) };
}

unsafe impl std::alloc::GlobalAlloc for Peak {
    unsafe fn alloc(&self, layout: std::alloc::Layout) -> *mut u8 {
        let _ = LIVE.try_with(|live| {
            live.set(live.get() + layout.size() as isize);
            let _ = HIGH.try_with(|high| high.set(high.get().max(live.get())));
        });
        unsafe { std::alloc::System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: std::alloc::Layout) {
        let _ = LIVE.try_with(|live| live.set(live.get() - layout.size() as isize));
        unsafe { std::alloc::System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Peak = Peak;

/// The most bytes this thread held at once while `f` ran, above what it held before.
fn peak_bytes<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let before = LIVE.with(std::cell::Cell::get);
    HIGH.with(|h| h.set(before));
    let out = f();
    let high = HIGH.with(std::cell::Cell::get);
    (out, (high - before).max(0) as usize)
}

#[test]
fn a_compression_bomb_is_refused_before_it_is_inflated() {
    for (compression, payload) in [("zstd", 250_000_000), ("lz4", 40_000_000)] {
        let bytes = bomb(compression, payload);
        println!(
            "{compression} bomb of {payload} bytes: {} bytes",
            bytes.len()
        );
        if compression == "zstd" {
            assert!(bytes.len() < 10_000, "{}", bytes.len());
        }
        let (result, peak) = peak_bytes(|| read_table("bomb.mcap", &bytes, 20.0));
        println!("{compression}: held at most {peak} bytes");
        let e = result.unwrap_err().to_string();
        assert!(
            e.starts_with(&format!(
                "bomb.mcap: holds a message of {} bytes in chunk 1 of 1 (at byte 475), more than the 32 MiB",
                payload + 22
            )) && e.contains("refused before it was inflated"),
            "{e}"
        );
        // What the read held at most: the bag's own bytes and the reader's buffers.
        assert!(peak < 4 << 20, "{compression}: {peak} bytes at most");
        // The fuzz target starts from both bombs too (replayed in CI).
        let seed = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join(format!("fuzz/seeds/read_bag/bomb_{compression}.mcap"));
        if std::env::var_os("ECHOLEG_BLESS").is_some() {
            std::fs::write(&seed, &bytes).unwrap();
        }
        assert_eq!(
            std::fs::read(&seed).ok().as_deref(),
            Some(&bytes[..]),
            "{} is not this bomb: run with ECHOLEG_BLESS=1",
            seed.display()
        );
    }
}

#[test]
fn a_bomb_within_the_record_limit_inflates_in_pieces_and_is_refused_by_topic() {
    // 20 MB: within the record limit, so the reader inflates it — in blocks, not as a
    // chunk — and the message is refused by its topic and size as too large to be read.
    for compression in ["zstd", "lz4"] {
        let bytes = bomb(compression, 20_000_000);
        let (result, peak) = peak_bytes(|| read_table("bomb.mcap", &bytes, 20.0));
        let e = result.unwrap_err().to_string();
        assert!(
            e.contains("message 1 of topic /bomb (std_msgs/msg/Float64MultiArray) is refused: it is 20000000 bytes, more than the 1 MiB"),
            "{compression}: {e}"
        );
        // The record itself and the decoder's block and window; not the chunk twice.
        assert!(peak < 30 << 20, "{compression}: {peak} bytes at most");
    }
}

#[test]
fn a_chunk_of_camera_images_costs_a_message_not_the_chunk() {
    // One zstd chunk of 40 MB: 400 messages of a 100 kB type echoleg skips (an image),
    // between which a force topic comes at 20 Hz.
    let n = 400;
    let image = vec![7u8; 100_000];
    let topics = [
        Topic {
            topic: "/camera/image_raw".into(),
            schema: ("sensor_msgs/msg/Image", "uint8[] data".into()),
            messages: (0..n)
                .map(|k| (T0_NS + k * 50_000_000, image.clone()))
                .collect(),
        },
        Topic {
            topic: "/foot".into(),
            schema: ("geometry_msgs/msg/WrenchStamped", wrench_schema()),
            messages: (0..n)
                .map(|k| {
                    let ns = T0_NS + k * 50_000_000 + 1_000;
                    (ns, wrench(ns, [0.0, 0.0, k as f64]))
                })
                .collect(),
        },
    ];
    let options = WriteOptions::new()
        .compression(Some(mcap::Compression::Zstd))
        .chunk_size(None);
    let bytes = write_bag(options, &topics);
    drop(topics);
    let (table, peak) = peak_bytes(|| read_table("camera.mcap", &bytes, 20.0).unwrap());
    println!(
        "a {} byte bag of one 40 MB chunk: held at most {peak} bytes",
        bytes.len()
    );
    assert_eq!(table.rows(), n as usize);
    assert!(
        table
            .notes()
            .iter()
            .any(|n| n.contains("/camera/image_raw (sensor_msgs/msg/Image)"))
    );
    // An image, the reader's buffers and the table: a few MB, not the 40 MB chunk.
    assert!(peak < 8 << 20, "{peak} bytes at most");
}

/// `cargo test --test suite a_real_sized_bag -- --ignored`: writes `target/robot-1250s.mcap`,
/// the three shipped logs as one robot's recording (JointState at 200 Hz, four wrenches at
/// 40 Hz, uncompressed chunks: about 200 MB), for measuring what reading a real-sized bag
/// costs (docs/log-format.md).
#[test]
#[ignore]
fn a_real_sized_bag() {
    let mut text = String::new();
    for (i, name) in ["flat", "uphill", "downhill"].iter().enumerate() {
        let log = String::from_utf8(common::shipped(name)).unwrap();
        let mut lines = log.lines();
        let header = lines.next().unwrap();
        if i == 0 {
            text += header;
            text += "\n";
        }
        for l in lines {
            text += l;
            text += "\n";
        }
    }
    let table = Table::parse("all.csv", text.as_bytes()).unwrap();
    let bytes = robot_bag(&table, WriteOptions::new().compression(None));
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/robot-1250s.mcap");
    std::fs::write(&path, &bytes).unwrap();
    println!("{}: {} bytes", path.display(), bytes.len());
}

/// The bag test's robot mapped as the paper maps it: Hip2 and Knee torques in, each
/// foot's vertical force out.
fn robot_mapping() -> echoleg::data::mapping::ColumnMapping {
    echoleg::data::mapping::ColumnMapping::from_lists(
        "*_hip2_joint_tau,*_knee_joint_tau",
        "*_wrench_fz",
        None,
    )
}

/// A session trained on the flat bag of the bag test's robot, linked to a bridge that
/// advertises the robot's topics (with `clientPublish` where `publish`), and the first 50 s
/// of uphill.csv as that bridge would stream it: the bag's own topics and payloads, one
/// binary frame a message in time order.
fn linked_robot(
    publish: bool,
) -> (
    Session,
    echoleg::sensor::SoftSensor,
    Vec<Topic>,
    Vec<Vec<u8>>,
) {
    let head = |name: &str, rows: usize| {
        let text = String::from_utf8(common::shipped(name)).unwrap();
        let lines: Vec<&str> = text.lines().take(rows + 1).collect();
        Table::parse(&format!("{name}.csv"), (lines.join("\n") + "\n").as_bytes()).unwrap()
    };
    let mut s = Session::new();
    let train = robot_bag(&head("flat", 3000), WriteOptions::default());
    s.load("flat.mcap", &train).unwrap();
    s.set_mapping(robot_mapping()).unwrap();
    s.train(&mut |_| true).unwrap();
    let sensor = echoleg::sensor::model::load("m.json", &s.export_model().unwrap())
        .unwrap()
        .0;
    let topics = robot_topics(&head("uphill", 1000));
    s.link_start().unwrap();
    let capabilities = if publish {
        r#"["clientPublish"]"#
    } else {
        "[]"
    };
    s.link_text(&format!(
        r#"{{"op":"serverInfo","name":"test bridge","capabilities":{capabilities}}}"#
    ))
    .unwrap();
    let channels: Vec<serde_json::Value> = topics
        .iter()
        .enumerate()
        .map(|(i, t)| {
            serde_json::json!({ "id": 10 + i, "topic": t.topic, "encoding": "cdr", "schemaName": t.schema.0, "schema": t.schema.1 })
        })
        .collect();
    s.link_text(&serde_json::json!({ "op": "advertise", "channels": channels }).to_string())
        .unwrap();
    let sub: serde_json::Value =
        serde_json::from_str(&s.link_subscribe().unwrap().unwrap()).unwrap();
    let by_channel: BTreeMap<u64, u64> = sub["subscriptions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| (x["channelId"].as_u64().unwrap(), x["id"].as_u64().unwrap()))
        .collect();
    assert_eq!(by_channel.len(), topics.len(), "every topic is read");
    let mut all: Vec<(u64, u32, &[u8])> = Vec::new();
    for (i, t) in topics.iter().enumerate() {
        let sub = by_channel[&(10 + i as u64)] as u32;
        all.extend(t.messages.iter().map(|(ns, p)| (*ns, sub, p.as_slice())));
    }
    all.sort_by_key(|(ns, sub, _)| (*ns, *sub));
    let frames = all
        .into_iter()
        .map(|(ns, sub, payload)| {
            let mut frame = vec![0x01];
            frame.extend(sub.to_le_bytes());
            frame.extend(ns.to_le_bytes());
            frame.extend(payload);
            frame
        })
        .collect();
    (s, sensor, topics, frames)
}

#[test]
fn a_robots_live_stream_estimates_what_predict_gives_on_its_bag() {
    let (mut s, sensor, topics, frames) = linked_robot(false);
    let mut rows = Vec::new();
    for frame in &frames {
        rows.extend(s.link_binary(frame, &[]).unwrap());
    }
    // The same messages as a bag, read and predicted as a log.
    let bag = read_table(
        "up.mcap",
        &write_bag(WriteOptions::default(), &topics),
        20.0,
    )
    .unwrap();
    let want = echoleg::deploy::predict(&sensor, &bag, 20.0).unwrap();
    let nt = sensor.target_names.len();
    let width = want.names.len();
    // The last row waits for samples past it; every earlier one is out.
    assert!(
        rows.len() + 1 >= bag.rows() && rows.len() <= bag.rows(),
        "{} rows of {}",
        rows.len(),
        bag.rows()
    );
    let mut worst = 0.0f64;
    for (i, row) in rows.iter().enumerate() {
        assert!(
            (row[0] - i as f64 * 0.05).abs() < 1e-9,
            "row {i} at {}",
            row[0]
        );
        for k in 0..nt {
            worst = worst.max((row[1 + k] - want.values[i * width + k]).abs());
        }
        // The measured force rides along after the estimates, as the bag resamples it.
        assert_eq!(
            row.len(),
            1 + 2 * nt,
            "no terrain readout: targets, then measured"
        );
        for (k, name) in sensor.target_names.iter().enumerate() {
            let got = row[1 + nt + k];
            if i == 0 {
                // The first row is out with the first joint states, before any force came.
                assert!(got.is_nan(), "{name}: {got}");
                continue;
            }
            let bag_value = values(&bag, name)[i];
            assert!(
                (got - bag_value).abs() < 1e-6,
                "{name} row {i}: {got} vs {bag_value}"
            );
        }
    }
    let counts = s.link_counts().unwrap();
    assert_eq!(
        (counts.rows, counts.late_rows, counts.dropped),
        (rows.len(), 0, 0)
    );
    assert!(worst < 1e-3, "live against predict: {worst} N");
    println!(
        "live stream against predict on its bag: {} rows, worst {worst:.2e} N",
        rows.len()
    );
}

#[test]
fn a_linked_robot_gets_each_estimate_back_and_its_stream_records_into_a_log_that_trains() {
    use echoleg::data::bag::{TopicReader, publish};
    use echoleg::data::metrics::{mse, pearson_r};
    let (mut s, sensor, _, frames) = linked_robot(true);
    let nt = sensor.target_names.len();
    let advertise: serde_json::Value =
        serde_json::from_str(&s.link_publish(true).unwrap().unwrap()).unwrap();
    let topics: Vec<&str> = (advertise["channels"].as_array().unwrap().iter())
        .map(|c| c["topic"].as_str().unwrap())
        .collect();
    assert_eq!(
        topics,
        [
            "/echoleg/FL/grf",
            "/echoleg/FR/grf",
            "/echoleg/HL/grf",
            "/echoleg/HR/grf"
        ],
        "the legs as the robot's names spell them, one topic a target"
    );
    assert!(s.link_publish(true).unwrap().is_none(), "once");
    s.link_record().unwrap();
    let mut rows = 0;
    let mut sent = Vec::new();
    for batch in frames.chunks(7) {
        let update = s.link_frames(batch, &[]).unwrap();
        assert!(update.errors.is_empty(), "{:?}", update.errors);
        assert_eq!(update.completed_by.len(), update.rows);
        assert!(
            update
                .completed_by
                .iter()
                .all(|&i| (i as usize) < batch.len())
        );
        rows += update.rows;
        sent.extend(s.link_outbox().unwrap());
    }
    // The window holds the last 10 s: 200 rows at 20 Hz, columns time, estimates, measured,
    // whether a sensor was broken (none was).
    let window = s.link_window().unwrap();
    assert_eq!(window.len(), 2 + 2 * nt);
    assert!(window[1 + 2 * nt].iter().all(|&f| f == 0.0));
    assert!(window.iter().all(|c| c.len() == 200));
    let update = s.link_frames(&[], &[]).unwrap();
    for k in 0..nt {
        let want_r = pearson_r(&window[1 + k], &window[1 + nt + k]);
        let want_rmse = mse(&window[1 + k], &window[1 + nt + k]).sqrt();
        let got = update.scores[k];
        assert_eq!(got.samples, 200);
        assert!((got.r.unwrap() - want_r).abs() < 1e-12);
        assert!((got.rmse.unwrap() - want_rmse).abs() < 1e-12);
        assert!(want_r > 0.9, "{}: R {want_r}", sensor.target_names[k]);
        println!(
            "{}: last 10 s R {want_r:.3}, RMSE {want_rmse:.2} N",
            sensor.target_names[k]
        );
    }
    // Each row published one WrenchStamped a target, in target order, its force.z the
    // estimate and its stamp the row's time on the input's clock.
    let counts = update.counts;
    assert_eq!(counts.published, counts.rows * nt);
    assert_eq!(sent.len(), counts.rows * nt);
    let reader = TopicReader::new(
        "/echoleg/FL/grf",
        publish::WRENCH_STAMPED,
        "ros2msg",
        "cdr",
        publish::wrench_stamped_schema().as_bytes(),
    )
    .unwrap()
    .unwrap();
    let last_row = update.last.clone().unwrap();
    let tail = &sent[sent.len() - nt..];
    let mut stamps = Vec::new();
    for (k, frame) in tail.iter().enumerate() {
        assert_eq!(frame[0], 0x01);
        assert_eq!(
            u32::from_le_bytes(frame[1..5].try_into().unwrap()),
            k as u32 + 1
        );
        let (stamp, columns) = reader.read(&frame[5..]).unwrap();
        let fz = columns.iter().find(|(n, _)| n.ends_with("_fz")).unwrap().1;
        assert!(
            (fz - last_row[1 + k]).abs() < 1e-9,
            "{fz} vs {}",
            last_row[1 + k]
        );
        stamps.push(stamp.unwrap());
    }
    assert!(stamps.windows(2).all(|w| w[0] == w[1]));
    let first = reader.read(&sent[0][5..]).unwrap().0.unwrap();
    assert_eq!(
        stamps[0] - first,
        (last_row[0] * 1e9).round() as i64,
        "the stamp advances with the row's time"
    );
    // Latency quantiles over what the page reported.
    let ms: Vec<f64> = (1..=100).map(f64::from).collect();
    s.link_latencies(&ms).unwrap();
    let latency = s.link_update().unwrap().latency.unwrap();
    assert_eq!(
        (latency.p50_ms, latency.p99_ms, latency.max_ms, latency.rows),
        (50.0, 99.0, 100.0, 100)
    );
    // What arrived is a bag of the stream: every message of every channel, read back by
    // the bag reader as the robot's own bag is.
    let mcap = s.link_recording_mcap().unwrap();
    let bag = read_table("recorded.mcap", &mcap, 20.0).unwrap();
    for name in sensor.input_names.iter().chain(&sensor.target_names) {
        assert!(bag.header().contains(name), "{name} in {:?}", bag.header());
    }
    assert!(
        bag.header().len() > 1 + sensor.input_names.len() + nt,
        "all the stream's columns"
    );
    assert!(
        bag.rows().abs_diff(counts.rows) <= 2,
        "{} rows of a {}-row stream",
        bag.rows(),
        counts.rows
    );
    // What arrived is a log: loaded, it trains.
    let csv = s.link_recording().unwrap();
    assert!(s.link_recording_mcap().is_err(), "the recording ended");
    let table = Table::parse("recorded.csv", csv.as_bytes()).unwrap();
    let mut header = vec!["t".to_string()];
    header.extend(sensor.input_names.iter().cloned());
    header.extend(sensor.target_names.iter().cloned());
    assert_eq!(table.header(), header.as_slice());
    assert_eq!(
        table.rows() + 1,
        counts.rows,
        "all but the first row, before any force came"
    );
    assert!(s.link_recording().is_err(), "the recording ended");
    let mut again = Session::new();
    again.load("recorded.csv", csv.as_bytes()).unwrap();
    again.set_mapping(robot_mapping()).unwrap();
    again.train(&mut |_| true).unwrap();
    assert_eq!(rows, counts.rows);
    // Publishing stops with one unadvertise.
    let un: serde_json::Value =
        serde_json::from_str(&s.link_publish(false).unwrap().unwrap()).unwrap();
    assert_eq!(un["op"], "unadvertise");
}

#[test]
fn a_robot_streamed_before_any_model_records_a_bag_that_trains_the_first_one() {
    // The first contact with a robot: no model yet, so the link only records what it sends.
    let (_, _, topics, frames) = linked_robot(false);
    let mut s = Session::new();
    let plan = s.link_start().unwrap();
    assert!(plan.inputs.is_empty() && plan.targets.is_empty());
    s.link_text(r#"{"op":"serverInfo","name":"robot","capabilities":[]}"#)
        .unwrap();
    let channels: Vec<serde_json::Value> = (topics.iter().enumerate())
        .map(|(i, t)| serde_json::json!({ "id": 10 + i, "topic": t.topic, "encoding": "cdr", "schemaName": t.schema.0, "schema": t.schema.1 }))
        .collect();
    s.link_text(&serde_json::json!({ "op": "advertise", "channels": channels }).to_string())
        .unwrap();
    // Subscription ids from 0 in channel order, as linked_robot's frames were made.
    s.link_subscribe().unwrap().unwrap();
    s.link_record().unwrap();
    let update = s.link_frames(&frames, &[]).unwrap();
    assert!(update.errors.is_empty(), "{:?}", update.errors);
    assert_eq!(
        (update.rows, update.counts.rows),
        (0, 0),
        "nothing to estimate with"
    );
    assert!(
        s.link_recording().is_err(),
        "no model: no CSV of its columns"
    );
    let bag = s.link_recording_mcap().unwrap();
    s.link_stop();
    // The recorded bag trains the first model.
    s.load("recorded.mcap", &bag).unwrap();
    s.set_mapping(robot_mapping()).unwrap();
    s.train(&mut |_| true).unwrap();
    assert!(
        s.export_model().is_ok(),
        "a model trained on the recorded bag"
    );
}

//! The ROS 2 messages echoleg writes: each estimate as a `geometry_msgs/msg/WrenchStamped`
//! (the force's z the estimate in N) and the terrain readout as a `std_msgs/msg/Float32`,
//! in plain little-endian CDR, the encoding a ROS 2 bridge forwards as it is. Their schemas
//! are the `ros2msg` texts rosbag2 stores, dependencies appended, so that a reader which
//! only has the text (this crate's own [`super::cdr::Decoder`] among them) decodes them.

use re_cdr::{CdrWriter, LittleEndian};

/// The message type of each estimate.
pub const WRENCH_STAMPED: &str = "geometry_msgs/msg/WrenchStamped";

/// The message type of the terrain readout.
pub const FLOAT32: &str = "std_msgs/msg/Float32";

const SEPARATOR: &str =
    "\n================================================================================\n";

/// The `ros2msg` schema of [`WRENCH_STAMPED`], its dependencies appended.
pub fn wrench_stamped_schema() -> String {
    [
        "std_msgs/Header header\ngeometry_msgs/Wrench wrench",
        "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id",
        "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec",
        "MSG: geometry_msgs/Wrench\nVector3 force\nVector3 torque",
        "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z",
    ]
    .join(SEPARATOR)
}

/// The `ros2msg` schema of [`FLOAT32`].
pub fn float32_schema() -> String {
    "float32 data".to_string()
}

/// A payload: the 4-byte encapsulation header of little-endian plain CDR, then the body,
/// aligned from the body's start as CDR counts.
fn payload(write: impl FnOnce(&mut CdrWriter<'_, LittleEndian>)) -> Vec<u8> {
    let mut body = Vec::with_capacity(96);
    write(&mut CdrWriter::new(&mut body));
    let mut out = Vec::with_capacity(4 + body.len());
    out.extend_from_slice(&[0x00, 0x01, 0x00, 0x00]);
    out.extend(body);
    out
}

/// A WrenchStamped of `force_z` N (every other component 0), stamped `stamp_ns` (ns since
/// the epoch of the input's clock; before it, 0) in `frame_id`.
pub fn wrench_stamped(stamp_ns: i64, frame_id: &str, force_z: f64) -> Vec<u8> {
    let ns = stamp_ns.max(0);
    // ROS 2's Time holds seconds as int32: a stamp past 2038 saturates rather than wraps.
    let sec = i32::try_from(ns / 1_000_000_000).unwrap_or(i32::MAX);
    let nanosec = (ns % 1_000_000_000) as u32;
    payload(|w| {
        w.write_i32(sec);
        w.write_u32(nanosec);
        w.write_string(frame_id);
        for v in [0.0, 0.0, force_z, 0.0, 0.0, 0.0] {
            w.write_f64(v);
        }
    })
}

/// A Float32 of `value`.
pub fn float32(value: f64) -> Vec<u8> {
    payload(|w| w.write_f32(value as f32))
}

#[cfg(test)]
mod tests {
    use super::super::TopicReader;
    use super::*;

    #[test]
    fn a_wrench_stamped_reads_back_through_the_bag_reader_as_its_fz_and_stamp() {
        let reader = TopicReader::new(
            "/echoleg/FR/grf",
            WRENCH_STAMPED,
            "ros2msg",
            "cdr",
            wrench_stamped_schema().as_bytes(),
        )
        .unwrap()
        .unwrap();
        let stamp = 1_766_000_000_123_456_789;
        let (read_stamp, columns) = reader
            .read(&wrench_stamped(stamp, "FR_foot", 123.25))
            .unwrap();
        assert_eq!(read_stamp, Some(stamp));
        let fz = columns.iter().find(|(n, _)| n == "echoleg_FR_grf_fz");
        assert_eq!(fz.map(|(_, v)| *v), Some(123.25), "{columns:?}");
        let fx = columns.iter().find(|(n, _)| n == "echoleg_FR_grf_fx");
        assert_eq!(fx.map(|(_, v)| *v), Some(0.0));
    }

    #[test]
    fn a_float32_reads_back_as_its_value() {
        let reader = TopicReader::new(
            "/echoleg/terrain",
            FLOAT32,
            "ros2msg",
            "cdr",
            float32_schema().as_bytes(),
        )
        .unwrap()
        .unwrap();
        let (stamp, columns) = reader.read(&float32(0.75)).unwrap();
        assert_eq!(stamp, None);
        assert_eq!(columns, vec![("echoleg_terrain".to_string(), 0.75)]);
    }

    #[test]
    fn a_stamp_before_the_epoch_is_zero_and_past_2038_saturates() {
        let early = wrench_stamped(-5, "f", 1.0);
        assert_eq!(&early[4..12], &[0u8; 8]);
        let late = wrench_stamped(i64::MAX, "f", 1.0);
        assert_eq!(&late[4..8], &i32::MAX.to_le_bytes());
    }
}

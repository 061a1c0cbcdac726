//! CDR payloads decoded by the bag's own `.msg` schema: the schema text is parsed by
//! `re_ros_msg`, the aligned primitives are read by `re_cdr`, and this walker ties them
//! together with the bounds a hostile file needs (every count is checked against the bytes
//! left before anything is allocated for it, and nesting is limited).

use std::collections::HashMap;

use re_cdr::{BigEndian, CdrEndian, CdrReader, LittleEndian};
use re_ros_msg::MessageSchema;
use re_ros_msg::message_spec::{
    ArraySize, BuiltInType, ComplexType, MessageSpecification, Type, message_package,
};

/// How deep messages may nest (JointState is 3 deep: header → stamp → sec).
const DEPTH: usize = 16;

/// The two builtin types every stamped message uses, for bags whose schema leaves them out.
const BUILTIN: &[(&str, &str)] = &[
    ("builtin_interfaces/msg/Time", "int32 sec\nuint32 nanosec"),
    (
        "builtin_interfaces/msg/Duration",
        "int32 sec\nuint32 nanosec",
    ),
];

/// A decoded value: numbers as f64 (what a log column holds), text kept for names.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A number (bool as 0 / 1).
    Num(f64),
    /// A string.
    Text(String),
    /// An array or sequence of numbers.
    Nums(Vec<f64>),
    /// An array or sequence of strings.
    Texts(Vec<String>),
    /// An array or sequence of messages.
    List(Vec<Value>),
    /// A nested message: its fields in schema order.
    Msg(Vec<(String, Value)>),
}

impl Value {
    /// The field `name` of a message.
    pub fn get(&self, name: &str) -> Option<&Value> {
        match self {
            Value::Msg(fields) => fields.iter().find(|(n, _)| n == name).map(|(_, v)| v),
            _ => None,
        }
    }

    /// The value at a dotted path of fields (`header.stamp.sec`).
    pub fn path(&self, path: &str) -> Option<&Value> {
        path.split('.').try_fold(self, |v, name| v.get(name))
    }

    /// The number at `path`.
    pub fn num(&self, path: &str) -> Option<f64> {
        match self.path(path)? {
            Value::Num(x) => Some(*x),
            _ => None,
        }
    }
}

/// A message type compiled from a channel's schema, ready to decode payloads.
#[derive(Debug, Clone)]
pub struct Decoder {
    main: MessageSpecification,
    /// Every type the main one uses, by `pkg/msg/Type` and `pkg/Type`.
    types: HashMap<String, MessageSpecification>,
}

impl Decoder {
    /// Parses a `ros2msg` schema: the main type's text, then each dependency after a line
    /// of `=` and `MSG: pkg/msg/Type`, as rosbag2 writes it.
    pub fn new(name: &str, text: &str) -> Result<Decoder, String> {
        let schema = MessageSchema::parse(name, text).map_err(|e| format!("{e:#}"))?;
        let mut types = HashMap::new();
        for spec in schema.dependencies.into_iter().chain([schema.spec.clone()]) {
            for key in keys(&spec.name) {
                types.insert(key, spec.clone());
            }
        }
        for (builtin, text) in BUILTIN {
            if !types.contains_key(*builtin) {
                let spec = MessageSchema::parse(builtin, text)
                    .map_err(|e| format!("{e:#}"))?
                    .spec;
                for key in keys(builtin) {
                    types.insert(key, spec.clone());
                }
            }
        }
        Ok(Decoder {
            main: schema.spec,
            types,
        })
    }

    /// Whether the main message has an array field `name` of numbers.
    pub fn has_numbers(&self, name: &str) -> bool {
        self.main.fields.iter().any(|f| {
            f.name == name
                && matches!(&f.ty, Type::Array { ty, .. }
                    if matches!(ty.as_ref(), Type::BuiltIn(b) if !matches!(b, BuiltInType::String(_))))
        })
    }

    /// Whether the main message has an array field `name` of messages that have every
    /// field of `fields`.
    pub fn has_list_of(&self, name: &str, fields: &[&str]) -> bool {
        self.main.fields.iter().any(|f| {
            f.name == name
                && match &f.ty {
                    Type::Array { ty, .. } => match ty.as_ref() {
                        Type::Complex(c) => self.resolve(&self.main, c).is_some_and(|spec| {
                            fields
                                .iter()
                                .all(|n| spec.fields.iter().any(|g| g.name == *n))
                        }),
                        _ => false,
                    },
                    _ => false,
                }
        })
    }

    /// Decodes one payload: a 4-byte encapsulation header (plain CDR, little or big
    /// endian), then the message.
    pub fn decode(&self, payload: &[u8]) -> Result<Value, String> {
        let (head, body) = payload
            .split_at_checked(4)
            .ok_or_else(|| format!("is {} bytes, shorter than its CDR header", payload.len()))?;
        match (head[0], head[1]) {
            (0, 1) => Walk::<LittleEndian>::run(self, body),
            (0, 0) => Walk::<BigEndian>::run(self, body),
            (a, b) => Err(format!(
                "has CDR encapsulation 0x{a:02x}{b:02x}; echoleg reads plain CDR (0x0000, 0x0001)"
            )),
        }
    }

    fn resolve(
        &self,
        scope: &MessageSpecification,
        ty: &ComplexType,
    ) -> Option<&MessageSpecification> {
        let key = match ty {
            ComplexType::Absolute { package, name } => format!("{package}/{name}"),
            ComplexType::Relative { name } => match message_package(&scope.name) {
                Some(package) => format!("{package}/{name}"),
                None => name.clone(),
            },
        };
        self.types.get(&key)
    }
}

/// `pkg/msg/Type` and `pkg/Type`: schemas name types either way.
fn keys(name: &str) -> Vec<String> {
    let mut keys = vec![name.to_string()];
    if let Some((package, rest)) = name.split_once("/msg/") {
        keys.push(format!("{package}/{rest}"));
    } else if let Some((package, rest)) = name.split_once('/') {
        keys.push(format!("{package}/msg/{rest}"));
    }
    keys
}

struct Walk<'a, 'd, BO: CdrEndian> {
    reader: CdrReader<'a, BO>,
    decoder: &'d Decoder,
}

impl<'a, 'd, BO: CdrEndian> Walk<'a, 'd, BO> {
    fn run(decoder: &'d Decoder, body: &'a [u8]) -> Result<Value, String> {
        let mut walk = Self {
            reader: CdrReader::new(body),
            decoder,
        };
        walk.message(&decoder.main, 0)
    }

    fn message(&mut self, spec: &MessageSpecification, depth: usize) -> Result<Value, String> {
        if depth > DEPTH {
            return Err(format!("nests messages more than {DEPTH} deep"));
        }
        let mut fields = Vec::with_capacity(spec.fields.len());
        for field in &spec.fields {
            let v = self
                .value(spec, &field.ty, depth)
                .map_err(|e| format!("field '{}': {e}", field.name))?;
            fields.push((field.name.clone(), v));
        }
        Ok(Value::Msg(fields))
    }

    /// The element count of an array, which must fit in the bytes left (every element
    /// takes at least one), so that a hostile count cannot allocate.
    fn count(&mut self, size: &ArraySize) -> Result<usize, String> {
        let n = match size {
            ArraySize::Fixed(n) => *n,
            ArraySize::Bounded(max) => {
                let n = self.reader.read_sequence_length().map_err(cdr)?;
                if n > *max {
                    return Err(format!("has {n} elements, more than its bound {max}"));
                }
                n
            }
            ArraySize::Unbounded => self.reader.read_sequence_length().map_err(cdr)?,
        };
        let left = self.reader.remaining();
        if n > left {
            return Err(format!(
                "says it has {n} elements, but only {left} bytes of the message are left"
            ));
        }
        Ok(n)
    }

    fn value(
        &mut self,
        scope: &MessageSpecification,
        ty: &Type,
        depth: usize,
    ) -> Result<Value, String> {
        match ty {
            Type::BuiltIn(BuiltInType::String(_)) => Ok(Value::Text(self.text()?)),
            Type::BuiltIn(b) => Ok(Value::Num(self.number(b)?)),
            Type::Complex(c) => {
                let spec = self
                    .decoder
                    .resolve(scope, c)
                    .ok_or_else(|| format!("uses type {c:?}, which the schema does not define"))?;
                match spec.underlying_type_if_enum_like() {
                    Ok(Some(b)) => Ok(Value::Num(self.number(b)?)),
                    _ => self.message(spec, depth + 1),
                }
            }
            Type::Array { ty, size } => {
                let n = self.count(size)?;
                match ty.as_ref() {
                    Type::BuiltIn(BuiltInType::String(_)) => (0..n)
                        .map(|_| self.text())
                        .collect::<Result<_, _>>()
                        .map(Value::Texts),
                    Type::BuiltIn(b) => (0..n)
                        .map(|_| self.number(b))
                        .collect::<Result<_, _>>()
                        .map(Value::Nums),
                    elem => (0..n)
                        .map(|_| self.value(scope, elem, depth + 1))
                        .collect::<Result<_, _>>()
                        .map(Value::List),
                }
            }
        }
    }

    fn text(&mut self) -> Result<String, String> {
        self.reader.read_string().map_err(cdr)
    }

    fn number(&mut self, ty: &BuiltInType) -> Result<f64, String> {
        let r = &mut self.reader;
        let v = match ty {
            BuiltInType::Bool => f64::from(u8::from(r.read_bool().map_err(cdr)?)),
            BuiltInType::Byte | BuiltInType::Char | BuiltInType::UInt8 => {
                f64::from(r.read_u8().map_err(cdr)?)
            }
            BuiltInType::Int8 => f64::from(r.read_i8().map_err(cdr)?),
            BuiltInType::Int16 => f64::from(r.read_i16().map_err(cdr)?),
            BuiltInType::UInt16 => f64::from(r.read_u16().map_err(cdr)?),
            BuiltInType::Int32 => f64::from(r.read_i32().map_err(cdr)?),
            BuiltInType::UInt32 => f64::from(r.read_u32().map_err(cdr)?),
            BuiltInType::Int64 => r.read_i64().map_err(cdr)? as f64,
            BuiltInType::UInt64 => r.read_u64().map_err(cdr)? as f64,
            BuiltInType::Float32 => f64::from(r.read_f32().map_err(cdr)?),
            BuiltInType::Float64 => r.read_f64().map_err(cdr)?,
            BuiltInType::String(_) | BuiltInType::WString(_) => {
                return Err("is a wide string, which echoleg does not read".into());
            }
        };
        Ok(v)
    }
}

fn cdr(e: re_cdr::Error) -> String {
    match e {
        re_cdr::Error::UnexpectedEof => "ends before the message does".into(),
        e => e.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use re_cdr::CdrWriter;

    const JOINT_STATE: &str = "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort\n================================================================================\nMSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n";

    fn payload(write: impl FnOnce(&mut CdrWriter<'_, LittleEndian>)) -> Vec<u8> {
        let mut body = Vec::new();
        write(&mut CdrWriter::new(&mut body));
        let mut p = vec![0, 1, 0, 0];
        p.extend(body);
        p
    }

    #[test]
    fn decodes_a_joint_state_with_the_builtin_time_added() {
        let d = Decoder::new("sensor_msgs/msg/JointState", JOINT_STATE).unwrap();
        let p = payload(|w| {
            w.write_i32(7);
            w.write_u32(500_000_000);
            w.write_string("base");
            w.write_sequence_length(2);
            w.write_string("FL_knee");
            w.write_string("FR_knee");
            w.write_sequence_length(2);
            w.write_f64(0.5);
            w.write_f64(-0.5);
            w.write_sequence_length(0);
            w.write_sequence_length(2);
            w.write_f64(1.25);
            w.write_f64(-2.5);
        });
        let v = d.decode(&p).unwrap();
        assert_eq!(v.num("header.stamp.sec"), Some(7.0));
        assert_eq!(v.num("header.stamp.nanosec"), Some(5e8));
        assert_eq!(
            v.get("name"),
            Some(&Value::Texts(vec!["FL_knee".into(), "FR_knee".into()]))
        );
        assert_eq!(v.get("velocity"), Some(&Value::Nums(vec![])));
        assert_eq!(v.get("effort"), Some(&Value::Nums(vec![1.25, -2.5])));
    }

    #[test]
    fn a_hostile_count_is_an_error_before_anything_is_allocated() {
        let d = Decoder::new("sensor_msgs/msg/JointState", JOINT_STATE).unwrap();
        let p = payload(|w| {
            w.write_i32(0);
            w.write_u32(0);
            w.write_string("");
            w.write_sequence_length(99_000_000);
        });
        let e = d.decode(&p).unwrap_err();
        assert!(
            e.contains("field 'name'") && e.contains("99000000 elements"),
            "{e}"
        );
        let fixed = Decoder::new("a/msg/Big", "float64[1000000000000] x").unwrap();
        assert!(fixed.decode(&payload(|w| w.write_f64(1.0))).is_err());
    }

    #[test]
    fn a_truncated_payload_and_an_unknown_type_name_the_field() {
        let d = Decoder::new("sensor_msgs/msg/JointState", JOINT_STATE).unwrap();
        let mut p = payload(|w| {
            w.write_i32(0);
            w.write_u32(0);
            w.write_string("x");
            w.write_sequence_length(1);
            w.write_string("FL_knee");
            w.write_sequence_length(1);
            w.write_f64(0.5);
        });
        p.truncate(p.len() - 3);
        let e = d.decode(&p).unwrap_err();
        assert!(
            e.contains("field 'position'") && e.contains("ends before"),
            "{e}"
        );
        let lost = Decoder::new("a/msg/A", "b/Missing m").unwrap();
        let e = lost.decode(&[0, 1, 0, 0, 1, 2, 3, 4]).unwrap_err();
        assert!(e.contains("does not define"), "{e}");
        assert!(d.decode(&[0, 7, 0, 0]).unwrap_err().contains("0x0007"));
    }

    #[test]
    fn a_recursive_schema_stops_at_the_depth_limit() {
        let d = Decoder::new("a/msg/Node", "uint8 x\nNode[1] child").unwrap();
        let e = d.decode(&[0, 1, 0, 0].repeat(40)).unwrap_err();
        assert!(e.contains("deep"), "{e}");
    }

    #[test]
    fn big_endian_payloads_read_as_little_endian_ones_do() {
        let d = Decoder::new(
            "geometry_msgs/msg/Vector3",
            "float64 x\nfloat64 y\nfloat64 z",
        )
        .unwrap();
        let mut body = Vec::new();
        let mut w: CdrWriter<'_, BigEndian> = CdrWriter::new(&mut body);
        w.write_f64(1.5);
        w.write_f64(-2.0);
        w.write_f64(3.0);
        let mut p = vec![0, 0, 0, 0];
        p.extend(body);
        let v = d.decode(&p).unwrap();
        assert_eq!(
            (v.num("x"), v.num("y"), v.num("z")),
            (Some(1.5), Some(-2.0), Some(3.0))
        );
    }
}

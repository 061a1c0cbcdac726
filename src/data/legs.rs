//! Which leg and which joint a column name refers to: the one classifier the fault schedule,
//! `echoleg reproduce`, and the page (through the session's summaries) use.
//!
//! Names are split into lower-case tokens at anything that is not a letter or a digit
//! (`FL_knee_tau` → `fl`, `knee`, `tau`; `front-left.calf` → `front`, `left`, `calf`), and
//! the tokens are matched against the name styles of the robots the importer knows:
//!
//! | style | legs | joints (Hip1 ab/adduction, Hip2 hip pitch, Knee) |
//! |---|---|---|
//! | Lilibot, echoleg's simulator | `FL FR HL HR` | `hip1 hip2 knee` |
//! | Unitree (Go1, Go2, A1) | `FL FR RL RR` | `hip thigh calf` |
//! | ANYmal | `LF RF LH RH` | `HAA HFE KFE` |
//! | spelled out | `front_left`, `rear right`, `left-hind`, `back_left`, … | `abad`, `abduction`, `roll`; `hip_pitch`, `upper`; `shank`, `lower` |
//!
//! A bare `hip` is Hip1, as in Unitree's names, where the hip joint is the ab/adduction one.

use serde::{Deserialize, Serialize};
use ts_rs::TS;

/// A leg of a quadruped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, TS)]
pub enum Leg {
    /// Front left.
    FL,
    /// Front right.
    FR,
    /// Hind left.
    HL,
    /// Hind right.
    HR,
}

impl Leg {
    /// The four legs in the canonical order.
    pub const ALL: [Leg; 4] = [Leg::FL, Leg::FR, Leg::HL, Leg::HR];
}

/// A joint of a leg.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum Joint {
    /// Ab/adduction, about the body's long axis.
    Hip1,
    /// Hip pitch, in the sagittal plane.
    Hip2,
    /// Knee pitch.
    Knee,
}

/// The leg and joint a column name refers to, each if recognised.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, TS)]
pub struct Channel {
    /// The leg, if the name says.
    pub leg: Option<Leg>,
    /// The joint, if the name says.
    pub joint: Option<Joint>,
}

fn tokens(name: &str) -> Vec<String> {
    name.to_lowercase()
        .split(|c: char| !c.is_alphanumeric())
        .filter(|t| !t.is_empty())
        .map(str::to_string)
        .collect()
}

fn leg_of_token(t: &str) -> Option<Leg> {
    match t {
        "fl" | "lf" | "frontleft" | "leftfront" => Some(Leg::FL),
        "fr" | "rf" | "frontright" | "rightfront" => Some(Leg::FR),
        "hl" | "rl" | "lh" | "bl" | "hindleft" | "rearleft" | "backleft" | "lefthind"
        | "leftrear" | "leftback" => Some(Leg::HL),
        "hr" | "rr" | "rh" | "br" | "hindright" | "rearright" | "backright" | "righthind"
        | "rightrear" | "rightback" => Some(Leg::HR),
        _ => None,
    }
}

fn side(t: &str) -> Option<bool> {
    match t {
        "left" => Some(true),
        "right" => Some(false),
        _ => None,
    }
}

fn end(t: &str) -> Option<bool> {
    match t {
        "front" | "fore" => Some(true),
        "hind" | "rear" | "back" => Some(false),
        _ => None,
    }
}

fn leg_of(front: bool, left: bool) -> Leg {
    match (front, left) {
        (true, true) => Leg::FL,
        (true, false) => Leg::FR,
        (false, true) => Leg::HL,
        (false, false) => Leg::HR,
    }
}

fn joint_of_token(t: &str) -> Option<Joint> {
    match t {
        "hip1" | "hip" | "abad" | "abduction" | "haa" | "roll" | "hipx" => Some(Joint::Hip1),
        "hip2" | "thigh" | "hfe" | "hippitch" | "upper" | "hipy" => Some(Joint::Hip2),
        "knee" | "calf" | "shank" | "kfe" | "lower" => Some(Joint::Knee),
        _ => None,
    }
}

/// A wrench's six components as a log names them: the message's part and axis, and the
/// suffix its column gets (`<topic>_fz`). The bag reader names columns by it and the mapping
/// suggestion reads it back, so the two agree.
pub const WRENCH_COMPONENTS: [(&str, &str, &str); 6] = [
    ("force", "x", "fx"),
    ("force", "y", "fy"),
    ("force", "z", "fz"),
    ("torque", "x", "tx"),
    ("torque", "y", "ty"),
    ("torque", "z", "tz"),
];

/// Whether `name` is a wrench component other than the vertical force (`_fz`): a foot's
/// sideways force or a torque, which no ground-reaction-force target should be.
pub fn is_off_axis_wrench(name: &str) -> bool {
    let l = name.to_ascii_lowercase();
    WRENCH_COMPONENTS
        .iter()
        .any(|(_, _, s)| *s != "fz" && l.ends_with(&format!("_{s}")))
}

/// The leg and joint of a column name.
pub fn classify(name: &str) -> Channel {
    let t = tokens(name);
    let mut c = Channel::default();
    for (i, tok) in t.iter().enumerate() {
        let next = t.get(i + 1).map(String::as_str);
        if c.leg.is_none() {
            c.leg = leg_of_token(tok).or_else(|| {
                // "front left", "left front", "rear-right", "right_hind"
                let n = next?;
                match (end(tok), side(tok), end(n), side(n)) {
                    (Some(f), _, _, Some(l)) | (_, Some(l), Some(f), _) => Some(leg_of(f, l)),
                    _ => None,
                }
            });
        }
        if c.joint.is_none() {
            c.joint = match (tok.as_str(), next) {
                // "hip_ab", "hip_pitch", "hip_fe": the second token decides.
                ("hip", Some("ab" | "abad" | "aa" | "roll")) => Some(Joint::Hip1),
                ("hip", Some("pitch" | "fe" | "flex")) => Some(Joint::Hip2),
                _ => joint_of_token(tok),
            };
        }
    }
    c
}

/// How the columns `names` spell each leg and joint they name: the page labels legs and
/// joints so (a Unitree log's hind right leg is `RR`, its knee `calf`), the first column of
/// each deciding. A leg's short token is shown in capitals (`rr`: `RR`), as are ANYmal's
/// joint acronyms (`KFE`); words as they are (`front left`, `calf`, `hip`); what no column
/// names keeps echoleg's name.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize, TS)]
pub struct Spelling {
    /// Each leg's label, FL, FR, HL, HR (echoleg's order).
    pub legs: [String; 4],
    /// Each joint's label, Hip1, Hip2, Knee.
    pub joints: [String; 3],
}

fn shown(token: &str) -> String {
    if token.len() <= 3 {
        token.to_uppercase()
    } else {
        token.to_string()
    }
}

/// The [`Spelling`] of `names`.
pub fn spelling<'a>(names: impl IntoIterator<Item = &'a str>) -> Spelling {
    let mut legs: [Option<String>; 4] = Default::default();
    let mut joints: [Option<String>; 3] = Default::default();
    for name in names {
        let t = tokens(name);
        for (i, tok) in t.iter().enumerate() {
            let next = t.get(i + 1).map(String::as_str);
            let leg = leg_of_token(tok).map(|l| (l, shown(tok))).or_else(|| {
                let n = next?;
                match (end(tok), side(tok), end(n), side(n)) {
                    (Some(f), _, _, Some(l)) | (_, Some(l), Some(f), _) => {
                        Some((leg_of(f, l), format!("{tok} {n}")))
                    }
                    _ => None,
                }
            });
            if let Some((l, label)) = leg {
                let slot = &mut legs[Leg::ALL.iter().position(|x| *x == l).unwrap_or(0)];
                slot.get_or_insert(label);
            }
            if let Some(j) = joint_of_token(tok) {
                let k = match j {
                    Joint::Hip1 => 0,
                    Joint::Hip2 => 1,
                    Joint::Knee => 2,
                };
                let label = if matches!(tok.as_str(), "haa" | "hfe" | "kfe") {
                    tok.to_uppercase()
                } else {
                    tok.clone()
                };
                joints[k].get_or_insert(label);
            }
        }
    }
    let defaults = ["FL", "FR", "HL", "HR"];
    let joint_defaults = ["hip1", "hip2", "knee"];
    Spelling {
        legs: std::array::from_fn(|i| legs[i].clone().unwrap_or_else(|| defaults[i].into())),
        joints: std::array::from_fn(|i| {
            joints[i]
                .clone()
                .unwrap_or_else(|| joint_defaults[i].into())
        }),
    }
}

/// The inputs of `leg` whose joint is one of `joints`, in order.
pub fn channels(names: &[String], leg: Leg, joints: &[Joint]) -> Vec<usize> {
    names
        .iter()
        .enumerate()
        .filter(|(_, n)| {
            let c = classify(n);
            c.leg == Some(leg) && c.joint.is_some_and(|j| joints.contains(&j))
        })
        .map(|(i, _)| i)
        .collect()
}

/// The channel groups of the paper's training schedule: the Hip2 and Knee inputs of each
/// leg in turn (an input of a known leg whose joint is not named counts with its leg; Hip1
/// stays, as in the paper). Inputs of no known leg form one group each, so that a log of
/// another kind still gets faults, one channel at a time.
pub fn fault_groups(input_names: &[String]) -> Vec<Vec<usize>> {
    let channels: Vec<Channel> = input_names.iter().map(|n| classify(n)).collect();
    let mut groups: Vec<Vec<usize>> = Leg::ALL
        .iter()
        .map(|&leg| {
            (0..channels.len())
                .filter(|&i| channels[i].leg == Some(leg) && channels[i].joint != Some(Joint::Hip1))
                .collect::<Vec<usize>>()
        })
        .filter(|g| !g.is_empty())
        .collect();
    groups.extend(
        (0..channels.len())
            .filter(|&i| channels[i].leg.is_none())
            .map(|i| vec![i]),
    );
    groups
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_labels_are_the_logs_own_names() {
        let unitree = ["RR_calf_tau", "FR_thigh_q", "RL_hip_tau", "FL_calf_tau"];
        let s = spelling(unitree);
        assert_eq!(s.legs, ["FL", "FR", "RL", "RR"].map(String::from));
        assert_eq!(s.joints, ["hip", "thigh", "calf"].map(String::from));
        let anymal = spelling(["LH_KFE_effort", "RF_HFE_effort"]);
        assert_eq!(anymal.legs, ["FL", "RF", "LH", "HR"].map(String::from));
        assert_eq!(anymal.joints, ["hip1", "HFE", "KFE"].map(String::from));
        let words = spelling(["front_left_thigh_effort", "rear_right_calf_effort"]);
        assert_eq!(words.legs[0], "front left");
        assert_eq!(words.legs[3], "rear right");
        // echoleg's own names read as they are.
        let own = spelling(["FL_hip1_tau", "HR_knee_tau"]);
        assert_eq!(own.legs, ["FL", "FR", "HL", "HR"].map(String::from));
        assert_eq!(own.joints, ["hip1", "hip2", "knee"].map(String::from));
    }

    fn c(name: &str) -> (Option<Leg>, Option<Joint>) {
        let c = classify(name);
        (c.leg, c.joint)
    }

    #[test]
    fn the_name_styles_the_importer_knows() {
        use Joint::*;
        use Leg::*;
        for (name, leg, joint) in [
            // Lilibot and the simulator
            ("FL_hip1_tau", FL, Hip1),
            ("FR_hip2_tau", FR, Hip2),
            ("HL_knee_tau", HL, Knee),
            ("HR_knee_q", HR, Knee),
            // Unitree: RL/RR hind legs, hip (ab/adduction), thigh, calf
            ("FR_hip_joint_effort", FR, Hip1),
            ("RL_thigh_tau_est", HL, Hip2),
            ("RR_calf_joint", HR, Knee),
            // ANYmal: LF/RF/LH/RH, HAA/HFE/KFE
            ("LF_HAA_effort", FL, Hip1),
            ("RF_HFE_effort", FR, Hip2),
            ("LH_KFE_effort", HL, Knee),
            ("RH_KFE", HR, Knee),
            // spelled out, in either order and with any separator
            ("front_left_knee_tau", FL, Knee),
            ("front-right.calf.effort", FR, Knee),
            ("left_hind_thigh", HL, Hip2),
            ("rear right hip_pitch", HR, Hip2),
            ("back_left_hip_ab_current", HL, Hip1),
            ("RL.thigh.torque", HL, Hip2),
        ] {
            assert_eq!(c(name), (Some(leg), Some(joint)), "{name}");
        }
        assert_eq!(c("base_x"), (None, None));
        assert_eq!(c("FL_grf"), (Some(Leg::FL), None));
        assert_eq!(c("front_right_foot_force_z"), (Some(Leg::FR), None));
        // Letters inside a word are not a leg: "flat", "frame", "href".
        assert_eq!(c("terrain_flat"), (None, None));
        assert_eq!(c("frame_rate"), (None, None));
    }

    #[test]
    fn fault_groups_are_hip2_and_knee_per_leg() {
        let names: Vec<String> = [
            "FL_hip1_tau",
            "FL_hip2_tau",
            "FL_knee_tau",
            "FR_hip2_tau",
            "FR_knee_tau",
            "rear_left_knee",
            "HR_knee_tau",
            "pressure",
        ]
        .map(String::from)
        .to_vec();
        assert_eq!(
            fault_groups(&names),
            vec![vec![1, 2], vec![3, 4], vec![5], vec![6], vec![7]]
        );
        // Before, names were grouped by their text before the first '_': both front legs
        // of these were one group, "front".
        let spelled: Vec<String> = [
            "front_left_knee_tau",
            "front_right_knee_tau",
            "hind_left_knee_tau",
            "hind_right_knee_tau",
        ]
        .map(String::from)
        .to_vec();
        assert_eq!(
            fault_groups(&spelled),
            vec![vec![0], vec![1], vec![2], vec![3]]
        );
    }
}

//! Physics checks of the simulated quadruped, from first principles, over 1-minute runs
//! (seed 2, the seed of the shipped dataset): it walks without falling, never exceeds the
//! servo torque, carries its weight (mean ΣGRF = m g cos θ), trots (diagonals together,
//! lateral pairs alternating), and shifts its load with the slope. Native only (`#[test]`s);
//! `tests/web.rs` checks that the Wasm simulator gives the same bytes.
use echoleg::data::metrics::pearson_r;
use echoleg::sim::{G, SimParams, Simulator, to_csv};
use std::sync::OnceLock;

const SECONDS: f64 = 60.0;
const SEED: u64 = 2;

struct Stats {
    speed: f64,
    weight_ratio: f64,
    front_share: f64,
    diag: [f64; 2],
    lateral: [f64; 2],
    duty: [f64; 4],
    max_tau: f64,
    height: [f64; 2],
    max_tilt: f64,
}

fn run(slope: f64) -> Stats {
    let p = SimParams {
        slope_deg: slope,
        seed: SEED,
        ..Default::default()
    };
    let mass = p.robot.total_mass();
    let mut sim = Simulator::new(p).expect("the robot stands up");
    let s = sim
        .run(SECONDS)
        .expect("the robot walks a minute without falling");
    let grf: Vec<[f64; 4]> = s.iter().map(|x| x.grf).collect();
    let leg = |l: usize| grf.iter().map(|g| g[l]).collect::<Vec<_>>();
    let total: f64 = grf.iter().map(|g| g.iter().sum::<f64>()).sum();
    let front: f64 = grf.iter().map(|g| g[0] + g[1]).sum();
    let n = s.len() as f64;
    let weight = mass * G * slope.to_radians().cos();
    let duty = [0, 1, 2, 3].map(|l| leg(l).iter().filter(|&&f| f > 0.5).count() as f64 / n);
    let max_tau = s
        .iter()
        .flat_map(|x| x.tau.iter().flatten().copied())
        .fold(0.0f64, |a, t| a.max(t.abs()));
    let hs: Vec<f64> = s.iter().map(|x| x.base_z).collect();
    let max_tilt = s
        .iter()
        .flat_map(|x| x.attitude)
        .fold(0.0f64, |a, t| a.max(t.abs()));
    Stats {
        speed: (s[s.len() - 1].base_x - s[0].base_x) / (s[s.len() - 1].t - s[0].t),
        weight_ratio: total / n / weight,
        front_share: front / total,
        diag: [pearson_r(&leg(0), &leg(3)), pearson_r(&leg(1), &leg(2))],
        lateral: [pearson_r(&leg(0), &leg(1)), pearson_r(&leg(2), &leg(3))],
        duty,
        max_tau,
        height: [
            hs.iter().cloned().fold(f64::INFINITY, f64::min),
            hs.iter().cloned().fold(0.0, f64::max),
        ],
        max_tilt,
    }
}

fn stats(slope: f64) -> &'static Stats {
    static FLAT: OnceLock<Stats> = OnceLock::new();
    static UP: OnceLock<Stats> = OnceLock::new();
    static DOWN: OnceLock<Stats> = OnceLock::new();
    let cell = if slope > 0.0 {
        &UP
    } else if slope < 0.0 {
        &DOWN
    } else {
        &FLAT
    };
    cell.get_or_init(|| run(slope))
}

fn check(name: &str, slope: f64) {
    let s = stats(slope);
    eprintln!(
        "{name}: speed {:.3} m/s, ΣGRF/(mg cos θ) {:.3}, front {:.3}, diag {:.2?}, lateral {:.2?}, duty {:.2?}, max |τ| {:.2}, height {:.3?}, tilt {:.2}",
        s.speed,
        s.weight_ratio,
        s.front_share,
        s.diag,
        s.lateral,
        s.duty,
        s.max_tau,
        s.height,
        s.max_tilt
    );
    assert!(
        s.speed >= 0.05,
        "{name}: walks forward at {:.3} m/s < 0.05",
        s.speed
    );
    assert!(
        (s.weight_ratio - 1.0).abs() <= 0.05,
        "{name}: mean ΣGRF is {:.3} × m g cos θ",
        s.weight_ratio
    );
    assert!(
        s.max_tau <= 4.2 + 1e-9,
        "{name}: torque {:.3} beyond 4.2 N·m",
        s.max_tau
    );
    assert!(
        s.diag.iter().all(|&c| c > 0.0),
        "{name}: diagonal GRFs correlate {:?}",
        s.diag
    );
    assert!(
        s.lateral.iter().all(|&c| c < 0.0),
        "{name}: lateral GRFs correlate {:?}",
        s.lateral
    );
    assert!(
        s.duty.iter().all(|&d| (0.4..=0.8).contains(&d)),
        "{name}: duty factors {:?}",
        s.duty
    );
    assert!(
        s.height[0] > 0.08 && s.height[1] < 0.25,
        "{name}: trunk height {:?}",
        s.height
    );
    assert!(
        s.max_tilt < 0.35,
        "{name}: trunk roll/pitch up to {:.2} rad",
        s.max_tilt
    );
}

#[test]
fn flat_ground() {
    check("flat", 0.0);
}

#[test]
fn downhill_5_degrees() {
    check("downhill", -5.0);
}

#[test]
fn uphill_5_degrees() {
    check("uphill", 5.0);
}

#[test]
fn load_shifts_to_the_hind_legs_uphill_and_to_the_front_downhill() {
    let (up, flat, down) = (
        stats(5.0).front_share,
        stats(0.0).front_share,
        stats(-5.0).front_share,
    );
    assert!(
        up < flat && flat < down,
        "front share uphill {up:.3}, flat {flat:.3}, downhill {down:.3}"
    );
}

#[test]
fn the_same_seed_gives_the_same_bytes() {
    let csv = || {
        let mut sim = Simulator::new(SimParams {
            seed: 7,
            ..Default::default()
        })
        .expect("sim");
        to_csv(&sim.run(3.0).expect("run"), "flat")
    };
    assert_eq!(csv(), csv());
}

/// The first 200 samples (flat, seed 1) are pinned in a fixture; `tests/web.rs` checks that
/// the Wasm build gives the same bytes. Re-bless with `ECHOLEG_BLESS=1`.
#[test]
fn first_200_samples_match_the_fixture() {
    let mut sim = Simulator::new(SimParams {
        seed: 1,
        ..Default::default()
    })
    .expect("sim");
    let csv = to_csv(&sim.run(10.0).expect("run"), "flat");
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/sim_flat_seed1_200.csv"
    );
    if std::env::var_os("ECHOLEG_BLESS").is_some() {
        std::fs::write(path, &csv).expect("bless");
    }
    let want = std::fs::read_to_string(path).expect("fixture");
    // The first differing line, not two 40 KB strings.
    if let Some((i, (a, b))) = csv
        .lines()
        .zip(want.lines())
        .enumerate()
        .find(|(_, (a, b))| a != b)
    {
        panic!(
            "simulator output changed at line {}: {a:?} vs pinned {b:?}; re-bless if intended",
            i + 1
        );
    }
    assert_eq!(csv.len(), want.len(), "simulator output changed in length");
}

/// What the page's 3D view draws is a rigid robot where the physics has it: a unit
/// quaternion, each hip at its place in the trunk frame, links of their lengths, the left
/// legs on the left, a foot on the ground, and the side view the same points seen from +z.
#[test]
fn the_pose_is_the_rigid_robot_on_the_ground() {
    use nalgebra::{Quaternion, UnitQuaternion, Vector3};
    let p = SimParams {
        slope_deg: 5.0,
        seed: SEED,
        ..Default::default()
    };
    let r = p.robot.clone();
    let mut sim = Simulator::new(p).expect("sim");
    sim.run(2.0).expect("walks");
    for _ in 0..40 {
        sim.sample().expect("walks");
        let pose = sim.pose();
        let [x, y, z, w] = pose.rotation;
        let norm = (x * x + y * y + z * z + w * w).sqrt();
        assert!((norm - 1.0).abs() < 1e-5, "|q| = {norm}");
        let q = UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z));
        let trunk = Vector3::from(pose.trunk);
        let d = |a: [f64; 3], b: [f64; 3]| (Vector3::from(a) - Vector3::from(b)).norm();
        for (l, [hip, knee, foot]) in pose.legs.iter().enumerate() {
            let local = q.inverse() * (Vector3::from(*hip) - trunk);
            let want = Vector3::from(r.hip(l));
            assert!(
                (local - want).norm() < 0.01,
                "leg {l}: hip at {local:?} in the trunk frame, not {want:?}"
            );
            assert!(
                (d(*hip, *knee) - r.thigh_length).abs() < 1e-3,
                "leg {l}: thigh"
            );
            assert!(
                (d(*knee, *foot) - r.shank_length).abs() < 1e-3,
                "leg {l}: shank"
            );
            let left = l % 2 == 0;
            assert_eq!(foot[2] < pose.trunk[2], left, "leg {l}: foot z {}", foot[2]);
        }
        let lowest = pose
            .legs
            .iter()
            .map(|l| l[2][1])
            .fold(f64::INFINITY, f64::min);
        assert!(
            (lowest - r.foot_radius).abs() < 0.01,
            "the lowest foot's centre at y = {lowest}, not one foot radius ({}) above the ground",
            r.foot_radius
        );
        let side = pose.side_view();
        let flat = pose.to_flat();
        assert_eq!((side.len(), flat.len()), (27, 43));
        assert_eq!(&side[..2], &flat[..2]);
        for k in 0..12 {
            assert_eq!(&side[3 + 2 * k..5 + 2 * k], &flat[7 + 3 * k..9 + 3 * k]);
        }
    }
}

#[test]
fn other_robots_walk_and_carry_their_own_weight() {
    use echoleg::sim::RobotVariant;
    // The robots of docs/robots.md: heavier, longer-legged, faster, softer.
    for v in [
        RobotVariant {
            trunk_mass: 2.6,
            ..Default::default()
        },
        RobotVariant {
            leg_scale: 1.3,
            ..Default::default()
        },
        RobotVariant {
            gait_hz: 1.4,
            ..Default::default()
        },
        RobotVariant {
            gain_scale: 0.6,
            ..Default::default()
        },
    ] {
        let p = v
            .apply(SimParams {
                seed: 5,
                ..Default::default()
            })
            .unwrap();
        let mass = p.robot.total_mass();
        let s = Simulator::new(p).unwrap().run(20.0).unwrap();
        let total: f64 = s.iter().map(|x| x.grf.iter().sum::<f64>()).sum::<f64>() / s.len() as f64;
        let ratio = total / (mass * G);
        assert!(
            (ratio - 1.0).abs() < 0.06,
            "{v:?}: mean ΣGRF / m g = {ratio:.3}"
        );
        let walked = s[s.len() - 1].base_x - s[0].base_x;
        assert!(walked > 1.0, "{v:?}: walked {walked:.2} m in 20 s");
    }
    let bad = RobotVariant {
        leg_scale: 3.0,
        ..Default::default()
    };
    assert!(
        bad.check()
            .unwrap_err()
            .to_string()
            .contains("leg_scale = 3")
    );
}

/// The physics baseline's statics (F = −J⁻ᵀ τ) on the simulated robot's own legs: the
/// thigh and the shank to the foot's contact (its length plus the ball's radius). The legs'
/// static estimates together carry the robot's weight over the run, and follow each leg's
/// force; what they miss is the legs' own dynamics.
#[test]
fn the_statics_of_the_simulators_own_legs_carry_its_weight() {
    use echoleg::sensor::physics::{LegGeometry, Statics};
    let p = SimParams {
        seed: SEED,
        ..Default::default()
    };
    let (mass, robot) = (p.robot.total_mass(), p.robot.clone());
    let s = Simulator::new(p)
        .expect("the robot stands up")
        .run(20.0)
        .expect("it walks");
    let statics = Statics {
        geometry: LegGeometry {
            thigh: robot.thigh_length,
            shank: robot.shank_length + robot.foot_radius,
        },
        fitted: false,
        knee_axis: 1.0,
        torque_sign: 1.0,
    };
    let est = |x: &echoleg::sim::Sample, l: usize| {
        statics.vertical_force(&[x.tau[l][1], x.tau[l][2], x.q[l][1], x.q[l][2]])
    };
    let total: f64 = s
        .iter()
        .map(|x| (0..4).map(|l| est(x, l)).sum::<f64>())
        .sum();
    let ratio = total / s.len() as f64 / (mass * G);
    eprintln!("Σ static estimate / m g = {ratio:.3}");
    assert!(
        (ratio - 1.0).abs() < 0.15,
        "Σ static estimate / m g = {ratio:.3}"
    );
    for l in 0..4 {
        let e: Vec<f64> = s.iter().map(|x| est(x, l)).collect();
        let g: Vec<f64> = s.iter().map(|x| x.grf[l]).collect();
        let r = pearson_r(&e, &g);
        eprintln!("leg {l}: R {r:.3}");
        assert!(
            r > 0.85,
            "leg {l}: the statics follow the force with R {r:.3}"
        );
    }
}

//! A Lilibot-like quadruped on the rapier3d physics engine that writes gait logs in the
//! canonical format of `docs/log-format.md`. See `docs/simulator.md`.
//!
//! The slope is made by tilting gravity, not the ground: for a slope θ (positive uphill
//! in the walking direction +x) gravity is g·(−sin θ, −cos θ, 0) and the ground stays the
//! plane y = 0, so "normal" GRF is the y component and `base_z` the height above ground.

pub mod cpg;
pub mod robot;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha12Rng;
use rapier3d::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use cpg::{Cpg, GaitParams, foot_target, leg_ik};
use robot::{JOINTS, LEGS, Robot, RobotParams};

/// Gravity (m/s²).
pub const G: f64 = 9.81;

/// Everything that decides a simulation run.
///
/// | Name | Default | Meaning |
/// |---|---|---|
/// | `slope_deg` | 0 | ground slope in the walking direction (+ uphill) |
/// | `seed` | 1 | seeds the gait variation, drift phase and sensor noise |
/// | `physics_dt` | 0.002 s | physics step |
/// | `sample_period` | 0.05 s | log period (20 Hz); each sample is the mean of its physics steps |
/// | `settle` | 2.0 s | time to stand up and start walking before logging |
/// | `substeps` | 2 | rapier solver substeps per physics step (1–8); 4 is rapier's default: slower, ΣGRF closer to m·g (docs/simulator.md) |
/// | `torque_noise` | 0.0 N·m | sd of Gaussian-like noise on logged torques |
/// | `angle_noise` | 0.0 rad | sd of noise on logged angles |
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SimParams {
    /// Robot.
    pub robot: RobotParams,
    /// Gait.
    pub gait: GaitParams,
    /// Slope (degrees, + uphill).
    pub slope_deg: f64,
    /// Seed.
    pub seed: u64,
    /// Physics step (s).
    pub physics_dt: f64,
    /// Log period (s).
    pub sample_period: f64,
    /// Settling time before logging (s).
    pub settle: f64,
    /// Solver substeps per physics step (rapier's `num_solver_iterations`). The multibody
    /// mass matrix is rebuilt every substep and dominates the cost, so this trades speed
    /// for the accuracy of ΣGRF against m·g·cos θ (both measured in docs/simulator.md).
    pub substeps: usize,
    /// Torque sensor noise sd (N·m).
    pub torque_noise: f64,
    /// Angle sensor noise sd (rad).
    pub angle_noise: f64,
}

impl Default for SimParams {
    fn default() -> Self {
        Self {
            robot: RobotParams::default(),
            gait: GaitParams::default(),
            slope_deg: 0.0,
            seed: 1,
            physics_dt: 0.002,
            sample_period: 0.05,
            settle: 2.0,
            substeps: 2,
            torque_noise: 0.0,
            angle_noise: 0.0,
        }
    }
}

impl SimParams {
    /// Rejects values out of range, naming the value.
    pub fn check(&self) -> Result<()> {
        if !(self.slope_deg.is_finite() && self.slope_deg.abs() <= 20.0) {
            return Err(Error::param(
                "slope_deg",
                self.slope_deg,
                "must be within ±20°",
            ));
        }
        if !(self.physics_dt > 0.0 && self.physics_dt <= 0.002) {
            return Err(Error::param(
                "physics_dt",
                self.physics_dt,
                "must be in (0, 0.002] s",
            ));
        }
        let ratio = self.sample_period / self.physics_dt;
        if !(ratio >= 1.0 && (ratio - ratio.round()).abs() < 1e-9) {
            return Err(Error::param(
                "sample_period",
                self.sample_period,
                "must be a whole number of physics steps",
            ));
        }
        if !(1..=8).contains(&self.substeps) {
            return Err(Error::param("substeps", self.substeps, "must be 1 to 8"));
        }
        if !(self.gait.frequency > 0.1 && self.gait.frequency < 5.0) {
            return Err(Error::param(
                "gait.frequency",
                self.gait.frequency,
                "must be in (0.1, 5) Hz",
            ));
        }
        if !(self.gait.duty > 0.3 && self.gait.duty < 0.9) {
            return Err(Error::param(
                "gait.duty",
                self.gait.duty,
                "must be in (0.3, 0.9)",
            ));
        }
        if !(self.torque_noise >= 0.0 && self.angle_noise >= 0.0) {
            return Err(Error::param(
                "torque_noise",
                self.torque_noise,
                "noise must be ≥ 0",
            ));
        }
        Ok(())
    }
}

/// A robot other than the default one, for studies on robots the default data do not
/// contain (`echoleg simulate --trunk-mass … --leg-scale … --gait-hz … --gain-scale …`).
///
/// | Name | Default | Meaning | Range |
/// |---|---|---|---|
/// | `trunk_mass` | 1.78 kg | the trunk's mass (the default robot's) | 0.5 ..= 10 kg |
/// | `leg_scale` | 1 | thigh and shank lengths, and the gait's standing height, stride and lift, × this | 0.5 ..= 2 |
/// | `gait_hz` | 1 Hz | the gait oscillators' frequency | (0.1, 5) Hz |
/// | `gain_scale` | 1 | the servos' PD gains kp and kd × this | 0.25 ..= 4 |
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RobotVariant {
    /// Trunk mass (kg).
    pub trunk_mass: f64,
    /// Leg length scale.
    pub leg_scale: f64,
    /// Gait frequency (Hz).
    pub gait_hz: f64,
    /// Servo gain scale.
    pub gain_scale: f64,
}

impl Default for RobotVariant {
    fn default() -> Self {
        Self {
            trunk_mass: RobotParams::default().trunk_mass,
            leg_scale: 1.0,
            gait_hz: GaitParams::default().frequency,
            gain_scale: 1.0,
        }
    }
}

impl RobotVariant {
    /// Rejects values out of range, naming the value.
    pub fn check(&self) -> Result<()> {
        let within = |name: &'static str, v: f64, lo: f64, hi: f64| {
            if v.is_finite() && v >= lo && v <= hi {
                Ok(())
            } else {
                Err(Error::param(name, v, format!("must be in [{lo}, {hi}]")))
            }
        };
        within("trunk_mass", self.trunk_mass, 0.5, 10.0)?;
        within("leg_scale", self.leg_scale, 0.5, 2.0)?;
        within("gain_scale", self.gain_scale, 0.25, 4.0)?;
        if !(self.gait_hz > 0.1 && self.gait_hz < 5.0) {
            return Err(Error::param(
                "gait_hz",
                self.gait_hz,
                "must be in (0.1, 5) Hz",
            ));
        }
        Ok(())
    }

    /// `params` with this robot.
    pub fn apply(&self, mut params: SimParams) -> Result<SimParams> {
        self.check()?;
        let (r, g) = (&mut params.robot, &mut params.gait);
        r.trunk_mass = self.trunk_mass;
        r.thigh_length *= self.leg_scale;
        r.shank_length *= self.leg_scale;
        g.height *= self.leg_scale;
        g.stride *= self.leg_scale;
        g.lift *= self.leg_scale;
        g.frequency = self.gait_hz;
        r.kp *= self.gain_scale;
        r.kd *= self.gain_scale;
        Ok(params)
    }
}

/// One logged sample (means over its physics steps).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Time at the end of the sample (s, from the start of logging).
    pub t: f64,
    /// Applied joint torques (N·m), `[leg][joint]`.
    pub tau: [[f64; 3]; 4],
    /// Joint angles (rad).
    pub q: [[f64; 3]; 4],
    /// Normal GRF per foot (N).
    pub grf: [f64; 4],
    /// Trunk position along the walking direction (m).
    pub base_x: f64,
    /// Trunk height above the ground (m).
    pub base_z: f64,
    /// Trunk roll and pitch (rad), for the physics checks.
    pub attitude: [f64; 2],
}

impl Sample {
    /// The logged channels in canonical column order after `t, terrain`: 12 torques,
    /// 12 angles, 4 GRFs, `base_x`, `base_z` (see [`csv_header`]), preceded by `t`.
    pub fn to_row(&self) -> Vec<f64> {
        let mut r = Vec::with_capacity(31);
        r.push(self.t);
        r.extend(self.tau.iter().flatten());
        r.extend(self.q.iter().flatten());
        r.extend(self.grf);
        r.push(self.base_x);
        r.push(self.base_z);
        r
    }
}

/// Where the robot is, for drawing it: the trunk's centre and orientation and, per leg,
/// the hip, knee and foot points, in the world frame (x forward, y up from the ground, z to
/// the robot's right; the slope is in gravity, so the ground is y = 0).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Trunk centre (x, y, z), metres.
    pub trunk: [f64; 3],
    /// Trunk orientation, a unit quaternion (x, y, z, w).
    pub rotation: [f64; 4],
    /// Trunk pitch (rad, nose up), the side view's angle.
    pub pitch: f64,
    /// Per leg (FL, FR, HL, HR): hip, knee, foot points (x, y, z), metres.
    pub legs: [[[f64; 3]; 3]; 4],
}

impl Pose {
    /// The side view: trunk x, y, pitch, then per leg hip, knee and foot (x, y) — 27 numbers.
    pub fn side_view(&self) -> Vec<f64> {
        let mut v = vec![self.trunk[0], self.trunk[1], self.pitch];
        v.extend(self.legs.iter().flatten().flat_map(|p| [p[0], p[1]]));
        v
    }

    /// The 3D view: trunk centre (3), rotation (4), then per leg hip, knee and foot (x, y, z)
    /// — 43 numbers.
    pub fn to_flat(&self) -> Vec<f64> {
        let mut v = self.trunk.to_vec();
        v.extend(self.rotation);
        v.extend(self.legs.iter().flatten().flatten());
        v
    }
}

/// The running simulation.
pub struct Simulator {
    params: SimParams,
    world: PhysicsWorld,
    robot: Robot,
    cpg: Cpg,
    rng: ChaCha12Rng,
    /// Per-run factors on frequency and stride.
    run_scale: [f64; 2],
    drift_phase: f64,
    time: f64,
    logged: f64,
    ground: ColliderHandle,
}

/// Seeded sensor noise of standard deviation `sd` (0 for `sd` = 0).
pub fn sensor_noise(rng: &mut ChaCha12Rng, sd: f64) -> f64 {
    if sd == 0.0 {
        return 0.0;
    }
    // Sum of 4 uniforms: near-Gaussian, portable, cheap.
    let s: f64 = (0..4).map(|_| rng.random_range(-1.0..1.0)).sum();
    s * sd * (3.0f64 / 4.0).sqrt()
}

impl Simulator {
    /// Builds the world, stands the robot up and walks for `settle` seconds.
    pub fn new(params: SimParams) -> Result<Self> {
        params.check()?;
        let mut rng = ChaCha12Rng::seed_from_u64(params.seed);
        let mut world = PhysicsWorld::new();
        let th = params.slope_deg.to_radians();
        world.gravity = Vector::new(
            (-G * libm::sin(th)) as f32,
            (-G * libm::cos(th)) as f32,
            0.0,
        );
        world.integration_parameters.dt = params.physics_dt as f32;
        world.integration_parameters.length_unit = 0.1;
        world.integration_parameters.num_solver_iterations = params.substeps;
        world.integration_parameters.num_internal_pgs_iterations = 1;
        let ground_groups =
            InteractionGroups::new(Group::GROUP_2, Group::GROUP_1, InteractionTestMode::And);
        let (_, ground) = world.insert(
            RigidBodyBuilder::fixed().translation(Vector::new(0.0, -0.5, 0.0)),
            ColliderBuilder::cuboid(1000.0, 0.5, 50.0)
                .friction(1.0)
                .collision_groups(ground_groups),
        );
        let robot = Robot::build(&mut world, &params.robot, 0.002);
        let v = params.gait.variation;
        let run_scale = [
            1.0 + v * rng.random_range(-1.0..1.0),
            1.0 + v * rng.random_range(-1.0..1.0),
        ];
        let drift_phase = rng.random_range(0.0..std::f64::consts::TAU);
        let jitter = [0.0; 4].map(|_: f64| rng.random_range(-0.2..0.2));
        let mut sim = Simulator {
            params,
            world,
            robot,
            cpg: Cpg::new(jitter),
            rng,
            run_scale,
            drift_phase,
            time: 0.0,
            logged: 0.0,
            ground,
        };
        let steps = (sim.params.settle / sim.params.physics_dt).round() as usize;
        for _ in 0..steps {
            sim.physics_step();
        }
        sim.check_upright()?;
        Ok(sim)
    }

    /// The parameters.
    pub fn params(&self) -> &SimParams {
        &self.params
    }

    fn gait_now(&self) -> (f64, f64) {
        let g = &self.params.gait;
        let d = 1.0
            + g.drift
                * libm::sin(std::f64::consts::TAU * self.time / g.drift_period + self.drift_phase);
        (
            g.frequency * self.run_scale[0] * d,
            g.stride * self.run_scale[1] * d,
        )
    }

    /// Joint targets per leg: Hip1 0, Hip2 and Knee from the foot trajectory. During the
    /// first second the legs fold from straight to the stance height, feet in place.
    fn targets(&self) -> [[f64; 3]; 4] {
        let g = &self.params.gait;
        let r = &self.params.robot;
        let ramp = (self.time / 1.0).min(1.0);
        let (_, stride) = self.gait_now();
        // Heading keeping: a yaw to the left lengthens the left strides and shortens the
        // right ones (how Lilibot's CPG steers), so the robot keeps walking along +x.
        let steer = (g.steering * self.yaw()).clamp(-0.8, 0.8);
        let mut out = [[0.0; 3]; 4];
        for (l, o) in out.iter_mut().enumerate() {
            let walk = ((self.time - 1.0) / 0.5).clamp(0.0, 1.0);
            let side = if l % 2 == 0 { 1.0 + steer } else { 1.0 - steer };
            let (x, y) = foot_target(
                self.cpg.phase[l],
                stride * walk * side,
                g.lift * walk,
                g.duty,
                g.height,
            );
            // Posture reflex: on a slope the feet step back (uphill) or forward (downhill)
            // so the legs stand closer to the gravity vertical, as the IMU would tell.
            let x = x - g.lean * g.height * libm::tan(self.params.slope_deg.to_radians()) * ramp;
            let full = r.thigh_length + r.shank_length - 0.001;
            let y = -(full + ramp * (-y - full));
            let (h, k) = leg_ik(x, y, r.thigh_length, r.shank_length);
            *o = [0.0, h, k];
        }
        out
    }

    /// One physics step: PD torques (clamped), world step, CPG step. Returns the applied
    /// torques, angles and normal GRFs.
    fn physics_step(&mut self) -> ([[f64; 3]; 4], [[f64; 3]; 4], [f64; 4]) {
        let targets = self.targets();
        let rp = &self.params.robot;
        let mut tau = [[0.0; 3]; 4];
        let mut q = [[0.0; 3]; 4];
        for l in 0..4 {
            for j in 0..3 {
                let (qj, wj) = self.robot.joint_state(&self.world.bodies, l, j);
                q[l][j] = qj;
                let t = (rp.kp * (targets[l][j] - qj) - rp.kd * wj)
                    .clamp(-rp.max_torque, rp.max_torque);
                tau[l][j] = t;
            }
        }
        for h in [self.robot.trunk]
            .into_iter()
            .chain(self.robot.legs.iter().flat_map(|l| l.links))
        {
            self.world.bodies[h].reset_torques(true);
        }
        for l in 0..4 {
            for j in 0..3 {
                self.robot
                    .apply_torque(&mut self.world.bodies, l, j, tau[l][j]);
            }
        }
        self.world.step();
        let dt = self.params.physics_dt;
        let mut grf = [0.0; 4];
        for (l, leg) in self.robot.legs.iter().enumerate() {
            if let Some(pair) = self.world.narrow_phase.contact_pair(leg.foot, self.ground) {
                // Impulse on collider 1 of the pair; the normal component is what we want,
                // whichever way round the pair is stored.
                grf[l] = (f64::from(pair.total_impulse().y) / dt).abs();
            }
        }
        let (f, _) = self.gait_now();
        let k = self.params.gait.coupling;
        self.cpg.step(dt, f, k);
        self.time += dt;
        (tau, q, grf)
    }

    fn trunk(&self) -> &RigidBody {
        &self.world.bodies[self.robot.trunk]
    }

    /// Trunk yaw (rad, positive = turned to the left of +x).
    pub fn yaw(&self) -> f64 {
        let f = *self.trunk().rotation() * Vector::X;
        libm::atan2(f64::from(-f.z), f64::from(f.x))
    }

    /// Trunk roll (about x) and pitch (about z), rad.
    pub fn attitude(&self) -> [f64; 2] {
        let r = self.trunk().rotation();
        let up = *r * Vector::Y;
        // Roll: how far "up" leans toward ±z; pitch: toward ±x.
        [
            libm::asin(f64::from(up.z).clamp(-1.0, 1.0)),
            libm::asin(f64::from(-up.x).clamp(-1.0, 1.0)),
        ]
    }

    fn check_upright(&self) -> Result<()> {
        let h = f64::from(self.trunk().translation().y);
        let [roll, pitch] = self.attitude();
        if !(h > 0.06 && h < 0.3 && roll.abs() < 0.5 && pitch.abs() < 0.5) {
            return Err(Error::Simulation(format!(
                "the robot fell at t = {:.2} s (height {h:.3} m, roll {roll:.2}, pitch {pitch:.2} rad)",
                self.time
            )));
        }
        Ok(())
    }

    /// Simulates one log sample (mean of its physics steps).
    pub fn sample(&mut self) -> Result<Sample> {
        let n = (self.params.sample_period / self.params.physics_dt).round() as usize;
        let mut s = Sample {
            t: 0.0,
            tau: [[0.0; 3]; 4],
            q: [[0.0; 3]; 4],
            grf: [0.0; 4],
            base_x: 0.0,
            base_z: 0.0,
            attitude: [0.0; 2],
        };
        for _ in 0..n {
            let (tau, q, grf) = self.physics_step();
            let p = self.trunk().translation();
            s.base_x += f64::from(p.x);
            s.base_z += f64::from(p.y);
            let a = self.attitude();
            for l in 0..4 {
                for j in 0..3 {
                    s.tau[l][j] += tau[l][j];
                    s.q[l][j] += q[l][j];
                }
                s.grf[l] += grf[l];
            }
            s.attitude[0] += a[0];
            s.attitude[1] += a[1];
        }
        let inv = 1.0 / n as f64;
        let (tn, an) = (self.params.torque_noise, self.params.angle_noise);
        for l in 0..4 {
            for j in 0..3 {
                s.tau[l][j] = s.tau[l][j] * inv + sensor_noise(&mut self.rng, tn);
                s.q[l][j] = s.q[l][j] * inv + sensor_noise(&mut self.rng, an);
            }
            s.grf[l] *= inv;
        }
        s.base_x *= inv;
        s.base_z *= inv;
        s.attitude = [s.attitude[0] * inv, s.attitude[1] * inv];
        self.logged += self.params.sample_period;
        s.t = (self.logged * 1e6).round() / 1e6;
        self.check_upright()?;
        Ok(s)
    }

    /// Simulates `seconds` of walking.
    pub fn run(&mut self, seconds: f64) -> Result<Vec<Sample>> {
        let most = crate::limits::SIM_SAMPLES as f64 * self.params.sample_period;
        if !(seconds.is_finite() && seconds > 0.0 && seconds <= most) {
            return Err(Error::param(
                "seconds",
                seconds,
                format!(
                    "must be in (0, {most}]: at most {} samples, whose log a parser can read back",
                    crate::limits::SIM_SAMPLES
                ),
            ));
        }
        let n = (seconds / self.params.sample_period).round() as usize;
        (0..n).map(|_| self.sample()).collect()
    }

    /// The trunk's and legs' pose now.
    pub fn pose(&self) -> Pose {
        let b = &self.world.bodies;
        let trunk = self.trunk();
        let t = trunk.translation();
        let q = trunk.rotation();
        let [_, pitch] = self.attitude();
        let r = &self.params.robot;
        let mut legs = [[[0.0; 3]; 3]; 4];
        for (l, leg) in self.robot.legs.iter().enumerate() {
            let thigh = &b[leg.links[1]];
            let shank = &b[leg.links[2]];
            let pt = |body: &RigidBody, dy: f64| {
                let p = body.position() * Vector::new(0.0, dy as f32, 0.0);
                [f64::from(p.x), f64::from(p.y), f64::from(p.z)]
            };
            legs[l] = [
                pt(thigh, r.thigh_length / 2.0),
                pt(thigh, -r.thigh_length / 2.0),
                pt(shank, -r.shank_length / 2.0),
            ];
        }
        Pose {
            trunk: [f64::from(t.x), f64::from(t.y), f64::from(t.z)],
            rotation: [q.x, q.y, q.z, q.w].map(f64::from),
            pitch,
            legs,
        }
    }
}

/// The terrain label of a slope.
pub fn terrain_label(slope_deg: f64) -> &'static str {
    if slope_deg > 0.5 {
        "uphill"
    } else if slope_deg < -0.5 {
        "downhill"
    } else {
        "flat"
    }
}

/// The slope in degrees of a terrain named as [`terrain_label`] names it (`uphill` is the
/// paper's [`crate::paper::SLOPE_DEG`]), or given in degrees: the inverse of
/// [`terrain_label`].
pub fn slope_of(terrain: &str) -> crate::Result<f64> {
    match terrain {
        "flat" => Ok(0.0),
        "uphill" => Ok(crate::paper::SLOPE_DEG),
        "downhill" => Ok(-crate::paper::SLOPE_DEG),
        other => other.parse::<f64>().map_err(|_| {
            crate::Error::param(
                "terrain",
                other,
                "must be flat, uphill, downhill or a slope in degrees",
            )
        }),
    }
}

/// The canonical header.
pub fn csv_header() -> String {
    let mut h = vec!["t".to_string(), "terrain".to_string()];
    for kind in ["tau", "q"] {
        for leg in LEGS {
            for j in JOINTS {
                h.push(format!("{leg}_{j}_{kind}"));
            }
        }
    }
    for leg in LEGS {
        h.push(format!("{leg}_grf"));
    }
    h.push("base_x".into());
    h.push("base_z".into());
    h.join(",")
}

/// The names of the values a simulated sample gives the live robot: the header without
/// `terrain`.
pub fn tick_columns() -> Vec<String> {
    csv_header()
        .split(',')
        .filter(|c| *c != "terrain")
        .map(str::to_string)
        .collect()
}

/// Samples as canonical CSV text (fixed decimals, so the same run gives the same bytes).
pub fn to_csv(samples: &[Sample], terrain: &str) -> String {
    let mut out = csv_header();
    out.push('\n');
    for s in samples {
        out.push_str(&format!("{:.3},{terrain}", s.t));
        for l in 0..4 {
            for j in 0..3 {
                out.push_str(&format!(",{:.5}", s.tau[l][j]));
            }
        }
        for l in 0..4 {
            for j in 0..3 {
                out.push_str(&format!(",{:.5}", s.q[l][j]));
            }
        }
        for l in 0..4 {
            out.push_str(&format!(",{:.4}", s.grf[l]));
        }
        out.push_str(&format!(",{:.5},{:.5}\n", s.base_x, s.base_z));
    }
    out
}

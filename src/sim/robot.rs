//! The Lilibot-like robot: every physical parameter in one place, and its construction in
//! a rapier3d world as one multibody (trunk root + 12 revolute links).
//!
//! Frames: x forward, y up, z to the robot's right. Hip1 turns about x (ab/adduction),
//! Hip2 and Knee about z (pitch; positive swings the foot forward).

use rapier3d::prelude::*;
use serde::{Deserialize, Serialize};

/// Legs in log order.
pub const LEGS: [&str; 4] = ["FL", "FR", "HL", "HR"];
/// Joints in log order.
pub const JOINTS: [&str; 3] = ["hip1", "hip2", "knee"];

/// Physical parameters of the robot (SI units).
///
/// | Name | Default | Meaning |
/// |---|---|---|
/// | `trunk_mass` | 1.78 kg | trunk with electronics and battery |
/// | `trunk_size` | 0.30 × 0.06 × 0.175 m | length × height × width of the trunk box |
/// | `hip_x`, `hip_z` | 0.11, 0.09 m | hip joints' offsets from the trunk centre |
/// | `hip1_mass` | 0.05 kg | ab/adduction bracket (servo horn) |
/// | `thigh_mass`, `thigh_length` | 0.08 kg, 0.09 m | upper leg (with the knee servo) |
/// | `shank_mass`, `shank_length` | 0.05 kg, 0.09 m | lower leg with foot |
/// | `foot_radius` | 0.012 m | rubber ball foot |
/// | `foot_friction` | 1.0 | Coulomb friction, rubber on floor |
/// | `max_torque` | 4.2 N·m | servo stall torque (clamp of the PD output) |
/// | `kp`, `kd` | 12 N·m/rad, 0.25 N·m·s/rad | PD gains of the servos |
/// | `joint_damping` | 0.02 N·m·s/rad | gear friction, viscous |
///
/// Total mass 1.78 + 4 × 0.18 = 2.5 kg (Lilibot).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RobotParams {
    /// Trunk mass (kg).
    pub trunk_mass: f64,
    /// Trunk box size: length, height, width (m).
    pub trunk_size: [f64; 3],
    /// Hip offset along x from the trunk centre (m).
    pub hip_x: f64,
    /// Hip offset along z from the trunk centre (m).
    pub hip_z: f64,
    /// Hip1 bracket mass (kg).
    pub hip1_mass: f64,
    /// Thigh mass (kg).
    pub thigh_mass: f64,
    /// Thigh length, hip to knee (m).
    pub thigh_length: f64,
    /// Shank mass (kg).
    pub shank_mass: f64,
    /// Shank length, knee to foot centre (m).
    pub shank_length: f64,
    /// Foot ball radius (m).
    pub foot_radius: f64,
    /// Foot friction coefficient.
    pub foot_friction: f64,
    /// Servo torque limit (N·m).
    pub max_torque: f64,
    /// PD stiffness (N·m/rad).
    pub kp: f64,
    /// PD damping (N·m·s/rad).
    pub kd: f64,
    /// Viscous joint friction (N·m·s/rad).
    pub joint_damping: f64,
}

impl Default for RobotParams {
    fn default() -> Self {
        Self {
            trunk_mass: 1.78,
            trunk_size: [0.30, 0.06, 0.175],
            hip_x: 0.11,
            hip_z: 0.09,
            hip1_mass: 0.05,
            thigh_mass: 0.08,
            thigh_length: 0.09,
            shank_mass: 0.05,
            shank_length: 0.09,
            foot_radius: 0.012,
            foot_friction: 1.0,
            max_torque: 4.2,
            kp: 12.0,
            kd: 0.25,
            joint_damping: 0.02,
        }
    }
}

impl RobotParams {
    /// Total mass (kg).
    pub fn total_mass(&self) -> f64 {
        self.trunk_mass + 4.0 * (self.hip1_mass + self.thigh_mass + self.shank_mass)
    }

    /// Hip position of leg `l` in the trunk frame.
    pub fn hip(&self, l: usize) -> [f64; 3] {
        let sx = if l < 2 { 1.0 } else { -1.0 };
        let sz = if l.is_multiple_of(2) { -1.0 } else { 1.0 };
        [sx * self.hip_x, 0.0, sz * self.hip_z]
    }
}

/// Handles of one leg.
#[derive(Debug, Clone, Copy)]
pub struct LegHandles {
    /// Hip1 bracket, thigh, shank.
    pub links: [RigidBodyHandle; 3],
    /// The foot collider.
    pub foot: ColliderHandle,
}

/// The robot in a world.
#[derive(Debug, Clone)]
pub struct Robot {
    /// Its parameters.
    pub params: RobotParams,
    /// Trunk body.
    pub trunk: RigidBodyHandle,
    /// Legs in [`LEGS`] order.
    pub legs: [LegHandles; 4],
}

const ROBOT: Group = Group::GROUP_1;
const GROUND: Group = Group::GROUP_2;

fn v(a: [f64; 3]) -> Vector {
    Vector::new(a[0] as f32, a[1] as f32, a[2] as f32)
}

impl Robot {
    /// Builds the robot with straight legs, its feet `clearance` above y = 0.
    pub fn build(world: &mut PhysicsWorld, p: &RobotParams, clearance: f64) -> Robot {
        let leg_len = p.thigh_length + p.shank_length + p.foot_radius;
        let y0 = leg_len + clearance;
        let only_ground = InteractionGroups::new(ROBOT, GROUND, InteractionTestMode::And);
        let no_contact = InteractionGroups::new(ROBOT, Group::NONE, InteractionTestMode::And);
        let [lx, ly, lz] = p.trunk_size;
        let trunk = world.bodies.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(0.0, y0 as f32, 0.0))
                .can_sleep(false),
        );
        world.colliders.insert_with_parent(
            ColliderBuilder::cuboid((lx / 2.0) as f32, (ly / 2.0) as f32, (lz / 2.0) as f32)
                .mass(p.trunk_mass as f32)
                .collision_groups(only_ground),
            trunk,
            &mut world.bodies,
        );
        let mut legs = Vec::with_capacity(4);
        for l in 0..4 {
            let hip = p.hip(l);
            let at = |dy: f64| Vector::new(hip[0] as f32, (y0 + dy) as f32, hip[2] as f32);
            let body = |world: &mut PhysicsWorld, y: f64| {
                world.bodies.insert(
                    RigidBodyBuilder::dynamic()
                        .translation(at(y))
                        .can_sleep(false),
                )
            };
            let h1 = body(world, 0.0);
            world.colliders.insert_with_parent(
                ColliderBuilder::cuboid(0.012, 0.012, 0.012)
                    .mass(p.hip1_mass as f32)
                    .collision_groups(no_contact),
                h1,
                &mut world.bodies,
            );
            let thigh = body(world, -p.thigh_length / 2.0);
            world.colliders.insert_with_parent(
                ColliderBuilder::capsule_y((p.thigh_length / 2.0) as f32, 0.01)
                    .mass(p.thigh_mass as f32)
                    .collision_groups(no_contact),
                thigh,
                &mut world.bodies,
            );
            let shank = body(world, -p.thigh_length - p.shank_length / 2.0);
            world.colliders.insert_with_parent(
                ColliderBuilder::capsule_y((p.shank_length / 2.0) as f32, 0.007)
                    .mass((p.shank_mass * 0.8) as f32)
                    .collision_groups(no_contact),
                shank,
                &mut world.bodies,
            );
            let foot = world.colliders.insert_with_parent(
                ColliderBuilder::ball(p.foot_radius as f32)
                    .translation(Vector::new(0.0, -(p.shank_length / 2.0) as f32, 0.0))
                    .mass((p.shank_mass * 0.2) as f32)
                    .friction(p.foot_friction as f32)
                    .restitution(0.0)
                    .collision_groups(only_ground),
                shank,
                &mut world.bodies,
            );
            let joint = |axis: Vector, a1: Vector, a2: Vector, lim: [f32; 2]| {
                RevoluteJointBuilder::new(axis)
                    .local_anchor1(a1)
                    .local_anchor2(a2)
                    .limits(lim)
                    .contacts_enabled(false)
            };
            world.multibody_joints.insert(
                trunk,
                h1,
                joint(Vector::X, v(hip), Vector::ZERO, [-0.6, 0.6]),
                true,
            );
            world.multibody_joints.insert(
                h1,
                thigh,
                joint(
                    Vector::Z,
                    Vector::ZERO,
                    Vector::new(0.0, (p.thigh_length / 2.0) as f32, 0.0),
                    [-1.4, 1.4],
                ),
                true,
            );
            world.multibody_joints.insert(
                thigh,
                shank,
                joint(
                    Vector::Z,
                    Vector::new(0.0, -(p.thigh_length / 2.0) as f32, 0.0),
                    Vector::new(0.0, (p.shank_length / 2.0) as f32, 0.0),
                    [-2.6, 0.3],
                ),
                true,
            );
            legs.push(LegHandles {
                links: [h1, thigh, shank],
                foot,
            });
        }
        let legs = [legs[0], legs[1], legs[2], legs[3]];
        let robot = Robot {
            params: p.clone(),
            trunk,
            legs,
        };
        robot.set_damping(world);
        robot
    }

    /// Joint friction on the 12 joints; none on the trunk's free motion (no air drag).
    fn set_damping(&self, world: &mut PhysicsWorld) {
        let handle = world
            .multibody_joints
            .rigid_body_link(self.trunk)
            .map(|l| l.multibody);
        if let Some(mb) = handle.and_then(|h| world.multibody_joints.get_multibody_mut(h)) {
            let d = mb.damping_mut();
            for i in 0..d.len() {
                // The first 6 dofs are the trunk's free joint.
                d[i] = if i < 6 {
                    0.0
                } else {
                    self.params.joint_damping as f32
                };
            }
        }
    }

    /// Parent and child bodies and the joint axis (parent frame) of joint `j` of leg `l`.
    pub fn joint_bodies(&self, l: usize, j: usize) -> (RigidBodyHandle, RigidBodyHandle, Vector) {
        let links = self.legs[l].links;
        match j {
            0 => (self.trunk, links[0], Vector::X),
            1 => (links[0], links[1], Vector::Z),
            _ => (links[1], links[2], Vector::Z),
        }
    }

    /// Angle and rate of joint `j` of leg `l`.
    pub fn joint_state(&self, bodies: &RigidBodySet, l: usize, j: usize) -> (f64, f64) {
        let (p, c, axis) = self.joint_bodies(l, j);
        let (pb, cb) = (&bodies[p], &bodies[c]);
        let rel = pb.rotation().inverse() * *cb.rotation();
        let s = rel.x * axis.x + rel.y * axis.y + rel.z * axis.z;
        let mut q = 2.0 * libm::atan2(f64::from(s), f64::from(rel.w));
        if q > std::f64::consts::PI {
            q -= 2.0 * std::f64::consts::PI;
        } else if q < -std::f64::consts::PI {
            q += 2.0 * std::f64::consts::PI;
        }
        let world_axis = *pb.rotation() * axis;
        let w = cb.angvel() - pb.angvel();
        (q, f64::from(w.dot(world_axis)))
    }

    /// Applies torque `tau` at joint `j` of leg `l` (on the child, its reaction on the parent).
    pub fn apply_torque(&self, bodies: &mut RigidBodySet, l: usize, j: usize, tau: f64) {
        let (p, c, axis) = self.joint_bodies(l, j);
        let world_axis = *bodies[p].rotation() * axis;
        let t = world_axis * tau as f32;
        bodies[c].add_torque(t, true);
        bodies[p].add_torque(-t, true);
    }
}

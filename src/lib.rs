//! # echoleg
//!
//! Echo state networks as soft sensors for legged robots: the joint torques of a trotting
//! quadruped in, each leg's ground reaction force (GRF) and the terrain out, after the
//! paper "Echo State Networks for Estimating Exteroceptive Conditions From Proprioceptive
//! States in Quadruped Robots" (cited by its title). The core is plain Rust that takes slices and
//! returns values (no I/O, no clocks, no JavaScript); `wasm` is the only module that
//! knows about the browser.
//!
//! - [`esn`]: [`esn::Reservoir`], spectral radius, [`esn::Readout`] (`Ridge`, `Rls`).
//! - [`data`]: gait-log import, normalisation, metrics, faults, Butterworth filter.
//! - [`sensor`]: the soft sensor (training, runs, baselines, the validated choice, the
//!   grid search, the model file), used by the CLI, the page and the report.
//! - [`deploy`]: the sensor away from echoleg: `predict` over a log, the C export.
//! - [`app`]: the page's state (sessions, the workbench of datasets, lessons).
//! - [`reproduction`]: the paper's experiments and their report.
//! - [`sim`]: the simulated quadruped on rapier3d that writes gait logs.

#![deny(missing_docs)]
#![cfg_attr(not(test), deny(clippy::unwrap_used, clippy::expect_used))]
// Numeric kernels index several arrays with one loop variable; iterators would hide that.
#![allow(clippy::needless_range_loop)]

pub mod app;
pub mod data;
pub mod deploy;
pub mod error;
pub mod esn;
pub mod fuzz;
pub mod limits;
pub mod paper;
pub mod reproduction;
pub mod sensor;
pub mod sim;

#[cfg(target_arch = "wasm32")]
pub mod wasm;

pub use error::{Error, Result};

//! The numbers behind the page's lessons, from a trained sensor's runs: the ridge readout
//! at every β from one eigendecomposition (train and test error against β, the weights at
//! one β), and reservoirs like the sensor's with another spectral radius and leak rate for
//! the echo state property and memory capacity figures.

use std::ops::Range;

use serde::Serialize;
use ts_rs::TS;

use crate::error::{Error, Result};
use crate::esn::readout::path::nmse;
use crate::esn::{ErrorSums, LinearMap, Reservoir, RidgePath};
use crate::sensor::pipeline::{Run, SoftSensor};

/// The sizes of the lessons' figures, defined here once and read by the page
/// ([`LessonSizes::DEFAULT`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, TS)]
pub struct LessonSizes {
    /// The β slider's range, log10 of β.
    pub log10_beta: (f64, f64),
    /// Steps the echo state property's two copies are driven for (100 s at 20 Hz: the
    /// slowest meeting the lesson shows, ρ = 1.6, takes about 50 s).
    pub echo_steps: usize,
    /// Steps of white noise the memory capacity is measured on.
    pub memory_steps: usize,
    /// Delays k = 1 … K of the memory capacity curve.
    pub memory_delays: usize,
    /// Steps of the impulse response (10 s at 20 Hz).
    pub impulse_steps: usize,
}

impl LessonSizes {
    /// The page's figures.
    pub const DEFAULT: Self = Self {
        log10_beta: (-8.0, 4.0),
        echo_steps: 2000,
        memory_steps: 4000,
        memory_delays: 100,
        impulse_steps: 200,
    };
}

/// Train and test NMSE (mean over targets) at each β.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BetaCurve {
    /// The β values, as asked.
    pub beta: Vec<f64>,
    /// Mean NMSE over targets on the rows the readout learned.
    pub train_nmse: Vec<f64>,
    /// Mean NMSE over targets on the scored rows.
    pub test_nmse: Vec<f64>,
}

/// Ridge readouts at any β on a sensor's features, with their errors on the rows it
/// learned and on the rows it is scored on.
#[derive(Debug, Clone)]
pub struct BetaPath {
    path: RidgePath,
    test: ErrorSums,
    largest: f64,
}

impl BetaPath {
    /// Sums `train` and `test` rows of the runs' features and normalised truth, then
    /// decomposes the training sums once. The readout learns a bias, as the sensor's does.
    pub fn new(
        sensor: &SoftSensor,
        train: &[(&Run, Range<usize>)],
        test: &[(&Run, Range<usize>)],
    ) -> Result<Self> {
        let (f, m) = (sensor.feature_count(), sensor.target_names.len());
        let sum = |parts: &[(&Run, Range<usize>)]| -> Result<ErrorSums> {
            let mut s = ErrorSums::empty(f, m);
            for (run, rows) in parts {
                let t = run.truth.len() / m.max(1);
                let (a, b) = (rows.start.min(t), rows.end.min(t));
                s.add(&run.features[a * f..b * f], &run.truth[a * m..b * m])?;
            }
            Ok(s)
        };
        let test = sum(test)?;
        if test.count() == 0 {
            return Err(Error::NotEnoughData(
                "no scored rows to test the readout on: mark a file as test data or keep a held-out tail".into(),
            ));
        }
        let path = RidgePath::new(sum(train)?, sensor.config.readout.bias)?;
        let least = 10f64.powf(LessonSizes::DEFAULT.log10_beta.0);
        let largest = path
            .solve(least)?
            .weights
            .iter()
            .filter(|w| w.is_finite())
            .fold(0.0f64, |a, w| a.max(w.abs()));
        Ok(Self {
            path,
            test,
            largest,
        })
    }

    /// The largest |weight| at the slider's least β: one scale for the bars at every β, so
    /// that they visibly shrink as β grows.
    pub fn largest_weight(&self) -> f64 {
        self.largest
    }

    /// The readout at β.
    pub fn weights(&self, beta: f64) -> Result<LinearMap> {
        self.path.solve(beta)
    }

    /// Train and test NMSE at each β.
    pub fn curve(&self, betas: &[f64]) -> Result<BetaCurve> {
        let mean = |v: Vec<f64>| v.iter().sum::<f64>() / v.len().max(1) as f64;
        let mut c = BetaCurve {
            beta: betas.to_vec(),
            train_nmse: Vec::with_capacity(betas.len()),
            test_nmse: Vec::with_capacity(betas.len()),
        };
        for &beta in betas {
            let map = self.path.solve(beta)?;
            c.train_nmse.push(mean(self.path.train_nmse(&map)?));
            c.test_nmse.push(mean(nmse(&map, &self.test)?));
        }
        Ok(c)
    }
}

/// A reservoir like the sensor's (same units, connectivity, input scaling, bias, noise and
/// seed: the same random draws) with another spectral radius and leak rate.
pub fn like(sensor: &SoftSensor, spectral_radius: f64, leak_rate: f64) -> Result<Reservoir> {
    let mut p = sensor.reservoir.params().clone();
    p.spectral_radius = spectral_radius;
    p.leak_rate = leak_rate;
    Reservoir::new(&p, sensor.reservoir.inputs())
}

/// The fault lesson (the paper's Fig. 4 against its Fig. 5): one target of one file under a
/// sensor fault, estimated by the lab's network trained without faults and with them.
#[derive(Debug, Clone, PartialEq, Serialize, TS)]
pub struct FaultPair {
    /// The measured target over the file, original units.
    pub truth: Vec<f64>,
    /// The estimate of the network trained without faults.
    pub plain: Vec<f64>,
    /// The estimate of the network trained with the paper's fault schedule.
    pub trained: Vec<f64>,
    /// The FIR baseline's estimate, fitted on the fault-trained network's rows (with its
    /// training faults): the fair comparison for `trained`.
    pub fir: Vec<f64>,
    /// NMSE of each over the fault window.
    pub plain_nmse: f64,
    /// See `plain_nmse`.
    pub trained_nmse: f64,
    /// See `plain_nmse`.
    pub fir_nmse: f64,
    /// NMSE over the fault window of the FIR fitted without training faults.
    pub plain_fir_nmse: f64,
}

//! The reservoir: random input and recurrent weights and the leaky-tanh state update of
//! the paper's eq. (1), x(n) = λ·tanh(W_in·u(n) + W·x(n−1) + b) + (1 − λ)·x(n−1).
//!
//! The weights are drawn and W is scaled to its spectral radius in f64; the update runs in
//! f32 ([`super::kernel`]: SIMD-friendly, the same bits natively and in Wasm) and the
//! states are handed out as the f32 values it computes (readouts widen them exactly).

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha12Rng as StdRng;
use serde::{Deserialize, Serialize};

use super::kernel::{self, padded};
use super::params::ReservoirParams;
use super::spectral;
use crate::error::{Error, Result};

/// Below this density (and above [`CSR_MIN_UNITS`] units) W is stored as CSR.
pub const CSR_MAX_DENSITY: f64 = 0.3;
/// Smallest reservoir stored as CSR; below it dense rows are faster whatever the density.
pub const CSR_MIN_UNITS: usize = 200;

/// Storage of the recurrent matrix W (N × N).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Weights {
    /// Row-major dense values.
    Dense(Vec<f64>),
    /// Compressed sparse rows.
    Csr {
        /// Row start offsets, N + 1 entries.
        indptr: Vec<u32>,
        /// Column of each stored value.
        indices: Vec<u32>,
        /// Stored values.
        values: Vec<f64>,
    },
}

/// The f32 working copy of the rows [W | W_in] over z = [x; pad; u; pad].
#[derive(Debug, Clone)]
enum Rows {
    /// N rows of `stride` values.
    Dense(Vec<f32>),
    /// The same rows compressed, column indices into z.
    Csr {
        indptr: Vec<u32>,
        indices: Vec<u32>,
        values: Vec<f32>,
    },
}

/// An echo state network reservoir with its current state.
///
/// The weights are drawn once from [`ReservoirParams::seed`]: W_in and W uniform in
/// ±input_scaling and ±1 at the requested densities, W then scaled so that its spectral
/// radius equals [`ReservoirParams::spectral_radius`]; the bias is fixed per neuron,
/// uniform in ±bias_range.
#[derive(Debug, Clone)]
pub struct Reservoir {
    params: ReservoirParams,
    inputs: usize,
    w_in: Vec<f64>,
    w: Weights,
    bias: Vec<f64>,
    rows: Rows,
    bias32: Vec<f32>,
    /// [x; 0…; u; 0…], padded to multiples of [`kernel::LANES`].
    z: Vec<f32>,
    pre: Vec<f32>,
    noise: StdRng,
}

impl Reservoir {
    /// Builds a reservoir for `inputs` input channels.
    pub fn new(params: &ReservoirParams, inputs: usize) -> Result<Self> {
        params.check()?;
        if inputs == 0 {
            return Err(Error::param(
                "inputs",
                0,
                "a reservoir needs at least one input",
            ));
        }
        let n = params.units;
        let mut rng = StdRng::seed_from_u64(params.seed);
        let p_in = params.input_density();
        let mut w_in = vec![0.0; n * inputs];
        for v in w_in.iter_mut() {
            let keep: f64 = rng.random();
            let x: f64 = rng.random_range(-1.0..1.0);
            if keep < p_in {
                *v = x * params.input_scaling;
            }
        }
        let p = params.recurrent_density();
        let mut dense = vec![0.0; n * n];
        for v in dense.iter_mut() {
            let keep: f64 = rng.random();
            let x: f64 = rng.random_range(-1.0..1.0);
            if keep < p {
                *v = x;
            }
        }
        let bias: Vec<f64> = (0..n)
            .map(|_| rng.random_range(-1.0..1.0) * params.bias_range)
            .collect();
        let rho = spectral::spectral_radius(&dense, n)?;
        if rho < 1e-12 {
            return Err(Error::param(
                "recurrent_connectivity",
                params.recurrent_connectivity,
                format!(
                    "the random W of {n} units has spectral radius 0; use more units or a higher connectivity"
                ),
            ));
        }
        let scale = params.spectral_radius / rho;
        dense.iter_mut().for_each(|v| *v *= scale);
        let sparse = n >= CSR_MIN_UNITS && p <= CSR_MAX_DENSITY;
        let rows = working_rows(&dense, &w_in, n, inputs, sparse);
        let w = if sparse {
            to_csr(&dense, n)
        } else {
            Weights::Dense(dense)
        };
        Ok(Self {
            params: params.clone(),
            inputs,
            bias32: bias.iter().map(|&b| b as f32).collect(),
            w_in,
            w,
            bias,
            rows,
            z: vec![0.0; padded(n) + padded(inputs)],
            pre: vec![0.0; n],
            noise: StdRng::seed_from_u64(noise_seed(params.seed)),
        })
    }

    /// The parameters it was built from.
    pub fn params(&self) -> &ReservoirParams {
        &self.params
    }
    /// Number of neurons N.
    pub fn units(&self) -> usize {
        self.params.units
    }
    /// Number of input channels.
    pub fn inputs(&self) -> usize {
        self.inputs
    }
    /// Input weights, N × inputs row-major.
    pub fn w_in(&self) -> &[f64] {
        &self.w_in
    }
    /// Fixed per-neuron bias.
    pub fn bias(&self) -> &[f64] {
        &self.bias
    }
    /// The current state x(n), in f32, the type the reservoir computes in.
    pub fn state(&self) -> &[f32] {
        &self.z[..self.params.units]
    }
    /// Storage of W.
    pub fn weights(&self) -> &Weights {
        &self.w
    }
    /// W as a dense row-major N × N matrix (for inspection and eigenvalues).
    pub fn w_dense(&self) -> Vec<f64> {
        let n = self.units();
        match &self.w {
            Weights::Dense(v) => v.clone(),
            Weights::Csr {
                indptr,
                indices,
                values,
            } => {
                let mut d = vec![0.0; n * n];
                for r in 0..n {
                    for k in indptr[r] as usize..indptr[r + 1] as usize {
                        d[r * n + indices[k] as usize] = values[k];
                    }
                }
                d
            }
        }
    }

    /// Sets x to zero and restarts the noise stream: what follows behaves as the start of
    /// a new sequence, identically every time.
    pub fn reset(&mut self) {
        self.z.iter_mut().for_each(|v| *v = 0.0);
        self.noise = StdRng::seed_from_u64(noise_seed(self.params.seed));
    }

    /// Sets x to `state` (N values), keeping the noise stream where it is: the echo state
    /// property's second copy starts from another state with the same noise to come.
    pub fn set_state(&mut self, state: &[f32]) -> Result<()> {
        let n = self.units();
        if state.len() != n {
            return Err(Error::Shape(format!(
                "a state of {} values for a reservoir of {n} units",
                state.len()
            )));
        }
        self.z[..n].copy_from_slice(state);
        Ok(())
    }

    /// Advances one sample with input `u` and returns the new state.
    pub fn step(&mut self, u: &[f64]) -> Result<&[f32]> {
        if u.len() != self.inputs {
            return Err(Error::Shape(format!(
                "input of {} values, the reservoir takes {}",
                u.len(),
                self.inputs
            )));
        }
        self.advance(u);
        Ok(self.state())
    }

    fn advance(&mut self, u: &[f64]) {
        let n = self.params.units;
        let off = padded(n);
        for (zj, uj) in self.z[off..].iter_mut().zip(u) {
            *zj = *uj as f32;
        }
        match &self.rows {
            Rows::Dense(w) => kernel::matvec(w, &self.z, &mut self.pre),
            Rows::Csr {
                indptr,
                indices,
                values,
            } => {
                for (i, pi) in self.pre.iter_mut().enumerate() {
                    let (a, b) = (indptr[i] as usize, indptr[i + 1] as usize);
                    let mut s = 0.0f32;
                    for (v, c) in values[a..b].iter().zip(&indices[a..b]) {
                        s += v * self.z[*c as usize];
                    }
                    *pi = s;
                }
            }
        }
        let noise = self.params.state_noise;
        if noise > 0.0 {
            for pi in self.pre.iter_mut() {
                *pi += (noise * self.noise.random_range(-1.0..1.0)) as f32;
            }
        }
        let lr = self.params.leak_rate as f32;
        kernel::leaky_tanh(&self.pre, &self.bias32, lr, &mut self.z[..n]);
    }

    /// Runs the reservoir over `inputs` (T × inputs, row-major) from its current state,
    /// calling `visit(t, x(t))` after each step with the state in f32, the type the
    /// reservoir computes in. Allocation-free.
    pub fn run(&mut self, inputs: &[f64], mut visit: impl FnMut(usize, &[f32])) -> Result<()> {
        if !inputs.len().is_multiple_of(self.inputs) {
            return Err(Error::Shape(format!(
                "{} input values do not make rows of {}",
                inputs.len(),
                self.inputs
            )));
        }
        for (t, u) in inputs.chunks_exact(self.inputs).enumerate() {
            self.advance(u);
            visit(t, self.state());
        }
        Ok(())
    }

    /// Runs over `inputs` from the current state and returns every state (T × N, row-major)
    /// in f32, the type the reservoir computes in (see [`crate::esn::Feature`]).
    pub fn harvest(&mut self, inputs: &[f64]) -> Result<Vec<f32>> {
        let n = self.units();
        let t = inputs.len() / self.inputs.max(1);
        let mut out = Vec::with_capacity(t * n);
        self.run(inputs, |_, x| out.extend_from_slice(x))?;
        Ok(out)
    }
}

fn noise_seed(seed: u64) -> u64 {
    seed ^ 0x9E37_79B9_7F4A_7C15
}

/// The f32 rows [W | W_in] laid out over z (see [`Rows`]).
fn working_rows(dense: &[f64], w_in: &[f64], n: usize, m: usize, sparse: bool) -> Rows {
    let off = padded(n);
    let stride = off + padded(m);
    let mut rows = vec![0.0f32; n * stride];
    for i in 0..n {
        let row = &mut rows[i * stride..(i + 1) * stride];
        for j in 0..n {
            row[j] = dense[i * n + j] as f32;
        }
        for j in 0..m {
            row[off + j] = w_in[i * m + j] as f32;
        }
    }
    if !sparse {
        return Rows::Dense(rows);
    }
    let (indptr, indices, values) = compress(&rows, stride);
    Rows::Csr {
        indptr,
        indices,
        values,
    }
}

fn to_csr(dense: &[f64], n: usize) -> Weights {
    let (indptr, indices, values) = compress(dense, n);
    Weights::Csr {
        indptr,
        indices,
        values,
    }
}

/// Row offsets, column indices and values of the nonzeros of row-major `rows`
/// (`width` values a row): the CSR of both the f64 W and the f32 working rows.
fn compress<T: Copy + Default + PartialEq>(
    rows: &[T],
    width: usize,
) -> (Vec<u32>, Vec<u32>, Vec<T>) {
    let zero = T::default();
    let mut indptr = Vec::with_capacity(rows.len() / width.max(1) + 1);
    let mut indices = Vec::new();
    let mut values = Vec::new();
    indptr.push(0u32);
    for row in rows.chunks_exact(width) {
        for (c, v) in row.iter().enumerate() {
            if *v != zero {
                indices.push(c as u32);
                values.push(*v);
            }
        }
        indptr.push(indices.len() as u32);
    }
    (indptr, indices, values)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::esn::kernel::dot;

    #[test]
    fn spectral_radius_after_scaling_equals_target() {
        for (units, rho) in [(50, 0.95), (100, 0.95), (120, 1.3)] {
            let p = ReservoirParams {
                units,
                spectral_radius: rho,
                ..Default::default()
            };
            let r = Reservoir::new(&p, 8).unwrap();
            let got = spectral::spectral_radius(&r.w_dense(), units).unwrap();
            assert!((got - rho).abs() < 1e-10, "{units}: {got} vs {rho}");
        }
    }

    #[test]
    fn densities_follow_the_params() {
        let p = ReservoirParams {
            units: 300,
            ..Default::default()
        };
        let r = Reservoir::new(&p, 10).unwrap();
        let nz_in = r.w_in().iter().filter(|v| **v != 0.0).count() as f64 / 3000.0;
        let nz = r.w_dense().iter().filter(|v| **v != 0.0).count() as f64 / 90_000.0;
        assert!((nz_in - 0.2).abs() < 0.03, "{nz_in}");
        assert!((nz - 0.5).abs() < 0.01, "{nz}");
        assert!(r.bias().iter().all(|b| b.abs() <= 0.001));
    }

    #[test]
    fn update_is_equation_1() {
        let p = ReservoirParams {
            units: 20,
            ..Default::default()
        };
        let mut r = Reservoir::new(&p, 3).unwrap();
        let x0 = {
            r.step(&[0.3, -0.2, 0.9]).unwrap();
            r.state().iter().map(|&v| f64::from(v)).collect::<Vec<_>>()
        };
        let u = [0.1, 0.5, -0.4];
        let w = r.w_dense();
        let expected: Vec<f64> = (0..20)
            .map(|i| {
                let mut a = r.bias()[i];
                for j in 0..20 {
                    a += w[i * 20 + j] * x0[j];
                }
                for j in 0..3 {
                    a += r.w_in()[i * 3 + j] * u[j];
                }
                0.3 * a.tanh() + 0.7 * x0[i]
            })
            .collect();
        r.step(&u).unwrap();
        // The update runs in f32: one step agrees with f64 arithmetic to f32 rounding.
        for (a, b) in r.state().iter().zip(&expected) {
            assert!((f64::from(*a) - b).abs() < 1e-6, "{a} vs {b}");
        }
    }

    #[test]
    fn f32_trajectory_stays_on_the_f64_equation_1() {
        // 5 000 steps of Table 1's reservoir against eq. (1) in f64 with std's tanh: the
        // echo state property keeps f32 rounding from growing.
        let p = ReservoirParams::default();
        let mut r = Reservoir::new(&p, 8).unwrap();
        let (n, m) = (100, 8);
        let w = r.w_dense();
        let (w_in, bias) = (r.w_in().to_vec(), r.bias().to_vec());
        let inputs: Vec<f64> = (0..5000 * m)
            .map(|i| 0.5 + 0.5 * ((i as f64) * 0.013).sin() * ((i % 7) as f64 / 7.0))
            .collect();
        let states = r.harvest(&inputs).unwrap();
        let mut x = vec![0.0f64; n];
        let mut worst = 0.0f64;
        for (t, u) in inputs.chunks_exact(m).enumerate() {
            let next: Vec<f64> = (0..n)
                .map(|i| {
                    let mut a = bias[i] + dot(&w[i * n..(i + 1) * n], &x);
                    a += dot(&w_in[i * m..(i + 1) * m], u);
                    0.3 * a.tanh() + 0.7 * x[i]
                })
                .collect();
            x = next;
            for (a, b) in states[t * n..(t + 1) * n].iter().zip(&x) {
                worst = worst.max((f64::from(*a) - b).abs());
            }
        }
        assert!(worst < 1e-5, "max |x_f32 − x_f64| = {worst}");
    }

    #[test]
    fn csr_and_dense_agree() {
        let p = ReservoirParams {
            units: 250,
            recurrent_connectivity: 0.1,
            ..Default::default()
        };
        let mut sparse = Reservoir::new(&p, 4).unwrap();
        assert!(matches!(sparse.weights(), Weights::Csr { .. }));
        let mut dense = sparse.clone();
        dense.w = Weights::Dense(sparse.w_dense());
        dense.rows = working_rows(&sparse.w_dense(), sparse.w_in(), 250, 4, false);
        let inputs: Vec<f64> = (0..400).map(|i| (i as f64 * 0.37).sin()).collect();
        let a = sparse.harvest(&inputs).unwrap();
        let b = dense.harvest(&inputs).unwrap();
        // Same f32 products, summed in another order.
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() < 1e-5, "{x} vs {y}");
        }
    }

    #[test]
    fn same_seed_same_reservoir_and_reset_repeats() {
        let p = ReservoirParams::default();
        let mut a = Reservoir::new(&p, 8).unwrap();
        let b = Reservoir::new(&p, 8).unwrap();
        assert_eq!(a.w_dense(), b.w_dense());
        assert_eq!(a.w_in(), b.w_in());
        let inputs: Vec<f64> = (0..800).map(|i| (i as f64 * 0.1).cos()).collect();
        let s1 = a.harvest(&inputs).unwrap();
        a.reset();
        let s2 = a.harvest(&inputs).unwrap();
        assert_eq!(s1, s2);
        let other = Reservoir::new(&ReservoirParams { seed: 7, ..p }, 8).unwrap();
        assert_ne!(other.w_dense(), b.w_dense());
    }

    #[test]
    fn state_noise_is_seeded_and_reset() {
        let p = ReservoirParams {
            units: 30,
            state_noise: 0.01,
            ..Default::default()
        };
        let mut a = Reservoir::new(&p, 2).unwrap();
        let inputs = vec![0.5; 100];
        let s1 = a.harvest(&inputs).unwrap();
        a.reset();
        let s2 = a.harvest(&inputs).unwrap();
        assert_eq!(s1, s2);
        let mut quiet = Reservoir::new(
            &ReservoirParams {
                state_noise: 0.0,
                ..p
            },
            2,
        )
        .unwrap();
        assert_ne!(quiet.harvest(&inputs).unwrap(), s1);
    }

    #[test]
    fn wrong_input_width_is_an_error() {
        let mut r = Reservoir::new(&ReservoirParams::default(), 8).unwrap();
        assert!(matches!(r.step(&[1.0; 7]), Err(Error::Shape(_))));
        assert!(matches!(r.harvest(&[1.0; 9]), Err(Error::Shape(_))));
    }
}

//! Spectral radius and eigenvalues of the recurrent matrix.
//!
//! Plain power iteration fails when the dominant eigenvalues of W are a complex pair,
//! which is the usual case for a random W: the iterate rotates instead of converging.
//! For N ≤ [`SCHUR_MAX`] echoleg takes all eigenvalues from nalgebra's real Schur
//! decomposition; above that it runs Arnoldi with full re-orthogonalisation, doubling the
//! Krylov dimension until the largest Ritz modulus stops moving.

use nalgebra::{DMatrix, linalg::Schur};

use crate::error::{Error, Result};

/// Largest N for which the dense Schur decomposition is used.
pub const SCHUR_MAX: usize = 400;

/// All eigenvalues of the n × n row-major matrix `w`, as (re, im) pairs.
pub fn eigenvalues(w: &[f64], n: usize) -> Result<Vec<(f64, f64)>> {
    if w.len() != n * n {
        return Err(Error::Shape(format!(
            "matrix of {} values is not {n} × {n}",
            w.len()
        )));
    }
    let m = DMatrix::from_row_slice(n, n, w);
    schur_eigenvalues(m)
}

fn schur_eigenvalues(m: DMatrix<f64>) -> Result<Vec<(f64, f64)>> {
    let n = m.nrows();
    let schur = Schur::try_new(m, f64::EPSILON, 1000 * n.max(1))
        .ok_or_else(|| Error::Numerical("Schur decomposition did not converge".into()))?;
    Ok(schur
        .complex_eigenvalues()
        .iter()
        .map(|c| (c.re, c.im))
        .collect())
}

/// Spectral radius (largest eigenvalue modulus) of the n × n row-major matrix `w`.
pub fn spectral_radius(w: &[f64], n: usize) -> Result<f64> {
    if w.len() != n * n {
        return Err(Error::Shape(format!(
            "matrix of {} values is not {n} × {n}",
            w.len()
        )));
    }
    if n <= SCHUR_MAX {
        let ev = eigenvalues(w, n)?;
        return Ok(ev
            .iter()
            .map(|&(re, im)| (re * re + im * im).sqrt())
            .fold(0.0, f64::max));
    }
    arnoldi_radius(w, n)
}

fn matvec(w: &[f64], n: usize, x: &[f64], y: &mut [f64]) {
    for (i, yi) in y.iter_mut().enumerate() {
        let row = &w[i * n..(i + 1) * n];
        *yi = crate::esn::kernel::dot(row, x);
    }
}

fn arnoldi_radius(w: &[f64], n: usize) -> Result<f64> {
    let mut m = 64.min(n);
    let mut previous: Option<f64> = None;
    loop {
        let (h, k) = arnoldi(w, n, m);
        let ritz = schur_eigenvalues(h)?;
        let r = ritz
            .iter()
            .map(|&(re, im)| (re * re + im * im).sqrt())
            .fold(0.0, f64::max);
        // An invariant subspace (k < m) or a full basis gives exact eigenvalues.
        if k < m || m == n {
            return Ok(r);
        }
        if let Some(p) = previous
            && (r - p).abs() <= 1e-11 * r.max(f64::MIN_POSITIVE)
        {
            return Ok(r);
        }
        previous = Some(r);
        if m >= n {
            return Ok(r);
        }
        m = (2 * m).min(n);
    }
}

/// Arnoldi factorisation of dimension m from a fixed start vector. Returns the square
/// Hessenberg block H_k and k (k < m when the Krylov space became invariant).
fn arnoldi(w: &[f64], n: usize, m: usize) -> (DMatrix<f64>, usize) {
    let mut basis: Vec<Vec<f64>> = Vec::with_capacity(m + 1);
    let mut h = DMatrix::<f64>::zeros(m + 1, m);
    // A deterministic start vector that is not aligned with any structure of W.
    let mut v: Vec<f64> = (0..n)
        .map(|i| ((i as f64 + 1.0) * 0.618_034).sin())
        .collect();
    let norm = v.iter().map(|a| a * a).sum::<f64>().sqrt();
    v.iter_mut().for_each(|a| *a /= norm);
    basis.push(v);
    let mut wv = vec![0.0; n];
    for j in 0..m {
        matvec(w, n, &basis[j], &mut wv);
        // Two passes of classical Gram–Schmidt keep the basis orthogonal to rounding.
        for _ in 0..2 {
            for (i, b) in basis.iter().enumerate() {
                let c = crate::esn::kernel::dot(b, &wv);
                h[(i, j)] += c;
                wv.iter_mut().zip(b).for_each(|(a, bi)| *a -= c * bi);
            }
        }
        let beta = wv.iter().map(|a| a * a).sum::<f64>().sqrt();
        h[(j + 1, j)] = beta;
        if beta < 1e-12 {
            return (h.view((0, 0), (j + 1, j + 1)).into_owned(), j + 1);
        }
        basis.push(wv.iter().map(|a| a / beta).collect());
    }
    (h.view((0, 0), (m, m)).into_owned(), m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha12Rng as StdRng;

    /// Q · blockdiag(rotations with given moduli) · Qᵀ, Q a random orthogonal matrix:
    /// a dense matrix whose spectrum is known exactly, with a complex dominant pair.
    fn known_spectrum(n: usize, moduli: &[f64], seed: u64) -> Vec<f64> {
        let mut rng = StdRng::seed_from_u64(seed);
        let mut d = DMatrix::<f64>::zeros(n, n);
        let mut i = 0;
        let mut k = 0;
        while i + 1 < n {
            let r = moduli[k % moduli.len()];
            let a: f64 = rng.random_range(0.3..1.2);
            d[(i, i)] = r * a.cos();
            d[(i, i + 1)] = -r * a.sin();
            d[(i + 1, i)] = r * a.sin();
            d[(i + 1, i + 1)] = r * a.cos();
            i += 2;
            k += 1;
        }
        if i < n {
            d[(i, i)] = 0.1;
        }
        let g = DMatrix::<f64>::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0));
        let q = g.qr().q();
        let m = &q * d * q.transpose();
        let mut out = vec![0.0; n * n];
        for r in 0..n {
            for c in 0..n {
                out[r * n + c] = m[(r, c)];
            }
        }
        out
    }

    #[test]
    fn schur_finds_a_complex_dominant_pair() {
        let n = 60;
        let mut moduli = vec![0.5; 30];
        moduli[7] = 1.7;
        let w = known_spectrum(n, &moduli, 1);
        let r = spectral_radius(&w, n).unwrap();
        assert!((r - 1.7).abs() < 1e-10, "{r}");
    }

    #[test]
    fn arnoldi_matches_a_known_spectrum() {
        let n = SCHUR_MAX + 100;
        let moduli: Vec<f64> = (0..n / 2)
            .map(|k| 0.2 + 0.6 * (k as f64) / (n as f64))
            .collect();
        let mut moduli = moduli;
        moduli[3] = 1.3;
        let w = known_spectrum(n, &moduli, 2);
        let r = spectral_radius(&w, n).unwrap();
        assert!((r - 1.3).abs() < 1e-9, "{r}");
    }

    #[test]
    fn nilpotent_matrix_has_radius_zero() {
        // Strictly upper triangular: every eigenvalue is 0.
        let n = 5;
        let mut w = vec![0.0; n * n];
        for r in 0..n {
            for c in r + 1..n {
                w[r * n + c] = 1.0;
            }
        }
        assert!(spectral_radius(&w, n).unwrap() < 1e-6);
    }

    #[test]
    fn shape_is_checked() {
        assert!(matches!(
            spectral_radius(&[1.0, 2.0], 2),
            Err(Error::Shape(_))
        ));
    }
}

//! Recursive least squares with forgetting, the paper's readout rule.
//!
//! P starts at δ·I (δ = 10³ as in the authors' `ESNetwork`); each sample:
//! k = P·x, d = λ + xᵀk, W ← W + (k/d)·eᵀ, P ← (P − k·kᵀ/d)/λ. P is kept symmetric by
//! computing only its upper triangle; a non-positive or non-finite d, a non-positive
//! diagonal of P, or a non-finite weight stops training with [`Error::RlsDiverged`].
//!
//! Speed: P (83 KB at d = 101) is the only large operand, so [`Rls::partial_fit`] makes
//! one pass over it per sample, not two: while row i is being updated for sample t it is
//! also multiplied into k for sample t + 1. Row by row this does exactly what
//! [`Rls::update`] does in two passes, so the results have the same bits. Rows are
//! stored and processed in pairs, interleaved (see `at`), so that a pass reads one stream
//! of P rather than two.

use super::{LinearMap, check_finite, check_rows, check_shape};
use crate::error::{Error, Result};
use crate::esn::Feature;
use crate::esn::simd::{
    D2, d2_array, d2_at, d2_load, d2_mul, d2_mul_add, d2_nmul_add, d2_put, d2_splat, d2_store,
};

/// The rank-1 update of one pass: P ← (P − g·kᵀ)·s with g = k/denominator, s = 1/λ.
#[derive(Clone, Copy)]
struct Downdate<'a> {
    k: &'a [f64],
    inv_denom: f64,
    inv_lambda: f64,
}

/// The storage of P: rows in pairs, each pair's entries interleaved by column pairs.
///
/// P is dp × dp with dp = d rounded up to even; the padding row and column stay zero
/// (so do k and x beyond d), which lets every row belong to a pair. Rows 2q and 2q + 1
/// occupy `p[2q·dp .. 2(q+1)·dp]`, and within it columns 2c and 2c + 1 of both rows are
/// the four values at `4c`: [P[2q][2c], P[2q][2c+1], P[2q+1][2c], P[2q+1][2c+1]]. The
/// pass then reads one stream for the two rows instead of two (in Wasm every stream costs
/// an address computation per access and a register).
#[inline]
fn at(dp: usize, i: usize, j: usize) -> usize {
    (i & !1) * dp + 4 * (j / 2) + 2 * (i % 2) + j % 2
}

/// d rounded up to even: the side of the stored P and the length of k and x.
fn padded_dim(d: usize) -> usize {
    d + d % 2
}

/// One pass over the upper triangle of P (see [`at`]), a pair of rows at a time: first,
/// if given, the rank-1 update of the rows; then, if given x, their share of k = P·x (the
/// dot right of the diagonal into `kx[i]`, and by symmetry P[i][j]·x[i] into every
/// `kx[j]`, j > i). x, kx and the k of the update have dp entries.
fn pass(p: &mut [f64], dp: usize, down: Option<Downdate<'_>>, x: Option<&[f64]>, kx: &mut [f64]) {
    if x.is_some() {
        kx.iter_mut().for_each(|v| *v = 0.0);
    }
    let forget = down.is_some_and(|u| u.inv_lambda != 1.0);
    // The kind of pass is chosen once; each kind is its own loop.
    match (down, x) {
        (Some(u), Some(x)) if !forget => pairs::<true, true, false>(p, dp, u, x, kx),
        (Some(u), Some(x)) => pairs::<true, true, true>(p, dp, u, x, kx),
        (Some(u), None) if !forget => pairs::<true, false, false>(p, dp, u, &[], kx),
        (Some(u), None) => pairs::<true, false, true>(p, dp, u, &[], kx),
        (None, Some(x)) => pairs::<false, true, false>(p, dp, NO_DOWN, x, kx),
        (None, None) => {}
    }
}

/// Every row pair of [`pass`], in order.
fn pairs<const DOWN: bool, const MUL: bool, const FORGET: bool>(
    p: &mut [f64],
    dp: usize,
    u: Downdate<'_>,
    x: &[f64],
    kx: &mut [f64],
) {
    for (q, block) in p.chunks_exact_mut(2 * dp).enumerate() {
        pair_pass::<DOWN, MUL, FORGET>(&mut block[4 * q..], 2 * q, u, x, kx);
    }
}

/// Rows i and i + 1 (i even) of [`pass`]: `block` holds their entries from column i on,
/// interleaved as [`at`] says. Row i adds into kx before row i + 1 does, as one row after
/// the other would.
#[inline(always)]
fn pair_pass<const DOWN: bool, const MUL: bool, const FORGET: bool>(
    block: &mut [f64],
    i: usize,
    u: Downdate<'_>,
    x: &[f64],
    kx: &mut [f64],
) {
    let upd = |v: f64, g: f64, kj: f64| -> f64 {
        let w = v - g * kj;
        if FORGET { w * u.inv_lambda } else { w }
    };
    let (head, body) = block.split_at_mut(4);
    // head = [P[i][i], P[i][i+1], P[i+1][i] (not kept), P[i+1][i+1]].
    let (g0, g1, ks) = if DOWN {
        let (g0, g1) = (u.k[i] * u.inv_denom, u.k[i + 1] * u.inv_denom);
        head[0] = upd(head[0], g0, u.k[i]);
        head[1] = upd(head[1], g0, u.k[i + 1]);
        head[3] = upd(head[3], g1, u.k[i + 1]);
        (g0, g1, &u.k[i + 2..])
    } else {
        (0.0, 0.0, &[][..])
    };
    let (x0, x1, xs) = if MUL {
        (x[i], x[i + 1], &x[i + 2..])
    } else {
        (0.0, 0.0, &[][..])
    };
    let (kh, ko) = if MUL {
        kx[i..].split_at_mut(2)
    } else {
        (&mut [][..], &mut [][..])
    };
    let (r00, r01, r11) = (head[0], head[1], head[3]);
    let (rows, _) = body.as_chunks_mut::<4>();
    let n = rows.len();
    let (kp, _) = ks.as_chunks::<2>();
    let (xp, _) = xs.as_chunks::<2>();
    let (op, _) = ko.as_chunks_mut::<2>();
    // Every operand cut to the same length, so that the compiler drops the bounds checks.
    let kp = if DOWN { &kp[..n] } else { kp };
    let (xp, op) = if MUL {
        (&xp[..n], &mut op[..n])
    } else {
        (xp, op)
    };
    let (g0v, g1v, sv) = (d2_splat(g0), d2_splat(g1), d2_splat(u.inv_lambda));
    let (x0v, x1v) = (d2_splat(x0), d2_splat(x1));
    let (mut acc0, mut acc1): (D2, D2) = (d2_splat(0.0), d2_splat(0.0));
    let mut lanes = |h: usize| {
        let r = &mut rows[h];
        let mut a = d2_at(r, 0);
        let mut b = d2_at(r, 2);
        if DOWN {
            let kv = d2_load(&kp[h]);
            a = d2_nmul_add(a, g0v, kv);
            b = d2_nmul_add(b, g1v, kv);
            if FORGET {
                a = d2_mul(a, sv);
                b = d2_mul(b, sv);
            }
            d2_put(a, r, 0);
            d2_put(b, r, 2);
        }
        if MUL {
            let xv = d2_load(&xp[h]);
            acc0 = d2_mul_add(acc0, a, xv);
            acc1 = d2_mul_add(acc1, b, xv);
            let o = d2_mul_add(d2_load(&op[h]), a, x0v);
            d2_store(d2_mul_add(o, b, x1v), &mut op[h]);
        }
    };
    // Two column pairs an iteration: half the loop overhead (in Wasm a stack check and a
    // counter each), in the same order as one at a time.
    for h in (0..n - n % 2).step_by(2) {
        lanes(h);
        lanes(h + 1);
    }
    if n % 2 == 1 {
        lanes(n - 1);
    }
    if MUL {
        let a = d2_array(acc0);
        let s0 = (r00 * x0 + r01 * x1) + (a[0] + a[1]);
        let b = d2_array(acc1);
        let s1 = r11 * x1 + (b[0] + b[1]);
        kh[1] += r01 * x0;
        kh[0] += s0;
        kh[1] += s1;
    }
}

const NO_DOWN: Downdate<'static> = Downdate {
    k: &[],
    inv_denom: 0.0,
    inv_lambda: 1.0,
};

/// out[o] = Σᵢ w[i·m + o]·x[i] for a row-major W (x.len() × m): four outputs at a time in
/// two f64×2 running sums (independent chains, where one output after another waited on
/// each add), each output summed over i in order as a scalar loop would. `m` > 0.
fn wt_x(w: &[f64], x: &[f64], m: usize, out: &mut [f64]) {
    let m4 = m - m % 4;
    for o in (0..m4).step_by(4) {
        let (mut a, mut b) = (d2_splat(0.0), d2_splat(0.0));
        for (row, xi) in w.chunks_exact(m).zip(x) {
            let xv = d2_splat(*xi);
            a = d2_mul_add(a, d2_at(row, o), xv);
            b = d2_mul_add(b, d2_at(row, o + 2), xv);
        }
        d2_put(a, out, o);
        d2_put(b, out, o + 2);
    }
    for (o, v) in out.iter_mut().enumerate().take(m).skip(m4) {
        let mut s = 0.0;
        for (row, xi) in w.chunks_exact(m).zip(x) {
            s += row[o] * xi;
        }
        *v = s;
    }
}

/// An online RLS trainer for F features (plus an optional bias) and M outputs.
#[derive(Debug, Clone)]
pub struct Rls {
    features: usize,
    outputs: usize,
    bias: bool,
    lambda: f64,
    /// Augmented dimension: F, plus 1 for the bias.
    dim: usize,
    /// Upper triangle of P in the pair layout of [`at`] (dp × dp, dp = dim rounded up to
    /// even; the lower part is not kept up to date).
    p: Vec<f64>,
    /// W, dim × M row-major.
    w: Vec<f64>,
    k: Vec<f64>,
    x: Vec<f64>,
    /// The scaled error of the current sample, M values.
    e: Vec<f64>,
    seen: usize,
}

impl Rls {
    /// A trainer with P = δ·I and W = 0, forgetting factor λ = `forgetting`; the values
    /// were checked by the caller ([`crate::esn::Rule::check`]).
    pub(crate) fn new(
        forgetting: f64,
        delta: f64,
        bias: bool,
        features: usize,
        outputs: usize,
    ) -> Self {
        let dim = features + usize::from(bias);
        let dp = padded_dim(dim);
        let mut p = vec![0.0; dp * dp];
        for i in 0..dim {
            p[at(dp, i, i)] = delta;
        }
        Self {
            features,
            outputs,
            bias,
            lambda: forgetting,
            dim,
            p,
            w: vec![0.0; dim * outputs],
            k: vec![0.0; dp],
            x: vec![0.0; dp],
            e: vec![0.0; outputs],
            seen: 0,
        }
    }

    /// Samples learned so far.
    pub fn seen(&self) -> usize {
        self.seen
    }

    /// Learns T rows of features (T × F) and targets (T × M), in order. On an error (a
    /// non-finite value, named by row and column, or divergence) the trainer is left as it
    /// was before the call.
    pub fn partial_fit<X: Feature>(&mut self, features: &[X], targets: &[f64]) -> Result<()> {
        let t = check_shape(features, targets, self.features, self.outputs)?;
        if t == 0 {
            return Ok(());
        }
        // Divergence can come at any row, so P and W are copied (O(d²), against O(T·d²) of
        // learning) and put back on any error; the rows are checked a block at a time
        // while they are in cache rather than in a separate pass.
        let saved = (self.p.clone(), self.w.clone(), self.seen);
        let result = self.fit_rows(features, targets, t);
        if result.is_err() {
            (self.p, self.w, self.seen) = saved;
        }
        result
    }

    /// Rows are checked for finiteness this many at a time, just before they are used.
    const CHECK_ROWS: usize = 256;

    fn fit_rows<X: Feature>(&mut self, features: &[X], targets: &[f64], t: usize) -> Result<()> {
        let (f, m) = (self.features, self.outputs);
        let check = |from: usize| {
            let to = (from + Self::CHECK_ROWS).min(t);
            check_finite(
                &features[from * f..to * f],
                &targets[from * m..to * m],
                f,
                m,
                from,
            )
        };
        check(0)?;
        let mut k = self.first_k(&features[..f]);
        let mut next_k = vec![0.0; padded_dim(self.dim)];
        let mut result = Ok(());
        for r in 0..t {
            let y = &targets[r * m..(r + 1) * m];
            let inv_denom = match self.learn(&k, y) {
                Ok(v) => v,
                Err(e) => {
                    result = Err(e);
                    break;
                }
            };
            let down = Some(Downdate {
                k: &k,
                inv_denom,
                inv_lambda: 1.0 / self.lambda,
            });
            if r + 1 < t {
                if (r + 1).is_multiple_of(Self::CHECK_ROWS)
                    && let Err(e) = check(r + 1)
                {
                    result = Err(e);
                    break;
                }
                // Row by row: update P for this sample, multiply it into k for the next.
                self.load_x(&features[(r + 1) * f..(r + 2) * f]);
                pass(
                    &mut self.p,
                    padded_dim(self.dim),
                    down,
                    Some(&self.x),
                    &mut next_k,
                );
                std::mem::swap(&mut k, &mut next_k);
            } else {
                pass(&mut self.p, padded_dim(self.dim), down, None, &mut next_k);
            }
            if let Err(e) = self.finish_step() {
                result = Err(e);
                break;
            }
        }
        self.k = k;
        result?;
        self.check_p()
    }

    /// One RLS step.
    pub fn update<X: Feature>(&mut self, f: &[X], y: &[f64]) -> Result<()> {
        check_rows(f, y, self.features, self.outputs)?;
        let k = self.first_k(f);
        let learned = self.learn(&k, y);
        if let Ok(inv_denom) = learned {
            let down = Downdate {
                k: &k,
                inv_denom,
                inv_lambda: 1.0 / self.lambda,
            };
            pass(&mut self.p, padded_dim(self.dim), Some(down), None, &mut []);
        }
        self.k = k;
        learned?;
        self.finish_step()
    }

    /// x ← [features; 1 if bias], and k = P·x in the buffer taken from `self.k`.
    fn first_k<X: Feature>(&mut self, features: &[X]) -> Vec<f64> {
        self.load_x(features);
        let mut k = std::mem::take(&mut self.k);
        pass(
            &mut self.p,
            padded_dim(self.dim),
            None,
            Some(&self.x),
            &mut k,
        );
        k
    }

    /// x ← [features; 1 if bias].
    fn load_x<X: Feature>(&mut self, f: &[X]) {
        for (x, v) in self.x[..self.features].iter_mut().zip(f) {
            *x = (*v).into();
        }
        if self.bias {
            self.x[self.dim - 1] = 1.0;
        }
    }

    /// With k = P·x for the current x: checks the denominator, updates W from the error
    /// before the update, and returns 1 / (λ + xᵀk).
    fn learn(&mut self, k: &[f64], y: &[f64]) -> Result<f64> {
        let (d, m) = (self.dim, self.outputs);
        let denom = self.lambda + crate::esn::kernel::dot(&self.x[..d], &k[..d]);
        if !(denom.is_finite() && denom > 0.0) {
            return Err(Error::RlsDiverged {
                step: self.seen,
                reason: format!("λ + xᵀPx = {denom} (P is no longer positive definite)"),
            });
        }
        let inv = 1.0 / denom;
        // Error before the update, e = y − Wᵀx, scaled by 1/(λ + xᵀk); then W ← W + k·eᵀ.
        if m == 0 {
            return Ok(inv);
        }
        let e = &mut self.e;
        wt_x(&self.w, &self.x, m, e);
        for (ev, yv) in e.iter_mut().zip(y) {
            *ev = (yv - *ev) * inv;
        }
        for (row, ki) in self.w.chunks_exact_mut(m).zip(&k[..d]) {
            for (wv, ev) in row.iter_mut().zip(e.iter()) {
                *wv += ki * ev;
            }
        }
        Ok(inv)
    }

    fn finish_step(&mut self) -> Result<()> {
        self.seen += 1;
        if self.seen.is_multiple_of(1024) {
            self.check_p()?;
        }
        Ok(())
    }

    fn check_p(&self) -> Result<()> {
        let (d, dp) = (self.dim, padded_dim(self.dim));
        for i in 0..d {
            let v = self.p[at(dp, i, i)];
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::RlsDiverged {
                    step: self.seen,
                    reason: format!("P[{i},{i}] = {v}"),
                });
            }
        }
        if let Some(i) = self.w.iter().position(|v| !v.is_finite()) {
            return Err(Error::RlsDiverged {
                step: self.seen,
                reason: format!("weight {i} is not finite"),
            });
        }
        Ok(())
    }

    /// The current map.
    pub fn finish(&self) -> Result<LinearMap> {
        self.check_p()?;
        let f = self.features;
        let m = self.outputs;
        let mut weights = vec![0.0; m * f];
        let mut bias = vec![0.0; m];
        for o in 0..m {
            for i in 0..f {
                weights[o * f + i] = self.w[i * m + o];
            }
            if self.bias {
                bias[o] = self.w[f * m + o];
            }
        }
        Ok(LinearMap {
            features: f,
            outputs: m,
            weights,
            bias,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::esn::params::{DEFAULT_DELTA, DEFAULT_FORGETTING};

    /// An RLS rule's parameters and the bias, for building trainers in these tests.
    struct P {
        forgetting: f64,
        delta: f64,
        bias: bool,
    }

    impl Default for P {
        fn default() -> Self {
            Self {
                forgetting: DEFAULT_FORGETTING,
                delta: DEFAULT_DELTA,
                bias: true,
            }
        }
    }

    fn new(p: &P, f: usize, m: usize) -> Rls {
        Rls::new(p.forgetting, p.delta, p.bias, f, m)
    }

    /// A trainer with λ < 1 and 30 000 inputs that excite one direction only: P blows up
    /// along the others until it overflows.
    fn diverging() -> (Rls, Vec<f64>) {
        let p = P {
            forgetting: 0.9,
            delta: 1e12,
            ..Default::default()
        };
        let r = new(&p, 3, 1);
        (r, (0..30_000).flat_map(|_| [1.0, 0.0, 0.0]).collect())
    }

    #[test]
    fn divergence_is_reported_not_hidden() {
        // RLS must stop with an error, not return garbage.
        let (mut r, x) = diverging();
        let y = vec![1.0; 30_000];
        let err = r.partial_fit(&x, &y).unwrap_err();
        assert!(matches!(err, Error::RlsDiverged { .. }), "{err}");
    }

    /// T rows of f deterministic features and m targets.
    fn rows(f: usize, m: usize, t: usize) -> (Vec<f64>, Vec<f64>) {
        let x = (0..t * f)
            .map(|i| ((i * 29 % 83) as f64 / 9.0).sin())
            .collect();
        let y = (0..t * m)
            .map(|i| ((i * 13 % 71) as f64 / 5.0).cos())
            .collect();
        (x, y)
    }

    /// The one-sample recursion of the module's doc, written out plainly over full P.
    fn textbook(p: &P, x: &[f64], y: &[f64], f: usize, m: usize) -> Vec<f64> {
        let d = f + usize::from(p.bias);
        let mut pm = vec![0.0; d * d];
        for i in 0..d {
            pm[i * d + i] = p.delta;
        }
        let mut w = vec![0.0; d * m];
        for (xr, yr) in x.chunks(f).zip(y.chunks(m)) {
            let mut xa = xr.to_vec();
            if p.bias {
                xa.push(1.0);
            }
            let k: Vec<f64> = (0..d)
                .map(|i| (0..d).map(|j| pm[i * d + j] * xa[j]).sum())
                .collect();
            let den = p.forgetting + (0..d).map(|i| xa[i] * k[i]).sum::<f64>();
            for o in 0..m {
                let e = yr[o] - (0..d).map(|i| w[i * m + o] * xa[i]).sum::<f64>();
                for i in 0..d {
                    w[i * m + o] += k[i] * e / den;
                }
            }
            for i in 0..d {
                for j in 0..d {
                    pm[i * d + j] = (pm[i * d + j] - k[i] * k[j] / den) / p.forgetting;
                }
            }
        }
        w
    }

    #[test]
    fn rls_equals_the_textbook_recursion() {
        // Output counts that exercise the four-lane sums of `wt_x` and its scalar tail.
        for (forgetting, bias, m) in [
            (1.0, true, 2),
            (0.995, false, 5),
            (0.98, true, 4),
            (1.0, false, 1),
        ] {
            let p = P {
                forgetting,
                bias,
                ..Default::default()
            };
            let (f, t) = (13, 301);
            let (x, y) = rows(f, m, t);
            let want = textbook(&p, &x, &y, f, m);
            let mut r = new(&p, f, m);
            r.partial_fit(&x, &y).unwrap();
            let scale = want.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            for (g, w) in r.w.iter().zip(&want) {
                assert!((g - w).abs() <= 1e-9 * scale, "λ={forgetting}: {g} vs {w}");
            }
        }
    }

    #[test]
    fn one_pass_partial_fit_equals_step_by_step_updates() {
        for (forgetting, bias) in [(1.0, true), (0.995, false)] {
            let p = P {
                forgetting,
                bias,
                ..Default::default()
            };
            let (f, m, t) = (6, 2, 300);
            let (x, y) = rows(f, m, t);
            let mut a = new(&p, f, m);
            a.partial_fit(&x, &y).unwrap();
            let mut b = new(&p, f, m);
            for (xr, yr) in x.chunks(f).zip(y.chunks(m)) {
                b.update(xr, yr).unwrap();
            }
            assert_eq!(a.p, b.p);
            assert_eq!(a.w, b.w);
            assert_eq!(a.seen(), t);
        }
    }

    #[test]
    fn an_error_leaves_the_trainer_as_it_was() {
        let p = P::default();
        let (f, t) = (4, 1000);
        let x: Vec<f64> = (0..t * f).map(|i| (i as f64 * 0.37).sin()).collect();
        let y: Vec<f64> = (0..t).map(|i| (i as f64 * 0.11).cos()).collect();
        let mut r = new(&p, f, 1);
        r.partial_fit(&x[..100 * f], &y[..100]).unwrap();
        let before = (r.p.clone(), r.w.clone(), r.seen());
        // A NaN late in the call, after hundreds of rows were learned.
        let mut bad = x.clone();
        bad[700 * f + 3] = f64::NAN;
        let e = r.partial_fit(&bad, &y).unwrap_err().to_string();
        assert!(e.contains("row 700, feature 3"), "{e}");
        assert_eq!((r.p.clone(), r.w.clone(), r.seen()), before);
        // Divergence: λ < 1 and one direction only, until P overflows.
        let (mut r, one) = diverging();
        r.partial_fit(&one[..300], &[1.0; 100]).unwrap();
        let before = (r.p.clone(), r.w.clone(), r.seen());
        let e = r.partial_fit(&one[..30_000], &[1.0; 10_000]).unwrap_err();
        assert!(matches!(e, Error::RlsDiverged { .. }), "{e}");
        assert_eq!((r.p.clone(), r.w.clone(), r.seen()), before);
    }

    #[test]
    fn forgetting_tracks_a_change() {
        let p = P {
            forgetting: 0.99,
            ..Default::default()
        };
        let mut r = new(&p, 1, 1);
        for i in 0..2000 {
            let x = (i as f64 * 0.7).sin();
            let gain = if i < 1000 { 1.0 } else { -2.0 };
            r.update(&[x], &[gain * x]).unwrap();
        }
        let m = r.finish().unwrap();
        // Data before the change weigh 0.99^1000 ≈ 4e-5 of the recent ones.
        assert!((m.weights[0] + 2.0).abs() < 1e-3, "{}", m.weights[0]);
    }
}

//! Ridge regression from streamed sums: memory O(F²) whatever the number of samples.
//!
//! XᵀX, Σx and the count live in a [`Gram`]; XᵀY and Σy in a [`Cross`]. Several readouts
//! share one `Gram` (the states are the same), each with its own `Cross`. With a bias the
//! sums are centred, so the bias is never regularised:
//! (Cxx + βI)·W = Cxy, b = ȳ − Wᵀ·x̄, solved by Cholesky, falling back to an SVD
//! least-squares solve when the system is numerically singular.
//!
//! Every sum is accumulated row by row in file order (each entry of XᵀX is one running
//! f64 sum), with 128-bit lanes doing several entries at once ([`crate::esn::simd`]): the
//! sums have the same bits natively and in Wasm, and equal the naive loop's exactly.

use nalgebra::DMatrix;

use super::{LinearMap, all_finite, check_finite, check_shape};
use crate::error::{Error, Result};
use crate::esn::simd::{D2, d2_at, d2_dup, d2_mul_add, d2_put, d2_splat};
use crate::esn::{Feature, add_rows};

/// Rows per block: a block of 100-feature rows (100 KB) stays in L2 while every tile of
/// XᵀX and XᵀY streams through it.
const BLOCK: usize = 128;

/// Whether the Gram's tiles fuse their multiply-adds: in Wasm built with the cargo feature
/// `relaxed-simd` (`f64x2.relaxed_madd`, which V8 fuses on CPUs with FMA). [`syrk_upper`]
/// enables relaxed SIMD so that the intrinsic inlines into it; LLVM's Wasm backend then
/// applies the feature to the whole module, and elsewhere uses it only for
/// `f32x4.relaxed_min/max`, which differ from the strict ones for NaN alone (never in the
/// reservoir: inputs are checked). The products of XᵀX are exact
/// when the features are f32 values, as reservoir states are (a product of two 24-bit
/// significands fits in f64's 53), and then a fused and an unfused multiply-add round
/// identically: the same bits either way, so the relaxed module still equals the strict
/// one and native code. XᵀY's products (targets are any f64) are not exact: never fused.
const FUSED_GRAM: bool = cfg!(all(target_arch = "wasm32", feature = "relaxed-simd"));

/// acc + a·b, fused when `FUSE` and the build has relaxed SIMD (see [`FUSED_GRAM`]), or
/// when `FMA`: x86-64 code inlined into [`syrk_upper_fma`], which enables FMA.
#[inline(always)]
fn madd<const FUSE: bool, const FMA: bool>(acc: D2, a: D2, b: D2) -> D2 {
    #[cfg(all(target_arch = "wasm32", feature = "relaxed-simd"))]
    if FUSE {
        return core::arch::wasm32::f64x2_relaxed_madd(a, b, acc);
    }
    #[cfg(target_arch = "x86_64")]
    if FUSE && FMA {
        // SAFETY: `FMA` is only set inside `syrk_upper_fma`, called once the CPU was
        // checked to have FMA (`syrk`).
        return unsafe { core::arch::x86_64::_mm_fmadd_pd(a, b, acc) };
    }
    d2_mul_add(acc, a, b)
}

/// One R × 4 tile: adds Σ_r a_r[i0 + s]·b_r[j0..j0 + 4] to out[(i0 + s)·os + j0..][..4] for
/// s < R, over the rows a_r of `a` (stride fa) and b_r of `b` (stride fb). Each entry is a
/// running sum in row order. Fused tiles splat a_r's values by shuffling a pair loaded at
/// once (V8 computes the address of every splat load in an instruction of its own, which
/// competes with the fused multiply-adds for their two ports); unfused ones, whose
/// multiplies and adds already fill three ports, splat straight from memory.
#[inline(always)]
fn tile<const R: usize, const FUSE: bool, const FMA: bool>(
    a: &[f64],
    fa: usize,
    b: &[f64],
    fb: usize,
    (i0, j0): (usize, usize),
    out: &mut [f64],
    os: usize,
) {
    let mut acc = [[d2_splat(0.0); 2]; R];
    for (s, row) in acc.iter_mut().enumerate() {
        row[0] = d2_at(out, (i0 + s) * os + j0);
        row[1] = d2_at(out, (i0 + s) * os + j0 + 2);
    }
    for (x, y) in a.chunks_exact(fa).zip(b.chunks_exact(fb)) {
        let (lo, hi) = (d2_at(y, j0), d2_at(y, j0 + 2));
        if FUSE && FUSED_GRAM && R.is_multiple_of(2) {
            for (h, pair) in acc.chunks_exact_mut(2).enumerate() {
                let (s0, s1) = d2_dup(d2_at(x, i0 + 2 * h));
                pair[0][0] = madd::<FUSE, FMA>(pair[0][0], s0, lo);
                pair[0][1] = madd::<FUSE, FMA>(pair[0][1], s0, hi);
                pair[1][0] = madd::<FUSE, FMA>(pair[1][0], s1, lo);
                pair[1][1] = madd::<FUSE, FMA>(pair[1][1], s1, hi);
            }
        } else {
            let xs = &x[i0..i0 + R];
            for (row, v) in acc.iter_mut().zip(xs) {
                let sv = d2_splat(*v);
                row[0] = madd::<FUSE, FMA>(row[0], sv, lo);
                row[1] = madd::<FUSE, FMA>(row[1], sv, hi);
            }
        }
    }
    for (s, row) in acc.iter().enumerate() {
        d2_put(row[0], out, (i0 + s) * os + j0);
        d2_put(row[1], out, (i0 + s) * os + j0 + 2);
    }
}

/// Adds Σ_r x_r·x_rᵀ over the rows of `block` (B × f, row-major) to the upper triangle
/// of `xtx` (f × f, row-major), a 4 × 4 tile at a time; the lower triangle of diagonal
/// tiles is written too and ignored. Each entry is a running sum in row order.
#[cfg_attr(
    all(target_arch = "wasm32", feature = "relaxed-simd"),
    target_feature(enable = "relaxed-simd")
)]
pub(crate) fn syrk_upper(block: &[f64], f: usize, xtx: &mut [f64]) {
    syrk_body::<false>(block, f, xtx);
}

/// [`syrk_upper`] with AVX and FMA (x86-64 CPUs that have them; checked by the caller):
/// fused tiles, and splat loads that AVX's `vmovddup` makes free where SSE2 shuffles. Only
/// for rows whose products are exact ([`Feature::EXACT_PRODUCTS`]): then fused and unfused
/// round alike, and the bits are those of every other target.
///
/// # Safety
/// The CPU must have AVX and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx,fma")]
unsafe fn syrk_upper_fma(block: &[f64], f: usize, xtx: &mut [f64]) {
    syrk_body::<true>(block, f, xtx);
}

/// [`syrk_upper_fma`] where the rows' products are exact and the CPU has AVX and FMA,
/// [`syrk_upper`] elsewhere (where `X` is not looked at).
#[cfg_attr(
    not(target_arch = "x86_64"),
    allow(clippy::extra_unused_type_parameters)
)]
fn syrk<X: Feature>(block: &[f64], f: usize, xtx: &mut [f64]) {
    #[cfg(target_arch = "x86_64")]
    if X::EXACT_PRODUCTS && is_x86_feature_detected!("avx") && is_x86_feature_detected!("fma") {
        // SAFETY: the CPU has AVX and FMA (checked just above).
        return unsafe { syrk_upper_fma(block, f, xtx) };
    }
    syrk_upper(block, f, xtx);
}

#[inline(always)]
fn syrk_body<const FMA: bool>(block: &[f64], f: usize, xtx: &mut [f64]) {
    let f4 = f - f % 4;
    for i0 in (0..f4).step_by(4) {
        for j0 in (i0..f4).step_by(4) {
            tile::<4, true, FMA>(block, f, block, f, (i0, j0), xtx, f);
        }
    }
    // Columns beyond the last whole tile, for every row i ≤ j.
    for j in f4..f {
        for i in 0..=j {
            let mut acc = xtx[i * f + j];
            for x in block.chunks_exact(f) {
                acc += x[i] * x[j];
            }
            xtx[i * f + j] = acc;
        }
    }
}

/// Adds Σ_r x_r·y_rᵀ (f × m, row-major) over the rows of `xb` (B × f) and `yb` (B × m):
/// 4 × 4 tiles for each group of four outputs (as XᵀX's, never fused), then the outputs
/// beyond the last group of four one at a time, eight features as four f64×2 running
/// sums; each entry is a running sum in row order.
fn gemm_tn(xb: &[f64], yb: &[f64], f: usize, m: usize, xty: &mut [f64]) {
    let (f4, m4) = (f - f % 4, m - m % 4);
    for o in (0..m4).step_by(4) {
        for i0 in (0..f4).step_by(4) {
            tile::<4, false, false>(xb, f, yb, m, (i0, o), xty, m);
        }
        for i in f4..f {
            tile::<1, false, false>(xb, f, yb, m, (i, o), xty, m);
        }
    }
    const R: usize = 8;
    let f8 = f - f % R;
    let rows = || xb.chunks_exact(f).zip(yb.chunks_exact(m));
    for o in m4..m {
        for i0 in (0..f8).step_by(R) {
            let mut col = [0.0; R];
            for (a, c) in col.iter_mut().enumerate() {
                *c = xty[(i0 + a) * m + o];
            }
            let mut acc = [d2_splat(0.0); R / 2];
            for (h, v) in acc.iter_mut().enumerate() {
                *v = d2_at(&col, 2 * h);
            }
            for (x, y) in rows() {
                let yv = d2_splat(y[o]);
                for (h, v) in acc.iter_mut().enumerate() {
                    *v = d2_mul_add(*v, d2_at(x, i0 + 2 * h), yv);
                }
            }
            for (h, v) in acc.iter().enumerate() {
                d2_put(*v, &mut col, 2 * h);
            }
            for (a, c) in col.iter().enumerate() {
                xty[(i0 + a) * m + o] = *c;
            }
        }
        // Features beyond the last group of eight.
        for i in f8..f {
            let mut acc = xty[i * m + o];
            for (x, y) in rows() {
                acc += x[i] * y[o];
            }
            xty[i * m + o] = acc;
        }
    }
}

/// Σ xxᵀ, Σ x and the count of F-dimensional feature rows.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Gram {
    /// Upper triangle of XᵀX, row-major F × F (the lower part is not kept).
    xtx: Vec<f64>,
    sx: Vec<f64>,
    count: usize,
}

impl Gram {
    /// An empty accumulator for F features.
    pub fn new(features: usize) -> Self {
        Self {
            xtx: vec![0.0; features * features],
            sx: vec![0.0; features],
            count: 0,
        }
    }
    /// Number of features F.
    pub fn features(&self) -> usize {
        self.sx.len()
    }
    /// Rows accumulated so far.
    pub(crate) fn count(&self) -> usize {
        self.count
    }
    /// The upper triangle of XᵀX, row-major F × F (entries below the diagonal are not kept).
    pub(crate) fn xtx(&self) -> &[f64] {
        &self.xtx
    }
    /// Σx.
    pub(crate) fn sx(&self) -> &[f64] {
        &self.sx
    }
    /// Adds T rows (T × F row-major).
    pub(crate) fn add(&mut self, rows: &[f64]) {
        let f = self.features();
        if f == 0 {
            return;
        }
        for block in rows.chunks(BLOCK * f) {
            self.add_block(block, &mut Vec::new());
        }
    }

    /// The sums of the first `k` features alone (k ≤ F): the top-left block.
    pub(crate) fn leading(&self, k: usize) -> Gram {
        let f = self.features();
        let k = k.min(f);
        Gram {
            xtx: (0..k)
                .flat_map(|i| self.xtx[i * f..i * f + k].iter().copied())
                .collect(),
            sx: self.sx[..k].to_vec(),
            count: self.count,
        }
    }

    /// Adds the sums of `other` (same F) entry by entry.
    pub(crate) fn merge(&mut self, other: &Gram) {
        add_into(&mut self.xtx, &other.xtx);
        add_into(&mut self.sx, &other.sx);
        self.count += other.count;
    }

    /// Adds one block of whole rows, f32 or f64, and returns them as f64 (in `buf` when
    /// widened) for the cross sums. Σx first: a sequential pass that brings the block
    /// into cache for the tiles, and widens f32 rows on the way.
    fn add_block<'a, X: Feature>(&mut self, block: &'a [X], buf: &'a mut Vec<f64>) -> &'a [f64] {
        let f = self.features();
        let b = block.len() / f;
        let wide = X::widen_and_sum(&block[..b * f], &mut self.sx, buf);
        syrk::<X>(wide, f, &mut self.xtx);
        self.count += b;
        wide
    }
}

/// Σ xyᵀ and Σ y for F features and M outputs.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Cross {
    /// XᵀY, row-major F × M.
    xty: Vec<f64>,
    features: usize,
    sy: Vec<f64>,
    count: usize,
}

impl Cross {
    /// An empty accumulator.
    pub fn new(features: usize, outputs: usize) -> Self {
        Self {
            xty: vec![0.0; features * outputs],
            features,
            sy: vec![0.0; outputs],
            count: 0,
        }
    }
    /// Adds T rows of features (T × F) and targets (T × M).
    pub fn add(&mut self, rows: &[f64], targets: &[f64]) {
        let f = self.features;
        let m = self.sy.len();
        if f == 0 || m == 0 {
            return;
        }
        for (xb, yb) in rows.chunks(BLOCK * f).zip(targets.chunks(BLOCK * m)) {
            let b = (xb.len() / f).min(yb.len() / m);
            gemm_tn(&xb[..b * f], &yb[..b * m], f, m, &mut self.xty);
            add_rows(&yb[..b * m], &mut self.sy);
            self.count += b;
        }
    }

    /// XᵀY, row-major F × M.
    pub(crate) fn xty(&self) -> &[f64] {
        &self.xty
    }
    /// Σy.
    pub(crate) fn sy(&self) -> &[f64] {
        &self.sy
    }

    /// The sums of the first `k` features alone (k ≤ F), every output.
    pub(crate) fn leading(&self, k: usize) -> Cross {
        let (f, m) = (self.features, self.sy.len());
        let k = k.min(f);
        Cross {
            xty: self.xty[..k * m].to_vec(),
            features: k,
            sy: self.sy.clone(),
            count: self.count,
        }
    }

    /// Adds the sums of `other` (same F and M) entry by entry.
    pub(crate) fn merge(&mut self, other: &Cross) {
        add_into(&mut self.xty, &other.xty);
        add_into(&mut self.sy, &other.sy);
        self.count += other.count;
    }
}

/// a += b, entry by entry.
fn add_into(a: &mut [f64], b: &[f64]) {
    a.iter_mut().zip(b).for_each(|(x, y)| *x += y);
}

/// Solves the ridge system for accumulated sums.
pub(crate) fn solve(gram: &Gram, cross: &Cross, beta: f64, bias: bool) -> Result<LinearMap> {
    let f = gram.features();
    let m = cross.sy.len();
    if cross.features != f || gram.count != cross.count {
        return Err(Error::Shape(format!(
            "Gram of {} rows × {f} features and cross sums of {} rows × {} features",
            gram.count, cross.count, cross.features
        )));
    }
    if gram.count == 0 {
        return Err(Error::NotEnoughData(
            "ridge readout has no training rows".into(),
        ));
    }
    let n = gram.count as f64;
    // The full symmetric matrix from its upper triangle.
    let mut a = DMatrix::from_fn(f, f, |i, j| {
        let (r, c) = if i <= j { (i, j) } else { (j, i) };
        gram.xtx[r * f + c]
    });
    let mut b = DMatrix::from_row_slice(f, m, &cross.xty);
    if bias {
        for i in 0..f {
            for j in 0..f {
                a[(i, j)] -= gram.sx[i] * gram.sx[j] / n;
            }
            for o in 0..m {
                b[(i, o)] -= gram.sx[i] * cross.sy[o] / n;
            }
        }
    }
    for i in 0..f {
        a[(i, i)] += beta;
    }
    let w = match a.clone().cholesky() {
        Some(ch) => ch.solve(&b),
        None => {
            // Near-singular (β ≈ 0 and collinear features): minimum-norm least squares.
            let eps = 1e-12 * a.diagonal().amax().max(f64::MIN_POSITIVE);
            a.svd(true, true)
                .solve(&b, eps)
                .map_err(|e| Error::Numerical(format!("ridge solve failed: {e}")))?
        }
    };
    if w.iter().any(|v| !v.is_finite()) {
        return Err(Error::Numerical(
            "ridge solve produced non-finite weights".into(),
        ));
    }
    let mut weights = vec![0.0; m * f];
    let mut out_bias = vec![0.0; m];
    for o in 0..m {
        let mut s = 0.0;
        for i in 0..f {
            weights[o * f + i] = w[(i, o)];
            s += w[(i, o)] * gram.sx[i];
        }
        if bias {
            out_bias[o] = (cross.sy[o] - s) / n;
        }
    }
    Ok(LinearMap {
        features: f,
        outputs: m,
        weights,
        bias: out_bias,
    })
}

/// The sums of one stretch of training rows, counted from zero: XᵀX and Σx, XᵀY and Σy,
/// and where the stretch starts (for error messages).
///
/// A caller that splits its rows between workers (the two-worker bench,
/// [`crate::esn::bench`]) has each compute [`Ridge::sums`] of its stretch, passes
/// them over as [`RidgeSums::to_vec`], and adds them with [`Ridge::add_sums`] in row order:
/// the same bits wherever each stretch was summed.
#[derive(Debug, Clone, PartialEq)]
pub struct RidgeSums {
    gram: Gram,
    cross: Cross,
    first_row: usize,
}

/// Values before the sums in [`RidgeSums::to_vec`]: F, M, the count and the first row.
const SUMS_HEADER: usize = 4;

impl RidgeSums {
    /// No rows yet: F features, M outputs.
    pub(crate) fn empty(features: usize, outputs: usize) -> Self {
        Self {
            gram: Gram::new(features),
            cross: Cross::new(features, outputs),
            first_row: 0,
        }
    }

    /// Adds the sums of `other` (same F and M) entry by entry.
    pub(crate) fn merge(&mut self, other: &RidgeSums) {
        self.gram.merge(&other.gram);
        self.cross.merge(&other.cross);
    }

    pub(crate) fn gram(&self) -> &Gram {
        &self.gram
    }

    pub(crate) fn cross(&self) -> &Cross {
        &self.cross
    }

    /// Number of rows summed.
    pub fn count(&self) -> usize {
        self.gram.count
    }

    /// Index of the first row summed, in the caller's numbering.
    pub fn first_row(&self) -> usize {
        self.first_row
    }

    /// Flat form for passing between workers: `[F, M, count, first_row, Σx (F),
    /// XᵀX (F × F), Σy (M), XᵀY (F × M)]`. Sizes and counts are exact in f64 (< 2⁵³).
    pub fn to_vec(&self) -> Vec<f64> {
        let (f, m) = (self.gram.features(), self.cross.sy.len());
        let mut v = Vec::with_capacity(SUMS_HEADER + f + f * f + m + f * m);
        v.extend([f, m, self.gram.count, self.first_row].map(|n| n as f64));
        v.extend_from_slice(&self.gram.sx);
        v.extend_from_slice(&self.gram.xtx);
        v.extend_from_slice(&self.cross.sy);
        v.extend_from_slice(&self.cross.xty);
        v
    }

    /// Reads [`RidgeSums::to_vec`]'s form back; a wrong length or header, or a value
    /// that is not finite, is an error.
    pub fn from_slice(v: &[f64]) -> Result<Self> {
        let bad = |what: &str| Error::Shape(format!("ridge sums: {what}"));
        let int = |x: f64| -> Result<usize> {
            let whole = x.is_finite() && x >= 0.0 && x.fract() == 0.0 && x < 2f64.powi(53);
            whole
                .then(|| usize::try_from(x as u64).ok())
                .flatten()
                .ok_or_else(|| bad(&format!("header value {x} is not a count")))
        };
        let head = v
            .get(..SUMS_HEADER)
            .ok_or_else(|| bad(&format!("{} values, too short for the header", v.len())))?;
        let (f, m, count, first_row) = (int(head[0])?, int(head[1])?, int(head[2])?, int(head[3])?);
        let want = f
            .checked_add(m)
            .and_then(|n| n.checked_add(1))
            .and_then(|n| n.checked_mul(f))
            .and_then(|n| n.checked_add(SUMS_HEADER + m))
            .ok_or_else(|| bad("sizes overflow"))?;
        if v.len() != want {
            return Err(bad(&format!(
                "{} values for F = {f}, M = {m} (expected {want})",
                v.len()
            )));
        }
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(Error::Numerical(format!(
                "ridge sums: value {i} is not finite"
            )));
        }
        let mut rest = &v[SUMS_HEADER..];
        let mut take = |n: usize| {
            let (a, b) = rest.split_at(n);
            rest = b;
            a.to_vec()
        };
        let sx = take(f);
        let xtx = take(f * f);
        let sy = take(m);
        let xty = take(f * m);
        Ok(Self {
            gram: Gram { xtx, sx, count },
            cross: Cross {
                xty,
                features: f,
                sy,
                count,
            },
            first_row,
        })
    }
}

/// A streaming ridge trainer: XᵀX and Σx, XᵀY and Σy, accumulated row by row.
#[derive(Debug, Clone)]
pub struct Ridge {
    beta: f64,
    bias: bool,
    gram: Gram,
    cross: Cross,
}

impl Ridge {
    /// A trainer for F features and M outputs with β = `beta`, checked by the caller
    /// ([`crate::esn::Rule::check`]).
    pub(crate) fn new(beta: f64, bias: bool, features: usize, outputs: usize) -> Self {
        Self {
            beta,
            bias,
            gram: Gram::new(features),
            cross: Cross::new(features, outputs),
        }
    }

    /// Adds rows to the totals. A non-finite value is an error naming its row and column,
    /// and leaves the totals as they were: the rows are summed from zero first, then the
    /// totals are added to them (addition commutes, so the bits are those of totals + sums).
    pub fn partial_fit<X: Feature>(&mut self, features: &[X], targets: &[f64]) -> Result<()> {
        let mut s = self.sums(features, targets, 0)?;
        s.gram.merge(&self.gram);
        s.cross.merge(&self.cross);
        if !(all_finite(&s.gram.sx) && all_finite(&s.cross.sy)) {
            return Err(overflow(0, s.count()));
        }
        (self.gram, self.cross) = (s.gram, s.cross);
        Ok(())
    }

    /// The sums of some rows, from zero, for [`Ridge::add_sums`] (this trainer's or one of
    /// the same shape in another worker). `first_row` is where the rows start in the
    /// caller's numbering: errors name rows from it. A non-finite value is an error naming
    /// its row and column.
    ///
    /// f32 rows (reservoir states) are widened to f64 a block at a time, into a buffer that
    /// stays in cache for the block's passes: the rows are read from memory once, at half
    /// the bytes of f64 rows.
    pub fn sums<X: Feature>(
        &self,
        features: &[X],
        targets: &[f64],
        first_row: usize,
    ) -> Result<RidgeSums> {
        let (f, m) = (self.gram.features(), self.cross.sy.len());
        check_shape(features, targets, f, m)?;
        let mut s = RidgeSums {
            gram: Gram::new(f),
            cross: Cross::new(f, m),
            first_row,
        };
        // No separate scan of the rows for NaN and infinities (in Wasm it cost a fifth of
        // the fit, being the first pass to bring the rows from memory): a non-finite value
        // makes its column of Σx or Σy non-finite, so after each block those O(F + M) sums
        // are checked, and only a bad block is scanned, to name the row and column.
        let mut buf = Vec::new();
        for (b, (xb, yb)) in features
            .chunks(BLOCK * f)
            .zip(targets.chunks(BLOCK * m))
            .enumerate()
        {
            let wide = s.gram.add_block(xb, &mut buf);
            s.cross.add(wide, yb);
            if !(all_finite(&s.gram.sx) && all_finite(&s.cross.sy)) {
                let first = first_row + b * BLOCK;
                return Err(check_finite(xb, yb, f, m, first)
                    .err()
                    .unwrap_or_else(|| overflow(first, first + xb.len() / f)));
            }
        }
        Ok(s)
    }

    /// Adds sums from [`Ridge::sums`] to the totals, in the order given, all or none: sums
    /// of another shape, or totals that overflow, are an error and change nothing.
    pub fn add_sums(&mut self, parts: &[&RidgeSums]) -> Result<()> {
        let (f, m) = (self.gram.features(), self.cross.sy.len());
        let (mut gram, mut cross) = (self.gram.clone(), self.cross.clone());
        for p in parts {
            let (pf, pm) = (p.gram.features(), p.cross.sy.len());
            if (pf, pm) != (f, m) {
                return Err(Error::Shape(format!(
                    "ridge sums of {pf} features and {pm} outputs for a readout of {f} and {m}"
                )));
            }
            gram.merge(&p.gram);
            cross.merge(&p.cross);
        }
        if !(all_finite(&gram.sx) && all_finite(&cross.sy)) {
            let from = parts.iter().map(|p| p.first_row).min().unwrap_or(0);
            let to = parts
                .iter()
                .map(|p| p.first_row + p.count())
                .max()
                .unwrap_or(0);
            return Err(overflow(from, to));
        }
        (self.gram, self.cross) = (gram, cross);
        Ok(())
    }

    /// Solves for the weights.
    pub fn finish(&self) -> Result<LinearMap> {
        solve(&self.gram, &self.cross, self.beta, self.bias)
    }
}

/// The error of finite rows whose sums are not.
fn overflow(from: usize, to: usize) -> Error {
    Error::Numerical(format!(
        "training rows {from}..{to}: the sums overflow (values too large)"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::esn::params::DEFAULT_BETA;

    #[test]
    fn collinear_features_fall_back_gracefully() {
        // Feature 1 = 2 × feature 0: XᵀX is singular with β = 0.
        let x: Vec<f64> = (0..200)
            .flat_map(|i| {
                let v = (i as f64 * 0.1).sin();
                [v, 2.0 * v]
            })
            .collect();
        let y: Vec<f64> = (0..200)
            .map(|i| 3.0 * (i as f64 * 0.1).sin() + 1.0)
            .collect();
        let mut r = Ridge::new(0.0, true, 2, 1);
        r.partial_fit(&x, &y).unwrap();
        let map = r.finish().unwrap();
        let pred = map.predict(&x).unwrap();
        for (a, b) in pred.iter().zip(&y) {
            assert!((a - b).abs() < 1e-8);
        }
    }

    #[test]
    fn tiled_sums_equal_the_naive_loop_bit_for_bit() {
        // Whole 4 × 4 tiles and tails of both XᵀX and XᵀY (f % 4 ≠ 0; groups of four
        // outputs plus single ones), over several blocks.
        for (f, m, t) in [
            (11, 3, 150),
            (11, 6, 2 * BLOCK + 5),
            (8, 4, 3 * BLOCK),
            (13, 9, 40),
        ] {
            let x: Vec<f64> = (0..t * f)
                .map(|i| ((i * 31 % 97) as f64 / 13.0).sin())
                .collect();
            let y: Vec<f64> = (0..t * m)
                .map(|i| ((i * 17 % 89) as f64 / 7.0).cos())
                .collect();
            let mut gram = Gram::new(f);
            gram.add(&x);
            let mut cross = Cross::new(f, m);
            cross.add(&x, &y);
            assert_eq!((gram.count, cross.count), (t, t));
            for i in 0..f {
                let sx = (0..t).fold(0.0, |s, r| s + x[r * f + i]);
                assert_eq!(gram.sx[i].to_bits(), sx.to_bits(), "f {f}: sx[{i}]");
                for j in i..f {
                    let s = (0..t).fold(0.0, |s, r| s + x[r * f + i] * x[r * f + j]);
                    assert_eq!(
                        gram.xtx[i * f + j].to_bits(),
                        s.to_bits(),
                        "f {f}: xtx[{i}][{j}]"
                    );
                }
                for o in 0..m {
                    let s = (0..t).fold(0.0, |s, r| s + x[r * f + i] * y[r * m + o]);
                    assert_eq!(
                        cross.xty[i * m + o].to_bits(),
                        s.to_bits(),
                        "m {m}: xty[{i}][{o}]"
                    );
                }
            }
        }
    }

    #[test]
    fn a_bad_value_in_a_late_block_names_its_row_and_keeps_the_sums() {
        let (f, t) = (3, 5 * BLOCK);
        let x: Vec<f64> = (0..t * f).map(|i| (i as f64 * 0.01).sin()).collect();
        let y: Vec<f64> = (0..t).map(|i| (i as f64 * 0.02).cos()).collect();
        let mut r = Ridge::new(DEFAULT_BETA, true, f, 1);
        r.partial_fit(&x[..BLOCK * f], &y[..BLOCK]).unwrap();
        let before = (r.gram.xtx.clone(), r.cross.xty.clone(), r.gram.count);
        let bad_row = 3 * BLOCK + 7;
        let mut xb = x.clone();
        xb[bad_row * f + 2] = f64::NAN;
        let e = r.partial_fit(&xb, &y).unwrap_err().to_string();
        assert!(e.contains(&format!("row {bad_row}, feature 2")), "{e}");
        let mut yb = y.clone();
        yb[4 * BLOCK + 1] = f64::INFINITY;
        let e = r.partial_fit(&x, &yb).unwrap_err().to_string();
        assert!(
            e.contains(&format!("row {}, target 0", 4 * BLOCK + 1)),
            "{e}"
        );
        assert_eq!(
            (r.gram.xtx.clone(), r.cross.xty.clone(), r.gram.count),
            before
        );
        assert_eq!(r.cross.count, BLOCK);
    }

    #[test]
    fn sums_that_overflow_are_an_error_and_keep_the_sums() {
        let (f, t) = (2, 10);
        let mut x: Vec<f64> = (0..t * f).map(|i| i as f64).collect();
        let y: Vec<f64> = (0..t).map(|i| i as f64).collect();
        let mut r = Ridge::new(DEFAULT_BETA, true, f, 1);
        r.partial_fit(&x, &y).unwrap();
        let before = (r.gram.xtx.clone(), r.gram.sx.clone(), r.cross.xty.clone());
        // Finite values whose column sum is not.
        x[2 * f + 1] = f64::MAX;
        x[5 * f + 1] = f64::MAX;
        let e = r.partial_fit(&x, &y).unwrap_err().to_string();
        assert!(e.contains("training rows 0..10: the sums overflow"), "{e}");
        assert_eq!(
            (r.gram.xtx.clone(), r.gram.sx.clone(), r.cross.xty.clone()),
            before
        );
        assert_eq!(r.gram.count, t);
    }

    #[test]
    fn one_gram_serves_two_readouts() {
        let x: Vec<f64> = (0..300)
            .flat_map(|i| [(i as f64).sin(), (i as f64 * 0.3).cos()])
            .collect();
        let mut gram = Gram::new(2);
        gram.add(&x);
        let y1: Vec<f64> = x.chunks(2).map(|r| r[0] - r[1]).collect();
        let y2: Vec<f64> = x.chunks(2).map(|r| 0.5 * r[1] + 2.0).collect();
        let mut c1 = Cross::new(2, 1);
        c1.add(&x, &y1);
        let mut c2 = Cross::new(2, 1);
        c2.add(&x, &y2);
        let m1 = solve(&gram, &c1, 1e-12, true).unwrap();
        let m2 = solve(&gram, &c2, 1e-12, true).unwrap();
        assert!((m1.weights[0] - 1.0).abs() < 1e-8 && (m1.weights[1] + 1.0).abs() < 1e-8);
        assert!((m2.weights[1] - 0.5).abs() < 1e-8 && (m2.bias[0] - 2.0).abs() < 1e-8);
    }

    #[test]
    fn sums_split_between_workers_agree_with_one_fit() {
        // What a caller that splits rows does: each stretch from zero ([`Ridge::sums`], one
        // of them through the flat form a worker posts), then both added in row order.
        let (f, m) = (10, 3);
        for t in [1, 2, 7, 2 * BLOCK + 3] {
            let x: Vec<f32> = (0..t * f)
                .map(|i| ((i * 37 % 101) as f32 / 9.0).sin())
                .collect();
            let y: Vec<f64> = (0..t * m)
                .map(|i| ((i * 13 % 83) as f64 / 5.0).cos())
                .collect();
            let mut one = Ridge::new(DEFAULT_BETA, true, f, m);
            one.partial_fit(&x, &y).unwrap();
            // One stretch from zero, added to empty totals: partial_fit's bits exactly.
            let mut whole = Ridge::new(DEFAULT_BETA, true, f, m);
            let s = whole.sums(&x, &y, 0).unwrap();
            whole.add_sums(&[&s]).unwrap();
            assert_eq!(
                (&one.gram, &one.cross),
                (&whole.gram, &whole.cross),
                "t {t}"
            );
            // Two stretches: the flat form round-trips exactly, and the split sums differ
            // from one running sum by rounding only (compared on the fitted values: at the
            // default β the weights themselves amplify rounding).
            let mut two = Ridge::new(DEFAULT_BETA, true, f, m);
            let h = t.div_ceil(2);
            let a = two.sums(&x[..h * f], &y[..h * m], 0).unwrap();
            let posted = two.sums(&x[h * f..], &y[h * m..], h).unwrap().to_vec();
            let b = RidgeSums::from_slice(&posted).unwrap();
            assert_eq!(b.to_vec(), posted);
            two.add_sums(&[&a, &b]).unwrap();
            assert_eq!(two.gram.count, t);
            if t <= f {
                continue; // fewer rows than features: the fit is not determined
            }
            let (p1, p2) = (
                one.finish().unwrap().predict(&x).unwrap(),
                two.finish().unwrap().predict(&x).unwrap(),
            );
            for (u, v) in p1.iter().zip(&p2) {
                assert!((u - v).abs() <= 1e-9, "t {t}: {u} vs {v}");
            }
        }
    }

    #[test]
    fn a_failed_fit_leaves_the_totals_as_they_were() {
        let (f, m) = (3, 1);
        let x: Vec<f64> = (0..50 * f).map(|i| (i as f64 * 0.3).sin()).collect();
        let y: Vec<f64> = (0..50).map(|i| (i as f64 * 0.2).cos()).collect();
        let mut r = Ridge::new(DEFAULT_BETA, true, f, m);
        r.partial_fit(&x, &y).unwrap();
        let before = (r.gram.clone(), r.cross.clone());
        let mut bad = x.clone();
        bad[40 * f + 2] = f64::NAN;
        let e = r.partial_fit(&bad, &y).unwrap_err().to_string();
        assert!(e.contains("row 40, feature 2"), "{e}");
        // Finite rows whose Σx overflows.
        let huge = vec![f64::MAX / 10.0; 50 * f];
        let e = r.partial_fit(&huge, &y).unwrap_err().to_string();
        assert!(e.contains("the sums overflow"), "{e}");
        assert_eq!((r.gram.clone(), r.cross.clone()), before);
    }

    #[test]
    fn bad_sums_are_errors_that_change_nothing() {
        let (f, m) = (3, 2);
        let x: Vec<f64> = (0..40 * f).map(|i| (i as f64 * 0.1).sin()).collect();
        let y: Vec<f64> = (0..40 * m).map(|i| (i as f64 * 0.2).cos()).collect();
        let mut r = Ridge::new(DEFAULT_BETA, true, f, m);
        r.partial_fit(&x, &y).unwrap();
        let before = (r.gram.clone(), r.cross.clone());
        let good = r.sums(&x, &y, 0).unwrap().to_vec();
        for (cut, want) in [
            (&good[..2], "too short for the header"),
            (&good[..good.len() - 1], "expected"),
        ] {
            let e = RidgeSums::from_slice(cut).unwrap_err().to_string();
            assert!(e.contains(want), "{e}");
        }
        for (at, v) in [(0, f64::NAN), (1, -1.0), (2, 0.5), (3, 1e300)] {
            let mut bad = good.clone();
            bad[at] = v;
            let e = RidgeSums::from_slice(&bad).unwrap_err().to_string();
            assert!(
                e.contains(&format!("header value {v} is not a count")),
                "{e}"
            );
        }
        let mut bad = good.clone();
        bad[9] = f64::INFINITY;
        let e = RidgeSums::from_slice(&bad).unwrap_err().to_string();
        assert!(e.contains("value 9 is not finite"), "{e}");
        let other = Ridge::new(DEFAULT_BETA, true, f, 1);
        let y1: Vec<f64> = y.iter().step_by(2).copied().collect();
        let s = other.sums(&x, &y1, 0).unwrap();
        let ok = r.sums(&x, &y, 0).unwrap();
        let e = r.add_sums(&[&ok, &s]).unwrap_err().to_string();
        assert!(e.contains("ridge sums of 3 features and 1 outputs"), "{e}");
        assert_eq!((r.gram.clone(), r.cross.clone()), before);
    }
}

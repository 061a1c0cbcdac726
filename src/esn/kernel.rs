//! The reservoir's inner loop in f32: one mat-vec of the padded rows [W | W_in] with the
//! padded vector z = [x; u], then the leaky tanh.
//!
//! Why f32: the mat-vec is ~95 % of a harvest, and f32×4 lanes do twice the work of
//! f64×2 per SIMD instruction (SSE2 natively, SIMD128 in Wasm). Reservoir states are
//! bounded in [−1, 1] and carry a 10⁻³ bias noise by design; f32's 6·10⁻⁸ rounding is far
//! below it (the tests bound the f32 trajectory against an f64 eq. (1) to 10⁻⁵). Readouts
//! still accumulate and solve in f64.
//!
//! Why bit-identical natively and in Wasm: every sum is written out lane by lane in a
//! fixed order (eight lanes, then a fixed pairwise reduction), no fused multiply-add, and
//! [`tanh`] is a rational function of +, ×, ÷ only, so both targets round the same
//! operations the same way whatever the vectoriser makes of the loops.

/// Lanes of the accumulators; rows and z are padded to a multiple of it with zeros.
pub const LANES: usize = 8;

/// `n` rounded up to a multiple of [`LANES`].
pub fn padded(n: usize) -> usize {
    n.div_ceil(LANES) * LANES
}

/// Dot product with four independent accumulators: the same order of operations on every
/// target, so native and Wasm give the same bits, and enough parallelism to vectorise.
#[inline]
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut s = [0.0f64; 4];
    let chunks = n / 4;
    for k in 0..chunks {
        let i = 4 * k;
        s[0] += a[i] * b[i];
        s[1] += a[i + 1] * b[i + 1];
        s[2] += a[i + 2] * b[i + 2];
        s[3] += a[i + 3] * b[i + 3];
    }
    let mut tail = 0.0;
    for i in 4 * chunks..n {
        tail += a[i] * b[i];
    }
    (s[0] + s[1]) + (s[2] + s[3]) + tail
}

/// tanh in f32 as the rational approximation of Eigen's `generic_fast_tanh_float`
/// (odd degree-13 over even degree-6 polynomial, input clamped to ±7.9053), within a few
/// ulp of the true tanh and never beyond ±1; +, ×, ÷ only, so it vectorises and gives the
/// same bits on every target.
#[inline(always)]
pub fn tanh(x: f32) -> f32 {
    const CLAMP: f32 = 7.905_311;
    const A1: f32 = 4.893_524_6e-3;
    const A3: f32 = 6.372_619_3e-4;
    const A5: f32 = 1.485_722_4e-5;
    const A7: f32 = 5.122_297e-8;
    const A9: f32 = -8.604_672e-11;
    const A11: f32 = 2.000_188e-13;
    const A13: f32 = -2.760_768_5e-16;
    const B0: f32 = 4.893_525e-3;
    const B2: f32 = 2.268_434_7e-3;
    const B4: f32 = 1.185_347_1e-4;
    const B6: f32 = 1.198_258_4e-6;
    // NaN stays NaN.
    let x = x.clamp(-CLAMP, CLAMP);
    let x2 = x * x;
    let mut p = x2 * A13 + A11;
    p = x2 * p + A9;
    p = x2 * p + A7;
    p = x2 * p + A5;
    p = x2 * p + A3;
    p = x2 * p + A1;
    p *= x;
    let mut q = x2 * B6 + B4;
    q = x2 * q + B2;
    q = x2 * q + B0;
    p / q
}

use super::simd::{F4, f4_add, f4_array, f4_load, f4_mul_add, f4_transpose, f4_zero};

/// Lanes `4h..4h + 4` of an eight-lane chunk.
#[inline(always)]
fn load(c: &[f32; LANES], h: usize) -> F4 {
    let (q, _) = c[4 * h..].as_chunks::<4>();
    f4_load(&q[0])
}

/// The sums of four rows' eight lanes (lo, hi), each in the order of [`reduce`]: the
/// lanes added pairwise, then a 4 × 4 transpose so that the last two levels of the sum
/// are vector adds (a scalar reduction of each row spends most of its time in shuffles).
#[inline(always)]
fn reduce4(lo: [F4; 4], hi: [F4; 4]) -> [f32; 4] {
    let s: [F4; 4] = core::array::from_fn(|r| f4_add(lo[r], hi[r]));
    let [c0, c1, c2, c3] = f4_transpose(s);
    f4_array(f4_add(f4_add(c0, c1), f4_add(c2, c3)))
}

/// Sum of the eight lanes of (lo, hi) in a fixed pairwise order.
#[inline(always)]
fn reduce(lo: F4, hi: F4) -> f32 {
    let (l, h) = (f4_array(lo), f4_array(hi));
    let s = [l[0] + h[0], l[1] + h[1], l[2] + h[2], l[3] + h[3]];
    (s[0] + s[1]) + (s[2] + s[3])
}

/// `y[i] = Σⱼ w[i·stride + j]·z[j]` for every row i < y.len(); `stride` = z.len() is a
/// multiple of [`LANES`]. Four rows at a time share the loads of z.
#[inline]
pub fn matvec(w: &[f32], z: &[f32], y: &mut [f32]) {
    let stride = z.len();
    let (zc, _) = z.as_chunks::<LANES>();
    let mut blocks = y.chunks_exact_mut(4);
    let mut rows = w.chunks_exact(4 * stride);
    for (yb, wb) in (&mut blocks).zip(&mut rows) {
        let (r0, rest) = wb.split_at(stride);
        let (r1, rest) = rest.split_at(stride);
        let (r2, r3) = rest.split_at(stride);
        let (c0, _) = r0.as_chunks::<LANES>();
        let (c1, _) = r1.as_chunks::<LANES>();
        let (c2, _) = r2.as_chunks::<LANES>();
        let (c3, _) = r3.as_chunks::<LANES>();
        let z4 = f4_zero();
        let (mut a0, mut b0, mut a1, mut b1) = (z4, z4, z4, z4);
        let (mut a2, mut b2, mut a3, mut b3) = (z4, z4, z4, z4);
        for ((((x, w0), w1), w2), w3) in zc.iter().zip(c0).zip(c1).zip(c2).zip(c3) {
            let (xl, xh) = (load(x, 0), load(x, 1));
            a0 = f4_mul_add(a0, load(w0, 0), xl);
            b0 = f4_mul_add(b0, load(w0, 1), xh);
            a1 = f4_mul_add(a1, load(w1, 0), xl);
            b1 = f4_mul_add(b1, load(w1, 1), xh);
            a2 = f4_mul_add(a2, load(w2, 0), xl);
            b2 = f4_mul_add(b2, load(w2, 1), xh);
            a3 = f4_mul_add(a3, load(w3, 0), xl);
            b3 = f4_mul_add(b3, load(w3, 1), xh);
        }
        yb.copy_from_slice(&reduce4([a0, a1, a2, a3], [b0, b1, b2, b3]));
    }
    for (yo, row) in blocks
        .into_remainder()
        .iter_mut()
        .zip(rows.remainder().chunks_exact(stride))
    {
        let (c, _) = row.as_chunks::<LANES>();
        let z4 = f4_zero();
        let (mut a, mut b) = (z4, z4);
        for (w0, x) in c.iter().zip(zc) {
            a = f4_mul_add(a, load(w0, 0), load(x, 0));
            b = f4_mul_add(b, load(w0, 1), load(x, 1));
        }
        *yo = reduce(a, b);
    }
}

/// x ← λ·tanh(a + b) + (1 − λ)·x, element-wise.
#[inline]
pub fn leaky_tanh(pre: &[f32], bias: &[f32], leak_rate: f32, x: &mut [f32]) {
    let keep = 1.0 - leak_rate;
    for ((xi, a), b) in x.iter_mut().zip(pre).zip(bias) {
        *xi = leak_rate * tanh(*a + *b) + keep * *xi;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tanh_is_within_a_few_ulp_and_bounded() {
        let mut worst = 0.0f64;
        let mut x = -12.0f64;
        while x <= 12.0 {
            let got = tanh(x as f32) as f64;
            let want = (x as f32 as f64).tanh();
            worst = worst.max((got - want).abs());
            assert!(got.abs() <= 1.0, "tanh({x}) = {got}");
            x += 1e-3;
        }
        assert!(worst < 3e-7, "max error {worst}");
        assert_eq!(tanh(0.0), 0.0);
        assert_eq!(tanh(-0.5), -tanh(0.5));
        assert!(tanh(f32::NAN).is_nan());
        assert!((tanh(f32::INFINITY) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn reduce4_sums_each_row_in_the_order_of_reduce() {
        // Magnitudes far apart, so that any other order of the additions rounds otherwise.
        let v = |r: usize, h: usize| -> [f32; 4] {
            core::array::from_fn(|c| {
                let k = (r * 8 + h * 4 + c) as i32;
                (if k % 3 == 0 {
                    1.0e7
                } else {
                    1.0 + k as f32 * 1.0e-3
                }) * (-1f32).powi(k)
            })
        };
        let lo: [F4; 4] = core::array::from_fn(|r| f4_load(&v(r, 0)));
        let hi: [F4; 4] = core::array::from_fn(|r| f4_load(&v(r, 1)));
        let got = reduce4(lo, hi);
        for r in 0..4 {
            assert_eq!(got[r].to_bits(), reduce(lo[r], hi[r]).to_bits(), "row {r}");
        }
    }

    #[test]
    fn matvec_matches_row_dots() {
        for rows in [1, 3, 4, 9, 13] {
            let stride = 24;
            let w: Vec<f32> = (0..rows * stride)
                .map(|i| ((i * 37 % 101) as f32 - 50.0) / 50.0)
                .collect();
            let z: Vec<f32> = (0..stride).map(|j| (j as f32 * 0.3).sin()).collect();
            let mut y = vec![0.0; rows];
            matvec(&w, &z, &mut y);
            for (i, yi) in y.iter().enumerate() {
                let want: f64 = (0..stride)
                    .map(|j| w[i * stride + j] as f64 * z[j] as f64)
                    .sum();
                assert!((*yi as f64 - want).abs() < 1e-5, "row {i}: {yi} vs {want}");
            }
        }
    }
}

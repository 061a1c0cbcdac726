//! Minimal 128-bit lanes for the hot loops: f32×4 and f64×2 multiply and add.
//!
//! SSE2 natively on x86-64 (part of its baseline), SIMD128 in Wasm (built with
//! `+simd128`), plain arrays elsewhere. Only lane-wise IEEE multiply and add, never a fused
//! multiply-add, so all three round identically: a kernel written with these gives the
//! same bits on every target. (Left to itself, LLVM's vectoriser turned the same loops
//! written over arrays into shuffles and scalar loads, at half the speed.)

#[cfg(target_arch = "x86_64")]
mod imp {
    use core::arch::x86_64::{
        __m128, __m128d, _mm_add_pd, _mm_add_ps, _mm_loadu_pd, _mm_loadu_ps, _mm_mul_pd,
        _mm_mul_ps, _mm_set1_pd, _mm_storeu_pd, _mm_sub_pd,
    };
    pub type F4 = __m128;
    pub type D2 = __m128d;

    #[inline(always)]
    pub fn f4_load(q: &[f32; 4]) -> F4 {
        // SAFETY: `q` holds four f32s; unaligned loads are allowed; SSE is baseline.
        unsafe { _mm_loadu_ps(q.as_ptr()) }
    }
    #[inline(always)]
    pub fn f4_mul_add(acc: F4, a: F4, x: F4) -> F4 {
        // SAFETY: SSE is part of the x86-64 baseline.
        unsafe { _mm_add_ps(acc, _mm_mul_ps(a, x)) }
    }
    #[inline(always)]
    pub fn f4_array(v: F4) -> [f32; 4] {
        // SAFETY: same size, every bit pattern valid.
        unsafe { core::mem::transmute::<F4, [f32; 4]>(v) }
    }
    #[inline(always)]
    pub fn f4_add(a: F4, b: F4) -> F4 {
        // SAFETY: SSE is part of the x86-64 baseline.
        unsafe { _mm_add_ps(a, b) }
    }
    /// The columns of the 4 × 4 matrix with rows s: [s0[c], s1[c], s2[c], s3[c]] for c < 4.
    #[inline(always)]
    pub fn f4_transpose(s: [F4; 4]) -> [F4; 4] {
        use core::arch::x86_64::{_mm_movehl_ps, _mm_movelh_ps, _mm_unpackhi_ps, _mm_unpacklo_ps};
        // SAFETY: SSE is part of the x86-64 baseline.
        unsafe {
            let (lo01, hi01) = (_mm_unpacklo_ps(s[0], s[1]), _mm_unpackhi_ps(s[0], s[1]));
            let (lo23, hi23) = (_mm_unpacklo_ps(s[2], s[3]), _mm_unpackhi_ps(s[2], s[3]));
            [
                _mm_movelh_ps(lo01, lo23),
                _mm_movehl_ps(lo23, lo01),
                _mm_movelh_ps(hi01, hi23),
                _mm_movehl_ps(hi23, hi01),
            ]
        }
    }
    #[inline(always)]
    pub fn d2_load(q: &[f64; 2]) -> D2 {
        // SAFETY: `q` holds two f64s; unaligned loads are allowed; SSE2 is baseline.
        unsafe { _mm_loadu_pd(q.as_ptr()) }
    }
    #[inline(always)]
    pub fn d2_store(v: D2, q: &mut [f64; 2]) {
        // SAFETY: `q` has room for two f64s; unaligned stores are allowed.
        unsafe { _mm_storeu_pd(q.as_mut_ptr(), v) }
    }
    #[inline(always)]
    pub fn d2_splat(v: f64) -> D2 {
        // SAFETY: SSE2 is part of the x86-64 baseline.
        unsafe { _mm_set1_pd(v) }
    }
    #[inline(always)]
    pub fn d2_mul(a: D2, b: D2) -> D2 {
        // SAFETY: SSE2 is part of the x86-64 baseline.
        unsafe { _mm_mul_pd(a, b) }
    }
    #[inline(always)]
    pub fn d2_add(a: D2, b: D2) -> D2 {
        // SAFETY: SSE2 is part of the x86-64 baseline.
        unsafe { _mm_add_pd(a, b) }
    }
    #[inline(always)]
    pub fn d2_sub(a: D2, b: D2) -> D2 {
        // SAFETY: SSE2 is part of the x86-64 baseline.
        unsafe { _mm_sub_pd(a, b) }
    }
    #[inline(always)]
    pub fn d2_array(v: D2) -> [f64; 2] {
        // SAFETY: same size, every bit pattern valid.
        unsafe { core::mem::transmute::<D2, [f64; 2]>(v) }
    }
    /// [v₀, v₀] and [v₁, v₁].
    #[inline(always)]
    pub fn d2_dup(v: D2) -> (D2, D2) {
        use core::arch::x86_64::{_mm_unpackhi_pd, _mm_unpacklo_pd};
        // SAFETY: SSE2 is part of the x86-64 baseline.
        unsafe { (_mm_unpacklo_pd(v, v), _mm_unpackhi_pd(v, v)) }
    }
}

#[cfg(target_arch = "wasm32")]
mod imp {
    use core::arch::wasm32::{
        f32x4_add, f32x4_extract_lane, f32x4_mul, f64x2_add, f64x2_extract_lane, f64x2_mul,
        f64x2_splat, f64x2_sub, v128, v128_load, v128_store,
    };
    pub type F4 = v128;
    pub type D2 = v128;

    #[inline(always)]
    pub fn f4_load(q: &[f32; 4]) -> F4 {
        // SAFETY: `q` holds 16 bytes; Wasm loads need no alignment.
        unsafe { v128_load(q.as_ptr().cast::<v128>()) }
    }
    #[inline(always)]
    pub fn f4_mul_add(acc: F4, a: F4, x: F4) -> F4 {
        f32x4_add(acc, f32x4_mul(a, x))
    }
    #[inline(always)]
    pub fn f4_add(a: F4, b: F4) -> F4 {
        f32x4_add(a, b)
    }
    /// The columns of the 4 × 4 matrix with rows s: [s0[c], s1[c], s2[c], s3[c]] for c < 4.
    #[inline(always)]
    pub fn f4_transpose(s: [F4; 4]) -> [F4; 4] {
        use core::arch::wasm32::i32x4_shuffle;
        let lo01 = i32x4_shuffle::<0, 4, 1, 5>(s[0], s[1]);
        let hi01 = i32x4_shuffle::<2, 6, 3, 7>(s[0], s[1]);
        let lo23 = i32x4_shuffle::<0, 4, 1, 5>(s[2], s[3]);
        let hi23 = i32x4_shuffle::<2, 6, 3, 7>(s[2], s[3]);
        [
            i32x4_shuffle::<0, 1, 4, 5>(lo01, lo23),
            i32x4_shuffle::<2, 3, 6, 7>(lo01, lo23),
            i32x4_shuffle::<0, 1, 4, 5>(hi01, hi23),
            i32x4_shuffle::<2, 3, 6, 7>(hi01, hi23),
        ]
    }
    #[inline(always)]
    pub fn f4_array(v: F4) -> [f32; 4] {
        [
            f32x4_extract_lane::<0>(v),
            f32x4_extract_lane::<1>(v),
            f32x4_extract_lane::<2>(v),
            f32x4_extract_lane::<3>(v),
        ]
    }
    #[inline(always)]
    pub fn d2_load(q: &[f64; 2]) -> D2 {
        // SAFETY: `q` holds 16 bytes; Wasm loads need no alignment.
        unsafe { v128_load(q.as_ptr().cast::<v128>()) }
    }
    #[inline(always)]
    pub fn d2_store(v: D2, q: &mut [f64; 2]) {
        // SAFETY: `q` has room for 16 bytes; Wasm stores need no alignment.
        unsafe { v128_store(q.as_mut_ptr().cast::<v128>(), v) }
    }
    #[inline(always)]
    pub fn d2_splat(v: f64) -> D2 {
        f64x2_splat(v)
    }
    #[inline(always)]
    pub fn d2_mul(a: D2, b: D2) -> D2 {
        f64x2_mul(a, b)
    }
    #[inline(always)]
    pub fn d2_add(a: D2, b: D2) -> D2 {
        f64x2_add(a, b)
    }
    #[inline(always)]
    pub fn d2_sub(a: D2, b: D2) -> D2 {
        f64x2_sub(a, b)
    }
    #[inline(always)]
    pub fn d2_array(v: D2) -> [f64; 2] {
        [f64x2_extract_lane::<0>(v), f64x2_extract_lane::<1>(v)]
    }
    /// [v₀, v₀] and [v₁, v₁].
    #[inline(always)]
    pub fn d2_dup(v: D2) -> (D2, D2) {
        use core::arch::wasm32::i64x2_shuffle;
        (i64x2_shuffle::<0, 0>(v, v), i64x2_shuffle::<1, 1>(v, v))
    }
}

#[cfg(not(any(target_arch = "x86_64", target_arch = "wasm32")))]
mod imp {
    pub type F4 = [f32; 4];
    pub type D2 = [f64; 2];

    #[inline(always)]
    pub fn f4_load(q: &[f32; 4]) -> F4 {
        *q
    }
    #[inline(always)]
    pub fn f4_mul_add(acc: F4, a: F4, x: F4) -> F4 {
        [
            acc[0] + a[0] * x[0],
            acc[1] + a[1] * x[1],
            acc[2] + a[2] * x[2],
            acc[3] + a[3] * x[3],
        ]
    }
    #[inline(always)]
    pub fn f4_array(v: F4) -> [f32; 4] {
        v
    }
    #[inline(always)]
    pub fn f4_add(a: F4, b: F4) -> F4 {
        [a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3]]
    }
    /// The columns of the 4 × 4 matrix with rows s: [s0[c], s1[c], s2[c], s3[c]] for c < 4.
    #[inline(always)]
    pub fn f4_transpose(s: [F4; 4]) -> [F4; 4] {
        core::array::from_fn(|c| [s[0][c], s[1][c], s[2][c], s[3][c]])
    }
    #[inline(always)]
    pub fn d2_load(q: &[f64; 2]) -> D2 {
        *q
    }
    #[inline(always)]
    pub fn d2_store(v: D2, q: &mut [f64; 2]) {
        *q = v;
    }
    #[inline(always)]
    pub fn d2_splat(v: f64) -> D2 {
        [v, v]
    }
    #[inline(always)]
    pub fn d2_mul(a: D2, b: D2) -> D2 {
        [a[0] * b[0], a[1] * b[1]]
    }
    #[inline(always)]
    pub fn d2_add(a: D2, b: D2) -> D2 {
        [a[0] + b[0], a[1] + b[1]]
    }
    #[inline(always)]
    pub fn d2_sub(a: D2, b: D2) -> D2 {
        [a[0] - b[0], a[1] - b[1]]
    }
    #[inline(always)]
    pub fn d2_array(v: D2) -> [f64; 2] {
        v
    }
    /// [v₀, v₀] and [v₁, v₁].
    #[inline(always)]
    pub fn d2_dup(v: D2) -> (D2, D2) {
        ([v[0], v[0]], [v[1], v[1]])
    }
}

pub use imp::*;

/// f32×4 zeros.
#[inline(always)]
pub fn f4_zero() -> F4 {
    f4_load(&[0.0; 4])
}

/// acc + a·b, lane-wise (a multiply, then an add: never fused).
#[inline(always)]
pub fn d2_mul_add(acc: D2, a: D2, b: D2) -> D2 {
    d2_add(acc, d2_mul(a, b))
}

/// acc − a·b, lane-wise (a multiply, then a subtract: never fused).
#[inline(always)]
pub fn d2_nmul_add(acc: D2, a: D2, b: D2) -> D2 {
    d2_sub(acc, d2_mul(a, b))
}

/// Lanes `at..at + 2` of `v` (unaligned).
#[inline(always)]
pub fn d2_at(v: &[f64], at: usize) -> D2 {
    let (q, _) = v[at..].as_chunks::<2>();
    d2_load(&q[0])
}

/// Stores `x` into `v[at..at + 2]`.
#[inline(always)]
pub fn d2_put(x: D2, v: &mut [f64], at: usize) {
    let (q, _) = v[at..].as_chunks_mut::<2>();
    d2_store(x, &mut q[0]);
}

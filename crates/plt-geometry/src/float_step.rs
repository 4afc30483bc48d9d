//! [`crate::ray::offset_ray_origin`] on SIMD lanes: the offset along the normal and the final
//! one-ulp step away from the surface on all three axes at once.
//!
//! The spawned origin of every ray (six per path sample in the Cornell box) ended with a
//! `next_float_up` or `next_float_down` per axis by the sign of the offset; as three scalar
//! calls with their special cases that was a chain of branches and moves, ~100 instructions of
//! the ~110 the offset took. Here the three lanes are stepped at once with integer arithmetic on
//! their bits and selects, and the offset itself is lane arithmetic: the same operations as the
//! scalar code (its two dot products keep their scalar order), so the same result bit for bit
//! (the tests compare it with the scalar functions on zeros, infinities, NaN, subnormals and
//! random values).

#[cfg(any(test, not(target_arch = "x86_64")))]
use crate::ray::{next_float_down, next_float_up};
use glam::Vec3;

/// Per axis: `next_float_up(p)` where `offset > 0`, `next_float_down(p)` where `offset < 0`,
/// `p` where it is zero (or NaN).
#[cfg(any(test, not(target_arch = "x86_64")))]
#[inline(always)]
pub(crate) fn step_away(p: Vec3, offset: Vec3) -> Vec3 {
    #[cfg(target_arch = "x86_64")]
    {
        step_away_sse2(p, offset)
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        step_away_scalar(p, offset)
    }
}

/// The reference: [`step_away`] one axis at a time.
#[cfg(any(test, not(target_arch = "x86_64")))]
#[inline(always)]
pub(crate) fn step_away_scalar(mut p: Vec3, offset: Vec3) -> Vec3 {
    for i in 0..3 {
        if offset[i] > 0.0 {
            p[i] = next_float_up(p[i]);
        } else if offset[i] < 0.0 {
            p[i] = next_float_down(p[i]);
        }
    }
    p
}

/// `p` moved out of its error box `p_error` along `n`, to the side of `w`, and one ulp further
/// away per axis: [`crate::ray::offset_ray_origin`]'s arithmetic on lanes.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) fn offset_sse2(p: Vec3, p_error: Vec3, n: Vec3, w: Vec3) -> Vec3 {
    use std::arch::x86_64::*;
    // The dot products as the scalar code has them, `(x x' + y y') + z z'`.
    let d = n.abs().dot(p_error);
    let below = crate::ray::offset_is_below(n, w);
    // SAFETY: SSE2 is part of the x86-64 baseline; the intrinsics only touch registers and the
    // local array.
    unsafe {
        let lanes = |v: Vec3| _mm_setr_ps(v.x, v.y, v.z, 0.0);
        let offset = _mm_mul_ps(lanes(n), _mm_set1_ps(d));
        // Negation flips the sign bit, as `-offset` does.
        let sign = _mm_castsi128_ps(_mm_set1_epi32(if below { i32::MIN } else { 0 }));
        let offset = _mm_xor_ps(offset, sign);
        let po = _mm_add_ps(lanes(p), offset);
        let mut out = [0.0f32; 4];
        _mm_storeu_ps(out.as_mut_ptr(), step_lanes(po, offset));
        Vec3::new(out[0], out[1], out[2])
    }
}

#[cfg(all(test, target_arch = "x86_64"))]
#[inline(always)]
fn step_away_sse2(p: Vec3, offset: Vec3) -> Vec3 {
    use std::arch::x86_64::*;
    // SAFETY: as in `offset_sse2`.
    unsafe {
        let lanes = |v: Vec3| _mm_setr_ps(v.x, v.y, v.z, 0.0);
        let mut out = [0.0f32; 4];
        _mm_storeu_ps(out.as_mut_ptr(), step_lanes(lanes(p), lanes(offset)));
        Vec3::new(out[0], out[1], out[2])
    }
}

/// [`step_away`] of the lanes of `v` by the signs of the lanes of `off`.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn step_lanes(
    v: std::arch::x86_64::__m128,
    off: std::arch::x86_64::__m128,
) -> std::arch::x86_64::__m128 {
    use std::arch::x86_64::*;
    // SAFETY: SSE2 is part of the x86-64 baseline; the intrinsics only touch registers.
    unsafe {
        let zero = _mm_setzero_ps();
        let bits = _mm_castps_si128(v);
        let mask = |m: __m128| _mm_castps_si128(m);
        let select = |m: __m128i, a: __m128i, b: __m128i| {
            _mm_or_si128(_mm_and_si128(m, a), _mm_andnot_si128(m, b))
        };
        let one = _mm_set1_epi32(1);
        let is_zero = mask(_mm_cmpeq_ps(v, zero));
        // next_float_up: ±0 → the smallest positive subnormal; +∞ stays; else one ulp up in
        // magnitude for v ≥ 0, down for v < 0 (and for NaN, as `v >= 0.0` is false).
        let ge = mask(_mm_cmpge_ps(v, zero));
        // +1 where `ge` (mask −1), −1 elsewhere: −1 − 2·mask.
        let up_step = _mm_sub_epi32(_mm_set1_epi32(-1), _mm_add_epi32(ge, ge));
        let up = _mm_add_epi32(bits, up_step);
        let up = select(mask(_mm_cmpeq_ps(v, _mm_set1_ps(f32::INFINITY))), bits, up);
        let up = select(is_zero, one, up);
        // next_float_down: ±0 → the smallest negative subnormal; −∞ stays; else one ulp down
        // for v > 0, up in magnitude for v ≤ 0 (and NaN).
        let gt = mask(_mm_cmpgt_ps(v, zero));
        // −1 where `gt` (mask −1), +1 elsewhere: 1 + 2·mask.
        let down_step = _mm_add_epi32(one, _mm_add_epi32(gt, gt));
        let down = _mm_add_epi32(bits, down_step);
        let neg_inf = mask(_mm_cmpeq_ps(v, _mm_set1_ps(f32::NEG_INFINITY)));
        let down = select(neg_inf, bits, down);
        let down = select(is_zero, _mm_set1_epi32(0x8000_0001u32 as i32), down);
        let r = select(mask(_mm_cmpgt_ps(off, zero)), up, bits);
        _mm_castsi128_ps(select(mask(_mm_cmplt_ps(off, zero)), down, r))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bits(v: Vec3) -> [u32; 3] {
        v.to_array().map(f32::to_bits)
    }

    /// The vector step equals the scalar one on every combination of special values and signs
    /// of the offset, and on random values of all magnitudes.
    #[test]
    fn the_vector_step_is_the_scalar_one() {
        let specials = [
            0.0,
            -0.0,
            f32::MIN_POSITIVE,
            -f32::MIN_POSITIVE,
            f32::from_bits(1),
            -f32::from_bits(1),
            1.0,
            -1.0,
            f32::MAX,
            -f32::MAX,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
            -f32::NAN,
            123.456,
            -7e-20,
        ];
        let offsets = [1.0, -1.0, 0.0, -0.0, f32::NAN, 1e-30, -1e-30];
        let mut n = 0;
        for &x in &specials {
            for &ox in &offsets {
                for (&y, &oy) in specials.iter().zip(offsets.iter().cycle().skip(n % 5)) {
                    let (p, o) = (Vec3::new(x, y, -x), Vec3::new(ox, oy, -ox));
                    assert_eq!(
                        bits(step_away(p, o)),
                        bits(step_away_scalar(p, o)),
                        "{p} {o}"
                    );
                    n += 1;
                }
            }
        }
        let mut s = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            f32::from_bits((s >> 32) as u32)
        };
        for _ in 0..200_000 {
            let (p, o) = (
                Vec3::new(next(), next(), next()),
                Vec3::new(next(), next(), next()),
            );
            assert_eq!(
                bits(step_away(p, o)),
                bits(step_away_scalar(p, o)),
                "{p} {o}"
            );
            n += 1;
        }
        assert!(n > 200_000);
    }

    /// The scalar `offset_ray_origin` as it was, the reference of the lane form.
    fn offset_scalar(p: Vec3, p_error: Vec3, n: Vec3, w: Vec3) -> Vec3 {
        let d = n.abs().dot(p_error);
        let mut offset = n * d;
        if w.dot(n) < 0.0 {
            offset = -offset;
        }
        step_away_scalar(p + offset, offset)
    }

    /// The lane form of the whole offset equals the scalar one: random points, error bounds,
    /// normals and directions of all magnitudes, zeros and directions on the tangent plane.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_lane_offset_is_the_scalar_one() {
        let mut s = 0x9e37_79b9_7f4a_7c15u64;
        let mut u = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 40) as f32 / (1u64 << 24) as f32 * 2.0 - 1.0
        };
        for i in 0..200_000 {
            let scale = [1e-3, 1.0, 1e4, 1e30][i % 4];
            let p = Vec3::new(u(), u(), u()) * scale;
            let e = Vec3::new(u(), u(), u()).abs() * scale * 1e-6;
            let mut n = Vec3::new(u(), u(), u()).normalize_or_zero();
            let mut w = Vec3::new(u(), u(), u());
            match i % 7 {
                0 => w = n.cross(Vec3::X),
                1 => n = Vec3::Z,
                2 => w = Vec3::ZERO,
                _ => {}
            }
            assert_eq!(
                bits(offset_sse2(p, e, n, w)),
                bits(offset_scalar(p, e, n, w)),
                "{p} {e} {n} {w}"
            );
        }
    }
}

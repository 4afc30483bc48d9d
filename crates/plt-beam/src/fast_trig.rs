//! (sin x, cos x) for the per-wavelength phases of the wave BSDFs (a birefringent slab's
//! retardance δ = 2π OPD/λ), at about a third of libm's `sin_cos` cost: one Cody–Waite reduction by
//! π/2 and two short polynomials, without libm's call, dispatch and large-argument paths.
//!
//! x = k π/2 + r with k = round(2x/π) and |r| ≤ π/4 (plus rounding): π/2 split as P₁ + P₂, P₁ with
//! 33 significant bits so that k P₁ is exact for |k| < 2²⁰, the residual P₂ = π/2 − P₁ to double
//! precision (error ~6·10⁻²⁷, i.e. < 10⁻²⁰ in r for every |x| ≤ [`FAST_LIMIT`]). sin r and cos r are
//! the minimax polynomials of fdlibm's kernels (degree 13 odd, degree 14 even; error < 2⁻⁵⁸ on
//! |r| ≤ π/4); k mod 4 picks the quadrant. Beyond [`FAST_LIMIT`], or for NaN/∞, it is libm's.
//! Tested within 2 units in the last place of libm's, and 2.3·10⁻¹⁶ absolute, from 0 to the limit.

/// Largest |x| the reduction serves (k < 2²⁰ with margin); libm's `sin_cos` beyond.
pub const FAST_LIMIT: f64 = 1.0e5;

const P1: f64 = 1.5707963267341256; // π/2 to 33 bits
const P2: f64 = 6.077100506506192e-11; // π/2 − P1
const ROUND: f64 = 6_755_399_441_055_744.0; // 1.5·2^52: adding it rounds to an integer

/// sin r − r = r z Σ S_i z^i (z = r²).
const S: [f64; 6] = [
    -0.16666666666666632,
    0.00833333333332249,
    -0.0001984126982985795,
    2.7557313707070068e-06,
    -2.5050760253406863e-08,
    1.58969099521155e-10,
];

/// cos r − (1 − z/2) = z² Σ C_i z^i.
const C: [f64; 6] = [
    0.0416666666666666,
    -0.001388888888887411,
    2.480158728947673e-05,
    -2.7557314351390663e-07,
    2.087572321298175e-09,
    -1.1359647557788195e-11,
];

/// (sin x, cos x): libm's to 2 ulp (module doc).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if !(x.abs() <= FAST_LIMIT) {
        return x.sin_cos();
    }
    let shifted = x * std::f64::consts::FRAC_2_PI + ROUND;
    let k = shifted - ROUND;
    // k's low bits, two's complement for k < 0: the quadrant.
    let quadrant = (shifted.to_bits() as u32) & 3;
    let r = (x - k * P1) - k * P2;
    let z = r * r;
    let ps = S[0] + z * (S[1] + z * (S[2] + z * (S[3] + z * (S[4] + z * S[5]))));
    let pc = C[0] + z * (C[1] + z * (C[2] + z * (C[3] + z * (C[4] + z * C[5]))));
    let s = r + r * z * ps;
    let c = (1.0 - 0.5 * z) + z * z * pc;
    match quadrant {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// |a − b| in units of b's last place (at least the spacing at 2⁻¹⁰²², for b = 0).
    fn ulps(a: f64, b: f64) -> f64 {
        let ulp = (f64::from_bits(b.abs().to_bits() + 1) - b.abs()).max(f64::MIN_POSITIVE);
        (a - b).abs() / ulp
    }

    fn check(x: f64) {
        let (s, c) = sin_cos(x);
        let (s0, c0) = x.sin_cos();
        for (got, want, what) in [(s, s0, "sin"), (c, c0, "cos")] {
            assert!(
                ulps(got, want) <= 2.0 || (got - want).abs() <= 2.3e-16,
                "{what}({x:e}) = {got:e}, libm {want:e}"
            );
        }
    }

    #[test]
    fn matches_libm_from_zero_to_the_limit() {
        // Tiny, ordinary and large arguments of both signs, log-spaced, and the limit itself.
        let mut x = 1e-300;
        while x <= FAST_LIMIT {
            check(x);
            check(-x);
            x *= 1.003;
        }
        check(FAST_LIMIT);
        check(0.0);
        check(-0.0);
    }

    #[test]
    fn quadrant_edges_and_near_multiples_of_half_pi() {
        // Where r is near ±π/4 (quadrant changes) and near 0 (x near k π/2: the cancellation the
        // two-part π/2 is for), for k up to the limit.
        for k in [1.0, 2.0, 3.0, 4.0, 5.0, 17.0, 1000.0, 12345.0, 63000.0] {
            let m = k * std::f64::consts::FRAC_PI_2;
            for d in [
                0.0,
                1e-12,
                -1e-12,
                1e-6,
                std::f64::consts::FRAC_PI_4,
                -std::f64::consts::FRAC_PI_4,
            ] {
                check(m + d);
                check(-(m + d));
            }
        }
    }

    #[test]
    fn beyond_the_limit_and_non_finite_are_libms() {
        for x in [FAST_LIMIT * 1.000001, 1e10, -3e200] {
            assert_eq!(sin_cos(x), x.sin_cos());
        }
        let (s, c) = sin_cos(f64::NAN);
        assert!(s.is_nan() && c.is_nan());
        let (s, c) = sin_cos(f64::INFINITY);
        assert!(s.is_nan() && c.is_nan());
    }
}

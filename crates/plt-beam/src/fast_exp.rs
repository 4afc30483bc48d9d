//! e^(−x) and 1 − e^(−x) for x ≥ 0, and e^x for either sign, in a branch-free form that vectorises,
//! for the disk-mass rules' inner loops ([`crate::disk`], [`crate::disk_flux`],
//! [`crate::disk_flux_line`]): Cody–Waite range reduction and a Taylor polynomial, within 1e−15
//! relative of libm's `exp`/`expm1` (tested).

/// The Taylor coefficients 1/k! of e^r − 1 = r Σ r^k/(k+1)! (degree 13; remainder < 5e−18 for
/// |r| ≤ ln2/2).
const C: [f64; 13] = [
    1.0,
    1.0 / 2.0,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
    1.0 / 5040.0,
    1.0 / 40320.0,
    1.0 / 362880.0,
    1.0 / 3628800.0,
    1.0 / 39916800.0,
    1.0 / 479001600.0,
    1.0 / 6227020800.0,
];
const LN2_HI: f64 = 0.693_147_180_369_123_8;
const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
const ROUND: f64 = 6_755_399_441_055_744.0; // 1.5·2^52

/// e^x for |x| ≤ 700 (x is clamped to ±700 beyond: e^(±700) ≈ 1e±304, finite and normal), within
/// 1e−15 relative of libm's `exp` (tested). The same reduction as [`exp_neg_parts`] with a signed k:
/// x = k ln 2 + r, e^x = 2^k (1 + (e^r − 1)), 2^k built from k's bits. Branch-free.
#[inline(always)]
pub fn exp_fast(x: f64) -> f64 {
    let x = x.clamp(-700.0, 700.0);
    let shifted = x * std::f64::consts::LOG2_E + ROUND;
    let k = shifted - ROUND;
    let r = (x - k * LN2_HI) - k * LN2_LO;
    let mut p = C[12];
    for c in C[..12].iter().rev() {
        p = p * r + c;
    }
    let em1 = r * p; // e^r − 1
                     // k (−1010 ≤ k ≤ 1010) is the low 32 bits of `shifted`, two's complement.
    let ki = (shifted.to_bits() as u32 as i32) as i64;
    let scale = f64::from_bits(((1023 + ki) as u64) << 52); // 2^k
    scale + scale * em1
}

/// 1 − e^(−x) for x ≥ 0 (x > 700 gives 1; NaN gives NaN), within 1e−15 relative of
/// `-(-x).exp_m1()` (tested): x = k ln 2 + r, |r| ≤ ln2/2, e^(−r) − 1 by its degree-13 Taylor
/// polynomial (remainder < 5e−18), 1 − e^(−x) = (1 − 2^(−k)) − 2^(−k)(e^(−r) − 1), exact in the k = 0
/// case where the cancellation would be. Branch-free; k by the 1.5·2^52 rounding trick.
#[inline(always)]
pub fn one_minus_exp_neg(x: f64) -> f64 {
    exp_neg_parts(x).1
}

/// (e^(−x), 1 − e^(−x)) for x ≥ 0 by the evaluation of [`one_minus_exp_neg`]; e^(−x) is 0 for x ≥ 700
/// (within 1e−15 relative of libm's `exp` below, tested).
#[inline(always)]
pub fn exp_neg_parts(x: f64) -> (f64, f64) {
    let big = x >= 700.0;
    let x = x.clamp(0.0, 700.0);
    let shifted = x * std::f64::consts::LOG2_E + ROUND;
    let k = shifted - ROUND;
    let t = -((x - k * LN2_HI) - k * LN2_LO); // −r
    let mut p = C[12];
    for c in C[..12].iter().rev() {
        p = p * t + c;
    }
    let em1 = t * p; // e^(−r) − 1
    let ki = shifted.to_bits() & 0xffff_ffff; // k, 0 ≤ k ≤ 1010
    let scale = f64::from_bits((1023 - ki) << 52); // 2^(−k)
    let e = if big { 0.0 } else { scale + scale * em1 };
    (e, (1.0 - scale) - scale * em1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_minus_exp_neg_matches_libm() {
        let mut worst = 0.0f64;
        let mut x = 1e-300;
        while x < 800.0 {
            for f in [1.0, 1.37, 2.9, 5.3] {
                let y = x * f;
                let (got, want) = (one_minus_exp_neg(y), -(-y).exp_m1());
                worst = worst.max((got - want).abs() / want);
            }
            x *= 1.09;
        }
        // Around the range-reduction switch points (k + ½) ln 2.
        for k in 0..40 {
            for d in [-1e-12, 0.0, 1e-12] {
                let y = (k as f64 + 0.5) * std::f64::consts::LN_2 + d;
                let (got, want) = (one_minus_exp_neg(y), -(-y).exp_m1());
                worst = worst.max((got - want).abs() / want);
            }
        }
        assert!(worst < 1e-15, "{worst}");
        let mut worst_e = 0.0f64;
        let mut x = 1e-300;
        while x < 699.0 {
            let (got, want) = (exp_neg_parts(x).0, (-x).exp());
            worst_e = worst_e.max((got - want).abs() / want);
            x *= 1.07;
        }
        assert!(worst_e < 1e-15, "{worst_e}");
        assert_eq!(exp_neg_parts(800.0).0, 0.0);
        assert_eq!(one_minus_exp_neg(0.0), 0.0);
        assert_eq!(one_minus_exp_neg(f64::INFINITY), 1.0);
    }

    /// e^x over ±700 in both signs, tiny and large, and around the reduction's switch points.
    #[test]
    fn exp_fast_matches_libm() {
        let mut worst = 0.0f64;
        let mut x = 1e-300;
        while x < 700.0 {
            for y in [x, -x, 1.37 * x, -2.9 * x] {
                let y: f64 = y;
                let y = y.clamp(-700.0, 700.0);
                let (got, want) = (exp_fast(y), y.exp());
                worst = worst.max((got - want).abs() / want);
            }
            x *= 1.05;
        }
        for k in -40..40 {
            for d in [-1e-12, 0.0, 1e-12] {
                let y = (k as f64 + 0.5) * std::f64::consts::LN_2 + d;
                worst = worst.max((exp_fast(y) - y.exp()).abs() / y.exp());
            }
        }
        assert!(worst < 1e-15, "{worst}");
        assert_eq!(exp_fast(0.0), 1.0);
        // Clamped beyond ±700: finite, normal, never 0 or ∞.
        assert_eq!(exp_fast(1e6), exp_fast(700.0));
        assert_eq!(exp_fast(-1e6), exp_fast(-700.0));
        assert!(exp_fast(-700.0).is_normal() && exp_fast(700.0).is_finite());
    }
}

//! Small scalar helpers shared by the BSDFs: the error function and its inverse in `f32`,
//! reflection and refraction of local directions.

use glam::Vec3;

/// The error function (libm's `erff`, ≈ 1 ulp).
#[inline]
pub fn erf(x: f32) -> f32 {
    libm::erff(x)
}

/// The inverse error function on (−1, 1) in single precision: M. Giles' rational
/// approximation ("Approximating the erfinv function", GPU Computing Gems, 2011; relative error
/// ≈ 4e−7 away from ±1) polished by one Newton step on [`erf`]. ±1 and beyond are clamped to ±4
/// (erf(4) = 1 − 1.5e−8, the last f32 below 1).
pub fn erf_inv(x: f32) -> f32 {
    if !(x > -1.0) {
        return -4.0;
    }
    if !(x < 1.0) {
        return 4.0;
    }
    let w = -((1.0 - x) * (1.0 + x)).ln();
    let p = if w < 5.0 {
        let w = w - 2.5;
        let mut p = 2.810_226_4e-8f32;
        p = 3.432_739_3e-7 + p * w;
        p = -3.523_387_7e-6 + p * w;
        p = -4.391_506_5e-6 + p * w;
        p = 0.000_218_580_87 + p * w;
        p = -0.001_253_725 + p * w;
        p = -0.004_177_681_6 + p * w;
        p = 0.246_640_72 + p * w;
        1.501_406_4 + p * w
    } else {
        let w = w.sqrt() - 3.0;
        let mut p = -0.000_200_214_26f32;
        p = 0.000_100_950_56 + p * w;
        p = 0.001_349_343_2 + p * w;
        p = -0.003_673_428_4 + p * w;
        p = 0.005_739_507_7 + p * w;
        p = -0.007_622_461_3 + p * w;
        p = 0.009_438_870_5 + p * w;
        p = 1.001_674 + p * w;
        2.832_976_8 + p * w
    };
    let y = p * x;
    // One Newton step: erf(y) = x, erf'(y) = 2/√π e^(−y²).
    let d = std::f32::consts::FRAC_2_SQRT_PI * (-y * y).exp();
    if d > 0.0 {
        let r = y - (erf(y) - x) / d;
        if r.is_finite() {
            return r;
        }
    }
    y
}

/// Mirror reflection about the shading normal: `(−x, −y, z)`.
#[inline]
pub fn mirror(w: Vec3) -> Vec3 {
    Vec3::new(-w.x, -w.y, w.z)
}

/// Mirror reflection of `wi` about `m` (both unit; the result points to the same side of `m`).
#[inline]
pub fn reflect(wi: Vec3, m: Vec3) -> Vec3 {
    2.0 * wi.dot(m) * m - wi
}

/// Refraction of `wi` through a microfacet with normal `m` (on the exterior side). `eta` is the
/// surface's relative index, interior over exterior, whichever side `wi` is on; `cos_t` is the
/// cosine of the transmitted direction with `m`, signed opposite to `wi·m`, as
/// [`crate::fresnel::fresnel_dielectric`] returns it. Both directions point away from the surface.
#[inline]
pub fn refract(wi: Vec3, m: Vec3, eta: f32, cos_t: f32) -> Vec3 {
    let scale = if cos_t < 0.0 { 1.0 / eta } else { eta };
    m * (wi.dot(m) * scale + cos_t) - wi * scale
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn erf_inv_inverts_erf() {
        for i in -999..=999 {
            let x = i as f32 / 1000.0;
            let y = erf_inv(x);
            assert!(
                (erf(y) - x).abs() < 2e-6,
                "x = {x}: erf(erf⁻¹) = {}",
                erf(y)
            );
        }
        for x in [1e-30f32, 1e-8, -1e-8, 0.999_999, -0.999_999] {
            let y = erf_inv(x);
            assert!(y.is_finite());
            assert!((erf(y) - x).abs() <= 2e-6 * x.abs().max(1e-6), "{x}");
        }
        assert_eq!(erf_inv(1.0), 4.0);
        assert_eq!(erf_inv(-2.0), -4.0);
        assert_eq!(erf_inv(f32::NAN), -4.0);
    }

    #[test]
    fn reflect_and_refract_obey_the_laws() {
        let m = Vec3::Z;
        let wi = Vec3::new(0.6, 0.0, 0.8);
        assert!((reflect(wi, m) - Vec3::new(-0.6, 0.0, 0.8)).length() < 1e-6);
        // Snell into glass η = 1.5: sin θt = 0.6 / 1.5 = 0.4.
        let eta = 1.5;
        let cos_t = -(1.0f32 - 0.4 * 0.4).sqrt();
        let wt = refract(wi, m, eta, cos_t);
        assert!((wt.length() - 1.0).abs() < 1e-6);
        assert!((wt.x + 0.4).abs() < 1e-6 && (wt.z - cos_t).abs() < 1e-6);
        // Reversibility: refracting the transmitted direction from the inside gives `wi` back.
        let back = refract(wt, m, eta, wi.z);
        assert!((back - wi).length() < 1e-6, "{back}");
    }
}

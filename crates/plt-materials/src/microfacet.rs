//! Microfacet normal distributions of Mitsuba 0.6's `microfacet.h`: Beckmann, GGX
//! (Trowbridge–Reitz) and Phong / Ashikhmin–Shirley (`as`), isotropic or anisotropic, with
//! Smith shadowing-masking and importance sampling of all normals or of the visible ones
//! (Heitz & d'Eon 2014).
//!
//! * `alpha` is the Beckmann RMS slope; Phong converts it to the exponent `2/α² − 2` (Walter et
//!   al. 2007) so that one `alpha` looks alike in all three models. 0.6 clamps `alpha` to ≥ 1e-4.
//! * G1 in `g1`/`g` (what the BSDFs evaluate) is Mitsuba 0.6's: exact Smith for GGX; for
//!   Beckmann (and Phong, which uses the Beckmann form with its `alpha`) the rational
//!   approximation (< 0.35 % error) of the Smith integral. The visible-normal *pdf* uses the exact
//!   Smith G1 of the distribution the sampler draws from, so `sample` and `pdf` agree exactly
//!   (0.6 uses the approximation there too, a 0.35 % mismatch that a χ² test with 10⁶ samples in
//!   a narrow lobe detects).
//! * Energy: single scattering loses energy at high roughness (GGX more, for its long tail). The
//!   Phong distribution combined with 0.6's Beckmann-form shadowing is not energy consistent for
//!   `alpha` ≳ 0.4 (exponents ≲ 10): at grazing incidence a perfect mirror reflects more than it
//!   receives — `plt chi2` measures albedo 1.02 at 85° for α = 0.5 and 1.17 for α = 1. plt keeps
//!   0.6's model (scenes must render as in 0.6); prefer `beckmann` or `ggx` for rough surfaces.
//! * Visible normals (`sampleVisible`, default true; never for Phong) are sampled exactly: GGX
//!   by the hemisphere-section construction of Heitz 2018, Beckmann by inverting the CDF of the
//!   visible slope marginal (Newton steps safeguarded by bisection, in the erf domain); see
//!   [`crate::microfacet_visible`].
//!
//! All directions are in the local shading frame (`+z` = macro-surface normal); microfacet
//! normals `m` have `m.z > 0`.

use crate::math::erf;
use crate::microfacet_visible::VisibleNormals;
use glam::{Vec2, Vec3};
use std::f32::consts::{FRAC_1_PI, PI};

/// Which distribution (Mitsuba's `distribution` parameter).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MicrofacetType {
    Beckmann,
    Ggx,
    /// Phong (isotropic) / Ashikhmin–Shirley (anisotropic).
    Phong,
}

impl MicrofacetType {
    /// Parses Mitsuba's names (`beckmann`, `ggx`, `phong`, `as`), case-insensitively.
    pub fn parse(s: &str) -> Option<Self> {
        match s.to_ascii_lowercase().as_str() {
            "beckmann" => Some(Self::Beckmann),
            "ggx" => Some(Self::Ggx),
            "phong" | "as" => Some(Self::Phong),
            _ => None,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Self::Beckmann => "beckmann",
            Self::Ggx => "ggx",
            Self::Phong => "phong",
        }
    }
}

/// Smallest roughness Mitsuba 0.6 accepts (it clamps to this).
pub const ALPHA_MIN: f32 = 1e-4;

/// A microfacet distribution at one surface point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Microfacet {
    pub kind: MicrofacetType,
    pub alpha_u: f32,
    pub alpha_v: f32,
    /// Sample the visible normals (always false for Phong).
    pub sample_visible: bool,
    exp_u: f32,
    exp_v: f32,
}

impl Microfacet {
    /// A distribution with roughness `alpha_u` along the tangent (`x`) and `alpha_v` along the
    /// bitangent (`y`), each clamped to ≥ [`ALPHA_MIN`] (and NaN to it).
    pub fn new(kind: MicrofacetType, alpha_u: f32, alpha_v: f32, sample_visible: bool) -> Self {
        let clamp = |a: f32| if a >= ALPHA_MIN { a } else { ALPHA_MIN };
        let mut d = Microfacet {
            kind,
            alpha_u: clamp(alpha_u),
            alpha_v: clamp(alpha_v),
            sample_visible: sample_visible && kind != MicrofacetType::Phong,
            exp_u: 0.0,
            exp_v: 0.0,
        };
        d.update_exponents();
        d
    }

    fn update_exponents(&mut self) {
        if self.kind == MicrofacetType::Phong {
            self.exp_u = (2.0 / (self.alpha_u * self.alpha_u) - 2.0).max(0.0);
            self.exp_v = (2.0 / (self.alpha_v * self.alpha_v) - 2.0).max(0.0);
        }
    }

    /// Multiplies both roughnesses by `k` (Walter et al.'s sampling widening).
    pub fn scale_alpha(&mut self, k: f32) {
        self.alpha_u *= k;
        self.alpha_v *= k;
        self.update_exponents();
    }

    #[inline]
    pub fn is_isotropic(&self) -> bool {
        self.alpha_u == self.alpha_v
    }

    /// The Phong exponent along the azimuth of `v` (elliptic interpolation).
    #[inline]
    fn phong_exponent(&self, v: Vec3) -> f32 {
        let sin2 = v.x * v.x + v.y * v.y;
        if self.is_isotropic() || sin2 <= f32::MIN_POSITIVE {
            return self.exp_u;
        }
        (self.exp_u * v.x * v.x + self.exp_v * v.y * v.y) / sin2
    }

    /// The normal distribution D(m) (projected-area normalised: ∫ D(m) m.z dm = 1).
    pub fn d(&self, m: Vec3) -> f32 {
        if m.z <= 0.0 {
            return 0.0;
        }
        let c2 = m.z * m.z;
        let (au, av) = (self.alpha_u, self.alpha_v);
        let e = (m.x * m.x / (au * au) + m.y * m.y / (av * av)) / c2;
        let r = match self.kind {
            MicrofacetType::Beckmann => (-e).exp() / (PI * au * av * c2 * c2),
            MicrofacetType::Ggx => {
                let root = (1.0 + e) * c2;
                1.0 / (PI * au * av * root * root)
            }
            MicrofacetType::Phong => {
                // cos^e θ = exp(½ e ln(1 − sin²θ)) with sin²θ from the tangential components: for
                // the exponents of small alpha (2/α² − 2 ≈ 2·10⁴ at α = 0.01) m.z itself is too
                // coarsely quantised in f32 near 1.
                let sin2 = m.x * m.x + m.y * m.y;
                ((self.exp_u + 2.0) * (self.exp_v + 2.0)).sqrt()
                    * (0.5 * FRAC_1_PI)
                    * (0.5 * self.phong_exponent(m) * libm::log1pf(-sin2.min(1.0))).exp()
            }
        };
        // As Mitsuba: flush tiny values, which would only cause trouble downstream.
        if r * m.z < 1e-20 || !r.is_finite() {
            0.0
        } else {
            r
        }
    }

    /// The roughness seen along the azimuth of `v`.
    #[inline]
    fn projected_alpha(&self, v: Vec3) -> f32 {
        let sin2 = v.x * v.x + v.y * v.y;
        if self.is_isotropic() || sin2 <= 0.0 {
            return self.alpha_u;
        }
        ((v.x * v.x * self.alpha_u * self.alpha_u + v.y * v.y * self.alpha_v * self.alpha_v) / sin2)
            .sqrt()
    }

    /// Smith's masking function G1(v, m): 0 when `v` sees the back of `m` or `m` from below.
    pub fn g1(&self, v: Vec3, m: Vec3) -> f32 {
        if v.dot(m) * v.z <= 0.0 {
            return 0.0;
        }
        self.g1_front(v)
    }

    /// [`Self::g1`] where `v` sees the front of `m`: a function of `v` alone.
    pub(crate) fn g1_front(&self, v: Vec3) -> f32 {
        let sin = (1.0 - v.z * v.z).max(0.0).sqrt();
        let tan = (sin / v.z).abs();
        if tan == 0.0 {
            return 1.0;
        }
        let alpha = self.projected_alpha(v);
        match self.kind {
            MicrofacetType::Beckmann | MicrofacetType::Phong => {
                let a = 1.0 / (alpha * tan);
                if a >= 1.6 {
                    return 1.0;
                }
                let a2 = a * a;
                (3.535 * a + 2.181 * a2) / (1.0 + 2.276 * a + 2.577 * a2)
            }
            MicrofacetType::Ggx => {
                let r = alpha * tan;
                2.0 / (1.0 + (1.0 + r * r).sqrt())
            }
        }
    }

    /// Separable shadowing-masking G1(wi, m)·G1(wo, m).
    #[inline]
    pub fn g(&self, wi: Vec3, wo: Vec3, m: Vec3) -> f32 {
        self.g1(wi, m) * self.g1(wo, m)
    }

    /// Samples a microfacet normal for the incident direction `wi` (`wi.z > 0`); returns the
    /// normal and its solid-angle density [`Microfacet::pdf`]. `None` when nothing can be
    /// sampled (density 0).
    pub fn sample(&self, wi: Vec3, u: Vec2) -> Option<(Vec3, f32)> {
        if self.sample_visible {
            return VisibleNormals::new(self, wi)?
                .sample(u)
                .map(|(m, pdf, _)| (m, pdf));
        }
        let (m, pdf) = self.sample_all(u)?;
        (pdf > 0.0 && pdf.is_finite() && m.is_finite()).then_some((m, pdf))
    }

    /// The density of [`Microfacet::sample`] at `m` (solid angle of normals).
    pub fn pdf(&self, wi: Vec3, m: Vec3) -> f32 {
        if self.sample_visible {
            self.pdf_visible(wi, m)
        } else {
            self.d(m) * m.z.max(0.0)
        }
    }

    /// The density of visible normals, G1(wi, m) |wi·m| D(m) / |wi.z| with the exact G1.
    #[inline]
    fn pdf_visible(&self, wi: Vec3, m: Vec3) -> f32 {
        if wi.z == 0.0 {
            return 0.0;
        }
        self.g1_exact(wi, m) * wi.dot(m).abs() * self.d(m) / wi.z.abs()
    }

    /// Smith's exact G1 = 1/(1 + Λ): for Beckmann Λ(a) = (erf(a) − 1)/2 + e^{−a²}/(2a√π) with
    /// a = 1/(α tan θ); GGX's [`Microfacet::g1`] is already exact.
    pub fn g1_exact(&self, v: Vec3, m: Vec3) -> f32 {
        if v.dot(m) * v.z <= 0.0 {
            return 0.0;
        }
        self.g1_exact_front(v)
    }

    /// [`Self::g1_exact`] where `v` sees the front of `m`: a function of `v` alone.
    pub(crate) fn g1_exact_front(&self, v: Vec3) -> f32 {
        if self.kind == MicrofacetType::Ggx {
            return self.g1_front(v);
        }
        let sin = (1.0 - v.z * v.z).max(0.0).sqrt();
        let tan = (sin / v.z).abs();
        if tan == 0.0 {
            return 1.0;
        }
        let a = 1.0 / (self.projected_alpha(v) * tan);
        let lambda = 0.5 * (erf(a) - 1.0) + (-a * a).exp() / (2.0 * a * PI.sqrt());
        1.0 / (1.0 + lambda.max(0.0))
    }

    /// All normals, with density D(m) m.z.
    fn sample_all(&self, u: Vec2) -> Option<(Vec3, f32)> {
        let (au, av) = (self.alpha_u, self.alpha_v);
        // (sin θ, cos θ) computed without forming 1 − cos² (precision of sharp lobes)
        let (sin_phi, cos_phi, sin_theta, cos_theta) = match self.kind {
            MicrofacetType::Beckmann | MicrofacetType::Ggx => {
                let (sin_phi, cos_phi, alpha2) = if self.is_isotropic() {
                    let (s, c) = (2.0 * PI * u.y).sin_cos();
                    (s, c, au * au)
                } else {
                    // φ with density ∝ 1/(cos²φ/αu² + sin²φ/αv²), by the tangent map per
                    // half-turn.
                    let phi = (av / au * (PI + 2.0 * PI * u.y).tan()).atan()
                        + PI * (2.0 * u.y + 0.5).floor();
                    let (s, c) = phi.sin_cos();
                    let (cs, sn) = (c / au, s / av);
                    (s, c, 1.0 / (cs * cs + sn * sn))
                };
                let tan2 = if self.kind == MicrofacetType::Beckmann {
                    -alpha2 * libm::log1pf(-u.x)
                } else {
                    alpha2 * u.x / (1.0 - u.x)
                };
                let cos_t = 1.0 / (1.0 + tan2).sqrt();
                (sin_phi, cos_phi, tan2.sqrt() * cos_t, cos_t)
            }
            MicrofacetType::Phong => {
                let (phi, exponent) = if self.is_isotropic() {
                    (2.0 * PI * u.y, self.exp_u)
                } else {
                    // One quadrant by the tangent map, mirrored into the other three.
                    let quadrant = |v: f32| {
                        let phi = (((self.exp_u + 2.0) / (self.exp_v + 2.0)).sqrt()
                            * (0.5 * PI * v).tan())
                        .atan();
                        let (s, c) = phi.sin_cos();
                        (phi, self.exp_u * c * c + self.exp_v * s * s)
                    };
                    if u.y < 0.25 {
                        quadrant(4.0 * u.y)
                    } else if u.y < 0.5 {
                        let (p, e) = quadrant(4.0 * (0.5 - u.y));
                        (PI - p, e)
                    } else if u.y < 0.75 {
                        let (p, e) = quadrant(4.0 * (u.y - 0.5));
                        (PI + p, e)
                    } else {
                        let (p, e) = quadrant(4.0 * (1.0 - u.y));
                        (2.0 * PI - p, e)
                    }
                };
                let (s, c) = phi.sin_cos();
                // cos θ = u^(1/(e+2)); sin²θ = 1 − u^(2/(e+2)) = −expm1(2 ln u/(e+2))
                let l = u.x.max(f32::MIN_POSITIVE).ln() / (exponent + 2.0);
                let sin2 = -libm::expm1f(2.0 * l);
                (s, c, sin2.clamp(0.0, 1.0).sqrt(), l.exp())
            }
        };
        if !(cos_theta > 0.0) {
            return None;
        }
        let m = Vec3::new(sin_theta * cos_phi, sin_theta * sin_phi, cos_theta);
        let pdf = self.d(m) * m.z;
        Some((m, pdf))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::square_to_uniform_sphere;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    fn all() -> Vec<Microfacet> {
        let mut v = Vec::new();
        for kind in [
            MicrofacetType::Beckmann,
            MicrofacetType::Ggx,
            MicrofacetType::Phong,
        ] {
            for (au, av) in [(0.1, 0.1), (0.5, 0.5), (0.05, 0.3), (1.0, 1.0)] {
                for vis in [true, false] {
                    v.push(Microfacet::new(kind, au, av, vis));
                }
            }
        }
        v
    }

    /// ∫ D(m) m.z dm over the hemisphere by stratified Monte Carlo in (cos θ, φ), with the
    /// θ grid refined near the pole where narrow lobes live.
    fn projected_area(d: &Microfacet) -> f64 {
        let (nt, np) = (4000usize, 64usize);
        let mut sum = 0.0f64;
        for i in 0..nt {
            // cos θ = 1 − t², t uniform: dense near the pole; dcos = 2t dt
            let t0 = i as f64 / nt as f64;
            let t1 = (i + 1) as f64 / nt as f64;
            let t = 0.5 * (t0 + t1);
            let c = 1.0 - t * t;
            let s = (1.0 - c * c).max(0.0).sqrt();
            for j in 0..np {
                let phi = 2.0 * std::f64::consts::PI * (j as f64 + 0.5) / np as f64;
                let m = Vec3::new((s * phi.cos()) as f32, (s * phi.sin()) as f32, c as f32);
                sum += d.d(m) as f64 * c * 2.0 * t * (t1 - t0) * 2.0 * std::f64::consts::PI
                    / np as f64;
            }
        }
        sum
    }

    #[test]
    fn normal_distributions_are_normalised() {
        for d in all() {
            if d.alpha_u < 0.08 || d.alpha_v < 0.08 {
                continue; // the quadrature grid resolves lobes down to α ≈ 0.1
            }
            let a = projected_area(&d);
            assert!((a - 1.0).abs() < 2e-3, "{d:?}: ∫D cos = {a}");
        }
    }

    #[test]
    fn visible_normal_pdf_integrates_to_one() {
        // ∫ D_wi(m) dm = 1: uniform-sphere Monte Carlo, 4 standard errors plus the Beckmann G1
        // approximation's 0.35 %.
        let mut r = Pcg64::seed_from_u64(5);
        for d in all() {
            if d.alpha_u < 0.3 || !d.sample_visible {
                continue;
            }
            for wi in [
                Vec3::Z,
                Vec3::new(0.6, 0.0, 0.8),
                Vec3::new(0.0, 0.99, 0.141),
            ] {
                let wi = wi.normalize();
                let n = 400_000;
                let (mut s1, mut s2) = (0.0f64, 0.0f64);
                for _ in 0..n {
                    let m = square_to_uniform_sphere(Vec2::new(r.random(), r.random()));
                    let x = (d.pdf(wi, m) * 4.0 * PI) as f64;
                    s1 += x;
                    s2 += x * x;
                }
                let mean = s1 / n as f64;
                let se = ((s2 / n as f64 - mean * mean) / n as f64).sqrt();
                assert!(
                    (mean - 1.0).abs() < 4.0 * se + 0.004,
                    "{d:?} wi {wi}: {mean} ± {se}"
                );
            }
        }
    }

    #[test]
    fn sampled_normals_follow_the_pdf() {
        // Moments E[m.z], E[m.x] of the sampled normals against the same moments of `pdf` by
        // independent uniform-sphere quadrature (the BSDF-level χ² tests are the fine check).
        // Sampling error ≈ 0.3/√2e5 < 1e-3 and the ratio estimator's ≈ 3e-3: bound 0.01.
        let mut r = Pcg64::seed_from_u64(9);
        for d in all() {
            if d.alpha_u < 0.3 {
                continue;
            }
            let wi = Vec3::new(0.5, 0.3, 0.81).normalize();
            let n = 200_000;
            let mut mean_z = 0.0f64;
            let mut mean_x = 0.0f64;
            let mut got = 0usize;
            for _ in 0..n {
                if let Some((m, pdf)) = d.sample(wi, Vec2::new(r.random(), r.random())) {
                    assert!((m.length() - 1.0).abs() < 1e-4 && m.z > 0.0, "{m}");
                    let want = d.pdf(wi, m);
                    assert!(
                        (pdf - want).abs() <= 1e-3 * want.max(1e-3),
                        "{pdf} vs {want}"
                    );
                    mean_z += m.z as f64;
                    mean_x += m.x as f64;
                    got += 1;
                }
            }
            assert!(got as f64 > 0.999 * n as f64, "{d:?}: {got} of {n}");
            mean_z /= got as f64;
            mean_x /= got as f64;
            // quadrature of the same moments
            let (mut qz, mut qx, mut q1) = (0.0f64, 0.0f64, 0.0f64);
            let m = 400_000;
            for _ in 0..m {
                let v = square_to_uniform_sphere(Vec2::new(r.random(), r.random()));
                let p = d.pdf(wi, v) as f64 * 4.0 * std::f64::consts::PI;
                qz += p * v.z as f64;
                qx += p * v.x as f64;
                q1 += p;
            }
            let (qz, qx) = (qz / q1, qx / q1);
            assert!((mean_z - qz).abs() < 0.01, "{d:?}: E[m.z] {mean_z} vs {qz}");
            assert!((mean_x - qx).abs() < 0.01, "{d:?}: E[m.x] {mean_x} vs {qx}");
        }
    }

    #[test]
    fn smith_g1_limits() {
        for d in all() {
            // normal incidence: no masking; the back of a facet: zero.
            assert_eq!(d.g1(Vec3::Z, Vec3::Z), 1.0);
            assert_eq!(
                d.g1(Vec3::new(0.0, 0.0, 1.0), Vec3::new(0.0, 0.0, -1.0)),
                0.0
            );
            let grazing = Vec3::new(1.0, 0.0, 1e-4).normalize();
            let g = d.g1(grazing, Vec3::Z);
            assert!((0.0..=1.0).contains(&g) && g < 0.05, "{d:?}: {g}");
        }
        // GGX's G1 is exact Smith: 2/(1 + √(1 + α² tan²θ)).
        let d = Microfacet::new(MicrofacetType::Ggx, 0.5, 0.5, true);
        let v = Vec3::new(0.6, 0.0, 0.8);
        let want = 2.0 / (1.0 + (1.0f32 + 0.25 * 0.5625).sqrt());
        assert!((d.g1(v, Vec3::Z) - want).abs() < 1e-6);
    }

    #[test]
    fn alpha_is_clamped_and_extremes_are_finite() {
        let d = Microfacet::new(MicrofacetType::Beckmann, 0.0, f32::NAN, true);
        assert_eq!((d.alpha_u, d.alpha_v), (ALPHA_MIN, ALPHA_MIN));
        let mut r = Pcg64::seed_from_u64(1);
        for kind in [
            MicrofacetType::Beckmann,
            MicrofacetType::Ggx,
            MicrofacetType::Phong,
        ] {
            for alpha in [1e-4f32, 1e-3, 1.0, 2.0] {
                for vis in [true, false] {
                    let d = Microfacet::new(kind, alpha, alpha * 0.5, vis);
                    for wi in [
                        Vec3::Z,
                        Vec3::new(1.0, 0.0, 1e-6).normalize(),
                        Vec3::new(0.0, 1.0, 1e-3).normalize(),
                    ] {
                        for _ in 0..200 {
                            let u = Vec2::new(r.random(), r.random());
                            if let Some((m, pdf)) = d.sample(wi, u) {
                                assert!(m.is_finite() && pdf.is_finite() && pdf > 0.0);
                                assert!(d.d(m).is_finite() && d.g1(wi, m).is_finite());
                            }
                        }
                        for u in [Vec2::ZERO, Vec2::ONE, Vec2::new(1.0, 0.0)] {
                            if let Some((m, pdf)) = d.sample(wi, u) {
                                assert!(m.is_finite() && pdf.is_finite());
                            }
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn rational_g1_approximates_the_exact_one() {
        // 0.6's rational Beckmann G1 is within 0.35 % of Smith's exact form (its documented
        // accuracy), at every angle and roughness.
        for alpha in [0.05f32, 0.3, 1.0] {
            let d = Microfacet::new(MicrofacetType::Beckmann, alpha, alpha, true);
            for i in 1..200 {
                let c = i as f32 / 200.0;
                let v = Vec3::new((1.0 - c * c).sqrt(), 0.0, c);
                let (g, e) = (d.g1(v, Vec3::Z), d.g1_exact(v, Vec3::Z));
                assert!(
                    (g - e).abs() <= 0.0035 * e + 1e-6,
                    "α {alpha} cos {c}: {g} vs {e}"
                );
            }
        }
    }

    #[test]
    fn names() {
        assert_eq!(MicrofacetType::parse("AS"), Some(MicrofacetType::Phong));
        assert_eq!(MicrofacetType::parse("GGX"), Some(MicrofacetType::Ggx));
        assert_eq!(MicrofacetType::parse("blinn"), None);
    }
}

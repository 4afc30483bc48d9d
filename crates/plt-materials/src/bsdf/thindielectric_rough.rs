//! The Gaussian-rough faces of `thindielectric` (`q` rms height µm, `sigma2` σs² µm²; plt-spec §4,
//! §6): the split of the light into the specular slab and two scattered lobes, in the scalar,
//! maximally incoherent form that the classical plugin and the envelope of the wave slab share (the
//! wave slab's full evaluation of the lobes is [`crate::wave::birefringent_rough`]).
//!
//! **Model.** The light's side is the surroundings (index n₁ = `extIOR` on both sides of the slab),
//! so k = k₀n₁ and α = exp(−(2 k q cos ϑi)²) (Davies, plt-spec §4). The fraction α stays specular: the
//! slab of the smooth plugin (mirror and straight-through deltas, all internal reflections). The
//! fraction 1 − α is scattered by the roughness of the face the light meets first. By the
//! Gaussian-surface machinery of §4 a surface frequency h⊥ couples the incident wave into one
//! reflected and one transmitted plane wave with the same tangential wave vector: with ηi = ηt = n₁
//! outside both faces the transmitted lobe's h⊥ = k₀(n₁ŝ⊥ + n₁r̂⊥) is the reflected lobe's, so the
//! transmitted lobe is centred on the straight-through direction −ŝ and the two members of a pair are
//! mirror images through the slab plane (r̂_T = flip(r̂_R), the same r̂⊥ and the same density). A pair
//! shares its energy as the whole slab (all internal reflections) tilted to the local facet
//! ĥ ∝ ŝ + r̂_R — the wave half-vector of the reflected member — does: R′(ŝ·ĥ) into r̂_R,
//! 1 − R′(ŝ·ĥ) into r̂_T. So every pair conserves what it carries and the lobes' hemispherical albedo
//! is exactly 1 − α for any lobe width.
//!
//! **Approximations.** Only the first face scatters (the light the slab passes or reflects internally
//! meets smooth faces: both faces' roughness is one rough interface); the facet's slab is the smooth
//! slab tilted rigidly (parallel faces), evaluated for the scattered direction's pair; a transmitted
//! member keeps the polarisation the tilted slab gives to straight-through light (only its direction
//! is the lobe's). Single scattering: light scattered by one face is not scattered again by the other.
//!
//! **Lobes.** Here (the scalar envelope, plt-spec Eq. 31) each lobe is the isotropic Gaussian of
//! variance w = 1/σ²_min + 1/σs² per h component, a density over r̂⊥ renormalised over the
//! propagating disk ([`crate::wave::envelope::Envelope`]), sampled by its disk-truncated sampler: the
//! wave slab's incoherent limit. The classical plugin uses the same lobes (σ²_min of the default
//! emitter, plt-spec §3, ≈ (14 nm)²: nearly cosine-distributed) with its own R′, so that it is the
//! mean the envelope describes.
//!
//! **Sampling.** Specular with probability P_d = the mean α over the wavelengths (then reflection or
//! transmission by R′(ϑi)); else a lobe side with probability R′(ϑi) clamped to [0.05, 0.95], then a
//! direction from that side's Gaussian for the hero wavelength. `pdf` is that procedure's density.

use crate::math::mirror;
use crate::texture::Texture;
use crate::wave::envelope::Envelope;
use crate::{BsdfContext, BsdfFlags, BsdfSample, TransportMode};
use glam::{DVec2, DVec3, Vec2, Vec3};
use plt_beam::diffraction::alpha_direct;
use plt_beam::{GaussianSurface, RoughSurface};
use plt_spectrum::{SampledSpectrum, SampledWavelengths};
use std::f64::consts::TAU;

/// The rough faces of a slab in surroundings of index `n_ext` (module doc).
#[derive(Clone, Debug)]
pub struct RoughFaces {
    /// The Gaussian surface (q > 0).
    pub surface: RoughSurface,
    /// σ²_min (m²) of the scalar lobes; `bdpt_plt` sets the scene's.
    pub sigma2_min_m2: f64,
    /// Absolute index of the surroundings (both sides).
    pub n_ext: f64,
}

#[inline]
fn flip(v: DVec3) -> DVec3 {
    DVec3::new(v.x, v.y, -v.z)
}

/// The member on ŝ's side of the pair that r̂ belongs to: r̂ itself (reflection) or its mirror image
/// through the slab plane (transmission).
#[inline]
pub fn partner(s: DVec3, r: DVec3) -> DVec3 {
    if (r.z < 0.0) == (s.z < 0.0) {
        r
    } else {
        flip(r)
    }
}

/// The pair's facet ĥ ∝ ŝ + r̂_R (on ŝ's side).
#[inline]
pub fn facet(s: DVec3, r: DVec3) -> DVec3 {
    (s + partner(s, r)).normalize_or_zero()
}

impl RoughFaces {
    /// Faces of rms height `q_um` and σs² `sigma2_um2` (scene units); `None` when smooth (q = 0).
    pub fn from_um(q_um: f64, sigma2_um2: f64, n_ext: f64, sigma2_min_m2: f64) -> Option<Self> {
        (q_um > 0.0).then(|| RoughFaces {
            surface: GaussianSurface::from_um(q_um, sigma2_um2).into(),
            sigma2_min_m2,
            n_ext,
        })
    }

    /// k = k₀ n₁ (rad/m) for the vacuum wavelength `lambda_m`.
    #[inline]
    pub fn k(&self, lambda_m: f64) -> f64 {
        TAU / lambda_m * self.n_ext
    }

    /// α = exp(−(2 k q cos ϑi)²).
    #[inline]
    pub fn alpha(&self, lambda_m: f64, cos: f64) -> f64 {
        alpha_direct(self.k(lambda_m), self.surface.q_m(), cos.abs().min(1.0))
    }

    /// The scalar lobe (both members) for light from ŝ⊥ at `lambda_m`.
    pub fn envelope(&self, lambda_m: f64, s_perp: DVec2) -> Envelope<'_> {
        Envelope {
            surface: &self.surface,
            sigma2_min_m2: self.sigma2_min_m2,
            k_out: self.k(lambda_m),
            centre: -s_perp,
        }
    }

    /// The physical scalar value f (no cosine) of the scattered light from ŝ into r̂ (any sides):
    /// (1 − α) g(r̂⊥) R′(ŝ·ĥ) on ŝ's side, (1 − α) g(r̂⊥) (1 − R′(ŝ·ĥ)) through the slab;
    /// `refl` is the slab's unpolarised R′(cos).
    pub fn lobe_value(&self, lambda_m: f64, s: DVec3, r: DVec3, refl: &impl Fn(f64) -> f64) -> f64 {
        if s.z == 0.0 || r.z == 0.0 {
            return 0.0;
        }
        let g = self.envelope(lambda_m, s.truncate()).density(r.truncate());
        if !(g > 0.0) {
            return 0.0;
        }
        let c = s.dot(facet(s, r)).clamp(0.0, 1.0);
        let rr = refl(c).clamp(0.0, 1.0);
        let share = if (r.z < 0.0) == (s.z < 0.0) {
            rr
        } else {
            1.0 - rr
        };
        let v = (1.0 - self.alpha(lambda_m, s.z)) * g * share;
        if v.is_finite() {
            v
        } else {
            0.0
        }
    }

    /// P_d: the mean α over the wavelengths.
    fn p_direct<const N: usize>(&self, wl: &SampledWavelengths<N>, cos: f64) -> f64 {
        (0..N)
            .map(|i| self.alpha(lambda_m(wl, i), cos))
            .sum::<f64>()
            / N as f64
    }

    /// Classical `eval` (`wi`, `wo`, transport mode as [`crate::Bsdf`]).
    pub fn eval<const N: usize>(
        &self,
        wi: Vec3,
        wo: Vec3,
        ctx: &BsdfContext<N>,
        refl: &impl Fn(f64) -> f64,
        spec: [&Texture; 2],
    ) -> SampledSpectrum<N> {
        let (s, r) = match ctx.mode {
            TransportMode::Radiance => (wo.as_dvec3(), wi.as_dvec3()),
            TransportMode::Importance => (wi.as_dvec3(), wo.as_dvec3()),
        };
        let mut f = SampledSpectrum::zero();
        for i in 0..N {
            f[i] = self.lobe_value(lambda_m(ctx.wl, i), s, r, refl) as f32;
        }
        let same = (wi.z < 0.0) == (wo.z < 0.0);
        f * spec[if same { 0 } else { 1 }].lookup(ctx)
    }

    /// Classical `pdf` of [`Self::sample`]'s lobes.
    pub fn pdf<const N: usize>(
        &self,
        wi: Vec3,
        wo: Vec3,
        wl: &SampledWavelengths<N>,
        refl: &impl Fn(f64) -> f64,
    ) -> f32 {
        if wi.z == 0.0 || wo.z == 0.0 {
            return 0.0;
        }
        let (w, o) = if wi.z > 0.0 {
            (wi.as_dvec3(), wo.as_dvec3())
        } else {
            (flip(wi.as_dvec3()), flip(wo.as_dvec3()))
        };
        let p_refl = p_reflect(refl, w.z);
        let reflect = o.z > 0.0;
        let side = if reflect { p_refl } else { 1.0 - p_refl };
        let env = self.envelope(lambda_m(wl, 0), w.truncate());
        let p = (1.0 - self.p_direct(wl, w.z)) * side * env.pdf(o, !reflect);
        if p.is_finite() {
            p as f32
        } else {
            0.0
        }
    }

    /// Classical `sample`: the specular slab with probability P_d (weights α/P_d), else a lobe.
    pub fn sample<const N: usize>(
        &self,
        wi: Vec3,
        u: f32,
        u2: Vec2,
        ctx: &BsdfContext<N>,
        refl: &impl Fn(f64) -> f64,
        spec: [&Texture; 2],
    ) -> Option<BsdfSample<N>> {
        if wi.z == 0.0 {
            return None;
        }
        let w = if wi.z > 0.0 {
            wi.as_dvec3()
        } else {
            flip(wi.as_dvec3())
        };
        let p_direct = self.p_direct(ctx.wl, w.z);
        let u = u as f64;
        if u < p_direct {
            let r = refl(w.z).clamp(0.0, 1.0);
            let mut wt = SampledSpectrum::zero();
            for i in 0..N {
                wt[i] = (self.alpha(lambda_m(ctx.wl, i), w.z) / p_direct) as f32;
            }
            return if u < p_direct * r {
                let wt = wt * spec[0].lookup(ctx);
                let pdf = (p_direct * r) as f32;
                BsdfSample::delta(mirror(wi), wt, pdf, BsdfFlags::REFLECTION, 1.0)
            } else {
                let wt = wt * spec[1].lookup(ctx);
                let pdf = (p_direct * (1.0 - r)) as f32;
                BsdfSample::delta(-wi, wt, pdf, BsdfFlags::TRANSMISSION, 1.0)
            };
        }
        let us = (u - p_direct) / (1.0 - p_direct);
        let p_refl = p_reflect(refl, w.z);
        let reflect = us < p_refl;
        let u_pick = if reflect {
            us / p_refl
        } else {
            (us - p_refl) / (1.0 - p_refl)
        };
        let ds = self.envelope(lambda_m(ctx.wl, 0), w.truncate()).sample(
            u_pick,
            u2.as_dvec2(),
            !reflect,
        )?;
        let o = if wi.z > 0.0 { ds.dir } else { flip(ds.dir) };
        let wo = o.as_vec3();
        let f = self.eval(wi, wo, ctx, refl, spec);
        let pdf = self.pdf(wi, wo, ctx.wl, refl);
        let flags = if reflect {
            BsdfFlags::REFLECTION
        } else {
            BsdfFlags::TRANSMISSION
        };
        (pdf > 0.0).then(|| BsdfSample::smooth(wo, f, pdf, flags | BsdfFlags::GLOSSY, 1.0))
    }
}

/// The probability of sampling the reflected lobe: R′(ϑi), kept away from 0 and 1 so that both lobes
/// are always reachable.
fn p_reflect(refl: &impl Fn(f64) -> f64, cos: f64) -> f64 {
    refl(cos.abs().min(1.0)).clamp(0.05, 0.95)
}

#[inline]
fn lambda_m<const N: usize>(wl: &SampledWavelengths<N>, i: usize) -> f64 {
    wl.lambda(i) as f64 * 1e-9
}

#[cfg(test)]
mod tests {
    use super::super::test_extra::*;
    use super::super::test_util::*;
    use super::super::thindielectric::{sheet_reflectance, SlabParams, ThinDielectric};
    use super::*;
    use crate::fresnel::fresnel_dielectric;
    use crate::Bsdf;

    /// A lossless sheet of index 1.5 in air with faces (q µm, σs² µm²) and envelope σ²_min (m²).
    fn sheet(q_um: f64, sigma2_um2: f64, sigma2_min: f64) -> Bsdf {
        Bsdf::ThinDielectric(ThinDielectric {
            eta: 1.5,
            specular_reflectance: constant(1.0),
            specular_transmittance: constant(1.0),
            slab: SlabParams::plain(1.5, 1.0),
            rough: RoughFaces::from_um(q_um, sigma2_um2, 1.0, sigma2_min),
        })
    }

    fn default_sigma2_min() -> f64 {
        crate::wave::WaveSettings::default().sigma2_min_m2
    }

    fn dirs() -> [Vec3; 4] {
        [
            Vec3::Z,
            Vec3::new(0.5, 0.0, 0.866),
            Vec3::new(-0.6, 0.3, -0.742),
            Vec3::new(0.97, 0.0, 0.243),
        ]
    }

    #[test]
    fn q_zero_is_the_smooth_sheet_and_tiny_q_tends_to_it() {
        assert!(RoughFaces::from_um(0.0, 1.0, 1.0, 1e-16).is_none());
        let smooth = sheet(0.0, 1.0, default_sigma2_min());
        // q = 1e−7 µm: (2kq)² ≤ 1.2e−11 at 360 nm, α = 1 to f32 rounding.
        let tiny = sheet(1e-7, 1.0, default_sigma2_min());
        let w = wl();
        let ctx = BsdfContext::new(Vec2::ZERO, &w);
        for wi in dirs() {
            let wi = wi.normalize();
            for u in [0.0, 0.05, 0.3, 0.9, 0.999] {
                let a = smooth.sample(wi, u, Vec2::splat(0.4), &ctx).unwrap();
                let b = tiny.sample(wi, u, Vec2::splat(0.4), &ctx).unwrap();
                assert!(a.delta && b.delta && a.wo == b.wo, "{a:?} {b:?}");
                assert!((a.pdf - b.pdf).abs() < 1e-6, "{a:?} {b:?}");
                for i in 0..4 {
                    assert!((a.weight()[i] - b.weight()[i]).abs() < 1e-6);
                }
            }
        }
    }

    #[test]
    fn rough_sheet_passes_chi2_and_is_lossless() {
        // q = 0.02 µm: α from 0.66 (360 nm, normal) to 0.92 (830 nm): deltas and lobes both
        // sampled; q = 1 µm: α < e^−200, everything in the lobes.
        for q in [0.02, 1.0] {
            let b = sheet(q, 1.0, default_sigma2_min());
            for wi in dirs() {
                let wi = wi.normalize();
                chi2_check(&b, wi);
                furnace_check(&b, wi, 1.0);
                sample_matches_eval(&b, wi);
            }
            no_nan_at_grazing(&b);
        }
    }

    /// (reflected, transmitted) albedo of the lobes at the hero wavelength: ∫ eval d²r̂⊥ (eval·|cos|
    /// dω) over each side's disk by Gauss–Legendre (`n` radii) × trapezoid (4`n` angles) in polar
    /// coordinates about `centre` out to `radius` (points beyond the disk skipped).
    fn lobe_albedos(b: &Bsdf, wi: Vec3, centre: DVec2, radius: f64, n: usize) -> (f64, f64) {
        let w = wl();
        let mut ctx = BsdfContext::new(Vec2::ZERO, &w);
        ctx.mode = TransportMode::Importance;
        let side = |below: bool| {
            plt_beam::disk::gauss_legendre(0.0, radius, n, |rad| {
                let mut sum = 0.0;
                for a in 0..4 * n {
                    let (sn, cs) = (TAU * (a as f64 + 0.5) / (4 * n) as f64).sin_cos();
                    let p = centre + DVec2::new(cs, sn) * rad;
                    if p.length_squared() >= 1.0 {
                        continue;
                    }
                    let z = (1.0 - p.length_squared()).sqrt();
                    let wo = DVec3::new(p.x, p.y, if below { -z } else { z });
                    sum += b.eval(wi, wo.as_vec3(), &ctx)[0] as f64;
                }
                sum * rad * TAU / (4 * n) as f64
            })
        };
        (side(false), side(true))
    }

    #[test]
    fn lobes_carry_what_the_sheet_reflects_and_transmits() {
        let b = sheet(1.0, 1.0, default_sigma2_min());
        for deg in [0.0f32, 30.0, 60.0, 80.0] {
            let t = deg.to_radians();
            let wi = Vec3::new(t.sin(), 0.0, t.cos());
            // The sheet is lossless: R + T = 1. The envelope lobes are ≈ 6 wide in r̂⊥ (smooth over
            // the disk), so a 64 × 256 polar rule is good to 1e−5; the envelope's disk mass is
            // tabulated to 3e−4 relative: tolerance 5e−4.
            let (r, tr) = lobe_albedos(&b, wi, DVec2::ZERO, 1.0, 64);
            assert!((r + tr - 1.0).abs() < 5e-4, "{deg}°: {r} + {tr}");
            // The lobes are wide: steep facets reflect more than the mean incidence does.
            assert!(r > 0.0 && tr > 0.5, "{deg}°: {r} {tr}");
        }
        // Narrow lobes (σ²_min = 1e−10 m², σs² = 100 µm²: width ≈ 0.015 in r̂⊥ at the hero
        // wavelength) split as the smooth sheet at ϑi, R′ = R + T²R/(1 − R²): within 1 %, the
        // second-order change of R′ over such a lobe being below 1e−3 up to 60°.
        let b = sheet(1.0, 100.0, 1e-10);
        for deg in [0.0f32, 30.0, 60.0] {
            let t = deg.to_radians();
            let wi = Vec3::new(t.sin(), 0.0, t.cos());
            let want = sheet_reflectance(fresnel_dielectric(t.cos(), 1.5).0) as f64;
            // The rule about the lobe's centre, out to 8 widths (inside the disk up to 60°).
            let (r, tr) = lobe_albedos(&b, wi, -wi.truncate().as_dvec2(), 0.12, 64);
            assert!((r - want).abs() < 0.01 * want, "{deg}°: R {r} vs {want}");
            assert!((r + tr - 1.0).abs() < 2e-3, "{deg}°: {r} + {tr}");
        }
    }

    #[test]
    fn lobes_peak_at_the_mirror_and_straight_through() {
        let b = sheet(1.0, 100.0, 1e-10);
        let w = wl();
        let mut ctx = BsdfContext::new(Vec2::ZERO, &w);
        ctx.mode = TransportMode::Importance;
        for deg in [20.0f64, 50.0] {
            let t = deg.to_radians();
            let wi = Vec3::new(t.sin() as f32, 0.0, t.cos() as f32);
            // Scan r̂⊥ = (x, y) on a 0.002 grid about −ŝ⊥: the peaks must be on its node.
            for below in [false, true] {
                let mut best = (0.0f64, DVec2::ZERO);
                for i in -20..=20 {
                    for j in -20..=20 {
                        let p = DVec2::new(-t.sin() + 0.002 * i as f64, 0.002 * j as f64);
                        let mut wo = DVec3::new(p.x, p.y, (1.0 - p.length_squared()).sqrt());
                        if below {
                            wo = flip(wo);
                        }
                        let v = b.eval(wi, wo.as_vec3(), &ctx)[0] as f64 * wo.z.abs();
                        if v > best.0 {
                            best = (v, p);
                        }
                    }
                }
                let d = best.1 + DVec2::new(t.sin(), 0.0);
                assert!(d.length() < 1e-9, "{deg}° below {below}: peak off by {d}");
            }
        }
    }
}

//! `conductor` and `dielectric` with `q` (rms height, µm) and `sigma2` (σs², µm²): Gaussian rough
//! surfaces (plt-spec §4, Eqs. 27–31), also the wave form of `roughconductor`/`roughdielectric`.
//!
//! W = α·W_direct + (1 − α)·W_scat, α = exp(−(2 k q cos ϑi)²) (Davies' total integrated scatter with the
//! round-trip factor 2; k = k0·ηi on the light's side; `q` = 0 is smooth, α = 1).
//! - Direct: the mirror (and, for a dielectric, the Snell) delta with the Fresnel Mueller matrix at ϑi
//!   (x̂ = s). Refracted radiance carries (ηt/ηi)² (radiance transport; importance as in
//!   [`crate::TransportMode`]).
//! - Scattered reflection: the coherence Gaussian of Eq. 28 in h⊥ = k(ŝ⊥ + r̂⊥), as a density over r̂⊥
//!   renormalised over the propagating disk, times the Fresnel Mueller matrix about the wave half-vector
//!   ĥ ∝ ŝ + r̂.
//! - Scattered transmission (dielectric): the Gaussian in h⊥ = k0(ηi ŝ⊥ + ηt r̂⊥), centred on the
//!   *refracted* direction (not the mirrored reflected lobe), renormalised over the transmitted disk.
//!   Its energy is what scattered reflection leaves, (1 − ρ_R), ρ_R the scattered lobe's hemispherical
//!   reflectance (tabulated per interface at load over cos ϑi and the lobe width); its polarisation is
//!   the Fresnel transmission Mueller matrix about the refractive half-vector ĥ ∝ −(ηi ŝ + ηt r̂),
//!   normalised to m00 = 1. (Fresnel at the refractive half-vector alone would lose up to 30 % of the
//!   energy of wide lobes: steep implied facets; this split makes R + T = 1 exact for isotropic lobes.)
//! - Shape matrices: Eq. 20 with the deformations U from the Hessians of cos ϑo·|f_ss|², cos ϑo·|f_pp|²
//!   (reflection: in closed form, [`plt_beam::fresnel::half_vector_reflection_hessians`];
//!   transmission: finite differences, step [`HESSIAN_STEP`]); U = I for the delta lobes.
//!
//! The envelope (Eq. 31) replaces the incident coherence by σ²_min I: an isotropic Gaussian of variance
//! w = 1/σ²_min + 1/σs² per h component, i.e. standard deviation √w/k_out in r̂⊥ (for `kcorrelation`, a
//! mixture of them, [`super::envelope`]). It is sampled with plt-beam's square-truncated sampler on the
//! hero wavelength (the first), so `pdf` is that sampler's (sub-probability) density times the lobe
//! choice; all wavelengths are evaluated.
//!
//! `psd = kcorrelation` (Church–Takacs ABC, [`plt_beam::RoughSurface::k_correlation`]) is evaluated as a
//! gamma-weighted sum of Gaussian surfaces (exact closed forms per component), so everything above holds
//! per component; ρ_R is the components' mass-weighted mean.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `q` | float | 0 | rms height (µm); 0: smooth |
//! | `sigma2` | float | 1 | σs², squared correlation length (µm²) |
//! | `psd` | string | `gaussian` | surface spectrum: `gaussian` (Eq. 27) or `kcorrelation` (ABC) |
//! | `B` | float | 1 | `kcorrelation`: the knee length B (µm), p(ζ) ∝ (1 + B²ζ²)^(−(C+1)/2) |
//! | `C` | float | 2 | `kcorrelation`: the fall-off exponent C > 1 |
//! | (classical) | | | `material`, `eta`, `k`, `extEta` / `intIOR`, `extIOR`, `specularReflectance`, `specularTransmittance` |

use super::apply::{turn, Event, Events};
use super::coat_alphas::with_node_alphas;
use super::envelope::{gaussian_2d, mixture_reflectance, Envelope};
use super::last::Last;
use super::polarised::Polarised;
use super::{darken, WaveContext};
use crate::bsdf::conductor::ConductorIndex;
use crate::bsdf::dielectric::refraction_scale;
use crate::math::mirror;
use crate::texture::Texture;
use crate::{BsdfContext, BsdfFlags, BsdfSample, TransportMode};
use glam::{DVec2, DVec3, Vec2, Vec3};
use num_complex::Complex64;
use plt_beam::beam::Component;
use plt_beam::diffraction::{alpha_direct, xi_inverse_in_matter, LobeGeometry};
use plt_beam::disk::{gauss_legendre, gauss_legendre_nodes};
use plt_beam::fresnel::{half_vector_reflection_hessians, radiance_scale, Fresnel};
use plt_beam::fresnel_real::{conductor_reflectance, dielectric_fresnel, dielectric_reflectance};
use plt_beam::shape_matrix::{deformations, deformations_from_pbsdf_sp, offset_direction};
use plt_beam::{Beam, Frame, Mueller, PsdKind, RoughSurface};
use plt_spectrum::{SampledSpectrum, SampledWavelengths};
use std::f64::consts::TAU;
use std::sync::{Arc, OnceLock};

/// Finite-difference step (radians) of the pBSDF Hessians of Eq. 19.
pub const HESSIAN_STEP: f64 = 1e-3;

/// The material under the rough surface.
#[derive(Clone, Debug)]
pub enum Interface {
    /// η + iκ relative to the exterior, whose absolute index is `ext_eta`.
    Conductor { index: ConductorIndex, ext_eta: f64 },
    /// Absolute interior and exterior indices, with the scattered-reflectance tables of both sides.
    Dielectric {
        int_ior: f64,
        ext_ior: f64,
        rho: Arc<[ReflectanceTable; 2]>,
    },
}

#[derive(Clone, Debug)]
pub struct GaussianInterface {
    pub interface: Interface,
    pub surface: RoughSurface,
    /// σ²_min (m²) of the envelope.
    pub sigma2_min_m2: f64,
    pub specular_reflectance: Texture,
    pub specular_transmittance: Texture,
    /// A coat over a base ([`super::coated`]): only the interface's reflection (direct and scattered)
    /// belongs to this lobe; what it transmits is the base's business.
    pub reflect_only: bool,
}

/// Per-wavelength optics of one interaction, the light on the side of index `n_s`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Optics {
    pub k0: f64,
    /// Absolute index on the light's side.
    pub n_s: f64,
    /// Index of the other side relative to `n_s` (complex for conductors).
    pub eta: Complex64,
}

fn k0(lambda_nm: f32) -> f64 {
    TAU / (lambda_nm as f64 * 1e-9)
}

#[inline]
fn flip(v: DVec3) -> DVec3 {
    DVec3::new(v.x, v.y, -v.z)
}

impl GaussianInterface {
    fn is_dielectric(&self) -> bool {
        matches!(self.interface, Interface::Dielectric { .. })
    }

    /// (index on the side z > 0 ⇔ `above`, index of the other side), absolute.
    fn sides(&self, above: bool) -> (f64, f64) {
        match &self.interface {
            Interface::Conductor { ext_eta, .. } => (*ext_eta, f64::NAN),
            Interface::Dielectric {
                int_ior, ext_ior, ..
            } => {
                if above {
                    (*ext_ior, *int_ior)
                } else {
                    (*int_ior, *ext_ior)
                }
            }
        }
    }

    pub(super) fn optics<const N: usize>(
        &self,
        wl: &SampledWavelengths<N>,
        above: bool,
    ) -> [Optics; N] {
        let (n_s, n_o) = self.sides(above);
        let ck = match &self.interface {
            Interface::Conductor { index, .. } => Some(index.at(wl)),
            Interface::Dielectric { .. } => None,
        };
        std::array::from_fn(|i| Optics {
            k0: k0(wl.lambda(i)),
            n_s,
            eta: match &ck {
                Some((e, k)) => Complex64::new(e[i] as f64, k[i] as f64),
                None => Complex64::new(n_o / n_s, 0.0),
            },
        })
    }

    /// The first (hero) wavelength's k0 and light-side index, as [`Self::optics`] gives them, without
    /// the far side's index (`eta` is NaN): for callers that need only the wavelength in the medium
    /// (a conductor's index is two spectrum lookups per wavelength).
    pub(super) fn hero_wavenumber<const N: usize>(
        &self,
        wl: &SampledWavelengths<N>,
        above: bool,
    ) -> Optics {
        Optics {
            k0: k0(wl.lambda(0)),
            n_s: self.sides(above).0,
            eta: Complex64::new(f64::NAN, f64::NAN),
        }
    }

    /// Davies' direct fraction α = exp(−(2 k q cos ϑi)²) for light on the side of `o` (1 when smooth).
    pub(super) fn alpha(&self, o: &Optics, cos: f64) -> f64 {
        alpha_direct(o.k0 * o.n_s, self.surface.q_m(), cos)
    }

    /// A smooth dielectric's light-side index and relative index η for light on the side `above`
    /// (every wavelength's [`Optics::n_s`] and `eta.re`, bit for bit); None for a rough surface or
    /// a conductor. Where it holds, the delta lobes are the same at every wavelength, so the
    /// per-wavelength optics (a division for each wavenumber) need not be formed:
    /// [`Self::smooth_alpha`] is α and η gives the one Fresnel matrix.
    fn smooth_dielectric(&self, above: bool) -> Option<(f64, f64)> {
        if self.surface.q_m() > 0.0 || !self.is_dielectric() {
            return None;
        }
        let (n_s, n_o) = self.sides(above);
        Some((n_s, n_o / n_s))
    }

    /// [`Self::alpha`] of a smooth surface, the same at every wavelength: `alpha_direct` reads the
    /// wavenumber k₀(λ)·n_s of a smooth surface only for its finiteness, and k₀ is finite and
    /// positive at every sampled wavelength, so `n_s` stands in for it (1 for finite indices and
    /// cosines).
    fn smooth_alpha(&self, n_s: f64, cos: f64) -> f64 {
        debug_assert!(self.surface.q_m() <= 0.0);
        alpha_direct(n_s, self.surface.q_m(), cos)
    }

    /// The scattered lobe's envelope (Eq. 31) for outgoing wavenumber `k_out` about `centre` (r̂⊥):
    /// the mirror or Snell direction here, a grating order's direction in [`super::grating`].
    pub(super) fn envelope(&self, k_out: f64, centre: DVec2) -> Envelope<'_> {
        Envelope {
            surface: &self.surface,
            sigma2_min_m2: self.sigma2_min_m2,
            k_out,
            centre,
        }
    }

    /// The envelope of the scattered reflection for light from ŝ (tangent part `s_perp`).
    fn reflection_envelope(&self, o: &Optics, s_perp: DVec2) -> Envelope<'_> {
        self.envelope(o.k0 * o.n_s, -s_perp)
    }

    /// The envelope of the scattered transmission, centred on the refracted direction.
    fn transmission_envelope(&self, o: &Optics, s_perp: DVec2) -> Envelope<'_> {
        let n_r = o.n_s * o.eta.re;
        self.envelope(o.k0 * n_r, -s_perp * (o.n_s / n_r))
    }

    /// Unpolarised Fresnel reflectance at `cos` for these optics.
    pub(super) fn fresnel(&self, o: &Optics, cos: f64) -> f64 {
        if o.eta.im != 0.0 || !self.is_dielectric() {
            conductor_reflectance(cos, o.eta.re, o.eta.im)
        } else {
            dielectric_reflectance(cos, o.eta.re).0
        }
    }

    fn rho_table(&self, above: bool) -> Option<&ReflectanceTable> {
        match &self.interface {
            Interface::Dielectric { rho, .. } => Some(&rho[if above { 0 } else { 1 }]),
            Interface::Conductor { .. } => None,
        }
    }

    /// The smooth (scattered) envelope value for light from `s` to `r`, both local with s.z > 0 after
    /// the side flip, without the specular factors.
    fn lobe_scalar(
        &self,
        s: DVec3,
        r: DVec3,
        o: &Optics,
        above: bool,
        fresnel: &mut FresnelAt,
    ) -> f64 {
        if self.surface.q_m() <= 0.0 || s.z <= 0.0 || r.z == 0.0 {
            return 0.0;
        }
        let a = 1.0 - self.alpha(o, s.z);
        let s_perp = s.truncate();
        if r.z > 0.0 {
            let g = self.reflection_envelope(o, s_perp).density(r.truncate());
            let h = (s + r).normalize_or_zero();
            a * g * fresnel.of(self, o, s.dot(h).abs())
        } else {
            let Some(table) = self.rho_table(above).filter(|_| !self.reflect_only) else {
                return 0.0;
            };
            let g = self.transmission_envelope(o, s_perp).density(r.truncate());
            if !(g > 0.0) {
                return 0.0;
            }
            let rho = self.reflection_envelope(o, s_perp).reflectance(table, s.z);
            a * (1.0 - rho) * g
        }
    }

    /// Maps (wi, wo) of the classical conventions to (ŝ, r̂) and the side flag; dielectric light from
    /// below is flipped to the upper side.
    fn physical(&self, wi: Vec3, wo: Vec3, mode: TransportMode) -> (DVec3, DVec3, bool) {
        let (s, r) = match mode {
            TransportMode::Radiance => (wo.as_dvec3(), wi.as_dvec3()),
            TransportMode::Importance => (wi.as_dvec3(), wo.as_dvec3()),
        };
        if s.z < 0.0 && self.is_dielectric() {
            (flip(s), flip(r), false)
        } else {
            (s, r, true)
        }
    }

    fn spec<const N: usize>(
        &self,
        reflect: bool,
        uv: Vec2,
        wl: &SampledWavelengths<N>,
    ) -> SampledSpectrum<N> {
        if reflect {
            self.specular_reflectance.eval(uv, wl)
        } else {
            self.specular_transmittance.eval(uv, wl)
        }
    }

    pub fn eval<const N: usize>(
        &self,
        wi: Vec3,
        wo: Vec3,
        ctx: &BsdfContext<N>,
    ) -> SampledSpectrum<N> {
        let (s, r, above) = self.physical(wi, wo, ctx.mode);
        if s.z <= 0.0 || (r.z <= 0.0 && !self.is_dielectric()) {
            return SampledSpectrum::zero();
        }
        let opt = self.optics(ctx.wl, above);
        let mut f = SampledSpectrum::zero();
        let mut fresnel = FresnelAt::default();
        for (i, o) in opt.iter().enumerate() {
            f[i] = self.lobe_scalar(s, r, o, above, &mut fresnel) as f32;
        }
        f * self.spec(r.z > 0.0, ctx.uv, ctx.wl)
    }

    /// Lobe selection for a given `wi` (local, already on the upper side): (P(direct), P(scattered
    /// reflection | scattered)), and the optics of `wi`'s side — None for a smooth dielectric, whose
    /// choice does not read them ([`Self::smooth_dielectric`]; the caller forms them if it needs
    /// them).
    fn selection<const N: usize>(
        &self,
        wi: DVec3,
        above: bool,
        wl: &SampledWavelengths<N>,
    ) -> (f64, f64, Option<[Optics; N]>) {
        if self.smooth_dielectric(above).is_some() {
            // P(direct) is 1, and a smooth surface never takes the scattered branch: its reflection
            // share is not needed.
            return (1.0, 1.0, None);
        }
        let opt = self.optics(wl, above);
        let p_direct = if self.surface.q_m() <= 0.0 {
            1.0
        } else {
            opt.iter().map(|o| self.alpha(o, wi.z)).sum::<f64>() / N as f64
        };
        // A smooth surface never takes the scattered branch: its reflection share is not needed.
        let p_refl = match self
            .rho_table(above)
            .filter(|_| !self.reflect_only && p_direct < 1.0)
        {
            Some(t) => self
                .reflection_envelope(&opt[0], wi.truncate())
                .reflectance(t, wi.z)
                .clamp(0.05, 0.95),
            None => 1.0,
        };
        (p_direct, p_refl, Some(opt))
    }

    /// The envelope of the scattered lobe on the chosen side, for the hero wavelength.
    fn sampler(&self, wi: DVec3, o: &Optics, reflect: bool) -> Envelope<'_> {
        if reflect {
            self.reflection_envelope(o, wi.truncate())
        } else {
            self.transmission_envelope(o, wi.truncate())
        }
    }

    pub fn sample<const N: usize>(
        &self,
        wi: Vec3,
        u: f32,
        u2: Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        let diel = self.is_dielectric();
        if wi.z == 0.0 || (!diel && wi.z < 0.0) {
            return None;
        }
        let above = wi.z > 0.0;
        let w_up = if above {
            wi.as_dvec3()
        } else {
            flip(wi.as_dvec3())
        };
        let back = |v: DVec3| {
            if above {
                v.as_vec3()
            } else {
                flip(v).as_vec3()
            }
        };
        let (p_direct, p_refl, opt) = self.selection(w_up, above, ctx.wl);
        let opt = || opt.unwrap_or_else(|| self.optics(ctx.wl, above));
        let u = u as f64;
        if u < p_direct {
            let ud = u / p_direct;
            let cos = w_up.z;
            if !diel {
                let mut wt = SampledSpectrum::zero();
                for (i, o) in opt().iter().enumerate() {
                    wt[i] = (self.alpha(o, cos) * self.fresnel(o, cos) / p_direct) as f32;
                }
                let wt = wt * self.specular_reflectance.eval(ctx.uv, ctx.wl);
                let flags = BsdfFlags::REFLECTION;
                return BsdfSample::delta(mirror(wi), wt, p_direct as f32, flags, 1.0);
            }
            // (η as the optics hold it, `optics`'s n_o/n_s.)
            let (n_s, n_o) = self.sides(above);
            let eta = n_o / n_s;
            let (f, cos_t) = dielectric_reflectance(cos, eta);
            if self.reflect_only {
                // Only the mirror: its Fresnel factor is in the weight, not in the choice.
                let mut wt = SampledSpectrum::zero();
                for (i, o) in opt().iter().enumerate() {
                    wt[i] = (self.alpha(o, cos) * self.fresnel(o, cos) / p_direct) as f32;
                }
                let wt = wt * self.specular_reflectance.eval(ctx.uv, ctx.wl);
                let pdf = p_direct as f32;
                return BsdfSample::delta(mirror(wi), wt, pdf, BsdfFlags::REFLECTION, 1.0);
            }
            if ud < f {
                let mut wt = SampledSpectrum::zero();
                if self.smooth_dielectric(above).is_some() {
                    wt = SampledSpectrum::splat((self.smooth_alpha(n_s, cos) / p_direct) as f32);
                } else {
                    for (i, o) in opt().iter().enumerate() {
                        wt[i] = (self.alpha(o, cos) / p_direct) as f32;
                    }
                }
                let wt = wt * self.specular_reflectance.eval(ctx.uv, ctx.wl);
                let pdf = (p_direct * f) as f32;
                return BsdfSample::delta(mirror(wi), wt, pdf, BsdfFlags::REFLECTION, 1.0);
            }
            let wo_up = DVec3::new(-w_up.x / eta, -w_up.y / eta, cos_t);
            let mut wt = SampledSpectrum::zero();
            if self.surface.q_m() <= 0.0 {
                // Smooth: α is 1 on both sides (`alpha_direct`'s own shortcut), so the far side's
                // optics, which only α would read, are not needed.
                wt = SampledSpectrum::splat((1.0 / p_direct) as f32);
            } else {
                // α belongs to the light's side: wo's (the far side) for radiance, wi's for
                // importance.
                let (far, near) = (self.optics(ctx.wl, !above), opt());
                for i in 0..N {
                    let a = match ctx.mode {
                        TransportMode::Radiance => self.alpha(&far[i], cos_t.abs()),
                        TransportMode::Importance => self.alpha(&near[i], cos),
                    };
                    wt[i] = (a / p_direct) as f32;
                }
            }
            let eta_t = eta as f32;
            let wt = wt
                * self.specular_transmittance.eval(ctx.uv, ctx.wl)
                * refraction_scale(ctx.mode, eta_t);
            let pdf = (p_direct * (1.0 - f)) as f32;
            return BsdfSample::delta(back(wo_up), wt, pdf, BsdfFlags::TRANSMISSION, eta_t);
        }
        let opt = opt();
        let us = (u - p_direct) / (1.0 - p_direct);
        let reflect = us < p_refl;
        let u_pick = if reflect {
            us / p_refl
        } else {
            (us - p_refl) / (1.0 - p_refl)
        };
        let ds = self
            .sampler(w_up, &opt[0], reflect)
            .sample(u_pick, u2.as_dvec2(), !reflect)?;
        let wo = back(ds.dir);
        let f = self.eval(wi, wo, ctx);
        let pdf = self.pdf(wi, wo, ctx);
        let (flags, eta) = if reflect {
            (BsdfFlags::REFLECTION | BsdfFlags::GLOSSY, 1.0)
        } else {
            (
                BsdfFlags::TRANSMISSION | BsdfFlags::GLOSSY,
                opt[0].eta.re as f32,
            )
        };
        (pdf > 0.0).then(|| BsdfSample::smooth(wo, f, pdf, flags, eta))
    }

    pub fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
        let diel = self.is_dielectric();
        if wi.z == 0.0 || (!diel && (wi.z < 0.0 || wo.z <= 0.0)) || self.surface.q_m() <= 0.0 {
            return 0.0;
        }
        let above = wi.z > 0.0;
        let (w_up, o_up) = if above {
            (wi.as_dvec3(), wo.as_dvec3())
        } else {
            (flip(wi.as_dvec3()), flip(wo.as_dvec3()))
        };
        let (p_direct, p_refl, opt) = self.selection(w_up, above, ctx.wl);
        let opt = opt.unwrap_or_else(|| self.optics(ctx.wl, above));
        let reflect = o_up.z > 0.0;
        if self.reflect_only && !reflect {
            return 0.0;
        }
        let p_side = if reflect { p_refl } else { 1.0 - p_refl };
        let p =
            (1.0 - p_direct) * p_side * self.sampler(w_up, &opt[0], reflect).pdf(o_up, !reflect);
        if p.is_finite() {
            p as f32
        } else {
            0.0
        }
    }

    #[inline]
    pub fn flags(&self) -> BsdfFlags {
        let mut f = BsdfFlags::REFLECTION | BsdfFlags::DELTA;
        if self.is_dielectric() && !self.reflect_only {
            f = f | BsdfFlags::TRANSMISSION;
        }
        if self.surface.q_m() > 0.0 {
            f = f | BsdfFlags::GLOSSY;
        }
        f
    }

    /// The physical scalar value (see [`super::WaveBsdf::eval_scalar`]).
    pub fn eval_scalar<const N: usize>(
        &self,
        to_light: Vec3,
        to_sensor: Vec3,
        delta: bool,
        ctx: &WaveContext<N>,
    ) -> SampledSpectrum<N> {
        let (s, r, above) = self.physical(to_sensor, to_light, TransportMode::Radiance);
        if s.z <= 0.0 || r.z == 0.0 || (r.z < 0.0 && (!self.is_dielectric() || self.reflect_only)) {
            return SampledSpectrum::zero();
        }
        let opt = self.optics(ctx.wl, above);
        let reflect = r.z > 0.0;
        let mut f = SampledSpectrum::zero();
        // The Fresnel factor depends on the wavelength only through η (one for a dielectric).
        let mut fresnel = FresnelAt::default();
        for (i, o) in opt.iter().enumerate() {
            let v = if delta {
                let a = self.alpha(o, s.z);
                let fr = fresnel.of(self, o, s.z);
                if reflect {
                    a * fr / r.z
                } else {
                    a * (1.0 - fr) * o.eta.re * o.eta.re / r.z.abs()
                }
            } else {
                self.lobe_scalar(s, r, o, above, &mut fresnel)
            };
            f[i] = if v.is_finite() {
                v.max(0.0) as f32
            } else {
                0.0
            };
        }
        f * self.spec(reflect, ctx.uv, ctx.wl)
    }

    /// The full evaluation (see [`super::WaveBsdf::scatter_beams`]).
    pub fn scatter_beams<const N: usize>(
        &self,
        beams: &mut [Beam; N],
        s: DVec3,
        r: DVec3,
        delta: bool,
        ctx: &WaveContext<N>,
    ) {
        let Some((above, s, r)) = self.light_above(s, r) else {
            beams.iter_mut().for_each(darken);
            return;
        };
        let t = |v: DVec3| if above { v } else { turn(v) };
        let reflect = r.z > 0.0;
        let opt = self.optics(ctx.wl, above);
        let spec = self.spec(reflect, ctx.uv, ctx.wl);
        let mut shared = LobeShared::default();
        let mut direct = Last::default();
        for (i, b) in beams.iter_mut().enumerate() {
            b.frame = Frame::new(t(b.frame.x), t(b.frame.y), t(b.frame.z));
            let ev = shared.events.of(b, s, r);
            let ok = if delta {
                let o = &opt[i];
                let m = self.direct_mueller_shared(&mut direct, s, o, reflect);
                self.scatter_direct(b, s, r, o, m, &ev)
            } else {
                self.scatter_lobe(b, (s, r), &opt[i], above, &ev, &mut shared)
            };
            if ok {
                super::scale_beam(b, spec[i] as f64);
            } else {
                darken(b);
            }
            b.frame = Frame::new(t(b.frame.x), t(b.frame.y), t(b.frame.z));
        }
    }

    /// The full evaluation's geometry: whether the light comes from above, and ŝ, r̂ with the light
    /// above (light from below a dielectric: the frame turned by π about x̂, a proper rotation);
    /// None where nothing scatters.
    fn light_above(&self, s: DVec3, r: DVec3) -> Option<(bool, DVec3, DVec3)> {
        let above = s.z > 0.0;
        if s.z == 0.0 || r.z == 0.0 || (!self.is_dielectric() && (!above || r.z < 0.0)) {
            return None;
        }
        let (s, r) = if above { (s, r) } else { (turn(s), turn(r)) };
        (!self.reflect_only || r.z > 0.0).then_some((above, s, r))
    }

    /// [`Self::scatter_beams`] for polarised, coherence-blind light, returning the scalar value of
    /// [`Self::eval_scalar`]: the delta lobes directly, α·M_F(ϑi)/|cos θo| per wavelength, whose
    /// unpolarised value m00 is the scalar (at the f64 directions: `eval_scalar` takes the f32
    /// ones, 1e−7 apart); the scattered lobes through coherence-blind beams.
    pub fn scatter_polarised<const N: usize>(
        &self,
        light: &mut Polarised<N>,
        s: DVec3,
        r: DVec3,
        delta: bool,
        ctx: &WaveContext<N>,
    ) -> SampledSpectrum<N> {
        if !delta {
            return light.through_beams(ctx.wl, |beams| {
                self.scatter_beams(beams, s, r, false, ctx);
                self.eval_scalar(s.as_vec3(), r.as_vec3(), false, ctx)
            });
        }
        let Some((above, s, r)) = self.light_above(s, r) else {
            light.darken();
            return SampledSpectrum::zero();
        };
        let t = |v: DVec3| if above { v } else { turn(v) };
        let reflect = r.z > 0.0;
        let spec = self.spec(reflect, ctx.uv, ctx.wl);
        let frame = light.frame;
        let incident = Frame::new(t(frame.x), t(frame.y), t(frame.z));
        // M_F and α/|cos θo| per wavelength: a smooth dielectric's are one for all of them, else
        // M_F is kept while η is the same.
        let smooth = self.smooth_dielectric(above).map(|(n_s, eta)| {
            let m = self.direct_mueller(s, Complex64::new(eta, 0.0), reflect);
            (m, self.smooth_alpha(n_s, s.z) / r.z.abs())
        });
        let mut f = SampledSpectrum::zero();
        // The wavelengths share M_F while η does: it is applied as it is and the result scaled
        // (f is M_F's m00 times the same scale, as the scaled matrix's m00 is).
        let mut scale = |i: usize, m: &Mueller, a: f64| {
            let k = a * spec[i] as f64;
            let v = m.m(0, 0) * k;
            f[i] = if v.is_finite() {
                v.max(0.0) as f32
            } else {
                0.0
            };
            k
        };
        match &smooth {
            // Unpolarised light (all that reaches a smooth interface from emitters and diffuse
            // surfaces) through the one matrix: no rotation, M's first column.
            Some((m, a)) if light.is_unpolarised() && Polarised::<N>::unpolarised_through(m) => {
                let fo = Frame::sp_frame_out(s, r, incident.x);
                light.apply_unpolarised(fo, m, |i| scale(i, m, *a));
            }
            _ => {
                let ev = Event::of_frame(&incident, s, r);
                let opt = smooth.is_none().then(|| self.optics(ctx.wl, above));
                let mut direct = Last::default();
                light.apply_with(&ev, |i, st| {
                    let (m, a) = match (&smooth, &opt) {
                        (Some((m, a)), _) => (m, *a),
                        (None, Some(opt)) => {
                            let o = &opt[i];
                            let m = self.direct_mueller_shared(&mut direct, s, o, reflect);
                            (m, self.alpha(o, s.z) / r.z.abs())
                        }
                        (None, None) => unreachable!("a lobe that is not smooth has optics"),
                    };
                    let k = scale(i, m, a);
                    plt_beam::Stokes(m.apply(st).0 * k)
                });
            }
        }
        let fo = light.frame;
        light.frame = Frame::new(t(fo.x), t(fo.y), t(fo.z));
        f
    }

    /// The Fresnel coefficients at `cos` for these optics: a dielectric's (real η) in real
    /// arithmetic ([`dielectric_fresnel`], the complex form to rounding, 4.4e−16 at worst: tested
    /// there), a conductor's in complex arithmetic.
    fn fresnel_at(&self, eta: Complex64, cos: f64) -> Fresnel {
        if eta.im == 0.0 {
            dielectric_fresnel(cos, 1.0, eta.re)
        } else {
            Fresnel::new(cos, 1.0, eta)
        }
    }

    /// The delta lobes' Fresnel matrix M_F(ϑi) in the s/p frames (transmission with its radiance
    /// scale), which depends on the wavelength only through η.
    fn direct_mueller(&self, s: DVec3, eta: Complex64, reflect: bool) -> Mueller {
        let fr = self.fresnel_at(eta, s.z);
        if reflect {
            fr.reflection_mueller()
        } else {
            fr.transmission_mueller().scale(radiance_scale(1.0, eta.re))
        }
    }

    /// [`Self::direct_mueller`], kept in `last` for the following wavelengths: it depends on the
    /// wavelength only through η, so a dielectric without dispersion has one for all of them.
    fn direct_mueller_shared<'m>(
        &self,
        last: &'m mut Last<Complex64, Mueller>,
        s: DVec3,
        o: &Optics,
        reflect: bool,
    ) -> &'m Mueller {
        last.get_or(o.eta, || self.direct_mueller(s, o.eta, reflect))
    }

    /// The delta lobes: α·M_F(ϑi) (`m`, [`Self::direct_mueller`]) over |cos θo|.
    fn scatter_direct(
        &self,
        b: &mut Beam,
        s: DVec3,
        r: DVec3,
        o: &Optics,
        m: &Mueller,
        ev: &Event,
    ) -> bool {
        let k = self.alpha(o, s.z) / r.z.abs();
        let out = m.scale(k).apply(ev.incident_stokes(b));
        ev.finish(b, out, glam::DMat2::IDENTITY, glam::DMat2::IDENTITY);
        b.radiance().is_finite()
    }

    /// The Fresnel Mueller matrix about the wave half-vector for light from `s` into `r` (s/p frames),
    /// unnormalised (reflection or transmission).
    pub(super) fn half_vector_mueller(&self, s: DVec3, r: DVec3, o: &Optics) -> Mueller {
        if r.z > 0.0 {
            let h = (s + r).normalize_or_zero();
            self.fresnel_at(o.eta, s.dot(h).abs()).reflection_mueller()
        } else {
            let h = -(s + r * o.eta.re);
            let h = if h.z < 0.0 { -h } else { h }.normalize_or_zero();
            self.fresnel_at(o.eta, s.dot(h).abs())
                .transmission_mueller()
        }
    }

    /// (m00 + m10, m00 − m10) of `half_vector_mueller(s, r, o).scale(k)`, bit for bit, without
    /// building the matrix (the six evaluations of the Eq. 19 Hessians need only these).
    fn half_vector_sp(&self, s: DVec3, r: DVec3, o: &Optics, k: f64) -> (f64, f64) {
        if r.z > 0.0 {
            let h = (s + r).normalize_or_zero();
            self.fresnel_at(o.eta, s.dot(h).abs()).sp_sum_diff(false, k)
        } else {
            let h = -(s + r * o.eta.re);
            let h = if h.z < 0.0 { -h } else { h }.normalize_or_zero();
            self.fresnel_at(o.eta, s.dot(h).abs()).sp_sum_diff(true, k)
        }
    }

    /// M(ĥ) ([`Self::half_vector_mueller`]) and the deformations U of Eq. 18 for the lobe from `s`
    /// into `r` seen by a beam with event `ev`: what [`Self::scatter_lobe`] needs of the interface,
    /// which depends on the wavelength only through η.
    fn half_vector_terms(&self, s: DVec3, r: DVec3, o: &Optics, ev: &Event) -> HalfVectorTerms {
        let m_h = self.half_vector_mueller(s, r, o);
        // Reflection: the Hessians of Eq. 19 in closed form (finite differences where it does not
        // apply: refraction, or R's derivatives not finite).
        let closed = if r.z > 0.0 {
            half_vector_reflection_hessians(s, r, ev.fo.x, ev.fo.y, o.eta)
        } else {
            None
        };
        // (The shapes themselves are turned and mixed by `finish`: only U is needed here.)
        let u = match closed {
            Some(hess) => deformations(&m_h, || hess),
            None => deformations_from_pbsdf_sp(
                &m_h,
                |rho| {
                    let rr = offset_direction(r, ev.fo.x, ev.fo.y, rho);
                    self.half_vector_sp(s, rr, o, rr.z.abs())
                },
                HESSIAN_STEP,
            ),
        };
        HalfVectorTerms { m_h, u }
    }

    /// The scattered lobe: (1 − α)·M(ĥ)·[Eq. 16 bracket], shapes by Eq. 20.
    fn scatter_lobe(
        &self,
        b: &mut Beam,
        (s, r): (DVec3, DVec3),
        o: &Optics,
        above: bool,
        ev: &Event,
        shared: &mut LobeShared,
    ) -> bool {
        if self.surface.q_m() <= 0.0 {
            return false;
        }
        let reflect = r.z > 0.0;
        let n_r = if reflect { o.n_s } else { o.n_s * o.eta.re };
        let geom = if reflect {
            LobeGeometry::reflection(o.k0 * o.n_s, s.truncate())
        } else {
            LobeGeometry::transmission(o.k0, o.n_s, n_r, s.truncate())
        };
        let bracket =
            self.surface
                .scattered_lobe_stokes(b, &Frame::IDENTITY, &geom, r.truncate(), true);
        let key = ((o.eta.re.to_bits(), o.eta.im.to_bits()), ev.fo);
        let terms = shared
            .half
            .get_or(key, || self.half_vector_terms(s, r, o, ev));
        let m_h = &terms.m_h;
        let m = if reflect {
            *m_h
        } else {
            // Energy (1 − ρ_R), polarisation of the normalised transmission matrix.
            let xi = xi_inverse_in_matter(
                &b.shape_matrix_inverse(Component::Half),
                &b.frame,
                &Frame::IDENTITY,
            );
            // ρ_R of the reflection lobes of this coherence (isotropic equivalents).
            let k_in = o.k0 * o.n_s;
            let parts = self
                .surface
                .weighted()
                .map(|(w, g)| (w, equivalent_std(g.s_matrix(&xi), s.truncate(), k_in)));
            let m = s.truncate().length();
            let rho = self
                .rho_table(above)
                .map_or(0.0, |t| mixture_reflectance(t, s.z, m, parts));
            let t = m_h.m(0, 0);
            if !(t > 0.0) {
                return false;
            }
            m_h.scale((1.0 - rho) / t)
        };
        let a = 1.0 - self.alpha(o, s.z);
        let out = m.scale(a).apply(ev.rotate(bracket));
        let (u_x, u_y) = terms.u;
        shared.events.finish(ev, b, out, u_x, u_y);
        b.radiance().is_finite()
    }

    /// 1 − the hemispherical reflectance from above at `cos` (direct α F + scattered (1 − α) ρ_R,
    /// without `specularReflectance`) for scattered lobes of the given (weight, width in r̂⊥).
    pub(super) fn transmittance(&self, o: &Optics, cos: f64, parts: &[(f64, f64)]) -> f64 {
        self.transmittance_at(o, cos, parts, None, &mut FresnelAt::default())
    }

    /// [`Self::transmittance`] with `width`, the lobe-width axis of a single lobe
    /// ([`Self::single_lobe_axis`]) where the caller found it once for several angles: the same
    /// lookup ([`mixture_reflectance`] of one lobe is `lookup(cos, std)`), bit for bit, without its
    /// logarithm; F from `fresnel` (kept for the caller's other wavelengths at this `cos`).
    pub(super) fn transmittance_at(
        &self,
        o: &Optics,
        cos: f64,
        parts: &[(f64, f64)],
        width: Option<Axis>,
        fresnel: &mut FresnelAt,
    ) -> f64 {
        let cos = cos.abs().min(1.0);
        let a = self.alpha(o, cos);
        let scattered = match (&self.interface, width) {
            (Interface::Dielectric { rho, .. }, Some(w)) if self.surface.q_m() > 0.0 => {
                rho[0].lookup_axes(ReflectanceTable::cos_axis(cos), w)
            }
            (Interface::Dielectric { rho, .. }, _) if self.surface.q_m() > 0.0 => {
                let m = (1.0 - cos * cos).sqrt();
                mixture_reflectance(&rho[0], cos, m, parts.iter().copied())
            }
            _ => 0.0,
        };
        (1.0 - a * fresnel.of(self, o, cos) - (1.0 - a) * scattered).max(0.0)
    }

    /// [`Self::coat_mean_at`] finding the lobe-width axis itself (the tests' reference).
    #[cfg(test)]
    pub(super) fn coat_mean(&self, o: &Optics, parts: &[(f64, f64)]) -> f64 {
        self.coat_mean_at(o, parts, None)
    }

    /// The lobe-width axis of the ρ_R lookup for `parts` of a single lobe (None otherwise).
    pub(super) fn single_lobe_axis(parts: &[(f64, f64)]) -> Option<Axis> {
        match parts {
            [(_, std)] => Some(ReflectanceTable::std_axis(*std)),
            _ => None,
        }
    }

    /// ∫_0^1 T(μ) 2μ dμ for `parts` by the 16-point Gauss–Legendre rule of `coat_transmittance`:
    /// [`Self::transmittance`] at every node, with what depends only on the interface (F(μ) and the
    /// μ axis of the ρ_R lookup) taken from the table and the lobe-width axis found once for a single
    /// lobe (`width`, found by the caller as for [`Self::transmittance_at`], else here): the same
    /// numbers as calling it node by node (tested), at a third of the cost.
    pub(super) fn coat_mean_at(
        &self,
        o: &Optics,
        parts: &[(f64, f64)],
        width: Option<Axis>,
    ) -> f64 {
        let table = match &self.interface {
            Interface::Dielectric { rho, .. } if self.surface.q_m() > 0.0 => &rho[0],
            _ => return self.coat_mean_by_nodes(o, parts),
        };
        if table.eta != o.eta.re || o.eta.im != 0.0 || parts.len() != 1 {
            return self.coat_mean_by_nodes(o, parts);
        }
        let w = width.unwrap_or_else(|| ReflectanceTable::std_axis(parts[0].1));
        let rows = &table.tables().coat_rows;
        let (r0, r1) = (&rows[w.i], &rows[w.i + 1]);
        let nodes = &table.coat_nodes;
        // α at the nodes ([`Self::alpha`]) depends on the wavelength only: from the memo.
        let k_in = o.k0 * o.n_s;
        with_node_alphas(
            k_in,
            self.surface.q_m(),
            |i| nodes[i].mu,
            |alphas| {
                let mut sum = 0.0;
                for (k, n) in nodes.iter().enumerate() {
                    let a = alphas[k];
                    // lookup_axes(n.cos_axis, w) with the two cos-interpolated rows read from the table.
                    let scattered = r0[k] * (1.0 - w.t) + r1[k] * w.t;
                    let t = (1.0 - a * n.fresnel - (1.0 - a) * scattered).max(0.0);
                    sum += n.weight * (2.0 * n.mu * t);
                }
                sum
            },
        )
    }

    /// [`Self::coat_mean_at`] through a small per-thread memo keyed by every number it reads (the
    /// light's k0, n_s and η, q, the table's index, the one lobe's weight and width), so it returns
    /// exactly what `coat_mean` would: a path evaluates its coats' envelope several times at the
    /// same wavelengths (sampling, connections, the full evaluation's scalar), each time the same
    /// 16-node rule with its 16 exponentials. Only the table's single-lobe rule is kept.
    pub(super) fn coat_mean_memo(
        &self,
        o: &Optics,
        parts: &[(f64, f64)],
        width: Option<Axis>,
    ) -> f64 {
        let table_eta = match &self.interface {
            Interface::Dielectric { rho, .. } if self.surface.q_m() > 0.0 && parts.len() == 1 => {
                rho[0].eta
            }
            _ => return self.coat_mean_at(o, parts, width),
        };
        let key = [
            o.k0,
            o.n_s,
            o.eta.re,
            o.eta.im,
            self.surface.q_m(),
            table_eta,
            parts[0].0,
            parts[0].1,
        ]
        .map(f64::to_bits);
        let h = key
            .iter()
            .fold(0u64, |h, k| (h ^ k).wrapping_mul(0x9E37_79B9_7F4A_7C15));
        let slot = (h >> (64 - COAT_MEMO_BITS)) as usize;
        COAT_MEMO.with(|memo| {
            let e = memo[slot].get();
            if e.key == key {
                return e.mean;
            }
            let mean = self.coat_mean_at(o, parts, width);
            memo[slot].set(CoatMemo { key, mean });
            mean
        })
    }

    /// [`Self::coat_mean_at`] evaluated node by node.
    pub(super) fn coat_mean_by_nodes(&self, o: &Optics, parts: &[(f64, f64)]) -> f64 {
        gauss_legendre(0.0, 1.0, 16, |mu| {
            2.0 * mu * self.transmittance(o, mu, parts)
        })
    }

    /// What a coat passes to its base, per wavelength: (T(ϑi), T(ϑo), ∫T cos dω/π), T = 1 − the
    /// hemispherical reflectance from above. The lobe widths are the envelope's (`beams` = None:
    /// maximally incoherent light) or each beam's (its ½ component's, beams in the local frame, with
    /// ŝ⊥ of the light; the same width at every angle).
    pub fn coat_transmittance<const N: usize>(
        &self,
        beams: Option<(&[Beam; N], DVec2)>,
        cos_i: f64,
        cos_o: f64,
        wl: &SampledWavelengths<N>,
    ) -> [[f64; 3]; N] {
        let opt = self.optics(wl, true);
        let (mut f_i, mut f_o) = (FresnelAt::default(), FresnelAt::default());
        std::array::from_fn(|i| {
            let o = &opt[i];
            let k_in = o.k0 * o.n_s;
            let mut parts = [(0.0, 0.0); plt_beam::rough_surface::MAX_COMPONENTS];
            let mut n = 0;
            let xi = beams.map(|(b, s_perp)| {
                let xi = xi_inverse_in_matter(
                    &b[i].shape_matrix_inverse(Component::Half),
                    &b[i].frame,
                    &Frame::IDENTITY,
                );
                (xi, s_perp)
            });
            for (w, g) in self.surface.weighted().take(parts.len()) {
                let std = match &xi {
                    Some((xi, s_perp)) => equivalent_std(g.s_matrix(xi), *s_perp, k_in),
                    None => g.envelope_w(self.sigma2_min_m2).sqrt() / k_in,
                };
                parts[n] = (w, std);
                n += 1;
            }
            let parts = &parts[..n];
            // A single lobe's width axis (its logarithm) once for the three.
            let width = Self::single_lobe_axis(parts);
            // ∫_0^1 T(μ) 2μ dμ by 16-point Gauss–Legendre (T is smooth in μ); the envelope's (the
            // same lobe widths for every evaluation at this wavelength) from the memo.
            let mean = if beams.is_none() {
                self.coat_mean_memo(o, parts, width)
            } else {
                self.coat_mean_at(o, parts, width)
            };
            [
                self.transmittance_at(o, cos_i, parts, width, &mut f_i),
                self.transmittance_at(o, cos_o, parts, width, &mut f_o),
                mean,
            ]
        })
    }

    pub fn model_name(&self) -> &'static str {
        let kc = matches!(self.surface.kind(), PsdKind::KCorrelation { .. });
        match (&self.interface, self.surface.q_m() > 0.0, kc) {
            (Interface::Conductor { .. }, true, false) => "gaussian conductor",
            (Interface::Conductor { .. }, true, true) => "k-correlation conductor",
            (Interface::Conductor { .. }, false, _) => "smooth conductor",
            (Interface::Dielectric { .. }, true, false) => "gaussian dielectric",
            (Interface::Dielectric { .. }, true, true) => "k-correlation dielectric",
            (Interface::Dielectric { .. }, false, _) => "smooth dielectric",
        }
    }
}

/// F at one cosine ([`GaussianInterface::fresnel`]) for the wavelengths of one evaluation, kept
/// for the last index η (by its bits): an interface without dispersion finds it once for all of
/// them. Every call on one `FresnelAt` must pass the same cosine.
#[derive(Default)]
pub(super) struct FresnelAt(Last<(u64, u64), f64>);

impl FresnelAt {
    #[inline]
    pub(super) fn of(&mut self, gi: &GaussianInterface, o: &Optics, cos: f64) -> f64 {
        let key = (o.eta.re.to_bits(), o.eta.im.to_bits());
        *self.0.get_or(key, || gi.fresnel(o, cos))
    }
}

/// [`GaussianInterface::half_vector_terms`] for one index η and outgoing s/p frame.
#[derive(Clone, Copy, Debug)]
struct HalfVectorTerms {
    m_h: Mueller,
    u: (glam::DMat2, glam::DMat2),
}

/// What the scattered lobes of one vertex's beams share ([`GaussianInterface::scatter_beams`]): the
/// events and shape steps ([`Events`]), and the last [`HalfVectorTerms`] — the same for every
/// wavelength of an interface without dispersion (a dielectric, a coat), so found once, bit for bit.
#[derive(Default)]
struct LobeShared {
    events: Events,
    /// Kept for the bits of η and the event's outgoing frame (compared as [`Events`] compares frames).
    half: Last<((u64, u64), Frame), HalfVectorTerms>,
}

/// One entry of [`GaussianInterface::coat_mean_memo`]: the bits of its inputs and the result.
#[derive(Clone, Copy)]
struct CoatMemo {
    key: [u64; 8],
    mean: f64,
}

const COAT_MEMO_BITS: u32 = 6;

thread_local! {
    /// Direct-mapped by a hash of the key; an empty entry's key (all ones, NaN bits) matches no
    /// input of a coat's rule (k0 is finite).
    static COAT_MEMO: [std::cell::Cell<CoatMemo>; 1 << COAT_MEMO_BITS] = const {
        [const { std::cell::Cell::new(CoatMemo { key: [u64::MAX; 8], mean: 0.0 }) }; 1 << COAT_MEMO_BITS]
    };
}

/// The isotropic lobe width (in r̂⊥) standing in for the lobe of covariance `sm` (in h⊥) where only
/// an isotropic ρ_R is tabulated: its standard deviation along the plane of incidence (the direction
/// of ŝ⊥), across which the Fresnel factor and the disk's rim vary fastest; |S|^¼/k at normal
/// incidence. (The geometric mean over-weights the wide axis: with it, R + T of the projected,
/// cos²ϑ-anisotropic coherence of oblique light was off by 3 % at 75°.)
fn equivalent_std(sm: glam::DMat2, s_perp: DVec2, k: f64) -> f64 {
    let m = s_perp.length();
    if m > 1e-9 {
        let e = s_perp / m;
        e.dot(sm * e).max(0.0).sqrt() / k
    } else {
        sm.determinant().max(0.0).sqrt().sqrt() / k
    }
}

/// ρ_R(cos ϑi, std): the hemispherical reflectance of the scattered reflection lobe (an isotropic
/// Gaussian of standard deviation `std` in r̂⊥ about the mirror direction, renormalised over the disk,
/// times the unpolarised Fresnel reflectance about the half-vector) of one side of a dielectric.
///
/// The grid (1881 integrals of 3072 nodes, ≈ 1 G instructions) is built on its first lookup: only
/// rough interfaces read it, and a scene of smooth glass should not wait for it at every start.
#[derive(Clone, Debug)]
pub struct ReflectanceTable {
    /// Relative index of the far side.
    pub eta: f64,
    v: OnceLock<Tables>,
    /// The nodes of [`GaussianInterface::coat_transmittance`]'s 16-point rule over μ = cos ϑ with
    /// what does not depend on the light: the unpolarised Fresnel reflectance F(μ, η) and the μ axis of
    /// the lookup (bit for bit what the rule would compute at each node).
    coat_nodes: Box<[CoatNode; 16]>,
}

/// The tabulated grid of a [`ReflectanceTable`] and what the coat's rule reads from it.
#[derive(Clone, Debug)]
struct Tables {
    /// ρ_R, rows by lobe width.
    grid: Vec<f64>,
    /// Per lobe-width row j, the grid interpolated along cos ϑi at every coat node k (its
    /// `cos_axis`): the first stage of [`ReflectanceTable::lookup_axes`], bit for bit, so that the
    /// 16-node rule does one interpolation per node instead of three.
    coat_rows: Vec<[f64; 16]>,
}

/// One node of the coat's ∫T 2μ dμ rule (see [`ReflectanceTable::coat_nodes`]).
#[derive(Clone, Copy, Debug)]
struct CoatNode {
    mu: f64,
    weight: f64,
    fresnel: f64,
    cos_axis: Axis,
}

/// One axis of [`ReflectanceTable::lookup`]: the cell and the position in it.
#[derive(Clone, Copy, Debug)]
pub(super) struct Axis {
    i: usize,
    t: f64,
}

const RHO_COS: usize = 33;
const RHO_LN_MIN: f64 = -6.907_755_278_982_137; // ln 1e-3
const RHO_LN_STEP: f64 = 0.25;
const RHO_STD: usize = 57; // to ln 1e3

impl ReflectanceTable {
    /// The table of ρ_R for relative index `eta` (far side over light side); its grid is tabulated
    /// when first read.
    pub fn new(eta: f64) -> Self {
        let mut nodes = Vec::with_capacity(16);
        gauss_legendre_nodes(0.0, 1.0, 16, |mu, weight| {
            nodes.push(CoatNode {
                mu,
                weight,
                fresnel: dielectric_reflectance(mu.abs().min(1.0), eta).0,
                cos_axis: Self::cos_axis(mu.abs().min(1.0)),
            })
        });
        let coat_nodes = Box::new(std::array::from_fn(|k| nodes[k]));
        ReflectanceTable {
            eta,
            v: OnceLock::new(),
            coat_nodes,
        }
    }

    /// The grid of ρ_R, rows by lobe width: tabulated on the first call (rows in parallel, the
    /// same values whatever the thread count or the thread that gets here first).
    fn grid(&self) -> &[f64] {
        &self.tables().grid
    }

    /// The grid and the coat's rows, tabulated on the first call.
    fn tables(&self) -> &Tables {
        self.v.get_or_init(|| {
            use rayon::prelude::*;
            let eta = self.eta;
            let grid: Vec<f64> = (0..RHO_STD)
                .into_par_iter()
                .flat_map_iter(|j| {
                    let std = (RHO_LN_MIN + j as f64 * RHO_LN_STEP).exp();
                    (0..RHO_COS).map(move |i| {
                        let cos = i as f64 / (RHO_COS - 1) as f64;
                        Self::integrate(eta, cos, std)
                    })
                })
                .collect();
            let coat_rows = (0..RHO_STD)
                .map(|j| {
                    std::array::from_fn(|k| {
                        let Axis { i, t } = self.coat_nodes[k].cos_axis;
                        Self::along_cos(&grid, j, i, t)
                    })
                })
                .collect();
            Tables { grid, coat_rows }
        })
    }

    /// Row `j` of `grid` interpolated along cos ϑi in cell `i` at `t`.
    #[inline]
    fn along_cos(grid: &[f64], j: usize, i: usize, t: f64) -> f64 {
        let at = |i: usize| grid[j * RHO_COS + i];
        at(i) * (1.0 - t) + at(i + 1) * t
    }

    /// True once the grid has been tabulated (for tests).
    #[cfg(test)]
    pub(super) fn is_tabulated(&self) -> bool {
        self.v.get().is_some()
    }

    /// ∫ N(r⊥; −ŝ⊥, std²) F(ĥ) over the disk / the disk mass, by Gauss–Legendre × trapezoid in polar
    /// coordinates about the lobe centre (narrow lobes) or the disk centre (wide ones).
    pub fn integrate(eta: f64, cos: f64, std: f64) -> f64 {
        let cos = cos.clamp(1e-6, 1.0);
        let s = DVec3::new((1.0 - cos * cos).sqrt(), 0.0, cos);
        let c = -s.truncate();
        let narrow = 6.0 * std < 1.0;
        let (origin, radius) = if narrow {
            (c, 6.0 * std)
        } else {
            (DVec2::ZERO, 1.0)
        };
        const ANGLES: usize = 64;
        // One pass of the rule gives both integrals (Σ g·F and Σ g over the same nodes).
        let (mut num, mut den) = (0.0, 0.0);
        let angles: [(f64, f64); ANGLES] =
            std::array::from_fn(|a| (TAU * (a as f64 + 0.5) / ANGLES as f64).sin_cos());
        gauss_legendre_nodes(0.0, radius, 48, |rad, w| {
            for &(sn, cs) in &angles {
                let p = origin + DVec2::new(cs, sn) * rad;
                if p.length_squared() >= 1.0 {
                    continue;
                }
                let g = gaussian_2d(p - c, std) * rad * w;
                let r = DVec3::new(p.x, p.y, (1.0 - p.length_squared()).sqrt());
                let h = (s + r).normalize_or_zero();
                num += g * dielectric_reflectance(s.dot(h).abs(), eta).0;
                den += g;
            }
        });
        if den > 0.0 {
            (num / den).clamp(0.0, 1.0)
        } else {
            dielectric_reflectance(cos, eta).0
        }
    }

    /// Bilinear lookup (clamped to the table's range).
    pub fn lookup(&self, cos: f64, std: f64) -> f64 {
        self.lookup_axes(Self::cos_axis(cos), Self::std_axis(std))
    }

    /// The cos ϑi axis of [`Self::lookup`].
    pub(super) fn cos_axis(cos: f64) -> Axis {
        let fx = (cos.clamp(0.0, 1.0) * (RHO_COS - 1) as f64).min((RHO_COS - 1) as f64 - 1e-9);
        let i = fx as usize;
        Axis {
            i,
            t: fx - i as f64,
        }
    }

    /// The lobe-width axis of [`Self::lookup`].
    pub(super) fn std_axis(std: f64) -> Axis {
        let ln = if std > 0.0 { std.ln() } else { RHO_LN_MIN };
        let fy = ((ln - RHO_LN_MIN) / RHO_LN_STEP).clamp(0.0, (RHO_STD - 1) as f64 - 1e-9);
        let j = fy as usize;
        Axis {
            i: j,
            t: fy - j as f64,
        }
    }

    /// [`Self::lookup`] at axes found once for several lookups.
    pub(super) fn lookup_axes(&self, c: Axis, w: Axis) -> f64 {
        let (i, j, tx, ty) = (c.i, w.i, c.t, w.t);
        let v = self.grid();
        let a = Self::along_cos(v, j, i, tx);
        let b = Self::along_cos(v, j + 1, i, tx);
        a * (1.0 - ty) + b * ty
    }
}

#[cfg(test)]
mod table_tests {
    use super::*;

    /// The coat's rows are the first stage of `lookup_axes` at every node and lobe-width row, bit for
    /// bit, so the 16-node rule reading them gives the bilinear lookups' numbers exactly.
    #[test]
    fn coat_rows_are_the_lookup_at_the_nodes() {
        for eta in [1.5, 1.0 / 1.5, 2.4] {
            let t = ReflectanceTable::new(eta);
            let rows = &t.tables().coat_rows;
            assert_eq!(rows.len(), RHO_STD);
            for std in [1e-4, 1e-3, 0.0123, 0.3, 1.0, 7.0, 999.0, 2e3] {
                let w = ReflectanceTable::std_axis(std);
                for (k, n) in t.coat_nodes.iter().enumerate() {
                    let from_rows = rows[w.i][k] * (1.0 - w.t) + rows[w.i + 1][k] * w.t;
                    let direct = t.lookup_axes(n.cos_axis, w);
                    assert_eq!(
                        from_rows.to_bits(),
                        direct.to_bits(),
                        "η {eta} std {std} node {k}"
                    );
                }
            }
        }
    }
}

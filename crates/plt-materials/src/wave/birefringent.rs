//! `thindielectric` under `bdpt_plt` (every one, birefringent or not; see
//! [`crate::bsdf::thindielectric`] for the parameters): a thin slab with all internal reflections,
//! polarising as a real window pane does and, with Δn ≠ 0, a uniaxial retarder whose o/e routes
//! recombine with the light's own coherence ([`plt_beam::birefringent_slab`]).
//!
//! | lobe | full evaluation (beams) | envelope (scalar) |
//! |---|---|---|
//! | straight through (r̂ = −ŝ) | the slab's transmission Mueller matrix with γ↓, γ↑ from the beam | T′ = 1 − R′ |
//! | mirror | the slab's reflection Mueller matrix (the orders that crossed the slab are retarded too) | R′ = ½(R′_s + R′_p) |
//!
//! R′_{s,p} = 2R/(1 + R) is the incoherent sum of all internal reflections per s/p component, the
//! exact value for unpolarised light of the plain sheet; Mitsuba's (and the classical plugin's)
//! R + T²R/(1 − R²) with the unpolarised R is an approximation of it (equal at normal incidence, 0.152
//! vs 0.164 at 60° on glass 1.5). The envelope ignores the birefringence (its effect on unpolarised
//! light is a weak diattenuation of the faces in the o/e basis). Δn = 0 (or d = 0) is exactly the
//! plain sheet, also in the full evaluation.
//!
//! Per beam (its wavelength): the incident light is re-expressed in the slab frame (s, d̂ × s, d̂) of
//! [`plt_beam::birefringent_slab::slab_frame`]; each pass's γ is the beam's coherence Gaussian at that
//! pass's walk-off w: σ⊥ = 1/√(ŵᵀ Θ½⁻¹ ŵ) along ŵ (the conditional width, as [`super::thinfilm`]),
//! and its longitudinal σzz against the optical path difference. Transmitted light keeps its
//! direction and frame, reflected light leaves in the mirrored slab frame; shapes only change frame
//! (U = I, delta lobes).

use super::apply::Event;
use super::{darken, WaveContext};
use crate::bsdf::thindielectric::ThinDielectric;
use crate::math::mirror;
use crate::{BsdfContext, BsdfFlags, BsdfSample};
use glam::{DMat2, DVec3, Vec3};
use num_complex::Complex64;
use plt_beam::birefringent_slab::BulkPass;
use plt_beam::{Beam, Fresnel, Stokes};
use plt_spectrum::SampledSpectrum;

#[derive(Clone, Debug)]
pub struct WaveThinDielectric {
    pub sheet: ThinDielectric,
}

/// Which delta lobe maps ŝ to r̂.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Lobe {
    Reflect,
    Transmit,
}

fn lobe(s: Vec3, r: Vec3) -> Option<Lobe> {
    if (r + s).length_squared() < 1e-6 {
        Some(Lobe::Transmit)
    } else if s.z * r.z > 0.0 && (r - mirror(s)).length_squared() < 1e-6 {
        Some(Lobe::Reflect)
    } else {
        None
    }
}

fn gamma(b: &Beam, p: &BulkPass) -> f64 {
    p.gamma(b.coherence_width_along(p.walk_off), b.sigma_zz)
}

impl WaveThinDielectric {
    /// The envelope's reflectance ½(R′_s + R′_p) at |cos θ| (no dispersion: one value).
    pub fn reflectance(&self, cos: f32) -> f32 {
        let p = &self.sheet.slab;
        let f = Fresnel::new(cos.abs() as f64, p.ext_ior, Complex64::new(p.int_ior, 0.0));
        let (rs, rp) = f.reflectance();
        let sum = |r: f64| if r < 1.0 { 2.0 * r / (1.0 + r) } else { 1.0 };
        (0.5 * (sum(rs) + sum(rp))) as f32
    }

    pub fn sample<const N: usize>(
        &self,
        wi: Vec3,
        u: f32,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        if wi.z == 0.0 {
            return None;
        }
        let r = self.reflectance(wi.z);
        if u < r {
            let w = self.sheet.specular_reflectance.lookup(ctx);
            BsdfSample::delta(mirror(wi), w, r, BsdfFlags::REFLECTION, 1.0)
        } else {
            let w = self.sheet.specular_transmittance.lookup(ctx);
            BsdfSample::delta(-wi, w, 1.0 - r, BsdfFlags::TRANSMISSION, 1.0)
        }
    }

    pub fn flags(&self) -> BsdfFlags {
        BsdfFlags::DELTA | BsdfFlags::REFLECTION | BsdfFlags::TRANSMISSION
    }

    /// The physical scalar value (unpolarised light): R′/|cos θo| on the mirror, T′/|cos θo| straight
    /// through.
    pub fn eval_scalar<const N: usize>(
        &self,
        to_light: Vec3,
        to_sensor: Vec3,
        delta: bool,
        ctx: &WaveContext<N>,
    ) -> SampledSpectrum<N> {
        let c = to_sensor.z.abs();
        if !delta || !(c > 0.0) {
            return SampledSpectrum::zero();
        }
        let bctx = ctx.bsdf();
        let r = self.reflectance(to_light.z);
        match lobe(to_light, to_sensor) {
            Some(Lobe::Reflect) => self.sheet.specular_reflectance.lookup(&bctx) * (r / c),
            Some(Lobe::Transmit) => {
                self.sheet.specular_transmittance.lookup(&bctx) * ((1.0 - r) / c)
            }
            None => SampledSpectrum::zero(),
        }
    }

    pub fn scatter_beams<const N: usize>(
        &self,
        beams: &mut [Beam; N],
        s: DVec3,
        r: DVec3,
        delta: bool,
        ctx: &WaveContext<N>,
    ) {
        let c = r.z.abs();
        let which = lobe(s.as_vec3(), r.as_vec3());
        let (Some(which), true) = (which, delta && c > 0.0) else {
            beams.iter_mut().for_each(darken);
            return;
        };
        let spec = match which {
            Lobe::Reflect => self.sheet.specular_reflectance.eval(ctx.uv, ctx.wl),
            Lobe::Transmit => self.sheet.specular_transmittance.eval(ctx.uv, ctx.wl),
        };
        let slab = self.sheet.slab.at(ctx.uv);
        for (i, b) in beams.iter_mut().enumerate() {
            let o = slab.optics(-s, b.lambda_m);
            let g = [gamma(b, &o.down), gamma(b, &o.up)];
            let (m, fo) = match which {
                Lobe::Reflect => (o.reflection_mueller(g), o.frame_reflected),
                Lobe::Transmit => (o.transmission_mueller(g), o.frame),
            };
            let ev = Event {
                fi: o.frame,
                fo,
                phi: b.frame.rotation_angle_to(&o.frame),
            };
            let out = m.apply(ev.incident_stokes(b));
            ev.finish(
                b,
                Stokes(out.0 * (spec[i] as f64 / c)),
                DMat2::IDENTITY,
                DMat2::IDENTITY,
            );
            if !(b.radiance() >= 0.0 && b.radiance().is_finite()) {
                darken(b);
            }
        }
    }

    /// Unused by the envelope (pure deltas): kept for the uniform interface.
    pub fn eval<const N: usize>(&self, _: Vec3, _: Vec3, _: &BsdfContext<N>) -> SampledSpectrum<N> {
        SampledSpectrum::zero()
    }

    pub fn pdf(&self, _: Vec3, _: Vec3) -> f32 {
        0.0
    }

    pub fn model_name(&self) -> &'static str {
        if self.sheet.slab.is_plain() {
            "thin dielectric sheet (all internal reflections, polarising)"
        } else {
            "thin birefringent slab (o/e routes with the light's coherence, all internal reflections)"
        }
    }

    /// The `plt check` line: the model and its parameters.
    pub fn describe(&self) -> String {
        let p = &self.sheet.slab;
        let (lo, hi) = p.birefringence.range();
        let (lo, hi) = (
            lo as f64 * p.birefringence_scale,
            hi as f64 * p.birefringence_scale,
        );
        let dn = if lo == hi {
            format!("{lo:.5}")
        } else {
            format!("{lo:.5}…{hi:.5} (textured)")
        };
        format!(
            "{}, n_o = {:.4} in {:.4}, Δn = {dn}, d = {:.4e} m, optic axis ({:.3}, {:.3}, {:.3})",
            self.model_name(),
            p.int_ior,
            p.ext_ior,
            p.thickness_m,
            p.axis.x,
            p.axis.y,
            p.axis.z
        )
    }
}

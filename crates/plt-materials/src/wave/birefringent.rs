//! `thindielectric` under `bdpt_plt` (every one, birefringent or not; see
//! [`crate::bsdf::thindielectric`] for the parameters): a thin slab with all internal reflections,
//! polarising as a real window pane does and, with Δn ≠ 0, a uniaxial retarder whose o/e routes
//! recombine with the light's own coherence ([`plt_beam::birefringent_slab`]).
//!
//! | lobe | full evaluation (beams) | envelope (scalar) |
//! |---|---|---|
//! | straight through (r̂ = −ŝ) | α × the slab's transmission Mueller matrix with γ↓, γ↑ from the beam | α T′, T′ = 1 − R′ |
//! | mirror | α × the slab's reflection Mueller matrix (the orders that crossed the slab are retarded too) | α R′, R′ = ½(R′_s + R′_p) |
//! | rough faces (q > 0): glossy about the mirror and about −ŝ | (1 − α) × the beam's coherence lobe × the slab tilted to the facet ĥ ([`super::birefringent_rough`]) | (1 − α) g R′(ĥ), (1 − α) g (1 − R′(ĥ)), g the σ²_min lobe ([`crate::bsdf::thindielectric_rough`]) |
//!
//! α = exp(−(2 k q cos ϑi)²), k = 2π n₁/λ, is 1 for smooth faces (q = 0), which are the smooth slab
//! bit for bit.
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

use super::apply::{Event, Turns};
use super::{darken, WaveContext};
use crate::bsdf::thindielectric::ThinDielectric;
use crate::math::mirror;
use crate::{BsdfContext, BsdfFlags, BsdfSample};
use glam::{DMat2, DVec3, Vec3};
use plt_beam::birefringent_slab::BulkPass;
use plt_beam::fresnel_real::dielectric_reflectance_sp;
use plt_beam::shape_matrix::inverse_spd;
use plt_beam::{Beam, Stokes};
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

/// [γ↓, γ↑]: each pass's cross coherence for the beam, from one inverse of its shape; 1 for passes
/// that do not split, and γ↑ = γ↓ when both passes shear and delay alike (the optic axis in the
/// slab's plane, where the reflected pass is the mirror image of the first).
/// `inverse` keeps θ½ and its inverse_spd from the previous beam (the beams share θ until a
/// deforming lobe), so that each is inverted once.
fn gammas(
    b: &Beam,
    down: &BulkPass,
    up: &BulkPass,
    inverse: &mut Option<(DMat2, DMat2)>,
) -> [f64; 2] {
    if !down.split && !up.split {
        return [1.0; 2];
    }
    let half = b.theta_half();
    let inv = match *inverse {
        Some((t, i)) if t == half => i,
        _ => {
            let i = inverse_spd(half);
            *inverse = Some((half, i));
            i
        }
    };
    let same = down.walk_off == up.walk_off && down.opd_m == up.opd_m;
    if same {
        let [e] = b.transverse_exponents_with([down.walk_off], inv);
        let g = down.gamma_of_squared(e, b.sigma_zz);
        return [g, if up.split { g } else { 1.0 }];
    }
    let [ed, eu] = b.transverse_exponents_with([down.walk_off, up.walk_off], inv);
    [
        down.gamma_of_squared(ed, b.sigma_zz),
        up.gamma_of_squared(eu, b.sigma_zz),
    ]
}

impl WaveThinDielectric {
    /// (R′_s, R′_p) of the plain sheet at |cos θ|: the incoherent sums 2R/(1 + R) per component.
    pub fn reflectance_sp(&self, cos: f64) -> (f64, f64) {
        let p = &self.sheet.slab;
        let (rs, rp) = dielectric_reflectance_sp(cos.abs(), p.ext_ior, p.int_ior);
        let sum = |r: f64| if r < 1.0 { 2.0 * r / (1.0 + r) } else { 1.0 };
        (sum(rs), sum(rp))
    }

    /// ½(R′_s + R′_p) at |cos θ| in f64 (the rough faces' split).
    fn refl(&self) -> impl Fn(f64) -> f64 + '_ {
        |c: f64| {
            let (s, p) = self.reflectance_sp(c);
            0.5 * (s + p)
        }
    }

    fn spec(&self) -> [&crate::texture::Texture; 2] {
        [
            &self.sheet.specular_reflectance,
            &self.sheet.specular_transmittance,
        ]
    }

    /// The envelope's reflectance ½(R′_s + R′_p) at |cos θ| (no dispersion: one value).
    pub fn reflectance(&self, cos: f32) -> f32 {
        let (rs, rp) = self.reflectance_sp(cos as f64);
        (0.5 * (rs + rp)) as f32
    }

    pub fn sample<const N: usize>(
        &self,
        wi: Vec3,
        u: f32,
        u2: glam::Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        if let Some(f) = &self.sheet.rough {
            return f.sample(wi, u, u2, ctx, &self.refl(), self.spec());
        }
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
        let f = BsdfFlags::DELTA | BsdfFlags::REFLECTION | BsdfFlags::TRANSMISSION;
        if self.sheet.rough.is_some() {
            f | BsdfFlags::GLOSSY
        } else {
            f
        }
    }

    /// The physical scalar value (unpolarised light): α R′/|cos θo| on the mirror, α T′/|cos θo|
    /// straight through (α = 1 for smooth faces); the rough faces' lobes for `delta` = false.
    pub fn eval_scalar<const N: usize>(
        &self,
        to_light: Vec3,
        to_sensor: Vec3,
        delta: bool,
        ctx: &WaveContext<N>,
    ) -> SampledSpectrum<N> {
        let c = to_sensor.z.abs();
        if !delta {
            let Some(f) = &self.sheet.rough else {
                return SampledSpectrum::zero();
            };
            let (s, r) = (to_light.as_dvec3(), to_sensor.as_dvec3());
            let mut v = SampledSpectrum::zero();
            for i in 0..N {
                let l = ctx.wl.lambda(i) as f64 * 1e-9;
                v[i] = f.lobe_value(l, s, r, &self.refl()) as f32;
            }
            let same = (s.z < 0.0) == (r.z < 0.0);
            return v * self.spec()[if same { 0 } else { 1 }].eval(ctx.uv, ctx.wl);
        }
        if !(c > 0.0) {
            return SampledSpectrum::zero();
        }
        let bctx = ctx.bsdf();
        let r = self.reflectance(to_light.z);
        let v = match lobe(to_light, to_sensor) {
            Some(Lobe::Reflect) => self.sheet.specular_reflectance.lookup(&bctx) * (r / c),
            Some(Lobe::Transmit) => {
                self.sheet.specular_transmittance.lookup(&bctx) * ((1.0 - r) / c)
            }
            None => SampledSpectrum::zero(),
        };
        match &self.sheet.rough {
            Some(f) => {
                let mut a = SampledSpectrum::zero();
                for i in 0..N {
                    let l = ctx.wl.lambda(i) as f64 * 1e-9;
                    a[i] = f.alpha(l, to_light.z as f64) as f32;
                }
                v * a
            }
            None => v,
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
        if !delta {
            match &self.sheet.rough {
                Some(f) => super::birefringent_rough::scatter_lobes(self, f, beams, s, r, ctx),
                None => beams.iter_mut().for_each(darken),
            }
            return;
        }
        let c = r.z.abs();
        let which = lobe(s.as_vec3(), r.as_vec3());
        let (Some(which), true) = (which, c > 0.0) else {
            beams.iter_mut().for_each(darken);
            return;
        };
        let spec = match which {
            Lobe::Reflect => self.sheet.specular_reflectance.eval(ctx.uv, ctx.wl),
            Lobe::Transmit => self.sheet.specular_transmittance.eval(ctx.uv, ctx.wl),
        };
        // Frames, faces and routes are the same for every beam: only the e phases are per wavelength.
        let along = self.sheet.slab.at(ctx.uv).direction(-s);
        let (down, up) = along.passes();
        // The beams of a walk share their frame, and with it the event (bit for bit).
        let mut last: Option<(plt_beam::Frame, Event)> = None;
        let mut inverse = None;
        let mut turns = Turns::default();
        for (i, b) in beams.iter_mut().enumerate() {
            let g = gammas(b, down, up, &mut inverse);
            let fo = match which {
                Lobe::Reflect => *along.frame_reflected(),
                Lobe::Transmit => *along.frame(),
            };
            let ev = match &last {
                Some((f, e)) if *f == b.frame => *e,
                _ => {
                    let e = Event::between(&b.frame, *along.frame(), fo);
                    last = Some((b.frame, e));
                    e
                }
            };
            let s_in = ev.incident_stokes(b);
            let out = match which {
                Lobe::Reflect => along.reflection_stokes(b.lambda_m, g, s_in),
                Lobe::Transmit => along.transmission_stokes(b.lambda_m, g, s_in),
            };
            // α of the smooth part (1 exactly for smooth faces, so q = 0 is the smooth slab bit for bit).
            let a = self
                .sheet
                .rough
                .as_ref()
                .map_or(1.0, |f| f.alpha(b.lambda_m, s.z));
            turns.finish(&ev, b, Stokes(out.0 * (spec[i] as f64 * a / c)));
            if !(b.radiance() >= 0.0 && b.radiance().is_finite()) {
                darken(b);
            }
        }
    }

    /// The envelope of the rough faces' lobes (0 for smooth faces: pure deltas).
    pub fn eval<const N: usize>(
        &self,
        wi: Vec3,
        wo: Vec3,
        ctx: &BsdfContext<N>,
    ) -> SampledSpectrum<N> {
        match &self.sheet.rough {
            Some(f) => f.eval(wi, wo, ctx, &self.refl(), self.spec()),
            None => SampledSpectrum::zero(),
        }
    }

    pub fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
        match &self.sheet.rough {
            Some(f) => f.pdf(wi, wo, ctx.wl, &self.refl()),
            None => 0.0,
        }
    }

    pub fn model_name(&self) -> &'static str {
        match (self.sheet.slab.is_plain(), self.sheet.rough.is_some()) {
            (true, false) => "thin dielectric sheet (all internal reflections, polarising)",
            (false, false) => {
                "thin birefringent slab (o/e routes with the light's coherence, all internal reflections)"
            }
            (true, true) => "thin dielectric sheet with Gaussian-rough faces (specular part α, scattered reflected and transmitted lobes)",
            (false, true) => "thin birefringent slab with Gaussian-rough faces (specular part α with the o/e routes, scattered reflected and transmitted lobes)",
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
        let rough = match &self.sheet.rough {
            Some(f) => {
                let (q, s2) = f
                    .surface
                    .as_gaussian()
                    .map_or((0.0, 0.0), |g| (g.q_m, g.sigma_s2_m2));
                format!(", faces q = {:.4} µm, σs² = {:.4} µm²", q * 1e6, s2 * 1e12)
            }
            None => String::new(),
        };
        format!(
            "{}, n_o = {:.4} in {:.4}, Δn = {dn}, d = {:.4e} m, optic axis ({:.3}, {:.3}, {:.3}){rough}",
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

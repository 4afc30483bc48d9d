//! `grating` under `bdpt_plt` (plt-spec §6): every propagating order n, |n| ≤ N, of a sinusoidal phase
//! grating on a smooth base, as a lobe broadened by the incident coherence (Eq. 15 with the grating's
//! PSD, a comb of deltas at h⊥ = n (2π/Λ) ĝ: the coherence Gaussian centred on each order). Directions
//! and efficiencies: [`super::grating_orders`].
//!
//! - Full evaluation ([`WaveGrating::scatter_beams`]): per beam and order, the lobe of covariance
//!   S = [Ξ⁻¹]_tangent (the beam's own coherence, §4; no roughness term) in h⊥ = k(ŝ⊥ + r̂⊥) − n(2π/Λ)ĝ,
//!   a density over r̂⊥ renormalised over the propagating disk, in the bracket of Eq. 16 (each shape
//!   component, the D½ clamp; [`plt_beam::diffraction::bracket_stokes`]), times the order's efficiency;
//!   the orders summed, then the base's Fresnel Mueller matrix about the wave half-vector ĥ ∝ ŝ + r̂ in
//!   the s/p frames (x̂ = s), as for a Gaussian surface's scattered lobe. Shapes: U = I (§5).
//! - Envelope (maximally incoherent, S = I/σ²_min): Σ_n efficiency_n × N(r̂⊥ − c_n; s²)/mass_n × F(ĥ),
//!   s = 1/(k σ_min) (≈ 4–9: the lobes overlap into one broad lobe), F the base's unpolarised Fresnel
//!   reflectance at ĥ, times `specularReflectance`. Sampled on the hero wavelength: an order n with
//!   probability w·η_n/Σ η + (1 − w)/M (w = `lobesSamplingWeight`, M the propagating orders), then
//!   plt-beam's square-truncated sampler of its σ²_min Gaussian; the pdf sums every order's
//!   (sub-probability) density with its selection probability, since the lobes overlap. The centres
//!   are computed with `wi` as ŝ in both transport modes: the set {−ŝ⊥ + nΔĝ} is the same from either
//!   end, since the orders ±n come in pairs.
//! - No delta lobes: the orders are smooth at every wavelength, so a path through a grating keeps its
//!   secondary wavelengths. One-sided (light from above; a dielectric base reflects only).

use super::apply::Events;
use super::envelope::gaussian_2d;
use super::gaussian::{GaussianInterface, Optics};
use super::grating_orders::{grating_axis, Orders};
use super::{darken, disk_table::isotropic_disk_mass, WaveContext};
use crate::bsdf::grating::{Efficiencies, GratingParams};
use crate::{BsdfContext, BsdfFlags, BsdfSample, TransportMode};
use glam::{DMat2, DVec2, DVec3, Vec2, Vec3};
use plt_beam::diffraction::{bracket_stokes, unit_gaussian, xi_inverse_in_matter, LobeGeometry};
use plt_beam::shape_matrix::symmetrise;
use plt_beam::{Beam, Component, EnvelopeSampler, Frame, Stokes};
use plt_spectrum::SampledSpectrum;

#[derive(Clone, Debug)]
pub struct WaveGrating {
    /// The smooth base: its optics, Fresnel matrices and `specularReflectance`.
    pub base: GaussianInterface,
    pub params: GratingParams,
    /// σ²_min (m²) of the envelope.
    pub sigma2_min_m2: f64,
}

fn lambda_m(o: &Optics) -> f64 {
    std::f64::consts::TAU / o.k0
}

impl WaveGrating {
    fn orders(&self, s: DVec3, g: DVec2, o: &Optics) -> Orders {
        Orders::new(&self.params, s, g, lambda_m(o), o.n_s)
    }

    /// The envelope lobes' standard deviation in r̂⊥: 1/(k σ_min).
    fn envelope_std(&self, o: &Optics) -> f64 {
        1.0 / (o.k0 * o.n_s * self.sigma2_min_m2.max(1e-300).sqrt())
    }

    /// The envelope value for light from `s` into `r` (both above), without `specularReflectance`.
    fn envelope(&self, s: DVec3, r: DVec3, g: DVec2, o: &Optics) -> f64 {
        if !(s.z > 0.0 && r.z > 0.0) {
            return 0.0;
        }
        let std = self.envelope_std(o);
        let r_perp = r.truncate();
        let lobes: f64 = self
            .orders(s, g, o)
            .as_slice()
            .iter()
            .filter(|ord| ord.efficiency > 0.0)
            .map(|ord| {
                let mass = isotropic_disk_mass(ord.centre.length(), std);
                if mass > 0.0 {
                    ord.efficiency * gaussian_2d(r_perp - ord.centre, std) / mass
                } else {
                    0.0
                }
            })
            .sum();
        let h = (s + r).normalize_or_zero();
        let v = lobes * self.base.fresnel(o, s.dot(h).abs());
        if v.is_finite() {
            v.max(0.0)
        } else {
            0.0
        }
    }

    fn envelope_spectrum<const N: usize>(
        &self,
        s: DVec3,
        r: DVec3,
        uv: Vec2,
        wl: &plt_spectrum::SampledWavelengths<N>,
    ) -> SampledSpectrum<N> {
        if !(s.z > 0.0 && r.z > 0.0) {
            return SampledSpectrum::zero();
        }
        let g = grating_axis(self.params.kind, uv);
        let opt = self.base.optics(wl, true);
        let mut f = SampledSpectrum::zero();
        for (i, o) in opt.iter().enumerate() {
            f[i] = self.envelope(s, r, g, o) as f32;
        }
        f * self.base.specular_reflectance.eval(uv, wl)
    }

    pub fn eval<const N: usize>(
        &self,
        wi: Vec3,
        wo: Vec3,
        ctx: &BsdfContext<N>,
    ) -> SampledSpectrum<N> {
        let (s, r) = match ctx.mode {
            TransportMode::Radiance => (wo, wi),
            TransportMode::Importance => (wi, wo),
        };
        self.envelope_spectrum(s.as_dvec3(), r.as_dvec3(), ctx.uv, ctx.wl)
    }

    /// The orders seen from `wi` on the hero wavelength, and its envelope width.
    fn hero<const N: usize>(&self, wi: Vec3, ctx: &BsdfContext<N>) -> (Orders, f64) {
        let g = grating_axis(self.params.kind, ctx.uv);
        let o = self.base.hero_wavenumber(ctx.wl, true); // orders and widths need k0, n_s only
        (self.orders(wi.as_dvec3(), g, &o), self.envelope_std(&o))
    }

    pub fn sample<const N: usize>(
        &self,
        wi: Vec3,
        u: f32,
        u2: Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        if !(wi.z > 0.0) {
            return None;
        }
        let (orders, std) = self.hero(wi, ctx);
        let u = u as f64;
        let mut acc = 0.0;
        let mut chosen = None;
        for (ord, p) in orders.selection(self.params.sampling_weight) {
            chosen = Some(ord.centre);
            acc += p;
            if u < acc {
                break;
            }
        }
        let ds = EnvelopeSampler::new(chosen?, std, false).sample(u2.as_dvec2())?;
        let wo = ds.dir.as_vec3();
        if !(wo.z > 0.0) {
            return None;
        }
        let pdf = self.pdf(wi, wo, ctx);
        let f = self.eval(wi, wo, ctx);
        let flags = BsdfFlags::REFLECTION | BsdfFlags::GLOSSY;
        (pdf > 0.0).then(|| BsdfSample::smooth(wo, f, pdf, flags, 1.0))
    }

    pub fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
        if !(wi.z > 0.0 && wo.z > 0.0) {
            return 0.0;
        }
        let (orders, std) = self.hero(wi, ctx);
        let dir = wo.as_dvec3();
        let p: f64 = orders
            .selection(self.params.sampling_weight)
            .map(|(ord, p)| p * EnvelopeSampler::new(ord.centre, std, false).pdf(dir))
            .sum();
        if p.is_finite() {
            p as f32
        } else {
            0.0
        }
    }

    pub fn flags(&self) -> BsdfFlags {
        BsdfFlags::REFLECTION | BsdfFlags::GLOSSY
    }

    /// The physical scalar value (see [`super::WaveBsdf::eval_scalar`]): the envelope; no delta lobes.
    pub fn eval_scalar<const N: usize>(
        &self,
        to_light: Vec3,
        to_sensor: Vec3,
        delta: bool,
        ctx: &WaveContext<N>,
    ) -> SampledSpectrum<N> {
        if delta {
            return SampledSpectrum::zero();
        }
        self.envelope_spectrum(to_light.as_dvec3(), to_sensor.as_dvec3(), ctx.uv, ctx.wl)
    }

    /// The full evaluation (see [`super::WaveBsdf::scatter_beams`] and the module doc).
    pub fn scatter_beams<const N: usize>(
        &self,
        beams: &mut [Beam; N],
        s: DVec3,
        r: DVec3,
        delta: bool,
        ctx: &WaveContext<N>,
    ) {
        if delta || !(s.z > 0.0 && r.z > 0.0) {
            beams.iter_mut().for_each(darken);
            return;
        }
        let g = grating_axis(self.params.kind, ctx.uv);
        let opt = self.base.optics(ctx.wl, true);
        let spec = self.base.specular_reflectance.eval(ctx.uv, ctx.wl);
        let mut events = Events::default();
        for (i, b) in beams.iter_mut().enumerate() {
            let o = &opt[i];
            let lobes = self.lobes_stokes(b, s, r, g, o);
            let ev = events.of(b, s, r);
            let m = self.base.half_vector_mueller(s, r, o);
            let out = m.apply(lobes.rotated(ev.phi));
            ev.finish(b, out, DMat2::IDENTITY, DMat2::IDENTITY);
            if b.radiance().is_finite() {
                super::scale_beam(b, spec[i] as f64);
            } else {
                darken(b);
            }
        }
    }

    /// Σ_n efficiency_n × the Eq. 16 bracket of order n's coherence lobe at r̂, in the incident
    /// beam frame.
    fn lobes_stokes(&self, b: &Beam, s: DVec3, r: DVec3, g: DVec2, o: &Optics) -> Stokes {
        // S = [Ξ⁻¹]_tangent per shape component (matter frame = the local frame).
        let tangent = |c: Component| {
            let xi = xi_inverse_in_matter(&b.shape_matrix_inverse(c), &b.frame, &Frame::IDENTITY);
            symmetrise(DMat2::from_cols(xi.x_axis.truncate(), xi.y_axis.truncate()))
        };
        let sm = [
            tangent(Component::X),
            tangent(Component::Y),
            tangent(Component::Half),
        ];
        let k = o.k0 * o.n_s;
        let r_perp = r.truncate();
        let mut acc = glam::DVec4::ZERO;
        for ord in self.orders(s, g, o).as_slice() {
            if !(ord.efficiency > 0.0) {
                continue;
            }
            // h⊥ = k(r̂⊥ − c_n): the reflection geometry of a light direction with ŝ⊥ = −c_n.
            let geom = LobeGeometry::reflection(k, -ord.centre);
            let br = bracket_stokes(b, |c| {
                let m = match c {
                    Component::X => sm[0],
                    Component::Y => sm[1],
                    Component::Half => sm[2],
                };
                disk_lobe(m, &geom, r_perp)
            });
            acc += br.0 * ord.efficiency;
        }
        Stokes(acc)
    }

    pub fn model_name(&self) -> &'static str {
        let diel = matches!(
            self.base.interface,
            super::gaussian::Interface::Dielectric { .. }
        );
        match (&self.params.efficiencies, diel) {
            (Efficiencies::Height { .. }, false) => {
                "sinusoidal phase grating on a smooth conductor"
            }
            (Efficiencies::Height { .. }, true) => {
                "sinusoidal phase grating on a smooth dielectric"
            }
            (Efficiencies::Fixed { .. }, false) => {
                "grating of fixed efficiencies on a smooth conductor"
            }
            (Efficiencies::Fixed { .. }, true) => {
                "grating of fixed efficiencies on a smooth dielectric"
            }
        }
    }
}

/// The lobe of covariance `sm` (in h⊥) as a density over r̂⊥, renormalised over the propagating disk.
fn disk_lobe(sm: DMat2, geom: &LobeGeometry, r_perp: DVec2) -> f64 {
    let mass = geom.to_disk_gaussian(sm).disk_mass();
    if !(mass > 0.0) {
        return 0.0;
    }
    let v = geom.k_out * geom.k_out * unit_gaussian(sm, geom.h(r_perp)) / mass;
    if v.is_finite() {
        v
    } else {
        0.0
    }
}

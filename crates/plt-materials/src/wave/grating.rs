//! `grating` under `bdpt_plt` (plt-spec §6): every propagating order n, |n| ≤ N, of a sinusoidal phase
//! grating on a smooth or Gaussian-rough base, as lobes broadened by the incident coherence. Directions
//! and efficiencies: [`super::grating_orders`].
//!
//! **Rough base** (Kirchhoff thin phase screen): the surface's phase is the sum of the periodic grating
//! phase and the random roughness, so its angular spectrum is the grating's comb of orders, deltas at
//! h⊥ = n (2π/Λ) ĝ, convolved with the rough surface's own spectrum (a δ of weight α at h⊥ = 0 and
//! the scattered Gaussian of weight 1 − α, plt-spec §4). Each order n therefore carries
//! J_n(υ)² × [α × its coherence lobe (the smooth grating's) + (1 − α) × the base's scattered lobe
//! centred on the order, i.e. with h⊥ − n(2π/Λ)ĝ for h⊥ ([`LobeGeometry::shifted`])], α = exp(−(2 k q
//! cos ϑi)²) the base's direct fraction; a smooth base is α = 1, exactly the smooth grating. The base
//! is the grating's own conductor, or a nested `conductor`/`dielectric` (any `q`, `psd`) or
//! `roughconductor`/`roughdielectric` (the Gaussian surface matching the microfacet lobe,
//! [`super::build`]). A nested `diffuse` base is rendered as itself: a Lambertian convolved with the
//! comb is Lambertian (the loader warns that the grating has no visible effect there).
//!
//! - Full evaluation ([`WaveGrating::scatter_beams`]): per beam and order, the smooth lobe of
//!   covariance S = [Ξ⁻¹]_tangent (the beam's own coherence, §4) and the base's scattered lobe,
//!   S = σs⁻² I + [Ξ⁻¹]_tangent (the base's own code,
//!   [`plt_beam::RoughSurface::scattered_lobe_stokes`]), both in the order's shifted h⊥, each a density
//!   over r̂⊥ renormalised over the propagating disk, in the bracket of Eq. 16 (each shape component,
//!   the D½ clamp; [`plt_beam::diffraction::bracket_stokes`]), weighted α and 1 − α, times the order's
//!   efficiency; the orders summed, then the base's Fresnel Mueller matrix about the wave half-vector
//!   ĥ ∝ ŝ + r̂ in the s/p frames (x̂ = s), as for a Gaussian surface's scattered lobe. Shapes: U = I
//!   (§5, grating lobes).
//! - Envelope (maximally incoherent, S = I/σ²_min): Σ_n efficiency_n × [α N(r̂⊥ − c_n; s²)/mass_n +
//!   (1 − α) E_n(r̂⊥)] × F(ĥ), s = 1/(k σ_min) (≈ 4–9: the lobes overlap into one broad lobe), E_n the
//!   base's scattered envelope (Eq. 31, [`super::envelope`]) centred on c_n, F the base's unpolarised
//!   Fresnel reflectance at ĥ, times `specularReflectance`. Sampled on the hero wavelength: an order n
//!   with probability w·η_n/Σ η + (1 − w)/M (w = `lobesSamplingWeight`, M the propagating orders),
//!   then its direct lobe with probability P_d = the mean α over the wavelengths (plt-beam's
//!   square-truncated sampler of its σ²_min Gaussian) or else the base's scattered envelope about
//!   c_n (its own sampler); the pdf sums every order's two (sub-probability) densities with their
//!   selection probabilities, since the lobes overlap. The centres are computed with `wi` as ŝ in both
//!   transport modes: the set {−ŝ⊥ + nΔĝ} is the same from either end, since the orders ±n come in
//!   pairs.
//! - No delta lobes: the orders are smooth at every wavelength, so a path through a grating keeps its
//!   secondary wavelengths. One-sided (light from above; a dielectric base reflects only, smooth or
//!   rough: what it transmits is dropped).
//! - The classical integrators render a grating as its base ([`crate::bsdf::grating`]).

use super::apply::Events;
#[cfg(test)]
use super::envelope::gaussian_2d;
use super::gaussian::{GaussianInterface, Optics};
use super::grating_orders::{grating_axis, Orders, OrdersLanes, MAX_ORDERS};
use super::{darken, disk_table::IsotropicDiskMass, WaveContext};
use crate::bsdf::grating::{Efficiencies, GratingParams};
use crate::{BsdfContext, BsdfFlags, BsdfSample, TransportMode};
use glam::{DMat2, DVec2, DVec3, Vec2, Vec3};
use plt_beam::diffraction::{
    bracket_of, distinct_shapes, xi_inverse_in_matter, LobeGeometry, UnitGaussian,
};
use plt_beam::shape_matrix::symmetrise;
use plt_beam::{Beam, Component, EnvelopeSampler, EnvelopeWidth, Frame, Stokes};
use plt_spectrum::SampledSpectrum;
#[cfg(test)]
use std::cell::OnceCell;
use std::f64::consts::TAU;

#[derive(Clone, Debug)]
pub struct WaveGrating {
    /// The base, smooth or rough: its surface, optics, Fresnel matrices and `specularReflectance`.
    pub base: GaussianInterface,
    pub params: GratingParams,
    /// σ²_min (m²) of the envelope.
    pub sigma2_min_m2: f64,
}

fn lambda_m(o: &Optics) -> f64 {
    TAU / o.k0
}

/// What sampling needs from the hero wavelength beside its orders seen from `wi` (which the caller
/// keeps, built in place: see [`Orders`]): the direct lobes' envelope width, the wavenumber, and
/// the probability of the direct lobe.
struct Hero {
    std: f64,
    k: f64,
    p_direct: f64,
}

impl WaveGrating {
    #[cfg(test)]
    fn orders(&self, s: DVec3, g: DVec2, o: &Optics) -> Orders {
        Orders::new(&self.params, s, g, lambda_m(o), o.n_s)
    }

    /// Order n's lobe geometry: the reflection's h⊥ = k(ŝ⊥ + r̂⊥) shifted by n (2π/Λ) ĝ, centred on
    /// the order's direction.
    fn order_geometry(&self, k: f64, s_perp: DVec2, g: DVec2, n: i32) -> LobeGeometry {
        let dh = g * (n as f64 * TAU / self.params.pitch_m);
        LobeGeometry::reflection(k, s_perp).shifted(dh)
    }

    /// The envelope lobes' standard deviation in r̂⊥: 1/(k σ_min).
    fn envelope_std(&self, o: &Optics) -> f64 {
        1.0 / (o.k0 * o.n_s * self.sigma2_min_m2.max(1e-300).sqrt())
    }

    /// The envelope value for light from `s` into `r` (both above), without `specularReflectance`:
    /// one wavelength at a time, the reference [`Self::envelope_lanes`] is tested against.
    #[cfg(test)]
    fn envelope(&self, s: DVec3, r: DVec3, g: DVec2, o: &Optics) -> f64 {
        if !(s.z > 0.0 && r.z > 0.0) {
            return 0.0;
        }
        self.envelope_of(&self.orders(s, g, o), s, r, o)
    }

    /// [`Self::envelope`] with the orders seen from `s` (both directions above).
    #[cfg(test)]
    fn envelope_of(&self, orders: &Orders, s: DVec3, r: DVec3, o: &Optics) -> f64 {
        let std = self.envelope_std(o);
        let a = self.base.alpha(o, s.z);
        let k = o.k0 * o.n_s;
        let r_perp = r.truncate();
        // Every direct lobe has the width `std`: its table lookup is prepared once, when a lobe
        // first needs its mass.
        let mut disk_mass: Option<IsotropicDiskMass> = None;
        let mut lobes = 0.0;
        for ord in orders.iter().filter(|ord| ord.efficiency > 0.0) {
            let mut v = 0.0;
            if a > 0.0 {
                // A lobe that has underflowed to 0 at r̂ (a sharp order far from it) adds nothing
                // whatever its mass: skip the mass (the same sum, bit for bit).
                let g = gaussian_2d(r_perp - ord.centre, std);
                if g != 0.0 {
                    let mass = disk_mass
                        .get_or_insert_with(|| IsotropicDiskMass::new(std))
                        .mass(ord.centre.length());
                    if mass > 0.0 {
                        v += a * g / mass;
                    }
                }
            }
            if a < 1.0 {
                v += (1.0 - a) * self.base.envelope(k, ord.centre).density(r_perp);
            }
            lobes += ord.efficiency * v;
        }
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
        let mut lanes = OrdersLanes::empty();
        self.set_orders_lanes(&mut lanes, s, g, &opt);
        let e = self.envelope_lanes(&lanes, s, r, &opt);
        SampledSpectrum(e.map(|v| v as f32)) * self.base.specular_reflectance.eval(uv, wl)
    }

    /// Every wavelength's orders seen from `s`, into `lanes`.
    fn set_orders_lanes<const N: usize>(
        &self,
        lanes: &mut OrdersLanes<N>,
        s: DVec3,
        g: DVec2,
        opt: &[Optics; N],
    ) {
        let lambda = std::array::from_fn(|i| lambda_m(&opt[i]));
        let n_s = std::array::from_fn(|i| opt[i].n_s);
        lanes.set(&self.params, s, g, &lambda, &n_s);
    }

    /// The envelope of every wavelength at once (both directions above; without
    /// `specularReflectance`): [`Self::envelope_of`] per lane, with each direct lobe's Gaussian over
    /// its disk mass taken as one exponential, e^(−d²/2s² − ln mass)/(2πs²) (plt-beam's branch-free
    /// e^x over the lanes): the same value within 1e−13 relative (tested). A lobe whose Gaussian
    /// has underflowed at r̂ (e^(−745)) adds nothing, as there.
    fn envelope_lanes<const N: usize>(
        &self,
        orders: &OrdersLanes<N>,
        s: DVec3,
        r: DVec3,
        opt: &[Optics; N],
    ) -> [f64; N] {
        use plt_beam::fast_exp::exp_fast;
        let std: [f64; N] = std::array::from_fn(|i| self.envelope_std(&opt[i]));
        let a: [f64; N] = std::array::from_fn(|i| self.base.alpha(&opt[i], s.z));
        let norm: [f64; N] = std::array::from_fn(|i| 1.0 / (TAU * std[i] * std[i]));
        let disk: [IsotropicDiskMass; N] = std::array::from_fn(|i| IsotropicDiskMass::new(std[i]));
        let r_perp = r.truncate();
        let mut lobes = [0.0; N];
        for (_, centre, eff) in orders.rows() {
            // The direct lobes' exponents, −∞ where a lane adds none.
            let mut x = [f64::NEG_INFINITY; N];
            for i in 0..N {
                if eff[i] > 0.0 && a[i] > 0.0 {
                    let e = -0.5 * (r_perp - centre[i]).length_squared() / (std[i] * std[i]);
                    if e > -745.0 {
                        let ln_mass = disk[i].ln_mass(centre[i].length());
                        if ln_mass > f64::NEG_INFINITY {
                            x[i] = e - ln_mass;
                        }
                    }
                }
            }
            let mut v: [f64; N] = std::array::from_fn(|i| {
                if x[i] >= -700.0 {
                    a[i] * (exp_fast(x[i]) * norm[i])
                } else {
                    0.0
                }
            });
            for i in 0..N {
                if eff[i] > 0.0 && a[i] < 1.0 {
                    let k = opt[i].k0 * opt[i].n_s;
                    v[i] += (1.0 - a[i]) * self.base.envelope(k, centre[i]).density(r_perp);
                }
                lobes[i] += eff[i] * v[i];
            }
        }
        let h = (s + r).normalize_or_zero();
        std::array::from_fn(|i| {
            let v = lobes[i] * self.base.fresnel(&opt[i], s.dot(h).abs());
            if v.is_finite() {
                v.max(0.0)
            } else {
                0.0
            }
        })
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

    /// The sampling state seen from `wi` (see [`Hero`]), its orders into `orders`; P_d is the mean
    /// α over the wavelengths, as the Gaussian surface chooses its direct lobe.
    fn hero<const N: usize>(&self, wi: Vec3, ctx: &BsdfContext<N>, orders: &mut Orders) -> Hero {
        let g = grating_axis(self.params.kind, ctx.uv);
        // Orders, widths and α need k0 and n_s only: no lookup of the conductor's index.
        let o = self.base.hero_wavenumber(ctx.wl, true);
        let cos = wi.z as f64;
        let p_direct = (0..N)
            .map(|i| {
                let oi = Optics {
                    k0: TAU / (ctx.wl.lambda(i) as f64 * 1e-9),
                    ..o
                };
                self.base.alpha(&oi, cos)
            })
            .sum::<f64>()
            / N as f64;
        let o = &o;
        orders.set(&self.params, wi.as_dvec3(), g, lambda_m(o), o.n_s);
        Hero {
            std: self.envelope_std(o),
            k: o.k0 * o.n_s,
            p_direct: if p_direct.is_finite() {
                p_direct.clamp(0.0, 1.0)
            } else {
                1.0
            },
        }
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
        let mut orders = Orders::default();
        let hero = self.hero(wi, ctx, &mut orders);
        let u = u as f64;
        let mut acc = 0.0;
        let mut chosen = None;
        for (ord, p) in orders.selection(self.params.sampling_weight) {
            chosen = Some((ord.centre, acc, p));
            acc += p;
            if u < acc {
                break;
            }
        }
        let (centre, lo, p) = chosen?;
        if !(p > 0.0) {
            return None;
        }
        // The rest of `u` within the order's share picks its direct or scattered lobe.
        let u = ((u - lo) / p).clamp(0.0, 1.0 - f64::EPSILON);
        let u2 = u2.as_dvec2();
        let dir = if u < hero.p_direct {
            EnvelopeSampler::new(centre, hero.std, false)
                .sample(u2)?
                .dir
        } else {
            let u_pick = (u - hero.p_direct) / (1.0 - hero.p_direct);
            self.base
                .envelope(hero.k, centre)
                .sample(u_pick, u2, false)?
                .dir
        };
        let wo = dir.as_vec3();
        if !(wo.z > 0.0) {
            return None;
        }
        // The pdf of the same hero state (`pdf` would build it again, orders and all).
        let pdf = self.pdf_of(&hero, &orders, wo);
        let f = self.eval(wi, wo, ctx);
        let flags = BsdfFlags::REFLECTION | BsdfFlags::GLOSSY;
        (pdf > 0.0).then(|| BsdfSample::smooth(wo, f, pdf, flags, 1.0))
    }

    pub fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
        if !(wi.z > 0.0 && wo.z > 0.0) {
            return 0.0;
        }
        let mut orders = Orders::default();
        let hero = self.hero(wi, ctx, &mut orders);
        self.pdf_of(&hero, &orders, wo)
    }

    /// [`Self::pdf`] for the sampling state and orders seen from `wi` (`wo` above).
    fn pdf_of(&self, hero: &Hero, orders: &Orders, wo: Vec3) -> f32 {
        let dir = wo.as_dvec3();
        let pd = hero.p_direct;
        // Every order's direct lobe has the width `std`: its cross-axis mass is found once, when
        // a lobe first needs it (sharp orders far from `wo` underflow before).
        let mut width = None;
        let p: f64 = orders
            .selection(self.params.sampling_weight)
            .map(|(ord, p)| {
                let mut v = 0.0;
                if pd > 0.0 && !underflows(dir.truncate(), ord.centre, hero.std) {
                    let width = width.get_or_insert_with(|| EnvelopeWidth::new(hero.std));
                    v += pd * width.sampler(ord.centre, false).pdf(dir);
                }
                if pd < 1.0 {
                    v += (1.0 - pd) * self.base.envelope(hero.k, ord.centre).pdf(dir, false);
                }
                p * v
            })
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
        let mut lanes = OrdersLanes::empty();
        self.set_orders_lanes(&mut lanes, s, g, &opt);
        self.scatter_lanes(beams, &lanes, (s, r), g, (&opt, &spec), &mut events);
    }

    /// [`super::WaveBsdf::scatter_beams_scalar`]: the full evaluation and the envelope for light from
    /// `s` into `r` from one set of orders per wavelength (the orders are most of either's cost).
    /// Unlike `eval_scalar`, which takes f32 directions, the envelope is evaluated at the f64 `s`,
    /// `r` the beams see: the same value bit for bit where they are exact in f32 (tested), else
    /// the envelope at directions within f32 rounding of those.
    pub fn scatter_beams_scalar<const N: usize>(
        &self,
        beams: &mut [Beam; N],
        s: DVec3,
        r: DVec3,
        delta: bool,
        ctx: &WaveContext<N>,
    ) -> SampledSpectrum<N> {
        if delta || !(s.z > 0.0 && r.z > 0.0) {
            beams.iter_mut().for_each(darken);
            return SampledSpectrum::zero();
        }
        let g = grating_axis(self.params.kind, ctx.uv);
        let opt = self.base.optics(ctx.wl, true);
        let spec = self.base.specular_reflectance.eval(ctx.uv, ctx.wl);
        let mut events = Events::default();
        let mut lanes = OrdersLanes::empty();
        self.set_orders_lanes(&mut lanes, s, g, &opt);
        let e = self.envelope_lanes(&lanes, s, r, &opt);
        self.scatter_lanes(beams, &lanes, (s, r), g, (&opt, &spec), &mut events);
        SampledSpectrum(e.map(|v| v as f32)) * spec
    }

    /// Scatters each beam (local frame) through its wavelength's orders, taken from `lanes` into
    /// one set in place.
    fn scatter_lanes<const N: usize>(
        &self,
        beams: &mut [Beam; N],
        lanes: &OrdersLanes<N>,
        (s, r): (DVec3, DVec3),
        g: DVec2,
        (opt, spec): (&[Optics; N], &SampledSpectrum<N>),
        events: &mut Events,
    ) {
        let mut orders = Orders::default();
        for (i, b) in beams.iter_mut().enumerate() {
            lanes.lane_into(i, &mut orders);
            self.scatter_beam(b, &orders, (s, r), g, &opt[i], spec[i], events);
        }
    }

    /// Scatters one beam (local frame) through the orders seen from ŝ.
    #[allow(clippy::too_many_arguments)]
    fn scatter_beam(
        &self,
        b: &mut Beam,
        orders: &Orders,
        (s, r): (DVec3, DVec3),
        g: DVec2,
        o: &Optics,
        spec: f32,
        events: &mut Events,
    ) {
        let lobes = self.lobes_stokes(b, orders, s, r, g, o);
        let ev = events.of(b, s, r);
        let m = self.base.half_vector_mueller(s, r, o);
        let out = m.apply(ev.rotate(lobes));
        ev.finish(b, out, DMat2::IDENTITY, DMat2::IDENTITY);
        if b.radiance().is_finite() {
            super::scale_beam(b, spec as f64);
        } else {
            darken(b);
        }
    }

    /// Σ_n efficiency_n × [α × the Eq. 16 bracket of order n's coherence lobe + (1 − α) × the base's
    /// scattered bracket about order n] at r̂, in the incident beam frame.
    fn lobes_stokes(
        &self,
        b: &Beam,
        orders: &Orders,
        s: DVec3,
        r: DVec3,
        g: DVec2,
        o: &Optics,
    ) -> Stokes {
        let a = self.base.alpha(o, s.z);
        // S = [Ξ⁻¹]_tangent per shape component (matter frame = the local frame), for the direct part.
        let tangent = |c: Component| {
            let xi = xi_inverse_in_matter(&b.shape_matrix_inverse(c), &b.frame, &Frame::IDENTITY);
            symmetrise(DMat2::from_cols(xi.x_axis.truncate(), xi.y_axis.truncate()))
        };
        let k = o.k0 * o.n_s;
        let r_perp = r.truncate();
        // Every order's lobe of a component has the same covariance over r̂⊥ (k_out = k): the
        // orders' values are computed together, for the distinct shapes only (until a
        // diattenuating interaction, X alone; [`plt_beam::diffraction::bracket_stokes`]'s choice), where an order carries
        // power. Computed ahead into arrays: the lazy cells they replace copied each array twice.
        let direct_needed = a > 0.0 && orders.iter().any(|ord| ord.efficiency > 0.0);
        let direct = |c: Component| {
            if direct_needed {
                self.direct_lobes(tangent(c), orders, k, s.truncate(), g, r_perp)
            } else {
                [0.0; MAX_ORDERS]
            }
        };
        let (y_distinct, half_distinct) = distinct_shapes(b);
        let dx = direct(Component::X);
        let dy = y_distinct.then(|| direct(Component::Y));
        let dh = half_distinct.then(|| direct(Component::Half));
        let mut acc = glam::DVec4::ZERO;
        for (i, ord) in orders.iter().enumerate() {
            if !(ord.efficiency > 0.0) {
                continue;
            }
            let mut lobe = glam::DVec4::ZERO;
            if a > 0.0 {
                let or_x = |d: &Option<[f64; MAX_ORDERS]>| d.as_ref().map_or(dx[i], |d| d[i]);
                let br = bracket_of(b, dx[i], or_x(&dy), or_x(&dh));
                lobe += br.0 * a;
            }
            if a < 1.0 {
                let geom = self.order_geometry(k, s.truncate(), g, ord.n);
                let br = self.base.surface.scattered_lobe_stokes(
                    b,
                    &Frame::IDENTITY,
                    &geom,
                    r_perp,
                    true,
                );
                lobe += br.0 * (1.0 - a);
            }
            acc += lobe * ord.efficiency;
        }
        Stokes(acc)
    }

    /// Every order's coherence lobe of covariance `sm` (in h⊥) at r̂⊥ = `r_perp`, as a density over
    /// r̂⊥ renormalised over the propagating disk ([`disk_lobe`]'s value, indexed as `orders.iter()`):
    /// the lobes share their covariance over r̂⊥ and their centres lie in steps of (2π/(Λk)) ĝ, so
    /// their disk masses are found together ([`plt_beam::disk::DiskCov::masses_on_line`]). A lobe that has
    /// underflowed to 0 at r̂ is 0 whatever its mass, which is then not computed.
    fn direct_lobes(
        &self,
        sm: DMat2,
        orders: &Orders,
        k: f64,
        s_perp: DVec2,
        g: DVec2,
        r_perp: DVec2,
    ) -> [f64; MAX_ORDERS] {
        let mut out = [0.0; MAX_ORDERS];
        let (Some(first), Some(gauss)) = (orders.iter().next(), UnitGaussian::new(sm)) else {
            return out;
        };
        let mut want = [false; MAX_ORDERS];
        for (i, ord) in orders.iter().enumerate() {
            if !(ord.efficiency > 0.0) {
                continue;
            }
            debug_assert_eq!(ord.n - first.n, i as i32, "the orders are consecutive");
            let v = gauss.at(self.order_geometry(k, s_perp, g, ord.n).h(r_perp));
            if v != 0.0 {
                (out[i], want[i]) = (v, true);
            }
        }
        let len = orders.len();
        let geom = self.order_geometry(k, s_perp, g, first.n);
        let mut mass = [0.0; MAX_ORDERS];
        geom.disk_cov(sm).masses_on_line(
            geom.centre(),
            g * (TAU / (self.params.pitch_m * k)),
            &want[..len],
            &mut mass[..len],
        );
        for i in 0..len {
            let v = if want[i] && mass[i] > 0.0 {
                k * k * out[i] / mass[i]
            } else {
                0.0
            };
            out[i] = if v.is_finite() { v } else { 0.0 };
        }
        out
    }

    /// "… grating on a <the base's model>", e.g. "sinusoidal phase grating on a gaussian conductor".
    pub fn model_name(&self) -> &'static str {
        use super::gaussian::Interface;
        let diel = matches!(self.base.interface, Interface::Dielectric { .. });
        let rough = self.base.surface.q_m() > 0.0;
        let height = matches!(self.params.efficiencies, Efficiencies::Height { .. });
        match (height, rough, diel) {
            (true, false, false) => "sinusoidal phase grating on a smooth conductor",
            (true, false, true) => "sinusoidal phase grating on a smooth dielectric",
            (true, true, false) => "sinusoidal phase grating on a rough conductor",
            (true, true, true) => "sinusoidal phase grating on a rough dielectric",
            (false, false, false) => "grating of fixed efficiencies on a smooth conductor",
            (false, false, true) => "grating of fixed efficiencies on a smooth dielectric",
            (false, true, false) => "grating of fixed efficiencies on a rough conductor",
            (false, true, true) => "grating of fixed efficiencies on a rough dielectric",
        }
    }
}

/// True when [`EnvelopeSampler`]'s lobe of standard deviation `std` (clamped as it clamps it) about
/// `centre` is exactly 0 at `r_perp`: its exponent exceeds 800 (e^x is 0 below x = −745.2, far beyond
/// the rounding of either form of the exponent), so a sharp order far from `r_perp` is skipped before
/// its sampler (two erf differences) is built.
fn underflows(r_perp: DVec2, centre: DVec2, std: f64) -> bool {
    let s = std.clamp(1e-100, 1e100);
    (r_perp - centre).length_squared() > 1600.0 * s * s
}

/// The lobe of covariance `sm` (in h⊥) as a density over r̂⊥, renormalised over the propagating disk;
/// `cov` holds (or receives) `geom.disk_cov(sm)`, which every order with the same `sm` shares. A
/// lobe that has underflowed to 0 at r̂ is 0 whatever its mass, which is then not computed. One
/// order at a time: [`WaveGrating::direct_lobes`] computes all of them, and is tested against this.
#[cfg(test)]
fn disk_lobe(
    sm: DMat2,
    cov: &OnceCell<plt_beam::disk::DiskCov>,
    geom: &LobeGeometry,
    r_perp: DVec2,
) -> f64 {
    let g = plt_beam::diffraction::unit_gaussian(sm, geom.h(r_perp));
    if g == 0.0 {
        return 0.0;
    }
    let mass = cov.get_or_init(|| geom.disk_cov(sm)).mass(geom.centre());
    if !(mass > 0.0) {
        return 0.0;
    }
    let v = geom.k_out * geom.k_out * g / mass;
    if v.is_finite() {
        v
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wave::tests_grating::grating;

    /// All orders' coherence lobes at once are the one-order evaluation's, order by order: the same
    /// Gaussian bit for bit and the mass to the line rule's rounding (plt-beam's
    /// `disk_cov_line_is_mass_per_centre`: 1e−12 + 1e−15 × the flux terms' cancellation, which
    /// `DiskCov` keeps ≤ 1e6), over sharp (ψ-rule, mass 1) and broad (flux rule) lobes, isotropic and
    /// eccentric, at normal and oblique incidence, for 7 and 21 orders.
    /// The envelope of every wavelength at once is the one-wavelength envelope per lane, to the
    /// fused exponential's rounding (1e−13 relative), on a smooth base (α = 1), on rough conductor
    /// and dielectric bases (0 < α < 1: the scattered envelopes too), with broad (σ²_min small) and
    /// sharp (σ²_min large: lobes that underflow away from r̂) direct lobes, at normal, oblique and
    /// grazing directions.
    #[test]
    fn envelope_lanes_are_the_one_wavelength_envelopes() {
        use crate::wave::tests_grating::toward_az;
        const AL: &str = r#"<string name="material" value="Al"/>"#;
        let mut compared = 0;
        for (base, sigma2) in [
            (AL, 1e-4),
            (AL, 1.0),
            (AL, 400.0),
            (
                r#"<bsdf type="roughconductor"><string name="material" value="Au"/><float name="alpha" value="0.2"/></bsdf>"#,
                1e-2,
            ),
            (
                r#"<bsdf type="roughdielectric"><float name="alpha" value="0.1"/></bsdf>"#,
                1e-2,
            ),
        ] {
            let mut gr = grating(&format!(
                r#"<bsdf type="grating"><float name="pitch" value="3"/><float name="height" value="0.3"/>{base}</bsdf>"#
            ));
            gr.sigma2_min_m2 = sigma2 * 1e-12;
            let wl = plt_spectrum::SampledWavelengths::<4>::sample_visible(0.61);
            let opt = gr.base.optics(&wl, true);
            let g = DVec2::new(0.8, 0.6);
            for (ts, azs, tr, azr) in [
                (0.0, 0.0, 10.0, 30.0),
                (40.0, 20.0, 35.0, 200.0),
                (75.0, 300.0, 88.0, 100.0),
                (89.5, 10.0, 1.0, 0.0),
            ] {
                let (s, r) = (toward_az(ts, azs), toward_az(tr, azr));
                let mut lanes = OrdersLanes::empty();
                gr.set_orders_lanes(&mut lanes, s, g, &opt);
                let all = gr.envelope_lanes(&lanes, s, r, &opt);
                for i in 0..4 {
                    let one = gr.envelope(s, r, g, &opt[i]);
                    assert!(
                        (all[i] - one).abs() <= 1e-13 * one.abs() + 1e-300,
                        "σ² {sigma2} µm², {s} → {r}, λ {}: {} vs {one}",
                        wl.lambda(i),
                        all[i]
                    );
                    compared += (one > 0.0) as usize;
                }
            }
        }
        assert!(compared > 50, "{compared}");
    }

    #[test]
    fn direct_lobes_are_the_one_order_lobes() {
        let mut compared = 0;
        for lobes in [3, 10] {
            let gr = grating(&format!(
                "<bsdf type=\"grating\"><float name=\"pitch\" value=\"2\"/><float name=\"height\" value=\"0.3\"/>\
                 <integer name=\"lobeCount\" value=\"{lobes}\"/></bsdf>"
            ));
            let (lambda, g) = (0.55e-6, DVec2::new(0.6, 0.8));
            let k = TAU / lambda;
            for s in [DVec3::Z, DVec3::new(0.5, -0.3, 0.81).normalize()] {
                let orders = Orders::new(&gr.params, s, g, lambda, 1.0);
                assert!(orders.len() >= 5, "{}", orders.len());
                for (a, b) in [(1e-4, 1e-4), (0.05, 0.05), (0.3, 0.02), (2.0, 0.5)] {
                    // Covariances in h⊥ of (a, b) × k² over r̂⊥, rotated by 0.4 rad.
                    let (sn, c) = 0.4f64.sin_cos();
                    let rot = DMat2::from_cols(DVec2::new(c, sn), DVec2::new(-sn, c));
                    let sm = rot * DMat2::from_diagonal(DVec2::new(a, b) * k * k) * rot.transpose();
                    for r_perp in [DVec2::ZERO, DVec2::new(0.3, 0.1), DVec2::new(-0.6, 0.7)] {
                        let all = gr.direct_lobes(sm, &orders, k, s.truncate(), g, r_perp);
                        for (i, ord) in orders.iter().enumerate() {
                            let geom = gr.order_geometry(k, s.truncate(), g, ord.n);
                            let one = disk_lobe(sm, &OnceCell::new(), &geom, r_perp);
                            let tol = 1e-9 * one.abs();
                            assert!(
                                (all[i] - one).abs() <= tol,
                                "n {} ({a}, {b}) at {r_perp}: {} vs {one}",
                                ord.n,
                                all[i]
                            );
                            compared += (one > 0.0) as usize;
                        }
                    }
                }
            }
        }
        assert!(compared > 100, "{compared}");
    }
}

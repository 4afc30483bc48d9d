//! `thinfilm` under `bdpt_plt`: the film's reflection and transmission with the incident beam's own
//! coherence between the internally reflected beams ([`plt_beam::thin_film`]).
//!
//! The envelope (maximally incoherent light) is the classical substrate with the film's incoherent
//! multiple-reflection sum in place of its Fresnel term ([`crate::bsdf::film_coat`] at σ = 0): the
//! same lobes — mirror and refraction for smooth substrates, the microfacet lobes for rough ones —
//! sampled and evaluated as the classical plugin does. The full evaluation scales a beam by that
//! value times the film's Mueller matrix for the beam's own coherence, normalised by the incoherent
//! film's unpolarised value at the same angle: unpolarised, weakly coherent light gets the envelope
//! back, coherent light the Airy fringes, and every beam the film's s/p polarisation.
//!
//! Per beam: σ⊥ = its transverse coherence width along the p axis of the incident s/p frame (in the
//! plane of incidence, across the beam; the conditional width 1/√(p̂ᵀ Θ½⁻¹ p̂) of its ½ component),
//! σzz its longitudinal width; the film is evaluated at the angle to the (generalised) half vector, the
//! surface normal for smooth substrates. On a rough substrate the facet's plane of incidence is taken
//! to be the macro-surface's (the s/p frames of the event; exact for smooth substrates and at the
//! lobe's centre) — the approximation of the Gaussian surfaces' half-vector Mueller matrix. Shapes are
//! re-expressed only (U = I). On a `plastic`/`roughplastic` the film is on the coat and only the coat's
//! reflection is so treated; the diffuse base leaves unpolarised ([`super::thinfilm_plastic`]).

use super::apply::Events;
use super::incoherent::Incoherent;
use super::{darken, WaveContext};
use crate::bsdf::film_coat::FilmCoat;
use crate::bsdf::plastic_film::PlasticFilm;
use crate::{Bsdf, BsdfContext, BsdfFlags, BsdfSample};
use glam::{DMat2, DVec3, Vec2, Vec3};
use plt_beam::thin_film::ThinFilm;
use plt_beam::{Beam, Stokes};
use plt_spectrum::SampledSpectrum;
use std::sync::Arc;

#[derive(Clone, Debug)]
pub struct WaveThinFilm {
    /// The classical substrate with the incoherent film (σ = 0): the envelope.
    pub envelope: Incoherent,
    /// The film.
    pub coat: Arc<FilmCoat>,
    /// A rough substrate (microfacet lobes) rather than a smooth one (delta lobes).
    pub rough: bool,
    /// A plastic substrate: the film on its coat, over the diffuse base ([`super::thinfilm_plastic`]).
    pub plastic: bool,
}

impl WaveThinFilm {
    /// The wave form of a classical `thinfilm` (its substrate carries `coat`).
    pub fn new(substrate: &Bsdf, coat: &Arc<FilmCoat>) -> WaveThinFilm {
        let incoherent = Arc::new(coat.with_sigma(0.0));
        let mut envelope = substrate.clone();
        let rough = match &mut envelope {
            Bsdf::Conductor(c) => {
                c.film = Some(incoherent);
                false
            }
            Bsdf::Dielectric(d) => {
                d.film = Some(incoherent);
                false
            }
            Bsdf::RoughConductor(c) => {
                c.film = Some(incoherent);
                true
            }
            Bsdf::RoughDielectric(d) => {
                d.film = Some(incoherent);
                true
            }
            Bsdf::Plastic(p) => {
                p.film = Some(PlasticFilm::new(incoherent));
                false
            }
            Bsdf::RoughPlastic(p) => {
                p.film = Some(PlasticFilm::new(incoherent));
                true
            }
            _ => unreachable!("thinfilm substrates are checked when built"),
        };
        let plastic = matches!(envelope, Bsdf::Plastic(_) | Bsdf::RoughPlastic(_));
        WaveThinFilm {
            envelope: Incoherent {
                bsdf: envelope,
                coat_eta: None,
            },
            coat: coat.clone(),
            rough,
            plastic,
        }
    }

    pub fn eval<const N: usize>(
        &self,
        wi: Vec3,
        wo: Vec3,
        ctx: &BsdfContext<N>,
    ) -> SampledSpectrum<N> {
        self.envelope.eval(wi, wo, ctx)
    }

    pub fn sample<const N: usize>(
        &self,
        wi: Vec3,
        u: f32,
        u2: Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        self.envelope.sample(wi, u, u2, ctx)
    }

    pub fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
        self.envelope.pdf(wi, wo, ctx)
    }

    pub fn flags(&self) -> BsdfFlags {
        self.envelope.bsdf.flags()
    }

    /// The physical scalar value (maximally incoherent light): the envelope's.
    pub fn eval_scalar<const N: usize>(
        &self,
        to_light: Vec3,
        to_sensor: Vec3,
        delta: bool,
        ctx: &WaveContext<N>,
    ) -> SampledSpectrum<N> {
        // A smooth plastic has a delta mirror and a diffuse lobe; the others one kind of lobe.
        let none = if self.plastic {
            delta && self.rough
        } else {
            delta == self.rough
        };
        if none {
            return SampledSpectrum::zero();
        }
        self.envelope.eval_forward(to_light, to_sensor, delta, ctx)
    }

    /// The film's incidence for light from `s` into `r`: the signed cosine to the (generalised) half
    /// vector, seen from `s`'s side, and whether `r` is reflected.
    fn incidence(&self, s: DVec3, r: DVec3) -> (f64, bool) {
        let reflect = s.z * r.z > 0.0;
        let h = if !self.rough {
            DVec3::Z
        } else if reflect {
            (s + r).normalize_or_zero()
        } else {
            // n_s ŝ + n_r r̂ is along −ĥ for refraction (indices relative to the exterior).
            let eta = self.coat.relative_eta() as f64;
            let (ns, nr) = if s.z > 0.0 { (1.0, eta) } else { (eta, 1.0) };
            -(s * ns + r * nr).normalize_or_zero()
        };
        let h = if h.z < 0.0 { -h } else { h };
        (s.dot(h).abs().copysign(s.z), reflect)
    }

    pub fn scatter_beams<const N: usize>(
        &self,
        beams: &mut [Beam; N],
        s: DVec3,
        r: DVec3,
        delta: bool,
        ctx: &WaveContext<N>,
    ) {
        if self.plastic {
            return super::thinfilm_plastic::scatter(self, beams, s, r, delta, ctx);
        }
        self.scatter_beams_scalar(beams, s, r, delta, ctx, None);
    }

    /// [`Self::scatter_beams`] of a film that is not on a plastic, returning the envelope's value
    /// (`eval_scalar`) the film's Mueller matrices scale (`known` where the caller holds it:
    /// [`super::WaveBsdf::scatter_beams_known`]).
    pub fn scatter_beams_scalar<const N: usize>(
        &self,
        beams: &mut [Beam; N],
        s: DVec3,
        r: DVec3,
        delta: bool,
        ctx: &WaveContext<N>,
        known: Option<&SampledSpectrum<N>>,
    ) -> SampledSpectrum<N> {
        debug_assert!(!self.plastic, "a plastic's film scales its beams otherwise");
        let f = known
            .copied()
            .unwrap_or_else(|| self.eval_scalar(s.as_vec3(), r.as_vec3(), delta, ctx));
        self.apply_film(beams, s, r, &f, ctx);
        f
    }

    /// Scales each beam by `f` times the film's Mueller matrix for its coherence, normalised by the
    /// incoherent film's unpolarised value (reflection or transmission, as `r` lies).
    pub(super) fn apply_film<const N: usize>(
        &self,
        beams: &mut [Beam; N],
        s: DVec3,
        r: DVec3,
        f: &SampledSpectrum<N>,
        ctx: &WaveContext<N>,
    ) {
        let (cos, reflect) = self.incidence(s, r);
        let mut events = Events::default();
        let films = self.coat.films(cos as f32, ctx.uv, ctx.wl);
        // The incoherent film's closed-form reflectance depends on the film and the angle only: kept
        // for the following wavelengths of the same film (a substrate without dispersion).
        let mut incoherent: Option<(ThinFilm, Option<f64>)> = None;
        for (i, b) in beams.iter_mut().enumerate() {
            if !(f[i] > 0.0) || cos == 0.0 {
                darken(b);
                continue;
            }
            let ev = events.of(b, s, r);
            // Across the beam in the plane of incidence: along the incident s/p frame's p axis.
            let sigma_perp = b.coherence_width_along(ev.fi.y);
            let film = films[i];
            let (lambda, c) = (b.lambda_m, cos.abs());
            // The beam's film and the incoherent one (in closed form on a real substrate, else
            // from the faces they share).
            let (coherent, plain) = if reflect {
                let real = match incoherent {
                    Some((f, real)) if f == film => real,
                    _ => {
                        incoherent
                            .insert((film, film.incoherent_reflectance_real(c)))
                            .1
                    }
                };
                film.reflection_and_incoherent_reflectance_with(
                    c, lambda, sigma_perp, b.sigma_zz, real,
                )
            } else {
                let (coherent, incoherent) =
                    film.transmission_and_incoherent(c, lambda, sigma_perp, b.sigma_zz);
                (coherent, incoherent.unpolarised())
            };
            let m = coherent.mueller();
            if !(plain > 0.0) {
                darken(b);
                continue;
            }
            let out = m.scale(f[i] as f64 / plain).apply(ev.incident_stokes(b));
            ev.finish(b, Stokes(out.0), DMat2::IDENTITY, DMat2::IDENTITY);
            if !b.radiance().is_finite() {
                darken(b);
            }
        }
    }

    pub fn model_name(&self) -> &'static str {
        match (&self.envelope.bsdf, self.rough) {
            (Bsdf::Plastic(_), _) => {
                "thin film on a plastic's coat (Airy mirror, partially coherent) over an ideal depolariser"
            }
            (Bsdf::RoughPlastic(_), _) => {
                "thin film on a rough plastic's coat (conformal, partially coherent) over an ideal depolariser"
            }
            (Bsdf::Conductor(_) | Bsdf::RoughConductor(_), false) => {
                "thin film on a conductor (Airy, partially coherent)"
            }
            (Bsdf::Conductor(_) | Bsdf::RoughConductor(_), true) => {
                "thin film on a rough conductor (conformal, partially coherent)"
            }
            (_, false) => "thin film on a dielectric (Airy, partially coherent)",
            (_, true) => "thin film on a rough dielectric (conformal, partially coherent)",
        }
    }
}

//! `thinfilm` over `plastic` / `roughplastic` under `bdpt_plt`: the film on the varnish coat.
//!
//! The envelope is the classical plastic with the film's incoherent multiple-reflection sum on its coat
//! ([`crate::bsdf::plastic_film`] at σ = 0): its lobes are sampled and evaluated as the classical
//! plugin's. The full evaluation splits it:
//!
//! - the **coat's reflection** (the mirror of `plastic`, the microfacet lobe of `roughplastic`) carries
//!   the film's Mueller matrix for the beam's own σ⊥/σzz, normalised by the incoherent film's
//!   unpolarised value ([`super::thinfilm::WaveThinFilm`]'s rule): coherent light gets the Airy
//!   fringes, weakly coherent light the envelope, every beam the film's s/p polarisation;
//! - the **diffuse base** leaves unpolarised and incoherent. The light entering it is what the coat's
//!   film did not reflect for *this* beam, 1 − (M S)₀/S₀, in place of the envelope's 1 − R_inc (so a
//!   beam's mirror and base share its power as the classical model does); the light the base scatters
//!   is spatially incoherent, so its way out and the coat's internal re-reflection keep the incoherent
//!   film's (the envelope's) values. On `roughplastic` the entering light's change is the smooth film's
//!   at the macro angle, as classically.

use super::apply::{scatter_unpolarised, Events};
use super::thinfilm::WaveThinFilm;
use super::wrappers::BeamSum;
use super::{darken, WaveContext};
use crate::Bsdf;
use glam::DVec3;
use plt_beam::Beam;

/// [`WaveThinFilm::scatter_beams`] for a plastic substrate (light from `s` into `r`).
pub(super) fn scatter<const N: usize>(
    tf: &WaveThinFilm,
    beams: &mut [Beam; N],
    s: DVec3,
    r: DVec3,
    delta: bool,
    ctx: &WaveContext<N>,
) {
    if s.z <= 0.0 || r.z <= 0.0 || (delta && tf.rough) {
        beams.iter_mut().for_each(darken);
        return;
    }
    if delta {
        // The smooth coat's mirror: the envelope's delta value with the film's Mueller matrix.
        let f = tf.eval_scalar(s.as_vec3(), r.as_vec3(), true, ctx);
        return tf.apply_film(beams, s, r, &f, ctx);
    }
    let bctx = ctx.bsdf();
    let (ws, wr) = (s.as_vec3(), r.as_vec3());
    let (coat, base) = match &tf.envelope.bsdf {
        Bsdf::Plastic(p) => (None, crate::bsdf::BsdfModel::eval(p, wr, ws, &bctx)),
        Bsdf::RoughPlastic(p) => (
            Some(p.specular_term(wr, ws, &bctx)),
            p.base_term(wr, ws, &bctx),
        ),
        _ => unreachable!("a plastic thinfilm's envelope is a plastic"),
    };
    // The base's light for each beam: scaled by what this beam's film lets in.
    let mut f = base;
    let mut events = Events::default();
    let c = s.z;
    let films = tf.coat.films(c as f32, ctx.uv, ctx.wl);
    for (i, b) in beams.iter().enumerate() {
        if !(f[i] > 0.0) {
            continue;
        }
        let ev = events.of(b, s, r);
        let film = films[i];
        let sigma_perp = b.coherence_width_along(ev.fi.y);
        let (coherent, r_inc) =
            film.reflection_and_incoherent_reflectance(c, b.lambda_m, sigma_perp, b.sigma_zz);
        let m = coherent.mueller();
        let inc = ev.incident_stokes(b);
        let r_beam = if inc.0.x > 0.0 {
            m.apply(inc).0.x / inc.0.x
        } else {
            0.0
        };
        let k = (1.0 - r_beam) / (1.0 - r_inc);
        f[i] = if k.is_finite() && r_inc < 1.0 {
            (f[i] as f64 * k.max(0.0)) as f32
        } else {
            0.0
        };
    }
    let Some(coat) = coat else {
        return scatter_unpolarised(beams, &f, s, r);
    };
    let incident = *beams;
    let mut acc = BeamSum::new();
    let mut lobe = incident;
    tf.apply_film(&mut lobe, s, r, &coat, ctx);
    acc.add(beams, &lobe, 1.0);
    let mut diffuse = incident;
    scatter_unpolarised(&mut diffuse, &f, s, r);
    acc.add(beams, &diffuse, 1.0);
    acc.finish(beams);
}

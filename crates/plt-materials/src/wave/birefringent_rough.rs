//! The full evaluation of the scattered lobes of a `thindielectric` with Gaussian-rough faces under
//! `bdpt_plt` (the model, its energy split and its approximations are in
//! [`crate::bsdf::thindielectric_rough`]; the specular part α is [`super::birefringent`]).
//!
//! Per beam (its wavelength, its coherence), for light from ŝ into r̂:
//! - the bracket of Eq. 16 with the beam's own coherence: the Gaussian surface's lobe in
//!   h⊥ = k(ŝ⊥ + r̂⊥), k = k₀n₁, renormalised over the propagating disk
//!   ([`plt_beam::RoughSurface::scattered_lobe_stokes`]; the transmitted lobe's h⊥ with ηi = ηt is
//!   the reflected one's, so both members of a pair share it);
//! - times (1 − α) and the Mueller matrix of the whole slab tilted rigidly to the pair's facet
//!   ĥ ∝ ŝ + r̂_R by the minimal rotation Q from the normal to ĥ: [`plt_beam::birefringent_slab`]
//!   evaluated for Qᵀ(−ŝ) (the optic axis turns with the slab, so it keeps its facet coordinates), with
//!   the beam's γ at each pass's walk-off (turned back by Q) — all internal reflections and, with
//!   Δn ≠ 0, the o/e coherency rule, as for the specular part;
//! - the reflected member leaves in the tilted slab's reflected frame (its direction is r̂); the
//!   transmitted member's Stokes vector is the tilted slab's straight-through one, carried to r̂ in the
//!   frame whose x̂ is the incident s/p frame's x̂ projected transverse to r̂;
//! - shapes by Eq. 20 with U from the Hessians of cos ϑo·R′_{s,p}(ŝ·ĥ) (cos ϑo·T′_{s,p} through the
//!   slab) of the plain sheet's incoherent sums (the retardance does not change intensity per s/p
//!   component to first order), finite differences with step [`super::gaussian::HESSIAN_STEP`].
//!
//! For a lossless slab the tilted slab's M_R + M_T has the first row (1, 0, 0, 0), and both members of
//! a pair see the same incident Stokes vector and the same lobe value, so the two lobes carry exactly
//! (1 − α) of the incident power for any polarisation and coherence.

use super::apply::Event;
use super::birefringent::WaveThinDielectric;
use super::gaussian::HESSIAN_STEP;
use super::{darken, WaveContext};
use crate::bsdf::thindielectric_rough::{facet, partner, RoughFaces};
use glam::{DQuat, DVec3};
use plt_beam::birefringent_slab::BulkPass;
use plt_beam::diffraction::LobeGeometry;
use plt_beam::shape_matrix::{deformations_from_pbsdf_sp, offset_direction};
use plt_beam::{Beam, Frame};

fn turned(q: DQuat, f: &Frame) -> Frame {
    Frame::new(q * f.x, q * f.y, q * f.z)
}

/// The frame along `r` whose x̂ is `x` projected transverse to `r` (`fallback` when `x` ∥ `r`).
fn carried(x: DVec3, r: DVec3, fallback: &Frame) -> Frame {
    match (x - r * x.dot(r)).try_normalize() {
        Some(x) => Frame::new(x, r.cross(x), r),
        None => Frame::from_z_x(r, fallback.y),
    }
}

/// (cos ϑo R′_s, cos ϑo R′_p) of the pair's facet for light from `s` into `r` (T′ through the slab).
fn sp_weights(t: &WaveThinDielectric, s: DVec3, r: DVec3) -> (f64, f64) {
    let c = s.dot(facet(s, r)).clamp(0.0, 1.0);
    let (rs, rp) = t.reflectance_sp(c);
    let k = r.z.abs();
    if (r.z < 0.0) == (s.z < 0.0) {
        (k * rs, k * rp)
    } else {
        (k * (1.0 - rs), k * (1.0 - rp))
    }
}

/// The scattered lobes (both members) for every beam: see the module doc.
pub fn scatter_lobes<const N: usize>(
    t: &WaveThinDielectric,
    faces: &RoughFaces,
    beams: &mut [Beam; N],
    s: DVec3,
    r: DVec3,
    ctx: &WaveContext<N>,
) {
    let h = facet(s, r);
    if s.z == 0.0 || r.z == 0.0 || h == DVec3::ZERO {
        beams.iter_mut().for_each(darken);
        return;
    }
    let reflect = partner(s, r) == r;
    let normal = if s.z > 0.0 { DVec3::Z } else { -DVec3::Z };
    let q = DQuat::from_rotation_arc(normal, h);
    let spec = if reflect {
        t.sheet.specular_reflectance.eval(ctx.uv, ctx.wl)
    } else {
        t.sheet.specular_transmittance.eval(ctx.uv, ctx.wl)
    };
    // Frames, faces and routes are the same for every beam: only the e phases are per wavelength.
    let along = t.sheet.slab.at(ctx.uv).direction(q.inverse() * -s);
    for (i, b) in beams.iter_mut().enumerate() {
        let lambda = b.lambda_m;
        let geom = LobeGeometry::reflection(faces.k(lambda), s.truncate());
        let bracket =
            faces
                .surface
                .scattered_lobe_stokes(b, &Frame::IDENTITY, &geom, r.truncate(), true);
        let gamma = |p: &BulkPass| p.gamma(b.coherence_width_along(q * p.walk_off), b.sigma_zz);
        let (down, up) = along.passes();
        let g = [gamma(down), gamma(up)];
        let fi = turned(q, along.frame());
        let (m, fo) = if reflect {
            (
                along.reflection_mueller(lambda, g),
                turned(q, along.frame_reflected()),
            )
        } else {
            (along.transmission_mueller(lambda, g), carried(fi.x, r, &fi))
        };
        let ev = Event::between(&b.frame, fi, fo);
        let k = (1.0 - faces.alpha(lambda, s.z)) * spec[i] as f64;
        let out = m.scale(k).apply(ev.rotate(bracket));
        // (The shapes themselves are turned and mixed by `finish`: only U is needed here.)
        let (u_x, u_y) = deformations_from_pbsdf_sp(
            &m,
            |rho| sp_weights(t, s, offset_direction(r, fo.x, fo.y, rho)),
            HESSIAN_STEP,
        );
        ev.finish(b, out, u_x, u_y);
        if !(b.radiance() >= 0.0 && b.radiance().is_finite()) {
            darken(b);
        }
    }
}

//! The MIS weight of a bidirectional strategy (s, t) by the power heuristic, computed with the
//! incremental ratios of forward and reverse densities along the path (Veach 1997, §10.2; the
//! recurrence of pbrt-v4's `MISWeight`, squared for β = 2).
//!
//! For the path of strategy (s, t), the density of the same path sampled by (s + 1, t − 1) differs
//! by the factor `pdf_rev / pdf_fwd` of the vertex that changes subpath; products of such ratios
//! give every alternative's density relative to this one. Delta interactions cannot be connected
//! (their alternatives are skipped and their zero densities remapped to 1), and the endpoints of
//! the connection get their reverse densities recomputed from the connection itself. Strategies
//! the integrator does not use (t' = 1 without `lightImage`) are left out of the sum.
//!
//! Only the two vertices next to the connection on each side change densities with the strategy;
//! the sums over the vertices below them are the same for every strategy through them, so each
//! subpath keeps them per vertex ([`set_prefix_sums`], once per sample) and a weight costs O(1)
//! rather than O(s + t) (the idea of SmallVCM's recursive MIS quantities). The sums are
//! associated differently from the loop over vertices, which moves the last bits of a weight.

use super::super::vertex::Vertex;
use super::subpath::Walk;
use crate::integrators::BdptSettings;

#[inline]
fn remap0(x: f32) -> f32 {
    if x != 0.0 {
        x
    } else {
        1.0
    }
}

/// The endpoint vertices of the connection as the strategy sampled them: for s = 1 and t = 1
/// the resampled light or camera vertex replaces the subpath's own.
pub(super) struct Endpoints<'v, const N: usize> {
    pub qs: Option<&'v Vertex<N>>,
    pub pt: &'v Vertex<N>,
    /// For a surface endpoint the connection has evaluated ([`super::endpoint::SurfaceEnd::pdfs`]):
    /// `qs_pdfs` = (`qs.pdf(qs−1 → pt)`, `qs.pdf(pt → qs−1)`), `pt_pdfs` = (`pt.pdf(pt−1 → qs)`,
    /// `pt.pdf(qs → pt−1)`); `None`: computed here.
    pub qs_pdfs: Option<(f32, f32)>,
    pub pt_pdfs: Option<(f32, f32)>,
}

/// The power-heuristic weight of strategy (s, t).
pub(super) fn mis_weight<const N: usize>(
    w: &Walk<N>,
    settings: &BdptSettings,
    light: &[Vertex<N>],
    camera: &[Vertex<N>],
    s: usize,
    t: usize,
    ends: Endpoints<N>,
) -> f32 {
    if s + t == 2 {
        return 1.0;
    }
    let (scene, cam, wl) = (w.scene, w.camera, w.wl);
    let Endpoints {
        qs,
        pt,
        qs_pdfs,
        pt_pdfs,
    } = ends;
    let qs_minus = (s > 1).then(|| &light[s - 2]);
    let pt_minus = (t > 1).then(|| &camera[t - 2]);

    // Reverse densities of the connection's endpoints and their predecessors.
    let pt_rev = match (qs, qs_pdfs) {
        (Some(_), Some((to_pt, _))) => to_pt,
        (Some(q), None) => q.pdf(scene, cam, qs_minus, pt, wl),
        (None, _) => pt.pdf_light_origin(scene, pt_minus.expect("s = 0 needs t ≥ 2")),
    };
    let pt_minus_rev = pt_minus.map(|pm| match (qs, pt_pdfs) {
        (Some(_), Some((_, to_pm))) => to_pm,
        (Some(q), None) => pt.pdf(scene, cam, Some(q), pm, wl),
        (None, _) => pt.pdf_light(scene, pm),
    });
    let qs_rev = qs.map(|q| match pt_pdfs {
        Some((to_qs, _)) => to_qs,
        None => pt.pdf(scene, cam, pt_minus, q, wl),
    });
    let qs_minus_rev = qs_minus.map(|qm| match qs_pdfs {
        Some((_, to_qm)) => to_qm,
        None => qs.expect("s ≥ 2").pdf(scene, cam, Some(pt), qm, wl),
    });

    let revs = Reverse {
        pt_rev,
        pt_minus_rev,
        qs_rev,
        qs_minus_rev,
    };
    weight_of(settings.light_image, light, camera, s, t, qs, pt, &revs)
}

/// The reverse densities [`mis_weight`] recomputes at the connection (area measure).
#[derive(Clone, Copy, Debug)]
pub(super) struct Reverse {
    pub pt_rev: f32,
    pub pt_minus_rev: Option<f32>,
    pub qs_rev: Option<f32>,
    pub qs_minus_rev: Option<f32>,
}

/// (rev / fwd)², zero densities (delta interactions) remapped to 1.
#[inline]
fn ratio2(rev: f32, fwd: f32) -> f32 {
    let r = remap0(rev) / remap0(fwd);
    r * r
}

/// One step of the recurrence `C_k = R_k (used_k + C_{k−1})`; an alternative that is not used
/// and adds to nothing stays 0 even where `R_k` overflowed (the loop it replaces skipped it).
#[inline]
fn step(r2: f32, used: bool, below: f32) -> f32 {
    let x = if used { 1.0 + below } else { below };
    if x == 0.0 {
        0.0
    } else {
        r2 * x
    }
}

/// Sets every vertex's [`Vertex::mis_prefix`] once per sample: the part of the MIS sums that
/// uses only the subpaths' own densities (module doc), so that each strategy's weight costs
/// O(1) instead of a loop over both subpaths. For camera vertex k it is
/// `Σ_{i=1..k} [alternative i used] Π_{j=i..k} (rev_j / fwd_j)²`, for light vertex k the same
/// over `i = 0..k`.
#[inline]
pub(super) fn set_prefix_sums<const N: usize>(
    light_image: bool,
    light: &mut [Vertex<N>],
    camera: &mut [Vertex<N>],
) {
    let mut c = 0.0f32;
    for i in 0..camera.len() {
        if i > 0 {
            let (v, prev_delta) = (&camera[i], camera[i - 1].delta);
            // i = 1 is light tracing (t' = 1)
            let used = !v.delta && !prev_delta && (i > 1 || light_image);
            c = step(ratio2(v.pdf_rev, v.pdf_fwd), used, c);
        }
        camera[i].mis_prefix = c;
    }
    let delta_light = light.first().is_some_and(|l| l.delta_light);
    let mut c = 0.0f32;
    for i in 0..light.len() {
        let prev_delta = if i > 0 {
            light[i - 1].delta
        } else {
            delta_light
        };
        let v = &light[i];
        c = step(ratio2(v.pdf_rev, v.pdf_fwd), !v.delta && !prev_delta, c);
        light[i].mis_prefix = c;
    }
}

/// The power-heuristic weight of strategy (s, t) from the connection's reverse densities and the
/// subpaths' prefix sums ([`set_prefix_sums`]): the two vertices next to the connection on each
/// side take the recomputed densities, everything below them the stored sums.
#[allow(clippy::too_many_arguments)]
pub(super) fn weight_of<const N: usize>(
    light_image: bool,
    light: &[Vertex<N>],
    camera: &[Vertex<N>],
    s: usize,
    t: usize,
    qs: Option<&Vertex<N>>,
    pt: &Vertex<N>,
    revs: &Reverse,
) -> f32 {
    // Camera side: move vertices t−1, t−2, … 1 to the light subpath (t' = 1 only with lightImage).
    let cam_sum = if t >= 2 {
        let below = if t >= 3 {
            let v = &camera[t - 2];
            let rev = revs.pt_minus_rev.unwrap_or(v.pdf_rev);
            let used = !v.delta && !camera[t - 3].delta && (t - 2 > 1 || light_image);
            step(ratio2(rev, v.pdf_fwd), used, camera[t - 3].mis_prefix)
        } else {
            0.0
        };
        let used = !camera[t - 2].delta && (t - 1 > 1 || light_image);
        step(ratio2(revs.pt_rev, pt.pdf_fwd), used, below)
    } else {
        0.0
    };
    // Light side: move vertices s−1, … 0 to the camera subpath (the light endpoint: the
    // resampled one for s = 1).
    let light_sum = match qs {
        None => 0.0,
        Some(q) => {
            let delta_light = if s == 1 { q } else { &light[0] }.delta_light;
            let below = if s >= 2 {
                let v = &light[s - 2];
                let rev = revs.qs_minus_rev.unwrap_or(v.pdf_rev);
                let (prev_delta, deeper) = if s >= 3 {
                    (light[s - 3].delta, light[s - 3].mis_prefix)
                } else {
                    (delta_light, 0.0)
                };
                step(ratio2(rev, v.pdf_fwd), !v.delta && !prev_delta, deeper)
            } else {
                0.0
            };
            let prev_delta = if s >= 2 {
                light[s - 2].delta
            } else {
                delta_light
            };
            step(
                ratio2(revs.qs_rev.unwrap_or(0.0), q.pdf_fwd),
                !prev_delta,
                below,
            )
        }
    };
    let w = 1.0 / (1.0 + (cam_sum + light_sum));
    if w.is_finite() {
        w
    } else {
        0.0
    }
}

#[cfg(test)]
#[path = "mis_tests.rs"]
mod tests;

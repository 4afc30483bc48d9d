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

    let mut sum = 0.0f32;

    // Camera side: move vertices t−1, t−2, … 1 to the light subpath.
    let cam_at = |i: usize| -> (f32, f32, bool) {
        if i + 1 == t {
            (pt.pdf_fwd, pt_rev, false)
        } else if i + 2 == t {
            let v = &camera[i];
            (v.pdf_fwd, pt_minus_rev.unwrap_or(v.pdf_rev), v.delta)
        } else {
            let v = &camera[i];
            (v.pdf_fwd, v.pdf_rev, v.delta)
        }
    };
    let mut ri = 1.0f32;
    for i in (1..t).rev() {
        let (fwd, rev, delta) = cam_at(i);
        let r = remap0(rev) / remap0(fwd);
        ri *= r * r;
        // (vertex i − 1 < t − 1 keeps its own delta flag)
        let prev_delta = camera[i - 1].delta;
        // the alternative with i camera vertices; i = 1 is light tracing (t' = 1)
        let available = i > 1 || settings.light_image;
        if !delta && !prev_delta && available {
            sum += ri;
        }
    }

    // Light side: move vertices s−1, … 0 to the camera subpath.
    if let Some(q) = qs {
        let light_at = |i: usize| -> (f32, f32, bool) {
            if i + 1 == s {
                (q.pdf_fwd, qs_rev.unwrap_or(0.0), false)
            } else if i + 2 == s {
                let v = &light[i];
                (v.pdf_fwd, qs_minus_rev.unwrap_or(v.pdf_rev), v.delta)
            } else {
                let v = &light[i];
                (v.pdf_fwd, v.pdf_rev, v.delta)
            }
        };
        // the light endpoint: the resampled one for s = 1
        let origin = if s == 1 { q } else { &light[0] };
        let delta_light = origin.delta_light;
        let mut ri = 1.0f32;
        for i in (0..s).rev() {
            let (fwd, rev, delta) = light_at(i);
            let r = remap0(rev) / remap0(fwd);
            ri *= r * r;
            // (vertex i − 1 < s − 1 keeps its own delta flag)
            let prev_delta = if i > 0 { light[i - 1].delta } else { delta_light };
            if !delta && !prev_delta {
                sum += ri;
            }
        }
    }
    let w = 1.0 / (1.0 + sum);
    if w.is_finite() {
        w
    } else {
        0.0
    }
}

//! Linear combinations of BSDFs, shared by `mixturebsdf` and `blendbsdf`:
//! `f = Σ wᵢ fᵢ`, sampled by choosing component `i` with probability `pᵢ` (Σ pᵢ = 1).

use super::{Bsdf, BsdfContext, BsdfSample};
use crate::sampling::ONE_MINUS_EPSILON;
use glam::{Vec2, Vec3};
use plt_spectrum::SampledSpectrum;

/// `Σ wᵢ fᵢ(wi, wo)`.
#[inline]
pub(crate) fn eval<const N: usize>(
    parts: &[Bsdf],
    weight: impl Fn(usize) -> f32,
    wi: Vec3,
    wo: Vec3,
    ctx: &BsdfContext<N>,
) -> SampledSpectrum<N> {
    let mut f = SampledSpectrum::zero();
    for (i, b) in parts.iter().enumerate() {
        let w = weight(i);
        if w > 0.0 {
            f += b.eval(wi, wo, ctx) * w;
        }
    }
    f
}

/// `Σ pᵢ pdfᵢ(wi, wo)`.
#[inline]
pub(crate) fn pdf<const N: usize>(
    parts: &[Bsdf],
    prob: impl Fn(usize) -> f32,
    wi: Vec3,
    wo: Vec3,
    ctx: &BsdfContext<N>,
) -> f32 {
    let mut p = 0.0;
    for (i, b) in parts.iter().enumerate() {
        let q = prob(i);
        if q > 0.0 {
            p += b.pdf(wi, wo, ctx) * q;
        }
    }
    p
}

/// Picks a component with `u` (reused, remapped into the component), samples it, and returns
/// the mixture's sample: for a delta lobe weight `wᵢ/pᵢ` × the component's weight and pdf
/// `pᵢ` × its pdf; otherwise the mixture's full `eval` and `pdf` at the sampled direction.
pub(crate) fn sample<const N: usize>(
    parts: &[Bsdf],
    weight: impl Fn(usize) -> f32,
    prob: impl Fn(usize) -> f32,
    wi: Vec3,
    u: f32,
    u2: Vec2,
    ctx: &BsdfContext<N>,
) -> Option<BsdfSample<N>> {
    let mut acc = 0.0;
    let mut chosen = None;
    for i in 0..parts.len() {
        let p = prob(i);
        if p > 0.0 && (u < acc + p || i + 1 == parts.len()) {
            chosen = Some((i, ((u - acc) / p).clamp(0.0, ONE_MINUS_EPSILON)));
            break;
        }
        acc += p;
    }
    let (i, ui) = chosen?;
    let (p, w) = (prob(i), weight(i));
    let s = parts[i].sample(wi, ui, u2, ctx)?;
    if s.delta {
        return BsdfSample::delta(s.wo, s.weight() * (w / p), s.pdf * p, s.flags, s.eta);
    }
    let pdf = pdf(parts, &prob, wi, s.wo, ctx);
    (pdf > 0.0).then(|| {
        BsdfSample::smooth(
            s.wo,
            eval(parts, &weight, wi, s.wo, ctx),
            pdf,
            s.flags,
            s.eta,
        )
    })
}

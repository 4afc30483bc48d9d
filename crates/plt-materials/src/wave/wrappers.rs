//! Wrappers of wave children: `twosided`, `mask`, `mixturebsdf`/`blendbsdf`.
//!
//! - `twosided`: light arriving from below (ŝ·ẑ < 0, decided on the f32 direction in every method)
//!   sees the back child in the mirrored frame z → −z, as Mitsuba's twosided does: the back's
//!   grooves, optic axis and anisotropy point the same way in the world as the front's. Every method
//!   mirrors — the envelope (eval, sample, pdf, the scalar, exactly the classical plugin's, so a
//!   depolarising scene samples the paths `bdpt` samples) and the beams, so the sampled directions
//!   and the beams see the same back. A mirror reverses handedness: each beam is re-expressed in the
//!   right-handed frame (Mx̂, −Mŷ, Mẑ), which changes the signs of its diagonal and circular
//!   polarisation (χ, ς) and of its shape matrices' off-diagonals ([`mirror_beam`]); the child computes
//!   in right-handed frames as always.
//! - `mask`: the opacity scales the child, the rest passes straight through (a delta of weight
//!   1 − opacity, beams unchanged).
//! - `bumpmap`, `normalmap`: the child sees directions and beams in the perturbed frame (a proper
//!   rotation of the shading frame), with the classical plugins' cosine rescaling and light-leak guard.
//! - mixtures: f = Σ wᵢ fᵢ. Beams scattered by the parts are added incoherently (Property 3.2): the
//!   Stokes vectors sum exactly; a beam has one pair of shape matrices, so the sum takes those of the
//!   part carrying the most power (an approximation, exact when one part dominates or the parts agree).

use super::polarised::Polarised;
use super::state::{frame_to_local, frame_to_world};
use super::{darken, pass_through_scalar, scale_beam, WaveBsdf, WaveContext};
use crate::bsdf::perturbed::Perturbed;
use crate::sampling::ONE_MINUS_EPSILON;
use crate::texture::{FloatTexture, Texture};
use crate::{BsdfContext, BsdfFlags, BsdfSample};
use glam::{DVec3, Vec2, Vec3};
use plt_beam::{Beam, Frame, FrameChange, Stokes};
use plt_spectrum::SampledSpectrum;

/// Mixture weights: constant (`mixturebsdf`) or a blend texture (`blendbsdf`, two parts).
#[derive(Clone, Debug)]
pub enum MixWeights {
    Constant { weights: Vec<f32>, probs: Vec<f32> },
    Blend(FloatTexture),
}

#[derive(Clone, Debug)]
pub enum Wrapper {
    TwoSided {
        front: WaveBsdf,
        back: WaveBsdf,
    },
    Mask {
        opacity: Texture,
        nested: WaveBsdf,
    },
    Mix {
        parts: Vec<WaveBsdf>,
        weights: MixWeights,
    },
    /// `bumpmap`, `normalmap`: the child sees the perturbed shading frame.
    Perturbed {
        map: PerturbMap,
        nested: WaveBsdf,
    },
}

/// Where a perturbed frame comes from (the classical plugin computes it).
#[derive(Clone, Debug)]
pub enum PerturbMap {
    Bump(crate::bsdf::bumpmap::BumpMap),
    Normal(crate::bsdf::normalmap::NormalMap),
}

impl PerturbMap {
    fn frame<const N: usize>(&self, ctx: &BsdfContext<N>) -> Option<Perturbed> {
        match self {
            PerturbMap::Bump(b) => b.frame(ctx),
            PerturbMap::Normal(n) => n.frame(ctx),
        }
    }
}

/// Mitsuba's twosided mirror z → −z.
#[inline]
fn flip(v: Vec3) -> Vec3 {
    Vec3::new(v.x, v.y, -v.z)
}

#[inline]
fn flip64(v: DVec3) -> DVec3 {
    DVec3::new(v.x, v.y, -v.z)
}

/// `b` seen in the world mirrored by z → −z, in the right-handed frame (Mx̂, −Mŷ, Mẑ): along that
/// ŷ the field's y component changes sign, so χ, ς and the shape matrices' off-diagonals do. Its
/// own inverse.
fn mirror_beam(b: &mut Beam) {
    let f = b.frame;
    b.frame = Frame::new(flip64(f.x), -flip64(f.y), flip64(f.z));
    b.chi = -b.chi;
    b.varsigma = -b.varsigma;
    for m in [&mut b.theta_x, &mut b.theta_y] {
        m.x_axis.y = -m.x_axis.y;
        m.y_axis.x = -m.y_axis.x;
    }
}

/// Whether light from `s` (its f32 z) sees a two-sided wrapper's back: one test for every method.
#[inline]
fn on_back(z: f32) -> bool {
    z < 0.0
}

impl MixWeights {
    /// (evaluation weight, sampling probability) of part `i` at `uv`.
    fn at(&self, i: usize, uv: Vec2) -> (f32, f32) {
        match self {
            MixWeights::Constant { weights, probs } => (weights[i], probs[i]),
            MixWeights::Blend(t) => {
                let w = t.eval(uv).clamp(0.0, 1.0);
                let v = if i == 0 { 1.0 - w } else { w };
                (v, v)
            }
        }
    }
}

impl Wrapper {
    pub fn eval<const N: usize>(
        &self,
        wi: Vec3,
        wo: Vec3,
        ctx: &BsdfContext<N>,
    ) -> SampledSpectrum<N> {
        match self {
            Wrapper::TwoSided { front, back } => {
                if on_back(wi.z) {
                    back.eval(flip(wi), flip(wo), ctx)
                } else {
                    front.eval(wi, wo, ctx)
                }
            }
            Wrapper::Mask { opacity, nested } => {
                nested.eval(wi, wo, ctx) * opacity.eval(ctx.uv, ctx.wl)
            }
            Wrapper::Mix { parts, weights } => {
                let mut f = SampledSpectrum::zero();
                for (i, p) in parts.iter().enumerate() {
                    let w = weights.at(i, ctx.uv).0;
                    if w > 0.0 {
                        f += p.eval(wi, wo, ctx) * w;
                    }
                }
                f
            }
            Wrapper::Perturbed { map, nested } => match map.frame(ctx) {
                Some(p) => p.eval(nested, wi, wo, ctx),
                None => nested.eval(wi, wo, ctx),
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
        match self {
            Wrapper::TwoSided { front, back } => {
                if on_back(wi.z) {
                    let mut s = back.sample(flip(wi), u, u2, ctx)?;
                    s.wo = flip(s.wo);
                    Some(s)
                } else {
                    front.sample(wi, u, u2, ctx)
                }
            }
            Wrapper::Mask { opacity, nested } => {
                let alpha = opacity.eval(ctx.uv, ctx.wl);
                let p = alpha.average().clamp(0.0, 1.0);
                if u < p {
                    let s = nested.sample(wi, (u / p).min(ONE_MINUS_EPSILON), u2, ctx)?;
                    if s.delta {
                        return BsdfSample::delta(
                            s.wo,
                            s.weight() * alpha / p,
                            s.pdf * p,
                            s.flags,
                            s.eta,
                        );
                    }
                    return Some(BsdfSample::smooth(
                        s.wo,
                        s.f * alpha,
                        s.pdf * p,
                        s.flags,
                        s.eta,
                    ));
                }
                let w = (SampledSpectrum::splat(1.0) - alpha) / (1.0 - p);
                BsdfSample::delta(
                    -wi,
                    w,
                    1.0 - p,
                    BsdfFlags::NULL | BsdfFlags::TRANSMISSION,
                    1.0,
                )
            }
            Wrapper::Mix { parts, weights } => {
                let mut acc = 0.0;
                for (i, part) in parts.iter().enumerate() {
                    let (w, p) = weights.at(i, ctx.uv);
                    if p <= 0.0 {
                        continue;
                    }
                    if u < acc + p || i + 1 == parts.len() {
                        let v = ((u - acc) / p).clamp(0.0, ONE_MINUS_EPSILON);
                        let s = part.sample(wi, v, u2, ctx)?;
                        if s.delta {
                            return BsdfSample::delta(
                                s.wo,
                                s.weight() * (w / p),
                                s.pdf * p,
                                s.flags,
                                s.eta,
                            );
                        }
                        let f = self.eval(wi, s.wo, ctx);
                        let pdf = self.pdf(wi, s.wo, ctx);
                        return (pdf > 0.0)
                            .then(|| BsdfSample::smooth(s.wo, f, pdf, s.flags, s.eta));
                    }
                    acc += p;
                }
                None
            }
            Wrapper::Perturbed { map, nested } => match map.frame(ctx) {
                Some(p) => p.sample(nested, wi, u, u2, ctx),
                None => nested.sample(wi, u, u2, ctx),
            },
        }
    }

    pub fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
        match self {
            Wrapper::TwoSided { front, back } => {
                if on_back(wi.z) {
                    back.pdf(flip(wi), flip(wo), ctx)
                } else {
                    front.pdf(wi, wo, ctx)
                }
            }
            Wrapper::Mask { opacity, nested } => {
                let p = opacity.eval(ctx.uv, ctx.wl).average().clamp(0.0, 1.0);
                nested.pdf(wi, wo, ctx) * p
            }
            Wrapper::Mix { parts, weights } => parts
                .iter()
                .enumerate()
                .map(|(i, b)| weights.at(i, ctx.uv).1 * b.pdf(wi, wo, ctx))
                .sum(),
            Wrapper::Perturbed { map, nested } => match map.frame(ctx) {
                Some(p) => p.pdf(nested, wi, wo, ctx),
                None => nested.pdf(wi, wo, ctx),
            },
        }
    }

    pub fn flags(&self) -> BsdfFlags {
        match self {
            Wrapper::TwoSided { front, back } => front.flags() | back.flags(),
            Wrapper::Mask { nested, .. } => {
                nested.flags() | BsdfFlags::NULL | BsdfFlags::TRANSMISSION | BsdfFlags::DELTA
            }
            Wrapper::Mix { parts, .. } => parts.iter().fold(BsdfFlags::NONE, |f, b| f | b.flags()),
            Wrapper::Perturbed { nested, .. } => nested.flags(),
        }
    }

    pub fn eval_scalar<const N: usize>(
        &self,
        s: Vec3,
        r: Vec3,
        delta: bool,
        ctx: &WaveContext<N>,
    ) -> SampledSpectrum<N> {
        match self {
            Wrapper::TwoSided { front, back } => {
                if on_back(s.z) {
                    back.eval_scalar(flip(s), flip(r), delta, ctx)
                } else {
                    front.eval_scalar(s, r, delta, ctx)
                }
            }
            Wrapper::Mask { opacity, nested } => {
                let a = opacity.eval(ctx.uv, ctx.wl);
                let through = pass_through_scalar::<N>(s, r, delta);
                nested.eval_scalar(s, r, delta, ctx) * a
                    + through * (SampledSpectrum::splat(1.0) - a)
            }
            Wrapper::Mix { parts, weights } => {
                let mut f = SampledSpectrum::zero();
                for (i, p) in parts.iter().enumerate() {
                    let w = weights.at(i, ctx.uv).0;
                    if w > 0.0 {
                        f += p.eval_scalar(s, r, delta, ctx) * w;
                    }
                }
                f
            }
            Wrapper::Perturbed { map, nested } => {
                let Some(p) = map.frame(&ctx.bsdf()) else {
                    return nested.eval_scalar(s, r, delta, ctx);
                };
                let f = p.to_beam();
                let (ps, pr) = (f.to_local(s.as_dvec3()), f.to_local(r.as_dvec3()));
                if ps.z * s.z as f64 <= 0.0 || pr.z * r.z as f64 <= 0.0 || s.z == 0.0 {
                    return SampledSpectrum::zero();
                }
                // The integrator's cosine at the light side is the original frame's (as classically).
                nested.eval_scalar(ps.as_vec3(), pr.as_vec3(), delta, ctx)
                    * (ps.z.abs() / s.z.abs() as f64) as f32
            }
        }
    }

    /// [`WaveBsdf::scatter_beams_known`]: a two-sided wrapper forwards to the side it shows (the
    /// back in the mirrored frame, as [`Self::scatter_beams`]); everything else evaluates apart
    /// (the scalar only when not `known`).
    pub fn scatter_beams_scalar<const N: usize>(
        &self,
        beams: &mut [Beam; N],
        s: DVec3,
        r: DVec3,
        delta: bool,
        ctx: &WaveContext<N>,
        known: Option<&SampledSpectrum<N>>,
    ) -> SampledSpectrum<N> {
        match self {
            Wrapper::TwoSided { front, back } => {
                if !on_back(s.as_vec3().z) {
                    return front.scatter_beams_known(beams, s, r, delta, ctx, known);
                }
                beams.iter_mut().for_each(mirror_beam);
                let f = back.scatter_beams_known(beams, flip64(s), flip64(r), delta, ctx, known);
                beams.iter_mut().for_each(mirror_beam);
                f
            }
            _ => {
                self.scatter_beams(beams, s, r, delta, ctx);
                known
                    .copied()
                    .unwrap_or_else(|| self.eval_scalar(s.as_vec3(), r.as_vec3(), delta, ctx))
            }
        }
    }

    /// [`WaveBsdf::scatter_polarised`]: a two-sided wrapper forwards to the side it shows (the back
    /// in the mirrored frame); everything else goes through coherence-blind beams.
    pub fn scatter_polarised<const N: usize>(
        &self,
        light: &mut Polarised<N>,
        s: DVec3,
        r: DVec3,
        delta: bool,
        ctx: &WaveContext<N>,
    ) -> SampledSpectrum<N> {
        match self {
            Wrapper::TwoSided { front, back } => {
                if !on_back(s.as_vec3().z) {
                    return front.scatter_polarised(light, s, r, delta, ctx);
                }
                light.mirror();
                let f = back.scatter_polarised(light, flip64(s), flip64(r), delta, ctx);
                light.mirror();
                f
            }
            _ => light.through_beams(ctx.wl, |beams| {
                self.scatter_beams_scalar(beams, s, r, delta, ctx, None)
            }),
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
        match self {
            Wrapper::TwoSided { front, back } => {
                if !on_back(s.as_vec3().z) {
                    return front.scatter_beams(beams, s, r, delta, ctx);
                }
                beams.iter_mut().for_each(mirror_beam);
                back.scatter_beams(beams, flip64(s), flip64(r), delta, ctx);
                beams.iter_mut().for_each(mirror_beam);
            }
            Wrapper::Mask { opacity, nested } => {
                let a = opacity.eval(ctx.uv, ctx.wl);
                let through = pass_through_scalar::<N>(s.as_vec3(), r.as_vec3(), delta);
                if through.max_component() > 0.0 {
                    for (i, b) in beams.iter_mut().enumerate() {
                        scale_beam(b, ((1.0 - a[i]) * through[i]) as f64);
                    }
                } else {
                    nested.scatter_beams(beams, s, r, delta, ctx);
                    for (i, b) in beams.iter_mut().enumerate() {
                        scale_beam(b, a[i] as f64);
                    }
                }
            }
            Wrapper::Perturbed { map, nested } => {
                let Some(p) = map.frame(&ctx.bsdf()) else {
                    return nested.scatter_beams(beams, s, r, delta, ctx);
                };
                let f = p.to_beam();
                let (ps, pr) = (f.to_local(s), f.to_local(r));
                if ps.z * s.z <= 0.0 || pr.z * r.z <= 0.0 || s.z == 0.0 {
                    beams.iter_mut().for_each(darken);
                    return;
                }
                for b in beams.iter_mut() {
                    b.frame = frame_to_local(&f, &b.frame);
                }
                nested.scatter_beams(beams, ps, pr, delta, ctx);
                let k = ps.z.abs() / s.z.abs();
                for b in beams.iter_mut() {
                    b.frame = frame_to_world(&f, &b.frame);
                    scale_beam(b, k);
                }
            }
            Wrapper::Mix { parts, weights } => {
                let incident = *beams;
                let mut acc = BeamSum::new();
                for (k, p) in parts.iter().enumerate() {
                    let w = weights.at(k, ctx.uv).0 as f64;
                    if !(w > 0.0) {
                        continue;
                    }
                    let mut tmp = incident;
                    p.scatter_beams(&mut tmp, s, r, delta, ctx);
                    acc.add(beams, &tmp, w);
                }
                acc.finish(beams);
            }
        }
    }

    pub fn model_name(&self) -> &'static str {
        match self {
            Wrapper::Perturbed { .. } => "perturbed frame",
            Wrapper::TwoSided { .. } => "two-sided",
            Wrapper::Mask { .. } => "mask",
            Wrapper::Mix { .. } => "incoherent mixture",
        }
    }
}

/// An incoherent sum of scattered beams (mixtures, coat + base): Stokes vectors add in a common frame
/// (the outgoing frame of the first lit part); the shape matrices are those of the brightest part.
pub(super) struct BeamSum<const N: usize> {
    sum: [Stokes; N],
    best: [f64; N],
}

impl<const N: usize> BeamSum<N> {
    pub(super) fn new() -> Self {
        BeamSum {
            sum: [Stokes::default(); N],
            best: [0.0; N],
        }
    }

    /// Adds `w` × the scattered beams `tmp`; `beams` holds the running result's beams. The change
    /// from a part's frame to the result's is found once for the beams that share both frames.
    pub(super) fn add(&mut self, beams: &mut [Beam; N], tmp: &[Beam; N], w: f64) {
        let mut last: Option<(Frame, Frame, FrameChange)> = None;
        for i in 0..N {
            let st = tmp[i].stokes();
            let power = w * st.0.x;
            if !(power > 0.0) {
                continue;
            }
            if self.best[i] == 0.0 {
                beams[i] = tmp[i];
                self.sum[i] = Stokes(st.0 * w);
                self.best[i] = power;
                continue;
            }
            let (from, to) = (tmp[i].frame, beams[i].frame);
            let change = match last {
                Some((f, t, c)) if f == from && t == to => c,
                _ => last.insert((from, to, FrameChange::new(&from, &to))).2,
            };
            self.sum[i] = Stokes(self.sum[i].0 + change.stokes(st).0 * w);
            if power > self.best[i] {
                beams[i] = change.apply(&tmp[i]);
                self.best[i] = power;
            }
        }
    }

    /// Writes the sums into `beams` (dark where no part was lit).
    pub(super) fn finish(self, beams: &mut [Beam; N]) {
        for ((b, best), sum) in beams.iter_mut().zip(self.best).zip(self.sum) {
            if best > 0.0 {
                b.set_stokes(sum);
            } else {
                darken(b);
            }
        }
    }
}

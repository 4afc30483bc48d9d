//! A shading frame perturbed by `bumpmap` or `normalmap`, in the coordinates of the original
//! local frame, and the forwarding of a nested BSDF through it.
//!
//! The nested BSDF sees directions in the perturbed frame. Its `f` excludes the cosine of the
//! perturbed normal while the integrator multiplies by the original one, so `f` is rescaled by
//! `|cos θo′| / |cos θo|` — what Mitsuba 0.6 does implicitly by returning the nested `f·cos θo′`.
//! Directions whose side differs between the two frames are dropped (0.6's light-leak guard).

use super::{BsdfContext, BsdfSample, ScalarBsdf};
use glam::{Vec2, Vec3};
use plt_spectrum::SampledSpectrum;

/// An orthonormal frame `(s, t, n)` given in the original local frame.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Perturbed {
    s: Vec3,
    t: Vec3,
    n: Vec3,
}

impl Perturbed {
    /// From a unit normal and a tangent to orthogonalise against it; `None` if degenerate.
    pub(crate) fn new(n: Vec3, tangent: Vec3) -> Option<Self> {
        let n = n.try_normalize()?;
        let s = (tangent - n * n.dot(tangent)).try_normalize()?;
        Some(Perturbed {
            s,
            t: n.cross(s),
            n,
        })
    }

    /// The perturbed frame as plt-beam's f64 frame (in the original local frame's coordinates).
    pub(crate) fn to_beam(self) -> plt_beam::Frame {
        plt_beam::Frame::from_z_x(self.n.as_dvec3(), self.s.as_dvec3())
    }

    #[inline]
    fn to_local(self, v: Vec3) -> Vec3 {
        Vec3::new(v.dot(self.s), v.dot(self.t), v.dot(self.n))
    }

    #[inline]
    fn to_outer(self, v: Vec3) -> Vec3 {
        self.s * v.x + self.t * v.y + self.n * v.z
    }

    /// The context for the nested BSDF: tangents re-expressed in the perturbed frame.
    #[inline]
    pub(crate) fn context<'a, const N: usize>(
        &self,
        ctx: &BsdfContext<'a, N>,
    ) -> BsdfContext<'a, N> {
        let mut c = *ctx;
        c.dpdu = self.to_local(ctx.dpdu);
        c.dpdv = self.to_local(ctx.dpdv);
        c
    }

    pub(crate) fn eval<const N: usize>(
        &self,
        nested: &(impl ScalarBsdf + ?Sized),
        wi: Vec3,
        wo: Vec3,
        ctx: &BsdfContext<N>,
    ) -> SampledSpectrum<N> {
        let (pi, po) = (self.to_local(wi), self.to_local(wo));
        if wo.z * po.z <= 0.0 || wo.z == 0.0 {
            return SampledSpectrum::zero();
        }
        nested.eval(pi, po, &self.context(ctx)) * (po.z.abs() / wo.z.abs())
    }

    pub(crate) fn pdf<const N: usize>(
        &self,
        nested: &(impl ScalarBsdf + ?Sized),
        wi: Vec3,
        wo: Vec3,
        ctx: &BsdfContext<N>,
    ) -> f32 {
        let (pi, po) = (self.to_local(wi), self.to_local(wo));
        if wo.z * po.z <= 0.0 {
            return 0.0;
        }
        nested.pdf(pi, po, &self.context(ctx))
    }

    pub(crate) fn sample<const N: usize>(
        &self,
        nested: &(impl ScalarBsdf + ?Sized),
        wi: Vec3,
        u: f32,
        u2: Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        let mut s = nested.sample(self.to_local(wi), u, u2, &self.context(ctx))?;
        let wo = self.to_outer(s.wo);
        if wo.z * s.wo.z <= 0.0 || wo.z == 0.0 {
            return None;
        }
        s.f *= s.wo.z.abs() / wo.z.abs();
        s.wo = wo;
        Some(s)
    }
}

//! [`Vertex`]: a point of a light-transport path, shared by `path` (the scattering vertex a ray left
//! from, for MIS) and `bdpt` (every vertex of both subpaths, with the densities of its MIS
//! recurrence) — pbrt-v4's `Vertex`, in Mitsuba 0.6's conventions.
//!
//! Densities: `pdf_fwd` is the density of this vertex when sampled from its predecessor on its
//! own subpath, `pdf_rev` when sampled from its successor going the other way; both per unit area
//! (per solid angle for a vertex of an infinite light, which has no position), 0 for delta
//! interactions. `pdf_dir` is the solid-angle density of the direction that left this vertex.

use crate::emitters::Emitter;
use crate::scene::Scene;
use crate::sensors::Importance;
use glam::{Vec2, Vec3};
use plt_geometry::Hit;
use plt_materials::{Bsdf, BsdfContext, Frame, TransportMode};
use plt_spectrum::{SampledSpectrum, SampledWavelengths};

/// What a vertex is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VertexKind {
    /// The lens point of the sensor.
    Camera,
    /// A point on (or a direction from) an emitter.
    Light,
    /// A scattering point on a surface.
    Surface,
}

/// A path vertex; see the module doc.
#[derive(Clone, Copy, Debug)]
pub struct Vertex<const N: usize> {
    pub kind: VertexKind,
    pub p: Vec3,
    pub p_error: Vec3,
    /// Geometric normal (surfaces, area lights); zero where there is none (point lights, the
    /// camera); the propagation direction for infinite lights.
    pub ng: Vec3,
    /// Shading frame (surfaces).
    pub frame: Frame,
    pub uv: Vec2,
    /// World tangents (for BSDFs that read them).
    pub dpdu: Vec3,
    pub dpdv: Vec3,
    pub shape: u32,
    /// Triangle index within a mesh (for vertex colours).
    pub prim: u32,
    /// The instance a surface vertex was hit through ([`plt_geometry::NO_INSTANCE`]: none).
    pub instance: u32,
    /// The emitter of a light vertex, or the area light of an emitting surface.
    pub light: Option<u32>,
    /// A vertex of an infinite light (environment, sun, directional): a direction, not a point.
    pub infinite: bool,
    /// A delta interaction here (specular BSDF lobe).
    pub delta: bool,
    /// A light vertex whose emission, as sampled, is a delta in position or direction (point,
    /// spot, directional, collimated lights; the point-like sun of a `sunsky`, which is so only
    /// for the samples that chose it): no camera path can hit it.
    pub delta_light: bool,
    /// A surface vertex whose BSDF is all delta lobes (cannot be connected to), cached from
    /// [`Bsdf::is_delta`] when the vertex is made: bdpt asks it for every strategy through the
    /// vertex, and the flags of nested BSDFs are a recursive walk.
    pub delta_bsdf: bool,
    /// Path throughput up to and including this vertex.
    pub beta: SampledSpectrum<N>,
    pub pdf_fwd: f32,
    pub pdf_rev: f32,
    /// Solid-angle density of the direction sampled at this vertex (0 for delta lobes).
    pub pdf_dir: f32,
    /// Unit direction towards the predecessor on this vertex's own subpath.
    pub wi: Vec3,
    /// Cached when a surface vertex is made, for every connection through it: `wi` in the
    /// shading frame, and |wi·ns|, |wi·ng| (the incident side of [`shading_correction`]).
    pub wi_local: Vec3,
    pub wi_cos_ns: f32,
    pub wi_cos_ng: f32,
    /// bdpt's MIS: the sum over this vertex and those below it on its subpath of their stored
    /// density ratios (`bdpt::mis::set_prefix_sums`).
    pub mis_prefix: f32,
    /// Texture footprint (∂uv/∂x, ∂uv/∂y per pixel) of camera-subpath surface vertices, from the
    /// camera ray differentials as `path` follows them, and whether they are a scattered ray's
    /// ([`plt_geometry::RayDifferential::scattered`]); `None` elsewhere (level-0 lookups).
    pub duv: Option<(Vec2, Vec2, bool)>,
    /// The diffuse reflectance a surface vertex's BSDF reads from the side of `wi`
    /// ([`Bsdf::diffuse_reflectance`]), looked up once by [`Vertex::look_up_reflectance`] and
    /// passed in every [`Vertex::context`]: bdpt evaluates the BSDF at a vertex for every
    /// connection through it, and with the texture lookup (an RGB upsampling) repeated each time.
    pub reflectance: Option<SampledSpectrum<N>>,
    /// The origin of the ray the walk left a surface vertex by ([`plt_geometry::Hit::spawn_ray`])
    /// and whether it was offset below `ng` ([`plt_geometry::offset_is_below`]): the offset
    /// origin depends on the direction only by that side, so bdpt's shadow rays from the vertex
    /// to that side start there instead of offsetting the point again.
    pub exit: Option<(bool, Vec3)>,
}

impl<const N: usize> Vertex<N> {
    fn blank(kind: VertexKind, p: Vec3) -> Self {
        Vertex {
            kind,
            p,
            p_error: Vec3::ZERO,
            ng: Vec3::ZERO,
            frame: Frame::from_normal(Vec3::Z),
            uv: Vec2::ZERO,
            dpdu: Vec3::X,
            dpdv: Vec3::Y,
            prim: 0,
            instance: plt_geometry::NO_INSTANCE,
            shape: u32::MAX,
            light: None,
            infinite: false,
            delta: false,
            delta_light: false,
            delta_bsdf: false,
            beta: SampledSpectrum::zero(),
            pdf_fwd: 0.0,
            pdf_rev: 0.0,
            pdf_dir: 0.0,
            wi: Vec3::ZERO,
            wi_local: Vec3::ZERO,
            wi_cos_ns: 0.0,
            wi_cos_ng: 0.0,
            mis_prefix: 0.0,
            duv: None,
            reflectance: None,
            exit: None,
        }
    }

    /// The camera endpoint at lens point `lens`.
    pub fn camera(lens: Vec3, forward: Vec3, beta: SampledSpectrum<N>) -> Self {
        let mut v = Self::blank(VertexKind::Camera, lens);
        v.ng = forward;
        v.beta = beta;
        v
    }

    /// A light endpoint at `p` (normal `n`, zero for point lights) of emitter `light`.
    pub fn light(light: u32, p: Vec3, n: Vec3, beta: SampledSpectrum<N>, pdf_fwd: f32) -> Self {
        let mut v = Self::blank(VertexKind::Light, p);
        v.ng = n;
        v.light = Some(light);
        v.beta = beta;
        v.pdf_fwd = pdf_fwd;
        v
    }

    /// The endpoint of a camera path that escaped towards the infinite lights along `dir` from
    /// `origin`.
    pub fn escaped(origin: Vec3, dir: Vec3, beta: SampledSpectrum<N>, pdf_fwd: f32) -> Self {
        let mut v = Self::blank(VertexKind::Light, origin + dir);
        v.ng = -dir;
        v.infinite = true;
        v.beta = beta;
        v.pdf_fwd = pdf_fwd;
        v.wi = -dir;
        v
    }

    /// A scattering vertex at `hit`, reached along `-wi`. Always inlined: made out of line (by
    /// the inliner's budget for bdpt's walk), it is returned through the stack and copied.
    #[inline(always)]
    pub fn surface(
        scene: &Scene,
        hit: &Hit,
        wi: Vec3,
        beta: SampledSpectrum<N>,
        pdf_fwd: f32,
    ) -> Self {
        let mut v = Self::blank(VertexKind::Surface, hit.p);
        v.p_error = hit.p_error;
        v.ng = hit.ng;
        v.frame = Frame::from_normal_tangent(hit.ns, hit.dpdu);
        v.uv = hit.uv;
        v.dpdu = hit.dpdu;
        v.dpdv = hit.dpdv;
        v.shape = hit.shape;
        v.prim = hit.prim;
        v.instance = hit.instance;
        v.light = scene.emitters.area_light(hit.shape).map(|l| l as u32);
        v.delta_bsdf = scene.bsdfs[hit.shape as usize].is_delta();
        v.beta = beta;
        v.pdf_fwd = pdf_fwd;
        v.wi = wi;
        v.wi_local = v.frame.to_local(wi);
        v.wi_cos_ns = wi.dot(v.frame.n).abs();
        v.wi_cos_ng = wi.dot(v.ng).abs();
        v
    }

    /// Whether a connection can be made to this vertex (it is not a pure delta).
    #[inline]
    pub fn connectible(&self, scene: &Scene) -> bool {
        match self.kind {
            VertexKind::Camera => true,
            VertexKind::Light => match self.light {
                Some(l) => !emitter_has_delta_direction(scene.emitters.get(l as usize)),
                None => false,
            },
            VertexKind::Surface => !self.delta_bsdf,
        }
    }

    /// The BSDF of a surface vertex.
    #[inline]
    pub fn bsdf<'s>(&self, scene: &'s Scene) -> &'s Bsdf {
        &scene.bsdfs[self.shape as usize]
    }

    /// The BSDF query context at this vertex for transport `mode`.
    #[inline(always)]
    pub fn context<'w>(
        &self,
        scene: &Scene,
        wl: &'w SampledWavelengths<N>,
        mode: TransportMode,
    ) -> BsdfContext<'w, N> {
        let mut ctx = BsdfContext::new(self.uv, wl).with_mode(mode);
        if scene.vertex_colors {
            ctx = ctx.with_color(scene.geometry.vertex_color(
                self.shape,
                self.prim,
                self.p,
                self.instance,
            ));
        }
        if scene.bsdf_uses_tangents[self.shape as usize] {
            ctx = ctx.with_tangents(
                self.frame.to_local(self.dpdu),
                self.frame.to_local(self.dpdv),
            );
        }
        if let Some((dx, dy, scattered)) = self.duv {
            ctx = ctx.with_footprint(dx, dy, scattered);
        }
        if let Some(rho) = self.reflectance {
            ctx = ctx.with_reflectance(rho);
        }
        ctx
    }

    /// Looks up, once, the diffuse reflectance the surface vertex's BSDF reads from the side of
    /// its `wi` (none for other BSDFs), for [`Vertex::context`]; to be called when the vertex's
    /// uv footprint is set. Its BSDF is then only queried with that `wi` (`f`, the walk's
    /// sample) or through densities, which do not read the reflectance.
    #[inline]
    pub fn look_up_reflectance(&mut self, scene: &Scene, wl: &SampledWavelengths<N>) {
        self.reflectance = None;
        if let Some(tex) = self.bsdf(scene).diffuse_reflectance(self.wi_local) {
            let rho = tex.lookup(&self.context(scene, wl, TransportMode::Radiance));
            self.reflectance = Some(rho);
        }
    }

    /// f(wi → towards `next`) of a surface vertex for transport `mode`, with the adjoint
    /// shading-normal correction of light paths (Veach 1997, §5.3): importance is scattered by
    /// `f · |wi·ns| |wo·ng| / (|wi·ng| |wo·ns|)` (`wi` towards the previous vertex, `wo` the new
    /// direction) so that shading normals keep light and camera paths consistent (Mitsuba 0.6's
    /// `PathVertex`, pbrt's `CorrectShadingNormal`).
    pub fn f(
        &self,
        scene: &Scene,
        next: Vec3,
        wl: &SampledWavelengths<N>,
        mode: TransportMode,
    ) -> SampledSpectrum<N> {
        let wo = (next - self.p).normalize();
        if !wo.is_finite() {
            return SampledSpectrum::zero();
        }
        let ctx = self.context(scene, wl, mode);
        let f = self
            .bsdf(scene)
            .eval(self.frame.to_local(self.wi), self.frame.to_local(wo), &ctx);
        match mode {
            TransportMode::Radiance => f,
            TransportMode::Importance => f * shading_correction(self, wo),
        }
    }

    /// Density (per area at `next`, per solid angle if `next` is infinite) of sampling `next`
    /// from this vertex when the path arrived from `prev` (pbrt's `Vertex::PDF`).
    pub fn pdf(
        &self,
        scene: &Scene,
        camera: &Importance,
        prev: Option<&Vertex<N>>,
        next: &Vertex<N>,
        wl: &SampledWavelengths<N>,
    ) -> f32 {
        if self.kind == VertexKind::Light {
            return self.pdf_light(scene, next);
        }
        let wn = next.p - self.p;
        if wn.length_squared() == 0.0 {
            return 0.0;
        }
        let wn = wn.normalize();
        let pdf_dir = match self.kind {
            VertexKind::Camera => camera.pdf_we(self.p, wn).1,
            VertexKind::Surface => {
                let Some(prev) = prev else { return 0.0 };
                let wp = (prev.p - self.p).normalize();
                let ctx = self.context(scene, wl, TransportMode::Radiance);
                self.bsdf(scene)
                    .pdf(self.frame.to_local(wp), self.frame.to_local(wn), &ctx)
            }
            VertexKind::Light => unreachable!(),
        };
        convert_density(pdf_dir, self, next)
    }

    /// Density of a light vertex emitting towards `next` (pbrt's `Vertex::PDFLight`): the
    /// direction density converted to area at `next`, or for an infinite light the density of
    /// the ray's origin on the scene's disk.
    pub fn pdf_light(&self, scene: &Scene, next: &Vertex<N>) -> f32 {
        let w = next.p - self.p;
        let d2 = w.length_squared();
        if !(d2 > 0.0) {
            return 0.0;
        }
        let w = w / d2.sqrt();
        let pdf = if self.infinite {
            // The origin's density on the disk of the scene's bounding sphere, the same for
            // every infinite light (an escaped camera vertex names none).
            let e = match self.light {
                Some(l) => scene.emitters.get(l as usize),
                None => match scene.emitters.infinite().next() {
                    Some((_, e)) => e,
                    None => return 0.0,
                },
            };
            e.pdf_le(self.p, self.ng, w).0
        } else {
            let Some(l) = self.light else { return 0.0 };
            scene.emitters.get(l as usize).pdf_le(self.p, self.ng, w).1 / d2
        };
        if next.on_surface() {
            pdf * next.ng.dot(w).abs()
        } else {
            pdf
        }
    }

    /// Density of this vertex as the origin of a light path (pbrt's `PDFLightOrigin`): light
    /// selection × position density; for an infinite light the direction density of the
    /// infinite lights towards `next` (−w).
    pub fn pdf_light_origin(&self, scene: &Scene, next: &Vertex<N>) -> f32 {
        let w = (next.p - self.p).normalize();
        if !w.is_finite() {
            return 0.0;
        }
        if self.infinite {
            return infinite_light_density(scene, -w);
        }
        let Some(l) = self.light else { return 0.0 };
        let e = scene.emitters.get(l as usize);
        scene.emitters.pmf(l as usize) * e.pdf_le(self.p, self.ng, w).0
    }

    /// A surface vertex or an area-light vertex (a vertex whose normal takes a cosine).
    #[inline]
    pub fn on_surface(&self) -> bool {
        match self.kind {
            VertexKind::Surface => true,
            VertexKind::Light => !self.infinite && self.ng != Vec3::ZERO,
            VertexKind::Camera => false,
        }
    }

    /// Radiance this vertex emits towards `to` (area lights and escaped camera rays).
    pub fn le(&self, scene: &Scene, to: Vec3, wl: &SampledWavelengths<N>) -> SampledSpectrum<N> {
        if self.infinite {
            return scene.emitters.le_escaped(-self.wi, wl);
        }
        let Some(l) = self.light else {
            return SampledSpectrum::zero();
        };
        let w = (to - self.p).normalize();
        scene.emitters.get(l as usize).le_surface(self.ng, w, wl)
    }
}

/// The scattering vertex a path-traced ray left from: what `path`'s MIS needs of it.
#[derive(Clone, Copy, Debug)]
pub struct PrevVertex {
    pub p: Vec3,
    /// Solid-angle density of the sampled direction.
    pub pdf: f32,
    /// The sampled lobe was a delta.
    pub delta: bool,
}

/// Converts a solid-angle density at `from` into an area density at `to` (unchanged for an
/// infinite vertex).
#[inline]
pub fn convert_density<const N: usize>(pdf: f32, from: &Vertex<N>, to: &Vertex<N>) -> f32 {
    if to.infinite {
        return pdf;
    }
    let w = to.p - from.p;
    let d2 = w.length_squared();
    if !(d2 > 0.0) {
        return 0.0;
    }
    let mut p = pdf / d2;
    if to.on_surface() {
        p *= to.ng.dot(w / d2.sqrt()).abs();
    }
    p
}

/// The adjoint correction factor for shading normals (see [`Vertex::f`]) of a light path
/// arriving at surface vertex `v` along its `wi` (towards its previous vertex) and leaving along
/// `wo`; 0 where the directions are tangent to the geometric surface. The incident cosines are
/// the vertex's cached ones.
#[inline]
pub fn shading_correction<const N: usize>(v: &Vertex<N>, wo: Vec3) -> f32 {
    let ns = v.frame.n;
    let num = v.wi_cos_ns * wo.dot(v.ng).abs();
    let den = v.wi_cos_ng * wo.dot(ns).abs();
    if den > 0.0 {
        num / den
    } else {
        0.0
    }
}

/// Σ over the infinite lights of selection probability × their density towards `dir`.
pub fn infinite_light_density(scene: &Scene, dir: Vec3) -> f32 {
    let geom = &scene.geometry;
    scene
        .emitters
        .infinite()
        .map(|(i, e)| scene.emitters.pmf(i) * e.pdf_li(geom, Vec3::ZERO, dir, None))
        .sum()
}

/// Lights whose emission directions are a delta (directional, collimated, a point-like sun): a
/// light vertex of theirs cannot be connected to by a direction chosen elsewhere.
fn emitter_has_delta_direction(e: &Emitter) -> bool {
    e.has_delta_direction()
}

#[cfg(test)]
#[path = "vertex_tests.rs"]
mod tests;

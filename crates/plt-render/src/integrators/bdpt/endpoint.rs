//! A surface vertex as an endpoint of a connection: the BSDF value towards the other endpoint and
//! the two densities the MIS weight needs of it, from one set of directions and one BSDF
//! context.
//!
//! A connection (s, t) through a surface endpoint `v` (predecessor `prev` on its own subpath,
//! `other` the endpoint across the connection) needs
//! * f(v.wi → other) ([`Vertex::f`]),
//! * the density of `other` sampled from `v` arriving from `prev` ([`Vertex::pdf`]`(prev, other)`),
//! * the density of `prev` sampled from `v` arriving from `other` (`Vertex::pdf(other, prev)`).
//!
//! Computed apart, they normalised the direction to `other` three times, converted it to the
//! shading frame three times and built the BSDF context three times (with its vertex-colour
//! and tangent look-ups). [`SurfaceEnd`] does each once and evaluates the same expressions in
//! the same order, so every value is bit for bit the one `Vertex::f` and `Vertex::pdf` give
//! (the tests check it).

use super::super::vertex::{convert_density, shading_correction, Vertex, VertexKind};
use crate::scene::Scene;
use glam::Vec3;
use plt_materials::{Bsdf, BsdfContext, TransportMode};
use plt_spectrum::{SampledSpectrum, SampledWavelengths};

/// A surface endpoint `v` of a connection to the point `other_p`; see the module doc.
pub(super) struct SurfaceEnd<'a, const N: usize> {
    v: &'a Vertex<N>,
    prev: Option<&'a Vertex<N>>,
    bsdf: &'a Bsdf,
    /// The context for `mode` (f); the densities use it in radiance mode, as `Vertex::pdf`.
    ctx: BsdfContext<'a, N>,
    mode: TransportMode,
    /// `other_p − v.p`, and normalised (world) and in the shading frame.
    to_other: Vec3,
    wo: Vec3,
    wo_local: Vec3,
}

impl<'a, const N: usize> SurfaceEnd<'a, N> {
    /// The surface vertex `v` (reached from `prev`) connected to `other_p` for transport `mode`.
    #[inline]
    pub fn new(
        scene: &'a Scene,
        wl: &'a SampledWavelengths<N>,
        v: &'a Vertex<N>,
        prev: Option<&'a Vertex<N>>,
        other_p: Vec3,
        mode: TransportMode,
    ) -> Self {
        debug_assert_eq!(v.kind, VertexKind::Surface);
        let to_other = other_p - v.p;
        let wo = to_other.normalize();
        SurfaceEnd {
            v,
            prev,
            bsdf: v.bsdf(scene),
            ctx: v.context(scene, wl, mode),
            mode,
            to_other,
            wo,
            wo_local: v.frame.to_local(wo),
        }
    }

    /// [`Vertex::f`] towards `other_p`.
    #[inline]
    pub fn f(&self) -> SampledSpectrum<N> {
        if !self.wo.is_finite() {
            return SampledSpectrum::zero();
        }
        let v = self.v;
        let f = self.bsdf.eval(v.wi_local, self.wo_local, &self.ctx);
        match self.mode {
            TransportMode::Radiance => f,
            TransportMode::Importance => f * shading_correction(v, self.wo),
        }
    }

    /// The area densities `(Vertex::pdf(prev, other), Vertex::pdf(other, prev))`, `other` the
    /// vertex at `other_p`; the second is 0 without a predecessor (the MIS weight does not ask
    /// for it then).
    #[inline]
    pub fn pdfs(&self, other: &Vertex<N>) -> (f32, f32) {
        let Some(prev) = self.prev else {
            // Vertex::pdf of a surface vertex without a predecessor is 0 either way
            return (0.0, 0.0);
        };
        let v = self.v;
        let ctx = self.ctx.with_mode(TransportMode::Radiance);
        let to_prev = prev.p - v.p;
        let wp = to_prev.normalize();
        let wp_local = v.frame.to_local(wp);
        let towards_other = if self.to_other.length_squared() == 0.0 {
            0.0
        } else {
            convert_density(self.bsdf.pdf(wp_local, self.wo_local, &ctx), v, other)
        };
        let towards_prev = if to_prev.length_squared() == 0.0 {
            0.0
        } else {
            convert_density(self.bsdf.pdf(self.wo_local, wp_local, &ctx), v, prev)
        };
        (towards_other, towards_prev)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use plt_geometry::Ray;
    use std::path::Path;

    /// A unit sphere at the origin with `bsdf`, a camera and a light.
    fn scene_with(bsdf: &str) -> Scene {
        let xml = format!(
            r#"<scene version="0.6.0">
            <sensor type="perspective">
                <transform name="toWorld"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
                <film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/></film>
            </sensor>
            <shape type="sphere"><float name="radius" value="1"/>{bsdf}</shape>
            <shape type="rectangle">
                <transform name="toWorld"><rotate x="1" angle="90"/><translate y="3"/></transform>
                <emitter type="area"><spectrum name="radiance" value="1"/></emitter>
            </shape>
            </scene>"#
        );
        let tree = plt_xml::load_str(&xml, Path::new("test.xml"), &Default::default()).unwrap();
        Scene::build(&tree).unwrap()
    }

    fn bits<const N: usize>(s: SampledSpectrum<N>) -> [u32; N] {
        s.0.map(f32::to_bits)
    }

    /// f and both densities equal `Vertex::f` and `Vertex::pdf` bit for bit, in both transport
    /// modes, for reflection and transmission, textured, anisotropic (tangents) and layered BSDFs.
    #[test]
    fn surface_end_equals_vertex_f_and_pdf_bit_for_bit() {
        let bsdfs = [
            r#"<bsdf type="twosided"><bsdf type="diffuse"><texture type="checkerboard" name="reflectance"><rgb name="color0" value="0.1, 0.2, 0.3"/><rgb name="color1" value="0.6"/></texture></bsdf></bsdf>"#,
            r#"<bsdf type="roughplastic"><float name="alpha" value="0.3"/></bsdf>"#,
            r#"<bsdf type="roughdielectric"><float name="alpha" value="0.2"/></bsdf>"#,
            r#"<bsdf type="roughconductor"><float name="alphaU" value="0.05"/><float name="alphaV" value="0.4"/></bsdf>"#,
        ];
        let wl = SampledWavelengths::<4>::sample_visible(0.42);
        let one = SampledSpectrum::splat(1.0);
        let mut compared = 0;
        for b in bsdfs {
            let s = scene_with(b);
            let d = Vec3::new(-0.1, -0.05, -1.0).normalize();
            let hit = s
                .geometry
                .intersect(&Ray::new(Vec3::new(0.3, 0.2, 3.0), d))
                .unwrap();
            let v = Vertex::surface(&s, &hit, -d, one, 0.0);
            let prev = Vertex::light(0, Vec3::new(0.3, 0.2, 3.0), Vec3::Z, one, 1.0);
            let others = [
                Vertex::light(0, Vec3::new(2.0, 1.5, 2.0), -Vec3::X, one, 1.0),
                Vertex::light(0, Vec3::new(-0.5, 0.1, 2.5), Vec3::ZERO, one, 1.0),
                // behind the surface: transmission
                Vertex::light(0, Vec3::new(0.1, -0.2, -3.0), Vec3::Z, one, 1.0),
            ];
            for other in &others {
                for mode in [TransportMode::Radiance, TransportMode::Importance] {
                    let end = SurfaceEnd::new(&s, &wl, &v, Some(&prev), other.p, mode);
                    assert_eq!(bits(end.f()), bits(v.f(&s, other.p, &wl, mode)), "{b}");
                    let (to_other, to_prev) = end.pdfs(other);
                    let cam = &s.importance;
                    let want_other = v.pdf(&s, cam, Some(&prev), other, &wl);
                    let want_prev = v.pdf(&s, cam, Some(other), &prev, &wl);
                    assert_eq!(to_other.to_bits(), want_other.to_bits(), "{b}");
                    assert_eq!(to_prev.to_bits(), want_prev.to_bits(), "{b}");
                    compared += (want_other > 0.0) as usize + (want_prev > 0.0) as usize;
                }
            }
        }
        // the densities compared are not all trivially zero
        assert!(compared >= 16, "{compared}");
    }
}

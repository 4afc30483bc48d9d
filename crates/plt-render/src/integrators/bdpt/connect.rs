//! Connecting a light subpath prefix of s vertices with a camera subpath prefix of t vertices:
//! the unweighted contribution of strategy (s, t) and, for t = 1, the film position it lands on
//! (pbrt-v4's `ConnectBDPT`, Mitsuba 0.6's strategies).
//!
//! * s = 0: the camera subpath itself ends on an emitter (area light, or the environment).
//! * t = 1: a light subpath vertex is connected to a lens point (light tracing; `lightImage`).
//!   With `sampleDirect` the lens point is sampled anew for the vertex, otherwise the camera
//!   subpath's own is used.
//! * s = 1: a camera subpath vertex is connected to a light point — sampled directly by the
//!   emitter's `sample_li` (`sampleDirect`), otherwise the light subpath's own origin (for area
//!   lights; delta and infinite lights are always sampled directly, which is the same estimator).
//! * otherwise the two endpoints are joined by a shadow ray.
//!
//! (s, t) = (1, 1) — an emitter traced straight into the lens — is not used: (0, 2) covers
//! directly visible emitters with weight 1 (as pbrt).

use super::super::vertex::{Vertex, VertexKind};
use super::super::{BdptSettings, Counters};
use super::endpoint::SurfaceEnd;
use super::mis::{mis_weight, Endpoints};
use super::subpath::Walk;
use crate::emitters::Emitter;
use crate::sampler::PixelSampler;
use glam::{Vec2, Vec3};
use plt_geometry::{offset_is_below, offset_ray_origin, shadow_ray, spawn_ray_to, Ray};
use plt_materials::TransportMode;
use plt_spectrum::SampledSpectrum;

/// The outcome of a strategy: its unweighted contribution, MIS weight and (t = 1) film position.
pub(super) struct Contribution<const N: usize> {
    pub l: SampledSpectrum<N>,
    pub weight: f32,
    pub raster: Option<Vec2>,
}

/// Whether the segment between vertex `a` and point `b` is unoccluded (`b` at infinity along
/// the direction `b − a.p` when `to_infinity`).
fn visible<const N: usize>(
    w: &Walk<N>,
    a: &Vertex<N>,
    b: Vec3,
    to_infinity: bool,
    counters: &mut Counters,
) -> bool {
    counters.rays += 1;
    !w.scene
        .geometry
        .occluded(&shadow_ray_from(a, b, to_infinity))
}

/// The ray [`visible`] traces: from `a` (offset off its surface, to the side of `b`) to `b`, or
/// towards `b` and beyond when `to_infinity`. A surface vertex's offset origin is the one its
/// walk left by ([`Vertex::exit`]) when `b` lies on that side: the same point.
#[inline]
fn shadow_ray_from<const N: usize>(a: &Vertex<N>, b: Vec3, to_infinity: bool) -> Ray {
    let d = b - a.p;
    let origin = || match a.exit {
        Some((below, o)) if below == offset_is_below(a.ng, d) => o,
        _ => offset_ray_origin(a.p, a.p_error, a.ng, d),
    };
    match (a.kind, to_infinity) {
        (VertexKind::Surface, true) => Ray::new(origin(), d),
        (VertexKind::Surface, false) => shadow_ray(origin(), b),
        (_, true) => Ray::new(a.p, d),
        (_, false) => spawn_ray_to(a.p, Vec3::ZERO, Vec3::ZERO, b),
    }
}

/// |cos| of the direction `d` at vertex `v` (shading normal on surfaces, the geometric one on
/// area lights; 1 elsewhere).
#[inline]
fn cos_at<const N: usize>(v: &Vertex<N>, d: Vec3) -> f32 {
    match v.kind {
        VertexKind::Surface => v.frame.n.dot(d).abs(),
        _ if v.on_surface() => v.ng.dot(d).abs(),
        _ => 1.0,
    }
}

/// The geometry term between two finite vertices (cosines by [`cos_at`], 1/d²).
#[inline]
fn g<const N: usize>(a: &Vertex<N>, b: &Vertex<N>) -> f32 {
    let d = b.p - a.p;
    let d2 = d.length_squared();
    if !(d2 > 0.0) {
        return 0.0;
    }
    let dn = d / d2.sqrt();
    cos_at(a, dn) * cos_at(b, dn) / d2
}

/// The radiance of emitter `li` at the sample's wavelengths when the light subpath starts on it
/// at a finite point: the origin's `beta` is the emission sample's `le`, which for an area light
/// is its radiance spectrum at the wavelengths, the value its `sample_li` would evaluate again
/// for every s = 1 connection.
#[inline]
fn origin_radiance<const N: usize>(light: &[Vertex<N>], li: usize) -> Option<SampledSpectrum<N>> {
    let l0 = light.first()?;
    (l0.kind == VertexKind::Light && l0.light == Some(li as u32) && !l0.infinite).then_some(l0.beta)
}

/// Strategy (s, t) of the sampled subpaths; `None` when it contributes nothing. Inlined into
/// the strategy loop, its one caller: it runs ~20 times a sample, half of them returning at once.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(super) fn connect<const N: usize>(
    w: &Walk<N>,
    settings: &BdptSettings,
    light: &[Vertex<N>],
    camera: &[Vertex<N>],
    s: usize,
    t: usize,
    sampler: &mut PixelSampler,
    sampled: &mut Option<Vertex<N>>,
    counters: &mut Counters,
) -> Option<Contribution<N>> {
    let (scene, wl) = (w.scene, w.wl);
    // The surface endpoints' densities for the MIS weight, from their connection terms.
    let (mut qs_pdfs, mut pt_pdfs) = (None, None);
    let pt_minus = (t > 1).then(|| &camera[t - 2]);
    // An escaped camera ray ends in the environment: only s = 0 can use that vertex.
    if t > 1 && s != 0 && camera[t - 1].kind == VertexKind::Light {
        return None;
    }
    // The endpoint the strategy samples anew (s = 1: the light vertex; t = 1: the lens vertex),
    // made in the caller's slot rather than moved out with the contribution.
    *sampled = None;
    let (l, raster) = if s == 0 {
        let pt = &camera[t - 1];
        if pt.light.is_none() && !pt.infinite {
            return None;
        }
        (pt.beta * pt.le(scene, camera[t - 2].p, wl), None)
    } else if t == 1 {
        let qs = &light[s - 1];
        let u = sampler.next_2d();
        if !settings.light_image || qs.kind != VertexKind::Surface || !qs.connectible(scene) {
            return None;
        }
        let cs = if settings.sample_direct {
            w.camera.sample_wi(qs.p, u)?
        } else {
            w.camera.connect(qs.p, camera[0].p)?
        };
        let cam = sampled.insert(Vertex::camera(
            cs.lens,
            w.camera.forward(),
            SampledSpectrum::splat(cs.we / cs.pdf),
        ));
        let qs_minus = (s > 1).then(|| &light[s - 2]);
        let end = SurfaceEnd::new(scene, wl, qs, qs_minus, cs.lens, TransportMode::Importance);
        let l = qs.beta * end.f() * cam.beta * cos_at(qs, cs.wi);
        if l.is_black() || !visible(w, qs, cs.lens, false, counters) {
            return None;
        }
        qs_pdfs = Some(end.pdfs(cam));
        (l, Some(cs.raster))
    } else if s == 1 {
        let pt = &camera[t - 1];
        let (u_light, u_pos) = (sampler.next_1d(), sampler.next_2d());
        if !pt.connectible(scene) {
            return None;
        }
        let own = light.first().filter(|l0| {
            !settings.sample_direct
                && l0
                    .light
                    .is_some_and(|i| scene.emitters.get(i as usize).shape().is_some())
        });
        if let Some(qs) = own {
            // the light subpath's own origin on an area light
            let le = qs.le(scene, pt.p, wl) * (1.0 / qs.pdf_fwd);
            let end = SurfaceEnd::new(scene, wl, pt, pt_minus, qs.p, TransportMode::Radiance);
            let l = pt.beta * end.f() * le * g(qs, pt);
            if l.is_black() || !visible(w, pt, qs.p, false, counters) {
                return None;
            }
            let ends = Endpoints {
                qs: Some(qs),
                pt,
                qs_pdfs: None,
                pt_pdfs: Some(end.pdfs(qs)),
            };
            let weight = mis_weight(w, settings, light, camera, s, t, ends);
            return Some(Contribution {
                l,
                weight,
                raster: None,
            });
        }
        let emitters = &scene.emitters;
        let (li, pmf) = emitters.sample(u_light)?;
        let e = emitters.get(li);
        let ls = match (e, origin_radiance(light, li)) {
            (Emitter::Area(a), Some(le)) => a.sample_li_with(&scene.geometry, pt.p, u_pos, || le),
            _ => e.sample_li(&scene.geometry, pt.p, u_pos, wl),
        }?;
        if !(ls.pdf > 0.0) || ls.li.is_black() {
            return None;
        }
        let infinite = !ls.dist.is_finite();
        let lp = if infinite {
            pt.p + ls.wi
        } else {
            pt.p + ls.wi * ls.dist
        };
        let lv = sampled.insert(Vertex::light(
            li as u32,
            lp,
            ls.n,
            ls.li * (1.0 / (ls.pdf * pmf)),
            0.0,
        ));
        if infinite {
            lv.infinite = true;
            lv.ng = -ls.wi;
        }
        lv.delta_light = e.is_delta() || ls.delta;
        lv.pdf_fwd = lv.pdf_light_origin(scene, pt);
        let end = SurfaceEnd::new(scene, wl, pt, pt_minus, lp, TransportMode::Radiance);
        let l = pt.beta * end.f() * lv.beta * cos_at(pt, ls.wi);
        if l.is_black() || !visible(w, pt, lp, infinite, counters) {
            return None;
        }
        pt_pdfs = Some(end.pdfs(lv));
        (l, None)
    } else {
        let (qs, pt) = (&light[s - 1], &camera[t - 1]);
        if qs.kind != VertexKind::Surface || !qs.connectible(scene) || !pt.connectible(scene) {
            return None;
        }
        let qs_minus = (s > 1).then(|| &light[s - 2]);
        let qe = SurfaceEnd::new(scene, wl, qs, qs_minus, pt.p, TransportMode::Importance);
        // Light-side half first: when it vanishes (the camera vertex behind the light vertex's
        // surface, both on one wall) the camera side's BSDF is never set up.
        let half = qs.beta * qe.f();
        if half.is_black() {
            return None;
        }
        let pe = SurfaceEnd::new(scene, wl, pt, pt_minus, qs.p, TransportMode::Radiance);
        let l = half * pe.f() * pt.beta;
        if l.is_black() {
            return None;
        }
        let l = l * g(qs, pt);
        if l.is_black() || !visible(w, qs, pt.p, false, counters) {
            return None;
        }
        (qs_pdfs, pt_pdfs) = (Some(qe.pdfs(pt)), Some(pe.pdfs(qs)));
        (l, None)
    };
    let (qs, pt) = match (s, t, sampled.as_ref()) {
        (1, _, Some(lv)) => (Some(lv), &camera[t - 1]),
        (_, 1, Some(cam)) => (Some(&light[s - 1]), cam),
        _ => ((s > 0).then(|| &light[s - 1]), &camera[t - 1]),
    };
    let ends = Endpoints {
        qs,
        pt,
        qs_pdfs,
        pt_pdfs,
    };
    let weight = mis_weight(w, settings, light, camera, s, t, ends);
    Some(Contribution { l, weight, raster })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Scene;
    use plt_spectrum::SampledWavelengths;
    use std::path::Path;

    /// Two area lights of different spectra, a rectangle and a sphere (cone sampling), over a
    /// floor.
    fn two_lights() -> Scene {
        let xml = r#"<scene version="0.6.0">
            <sensor type="perspective">
                <transform name="toWorld"><lookat origin="0, 1, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
                <film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/></film>
            </sensor>
            <shape type="rectangle">
                <transform name="toWorld"><rotate x="1" angle="-90"/><scale value="5"/></transform>
                <bsdf type="diffuse"/>
            </shape>
            <shape type="rectangle">
                <transform name="toWorld"><rotate x="1" angle="90"/><translate x="-1" y="3"/></transform>
                <emitter type="area"><rgb name="radiance" value="4, 2, 1"/></emitter>
            </shape>
            <shape type="sphere"><point name="center" x="1.5" y="2" z="0"/><float name="radius" value="0.3"/>
                <emitter type="area"><spectrum name="radiance" value="400:1, 700:7"/></emitter>
            </shape>
            </scene>"#;
        let tree = plt_xml::load_str(xml, Path::new("test.xml"), &Default::default()).unwrap();
        Scene::build(&tree).unwrap()
    }

    /// The radiance a light subpath's origin carries is, bit for bit, what `sample_li` of the
    /// same light evaluates, and it is offered only for the light the subpath started on.
    #[test]
    fn origin_radiance_is_the_lights_sample_li_radiance() {
        let scene = two_lights();
        let wl = SampledWavelengths::<4>::sample_visible(0.61);
        let walk = Walk {
            scene: &scene,
            camera: &scene.importance,
            wl: &wl,
            rr_depth: 5,
        };
        let bits = |s: SampledSpectrum<4>| s.0.map(f32::to_bits);
        let (mut light, mut counters) = (Vec::new(), Counters::default());
        let mut seen = [false; 2];
        for i in 0..64 {
            let mut sampler = PixelSampler::new(1, 2, i, 64, 5);
            walk.light_subpath(3, &mut sampler, &mut light, &mut counters);
            let Some(from) = light.first().and_then(|l0| l0.light) else {
                continue;
            };
            assert_eq!(scene.emitters.len(), seen.len());
            for (li, seen_li) in seen.iter_mut().enumerate() {
                let e = scene.emitters.get(li);
                let got = origin_radiance(&light, li);
                assert_eq!(got.is_some(), li == from as usize, "sample {i}, light {li}");
                let Some(le) = got else { continue };
                *seen_li = true;
                let p = Vec3::new(0.2, 0.0, 0.3);
                let ls = e
                    .sample_li(&scene.geometry, p, Vec2::new(0.3, 0.6), &wl)
                    .unwrap();
                assert_eq!(bits(le), bits(ls.li), "sample {i}, light {li}");
                let Emitter::Area(a) = e else {
                    panic!("an area light")
                };
                let with = a
                    .sample_li_with(&scene.geometry, p, Vec2::new(0.3, 0.6), || le)
                    .unwrap();
                assert_eq!((with.wi, with.dist, with.pdf), (ls.wi, ls.dist, ls.pdf));
            }
        }
        // both lights (the rectangle and the cone-sampled sphere) started subpaths
        assert_eq!(seen, [true, true]);
    }

    /// Shadow rays from a surface vertex that its walk left upwards are bit for bit those made
    /// without the walk's origin, towards points and directions above and below the surface.
    #[test]
    fn shadow_rays_from_the_exit_origin_are_the_offset_ones() {
        let scene = two_lights();
        let d = Vec3::new(0.1, -1.0, 0.05).normalize();
        let hit = scene
            .geometry
            .intersect(&Ray::new(Vec3::new(3.7, 2.0, -2.9), d))
            .unwrap();
        assert!(hit.p_error.max_element() > 0.0);
        let one = SampledSpectrum::<4>::splat(1.0);
        let plain = Vertex::surface(&scene, &hit, -d, one, 0.0);
        let wo = Vec3::new(-0.3, 0.8, 0.1).normalize();
        let mut left = plain;
        left.exit = Some((offset_is_below(hit.ng, wo), hit.spawn_ray(wo).o));
        let bits = |r: Ray| (r.o.to_array().map(f32::to_bits), r.d.to_array(), r.t_max);
        let mut sides = [0; 2];
        for b in [
            Vec3::new(1.0, 3.0, 0.5),
            Vec3::new(-2.0, 0.5, 4.0),
            Vec3::new(3.0, -1.0, -2.0),
            Vec3::new(0.0, -0.2, 0.0),
        ] {
            for to_infinity in [false, true] {
                let want = shadow_ray_from(&plain, b, to_infinity);
                assert_eq!(
                    bits(shadow_ray_from(&left, b, to_infinity)),
                    bits(want),
                    "{b}"
                );
                sides[(b - hit.p).dot(hit.ng).is_sign_negative() as usize] += 1;
            }
        }
        assert_eq!(sides, [4, 4]);
    }
}

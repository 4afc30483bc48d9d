//! `path`: unidirectional path tracing with next-event estimation (NEE) and multiple importance
//! sampling (power heuristic), generic over the number `N` of hero wavelengths (classical radiance:
//! the path weight is a throughput per wavelength). Follows Mitsuba 0.6's `path` integrator:
//!
//! * a path of `k` segments (camera ray = segment 1) contributes only if `k ≤ maxDepth`; `maxDepth`
//!   = 1 shows the directly visible emitters, 2 adds direct illumination, −1 is unlimited;
//! * emitters hit by the camera ray (or through pass-through surfaces: `null`, `mask`) contribute
//!   fully unless `hideEmitters`; emitters hit by a
//!   BSDF-sampled ray are weighted against NEE by the power heuristic; NEE toward delta lights
//!   (point, spot, directional) has weight 1;
//! * Russian roulette from the `rrDepth`-th vertex on, survival q = min(max throughput · η², 0.95);
//! * `strictNormals` ends a path (or rejects a light sample) when a direction lies on different
//!   sides of the geometric and the shading normal.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `maxDepth` | integer | −1 | longest path (segments); −1 = unlimited |
//! | `rrDepth` | integer | 5 | path depth at which Russian roulette starts |
//! | `strictNormals` | boolean | false | be strict about shading-normal inconsistencies |
//! | `hideEmitters` | boolean | false | directly visible emitters render black |
//!
//! ```xml
//! <integrator type="path">
//!     <integer name="maxDepth" value="65"/>
//!     <boolean name="strictNormals" value="true"/>
//! </integrator>
//! ```

use super::mis::power_heuristic;
use super::vertex::PrevVertex;
use super::{CameraSample, Counters, Integrator, PathSettings, SampleSink};
use crate::emitters::{AreaLight, Emitter, Emitters};
use crate::sampler::PixelSampler;
use crate::scene::Scene;
use plt_geometry::{Ray, RayDifferential, Scatter};
use plt_materials::{BsdfContext, BsdfFlags, BsdfSample, Frame};
use plt_spectrum::{SampledSpectrum, SampledWavelengths};

/// The `path` integrator: classical spectral radiance, so the path weight is a throughput per hero
/// wavelength (the forward light states of `bdpt_plt` live in `plt_materials::wave`).
pub struct PathIntegrator {
    pub settings: PathSettings,
}

impl PathIntegrator {
    pub fn new(settings: PathSettings) -> Self {
        PathIntegrator { settings }
    }
}

impl<const N: usize> Integrator<N> for PathIntegrator {
    type Scratch = ();

    fn scratch(&self) {}

    #[inline]
    fn sample(
        &self,
        scene: &Scene,
        cs: &CameraSample<N>,
        sampler: &mut PixelSampler,
        _scratch: &mut (),
        sink: &mut SampleSink<N>,
        counters: &mut Counters,
    ) {
        let diff = scene
            .texture_footprints
            .then(|| scene.camera.differential(cs.film, cs.lens, cs.diff_scale));
        let (l, hit) = li::<N>(
            scene,
            &self.settings,
            cs.ray,
            diff,
            &cs.wl,
            sampler,
            counters,
        );
        sink.add(0, &l);
        if hit {
            sink.set_hit();
        }
    }
}

/// The radiance arriving at the camera along `ray` (sampled at the wavelengths `wl`), estimated
/// by one path, and whether `ray` hit geometry (the sample's alpha); `diff`, the camera ray's
/// differentials, gives textures their footprint (see [`plt_geometry::differential`]). Sample
/// dimensions are drawn from `s` in a fixed order per vertex.
pub fn li<const N: usize>(
    scene: &Scene,
    settings: &PathSettings,
    mut ray: Ray,
    mut diff: Option<RayDifferential>,
    wl: &SampledWavelengths<N>,
    s: &mut PixelSampler,
    counters: &mut Counters,
) -> (SampledSpectrum<N>, bool) {
    let geom = &scene.geometry;
    let emitters: &Emitters = &scene.emitters;
    let mut l = SampledSpectrum::<N>::zero();
    let mut beta = SampledSpectrum::<N>::splat(1.0);
    let mut depth: i32 = 1;
    let mut eta_scale = 1.0f32;
    let mut scattered = false;
    // The previous scattering vertex (position, BSDF pdf of the sampled direction, delta lobe).
    let mut prev: Option<PrevVertex> = None;
    let mut first_hit = false;
    let mut radiance = LastRadiance(None);
    loop {
        counters.rays += 1;
        // Mitsuba 0.6: `hideEmitters` hides emitters until the path has scattered off something
        // other than a pass-through (null, the transparent part of a mask).
        let visible = scattered || !settings.hide_emitters;
        let Some(hit) = geom.intersect(&ray) else {
            if visible {
                for (light, e) in emitters.infinite() {
                    let le = e.le_escaped(ray.d.normalize(), wl);
                    if le.is_black() {
                        continue;
                    }
                    let w = match prev {
                        Some(v) if !v.delta => {
                            let pdf_light =
                                emitters.pmf(light) * e.pdf_li(geom, v.p, ray.d.normalize(), None);
                            power_heuristic(v.pdf, pdf_light)
                        }
                        _ => 1.0,
                    };
                    l += beta * le * w;
                }
            }
            break;
        };
        first_hit |= depth == 1;
        let wi = -ray.d.normalize();
        if visible {
            if let Some(light) = emitters.area_light(hit.shape) {
                let e = emitters.get(light);
                let le = match e {
                    Emitter::Area(a) => a.le_surface_with(hit.ng, wi, || radiance.of(light, a, wl)),
                    _ => e.le(&hit, wi, wl),
                };
                if !le.is_black() {
                    let w = match prev {
                        Some(v) if !v.delta => {
                            let pdf_light =
                                emitters.pmf(light) * e.pdf_li(geom, v.p, -wi, Some(&hit));
                            power_heuristic(v.pdf, pdf_light)
                        }
                        _ => 1.0,
                    };
                    l += beta * le * w;
                }
            }
        }
        if settings.max_depth > 0 && depth >= settings.max_depth {
            break;
        }
        let bsdf = &scene.bsdfs[hit.shape as usize];
        let frame = Frame::from_normal_tangent(hit.ns, hit.dpdu);
        let wi_local = frame.to_local(wi);
        if settings.strict_normals && wi.dot(hit.ng) * wi_local.z <= 0.0 {
            break;
        }
        let mut ctx = BsdfContext::new(hit.uv, wl);
        if scene.bsdf_uses_tangents[hit.shape as usize] {
            ctx = ctx.with_tangents(frame.to_local(hit.dpdu), frame.to_local(hit.dpdv));
        }
        if scene.vertex_colors {
            ctx = ctx.with_color(geom.vertex_color(hit.shape, hit.prim, hit.p, hit.instance));
        }
        let footprint = diff.as_ref().map(|d| d.footprint(&hit));
        if let Some(fp) = &footprint {
            ctx = ctx.with_footprint(fp.duv_dx, fp.duv_dy, fp.scattered);
        }
        // A diffuse surface's reflectance texture, looked up once for the light sample's eval and
        // the BSDF sample (both from `wi`'s side) instead of by each.
        if let Some(tex) = bsdf.diffuse_reflectance(wi_local) {
            ctx = ctx.with_reflectance(tex.lookup(&ctx));
        }

        // Next-event estimation.
        let u_light = s.next_1d();
        let u_light2 = s.next_2d();
        if !bsdf.is_delta() {
            if let Some((light, pmf)) = emitters.sample(u_light) {
                let e = emitters.get(light);
                let ls = match e {
                    Emitter::Area(a) => {
                        a.sample_li_with(geom, hit.p, u_light2, || radiance.of(light, a, wl))
                    }
                    _ => e.sample_li(geom, hit.p, u_light2, wl),
                };
                if let Some(ls) = ls {
                    let wo_local = frame.to_local(ls.wi);
                    let consistent =
                        !settings.strict_normals || ls.wi.dot(hit.ng) * wo_local.z > 0.0;
                    if ls.pdf > 0.0 && consistent && !ls.li.is_black() {
                        let f = bsdf.eval(wi_local, wo_local, &ctx);
                        if !f.is_black() {
                            let shadow = if ls.dist.is_finite() {
                                hit.spawn_ray_to(hit.p + ls.wi * ls.dist)
                            } else {
                                hit.spawn_ray(ls.wi)
                            };
                            counters.rays += 1;
                            if !geom.occluded(&shadow) {
                                let pdf_light = pmf * ls.pdf;
                                let w = if ls.delta {
                                    1.0
                                } else {
                                    power_heuristic(pdf_light, bsdf.pdf(wi_local, wo_local, &ctx))
                                };
                                let weight = f * (wo_local.z.abs() * w / pdf_light);
                                l += beta * weight * ls.li;
                            }
                        }
                    }
                }
            }
        }

        // BSDF sampling.
        let u_lobe = s.next_1d();
        let u_dir = s.next_2d();
        let u_rr = s.next_1d();
        let Some(bs) = bsdf.sample(wi_local, u_lobe, u_dir, &ctx) else {
            break;
        };
        if !(bs.pdf > 0.0) || bs.f.is_black() {
            break;
        }
        let wo = frame.to_world(bs.wo);
        if settings.strict_normals && wo.dot(hit.ng) * bs.wo.z <= 0.0 {
            break;
        }
        beta *= bs.f * (bs.wo.z.abs() / bs.pdf);
        scattered |= !bs.flags.contains(BsdfFlags::NULL);
        eta_scale *= bs.eta * bs.eta;
        prev = Some(PrevVertex {
            p: hit.p,
            pdf: bs.pdf,
            delta: bs.delta,
        });
        ray = hit.spawn_ray(wo);
        if let (Some(d), Some(fp)) = (&diff, &footprint) {
            diff = Some(fp.spawn(&hit, d, wi, wo, scatter_kind(&bs)));
        }

        // Russian roulette (Mitsuba 0.6: from the rrDepth-th vertex on).
        if depth >= settings.rr_depth {
            let q = (beta.max_component() * eta_scale).min(0.95);
            if !(u_rr < q) {
                break;
            }
            beta *= 1.0 / q;
        }
        depth += 1;
    }
    (l, first_hit)
}

/// The radiance of the area light last evaluated in a sample, at the sample's wavelengths. An
/// area light's radiance is one spectrum ([`AreaLight::radiance`]), which next-event estimation
/// at every bounce and every hit on the light evaluated anew (an RGB illuminant: a sigmoid and a
/// D65 look-up per wavelength, ~280 instructions); kept here, it is evaluated once per sample
/// and light, by the same call, so to the same bits.
struct LastRadiance<const N: usize>(Option<(usize, SampledSpectrum<N>)>);

impl<const N: usize> LastRadiance<N> {
    #[inline]
    fn of(
        &mut self,
        light: usize,
        a: &AreaLight,
        wl: &SampledWavelengths<N>,
    ) -> SampledSpectrum<N> {
        match self.0 {
            Some((l, v)) if l == light => v,
            _ => {
                let v = a.radiance.sample(wl);
                self.0 = Some((light, v));
                v
            }
        }
    }
}

/// How a sampled direction carries ray differentials: through a pass-through unchanged, through a
/// specular lobe mirrored or refracted, after a diffuse or glossy lobe as a wide cone.
#[inline]
pub(crate) fn scatter_kind<const N: usize>(bs: &BsdfSample<N>) -> Scatter {
    if bs.flags.contains(BsdfFlags::NULL) {
        Scatter::Pass
    } else if !bs.delta {
        Scatter::Wide
    } else if bs.flags.contains(BsdfFlags::TRANSMISSION) {
        Scatter::Refract { eta: bs.eta }
    } else {
        Scatter::Reflect
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;
    use std::path::Path;

    /// The cached radiance of each of two area lights of different spectra (an RGB illuminant and
    /// a tabulated one), asked for in turn, is bit for bit what the light evaluates, and
    /// `le_surface_with` is `le_surface` on both sides of the light.
    #[test]
    fn cached_area_radiance_is_the_lights_own() {
        let xml = r#"<scene version="0.6.0">
            <sensor type="perspective">
                <film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/></film>
            </sensor>
            <shape type="rectangle">
                <emitter type="area"><rgb name="radiance" value="4, 2, 1"/></emitter>
            </shape>
            <shape type="sphere"><point name="center" x="3" y="0" z="0"/>
                <emitter type="area"><spectrum name="radiance" value="400:1, 700:7"/></emitter>
            </shape>
            </scene>"#;
        let tree = plt_xml::load_str(xml, Path::new("test.xml"), &Default::default()).unwrap();
        let scene = Scene::build(&tree).unwrap();
        let bits = |s: SampledSpectrum<4>| s.0.map(f32::to_bits);
        let mut cache = LastRadiance(None);
        let mut compared = 0;
        for (k, u) in [0.1f32, 0.7, 0.3, 0.9].into_iter().enumerate() {
            let wl = SampledWavelengths::<4>::sample_visible(u);
            cache.0 = None;
            for light in [0, 1, 1, 0, 1] {
                let Emitter::Area(a) = scene.emitters.get(light) else {
                    panic!("area lights")
                };
                let want = a.radiance.sample(&wl);
                assert_eq!(bits(cache.of(light, a, &wl)), bits(want), "{k}, {light}");
                for ng in [Vec3::Z, -Vec3::Z] {
                    let wo = Vec3::new(0.3, 0.1, 0.9).normalize();
                    let with = a.le_surface_with(ng, wo, || want);
                    assert_eq!(bits(with), bits(a.le_surface(ng, wo, &wl)));
                }
                compared += 1;
            }
        }
        assert_eq!(compared, 20);
    }
}

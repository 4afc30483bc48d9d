//! Sampling the two subpaths: from the camera (radiance transport) and from a light (importance
//! transport), each by a random walk with the BSDFs' sampling, recording at every vertex its
//! forward density and, at its predecessor, the reverse density (Veach 1997, §10.2; pbrt-v4's
//! `GenerateCameraSubpath`, `GenerateLightSubpath`, `RandomWalk`).
//!
//! Russian roulette (Mitsuba 0.6's bdpt): from the `rrDepth`-th scattering vertex of a subpath on,
//! the walk continues with probability q = min(max of the product of the BSDF weights since the
//! endpoint, 0.95), dividing the throughput by q. MIS weights ignore the roulette (any consistent
//! choice of densities keeps the weights summing to one).

use super::super::path::scatter_kind;
use super::super::vertex::{convert_density, shading_correction, Vertex};
use super::super::Counters;
use crate::sampler::PixelSampler;
use crate::scene::Scene;
use crate::sensors::Importance;
use glam::Vec3;
use plt_geometry::{Ray, RayDifferential};
use plt_materials::TransportMode;
use plt_spectrum::{SampledSpectrum, SampledWavelengths};

/// What the walks need besides the scene.
pub(super) struct Walk<'a, const N: usize> {
    pub scene: &'a Scene,
    pub camera: &'a Importance,
    pub wl: &'a SampledWavelengths<N>,
    pub rr_depth: i32,
}

impl<const N: usize> Walk<'_, N> {
    /// The camera subpath of the camera ray `ray` leaving lens point `lens`, at most
    /// `max_vertices` long (the camera included). With `diff`, the camera ray's differentials,
    /// its surface vertices get the texture footprints `path` gives the same hits.
    #[allow(clippy::too_many_arguments)]
    pub fn camera_subpath(
        &self,
        ray: Ray,
        diff: Option<RayDifferential>,
        lens: Vec3,
        max_vertices: usize,
        sampler: &mut PixelSampler,
        path: &mut Vec<Vertex<N>>,
        counters: &mut Counters,
    ) {
        path.clear();
        let beta = SampledSpectrum::splat(1.0);
        let mut cam = Vertex::camera(lens, self.camera.forward(), beta);
        let (_, pdf_dir) = self.camera.pdf_we(lens, ray.d.normalize());
        cam.pdf_dir = pdf_dir;
        path.push(cam);
        if max_vertices > 1 {
            self.random_walk(
                ray,
                diff,
                beta,
                pdf_dir,
                max_vertices,
                TransportMode::Radiance,
                sampler,
                path,
                counters,
            );
        }
    }

    /// A light subpath (at most `max_vertices` long, the light included); empty when the scene
    /// has no lights or the sample fails.
    pub fn light_subpath(
        &self,
        max_vertices: usize,
        sampler: &mut PixelSampler,
        path: &mut Vec<Vertex<N>>,
        counters: &mut Counters,
    ) {
        path.clear();
        let u_light = sampler.next_1d();
        let u_pos = sampler.next_2d();
        let u_dir = sampler.next_2d();
        if max_vertices == 0 {
            return;
        }
        let emitters = &self.scene.emitters;
        let Some((light, pmf)) = emitters.sample(u_light) else {
            return;
        };
        let e = emitters.get(light);
        let Some(es) = e.sample_le(&self.scene.geometry, u_pos, u_dir, self.wl) else {
            return;
        };
        if !(es.pdf_pos > 0.0 && es.pdf_dir > 0.0) || es.le.is_black() {
            return;
        }
        let infinite = e.is_at_infinity();
        let mut v = Vertex::light(light as u32, es.ray.o, es.n, es.le, es.pdf_pos * pmf);
        v.infinite = infinite;
        v.delta_light = e.is_delta() || es.delta_pos || es.delta_dir;
        v.pdf_dir = es.pdf_dir;
        if infinite {
            v.ng = es.ray.d;
        }
        path.push(v);
        // |cos| at the light: area lights only (point lights have no normal; infinite lights
        // sample the ray's origin on a disk perpendicular to it)
        let cos = if !infinite && es.n != Vec3::ZERO {
            es.n.dot(es.ray.d).abs()
        } else {
            1.0
        };
        let beta = es.le * (cos / (pmf * es.pdf_pos * es.pdf_dir));
        if max_vertices > 1 {
            self.random_walk(
                es.ray,
                None,
                beta,
                es.pdf_dir,
                max_vertices,
                TransportMode::Importance,
                sampler,
                path,
                counters,
            );
        }
        // Densities of a path from an infinite light are per direction at its first vertex and
        // per area of the disk at the second (pbrt-v4).
        if infinite {
            if path.len() > 1 {
                let v1 = &mut path[1];
                v1.pdf_fwd = es.pdf_pos;
                if v1.on_surface() {
                    v1.pdf_fwd *= es.ray.d.dot(v1.ng).abs();
                }
            }
            path[0].pdf_fwd = super::super::vertex::infinite_light_density(self.scene, -es.ray.d);
        }
    }

    /// Extends `path` (holding at least its endpoint) along `ray`, whose direction was sampled
    /// with solid-angle density `pdf_dir`; `beta` is the throughput entering the first hit;
    /// `diff`, the ray's differentials, is followed through the walk as `path` follows it.
    #[allow(clippy::too_many_arguments)]
    fn random_walk(
        &self,
        mut ray: Ray,
        mut diff: Option<RayDifferential>,
        mut beta: SampledSpectrum<N>,
        pdf_dir: f32,
        max_vertices: usize,
        mode: TransportMode,
        sampler: &mut PixelSampler,
        path: &mut Vec<Vertex<N>>,
        counters: &mut Counters,
    ) {
        let scene = self.scene;
        let mut pdf_fwd_dir = pdf_dir;
        let mut rr_weight = SampledSpectrum::<N>::splat(1.0);
        let mut scatterings = 0i32;
        while path.len() < max_vertices {
            counters.rays += 1;
            let dir = ray.d.normalize();
            let Some(hit) = scene.geometry.intersect(&ray) else {
                // A camera ray that escapes reaches the infinite lights.
                if mode == TransportMode::Radiance && scene.emitters.infinite().next().is_some() {
                    path.push(Vertex::escaped(ray.o, dir, beta, pdf_fwd_dir));
                }
                break;
            };
            let prev = *path.last().expect("walks start at an endpoint");
            let mut v = Vertex::surface(scene, &hit, -dir, beta, 0.0);
            let footprint = diff.as_ref().map(|d| d.footprint(&hit));
            v.duv = footprint.map(|f| (f.duv_dx, f.duv_dy, f.scattered));
            v.look_up_reflectance(scene, self.wl);
            v.pdf_fwd = convert_density(pdf_fwd_dir, &prev, &v);
            path.push(v);
            if path.len() >= max_vertices {
                break;
            }
            // Sample the next direction (dimensions in a fixed order per vertex).
            let u_lobe = sampler.next_1d();
            let u_dir = sampler.next_2d();
            let u_rr = sampler.next_1d();
            let bsdf = v.bsdf(scene);
            let ctx = v.context(scene, self.wl, mode);
            let wi_local = v.wi_local;
            let Some(bs) = bsdf.sample(wi_local, u_lobe, u_dir, &ctx) else {
                break;
            };
            if !(bs.pdf > 0.0) || bs.f.is_black() {
                break;
            }
            let wo = v.frame.to_world(bs.wo);
            let mut weight = bs.f * (bs.wo.z.abs() / bs.pdf);
            if mode == TransportMode::Importance {
                weight *= shading_correction(&v, wo);
            }
            beta *= weight;
            rr_weight *= weight;
            let (fwd, rev) = if bs.delta {
                (0.0, 0.0)
            } else {
                (bs.pdf, bsdf.pdf(bs.wo, wi_local, &ctx))
            };
            let n = path.len();
            path[n - 1].delta = bs.delta;
            path[n - 1].pdf_dir = fwd;
            let rev_area = convert_density(rev, &path[n - 1], &path[n - 2]);
            path[n - 2].pdf_rev = rev_area;
            pdf_fwd_dir = fwd;
            ray = hit.spawn_ray(wo);
            path[n - 1].exit = Some((plt_geometry::offset_is_below(hit.ng, wo), ray.o));
            if let (Some(d), Some(fp)) = (&diff, &footprint) {
                diff = Some(fp.spawn(&hit, d, v.wi, wo, scatter_kind(&bs)));
            }
            scatterings += 1;
            if scatterings >= self.rr_depth {
                let q = rr_weight.max_component().min(0.95);
                if !(u_rr < q) {
                    break;
                }
                beta *= 1.0 / q;
                rr_weight *= 1.0 / q;
            }
        }
    }
}

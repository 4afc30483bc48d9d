//! All shapes of a scene and one BVH over all their primitives (triangles and analytic shapes):
//! closest-hit and shadow queries, and uniform area sampling of a shape. With instancing
//! ([`crate::instance`]) each shape group has a BVH of its own and the top-level BVH holds the
//! instances as primitives beside the other shapes' (a two-level structure).
//!
//! The BVH is obvhs's compressed wide BVH (CWBVH, Ylitie et al. 2017) built with PLOC; obvhs only
//! sees boxes. Triangles are tested with our watertight intersector ([`crate::triangle`]) inside the
//! traversal closure, which also records the barycentrics of the closest hit, so nothing is
//! recomputed afterwards (obvhs 0.4's own `Triangle::intersect` is not watertight and its
//! `compute_barycentric` is wrong).

use crate::instance::Instance;
use crate::isa::twice;
use crate::leaves::{is_not_triangle, Leaves, Prim, NOT_TRIANGLE};
use crate::parallel;
use crate::ray::{gamma, Hit, Ray, SurfaceSample};
use crate::shape::ShapeGeometry;
use crate::triangle::WatertightRay;
use crate::triangle_point::{orient, position};
use glam::{Vec2, Vec3, Vec3A};
use obvhs::aabb::Aabb;
use obvhs::cwbvh::CwBvh;

/// The closest hit so far of a traversal and the instance it came through.
pub(crate) type Best = Option<(Found, Option<u32>)>;

/// What the traversal records about the closest hit so far (in the space of the shape).
/// `TriangleSlot` is a leaf slot of the level being traversed, resolved into `Triangle` (with the
/// vertices just tested, so that the hit record needs no second fetch) when its traversal ends.
#[derive(Clone, Copy)]
pub(crate) enum Found {
    TriangleSlot {
        slot: u32,
        b: [f32; 3],
    },
    Triangle {
        shape: u32,
        tri: u32,
        idx: [u32; 3],
        v: [Vec3; 3],
        b: [f32; 3],
    },
    Analytic {
        shape: u32,
    },
}

/// One BVH with its primitives in leaf order: the top level, or a shape group.
pub(crate) struct Level {
    pub bvh: Option<CwBvh>,
    pub leaves: Leaves,
    bounds: (Vec3, Vec3),
}

/// All shapes + BVHs. Immutable after [`Geometry::build`]; `Send + Sync`.
pub struct Geometry {
    shapes: Vec<ShapeGeometry>,
    pub(crate) top: Level,
    groups: Vec<Level>,
    instances: Vec<Instance>,
    areas: Vec<f32>,
    /// Per mesh shape: cumulative triangle areas, normalised to end at 1.
    cdfs: Vec<Vec<f32>>,
    warnings: Vec<String>,
}

impl Geometry {
    /// Builds the BVH. Shape `i` of `shapes` is `Hit::shape == i`. Load-time warnings of the shapes
    /// (dropped degenerate triangles, ...) are collected in [`Geometry::warnings`].
    pub fn build(shapes: Vec<ShapeGeometry>) -> Geometry {
        Geometry::build_instanced(shapes, &[], &[])
    }

    /// Builds a two-level structure: `groups` lists the shape indices of each shape group (in
    /// group space; they get a BVH each and are not part of the top level), `instances` place
    /// groups in the world. Every other shape is in the top-level BVH.
    pub fn build_instanced(
        shapes: Vec<ShapeGeometry>,
        groups: &[Vec<u32>],
        instances: &[Instance],
    ) -> Geometry {
        let mut warnings = Vec::new();
        let mut areas = Vec::with_capacity(shapes.len());
        let mut cdfs = Vec::with_capacity(shapes.len());
        for s in &shapes {
            warnings.extend(s.warnings().iter().cloned());
            let (area, cdf) = area_cdf(s);
            areas.push(area);
            cdfs.push(cdf);
        }
        let mut in_group = vec![false; shapes.len()];
        let groups: Vec<Level> = groups
            .iter()
            .map(|members| {
                members.iter().for_each(|&si| in_group[si as usize] = true);
                let members = members.iter().map(|&si| (si, &shapes[si as usize]));
                Level::build(Prims::of_shapes(members, 0), &shapes)
            })
            .collect();
        let top_shapes = (0..shapes.len() as u32)
            .filter(|&si| !in_group[si as usize])
            .map(|si| (si, &shapes[si as usize]));
        let mut prims = Prims::of_shapes(top_shapes, instances.len());
        for (i, inst) in instances.iter().enumerate() {
            let (lo, hi) = groups[inst.group as usize].bounds;
            if lo.cmple(hi).all() {
                let (lo, hi) = inst.world_bounds(lo, hi);
                prims.add(Prim::Instance { instance: i as u32 }, aabb(lo, hi));
            }
        }
        let top = Level::build(prims, &shapes);
        Geometry {
            shapes,
            top,
            groups,
            instances: instances.to_vec(),
            areas,
            cdfs,
            warnings,
        }
    }

    /// Bytes held by the geometry: mesh data, primitives, BVH nodes, instances, sampling tables.
    pub fn memory_bytes(&self) -> u64 {
        use std::mem::size_of;
        let shapes: u64 = self
            .shapes
            .iter()
            .map(|s| match s {
                ShapeGeometry::Mesh(m) => m.memory_bytes(),
                _ => size_of::<ShapeGeometry>() as u64,
            })
            .sum();
        let levels: u64 = std::iter::once(&self.top)
            .chain(&self.groups)
            .map(Level::memory_bytes)
            .sum();
        let cdfs: u64 = self.cdfs.iter().map(|c| c.len() as u64 * 4).sum();
        shapes
            + levels
            + cdfs
            + (self.instances.len() * size_of::<Instance>()) as u64
            + (self.areas.len() * 4) as u64
    }

    pub fn num_shapes(&self) -> usize {
        self.shapes.len()
    }

    pub fn shape(&self, i: usize) -> &ShapeGeometry {
        &self.shapes[i]
    }

    /// The vertex colour (linear RGB) of triangle `prim` of mesh `shape` at the world point `p`
    /// (reached through `instance`, see [`Hit::instance`]), interpolated barycentrically; black
    /// for shapes without colours.
    pub fn vertex_color(&self, shape: u32, prim: u32, p: Vec3, instance: u32) -> [f32; 3] {
        let ShapeGeometry::Mesh(m) = &self.shapes[shape as usize] else {
            return [0.0; 3];
        };
        let p = match self.instances.get(instance as usize) {
            Some(inst) => inst.to_local_point(p),
            None => p,
        };
        let (Some(cs), Some(idx)) = (&m.colors, m.indices.get(prim as usize)) else {
            return [0.0; 3];
        };
        let [a, b, c] = m.vertices(prim as usize);
        let n = (b - a).cross(c - a);
        let nn = n.length_squared();
        if nn.is_nan() || nn <= 0.0 {
            return cs[idx[0] as usize];
        }
        let w1 = (p - a).cross(c - a).dot(n) / nn;
        let w2 = (b - a).cross(p - a).dot(n) / nn;
        let w = [1.0 - w1 - w2, w1, w2].map(|x| x.clamp(0.0, 1.0));
        let mut out = [0.0f32; 3];
        for (k, &vi) in idx.iter().enumerate() {
            (0..3).for_each(|ch| out[ch] += w[k] * cs[vi as usize][ch]);
        }
        out
    }

    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// World bounds of all shapes (min, max); inverted (+∞, −∞) for an empty scene.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.top.bounds
    }

    /// Surface area of shape `i`, world units².
    pub fn shape_area(&self, i: usize) -> f32 {
        self.areas[i]
    }

    /// obvhs's form of `ray`; `None` for a ray that can hit nothing (non-finite origin or
    /// direction, zero direction, `t_max` not positive). Vectorised: the checks and the three
    /// divisions on all axes at once (the same divisions, so the same bits).
    #[inline(always)]
    pub(crate) fn obvhs_ray(ray: &Ray) -> Option<obvhs::ray::Ray> {
        let (o, d) = (Vec3A::from(ray.o), Vec3A::from(ray.d));
        let finite = o.abs().cmplt(Vec3A::INFINITY) & d.abs().cmplt(Vec3A::INFINITY);
        if !finite.all() || d.cmpeq(Vec3A::ZERO).all() || ray.t_max.is_nan() || ray.t_max <= 0.0 {
            return None;
        }
        // obvhs's `safe_inverse` clamps |1/d| to 1/ε, which culls boxes a nearly axis-parallel ray
        // does reach; a tiny non-zero floor keeps the slab test exact and free of 0·∞ NaNs.
        // The sign must be obvhs's octant rule (`d < 0`), so −0 counts as positive.
        let floor = Vec3A::select(
            d.cmplt(Vec3A::ZERO),
            Vec3A::splat(-1e30),
            Vec3A::splat(1e30),
        );
        let inv = Vec3A::select(d.abs().cmplt(Vec3A::splat(1e-30)), floor, Vec3A::ONE / d);
        Some(obvhs::ray::Ray {
            origin: o,
            direction: d,
            inv_direction: inv,
            tmin: 0.0,
            tmax: ray.t_max,
        })
    }

    #[inline]
    fn analytic_intersect(&self, shape: u32, ray: &Ray, t_max: f32) -> Option<f32> {
        match &self.shapes[shape as usize] {
            ShapeGeometry::Sphere(s) => s.intersect(ray.o, ray.d, t_max),
            ShapeGeometry::Disk(d) => d.intersect(ray.o, ray.d, t_max),
            ShapeGeometry::Cylinder(c) => c.intersect(ray.o, ray.d, t_max),
            ShapeGeometry::Mesh(_) => None,
        }
    }

    twice! {
        /// The closest hit in (0, `ray.t_max`).
        pub fn intersect / intersect_base / intersect_avx2 <const WIDE>(
            &self,
            ray: &Ray,
        ) -> Option<Hit> {
            let (t, found, instance) = if WIDE {
                // SAFETY: in the AVX2 form, which runs only where the CPU has AVX2.
                unsafe { self.closest_avx2(&self.top, ray) }
            } else {
                self.closest_base(&self.top, ray)
            }?;
            Some(self.hit_record(ray, t, found, instance))
        }
    }

    /// The world hit record of what `closest` found at `t` along `ray`.
    #[inline(always)]
    pub(crate) fn hit_record(&self, ray: &Ray, t: f32, found: Found, instance: Option<u32>) -> Hit {
        match instance {
            None => self.found_hit(ray, t, found),
            Some(i) => {
                let inst = &self.instances[i as usize];
                let local = self.found_hit(&inst.to_local_ray(ray, ray.t_max), t, found);
                Hit {
                    instance: i,
                    ..inst.hit_to_world(local)
                }
            }
        }
    }

    twice! {
        /// The closest hit of `ray` among the primitives of `level`: its `t`, what was hit and
        /// through which instance.
        fn closest / closest_base / closest_avx2 <const WIDE>(
            &self,
            level: &Level,
            ray: &Ray,
        ) -> Option<(f32, Found, Option<u32>)> {
            let bvh = level.bvh.as_ref()?;
            let oray = Self::obvhs_ray(ray)?;
            let wray = if WIDE {
                WatertightRay::new_inlined(ray.o, ray.d)
            } else {
                WatertightRay::new(ray.o, ray.d)
            };
            let mut best = None;
            let verts = &level.leaves.verts;
            // SAFETY: `WIDE` only in the AVX2 form, which runs only where the CPU has AVX2.
            let t = unsafe {
                crate::traverse::closest::<_, _, WIDE>(
                    bvh,
                    oray,
                    verts,
                    #[inline(always)]
                    |r, id| self.closest_slot(level, &wray, ray, r.tmax, id, &mut best),
                )
            };
            Self::resolve(level, t, best)
        }
    }

    /// The closest-hit test of leaf slot `id` of `level` for `ray` (`wray` its triangle-test
    /// form) below `t_max`: its `t` (∞ for none); a hit is recorded in `best`.
    #[inline(always)]
    pub(crate) fn closest_slot(
        &self,
        level: &Level,
        wray: &WatertightRay,
        ray: &Ray,
        t_max: f32,
        id: usize,
        best: &mut Best,
    ) -> f32 {
        let v = &level.leaves.verts[id];
        if !is_not_triangle(v) {
            return match wray.intersect(v[0], v[1], v[2], t_max) {
                Some(h) => {
                    // The slot's metadata is read when traversal ends: start loading it.
                    crate::traverse::prefetch(&level.leaves.prims[id], 1);
                    let slot = id as u32;
                    *best = Some((Found::TriangleSlot { slot, b: h.b }, None));
                    h.t
                }
                None => f32::INFINITY,
            };
        }
        self.closest_other(level.leaves.prims[id], ray, t_max, best)
    }

    /// The result of a closest-hit traversal of `level` that ended at `t` with `best`.
    #[inline(always)]
    pub(crate) fn resolve(level: &Level, t: f32, best: Best) -> Option<(f32, Found, Option<u32>)> {
        best.map(|(found, instance)| {
            let found = match found {
                Found::TriangleSlot { slot, b } => {
                    let Prim::Triangle { shape, tri, idx } = level.leaves.prims[slot as usize]
                    else {
                        unreachable!("a triangle slot holds a triangle")
                    };
                    let v = level.leaves.verts[slot as usize];
                    Found::Triangle {
                        shape,
                        tri,
                        idx,
                        v,
                        b,
                    }
                }
                f => f,
            };
            (t, found, instance)
        })
    }

    /// The closest-hit test of a non-triangle slot (analytic shape or instance), below `t_max`;
    /// records it in `best`.
    #[inline(never)]
    fn closest_other(&self, prim: Prim, ray: &Ray, t_max: f32, best: &mut Best) -> f32 {
        match prim {
            Prim::Triangle { .. } => unreachable!("triangles are tested by the traversal"),
            Prim::Analytic { shape } => match self.analytic_intersect(shape, ray, t_max) {
                Some(t) => {
                    *best = Some((Found::Analytic { shape }, None));
                    t
                }
                None => f32::INFINITY,
            },
            Prim::Instance { instance } => {
                let inst = &self.instances[instance as usize];
                let local = inst.to_local_ray(ray, t_max);
                match self.closest(&self.groups[inst.group as usize], &local) {
                    Some((t, found, _)) if t < t_max => {
                        *best = Some((found, Some(instance)));
                        t
                    }
                    _ => f32::INFINITY,
                }
            }
        }
    }

    /// The surface record of `found` at `t` along `ray` (both in the shape's space).
    #[inline(always)]
    fn found_hit(&self, ray: &Ray, t: f32, found: Found) -> Hit {
        match found {
            Found::Triangle {
                shape,
                tri,
                idx,
                v,
                b,
            } => self.triangle_hit_at(shape, tri, idx, v, b, t),
            Found::TriangleSlot { .. } => unreachable!("slots are resolved by `closest`"),
            Found::Analytic { shape } => {
                let mut h = match &self.shapes[shape as usize] {
                    ShapeGeometry::Sphere(s) => s.hit(ray, t),
                    ShapeGeometry::Disk(d) => d.hit(ray, t),
                    ShapeGeometry::Cylinder(c) => c.hit(ray, t),
                    ShapeGeometry::Mesh(_) => unreachable!("analytic primitive of a mesh"),
                };
                h.shape = shape;
                h
            }
        }
    }

    /// Whether anything lies in (0, `ray.t_max`) (any hit, early exit).
    #[inline]
    pub fn occluded(&self, ray: &Ray) -> bool {
        self.occluded_in(&self.top, ray)
    }

    twice! {
        /// [`Geometry::occluded`] among the primitives of `level`.
        fn occluded_in / occluded_base / occluded_avx2 <const WIDE>(
            &self,
            level: &Level,
            ray: &Ray,
        ) -> bool {
            let (Some(bvh), Some(oray)) = (level.bvh.as_ref(), Self::obvhs_ray(ray)) else {
                return false;
            };
            let wray = if WIDE {
                WatertightRay::new_inlined(ray.o, ray.d)
            } else {
                WatertightRay::new(ray.o, ray.d)
            };
            let verts = &level.leaves.verts;
            // SAFETY: `WIDE` only in the AVX2 form, which runs only where the CPU has AVX2.
            unsafe {
                crate::traverse::any::<_, _, WIDE>(
                    bvh,
                    oray,
                    verts,
                    #[inline(always)]
                    |r, id| self.occluded_slot(level, &wray, ray, r.tmax, id),
                )
            }
        }
    }

    /// The any-hit test of leaf slot `id` of `level` for `ray` (`wray` its triangle-test form):
    /// a `t` below `t_max` when it blocks the ray.
    #[inline(always)]
    pub(crate) fn occluded_slot(
        &self,
        level: &Level,
        wray: &WatertightRay,
        ray: &Ray,
        t_max: f32,
        id: usize,
    ) -> f32 {
        let v = &level.leaves.verts[id];
        if !is_not_triangle(v) {
            return wray
                .intersect(v[0], v[1], v[2], t_max)
                .map_or(f32::INFINITY, |h| h.t);
        }
        self.occluded_other(level.leaves.prims[id], ray, t_max)
    }

    /// The any-hit test of a non-triangle slot: a `t` below `t_max` when it blocks the ray.
    #[inline(never)]
    fn occluded_other(&self, prim: Prim, ray: &Ray, t_max: f32) -> f32 {
        match prim {
            Prim::Triangle { .. } => unreachable!("triangles are tested by the traversal"),
            Prim::Analytic { shape } => self
                .analytic_intersect(shape, ray, t_max)
                .unwrap_or(f32::INFINITY),
            Prim::Instance { instance } => {
                let inst = &self.instances[instance as usize];
                let local = inst.to_local_ray(ray, t_max);
                if self.occluded_in(&self.groups[inst.group as usize], &local) {
                    // any t inside the interval ends the traversal as a hit
                    0.5 * t_max.min(f32::MAX)
                } else {
                    f32::INFINITY
                }
            }
        }
    }

    /// The surface record of a mesh triangle at barycentrics `b` (weights of vertices 0, 1, 2).
    pub fn triangle_hit(&self, shape: u32, tri: u32, b: [f32; 3], t: f32) -> Hit {
        let ShapeGeometry::Mesh(m) = &self.shapes[shape as usize] else {
            unreachable!("triangle primitive of a non-mesh shape")
        };
        let idx = m.indices[tri as usize];
        self.triangle_hit_at(shape, tri, idx, m.vertices(tri as usize), b, t)
    }

    /// [`Geometry::triangle_hit`] with the triangle's vertex indices `m.indices[tri]` and
    /// vertices `m.vertices(tri)` already at hand (the traversal's leaf copies: the same values,
    /// without a second gather from the mesh). Inlined: into [`Geometry::intersect`] in both
    /// its instruction sets.
    #[inline(always)]
    fn triangle_hit_at(
        &self,
        shape: u32,
        tri: u32,
        idx: [u32; 3],
        v: [Vec3; 3],
        b: [f32; 3],
        t: f32,
    ) -> Hit {
        let ShapeGeometry::Mesh(m) = &self.shapes[shape as usize] else {
            unreachable!("triangle primitive of a non-mesh shape")
        };
        let (p, p_error, [e1, e2], ng) = position(v, b);
        let uv_tangents = m.uvs.as_ref().map(|uvs| {
            let [t0, t1, t2] = idx.map(|i| uvs[i as usize]);
            let (d1, d2) = (t1 - t0, t2 - t0);
            let det = d1.x * d2.y - d1.y * d2.x;
            let inv = 1.0 / det;
            let dpdu = (e1 * d2.y - e2 * d1.y) * inv;
            let dpdv = (e2 * d1.x - e1 * d2.x) * inv;
            (t0 * b[0] + t1 * b[1] + t2 * b[2], dpdu, dpdv)
        });
        // Degenerate uvs (det = 0 gives non-finite tangents) or none: an orthonormal pair.
        let (uv, dpdu, dpdv) = match uv_tangents {
            Some((uv, u, v)) if u.is_finite() && v.is_finite() && u != Vec3::ZERO => (uv, u, v),
            other => {
                let t = ng.any_orthonormal_vector();
                (other.map_or(Vec2::ZERO, |o| o.0), t, ng.cross(t))
            }
        };
        let (ns, ng) = orient(m, idx, b, ng);
        Hit {
            t,
            p,
            p_error,
            ng,
            ns,
            uv,
            dpdu,
            dpdv,
            shape,
            prim: tri,
            instance: crate::ray::NO_INSTANCE,
        }
    }

    /// A point uniformly distributed by area on shape `i`: `u_prim` picks the triangle (by area) of a
    /// mesh, `u` the point in it; `pdf_area = 1 / area`.
    pub fn sample_shape(&self, i: usize, u: Vec2, u_prim: f32) -> SurfaceSample {
        match &self.shapes[i] {
            ShapeGeometry::Sphere(s) => s.sample(u),
            ShapeGeometry::Disk(d) => d.sample(u),
            ShapeGeometry::Cylinder(c) => c.sample(u),
            ShapeGeometry::Mesh(_) => {
                let cdf = &self.cdfs[i];
                if cdf.is_empty() {
                    return SurfaceSample {
                        p: Vec3::ZERO,
                        p_error: Vec3::ZERO,
                        n: Vec3::Z,
                        ns: Vec3::Z,
                        uv: Vec2::ZERO,
                        pdf_area: 0.0,
                    };
                }
                let tri = cdf.partition_point(|&c| c <= u_prim).min(cdf.len() - 1);
                // Uniform in the triangle (pbrt-v4's SampleUniformTriangle, Heitz 2019 variant).
                let (b0, b1) = if u.x < u.y {
                    let b0 = u.x / 2.0;
                    (b0, u.y - b0)
                } else {
                    let b1 = u.y / 2.0;
                    (u.x - b1, b1)
                };
                let b = [b0, b1, 1.0 - b0 - b1];
                let h = self.triangle_hit(i as u32, tri as u32, b, 0.0);
                SurfaceSample {
                    p: h.p,
                    p_error: h.p_error,
                    n: h.ng,
                    ns: h.ns,
                    uv: h.uv,
                    pdf_area: 1.0 / self.areas[i],
                }
            }
        }
    }
}

impl Level {
    /// The BVH over `prims` and their slots in its leaf order.
    fn build(prims: Prims, shapes: &[ShapeGeometry]) -> Level {
        let Prims { runs, boxes } = prims;
        // In order: a parallel reduction could pick either of −0 and +0 by the thread count.
        let mut bounds = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        for b in &boxes {
            bounds.0 = bounds.0.min(b.min.into());
            bounds.1 = bounds.1.max(b.max.into());
        }
        if boxes.is_empty() {
            return Level {
                bvh: None,
                leaves: Leaves::default(),
                bounds,
            };
        }
        let mut bvh = crate::bvh::build(boxes);
        // The nodes again, in huge pages (obvhs's vector is written before we could ask).
        let mut nodes = crate::huge::vec(bvh.nodes.len());
        nodes.extend_from_slice(&bvh.nodes);
        bvh.nodes = nodes;
        // The slots in leaf order, so that the traversal's primitive id indexes them directly.
        let (prims, verts) =
            parallel::unzip_huge(&bvh.primitive_indices, |&p| runs.slot(shapes, p));
        let leaves = Leaves { verts, prims };
        Level {
            bvh: Some(bvh),
            leaves,
            bounds,
        }
    }

    fn memory_bytes(&self) -> u64 {
        use std::mem::size_of;
        let bvh = self.bvh.as_ref().map_or(0, |b| {
            b.nodes.len() * size_of::<obvhs::cwbvh::node::CwBvhNode>()
                + b.primitive_indices.len() * 4
        });
        bvh as u64 + self.leaves.memory_bytes()
    }
}

/// A level's primitives in build order, before the BVH puts them in leaf order: one box each,
/// and what they are ([`Runs`]).
struct Prims {
    runs: Runs,
    boxes: Vec<Aabb>,
}

/// Consecutive runs of primitives in build order: run `k` starts at primitive `starts[k]` and is
/// the triangles of a mesh or a single analytic shape or instance. A slot's triangle data is read
/// from its mesh once the leaf order is known, not copied twice.
#[derive(Default)]
struct Runs {
    starts: Vec<u32>,
    runs: Vec<Run>,
}

#[derive(Clone, Copy)]
enum Run {
    Mesh { shape: u32 },
    One(Prim),
}

/// How many primitives shape `s` has.
fn prim_count(s: &ShapeGeometry) -> usize {
    match s {
        ShapeGeometry::Mesh(m) => m.num_triangles(),
        _ => 1,
    }
}

impl Prims {
    /// The primitives of `shapes` (index, shape) in order, with room for `more`.
    fn of_shapes<'a>(
        shapes: impl Iterator<Item = (u32, &'a ShapeGeometry)> + Clone,
        more: usize,
    ) -> Prims {
        let n: usize = shapes.clone().map(|(_, s)| prim_count(s)).sum();
        let mut prims = Prims {
            runs: Runs::default(),
            boxes: Vec::with_capacity(n + more),
        };
        for (si, s) in shapes {
            prims.add_shape(s, si);
        }
        prims
    }

    /// The primitives of shape `si`: a mesh's triangles or the shape itself.
    fn add_shape(&mut self, s: &ShapeGeometry, si: u32) {
        let (lo, hi) = match s {
            ShapeGeometry::Mesh(m) => {
                self.runs.starts.push(self.boxes.len() as u32);
                self.runs.runs.push(Run::Mesh { shape: si });
                parallel::extend(&mut self.boxes, &m.indices, |t| {
                    let [a, b, c] = t.map(|i| m.positions[i as usize]);
                    aabb(a.min(b).min(c), a.max(b).max(c))
                });
                return;
            }
            ShapeGeometry::Sphere(sp) => sp.bounds(),
            ShapeGeometry::Disk(d) => d.bounds(),
            ShapeGeometry::Cylinder(c) => c.bounds(),
        };
        self.add(Prim::Analytic { shape: si }, padded(lo, hi));
    }

    /// One non-triangle primitive.
    fn add(&mut self, prim: Prim, bounds: Aabb) {
        self.runs.starts.push(self.boxes.len() as u32);
        self.runs.runs.push(Run::One(prim));
        self.boxes.push(bounds);
    }
}

impl Runs {
    /// The slot of primitive `p`: what it is and its vertices ([`NOT_TRIANGLE`] if it is none).
    fn slot(&self, shapes: &[ShapeGeometry], p: u32) -> (Prim, [Vec3; 3]) {
        // The last run that starts at or before `p` (an empty mesh's run starts where the next does).
        let k = self.starts.partition_point(|&s| s <= p) - 1;
        match self.runs[k] {
            Run::Mesh { shape } => {
                let ShapeGeometry::Mesh(m) = &shapes[shape as usize] else {
                    unreachable!("a mesh run of a non-mesh shape")
                };
                let tri = p - self.starts[k];
                let idx = m.indices[tri as usize];
                let v = idx.map(|i| m.positions[i as usize]);
                (Prim::Triangle { shape, tri, idx }, v)
            }
            Run::One(prim) => (prim, NOT_TRIANGLE),
        }
    }
}

/// A shape's area and, for meshes, the cumulative triangle areas normalised to end at 1.
fn area_cdf(s: &ShapeGeometry) -> (f32, Vec<f32>) {
    let ShapeGeometry::Mesh(m) = s else {
        return (s.area(), Vec::new());
    };
    // The areas in parallel, their running sum in order (the same sums for any thread count).
    let areas = parallel::map(&m.indices, |&t| m.triangle_area_of(t));
    let mut acc = 0.0f64;
    let cdf: Vec<f64> = areas
        .iter()
        .map(|&a| {
            acc += a as f64;
            acc
        })
        .collect();
    let cdf = if acc > 0.0 {
        parallel::map(&cdf, |c| (c / acc) as f32)
    } else {
        Vec::new()
    };
    (acc as f32, cdf)
}

fn aabb(lo: Vec3, hi: Vec3) -> Aabb {
    Aabb::new(lo.into(), hi.into())
}

/// Analytic bounds are computed with a few roundings: pad by a relative γ(8).
fn padded(lo: Vec3, hi: Vec3) -> Aabb {
    let pad = gamma(8) * lo.abs().max(hi.abs()) + Vec3::splat(f32::MIN_POSITIVE);
    aabb(lo - pad, hi + pad)
}

#[cfg(test)]
impl Geometry {
    /// Every primitive, no BVH: the reference for the BVH tests.
    pub(crate) fn intersect_brute_force(&self, ray: &Ray) -> Option<Hit> {
        let wray = WatertightRay::new(ray.o, ray.d);
        let mut best: Option<Hit> = None;
        let mut t_max = ray.t_max;
        for (p, &v) in self.top.leaves.prims.iter().zip(&self.top.leaves.verts) {
            match *p {
                Prim::Triangle { shape, tri, .. } => {
                    if let Some(h) = wray.intersect(v[0], v[1], v[2], t_max) {
                        t_max = h.t;
                        best = Some(self.triangle_hit(shape, tri, h.b, h.t));
                    }
                }
                Prim::Analytic { shape } => {
                    if let Some(t) = self.analytic_intersect(shape, ray, t_max) {
                        t_max = t;
                        let mut h = match &self.shapes[shape as usize] {
                            ShapeGeometry::Sphere(s) => s.hit(ray, t),
                            ShapeGeometry::Disk(d) => d.hit(ray, t),
                            ShapeGeometry::Cylinder(c) => c.hit(ray, t),
                            ShapeGeometry::Mesh(_) => unreachable!(),
                        };
                        h.shape = shape;
                        best = Some(h);
                    }
                }
                Prim::Instance { .. } => unreachable!("the brute-force reference has no instances"),
            }
        }
        best
    }
}

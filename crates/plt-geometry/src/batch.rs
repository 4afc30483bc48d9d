//! Closest-hit and shadow queries for many rays at once: the same answers as
//! [`Geometry::intersect`] and [`Geometry::occluded`] ray by ray, with the traversals of several
//! rays interleaved ([`crate::traverse::closest_many`]).
//!
//! Incoherent rays in a scene much larger than the caches spend most of their time waiting for
//! nodes and triangles from memory, one miss after another down the tree. Prefetching a node's
//! hit children hides that only as far as the ray has other work meanwhile; with several rays
//! in flight, a round of each of the others runs while one ray's children are loaded. An
//! integrator that has many independent rays at hand (the shadow rays of bdpt's connections, a
//! wavefront of camera rays) gets them traced at several times the single-ray rate; for a
//! scene that fits the caches there is nothing to hide and the plain queries are as fast.
//!
//! ```
//! use glam::Vec3;
//! use plt_geometry::{Geometry, Ray, ShapeGeometry, Sphere};
//!
//! let geom = Geometry::build(vec![ShapeGeometry::Sphere(Sphere::new(Vec3::ZERO, 1.0))]);
//! let rays = [Ray::new(Vec3::new(0.0, 0.0, 5.0), -Vec3::Z), Ray::new(Vec3::X * 5.0, Vec3::X)];
//! let mut hits = [None; 2];
//! geom.intersect_many(&rays, &mut hits);
//! assert!(hits[0].is_some() && hits[1].is_none());
//! let mut blocked = [false; 2];
//! geom.occluded_many(&rays, &mut blocked);
//! assert_eq!(blocked, [true, false]);
//! ```

use crate::geometry::Geometry;
use crate::ray::{Hit, Ray};
use crate::triangle::WatertightRay;

impl Geometry {
    /// [`Geometry::intersect`] of each of `rays` into `hits` (of the same length).
    pub fn intersect_many(&self, rays: &[Ray], hits: &mut [Option<Hit>]) {
        assert_eq!(rays.len(), hits.len(), "one hit record per ray");
        hits.fill(None);
        let level = &self.top;
        let Some(bvh) = level.bvh.as_ref() else {
            return;
        };
        crate::traverse::closest_many(
            bvh,
            &level.leaves.verts,
            rays.len(),
            |i| {
                let r = &rays[i];
                let oray = Geometry::obvhs_ray(r)?;
                Some((oray, (i, WatertightRay::new(r.o, r.d), None)))
            },
            |(i, wray, best), r, slot| {
                self.closest_slot(level, wray, &rays[*i], r.tmax, slot, best)
            },
            |i, (_, _, best), t| {
                hits[i] = Geometry::resolve(level, t, best)
                    .map(|(t, found, instance)| self.hit_record(&rays[i], t, found, instance));
            },
        );
    }

    /// [`Geometry::occluded`] of each of `rays` into `blocked` (of the same length).
    pub fn occluded_many(&self, rays: &[Ray], blocked: &mut [bool]) {
        assert_eq!(rays.len(), blocked.len(), "one answer per ray");
        blocked.fill(false);
        let level = &self.top;
        let Some(bvh) = level.bvh.as_ref() else {
            return;
        };
        crate::traverse::any_many(
            bvh,
            &level.leaves.verts,
            rays.len(),
            |i| {
                let r = &rays[i];
                let oray = Geometry::obvhs_ray(r)?;
                Some((oray, (i, WatertightRay::new(r.o, r.d))))
            },
            |(i, wray), r, slot| self.occluded_slot(level, wray, &rays[*i], r.tmax, slot),
            |i, hit| blocked[i] = hit,
        );
    }
}

//! plt-geometry: Mitsuba 0.6 shapes, mesh loaders, one BVH over everything, rays and intersections,
//! area sampling.
//!
//! ```
//! use glam::Vec3;
//! use plt_geometry::{Geometry, Ray, ShapeGeometry, Sphere};
//!
//! // In the renderer: `load_shape(&object)?` for every `<shape>` of the scene tree.
//! let geom = Geometry::build(vec![ShapeGeometry::Sphere(Sphere::new(Vec3::ZERO, 1.0))]);
//! let hit = geom.intersect(&Ray::new(Vec3::new(0.0, 0.0, 5.0), -Vec3::Z)).unwrap();
//! assert!((hit.p - Vec3::Z).length() < 1e-6 && hit.ng == Vec3::Z);
//! // Shadow ray towards a light point: unoccluded.
//! assert!(!geom.occluded(&hit.spawn_ray_to(Vec3::new(0.0, 0.0, 3.0))));
//! // A point on the sphere, uniformly by area.
//! let s = geom.sample_shape(0, glam::Vec2::new(0.3, 0.7), 0.5);
//! assert!((s.pdf_area * geom.shape_area(0) - 1.0).abs() < 1e-6);
//! ```
//!
//! Shape plugins live in [`shapes`], one file per XML `type`; the table is [`shape::SHAPE_TYPES`].
//!
//! Conventions (details in [`Hit`] and the shape files):
//! - rays `o + t d` with `t ∈ (0, t_max)`, `d` not necessarily normalised;
//! - `Hit::ng` is oriented as the shape (outward, +z local, or the vertex normals' side for meshes
//!   with normals; `flipNormals` reverses it) and `Hit::ns` lies in its hemisphere;
//! - spawned rays are offset by the hit point's error bound (`Hit::p_error`, pbrt-v4 §6.8.6);
//! - `Geometry::sample_shape` is uniform by area (`pdf_area = 1 / area`); spheres also offer cone
//!   sampling by solid angle ([`Sphere::sample_cone`]).

mod batch;
pub mod bvh;
mod collapse;
pub mod differential;
mod emit;
mod float_step;
pub mod geometry;
mod huge;
pub mod instance;
mod isa;
mod leaves;
pub mod mesh;
mod node;
mod parallel;
pub mod ray;
pub mod shape;
pub mod shapes;
mod traverse;
pub mod triangle;
mod triangle_point;

pub use differential::{Footprint, RayDifferential, Scatter};
pub use geometry::Geometry;
pub use instance::{Instance, INSTANCING_TYPES};
pub use mesh::{MeshOptions, RawMesh, TriangleMesh};
pub use ray::{
    offset_is_below, offset_ray_origin, shadow_ray, spawn_ray_to, Hit, Ray, SurfaceSample,
    NO_INSTANCE, SHADOW_EPSILON,
};
pub use shape::{load_shape, Cylinder, Disk, ShapeGeometry, Sphere, SHAPE_TYPES};
pub use triangle_point::TrianglePoint;

#[cfg(test)]
mod tests;

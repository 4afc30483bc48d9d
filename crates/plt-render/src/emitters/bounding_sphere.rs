//! [`BoundingSphere`]: where infinite lights start the rays they emit.

use super::{EmissionSample, LightSample};
use glam::{Vec2, Vec3};
use plt_geometry::{Geometry, Ray};
use plt_materials::sampling::square_to_disk_concentric;
use plt_materials::Frame;

/// The bounding sphere of the scene's geometry (infinite lights live outside it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundingSphere {
    pub center: Vec3,
    pub radius: f32,
}

impl BoundingSphere {
    /// Centre of the bounding box and half its diagonal; an empty scene gives the unit sphere.
    pub fn of_geometry(geom: &Geometry) -> BoundingSphere {
        let (lo, hi) = geom.bounds();
        if !(lo.cmple(hi).all() && lo.is_finite() && hi.is_finite()) {
            return BoundingSphere {
                center: Vec3::ZERO,
                radius: 1.0,
            };
        }
        let radius = (0.5 * (hi - lo).length()).max(1e-4);
        BoundingSphere {
            center: 0.5 * (lo + hi),
            radius,
        }
    }

    /// A ray entering the scene along `d` from the disk of radius `radius` perpendicular to
    /// `d`, at `u` (concentric map), and the area density `1 / (π r²)` of its origin.
    pub(super) fn ray_from_disk(&self, d: Vec3, u: Vec2) -> (Ray, f32) {
        let p = square_to_disk_concentric(u) * self.radius;
        let f = Frame::from_normal(d);
        let o = self.center + f.to_world(Vec3::new(p.x, p.y, 0.0)) - self.radius * d;
        (Ray::new(o, d), self.disk_pdf())
    }

    /// Area density `1 / (π r²)` of the origins of the rays infinite lights emit.
    #[inline]
    pub fn disk_pdf(&self) -> f32 {
        1.0 / (std::f32::consts::PI * self.radius * self.radius)
    }

    /// The emitted ray of an infinite light whose direction sampling gave `ls` (`wi` towards the
    /// light): it travels along `−wi` from the disk at `u_pos`, carrying `li` with `pdf` as
    /// its direction density (and `delta` as its direction's delta flag).
    pub(super) fn emission_from<const N: usize>(
        &self,
        ls: LightSample<N>,
        u_pos: Vec2,
    ) -> EmissionSample<N> {
        let d = -ls.wi;
        let (ray, pdf_pos) = self.ray_from_disk(d, u_pos);
        EmissionSample {
            ray,
            n: d,
            le: ls.li,
            pdf_pos,
            pdf_dir: ls.pdf,
            delta_pos: false,
            delta_dir: ls.delta,
        }
    }
}

//! The camera as the sensor endpoint of light paths: its importance `We`, the densities with which
//! camera rays are generated (`pdf_We`) and direct sampling of the lens from a scene point
//! (`sample_Wi`) — what bdpt's light tracing (t = 1) and MIS need (Veach 1997, §10; pbrt-v4's
//! `PerspectiveCamera`).
//!
//! Conventions. Camera rays are generated uniformly over the crop window's film positions (and
//! the lens disk), so the density of a ray direction is `1 / (A cos³θ)` per solid angle, `A` the
//! crop window's area on the camera-space plane z = 1 and θ the angle to the view axis; 0 outside
//! the crop window. The importance `We = 1 / (A · lens area · cos⁴θ)` is normalised so that a light
//! path's splat `L · We · G / pdf`, filtered with the unit-integral filter and divided by the
//! number of camera samples (spp × crop pixels, since each camera sample traces one light path),
//! estimates the same filter-weighted pixel average as the camera rays. The pinhole has a delta
//! position: lens area 1 and position density 1, as pbrt-v4. Near and far clip planes are ignored
//! here (they only limit camera rays).

use super::{concentric_disk, Camera, Lens};
use crate::films::CropWindow;
use glam::{Vec2, Vec3};

/// A camera with the crop window its rays cover.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Importance {
    camera: Camera,
    /// Crop window in full-film pixels: [min, max).
    crop_min: Vec2,
    crop_max: Vec2,
    /// Crop window area on the plane z = 1 of camera space.
    area: f32,
    /// Lens area (1 for the pinhole).
    lens_area: f32,
    lens_radius: f32,
    /// View axis and lens centre in world space.
    forward: Vec3,
    centre: Vec3,
}

/// A lens point sampled towards a scene point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImportanceSample {
    /// Unit direction from the scene point towards the lens point.
    pub wi: Vec3,
    pub dist: f32,
    /// The lens point (world).
    pub lens: Vec3,
    /// Importance carried back along −wi.
    pub we: f32,
    /// Density of the lens point per solid angle at the scene point.
    pub pdf: f32,
    /// Film position hit (full-film pixels).
    pub raster: Vec2,
}

impl Importance {
    pub fn new(camera: &Camera, crop: &CropWindow) -> Self {
        let full = 2.0 * camera.tan_half_fov_x * 2.0 * camera.tan_half_fov_x / camera.aspect;
        let frac =
            (crop.width as f32 * crop.height as f32) / (camera.resolution.x * camera.resolution.y);
        let lens_radius = match camera.lens {
            Lens::Pinhole => 0.0,
            Lens::ThinLens {
                aperture_radius, ..
            } => aperture_radius,
        };
        let lens_area = if lens_radius > 0.0 {
            std::f32::consts::PI * lens_radius * lens_radius
        } else {
            1.0
        };
        Importance {
            camera: *camera,
            crop_min: Vec2::new(crop.x as f32, crop.y as f32),
            crop_max: Vec2::new((crop.x + crop.width) as f32, (crop.y + crop.height) as f32),
            area: full * frac,
            lens_area,
            lens_radius,
            forward: camera.to_world.transform_vector3(Vec3::Z).normalize(),
            centre: camera.to_world.transform_point3(Vec3::ZERO),
        }
    }

    /// The lens centre (the pinhole).
    pub fn centre(&self) -> Vec3 {
        self.centre
    }

    /// The view axis (world).
    pub fn forward(&self) -> Vec3 {
        self.forward
    }

    /// True for the pinhole (a delta position).
    pub fn is_pinhole(&self) -> bool {
        self.lens_radius == 0.0
    }

    /// `cos θ` of a direction leaving the lens and its film position, if it lands in the crop.
    #[inline]
    fn raster(&self, lens: Vec3, d: Vec3) -> Option<(f32, Vec2)> {
        let cos = d.dot(self.forward);
        if !(cos > 0.0) {
            return None;
        }
        // The ray hits the focus plane at the point whose pinhole projection is its film
        // position (for the pinhole any point of the ray will do).
        let target = match self.camera.lens {
            Lens::Pinhole => lens + d,
            Lens::ThinLens { focus_distance, .. } => lens + d * (focus_distance / cos),
        };
        let film = self.camera.project(target)?;
        let inside = film.x >= self.crop_min.x
            && film.y >= self.crop_min.y
            && film.x < self.crop_max.x
            && film.y < self.crop_max.y;
        inside.then_some((cos, film))
    }

    /// Importance emitted from lens point `lens` along the unit direction `d`, and the film
    /// position it belongs to (`(0, None)` outside the crop window or behind the camera).
    pub fn we(&self, lens: Vec3, d: Vec3) -> (f32, Option<Vec2>) {
        match self.raster(lens, d) {
            Some((cos, film)) => {
                let c2 = cos * cos;
                (1.0 / (self.area * self.lens_area * c2 * c2), Some(film))
            }
            None => (0.0, None),
        }
    }

    /// `(pdf_pos, pdf_dir)` of generating the camera ray (`lens`, `d`): per lens area (1 for the
    /// pinhole) and per solid angle (0 outside the crop window).
    pub fn pdf_we(&self, lens: Vec3, d: Vec3) -> (f32, f32) {
        match self.raster(lens, d) {
            Some((cos, _)) => (1.0 / self.lens_area, 1.0 / (self.area * cos * cos * cos)),
            None => (0.0, 0.0),
        }
    }

    /// A lens point seen from `p` (uniform on the lens disk; the pinhole itself).
    pub fn sample_wi(&self, p: Vec3, u: Vec2) -> Option<ImportanceSample> {
        let lens = if self.lens_radius > 0.0 {
            let a = concentric_disk(u) * self.lens_radius;
            self.camera
                .to_world
                .transform_point3(Vec3::new(a.x, a.y, 0.0))
        } else {
            self.centre
        };
        self.connect(p, lens)
    }

    /// The connection of scene point `p` to the given lens point, with the density `sample_wi`
    /// would have given it.
    pub fn connect(&self, p: Vec3, lens: Vec3) -> Option<ImportanceSample> {
        let v = lens - p;
        let dist = v.length();
        if !(dist > 0.0) {
            return None;
        }
        let wi = v / dist;
        let (we, raster) = self.we(lens, -wi);
        let raster = raster?;
        let cos = (-wi).dot(self.forward);
        let pdf = dist * dist / (cos * self.lens_area);
        (we > 0.0 && pdf.is_finite()).then_some(ImportanceSample {
            wi,
            dist,
            lens,
            we,
            pdf,
            raster,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::look_at;
    use super::*;

    fn camera(lens: Lens) -> Camera {
        let m = look_at(Vec3::new(0.0, 0.0, -5.0), Vec3::ZERO, Vec3::Y);
        Camera {
            to_world: m,
            world_to_camera: m.inverse(),
            resolution: Vec2::new(40.0, 30.0),
            tan_half_fov_x: (30f32.to_radians()).tan(),
            aspect: 40.0 / 30.0,
            near_clip: 0.01,
            far_clip: 1e4,
            lens,
            analyser: None,
        }
    }

    fn crop() -> CropWindow {
        CropWindow {
            x: 5,
            y: 3,
            width: 20,
            height: 20,
        }
    }

    /// The camera-ray direction density integrates to 1 over the sphere (it is a density over the
    /// directions of the crop window), and We·cos integrates to the same 1/lens area.
    #[test]
    fn pdf_we_is_normalised_over_the_crop_window() {
        for lens in [
            Lens::Pinhole,
            Lens::ThinLens {
                aperture_radius: 0.1,
                focus_distance: 5.0,
            },
        ] {
            let imp = Importance::new(&camera(lens), &crop());
            let c = imp.centre();
            let n = 1_000_000u32;
            let (mut sum_pdf, mut sum_we) = (0.0f64, 0.0f64);
            for i in 0..n {
                // uniform sphere by a Fibonacci lattice (deterministic, well distributed)
                let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
                let phi = i as f64 * 2.399_963_229_728_653;
                let r = (1.0 - z * z).sqrt();
                let d = Vec3::new((r * phi.cos()) as f32, (r * phi.sin()) as f32, z as f32);
                let (_, pd) = imp.pdf_we(c, d);
                let (we, _) = imp.we(c, d);
                sum_pdf += pd as f64;
                sum_we += (we * d.dot(imp.forward())) as f64;
            }
            let sphere = 4.0 * std::f64::consts::PI / n as f64;
            assert!(
                (sum_pdf * sphere - 1.0).abs() < 2e-3,
                "{lens:?}: {}",
                sum_pdf * sphere
            );
            let want = 1.0 / imp.lens_area as f64;
            assert!((sum_we * sphere - want).abs() < 2e-3 * want, "{lens:?}");
        }
    }

    /// The film position of importance is where the camera ray through that position goes.
    #[test]
    fn raster_positions_invert_generate_ray() {
        for lens in [
            Lens::Pinhole,
            Lens::ThinLens {
                aperture_radius: 0.2,
                focus_distance: 4.0,
            },
        ] {
            let cam = camera(lens);
            let imp = Importance::new(&cam, &crop());
            for (film, u) in [
                (Vec2::new(10.5, 7.25), Vec2::new(0.3, 0.8)),
                (Vec2::new(24.9, 22.1), Vec2::new(0.9, 0.1)),
            ] {
                let r = cam.generate_ray(film, u);
                let (we, raster) = imp.we(r.o, r.d);
                assert!(we > 0.0);
                assert!((raster.unwrap() - film).length() < 1e-3, "{lens:?}");
            }
            // outside the crop window: no importance, no density
            let r = cam.generate_ray(Vec2::new(2.0, 2.0), Vec2::splat(0.5));
            assert_eq!(imp.we(r.o, r.d), (0.0, None));
            assert_eq!(imp.pdf_we(r.o, r.d), (0.0, 0.0));
        }
    }

    /// sample_wi's density matches the lens area and the importance is the one along the sampled
    /// direction.
    #[test]
    fn sample_wi_points_at_the_lens() {
        let cam = camera(Lens::ThinLens {
            aperture_radius: 0.2,
            focus_distance: 4.0,
        });
        let imp = Importance::new(&cam, &crop());
        let p = Vec3::new(0.1, 0.2, 1.0);
        let s = imp.sample_wi(p, Vec2::new(0.3, 0.6)).unwrap();
        assert!((p + s.wi * s.dist - s.lens).length() < 1e-4);
        let cos = (-s.wi).dot(imp.forward());
        let want = s.dist * s.dist / (cos * std::f32::consts::PI * 0.04);
        assert!((s.pdf - want).abs() < 1e-3 * want);
        assert_eq!(imp.we(s.lens, -s.wi).0, s.we);
        // a point behind the camera is not seen
        assert!(imp
            .sample_wi(Vec3::new(0.0, 0.0, -9.0), Vec2::splat(0.5))
            .is_none());
    }
}

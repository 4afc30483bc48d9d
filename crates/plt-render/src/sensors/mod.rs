//! Sensors (`<sensor>`): pinhole and thin-lens perspective cameras in Mitsuba 0.6's frame.
//!
//! ## Camera frame (Mitsuba 0.6)
//! Camera space looks down +z with +y up; `toWorld` maps it to the world. Mitsuba's `lookAt` builds
//! the camera's x axis as `up × dir`, which points to the viewer's *left*, and its perspective
//! projection maps camera +x to the *left* of the image (sample-space x = ½(1 − x/(z·tan(fov_x/2))))
//! and camera +y to the top. A renderer that maps camera +x to image right renders every Mitsuba scene
//! mirrored. Film coordinates are pixels of the full film, (0, 0) at the top-left corner, pixel
//! (i, j) covering [i, i+1) × [j, j+1).
//!
//! The plugin table [`SENSORS`] maps the XML type to its constructor; see [`perspective`] and
//! [`thinlens`] for the parameters.

pub mod importance;
pub mod perspective;
pub mod thinlens;

pub use importance::{Importance, ImportanceSample};

use glam::{Mat4, Vec2, Vec3};
use plt_geometry::RayDifferential;
use plt_xml::{Object, Result};

/// A camera ray: origin, unit direction and the valid parametric range (near and far clip planes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraRay {
    pub o: Vec3,
    pub d: Vec3,
    pub t_min: f32,
    pub t_max: f32,
}

/// The lens model of a [`Camera`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Lens {
    Pinhole,
    ThinLens {
        aperture_radius: f32,
        focus_distance: f32,
    },
}

/// A perspective camera (pinhole or thin lens) for a film of `resolution` pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    pub to_world: Mat4,
    pub world_to_camera: Mat4,
    /// The full film size in pixels (the crop window does not change the projection).
    pub resolution: Vec2,
    /// tan of half the horizontal field of view.
    pub tan_half_fov_x: f32,
    /// width / height.
    pub aspect: f32,
    pub near_clip: f32,
    pub far_clip: f32,
    pub lens: Lens,
    /// The analyser in front of the sensor (`polarizer`), used by `bdpt_plt`.
    pub analyser: Option<Analyser>,
}

/// An analyser in front of any sensor (the paper renderer's `polarizer`, `isPolarizer`,
/// `polarizerIntensity`): M = (1 − w)·I + w·M_P(θ) with the ideal linear polariser M_P at angle θ in
/// the image frame ([`Camera::image_frame`]). Classical light is unpolarised: it passes 1 − w/2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Analyser {
    /// θ (radians) and M_P(θ), prepared at load.
    pub polariser: plt_materials::wave::LinearAnalyser,
    /// w ∈ [0, 1].
    pub intensity: f64,
}

impl Analyser {
    /// Reads `polarizer` (degrees; its presence enables it), `isPolarizer` (default true) and
    /// `polarizerIntensity` (default 1) of a `<sensor>`.
    pub fn from_object(obj: &Object) -> Result<Option<Analyser>> {
        let p = &obj.props;
        let enabled = p.bool("isPolarizer", true)?;
        let w = p.float("polarizerIntensity", 1.0)?;
        let Some(theta) = p.float_opt("polarizer")? else {
            return Ok(None);
        };
        if !(0.0..=1.0).contains(&w) {
            let loc = p.get("polarizerIntensity").map(|q| q.location.clone());
            return Err(plt_xml::Error::at(
                loc.as_ref().unwrap_or(&obj.location),
                format!("polarizerIntensity must be in [0, 1], got {w}"),
            ));
        }
        Ok(enabled.then_some(Analyser {
            polariser: plt_materials::wave::LinearAnalyser::new(theta.to_radians()),
            intensity: w,
        }))
    }
}

type Constructor = fn(&Object, Vec2) -> Result<Camera>;

/// The plugin table: XML `type` → constructor (taking the film resolution).
pub const SENSORS: &[(&str, Constructor)] = &[
    ("perspective", perspective::build),
    ("thinlens", thinlens::build),
];

impl Camera {
    /// Builds the camera of a `<sensor>` for a film of `resolution` (full width, height) pixels.
    pub fn from_object(obj: &Object, resolution: Vec2) -> Result<Self> {
        plt_xml::plugins::constructor(SENSORS, obj)?(obj, resolution)
    }

    /// The image frame of light arriving along `travel` (world, unit, toward the sensor): x̂ = image
    /// right (the camera's −x), ŷ = image up (camera +y), projected onto the transverse plane of the
    /// ray, ẑ = `travel` (right-handed: angles from x̂ toward ŷ turn counter-clockwise as the viewer
    /// sees the image).
    pub fn image_frame(&self, travel: glam::DVec3) -> plt_beam::Frame {
        let right = (-self.to_world.x_axis.truncate()).as_dvec3();
        let z = travel.normalize();
        let x = (right - z * right.dot(z)).normalize();
        let x = if x.is_finite() {
            x
        } else {
            z.any_orthonormal_vector()
        };
        plt_beam::Frame {
            x,
            y: z.cross(x),
            z,
        }
    }

    /// The point on the z = 1 plane of camera space seen through film position `film` (pixels).
    #[inline]
    fn film_to_camera(&self, film: Vec2) -> Vec3 {
        let s = film / self.resolution;
        Vec3::new(
            (1.0 - 2.0 * s.x) * self.tan_half_fov_x,
            (1.0 - 2.0 * s.y) * self.tan_half_fov_x / self.aspect,
            1.0,
        )
    }

    /// The ray through film position `film` (pixels, full-film coordinates) using the lens sample
    /// `u_lens` ∈ [0, 1)² (ignored by the pinhole).
    pub fn generate_ray(&self, film: Vec2, u_lens: Vec2) -> CameraRay {
        let near_p = self.film_to_camera(film);
        let d_cam = near_p.normalize();
        let inv_z = 1.0 / d_cam.z;
        let (o_cam, d_cam) = match self.lens {
            Lens::Pinhole => (Vec3::ZERO, d_cam),
            Lens::ThinLens {
                aperture_radius,
                focus_distance,
            } => {
                let a = concentric_disk(u_lens) * aperture_radius;
                let o = Vec3::new(a.x, a.y, 0.0);
                let focus = near_p * focus_distance; // near_p has z = 1
                (o, (focus - o).normalize())
            }
        };
        let o = self.to_world.transform_point3(o_cam);
        let d = self.to_world.transform_vector3(d_cam);
        let len = d.length();
        CameraRay {
            o,
            d: d / len,
            t_min: self.near_clip * inv_z * len,
            t_max: self.far_clip * inv_z * len,
        }
    }

    /// The differentials of the camera ray through film position `film` that leaves the lens at
    /// `lens` (world space): the rays from the same lens point through the focus points of the
    /// film positions one pixel over in x and in y, with their offsets scaled by `scale`
    /// (Mitsuba 0.6 scales by `1/√spp`, `scaleDifferential`).
    pub fn differential(&self, film: Vec2, lens: Vec3, scale: f32) -> RayDifferential {
        let o_cam = self.world_to_camera.transform_point3(lens);
        let focus = match self.lens {
            Lens::Pinhole => 1.0,
            Lens::ThinLens { focus_distance, .. } => focus_distance,
        };
        let dir = |f: Vec2| {
            let d = self.film_to_camera(f) * focus - o_cam;
            self.to_world.transform_vector3(d).normalize()
        };
        let d = dir(film);
        let dx = dir(film + Vec2::X);
        let dy = dir(film + Vec2::Y);
        RayDifferential {
            rx_o: lens,
            rx_d: (d + (dx - d) * scale).normalize(),
            ry_o: lens,
            ry_d: (d + (dy - d) * scale).normalize(),
            scattered: false,
        }
    }

    /// The film position (pixels) where the pinhole projection of world point `p` lands, or `None`
    /// when `p` is behind the camera.
    pub fn project(&self, p: Vec3) -> Option<Vec2> {
        let c = self.world_to_camera.transform_point3(p);
        if c.z <= 0.0 {
            return None;
        }
        let x = c.x / (c.z * self.tan_half_fov_x);
        let y = c.y * self.aspect / (c.z * self.tan_half_fov_x);
        Some(Vec2::new(0.5 * (1.0 - x), 0.5 * (1.0 - y)) * self.resolution)
    }
}

/// Shirley–Chiu concentric mapping of [0, 1)² onto the unit disk.
pub fn concentric_disk(u: Vec2) -> Vec2 {
    let o = 2.0 * u - Vec2::ONE;
    if o.x == 0.0 && o.y == 0.0 {
        return Vec2::ZERO;
    }
    let (r, theta) = if o.x.abs() > o.y.abs() {
        (o.x, std::f32::consts::FRAC_PI_4 * (o.y / o.x))
    } else {
        (
            o.y,
            std::f32::consts::FRAC_PI_2 - std::f32::consts::FRAC_PI_4 * (o.x / o.y),
        )
    };
    r * Vec2::new(theta.cos(), theta.sin())
}

/// Mitsuba 0.6's `lookAt`: camera x = normalize(up × dir) (the viewer's left), y = dir × x, z = dir.
pub fn look_at(origin: Vec3, target: Vec3, up: Vec3) -> Mat4 {
    let dir = (target - origin).normalize();
    let left = up.cross(dir).normalize();
    let new_up = dir.cross(left);
    Mat4::from_cols(
        left.extend(0.0),
        new_up.extend(0.0),
        dir.extend(0.0),
        origin.extend(1.0),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera(to_world: Mat4, fov_x_deg: f32, res: Vec2) -> Camera {
        Camera {
            to_world,
            world_to_camera: to_world.inverse(),
            resolution: res,
            tan_half_fov_x: (fov_x_deg.to_radians() * 0.5).tan(),
            aspect: res.x / res.y,
            near_clip: 0.01,
            far_clip: 1e4,
            lens: Lens::Pinhole,
            analyser: None,
        }
    }

    /// The mitsuba-cbox camera: looking down +z from (278, 273, −800), up +y, 39.3077° on the smaller
    /// axis of a 512² film. Mitsuba renders the red wall (x ≈ 550) on the LEFT: a world point with
    /// larger x than the camera must land at a smaller pixel x, and a higher point at a smaller pixel y.
    #[test]
    fn cbox_projection_matches_mitsuba() {
        let m = look_at(
            Vec3::new(278.0, 273.0, -800.0),
            Vec3::new(278.0, 273.0, -799.0),
            Vec3::Y,
        );
        let cam = camera(m, 39.3077, Vec2::new(512.0, 512.0));
        let centre = cam.project(Vec3::new(278.0, 273.0, 0.0)).unwrap();
        assert!((centre - Vec2::splat(256.0)).length() < 1e-3, "{centre}");
        // A point 800 units ahead and tan(fov/2)·800 to the +x side lies on the left image border.
        let t = (39.3077f32.to_radians() * 0.5).tan();
        let left = cam
            .project(Vec3::new(278.0 + t * 800.0, 273.0, 0.0))
            .unwrap();
        assert!((left - Vec2::new(0.0, 256.0)).length() < 1e-2, "{left}");
        let top = cam
            .project(Vec3::new(278.0, 273.0 + t * 800.0, 0.0))
            .unwrap();
        assert!((top - Vec2::new(256.0, 0.0)).length() < 1e-2, "{top}");
        // The red wall of the Cornell box (x = 550) is on the left half of the image.
        let red = cam.project(Vec3::new(550.0, 273.0, 280.0)).unwrap();
        assert!(red.x < 256.0, "{red}");
        assert!(cam.project(Vec3::new(278.0, 273.0, -900.0)).is_none());
    }

    /// The bitterli-cornell-box camera matrix (`-1 0 0 0  0 1 0 1  0 0 -1 6.8`) looks down −z; its
    /// camera +x is world −x, so a point at world −x appears on the image's left: Bitterli's red
    /// (left) wall is at x = −1.
    #[test]
    fn matrix_camera_left_is_camera_plus_x() {
        let m = Mat4::from_cols_array(&[
            -1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 1.0, 6.8, 1.0,
        ]);
        let cam = camera(m, 19.5, Vec2::new(64.0, 64.0));
        let p = cam.project(Vec3::new(-0.5, 1.0, 0.0)).unwrap();
        assert!(p.x < 32.0, "{p}");
        assert!((p.y - 32.0).abs() < 1e-3);
    }

    /// generate_ray is the inverse of project: the ray through a film position passes through every
    /// world point that projects there; non-square films keep square pixels.
    #[test]
    fn rays_invert_projection() {
        let m = look_at(Vec3::new(1.0, 2.0, 3.0), Vec3::new(0.0, 0.5, -1.0), Vec3::Y);
        let cam = camera(m, 60.0, Vec2::new(40.0, 30.0));
        for film in [
            Vec2::new(0.5, 0.5),
            Vec2::new(37.2, 11.9),
            Vec2::new(20.0, 29.5),
        ] {
            let r = cam.generate_ray(film, Vec2::ZERO);
            assert!((r.d.length() - 1.0).abs() < 1e-5);
            let back = cam.project(r.o + r.d * 5.0).unwrap();
            assert!((back - film).length() < 1e-3, "{film} -> {back}");
        }
        // Square pixels: equal angular steps along x and y near the centre.
        let a = cam.generate_ray(Vec2::new(20.0, 15.0), Vec2::ZERO).d;
        let bx = cam.generate_ray(Vec2::new(21.0, 15.0), Vec2::ZERO).d;
        let by = cam.generate_ray(Vec2::new(20.0, 16.0), Vec2::ZERO).d;
        assert!((a.angle_between(bx) - a.angle_between(by)).abs() < 1e-5);
    }

    /// A thin lens focuses: rays through the same film position with different lens samples meet at
    /// the focus distance (along the camera axis).
    #[test]
    fn thin_lens_focuses() {
        let mut cam = camera(Mat4::IDENTITY, 40.0, Vec2::new(32.0, 32.0));
        cam.lens = Lens::ThinLens {
            aperture_radius: 0.2,
            focus_distance: 3.0,
        };
        let film = Vec2::new(10.0, 20.0);
        let a = cam.generate_ray(film, Vec2::new(0.1, 0.9));
        let b = cam.generate_ray(film, Vec2::new(0.8, 0.3));
        assert!((a.o - b.o).length() > 0.05);
        let pa = a.o + a.d * ((3.0 - a.o.z) / a.d.z);
        let pb = b.o + b.d * ((3.0 - b.o.z) / b.d.z);
        assert!((pa - pb).length() < 1e-4, "{pa} {pb}");
    }
}

//! Ray differentials (Igehy 1999; pbrt-v4 §10.1): the rays through the neighbouring pixels in
//! x and y, carried with a ray so that a surface hit knows its pixel footprint, `∂p/∂x`,
//! `∂p/∂y`, and from them the uv footprint `∂uv/∂x`, `∂uv/∂y` that texture filtering needs.
//!
//! * At a hit, the offset rays are intersected with the tangent plane (geometric normal) and the
//!   uv derivatives solved from `∂p/∂x = ∂p/∂u ∂u/∂x + ∂p/∂v ∂v/∂x` by least squares
//!   ([`RayDifferential::footprint`], pbrt-v4's `ComputeDifferentials`).
//! * Through a specular reflection or refraction the differentials follow the mirrored or
//!   refracted offset directions (pbrt-v4's `SpawnRay` for specular lobes, with the curvature
//!   terms `∂n/∂x` taken as 0: exact for planes, an approximation on curved surfaces); through a
//!   pass-through (`null`) they continue unchanged.
//! * After a diffuse or glossy bounce the scattered ray is a sample of a wide lobe, not of a
//!   pixel: it gets a wide footprint, a cone of half-angle [`SCATTERED_SPREAD_RAD`] around it,
//!   starting from the footprint at the bounce. Textures seen there are filtered over a large
//!   area, which suits an integrand that the lobe blurs anyway; such a ray and the footprints it
//!   leads to (through later specular bounces too) are marked `scattered`, so that a texture can
//!   use a cheaper filter there than for a pixel's footprint (EWA falls back to trilinear).

use crate::ray::Hit;
use glam::{Vec2, Vec3};

/// Half-angle (radians) of the footprint cone of a ray scattered by a diffuse or glossy lobe.
pub const SCATTERED_SPREAD_RAD: f32 = 0.1;

/// The neighbouring rays (origin, unit direction) one pixel over in x and in y.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayDifferential {
    pub rx_o: Vec3,
    pub rx_d: Vec3,
    pub ry_o: Vec3,
    pub ry_d: Vec3,
    /// The ray has left a diffuse or glossy lobe: the offsets are its cone, not a pixel's.
    pub scattered: bool,
}

/// A hit's pixel footprint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Footprint {
    pub dpdx: Vec3,
    pub dpdy: Vec3,
    pub duv_dx: Vec2,
    pub duv_dy: Vec2,
    /// The footprint of a [`RayDifferential::scattered`] ray.
    pub scattered: bool,
}

/// How the sampled direction left the surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Scatter {
    /// Specular reflection.
    Reflect,
    /// Specular refraction with relative index `eta` (ηₜ/ηᵢ).
    Refract { eta: f32 },
    /// Straight through (`null`, the transparent part of `mask`).
    Pass,
    /// A diffuse or glossy lobe.
    Wide,
}

impl RayDifferential {
    /// The footprint at `hit` of a ray with these differentials; zero when an offset ray is
    /// parallel to the tangent plane or the result is not finite.
    pub fn footprint(&self, hit: &Hit) -> Footprint {
        let n = hit.ng;
        let (ndx, ndy) = (n.dot(self.rx_d), n.dot(self.ry_d));
        if ndx == 0.0 || ndy == 0.0 {
            return Footprint::ZERO;
        }
        let d = n.dot(hit.p);
        let tx = (d - n.dot(self.rx_o)) / ndx;
        let ty = (d - n.dot(self.ry_o)) / ndy;
        let dpdx = self.rx_o + self.rx_d * tx - hit.p;
        let dpdy = self.ry_o + self.ry_d * ty - hit.p;
        if !(dpdx.is_finite() && dpdy.is_finite()) {
            return Footprint::ZERO;
        }
        Footprint {
            scattered: self.scattered,
            ..Footprint::from_dp(hit, dpdx, dpdy)
        }
    }
}

impl Footprint {
    pub const ZERO: Footprint = Footprint {
        dpdx: Vec3::ZERO,
        dpdy: Vec3::ZERO,
        duv_dx: Vec2::ZERO,
        duv_dy: Vec2::ZERO,
        scattered: false,
    };

    /// The uv derivatives of position derivatives on the surface (least squares over ∂p/∂u,
    /// ∂p/∂v; 0 for a degenerate parameterisation), clamped to ±10⁸ as pbrt.
    pub fn from_dp(hit: &Hit, dpdx: Vec3, dpdy: Vec3) -> Footprint {
        let (a00, a01, a11) = (
            hit.dpdu.dot(hit.dpdu),
            hit.dpdu.dot(hit.dpdv),
            hit.dpdv.dot(hit.dpdv),
        );
        let inv_det = 1.0 / (a00 * a11 - a01 * a01);
        let inv_det = if inv_det.is_finite() { inv_det } else { 0.0 };
        let solve = |dp: Vec3| {
            let (b0, b1) = (hit.dpdu.dot(dp), hit.dpdv.dot(dp));
            let du = (a11 * b0 - a01 * b1) * inv_det;
            let dv = (a00 * b1 - a01 * b0) * inv_det;
            let c = |x: f32| {
                if x.is_finite() {
                    x.clamp(-1e8, 1e8)
                } else {
                    0.0
                }
            };
            Vec2::new(c(du), c(dv))
        };
        Footprint {
            dpdx,
            dpdy,
            duv_dx: solve(dpdx),
            duv_dy: solve(dpdy),
            scattered: false,
        }
    }

    /// The differentials of the ray leaving `hit` in unit direction `wo`, the ray having
    /// arrived with differentials `incoming` from unit direction `wi` (pointing back along it),
    /// with shading normal `n`.
    pub fn spawn(
        &self,
        hit: &Hit,
        incoming: &RayDifferential,
        wi: Vec3,
        wo: Vec3,
        scatter: Scatter,
    ) -> RayDifferential {
        let (rx_o, ry_o) = (hit.p + self.dpdx, hit.p + self.dpdy);
        let n = hit.ns;
        let (dwidx, dwidy) = (-incoming.rx_d - wi, -incoming.ry_d - wi);
        let (rx_d, ry_d) = match scatter {
            Scatter::Pass => (incoming.rx_d, incoming.ry_d),
            Scatter::Reflect => (
                wo - dwidx + 2.0 * dwidx.dot(n) * n,
                wo - dwidy + 2.0 * dwidy.dot(n) * n,
            ),
            Scatter::Refract { eta } => {
                // wo = −wi/η + (wi·n/η − cos θₜ) n with n on wi's side and
                // cos θₜ = √(1 − (1 − (wi·n)²)/η²); differentiate in wi.
                let n = if wi.dot(n) < 0.0 { -n } else { n };
                let cos_i = wi.dot(n);
                let cos_t = wo.dot(n).abs().max(1e-6);
                let dmu = |dwi: Vec3| dwi.dot(n) * (1.0 / eta - cos_i / (eta * eta * cos_t));
                (
                    wo - dwidx / eta + dmu(dwidx) * n,
                    wo - dwidy / eta + dmu(dwidy) * n,
                )
            }
            Scatter::Wide => {
                let (t, b) = orthonormal(wo);
                let s = SCATTERED_SPREAD_RAD.tan();
                (wo + t * s, wo + b * s)
            }
        };
        let rx_d = rx_d.normalize_or_zero();
        let ry_d = ry_d.normalize_or_zero();
        RayDifferential {
            rx_o,
            rx_d: if rx_d == Vec3::ZERO { wo } else { rx_d },
            ry_o,
            ry_d: if ry_d == Vec3::ZERO { wo } else { ry_d },
            scattered: incoming.scattered || scatter == Scatter::Wide,
        }
    }
}

/// Two unit vectors completing `w` (unit) to an orthonormal basis (Duff et al. 2017).
fn orthonormal(w: Vec3) -> (Vec3, Vec3) {
    let sign = 1.0f32.copysign(w.z);
    let a = -1.0 / (sign + w.z);
    let b = w.x * w.y * a;
    (
        Vec3::new(1.0 + sign * w.x * w.x * a, sign * b, -sign * w.x),
        Vec3::new(b, sign + w.y * w.y * a, -w.y),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A hit on the plane z = 0 with uv = (x, y) / 2 (∂p/∂u = 2x̂, ∂p/∂v = 2ŷ).
    fn plane_hit(p: Vec3) -> Hit {
        Hit {
            t: 1.0,
            p,
            p_error: Vec3::ZERO,
            ng: Vec3::Z,
            ns: Vec3::Z,
            uv: Vec2::new(p.x, p.y) / 2.0,
            dpdu: Vec3::X * 2.0,
            dpdv: Vec3::Y * 2.0,
            shape: 0,
            prim: 0,
            instance: crate::ray::NO_INSTANCE,
        }
    }

    #[test]
    fn footprint_of_a_head_on_ray_is_the_offset_over_the_parameterisation() {
        let d = RayDifferential {
            rx_o: Vec3::new(0.1, 0.0, 5.0),
            rx_d: -Vec3::Z,
            ry_o: Vec3::new(0.0, 0.3, 5.0),
            ry_d: -Vec3::Z,
            scattered: false,
        };
        let f = d.footprint(&plane_hit(Vec3::ZERO));
        assert!((f.dpdx - Vec3::new(0.1, 0.0, 0.0)).length() < 1e-6);
        assert!((f.duv_dx - Vec2::new(0.05, 0.0)).length() < 1e-6);
        assert!((f.duv_dy - Vec2::new(0.0, 0.15)).length() < 1e-6);
    }

    #[test]
    fn grazing_rays_stretch_the_footprint_by_one_over_cosine() {
        // a pinhole at height 1 looking at the plane 45° down; direction offsets of δ radians
        let o = Vec3::new(0.0, -1.0, 1.0);
        let dir = Vec3::new(0.0, 1.0, -1.0).normalize();
        let delta = 1e-3;
        let up = Vec3::new(0.0, 1.0, 1.0).normalize();
        let d = RayDifferential {
            rx_o: o,
            rx_d: (dir + Vec3::X * delta).normalize(),
            ry_o: o,
            ry_d: (dir + up * delta).normalize(),
            scattered: false,
        };
        let f = d.footprint(&plane_hit(Vec3::ZERO));
        let dist = 2f32.sqrt();
        // x: perpendicular to the view plane, width dist·δ; y: stretched by 1/cos 45°
        assert!((f.dpdx.length() - dist * delta).abs() < 1e-5);
        assert!((f.dpdy.length() - dist * delta * 2f32.sqrt()).abs() < 1e-4);
    }

    #[test]
    fn mirror_reflection_keeps_the_spread_and_a_plane_mirror_is_a_mirror_image() {
        let hit = plane_hit(Vec3::ZERO);
        let wi = Vec3::new(0.0, -1.0, 1.0).normalize(); // towards the viewer
        let delta = 1e-3;
        let incoming = RayDifferential {
            rx_o: Vec3::ZERO,
            rx_d: (-wi + Vec3::X * delta).normalize(),
            ry_o: Vec3::ZERO,
            ry_d: -wi,
            scattered: false,
        };
        let wo = Vec3::new(0.0, 1.0, 1.0).normalize();
        let out = Footprint::ZERO.spawn(&hit, &incoming, wi, wo, Scatter::Reflect);
        // the x offset direction mirrors in z, keeps its x component
        let expect = Vec3::new(delta, 1.0 / 2f32.sqrt(), 1.0 / 2f32.sqrt()).normalize();
        assert!((out.rx_d - expect).length() < 1e-5, "{:?}", out.rx_d);
        assert!((out.ry_d - wo).length() < 1e-6);
    }

    #[test]
    fn refraction_differential_matches_finite_differences_of_snell() {
        let n = Vec3::Z;
        let eta = 1.5f32;
        let refract = |wi: Vec3| {
            let c = wi.dot(n);
            let s2 = (1.0 - c * c) / (eta * eta);
            -wi / eta + (c / eta - (1.0 - s2).sqrt()) * n
        };
        let wi = Vec3::new(0.3, 0.2, 0.9).normalize();
        let h = 1e-3;
        let wi_x = (wi + Vec3::X * h).normalize();
        let hit = plane_hit(Vec3::ZERO);
        let incoming = RayDifferential {
            rx_o: Vec3::ZERO,
            rx_d: -wi_x,
            ry_o: Vec3::ZERO,
            ry_d: -wi,
            scattered: false,
        };
        let wo = refract(wi);
        let out = Footprint::ZERO.spawn(&hit, &incoming, wi, wo, Scatter::Refract { eta });
        let expect = refract(wi_x);
        // first-order accurate: error O(h²)
        assert!(
            (out.rx_d - expect).length() < 1e-5,
            "{:?} vs {expect:?}",
            out.rx_d
        );
    }

    #[test]
    fn a_scattered_ray_spreads_by_the_wide_cone() {
        let hit = plane_hit(Vec3::ZERO);
        let wo = Vec3::new(0.2, 0.1, 0.97).normalize();
        let incoming = RayDifferential {
            rx_o: Vec3::ZERO,
            rx_d: -Vec3::Z,
            ry_o: Vec3::ZERO,
            ry_d: -Vec3::Z,
            scattered: false,
        };
        let out = Footprint::ZERO.spawn(&hit, &incoming, Vec3::Z, wo, Scatter::Wide);
        let angle = out.rx_d.dot(wo).acos();
        assert!((angle - SCATTERED_SPREAD_RAD).abs() < 1e-4);
        assert!(out.rx_d.dot(out.ry_d) < wo.dot(wo));
        // marked scattered, and so is everything after it (a mirror, a pass-through, its hits)
        assert!(out.scattered && !incoming.scattered);
        let mirrored = Footprint::ZERO.spawn(&hit, &out, Vec3::Z, wo, Scatter::Reflect);
        let passed = Footprint::ZERO.spawn(&hit, &out, Vec3::Z, wo, Scatter::Pass);
        assert!(mirrored.scattered && passed.scattered);
        let far = plane_hit(Vec3::new(0.0, 0.0, -1.0));
        assert!(out.footprint(&far).scattered);
        // a pixel's differentials stay a pixel's through specular bounces
        let specular = Footprint::ZERO.spawn(&hit, &incoming, Vec3::Z, wo, Scatter::Reflect);
        assert!(!specular.scattered && !incoming.footprint(&far).scattered);
    }
}

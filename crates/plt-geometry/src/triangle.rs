//! Watertight ray/triangle intersection (Woop, Benthin, Wald, "Watertight Ray/Triangle
//! Intersection", JCGT 2(1), 2013), with pbrt-v4's conservative lower bound on `t`.
//!
//! The ray is sheared so that it points along +z; the edge functions are then evaluated in 2D on
//! the same rounded vertex coordinates by every triangle sharing an edge, so a ray through a shared
//! edge or vertex hits at least one of the neighbours (never falls through a crack). Edge functions
//! that round to exactly zero are recomputed in double precision (§3 of the paper).
//!
//! The axis permutation (kx, ky, kz) is per ray; indexing vertex coordinates by it at run time
//! compiled to a branch chain and a stack spill per access (12 per triangle). The test is therefore
//! monomorphised over the six permutations and a ray dispatches once per triangle on its
//! permutation: the same operations in the same order, so the same bits.

use glam::Vec3;

/// The per-ray shear constants of Woop et al. (their Figure 1), computed once per ray.
#[derive(Clone, Copy, Debug)]
pub struct WatertightRay {
    pub o: Vec3,
    /// The permutation: 2 kz + (kx, ky swapped because d[kz] < 0).
    perm: u8,
    sx: f32,
    sy: f32,
    sz: f32,
}

/// A triangle hit: `t` and the barycentric weights of `p0`, `p1`, `p2` (summing to 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriHit {
    pub t: f32,
    pub b: [f32; 3],
}

impl WatertightRay {
    /// The constants of the ray `o + t d`. Branch-free: the axes are chosen by comparisons and
    /// the components picked by selects, not by indexing `d` at run time (which spilled `d` to
    /// the stack: 83 instructions a ray, now 30); the same axes (ties to the later axis, as Woop
    /// et al.'s `max_dim`) and the same divisions. Not inlined: in the traversal loop, the
    /// constants then stay together in memory behind one pointer instead of taking registers
    /// from the triangle test (inlined, each test took 27 instructions more).
    #[inline(never)]
    pub fn new(o: Vec3, d: Vec3) -> Self {
        Self::new_inlined(o, d)
    }

    /// [`WatertightRay::new`], inlined.
    #[inline(always)]
    pub(crate) fn new_inlined(o: Vec3, d: Vec3) -> Self {
        let a = d.abs();
        // kz: x if it beats y and z, else y if it beats z, else z.
        let x_over_y = a.x > a.y;
        let x_wins = x_over_y && a.x > a.z;
        let y_wins = !x_over_y && a.y > a.z;
        // (d[kx], d[ky], d[kz]) for kx = kz + 1, ky = kz + 2 (mod 3).
        let (dx, dy, dz) = if x_wins {
            (d.y, d.z, d.x)
        } else if y_wins {
            (d.z, d.x, d.y)
        } else {
            (d.x, d.y, d.z)
        };
        let kz = if x_wins {
            0
        } else if y_wins {
            1
        } else {
            2
        };
        let swapped = dz < 0.0;
        let (dx, dy) = if swapped { (dy, dx) } else { (dx, dy) };
        WatertightRay {
            o,
            perm: 2 * kz + swapped as u8,
            sx: dx / dz,
            sy: dy / dz,
            sz: 1.0 / dz,
        }
    }

    /// The textbook form of [`WatertightRay::new`] (run-time axis indices), which it must equal.
    #[cfg(test)]
    fn new_indexed(o: Vec3, d: Vec3) -> Self {
        let a = d.abs();
        let kz = if a.x > a.y {
            if a.x > a.z {
                0
            } else {
                2
            }
        } else if a.y > a.z {
            1
        } else {
            2
        };
        let mut kx = (kz + 1) % 3;
        let mut ky = (kx + 1) % 3;
        let swapped = d[kz] < 0.0;
        if swapped {
            std::mem::swap(&mut kx, &mut ky);
        }
        WatertightRay {
            o,
            perm: 2 * kz as u8 + swapped as u8,
            sx: d[kx] / d[kz],
            sy: d[ky] / d[kz],
            sz: 1.0 / d[kz],
        }
    }

    /// Intersects the triangle (p0, p1, p2) for `t ∈ (0, t_max)`; both sides count.
    #[inline(always)]
    pub fn intersect(&self, p0: Vec3, p1: Vec3, p2: Vec3, t_max: f32) -> Option<TriHit> {
        match self.perm {
            0 => self.intersect_k::<1, 2, 0>(p0, p1, p2, t_max),
            1 => self.intersect_k::<2, 1, 0>(p0, p1, p2, t_max),
            2 => self.intersect_k::<2, 0, 1>(p0, p1, p2, t_max),
            3 => self.intersect_k::<0, 2, 1>(p0, p1, p2, t_max),
            4 => self.intersect_k::<0, 1, 2>(p0, p1, p2, t_max),
            _ => self.intersect_k::<1, 0, 2>(p0, p1, p2, t_max),
        }
    }

    /// [`WatertightRay::intersect`] for the permutation (KX, KY, KZ) of this ray.
    #[inline(always)]
    fn intersect_k<const KX: usize, const KY: usize, const KZ: usize>(
        &self,
        p0: Vec3,
        p1: Vec3,
        p2: Vec3,
        t_max: f32,
    ) -> Option<TriHit> {
        let (kx, ky, kz) = (KX, KY, KZ);
        let a = p0 - self.o;
        let b = p1 - self.o;
        let c = p2 - self.o;
        let ax = a[kx] - self.sx * a[kz];
        let ay = a[ky] - self.sy * a[kz];
        let bx = b[kx] - self.sx * b[kz];
        let by = b[ky] - self.sy * b[kz];
        let cx = c[kx] - self.sx * c[kz];
        let cy = c[ky] - self.sy * c[kz];
        let mut u = cx * by - cy * bx;
        let mut v = ax * cy - ay * cx;
        let mut w = bx * ay - by * ax;
        if u == 0.0 || v == 0.0 || w == 0.0 {
            let (ax, ay, bx, by, cx, cy) = (
                ax as f64, ay as f64, bx as f64, by as f64, cx as f64, cy as f64,
            );
            u = (cx * by - cy * bx) as f32;
            v = (ax * cy - ay * cx) as f32;
            w = (bx * ay - by * ax) as f32;
        }
        if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
            return None;
        }
        let det = u + v + w;
        if det == 0.0 {
            return None;
        }
        let az = self.sz * a[kz];
        let bz = self.sz * b[kz];
        let cz = self.sz * c[kz];
        let t_scaled = u * az + v * bz + w * cz;
        if det < 0.0 && (t_scaled >= 0.0 || t_scaled < t_max * det) {
            return None;
        }
        if det > 0.0 && (t_scaled <= 0.0 || t_scaled > t_max * det) {
            return None;
        }
        let inv_det = 1.0 / det;
        let t = t_scaled * inv_det;
        // pbrt-v4 (§6.8.4, "Conservative Ray–Triangle t Tests"): reject t that is not provably > 0.
        let max_zt = az.abs().max(bz.abs()).max(cz.abs());
        let delta_z = crate::ray::gamma(3) * max_zt;
        let max_xt = ax.abs().max(bx.abs()).max(cx.abs());
        let max_yt = ay.abs().max(by.abs()).max(cy.abs());
        let delta_x = crate::ray::gamma(5) * (max_xt + max_zt);
        let delta_y = crate::ray::gamma(5) * (max_yt + max_zt);
        let delta_e =
            2.0 * (crate::ray::gamma(2) * max_xt * max_yt + delta_y * max_xt + delta_x * max_yt);
        let max_e = u.abs().max(v.abs()).max(w.abs());
        let delta_t = 3.0
            * (crate::ray::gamma(3) * max_e * max_zt + delta_e * max_zt + delta_z * max_e)
            * inv_det.abs();
        if !(t > delta_t && t < t_max) {
            return None;
        }
        Some(TriHit {
            t,
            b: [u * inv_det, v * inv_det, w * inv_det],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The branch-free constants are the indexed ones, bit for bit, for directions of every
    /// octant, with ties between axes, zeros of both signs, NaN and infinities.
    #[test]
    fn ray_constants_equal_the_indexed_form() {
        let bits = |r: WatertightRay| (r.perm, r.sx.to_bits(), r.sy.to_bits(), r.sz.to_bits());
        let values = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            -2.0,
            1e-30,
            3e38,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
        ];
        let mut n = 0;
        for &x in &values {
            for &y in &values {
                for &z in &values {
                    let d = Vec3::new(x, y, z);
                    let (a, b) = (
                        WatertightRay::new(Vec3::ONE, d),
                        WatertightRay::new_indexed(Vec3::ONE, d),
                    );
                    assert_eq!(bits(a), bits(b), "{d}");
                    n += 1;
                }
            }
        }
        let mut s = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..100_000 {
            let mut c = || {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((s >> 40) as f32 / (1u64 << 23) as f32) - 1.0
            };
            let d = Vec3::new(c(), c(), c());
            let (a, b) = (
                WatertightRay::new(Vec3::ZERO, d),
                WatertightRay::new_indexed(Vec3::ZERO, d),
            );
            assert_eq!(bits(a), bits(b), "{d}");
            n += 1;
        }
        assert!(n > 100_000);
    }

    #[test]
    fn barycentrics_reproduce_the_hit_point() {
        let (p0, p1, p2) = (
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(0.0, 3.0, 0.5),
        );
        let o = Vec3::new(0.4, 0.9, 5.0);
        let d = Vec3::new(0.05, -0.1, -1.0);
        let h = WatertightRay::new(o, d)
            .intersect(p0, p1, p2, f32::INFINITY)
            .unwrap();
        let p = p0 * h.b[0] + p1 * h.b[1] + p2 * h.b[2];
        // Both are single-precision evaluations of the same point: agree to a few ulps of |p| ~ 5.
        assert!(
            (p - (o + d * h.t)).length() < 1e-5,
            "{p} vs {}",
            o + d * h.t
        );
        assert!((h.b.iter().sum::<f32>() - 1.0).abs() < 1e-6);
        // Back side and t_max.
        assert!(WatertightRay::new(Vec3::new(0.4, 0.9, -5.0), -d)
            .intersect(p0, p1, p2, f32::INFINITY)
            .is_some());
        assert!(WatertightRay::new(o, d)
            .intersect(p0, p1, p2, h.t * 0.99)
            .is_none());
        // Every axis permutation (dominant axis and its sign) gives the same hit.
        let c = (p0 + p1 + p2) / 3.0;
        for d in [Vec3::X, Vec3::Y, Vec3::Z]
            .into_iter()
            .flat_map(|a| [a, -a])
        {
            let d = d + Vec3::new(0.01, 0.02, 0.03);
            let (q0, q1, q2) = (p0 - c, p1 - c, p2 - c);
            // The triangle turned to face the ray: its normal along d.
            let rot = glam::Quat::from_rotation_arc(Vec3::Z, d.normalize());
            let (q0, q1, q2) = (rot * q0, rot * q1, rot * q2);
            let h = WatertightRay::new(-3.0 * d, d)
                .intersect(q0, q1, q2, f32::INFINITY)
                .expect("a head-on ray hits");
            assert!((h.t - 3.0).abs() < 1e-4, "{d}: t = {}", h.t);
        }
        // Behind the origin.
        assert!(WatertightRay::new(o, -d)
            .intersect(p0, p1, p2, f32::INFINITY)
            .is_none());
    }
}

//! The cells of the χ² test: a (θ, φ) grid over the whole sphere, in a frame of its own.
//!
//! By default the frame is the shading frame and the θ rings are uniform in `[0, π]` (the
//! horizon is a ring boundary for an even ring count). A lobe that a pilot run shows to be
//! concentrated (99 % of its samples within 45° of their mean direction) gets a grid centred on
//! that direction with rings at the pilot's angular quantiles, so that a narrow lobe is spread
//! over all the cells instead of falling into one or two of the default grid. The pilot samples
//! are drawn with their own seed, so the grid does not depend on the data it tests.

use super::quadrature::Rect;
use glam::{DVec3, Vec3};
use std::f64::consts::{FRAC_PI_4, PI, TAU};

/// A spherical grid: `theta_edges.len() − 1` rings around the frame's `z` axis, each cut into
/// `n_phi` equal sectors.
#[derive(Clone, Debug)]
pub struct SphereGrid {
    /// The grid's `x`, `y`, `z` axes in the shading frame.
    axes: [DVec3; 3],
    theta_edges: Vec<f64>,
    n_phi: usize,
    /// Centred on a lobe (rather than the shading normal).
    pub zoomed: bool,
}

impl SphereGrid {
    /// `n_theta` uniform rings in `[0, π]` around the shading normal.
    pub fn uniform(n_theta: usize, n_phi: usize) -> Self {
        let n_theta = n_theta.max(1);
        SphereGrid {
            axes: [DVec3::X, DVec3::Y, DVec3::Z],
            theta_edges: (0..=n_theta)
                .map(|i| PI * i as f64 / n_theta as f64)
                .collect(),
            n_phi: n_phi.max(1),
            zoomed: false,
        }
    }

    /// The default grid, or one centred on the pilot directions when they are concentrated:
    /// `n_theta` rings of equal pilot probability (fewer if quantiles coincide), the outermost
    /// cut into rings of doubling width.
    pub fn from_pilot(pilot: &[Vec3], n_theta: usize, n_phi: usize) -> Self {
        let uniform = Self::uniform(n_theta, n_phi);
        if pilot.len() < 1000 || n_theta < 2 {
            return uniform;
        }
        let sum: DVec3 = pilot.iter().map(|d| d.as_dvec3()).sum();
        if sum.length() < 1e-3 * pilot.len() as f64 {
            return uniform;
        }
        let m = sum.normalize();
        let mut angles: Vec<f64> = pilot.iter().map(|d| angle(m, d.as_dvec3())).collect();
        angles.sort_by(f64::total_cmp);
        let quantile = |q: f64| angles[((q * angles.len() as f64) as usize).min(angles.len() - 1)];
        if quantile(0.99) >= FRAC_PI_4 {
            return uniform;
        }
        let mut edges = vec![0.0];
        for i in 1..n_theta {
            let e = quantile(i as f64 / n_theta as f64);
            if e > *edges.last().expect("nonempty") * (1.0 + 1e-9) + 1e-12 {
                edges.push(e);
            }
        }
        // Beyond the last quantile, rings of doubling width up to π: the lobe's tail stays in
        // cells of its own size, where the cubature sees it, instead of one ring reaching to π.
        let mut e = 2.0 * *edges.last().expect("nonempty");
        while e < 0.75 * PI {
            edges.push(e);
            e *= 2.0;
        }
        edges.push(PI);
        if edges.len() < 3 {
            return uniform;
        }
        SphereGrid {
            axes: orthonormal_basis(m),
            theta_edges: edges,
            n_phi: n_phi.max(1),
            zoomed: true,
        }
    }

    pub fn cells(&self) -> usize {
        (self.theta_edges.len() - 1) * self.n_phi
    }

    /// `(θ, φ)` of a direction in the grid's frame, `θ ∈ [0, π]`, `φ ∈ [0, 2π)`.
    pub fn coords(&self, d: Vec3) -> [f64; 2] {
        let d = d.as_dvec3();
        let (x, y, z) = (
            d.dot(self.axes[0]),
            d.dot(self.axes[1]),
            d.dot(self.axes[2]),
        );
        let theta = (x * x + y * y).sqrt().atan2(z);
        let mut phi = y.atan2(x);
        if phi < 0.0 {
            phi += TAU;
        }
        if phi >= TAU {
            phi = 0.0;
        }
        [theta, phi]
    }

    /// The cell holding grid coordinates `c` (from [`SphereGrid::coords`]).
    pub fn cell_of(&self, c: [f64; 2]) -> usize {
        let rings = self.theta_edges.len() - 1;
        let ring = self.theta_edges[1..rings].partition_point(|&e| e <= c[0]);
        let sector = ((c[1] / TAU * self.n_phi as f64) as usize).min(self.n_phi - 1);
        ring * self.n_phi + sector
    }

    /// The `(θ, φ)` rectangle of cell `i`. A cell's points satisfy `lo ≤ c < hi` except on the
    /// grid's outer edges (θ = π), by construction of [`SphereGrid::cell_of`].
    pub fn cell_rect(&self, i: usize) -> Rect {
        let (ring, sector) = (i / self.n_phi, i % self.n_phi);
        let dphi = TAU / self.n_phi as f64;
        Rect {
            lo: [self.theta_edges[ring], sector as f64 * dphi],
            hi: [self.theta_edges[ring + 1], (sector + 1) as f64 * dphi],
        }
    }

    /// The unit direction at grid coordinates `(θ, φ)`, in the shading frame (f64).
    pub fn direction(&self, c: [f64; 2]) -> DVec3 {
        let (st, ct) = c[0].sin_cos();
        let (sp, cp) = c[1].sin_cos();
        self.axes[0] * (st * cp) + self.axes[1] * (st * sp) + self.axes[2] * ct
    }

    /// Human-readable description for reports.
    pub fn describe(&self) -> String {
        let rings = self.theta_edges.len() - 1;
        if self.zoomed {
            let z = self.axes[2];
            format!(
                "{rings}×{} cells centred on ({:.3}, {:.3}, {:.3}), inner ring {:.2e} rad",
                self.n_phi, z.x, z.y, z.z, self.theta_edges[1]
            )
        } else {
            format!("{rings}×{} cells", self.n_phi)
        }
    }
}

/// The angle between two unit vectors, accurate for small and large angles.
fn angle(a: DVec3, b: DVec3) -> f64 {
    a.cross(b).length().atan2(a.dot(b))
}

/// An orthonormal basis with `z` as third axis (Duff et al. 2017).
fn orthonormal_basis(z: DVec3) -> [DVec3; 3] {
    let sign = 1.0f64.copysign(z.z);
    let a = -1.0 / (sign + z.z);
    let b = z.x * z.y * a;
    let x = DVec3::new(1.0 + sign * z.x * z.x * a, sign * b, -sign * z.x);
    let y = DVec3::new(b, sign + z.y * z.y * a, -z.y);
    [x, y, z]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_partition_the_sphere() {
        let g = SphereGrid::uniform(6, 8);
        assert_eq!(g.cells(), 48);
        let total: f64 = (0..g.cells())
            .map(|i| {
                let r = g.cell_rect(i);
                (r.lo[0].cos() - r.hi[0].cos()) * (r.hi[1] - r.lo[1])
            })
            .sum();
        assert!((total - 4.0 * PI).abs() < 1e-12);
        // Round trip direction → coords → cell → rect contains coords.
        for i in 0..g.cells() {
            let r = g.cell_rect(i);
            let c = [0.5 * (r.lo[0] + r.hi[0]), 0.5 * (r.lo[1] + r.hi[1])];
            let d = g.direction(c).as_vec3();
            assert_eq!(g.cell_of(g.coords(d)), i);
        }
        assert_eq!(g.cell_of(g.coords(Vec3::Z)), 0);
        assert!(g.cell_of(g.coords(-Vec3::Z)) >= 40);
    }

    #[test]
    fn concentrated_pilot_gives_a_centred_grid() {
        let m = Vec3::new(0.6, 0.0, 0.8);
        let basis = orthonormal_basis(m.as_dvec3());
        let pilot: Vec<Vec3> = (0..4000)
            .map(|i| {
                let t = 0.01 * ((i % 100) as f64 / 100.0);
                let p = TAU * (i / 100) as f64 / 40.0;
                (basis[0] * t * p.cos() + basis[1] * t * p.sin() + basis[2] * (1.0 - 0.5 * t * t))
                    .normalize()
                    .as_vec3()
            })
            .collect();
        let g = SphereGrid::from_pilot(&pilot, 10, 16);
        assert!(g.zoomed);
        assert!(g.theta_edges[1] < 0.002 && g.theta_edges[9] < 0.01);
        assert_eq!(*g.theta_edges.last().unwrap(), PI);
        assert!(g
            .theta_edges
            .windows(2)
            .all(|w| w[1] > w[0] && w[1] <= 2.0 * w[0].max(0.01)));
        assert_eq!(g.cell_of(g.coords(m)), 0);
        // A spread-out pilot (all of the upper hemisphere) keeps the default grid.
        let spread: Vec<Vec3> = (0..4000)
            .map(|i| {
                let z = (i % 100) as f32 / 100.0;
                let p = (i / 100) as f32;
                Vec3::new(
                    (1.0 - z * z).sqrt() * p.cos(),
                    (1.0 - z * z).sqrt() * p.sin(),
                    z,
                )
            })
            .collect();
        assert!(!SphereGrid::from_pilot(&spread, 10, 16).zoomed);
    }

    #[test]
    fn basis_is_orthonormal() {
        for z in [
            DVec3::Z,
            -DVec3::Z,
            DVec3::new(0.3, -0.4, 0.866).normalize(),
            DVec3::X,
        ] {
            let [x, y, zz] = orthonormal_basis(z);
            assert!((x.length() - 1.0).abs() < 1e-12 && (y.length() - 1.0).abs() < 1e-12);
            assert!(x.dot(y).abs() < 1e-12 && x.dot(zz).abs() < 1e-12 && y.dot(zz).abs() < 1e-12);
            assert!((x.cross(y) - zz).length() < 1e-12);
        }
    }
}

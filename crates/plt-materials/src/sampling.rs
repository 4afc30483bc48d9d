//! Sample warps (square → hemisphere, sphere, cone, disk) and piecewise-constant
//! distributions in one and two dimensions, shared by BSDFs and emitters.
//!
//! Every warp comes with its density in the measure named in its doc (solid angle for
//! directions, area for the disk). Inputs are uniform numbers in `[0, 1)`.

use glam::{Vec2, Vec3};
use std::f32::consts::{FRAC_1_PI, FRAC_PI_2, FRAC_PI_4, PI};

/// Shirley–Chiu concentric map of the square onto the unit disk (area-preserving).
pub fn square_to_disk_concentric(u: Vec2) -> Vec2 {
    let o = 2.0 * u - Vec2::ONE;
    if o.x == 0.0 && o.y == 0.0 {
        return Vec2::ZERO;
    }
    let (r, theta) = if o.x.abs() > o.y.abs() {
        (o.x, FRAC_PI_4 * (o.y / o.x))
    } else {
        (o.y, FRAC_PI_2 - FRAC_PI_4 * (o.x / o.y))
    };
    r * Vec2::new(theta.cos(), theta.sin())
}

/// Cosine-weighted hemisphere around `+z` (Malley's method); density `cos θ / π`.
pub fn square_to_cosine_hemisphere(u: Vec2) -> Vec3 {
    let d = square_to_disk_concentric(u);
    let z = (1.0 - d.length_squared()).max(0.0).sqrt();
    Vec3::new(d.x, d.y, z)
}

/// Density of [`square_to_cosine_hemisphere`] per solid angle.
#[inline]
pub fn cosine_hemisphere_pdf(cos_theta: f32) -> f32 {
    cos_theta.max(0.0) * FRAC_1_PI
}

/// Uniform direction on the unit sphere; density `1 / 4π`.
pub fn square_to_uniform_sphere(u: Vec2) -> Vec3 {
    let z = 1.0 - 2.0 * u.y;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * PI * u.x;
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// Density of [`square_to_uniform_sphere`] per solid angle.
pub const UNIFORM_SPHERE_PDF: f32 = 0.25 * FRAC_1_PI;

/// Uniform direction in the cone of half-angle `acos(cos_cutoff)` around `+z`; density
/// [`uniform_cone_pdf`].
pub fn square_to_uniform_cone(u: Vec2, cos_cutoff: f32) -> Vec3 {
    let cos_theta = (1.0 - u.y) + u.y * cos_cutoff;
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    let phi = 2.0 * PI * u.x;
    Vec3::new(sin_theta * phi.cos(), sin_theta * phi.sin(), cos_theta)
}

/// Density of [`square_to_uniform_cone`] per solid angle.
#[inline]
pub fn uniform_cone_pdf(cos_cutoff: f32) -> f32 {
    1.0 / (2.0 * PI * (1.0 - cos_cutoff))
}

/// A piecewise-constant density on `[0, 1)` with `n` equal bins, sampled by inversion.
///
/// Negative or non-finite weights are treated as 0; when every weight is 0 the distribution is
/// uniform (so sampling never fails) and [`Distribution1D::integral`] reports 0.
#[derive(Clone, Debug)]
pub struct Distribution1D {
    func: Vec<f32>,
    cdf: Vec<f32>,
    integral: f32,
}

impl Distribution1D {
    pub fn new(weights: &[f32]) -> Self {
        let n = weights.len().max(1);
        let mut func: Vec<f32> = weights
            .iter()
            .map(|&w| if w.is_finite() && w > 0.0 { w } else { 0.0 })
            .collect();
        if func.is_empty() {
            func.push(0.0);
        }
        // Accumulate in f64: scenes with millions of emissive triangles or texels.
        let mut cdf = Vec::with_capacity(n + 1);
        cdf.push(0.0f32);
        let mut acc = 0.0f64;
        for &f in &func {
            acc += f as f64 / n as f64;
            cdf.push(acc as f32);
        }
        let integral = acc as f32;
        if acc > 0.0 {
            for c in cdf.iter_mut() {
                *c = (*c as f64 / acc) as f32;
            }
        } else {
            for (i, c) in cdf.iter_mut().enumerate() {
                *c = i as f32 / n as f32;
            }
        }
        cdf[n] = 1.0;
        Distribution1D {
            func,
            cdf,
            integral,
        }
    }

    /// Number of bins.
    pub fn len(&self) -> usize {
        self.func.len()
    }

    /// Always false (a distribution has at least one bin).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// `∫₀¹ f(x) dx` of the (clamped) weights, each bin having width `1/n`.
    pub fn integral(&self) -> f32 {
        self.integral
    }

    /// Probability of bin `i` (0 for an index out of range).
    pub fn pmf(&self, i: usize) -> f32 {
        match (self.cdf.get(i), self.cdf.get(i + 1)) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        }
    }

    /// Picks a bin with probability [`pmf`](Self::pmf) and returns it with `u` remapped to
    /// `[0, 1)` inside the bin (sample reuse). Inlined: a caller that needs no remapped `u`
    /// (the light selection at every path vertex) then pays no division for it; always, because
    /// LLVM's own choice flips with unrelated changes elsewhere in the crate (+0.7 % on bdpt).
    #[inline(always)]
    pub fn sample_discrete(&self, u: f32) -> (usize, f32, f32) {
        let i = self.find(u);
        let pmf = self.cdf[i + 1] - self.cdf[i];
        let u_remapped = if pmf > 0.0 {
            ((u - self.cdf[i]) / pmf).clamp(0.0, ONE_MINUS_EPSILON)
        } else {
            0.0
        };
        (i, pmf, u_remapped)
    }

    /// A continuous sample `x ∈ [0, 1)` with density [`pdf`](Self::pdf)`(x)`; returns
    /// `(x, pdf, bin)`.
    pub fn sample_continuous(&self, u: f32) -> (f32, f32, usize) {
        let (i, pmf, du) = self.sample_discrete(u);
        let n = self.func.len() as f32;
        let x = ((i as f32 + du) / n).min(ONE_MINUS_EPSILON);
        (x, pmf * n, i)
    }

    /// Density of [`sample_continuous`](Self::sample_continuous) at `x ∈ [0, 1)`.
    pub fn pdf(&self, x: f32) -> f32 {
        let n = self.func.len();
        if !(0.0..1.0).contains(&x) {
            return 0.0;
        }
        let i = ((x * n as f32) as usize).min(n - 1);
        self.pmf(i) * n as f32
    }

    #[inline]
    fn find(&self, u: f32) -> usize {
        // Largest i with cdf[i] <= u, restricted to bins of non-zero probability when possible.
        let n = self.func.len();
        if n == 1 {
            // the only bin, whatever its probability (as `search` finds it): one light
            return 0;
        }
        self.search(u)
    }

    /// [`Distribution1D::find`] by binary search.
    #[inline]
    fn search(&self, u: f32) -> usize {
        let n = self.func.len();
        let i = self
            .cdf
            .partition_point(|&c| c <= u)
            .saturating_sub(1)
            .min(n - 1);
        if self.cdf[i + 1] > self.cdf[i] {
            return i;
        }
        // A zero-probability bin can only be hit at a cdf plateau: move to the next live bin.
        (i..n)
            .find(|&j| self.cdf[j + 1] > self.cdf[j])
            .or_else(|| (0..i).rev().find(|&j| self.cdf[j + 1] > self.cdf[j]))
            .unwrap_or(i)
    }
}

/// The largest `f32` below 1.
pub const ONE_MINUS_EPSILON: f32 = 1.0 - f32::EPSILON / 2.0;

/// A piecewise-constant density on `[0, 1)²` over a `width × height` grid (row `y` covers
/// `v ∈ [y/h, (y+1)/h)`): a marginal over rows and one conditional per row.
#[derive(Clone, Debug)]
pub struct Distribution2D {
    conditional: Vec<Distribution1D>,
    marginal: Distribution1D,
    width: usize,
}

impl Distribution2D {
    /// `weights` is row-major, `width * height` long.
    pub fn new(weights: &[f32], width: usize, height: usize) -> Self {
        let width = width.max(1);
        let height = height.max(1);
        let conditional: Vec<Distribution1D> = (0..height)
            .map(|y| {
                let row = weights.get(y * width..(y + 1) * width).unwrap_or(&[]);
                Distribution1D::new(row)
            })
            .collect();
        let marginal_w: Vec<f32> = conditional.iter().map(|c| c.integral()).collect();
        Distribution2D {
            conditional,
            marginal: Distribution1D::new(&marginal_w),
            width,
        }
    }

    /// `∫∫ f(u, v) du dv`.
    pub fn integral(&self) -> f32 {
        self.marginal.integral()
    }

    /// A point in `[0, 1)²` and its density.
    pub fn sample(&self, u: Vec2) -> (Vec2, f32) {
        let (v, pdf_v, row) = self.marginal.sample_continuous(u.y);
        let (x, pdf_u, _) = self.conditional[row].sample_continuous(u.x);
        (Vec2::new(x, v), pdf_u * pdf_v)
    }

    /// Density of [`sample`](Self::sample) at `p`.
    pub fn pdf(&self, p: Vec2) -> f32 {
        let h = self.conditional.len();
        if !(0.0..1.0).contains(&p.y) {
            return 0.0;
        }
        let row = ((p.y * h as f32) as usize).min(h - 1);
        self.marginal.pdf(p.y) * self.conditional[row].pdf(p.x)
    }

    pub fn width(&self) -> usize {
        self.width
    }

    pub fn height(&self) -> usize {
        self.conditional.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    /// The one-bin shortcut of `find` is what the search gives, for live and dead bins and `u`
    /// anywhere (inside, outside, NaN).
    #[test]
    fn one_bin_find_equals_the_search() {
        for w in [1.0, 0.25, 0.0, 1e-30] {
            let d = Distribution1D::new(&[w]);
            for u in [0.0, 0.3, 0.999, 1.0, -0.5, 2.0, f32::NAN, f32::INFINITY] {
                assert_eq!(d.find(u), d.search(u), "w {w}, u {u}");
                assert_eq!(d.search(u), 0);
            }
        }
        let empty = Distribution1D::new(&[]);
        assert_eq!((empty.find(0.5), empty.search(0.5)), (0, 0));
    }

    fn rng() -> Pcg64 {
        Pcg64::seed_from_u64(7)
    }

    #[test]
    fn warps_stay_on_their_domains() {
        let mut r = rng();
        for _ in 0..10_000 {
            let u = Vec2::new(r.random(), r.random());
            let d = square_to_disk_concentric(u);
            assert!(d.length() <= 1.0 + 1e-6);
            let h = square_to_cosine_hemisphere(u);
            assert!((h.length() - 1.0).abs() < 1e-5 && h.z >= 0.0);
            let s = square_to_uniform_sphere(u);
            assert!((s.length() - 1.0).abs() < 1e-5);
            let c = square_to_uniform_cone(u, 0.9);
            assert!((c.length() - 1.0).abs() < 1e-5 && c.z >= 0.9 - 1e-6);
        }
        // corners of the square map to finite points
        for u in [
            Vec2::ZERO,
            Vec2::ONE,
            Vec2::new(0.5, 0.5),
            Vec2::new(ONE_MINUS_EPSILON, 0.0),
        ] {
            assert!(square_to_cosine_hemisphere(u).is_finite());
        }
    }

    #[test]
    fn distribution1d_matches_weights() {
        let d = Distribution1D::new(&[1.0, 0.0, 3.0, 0.0]);
        assert!((d.integral() - 1.0).abs() < 1e-6); // (1 + 3) / 4
        assert_eq!(d.pmf(1), 0.0);
        assert!((d.pmf(2) - 0.75).abs() < 1e-6);
        let mut r = rng();
        let mut counts = [0usize; 4];
        let n = 100_000;
        for _ in 0..n {
            let (x, pdf, i) = d.sample_continuous(r.random());
            assert!((0.0..1.0).contains(&x));
            assert!(pdf > 0.0 && (pdf - d.pdf(x)).abs() < 1e-4 * pdf);
            counts[i] += 1;
        }
        assert_eq!(
            counts[1] + counts[3],
            0,
            "zero-weight bins are never sampled"
        );
        // binomial σ of the 0.75 bin at 1e5 samples ≈ 0.0014; 5σ tolerance.
        assert!((counts[2] as f32 / n as f32 - 0.75).abs() < 0.007);
        // all-zero weights: uniform, integral 0
        let z = Distribution1D::new(&[0.0, 0.0]);
        assert_eq!(z.integral(), 0.0);
        assert!((z.pmf(0) - 0.5).abs() < 1e-6);
        // edge samples
        assert_eq!(d.sample_discrete(0.0).0, 0);
        assert_eq!(d.sample_discrete(ONE_MINUS_EPSILON).0, 2);
    }

    #[test]
    fn distribution2d_pdf_integrates_to_one_and_matches_samples() {
        let (w, h) = (5, 3);
        let weights: Vec<f32> = (0..w * h).map(|i| ((i * 7) % 5) as f32).collect();
        let d = Distribution2D::new(&weights, w, h);
        // ∫ pdf = 1 by a midpoint sum over a fine grid (exact for piecewise constant).
        let m = 60;
        let mut sum = 0.0;
        for j in 0..m {
            for i in 0..m {
                sum += d.pdf(Vec2::new(
                    (i as f32 + 0.5) / m as f32,
                    (j as f32 + 0.5) / m as f32,
                ));
            }
        }
        assert!((sum / (m * m) as f32 - 1.0).abs() < 1e-4);
        let mut r = rng();
        for _ in 0..10_000 {
            let (p, pdf) = d.sample(Vec2::new(r.random(), r.random()));
            let idx = (p.y * h as f32) as usize * w + (p.x * w as f32) as usize;
            assert!(weights[idx] > 0.0);
            assert!((pdf - d.pdf(p)).abs() < 1e-3 * pdf);
        }
    }
}

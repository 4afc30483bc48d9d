//! The defensive half of a rough lobe's sampling proposal: a log-uniform mixture of Gaussian widths
//! between the coherent limit and the envelope.
//!
//! The envelope (plt-spec §4) is the lobe for the least coherent light the scene can hold, σ²_min:
//! with σ_min ≈ 15 nm it is nearly uniform over the propagating disk. Light from an area light metres
//! away (σ ≈ 0.5 µm) scatters into a lobe of per-axis variance v = (1/σ² + 1/σs²)/k² in r̂⊥: for rough
//! gold (σs² ≈ 1 µm²) a standard deviation of 0.18, against the envelope's 6. Sampled by the envelope
//! alone, the weight f/p of such a lobe spans three orders of magnitude (gltf/iridescent's speckled
//! gold under `bdpt_plt`: 50× the variance of `bdpt`).
//!
//! Whatever the incident coherence, v lies between the coherent limit a = 1/(σs² k²) (σ → ∞) and the
//! envelope's b = w/k², w = 1/σ²_min + 1/σs². [`ScaleMixture`] draws v = a with probability
//! [`COHERENT_SHARE`], else log-uniformly from [a, min(b, 1)] (wider lobes are left to the envelope,
//! which covers the disk), v = a (b/a)^u; then an untruncated isotropic Gaussian of variance v about
//! the lobe's centre. Samples off the disk fail and count as zero, so its pdf is a sub-density. The
//! log-uniform part's density has a closed form (t = 1/v):
//!
//! p(d) = ∫ₐᵇ e^(−|d|²/2v)/(2πv) · dv/(v ln(b/a)) = (e^(−|d|²/2b) − e^(−|d|²/2a)) / (π |d|² ln(b/a)),
//!
//! evaluated as e^(−x/b)·(−expm1(−x(1/a − 1/b)))/(2π x ln(b/a)), x = |d|²/2, with its limit
//! (1/a − 1/b)/(2π ln(b/a)) at x = 0. For any lobe of variance v₀ in [a, b] it holds at least the
//! widths [v₀, 2v₀] with weight ln 2/ln(b/a), so f/p stays within a few times ln(b/a) instead of
//! (b/v₀).
//!
//! Why the coherent limit gets a share of its own: light that has travelled far from a source of
//! any size is nearly coherent over a rough surface's correlation length, so most lobes are at the
//! limit, v₀ ≈ a. Under a uniform sky (gltf/iridescent lit by its constant emitter alone) the rough
//! gold's relMSE was 63× `bdpt`'s with half the samples from the envelope and half log-uniform (f/p
//! up to 2 ln(b/a) ≈ 10 at the lobe's centre, and 1/a ≈ 160 where an envelope sample lands in it).
//! Now the envelope draws ¼ of the samples, the coherent limit ½ and the log-uniform widths ¼, which
//! bounds f/p of a lobe at the limit by 1/(MIXTURE_SHARE · COHERENT_SHARE) = 2 everywhere: that
//! gold's relMSE fell 4.2× (64², 64 spp, two seeds; 2.3× over the whole image). Lobes wider than
//! the disk are left to the envelope's quarter and to the log-uniform widths' top.
//!
//! [`super::envelope::Envelope`] samples this with probability [`MIXTURE_SHARE`] and the envelope
//! otherwise; the envelope's value (the scalar the integrator's contribution is built from) is
//! unchanged, so the estimator is the same in expectation and only its variance changes.

use glam::{DVec2, DVec3};
use plt_beam::DirectionSample;
use std::f64::consts::TAU;

/// The share of a rough lobe's samples the scale mixture draws (the rest: the envelope).
pub const MIXTURE_SHARE: f64 = 0.75;

/// The share of the scale mixture's samples drawn at the coherent limit v = a (the rest: the
/// log-uniform widths).
pub const COHERENT_SHARE: f64 = 2.0 / 3.0;

/// The smallest ratio b/a for which the mixture is used (else the envelope alone samples).
const MIN_RANGE: f64 = 2.0;

/// Mixture of isotropic Gaussians over r̂⊥ about `centre`: per-axis variance a with probability
/// [`COHERENT_SHARE`], else log-uniform in [a, b].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScaleMixture {
    centre: DVec2,
    a: f64,
    b: f64,
    /// ln(b/a).
    log_range: f64,
    /// 1/a − 1/b.
    inv_diff: f64,
    /// true: the lobe leaves on the transmitted side (r̂z < 0).
    transmitted: bool,
}

impl ScaleMixture {
    /// The mixture between the coherent limit `a` and `min(b, 1)` (per-axis variances in r̂⊥), or
    /// `None` when that range is narrower than a factor 2 or not finite (the envelope alone then).
    pub fn new(centre: DVec2, a: f64, b: f64, transmitted: bool) -> Option<Self> {
        let b = b.min(1.0);
        if !(a > 0.0 && b >= MIN_RANGE * a && a.is_finite() && centre.is_finite()) {
            return None;
        }
        Some(ScaleMixture {
            centre,
            a,
            b,
            log_range: (b / a).ln(),
            inv_diff: 1.0 / a - 1.0 / b,
            transmitted,
        })
    }

    /// The (sub-)density over r̂⊥ of [`Self::sample`]'s points (0 off the disk).
    pub fn pdf_plane(&self, r_perp: DVec2) -> f64 {
        if r_perp.length_squared() > 1.0 {
            return 0.0;
        }
        let x = 0.5 * (r_perp - self.centre).length_squared();
        let norm = TAU * self.log_range;
        let log_uniform = if x > 0.0 {
            (-x / self.b).exp() * -(-x * self.inv_diff).exp_m1() / (norm * x)
        } else {
            self.inv_diff / norm
        };
        let coherent = (-x / self.a).exp() / (TAU * self.a);
        let v = COHERENT_SHARE * coherent + (1.0 - COHERENT_SHARE) * log_uniform;
        if v.is_finite() {
            v
        } else {
            0.0
        }
    }

    /// pdf in solid angle of [`Self::sample`] for a matter-frame direction.
    pub fn pdf(&self, dir: DVec3) -> f64 {
        if (dir.z < 0.0) != self.transmitted || dir.z == 0.0 {
            return 0.0;
        }
        self.pdf_plane(dir.truncate()) * dir.z.abs()
    }

    /// A direction: the variance from `u` (the coherent limit below [`COHERENT_SHARE`], above it
    /// what is left of `u` picks the log-uniform width), the Gaussian offset from `u2`
    /// (Box–Muller); `None` off the disk. The returned pdf is this sampler's own (the caller sums
    /// its mixture).
    pub fn sample(&self, u: f64, u2: DVec2) -> Option<DirectionSample> {
        let u = u.clamp(0.0, 1.0);
        let v = if u < COHERENT_SHARE {
            self.a
        } else {
            let t = ((u - COHERENT_SHARE) / (1.0 - COHERENT_SHARE)).min(1.0);
            self.a * (t * self.log_range).exp()
        };
        let radius = (-2.0 * v * (1.0 - u2.x).max(1e-300).ln()).sqrt();
        let (s, c) = (TAU * u2.y).sin_cos();
        let r = self.centre + DVec2::new(c, s) * radius;
        let r2 = r.length_squared();
        if !(r2 < 1.0) {
            return None;
        }
        let z = (1.0 - r2).sqrt();
        let dir = DVec3::new(r.x, r.y, if self.transmitted { -z } else { z });
        let pdf = self.pdf(dir);
        (pdf > 0.0 && pdf.is_finite()).then_some(DirectionSample { dir, pdf })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use plt_beam::disk::gauss_legendre;

    /// ∫ f over the plane on a polar grid about `c` (radii to `rmax`), the radii in decades from
    /// 1e−6 so that lobes of any width down to that are resolved.
    fn plane_integral(c: DVec2, rmax: f64, f: impl Fn(DVec2) -> f64) -> f64 {
        let ring = |rad: f64| {
            let sum: f64 = (0..256)
                .map(|k| {
                    let (s, co) = (TAU * (k as f64 + 0.5) / 256.0).sin_cos();
                    f(c + DVec2::new(co, s) * rad)
                })
                .sum();
            sum * rad * TAU / 256.0
        };
        let mut edges = vec![0.0];
        let mut r = 1e-6;
        while r < rmax {
            edges.push(r);
            r *= 10.0;
        }
        edges.push(rmax);
        edges
            .windows(2)
            .map(|w| gauss_legendre(w[0], w[1], 128, ring))
            .sum()
    }

    #[test]
    fn density_is_the_coherent_limit_and_the_log_uniform_mixture_of_gaussians() {
        // The closed form against the mixture integrated over v numerically (log-spaced), plus
        // the coherent limit's own Gaussian.
        let m = ScaleMixture::new(DVec2::new(0.2, -0.1), 1e-3, 0.5, false).unwrap();
        for d in [0.0, 1e-9, 1e-4, 0.01, 0.05, 0.2, 0.6] {
            let r = m.centre + DVec2::new(d, 0.0);
            let dd = (r - m.centre).length_squared();
            let gauss = |v: f64| (-0.5 * dd / v).exp() / (TAU * v);
            let log_uniform =
                gauss_legendre(0.0, 1.0, 4096, |u| gauss(m.a * (u * m.log_range).exp()));
            let want = COHERENT_SHARE * gauss(m.a) + (1.0 - COHERENT_SHARE) * log_uniform;
            let got = m.pdf_plane(r);
            assert!((got - want).abs() <= 1e-9 * want, "d {d}: {got} vs {want}");
        }
    }

    #[test]
    fn a_centred_mixture_inside_the_disk_has_unit_mass() {
        // Variances up to 1e−3 (σ ≤ 0.032) about a centre 0.5 from the rim: mass 1 − O(e^(−125)).
        let m = ScaleMixture::new(DVec2::new(0.3, 0.2), 1e-6, 1e-3, false).unwrap();
        let mass = plane_integral(m.centre, 0.45, |r| m.pdf_plane(r));
        assert!((mass - 1.0).abs() < 1e-6, "{mass}");
        // Off the disk it is 0, and the sample pdf is the plane density times |cos|.
        assert_eq!(m.pdf_plane(DVec2::new(0.8, 0.7)), 0.0);
        let dir = DVec3::new(0.3, 0.2, (1.0f64 - 0.13).sqrt());
        assert!((m.pdf(dir) - m.pdf_plane(dir.truncate()) * dir.z).abs() < 1e-12 * m.pdf(dir));
        assert_eq!(m.pdf(DVec3::new(0.3, 0.2, -dir.z)), 0.0);
    }

    #[test]
    fn samples_follow_the_density() {
        // Histogram of r̂⊥ in rings about the centre against the density's ring masses; a centre
        // near the rim, so that failed samples (off the disk) are part of the test.
        let m = ScaleMixture::new(DVec2::new(0.85, 0.0), 1e-4, 0.2, true).unwrap();
        let rings = [0.0, 0.01, 0.03, 0.06, 0.1, 0.2, 0.4];
        let n = 200_000;
        let mut hist = [0usize; 6];
        let mut fails = 0;
        for i in 0..n {
            // A fixed low-discrepancy sequence (golden-ratio and plastic-number steps).
            let u = (i as f64 * 0.618_033_988_749_895).fract();
            let u2 = DVec2::new(
                (i as f64 * 0.754_877_666_246_693).fract(),
                (i as f64 * 0.569_840_290_998_053).fract(),
            );
            match m.sample(u, u2) {
                Some(s) => {
                    assert!(s.dir.z < 0.0 && (s.pdf - m.pdf(s.dir)).abs() <= 1e-12 * s.pdf);
                    let d = (s.dir.truncate() - m.centre).length();
                    if let Some(k) = rings.windows(2).position(|w| d >= w[0] && d < w[1]) {
                        hist[k] += 1;
                    }
                }
                None => fails += 1,
            }
        }
        let ring_mass = |lo: f64, hi: f64| {
            gauss_legendre(lo, hi, 256, |rad| {
                let ring: f64 = (0..512)
                    .map(|k| {
                        let (s, c) = (TAU * (k as f64 + 0.5) / 512.0).sin_cos();
                        m.pdf_plane(m.centre + DVec2::new(c, s) * rad)
                    })
                    .sum();
                ring * rad * TAU / 512.0
            })
        };
        let mut inside = 0.0;
        for (k, w) in rings.windows(2).enumerate() {
            let want = ring_mass(w[0], w[1]);
            inside += want;
            let got = hist[k] as f64 / n as f64;
            // Binomial noise of 200 000 samples is ≤ 0.0011; the sequence does better.
            assert!((got - want).abs() < 0.004, "ring {w:?}: {got} vs {want}");
        }
        let fail_rate = fails as f64 / n as f64;
        assert!(
            fail_rate > 0.01,
            "{fail_rate}: the test should see samples fail"
        );
        assert!(inside <= 1.0 - fail_rate + 0.01, "{inside} {fail_rate}");
    }

    #[test]
    fn narrow_ranges_and_bad_input_leave_the_envelope_alone() {
        assert!(ScaleMixture::new(DVec2::ZERO, 0.5, 0.9, false).is_none());
        assert!(ScaleMixture::new(DVec2::ZERO, 0.0, 0.9, false).is_none());
        assert!(ScaleMixture::new(DVec2::ZERO, f64::NAN, 0.9, false).is_none());
        assert!(ScaleMixture::new(DVec2::new(f64::INFINITY, 0.0), 1e-3, 0.9, false).is_none());
        // b is capped at 1: [0.4, 1e6] becomes [0.4, 1].
        let m = ScaleMixture::new(DVec2::ZERO, 0.4, 1e6, false).unwrap();
        assert_eq!(m.b, 1.0);
        // Extreme widths stay finite: the coherent limit of a 1 mm σs² and the wide end.
        let m = ScaleMixture::new(DVec2::new(0.99, 0.0), 1e-14, 1.0, false).unwrap();
        for r in [
            DVec2::new(0.99, 0.0),
            DVec2::new(0.99, 1e-9),
            DVec2::new(-0.99, 0.0),
        ] {
            let p = m.pdf_plane(r);
            assert!(p.is_finite() && p > 0.0, "{r}: {p}");
        }
        for u in [0.0, 1e-12, 0.5, 1.0] {
            for u2 in [
                DVec2::ZERO,
                DVec2::new(1.0, 1.0),
                DVec2::new(0.999_999, 0.3),
            ] {
                if let Some(s) = m.sample(u, u2) {
                    assert!(s.pdf.is_finite() && s.dir.is_finite() && s.dir.z >= 0.0);
                }
            }
        }
    }
}

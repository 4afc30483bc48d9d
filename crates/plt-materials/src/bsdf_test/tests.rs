//! The tests must be able to fail: deliberately wrong samplers are rejected, the right ones pass.

use super::*;
use crate::sampling::{cosine_hemisphere_pdf, square_to_cosine_hemisphere};
use glam::DVec3;
use std::f64::consts::{PI, TAU};

const MODE: TransportMode = TransportMode::Importance;

fn cfg(samples: usize) -> Config {
    Config {
        samples,
        ..Config::default()
    }
}

fn checks(r: &DirectionReport) -> Vec<Check> {
    r.failures.iter().map(|f| f.check).collect()
}

fn spec(v: f64) -> SampledSpectrum<NW> {
    SampledSpectrum::splat(v as f32)
}

/// Lambertian reflection with albedo `rho`, cosine sampled; `pdf_factor(φ)` multiplies the
/// reported pdf (1 = correct) and `uniform_pdf` reports `1/2π` instead of `cos θ/π`.
struct Cosine {
    rho: f64,
    pdf_factor: fn(f64) -> f64,
    uniform_pdf: bool,
    lossless: bool,
}

impl Cosine {
    fn new(rho: f64) -> Self {
        Cosine {
            rho,
            pdf_factor: |_| 1.0,
            uniform_pdf: false,
            lossless: false,
        }
    }
    fn density(&self, wo: Vec3) -> f32 {
        if wo.z <= 0.0 {
            return 0.0;
        }
        let base = if self.uniform_pdf {
            0.5 / std::f32::consts::PI
        } else {
            cosine_hemisphere_pdf(wo.z)
        };
        let phi = (wo.y as f64).atan2(wo.x as f64).rem_euclid(TAU);
        base * (self.pdf_factor)(phi) as f32
    }
}

impl Subject for Cosine {
    fn sample(&self, wi: Vec3, _u: f32, u2: Vec2, _m: TransportMode) -> Option<BsdfSample<NW>> {
        if wi.z <= 0.0 {
            return None;
        }
        let wo = square_to_cosine_hemisphere(u2);
        let pdf = self.density(wo);
        (pdf > 0.0).then(|| BsdfSample {
            wo,
            f: spec(self.rho / PI),
            pdf,
            delta: false,
            flags: BsdfFlags::REFLECTION | BsdfFlags::DIFFUSE,
            eta: 1.0,
        })
    }
    fn eval(&self, wi: Vec3, wo: Vec3, _m: TransportMode) -> SampledSpectrum<NW> {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return SampledSpectrum::zero();
        }
        spec(self.rho / PI)
    }
    fn pdf(&self, wi: Vec3, wo: Vec3, _m: TransportMode) -> f32 {
        if wi.z <= 0.0 {
            return 0.0;
        }
        self.density(wo)
    }
    fn is_lossless(&self) -> bool {
        self.lossless
    }
}

/// An anisotropic Gaussian lobe around `axis` (standard deviations `sx`, `sy` radians along the
/// tangents `t`, `b`, mapped to the sphere by the exponential map), optionally with a delta
/// lobe at the mirror direction chosen with probability `p_delta`. `f` makes every weight
/// `rho`. `pdf_sx` is the `sx` the pdf reports (≠ `sx`: a wrong pdf), and `normalised = false`
/// makes the pdf forget the `1 − p_delta` factor.
struct Lobe {
    axis: DVec3,
    t: DVec3,
    b: DVec3,
    sx: f64,
    sy: f64,
    pdf_sx: f64,
    rho: f64,
    p_delta: f64,
    normalised: bool,
    /// One-sided: no sample, zero pdf and eval below the horizon (a microfacet lobe at grazing
    /// incidence loses the part of the lobe that points into the surface).
    cut: bool,
    /// GGX-like tails instead of Gaussian ones: density `1/(π(1 + u² + v²)²)` in the scaled
    /// tangent plane `(x/sx, y/sy)`, so that the mass beyond `r` falls as `1/r²`.
    heavy: bool,
}

impl Lobe {
    fn new(axis: Vec3, sx: f64, sy: f64) -> Self {
        let axis = axis.as_dvec3().normalize();
        let t = if axis.z.abs() > 0.999 {
            DVec3::X
        } else {
            DVec3::Z.cross(axis).normalize()
        };
        let t = (t - axis * t.dot(axis)).normalize();
        let b = axis.cross(t);
        Lobe {
            axis,
            t,
            b,
            sx,
            sy,
            pdf_sx: sx,
            rho: 0.9,
            p_delta: 0.0,
            normalised: true,
            cut: false,
            heavy: false,
        }
    }
    fn lobe_pdf(&self, wo: Vec3) -> f64 {
        if self.cut && wo.z <= 0.0 {
            return 0.0;
        }
        let w = wo.as_dvec3();
        let (x, y) = (w.dot(self.t), w.dot(self.b));
        let s = (x * x + y * y).sqrt();
        let r = s.atan2(w.dot(self.axis));
        // Tangent-plane point of the exponential map and its Jacobian r / sin r.
        let (px, py, jac) = if s > 0.0 {
            (r * x / s, r * y / s, r / r.sin())
        } else {
            (0.0, 0.0, 1.0)
        };
        let (sx, sy) = (self.pdf_sx, self.sy);
        let q = px * px / (sx * sx) + py * py / (sy * sy);
        let g = if self.heavy {
            1.0 / (PI * (1.0 + q) * (1.0 + q) * sx * sy)
        } else {
            (-0.5 * q).exp() / (TAU * sx * sy)
        };
        let scale = if self.normalised {
            1.0 - self.p_delta
        } else {
            1.0
        };
        scale * g * jac
    }
}

impl Subject for Lobe {
    fn sample(&self, wi: Vec3, u: f32, u2: Vec2, m: TransportMode) -> Option<BsdfSample<NW>> {
        if (u as f64) < self.p_delta {
            let wo = Vec3::new(-wi.x, -wi.y, wi.z);
            let pdf = self.p_delta as f32;
            return Some(BsdfSample {
                wo,
                f: spec(self.rho * self.p_delta / wo.z.abs() as f64),
                pdf,
                delta: true,
                flags: BsdfFlags::REFLECTION | BsdfFlags::DELTA,
                eta: 1.0,
            });
        }
        // Box–Muller, or the inverse of the heavy tail's radial CDF ρ²/(1 + ρ²).
        let (u1, v) = (1.0 - u2.x as f64, u2.y as f64);
        let rad = if self.heavy {
            ((1.0 - u1) / u1).sqrt()
        } else {
            (-2.0 * u1.ln()).sqrt()
        };
        let (x, y) = (
            self.sx * rad * (TAU * v).cos(),
            self.sy * rad * (TAU * v).sin(),
        );
        let r = (x * x + y * y).sqrt();
        if r >= PI || r == 0.0 {
            return None;
        }
        let d = self.axis * r.cos() + (self.t * (x / r) + self.b * (y / r)) * r.sin();
        let wo = d.as_vec3();
        if self.cut && wo.z <= 0.0 {
            return None;
        }
        let pdf = self.pdf(wi, wo, m);
        Some(BsdfSample {
            wo,
            f: self.eval(wi, wo, m),
            pdf,
            delta: false,
            flags: BsdfFlags::REFLECTION | BsdfFlags::GLOSSY,
            eta: 1.0,
        })
    }
    fn eval(&self, _wi: Vec3, wo: Vec3, _m: TransportMode) -> SampledSpectrum<NW> {
        spec(self.rho * self.lobe_pdf(wo) / wo.z.abs().max(1e-6) as f64)
    }
    fn pdf(&self, _wi: Vec3, wo: Vec3, _m: TransportMode) -> f32 {
        self.lobe_pdf(wo) as f32
    }
    fn is_lossless(&self) -> bool {
        false
    }
}

#[test]
fn a_correct_cosine_sampler_passes_everywhere() {
    let s = Cosine::new(0.8);
    for &(t, p) in &INCIDENT_ANGLES {
        let r = test_direction(&s, direction(t, p), &cfg(1 << 17));
        assert!(r.passed(), "{:?}", r.failures);
        assert!((r.mean_albedo() - 0.8).abs() < 1e-6, "{}", r.mean_albedo());
        assert!(r.chi2.dof > 200, "{}", r.chi2.dof);
    }
    // From below nothing is sampled, nothing expected: passes with albedo 0.
    let r = test_direction(&s, direction(135.0, 10.0), &cfg(1 << 14));
    assert!(r.passed() && r.failed == r.samples, "{:?}", r.failures);
}

#[test]
fn cosine_samples_with_a_uniform_pdf_fail_chi2() {
    let s = Cosine {
        uniform_pdf: true,
        ..Cosine::new(0.8)
    };
    let r = test_direction(&s, direction(45.0, 30.0), &cfg(1 << 17));
    eprintln!(
        "uniform pdf for cosine samples: χ² p = {:e}",
        r.chi2.p_value
    );
    let c = checks(&r);
    assert!(c.contains(&Check::Chi2), "{:?}", r.failures);
    // The weights 2ρ cos θ average 4ρ/3 > 1, and disagree with the quadrature of eval (ρ).
    assert!(c.contains(&Check::AlbedoAboveOne) && c.contains(&Check::AlbedoQuadrature));
}

#[test]
fn a_pdf_five_percent_off_in_one_quadrant_fails_chi2() {
    // +5 % in φ ∈ [0, π/2), −5 % in [π, 3π/2): still integrates to 1, so only χ² can see it.
    let s = Cosine {
        pdf_factor: |phi| match (phi / (0.5 * PI)) as u32 {
            0 => 1.05,
            2 => 0.95,
            _ => 1.0,
        },
        ..Cosine::new(0.8)
    };
    let r = test_direction(&s, direction(20.0, 300.0), &Config::default());
    eprintln!("5 % quadrant error: χ² p = {:e}", r.chi2.p_value);
    assert!(checks(&r).contains(&Check::Chi2), "{:?}", r.failures);
    assert!(r.mass_p > 0.01, "mass is right: p {}", r.mass_p);
}

#[test]
fn a_narrow_anisotropic_lobe_passes_and_a_5_percent_wider_pdf_fails() {
    let axis = direction(45.0, 200.0);
    let good = Lobe::new(axis, 0.01, 0.002);
    let r = test_direction(&good, direction(45.0, 20.0), &cfg(1 << 17));
    assert!(r.passed(), "{:?}", r.failures);
    assert!(r.grid.contains("centred"), "{}", r.grid);
    assert!(
        (r.pdf_mass - 1.0).abs() < 2.0 * r.pdf_mass_err + 1e-6,
        "{} ± {}",
        r.pdf_mass,
        r.pdf_mass_err
    );
    // The pdf of a lobe 5 % wider along x than the samples.
    let bad = Lobe {
        pdf_sx: 0.0105,
        ..Lobe::new(axis, 0.01, 0.002)
    };
    let r = test_direction(&bad, direction(45.0, 20.0), &cfg(1 << 17));
    eprintln!("σx 5 % too large in the pdf: χ² p = {:e}", r.chi2.p_value);
    assert!(checks(&r).contains(&Check::Chi2), "{:?}", r.failures);
}

#[test]
fn narrow_lobe_on_the_default_grid_is_integrated_exactly() {
    // σ = 3e-4 rad: far narrower than the 11° × 11° cells. The cell integrals must still sum to
    // 1: the guidance finds the lobe between the cubature nodes.
    let s = Lobe::new(direction(30.0, 77.0), 3e-4, 3e-4);
    let wi = direction(30.0, 257.0);
    let grid = grid::SphereGrid::uniform(16, 32);
    let t = tally::run(&s, wi, MODE, 1 << 16, 7, Some(&grid), tally::Record::Grid);
    let guided = reference::integrate_cells(&s, wi, &grid, &t.points, 1 << 16);
    assert!(
        (guided.total.value[0] - 1.0).abs() < 1e-4,
        "{:?}",
        guided.total
    );
    assert!(
        (guided.total.value[1] - 0.9).abs() < 1e-4,
        "{:?}",
        guided.total
    );
    let blind = reference::integrate_cells(&s, wi, &grid, &[], 1 << 16);
    eprintln!(
        "σ = 3e-4 lobe on 16×32 cells: ∫pdf = {} guided, {} without guidance",
        guided.total.value[0], blind.total.value[0]
    );
    // Without the samples the cubature never sees the lobe (deterministic: the nodes are fixed).
    assert!(blind.total.value[0] < 0.5, "{:?}", blind.total);
}

#[test]
fn delta_lobes_are_counted_apart_and_a_pdf_that_ignores_them_fails() {
    let mut good = Lobe::new(direction(60.0, 100.0), 0.05, 0.03);
    good.p_delta = 0.3;
    let wi = direction(60.0, 280.0);
    let r = test_direction(&good, wi, &cfg(1 << 17));
    assert!(r.passed(), "{:?}", r.failures);
    assert!((r.delta as f64 / r.samples as f64 - 0.3).abs() < 0.01);
    assert!(
        (r.pdf_mass - 0.7).abs() < 2.0 * r.pdf_mass_err + 1e-6,
        "{} ± {}",
        r.pdf_mass,
        r.pdf_mass_err
    );
    assert!((r.mean_albedo() - 0.9).abs() < 1e-4);
    // The pdf integrates to 1 although 30 % of the samples are delta.
    let mut bad = Lobe::new(direction(60.0, 100.0), 0.05, 0.03);
    bad.p_delta = 0.3;
    bad.normalised = false;
    let r = test_direction(&bad, wi, &cfg(1 << 17));
    let c = checks(&r);
    assert!(
        c.contains(&Check::PdfMass) && c.contains(&Check::Chi2),
        "{:?}",
        r.failures
    );
}

#[test]
fn energy_checks() {
    let wi = direction(45.0, 30.0);
    // Albedo 1.02 is more than 1.
    let r = test_direction(&Cosine::new(1.02), wi, &cfg(1 << 15));
    assert_eq!(checks(&r), vec![Check::AlbedoAboveOne], "{:?}", r.failures);
    // Exactly 1 passes; a lossless BSDF with albedo 0.99 does not.
    assert!(test_direction(&Cosine::new(1.0), wi, &cfg(1 << 15)).passed());
    let leaky = Cosine {
        lossless: true,
        ..Cosine::new(0.99)
    };
    let r = test_direction(&leaky, wi, &cfg(1 << 15));
    assert_eq!(checks(&r), vec![Check::AlbedoNotOne], "{:?}", r.failures);
}

/// `sample` whose `f` is twice `eval`.
struct Doubled(Cosine);

impl Subject for Doubled {
    fn sample(&self, wi: Vec3, u: f32, u2: Vec2, m: TransportMode) -> Option<BsdfSample<NW>> {
        self.0.sample(wi, u, u2, m).map(|mut s| {
            s.f *= 2.0;
            s
        })
    }
    fn eval(&self, wi: Vec3, wo: Vec3, m: TransportMode) -> SampledSpectrum<NW> {
        self.0.eval(wi, wo, m)
    }
    fn pdf(&self, wi: Vec3, wo: Vec3, m: TransportMode) -> f32 {
        self.0.pdf(wi, wo, m)
    }
    fn is_lossless(&self) -> bool {
        false
    }
}

#[test]
fn sample_that_disagrees_with_eval_fails() {
    let r = test_direction(
        &Doubled(Cosine::new(0.3)),
        direction(20.0, 0.0),
        &cfg(1 << 14),
    );
    let c = checks(&r);
    assert!(c.contains(&Check::SampleEval), "{:?}", r.failures);
    // 2 × 0.3 sampled against 0.3 by quadrature.
    assert!(c.contains(&Check::AlbedoQuadrature), "{:?}", r.failures);
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let s = Lobe::new(direction(30.0, 10.0), 0.02, 0.01);
    let wi = direction(30.0, 190.0);
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let a = one.install(|| test_direction(&s, wi, &cfg(1 << 14)));
    let b = test_direction(&s, wi, &cfg(1 << 14));
    assert_eq!(a.chi2, b.chi2);
    assert_eq!(a.albedo, b.albedo);
    assert_eq!(a.pdf_mass, b.pdf_mass);
}

/// Half Lambertian, half a narrow lobe: a lobe on the default grid (the pilot is not concentrated).
struct Mix(Cosine, Lobe);

impl Subject for Mix {
    fn sample(&self, wi: Vec3, u: f32, u2: Vec2, m: TransportMode) -> Option<BsdfSample<NW>> {
        let mut s = if u < 0.5 {
            self.0.sample(wi, u, u2, m)?
        } else {
            self.1.sample(wi, 0.99, u2, m)?
        };
        s.pdf = self.pdf(wi, s.wo, m);
        s.f = self.eval(wi, s.wo, m);
        Some(s)
    }
    fn eval(&self, wi: Vec3, wo: Vec3, m: TransportMode) -> SampledSpectrum<NW> {
        (self.0.eval(wi, wo, m) + self.1.eval(wi, wo, m)) * 0.5
    }
    fn pdf(&self, wi: Vec3, wo: Vec3, m: TransportMode) -> f32 {
        0.5 * (self.0.pdf(wi, wo, m) + self.1.pdf(wi, wo, m))
    }
    fn is_lossless(&self) -> bool {
        false
    }
}

/// Calibration (slow, run with `cargo test --release -p plt-materials -- --ignored`): correct
/// samplers of every shape the tests are meant for must pass for any seed.
#[test]
#[ignore]
fn pvalue_calibration() {
    let subjects: Vec<(&str, Box<dyn Subject>, Vec3)> = vec![
        ("cosine", Box::new(Cosine::new(0.8)), direction(45.0, 30.0)),
        (
            "lobe aniso",
            Box::new(Lobe::new(direction(45.0, 200.0), 0.01, 0.002)),
            direction(45.0, 20.0),
        ),
        (
            "lobe wide",
            Box::new(Lobe::new(direction(50.0, 200.0), 0.2, 0.1)),
            direction(45.0, 20.0),
        ),
        (
            "lobe delta",
            Box::new(Lobe {
                p_delta: 0.3,
                ..Lobe::new(direction(60.0, 100.0), 0.05, 0.03)
            }),
            direction(60.0, 280.0),
        ),
        (
            "lobe tiny zoom",
            Box::new(Lobe {
                p_delta: 0.5,
                ..Lobe::new(direction(30.0, 77.0), 3e-3, 1e-3)
            }),
            direction(30.0, 257.0),
        ),
        (
            "mix default grid",
            Box::new(Mix(
                Cosine::new(0.8),
                Lobe::new(direction(30.0, 77.0), 4e-3, 1e-3),
            )),
            direction(30.0, 257.0),
        ),
        (
            "grazing cut",
            Box::new(Lobe {
                cut: true,
                ..Lobe::new(direction(88.0, 77.0), 0.03, 0.01)
            }),
            direction(88.0, 257.0),
        ),
        (
            "heavy zoom",
            Box::new(Lobe {
                heavy: true,
                ..Lobe::new(direction(40.0, 77.0), 0.01, 0.005)
            }),
            direction(40.0, 257.0),
        ),
        (
            "heavy grazing cut",
            Box::new(Lobe {
                heavy: true,
                cut: true,
                ..Lobe::new(direction(87.0, 77.0), 0.01, 0.01)
            }),
            direction(87.0, 257.0),
        ),
        (
            "heavy mix",
            Box::new(Mix(
                Cosine::new(0.8),
                Lobe {
                    heavy: true,
                    ..Lobe::new(direction(30.0, 77.0), 0.01, 0.003)
                },
            )),
            direction(30.0, 257.0),
        ),
        (
            "heavy at the pole",
            Box::new(Lobe {
                heavy: true,
                ..Lobe::new(Vec3::Z, 0.01, 0.01)
            }),
            Vec3::Z,
        ),
        (
            "mix at the pole",
            Box::new(Mix(Cosine::new(0.8), Lobe::new(Vec3::Z, 0.004, 0.002))),
            Vec3::Z,
        ),
    ];
    // Correct samplers over 40 seeds: no check may fail (12 subjects × 40 seeds × 4 checks at
    // 1e-5 each: family-wise 0.02), and the χ² p-values should look uniform (mean ≈ ½,
    // tenth-smallest of 40 ≈ 0.1).
    let mut failures = Vec::new();
    for (name, s, wi) in &subjects {
        let t0 = std::time::Instant::now();
        let (mut ps, mut ms, mut evals) = (Vec::new(), Vec::new(), 0);
        for seed in 0..40u64 {
            let c = Config {
                seed: seed * 7919 + 1,
                ..Config::default()
            };
            let r = test_direction(s.as_ref(), *wi, &c);
            ps.push(r.chi2.p_value);
            ms.push(r.mass_p);
            evals += r.evaluations;
            failures.extend(
                r.failures
                    .into_iter()
                    .map(|f| format!("{name} seed {seed}: {f:?}")),
            );
        }
        ps.sort_by(f64::total_cmp);
        ms.sort_by(f64::total_cmp);
        let mean = ps.iter().sum::<f64>() / ps.len() as f64;
        eprintln!(
            "{name}: χ² p mean {mean:.3}, min {:.1e}, 4th {:.3}, median {:.3}; mass p min {:.1e}, \
             median {:.3}; {:.2} s and {} evaluations per test",
            ps[0],
            ps[3],
            ps[20],
            ms[0],
            ms[20],
            t0.elapsed().as_secs_f64() / 40.0,
            evals / 40
        );
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

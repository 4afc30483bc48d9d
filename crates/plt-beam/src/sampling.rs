//! Importance sampling of the maximally incoherent envelope (Eq. 31) truncated to the propagating disk,
//! with its pdf in solid angle (plt-spec §4).
//!
//! In r̂⊥ (the tangent components of the outgoing direction), the envelope of [`crate::diffraction`] is an
//! isotropic Gaussian centred on the mirror/Snell direction c = −(k_in/k_out) ŝ⊥ with per-axis variance
//! s² = w/k_out². Only |r̂⊥| ≤ 1 propagates. With σ²_min ≈ (15 nm)², s ≈ 4–9: nearly uniform over the disk.
//!
//! **Sampler** ([`EnvelopeSampler`]): in axes aligned with c (a along ĉ, b ⊥), draw a and b independently
//! from the Gaussian truncated to [−1, 1] (exact inverse-CDF with erf/erf⁻¹; deterministic in `u`, so
//! stratification survives), and return `None` if (a, b) falls outside the disk. Because the square
//! circumscribes the disk *in the axes of c*, the acceptance is ≥ π/4 ≈ 0.785 for any width and centre
//! inside the disk (→ 1 for narrow lobes, also at grazing). [`EnvelopeSampler::pdf_plane`] is the density
//! of that procedure (a sub-probability density whose integral over the disk is the acceptance; failed
//! samples count as zero contribution — unbiased). [`NormalisedEnvelope`] (from
//! [`EnvelopeSampler::normalised`]) is the density renormalised to the disk (spec §4: divided by the
//! disk's mass), which [`NormalisedEnvelope::sample_rejection`] draws exactly; its disk mass comes from
//! [`crate::disk::DiskGaussian::disk_mass`]. pdf in solid angle = pdf over r̂⊥ × |cos ϑo| (the spec's
//! N_w N_w k² cos ϑo / mass). As the Gaussian becomes much wider than the disk, the normalised pdf → 1/π
//! over r̂⊥: cosine-weighted sampling.
//!
//! The transmitted lobe is centred on the refracted direction (h⊥ = k0(ηi ŝ⊥ + ηt r̂⊥)); its pdf Jacobian
//! (k0 ηt)² cos ϑt is this crate's k_out² |cos ϑo| (see [`crate::diffraction::LobeGeometry`]).

use crate::disk::DiskGaussian;
use crate::special::{erf, erf_diff, erf_inv, erfc, erfc_inv};
use glam::{DMat2, DVec2, DVec3};
use std::f64::consts::{FRAC_1_SQRT_2, PI, SQRT_2, TAU};

/// One sampled outgoing direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DirectionSample {
    /// Unit direction in the matter frame (z = normal): z > 0 for reflection, z < 0 for transmission.
    pub dir: DVec3,
    /// pdf with respect to solid angle (of the procedure that produced it, see the method).
    pub pdf: f64,
}

/// The envelope Gaussian truncated to the propagating disk: sampler and pdfs (module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnvelopeSampler {
    /// Centre c in r̂⊥.
    centre: DVec2,
    /// Unit vector of c (x̂ if c ≈ 0).
    e: DVec2,
    /// |c|.
    m: f64,
    /// Per-axis standard deviation s in r̂⊥.
    s: f64,
    /// Unnormalised 1D masses ∫_{−1}^{1} exp(−(x−μ)²/2s²) dx along a (μ = m) and b (μ = 0).
    ma: f64,
    mb: f64,
    /// true: sample on the transmitted side (r̂z < 0).
    transmitted: bool,
}

/// What [`EnvelopeSampler::new`] finds from the width alone (the clamped `s` and the mass across
/// the centre's axis), for the samplers of many centres with one width: a grating's orders share
/// their envelope's. `EnvelopeWidth::new(s).sampler(c, t)` is `EnvelopeSampler::new(c, s, t)` bit
/// for bit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnvelopeWidth {
    s: f64,
    /// s √(π/2) and 1/(√2 s): a 1D mass is k (erf(b z) − erf(a z)).
    k: f64,
    z: f64,
    mb: f64,
}

impl EnvelopeWidth {
    /// `s` clamped to [1e−100, 1e100] (1 for NaN), as [`EnvelopeSampler::new`] takes it.
    pub fn new(s: f64) -> Self {
        let s = if s.is_nan() {
            1.0
        } else {
            s.clamp(1e-100, 1e100)
        };
        let k = s * (PI / 2.0).sqrt();
        let z = FRAC_1_SQRT_2 / s;
        Self {
            s,
            k,
            z,
            mb: k * erf_diff(-z, z),
        }
    }

    /// The sampler of this width about `centre` (see [`EnvelopeSampler::new`]).
    pub fn sampler(&self, centre: DVec2, transmitted: bool) -> EnvelopeSampler {
        let centre = if centre.is_finite() {
            centre
        } else {
            DVec2::ZERO
        };
        let m = centre.length();
        let e = if m > 1e-300 { centre / m } else { DVec2::X };
        EnvelopeSampler {
            centre,
            e,
            m,
            s: self.s,
            ma: self.k * erf_diff((-1.0 - m) * self.z, (1.0 - m) * self.z),
            mb: self.mb,
            transmitted,
        }
    }
}

impl EnvelopeSampler {
    /// For a centre `centre` = c (see [`crate::diffraction::LobeGeometry::centre`]) and per-axis
    /// standard deviation `s` in r̂⊥ (= √w / k_out). `s` is clamped to [1e−100, 1e100].
    pub fn new(centre: DVec2, s: f64, transmitted: bool) -> Self {
        EnvelopeWidth::new(s).sampler(centre, transmitted)
    }

    /// From the envelope variance w (Eq. 31, rad²/m²) and the lobe geometry.
    pub fn from_envelope(
        w: f64,
        geom: &crate::diffraction::LobeGeometry,
        transmitted: bool,
    ) -> Self {
        Self::new(geom.centre(), w.max(0.0).sqrt() / geom.k_out, transmitted)
    }

    fn rotated(&self, r: DVec2) -> DVec2 {
        DVec2::new(r.dot(self.e), self.e.perp_dot(r))
    }

    /// Sub-probability density over r̂⊥ of [`Self::sample`] (0 outside the disk).
    pub fn pdf_plane(&self, r_perp: DVec2) -> f64 {
        if r_perp.length_squared() > 1.0 || !(self.ma > 0.0 && self.mb > 0.0) {
            return 0.0;
        }
        let q = self.rotated(r_perp);
        let e = -((q.x - self.m).powi(2) + q.y * q.y) / (2.0 * self.s * self.s);
        let v = e.exp() / (self.ma * self.mb);
        if v.is_finite() {
            v
        } else {
            0.0
        }
    }

    /// Probability that [`Self::sample`] returns `Some` (disk mass / square mass).
    pub fn acceptance(&self) -> f64 {
        if !(self.ma > 0.0 && self.mb > 0.0) {
            return 0.0;
        }
        let disk = DiskGaussian::new(self.centre, DMat2::IDENTITY * (self.s * self.s)).disk_mass();
        // disk mass is normalised by 2π s²; the square mass by ma·mb.
        let v = disk * (TAU * self.s * self.s) / (self.ma * self.mb);
        if v.is_finite() {
            v.clamp(0.0, 1.0)
        } else {
            (PI / 4.0).min(1.0)
        }
    }

    /// The disk-renormalised variant: computes the acceptance once (one [`crate::disk::DiskGaussian::disk_mass`]).
    pub fn normalised(&self) -> NormalisedEnvelope {
        NormalisedEnvelope {
            sampler: *self,
            acceptance: self.acceptance(),
        }
    }

    /// Samples r̂⊥ from `u` ∈ [0,1)²; `None` when outside the disk (probability 1 − acceptance).
    pub fn sample_plane(&self, u: DVec2) -> Option<DVec2> {
        if !(self.ma > 0.0 && self.mb > 0.0) {
            return None;
        }
        let a = truncated_normal(u.x, self.m, self.s, -1.0, 1.0);
        let b = truncated_normal(u.y, 0.0, self.s, -1.0, 1.0);
        if a * a + b * b > 1.0 {
            return None;
        }
        Some(self.e * a + self.e.perp() * b)
    }

    /// Samples a direction (matter frame) with its pdf in solid angle, sub-probability (see module).
    pub fn sample(&self, u: DVec2) -> Option<DirectionSample> {
        let r = self.sample_plane(u)?;
        let dir = self.direction(r);
        let pdf = self.pdf_plane(r) * dir.z.abs();
        (pdf > 0.0 && pdf.is_finite()).then_some(DirectionSample { dir, pdf })
    }

    /// pdf in solid angle of [`Self::sample`] for a matter-frame direction.
    pub fn pdf(&self, dir: DVec3) -> f64 {
        if (dir.z < 0.0) != self.transmitted || dir.z == 0.0 {
            return 0.0;
        }
        self.pdf_plane(DVec2::new(dir.x, dir.y)) * dir.z.abs()
    }

    /// The unit direction (matter frame) of a point r̂⊥ of the disk.
    pub fn direction(&self, r: DVec2) -> DVec3 {
        let z = (1.0 - r.length_squared()).max(0.0).sqrt();
        DVec3::new(r.x, r.y, if self.transmitted { -z } else { z })
    }
}

/// The envelope renormalised to the propagating disk (spec §4: pdf divided by the disk mass).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalisedEnvelope {
    pub sampler: EnvelopeSampler,
    /// P(sample lands in the disk) of the underlying square-truncated sampler.
    pub acceptance: f64,
}

impl NormalisedEnvelope {
    /// Density over r̂⊥, unit integral over the disk.
    pub fn pdf_plane(&self, r_perp: DVec2) -> f64 {
        if self.acceptance > 0.0 {
            self.sampler.pdf_plane(r_perp) / self.acceptance
        } else {
            0.0
        }
    }

    /// pdf in solid angle of [`Self::sample_rejection`].
    pub fn pdf(&self, dir: DVec3) -> f64 {
        if self.acceptance > 0.0 {
            self.sampler.pdf(dir) / self.acceptance
        } else {
            0.0
        }
    }

    /// Rejection sampling of the disk-renormalised density: draws fresh `u` from `next` until a sample
    /// lands in the disk (at most 64 tries; `None` after that, probability < (1 − acceptance)^64 ≤ 1e−42
    /// for centres inside the disk).
    pub fn sample_rejection(&self, mut next: impl FnMut() -> DVec2) -> Option<DirectionSample> {
        if !(self.acceptance > 0.0) {
            return None;
        }
        for _ in 0..64 {
            if let Some(r) = self.sampler.sample_plane(next()) {
                let dir = self.sampler.direction(r);
                let pdf = self.pdf_plane(r) * dir.z.abs();
                if pdf > 0.0 && pdf.is_finite() {
                    return Some(DirectionSample { dir, pdf });
                }
            }
        }
        None
    }
}

/// Inverse-CDF sample of N(μ, s²) truncated to [lo, hi], robust in both tails.
pub fn truncated_normal(u: f64, mu: f64, s: f64, lo: f64, hi: f64) -> f64 {
    let z = 1.0 / (s * SQRT_2);
    let (a, b) = ((lo - mu) * z, (hi - mu) * z);
    let u = u.clamp(0.0, 1.0);
    let t = if a >= 0.0 {
        let (ea, eb) = (erfc(a), erfc(b));
        erfc_inv(ea - u * (ea - eb))
    } else if b <= 0.0 {
        let (ea, eb) = (erfc(-a), erfc(-b));
        -erfc_inv(eb + u * (ea - eb))
    } else {
        let (ea, eb) = (erf(a), erf(b));
        erf_inv(ea + u * (eb - ea))
    };
    let t = t.clamp(a, b);
    (mu + t / z).clamp(lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diffraction::{GaussianSurface, LobeGeometry};
    use crate::disk::gauss_legendre;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    #[test]
    fn truncated_normal_stays_in_range_and_inverts_its_cdf() {
        for (mu, s) in [
            (0.0, 1.0),
            (0.9, 1e-6),
            (0.5, 1e6),
            (5.0, 0.1),
            (-40.0, 1.0),
        ] {
            for i in 0..=100 {
                let u = i as f64 / 100.0;
                let x = truncated_normal(u, mu, s, -1.0, 1.0);
                assert!(
                    (-1.0..=1.0).contains(&x) && x.is_finite(),
                    "{mu} {s} {u}: {x}"
                );
            }
        }
        // CDF check: F(x(u)) = u for a moderate case, F from erf directly.
        let (mu, s) = (0.3, 0.7);
        let f = |x: f64| {
            erf_diff(-1.3 / (s * SQRT_2), (x - mu) / (s * SQRT_2))
                / erf_diff(-1.3 / (s * SQRT_2), 0.7 / (s * SQRT_2))
        };
        for u in [0.01, 0.3, 0.77, 0.999] {
            assert!((f(truncated_normal(u, mu, s, -1.0, 1.0)) - u).abs() < 1e-12);
        }
    }

    /// χ² test of a sampler against its pdf on a polar grid over the disk plus a "rejected" bin.
    /// Expected counts per bin by 16×16 Gauss–Legendre of the pdf; bins with expectation < 5 pooled.
    /// Returns the p-value (regularised upper incomplete gamma, puruspe::gammq).
    fn chi2_pvalue(samp: &EnvelopeSampler, rejection: bool, n: usize, seed: u64) -> f64 {
        const NR: usize = 16;
        const NA: usize = 24;
        let mut rng = Pcg64::seed_from_u64(seed);
        let norm = samp.normalised();
        let mut counts = vec![0f64; NR * NA + 1];
        for _ in 0..n {
            let s = if rejection {
                norm.sample_rejection(|| DVec2::new(rng.random(), rng.random()))
            } else {
                samp.sample(DVec2::new(rng.random(), rng.random()))
            };
            match s {
                Some(d) => {
                    let r2 = d.dir.x * d.dir.x + d.dir.y * d.dir.y;
                    let ir = ((r2 * NR as f64) as usize).min(NR - 1);
                    let a = d.dir.y.atan2(d.dir.x).rem_euclid(TAU);
                    let ia = ((a / TAU * NA as f64) as usize).min(NA - 1);
                    counts[ir * NA + ia] += 1.0;
                    // The returned pdf equals pdf() at the returned direction.
                    let p = if rejection {
                        norm.pdf(d.dir)
                    } else {
                        samp.pdf(d.dir)
                    };
                    assert!((d.pdf / p - 1.0).abs() < 1e-12);
                }
                None => counts[NR * NA] += 1.0,
            }
        }
        let mut expect = vec![0f64; NR * NA + 1];
        let mut total = 0.0;
        for ir in 0..NR {
            // Bin in r² ∈ [ir/NR, (ir+1)/NR]; r dr dψ = ½ d(r²) dψ.
            for ia in 0..NA {
                let p = gauss_legendre(
                    ir as f64 / NR as f64,
                    (ir + 1) as f64 / NR as f64,
                    16,
                    |r2| {
                        gauss_legendre(
                            ia as f64 * TAU / NA as f64,
                            (ia + 1) as f64 * TAU / NA as f64,
                            16,
                            |a| {
                                let r = r2.sqrt();
                                let v = DVec2::new(r * a.cos(), r * a.sin());
                                0.5 * if rejection {
                                    norm.pdf_plane(v)
                                } else {
                                    samp.pdf_plane(v)
                                }
                            },
                        )
                    },
                );
                expect[ir * NA + ia] = p * n as f64;
                total += p;
            }
        }
        expect[NR * NA] = (1.0 - total).max(0.0) * n as f64;
        let (mut chi2, mut dof, mut pool_o, mut pool_e) = (0.0, 0usize, 0.0, 0.0);
        for (o, e) in counts.iter().zip(&expect) {
            if *e < 5.0 {
                pool_o += o;
                pool_e += e;
            } else {
                chi2 += (o - e) * (o - e) / e;
                dof += 1;
            }
        }
        if pool_e >= 5.0 {
            chi2 += (pool_o - pool_e) * (pool_o - pool_e) / pool_e;
            dof += 1;
        } else {
            assert!(
                pool_o <= 5.0 + 5.0 * pool_e,
                "samples where the pdf is ~0: {pool_o} vs {pool_e}"
            );
        }
        // Wilson–Hilferty: (χ²/ν)^(1/3) is ≈ normal with mean 1 − 2/(9ν), variance 2/(9ν) (ν ≥ 30 here).
        let nu = (dof - 1) as f64;
        let v = 2.0 / (9.0 * nu);
        let z = ((chi2 / nu).cbrt() - (1.0 - v)) / v.sqrt();
        0.5 * erfc(z * FRAC_1_SQRT_2)
    }

    fn configs() -> Vec<(&'static str, EnvelopeSampler)> {
        let surf = GaussianSurface {
            q_m: 0.1e-6,
            sigma_s2_m2: 1e-12,
        };
        let k = |l: f64| TAU / l;
        let s15 = (15e-9f64).powi(2);
        let refl = |l: f64, s2: f64, sp: DVec2| {
            EnvelopeSampler::from_envelope(
                surf.envelope_w(s2),
                &LobeGeometry::reflection(k(l), sp),
                false,
            )
        };
        vec![
            ("wide 360 nm, normal", refl(360e-9, s15, DVec2::ZERO)),
            ("wide 830 nm, 65°", refl(830e-9, s15, DVec2::new(0.0, 0.9))),
            (
                "sigma2_min 1e-20",
                refl(550e-9, 1e-20, DVec2::new(0.5, 0.5)),
            ),
            ("narrow at 72°", refl(550e-9, 1e-12, DVec2::new(0.95, 0.0))),
            ("medium", refl(550e-9, 1e-14, DVec2::new(0.3, -0.4))),
            (
                "transmitted into glass",
                EnvelopeSampler::from_envelope(
                    surf.envelope_w(1e-14),
                    &LobeGeometry::transmission(k(500e-9), 1.0, 1.5, DVec2::new(0.6, 0.0)),
                    true,
                ),
            ),
            (
                "TIR centre outside disk",
                EnvelopeSampler::from_envelope(
                    surf.envelope_w(1e-13),
                    &LobeGeometry::transmission(k(500e-9), 1.5, 1.0, DVec2::new(0.0, 0.9)),
                    true,
                ),
            ),
        ]
    }

    #[test]
    fn envelope_sampling_matches_pdf_chi2() {
        // 7 configurations × 2 samplers: Šidák-corrected significance 0.01 → per-test 7.2e−4. The seed is
        // fixed, so the result is deterministic; a wrong pdf gives p ≈ 0 at these sample sizes.
        let cfgs = configs();
        let alpha = 1.0 - (1.0f64 - 0.01).powf(1.0 / (2.0 * cfgs.len() as f64));
        for (i, (name, s)) in cfgs.iter().enumerate() {
            for rej in [false, true] {
                let p = chi2_pvalue(s, rej, 200_000, 1000 + i as u64);
                assert!(p > alpha, "{name} (rejection {rej}): p = {p}");
            }
        }
    }

    #[test]
    fn acceptance_bounds_and_cosine_limit() {
        for (name, s) in configs() {
            let a = s.acceptance();
            if name.starts_with("TIR") {
                assert!(a > 0.0 && a < 1.0);
            } else {
                assert!((PI / 4.0 - 1e-9..=1.0).contains(&a), "{name}: {a}");
            }
        }
        // Very wide: the renormalised pdf is cosine-weighted, 1/π over the disk.
        let s = EnvelopeSampler::new(DVec2::new(0.3, 0.1), 1e9, false);
        for r in [DVec2::ZERO, DVec2::new(0.7, -0.7)] {
            assert!((s.normalised().pdf_plane(r) * PI - 1.0).abs() < 1e-9);
        }
        assert!((s.acceptance() - PI / 4.0).abs() < 1e-9);
    }

    #[test]
    fn no_nan_over_extremes() {
        let surfs = [
            GaussianSurface {
                q_m: 0.0,
                sigma_s2_m2: 1e-12,
            },
            GaussianSurface {
                q_m: 1e-6,
                sigma_s2_m2: 0.0,
            },
            GaussianSurface::from_um(0.5, 4.0),
        ];
        let mut rng = Pcg64::seed_from_u64(5);
        for surf in surfs {
            for lambda in [360e-9, 550e-9, 830e-9] {
                for s2 in [1e-20, 2.25e-16, 1e-12, 1e-8, 1.0] {
                    for sp in [
                        DVec2::ZERO,
                        DVec2::new(1.0, 0.0),
                        DVec2::new(0.0, 1.0 - 1e-12),
                        DVec2::new(0.6, 0.8),
                    ] {
                        for (ei, et, tr) in [
                            (1.0, 1.0, false),
                            (1.0, 1.5, true),
                            (1.5, 1.0, true),
                            (1.0, 1e3, true),
                        ] {
                            let k0 = TAU / lambda;
                            let geom = if tr {
                                LobeGeometry::transmission(k0, ei, et, sp)
                            } else {
                                LobeGeometry::reflection(k0 * ei, sp)
                            };
                            let smp =
                                EnvelopeSampler::from_envelope(surf.envelope_w(s2), &geom, tr);
                            assert!(smp.acceptance().is_finite());
                            for _ in 0..20 {
                                if let Some(d) = smp.sample(DVec2::new(rng.random(), rng.random()))
                                {
                                    assert!(d.dir.is_finite() && d.pdf.is_finite() && d.pdf > 0.0);
                                    assert!(smp.normalised().pdf(d.dir).is_finite());
                                }
                            }
                            let sm = surf.s_matrix(&glam::DMat3::from_diagonal(DVec3::new(
                                1.0 / s2,
                                1.0 / s2,
                                1e6,
                            )));
                            for r in [DVec2::ZERO, DVec2::new(0.999, 0.0), sp] {
                                let v = [
                                    surf.lobe_density(sm, &geom, r),
                                    surf.lobe_density_disk(sm, &geom, r),
                                    surf.d(sm, geom.h(r)),
                                    surf.envelope_d(s2, geom.h(r)),
                                ];
                                assert!(v.iter().all(|x| x.is_finite() && *x >= 0.0), "{v:?}");
                            }
                        }
                    }
                }
            }
        }
    }
}

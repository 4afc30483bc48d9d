//! A thin film on a substrate (plt-spec §6, issue 12): all internal reflections (Airy), s and p
//! separately, with the partial coherence of the incident light between the reflected beams.
//!
//! Light from a transparent medium n0 meets a film of real index n_f and thickness d over a substrate
//! η_s (complex: conductor or dielectric). The reflected field is the sum of beam 0 (r01, off the
//! top) and the beams m ≥ 1 that made m round trips in the film:
//!   a_m = t01 t10 r12 (r10 r12)^(m−1) e^(imδ),  δ = 2 k0 n_f d cos ϑ_f,
//! whose coherent sum is Airy's r = r01 + t01 t10 r12 e^(iδ)/(1 − r10 r12 e^(iδ))
//! (= (r01 + r12 e^(iδ))/(1 + r01 r12 e^(iδ)) by the Stokes relations), with the coefficients of
//! [`crate::fresnel::Fresnel`] (one convention for the whole crate).
//!
//! **Partial coherence.** Beam m leaves displaced from beam 0 by m·2d tan ϑ_f along the surface in the
//! plane of incidence, i.e. m·2d tan ϑ_f cos ϑ0 across the beam (the shear), and delayed by the extra
//! optical path m·2 n_f d cos ϑ_f (along it). With a Gaussian coherence function of transverse width
//! σ⊥ (in the plane of incidence) and longitudinal width σzz, beams m and n are mutually coherent by
//!   γ(m − n) = exp(−½ (m − n)² [(2d tan ϑ_f cos ϑ0)²/σ⊥² + (2 n_f d cos ϑ_f)²/σzz²]),
//! and the reflected coherency is C_out = Σ_{m,n} γ(m − n) J_m C J_n† with the diagonal Jones matrices
//! J_m = diag(a_s,m, a_p,m) (x̂ = s). For a diagonal Jones matrix this is the s/p Mueller form of
//! [`crate::fresnel::sp_mueller`] with |f_ss|² → Σγ a_s,m a_s,n*, |f_pp|² → Σγ a_p,m a_p,n*,
//! f_ss f_pp* → Σγ a_s,m a_p,n* ([`FilmReflection::mueller`]). γ ≡ 1 is Airy; γ(Δ ≠ 0) = 0 is the
//! incoherent multiple-reflection sum (not "no film"). At normal incidence the shear is 0: the result
//! does not depend on the transverse coherence.

use crate::fresnel::Fresnel;
use crate::mueller::Mueller;
use num_complex::Complex64;
use std::f64::consts::TAU;

type C = Complex64;

/// Largest number of reflected beams summed (the series is cut where |r10 r12|^m < 1e−12).
pub const MAX_BEAMS: usize = 256;

/// A film of index `n_f` (real) and thickness `d_m` under a medium `n0`, over a substrate `eta_s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThinFilm {
    pub n0: f64,
    pub n_f: f64,
    pub d_m: f64,
    pub eta_s: C,
}

/// The reflection of one wavelength at one angle: the beam amplitudes as a geometric series.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilmReflection {
    /// Beam 0 (s, p): r01.
    pub a0: [C; 2],
    /// Beam 1 (s, p): t01 t10 r12 e^(iδ).
    pub a1: [C; 2],
    /// Ratio of consecutive beams (s, p): r10 r12 e^(iδ).
    pub ratio: [C; 2],
    /// exp(−[(shear)²/σ⊥² + (path)²/σzz²]/2) for one step: γ(Δ) = gᐞ^(Δ²).
    pub g: f64,
    /// cos ϑ_f inside the film.
    pub cos_f: f64,
}

impl ThinFilm {
    /// The reflection of light at `cos0` (incident side), vacuum wavelength `lambda_m`, with
    /// transverse coherence width `sigma_perp_m` in the plane of incidence and longitudinal `sigma_zz_m`
    /// (`f64::INFINITY` for both: fully coherent, Airy).
    pub fn reflection(
        &self,
        cos0: f64,
        lambda_m: f64,
        sigma_perp_m: f64,
        sigma_zz_m: f64,
    ) -> FilmReflection {
        let cos0 = if cos0.is_nan() {
            0.0
        } else {
            cos0.clamp(0.0, 1.0)
        };
        let n_f = C::new(self.n_f, 0.0);
        let top = Fresnel::new(cos0, self.n0, n_f);
        // cos ϑ_f from Snell (the film is transparent; light from outside never meets TIR at its top).
        let cos_f = (top.eta_t_cos_t.re / self.n_f).clamp(0.0, 1.0);
        let up = Fresnel::new(cos_f, self.n_f, C::new(self.n0, 0.0));
        let bottom = Fresnel::new(cos_f, self.n_f, self.eta_s);
        let delta = 2.0 * TAU / lambda_m * self.n_f * self.d_m.max(0.0) * cos_f;
        let phase = C::from_polar(1.0, delta);
        let pair = |r01: C, t01: C, t10: C, r10: C, r12: C| {
            (r01, t01 * t10 * r12 * phase, r10 * r12 * phase)
        };
        let (s0, s1, sr) = pair(top.rs, top.ts, up.ts, up.rs, bottom.rs);
        let (p0, p1, pr) = pair(top.rp, top.tp, up.tp, up.rp, bottom.rp);
        let sin_f = (1.0 - cos_f * cos_f).max(0.0).sqrt();
        let d = self.d_m.max(0.0);
        let shear = if cos_f > 0.0 {
            2.0 * d * sin_f / cos_f * cos0
        } else {
            f64::INFINITY
        };
        let path = 2.0 * self.n_f * d * cos_f;
        let q = |x: f64, sigma: f64| {
            if x == 0.0 {
                0.0
            } else if !(sigma > 0.0) {
                f64::INFINITY
            } else {
                (x / sigma).powi(2)
            }
        };
        let e = 0.5 * (q(shear, sigma_perp_m) + q(path, sigma_zz_m));
        FilmReflection {
            a0: [s0, p0],
            a1: [s1, p1],
            ratio: [sr, pr],
            g: (-e).exp(),
            cos_f,
        }
    }
}

impl FilmReflection {
    /// The amplitudes a_0 … a_{M−1} of component `c` (0 = s, 1 = p) into `out`; returns M.
    fn amplitudes(&self, c: usize, out: &mut [C; MAX_BEAMS]) -> usize {
        out[0] = self.a0[c];
        let mut a = self.a1[c];
        let rho = self.ratio[c].norm();
        let mut n = 1;
        while n < MAX_BEAMS {
            out[n] = a;
            n += 1;
            a *= self.ratio[c];
            if a.norm() < 1e-12 * (self.a1[c].norm() + 1e-300) || rho == 0.0 {
                break;
            }
        }
        n
    }

    /// Σ_{m,n} γ(m − n) x_m y_n* for the two amplitude series.
    fn cross(&self, x: &[C], y: &[C]) -> C {
        let mut sum = C::new(0.0, 0.0);
        // γ(Δ) = g^(Δ²), tabulated up to the series length.
        let len = x.len().max(y.len());
        let mut gamma = [0.0f64; MAX_BEAMS];
        for (k, gk) in gamma.iter_mut().enumerate().take(len) {
            let v = self.g.powi((k * k) as i32);
            *gk = if v.is_finite() { v } else { 0.0 };
        }
        for (m, xm) in x.iter().enumerate() {
            for (n, yn) in y.iter().enumerate() {
                let g = gamma[m.abs_diff(n)];
                if g > 0.0 {
                    sum += xm * yn.conj() * g;
                }
            }
        }
        sum
    }

    /// (R_s, R_p): the reflectances of s- and p-polarised light.
    pub fn reflectance(&self) -> (f64, f64) {
        let (mut s, mut p) = ([C::new(0.0, 0.0); MAX_BEAMS], [C::new(0.0, 0.0); MAX_BEAMS]);
        let (ns, np) = (self.amplitudes(0, &mut s), self.amplitudes(1, &mut p));
        // A passive film reflects at most what arrives; the clamp only removes rounding (≤ 1e−6,
        // seen for lossless substrates at grazing incidence).
        (
            self.cross(&s[..ns], &s[..ns]).re.clamp(0.0, 1.0),
            self.cross(&p[..np], &p[..np]).re.clamp(0.0, 1.0),
        )
    }

    /// The Mueller matrix of the reflection in the s/p frames (x̂ = s), as
    /// [`crate::fresnel::sp_mueller`] with the partially coherent sums (module doc).
    pub fn mueller(&self) -> Mueller {
        let (mut s, mut p) = ([C::new(0.0, 0.0); MAX_BEAMS], [C::new(0.0, 0.0); MAX_BEAMS]);
        let (ns, np) = (self.amplitudes(0, &mut s), self.amplitudes(1, &mut p));
        let ss = self.cross(&s[..ns], &s[..ns]).re.clamp(0.0, 1.0);
        let pp = self.cross(&p[..np], &p[..np]).re.clamp(0.0, 1.0);
        let mut sp = self.cross(&s[..ns], &p[..np]);
        // |Σγ a_s a_p*| ≤ √(ss·pp) (Cauchy–Schwarz for the PSD form γ); guard rounding.
        let bound = (ss * pp).sqrt();
        if sp.norm() > bound && sp.norm() > 0.0 {
            sp *= bound / sp.norm();
        }
        let m00 = 0.5 * (ss + pp);
        let m01 = 0.5 * (ss - pp);
        Mueller::from_rows([
            [m00, m01, 0.0, 0.0],
            [m01, m00, 0.0, 0.0],
            [0.0, 0.0, sp.re, sp.im],
            [0.0, 0.0, -sp.im, sp.re],
        ])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fresnel::sp_mueller;

    fn scarab() -> ThinFilm {
        ThinFilm {
            n0: 1.0,
            n_f: 1.5,
            d_m: 3e-6,
            eta_s: C::new(0.2, 3.0),
        }
    }

    /// Airy's closed form (r01 + r12 e^(iδ))/(1 + r01 r12 e^(iδ)) with textbook Fresnel amplitudes
    /// written out here (not the crate's), s or p.
    fn airy(f: &ThinFilm, cos0: f64, lambda: f64, p: bool) -> f64 {
        let n0 = C::new(f.n0, 0.0);
        let nf = C::new(f.n_f, 0.0);
        let sin0 = (1.0 - cos0 * cos0).sqrt();
        let cf = (C::new(1.0, 0.0) - (n0 * sin0 / nf).powi(2)).sqrt();
        let mut cs = (C::new(1.0, 0.0) - (n0 * sin0 / f.eta_s).powi(2)).sqrt();
        if (f.eta_s * cs).im < 0.0 {
            cs = -cs;
        }
        let r = |a: C, ca: C, b: C, cb: C| {
            if p {
                (b * ca - a * cb) / (b * ca + a * cb)
            } else {
                (a * ca - b * cb) / (a * ca + b * cb)
            }
        };
        let r01 = r(n0, C::new(cos0, 0.0), nf, cf);
        let r12 = r(nf, cf, f.eta_s, cs);
        let e = C::from_polar(1.0, 2.0 * TAU / lambda * f.n_f * f.d_m * cf.re);
        ((r01 + r12 * e) / (C::new(1.0, 0.0) + r01 * r12 * e)).norm_sqr()
    }

    #[test]
    fn coherent_limit_is_airy_with_the_spec_figures() {
        let f = scarab();
        for (lambda, want) in [(550e-9, 0.853), (650e-9, 0.932)] {
            let (rs, rp) = f
                .reflection(1.0, lambda, f64::INFINITY, f64::INFINITY)
                .reflectance();
            let r = 0.5 * (rs + rp);
            assert!((r - want).abs() < 5e-4, "{lambda}: {r} vs {want}");
        }
        for cos0 in [1.0, 45f64.to_radians().cos(), 0.2, 0.0] {
            for lambda in [360e-9, 550e-9, 650e-9, 830e-9] {
                let (rs, rp) = f
                    .reflection(cos0, lambda, f64::INFINITY, f64::INFINITY)
                    .reflectance();
                let (ws, wp) = (airy(&f, cos0, lambda, false), airy(&f, cos0, lambda, true));
                assert!(
                    (rs - ws).abs() < 1e-6 && (rp - wp).abs() < 1e-6,
                    "cos {cos0} {lambda}: ({rs}, {rp}) vs ({ws}, {wp})"
                );
            }
        }
    }

    #[test]
    fn incoherent_limit_is_the_multiple_reflection_sum() {
        // σ → 0: the intensities of all beams add: R = R01 + T01² R12 /(1 − R10 R12) at normal incidence.
        let f = scarab();
        for lambda in [550e-9, 650e-9] {
            let fr = f.reflection(1.0, lambda, 1e-12, 1e-12);
            let (rs, rp) = fr.reflectance();
            let r01 = ((1.0 - 1.5) / 2.5f64).powi(2);
            let eta = f.eta_s;
            let r12 = ((C::new(1.5, 0.0) - eta) / (C::new(1.5, 0.0) + eta)).norm_sqr();
            let want = r01 + (1.0 - r01).powi(2) * r12 / (1.0 - r01 * r12);
            assert!((0.5 * (rs + rp) - want).abs() < 1e-9, "{rs} {rp} vs {want}");
            assert!((want - 0.90).abs() < 5e-3, "the spec's 0.90: {want}");
        }
    }

    #[test]
    fn normal_incidence_does_not_depend_on_the_transverse_coherence() {
        let f = scarab();
        let coherent = f
            .reflection(1.0, 550e-9, f64::INFINITY, f64::INFINITY)
            .reflectance();
        for sigma in [1e-9, 1e-7, 1e-5] {
            let r = f
                .reflection(1.0, 550e-9, sigma, f64::INFINITY)
                .reflectance();
            assert!((r.0 - coherent.0).abs() < 1e-12 && (r.1 - coherent.1).abs() < 1e-12);
        }
        // …but oblique light loses the fringes as σ⊥ falls, toward the incoherent sum.
        let c45 = 45f64.to_radians().cos();
        let inc = f
            .reflection(c45, 550e-9, 1e-12, f64::INFINITY)
            .reflectance();
        let coh = f
            .reflection(c45, 550e-9, f64::INFINITY, f64::INFINITY)
            .reflectance();
        let mid = f.reflection(c45, 550e-9, 3e-6, f64::INFINITY).reflectance();
        let (a, b, c) = (inc.0 + inc.1, coh.0 + coh.1, mid.0 + mid.1);
        assert!((c - a).abs() < (b - a).abs(), "{a} {c} {b}");
    }

    #[test]
    fn mueller_is_the_sp_form_and_physical() {
        let f = scarab();
        // Fully coherent: the Mueller of the Airy Jones matrix.
        let fr = f.reflection(0.6, 500e-9, f64::INFINITY, f64::INFINITY);
        let sum = |c: usize| {
            let mut out = [C::new(0.0, 0.0); MAX_BEAMS];
            let n = fr.amplitudes(c, &mut out);
            out[..n].iter().sum::<C>()
        };
        let want = sp_mueller(sum(0), sum(1));
        let got = fr.mueller();
        for i in 0..4 {
            for j in 0..4 {
                assert!((got.m(i, j) - want.m(i, j)).abs() < 1e-9, "{i}{j}");
            }
        }
        // Partially coherent: a passive, physical Mueller matrix (output DoP ≤ 1 for pure inputs).
        for sigma in [1e-8, 1e-6, 1e-5] {
            let m = f.reflection(0.5, 600e-9, sigma, 1e-4).mueller();
            for st in [
                [1.0, 1.0, 0.0, 0.0],
                [1.0, 0.0, 1.0, 0.0],
                [1.0, 0.0, 0.0, 1.0],
            ] {
                let o = m.apply(crate::stokes::Stokes::new(st[0], st[1], st[2], st[3]));
                assert!(
                    o.is_physical(1e-9) && o.0.x <= 1.0 + 1e-12,
                    "{sigma}: {o:?}"
                );
            }
        }
    }

    #[test]
    fn finite_at_the_extremes() {
        for d in [0.0, 1e-12, 3e-6, 1e-3] {
            for cos0 in [0.0, 1e-9, 1.0] {
                for lambda in [360e-9, 830e-9] {
                    for eta_s in [C::new(0.2, 3.0), C::new(1.5, 0.0), C::new(1.0, 1e9)] {
                        let f = ThinFilm {
                            n0: 1.0,
                            n_f: 1.33,
                            d_m: d,
                            eta_s,
                        };
                        for sigma in [0.0, 1e-9, f64::INFINITY] {
                            let (rs, rp) = f.reflection(cos0, lambda, sigma, sigma).reflectance();
                            assert!(
                                rs.is_finite()
                                    && rp.is_finite()
                                    && rs <= 1.0 + 1e-8
                                    && rp <= 1.0 + 1e-8,
                                "d {d} cos {cos0} {lambda} {eta_s} σ {sigma}: {rs} {rp}"
                            );
                        }
                    }
                }
            }
        }
        // d → 0: the bare substrate.
        let f = ThinFilm {
            n0: 1.0,
            n_f: 1.5,
            d_m: 0.0,
            eta_s: C::new(0.2, 3.0),
        };
        let (rs, _) = f
            .reflection(1.0, 550e-9, f64::INFINITY, f64::INFINITY)
            .reflectance();
        let bare = Fresnel::new(1.0, 1.0, C::new(0.2, 3.0)).reflectance().0;
        assert!((rs - bare).abs() < 1e-9, "{rs} vs {bare}");
    }
}

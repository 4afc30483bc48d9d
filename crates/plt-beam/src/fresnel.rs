//! Complex Fresnel amplitude coefficients and their Mueller matrices in the s/p frame with x̂ = s.
//!
//! plt-spec §1 (conventions, e^(−iωt), η = n + iκ, κ ≥ 0):
//! r_s = (ηi cos ϑi − ηt cos ϑt)/(ηi cos ϑi + ηt cos ϑt), r_p = (ηt cos ϑi − ηi cos ϑt)/(ηt cos ϑi + ηi cos ϑt),
//! t_s = 2ηi cos ϑi/(ηi cos ϑi + ηt cos ϑt), t_p = 2ηi cos ϑi/(ηt cos ϑi + ηi cos ϑt).
//! ηt cos ϑt = √(ηt² − ηi² sin²ϑi) is taken on the branch with Im ≥ 0 (a decaying transmitted wave), which
//! gives |r| = 1 under total internal reflection and passive conductors.
//!
//! Mueller form (Eq. 29, spec §6): derived from the Jones matrix diag(f_ss, f_pp) between the incident
//! s/p frame (s, (−ŝ)×s, −ŝ) and the outgoing one (s, r̂×s, r̂) of [`crate::frame::Frame::sp_frames`]:
//! m00 = (|f_ss|²+|f_pp|²)/2, m01 = m10 = (|f_ss|²−|f_pp|²)/2, m22 = m33 = Re(f_ss f_pp*),
//! m23 = +Im(f_ss f_pp*) = −m32 (sign from the Jones derivation; the paper's m01 sign is for x̂ = p).
//! Times T into the s/p frame, as the caller composes with [`crate::mueller::Mueller::rotation`].
//! Transmission carries the power factor Re(ηt cos ϑt)/(ηi cos ϑi) so that R + T = 1 (energy per unit
//! area of interface); the radiance scaling (ηt/ηi)² of a refracted beam is [`radiance_scale`].

use crate::jones::Jones;
use crate::mueller::Mueller;
use num_complex::Complex64;

type C = Complex64;

/// The four amplitude coefficients at one angle, plus ηt cos ϑt.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fresnel {
    pub rs: C,
    pub rp: C,
    pub ts: C,
    pub tp: C,
    /// cos ϑi used (clamped to [0, 1]).
    pub cos_i: f64,
    /// ηt cos ϑt (complex; purely imaginary under total internal reflection).
    pub eta_t_cos_t: C,
    /// ηi (real: the incident medium is transparent).
    pub eta_i: f64,
    /// ηt.
    pub eta_t: C,
}

impl Fresnel {
    /// Coefficients for incidence at `cos_i` (clamped to [0, 1]) from a medium of real index `eta_i`
    /// onto `eta_t` (complex for conductors). Index-matched grazing (0/0) gives r = 0, t = 1.
    ///
    /// Inlined so that callers reading only the reflection (the six Hessian evaluations of every
    /// rough lobe, [`Self::sp_sum_diff`]) do not pay for the transmission's two divisions.
    #[inline]
    pub fn new(cos_i: f64, eta_i: f64, eta_t: C) -> Self {
        let ci = if cos_i.is_nan() {
            0.0
        } else {
            cos_i.clamp(0.0, 1.0)
        };
        let ei = C::new(eta_i, 0.0);
        // ηt² − ηi² sin²ϑi written as (ηt² − ηi²) + ηi² cos²ϑi: exact for index-matched media and
        // accurate at grazing incidence.
        let mut etc = ((eta_t * eta_t - ei * ei) + ei * ei * (ci * ci)).sqrt();
        if etc.im < 0.0 {
            etc = -etc;
        }
        let nic = ei * ci; // ηi cos ϑi
        let ets2 = eta_t * eta_t;
        let den_s = nic + etc;
        // r_p multiplied through by ηt: (ηt² cos ϑi − ηi ηt cos ϑt)/(ηt² cos ϑi + ηi ηt cos ϑt).
        let den_p = ets2 * ci + ei * etc;
        let (rs, ts) = match (cdiv(nic - etc, den_s), cdiv(2.0 * nic, den_s)) {
            (Some(r), Some(t)) => (r, t),
            _ => (C::new(0.0, 0.0), C::new(1.0, 0.0)),
        };
        let (rp, tp) = match (
            cdiv(ets2 * ci - ei * etc, den_p),
            cdiv(2.0 * nic * eta_t, den_p),
        ) {
            (Some(r), Some(t)) => (r, t),
            _ => (C::new(0.0, 0.0), C::new(1.0, 0.0)),
        };
        Self {
            rs,
            rp,
            ts,
            tp,
            cos_i: ci,
            eta_t_cos_t: etc,
            eta_i,
            eta_t,
        }
    }

    /// (m00 + m10, m00 − m10) of [`Self::reflection_mueller`] scaled by `k` (reflection) or of
    /// [`Self::transmission_mueller`] scaled by `k` (`transmit`), computed by the same operations as
    /// those matrices' entries (so bit-identical to reading them off `.scale(k)`), without building them.
    #[inline]
    pub fn sp_sum_diff(&self, transmit: bool, k: f64) -> (f64, f64) {
        let (fs, fp, f) = if transmit {
            let nic = self.eta_i * self.cos_i;
            let f = if nic > 0.0 {
                (self.eta_t_cos_t.re / nic).max(0.0)
            } else {
                0.0
            };
            (self.ts, self.tp, Some(f))
        } else {
            (self.rs, self.rp, None)
        };
        let (a, b) = (fs.norm_sqr(), fp.norm_sqr());
        let (mut m00, mut m01) = (0.5 * (a + b), 0.5 * (a - b));
        if let Some(f) = f {
            m00 *= f;
            m01 *= f;
        }
        let (m00, m10) = (m00 * k, m01 * k);
        (m00 + m10, m00 - m10)
    }

    /// Power reflectances (R_s, R_p) = (|r_s|², |r_p|²).
    pub fn reflectance(&self) -> (f64, f64) {
        (self.rs.norm_sqr(), self.rp.norm_sqr())
    }

    /// Power transmittances (T_s, T_p) = Re(ηt cos ϑt)/(ηi cos ϑi) · (|t_s|², |t_p|²), so that
    /// R + T = 1 for transparent media (the energy-flux factor; for absorbing ηt it is the usual
    /// approximation). 0 at grazing incidence and under total internal reflection.
    pub fn transmittance(&self) -> (f64, f64) {
        let nic = self.eta_i * self.cos_i;
        if nic <= 0.0 {
            return (0.0, 0.0);
        }
        let f = (self.eta_t_cos_t.re / nic).max(0.0);
        (f * self.ts.norm_sqr(), f * self.tp.norm_sqr())
    }

    /// Unpolarised reflectance (R_s + R_p)/2.
    pub fn reflectance_unpolarised(&self) -> f64 {
        let (s, p) = self.reflectance();
        0.5 * (s + p)
    }

    /// Reflection Jones matrix diag(r_s, r_p) between the s/p frames (x̂ = s).
    pub fn reflection_jones(&self) -> Jones {
        Jones::diag(self.rs, self.rp)
    }

    /// Transmission Jones matrix diag(t_s, t_p) scaled by √(power factor), so its Mueller m00 is the
    /// power transmittance.
    pub fn transmission_jones(&self) -> Jones {
        let nic = self.eta_i * self.cos_i;
        let f = if nic > 0.0 {
            (self.eta_t_cos_t.re / nic).max(0.0)
        } else {
            0.0
        };
        Jones::diag(self.ts, self.tp).scale(C::new(f.sqrt(), 0.0))
    }

    /// Reflection Mueller matrix in the s/p frames (Eq. 29 with x̂ = s), closed form.
    pub fn reflection_mueller(&self) -> Mueller {
        sp_mueller(self.rs, self.rp)
    }

    /// Transmission Mueller matrix in the s/p frames: Eq. 29 with f = t, times the power factor.
    pub fn transmission_mueller(&self) -> Mueller {
        let nic = self.eta_i * self.cos_i;
        let f = if nic > 0.0 {
            (self.eta_t_cos_t.re / nic).max(0.0)
        } else {
            0.0
        };
        sp_mueller(self.ts, self.tp).scale(f)
    }
}

/// a/b scaled by the larger component of b first (num-complex's a·b̄/|b|² underflows for |b| < 1e−154).
/// `None` for b = 0 or a non-finite quotient.
#[inline]
fn cdiv(a: C, b: C) -> Option<C> {
    let s = b.re.abs().max(b.im.abs());
    if !(s > 0.0) || !s.is_finite() {
        return None;
    }
    let q = (a / s) / (b / s);
    q.is_finite().then_some(q)
}

/// Eq. (29) in the s/p frame with x̂ = s for diag(f_ss, f_pp).
pub fn sp_mueller(fss: C, fpp: C) -> Mueller {
    let a = fss.norm_sqr();
    let b = fpp.norm_sqr();
    let z = fss * fpp.conj();
    let (m00, m01) = (0.5 * (a + b), 0.5 * (a - b));
    Mueller::from_rows([
        [m00, m01, 0.0, 0.0],
        [m01, m00, 0.0, 0.0],
        [0.0, 0.0, z.re, z.im],
        [0.0, 0.0, -z.im, z.re],
    ])
}

/// Radiance scale of a refracted beam, (ηt/ηi)² (n² law; multiply the transmitted radiance by it
/// when transporting radiance, divide when transporting importance).
pub fn radiance_scale(eta_i: f64, eta_t: f64) -> f64 {
    let r = eta_t / eta_i;
    if r.is_finite() {
        r * r
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `sp_sum_diff` is bit-identical to reading (m00 ± m10) off the scaled Mueller matrices.
    #[test]
    fn sp_sum_diff_is_the_scaled_mueller_entries() {
        for eta in [C::new(1.5, 0.0), C::new(0.2, 3.0), C::new(1.0 / 1.5, 0.0)] {
            for cos in [0.0, 0.1, 0.5, 0.77, 1.0] {
                let f = Fresnel::new(cos, 1.0, eta);
                for k in [1.0, 0.3] {
                    let r = f.reflection_mueller().scale(k);
                    let t = f.transmission_mueller().scale(k);
                    let pick = |m: &Mueller| (m.m(0, 0) + m.m(1, 0), m.m(0, 0) - m.m(1, 0));
                    assert_eq!(f.sp_sum_diff(false, k), pick(&r));
                    assert_eq!(f.sp_sum_diff(true, k), pick(&t));
                }
            }
        }
    }
    use crate::stokes::Stokes;

    fn c(re: f64) -> C {
        C::new(re, 0.0)
    }

    #[test]
    fn normal_incidence_dielectric() {
        for n in [1.0001, 1.33, 1.5, 2.4, 4.0] {
            let f = Fresnel::new(1.0, 1.0, c(n));
            let r0 = ((n - 1.0) / (n + 1.0)).powi(2);
            let (rs, rp) = f.reflectance();
            assert!((rs - r0).abs() < 1e-15 && (rp - r0).abs() < 1e-15);
            let (ts, tp) = f.transmittance();
            assert!((ts - (1.0 - r0)).abs() < 1e-15 && (tp - (1.0 - r0)).abs() < 1e-15);
        }
    }

    #[test]
    fn brewster_angle_and_s_polarised_reflection() {
        for n in [1.33, 1.5, 2.0] {
            let theta_b = f64::atan(n);
            let f = Fresnel::new(theta_b.cos(), 1.0, c(n));
            assert!(f.rp.norm() < 1e-15, "{n}: {}", f.rp);
            let out = f.reflection_mueller().apply(Stokes::unpolarised(1.0));
            // Fully s-polarised (= x̂, S1/S0 = +1), intensity R_s/2.
            assert!(
                (out.0.y / out.0.x - 1.0).abs() < 1e-14
                    && (out.0.x - 0.5 * f.rs.norm_sqr()).abs() < 1e-15
            );
        }
    }

    #[test]
    fn energy_conservation_dielectric_all_angles() {
        for (ni, nt) in [(1.0, 1.5), (1.5, 1.0), (1.0, 1.0), (1.33, 2.4)] {
            for i in 0..=200 {
                let ci = i as f64 / 200.0;
                let f = Fresnel::new(ci, ni, c(nt));
                let (rs, rp) = f.reflectance();
                let (ts, tp) = f.transmittance();
                if ci > 0.0 {
                    assert!(
                        (rs + ts - 1.0).abs() < 1e-13 && (rp + tp - 1.0).abs() < 1e-13,
                        "{ni}->{nt} cos {ci}"
                    );
                }
            }
        }
    }

    #[test]
    fn total_internal_reflection() {
        let (ni, nt) = (1.5, 1.0);
        let sin_c = nt / ni;
        for sin_i in [sin_c + 1e-12, 0.7, 0.9, 0.999999, 1.0] {
            let ci = (1.0f64 - sin_i * sin_i).sqrt();
            let f = Fresnel::new(ci, ni, c(nt));
            assert!((f.rs.norm() - 1.0).abs() < 1e-12 && (f.rp.norm() - 1.0).abs() < 1e-12);
            assert_eq!(f.transmittance(), (0.0, 0.0));
            // Phase of r_s: −2 atan(√(sin²ϑi − n²)/cos ϑi), n = nt/ni (Born & Wolf §1.5.4, e^(−iωt)).
            let n = nt / ni;
            let expect = -2.0 * ((sin_i * sin_i - n * n).max(0.0).sqrt()).atan2(ci);
            let got = f.rs.arg();
            let d = (got - expect).rem_euclid(std::f64::consts::TAU);
            assert!(
                d.min(std::f64::consts::TAU - d) < 1e-9,
                "{sin_i}: {got} vs {expect}"
            );
        }
    }

    #[test]
    fn grazing_incidence_reflects_everything() {
        for eta in [c(1.5), C::new(0.2, 3.0), C::new(1.0, 100.0)] {
            let f = Fresnel::new(0.0, 1.0, eta);
            assert!((f.rs.norm() - 1.0).abs() < 1e-15 && (f.rp.norm() - 1.0).abs() < 1e-15);
            // Near-grazing: |r|² → 1 continuously (error O(cos ϑi)).
            let f = Fresnel::new(1e-8, 1.0, eta);
            assert!(1.0 - f.reflectance_unpolarised() < 1e-6);
        }
    }

    #[test]
    fn conductor_normal_incidence_and_large_k() {
        // R = ((n−1)² + κ²)/((n+1)² + κ²) at normal incidence.
        for (n, k) in [(0.2, 3.0), (1.0, 100.0), (0.05, 1e4), (2.5, 0.0)] {
            let f = Fresnel::new(1.0, 1.0, C::new(n, k));
            let r = ((n - 1.0) * (n - 1.0) + k * k) / ((n + 1.0) * (n + 1.0) + k * k);
            let (rs, rp) = f.reflectance();
            assert!((rs - r).abs() < 1e-14 && (rp - r).abs() < 1e-14, "{n}+{k}i");
        }
        // κ → ∞: a perfect mirror at every angle, Mueller diag(1,1,−1,−1) at normal incidence.
        let f = Fresnel::new(1.0, 1.0, C::new(0.0, 1e9));
        let m = f.reflection_mueller();
        let want = [
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, -1.0, 0.0],
            [0.0, 0.0, 0.0, -1.0],
        ];
        for (i, row) in want.iter().enumerate() {
            for (j, w) in row.iter().enumerate() {
                assert!((m.m(i, j) - w).abs() < 1e-8, "m{i}{j} = {}", m.m(i, j));
            }
        }
        for ci in [0.0, 0.1, 0.5, 0.9] {
            let f = Fresnel::new(ci, 1.0, C::new(0.3, 1e6));
            assert!(f.reflectance_unpolarised() > 1.0 - 1e-5);
        }
    }

    #[test]
    fn mueller_equals_jones_derivation() {
        for (ci, eta) in [
            (0.3, c(1.5)),
            (0.8, C::new(0.2, 3.0)),
            (0.2, c(1.0 / 1.5)),
            (1.0, C::new(1.0, 100.0)),
        ] {
            let f = Fresnel::new(ci, 1.0, eta);
            let (a, b) = (f.reflection_mueller(), f.reflection_jones().to_mueller());
            let (ta, tb) = (
                f.transmission_mueller(),
                f.transmission_jones().to_mueller(),
            );
            for i in 0..4 {
                for j in 0..4 {
                    assert!((a.m(i, j) - b.m(i, j)).abs() < 1e-14);
                    assert!((ta.m(i, j) - tb.m(i, j)).abs() < 1e-14);
                }
            }
        }
    }

    #[test]
    fn finite_and_physical_over_extremes() {
        let etas = [
            c(1.0),
            c(1.5),
            c(1.0 / 1.5),
            C::new(0.2, 3.0),
            C::new(1.0, 100.0),
            C::new(0.05, 1e4),
            C::new(1.5, 1e-9),
        ];
        for eta_i in [1.0, 1.5] {
            for eta in etas {
                for ci in [
                    0.0,
                    1e-300,
                    1e-12,
                    1e-6,
                    0.3,
                    0.7,
                    0.999999,
                    1.0,
                    -0.5,
                    f64::NAN,
                ] {
                    let f = Fresnel::new(ci, eta_i, eta);
                    let all = [f.rs, f.rp, f.ts, f.tp, f.eta_t_cos_t];
                    assert!(
                        all.iter().all(|z| z.is_finite()),
                        "{eta_i} {eta} {ci}: {f:?}"
                    );
                    let (rs, rp) = f.reflectance();
                    assert!(
                        rs <= 1.0 + 1e-12 && rp <= 1.0 + 1e-12,
                        "{eta_i} {eta} {ci}: {rs} {rp}"
                    );
                    for m in [f.reflection_mueller(), f.transmission_mueller()] {
                        assert!(m.0.is_finite());
                        let out = m.apply(Stokes::new(1.0, 0.3, -0.5, 0.6));
                        assert!(out.is_physical(1e-9), "{out:?}");
                        if let Some(d) = m.decompose() {
                            assert!(d.r.is_finite() && d.phi_z.is_finite());
                        }
                    }
                }
            }
        }
    }
}

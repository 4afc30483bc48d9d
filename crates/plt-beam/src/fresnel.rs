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

/// (R, dR/dμ, d²R/dμ²) of the power reflectances R_s = |r_s|² and R_p = |r_p|² at cos ϑi = μ for
/// light from index 1 onto the relative index η, [`Fresnel::new`]`(μ, 1, η)`'s (same branch of
/// ηt cos ϑt = w = √(η² − 1 + μ²), Im w ≥ 0), in closed form: with w′ = μ/w, w″ = (η² − 1)/w³ and
/// r = N/D (N = μ − w, D = μ + w for s; N = η²μ − w, D = η²μ + w for p),
/// r′ = (N′D − ND′)/D², r″ = (N″D − ND″)/D² − 2D′(N′D − ND′)/D³, R′ = 2 Re(r̄ r′),
/// R″ = 2 Re(r̄ r″) + 2|r′|². None where it is not finite (w = 0 or D = 0: grazing or index-matched).
pub fn reflectance_sp_derivatives(mu: f64, eta: C) -> Option<[[f64; 3]; 2]> {
    let e2 = eta * eta;
    let em1 = e2 - 1.0;
    let mut w = (em1 + mu * mu).sqrt();
    if w.im < 0.0 {
        w = -w;
    }
    let wp = mu / w;
    let wpp = em1 / (w * w * w);
    let one = |n: C, d: C, np: C, dp: C| -> [f64; 3] {
        let (npp, dpp) = (-wpp, wpp);
        let r = n / d;
        let q = np * d - n * dp;
        let d2 = d * d;
        let r1 = q / d2;
        let r2 = (npp * d - n * dpp) / d2 - dp * q * 2.0 / (d2 * d);
        [
            r.norm_sqr(),
            2.0 * (r.conj() * r1).re,
            2.0 * (r.conj() * r2).re + 2.0 * r1.norm_sqr(),
        ]
    };
    let mu_c = C::new(mu, 0.0);
    let s = one(mu_c - w, mu_c + w, 1.0 - wp, 1.0 + wp);
    let p = one(e2 * mu - w, e2 * mu + w, e2 - wp, e2 + wp);
    let all = s.iter().chain(p.iter()).all(|v| v.is_finite());
    all.then_some([s, p])
}

/// Ũx, Ũy of Eq. 19 for reflection about the wave half-vector in closed form: the Hessians, with
/// respect to the offset ρ of the outgoing direction r̂ → (r̂ + ρx x̂ + ρy ŷ)/|…| (x̂, ŷ orthonormal,
/// ⊥ r̂: [`crate::shape_matrix::offset_direction`]), of g(ρ) = cos ϑo · R(ŝ·ĥ) with ĥ ∝ ŝ + r̂ and
/// R = |r_s|², |r_p|² ([`reflectance_sp_derivatives`]; index 1 on the light's side, relative index
/// η), what the finite differences of [`crate::shape_matrix::hessian_fd_pair`] approximate.
///
/// With t = ŝ·r̂ and z = r̂_z: t(ρ) = (t₀ + a·ρ)/√(1 + |ρ|²), a = (ŝ·x̂, ŝ·ŷ), so ∇t = a and
/// Hess t = −t₀ I (likewise z with b = (x̂_z, ŷ_z)); ŝ·ĥ = μ = √((1 + t)/2), so F(t) = R(μ) has
/// F′ = R′/(4μ), F″ = R″/(16μ²) − R′/(16μ³), and
/// Hess g = −z₀(F + t₀F′) I + F′(b aᵀ + a bᵀ) + z₀ F″ a aᵀ.
/// ŝ and r̂ unit, both above the surface (r̂_z > 0); None otherwise or where R's derivatives are
/// not finite (callers fall back to finite differences).
pub fn half_vector_reflection_hessians(
    s: glam::DVec3,
    r: glam::DVec3,
    x: glam::DVec3,
    y: glam::DVec3,
    eta: C,
) -> Option<(glam::DMat2, glam::DMat2)> {
    use glam::{DMat2, DVec2};
    let (t0, z0) = (s.dot(r), r.z);
    let mu2 = 0.5 * (1.0 + t0);
    if !(z0 > 0.0 && s.z > 0.0 && mu2 > 1e-12) {
        return None;
    }
    let mu = mu2.sqrt();
    let [rs, rp] = reflectance_sp_derivatives(mu.min(1.0), eta)?;
    let a = DVec2::new(s.dot(x), s.dot(y));
    let b = DVec2::new(x.z, y.z);
    let outer = |u: DVec2, v: DVec2| DMat2::from_cols(u * v.x, u * v.y);
    let ab = outer(b, a) + outer(a, b);
    let aa = outer(a, a);
    let hess = |[f, r1, r2]: [f64; 3]| {
        let f1 = r1 / (4.0 * mu);
        let f2 = r2 / (16.0 * mu2) - r1 / (16.0 * mu2 * mu);
        DMat2::from_diagonal(DVec2::splat(-z0 * (f + t0 * f1))) + ab * f1 + aa * (z0 * f2)
    };
    Some((hess(rs), hess(rp)))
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

    /// Fine central differences of R(μ) from `Fresnel::new` against the closed form: steps 2e-4 and
    /// 1e-4 with Richardson extrapolation (truncation O(h⁴), so also near the total-internal-reflection
    /// edge where R″′ is large; rounding ≈ 1e−16/h² ≈ 1e−8 for the second derivative).
    #[test]
    fn reflectance_derivatives_match_fine_differences() {
        let etas = [
            C::new(1.5, 0.0),
            C::new(1.0 / 1.5, 0.0),
            C::new(0.2, 3.0),
            C::new(2.5, 3.4),
            C::new(1.1, 0.01),
        ];
        let r = |mu: f64, eta: C| Fresnel::new(mu, 1.0, eta).reflectance();
        for eta in etas {
            for mu in [0.05, 0.2, 0.5, 0.7, 0.8, 0.9, 0.98] {
                let Some([ds, dp]) = reflectance_sp_derivatives(mu, eta) else {
                    panic!("η {eta} μ {mu}: not finite")
                };
                for (d, f) in [(ds, (|v| v.0) as fn((f64, f64)) -> f64), (dp, |v| v.1)] {
                    let f0 = f(r(mu, eta));
                    let diffs = |h: f64| {
                        let (fm, fp) = (f(r(mu - h, eta)), f(r(mu + h, eta)));
                        ((fp - fm) / (2.0 * h), (fp - 2.0 * f0 + fm) / (h * h))
                    };
                    // Richardson: (4 D(h/2) − D(h))/3 cancels the h² term of both differences.
                    let ((a1, a2), (b1, b2)) = (diffs(2e-4), diffs(1e-4));
                    let (d1, d2) = ((4.0 * b1 - a1) / 3.0, (4.0 * b2 - a2) / 3.0);
                    assert!(
                        (d[0] - f0).abs() < 1e-14,
                        "η {eta} μ {mu}: R {} vs {f0}",
                        d[0]
                    );
                    assert!(
                        (d[1] - d1).abs() < 1e-7 * (1.0 + d1.abs()),
                        "η {eta} μ {mu}: R′ {} vs {d1}",
                        d[1]
                    );
                    assert!(
                        (d[2] - d2).abs() < 1e-5 * (1.0 + d2.abs()),
                        "η {eta} μ {mu}: R″ {} vs {d2}",
                        d[2]
                    );
                }
            }
        }
    }

    /// The closed-form Hessians of cos ϑo·R(ŝ·ĥ) against fine central differences of the function
    /// the renderer's finite differences evaluate (offset direction, half-vector, `Fresnel::new`):
    /// central differences (mixed one included) at steps 2e-4 and 1e-4 with Richardson
    /// extrapolation, a reference good to ≈ 1e−8 of the Hessian's size (rounding ≈ 1e−16/h²); also
    /// how far the production rule (step 1e-3, forward mixed difference) is from it.
    #[test]
    fn half_vector_hessians_match_fine_differences() {
        use glam::{DMat2, DVec2, DVec3};
        use rand::{Rng, SeedableRng};
        let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
        let g = |s: DVec3, rr: DVec3, eta: C| {
            let h = (s + rr).normalize_or_zero();
            Fresnel::new(s.dot(h).abs(), 1.0, eta).sp_sum_diff(false, rr.z.abs())
        };
        for eta in [
            C::new(1.5, 0.0),
            C::new(0.2, 3.0),
            C::new(2.5, 3.4),
            C::new(1.0 / 1.5, 0.0),
        ] {
            let (mut worst, mut worst_prod) = (0.0f64, 0.0f64);
            for _ in 0..200 {
                let dir = |rng: &mut rand_pcg::Pcg64| {
                    let z: f64 = rng.random_range(0.05..1.0);
                    let a: f64 = rng.random_range(0.0..std::f64::consts::TAU);
                    let q = (1.0 - z * z).sqrt();
                    DVec3::new(q * a.cos(), q * a.sin(), z)
                };
                let (s, r) = (dir(&mut rng), dir(&mut rng));
                let x = r.cross(DVec3::new(0.3, -0.8, 0.5)).normalize();
                let y = r.cross(x);
                let Some((hx, hy)) = half_vector_reflection_hessians(s, r, x, y, eta) else {
                    // Only at the total-internal-reflection edge (w = 0) of the inner side.
                    assert!(eta.re < 1.0, "η {eta}: no closed form at s {s} r {r}");
                    continue;
                };
                let at =
                    |rho: DVec2| g(s, crate::shape_matrix::offset_direction(r, x, y, rho), eta);
                let central = |h: f64, pick: fn((f64, f64)) -> f64| {
                    let f = |a: f64, b: f64| pick(at(DVec2::new(a * h, b * h)));
                    let fxx = (f(1.0, 0.0) - 2.0 * f(0.0, 0.0) + f(-1.0, 0.0)) / (h * h);
                    let fyy = (f(0.0, 1.0) - 2.0 * f(0.0, 0.0) + f(0.0, -1.0)) / (h * h);
                    let fxy =
                        (f(1.0, 1.0) - f(1.0, -1.0) - f(-1.0, 1.0) + f(-1.0, -1.0)) / (4.0 * h * h);
                    DMat2::from_cols(DVec2::new(fxx, fxy), DVec2::new(fxy, fyy))
                };
                // Richardson over steps 2e-4 and 1e-4: O(h⁴).
                let fine = |h: f64, pick: fn((f64, f64)) -> f64| {
                    (central(h, pick) * 4.0 - central(2.0 * h, pick)) * (1.0 / 3.0)
                };
                let (px, py) = crate::shape_matrix::hessian_fd_pair(at, 1e-3);
                for (an, fd, prod) in [(hx, fine(1e-4, |v| v.0), px), (hy, fine(1e-4, |v| v.1), py)]
                {
                    let size = fd
                        .abs()
                        .to_cols_array()
                        .iter()
                        .fold(0.0f64, |m, v| m.max(*v));
                    let err = (an - fd)
                        .abs()
                        .to_cols_array()
                        .iter()
                        .fold(0.0f64, |m, v| m.max(*v));
                    // Inside total internal reflection R ≡ 1 (all derivatives of R vanish).
                    assert!(
                        err <= 1e-6 * size.max(1e-3),
                        "η {eta} s {s} r {r}: {an} vs {fd}"
                    );
                    let e = (prod - fd)
                        .abs()
                        .to_cols_array()
                        .iter()
                        .fold(0.0f64, |m, v| m.max(*v));
                    worst = worst.max(err / size.max(1e-3));
                    worst_prod = worst_prod.max(e / size.max(1e-3));
                }
            }
            eprintln!(
                "η {eta}: closed form {worst:.1e}, production differences {worst_prod:.1e} of the Hessian from the reference"
            );
        }
    }
}

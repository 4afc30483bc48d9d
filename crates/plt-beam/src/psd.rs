//! Surface power spectral densities p(ζ) (ζ in rad/m), normalised with the unitary transform of Eq. (2)
//! so that the autocorrelation at zero is q²: ∫ p d²ζ = 2π q².
//!
//! - Gaussian (Eq. 27): autocorrelation q² g_{σs²}(d), p(ζ) = q² σs² g_{σs⁻²}(ζ) = q² σs² exp(−½ σs² |ζ|²).
//! - K-correlation / ABC (Church & Takacs), a "fractal" model with a long tail (welcome in issue 4):
//!   p(ζ) = A / (1 + B²|ζ|²)^((C+1)/2), C > 1, with A = q² B² (C − 1) so that ∫ p d²ζ = 2π q².
//!   Its diffraction operator is [`crate::rough_surface::RoughSurface::k_correlation`].

use glam::DVec2;
use std::f64::consts::TAU;

/// Gaussian PSD (Eq. 27).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaussianPsd {
    /// rms height q (m).
    pub q_m: f64,
    /// Correlation length squared σs² (m²).
    pub sigma_s2_m2: f64,
}

impl GaussianPsd {
    /// p(ζ) = q² σs² exp(−½ σs² |ζ|²).
    pub fn eval(&self, zeta: DVec2) -> f64 {
        self.q_m
            * self.q_m
            * self.sigma_s2_m2
            * (-0.5 * self.sigma_s2_m2 * zeta.length_squared()).exp()
    }

    /// ∫ p d²ζ = 2π q².
    pub fn total(&self) -> f64 {
        TAU * self.q_m * self.q_m
    }
}

/// K-correlation (ABC) PSD.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KCorrelationPsd {
    /// rms height q (m).
    pub q_m: f64,
    /// B (m): inverse knee frequency.
    pub b_m: f64,
    /// C > 1: the fall-off exponent (p ∝ ζ^−(C+1) at high frequency). Values ≤ 1 are clamped to 1 + 1e−6.
    pub c: f64,
}

impl KCorrelationPsd {
    fn c_eff(&self) -> f64 {
        self.c.max(1.0 + 1e-6)
    }

    /// A = q² B² (C − 1).
    pub fn a(&self) -> f64 {
        self.q_m * self.q_m * self.b_m * self.b_m * (self.c_eff() - 1.0)
    }

    /// p(ζ) = A / (1 + B²|ζ|²)^((C+1)/2).
    pub fn eval(&self, zeta: DVec2) -> f64 {
        let x = self.b_m * self.b_m * zeta.length_squared();
        self.a() * (-(0.5 * (self.c_eff() + 1.0)) * x.ln_1p()).exp()
    }

    /// ∫ p d²ζ = 2π q².
    pub fn total(&self) -> f64 {
        TAU * self.q_m * self.q_m
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::disk::gauss_legendre;

    /// ∫_0^∞ 2π ζ p(ζ) dζ by Gauss–Legendre after ζ = scale·t/(1 − t), t = 1 − (1 − v)² (the second map
    /// makes power-law tails ζ^−(C+1) regular at v = 1) — a different route from the closed forms.
    fn radial_integral(p: impl Fn(f64) -> f64, scale: f64) -> f64 {
        gauss_legendre(0.0, 1.0, 2048, |v| {
            let t = 1.0 - (1.0 - v) * (1.0 - v);
            let dt = 2.0 * (1.0 - v);
            let z = scale * t / (1.0 - t);
            let dz = scale / ((1.0 - t) * (1.0 - t));
            if z.is_finite() && dz.is_finite() {
                TAU * z * p(z) * dz * dt
            } else {
                0.0
            }
        })
    }

    #[test]
    fn gaussian_psd_integrates_to_two_pi_q2() {
        let p = GaussianPsd {
            q_m: 0.3e-6,
            sigma_s2_m2: 4e-12,
        };
        let got = radial_integral(|z| p.eval(DVec2::new(z, 0.0)), 1.0 / p.sigma_s2_m2.sqrt());
        assert!(
            (got / p.total() - 1.0).abs() < 1e-10,
            "{got} vs {}",
            p.total()
        );
        assert!((p.eval(DVec2::ZERO) - p.q_m * p.q_m * p.sigma_s2_m2).abs() < 1e-40);
    }

    #[test]
    fn k_correlation_psd_integrates_to_two_pi_q2() {
        for c in [1.5, 2.0, 3.7] {
            let p = KCorrelationPsd {
                q_m: 1e-8,
                b_m: 2e-6,
                c,
            };
            // Split at the knee: the tail decays only as ζ^−(C+1).
            let got = radial_integral(|z| p.eval(DVec2::new(z, 0.0)), 1.0 / p.b_m);
            let tol = 1e-6;
            assert!(
                (got / p.total() - 1.0).abs() < tol,
                "C={c}: {got} vs {}",
                p.total()
            );
        }
    }
}

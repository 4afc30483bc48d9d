//! [`SampledWavelengths`]: hero-wavelength sampling over the visible range.

use crate::{SampledSpectrum, LAMBDA_MAX_NM, LAMBDA_MIN_NM, LAMBDA_RANGE_NM};

/// `N` wavelengths carried by one camera path, with their sampling densities (per nm).
///
/// Hero-wavelength sampling (Wilkie, Nawaz, Droske, Weidlich, Hanika 2014): the hero
/// `λ₀ = 360 + u·470` nm is uniform, and `λᵢ = λ₀ + i·470/N`, wrapped back into
/// [360, 830). Each `λᵢ` is marginally uniform, so each density is `1/470` per nm.
/// [`sample_visible`](Self::sample_visible) spaces the N offsets equally in the CDF of a visual
/// importance density instead — what the renderer uses, for less colour noise. After a dispersive
/// event [`terminate_secondary`](Self::terminate_secondary) keeps only the hero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampledWavelengths<const N: usize> {
    lambda_nm: [f32; N],
    pdf: [f32; N],
}

impl<const N: usize> SampledWavelengths<N> {
    /// Hero sampling from one uniform number `u ∈ [0, 1)` (values outside are wrapped).
    pub fn sample_uniform(u: f32) -> Self {
        let u = u - u.floor(); // wrap into [0, 1]
        let mut lambda_nm = [0.0; N];
        let step = 1.0 / N as f32;
        for (i, l) in lambda_nm.iter_mut().enumerate() {
            let mut t = u + i as f32 * step;
            if t >= 1.0 {
                t -= 1.0;
            }
            // `min` guards the f32 rounding of t just below 1 onto 830 + ε.
            *l = (LAMBDA_MIN_NM + t * LAMBDA_RANGE_NM).min(LAMBDA_MAX_NM);
        }
        Self {
            lambda_nm,
            pdf: [1.0 / LAMBDA_RANGE_NM; N],
        }
    }

    /// `N` hero wavelengths importance-sampled by the visual response (pbrt-v4's
    /// `SampleVisibleWavelengths`: density ∝ 1/cosh²(0.0072 (λ − 538 nm)) on 360–830 nm): λᵢ is drawn
    /// from the stratified offsets u + i/N (wrapped), each with its own density, so [`to_xyz`](crate::to_xyz)'s
    /// estimate stays unbiased while few samples fall where the CIE functions vanish. Noticeably
    /// less colour noise than uniform sampling over 360–830 nm.
    pub fn sample_visible(u: f32) -> Self {
        let mut lambda = [0.0f32; N];
        let mut pdf = [0.0f32; N];
        for i in 0..N {
            let mut ui = u + i as f32 / N as f32;
            if ui >= 1.0 {
                ui -= 1.0;
            }
            let l = (538.0 - 138.888_89 * (0.856_910_6 - 1.827_502 * ui).atanh())
                .clamp(LAMBDA_MIN_NM, LAMBDA_MAX_NM);
            let c = (0.0072 * (l - 538.0)).cosh();
            lambda[i] = l;
            pdf[i] = 0.003_939_804 / (c * c);
        }
        Self::from_parts(lambda, pdf)
    }

    /// Explicit wavelengths and densities (for tests and special integrators).
    pub fn from_parts(lambda_nm: [f32; N], pdf: [f32; N]) -> Self {
        Self { lambda_nm, pdf }
    }

    /// Wavelength `i` in nm.
    #[inline]
    pub fn lambda(&self, i: usize) -> f32 {
        self.lambda_nm[i]
    }

    /// All wavelengths in nm.
    #[inline]
    pub fn lambdas(&self) -> &[f32; N] {
        &self.lambda_nm
    }

    /// Sampling densities (per nm); 0 for terminated secondary wavelengths.
    #[inline]
    pub fn pdf(&self) -> SampledSpectrum<N> {
        SampledSpectrum(self.pdf)
    }

    /// Keeps only the hero wavelength (after a wavelength-dependent direction choice, e.g.
    /// dispersion): secondary densities become 0 and the hero's is divided by `N`, so that
    /// [`crate::to_xyz`]'s average over `N` stays unbiased.
    pub fn terminate_secondary(&mut self) {
        if self.secondary_terminated() {
            return;
        }
        for p in self.pdf.iter_mut().skip(1) {
            *p = 0.0;
        }
        if N > 0 {
            self.pdf[0] /= N as f32;
        }
    }

    /// True after [`terminate_secondary`](Self::terminate_secondary) (always true for `N = 1`).
    #[inline]
    pub fn secondary_terminated(&self) -> bool {
        self.pdf.iter().skip(1).all(|&p| p == 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The visible-wavelength density integrates to 1 over 360–830 nm (midpoint rule, 4700 steps;
    /// pbrt's constants are rounded to ~1e-4), and its samples follow it: the mean of 1/pdf over
    /// many samples estimates the range 470 nm (Monte Carlo, 4096 stratified samples: 0.5 %).
    #[test]
    fn visible_wavelengths_are_a_proper_density() {
        let h = 0.1f64;
        let integral: f64 = (0..4700)
            .map(|i| {
                let l = 360.0 + (i as f64 + 0.5) * h;
                0.003_939_804 / (0.0072 * (l - 538.0)).cosh().powi(2) * h
            })
            .sum();
        assert!((integral - 1.0).abs() < 1e-3, "{integral}");
        let n = 4096;
        let mut range = 0.0f64;
        for k in 0..n {
            let wl = SampledWavelengths::<4>::sample_visible((k as f32 + 0.5) / n as f32);
            for i in 0..4 {
                assert!((360.0..=830.0).contains(&wl.lambda(i)));
                range += 1.0 / wl.pdf()[i] as f64;
            }
        }
        range /= (4 * n) as f64;
        assert!((range / 470.0 - 1.0).abs() < 5e-3, "{range}");
    }

    #[test]
    fn hero_wavelengths_in_range_equally_spaced_with_uniform_pdf() {
        let spacing = LAMBDA_RANGE_NM / 4.0;
        for k in 0..=1000 {
            let u = k as f32 / 1000.0 - 1e-7 * (k % 3) as f32;
            let wl = SampledWavelengths::<4>::sample_uniform(u);
            for i in 0..4 {
                let l = wl.lambda(i);
                assert!(
                    (LAMBDA_MIN_NM..=LAMBDA_MAX_NM).contains(&l),
                    "u={u} λ{i}={l}"
                );
                assert_eq!(wl.pdf()[i], 1.0 / LAMBDA_RANGE_NM);
                // equal spacing modulo the range (f32 rounding of 360 + t·470: < 1e-3 nm)
                let d = (wl.lambda((i + 1) % 4) - l).rem_euclid(LAMBDA_RANGE_NM);
                assert!(
                    (d - spacing).abs() < 1e-3 || (d - spacing).abs() > LAMBDA_RANGE_NM - 1e-3,
                    "u={u} spacing {d}"
                );
            }
            assert!(!wl.secondary_terminated());
        }
        // u = 0 puts the hero exactly at 360 nm, and u → 1 just below 830 nm.
        assert_eq!(
            SampledWavelengths::<4>::sample_uniform(0.0).lambda(0),
            360.0
        );
        let top = SampledWavelengths::<1>::sample_uniform(0.999_999_9).lambda(0);
        assert!(top <= LAMBDA_MAX_NM && top > 829.9);
    }

    #[test]
    fn terminate_secondary_keeps_total_weight() {
        let mut wl = SampledWavelengths::<4>::sample_uniform(0.3);
        let before: f32 = wl.pdf().0.iter().map(|p| 1.0 / p).sum();
        wl.terminate_secondary();
        assert!(wl.secondary_terminated());
        assert_eq!(wl.pdf().0[1..], [0.0; 3]);
        // Σ 1/pdf over live wavelengths is unchanged (N · 470 nm), so estimates stay unbiased.
        let after = 1.0 / wl.pdf()[0];
        assert!((after - before).abs() < 1e-3 * before);
        let p0 = wl.pdf()[0];
        wl.terminate_secondary(); // idempotent
        assert_eq!(wl.pdf()[0], p0);
    }
}

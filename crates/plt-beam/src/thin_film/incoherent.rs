//! The incoherent film's reflectance in closed form, for real indices (issue 13).
//!
//! The wave materials' envelope is the film for maximally incoherent light (σ⊥ = σzz = 0): beams
//! m ≠ n do not interfere (γ(Δ ≠ 0) = 0), so each component's reflectance is the sum of the beams'
//! powers, |a₀|² + |a₁|²/(1 − |ρ|²) ([`super::FilmSeries::crosses`] with zero lags). When the
//! substrate's index is real (a dielectric, or the k = 0 "conductor" a glTF metal's F0 becomes) and
//! the waves in the film and the substrate propagate, every Fresnel coefficient is real and the
//! film's phase drops out (|e^(iδ)| = 1):
//!   R = r01² + (t01 t10)² r12² / (1 − r01² r12²),   r10 = −r01,
//! per component, with t01 t10 = 4 N0 Nf/(N0 + Nf)² (s), 4 n0² nf² N0 Nf/(nf² N0 + n0² Nf)² (p) —
//! the Stokes relation 1 − r01², written without its cancellation at grazing incidence. It does not
//! depend on the wavelength or on the thickness (d > 0): the complex faces, the phase's sincos and
//! the series of [`super::ThinFilm::reflection`] are not needed. Anything else (a complex substrate,
//! total internal reflection at either face, a film of zero thickness, coherent light) returns None,
//! and the caller takes the general form, which is also the test reference.

use super::ThinFilm;

/// (r, t t′) across one face between normal products `na` → `nb` (s: indices 1, p: the squared
/// indices `ea2`, `eb2`), as [`super::Face::new`]: index-matched grazing (0/0) gives r = 0, t t′ = 1.
#[inline(always)]
fn face(na: f64, nb: f64, ea2: f64, eb2: f64) -> (f64, f64) {
    let (a, b) = (eb2 * na, ea2 * nb);
    let den = a + b;
    if den == 0.0 {
        return (0.0, 1.0);
    }
    let r = (a - b) / den;
    // t t′ = 4 ab/(a + b)² for s (ea2 = eb2 = 1) and p alike.
    (r, 4.0 * a * b / (den * den))
}

/// One component's incoherent reflectance from r01, t01 t10 and r12, clamped as the series' sums.
#[inline(always)]
fn component(r01: f64, tt: f64, r12: f64) -> f64 {
    let den = 1.0 - r01 * r01 * r12 * r12;
    let beams = if den != 0.0 {
        tt * tt * r12 * r12 / den
    } else {
        0.0
    };
    (r01 * r01 + beams).clamp(0.0, 1.0)
}

impl ThinFilm {
    /// The s/p-averaged reflectance of maximally incoherent light (σ⊥ = σzz = 0) at `cos0`, in
    /// closed form where the indices are real and both waves propagate (module doc); None
    /// otherwise. Equal to `self.reflection(cos0, λ, 0, 0).unpolarised()` to rounding (tested).
    pub fn incoherent_reflectance_real(&self, cos0: f64) -> Option<f64> {
        if self.eta_s.im != 0.0 || !(self.d_m > 0.0) {
            return None;
        }
        let cos0 = if cos0.is_nan() {
            0.0
        } else {
            cos0.clamp(0.0, 1.0)
        };
        let (n0, nf, ns) = (self.n0, self.n_f, self.eta_s.re);
        // N² = (η² − n0²) + n0² cos²ϑ0, as `normal_product`; negative: evanescent (None).
        let tangential = n0 * n0 * cos0 * cos0;
        let (af, as_) = (
            (nf * nf - n0 * n0) + tangential,
            (ns * ns - n0 * n0) + tangential,
        );
        if !(af >= 0.0 && as_ >= 0.0) || ns < 0.0 {
            return None;
        }
        let (big0, big_f, big_s) = (n0 * cos0, af.sqrt(), as_.sqrt());
        // γ(1) = 0 needs a path difference or an infinite shear (cos ϑ_f = 0), as `layers` finds.
        let cos_f = (big_f / nf).clamp(0.0, 1.0);
        if !(2.0 * nf * self.d_m.max(0.0) * cos_f > 0.0 || cos_f == 0.0) {
            return None;
        }
        let (n02, nf2, ns2) = (n0 * n0, nf * nf, ns * ns);
        let (r01s, tts) = face(big0, big_f, 1.0, 1.0);
        let (r12s, _) = face(big_f, big_s, 1.0, 1.0);
        let (r01p, ttp) = face(big0, big_f, n02, nf2);
        let (r12p, _) = face(big_f, big_s, nf2, ns2);
        let r = 0.5 * (component(r01s, tts, r12s) + component(r01p, ttp, r12p));
        r.is_finite().then_some(r)
    }

    /// The s/p-averaged reflectance at the given coherence: the closed form for maximally
    /// incoherent light where it applies, else [`Self::reflection`]'s series.
    pub fn unpolarised_reflectance(
        &self,
        cos0: f64,
        lambda_m: f64,
        sigma_perp_m: f64,
        sigma_zz_m: f64,
    ) -> f64 {
        if sigma_perp_m == 0.0 && sigma_zz_m == 0.0 {
            if let Some(r) = self.incoherent_reflectance_real(cos0) {
                return r;
            }
        }
        self.reflection(cos0, lambda_m, sigma_perp_m, sigma_zz_m)
            .unpolarised()
    }

    /// The reflection at the given coherence (bit for bit [`Self::reflection_and_incoherent`]'s
    /// first series) and the incoherent film's s/p-averaged reflectance (its second series'
    /// `unpolarised`, to rounding): the closed form where it applies, else the shared faces.
    pub fn reflection_and_incoherent_reflectance(
        &self,
        cos0: f64,
        lambda_m: f64,
        sigma_perp_m: f64,
        sigma_zz_m: f64,
    ) -> (super::FilmSeries, f64) {
        let real = self.incoherent_reflectance_real(cos0);
        self.reflection_and_incoherent_reflectance_with(
            cos0,
            lambda_m,
            sigma_perp_m,
            sigma_zz_m,
            real,
        )
    }

    /// [`Self::reflection_and_incoherent_reflectance`] given `real` =
    /// [`Self::incoherent_reflectance_real`]`(cos0)`, which does not depend on the wavelength: the
    /// caller finds it once for the wavelengths of one film and angle.
    pub fn reflection_and_incoherent_reflectance_with(
        &self,
        cos0: f64,
        lambda_m: f64,
        sigma_perp_m: f64,
        sigma_zz_m: f64,
        real: Option<f64>,
    ) -> (super::FilmSeries, f64) {
        if let Some(r) = real {
            return (self.reflection(cos0, lambda_m, sigma_perp_m, sigma_zz_m), r);
        }
        let (coherent, incoherent) =
            self.reflection_and_incoherent(cos0, lambda_m, sigma_perp_m, sigma_zz_m);
        (coherent, incoherent.unpolarised())
    }
}

#[cfg(test)]
mod tests;

//! A thin film between two media (plt-spec §6, issue 12): all internal reflections (Airy), s and p
//! separately, in reflection and in transmission, with the partial coherence of the incident light
//! between the beams.
//!
//! Light from a transparent medium n0 meets a film of real index n_f and thickness d over a substrate
//! η_s (complex: a conductor, or a dielectric the light may enter). The reflected field is the sum of
//! beam 0 (r01, off the top) and the beams m ≥ 1 that made m round trips in the film:
//!   a_m = t01 t10 r12 (r10 r12)^(m−1) e^(imδ),  δ = 2 k0 n_f d cos ϑ_f,
//! whose coherent sum is Airy's r = r01 + t01 t10 r12 e^(iδ)/(1 − r10 r12 e^(iδ))
//! (= (r01 + r12 e^(iδ))/(1 + r01 r12 e^(iδ)) by the Stokes relations); the transmitted beams are
//!   b_m = t01 t12 e^(iδ/2) (r10 r12 e^(iδ))^m,
//! with the power factor Re(η_s cos ϑ_s)/(n0 cos ϑ0). The coefficients are those of
//! [`crate::fresnel::Fresnel`] (one sign convention for the whole crate), written with the products
//! N_j = η_j cos ϑ_j = √(η_j² − n0² sin²ϑ0) (branch Im ≥ 0) so that every angle may be complex: light
//! from the denser side can meet total internal reflection at either face, and an evanescent wave in
//! the film still couples into the substrate (frustrated TIR).
//!
//! **Partial coherence.** Beam m leaves displaced from beam 0 by m·2d tan ϑ_f along the surface in the
//! plane of incidence, i.e. m·2d tan ϑ_f cos ϑ0 across the incident beam (the shear: the two beams
//! come from incident points that far apart), and delayed by the extra optical path m·2 n_f d cos ϑ_f.
//! With a Gaussian coherence function of transverse width σ⊥ (in the plane of incidence) and
//! longitudinal width σzz, beams m and n are mutually coherent by
//!   γ(m − n) = exp(−½ (m − n)² [(2d tan ϑ_f cos ϑ0)²/σ⊥² + (2 n_f d cos ϑ_f)²/σzz²]),
//! the same for the reflected and the transmitted series, and the coherency is
//! C_out = Σ_{m,n} γ(m − n) J_m C J_n† with diagonal Jones matrices J_m = diag(a_s,m, a_p,m) (x̂ = s)
//! ([`FilmSeries::mueller`]). γ ≡ 1 is Airy; γ(Δ ≠ 0) = 0 the incoherent multiple-reflection sum (not
//! "no film"). At normal incidence the shear is 0: the result does not depend on the transverse
//! coherence. When the wave in the film is evanescent no beam propagates, nothing is sheared and γ ≡ 1.

mod incoherent;
mod series;
pub use series::{FilmSeries, MAX_BEAMS};

use num_complex::Complex64;
use std::f64::consts::TAU;

type C = Complex64;

/// A film of index `n_f` (real) and thickness `d_m` under a medium `n0`, over a substrate `eta_s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThinFilm {
    pub n0: f64,
    pub n_f: f64,
    pub d_m: f64,
    pub eta_s: C,
}

/// The amplitude coefficients (s, p) across one face, from the side with N_a = η_a cos ϑ_a.
#[derive(Clone, Copy, Debug)]
struct Face {
    r: [C; 2],
    t: [C; 2],
}

impl Face {
    /// r_s = (Na − Nb)/(Na + Nb), t_s = 2Na/(Na + Nb); r_p = (ηb² Na − ηa² Nb)/(ηb² Na + ηa² Nb),
    /// t_p = 2 ηa ηb Na/(ηb² Na + ηa² Nb): [`crate::fresnel::Fresnel`]'s forms multiplied through.
    /// Index-matched grazing (0/0) gives r = 0, t = 1.
    #[inline(always)]
    fn new(eta_a: C, n_a: C, eta_b: C, n_b: C) -> Face {
        let div = |num: C, den: C, fallback: f64| {
            let q = num / den;
            if q.is_finite() {
                q
            } else {
                C::new(fallback, 0.0)
            }
        };
        let (ea2, eb2) = (eta_a * eta_a, eta_b * eta_b);
        let den_s = n_a + n_b;
        let den_p = eb2 * n_a + ea2 * n_b;
        Face {
            r: [
                div(n_a - n_b, den_s, 0.0),
                div(eb2 * n_a - ea2 * n_b, den_p, 0.0),
            ],
            t: [
                div(2.0 * n_a, den_s, 1.0),
                div(2.0 * eta_a * eta_b * n_a, den_p, 1.0),
            ],
        }
    }
}

/// What both series share at one angle and wavelength.
struct Layers {
    top: Face,
    up: Face,
    bottom: Face,
    /// e^(iδ), δ = 2 k0 d N_f.
    round_trip: C,
    /// e^(iδ/2).
    single_pass: C,
    /// N0 = n0 cos ϑ0 and N_s = η_s cos ϑ_s.
    n_0: f64,
    n_s: C,
    g: f64,
    /// cos ϑ_f (real part; 0 for an evanescent wave).
    cos_f: f64,
    /// The lateral shear and the path difference between successive beams (0 for an evanescent wave).
    shear: f64,
    path: f64,
}

impl Layers {
    /// (beam 0, beam 1, ratio) of the reflected series for polarisation `j` (0 = s, 1 = p).
    fn reflected(&self, j: usize) -> (C, C, C) {
        let ratio = self.up.r[j] * self.bottom.r[j] * self.round_trip;
        (
            self.top.r[j],
            self.top.t[j] * self.up.t[j] * self.bottom.r[j] * self.round_trip,
            ratio,
        )
    }

    /// (beam 0, beam 1, ratio) of the transmitted series for polarisation `j`.
    fn transmitted(&self, j: usize) -> (C, C, C) {
        let ratio = self.up.r[j] * self.bottom.r[j] * self.round_trip;
        let b0 = self.top.t[j] * self.bottom.t[j] * self.single_pass;
        (b0, b0 * ratio, ratio)
    }

    /// The transmitted series' power factor (the rest of Re(η_s cos ϑ_s)/(n0 cos ϑ0) is in the faces).
    fn transmitted_power(&self) -> f64 {
        if self.n_0 > 0.0 {
            (self.n_s.re / self.n_0).max(0.0)
        } else {
            0.0
        }
    }

    /// The series at this coherence and for incoherent light (g of zero widths), same faces.
    fn with_incoherent(
        mut self,
        s: (C, C, C),
        p: (C, C, C),
        power: f64,
    ) -> (FilmSeries, FilmSeries) {
        let coherent = self.series(s, p, power);
        self.g = crate::decorrelation::gamma(self.shear, self.path, 0.0, 0.0);
        (coherent, self.series(s, p, power))
    }

    /// The series of beams (beam 0, beam 1, ratio) for s and p, with power factor `power`.
    fn series(&self, s: (C, C, C), p: (C, C, C), power: f64) -> FilmSeries {
        FilmSeries {
            a0: [s.0, p.0],
            a1: [s.1, p.1],
            ratio: [s.2, p.2],
            g: self.g,
            power,
            cos_f: self.cos_f,
        }
        .collapsed()
    }
}

/// e^(i f δ) for the film's (complex) phase δ: (cos fδ, sin fδ) when δ is real (a propagating wave:
/// what exp gives for the zero real part, bit for bit, without its e⁰), the complex exponential
/// otherwise.
#[inline]
fn phase(delta: C, f: f64) -> C {
    if delta.im == 0.0 {
        C::from_polar(1.0, f * delta.re)
    } else {
        (C::new(0.0, 1.0) * f * delta).exp()
    }
}

impl ThinFilm {
    /// N = η cos ϑ in a medium of index `eta` for the incident invariant, on the decaying branch;
    /// (η² − n0²) + n0² cos²ϑ0 is exact for index-matched media and accurate at grazing incidence.
    fn normal_product(&self, eta: C, cos0: f64) -> C {
        let n0 = self.n0;
        let mut n = ((eta * eta - n0 * n0) + n0 * n0 * cos0 * cos0).sqrt();
        if n.im < 0.0 || (n.im == 0.0 && n.re < 0.0) {
            n = -n;
        }
        n
    }

    /// Inlined into [`Self::reflection`] and [`Self::transmission`], so each computes only the
    /// face coefficients it reads (reflection skips the bottom face's t, transmission three r's).
    #[inline(always)]
    fn layers(&self, cos0: f64, lambda_m: f64, sigma_perp_m: f64, sigma_zz_m: f64) -> Layers {
        let cos0 = if cos0.is_nan() {
            0.0
        } else {
            cos0.clamp(0.0, 1.0)
        };
        let (e0, ef) = (C::new(self.n0, 0.0), C::new(self.n_f, 0.0));
        let n_0 = C::new(self.n0 * cos0, 0.0);
        let n_f = self.normal_product(ef, cos0);
        let n_s = self.normal_product(self.eta_s, cos0);
        let d = self.d_m.max(0.0);
        let k0 = TAU / lambda_m;
        let delta = 2.0 * k0 * d * n_f;
        // An evanescent wave in the film (N_f imaginary): no propagating beams, so no shear or delay.
        let propagating = n_f.im <= 1e-12 * n_f.norm();
        let cos_f = if propagating {
            (n_f.re / self.n_f).clamp(0.0, 1.0)
        } else {
            0.0
        };
        // The shear and the path difference between successive beams (0 for an evanescent wave in
        // the film, N_f imaginary: no propagating beams, so no shear or delay, g = 1).
        let (shear, path) = if propagating {
            let sin_f = (1.0 - cos_f * cos_f).max(0.0).sqrt();
            let shear = if cos_f > 0.0 {
                2.0 * d * sin_f / cos_f * cos0
            } else {
                f64::INFINITY
            };
            (shear, 2.0 * self.n_f * d * cos_f)
        } else {
            (0.0, 0.0)
        };
        let g = crate::decorrelation::gamma(shear, path, sigma_perp_m, sigma_zz_m);
        Layers {
            top: Face::new(e0, n_0, ef, n_f),
            up: Face::new(ef, n_f, e0, n_0),
            bottom: Face::new(ef, n_f, self.eta_s, n_s),
            round_trip: phase(delta, 1.0),
            single_pass: phase(delta, 0.5),
            n_0: n_0.re,
            n_s,
            g,
            cos_f,
            shear,
            path,
        }
    }

    /// The reflection of light at `cos0` (incident side), vacuum wavelength `lambda_m`, with
    /// transverse coherence width `sigma_perp_m` in the plane of incidence and longitudinal `sigma_zz_m`
    /// (`f64::INFINITY` for both: fully coherent, Airy).
    pub fn reflection(
        &self,
        cos0: f64,
        lambda_m: f64,
        sigma_perp_m: f64,
        sigma_zz_m: f64,
    ) -> FilmSeries {
        let l = self.layers(cos0, lambda_m, sigma_perp_m, sigma_zz_m);
        l.series(l.reflected(0), l.reflected(1), 1.0)
    }

    /// [`Self::reflection`] at the given coherence and of incoherent light (σ⊥ = σzz = 0), from one
    /// evaluation of the faces: the same two series, bit for bit, at half the cost.
    pub fn reflection_and_incoherent(
        &self,
        cos0: f64,
        lambda_m: f64,
        sigma_perp_m: f64,
        sigma_zz_m: f64,
    ) -> (FilmSeries, FilmSeries) {
        let l = self.layers(cos0, lambda_m, sigma_perp_m, sigma_zz_m);
        let (s, p) = (l.reflected(0), l.reflected(1));
        l.with_incoherent(s, p, 1.0)
    }

    /// [`Self::transmission`] at the given coherence and of incoherent light, as
    /// [`Self::reflection_and_incoherent`].
    pub fn transmission_and_incoherent(
        &self,
        cos0: f64,
        lambda_m: f64,
        sigma_perp_m: f64,
        sigma_zz_m: f64,
    ) -> (FilmSeries, FilmSeries) {
        let l = self.layers(cos0, lambda_m, sigma_perp_m, sigma_zz_m);
        let (s, p) = (l.transmitted(0), l.transmitted(1));
        let power = l.transmitted_power();
        l.with_incoherent(s, p, power)
    }

    /// The transmission into the substrate (as [`ThinFilm::reflection`]); its power factor
    /// Re(η_s cos ϑ_s)/(n0 cos ϑ0) makes R + T = 1 for a lossless film on a transparent substrate.
    /// Meaningful for a transparent substrate only (light entering a conductor is absorbed).
    pub fn transmission(
        &self,
        cos0: f64,
        lambda_m: f64,
        sigma_perp_m: f64,
        sigma_zz_m: f64,
    ) -> FilmSeries {
        let l = self.layers(cos0, lambda_m, sigma_perp_m, sigma_zz_m);
        l.series(l.transmitted(0), l.transmitted(1), l.transmitted_power())
    }
}

#[cfg(test)]
mod tests;

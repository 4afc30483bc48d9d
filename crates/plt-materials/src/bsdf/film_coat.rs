//! A thin film on the face of a smooth or rough `conductor` or `dielectric` (the `thinfilm` plugin,
//! [`super::thinfilm`]): what the substrate's Fresnel term becomes under it.
//!
//! The film of index `film_ior` and thickness d lies on the substrate's exterior face. Its reflectance
//! and transmittance, s/p averaged per wavelength, sum all internal reflections
//! ([`plt_beam::thin_film`]) with one coherence width σ for the transverse and longitudinal
//! directions: ∞ is the coherent Airy film (the classical iridescence model), 0 the incoherent
//! multiple-reflection sum (the wave materials' maximally incoherent envelope). On a rough substrate
//! every microfacet carries the film (a conformal film): the film replaces the facet's Fresnel term at
//! the facet's own angle. Light from inside a dielectric meets the film from below.

use super::conductor::ConductorIndex;
use crate::texture::FloatTexture;
use glam::Vec2;
use num_complex::Complex64;
use plt_beam::thin_film::ThinFilm;
use plt_spectrum::{SampledSpectrum, SampledWavelengths};

/// The substrate's absolute index.
#[derive(Clone, Debug)]
pub enum SubstrateIndex {
    Conductor(ConductorIndex),
    Dielectric(f64),
}

#[derive(Clone, Debug)]
pub struct FilmCoat {
    /// Thickness, in units of `thickness_unit_m`.
    pub thickness: FloatTexture,
    /// Metres per unit of `thickness` (1e−9: nm, `thinfilm`; 1e−6: µm, `steinberg2021coating`).
    pub thickness_unit_m: f64,
    pub film_ior: f64,
    /// The exterior's absolute index.
    pub ext_ior: f64,
    pub substrate: SubstrateIndex,
    /// The coherence width σ (m) the classical film sees: ∞ coherent, 0 incoherent.
    pub sigma_m: f64,
}

impl FilmCoat {
    /// The film met by light at signed `cos` (> 0: from the exterior) at wavelength `i` of `wl`
    /// (one lane of [`Self::films`]).
    pub fn film<const N: usize>(
        &self,
        cos: f32,
        uv: Vec2,
        wl: &SampledWavelengths<N>,
        i: usize,
    ) -> ThinFilm {
        self.films(cos, uv, wl)[i]
    }

    /// The films met by light at signed `cos` at every wavelength of `wl`: the thickness texture and
    /// the substrate's spectra are looked up once for all lanes (a per-lane lookup samples every
    /// spectrum at all N wavelengths N times over).
    pub fn films<const N: usize>(
        &self,
        cos: f32,
        uv: Vec2,
        wl: &SampledWavelengths<N>,
    ) -> [ThinFilm; N] {
        let d_m = self.thickness.eval(uv).max(0.0) as f64 * self.thickness_unit_m;
        let film = |n0: f64, eta_s: Complex64| ThinFilm {
            n0,
            n_f: self.film_ior,
            d_m,
            eta_s,
        };
        match (&self.substrate, cos < 0.0) {
            (SubstrateIndex::Dielectric(n), true) => {
                [film(*n, Complex64::new(self.ext_ior, 0.0)); N]
            }
            (SubstrateIndex::Dielectric(n), false) => {
                [film(self.ext_ior, Complex64::new(*n, 0.0)); N]
            }
            (SubstrateIndex::Conductor(index), _) => {
                let (eta, k) = index.at(wl);
                std::array::from_fn(|i| {
                    film(self.ext_ior, Complex64::new(eta[i] as f64, k[i] as f64))
                })
            }
        }
    }

    /// The substrate's index relative to the exterior (dielectrics; 1 for conductors).
    pub fn relative_eta(&self) -> f32 {
        match self.substrate {
            SubstrateIndex::Dielectric(n) => (n / self.ext_ior) as f32,
            SubstrateIndex::Conductor(_) => 1.0,
        }
    }

    /// Reflectance (s/p averaged) per wavelength at signed `cos`, coherence `sigma_m`.
    pub fn reflectance_at<const N: usize>(
        &self,
        cos: f32,
        uv: Vec2,
        wl: &SampledWavelengths<N>,
        sigma_m: f64,
    ) -> SampledSpectrum<N> {
        let films = self.films(cos, uv, wl);
        let mut r = SampledSpectrum::zero();
        for (i, film) in films.iter().enumerate() {
            let lambda = wl.lambda(i) as f64 * 1e-9;
            // σ = 0 (the wave envelope) on a real substrate: the closed form, not the series.
            r[i] = film.unpolarised_reflectance(cos.abs() as f64, lambda, sigma_m, sigma_m) as f32;
        }
        r
    }

    /// The classical reflectance (coherence [`FilmCoat::sigma_m`]).
    pub fn reflectance<const N: usize>(
        &self,
        cos: f32,
        uv: Vec2,
        wl: &SampledWavelengths<N>,
    ) -> SampledSpectrum<N> {
        self.reflectance_at(cos, uv, wl, self.sigma_m)
    }

    /// The same film seen with another coherence width (the wave envelope uses 0).
    pub fn with_sigma(&self, sigma_m: f64) -> FilmCoat {
        FilmCoat {
            sigma_m,
            ..self.clone()
        }
    }
}

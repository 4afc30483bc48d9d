//! A thin film on the varnish coat of `plastic` / `roughplastic` (the `thinfilm` plugin over a plastic,
//! glTF's `KHR_materials_iridescence` on a dielectric): what the coat's Fresnel terms become under it.
//!
//! The film ([`FilmCoat`], all internal reflections, s/p averaged) lies on the coat's top face. In the
//! layered model of the plastics it changes three things, each by energy balance of a lossless film:
//!
//! - the **specular lobe**: the film's reflectance R_f replaces the coat's Fresnel reflectance F (at the
//!   facet's angle on `roughplastic`: a conformal film);
//! - the **light crossing the coat** into and out of the diffuse base: 1 − R_f in place of 1 − F on
//!   `plastic`; on `roughplastic` the rough coat's tabulated transmittance T(θ) is scaled by the smooth
//!   film's ratio (1 − R_f(θ))/(1 − F(θ)) at the macro angle (approximation: the film's change of the
//!   transmittance is the smooth one's, exact for α → 0);
//! - the **internal re-reflection** of the diffuse light in the coat: the Stokes relation
//!   η²(1 − F_dr,int) = 1 − F_dr,ext (reciprocity of a lossless interface, film or not) gives the inner
//!   diffuse reflectance under the film from its outer hemispherical reflectance F_dr,ext,f = ∫R_f 2μ dμ:
//!   1 − F_dr,int,f = (1 − F_dr,int)·(1 − F_dr,ext,f)/(1 − F_dr,ext), the bare coat's value scaled, so a
//!   zero-thickness film is the bare plastic exactly and a white base under any film keeps all the
//!   energy the bare plastic keeps (the white furnace).
//!
//! The ratio (1 − F_dr,ext,f)/(1 − F_dr,ext) is tabulated on first use per wavelength (2 nm, 360–830
//! nm) and thickness (the texture's range, ≤ 129 steps), by 32-point Gauss–Legendre quadrature in μ²,
//! and interpolated linearly in both.

use super::film_coat::FilmCoat;
use glam::Vec2;
use plt_spectrum::{SampledSpectrum, SampledWavelengths, LAMBDA_MAX_NM, LAMBDA_MIN_NM};
use std::sync::{Arc, OnceLock};

/// The film on a plastic's coat, with its hemispherical table.
#[derive(Clone, Debug)]
pub struct PlasticFilm {
    pub coat: Arc<FilmCoat>,
    table: Arc<OnceLock<EscapeTable>>,
}

/// (1 − F_dr,ext,f)/(1 − F_dr,ext) on a (thickness, λ) grid, λ fastest.
#[derive(Debug)]
struct EscapeTable {
    d_lo: f32,
    d_step: f32,
    nd: usize,
    values: Vec<f32>,
}

/// The wavelength grid's step (nm) and size.
const DL: f32 = 2.0;
const NL: usize = ((LAMBDA_MAX_NM - LAMBDA_MIN_NM) / DL) as usize + 1;

/// 4-point Gauss–Legendre nodes and weights on [−1, 1].
const GL4: [(f64, f64); 4] = [
    (-0.861_136_311_594_052_6, 0.347_854_845_137_453_8),
    (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.861_136_311_594_052_6, 0.347_854_845_137_453_8),
];

/// ∫₀¹ g(x) dx by 8 panels of 4-point Gauss–Legendre.
fn quadrature(g: impl Fn(f64) -> f64) -> f64 {
    let panels = 8;
    let h = 1.0 / panels as f64;
    let mut sum = 0.0;
    for p in 0..panels {
        let mid = (p as f64 + 0.5) * h;
        for (x, w) in GL4 {
            sum += w * 0.5 * h * g(mid + 0.5 * h * x);
        }
    }
    sum
}

impl PlasticFilm {
    pub fn new(coat: Arc<FilmCoat>) -> PlasticFilm {
        PlasticFilm {
            coat,
            table: Arc::new(OnceLock::new()),
        }
    }

    fn table(&self) -> &EscapeTable {
        self.table.get_or_init(|| EscapeTable::new(&self.coat))
    }
}

impl EscapeTable {
    fn new(coat: &FilmCoat) -> EscapeTable {
        let (lo, hi) = coat.thickness.range();
        let (lo, hi) = (lo.max(0.0), hi.max(0.0));
        let nd = if hi > lo {
            (((hi - lo) / 1.0).ceil() as usize + 1).min(129)
        } else {
            1
        };
        let d_step = if nd > 1 {
            (hi - lo) / (nd - 1) as f32
        } else {
            1.0
        };
        let mut values = vec![1.0f32; nd * NL];
        for k in 0..NL {
            let lambda_nm = LAMBDA_MIN_NM + k as f32 * DL;
            let wl = SampledWavelengths::<1>::from_parts([lambda_nm], [1.0]);
            // The film at normal incidence gives the indices; the angle enters reflection().
            let mut film = coat.film(1.0, Vec2::ZERO, &wl, 0);
            let lambda = lambda_nm as f64 * 1e-9;
            let mut hemispherical = |d_m: f64| {
                film.d_m = d_m;
                quadrature(|x| {
                    film.reflection(x.sqrt(), lambda, coat.sigma_m, coat.sigma_m)
                        .unpolarised()
                })
            };
            let bare = 1.0 - hemispherical(0.0);
            for j in 0..nd {
                let d = (lo + j as f32 * d_step) as f64 * coat.thickness_unit_m;
                let r = (1.0 - hemispherical(d)) / bare;
                values[j * NL + k] = if r.is_finite() {
                    r.max(0.0) as f32
                } else {
                    1.0
                };
            }
        }
        EscapeTable {
            d_lo: lo,
            d_step,
            nd,
            values,
        }
    }
}

impl PlasticFilm {
    /// The film's reflectance (s/p averaged) per wavelength at `cos` (> 0) on the coat.
    pub fn reflectance<const N: usize>(
        &self,
        cos: f32,
        uv: Vec2,
        wl: &SampledWavelengths<N>,
    ) -> SampledSpectrum<N> {
        self.coat.reflectance(cos, uv, wl)
    }

    /// (1 − R_f(θ))/(1 − F(θ)) per wavelength: the film's change of the light crossing the coat.
    pub fn transmittance_ratio<const N: usize>(
        &self,
        cos: f32,
        uv: Vec2,
        wl: &SampledWavelengths<N>,
    ) -> SampledSpectrum<N> {
        let mut out = SampledSpectrum::splat(1.0);
        let c = cos.abs() as f64;
        let films = self.coat.films(cos, uv, wl);
        for (i, &film) in films.iter().enumerate() {
            let lambda = wl.lambda(i) as f64 * 1e-9;
            let mut film = film;
            let s = self.coat.sigma_m;
            let t = 1.0 - film.reflection(c, lambda, s, s).unpolarised();
            film.d_m = 0.0;
            let t0 = 1.0 - film.reflection(c, lambda, s, s).unpolarised();
            let r = t / t0;
            out[i] = if t0 > 1e-12 && r.is_finite() {
                r.max(0.0) as f32
            } else {
                1.0
            };
        }
        out
    }

    /// The inner diffuse reflectance under the film, from the bare coat's `fdr_bare` (module doc).
    pub fn inner_fdr<const N: usize>(
        &self,
        fdr_bare: f32,
        uv: Vec2,
        wl: &SampledWavelengths<N>,
    ) -> SampledSpectrum<N> {
        let t = self.table();
        let d = self.coat.thickness.eval(uv).max(0.0);
        let fj = if t.nd > 1 {
            ((d - t.d_lo) / t.d_step).clamp(0.0, (t.nd - 1) as f32)
        } else {
            0.0
        };
        let j0 = (fj as usize).min(t.nd - 1);
        let j1 = (j0 + 1).min(t.nd - 1);
        let wj = fj - j0 as f32;
        let mut out = SampledSpectrum::zero();
        for i in 0..N {
            let fk = ((wl.lambda(i) - LAMBDA_MIN_NM) / DL).clamp(0.0, (NL - 1) as f32);
            let k0 = (fk as usize).min(NL - 1);
            let k1 = (k0 + 1).min(NL - 1);
            let wk = fk - k0 as f32;
            let at = |j: usize, k: usize| t.values[j * NL + k];
            let r0 = at(j0, k0) * (1.0 - wk) + at(j0, k1) * wk;
            let r1 = at(j1, k0) * (1.0 - wk) + at(j1, k1) * wk;
            let ratio = r0 * (1.0 - wj) + r1 * wj;
            out[i] = (1.0 - (1.0 - fdr_bare) * ratio).clamp(0.0, 1.0);
        }
        out
    }

    /// The same film seen with another coherence width (the wave envelope uses 0).
    pub fn with_sigma(&self, sigma_m: f64) -> PlasticFilm {
        PlasticFilm::new(Arc::new(self.coat.with_sigma(sigma_m)))
    }
}

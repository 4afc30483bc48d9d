//! Statistical tests of a BSDF's sampling, the machinery behind `plt chi2` and the BSDF unit
//! tests (`bsdf::test_util`).
//!
//! For one BSDF and one incident direction `wi`, [`test_direction`] checks that
//!
//! 1. **sampling matches the pdf**: Pearson's χ² of where `sample` puts `wo` against the cell
//!    probabilities `∫ pdf dω` over a (θ, φ) grid on the whole sphere ([`grid`]; centred on the
//!    lobe when an independent pilot run finds it concentrated), the cell integrals computed by
//!    adaptive cubature guided by the samples ([`quadrature`], [`reference`](mod@reference):
//!    regions where the samples show mass or density the cubature's nodes missed are refined),
//!    so that a lobe much narrower than a cell (roughness 0.01) is integrated correctly. Delta
//!    samples are not binned: they share one cell with failed draws, whose probability is
//!    `1 − ∫ pdf` (the pdf describes the non-delta part only), and that fraction is tested on
//!    its own too;
//! 2. **every sample is sound**: finite, unit `wo`, `pdf > 0`, `f ≥ 0`, and for a non-delta lobe
//!    `f`, `pdf` equal `eval(wi, wo)`, `pdf(wi, wo)` (in both transport modes);
//! 3. **energy**: the directional albedo (mean weight `f·|cos θₒ|/pdf`) is ≤ 1 (= 1 for
//!    [`Bsdf::is_lossless`]), and its non-delta part agrees with the quadrature of
//!    `eval·|cos θₒ|`, which does not use `sample` at all.
//!
//! Albedo checks run in importance transport, as Mitsuba's test does: there the albedo is the
//! fraction of the power arriving from `wi` that is scattered (in radiance transport, refraction
//! carries the `1/η²` radiance compression and may exceed 1).
//!
//! The χ² tail comes from the incomplete gamma function ([`stats`]); each test uses a fixed
//! seed, so results are reproducible and independent of the thread count. Significance is per
//! statistical check ([`Config::alpha`]); a caller running `m` checks at family-wise level 0.01
//! uses [`stats::sidak`]`(0.01, m)`.
//!
//! ```xml
//! <!-- plt chi2 bsdfs.xml: every top-level BSDF of the file is tested -->
//! <scene version="0.6.0">
//!     <bsdf type="diffuse"> <rgb name="reflectance" value="0.2, 0.5, 0.8"/> </bsdf>
//! </scene>
//! ```

mod chi2;
pub mod grid;
pub mod quadrature;
pub mod reference;
pub mod stats;
pub mod tally;

#[cfg(test)]
mod tests;

pub use chi2::{test_direction, ALBEDO_SLACK};
pub use stats::Pearson;

use crate::bsdf::{Bsdf, BsdfContext, BsdfFlags, BsdfSample, ScalarBsdf, TransportMode};
use crate::wave::WaveBsdf;
use glam::{Vec2, Vec3};
use plt_spectrum::{SampledSpectrum, SampledWavelengths};
use std::fmt;

/// Wavelengths per test (every albedo check is made for each).
pub const NW: usize = 4;

/// Statistical checks per incident direction: χ², pdf mass, albedo bound (or = 1), albedo
/// quadrature. The per-sample checks are exact and not counted.
pub const CHECKS_PER_DIRECTION: usize = 4;

/// The thing under test: a BSDF at one surface point (texture coordinates, wavelengths).
/// A trait so that the statistics can be tested with deliberately wrong samplers.
pub trait Subject: Sync {
    fn sample(&self, wi: Vec3, u: f32, u2: Vec2, mode: TransportMode) -> Option<BsdfSample<NW>>;
    fn eval(&self, wi: Vec3, wo: Vec3, mode: TransportMode) -> SampledSpectrum<NW>;
    fn pdf(&self, wi: Vec3, wo: Vec3, mode: TransportMode) -> f32;
    /// The albedo must be exactly 1 (else it must be ≤ 1).
    fn is_lossless(&self) -> bool;
}

/// A scalar BSDF at texture coordinates `uv` for wavelengths `wl`: a classical [`Bsdf`] or the
/// envelope of a [`WaveBsdf`].
pub struct BsdfSubject<'a, B: ScalarBsdf + ?Sized = Bsdf> {
    pub bsdf: &'a B,
    pub uv: Vec2,
    pub wl: SampledWavelengths<NW>,
}

impl<B: ScalarBsdf + ?Sized> Subject for BsdfSubject<'_, B> {
    fn sample(&self, wi: Vec3, u: f32, u2: Vec2, mode: TransportMode) -> Option<BsdfSample<NW>> {
        let ctx = BsdfContext::new(self.uv, &self.wl).with_mode(mode);
        self.bsdf.sample(wi, u, u2, &ctx)
    }
    fn eval(&self, wi: Vec3, wo: Vec3, mode: TransportMode) -> SampledSpectrum<NW> {
        let ctx = BsdfContext::new(self.uv, &self.wl).with_mode(mode);
        self.bsdf.eval(wi, wo, &ctx)
    }
    fn pdf(&self, wi: Vec3, wo: Vec3, mode: TransportMode) -> f32 {
        let ctx = BsdfContext::new(self.uv, &self.wl).with_mode(mode);
        self.bsdf.pdf(wi, wo, &ctx)
    }
    fn is_lossless(&self) -> bool {
        self.bsdf.is_lossless()
    }
}

/// Test parameters.
#[derive(Clone, Debug)]
pub struct Config {
    /// Draws of the main pass (the pilot and the radiance pass draw an eighth as many each).
    pub samples: usize,
    /// Rings and sectors of the χ² grid.
    pub theta_bins: usize,
    pub phi_bins: usize,
    pub seed: u64,
    /// Significance of each statistical check.
    pub alpha: f64,
}

impl Default for Config {
    /// 2¹⁸ draws on 16 × 32 cells: ~500 draws per cell for a diffuse lobe (the χ² approximation
    /// wants ≥ 5; more per cell buys power against small deviations), and a standard error of
    /// the albedo of ~1e-3. `alpha` 1e-5: a family of about a thousand checks at 0.01.
    fn default() -> Self {
        Config {
            samples: 1 << 18,
            theta_bins: 16,
            phi_bins: 32,
            seed: 0x00c0_ffee,
            alpha: 1e-5,
        }
    }
}

/// The checks, as named in reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Check {
    /// A sample with NaN/Inf, `pdf ≤ 0`, `f < 0` or a non-unit `wo`.
    InvalidSample,
    /// `sample`'s `f`/`pdf` differ from `eval`/`pdf` at the sampled direction.
    SampleEval,
    /// `pdf` or `eval` is not finite somewhere on the sphere.
    NonFinite,
    /// Sampled directions do not follow the pdf.
    Chi2,
    /// The fraction of non-delta samples differs from `∫ pdf`.
    PdfMass,
    AlbedoAboveOne,
    AlbedoNotOne,
    /// Sampled non-delta albedo differs from the quadrature of `eval`.
    AlbedoQuadrature,
}

impl fmt::Display for Check {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Check::InvalidSample => "invalid-sample",
            Check::SampleEval => "sample-vs-eval",
            Check::NonFinite => "non-finite",
            Check::Chi2 => "chi2",
            Check::PdfMass => "pdf-mass",
            Check::AlbedoAboveOne => "albedo>1",
            Check::AlbedoNotOne => "albedo!=1",
            Check::AlbedoQuadrature => "albedo-quadrature",
        })
    }
}

/// One failed check, with numbers.
#[derive(Clone, Debug)]
pub struct Failure {
    pub check: Check,
    /// The deciding number, short (`p=3.1e-09`, `albedo=1.0213`).
    pub value: String,
    /// Everything needed to start debugging.
    pub detail: String,
}

/// Everything measured for one incident direction.
#[derive(Clone, Debug)]
pub struct DirectionReport {
    pub wi: Vec3,
    pub samples: usize,
    pub non_delta: usize,
    pub delta: usize,
    /// `sample` returned `None`.
    pub failed: usize,
    /// The χ² grid, described.
    pub grid: String,
    pub chi2: Pearson,
    /// `∫ pdf dω` over the sphere by quadrature, and its error estimate.
    pub pdf_mass: f64,
    pub pdf_mass_err: f64,
    /// p-value of the non-delta fraction against `pdf_mass`.
    pub mass_p: f64,
    /// (mean, standard error) of the weight per wavelength: all samples; non-delta part.
    pub albedo: [(f64, f64); NW],
    pub albedo_non_delta: [(f64, f64); NW],
    /// (value, error estimate) of `∫ eval |cos θₒ| dω` per wavelength.
    pub albedo_quadrature: [(f64, f64); NW],
    /// Cells whose quadrature stopped at the region limit.
    pub unconverged_cells: usize,
    /// pdf + eval evaluations of the quadrature.
    pub evaluations: usize,
    pub failures: Vec<Failure>,
}

impl DirectionReport {
    pub fn passed(&self) -> bool {
        self.failures.is_empty()
    }

    /// The albedo averaged over the wavelengths.
    pub fn mean_albedo(&self) -> f64 {
        average(&self.albedo)
    }

    /// Its non-delta part, sampled and by quadrature, averaged over the wavelengths.
    pub fn mean_albedo_non_delta(&self) -> (f64, f64) {
        (
            average(&self.albedo_non_delta),
            average(&self.albedo_quadrature),
        )
    }

    /// The smaller of the χ² and pdf-mass p-values.
    pub fn worst_p(&self) -> f64 {
        self.chi2.p_value.min(self.mass_p)
    }

    /// `θ=45° φ=30°`, the incident direction in degrees.
    pub fn angles(&self) -> String {
        let w = self.wi.as_dvec3();
        let theta = w.z.clamp(-1.0, 1.0).acos().to_degrees();
        let phi = w.y.atan2(w.x).to_degrees().rem_euclid(360.0);
        format!("θ={theta:.0}° φ={phi:.0}°")
    }
}

fn average(v: &[(f64, f64); NW]) -> f64 {
    v.iter().map(|a| a.0).sum::<f64>() / NW as f64
}

/// Incident directions `(θ, φ)` in degrees: normal, oblique, grazing, and near-tangent, at
/// different azimuths (anisotropic models must not only be tested along `x`).
pub const INCIDENT_ANGLES: [(f64, f64); 5] = [
    (0.0, 0.0),
    (20.0, 300.0),
    (45.0, 30.0),
    (85.0, 120.0),
    (89.0, 250.0),
];

/// A unit direction from `(θ, φ)` in degrees; `θ = 0` is exactly `+z`.
pub fn direction(theta_deg: f64, phi_deg: f64) -> Vec3 {
    if theta_deg == 0.0 {
        return Vec3::Z;
    }
    let (st, ct) = theta_deg.to_radians().sin_cos();
    let (sp, cp) = phi_deg.to_radians().sin_cos();
    Vec3::new((st * cp) as f32, (st * sp) as f32, ct as f32).normalize()
}

/// Whether `sample` ever returns a direction for `wi` below the surface (a two-sided BSDF).
pub fn scatters_from_below(bsdf: &Bsdf) -> bool {
    let wl = SampledWavelengths::<NW>::sample_visible(0.5);
    let ctx = BsdfContext::new(Vec2::new(0.3, 0.4), &wl).with_mode(TransportMode::Importance);
    INCIDENT_ANGLES.iter().any(|&(t, p)| {
        let wi = direction(180.0 - t, p);
        (0..64).any(|i| {
            let u = (i as f32 + 0.5) / 64.0;
            let u2 = Vec2::new(
                (i as f32 * 0.618_034).fract(),
                (i as f32 * 0.414_214).fract(),
            );
            bsdf.sample(wi, u, u2, &ctx).is_some()
        })
    })
}

/// The incident directions a BSDF is tested for: [`INCIDENT_ANGLES`] above the surface, and
/// mirrored below it when the BSDF transmits or is two-sided.
pub fn plan(bsdf: &Bsdf) -> Vec<Vec3> {
    let mut dirs: Vec<Vec3> = INCIDENT_ANGLES
        .iter()
        .map(|&(t, p)| direction(t, p))
        .collect();
    if bsdf.flags().contains(BsdfFlags::TRANSMISSION) || scatters_from_below(bsdf) {
        dirs.extend(
            INCIDENT_ANGLES
                .iter()
                .map(|&(t, p)| direction(180.0 - t, p)),
        );
    }
    dirs
}

/// The results for one BSDF.
#[derive(Clone, Debug)]
pub struct BsdfReport {
    pub directions: Vec<DirectionReport>,
}

impl BsdfReport {
    pub fn passed(&self) -> bool {
        self.directions.iter().all(|d| d.passed())
    }

    /// Smallest and largest albedo over the incident directions (wavelength average): the
    /// energy a single-scattering model loses is `1 − min`.
    pub fn albedo_range(&self) -> (f64, f64) {
        self.directions
            .iter()
            .map(|d| d.mean_albedo())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), a| {
                (lo.min(a), hi.max(a))
            })
    }

    pub fn worst_p(&self) -> f64 {
        self.directions
            .iter()
            .map(|d| d.worst_p())
            .fold(1.0, f64::min)
    }
}

/// Tests `bsdf` for each of `dirs`. Each direction `j` has its own seed, wavelengths and
/// texture coordinates, derived from `j` and `cfg.seed` alone (not from the BSDF's place in a
/// file), so adding a BSDF to a file does not change the draws of the others.
pub fn test_bsdf(bsdf: &Bsdf, dirs: &[Vec3], cfg: &Config) -> BsdfReport {
    test_subjects(|uv, wl| BsdfSubject { bsdf, uv, wl }, dirs, cfg)
}

/// [`test_bsdf`] for the scalar envelope of a wave BSDF ([`crate::wave`]).
pub fn test_wave_bsdf(bsdf: &WaveBsdf, dirs: &[Vec3], cfg: &Config) -> BsdfReport {
    test_subjects(|uv, wl| BsdfSubject { bsdf, uv, wl }, dirs, cfg)
}

/// The incident directions of a wave BSDF's envelope test: above, and below too when it transmits or
/// is a two-sided wrapper.
pub fn wave_plan(bsdf: &WaveBsdf) -> Vec<Vec3> {
    let below = bsdf.flags().contains(BsdfFlags::TRANSMISSION)
        || matches!(bsdf, WaveBsdf::Wrapper(w) if matches!(**w, crate::wave::wrappers::Wrapper::TwoSided { .. }));
    let mut dirs: Vec<Vec3> = INCIDENT_ANGLES
        .iter()
        .map(|&(t, p)| direction(t, p))
        .collect();
    if below {
        dirs.extend(
            INCIDENT_ANGLES
                .iter()
                .map(|&(t, p)| direction(180.0 - t, p)),
        );
    }
    dirs
}

/// Each direction `j` has its own seed, wavelengths and texture coordinates, derived from `j` and
/// `cfg.seed` alone.
fn test_subjects<S: Subject>(
    make: impl Fn(Vec2, SampledWavelengths<NW>) -> S,
    dirs: &[Vec3],
    cfg: &Config,
) -> BsdfReport {
    let directions = dirs
        .iter()
        .enumerate()
        .map(|(j, &wi)| {
            let jf = j as f32;
            let subject = make(
                Vec2::new(
                    (0.3 + 0.754_877 * jf).fract(),
                    (0.4 + 0.569_840 * jf).fract(),
                ),
                SampledWavelengths::sample_visible((0.37 + 0.618_034 * jf).fract()),
            );
            let cfg = Config {
                seed: tally::mix(cfg.seed ^ (j as u64).wrapping_mul(0x9e37_79b9)),
                ..cfg.clone()
            };
            test_direction(&subject, wi, &cfg)
        })
        .collect();
    BsdfReport { directions }
}

//! plt-spectrum: everything about light's wavelength dependence.
//!
//! * [`SampledWavelengths`]: hero-wavelength sampling (Wilkie et al. 2014) — `N` wavelengths per
//!   camera sample, equally spaced over the visible range with one random offset, wrapping.
//! * [`SampledSpectrum`]: a spectrum's values at those `N` wavelengths (`f32` arithmetic).
//! * [`Spectrum`]: a spectral distribution as a closed enum (constant, piecewise linear, blackbody,
//!   RGB-upsampled albedo / unbounded / illuminant, tabulated). [`Spectrum::sample`] is
//!   allocation-free and `Spectrum` is `Send + Sync`.
//! * Colorimetry: CIE 1931 2° matching functions ([`cie`]), [`to_xyz`] (normalised so that a
//!   constant spectrum of 1 has Y = 1), [`xyz_to_linear_srgb`].
//! * RGB → spectrum by Jakob & Hanika 2019 ([`rgb`]), from a table generated at build time.
//! * [`ior`]: indices of refraction by name (Mitsuba 0.6's dielectric media, measured conductors).
//! * [`blackbody`] (Planck's law in W·m⁻²·sr⁻¹·nm⁻¹, Mitsuba 0.6's `<blackbody>` unit), and
//!   [`named()`] spectra (`"d65"`).
//!
//! Units: wavelengths in nanometres (`lambda_nm`).

pub mod blackbody;
pub mod cie;
pub mod ior;
pub mod named;
pub mod rgb;
mod sampled;
mod spectrum;
mod wavelengths;

pub use blackbody::planck_nm;
pub use cie::{linear_srgb_to_xyz, to_xyz, xyz_to_linear_srgb, XyzWeights, CIE_Y_INTEGRAL};
pub use named::named;
pub use rgb::{rgb_upsampler, RgbIntent, RgbSigmoid, RgbUpsampler};
pub use sampled::SampledSpectrum;
pub use spectrum::{PiecewiseLinear, Spectrum, SpectrumError};
pub use wavelengths::SampledWavelengths;

/// Shortest wavelength plt renders, in nm (the CIE 1931 table's start).
pub const LAMBDA_MIN_NM: f32 = 360.0;
/// Longest wavelength plt renders, in nm (the CIE 1931 table's end).
pub const LAMBDA_MAX_NM: f32 = 830.0;
/// Width of the visible range, in nm.
pub const LAMBDA_RANGE_NM: f32 = LAMBDA_MAX_NM - LAMBDA_MIN_NM;
/// Default number of hero wavelengths per sample.
pub const DEFAULT_N: usize = 4;

//! The spectral radiance of the solar disk seen through the atmosphere: Preetham, Shirley and
//! Smits, "A Practical Analytic Model for Daylight" (SIGGRAPH 1999, Appendix A.1), the model of
//! Mitsuba 0.6's `sun` (its `computeSunRadiance`), with the tables of
//! `data/preetham_1999_sun.rs`.
//!
//! The extraterrestrial radiance `L₀(λ)` is attenuated by Rayleigh scattering, aerosols
//! (Ångström, α = 1.3, β from the turbidity), ozone (0.35 cm), the uniformly mixed gases and
//! water vapour (2 cm), each `τ = exp(−m k …)` over the relative optical air mass `m` of the
//! sun's zenith angle (Kasten's formula).
//!
//! Wavelengths: the `L₀` table covers 380–750 nm and Mitsuba 0.6 is black outside it. plt
//! continues it with the shape of a 5778 K blackbody (the solar photosphere's effective
//! temperature), scaled to meet the table at 380 and at 750 nm: the solar continuum beyond
//! 750 nm follows that blackbody to a few per cent (the table itself matches the unscaled
//! 5778 K Planck radiance to 3 % at 750 nm). The transmittances are evaluated at each wavelength
//! (an absorption table is zero outside its range, as in Mitsuba).

mod data {
    include!("../../../data/preetham_1999_sun.rs");
}

use plt_spectrum::{planck_nm, Spectrum, LAMBDA_MAX_NM, LAMBDA_MIN_NM};

/// Temperature of the blackbody that continues the table (K).
pub const SUN_TEMPERATURE_K: f64 = 5778.0;

/// Linear interpolation in a table, zero outside it (Mitsuba's `InterpolatedSpectrum`).
fn lerp_table(nm: &[f64], v: &[f64], lambda: f64) -> f64 {
    let (first, last) = (nm[0], nm[nm.len() - 1]);
    if !(lambda >= first && lambda <= last) {
        return 0.0;
    }
    let hi = nm.partition_point(|&x| x <= lambda).clamp(1, nm.len() - 1);
    let lo = hi - 1;
    let t = (lambda - nm[lo]) / (nm[hi] - nm[lo]);
    v[lo] + t * (v[hi] - v[lo])
}

/// Extraterrestrial solar radiance (W·m⁻²·sr⁻¹·nm⁻¹): the table, continued by the blackbody.
pub fn extraterrestrial_radiance(lambda_nm: f64) -> f64 {
    let table = &data::SOLAR_RADIANCE_380_750;
    let planck = |l: f64| planck_nm(l as f32, SUN_TEMPERATURE_K as f32) as f64;
    if lambda_nm < 380.0 {
        table[0] * planck(lambda_nm) / planck(380.0)
    } else if lambda_nm > 750.0 {
        table[37] * planck(lambda_nm) / planck(750.0)
    } else {
        let nm: [f64; 38] = std::array::from_fn(|i| 380.0 + 10.0 * i as f64);
        lerp_table(&nm, table, lambda_nm)
    }
}

/// Relative optical air mass at zenith angle `theta_rad` (Kasten 1966, as Preetham).
pub fn air_mass(theta_rad: f64) -> f64 {
    1.0 / (theta_rad.cos() + 0.15 * (93.885 - theta_rad.to_degrees()).powf(-1.253))
}

/// Atmospheric transmittance of the direct beam at `lambda_nm` for the sun at zenith angle
/// `theta_rad` (≤ 90°) and `turbidity`.
pub fn transmittance(lambda_nm: f64, theta_rad: f64, turbidity: f64) -> f64 {
    let m = air_mass(theta_rad);
    let um = lambda_nm / 1000.0;
    let beta = 0.046_083_658_220_50 * turbidity - 0.045_860_259_285_22;
    let rayleigh = (-m * 0.008_735 * um.powf(-4.08)).exp();
    let aerosol = (-m * beta * um.powf(-1.3)).exp();
    let ozone_cm = 0.35;
    let k_o = lerp_table(&data::OZONE_NM, &data::OZONE_K, lambda_nm);
    let ozone = (-m * k_o * ozone_cm).exp();
    let k_g = lerp_table(&data::MIXED_GAS_NM, &data::MIXED_GAS_K, lambda_nm);
    let gas = (-1.41 * k_g * m / (1.0 + 118.93 * k_g * m).powf(0.45)).exp();
    let water_cm = 2.0;
    let k_wa = lerp_table(&data::WATER_NM, &data::WATER_K, lambda_nm);
    let water =
        (-0.2385 * k_wa * water_cm * m / (1.0 + 20.07 * k_wa * water_cm * m).powf(0.45)).exp();
    rayleigh * aerosol * ozone * gas * water
}

/// Radiance of the solar disk at the ground (W·m⁻²·sr⁻¹·nm⁻¹).
pub fn sun_radiance(lambda_nm: f64, theta_rad: f64, turbidity: f64) -> f64 {
    extraterrestrial_radiance(lambda_nm) * transmittance(lambda_nm, theta_rad, turbidity)
}

/// [`sun_radiance`] × `scale` tabulated every nanometre over the rendered range (every table
/// knot is a whole nanometre, so linear interpolation reproduces the model there).
pub fn sun_radiance_spectrum(theta_rad: f64, turbidity: f64, scale: f64) -> Spectrum {
    let n = (LAMBDA_MAX_NM - LAMBDA_MIN_NM) as usize + 1;
    let lambdas: Vec<f32> = (0..n).map(|i| LAMBDA_MIN_NM + i as f32).collect();
    let values: Vec<f32> = lambdas
        .iter()
        .map(|&l| (sun_radiance(l as f64, theta_rad, turbidity) * scale) as f32)
        .collect();
    Spectrum::piecewise_linear(&lambdas, &values).expect("a valid 1 nm table")
}

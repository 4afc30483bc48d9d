//! The polarised sky of `bdpt_plt` (issue 13): skylight is sunlight scattered once by molecules
//! (Rayleigh), so light arriving from a sky direction v̂ is linearly polarised with degree
//!
//!   P(γ) = k · sin²γ / (1 + cos²γ),   cos γ = v̂ · ŝ_sun,
//!
//! γ the angle between v̂ and the sun, k the emitter's `polarization` factor in [0, 1] (default 1;
//! the real clear sky peaks near 0.75, 90° from the sun), and its electric field perpendicular to
//! the scattering plane through the sun, the sky point and the viewer: ê ∝ ŝ_sun × v̂. The degree
//! is the same at every wavelength; the radiance is the Hosek–Wilkie model's, unchanged. A
//! `sunsky` polarises only its sky: where the sun disc adds its unpolarised radiance, the degree
//! falls by the sky's share, per wavelength. Classical integrators ignore all of this.

use super::sky::SkyLight;
use super::sunsky::SunSkyLight;
use super::{param_error, Emitter};
use glam::Vec3;
use plt_spectrum::{SampledSpectrum, SampledWavelengths};
use plt_xml::{Properties, Result};

/// Reads `polarization` (default 1), which must lie in [0, 1].
pub fn factor(props: &Properties) -> Result<f32> {
    let k = props.float("polarization", 1.0)?;
    if !(0.0..=1.0).contains(&k) {
        return Err(param_error(
            props,
            "polarization",
            "polarization must lie in [0, 1]",
        ));
    }
    Ok(k as f32)
}

/// The Rayleigh degree sin²γ/(1 + cos²γ) for cos γ = `cos_gamma`.
#[inline]
pub fn rayleigh_degree(cos_gamma: f32) -> f32 {
    let c2 = (cos_gamma * cos_gamma).min(1.0);
    (1.0 - c2) / (1.0 + c2)
}

impl SkyLight {
    /// The linear polarisation of the light arriving from world direction `to_sky` (unit, toward
    /// the sky): its degree and its electric-field axis (unit, world, ⟂ `to_sky`); `None` where it is
    /// unpolarised (`polarization` 0, or looking straight at or away from the sun).
    pub fn polarisation(&self, to_sky: Vec3) -> Option<(f32, Vec3)> {
        if self.polarization <= 0.0 {
            return None;
        }
        let axis = self.sun_world.cross(to_sky);
        let n = axis.length();
        if !(n > 1e-6) {
            return None;
        }
        let degree = self.polarization * rayleigh_degree(self.sun_world.dot(to_sky));
        Some((degree, axis / n))
    }
}

impl Emitter {
    /// The linear polarisation, per wavelength, of the light this emitter sends along the ray that
    /// arrives from world direction `to_sky` (infinite emitters): degree and E-field axis; `None`
    /// for unpolarised emitters (all but `sky` and `sunsky`).
    pub fn polarisation<const N: usize>(
        &self,
        to_sky: Vec3,
        wl: &SampledWavelengths<N>,
    ) -> Option<(SampledSpectrum<N>, Vec3)> {
        match self {
            Emitter::Sky(sky) => sky
                .polarisation(to_sky)
                .map(|(d, axis)| (SampledSpectrum::splat(d), axis)),
            Emitter::SunSky(l) => sunsky_polarisation(l, to_sky, wl),
            _ => None,
        }
    }

    /// The emitter can send polarised light.
    pub fn is_polarised(&self) -> bool {
        match self {
            Emitter::Sky(sky) => sky.polarization > 0.0,
            Emitter::SunSky(l) => l.sky.polarization > 0.0,
            _ => false,
        }
    }
}

/// The sky's degree diluted by the sun disc's unpolarised radiance along the same direction.
fn sunsky_polarisation<const N: usize>(
    l: &SunSkyLight,
    to_sky: Vec3,
    wl: &SampledWavelengths<N>,
) -> Option<(SampledSpectrum<N>, Vec3)> {
    let (degree, axis) = l.sky.polarisation(to_sky)?;
    let sky = l.sky.le_escaped(to_sky, wl);
    let total = sky + l.sun.le_escaped(to_sky, wl);
    let d = SampledSpectrum::new(std::array::from_fn(|i| {
        if total[i] > 0.0 {
            degree * sky[i] / total[i]
        } else {
            0.0
        }
    }));
    Some((d, axis))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rayleigh_degree_is_one_at_ninety_degrees_and_zero_toward_the_sun() {
        assert!((rayleigh_degree(0.0) - 1.0).abs() < 1e-7);
        assert_eq!(rayleigh_degree(1.0), 0.0);
        assert_eq!(rayleigh_degree(-1.0), 0.0);
        // 45°: ½ / (3/2) = ⅓.
        let c = std::f32::consts::FRAC_1_SQRT_2;
        assert!((rayleigh_degree(c) - 1.0 / 3.0).abs() < 1e-6);
        // Rounding beyond |cos| = 1 stays finite and non-negative.
        assert_eq!(rayleigh_degree(1.0000001), 0.0);
    }
}

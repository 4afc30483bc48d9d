//! The light state carried along a path, as a type parameter of the integrators.
//!
//! A camera path accumulates a *path weight* from the sensor towards the light: for the radiometric
//! model it is one throughput value per hero wavelength; a polarimetric model carries a Mueller
//! matrix (in a reference frame) per wavelength, and the coherent model of plt-spec §7 a beam state.
//! Integrators are written once against [`LightState`] and monomorphised: the radiometric
//! instantiation is plain spectral arithmetic ([`Radiometric`] is a `SampledSpectrum` newtype whose
//! methods inline to the same multiplications a renderer without the abstraction would do).
//!
//! The integrator asks the state three things:
//! * [`LightState::scatter`]: the weight after a scattering vertex, given the vertex geometry and the
//!   scalar-envelope weight `f·|cos θ| / pdf` (the BSDF's `sample`/`pdf`/`eval` work on the scalar
//!   envelope in every model, so that MIS and Russian roulette stay model independent);
//! * [`LightState::envelope`]: the scalar envelope of the weight (for Russian roulette);
//! * [`LightState::measure`]: what the sensor records when unpolarised emitted radiance `le` reaches
//!   it along this path (S₀ for polarimetric states).

use glam::Vec3;
use plt_spectrum::SampledSpectrum;

/// A scattering vertex as a light-state model sees it (world space).
#[derive(Clone, Copy, Debug)]
pub struct ScatterVertex {
    pub p: Vec3,
    /// Shading normal.
    pub n: Vec3,
    /// Direction towards the previous vertex (the camera side).
    pub wi: Vec3,
    /// Scattered direction (towards the light side).
    pub wo: Vec3,
}

/// The state of a camera path's weight; see the module documentation.
pub trait LightState<const N: usize>: Copy + Send + Sync + 'static {
    /// The model's name ("radiometric", ...), for logs and statistics.
    const NAME: &'static str;

    /// The weight of a fresh camera ray (the sensor's importance, 1 per wavelength).
    fn camera() -> Self;

    /// The weight after scattering at `v` with scalar-envelope weight `weight` (f·|cos|/pdf).
    fn scatter(self, v: &ScatterVertex, weight: SampledSpectrum<N>) -> Self;

    /// Multiplies by a model-independent scalar factor (Russian roulette survival, MIS).
    fn scale(self, k: f32) -> Self;

    /// The scalar envelope (per-wavelength throughput of unpolarised light).
    fn envelope(&self) -> SampledSpectrum<N>;

    /// The radiance the sensor records when unpolarised radiance `le` arrives along this path.
    fn measure(&self, le: SampledSpectrum<N>) -> SampledSpectrum<N>;
}

/// Classical spectral radiance: the path weight is one throughput per hero wavelength.
#[derive(Clone, Copy, Debug)]
pub struct Radiometric<const N: usize>(pub SampledSpectrum<N>);

impl<const N: usize> LightState<N> for Radiometric<N> {
    const NAME: &'static str = "radiometric";

    #[inline(always)]
    fn camera() -> Self {
        Radiometric(SampledSpectrum::splat(1.0))
    }

    #[inline(always)]
    fn scatter(self, _v: &ScatterVertex, weight: SampledSpectrum<N>) -> Self {
        Radiometric(self.0 * weight)
    }

    #[inline(always)]
    fn scale(self, k: f32) -> Self {
        Radiometric(self.0 * k)
    }

    #[inline(always)]
    fn envelope(&self) -> SampledSpectrum<N> {
        self.0
    }

    #[inline(always)]
    fn measure(&self, le: SampledSpectrum<N>) -> SampledSpectrum<N> {
        self.0 * le
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn radiometric_is_spectral_multiplication() {
        let v = ScatterVertex {
            p: Vec3::ZERO,
            n: Vec3::Z,
            wi: Vec3::Z,
            wo: Vec3::Z,
        };
        let s = Radiometric::<4>::camera()
            .scatter(&v, SampledSpectrum([0.5, 0.25, 1.0, 0.0]))
            .scale(2.0);
        assert_eq!(s.envelope().0, [1.0, 0.5, 2.0, 0.0]);
        assert_eq!(
            s.measure(SampledSpectrum::splat(3.0)).0,
            [3.0, 1.5, 6.0, 0.0]
        );
    }
}

//! `polarizer` and `retarder`: ideal thin optical sheets that transmit straight through (plt's own
//! plugins, for optical test set-ups; named and parameterised in Mitsuba's style).
//!
//! Under `bdpt_plt` they act on the polarisation ([`crate::wave::sheet`]): the ideal linear polariser
//! M_P(θ) = ½[[1, c, s, 0], [c, c², cs, 0], [s, cs, s², 0], [0, 0, 0, 0]] (c = cos 2θ, s = sin 2θ:
//! aligned light passes unchanged, unpolarised light is halved) and the linear retarder of retardance δ
//! with its fast axis at θ. Under the classical integrators, which carry unpolarised light, the
//! polariser transmits ½ and the retarder 1. Both are pass-throughs (Mitsuba's `null` semantics: the
//! path continues as if the surface were not there, also for `hideEmitters`), from either side.
//!
//! `theta` is measured in the shading frame (x̂ = normalised ∂p/∂u, turning toward ŷ = ẑ × x̂; for a
//! `rectangle`, from the shape's local +x toward +y), see [`crate::wave`].
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `theta` | float | 0 | transmission axis (polarizer) or fast axis (retarder), degrees |
//! | `delta` | float | 90 | retardance, degrees (retarder only) |
//!
//! ```xml
//! <bsdf type="polarizer"><float name="theta" value="45"/></bsdf>
//! <bsdf type="retarder"><float name="theta" value="45"/><float name="delta" value="90"/></bsdf>
//! ```

use super::{Bsdf, BsdfContext, BsdfFlags, BsdfModel, BsdfSample};
use crate::BuildCache;
use glam::{Vec2, Vec3};
use plt_spectrum::SampledSpectrum;
use plt_xml::{Object, Result};

/// Which sheet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SheetKind {
    /// Ideal linear polariser.
    Polarizer,
    /// Linear retarder of retardance `delta_rad`.
    Retarder { delta_rad: f64 },
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sheet {
    pub kind: SheetKind,
    /// The axis angle in the shading frame (radians).
    pub theta_rad: f64,
}

impl Sheet {
    /// The fraction of unpolarised light transmitted.
    pub fn unpolarised_transmission(&self) -> f32 {
        match self.kind {
            SheetKind::Polarizer => 0.5,
            SheetKind::Retarder { .. } => 1.0,
        }
    }
}

impl BsdfModel for Sheet {
    fn eval<const N: usize>(&self, _: Vec3, _: Vec3, _: &BsdfContext<N>) -> SampledSpectrum<N> {
        SampledSpectrum::zero()
    }

    fn sample<const N: usize>(
        &self,
        wi: Vec3,
        _u: f32,
        _u2: Vec2,
        _ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        let t = SampledSpectrum::splat(self.unpolarised_transmission());
        BsdfSample::delta(-wi, t, 1.0, self.flags(), 1.0)
    }

    fn pdf<const N: usize>(&self, _: Vec3, _: Vec3, _: &BsdfContext<N>) -> f32 {
        0.0
    }

    fn flags(&self) -> BsdfFlags {
        BsdfFlags::NULL | BsdfFlags::TRANSMISSION | BsdfFlags::DELTA
    }

    fn is_lossless(&self) -> bool {
        matches!(self.kind, SheetKind::Retarder { .. })
    }
}

/// Builds a `polarizer` or a `retarder`.
pub fn build(obj: &Object, _cache: &mut BuildCache) -> Result<Bsdf> {
    let theta_rad = obj.props.float("theta", 0.0)?.to_radians();
    let kind = if obj.plugin_type == "retarder" {
        SheetKind::Retarder {
            delta_rad: obj.props.float("delta", 90.0)?.to_radians(),
        }
    } else {
        SheetKind::Polarizer
    };
    Ok(Bsdf::Sheet(Sheet { kind, theta_rad }))
}

//! `grating`: a sinusoidal phase grating on a base surface (plt-spec §6; the paper's renderer's
//! `grating`, whose scenes load unchanged).
//!
//! The base is either one nested BSDF or, as in the paper's renderer, the grating's own smooth
//! conductor (`material`, `eta`, `k`, `extEta`, `specularReflectance`, read as `conductor` reads them).
//! Under the classical integrators the grating renders **as its base surface** (the orders are a wave
//! effect) and the loader warns once per element that the full model needs `bdpt_plt`; under
//! `bdpt_plt` every order n, |n| ≤ N, is a coherence-broadened lobe ([`crate::wave::grating`]), over a
//! smooth or rough `conductor`/`dielectric` or a `roughconductor`/`roughdielectric` base (on a `diffuse`
//! base the orders are invisible: it renders as the base, with a warning; other bases are refused).
//!
//! Efficiencies come from the peak-to-peak `height` b (physical: J_n(υ)², υ = k (b/2)(cos ϑi + cos ϑo),
//! the thin phase grating) or, for the paper's scenes, from `lobes` (relative efficiencies of the orders
//! n = 1, 2, …, the same for ±n) with `q` (the efficiency of the specular order n = 0): then order 0
//! carries q and order ±n carries (1 − q)·ℓ_n / (2 Σ ℓ). The paper's renderer divides by 2 Σ min(1, ℓ);
//! the two agree for ℓ ≤ 1, and ours keeps Σ = 1. Given both, `height` wins and the loader warns.
//!
//! Grating axis ĝ (the direction in which the orders fan out, perpendicular to the grooves), in the
//! shading frame of [`crate::wave`] (x̂ = normalised ∂p/∂u, ŷ = ẑ × x̂):
//! - `gratingType` = `uv`, `gratingInDirectionU` = true (default): the grooves run along ∂p/∂u and
//!   ĝ = ŷ, the component of ∂p/∂v perpendicular to ∂p/∂u (the normalised ∂p/∂v, as in the paper's
//!   renderer, wherever ∂p/∂u ⊥ ∂p/∂v); false swaps u and v: ĝ = x̂.
//! - `radial`: circular grooves about uv (0.5, 0.5): ĝ = (u − ½, v − ½) normalised, read as
//!   components along (x̂, ŷ) (exact for orthogonal uv axes of equal scale, e.g. a `rectangle` or a
//!   mesh with planar-mapped uv; not a `disk`, whose uv is polar, (r, φ/2π), so its grooves are
//!   circular with `uv` and `gratingInDirectionU` = false instead); at the centre itself ĝ = ŷ.
//!   `gratingInDirectionU` is ignored.
//!
//! The sign of ĝ never matters: orders ±n are both present with equal efficiencies.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `pitch` | float | 1.6 | grating period Λ (µm), > 0 |
//! | `height` | float | 0.1 | peak-to-peak height b (µm), ≥ 0 |
//! | `lobes` | string | — | paper-renderer compatibility: efficiencies of orders 1, 2, … (separated by spaces, `,` or `;`), ≥ 0 |
//! | `q` | float | 0.5 | with `lobes`: efficiency of order 0, in [0, 1] |
//! | `lobeCount` | integer | 3 | N: orders −N…N are rendered, ≤ 32 (with `lobes`, N is their count and `lobeCount` is unused) |
//! | `lobesSamplingWeight` | float | 0.9 | in [0, 1]: the share of order choices made by efficiency (the rest uniform) |
//! | `gratingType` | string | `uv` | `uv` or `radial` |
//! | `gratingInDirectionU` | boolean | true | `uv`: grooves along ∂p/∂u (true) or ∂p/∂v (false) |
//! | (base) | | | one nested bsdf, or `material` (Cu), `eta`, `k`, `extEta`, `specularReflectance` |
//!
//! ```xml
//! <bsdf type="grating">
//!     <float name="pitch" value="1.6"/>
//!     <float name="height" value="0.12"/>
//!     <string name="material" value="Al"/>
//! </bsdf>
//! ```

use super::conductor::{Conductor, ConductorIndex};
use super::params::EnergyConservation;
use super::{build_bsdf, Bsdf, BsdfContext, BsdfFlags, BsdfModel, BsdfSample};
use crate::texture::texture_param;
use crate::BuildCache;
use glam::{Vec2, Vec3};
use plt_spectrum::SampledSpectrum;
use plt_xml::{Error, Location, Object, ObjectKind, Result};

/// Largest N (`lobeCount`, or the number of `lobes`).
pub const MAX_LOBE_COUNT: usize = 32;

/// How the orders' efficiencies are given.
#[derive(Clone, Debug, PartialEq)]
pub enum Efficiencies {
    /// A sinusoidal phase profile of peak-to-peak height b: J_n(υ)².
    Height { b_m: f64 },
    /// The paper renderer's fixed efficiencies: order 0 carries `q`, order ±n `lobes[n − 1]`
    /// (already normalised: Σ over all orders = 1).
    Fixed { q: f64, lobes: Vec<f64> },
}

/// The direction field of the grating axis ĝ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GratingType {
    /// Straight grooves along ∂p/∂u (`along_u`) or ∂p/∂v.
    Uv { along_u: bool },
    /// Circular grooves about uv (0.5, 0.5).
    Radial,
}

/// The grating's parameters, validated.
#[derive(Clone, Debug, PartialEq)]
pub struct GratingParams {
    /// Λ (m).
    pub pitch_m: f64,
    pub efficiencies: Efficiencies,
    pub kind: GratingType,
    /// N: orders −N…N.
    pub lobe_count: usize,
    /// Share of the order choice made by efficiency (the rest uniform over the propagating orders).
    pub sampling_weight: f64,
}

#[derive(Clone, Debug)]
pub struct Grating {
    /// What the classical integrators render, and the zeroth order's material.
    pub base: Box<Bsdf>,
    /// The base is the grating's own conductor (not a nested bsdf).
    pub own_base: bool,
    pub params: GratingParams,
}

impl BsdfModel for Grating {
    fn eval<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> SampledSpectrum<N> {
        self.base.eval(wi, wo, ctx)
    }

    fn sample<const N: usize>(
        &self,
        wi: Vec3,
        u: f32,
        u2: Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        self.base.sample(wi, u, u2, ctx)
    }

    fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
        self.base.pdf(wi, wo, ctx)
    }

    fn flags(&self) -> BsdfFlags {
        self.base.flags()
    }

    fn is_lossless(&self) -> bool {
        self.base.is_lossless()
    }
}

fn location_of(obj: &Object, name: &str) -> Location {
    obj.props
        .get(name)
        .map(|p| p.location.clone())
        .unwrap_or(obj.location.clone())
}

/// Parses the `lobes` string: non-negative finite numbers separated by spaces, `,` or `;`.
fn parse_lobes(obj: &Object, text: &str) -> Result<Vec<f64>> {
    let bad = |msg: String| Error::at(&location_of(obj, "lobes"), format!("grating: {msg}"));
    let mut v = Vec::new();
    for tok in text
        .split([' ', ',', ';', '\t', '\n'])
        .filter(|t| !t.is_empty())
    {
        let x: f64 = tok
            .parse()
            .map_err(|_| bad(format!("lobes: \"{tok}\" is not a number")))?;
        if !(x >= 0.0) || !x.is_finite() {
            return Err(bad(format!("lobes must be ≥ 0, got {x}")));
        }
        v.push(x);
    }
    if v.is_empty() {
        return Err(bad(
            "lobes is empty; give the efficiencies of orders 1, 2, …".into(),
        ));
    }
    if v.len() > MAX_LOBE_COUNT {
        return Err(bad(format!(
            "at most {MAX_LOBE_COUNT} lobes, got {}",
            v.len()
        )));
    }
    Ok(v)
}

impl GratingParams {
    /// Reads and validates the grating's own parameters (not the base's).
    pub fn from_object(obj: &Object, cache: &mut BuildCache) -> Result<Self> {
        let props = &obj.props;
        let fail = |name: &str, msg: String| Error::at(&location_of(obj, name), msg);
        let pitch = props.float("pitch", 1.6)?;
        if !(pitch > 0.0) || !pitch.is_finite() {
            return Err(fail(
                "pitch",
                format!("grating: pitch must be > 0 µm, got {pitch}"),
            ));
        }
        let lobes = props.string_opt("lobes")?;
        let q = props.float_opt("q")?;
        let has_height = props.has("height");
        let height = props.float("height", 0.1)?;
        if !(height >= 0.0) || !height.is_finite() {
            return Err(fail(
                "height",
                format!("grating: height must be ≥ 0 µm, got {height}"),
            ));
        }
        let efficiencies = match lobes {
            Some(text) if !has_height => {
                let lobes = parse_lobes(obj, &text)?;
                let q = q.unwrap_or(0.5);
                if !(0.0..=1.0).contains(&q) {
                    return Err(fail("q", format!("grating: q must be in [0, 1], got {q}")));
                }
                let sum: f64 = lobes.iter().sum();
                let lobes = if sum > 0.0 {
                    lobes.iter().map(|l| (1.0 - q) * l / (2.0 * sum)).collect()
                } else {
                    lobes
                };
                Efficiencies::Fixed { q, lobes }
            }
            other => {
                let why = match (other.is_some(), q.is_some()) {
                    (true, _) => Some(
                        "both height and lobes are given: height is used, lobes and q are ignored",
                    ),
                    (false, true) => Some(
                        "q (the specular weight that goes with lobes) is ignored without lobes",
                    ),
                    (false, false) => None,
                };
                if let Some(why) = why {
                    cache.warn(format!("{}: grating: {why}", obj.location));
                }
                Efficiencies::Height { b_m: height * 1e-6 }
            }
        };
        let lobe_count = match &efficiencies {
            Efficiencies::Fixed { lobes, .. } => lobes.len(),
            Efficiencies::Height { .. } => {
                let n = props.int("lobeCount", 3)?;
                if !(0..=MAX_LOBE_COUNT as i64).contains(&n) {
                    return Err(fail(
                        "lobeCount",
                        format!("grating: lobeCount must be in [0, {MAX_LOBE_COUNT}], got {n}"),
                    ));
                }
                n as usize
            }
        };
        let sampling_weight = props.float("lobesSamplingWeight", 0.9)?;
        if !(0.0..=1.0).contains(&sampling_weight) {
            return Err(fail(
                "lobesSamplingWeight",
                format!("grating: lobesSamplingWeight must be in [0, 1], got {sampling_weight}"),
            ));
        }
        let along_u = props.bool("gratingInDirectionU", true)?;
        let kind = match props.string("gratingType", "uv")?.as_str() {
            "uv" => GratingType::Uv { along_u },
            "radial" => GratingType::Radial,
            other => {
                return Err(fail(
                    "gratingType",
                    format!(
                        "grating: unknown gratingType \"{other}\"; expected \"uv\" or \"radial\""
                    ),
                ))
            }
        };
        Ok(GratingParams {
            pitch_m: pitch * 1e-6,
            efficiencies,
            kind,
            lobe_count,
            sampling_weight,
        })
    }
}

/// Builds a `grating`: its parameters, and the base (one nested bsdf, or its own conductor).
pub fn build(obj: &Object, cache: &mut BuildCache) -> Result<Bsdf> {
    let params = GratingParams::from_object(obj, cache)?;
    let children = obj.props.objects(ObjectKind::Bsdf);
    let (base, own_base) = match children.as_slice() {
        [] => {
            let index = ConductorIndex::from_object(obj)?;
            let spec = texture_param(&obj.props, "specularReflectance", 1.0, cache)?;
            let specular_reflectance =
                EnergyConservation::new(obj)?.check(spec, "specularReflectance", 1.0, cache);
            let c = Conductor {
                index,
                specular_reflectance,
                film: None,
            };
            (Bsdf::Conductor(c), true)
        }
        [one] => (build_bsdf(one, cache)?, false),
        more => {
            return Err(Error::at(
                &more[1].location,
                format!(
                    "grating takes at most one nested bsdf (its base), got {}",
                    more.len()
                ),
            ))
        }
    };
    cache.warn(format!(
        "{}: grating renders as its base surface classically; its diffraction orders need --integrator bdpt_plt",
        obj.location
    ));
    Ok(Bsdf::Grating(Grating {
        base: Box::new(base),
        own_base,
        params,
    }))
}

#[cfg(test)]
#[path = "grating_tests.rs"]
mod tests;

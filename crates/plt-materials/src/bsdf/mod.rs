//! BSDFs in the local shading frame (`+z` = shading normal), pbrt's conventions:
//!
//! * `wi` is the direction towards the viewer / the previous path vertex, `wo` the scattered
//!   direction; both point away from the surface and are unit vectors.
//! * [`Bsdf::eval`] returns `f(wi, wo)` **without** the cosine factor (Mitsuba's `eval`
//!   includes it; plt does not).
//! * [`Bsdf::sample`] returns `wo`, `f`, and the solid-angle `pdf` (for a delta lobe: `f` and
//!   `pdf` carry the same delta, so `f / pdf` is the weight and `pdf` is only a MIS number).
//! * [`Bsdf::pdf`] is the density [`Bsdf::sample`] would produce `wo` with.
//!
//! [`Bsdf`] is a closed enum dispatched with `match`; the plugins live in one file each
//! ([`diffuse`], [`twosided`]) and are registered in [`BSDF_PLUGINS`].

pub mod diffuse;
pub mod twosided;

pub use diffuse::Diffuse;
pub use twosided::TwoSided;

use crate::BuildCache;
use glam::{Vec2, Vec3};
use plt_spectrum::{SampledSpectrum, SampledWavelengths};
use plt_xml::{Error, Object, ObjectKind, Result};

/// Whether a path carries radiance (camera paths) or importance (light paths, for bdpt).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum TransportMode {
    #[default]
    Radiance,
    Importance,
}

/// What a BSDF evaluation needs to know about the surface point and the path.
#[derive(Clone, Copy, Debug)]
pub struct BsdfContext<'a, const N: usize> {
    /// Surface texture coordinates (for textured parameters).
    pub uv: Vec2,
    pub wl: &'a SampledWavelengths<N>,
    /// Radiance (camera paths) or importance (light paths): decides the η² factor on refraction.
    pub mode: TransportMode,
    /// ∂p/∂u and ∂p/∂v in the local shading frame (not normalised): the frame that `bumpmap`
    /// perturbs and that anisotropic roughness follows (`+x` is along ∂p/∂u by construction).
    pub dpdu: Vec3,
    pub dpdv: Vec3,
}

impl<'a, const N: usize> BsdfContext<'a, N> {
    /// A radiance query at `uv` with unit tangents along the local `x` and `y` axes.
    pub fn new(uv: Vec2, wl: &'a SampledWavelengths<N>) -> Self {
        BsdfContext {
            uv,
            wl,
            mode: TransportMode::Radiance,
            dpdu: Vec3::X,
            dpdv: Vec3::Y,
        }
    }

    /// The same query for the given transport mode.
    pub fn with_mode(mut self, mode: TransportMode) -> Self {
        self.mode = mode;
        self
    }

    /// The same query with the surface's tangents (local shading frame).
    pub fn with_tangents(mut self, dpdu: Vec3, dpdv: Vec3) -> Self {
        self.dpdu = dpdu;
        self.dpdv = dpdv;
        self
    }
}

/// Lobe classification (a bit set).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct BsdfFlags(pub u8);

impl BsdfFlags {
    pub const NONE: BsdfFlags = BsdfFlags(0);
    pub const REFLECTION: BsdfFlags = BsdfFlags(1);
    pub const TRANSMISSION: BsdfFlags = BsdfFlags(2);
    pub const DIFFUSE: BsdfFlags = BsdfFlags(4);
    pub const GLOSSY: BsdfFlags = BsdfFlags(8);
    pub const DELTA: BsdfFlags = BsdfFlags(16);

    #[inline]
    pub fn contains(self, other: BsdfFlags) -> bool {
        self.0 & other.0 == other.0
    }
    #[inline]
    pub fn intersects(self, other: BsdfFlags) -> bool {
        self.0 & other.0 != 0
    }
}

impl std::ops::BitOr for BsdfFlags {
    type Output = BsdfFlags;
    fn bitor(self, rhs: BsdfFlags) -> BsdfFlags {
        BsdfFlags(self.0 | rhs.0)
    }
}

/// The result of [`Bsdf::sample`].
#[derive(Clone, Copy, Debug)]
pub struct BsdfSample<const N: usize> {
    /// Sampled direction, local frame.
    pub wo: Vec3,
    /// `f(wi, wo)` without the cosine.
    pub f: SampledSpectrum<N>,
    /// Solid-angle density of `wo`.
    pub pdf: f32,
    /// The sampled lobe is a Dirac delta (no NEE, no MIS against it).
    pub delta: bool,
    /// The sampled lobe's classification.
    pub flags: BsdfFlags,
    /// Relative index of refraction along `wo` (1 for reflection).
    pub eta: f32,
}

/// A render-time BSDF. Cheap to clone (textures share their data).
#[derive(Clone, Debug)]
pub enum Bsdf {
    Diffuse(Diffuse),
    TwoSided(TwoSided),
}

impl Bsdf {
    /// `f(wi, wo)` (no cosine), local frame.
    #[inline]
    pub fn eval<const N: usize>(
        &self,
        wi: Vec3,
        wo: Vec3,
        ctx: &BsdfContext<N>,
    ) -> SampledSpectrum<N> {
        match self {
            Bsdf::Diffuse(b) => b.eval(wi, wo, ctx),
            Bsdf::TwoSided(b) => b.eval(wi, wo, ctx),
        }
    }

    /// Samples `wo` given `wi`: `u` picks a lobe, `u2` the direction within it. `None` when
    /// nothing is scattered (e.g. `wi` below a one-sided surface).
    #[inline]
    pub fn sample<const N: usize>(
        &self,
        wi: Vec3,
        u: f32,
        u2: Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        match self {
            Bsdf::Diffuse(b) => b.sample(wi, u, u2, ctx),
            Bsdf::TwoSided(b) => b.sample(wi, u, u2, ctx),
        }
    }

    /// Solid-angle density with which [`Bsdf::sample`] returns `wo`.
    #[inline]
    pub fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
        match self {
            Bsdf::Diffuse(b) => b.pdf(wi, wo, ctx),
            Bsdf::TwoSided(b) => b.pdf(wi, wo, ctx),
        }
    }

    /// The union of the lobes' flags.
    pub fn flags(&self) -> BsdfFlags {
        match self {
            Bsdf::Diffuse(_) => BsdfFlags::DIFFUSE | BsdfFlags::REFLECTION,
            Bsdf::TwoSided(b) => b.front.flags() | b.back.flags(),
        }
    }

    /// True when the BSDF scatters all incident energy at every angle (albedo exactly 1): the
    /// smooth `dielectric` and `thindielectric` with unit `specularReflectance` and
    /// `specularTransmittance`, `null`, and wrappers of lossless BSDFs only. `plt chi2` checks that
    /// these have albedo 1 and all others albedo ≤ 1.
    pub fn is_lossless(&self) -> bool {
        match self {
            Bsdf::Diffuse(_) => false,
            Bsdf::TwoSided(b) => b.front.is_lossless() && b.back.is_lossless(),
        }
    }

    /// True when every lobe is a delta (next-event estimation is useless).
    pub fn is_delta(&self) -> bool {
        let f = self.flags();
        f.contains(BsdfFlags::DELTA) && !f.intersects(BsdfFlags::DIFFUSE | BsdfFlags::GLOSSY)
    }
}

/// A BSDF plugin constructor.
pub type BsdfConstructor = fn(&Object, &mut BuildCache) -> Result<Bsdf>;

/// XML `type` → constructor, one entry per file in this module.
pub const BSDF_PLUGINS: &[(&str, BsdfConstructor)] =
    &[("diffuse", diffuse::build), ("twosided", twosided::build)];

/// True when plt implements `<bsdf type="...">`.
pub fn is_known_bsdf(plugin_type: &str) -> bool {
    plt_xml::plugins::is_registered(BSDF_PLUGINS, plugin_type)
}

/// Builds a `<bsdf>` (shared: an object referenced several times is built once). An
/// unimplemented type is an error naming it and its location.
pub fn build_bsdf(obj: &Object, cache: &mut BuildCache) -> Result<Bsdf> {
    if obj.kind != ObjectKind::Bsdf {
        return Err(Error::at(
            &obj.location,
            format!("expected a bsdf, found a <{}>", obj.kind.tag()),
        ));
    }
    let key = obj as *const Object as usize;
    if let Some(b) = cache.bsdfs.get(&key) {
        return Ok(b.clone());
    }
    let ctor = plt_xml::plugins::constructor(BSDF_PLUGINS, obj)?;
    let b = ctor(obj, cache)?;
    cache.bsdfs.insert(key, b.clone());
    Ok(b)
}

#[cfg(test)]
pub(crate) mod test_util;

//! BSDFs in the local shading frame (`+z` = shading normal), pbrt's conventions:
//!
//! * `wi` is the direction towards the viewer / the previous path vertex, `wo` the scattered
//!   direction; both point away from the surface and are unit vectors.
//! * [`Bsdf::eval`] returns `f(wi, wo)` **without** the cosine factor (Mitsuba's `eval`
//!   includes it; plt does not). It is 0 for delta lobes.
//! * [`Bsdf::sample`] returns `wo`, `f`, and the solid-angle `pdf`. For a non-delta sample `f`
//!   and `pdf` are exactly what `eval` and `pdf` give for that `wo` (all lobes summed, as MIS
//!   needs); for a delta lobe `f` and `pdf` carry the same delta, so the sample weight is
//!   `f·|cos θo| / pdf` and `pdf` is only a MIS number (the lobe's selection probability).
//! * [`Bsdf::pdf`] is the density of the non-delta part of [`Bsdf::sample`]; with delta lobes
//!   present it integrates to 1 − P(delta).
//! * `u` chooses a lobe (reused, remapped to [0, 1), by wrappers), `u2` the direction within it.
//! * [`TransportMode`]: refraction scales radiance by 1/η² (η = the index ratio across the
//!   interface along `wo`), importance not (Veach 1997, §5.2; Mitsuba 0.6's `ERadiance`). The
//!   shading-normal correction of light paths belongs to the integrator (as in Mitsuba 0.6).
//!
//! Semantics, parameter names and defaults are Mitsuba 0.6's (the documentation block of each
//! `src/bsdfs/*.cpp`); each plugin's file documents them with an XML example, and notes where plt
//! deliberately differs. One file per plugin, named by its XML `type`; the list in
//! [`bsdf_plugins!`] generates the closed enum [`Bsdf`], its `match` dispatch and the plugin table
//! [`BSDF_PLUGINS`], so a plugin touches its own file and one line here.
//!
//! | type | file | model |
//! |---|---|---|
//! | `diffuse` | [`diffuse`] | Lambertian |
//! | `roughdiffuse` | [`roughdiffuse`] | Oren–Nayar |
//! | `difftrans` | [`difftrans`] | Lambertian transmission |
//! | `null` | [`null`] | invisible (pass-through) |
//! | `conductor`, `roughconductor` | [`conductor`], [`roughconductor`] | measured metals, smooth / microfacet |
//! | `dielectric`, `roughdielectric`, `thindielectric` | [`dielectric`], [`roughdielectric`], [`thindielectric`] | glass |
//! | `plastic`, `roughplastic` | [`plastic`], [`roughplastic`] | dielectric coat over diffuse |
//! | `coating`, `roughcoating` | [`coating`], [`roughcoating`] | dielectric coat over any BSDF |
//! | `phong`, `ward` | [`phong`], [`ward`] | empirical glossy + diffuse |
//! | `twosided`, `mixturebsdf`, `blendbsdf`, `mask` | [`twosided`], [`mixturebsdf`], [`blendbsdf`], [`mask`] | wrappers |
//! | `bumpmap`, `normalmap` | [`bumpmap`], [`normalmap`] | perturbed shading frames |
//! | `polarizer`, `retarder` | [`sheet`] | ideal thin sheets (plt's; polarising under `bdpt_plt`) |
//! | `thinfilm` | [`thinfilm`] | a thin film on a conductor (Airy; coherence-aware under `bdpt_plt`) |
//! | `grating` | [`grating`] | its base surface (diffraction orders under `bdpt_plt`) |

pub mod blendbsdf;
pub mod bumpmap;
pub mod coating;
pub mod conductor;
pub mod dielectric;
pub mod difftrans;
pub mod diffuse;
pub mod film_coat;
pub mod grating;
pub mod mask;
mod mix;
pub mod mixturebsdf;
pub mod normalmap;
pub mod null;
pub mod params;
pub(crate) mod perturbed;
pub mod phong;
pub mod plastic;
pub mod plastic_film;
pub mod rough_transmittance;
pub mod roughcoating;
pub mod roughconductor;
pub mod roughdielectric;
pub mod roughdiffuse;
pub mod roughplastic;
pub mod sheet;
pub mod thindielectric;
pub mod thindielectric_rough;
pub mod thinfilm;
pub mod twosided;
pub mod ward;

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
    /// The uv footprint of one pixel, `∂uv/∂x` and `∂uv/∂y` (zero: none; textures read their
    /// full resolution).
    pub duv_dx: Vec2,
    pub duv_dy: Vec2,
    /// The footprint is that of a ray scattered by a diffuse or glossy lobe, not of a pixel.
    pub footprint_scattered: bool,
    /// The interpolated vertex colour (linear RGB), for `vertexcolors`.
    pub color: [f32; 3],
    /// The reflectance a `diffuse` reads here, when the caller has already looked it up (see
    /// [`Bsdf::diffuse_reflectance`]): bdpt queries one vertex from one side for every
    /// connection through it, and the texture (an RGB upsampling at least) is most of a diffuse
    /// evaluation.
    pub reflectance: Option<SampledSpectrum<N>>,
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
            duv_dx: Vec2::ZERO,
            duv_dy: Vec2::ZERO,
            footprint_scattered: false,
            color: [0.0; 3],
            reflectance: None,
        }
    }

    /// The same query with the pixel's uv footprint (from ray differentials); `scattered`: that of
    /// a ray that left a diffuse or glossy lobe (textures may filter it more cheaply).
    #[inline]
    pub fn with_footprint(mut self, duv_dx: Vec2, duv_dy: Vec2, scattered: bool) -> Self {
        self.duv_dx = duv_dx;
        self.duv_dy = duv_dy;
        self.footprint_scattered = scattered;
        self
    }

    /// The same query with the diffuse reflectance already looked up: `rho` must be what
    /// [`Bsdf::diffuse_reflectance`]`(wi)` gives at this query, and the context used only with
    /// that BSDF and incident directions on the side of `wi`.
    #[inline]
    pub fn with_reflectance(mut self, rho: SampledSpectrum<N>) -> Self {
        self.reflectance = Some(rho);
        self
    }

    /// The same query with the surface's vertex colour.
    #[inline]
    pub fn with_color(mut self, color: [f32; 3]) -> Self {
        self.color = color;
        self
    }

    /// Where textures are looked up.
    #[inline]
    pub fn tex_coord(&self) -> crate::texture::TexCoord {
        crate::texture::TexCoord {
            uv: self.uv,
            duv_dx: self.duv_dx,
            duv_dy: self.duv_dy,
            scattered: self.footprint_scattered,
            color: self.color,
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
    /// A pass-through lobe (`wo = −wi`, weight ≤ 1): `null` and the transparent part of `mask`.
    /// Mitsuba 0.6's `ENull`: the path continues as if the surface were not there.
    pub const NULL: BsdfFlags = BsdfFlags(32);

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

impl<const N: usize> BsdfSample<N> {
    /// A non-delta sample: `f` and `pdf` as `eval` and `pdf` give them.
    #[inline]
    pub fn smooth(wo: Vec3, f: SampledSpectrum<N>, pdf: f32, flags: BsdfFlags, eta: f32) -> Self {
        BsdfSample {
            wo,
            f,
            pdf,
            delta: false,
            flags,
            eta,
        }
    }

    /// A delta-lobe sample with sample weight `weight` (= f·|cos θo|/pdf) chosen with
    /// probability `pdf`; `None` when `wo` is tangent (the delta's f would be infinite).
    #[inline]
    pub fn delta(
        wo: Vec3,
        weight: SampledSpectrum<N>,
        pdf: f32,
        flags: BsdfFlags,
        eta: f32,
    ) -> Option<Self> {
        let c = wo.z.abs();
        if !(c > 0.0 && pdf > 0.0) {
            return None;
        }
        Some(BsdfSample {
            wo,
            f: weight * (pdf / c),
            pdf,
            delta: true,
            flags: flags | BsdfFlags::DELTA,
            eta,
        })
    }

    /// The sample weight `f·|cos θo| / pdf`.
    #[inline]
    pub fn weight(&self) -> SampledSpectrum<N> {
        if self.pdf > 0.0 {
            self.f * (self.wo.z.abs() / self.pdf)
        } else {
            SampledSpectrum::zero()
        }
    }
}

/// What every BSDF plugin implements; [`Bsdf`] forwards to it by `match`.
pub trait BsdfModel {
    /// `f(wi, wo)` without the cosine (0 for delta lobes).
    fn eval<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> SampledSpectrum<N>;
    /// Samples `wo`; `None` when nothing is scattered.
    fn sample<const N: usize>(
        &self,
        wi: Vec3,
        u: f32,
        u2: Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>>;
    /// Density of the non-delta part of [`BsdfModel::sample`].
    fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32;
    /// The union of the lobes' flags.
    fn flags(&self) -> BsdfFlags;
    /// Albedo exactly 1 at every angle (see [`Bsdf::is_lossless`]).
    fn is_lossless(&self) -> bool {
        false
    }
}

/// Generates [`Bsdf`] (one variant per plugin), its forwarding methods and [`BSDF_PLUGINS`].
macro_rules! bsdf_plugins {
    (plugins { $($variant:ident($ty:ty) = $($name:literal)|+ => $build:path;)* }
     internal { $($ivariant:ident($ity:ty) = $iname:literal;)* }) => {
        /// A render-time BSDF, one variant per plugin (and the internal ones no XML names).
        /// Cheap to clone (textures share data).
        #[derive(Clone, Debug)]
        pub enum Bsdf {
            $($variant($ty),)*
            $($ivariant($ity),)*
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
                match self { $(Bsdf::$variant(b) => b.eval(wi, wo, ctx),)* $(Bsdf::$ivariant(b) => b.eval(wi, wo, ctx),)* }
            }

            /// Samples `wo` given `wi`: `u` picks a lobe, `u2` the direction within it. `None`
            /// when nothing is scattered (e.g. `wi` below a one-sided surface).
            #[inline]
            pub fn sample<const N: usize>(
                &self,
                wi: Vec3,
                u: f32,
                u2: Vec2,
                ctx: &BsdfContext<N>,
            ) -> Option<BsdfSample<N>> {
                match self { $(Bsdf::$variant(b) => b.sample(wi, u, u2, ctx),)* $(Bsdf::$ivariant(b) => b.sample(wi, u, u2, ctx),)* }
            }

            /// Solid-angle density with which [`Bsdf::sample`] returns `wo` (non-delta part).
            #[inline]
            pub fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
                match self { $(Bsdf::$variant(b) => b.pdf(wi, wo, ctx),)* $(Bsdf::$ivariant(b) => b.pdf(wi, wo, ctx),)* }
            }

            /// The union of the lobes' flags.
            #[inline]
            pub fn flags(&self) -> BsdfFlags {
                match self { $(Bsdf::$variant(b) => b.flags(),)* $(Bsdf::$ivariant(b) => b.flags(),)* }
            }

            /// True when the BSDF scatters all incident energy at every angle (albedo exactly
            /// 1): the smooth `dielectric` and `thindielectric` with unit `specularReflectance`
            /// and `specularTransmittance`, `null`, and wrappers of lossless BSDFs only. `plt
            /// chi2` checks that these have albedo 1 and all others albedo ≤ 1.
            pub fn is_lossless(&self) -> bool {
                match self { $(Bsdf::$variant(b) => b.is_lossless(),)* $(Bsdf::$ivariant(b) => b.is_lossless(),)* }
            }

            /// The XML `type` of this BSDF (its first name in the plugin table).
            pub fn type_name(&self) -> &'static str {
                match self { $(Bsdf::$variant(_) => [$($name),+][0],)* $(Bsdf::$ivariant(_) => $iname,)* }
            }
        }

        /// XML `type` → constructor, one entry per file in this module.
        pub const BSDF_PLUGINS: &[(&str, BsdfConstructor)] = &[
            $($(($name, $build),)+)*
        ];
    };
}

bsdf_plugins! {
    plugins {
    Diffuse(diffuse::Diffuse) = "diffuse" => diffuse::build;
    RoughDiffuse(roughdiffuse::RoughDiffuse) = "roughdiffuse" => roughdiffuse::build;
    DiffTrans(difftrans::DiffTrans) = "difftrans" => difftrans::build;
    Null(null::Null) = "null" => null::build;
    Conductor(conductor::Conductor) = "conductor" => conductor::build;
    RoughConductor(roughconductor::RoughConductor) = "roughconductor" => roughconductor::build;
    Dielectric(dielectric::Dielectric) = "dielectric" => dielectric::build;
    RoughDielectric(roughdielectric::RoughDielectric) = "roughdielectric" => roughdielectric::build;
    ThinDielectric(thindielectric::ThinDielectric) = "thindielectric" => thindielectric::build;
    Plastic(plastic::Plastic) = "plastic" => plastic::build;
    RoughPlastic(roughplastic::RoughPlastic) = "roughplastic" => roughplastic::build;
    Coating(coating::Coating) = "coating" => coating::build;
    RoughCoating(roughcoating::RoughCoating) = "roughcoating" => roughcoating::build;
    Phong(phong::Phong) = "phong" => phong::build;
    Ward(ward::Ward) = "ward" => ward::build;
    TwoSided(twosided::TwoSided) = "twosided" => twosided::build;
    Mixture(mixturebsdf::Mixture) = "mixturebsdf" => mixturebsdf::build;
    Blend(blendbsdf::Blend) = "blendbsdf" => blendbsdf::build;
    Mask(mask::Mask) = "mask" => mask::build;
    BumpMap(bumpmap::BumpMap) = "bumpmap" => bumpmap::build;
    NormalMap(normalmap::NormalMap) = "normalmap" => normalmap::build;
    Sheet(sheet::Sheet) = "polarizer" | "retarder" => sheet::build;
    ThinFilm(thinfilm::ThinFilm) = "thinfilm" | "steinberg2021coating" => thinfilm::build;
    Grating(grating::Grating) = "grating" => grating::build;
    }
    internal {
        // `bdpt_plt`'s scene materials: a wave BSDF, sampled and evaluated through its envelope.
        Wave(Box<crate::wave::WaveBsdf>) = "wave envelope";
    }
}

impl Bsdf {
    /// True when the BSDF reads [`BsdfContext::dpdu`]/[`BsdfContext::dpdv`] (bump and normal
    /// maps, also inside wrappers): integrators may skip computing the local tangents otherwise.
    pub fn uses_tangents(&self) -> bool {
        match self {
            Bsdf::BumpMap(_) | Bsdf::NormalMap(_) => true,
            Bsdf::TwoSided(b) => b.front.uses_tangents() || b.back.uses_tangents(),
            Bsdf::Mixture(b) => b.parts.iter().any(Bsdf::uses_tangents),
            Bsdf::Blend(b) => b.parts.iter().any(Bsdf::uses_tangents),
            Bsdf::Mask(b) => b.nested.uses_tangents(),
            Bsdf::Grating(b) => b.base.uses_tangents(),
            Bsdf::Coating(b) => b.nested.uses_tangents(),
            Bsdf::RoughCoating(b) => b.nested.uses_tangents(),
            Bsdf::Diffuse(_)
            | Bsdf::RoughDiffuse(_)
            | Bsdf::DiffTrans(_)
            | Bsdf::Null(_)
            | Bsdf::Conductor(_)
            | Bsdf::RoughConductor(_)
            | Bsdf::Dielectric(_)
            | Bsdf::RoughDielectric(_)
            | Bsdf::ThinDielectric(_)
            | Bsdf::Plastic(_)
            | Bsdf::RoughPlastic(_)
            | Bsdf::Phong(_)
            | Bsdf::Ward(_)
            | Bsdf::Sheet(_)
            | Bsdf::ThinFilm(_) => false,
            // A wave BSDF's bump/normal-map wrappers read them.
            Bsdf::Wave(_) => true,
        }
    }

    /// The reflectance texture that [`Bsdf::eval`] and [`Bsdf::sample`] read for incident
    /// direction `wi` when the BSDF, seen from `wi`'s side, is one `diffuse` (itself, or a side
    /// of a `twosided`); `None` for every other BSDF. A caller that queries one point from one
    /// side many times looks the texture up once ([`crate::texture::Texture::lookup`]) and passes
    /// the value in [`BsdfContext::with_reflectance`]: the same value, so the same results.
    #[inline]
    pub fn diffuse_reflectance(&self, wi: Vec3) -> Option<&crate::texture::Texture> {
        match self {
            Bsdf::Diffuse(d) => Some(&d.reflectance),
            Bsdf::TwoSided(t) => {
                let (side, wi) = t.side(wi);
                side.diffuse_reflectance(wi)
            }
            _ => None,
        }
    }

    /// True when every lobe is a delta (next-event estimation is useless).
    #[inline]
    pub fn is_delta(&self) -> bool {
        let f = self.flags();
        f.contains(BsdfFlags::DELTA) && !f.intersects(BsdfFlags::DIFFUSE | BsdfFlags::GLOSSY)
    }
}

/// A scalar BSDF as integrators and tests see it: the classical [`Bsdf`] and the envelope of a
/// [`crate::wave::WaveBsdf`] (what `bdpt_plt` samples subpaths with) both are one.
pub trait ScalarBsdf: Sync {
    fn eval<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> SampledSpectrum<N>;
    fn sample<const N: usize>(
        &self,
        wi: Vec3,
        u: f32,
        u2: Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>>;
    fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32;
    fn flags(&self) -> BsdfFlags;
    /// Albedo exactly 1 at every angle.
    fn is_lossless(&self) -> bool;
}

impl ScalarBsdf for Bsdf {
    #[inline]
    fn eval<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> SampledSpectrum<N> {
        Bsdf::eval(self, wi, wo, ctx)
    }
    #[inline]
    fn sample<const N: usize>(
        &self,
        wi: Vec3,
        u: f32,
        u2: Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        Bsdf::sample(self, wi, u, u2, ctx)
    }
    #[inline]
    fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
        Bsdf::pdf(self, wi, wo, ctx)
    }
    fn flags(&self) -> BsdfFlags {
        Bsdf::flags(self)
    }
    fn is_lossless(&self) -> bool {
        Bsdf::is_lossless(self)
    }
}

/// A BSDF plugin constructor.
pub type BsdfConstructor = fn(&Object, &mut BuildCache) -> Result<Bsdf>;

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
pub(crate) mod test_extra;
#[cfg(test)]
pub(crate) mod test_util;

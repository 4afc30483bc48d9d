//! Textures: spectra that vary over a surface's `(u, v)` coordinates.
//!
//! [`Texture`] is a closed enum evaluated with `match`; the plugins live in one file each:
//! [`bitmap`] (`<texture type="bitmap">`) and [`checkerboard`]. A BSDF parameter that is a plain
//! spectrum becomes [`Texture::Constant`] (see [`texture_param`]).
//!
//! Both 2-D textures share Mitsuba 0.6's `Texture2D` coordinate mapping: the lookup happens at
//! `(u·uscale + uoffset, v·vscale + voffset)` (`uvscale` sets both scales).

pub mod bitmap;
pub mod checkerboard;
pub mod gridtexture;
pub mod mipmap;
mod resample;
pub mod rgb;
pub mod scale;
pub mod spectral_image;
pub mod vertexcolors;

pub use bitmap::{Bitmap, FilterType, Texel, WrapMode};
pub use checkerboard::Checkerboard;
pub use gridtexture::GridTexture;
pub use mipmap::MipMap;
pub use rgb::{
    build_rgb_texture, float_texture_param, float_texture_param_opt, FloatTexture, RgbTexture,
};
pub use spectral_image::SpectralImage;

use crate::{try_spectrum_from_value, BuildCache};
use glam::Vec2;
use plt_spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};
use plt_xml::{Error, Object, ObjectKind, Properties, Result};
use std::sync::Arc;

/// A render-time texture. Cheap to clone (image data is shared).
#[derive(Clone, Debug)]
pub enum Texture {
    /// The same spectrum everywhere.
    Constant(Spectrum),
    /// An image (`bitmap`).
    Bitmap(Arc<Bitmap>),
    /// Mitsuba 0.6's two-colour `checkerboard`.
    Checkerboard(Arc<Checkerboard>),
    /// Mitsuba 0.6's `gridtexture`.
    Grid(Arc<GridTexture>),
    /// A texture times a constant (what the BSDFs' energy-conservation rule and `scale` build).
    Scaled(Arc<(Texture, f32)>),
    /// A texture times a spectrum (`scale` with a spectral factor).
    SpectralScale(Arc<(Texture, Spectrum)>),
    /// The mesh's interpolated vertex colours (`vertexcolors`).
    VertexColors,
}

impl Texture {
    /// The texture's spectrum at surface coordinates `uv`, at the sampled wavelengths, without
    /// a footprint (Mitsuba's unfiltered `eval`).
    #[inline]
    pub fn eval<const N: usize>(&self, uv: Vec2, wl: &SampledWavelengths<N>) -> SampledSpectrum<N> {
        // A constant value (the usual specular factors, 1) without the calls: the same splat.
        if let Texture::Constant(Spectrum::Constant(v)) = self {
            return SampledSpectrum::splat(*v);
        }
        self.eval_at(&TexCoord::point(uv), wl)
    }

    /// The texture seen by a BSDF query: at its uv, filtered over its footprint.
    #[inline]
    pub fn lookup<const N: usize>(&self, ctx: &crate::BsdfContext<N>) -> SampledSpectrum<N> {
        match self {
            Texture::Constant(s) => s.sample(ctx.wl),
            _ => self.eval_at(&ctx.tex_coord(), ctx.wl),
        }
    }

    /// The texture at `tc` (filtered over its footprint where the plugin filters).
    #[inline]
    pub fn eval_at<const N: usize>(
        &self,
        tc: &TexCoord,
        wl: &SampledWavelengths<N>,
    ) -> SampledSpectrum<N> {
        match self {
            Texture::Constant(s) => s.sample(wl),
            Texture::Bitmap(b) => b.eval_filtered(tc.uv, tc.duv_dx, tc.duv_dy, tc.scattered, wl),
            Texture::Checkerboard(c) => c.eval(tc.uv, wl),
            Texture::Grid(g) => g.eval(tc.uv, wl),
            Texture::Scaled(t) => t.0.eval_at(tc, wl) * t.1,
            Texture::SpectralScale(t) => t.0.eval_at(tc, wl) * t.1.sample(wl),
            Texture::VertexColors => Texel::from_rgb(tc.color, true).sample(wl),
        }
    }

    /// An upper bound of the texture's values (Mitsuba 0.6's `getMaximum().max()`): the largest
    /// spectral value of a constant, the largest linear RGB component of an image.
    pub fn max_value(&self) -> f32 {
        match self {
            Texture::Constant(s) => constant_max(s),
            Texture::Bitmap(b) => b.mipmap.max_rgb,
            Texture::Checkerboard(c) => constant_max(&c.color0).max(constant_max(&c.color1)),
            Texture::Grid(g) => constant_max(&g.color0).max(constant_max(&g.color1)),
            Texture::Scaled(t) => t.0.max_value() * t.1,
            Texture::SpectralScale(t) => t.0.max_value() * constant_max(&t.1),
            Texture::VertexColors => 1.0,
        }
    }

    /// The texture's mean luminance (Mitsuba's `getAverage().getLuminance()`): steers how often
    /// a BSDF samples one lobe rather than another. For a constant, the CIE Y of the spectrum
    /// (1 for the constant 1).
    pub fn mean_luminance(&self) -> f32 {
        match self {
            Texture::Constant(s) => plt_spectrum::cie::integrate_xyz(s)[1],
            Texture::Bitmap(b) => b.mipmap.mean_luminance,
            Texture::Checkerboard(c) => {
                let y = |s: &Spectrum| plt_spectrum::cie::integrate_xyz(s)[1];
                0.5 * (y(&c.color0) + y(&c.color1))
            }
            Texture::Grid(g) => {
                let y = |s: &Spectrum| plt_spectrum::cie::integrate_xyz(s)[1];
                let f = g.line_fraction();
                f * y(&g.color1) + (1.0 - f) * y(&g.color0)
            }
            Texture::Scaled(t) => t.0.mean_luminance() * t.1,
            Texture::SpectralScale(t) => {
                t.0.mean_luminance() * plt_spectrum::cie::integrate_xyz(&t.1)[1]
            }
            Texture::VertexColors => 0.5,
        }
    }

    /// The texture multiplied by `k` (Mitsuba's `scale` texture), e.g. to restore energy
    /// conservation.
    pub fn scaled(&self, k: f32) -> Texture {
        match self {
            Texture::Constant(s) => Texture::Constant(s.scaled(k)),
            other => Texture::Scaled(Arc::new((other.clone(), k))),
        }
    }

    /// True for [`Texture::Constant`].
    pub fn is_constant(&self) -> bool {
        matches!(self, Texture::Constant(_))
    }
}

/// The largest value of a spectrum as its scene value: for an RGB colour the largest linear
/// component (what Mitsuba's `getMaximum` sees — the upsampled spectrum of a saturated colour
/// peaks above its RGB components), otherwise the largest spectral value.
fn constant_max(s: &Spectrum) -> f32 {
    match s {
        Spectrum::Rgb { .. } => plt_spectrum::cie::reflectance_to_linear_srgb(s)
            .into_iter()
            .fold(0.0, f32::max),
        _ => s.max_value(),
    }
}

/// Where a texture is looked up: surface uv, its footprint of one pixel (`∂uv/∂x`, `∂uv/∂y`
/// from ray differentials; zero = no footprint; `scattered`: the footprint of a ray that left a
/// diffuse or glossy lobe, see `plt_geometry::differential`), and the interpolated vertex colour
/// (linear RGB, for `vertexcolors`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TexCoord {
    pub uv: Vec2,
    pub duv_dx: Vec2,
    pub duv_dy: Vec2,
    pub scattered: bool,
    pub color: [f32; 3],
}

impl TexCoord {
    /// A lookup at `uv` without a footprint.
    #[inline]
    pub fn point(uv: Vec2) -> Self {
        TexCoord {
            uv,
            duv_dx: Vec2::ZERO,
            duv_dy: Vec2::ZERO,
            scattered: false,
            color: [0.0; 3],
        }
    }
}

/// `uv ↦ uv · scale + offset` (Mitsuba 0.6's `Texture2D`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UvTransform {
    pub scale: Vec2,
    pub offset: Vec2,
}

impl Default for UvTransform {
    fn default() -> Self {
        UvTransform {
            scale: Vec2::ONE,
            offset: Vec2::ZERO,
        }
    }
}

impl UvTransform {
    /// Reads `uscale`, `vscale` (default `uvscale`, default 1), `uoffset`, `voffset` (default 0)
    /// and checks `coordinates` is `uv` (the only mode Mitsuba 0.6 has).
    pub fn from_props(props: &Properties) -> Result<Self> {
        let coords = props.string("coordinates", "uv")?;
        if coords != "uv" {
            return Err(Error::at(
                &props.location,
                format!(
                    "{}: coordinates=\"{coords}\" is not supported (only \"uv\")",
                    props.plugin
                ),
            ));
        }
        let uvscale = props.float("uvscale", 1.0)?;
        Ok(UvTransform {
            scale: Vec2::new(
                props.float("uscale", uvscale)? as f32,
                props.float("vscale", uvscale)? as f32,
            ),
            offset: Vec2::new(
                props.float("uoffset", 0.0)? as f32,
                props.float("voffset", 0.0)? as f32,
            ),
        })
    }

    #[inline]
    pub fn apply(&self, uv: Vec2) -> Vec2 {
        uv * self.scale + self.offset
    }
}

/// A texture plugin constructor.
pub type TextureConstructor = fn(&Object, &mut BuildCache) -> Result<Texture>;

/// XML `type` → constructor, one entry per file in this module.
pub const TEXTURE_PLUGINS: &[(&str, TextureConstructor)] = &[
    ("bitmap", bitmap::build),
    ("checkerboard", checkerboard::build),
    ("gridtexture", gridtexture::build),
    ("scale", scale::build),
    ("vertexcolors", vertexcolors::build),
];

/// True when plt implements `<texture type="...">`.
pub fn is_known_texture(plugin_type: &str) -> bool {
    plt_xml::plugins::is_registered(TEXTURE_PLUGINS, plugin_type)
}

/// Builds a `<texture>` (shared: an object referenced twice is built once).
pub fn build_texture(obj: &Object, cache: &mut BuildCache) -> Result<Texture> {
    if obj.kind != ObjectKind::Texture {
        return Err(Error::at(
            &obj.location,
            format!("expected a texture, found a <{}>", obj.kind.tag()),
        ));
    }
    let key = obj as *const Object as usize;
    if let Some(t) = cache.textures.get(&key) {
        return Ok(t.clone());
    }
    let ctor = plt_xml::plugins::constructor(TEXTURE_PLUGINS, obj)?;
    let t = ctor(obj, cache)?;
    cache.textures.insert(key, t.clone());
    Ok(t)
}

/// A spectrum-valued parameter that may be a nested texture (`<texture name="reflectance">`,
/// `<ref name="reflectance" id=.../>`) or a spectrum (`<rgb>`, `<spectrum>`, `<float>`);
/// `None` when absent.
pub fn texture_param_opt(
    props: &Properties,
    name: &str,
    cache: &mut BuildCache,
) -> Result<Option<Texture>> {
    if let Some(obj) = props.object(name) {
        return build_texture(obj, cache).map(Some);
    }
    spectrum_param_opt(props, name).map(|s| s.map(Texture::Constant))
}

/// [`texture_param_opt`] with a constant default.
pub fn texture_param(
    props: &Properties,
    name: &str,
    default: f32,
    cache: &mut BuildCache,
) -> Result<Texture> {
    Ok(texture_param_opt(props, name, cache)?
        .unwrap_or(Texture::Constant(Spectrum::constant(default))))
}

/// A spectrum-valued parameter (no textures), converted by Mitsuba 0.6's rules
/// ([`crate::spectrum_from_value`]); an invalid `λ:v` list is an error at the property.
pub fn spectrum_param_opt(props: &Properties, name: &str) -> Result<Option<Spectrum>> {
    if let Some(obj) = props.object(name) {
        return Err(Error::at(
            &obj.location,
            format!(
                "{}: \"{name}\" must be a spectrum here, not a <{}>",
                props.plugin,
                obj.kind.tag()
            ),
        ));
    }
    let Some(v) = props.spectrum_opt(name)? else {
        return Ok(None);
    };
    try_spectrum_from_value(&v).map(Some).map_err(|e| {
        let loc = props
            .iter()
            .find(|p| p.name == name)
            .map(|p| p.location.clone())
            .unwrap_or_else(|| props.location.clone());
        Error::at(&loc, format!("{}: \"{name}\": {e}", props.plugin))
    })
}

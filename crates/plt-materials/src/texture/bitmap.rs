//! `bitmap`: an image texture (PNG, JPEG, OpenEXR), Mitsuba 0.6's `BitmapTexture`.
//!
//! The image is read with [`plt_image::read_image`] (PNG/JPEG decoded from sRGB to linear, EXR
//! as stored) into a [`MipMap`] of linear RGB, built once at load (in parallel) and shared by
//! every `bitmap` naming the same file with the same gamma, channel and wrap modes. A lookup
//! filters RGB and converts the result once to a spectrum (Jakob–Hanika sigmoid, [`Texel`]):
//! albedo upsampling when within [0, 1], unbounded otherwise — where Mitsuba 0.6 calls
//! `fromLinearRGB`.
//!
//! Texel `(x, y)` with `y = 0` the image's top row covers `u ∈ [x/w, (x+1)/w)`,
//! `v ∈ [y/h, (y+1)/h)` (Mitsuba's convention; its OBJ loader flips `v` by default to match).
//! With a footprint from ray differentials (`∂uv/∂x`, `∂uv/∂y` of one pixel, scaled by
//! `1/√spp` as Mitsuba does), `ewa` and `trilinear` filter over the MIP map exactly as Mitsuba
//! 0.6's `TMIPMap::eval`; without one (a path vertex without differentials) they read level 0
//! bilinearly, as Mitsuba's `eval(uv)`. After a diffuse or glossy bounce the footprint is the
//! lobe's cone, not a pixel's (`plt_geometry::differential`): there `ewa` filters trilinearly,
//! a wider blur at a fraction of EWA's cost, where the lobe blurs the texture anyway.
//! `bilinear` (accepted by Mitsuba, undocumented) always reads level 0; `nearest` the level-0
//! texel.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `filename` | string | required | image file, relative to the XML file that names it |
//! | `filterType` | string | `ewa` | `ewa`, `trilinear`, `bilinear`, `nearest` |
//! | `maxAnisotropy` | float | 20 | largest eccentricity of an EWA footprint (more: blurred) |
//! | `wrapMode`, `wrapModeU`, `wrapModeV` | string | `repeat` | `repeat`, `mirror`, `clamp`, `zero`/`black`, `one`/`white` |
//! | `gamma` | float | 0 (auto) | override: 1 linear, −1 sRGB, else a power law applied to the stored values |
//! | `channel` | string | all | a monochrome texture from one channel: `r`, `g`, `b`, `a` (alpha is linear) |
//! | `cache` | boolean | | accepted; results never depend on it (plt keeps MIP maps in memory) |
//! | `uscale`, `vscale`, `uvscale`, `uoffset`, `voffset` | float | 1, 1, 1, 0, 0 | see [`super::UvTransform`] |
//!
//! ```xml
//! <texture type="bitmap" name="reflectance">
//!     <string name="filename" value="textures/wood.jpg"/>
//!     <float name="uscale" value="4"/>
//! </texture>
//! ```

use super::mipmap::{Level, MipMap};
use super::{Texture, UvTransform};
use crate::BuildCache;
use glam::Vec2;
use plt_image::{linear_to_srgb, read_image, srgb_to_linear, Image};
use plt_spectrum::{rgb_upsampler, RgbSigmoid, SampledSpectrum, SampledWavelengths};
use plt_xml::{Error, Location, Object, Result};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// One texel's spectrum: `scale · sigmoid(λ)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Texel {
    pub sigmoid: RgbSigmoid,
    pub scale: f32,
}

impl Texel {
    /// The constant spectrum 0 or 1 (what the zero/one wrap modes give outside the image).
    #[inline]
    pub fn constant(v: f32) -> Texel {
        Texel {
            sigmoid: RgbSigmoid {
                c: [
                    0.0,
                    0.0,
                    if v > 0.0 {
                        f32::INFINITY
                    } else {
                        f32::NEG_INFINITY
                    },
                ],
            },
            scale: v,
        }
    }

    /// Upsamples linear RGB: albedo when `albedo` and every component is in [0, 1], else
    /// unbounded (negative and NaN components become 0).
    #[inline]
    pub fn from_rgb(rgb: [f32; 3], albedo: bool) -> Texel {
        let up = rgb_upsampler();
        if albedo && rgb.iter().all(|&c| (0.0..=1.0).contains(&c)) {
            Texel {
                sigmoid: up.albedo(rgb),
                scale: 1.0,
            }
        } else {
            let (sigmoid, scale) = up.unbounded(rgb);
            Texel { sigmoid, scale }
        }
    }

    #[inline]
    pub fn eval(&self, lambda_nm: f32) -> f32 {
        if self.scale == 0.0 {
            return 0.0;
        }
        self.scale * self.sigmoid.eval(lambda_nm)
    }

    #[inline]
    pub fn sample<const N: usize>(&self, wl: &SampledWavelengths<N>) -> SampledSpectrum<N> {
        let mut s = SampledSpectrum::zero();
        if self.scale != 0.0 {
            for i in 0..N {
                s[i] = self.scale * self.sigmoid.eval(wl.lambda(i));
            }
        }
        s
    }
}

/// Behaviour of lookups outside `[0, 1]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum WrapMode {
    Repeat,
    Mirror,
    Clamp,
    Zero,
    One,
}

impl WrapMode {
    pub fn parse(s: &str) -> Option<WrapMode> {
        Some(match s {
            "repeat" => WrapMode::Repeat,
            "mirror" => WrapMode::Mirror,
            "clamp" => WrapMode::Clamp,
            "zero" | "black" => WrapMode::Zero,
            "one" | "white" => WrapMode::One,
            _ => return None,
        })
    }

    /// Maps an integer texel coordinate into `[0, n)`, or `Err(value)` (0 or 1) for zero/one.
    #[inline]
    pub fn wrap(self, x: i64, n: usize) -> std::result::Result<usize, f32> {
        let n = n as i64;
        // Every mode keeps a coordinate inside the image (the common case: no division).
        if (0..n).contains(&x) {
            return Ok(x as usize);
        }
        match self {
            WrapMode::Repeat => Ok(x.rem_euclid(n) as usize),
            WrapMode::Clamp => Ok(x.clamp(0, n - 1) as usize),
            WrapMode::Mirror => {
                let m = x.rem_euclid(2 * n);
                Ok(if m >= n { 2 * n - m - 1 } else { m } as usize)
            }
            WrapMode::Zero => Err(0.0),
            WrapMode::One => Err(1.0),
        }
    }
}

/// Texture filtering (`filterType`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FilterType {
    Nearest,
    Bilinear,
    Trilinear,
    Ewa,
}

impl FilterType {
    /// True when lookups read levels above 0 (the pyramid must be built).
    pub fn uses_pyramid(self) -> bool {
        matches!(self, FilterType::Trilinear | FilterType::Ewa)
    }
}

/// A `bitmap` texture.
#[derive(Clone, Debug)]
pub struct Bitmap {
    pub mipmap: Arc<MipMap>,
    pub uv: UvTransform,
    pub filter: FilterType,
    pub max_anisotropy: f32,
}

impl Bitmap {
    /// The linear RGB at `uv` without a footprint (Mitsuba's `eval(uv)`).
    #[inline]
    pub fn rgb(&self, uv: Vec2) -> [f32; 3] {
        let uv = self.uv.apply(uv);
        match self.filter {
            FilterType::Nearest => self.mipmap.eval_box(0, uv),
            _ => self.mipmap.eval_bilinear(0, uv),
        }
    }

    /// The linear RGB at `uv` filtered over the footprint `∂uv/∂x`, `∂uv/∂y` (surface uv; the
    /// texture's scale applies to them as in Mitsuba's `Texture2D::eval`).
    #[inline]
    pub fn rgb_filtered(&self, uv: Vec2, duv_dx: Vec2, duv_dy: Vec2, scattered: bool) -> [f32; 3] {
        let p = self.uv.apply(uv);
        let (d0, d1) = (duv_dx * self.uv.scale, duv_dy * self.uv.scale);
        match self.filter {
            FilterType::Nearest => self.mipmap.eval_box(0, p),
            FilterType::Bilinear => self.mipmap.eval_bilinear(0, p),
            FilterType::Ewa if !scattered => {
                self.mipmap
                    .eval_filtered(p, d0, d1, true, self.max_anisotropy)
            }
            // A scattered ray's footprint is a blur radius, not a pixel: trilinear, not EWA's
            // cost (tens of texels on an eccentric ellipse) for a lookup the lobe blurs anyway.
            FilterType::Trilinear | FilterType::Ewa => {
                self.mipmap.eval_filtered(p, d0, d1, false, 1.0)
            }
        }
    }

    #[inline]
    pub fn eval<const N: usize>(&self, uv: Vec2, wl: &SampledWavelengths<N>) -> SampledSpectrum<N> {
        Texel::from_rgb(self.rgb(uv), true).sample(wl)
    }

    #[inline]
    pub fn eval_filtered<const N: usize>(
        &self,
        uv: Vec2,
        duv_dx: Vec2,
        duv_dy: Vec2,
        scattered: bool,
        wl: &SampledWavelengths<N>,
    ) -> SampledSpectrum<N> {
        if duv_dx == Vec2::ZERO && duv_dy == Vec2::ZERO {
            return self.eval(uv, wl);
        }
        Texel::from_rgb(self.rgb_filtered(uv, duv_dx, duv_dy, scattered), true).sample(wl)
    }
}

/// The path named by a string property, relative to the directory of the XML file the
/// property was written in; with that property's location.
pub fn resolve_filename(obj: &Object, name: &str) -> Result<(PathBuf, Location)> {
    let props = &obj.props;
    let p = props.get(name).ok_or_else(|| {
        Error::at(
            &obj.location,
            format!("{} requires the string property \"{name}\"", props.plugin),
        )
    })?;
    let loc = p.location.clone();
    let s = props.string_required(name)?;
    let path = Path::new(&s);
    let full = if path.is_absolute() {
        path.to_path_buf()
    } else {
        loc.file.parent().unwrap_or(Path::new(".")).join(path)
    };
    Ok((full, loc))
}

/// Reads an image as linear RGB(A), applying Mitsuba 0.6's `gamma` override: 0 keeps
/// [`read_image`]'s decoding (sRGB for PNG/JPEG, linear for EXR); otherwise the stored values
/// (re-encoded to sRGB for PNG/JPEG) are decoded with sRGB (`gamma = -1`) or `v^gamma`.
pub fn load_image_linear(path: &Path, gamma: f32, loc: &Location) -> Result<Image> {
    let mut img = read_image(path)
        .map_err(|e| Error::at(loc, format!("cannot read image {}: {e:#}", path.display())))?;
    let is_exr = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("exr"));
    apply_gamma(&mut img, gamma, is_exr);
    Ok(img)
}

/// Mitsuba 0.6's `gamma` override on an image read as linear: the stored values (re-encoded to
/// sRGB unless `stored_linear`, an EXR's) decoded with sRGB (`gamma = -1`) or `v^gamma`; 0 keeps it.
pub fn apply_gamma(img: &mut Image, gamma: f32, stored_linear: bool) {
    if gamma != 0.0 {
        let is_exr = stored_linear;
        let c = img.channels;
        for (i, v) in img.data.iter_mut().enumerate() {
            if c == 4 && i % 4 == 3 {
                continue; // alpha stays linear
            }
            let stored = if is_exr { *v } else { linear_to_srgb(*v) };
            *v = if gamma == -1.0 {
                srgb_to_linear(stored)
            } else {
                stored.max(0.0).powf(gamma)
            };
        }
    }
}

/// What a `bitmap` element says besides its pixels: the file, and how it is looked up.
#[derive(Clone, Debug)]
pub struct BitmapSettings {
    pub path: PathBuf,
    /// Location of the `filename` property (for read errors).
    pub location: Location,
    /// Mitsuba 0.6's `gamma` override (0 = automatic).
    pub gamma: f32,
    pub uv: UvTransform,
    pub filter: FilterType,
    pub max_anisotropy: f32,
    pub wrap_u: WrapMode,
    pub wrap_v: WrapMode,
    /// `channel`: the index of the one channel to read (a monochrome texture), if any.
    pub channel: Option<usize>,
    /// The object's location (for errors found once the image is read).
    pub object_location: Location,
}

/// The channel names of `channel` (Mitsuba's, lower case) and their indices.
const CHANNELS: &[(&str, usize)] = &[("r", 0), ("g", 1), ("b", 2), ("a", 3)];

impl BitmapSettings {
    /// Reads the parameters of a `<texture type="bitmap">` (the table in the module docs).
    pub fn from_object(obj: &Object) -> Result<Self> {
        let props = &obj.props;
        let (path, location) = resolve_filename(obj, "filename")?;
        let wrap_all = props.string("wrapMode", "repeat")?;
        let parse_wrap = |name: &str| -> Result<WrapMode> {
            let s = props.string(name, &wrap_all)?;
            WrapMode::parse(&s.to_ascii_lowercase()).ok_or_else(|| {
                Error::at(
                    &obj.location,
                    format!(
                        "bitmap: unknown {name} \"{s}\" (expected repeat, mirror, clamp, zero, one)"
                    ),
                )
            })
        };
        let wrap_u = parse_wrap("wrapModeU")?;
        let wrap_v = parse_wrap("wrapModeV")?;
        let gamma = props.float("gamma", 0.0)? as f32;
        let filter = match props
            .string("filterType", "ewa")?
            .to_ascii_lowercase()
            .as_str()
        {
            "ewa" => FilterType::Ewa,
            "trilinear" => FilterType::Trilinear,
            "bilinear" => FilterType::Bilinear,
            "nearest" => FilterType::Nearest,
            other => {
                return Err(Error::at(
                    &obj.location,
                    format!(
                        "bitmap: unknown filterType \"{other}\" (expected ewa, trilinear, nearest)"
                    ),
                ))
            }
        };
        let max_anisotropy = props.float("maxAnisotropy", 20.0)? as f32;
        if !(max_anisotropy >= 1.0) {
            return Err(Error::at(
                &obj.location,
                format!("bitmap: maxAnisotropy must be at least 1, found {max_anisotropy}"),
            ));
        }
        // Mitsuba: anything but EWA uses an anisotropy of 1
        let max_anisotropy = if filter == FilterType::Ewa {
            max_anisotropy
        } else {
            1.0
        };
        props.bool("cache", false)?;
        let channel = match props.string_opt("channel")? {
            None => None,
            Some(c) if c.is_empty() => None,
            Some(c) => {
                let lc = c.to_ascii_lowercase();
                Some(
                    CHANNELS
                        .iter()
                        .find(|(n, _)| *n == lc)
                        .map(|&(_, i)| i)
                        .ok_or_else(|| {
                            Error::at(
                                &obj.location,
                                format!("bitmap: channel \"{c}\" not found (expected r, g, b, a)"),
                            )
                        })?,
                )
            }
        };
        Ok(BitmapSettings {
            path,
            location,
            gamma,
            uv: UvTransform::from_props(props)?,
            filter,
            max_anisotropy,
            wrap_u,
            wrap_v,
            channel,
            object_location: obj.location.clone(),
        })
    }

    /// Level 0 of the texture from a linear image: its RGB, or one channel as grey.
    pub fn level0(&self, img: &Image) -> Result<Level> {
        let c = img.channels;
        if let Some(ch) = self.channel {
            if ch >= c {
                return Err(Error::at(
                    &self.object_location,
                    format!(
                        "bitmap: channel \"{}\" not found in {} (it has {})",
                        CHANNELS[ch].0,
                        self.path.display(),
                        if c == 4 { "r, g, b, a" } else { "r, g, b" }
                    ),
                ));
            }
        }
        let texels = (0..img.width * img.height)
            .map(|i| {
                let p = &img.data[i * c..i * c + c];
                match self.channel {
                    Some(ch) => [p[ch]; 3],
                    None if c >= 3 => [p[0], p[1], p[2]],
                    None => [p[0]; 3],
                }
            })
            .collect();
        Ok(Level {
            width: img.width,
            height: img.height,
            texels,
        })
    }
}

/// Builds a `bitmap` texture.
pub fn build(obj: &Object, cache: &mut BuildCache) -> Result<Texture> {
    let s = BitmapSettings::from_object(obj)?;
    let mipmap = cache.mipmap(&s)?;
    Ok(Texture::Bitmap(Arc::new(Bitmap {
        mipmap,
        uv: s.uv,
        filter: s.filter,
        max_anisotropy: s.max_anisotropy,
    })))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(w: usize, h: usize, f: impl Fn(usize, usize) -> [f32; 3], wrap: WrapMode) -> Bitmap {
        let texels = (0..w * h).map(|i| f(i % w, i / w)).collect();
        Bitmap {
            mipmap: Arc::new(MipMap::new(
                Level {
                    width: w,
                    height: h,
                    texels,
                },
                wrap,
                WrapMode::Repeat,
                true,
            )),
            uv: UvTransform::default(),
            filter: FilterType::Ewa,
            max_anisotropy: 20.0,
        }
    }

    fn wl() -> SampledWavelengths<4> {
        SampledWavelengths::sample_uniform(0.123)
    }

    #[test]
    fn bilinear_hits_texel_centres_and_interpolates() {
        // 2×1 image: grey 0.2 | grey 0.6 (greys upsample to exact constants)
        let w = wl();
        let at = |u: f32, wrap| {
            grid(2, 1, |x, _| [if x == 0 { 0.2 } else { 0.6 }; 3], wrap).eval(Vec2::new(u, 0.5), &w)
                [0]
        };
        assert!((at(0.25, WrapMode::Clamp) - 0.2).abs() < 1e-5);
        assert!((at(0.75, WrapMode::Clamp) - 0.6).abs() < 1e-5);
        assert!((at(0.5, WrapMode::Clamp) - 0.4).abs() < 1e-5);
        // repeat wraps the left edge onto the right texel: u = 0 is halfway between them
        assert!((at(0.0, WrapMode::Repeat) - 0.4).abs() < 1e-5);
        assert!((at(0.0, WrapMode::Clamp) - 0.2).abs() < 1e-5);
        // zero outside the image blends towards black, one towards white
        assert!((at(0.0, WrapMode::Zero) - 0.1).abs() < 1e-5);
        assert!((at(0.0, WrapMode::One) - 0.6).abs() < 1e-5);
        let b = grid(2, 1, |_, _| [0.5; 3], WrapMode::Repeat);
        assert_eq!(b.eval(Vec2::NAN, &w)[0], 0.0);
    }

    /// EWA filters a pixel's footprint; a scattered ray's footprint is filtered trilinearly (the
    /// same value as `filterType` trilinear), which differs from EWA on an eccentric footprint.
    #[test]
    fn a_scattered_footprint_is_filtered_trilinearly() {
        let stripes =
            |x: usize, y: usize| [((x / 2 + y) % 3) as f32 / 2.0, 0.5, (x % 5) as f32 / 4.0];
        let ewa = grid(128, 128, stripes, WrapMode::Repeat);
        let mut trilinear = ewa.clone();
        trilinear.filter = FilterType::Trilinear;
        let (at, d0, d1) = (
            Vec2::new(0.31, 0.57),
            Vec2::new(9.0, 3.0) / 128.0,
            Vec2::new(-0.2, 0.6) / 128.0,
        );
        let pixel = ewa.rgb_filtered(at, d0, d1, false);
        let scattered = ewa.rgb_filtered(at, d0, d1, true);
        assert_eq!(scattered, trilinear.rgb_filtered(at, d0, d1, false));
        assert_eq!(trilinear.rgb_filtered(at, d0, d1, true), scattered);
        let diff = (0..3)
            .map(|k| (pixel[k] - scattered[k]).abs())
            .fold(0.0, f32::max);
        assert!(diff > 1e-3, "EWA {pixel:?} vs trilinear {scattered:?}");
    }

    #[test]
    fn wrap_modes() {
        assert_eq!(WrapMode::Repeat.wrap(-1, 4), Ok(3));
        assert_eq!(WrapMode::Repeat.wrap(9, 4), Ok(1));
        assert_eq!(WrapMode::Clamp.wrap(-5, 4), Ok(0));
        assert_eq!(WrapMode::Mirror.wrap(4, 4), Ok(3));
        assert_eq!(WrapMode::Mirror.wrap(-1, 4), Ok(0));
        assert_eq!(WrapMode::Mirror.wrap(-5, 4), Ok(3));
        assert_eq!(WrapMode::One.wrap(4, 4), Err(1.0));
        assert_eq!(WrapMode::Zero.wrap(-1, 4), Err(0.0));
        // Inside the image every mode is the identity.
        for mode in [
            WrapMode::Repeat,
            WrapMode::Clamp,
            WrapMode::Mirror,
            WrapMode::Zero,
            WrapMode::One,
        ] {
            assert!(
                (0..4).all(|x| mode.wrap(x, 4) == Ok(x as usize)),
                "{mode:?}"
            );
        }
    }

    #[test]
    fn nearest_and_top_row_first() {
        // 1×2 image: top row 0.9 grey, bottom row 0.1 grey; v = 0 is the top row.
        let mut b = grid(
            1,
            2,
            |_, y| [if y == 0 { 0.9 } else { 0.1 }; 3],
            WrapMode::Repeat,
        );
        b.filter = FilterType::Nearest;
        let w = wl();
        let top = b.eval(Vec2::new(0.5, 0.1), &w);
        let bottom = b.eval_filtered(Vec2::new(0.5, 0.9), Vec2::X, Vec2::Y, false, &w);
        assert!((top[0] - 0.9).abs() < 1e-5 && (bottom[0] - 0.1).abs() < 1e-5);
    }

    #[test]
    fn uv_transform_scales_the_footprint() {
        // a 64-texel checkerboard seen through uscale = vscale = 4: a footprint of 1/64 in
        // surface uv covers 4 texels, enough to average the pattern to its mean
        let mut b = grid(64, 64, |x, y| [((x + y) % 2) as f32; 3], WrapMode::Repeat);
        let w = wl();
        let d = Vec2::splat(1.0 / 64.0);
        let at = Vec2::splat(19.5 / 64.0); // a texel centre
        let unscaled = b.eval_filtered(at, d * Vec2::X, d * Vec2::Y, false, &w)[0];
        b.uv.scale = Vec2::splat(4.0);
        let scaled = b.eval_filtered(at, d * Vec2::X, d * Vec2::Y, false, &w)[0];
        assert!((scaled - 0.5).abs() < 0.05, "{scaled}");
        assert!((unscaled - 0.5).abs() > (scaled - 0.5).abs());
    }

    #[test]
    fn coloured_texels_keep_their_hue_and_hdr_texels_are_unbounded() {
        let red = Texel::from_rgb([0.9, 0.05, 0.05], true);
        assert!(red.eval(650.0) > 0.5 && red.eval(450.0) < 0.2);
        let hdr = Texel::from_rgb([4.0, 4.0, 4.0], true);
        assert!((hdr.eval(550.0) - 4.0).abs() < 1e-3);
    }
}

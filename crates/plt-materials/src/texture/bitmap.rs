//! `bitmap`: an image texture (PNG, JPEG, OpenEXR), Mitsuba 0.6's `BitmapTexture`.
//!
//! The image is read with [`plt_image::read_image`] (PNG/JPEG decoded from sRGB to linear, EXR
//! as stored) and every texel's linear RGB is upsampled once, at load, to a spectrum
//! (Jakob–Hanika sigmoid coefficients, [`Texel`]): albedo upsampling when the texel is within
//! [0, 1], unbounded upsampling otherwise. Lookups interpolate the texel *spectra*.
//!
//! Texel `(x, y)` with `y = 0` the image's top row covers `u ∈ [x/w, (x+1)/w)`,
//! `v ∈ [y/h, (y+1)/h)` (Mitsuba's convention; its OBJ loader flips `v` by default to match).
//! Bilinear lookups use texel centres at `(x + ½)/w` as Mitsuba's `MIPMap::evalBilinear`.
//! Without ray differentials plt always reads the full-resolution level: `ewa` and
//! `trilinear` become a bilinear lookup, `nearest` a nearest-texel lookup.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `filename` | string | required | image file, relative to the XML file that names it |
//! | `wrapMode`, `wrapModeU`, `wrapModeV` | string | `repeat` | `repeat`, `mirror`, `clamp`, `zero`/`black`, `one`/`white` |
//! | `gamma` | float | 0 (auto) | override: 1 linear, −1 sRGB, else a power law applied to the stored values |
//! | `filterType` | string | `ewa` | `ewa`, `trilinear` (both bilinear here), `nearest` |
//! | `maxAnisotropy`, `cache` | float, boolean | | accepted and ignored |
//! | `uscale`, `vscale`, `uvscale`, `uoffset`, `voffset` | float | 1, 1, 1, 0, 0 | see [`super::UvTransform`] |
//!
//! ```xml
//! <texture type="bitmap" name="reflectance">
//!     <string name="filename" value="textures/wood.jpg"/>
//!     <float name="uscale" value="4"/>
//! </texture>
//! ```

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
    pub const ZERO: Texel = Texel {
        sigmoid: RgbSigmoid {
            c: [0.0, 0.0, f32::NEG_INFINITY],
        },
        scale: 0.0,
    };
    pub const ONE: Texel = Texel {
        sigmoid: RgbSigmoid {
            c: [0.0, 0.0, f32::INFINITY],
        },
        scale: 1.0,
    };

    /// Upsamples linear RGB: albedo when `albedo` and every component is in [0, 1], else
    /// unbounded (negative and NaN components become 0).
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
    fn sample<const N: usize>(&self, wl: &SampledWavelengths<N>) -> SampledSpectrum<N> {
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
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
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

    /// Maps an integer texel coordinate into `[0, n)`, or `Err(texel)` for zero/one.
    #[inline]
    pub(crate) fn wrap(self, x: i64, n: usize) -> std::result::Result<usize, Texel> {
        let n = n as i64;
        match self {
            WrapMode::Repeat => Ok(x.rem_euclid(n) as usize),
            WrapMode::Clamp => Ok(x.clamp(0, n - 1) as usize),
            WrapMode::Mirror => {
                let m = x.rem_euclid(2 * n);
                Ok(if m >= n { 2 * n - m - 1 } else { m } as usize)
            }
            WrapMode::Zero | WrapMode::One if (0..n).contains(&x) => Ok(x as usize),
            WrapMode::Zero => Err(Texel::ZERO),
            WrapMode::One => Err(Texel::ONE),
        }
    }
}

/// Texture filtering.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FilterType {
    Bilinear,
    Nearest,
}

/// An image of texel spectra, row-major, top row first.
#[derive(Clone, Debug)]
pub struct SpectralImage {
    pub width: usize,
    pub height: usize,
    pub texels: Vec<Texel>,
    /// The largest linear RGB component of any texel (Mitsuba's `getMaximum`, for the BSDFs'
    /// energy-conservation check).
    pub max_rgb: f32,
    /// The mean linear luminance of the texels (Mitsuba's `getAverage().getLuminance()`, for
    /// the BSDFs' lobe-sampling weights).
    pub mean_luminance: f32,
}

impl SpectralImage {
    /// Upsamples every pixel of a linear RGB(A) image (alpha ignored); see [`Texel::from_rgb`].
    pub fn from_image(img: &Image, albedo: bool) -> SpectralImage {
        let (w, h, c) = (img.width, img.height, img.channels);
        let max_rgb = (0..w * h)
            .flat_map(|i| img.data[i * c..i * c + c.min(3)].iter().copied())
            .filter(|v| !v.is_nan())
            .fold(0.0f32, f32::max);
        let lum_sum: f64 = (0..w * h)
            .map(|i| {
                let p = &img.data[i * c..];
                let rgb = if c >= 3 {
                    [p[0], p[1], p[2]]
                } else {
                    [p[0]; 3]
                };
                (0..3)
                    .map(|k| (super::rgb::LUMINANCE[k] * rgb[k]) as f64)
                    .sum::<f64>()
            })
            .filter(|v| v.is_finite())
            .sum();
        let mean_luminance = (lum_sum / (w * h).max(1) as f64) as f32;
        let texels = (0..w * h)
            .map(|i| {
                let p = &img.data[i * c..];
                let rgb = if c >= 3 {
                    [p[0], p[1], p[2]]
                } else {
                    [p[0]; 3]
                };
                Texel::from_rgb(rgb, albedo)
            })
            .collect();
        SpectralImage {
            width: w,
            height: h,
            texels,
            max_rgb,
            mean_luminance,
        }
    }

    #[inline]
    pub fn texel(&self, x: i64, y: i64, wrap_u: WrapMode, wrap_v: WrapMode) -> Texel {
        let xi = match wrap_u.wrap(x, self.width) {
            Ok(i) => i,
            Err(t) => return t,
        };
        let yi = match wrap_v.wrap(y, self.height) {
            Ok(i) => i,
            Err(t) => return t,
        };
        self.texels[yi * self.width + xi]
    }

    /// Bilinear interpolation of the texel spectra at `uv` (texel centres at `(x + ½)/w`).
    /// Non-finite `uv` gives 0.
    pub fn eval_bilinear<const N: usize>(
        &self,
        uv: Vec2,
        wrap_u: WrapMode,
        wrap_v: WrapMode,
        wl: &SampledWavelengths<N>,
    ) -> SampledSpectrum<N> {
        if !uv.is_finite() {
            return SampledSpectrum::zero();
        }
        let x = uv.x * self.width as f32 - 0.5;
        let y = uv.y * self.height as f32 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (xi, yi) = (x0 as i64, y0 as i64);
        let mut s = SampledSpectrum::zero();
        for (dx, dy, w) in [
            (0, 0, (1.0 - fx) * (1.0 - fy)),
            (1, 0, fx * (1.0 - fy)),
            (0, 1, (1.0 - fx) * fy),
            (1, 1, fx * fy),
        ] {
            if w > 0.0 {
                s += self.texel(xi + dx, yi + dy, wrap_u, wrap_v).sample(wl) * w;
            }
        }
        s
    }

    /// The texel containing `uv`.
    pub fn eval_nearest<const N: usize>(
        &self,
        uv: Vec2,
        wrap_u: WrapMode,
        wrap_v: WrapMode,
        wl: &SampledWavelengths<N>,
    ) -> SampledSpectrum<N> {
        if !uv.is_finite() {
            return SampledSpectrum::zero();
        }
        let x = (uv.x * self.width as f32).floor() as i64;
        let y = (uv.y * self.height as f32).floor() as i64;
        self.texel(x, y, wrap_u, wrap_v).sample(wl)
    }
}

/// A `bitmap` texture.
#[derive(Clone, Debug)]
pub struct Bitmap {
    pub image: Arc<SpectralImage>,
    pub uv: UvTransform,
    pub filter: FilterType,
    pub wrap_u: WrapMode,
    pub wrap_v: WrapMode,
}

impl Bitmap {
    #[inline]
    pub fn eval<const N: usize>(&self, uv: Vec2, wl: &SampledWavelengths<N>) -> SampledSpectrum<N> {
        let uv = self.uv.apply(uv);
        match self.filter {
            FilterType::Bilinear => self.image.eval_bilinear(uv, self.wrap_u, self.wrap_v, wl),
            FilterType::Nearest => self.image.eval_nearest(uv, self.wrap_u, self.wrap_v, wl),
        }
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
    if gamma != 0.0 {
        let is_exr = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("exr"));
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
    Ok(img)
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
    pub wrap_u: WrapMode,
    pub wrap_v: WrapMode,
}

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
            "ewa" | "trilinear" | "bilinear" => FilterType::Bilinear,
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
        props.float("maxAnisotropy", 20.0)?;
        props.bool("cache", false)?;
        Ok(BitmapSettings {
            path,
            location,
            gamma,
            uv: UvTransform::from_props(props)?,
            filter,
            wrap_u,
            wrap_v,
        })
    }
}

/// Builds a `bitmap` texture.
pub fn build(obj: &Object, cache: &mut BuildCache) -> Result<Texture> {
    let s = BitmapSettings::from_object(obj)?;
    let image = cache.spectral_image(&s.path, s.gamma, true, &s.location)?;
    Ok(Texture::Bitmap(Arc::new(Bitmap {
        image,
        uv: s.uv,
        filter: s.filter,
        wrap_u: s.wrap_u,
        wrap_v: s.wrap_v,
    })))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(w: usize, h: usize, f: impl Fn(usize, usize) -> [f32; 3]) -> SpectralImage {
        let texels = (0..w * h)
            .map(|i| Texel::from_rgb(f(i % w, i / w), true))
            .collect();
        SpectralImage {
            width: w,
            height: h,
            texels,
            max_rgb: 1.0,
            mean_luminance: 0.5,
        }
    }

    fn wl() -> SampledWavelengths<4> {
        SampledWavelengths::sample_uniform(0.123)
    }

    #[test]
    fn bilinear_hits_texel_centres_and_interpolates() {
        // 2×1 image: grey 0.2 | grey 0.6 (greys upsample to exact constants)
        let img = grid(2, 1, |x, _| [if x == 0 { 0.2 } else { 0.6 }; 3]);
        let w = wl();
        let at = |u: f32, wrap| img.eval_bilinear(Vec2::new(u, 0.5), wrap, WrapMode::Repeat, &w)[0];
        assert!((at(0.25, WrapMode::Clamp) - 0.2).abs() < 1e-5);
        assert!((at(0.75, WrapMode::Clamp) - 0.6).abs() < 1e-5);
        assert!((at(0.5, WrapMode::Clamp) - 0.4).abs() < 1e-5);
        // repeat wraps the left edge onto the right texel: u = 0 is halfway between them
        assert!((at(0.0, WrapMode::Repeat) - 0.4).abs() < 1e-5);
        assert!((at(0.0, WrapMode::Clamp) - 0.2).abs() < 1e-5);
        // zero outside the image blends towards black
        assert!((at(0.0, WrapMode::Zero) - 0.1).abs() < 1e-5);
        assert_eq!(
            img.eval_bilinear(Vec2::NAN, WrapMode::Repeat, WrapMode::Repeat, &w)[0],
            0.0
        );
    }

    #[test]
    fn wrap_modes() {
        assert_eq!(WrapMode::Repeat.wrap(-1, 4), Ok(3));
        assert_eq!(WrapMode::Repeat.wrap(9, 4), Ok(1));
        assert_eq!(WrapMode::Clamp.wrap(-5, 4), Ok(0));
        assert_eq!(WrapMode::Mirror.wrap(4, 4), Ok(3));
        assert_eq!(WrapMode::Mirror.wrap(-1, 4), Ok(0));
        assert_eq!(WrapMode::One.wrap(4, 4), Err(Texel::ONE));
        assert_eq!(Texel::ONE.eval(500.0), 1.0);
        assert_eq!(Texel::ZERO.eval(500.0), 0.0);
    }

    #[test]
    fn nearest_and_top_row_first() {
        // 1×2 image: top row red-ish 0.9 grey, bottom row 0.1 grey; v = 0 is the top row.
        let img = grid(1, 2, |_, y| [if y == 0 { 0.9 } else { 0.1 }; 3]);
        let w = wl();
        let top = img.eval_nearest(Vec2::new(0.5, 0.1), WrapMode::Repeat, WrapMode::Repeat, &w);
        let bottom = img.eval_nearest(Vec2::new(0.5, 0.9), WrapMode::Repeat, WrapMode::Repeat, &w);
        assert!((top[0] - 0.9).abs() < 1e-5 && (bottom[0] - 0.1).abs() < 1e-5);
    }

    #[test]
    fn coloured_texels_keep_their_hue_and_hdr_texels_are_unbounded() {
        let red = Texel::from_rgb([0.9, 0.05, 0.05], true);
        assert!(red.eval(650.0) > 0.5 && red.eval(450.0) < 0.2);
        let hdr = Texel::from_rgb([4.0, 4.0, 4.0], true);
        assert!((hdr.eval(550.0) - 4.0).abs() < 1e-3);
    }
}

//! Textures read as numbers instead of spectra: roughness (`alpha`), blend weights, bump maps
//! (height) and normal maps.
//!
//! Mitsuba 0.6 evaluates such a texture's colour and reduces it (`average()` for scalar
//! parameters, luminance for bump maps, the raw RGB triple for normal maps); plt reads the image's
//! linear RGB directly, with the same `bitmap` parameters ([`BitmapSettings`]) and lookups as the
//! spectral bitmap, plus the analytic gradient of the bilinear interpolant (Mitsuba's
//! `evalGradient`). A plain `<float>` or `<rgb>` is a constant. Only `bitmap` textures can be used
//! this way; any other texture plugin is a located error.

use super::bitmap::{BitmapSettings, FilterType, WrapMode};
use super::UvTransform;
use crate::BuildCache;
use glam::Vec2;
use plt_image::{srgb_to_linear, Image};
use plt_xml::{Error, Object, ObjectKind, Properties, Result, SpectrumValue};
use std::sync::Arc;

/// Linear RGB luminance weights (Rec. 709 / sRGB primaries).
pub const LUMINANCE: [f32; 3] = [0.212_671, 0.715_160, 0.072_169];

/// A texture of linear RGB values.
#[derive(Clone, Debug)]
pub enum RgbTexture {
    Constant([f32; 3]),
    Bitmap(Arc<RgbBitmap>),
}

/// A `bitmap` read as linear RGB.
#[derive(Clone, Debug)]
pub struct RgbBitmap {
    pub image: Arc<Image>,
    pub uv: UvTransform,
    pub filter: FilterType,
    pub wrap_u: WrapMode,
    pub wrap_v: WrapMode,
}

impl RgbBitmap {
    /// Texel `(x, y)` with the wrap modes (zero/one outside give 0/1).
    #[inline]
    fn texel(&self, x: i64, y: i64) -> [f32; 3] {
        let img = &self.image;
        let xi = match self.wrap_u.wrap(x, img.width) {
            Ok(i) => i,
            Err(v) => return [v; 3],
        };
        let yi = match self.wrap_v.wrap(y, img.height) {
            Ok(i) => i,
            Err(v) => return [v; 3],
        };
        img.rgb(xi, yi)
    }

    /// Bilinear (texel centres at `(x + ½)/w`) or nearest lookup, and the derivatives of that
    /// interpolant with respect to the texture's own `u` and `v` (0 for nearest).
    ///
    /// Both forms are kept out of line: inlined into every textured parameter's evaluation they
    /// would grow the BSDFs' `eval`/`pdf` for every material, textured or not.
    #[inline(never)]
    fn lookup(&self, uv: Vec2) -> ([f32; 3], [[f32; 3]; 2]) {
        self.lookup_with::<true>(uv)
    }

    /// [`Self::lookup`]'s value alone.
    #[inline(never)]
    fn lookup_value(&self, uv: Vec2) -> [f32; 3] {
        self.lookup_with::<false>(uv).0
    }

    /// [`Self::lookup`], with the derivatives only when `GRAD` (else 0): a plain evaluation does
    /// not pay for them. The value is the same bit for bit either way.
    #[inline(always)]
    fn lookup_with<const GRAD: bool>(&self, uv: Vec2) -> ([f32; 3], [[f32; 3]; 2]) {
        let uv = self.uv.apply(uv);
        if !uv.is_finite() {
            return ([0.0; 3], [[0.0; 3]; 2]);
        }
        let (w, h) = (self.image.width as f32, self.image.height as f32);
        if self.filter == FilterType::Nearest {
            let t = self.texel((uv.x * w).floor() as i64, (uv.y * h).floor() as i64);
            return (t, [[0.0; 3]; 2]);
        }
        let x = uv.x * w - 0.5;
        let y = uv.y * h - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (xi, yi) = (x0 as i64, y0 as i64);
        // The four texels from two wrapped columns and two wrapped rows ([`Self::texel`]'s values).
        let img = &self.image;
        let cols = [xi, xi + 1].map(|x| self.wrap_u.wrap(x, img.width));
        let rows = [yi, yi + 1].map(|y| self.wrap_v.wrap(y, img.height));
        let t = |i: usize, j: usize| match (cols[i], rows[j]) {
            (Ok(x), Ok(y)) => img.rgb(x, y),
            (Err(v), _) | (_, Err(v)) => [v; 3],
        };
        let (t00, t10, t01, t11) = (t(0, 0), t(1, 0), t(0, 1), t(1, 1));
        let mut v = [0.0; 3];
        let mut g = [[0.0; 3]; 2];
        for c in 0..3 {
            v[c] = (1.0 - fy) * ((1.0 - fx) * t00[c] + fx * t10[c])
                + fy * ((1.0 - fx) * t01[c] + fx * t11[c]);
            if GRAD {
                g[0][c] = w * ((1.0 - fy) * (t10[c] - t00[c]) + fy * (t11[c] - t01[c]));
                g[1][c] = h * ((1.0 - fx) * (t01[c] - t00[c]) + fx * (t11[c] - t10[c]));
            }
        }
        if GRAD {
            // chain rule through uv ↦ uv·scale + offset
            g[0].iter_mut().for_each(|d| *d *= self.uv.scale.x);
            g[1].iter_mut().for_each(|d| *d *= self.uv.scale.y);
        }
        (v, g)
    }
}

impl RgbTexture {
    /// Linear RGB at the surface's `uv`.
    #[inline]
    pub fn eval(&self, uv: Vec2) -> [f32; 3] {
        match self {
            RgbTexture::Constant(c) => *c,
            RgbTexture::Bitmap(b) => b.lookup_value(uv),
        }
    }

    /// Value and gradient `[∂/∂u, ∂/∂v]` at the surface's `uv`.
    #[inline]
    pub fn eval_gradient(&self, uv: Vec2) -> ([f32; 3], [[f32; 3]; 2]) {
        match self {
            RgbTexture::Constant(c) => (*c, [[0.0; 3]; 2]),
            RgbTexture::Bitmap(b) => b.lookup(uv),
        }
    }

    /// The largest and smallest component over the texture.
    pub fn range(&self) -> (f32, f32) {
        match self {
            RgbTexture::Constant(c) => (c[0].max(c[1]).max(c[2]), c[0].min(c[1]).min(c[2])),
            RgbTexture::Bitmap(b) => {
                let img = &b.image;
                let (mut hi, mut lo) = (f32::NEG_INFINITY, f32::INFINITY);
                for i in 0..img.width * img.height {
                    for c in 0..3 {
                        let v = img.data[i * img.channels + c];
                        hi = hi.max(v);
                        lo = lo.min(v);
                    }
                }
                (hi, lo)
            }
        }
    }
}

/// A scalar parameter that may be textured: the mean of the RGB components (Mitsuba's
/// `average()`).
#[derive(Clone, Debug)]
pub struct FloatTexture(pub RgbTexture);

impl FloatTexture {
    pub fn constant(v: f32) -> Self {
        FloatTexture(RgbTexture::Constant([v; 3]))
    }

    #[inline]
    pub fn eval(&self, uv: Vec2) -> f32 {
        let c = self.0.eval(uv);
        (c[0] + c[1] + c[2]) / 3.0
    }

    /// The constant value, if the texture is one.
    pub fn as_constant(&self) -> Option<f32> {
        match &self.0 {
            RgbTexture::Constant(c) => Some((c[0] + c[1] + c[2]) / 3.0),
            RgbTexture::Bitmap(_) => None,
        }
    }

    /// The smallest and largest value the texture takes (per-texel means).
    pub fn range(&self) -> (f32, f32) {
        match &self.0 {
            RgbTexture::Constant(_) => {
                let v = self.as_constant().unwrap_or(0.0);
                (v, v)
            }
            RgbTexture::Bitmap(b) => {
                let img = &b.image;
                let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
                for i in 0..img.width * img.height {
                    let p = &img.data[i * img.channels..];
                    let m = (p[0] + p[1] + p[2]) / 3.0;
                    lo = lo.min(m);
                    hi = hi.max(m);
                }
                (lo, hi)
            }
        }
    }
}

/// Builds a `<texture>` for numeric use (only `bitmap`).
pub fn build_rgb_texture(obj: &Object, cache: &mut BuildCache) -> Result<RgbTexture> {
    if obj.kind != ObjectKind::Texture {
        return Err(Error::at(
            &obj.location,
            format!("expected a texture, found a <{}>", obj.kind.tag()),
        ));
    }
    if obj.plugin_type != "bitmap" {
        return Err(Error::at(
            &obj.location,
            format!(
                "a \"{}\" texture cannot be used here: roughness, weights, bump and normal maps \
                 take a bitmap texture or a number",
                obj.plugin_type
            ),
        ));
    }
    let s = BitmapSettings::from_object(obj)?;
    let image = cache.rgb_image(&s.path, s.gamma, &s.location)?;
    Ok(RgbTexture::Bitmap(Arc::new(RgbBitmap {
        image,
        uv: s.uv,
        filter: s.filter,
        wrap_u: s.wrap_u,
        wrap_v: s.wrap_v,
    })))
}

/// A scalar parameter given as `<float>`, a grey or coloured `<rgb>`/`<srgb>` (the mean of its
/// linear components), or a nested bitmap texture; `default` when absent.
pub fn float_texture_param(
    props: &Properties,
    name: &str,
    default: f32,
    cache: &mut BuildCache,
) -> Result<FloatTexture> {
    Ok(float_texture_param_opt(props, name, cache)?.unwrap_or(FloatTexture::constant(default)))
}

/// [`float_texture_param`] without a default.
pub fn float_texture_param_opt(
    props: &Properties,
    name: &str,
    cache: &mut BuildCache,
) -> Result<Option<FloatTexture>> {
    if let Some(obj) = props.object(name) {
        return build_rgb_texture(obj, cache).map(|t| Some(FloatTexture(t)));
    }
    let Some(p) = props.get(name) else {
        return Ok(None);
    };
    let loc = p.location.clone();
    match props.spectrum_opt(name)? {
        None => Ok(None),
        Some(SpectrumValue::Constant { value, .. }) => {
            Ok(Some(FloatTexture::constant(value as f32)))
        }
        Some(SpectrumValue::Rgb { rgb, srgb, .. }) => {
            let lin = rgb.map(|c| {
                let c = c as f32;
                if srgb {
                    srgb_to_linear(c)
                } else {
                    c
                }
            });
            Ok(Some(FloatTexture(RgbTexture::Constant(lin))))
        }
        Some(_) => Err(Error::at(
            &loc,
            format!(
                "{}: \"{name}\" must be a number, an rgb value or a bitmap texture",
                props.plugin
            ),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp() -> RgbBitmap {
        // 4×2 image whose red channel is the column index, green the row index.
        let (w, h) = (4, 2);
        let mut data = Vec::new();
        for y in 0..h {
            for x in 0..w {
                data.extend_from_slice(&[x as f32, y as f32, 1.0]);
            }
        }
        RgbBitmap {
            image: Arc::new(Image::from_data(w, h, 3, data).unwrap()),
            uv: UvTransform::default(),
            filter: FilterType::Bilinear,
            wrap_u: WrapMode::Clamp,
            wrap_v: WrapMode::Clamp,
        }
    }

    #[test]
    fn bilinear_value_and_gradient_of_a_ramp() {
        let b = ramp();
        // Inside the texel-centre grid the red channel is u·w − ½, so ∂/∂u = w = 4, ∂/∂v = 0.
        let (v, g) = b.lookup(Vec2::new(0.4, 0.5));
        assert!((v[0] - (0.4 * 4.0 - 0.5)).abs() < 1e-5, "{v:?}");
        assert!((g[0][0] - 4.0).abs() < 1e-4 && g[1][0].abs() < 1e-6);
        assert!((g[1][1] - 2.0).abs() < 1e-4 && g[0][1].abs() < 1e-6);
        // Finite differences agree with the analytic gradient.
        let e = 1e-3;
        let (v2, _) = b.lookup(Vec2::new(0.4 + e, 0.5));
        assert!(((v2[0] - v[0]) / e - g[0][0]).abs() < 1e-2);
        // uv scaling enters by the chain rule.
        let mut s = ramp();
        s.uv.scale = Vec2::new(0.5, 1.0);
        let (_, g) = s.lookup(Vec2::new(0.6, 0.5));
        assert!((g[0][0] - 2.0).abs() < 1e-4);
        // Nearest lookups have no gradient; non-finite uv gives 0.
        let mut n = ramp();
        n.filter = FilterType::Nearest;
        assert_eq!(
            n.lookup(Vec2::new(0.6, 0.9)),
            ([2.0, 1.0, 1.0], [[0.0; 3]; 2])
        );
        assert_eq!(b.lookup(Vec2::NAN).0, [0.0; 3]);
    }

    #[test]
    fn float_texture_is_the_component_mean() {
        let t = FloatTexture(RgbTexture::Bitmap(Arc::new(ramp())));
        let v = t.eval(Vec2::new(0.125, 0.25)); // texel (0, 0): (0, 0, 1)
        assert!((v - 1.0 / 3.0).abs() < 1e-6);
        assert_eq!(t.range(), (1.0 / 3.0, 5.0 / 3.0));
        assert_eq!(FloatTexture::constant(0.3).as_constant(), Some(0.3));
        assert_eq!(RgbTexture::Constant([0.1, 0.5, 0.3]).range(), (0.5, 0.1));
    }
}

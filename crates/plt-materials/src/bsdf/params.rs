//! Parameters shared by many BSDF plugins, read with Mitsuba 0.6's rules:
//!
//! * [`ior_param`]: `intIOR`/`extIOR`/`extEta` as a number or a named medium
//!   ([`plt_spectrum::ior::dielectric`]);
//! * [`MicrofacetParams`]: `distribution`, `alpha` or `alphaU`/`alphaV` (float or bitmap
//!   texture), `sampleVisible` — alpha = 0 warns and is clamped to 1e-4, alpha < 0 is an error;
//! * [`EnergyConservation`]: the `ensureEnergyConservation` flag (default true) of every BSDF,
//!   which scales a reflectance whose maximum exceeds 1 by 0.99/max and warns, as 0.6 does.

use crate::microfacet::{Microfacet, MicrofacetType, ALPHA_MIN};
use crate::texture::{float_texture_param_opt, FloatTexture, Texture};
use crate::BuildCache;
use glam::Vec2;
use plt_xml::{Error, Object, Properties, Result, Value};

/// An index of refraction: a positive number or one of Mitsuba's medium names; the named
/// `default` when absent.
pub fn ior_param(props: &Properties, name: &str, default: &str) -> Result<f32> {
    let Some(p) = props.get(name) else {
        return Ok(plt_spectrum::ior::dielectric(default).unwrap_or(1.0));
    };
    let v = match &p.value {
        Value::Float(v) => *v as f32,
        Value::Integer(v) => *v as f32,
        Value::String(s) => plt_spectrum::ior::dielectric(s).ok_or_else(|| {
            Error::at(
                &p.location,
                format!(
                    "{}: unknown {name} \"{s}\"; expected a number or one of {}",
                    props.plugin,
                    plt_spectrum::ior::dielectric_names()
                ),
            )
        })?,
        other => {
            return Err(Error::at(
                &p.location,
                format!(
                    "{}: {name} must be a float or a material name, not a {}",
                    props.plugin,
                    other.type_name()
                ),
            ))
        }
    };
    if !(v > 0.0 && v.is_finite()) {
        return Err(Error::at(
            &p.location,
            format!("{}: {name} must be positive, got {v}", props.plugin),
        ));
    }
    Ok(v)
}

/// The relative index `intIOR / extIOR` with the given defaults; `distinct` refuses equal
/// indices (the rough plugins divide by η − 1 in places, as 0.6 refuses them).
pub fn relative_ior(
    obj: &Object,
    int_default: &str,
    ext_default: &str,
    distinct: bool,
) -> Result<f32> {
    let int = ior_param(&obj.props, "intIOR", int_default)?;
    let ext = ior_param(&obj.props, "extIOR", ext_default)?;
    if distinct && int == ext {
        return Err(Error::at(
            &obj.location,
            format!(
                "{}: the interior and exterior indices of refraction must differ (both are {int})",
                obj.plugin_type
            ),
        ));
    }
    Ok(int / ext)
}

/// Microfacet parameters as written; [`MicrofacetParams::at`] gives the distribution at a point.
#[derive(Clone, Debug)]
pub struct MicrofacetParams {
    pub kind: MicrofacetType,
    pub alpha_u: FloatTexture,
    /// `None` when isotropic (`alpha`, or `alphaU` = `alphaV` as the same value).
    pub alpha_v: Option<FloatTexture>,
    pub sample_visible: bool,
}

impl MicrofacetParams {
    /// Reads `distribution` (default `beckmann`), `alpha` (default `default_alpha`) or
    /// `alphaU` + `alphaV` (refused when `isotropic_only`, as 0.6's roughplastic and roughcoating
    /// do), and `sampleVisible` (default true).
    pub fn from_object(
        obj: &Object,
        default_alpha: f32,
        isotropic_only: bool,
        cache: &mut BuildCache,
    ) -> Result<Self> {
        let props = &obj.props;
        let kind = match props.string_opt("distribution")? {
            None => MicrofacetType::Beckmann,
            Some(s) => MicrofacetType::parse(&s).ok_or_else(|| {
                let loc = props.get("distribution").map(|p| p.location.clone());
                Error::at(
                    loc.as_ref().unwrap_or(&obj.location),
                    format!(
                        "{}: unknown distribution \"{s}\" (expected beckmann, ggx, phong or as)",
                        obj.plugin_type
                    ),
                )
            })?,
        };
        let has_uv = props.has("alphaU") || props.has("alphaV");
        if props.has("alpha") && has_uv {
            return Err(Error::at(
                &obj.location,
                format!(
                    "{}: give either alpha or alphaU/alphaV, not both",
                    obj.plugin_type
                ),
            ));
        }
        let (alpha_u, alpha_v) = if has_uv {
            let (Some(u), Some(v)) = (
                float_texture_param_opt(props, "alphaU", cache)?,
                float_texture_param_opt(props, "alphaV", cache)?,
            ) else {
                return Err(Error::at(
                    &obj.location,
                    format!(
                        "{}: alphaU and alphaV must be given together",
                        obj.plugin_type
                    ),
                ));
            };
            (u, Some(v))
        } else {
            let a = float_texture_param_opt(props, "alpha", cache)?
                .unwrap_or(FloatTexture::constant(default_alpha));
            (a, None)
        };
        // Anisotropy that is not really there (alphaU = alphaV constants) is isotropic.
        let alpha_v = match (&alpha_v, alpha_u.as_constant()) {
            (Some(v), Some(u)) if v.as_constant() == Some(u) => None,
            _ => alpha_v,
        };
        if isotropic_only && alpha_v.is_some() {
            return Err(Error::at(
                &obj.location,
                format!(
                    "{}: anisotropic roughness (alphaU ≠ alphaV) is not supported by this plugin",
                    obj.plugin_type
                ),
            ));
        }
        for (name, t) in [("alpha", Some(&alpha_u)), ("alphaV", alpha_v.as_ref())] {
            let Some(t) = t else { continue };
            let (lo, _) = t.range();
            if lo < 0.0 || lo.is_nan() {
                return Err(Error::at(
                    &obj.location,
                    format!(
                        "{}: {name} must not be negative (got {lo})",
                        obj.plugin_type
                    ),
                ));
            }
            if lo < ALPHA_MIN {
                cache.warn(format!(
                    "{}: {}: roughness {name} = {lo} is clamped to {ALPHA_MIN} (use the smooth \
                     plugin for a perfectly smooth surface)",
                    obj.location, obj.plugin_type
                ));
            }
        }
        Ok(MicrofacetParams {
            kind,
            alpha_u,
            alpha_v,
            sample_visible: props.bool("sampleVisible", true)?,
        })
    }

    /// The distribution at surface coordinates `uv`.
    #[inline]
    pub fn at(&self, uv: Vec2) -> Microfacet {
        let au = self.alpha_u.eval(uv);
        let av = self.alpha_v.as_ref().map_or(au, |t| t.eval(uv));
        Microfacet::new(self.kind, au, av, self.sample_visible)
    }

    /// The roughness range over the surface (for precomputed tables).
    pub fn alpha_range(&self) -> (f32, f32) {
        self.alpha_u.range()
    }

    /// An isotropic distribution with a constant roughness.
    pub fn constant(kind: MicrofacetType, alpha: f32, sample_visible: bool) -> Self {
        MicrofacetParams {
            kind,
            alpha_u: FloatTexture::constant(alpha),
            alpha_v: None,
            sample_visible,
        }
    }
}

/// Mitsuba 0.6's `ensureEnergyConservation` rule of one BSDF element.
pub struct EnergyConservation<'a> {
    obj: &'a Object,
    enabled: bool,
}

impl<'a> EnergyConservation<'a> {
    /// Reads the element's `ensureEnergyConservation` flag (default true).
    pub fn new(obj: &'a Object) -> Result<Self> {
        Ok(EnergyConservation {
            obj,
            enabled: obj.props.bool("ensureEnergyConservation", true)?,
        })
    }

    /// `tex`, scaled by 0.99·max/actual when its maximum exceeds `max` (with a warning).
    pub fn check(&self, tex: Texture, name: &str, max: f32, cache: &mut BuildCache) -> Texture {
        let actual = tex.max_value();
        if !self.enabled || actual <= max {
            return tex;
        }
        let scale = 0.99 * max / actual;
        cache.warn(self.message(name, actual, max, scale));
        tex.scaled(scale)
    }

    /// Two textures whose sum must stay ≤ `max` (phong, ward): both scaled alike.
    pub fn check_pair(
        &self,
        a: Texture,
        b: Texture,
        names: (&str, &str),
        max: f32,
        cache: &mut BuildCache,
    ) -> (Texture, Texture) {
        let actual = a.max_value() + b.max_value();
        if !self.enabled || actual <= max {
            return (a, b);
        }
        let scale = 0.99 * max / actual;
        cache.warn(self.message(
            &format!("{}\" + \"{}", names.0, names.1),
            actual,
            max,
            scale,
        ));
        (a.scaled(scale), b.scaled(scale))
    }

    fn message(&self, name: &str, actual: f32, max: f32, scale: f32) -> String {
        format!(
            "{}: {} violates energy conservation: \"{name}\" reaches {actual} (> {max}) and is \
             scaled by {scale}; set ensureEnergyConservation to false to keep it",
            self.obj.location, self.obj.plugin_type
        )
    }
}

/// Reads (and so accepts) the wave-roughness parameters `q`, `sigma2` and `psd` of `conductor` and
/// `dielectric` (plt-spec §8): they shape the wave BSDF of `bdpt_plt` ([`crate::wave`]); the
/// classical integrators render these plugins smooth, as Mitsuba 0.6 does.
pub fn read_wave_roughness(obj: &Object) -> Result<()> {
    obj.props.float("q", 0.0)?;
    obj.props.float("sigma2", 1.0)?;
    obj.props.string("psd", "gaussian")?;
    obj.props.float("B", 1.0)?;
    obj.props.float("C", 2.0)?;
    Ok(())
}

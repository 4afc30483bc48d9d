//! A glTF material ([`GltfMaterial`]) as a tree of plt's own BSDF plugins, built as if written in
//! the XML (`plt_xml::Object`s at the shape's `filename`), so the classical BSDFs, `plt check` and
//! `bdpt_plt`'s wave model all read it like any `<bsdf>`.
//!
//! | glTF | plt |
//! |---|---|
//! | dielectric part (metallic 0) | `roughplastic` (`ggx`, α = roughness², `intIOR` 1.5, `extIOR` 1, `diffuseReflectance` = base colour); `plastic` when roughness = 0 |
//! | metal part (metallic 1) | `roughconductor` (`ggx`, α = roughness², `material` `none`: a 100 % mirror, `specularReflectance` = base colour); `conductor` when roughness = 0 |
//! | 0 < metallic < 1, or a metallic texture | `blendbsdf` (`weight` = metallic) of the two |
//! | base colour | `baseColorFactor` × `baseColorTexture` (linear RGB; alpha ignored) |
//! | roughness, metallic | factor × the metallic-roughness texture's G, B |
//! | `KHR_materials_iridescence` on the metal | `thinfilm` (`thickness` in nm, `filmIOR` = `iridescenceIor`, `extIOR` 1) over a `roughconductor`/`conductor` of real index n = (1 + √F0)/(1 − √F0), κ = 0, F0 = `baseColorFactor` (clamped to 0.9999), × the base colour texture |
//! | `KHR_materials_iridescence` on the dielectric | `thinfilm` (the same film) over the `roughplastic`/`plastic`: the film on the varnish coat |
//! | thickness | `iridescenceThicknessMaximum`; with the thickness texture min + G (max − min) |
//! | `iridescenceFactor` (× its texture's R) < 1 | `blendbsdf` (`weight` = factor) of the bare and the filmed part (metal and dielectric alike) |
//! | `doubleSided` | `twosided` around the whole; else one-sided (black from behind) |
//!
//! glTF colours are at most 1; the generated plugins set `ensureEnergyConservation` false, as the
//! RGB upsampling of a saturated colour overshoots 1 by ~1e-4, which Mitsuba's rule would answer
//! with a warning and a 1 % darkening.
//!
//! Approximations: glTF's metal is a Schlick Fresnel towards white from F0 = base colour; here it is
//! the base colour times a perfect mirror (exact at normal incidence, no grazing brightening). Its
//! dielectric is a GGX specular layer with F0 = 0.04 over Lambert; `roughplastic` is that layer
//! (η = 1.5 gives F0 = 0.04) with Mitsuba's energy-conserving internal reflections. Under the film
//! the metal's index must be a spectrum: the film sits on a real-index reflector whose normal
//! incidence reflectance is F0 (the glTF viewer's own choice), with the base colour texture as a
//! factor. On the dielectric part the film replaces the coat's Fresnel term of the plastic
//! ([`plt_materials::bsdf::plastic_film`]: its specular lobe, and the light entering the diffuse base
//! reduced by what the film reflects), as glTF's own model puts the film on the specular layer over
//! the diffuse base. Single-sided materials are one-sided BSDFs (glTF would cull the back
//! faces); alpha, normal and occlusion textures and other extensions are not imported. Emission is
//! the shape's emitter ([`crate::gltf_shapes`]).

use crate::gltf_images::GltfImages;
use plt_geometry::shapes::gltf_material::{GltfIridescence, GltfMaterial};
use plt_materials::BuildCache;
use plt_xml::{Intent, Location, Object, ObjectKind, Result, SpectrumValue, Value};
use std::sync::Arc;

/// The `<bsdf>` object tree of material `m`.
pub fn material_bsdf(
    m: &GltfMaterial,
    images: &mut GltfImages,
    cache: &mut BuildCache,
) -> Result<Arc<Object>> {
    let b = Builder {
        m,
        what: &m.name,
        location: images.location.clone(),
    };
    b.bsdf(images, cache)
}

struct Builder<'m> {
    m: &'m GltfMaterial,
    what: &'m str,
    location: Location,
}

fn rgb(c: [f32; 3], intent: Intent) -> Value {
    Value::Spectrum(SpectrumValue::Rgb {
        rgb: c.map(|x| x as f64),
        srgb: false,
        intent,
    })
}

fn fl(v: f32) -> Value {
    Value::Float(v as f64)
}

fn s(v: &str) -> Value {
    Value::String(v.into())
}

/// glTF roughness → the GGX α (its square), floored where roughconductor would clamp it.
fn alpha_of(roughness: f32) -> f32 {
    (roughness * roughness).clamp(1e-4, 1.0)
}

impl Builder<'_> {
    fn node(&self, ty: &str, props: Vec<(&str, Value)>) -> Result<Arc<Object>> {
        Object::build(ObjectKind::Bsdf, ty, self.location.clone(), props)
    }

    fn bsdf(&self, images: &mut GltfImages, cache: &mut BuildCache) -> Result<Arc<Object>> {
        let m = self.m;
        let base = self.base_colour(images, cache, m.base_color[..3].try_into().unwrap())?;
        let smooth = m.roughness == 0.0;
        let alpha = self.alpha(images, cache)?;
        let k = m.metallic;
        let metal_weight = match &m.metallic_roughness_texture {
            _ if k <= 0.0 => None,
            Some(t) => {
                let f = images.bitmap(cache, t, &format!("metal({k})"), false, self.what, |p| {
                    [(p[2] * k).clamp(0.0, 1.0); 3]
                })?;
                Some(Value::Object(f))
            }
            None => Some(fl(k.min(1.0))),
        };
        let plastic = || -> Result<Arc<Object>> {
            let mut p = vec![
                ("ensureEnergyConservation", Value::Boolean(false)),
                ("intIOR", fl(1.5)),
                ("extIOR", fl(1.0)),
                ("diffuseReflectance", base.clone()),
            ];
            if !smooth {
                p.push(("distribution", s("ggx")));
                p.push(("alpha", alpha.clone()));
            }
            self.node(if smooth { "plastic" } else { "roughplastic" }, p)
        };
        let whole = match metal_weight {
            None => self.iridescent(images, cache, plastic()?)?,
            Some(Value::Float(w)) if w >= 1.0 => self.metal(images, cache, &base, &alpha)?,
            Some(w) => {
                let d = self.iridescent(images, cache, plastic()?)?;
                let metal = self.metal(images, cache, &base, &alpha)?;
                self.node(
                    "blendbsdf",
                    vec![
                        ("weight", w),
                        ("", Value::Object(d)),
                        ("", Value::Object(metal)),
                    ],
                )?
            }
        };
        if m.double_sided {
            self.node("twosided", vec![("", Value::Object(whole))])
        } else {
            Ok(whole)
        }
    }

    /// baseColorFactor × baseColorTexture, with `factor` in place of baseColorFactor.
    fn base_colour(
        &self,
        images: &mut GltfImages,
        cache: &mut BuildCache,
        factor: [f32; 3],
    ) -> Result<Value> {
        let Some(t) = &self.m.base_color_texture else {
            return Ok(rgb(factor, Intent::Reflectance));
        };
        let [r, g, b] = factor;
        let f = images.bitmap(
            cache,
            t,
            &format!("baseColor({r},{g},{b})"),
            true,
            self.what,
            |p| [p[0] * r, p[1] * g, p[2] * b],
        )?;
        Ok(Value::Object(f))
    }

    fn alpha(&self, images: &mut GltfImages, cache: &mut BuildCache) -> Result<Value> {
        let k = self.m.roughness;
        match &self.m.metallic_roughness_texture {
            Some(t) if k > 0.0 => {
                let f = images.bitmap(cache, t, &format!("alpha({k})"), false, self.what, |p| {
                    [alpha_of(p[1] * k); 3]
                })?;
                Ok(Value::Object(f))
            }
            _ => Ok(fl(alpha_of(k))),
        }
    }

    /// A `conductor` (`roughconductor` of α `alpha` unless the material is smooth) of `index`.
    fn conductor(
        &self,
        alpha: &Value,
        spec: Option<Value>,
        mut p: Vec<(&'static str, Value)>,
    ) -> Result<Arc<Object>> {
        let smooth = self.m.roughness == 0.0;
        p.extend(spec.map(|v| ("specularReflectance", v)));
        p.push(("ensureEnergyConservation", Value::Boolean(false)));
        if !smooth {
            p.push(("distribution", s("ggx")));
            p.push(("alpha", alpha.clone()));
        }
        self.node(
            if smooth {
                "conductor"
            } else {
                "roughconductor"
            },
            p,
        )
    }

    /// The metal part: bare, filmed, or their blend by the iridescence factor.
    fn metal(
        &self,
        images: &mut GltfImages,
        cache: &mut BuildCache,
        base: &Value,
        alpha: &Value,
    ) -> Result<Arc<Object>> {
        let bare = self.conductor(alpha, Some(base.clone()), vec![("material", s("none"))])?;
        let Some(ir) = self.m.iridescence.as_ref().filter(|ir| ir.factor > 0.0) else {
            return Ok(bare);
        };
        let substrate = self.filmed_metal(images, cache, alpha)?;
        let filmed = self.film(images, cache, ir, substrate)?;
        self.blend_film(images, cache, ir, bare, filmed)
    }

    /// The dielectric part `plastic` (a `plastic` or `roughplastic`), with the film on its coat when
    /// the material is iridescent: bare, filmed, or their blend by the iridescence factor.
    fn iridescent(
        &self,
        images: &mut GltfImages,
        cache: &mut BuildCache,
        plastic: Arc<Object>,
    ) -> Result<Arc<Object>> {
        let Some(ir) = self.m.iridescence.as_ref().filter(|ir| ir.factor > 0.0) else {
            return Ok(plastic);
        };
        let filmed = self.film(images, cache, ir, plastic.clone())?;
        self.blend_film(images, cache, ir, plastic, filmed)
    }

    /// `filmed` where the iridescence factor (× its texture's R) is 1, else its blend with `bare`.
    fn blend_film(
        &self,
        images: &mut GltfImages,
        cache: &mut BuildCache,
        ir: &GltfIridescence,
        bare: Arc<Object>,
        filmed: Arc<Object>,
    ) -> Result<Arc<Object>> {
        let weight = match &ir.texture {
            Some(t) => {
                let k = ir.factor;
                let f = images.bitmap(
                    cache,
                    t,
                    &format!("iridescence({k})"),
                    false,
                    self.what,
                    |p| [(p[0] * k).clamp(0.0, 1.0); 3],
                )?;
                Value::Object(f)
            }
            None if ir.factor >= 1.0 => return Ok(filmed),
            None => fl(ir.factor),
        };
        self.node(
            "blendbsdf",
            vec![
                ("weight", weight),
                ("", Value::Object(bare)),
                ("", Value::Object(filmed)),
            ],
        )
    }

    /// The metal under the film: a real index with F0 = the base colour factor.
    fn filmed_metal(
        &self,
        images: &mut GltfImages,
        cache: &mut BuildCache,
        alpha: &Value,
    ) -> Result<Arc<Object>> {
        let f0: [f32; 3] = self.m.base_color[..3].try_into().unwrap();
        let n = f0.map(|f| {
            let r = f.clamp(0.0, 0.9999).sqrt();
            (1.0 + r) / (1.0 - r)
        });
        // the texture's colour as a factor (the factor is in the index)
        let spec = match self.m.base_color_texture {
            Some(_) => Some(self.base_colour(images, cache, [1.0; 3])?),
            None => None,
        };
        self.conductor(
            alpha,
            spec,
            vec![
                ("eta", rgb(n, Intent::Unbounded)),
                ("k", fl(0.0)),
                ("extEta", fl(1.0)),
            ],
        )
    }

    /// `thinfilm` of the material's iridescence over `substrate`.
    fn film(
        &self,
        images: &mut GltfImages,
        cache: &mut BuildCache,
        ir: &GltfIridescence,
        substrate: Arc<Object>,
    ) -> Result<Arc<Object>> {
        let (lo, hi) = (ir.thickness_min_nm, ir.thickness_max_nm);
        let thickness = match &ir.thickness_texture {
            Some(t) => {
                let f = images.bitmap(
                    cache,
                    t,
                    &format!("thickness({lo},{hi})"),
                    false,
                    self.what,
                    |p| [lo + p[1] * (hi - lo); 3],
                )?;
                Value::Object(f)
            }
            None => fl(hi),
        };
        self.node(
            "thinfilm",
            vec![
                ("thickness", thickness),
                ("filmIOR", fl(ir.ior)),
                ("extIOR", fl(1.0)),
                ("", Value::Object(substrate)),
            ],
        )
    }
}

//! The materials of a glTF file as plain data (no BSDFs here: `plt-render` builds them): the
//! `pbrMetallicRoughness` model, `doubleSided`, the emission, `KHR_materials_iridescence`, and where
//! each texture's image is (a file beside the glTF file, a data URI, a `.glb` buffer view).
//!
//! Values are the glTF spec's, with its defaults, factors clamped to their range [0, 1]: base colour (linear RGB; alpha is read but not
//! used), metallic and roughness factors, the metallic-roughness texture (B = metal, G = roughness),
//! iridescence factor (default 0) with its texture (R), film index (1.3), thickness range in nm
//! (100–400) with its texture (G interpolates minimum → maximum; without one the thickness is the
//! maximum).

use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A texture slot: which image, how it wraps, which texture coordinate set.
#[derive(Clone, Debug, PartialEq)]
pub struct GltfTexture {
    /// Index into [`super::gltf::GltfParts::images`].
    pub image: usize,
    /// `wrapS`, `wrapT` as `bitmap` wrap modes: `repeat`, `clamp`, `mirror`.
    pub wrap: [&'static str; 2],
    /// `texCoord`: only set 0 is loaded (others are read as set 0, with a warning by the renderer).
    pub tex_coord: u32,
}

/// `KHR_materials_iridescence`.
#[derive(Clone, Debug, PartialEq)]
pub struct GltfIridescence {
    pub factor: f32,
    /// R channel × `factor`.
    pub texture: Option<GltfTexture>,
    pub ior: f32,
    pub thickness_min_nm: f32,
    pub thickness_max_nm: f32,
    /// G channel: `min + G (max − min)`; without it the thickness is `max`.
    pub thickness_texture: Option<GltfTexture>,
}

/// One glTF material.
#[derive(Clone, Debug, PartialEq)]
pub struct GltfMaterial {
    /// The material's name, else `material <index>`.
    pub name: String,
    pub base_color: [f32; 4],
    pub base_color_texture: Option<GltfTexture>,
    pub metallic: f32,
    pub roughness: f32,
    /// B = metal, G = roughness (each × its factor).
    pub metallic_roughness_texture: Option<GltfTexture>,
    pub double_sided: bool,
    /// `emissiveFactor` × `KHR_materials_emissive_strength` (linear RGB).
    pub emissive: [f32; 3],
    pub emissive_texture: Option<GltfTexture>,
    pub iridescence: Option<GltfIridescence>,
}

/// Where an image's encoded bytes are.
#[derive(Clone, Debug)]
pub enum GltfImage {
    /// A file (a relative URI resolved against the glTF file's directory).
    File(PathBuf),
    /// A data URI or `.glb` buffer view, already in memory; `what` says which for messages.
    Embedded { bytes: Arc<[u8]>, what: String },
}

/// The extensions this loader reads; others are ignored with a warning.
pub const SUPPORTED_EXTENSIONS: &[&str] = &[
    "KHR_materials_iridescence",
    "KHR_materials_emissive_strength",
];

/// A warning naming the extensions the file uses that are ignored, if any.
pub fn unsupported_extensions(doc: &gltf::Document) -> Option<String> {
    let ignored: Vec<&str> = doc
        .extensions_used()
        .filter(|e| !SUPPORTED_EXTENSIONS.contains(e))
        .collect();
    (!ignored.is_empty()).then(|| {
        format!(
            "glTF extensions ignored (not supported): {}",
            ignored.join(", ")
        )
    })
}

/// The materials and the images of a document whose buffers are `buffers`.
pub fn read(
    doc: &gltf::Document,
    buffers: &[gltf::buffer::Data],
    path: &Path,
) -> Result<(Vec<GltfMaterial>, Vec<GltfImage>), String> {
    let materials = doc
        .materials()
        .map(|m| material(doc, &m))
        .collect::<Result<Vec<_>, _>>()?;
    let base = path.parent().unwrap_or(Path::new(""));
    let images = doc
        .images()
        .map(|img| image(&img, buffers, base))
        .collect::<Result<Vec<_>, _>>()?;
    Ok((materials, images))
}

fn material(doc: &gltf::Document, m: &gltf::Material) -> Result<GltfMaterial, String> {
    let index = m.index().unwrap_or(0);
    let name = match m.name() {
        Some(n) if !n.is_empty() => format!("material {index} (\"{n}\")"),
        _ => format!("material {index}"),
    };
    let pbr = m.pbr_metallic_roughness();
    let strength = m.emissive_strength().unwrap_or(1.0);
    let iridescence = match m.extension_value("KHR_materials_iridescence") {
        Some(v) => Some(iridescence(doc, v).map_err(|e| format!("{name}: {e}"))?),
        None => None,
    };
    Ok(GltfMaterial {
        base_color: pbr.base_color_factor().map(unit),
        base_color_texture: pbr
            .base_color_texture()
            .map(|t| texture(&t.texture(), t.tex_coord())),
        metallic: unit(pbr.metallic_factor()),
        roughness: unit(pbr.roughness_factor()),
        metallic_roughness_texture: pbr
            .metallic_roughness_texture()
            .map(|t| texture(&t.texture(), t.tex_coord())),
        double_sided: m.double_sided(),
        emissive: m.emissive_factor().map(|c| c * strength).map(|c| {
            if c.is_finite() {
                c.max(0.0)
            } else {
                0.0
            }
        }),
        emissive_texture: m
            .emissive_texture()
            .map(|t| texture(&t.texture(), t.tex_coord())),
        iridescence,
        name,
    })
}

/// A factor in the spec's range [0, 1] (NaN: 0): a file outside it cannot make a BSDF gain energy.
fn unit(x: f32) -> f32 {
    if x.is_nan() {
        0.0
    } else {
        x.clamp(0.0, 1.0)
    }
}

fn texture(t: &gltf::Texture, tex_coord: u32) -> GltfTexture {
    use gltf::texture::WrappingMode as W;
    let wrap = |w: W| match w {
        W::ClampToEdge => "clamp",
        W::MirroredRepeat => "mirror",
        W::Repeat => "repeat",
    };
    let s = t.sampler();
    GltfTexture {
        image: t.source().index(),
        wrap: [wrap(s.wrap_s()), wrap(s.wrap_t())],
        tex_coord,
    }
}

/// `KHR_materials_iridescence` from its JSON object.
fn iridescence(doc: &gltf::Document, v: &gltf::json::Value) -> Result<GltfIridescence, String> {
    let num = |key: &str, default: f32| -> Result<f32, String> {
        match v.get(key) {
            None => Ok(default),
            Some(x) => x
                .as_f64()
                .map(|x| x as f32)
                .filter(|x| x.is_finite() && *x >= 0.0)
                .ok_or_else(|| {
                    format!("KHR_materials_iridescence: {key} must be a number ≥ 0, got {x}")
                }),
        }
    };
    let tex = |key: &str| -> Result<Option<GltfTexture>, String> {
        let Some(info) = v.get(key) else {
            return Ok(None);
        };
        let index = info.get("index").and_then(|i| i.as_u64());
        let t = index
            .and_then(|i| doc.textures().nth(i as usize))
            .ok_or_else(|| {
                format!("KHR_materials_iridescence: {key} names no texture of the file ({info})")
            })?;
        let tex_coord = info.get("texCoord").and_then(|c| c.as_u64()).unwrap_or(0);
        Ok(Some(texture(&t, tex_coord as u32)))
    };
    let ior = num("iridescenceIor", 1.3)?;
    if ior < 1.0 {
        return Err(format!(
            "KHR_materials_iridescence: iridescenceIor must be ≥ 1, got {ior}"
        ));
    }
    Ok(GltfIridescence {
        factor: num("iridescenceFactor", 0.0)?.min(1.0),
        texture: tex("iridescenceTexture")?,
        ior,
        thickness_min_nm: num("iridescenceThicknessMinimum", 100.0)?,
        thickness_max_nm: num("iridescenceThicknessMaximum", 400.0)?,
        thickness_texture: tex("iridescenceThicknessTexture")?,
    })
}

fn image(
    img: &gltf::Image,
    buffers: &[gltf::buffer::Data],
    base: &Path,
) -> Result<GltfImage, String> {
    let i = img.index();
    match img.source() {
        gltf::image::Source::View { view, mime_type } => {
            let data = buffers
                .get(view.buffer().index())
                .map(|b| &b.0[..])
                .and_then(|b| b.get(view.offset()..view.offset() + view.length()))
                .ok_or_else(|| format!("image {i}: its buffer view lies outside the buffer"))?;
            Ok(GltfImage::Embedded {
                bytes: data.into(),
                what: format!("image {i} (embedded, {mime_type})"),
            })
        }
        gltf::image::Source::Uri { uri, .. } if uri.starts_with("data:") => {
            let data = gltf::buffer::Data::from_source(gltf::buffer::Source::Uri(uri), None)
                .map_err(|e| format!("image {i}: invalid data URI: {e}"))?;
            let mime = uri[5..].split([';', ',']).next().unwrap_or("");
            Ok(GltfImage::Embedded {
                bytes: data.0.into(),
                what: format!("image {i} (data URI, {mime})"),
            })
        }
        gltf::image::Source::Uri { uri, .. } => {
            let rel = uri
                .strip_prefix("file://")
                .or_else(|| uri.strip_prefix("file:"))
                .unwrap_or(uri);
            if rel.contains(':') && !Path::new(rel).is_absolute() && !uri.starts_with("file:") {
                return Err(format!("image {i}: unsupported URI scheme in \"{uri}\""));
            }
            Ok(GltfImage::File(base.join(percent_decode(rel))))
        }
    }
}

/// Decodes `%xx` escapes of a URI (glTF URIs are RFC 3986).
fn percent_decode(s: &str) -> String {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        let hex = |c: u8| (c as char).to_digit(16);
        if b[i] == b'%' && i + 2 < b.len() {
            if let (Some(h), Some(l)) = (hex(b[i + 1]), hex(b[i + 2])) {
                out.push((h * 16 + l) as u8);
                i += 3;
                continue;
            }
        }
        out.push(b[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

//! The images of a glTF file's materials as `bitmap` textures: each texture slot becomes an image
//! computed from the file's image (the slot's factor applied, a channel picked, roughness squared,
//! …), registered in the [`BuildCache`] under a name of its own, and a `<texture type="bitmap">`
//! object naming it — so the BSDFs and the wave model read it as any bitmap.
//!
//! Colour images (base colour) are decoded from sRGB to linear, data images (metal-roughness,
//! iridescence, thickness) are read as stored, as the glTF spec says. An image is decoded once per
//! (image, transfer); images are files beside the glTF file or embedded (data URI, `.glb` view).

use plt_geometry::shapes::gltf::GltfParts;
use plt_geometry::shapes::gltf_material::{GltfImage, GltfTexture};
use plt_image::Image;
use plt_materials::texture::bitmap::BitmapSettings;
use plt_materials::BuildCache;
use plt_xml::{Error, Location, Object, ObjectKind, Result, Value};
use std::collections::HashMap;
use std::sync::Arc;

/// The images of one glTF file, decoded on demand.
pub struct GltfImages<'a> {
    pub parts: &'a GltfParts,
    /// The XML location of the shape's `filename` (where every error points).
    pub location: Location,
    decoded: HashMap<(usize, bool), Arc<Image>>,
}

impl<'a> GltfImages<'a> {
    pub fn new(parts: &'a GltfParts, location: Location) -> Self {
        GltfImages {
            parts,
            location,
            decoded: HashMap::new(),
        }
    }

    /// An error at the shape's `filename`, naming the glTF file and `what` (a material).
    pub fn error(&self, what: &str, message: impl std::fmt::Display) -> Error {
        Error::at(
            &self.location,
            format!("{}: {what}: {message}", self.parts.path.display()),
        )
    }

    /// Image `index` as linear values (`srgb`: decoded from sRGB; else as stored).
    fn decoded(&mut self, index: usize, srgb: bool, what: &str) -> Result<Arc<Image>> {
        if let Some(img) = self.decoded.get(&(index, srgb)) {
            return Ok(img.clone());
        }
        let img = match self.parts.images.get(index) {
            None => return Err(self.error(what, format!("texture image {index} does not exist"))),
            Some(GltfImage::File(path)) => {
                let bytes = std::fs::read(path).map_err(|e| {
                    self.error(
                        what,
                        format!("cannot read the texture file {}: {e}", path.display()),
                    )
                })?;
                plt_image::read_image_bytes(&bytes, &path.display().to_string(), srgb)
            }
            Some(GltfImage::Embedded { bytes, what: name }) => {
                plt_image::read_image_bytes(bytes, name, srgb)
            }
        }
        .map_err(|e| self.error(what, format!("{e:#}")))?;
        let img = Arc::new(img);
        self.decoded.insert((index, srgb), img.clone());
        Ok(img)
    }

    /// A `bitmap` texture object reading `tex`'s image mapped texel by texel: `map` takes the
    /// texel's channels (RGB or RGBA, linear per `srgb`) and returns the texture's RGB. `slot` names
    /// the computed image: it must say everything `map` depends on (its factors).
    pub fn bitmap(
        &mut self,
        cache: &mut BuildCache,
        tex: &GltfTexture,
        slot: &str,
        srgb: bool,
        what: &str,
        map: impl Fn(&[f32]) -> [f32; 3],
    ) -> Result<Arc<Object>> {
        if tex.tex_coord != 0 {
            cache.warn(format!(
                "{}: {}: {what}: {slot} uses TEXCOORD_{}; only TEXCOORD_0 is loaded, and used instead",
                self.location,
                self.parts.path.display(),
                tex.tex_coord
            ));
        }
        let name = format!("{}#image{}.{slot}", self.parts.path.display(), tex.image);
        let loc = self.location.clone();
        let obj = Object::build(
            ObjectKind::Texture,
            "bitmap",
            loc.clone(),
            [
                ("filename", Value::String(name)),
                ("wrapModeU", Value::String(tex.wrap[0].into())),
                ("wrapModeV", Value::String(tex.wrap[1].into())),
            ],
        )?;
        // the path the bitmap resolves its filename to is where the image must be registered
        let path = BitmapSettings::from_object(&obj)?.path;
        if !cache.has_memory_image(&path) {
            let src = self.decoded(tex.image, srgb, what)?;
            let c = src.channels;
            let data = src.data.chunks_exact(c).flat_map(&map).collect();
            let img = Image {
                width: src.width,
                height: src.height,
                channels: 3,
                data,
            };
            cache.insert_memory_image(path, Arc::new(img));
        }
        Ok(obj)
    }
}

//! [`BuildCache`]: shares what several scene objects reference.
//!
//! A `<ref>` resolves to the same `Arc<Object>` as its target, so BSDFs and textures are cached
//! by the object's address: a material used by 100 shapes is built once, and its image is read
//! once. Images are also cached by (path, gamma, upsampling), so two `bitmap`s naming one file
//! share its texels.

use crate::bsdf::rough_transmittance::{Part, RoughTransmittance};
use crate::bsdf::Bsdf;
use crate::microfacet::MicrofacetType;
use crate::texture::bitmap::{apply_gamma, load_image_linear, BitmapSettings, WrapMode};
use crate::texture::{MipMap, Texture};
use plt_image::Image;
use plt_xml::{Location, Result};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// What decides a MIP map's texels: file, gamma, channel, wrap modes (they decide the
/// downsampling's borders) and whether levels above 0 are needed.
type MipKey = (PathBuf, u32, Option<usize>, WrapMode, WrapMode, bool);

/// Build-time cache; create one per scene build and pass it to every constructor. It keys
/// objects by address, so it must not outlive the scene tree it was used with (a dropped
/// object's address may be reused by a new one).
#[derive(Default)]
pub struct BuildCache {
    pub(crate) bsdfs: HashMap<usize, Bsdf>,
    pub(crate) textures: HashMap<usize, Texture>,
    mipmaps: HashMap<MipKey, Arc<MipMap>>,
    rgb_images: HashMap<(PathBuf, u32), Arc<Image>>,
    /// Images made in memory (textures embedded in, or derived from, a glTF file), by the path a
    /// `bitmap`'s `filename` resolves to.
    memory_images: HashMap<PathBuf, Arc<Image>>,
    rough_transmittance: HashMap<(Part, MicrofacetType, [u32; 3]), Arc<RoughTransmittance>>,
    warnings: Vec<String>,
    /// Scattered-reflectance tables of wave dielectrics, by the bits of (interior, exterior) index.
    pub(crate) reflectance_tables:
        HashMap<(u64, u64), Arc<[crate::wave::gaussian::ReflectanceTable; 2]>>,
    footprints: bool,
    pub(crate) vertex_colors: bool,
}

impl BuildCache {
    pub fn new() -> Self {
        Self::default()
    }

    /// The MIP map of a `bitmap`, built once per (file, gamma, channel, wrap modes, pyramid) and
    /// shared by every texture that names it. A pyramid serves nearest and bilinear lookups too,
    /// so an existing one is reused for them. Errors name the `filename` property.
    pub fn mipmap(&mut self, s: &BitmapSettings) -> Result<Arc<MipMap>> {
        let pyramid = s.filter.uses_pyramid();
        let key = |p: bool| -> MipKey {
            (
                s.path.clone(),
                s.gamma.to_bits(),
                s.channel,
                s.wrap_u,
                s.wrap_v,
                p,
            )
        };
        self.footprints |= pyramid;
        if let Some(m) = self.mipmaps.get(&key(true)) {
            return Ok(m.clone());
        }
        if let Some(m) = self.mipmaps.get(&key(pyramid)) {
            return Ok(m.clone());
        }
        self.footprints |= pyramid;
        let img = self.load_linear(&s.path, s.gamma, &s.location)?;
        let m = Arc::new(MipMap::new(s.level0(&img)?, s.wrap_u, s.wrap_v, pyramid));
        self.mipmaps.insert(key(pyramid), m.clone());
        Ok(m)
    }

    /// True when a texture built so far filters over a pixel footprint (`ewa`, `trilinear`): the
    /// integrators then carry ray differentials.
    pub fn uses_footprints(&self) -> bool {
        self.footprints
    }

    /// True when a `vertexcolors` texture was built.
    pub fn uses_vertex_colors(&self) -> bool {
        self.vertex_colors
    }

    /// Total bytes of the MIP maps built so far.
    pub fn mipmap_bytes(&self) -> usize {
        self.mipmaps.values().map(|m| m.bytes()).sum()
    }

    /// An image file as linear RGB(A) (bump and normal maps, textured roughness), read once per
    /// (path, gamma).
    pub fn rgb_image(&mut self, path: &Path, gamma: f32, loc: &Location) -> Result<Arc<Image>> {
        let key = (path.to_path_buf(), gamma.to_bits());
        if let Some(img) = self.rgb_images.get(&key) {
            return Ok(img.clone());
        }
        let img = Arc::new(self.load_linear(path, gamma, loc)?);
        self.rgb_images.insert(key, img.clone());
        Ok(img)
    }

    /// Makes a linear image made in memory readable by any `bitmap` (or other image parameter) whose
    /// filename resolves to `path`, in place of a file: how textures embedded in a glTF file, or
    /// computed from its images, reach the texture plugins. Its values are linear, as an EXR's
    /// (`gamma` overrides treat them so). Registering a path again replaces the image.
    pub fn insert_memory_image(&mut self, path: PathBuf, image: Arc<Image>) {
        self.memory_images.insert(path, image);
    }

    /// True when an image was registered under `path` by [`Self::insert_memory_image`].
    pub fn has_memory_image(&self, path: &Path) -> bool {
        self.memory_images.contains_key(path)
    }

    /// An image as linear RGB(A): a registered in-memory one, else the file.
    fn load_linear(&self, path: &Path, gamma: f32, loc: &Location) -> Result<Image> {
        match self.memory_images.get(path) {
            Some(img) => {
                let mut img = (**img).clone();
                apply_gamma(&mut img, gamma, true);
                Ok(img)
            }
            None => load_image_linear(path, gamma, loc),
        }
    }

    /// The rough-interface transmittance table for (distribution, relative index, roughness
    /// range), computed once per scene (see [`RoughTransmittance`]).
    pub fn rough_transmittance(
        &mut self,
        part: Part,
        kind: MicrofacetType,
        eta: f32,
        alpha_min: f32,
        alpha_max: f32,
    ) -> Arc<RoughTransmittance> {
        let key = (
            part,
            kind,
            [eta.to_bits(), alpha_min.to_bits(), alpha_max.to_bits()],
        );
        self.rough_transmittance
            .entry(key)
            .or_insert_with(|| {
                Arc::new(RoughTransmittance::part(
                    part,
                    kind,
                    eta,
                    (alpha_min, alpha_max),
                    true,
                ))
            })
            .clone()
    }

    /// Records a build-time warning (a plugin that adjusted its parameters, as Mitsuba warns).
    pub fn warn(&mut self, message: String) {
        self.warnings.push(message);
    }

    /// The warnings recorded so far, emptying the list.
    pub fn take_warnings(&mut self) -> Vec<String> {
        std::mem::take(&mut self.warnings)
    }

    /// Number of distinct BSDFs built so far.
    pub fn num_bsdfs(&self) -> usize {
        self.bsdfs.len()
    }
}

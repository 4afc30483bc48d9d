//! [`BuildCache`]: shares what several scene objects reference.
//!
//! A `<ref>` resolves to the same `Arc<Object>` as its target, so BSDFs and textures are cached
//! by the object's address: a material used by 100 shapes is built once, and its image is read
//! once. Images are also cached by (path, gamma, upsampling), so two `bitmap`s naming one file
//! share its texels.

use crate::bsdf::Bsdf;
use crate::texture::{bitmap::load_image_linear, SpectralImage, Texture};
use plt_xml::{Location, Result};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Build-time cache; create one per scene build and pass it to every constructor. It keys
/// objects by address, so it must not outlive the scene tree it was used with (a dropped
/// object's address may be reused by a new one).
#[derive(Default)]
pub struct BuildCache {
    pub(crate) bsdfs: HashMap<usize, Bsdf>,
    pub(crate) textures: HashMap<usize, Texture>,
    images: HashMap<(PathBuf, u32, bool), Arc<SpectralImage>>,
}

impl BuildCache {
    pub fn new() -> Self {
        Self::default()
    }

    /// An image file as texel spectra (albedo upsampling when `albedo`, else unbounded), read
    /// once per (path, gamma, albedo). Errors name `loc` (the `filename` property).
    pub fn spectral_image(
        &mut self,
        path: &Path,
        gamma: f32,
        albedo: bool,
        loc: &Location,
    ) -> Result<Arc<SpectralImage>> {
        let key = (path.to_path_buf(), gamma.to_bits(), albedo);
        if let Some(img) = self.images.get(&key) {
            return Ok(img.clone());
        }
        let img = Arc::new(SpectralImage::from_image(
            &load_image_linear(path, gamma, loc)?,
            albedo,
        ));
        self.images.insert(key, img.clone());
        Ok(img)
    }

    /// Number of distinct BSDFs built so far.
    pub fn num_bsdfs(&self) -> usize {
        self.bsdfs.len()
    }
}

//! [`BuildCache`]: shares what several scene objects reference.
//!
//! A `<ref>` resolves to the same `Arc<Object>` as its target, so BSDFs and textures are cached
//! by the object's address: a material used by 100 shapes is built once, and its image is read
//! once. Images are also cached by (path, gamma, upsampling), so two `bitmap`s naming one file
//! share its texels.

use crate::bsdf::rough_transmittance::RoughTransmittance;
use crate::bsdf::Bsdf;
use crate::microfacet::MicrofacetType;
use crate::texture::{bitmap::load_image_linear, SpectralImage, Texture};
use plt_image::Image;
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
    rgb_images: HashMap<(PathBuf, u32), Arc<Image>>,
    rough_transmittance: HashMap<(MicrofacetType, [u32; 3]), Arc<RoughTransmittance>>,
    warnings: Vec<String>,
    /// Scattered-reflectance tables of wave dielectrics, by the bits of (interior, exterior) index.
    pub(crate) reflectance_tables:
        HashMap<(u64, u64), Arc<[crate::wave::gaussian::ReflectanceTable; 2]>>,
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

    /// An image file as linear RGB(A) (bump and normal maps, textured roughness), read once per
    /// (path, gamma).
    pub fn rgb_image(&mut self, path: &Path, gamma: f32, loc: &Location) -> Result<Arc<Image>> {
        let key = (path.to_path_buf(), gamma.to_bits());
        if let Some(img) = self.rgb_images.get(&key) {
            return Ok(img.clone());
        }
        let img = Arc::new(load_image_linear(path, gamma, loc)?);
        self.rgb_images.insert(key, img.clone());
        Ok(img)
    }

    /// The rough-interface transmittance table for (distribution, relative index, roughness
    /// range), computed once per scene (see [`RoughTransmittance`]).
    pub fn rough_transmittance(
        &mut self,
        kind: MicrofacetType,
        eta: f32,
        alpha_min: f32,
        alpha_max: f32,
    ) -> Arc<RoughTransmittance> {
        let key = (
            kind,
            [eta.to_bits(), alpha_min.to_bits(), alpha_max.to_bits()],
        );
        self.rough_transmittance
            .entry(key)
            .or_insert_with(|| {
                Arc::new(RoughTransmittance::new(
                    kind, eta, alpha_min, alpha_max, true,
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

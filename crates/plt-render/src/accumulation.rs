//! The running state of a render: unnormalised, filter-weighted sums and their weights (the
//! [`ImageBlock`] of the whole crop window), the splat film's unnormalised sums (bdpt's light
//! image, divided by the sample count only when developed), and which sample indices of which seed
//! went into them.
//!
//! That is exactly what is needed to continue a render ([`crate::render::render_resumable`]) or to
//! combine independent renders ([`Accumulation::merge`]): sums and weights add, splat sums add and
//! the sample counts add, so a merge of renders with distinct seeds develops to the image one render
//! with all their samples would give (for any reconstruction filter). [`crate::checkpoint`] stores
//! it in an EXR file.

use crate::films::{ImageBlock, SplatFilm};
use crate::rfilters::RFilter;
use anyhow::{bail, Result};
use plt_image::Image;
use plt_spectrum::xyz_to_linear_srgb;

/// Sample indices `start..end` of the sequence of seed `seed` (see
/// [`PixelSampler::new`](crate::sampler::PixelSampler::new)) in blocks of `block` samples.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SampleRange {
    pub seed: u64,
    pub block: u32,
    pub start: u32,
    pub end: u32,
}

impl SampleRange {
    pub fn spp(&self) -> u64 {
        (self.end - self.start) as u64
    }
}

/// Sums, weights and sample ranges of a crop window (see the module doc).
#[derive(Clone, Debug, PartialEq)]
pub struct Accumulation {
    /// Σ w and Σ w·v (XYZ) per pixel, main image and layers.
    pub film: ImageBlock,
    /// Unnormalised splat sums; 0×0 when the integrator does not splat.
    pub splats: SplatFilm,
    /// The integrator's extra layers (names of layers 1…).
    pub names: Vec<String>,
    /// One range per seed, seeds distinct.
    pub ranges: Vec<SampleRange>,
}

impl Accumulation {
    /// Samples per pixel in the sums.
    pub fn spp(&self) -> u64 {
        self.ranges.iter().map(SampleRange::spp).sum()
    }

    pub fn width(&self) -> u32 {
        self.film.width
    }

    pub fn height(&self) -> u32 {
        self.film.height
    }

    /// Whether the sums include a splat film.
    pub fn splatting(&self) -> bool {
        self.splats.width > 0
    }

    /// Image `layer` (0 = main) developed to XYZ: Σ w·v / Σ w plus the splat sums / spp.
    pub fn develop_xyz(&self, layer: usize) -> Vec<[f32; 3]> {
        let mut pix = self.film.develop(layer);
        if self.splatting() {
            let scale = 1.0 / self.spp().max(1) as f32;
            for (a, b) in pix.iter_mut().zip(self.splats.develop(layer, scale)) {
                a[0] += b[0];
                a[1] += b[1];
                a[2] += b[2];
            }
        }
        pix
    }

    /// Image `layer` (0 = main) developed to linear sRGB: Σ w·v / Σ w plus the splat sums / spp.
    pub fn develop(&self, layer: usize) -> Image {
        let pix = self.develop_xyz(layer);
        let mut data = Vec::with_capacity(pix.len() * 3);
        for a in &pix {
            data.extend_from_slice(&xyz_to_linear_srgb(*a));
        }
        Image {
            width: self.film.width as usize,
            height: self.film.height as usize,
            channels: 3,
            data,
        }
    }

    /// The developed alpha (pixel coverage), row-major.
    pub fn develop_alpha(&self) -> Vec<f32> {
        self.film.develop_alpha()
    }

    /// The main image and every named layer, developed.
    pub fn develop_all(&self) -> (Image, Vec<(String, Image)>) {
        let layers = self
            .names
            .iter()
            .enumerate()
            .map(|(i, n)| (n.clone(), self.develop(1 + i)))
            .collect();
        (self.develop(0), layers)
    }

    /// Adds `other` (an independent render of the same scene and settings) into `self`. Refused when
    /// the sizes, layers or splat films differ, or when a seed occurs in both (the same seed's samples
    /// would be counted twice, or be correlated).
    pub fn merge(&mut self, other: &Accumulation) -> Result<()> {
        if (self.width(), self.height()) != (other.width(), other.height()) {
            bail!(
                "the images differ in size: {}x{} and {}x{}",
                self.width(),
                self.height(),
                other.width(),
                other.height()
            );
        }
        if self.names != other.names || self.splatting() != other.splatting() {
            bail!(
                "the images have different layers ({:?}, splat film {}) and ({:?}, splat film {})",
                self.names,
                self.splatting(),
                other.names,
                other.splatting()
            );
        }
        for r in &other.ranges {
            if self.ranges.iter().any(|s| s.seed == r.seed) {
                bail!(
                    "both contain samples of seed {}: merged renders need distinct seeds (--seed)",
                    r.seed
                );
            }
        }
        self.film.merge(&other.film);
        if self.splatting() {
            self.splats.add(&other.splats);
        }
        self.ranges.extend_from_slice(&other.ranges);
        Ok(())
    }

    /// An empty accumulation of a `width`×`height` window (with a splat film when `splatting`).
    pub fn empty(
        width: u32,
        height: u32,
        names: Vec<String>,
        splatting: bool,
        filter: &RFilter,
        range: SampleRange,
    ) -> Self {
        let nl = names.len();
        let (sw, sh) = if splatting { (width, height) } else { (0, 0) };
        Accumulation {
            film: ImageBlock::new(0, 0, width, height, nl),
            splats: SplatFilm::new(sw, sh, nl, filter),
            names,
            ranges: vec![range],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::films::Splat;
    use crate::rfilters::Gaussian;
    use glam::Vec2;

    fn acc(seed: u64, value: f32, splat: f32) -> Accumulation {
        let f = RFilter::Gaussian(Gaussian::new(0.5));
        let range = SampleRange {
            seed,
            block: 4,
            start: 0,
            end: 4,
        };
        let mut a = Accumulation::empty(6, 5, vec![], true, &f, range);
        for k in 0..30 {
            let p = Vec2::new((k % 6) as f32 + 0.4, (k / 6) as f32 + 0.6);
            a.film.splat(&f, p, &[[value; 3]], 1.0);
        }
        a.splats.apply(
            &f,
            &[vec![Splat {
                pos: Vec2::new(3.0, 2.5),
                xyz: [splat; 3],
                layer: 0,
            }]],
        );
        a
    }

    /// Merging adds weights and sums, so the filtered part develops to the weighted mean of both
    /// renders, and the splat part to the total splat over the total sample count.
    #[test]
    fn merge_adds_sums_weights_and_samples() {
        let (a, b) = (acc(1, 1.0, 8.0), acc(2, 3.0, 0.0));
        let mut m = a.clone();
        m.merge(&b).unwrap();
        assert_eq!(m.spp(), 8);
        let (ia, ib, im) = (a.film.develop(0), b.film.develop(0), m.film.develop(0));
        for ((x, y), z) in ia.iter().zip(&ib).zip(&im) {
            // equal weights per pixel in both: the mean
            assert!((z[1] - 0.5 * (x[1] + y[1])).abs() < 1e-5, "{z:?}");
        }
        let (sa, sm) = (
            a.splats.develop(0, 1.0 / 4.0),
            m.splats.develop(0, 1.0 / 8.0),
        );
        for (x, z) in sa.iter().zip(&sm) {
            assert!((z[0] - 0.5 * x[0]).abs() < 1e-6);
        }
        // the same seed twice is refused, and so is another size
        let e = m.merge(&acc(2, 1.0, 1.0)).unwrap_err().to_string();
        assert!(e.contains("seed 2"), "{e}");
        let f = RFilter::Gaussian(Gaussian::new(0.5));
        let other = Accumulation::empty(
            5,
            5,
            vec![],
            true,
            &f,
            SampleRange {
                seed: 9,
                block: 1,
                start: 0,
                end: 1,
            },
        );
        assert!(m.merge(&other).unwrap_err().to_string().contains("size"));
        assert_eq!(m.spp(), 8, "a refused merge changes nothing");
    }
}

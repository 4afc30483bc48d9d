//! An image block: a rectangle of pixels accumulating filter-weighted sample values (Mitsuba 0.6's
//! `ImageBlock`).
//!
//! Each pixel holds Σ wᵢ, Σ wᵢ·αᵢ (αᵢ = 1 when the sample's camera ray hit geometry, else 0:
//! the coverage that `pixelFormat` `rgba` writes as alpha) and, for the main image and each extra
//! layer, Σ wᵢ·vᵢ of an XYZ value; the developed value is their ratio. A sample at film position p (pixels) contributes to every
//! pixel whose centre c = (i + ½, j + ½) satisfies |c − p| < radius on both axes, with weight
//! `filter.eval(c − p)`. Layers (bdpt's per-strategy images) share the main image's weights: a
//! camera sample adds its value to every layer, 0 where it has nothing.

use super::round::{ceil_i32, floor_i32};
use crate::rfilters::{FilterProfile, RFilter};
use glam::Vec2;

/// The largest filter footprint per axis (lanczos with 16 lobes: 2·16 + 1 pixels).
const MAX_FOOTPRINT: usize = 34;

#[derive(Clone, Debug, PartialEq)]
pub struct ImageBlock {
    /// Top-left pixel of the block in crop-window coordinates (negative for padding).
    pub x0: i32,
    pub y0: i32,
    pub width: u32,
    pub height: u32,
    /// Extra layers besides the main image.
    pub layers: usize,
    /// Per pixel: the weight, the weighted alpha, then 3 values per image (main first).
    data: Vec<f32>,
}

/// Floats per pixel of a block without extra layers.
const PIXEL: usize = stride(0);

/// Floats per pixel of a block with `layers` extra layers: Σ w, Σ w·α, then 3 per image.
pub const fn stride(layers: usize) -> usize {
    2 + 3 * (1 + layers)
}

impl ImageBlock {
    pub fn new(x0: i32, y0: i32, width: u32, height: u32, layers: usize) -> Self {
        let stride = stride(layers);
        ImageBlock {
            x0,
            y0,
            width,
            height,
            layers,
            data: vec![0.0; width as usize * height as usize * stride],
        }
    }

    #[inline]
    fn stride(&self) -> usize {
        stride(self.layers)
    }

    /// The block that receives every splat of samples taken inside the pixel rectangle
    /// (`x0`, `y0`, `width`, `height`): the rectangle padded by the filter's footprint.
    pub fn padded(
        x0: i32,
        y0: i32,
        width: u32,
        height: u32,
        filter: &RFilter,
        layers: usize,
    ) -> Self {
        let border = filter.radius().ceil() as i32 + 1;
        ImageBlock::new(
            x0 - border,
            y0 - border,
            width + 2 * border as u32,
            height + 2 * border as u32,
            layers,
        )
    }

    /// Adds the sample `values` (main image first, then one per layer) and its `alpha` taken at
    /// `pos` (crop-window pixel coordinates) with the filter's weights. Samples with a non-finite
    /// component are dropped (and reported as `false`). The renderer passes the filter's
    /// [`FilterTable`](crate::rfilters::FilterTable); an [`RFilter`] evaluates the exact profile.
    /// The weights are separable: each axis's are evaluated once per sample.
    pub fn splat(
        &mut self,
        filter: &impl FilterProfile,
        pos: Vec2,
        values: &[[f32; 3]],
        alpha: f32,
    ) -> bool {
        debug_assert_eq!(values.len(), 1 + self.layers);
        if !values.iter().flatten().all(|v| v.is_finite()) || !pos.is_finite() {
            return false;
        }
        let r = filter.radius();
        let stride = self.stride();
        let (x_lo, wx, nx) = axis_weights(filter, pos.x, r, self.x0, self.width);
        let (y_lo, wy, ny) = axis_weights(filter, pos.y, r, self.y0, self.height);
        if self.layers == 0 {
            // The same sums for the main image alone, in fixed-size pixels.
            let v = values[0];
            for (j, wyj) in wy.iter().enumerate().take(ny) {
                if *wyj == 0.0 {
                    continue;
                }
                let row = (y_lo + j) * self.width as usize;
                let start = (row + x_lo) * PIXEL;
                let pixels = self.data[start..start + nx * PIXEL].chunks_exact_mut(PIXEL);
                for (px, wxi) in pixels.zip(&wx[..nx]) {
                    let w = wxi * wyj;
                    if w == 0.0 {
                        continue;
                    }
                    px[0] += w;
                    px[1] += w * alpha;
                    px[2] += w * v[0];
                    px[3] += w * v[1];
                    px[4] += w * v[2];
                }
            }
            return true;
        }
        for (j, wyj) in wy.iter().enumerate().take(ny) {
            if *wyj == 0.0 {
                continue;
            }
            let row = (y_lo + j) * self.width as usize;
            for (i, wxi) in wx.iter().enumerate().take(nx) {
                let w = wxi * wyj;
                if w == 0.0 {
                    continue;
                }
                let base = (row + x_lo + i) * stride;
                let px = &mut self.data[base..base + stride];
                px[0] += w;
                px[1] += w * alpha;
                for (dst, v) in px[2..].chunks_exact_mut(3).zip(values) {
                    dst[0] += w * v[0];
                    dst[1] += w * v[1];
                    dst[2] += w * v[2];
                }
            }
        }
        true
    }

    /// Adds the overlapping pixels of `other` (same layer count) into `self`.
    pub fn merge(&mut self, other: &ImageBlock) {
        debug_assert_eq!(self.layers, other.layers);
        let stride = self.stride();
        let x_lo = self.x0.max(other.x0);
        let y_lo = self.y0.max(other.y0);
        let x_hi = (self.x0 + self.width as i32).min(other.x0 + other.width as i32);
        let y_hi = (self.y0 + self.height as i32).min(other.y0 + other.height as i32);
        for y in y_lo..y_hi {
            for x in x_lo..x_hi {
                let (s, d) = (other.index(x, y) * stride, self.index(x, y) * stride);
                for c in 0..stride {
                    self.data[d + c] += other.data[s + c];
                }
            }
        }
    }

    fn index(&self, x: i32, y: i32) -> usize {
        (y - self.y0) as usize * self.width as usize + (x - self.x0) as usize
    }

    /// The raw accumulation, per pixel row-major: Σ w, Σ w·α, then Σ w·v (XYZ) of the main image
    /// and of each layer (what checkpoints store; [`stride`] floats per pixel).
    pub fn data(&self) -> &[f32] {
        &self.data
    }

    /// A block at (0, 0) from raw data as [`ImageBlock::data`] returns it; `None` when the length
    /// does not match.
    pub fn from_data(width: u32, height: u32, layers: usize, data: Vec<f32>) -> Option<Self> {
        let b = ImageBlock {
            x0: 0,
            y0: 0,
            width,
            height,
            layers,
            data,
        };
        (b.data.len() == width as usize * height as usize * b.stride()).then_some(b)
    }

    /// Σ w·v (main image) and Σ w of pixel (x, y) (block coordinates: 0 ≤ x < width).
    pub fn pixel(&self, x: u32, y: u32) -> [f32; 4] {
        let b = (y * self.width + x) as usize * self.stride();
        [
            self.data[b + 2],
            self.data[b + 3],
            self.data[b + 4],
            self.data[b],
        ]
    }

    /// The developed alpha (Σ w·α / Σ w, 0 where no weight), row-major.
    pub fn develop_alpha(&self) -> Vec<f32> {
        self.data
            .chunks_exact(self.stride())
            .map(|p| if p[0] != 0.0 { p[1] / p[0] } else { 0.0 })
            .collect()
    }

    /// The developed pixel values of image `layer` (0 = main; Σ w·v / Σ w, 0 where no weight),
    /// row-major.
    pub fn develop(&self, layer: usize) -> Vec<[f32; 3]> {
        let o = 2 + 3 * layer;
        self.data
            .chunks_exact(self.stride())
            .map(|p| {
                if p[0] != 0.0 {
                    let inv = 1.0 / p[0];
                    [p[o] * inv, p[o + 1] * inv, p[o + 2] * inv]
                } else {
                    [0.0; 3]
                }
            })
            .collect()
    }
}

/// The first block-relative pixel index, the weights and their count along one axis.
#[inline]
fn axis_weights(
    filter: &impl FilterProfile,
    p: f32,
    r: f32,
    origin: i32,
    size: u32,
) -> (usize, [f32; MAX_FOOTPRINT], usize) {
    let lo = ceil_i32(p - 0.5 - r).max(origin);
    let hi = floor_i32(p - 0.5 + r).min(origin + size as i32 - 1);
    let mut w = [0.0; MAX_FOOTPRINT];
    if hi < lo {
        return (0, w, 0);
    }
    let n = ((hi - lo + 1) as usize).min(MAX_FOOTPRINT);
    for (k, wk) in w.iter_mut().enumerate().take(n) {
        *wk = filter.eval_1d((lo + k as i32) as f32 + 0.5 - p);
    }
    ((lo - origin) as usize, w, n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rfilters::{BoxFilter, Gaussian, Tent};

    /// With the box filter of radius ½ a sample lands in exactly the pixel containing it.
    #[test]
    fn box_filter_hits_one_pixel() {
        let f = RFilter::Box(BoxFilter { radius: 0.5 });
        let mut b = ImageBlock::new(0, 0, 4, 4, 0);
        assert!(b.splat(&f, Vec2::new(2.3, 1.7), &[[1.0, 2.0, 3.0]], 1.0));
        for y in 0..4 {
            for x in 0..4 {
                let expect = if (x, y) == (2, 1) {
                    [1.0, 2.0, 3.0, 1.0]
                } else {
                    [0.0; 4]
                };
                assert_eq!(b.pixel(x, y), expect, "({x}, {y})");
            }
        }
    }

    /// A constant image stays constant under any filter once developed (the weights normalise),
    /// and splitting the samples over two padded blocks and merging gives the same sums as one block
    /// (up to float rounding of the different summation order: 1e-6 relative).
    #[test]
    fn weights_normalise_and_blocks_merge() {
        let f = RFilter::Gaussian(Gaussian::new(0.5));
        let mut whole = ImageBlock::new(0, 0, 8, 8, 1);
        let mut left = ImageBlock::padded(0, 0, 4, 8, &f, 1);
        let mut right = ImageBlock::padded(4, 0, 4, 8, &f, 1);
        for k in 0..256 {
            let p = Vec2::new((k % 16) as f32 * 0.5 + 0.13, (k / 16) as f32 * 0.5 + 0.29);
            let v = [[0.5, 0.5, 0.5], [0.25, 0.0, 1.0]];
            whole.splat(&f, p, &v, 1.0);
            if p.x < 4.0 {
                left.splat(&f, p, &v, 1.0);
            } else {
                right.splat(&f, p, &v, 1.0);
            }
        }
        let mut merged = ImageBlock::new(0, 0, 8, 8, 1);
        merged.merge(&left);
        merged.merge(&right);
        for (a, b) in whole.data.iter().zip(&merged.data) {
            assert!((a - b).abs() <= 1e-6 * a.abs().max(1.0));
        }
        for v in whole.develop(0) {
            assert!((v[0] - 0.5).abs() < 1e-6);
        }
        for a in whole.develop_alpha() {
            assert!((a - 1.0).abs() < 1e-6);
        }
        for v in whole.develop(1) {
            assert!((v[0] - 0.25).abs() < 1e-6 && (v[2] - 1.0).abs() < 1e-6 && v[1] == 0.0);
        }
    }

    #[test]
    fn tent_weights_and_nonfinite_samples() {
        let f = RFilter::Tent(Tent);
        let mut b = ImageBlock::new(0, 0, 3, 1, 0);
        // A sample at x = 1.25: pixel centres 0.5, 1.5, 2.5 are 0.75, 0.25, 1.25 away.
        b.splat(&f, Vec2::new(1.25, 0.5), &[[1.0, 1.0, 1.0]], 1.0);
        assert!((b.pixel(0, 0)[3] - 0.25).abs() < 1e-6);
        assert!((b.pixel(1, 0)[3] - 0.75).abs() < 1e-6);
        assert_eq!(b.pixel(2, 0)[3], 0.0);
        assert!(!b.splat(&f, Vec2::new(1.0, 0.5), &[[f32::NAN, 0.0, 0.0]], 1.0));
        assert!((b.pixel(1, 0)[3] - 0.75).abs() < 1e-6);
    }

    /// Alpha develops to the filter-weighted fraction of samples that hit: with the tent filter a
    /// hit at x = 1.25 and a miss at x = 1.75 both reach pixel 1 with weights 0.75, so alpha there
    /// is ½; pixel 0 sees only the hit (alpha 1), pixel 2 only the miss (alpha 0).
    #[test]
    fn alpha_is_the_weighted_fraction_of_hits() {
        let f = RFilter::Tent(Tent);
        let mut b = ImageBlock::new(0, 0, 3, 1, 0);
        b.splat(&f, Vec2::new(1.25, 0.5), &[[1.0; 3]], 1.0);
        b.splat(&f, Vec2::new(1.75, 0.5), &[[1.0; 3]], 0.0);
        let a = b.develop_alpha();
        assert!((a[0] - 1.0).abs() < 1e-6, "{a:?}");
        assert!((a[1] - 0.5).abs() < 1e-6, "{a:?}");
        assert!(a[2].abs() < 1e-6, "{a:?}");
    }
}

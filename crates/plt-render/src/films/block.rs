//! An image block: a rectangle of pixels accumulating filter-weighted sample values (Mitsuba 0.6's
//! `ImageBlock`).
//!
//! Each pixel holds Σ wᵢ·vᵢ for three value channels and Σ wᵢ; the developed value is their ratio.
//! A sample at film position p (pixels) contributes to every pixel whose centre c = (i + ½, j + ½)
//! satisfies |c − p| < radius on both axes, with weight `filter.eval(c − p)`.

use crate::rfilters::RFilter;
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
    data: Vec<[f32; 4]>,
}

impl ImageBlock {
    pub fn new(x0: i32, y0: i32, width: u32, height: u32) -> Self {
        ImageBlock {
            x0,
            y0,
            width,
            height,
            data: vec![[0.0; 4]; width as usize * height as usize],
        }
    }

    /// The block that receives every splat of samples taken inside the pixel rectangle
    /// (`x0`, `y0`, `width`, `height`): the rectangle padded by the filter's footprint.
    pub fn padded(x0: i32, y0: i32, width: u32, height: u32, filter: &RFilter) -> Self {
        let border = filter.radius().ceil() as i32 + 1;
        ImageBlock::new(
            x0 - border,
            y0 - border,
            width + 2 * border as u32,
            height + 2 * border as u32,
        )
    }

    /// Adds the sample `value` taken at `pos` (crop-window pixel coordinates) with the filter's
    /// weights. Samples with a non-finite component are dropped (and reported as `false`).
    pub fn splat(&mut self, filter: &RFilter, pos: Vec2, value: [f32; 3]) -> bool {
        if !value.iter().all(|v| v.is_finite()) || !pos.is_finite() {
            return false;
        }
        let r = filter.radius();
        let (x_lo, wx, nx) = axis_weights(filter, pos.x, r, self.x0, self.width);
        let (y_lo, wy, ny) = axis_weights(filter, pos.y, r, self.y0, self.height);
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
                let px = &mut self.data[row + x_lo + i];
                px[0] += w * value[0];
                px[1] += w * value[1];
                px[2] += w * value[2];
                px[3] += w;
            }
        }
        true
    }

    /// Adds the overlapping pixels of `other` into `self`.
    pub fn merge(&mut self, other: &ImageBlock) {
        let x_lo = self.x0.max(other.x0);
        let y_lo = self.y0.max(other.y0);
        let x_hi = (self.x0 + self.width as i32).min(other.x0 + other.width as i32);
        let y_hi = (self.y0 + self.height as i32).min(other.y0 + other.height as i32);
        for y in y_lo..y_hi {
            for x in x_lo..x_hi {
                let src = other.data[other.index(x, y)];
                let i = self.index(x, y);
                let dst = &mut self.data[i];
                for c in 0..4 {
                    dst[c] += src[c];
                }
            }
        }
    }

    fn index(&self, x: i32, y: i32) -> usize {
        (y - self.y0) as usize * self.width as usize + (x - self.x0) as usize
    }

    /// Σ w·v and Σ w of pixel (x, y) (block coordinates: 0 ≤ x < width).
    pub fn pixel(&self, x: u32, y: u32) -> [f32; 4] {
        self.data[(y * self.width + x) as usize]
    }

    /// The developed pixel values (Σ w·v / Σ w, 0 where no weight), 3 channels, row-major.
    pub fn develop(&self) -> Vec<[f32; 3]> {
        self.data
            .iter()
            .map(|p| {
                if p[3] != 0.0 {
                    let inv = 1.0 / p[3];
                    [p[0] * inv, p[1] * inv, p[2] * inv]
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
    filter: &RFilter,
    p: f32,
    r: f32,
    origin: i32,
    size: u32,
) -> (usize, [f32; MAX_FOOTPRINT], usize) {
    let lo = ((p - 0.5 - r).ceil() as i32).max(origin);
    let hi = ((p - 0.5 + r).floor() as i32).min(origin + size as i32 - 1);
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
        let mut b = ImageBlock::new(0, 0, 4, 4);
        assert!(b.splat(&f, Vec2::new(2.3, 1.7), [1.0, 2.0, 3.0]));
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
        let mut whole = ImageBlock::new(0, 0, 8, 8);
        let mut left = ImageBlock::padded(0, 0, 4, 8, &f);
        let mut right = ImageBlock::padded(4, 0, 4, 8, &f);
        for k in 0..256 {
            let p = Vec2::new((k % 16) as f32 * 0.5 + 0.13, (k / 16) as f32 * 0.5 + 0.29);
            whole.splat(&f, p, [0.5, 0.5, 0.5]);
            if p.x < 4.0 {
                left.splat(&f, p, [0.5, 0.5, 0.5]);
            } else {
                right.splat(&f, p, [0.5, 0.5, 0.5]);
            }
        }
        let mut merged = ImageBlock::new(0, 0, 8, 8);
        merged.merge(&left);
        merged.merge(&right);
        for (a, b) in whole.data.iter().zip(&merged.data) {
            for c in 0..4 {
                assert!((a[c] - b[c]).abs() <= 1e-6 * a[c].abs().max(1.0));
            }
        }
        for v in whole.develop() {
            assert!((v[0] - 0.5).abs() < 1e-6);
        }
    }

    #[test]
    fn tent_weights_and_nonfinite_samples() {
        let f = RFilter::Tent(Tent);
        let mut b = ImageBlock::new(0, 0, 3, 1);
        // A sample at x = 1.25: pixel centres 0.5, 1.5, 2.5 are 0.75, 0.25, 1.25 away.
        b.splat(&f, Vec2::new(1.25, 0.5), [1.0, 1.0, 1.0]);
        assert!((b.pixel(0, 0)[3] - 0.25).abs() < 1e-6);
        assert!((b.pixel(1, 0)[3] - 0.75).abs() < 1e-6);
        assert_eq!(b.pixel(2, 0)[3], 0.0);
        assert!(!b.splat(&f, Vec2::new(1.0, 0.5), [f32::NAN, 0.0, 0.0]));
        assert!((b.pixel(1, 0)[3] - 0.75).abs() < 1e-6);
    }
}

//! plt-image: image files and image statistics.
//!
//! * [`Image`]: linear `f32` pixels, RGB or RGBA, row-major, top row first.
//! * [`read_image`]: OpenEXR (any channel layout: half/float/uint, RGB, RGBA, Y, YA) and
//!   PNG/JPEG (decoded from sRGB to linear; alpha kept linear).
//! * [`write_exr`] (float RGB or RGBA; [`write_exr_layers`] adds named layers, read back by
//!   [`read_exr_layer`]) and [`write_png`] (sRGB-encoded 8-bit): both write a
//!   temporary file in the destination directory and rename it over the path, so a reader
//!   never sees a half-written file and a failed write leaves nothing behind.
//! * [`write_exr_channels`] / [`read_exr_channels`]: raw named `f32` planes with text header
//!   attributes (plt's checkpoints and mergeable renders).
//! * [`srgb_to_linear`], [`linear_to_srgb`]: the IEC 61966-2-1 transfer function.
//! * [`compare`]: the statistics of `/work/shared/tools/exrdiff.py` (used by `plt compare`).

mod channels;
mod compare;
mod read;
mod srgb;
mod write;

pub use channels::{ascii_escape, read_exr_channels, write_exr_channels, ExrChannels};
pub use compare::{compare, false_colour_difference, CompareStats};
pub use read::{read_exr_layer, read_image, read_image_bytes};
pub use srgb::{linear_to_srgb, srgb_to_linear};
pub use write::{write_exr, write_exr_layers, write_image, write_png};

/// A linear image: `data[(y * width + x) * channels + c]`, `y = 0` the top row; `channels` is
/// 3 (RGB) or 4 (RGBA, alpha not premultiplied).
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// 3 (RGB) or 4 (RGBA).
    pub channels: usize,
    /// `width · height · channels` values.
    pub data: Vec<f32>,
}

impl Image {
    /// A black image (alpha 0 for RGBA). `channels` must be 3 or 4 (other values are treated
    /// as 3 — use [`Image::from_data`] for checked construction).
    pub fn new(width: usize, height: usize, channels: usize) -> Self {
        let channels = if channels == 4 { 4 } else { 3 };
        Self {
            width,
            height,
            channels,
            data: vec![0.0; width * height * channels],
        }
    }

    /// An image from raw data; errors unless `channels` is 3 or 4 and the length matches.
    pub fn from_data(
        width: usize,
        height: usize,
        channels: usize,
        data: Vec<f32>,
    ) -> anyhow::Result<Self> {
        let img = Self {
            width,
            height,
            channels,
            data,
        };
        img.validate()?;
        Ok(img)
    }

    /// Checks the invariants (channels 3 or 4, `data.len() == width·height·channels`).
    pub fn validate(&self) -> anyhow::Result<()> {
        if self.channels != 3 && self.channels != 4 {
            anyhow::bail!(
                "image has {} channels; expected 3 (RGB) or 4 (RGBA)",
                self.channels
            );
        }
        let want = self
            .width
            .checked_mul(self.height)
            .and_then(|n| n.checked_mul(self.channels));
        if want != Some(self.data.len()) {
            anyhow::bail!(
                "image data has {} values; expected {}x{}x{} = {:?}",
                self.data.len(),
                self.width,
                self.height,
                self.channels,
                want
            );
        }
        Ok(())
    }

    /// The values of pixel `(x, y)` (`channels` of them). Panics when out of bounds.
    #[inline]
    pub fn pixel(&self, x: usize, y: usize) -> &[f32] {
        let i = (y * self.width + x) * self.channels;
        &self.data[i..i + self.channels]
    }

    /// Mutable pixel `(x, y)`. Panics when out of bounds.
    #[inline]
    pub fn pixel_mut(&mut self, x: usize, y: usize) -> &mut [f32] {
        let i = (y * self.width + x) * self.channels;
        &mut self.data[i..i + self.channels]
    }

    /// RGB of pixel `(x, y)` (alpha dropped).
    #[inline]
    pub fn rgb(&self, x: usize, y: usize) -> [f32; 3] {
        let p = self.pixel(x, y);
        [p[0], p[1], p[2]]
    }
}

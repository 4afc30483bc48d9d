//! `hdrfilm`: a linear high-dynamic-range film (written as OpenEXR).
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `width`, `height` | integer | 768, 576 | film size in pixels |
//! | `cropOffsetX`, `cropOffsetY` | integer | 0 | top-left corner of the crop window |
//! | `cropWidth`, `cropHeight` | integer | to the film edge | size of the crop window (the output image) |
//! | `fileFormat` | string | `openexr` | recorded; the CLI decides the file by extension |
//! | `pixelFormat` | string | `rgb` | `luminance`, `luminanceAlpha`, `rgb`, `rgba`, `xyz`, `xyza`, or a comma-separated list (see [`output`](super::output)) |
//! | `channelNames` | string | — | with a list of formats: one channel-name prefix per format |
//! | `componentFormat` | string | `float16` | `float16` or `float32` samples for the image channels (the sums stay float32) |
//! | `banner`, `highQualityEdges`, `attachLog` | — | — | accepted and ignored |
//! | (nested `<rfilter>`) | rfilter | `gaussian` | reconstruction filter |
//!
//! ```xml
//! <film type="hdrfilm">
//!     <integer name="width" value="512"/>
//!     <integer name="height" value="512"/>
//!     <string name="pixelFormat" value="rgba"/>
//!     <string name="componentFormat" value="float32"/>
//!     <rfilter type="gaussian"/>
//! </film>
//! ```

use super::{common, Film, FilmKind, PixelFormat};
use plt_xml::{Object, Result};

/// The pixel formats hdrfilm writes.
const FORMATS: &[PixelFormat] = &[
    PixelFormat::Luminance,
    PixelFormat::LuminanceAlpha,
    PixelFormat::Rgb,
    PixelFormat::Rgba,
    PixelFormat::Xyz,
    PixelFormat::Xyza,
];

pub fn build(obj: &Object) -> Result<Film> {
    common(obj, FilmKind::Hdr, "openexr", FORMATS, true)
}

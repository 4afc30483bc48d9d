//! `hdrfilm`: a linear high-dynamic-range film (written as OpenEXR).
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `width`, `height` | integer | 768, 576 | film size in pixels |
//! | `cropOffsetX`, `cropOffsetY` | integer | 0 | top-left corner of the crop window |
//! | `cropWidth`, `cropHeight` | integer | to the film edge | size of the crop window (the output image) |
//! | `fileFormat` | string | `openexr` | recorded; the CLI decides the file by extension |
//! | `pixelFormat` | string | `rgb` | recorded (`rgb`, `rgba`, ...) |
//! | `componentFormat`, `banner`, `highQualityEdges`, `attachLog` | — | — | accepted and ignored |
//! | (nested `<rfilter>`) | rfilter | `gaussian` | reconstruction filter |
//!
//! ```xml
//! <film type="hdrfilm">
//!     <integer name="width" value="512"/>
//!     <integer name="height" value="512"/>
//!     <rfilter type="gaussian"/>
//! </film>
//! ```

use super::{common, Film, FilmKind};
use plt_xml::{Object, Result};

pub fn build(obj: &Object) -> Result<Film> {
    common(obj, FilmKind::Hdr, "openexr")
}

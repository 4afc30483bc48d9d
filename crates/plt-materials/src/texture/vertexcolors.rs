//! `vertexcolors`: the colours stored per vertex of a PLY mesh (`red`, `green`, `blue`
//! properties, 8-bit values read as sRGB-encoded like Mitsuba 0.6's PLY loader, floats as
//! linear), interpolated over each triangle; black on shapes without them. As in Mitsuba 0.6 its
//! average is taken as 0.5 and its maximum as 1 (for the BSDFs' sampling weights and checks).
//!
//! No parameters.
//!
//! ```xml
//! <shape type="ply">
//!     <string name="filename" value="colored.ply"/>
//!     <bsdf type="diffuse">
//!         <texture type="vertexcolors" name="reflectance"/>
//!     </bsdf>
//! </shape>
//! ```

use super::Texture;
use crate::BuildCache;
use plt_xml::{Object, Result};

/// Builds a `vertexcolors` texture.
pub fn build(_obj: &Object, cache: &mut BuildCache) -> Result<Texture> {
    cache.vertex_colors = true;
    Ok(Texture::VertexColors)
}

//! `catmullrom`: the Catmull–Rom cubic, i.e. the Mitchell–Netravali filter with B = 0, C = 1/2
//! (radius 2 pixels). No parameters.
//!
//! ```xml
//! <rfilter type="catmullrom"/>
//! ```

use super::Mitchell;
use plt_xml::{Properties, Result};

pub fn catmullrom(_p: &Properties) -> Result<Mitchell> {
    Ok(Mitchell { b: 0.0, c: 0.5 })
}

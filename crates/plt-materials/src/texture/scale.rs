//! `scale`: Mitsuba 0.6's scaling pass-through texture, a nested texture (or spectrum `value`)
//! times `scale` (a float or a spectrum).
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | (nested texture) or `value` | texture or spectrum | required | what is scaled |
//! | `scale` | float or spectrum | 1 | the factor |
//!
//! ```xml
//! <texture type="scale">
//!     <float name="scale" value="0.5"/>
//!     <texture type="bitmap">
//!         <string name="filename" value="wood.jpg"/>
//!     </texture>
//! </texture>
//! ```

use super::{build_texture, spectrum_param_opt, Texture};
use crate::BuildCache;
use plt_spectrum::Spectrum;
use plt_xml::{Error, Object, ObjectKind, Result};
use std::sync::Arc;

/// Builds a `scale` texture: a float scale becomes [`Texture::Scaled`], a spectral one
/// [`Texture::SpectralScale`].
pub fn build(obj: &Object, cache: &mut BuildCache) -> Result<Texture> {
    let props = &obj.props;
    let nested = match props.objects(ObjectKind::Texture).as_slice() {
        [t] => build_texture(t, cache)?,
        [] => match spectrum_param_opt(props, "value")? {
            Some(s) => Texture::Constant(s),
            None => {
                return Err(Error::at(
                    &obj.location,
                    "scale: needs a nested texture (or a spectrum \"value\")",
                ))
            }
        },
        [_, second, ..] => {
            return Err(Error::at(
                &second.location,
                "scale: takes one nested texture",
            ))
        }
    };
    let scale = spectrum_param_opt(props, "scale")?.unwrap_or(Spectrum::constant(1.0));
    if let Spectrum::Constant(k) = scale {
        if !(k > 0.0) {
            return Err(Error::at(
                &obj.location,
                format!("scale: \"scale\" must be positive, found {k}"),
            ));
        }
        return Ok(nested.scaled(k));
    }
    Ok(Texture::SpectralScale(Arc::new((nested, scale))))
}

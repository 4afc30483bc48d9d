//! plt-materials: textures, BSDFs and Mitsuba 0.6's spectrum rules.
//!
//! * [`spectrum_from_value`]: a scene's `<spectrum>`/`<rgb>`/`<srgb>`/`<blackbody>`/`<float>`
//!   → [`plt_spectrum::Spectrum`] with Mitsuba 0.6's meaning (D65 × value inside emitters).
//! * [`texture`]: [`Texture`] (`Constant`, `bitmap`, `checkerboard`), evaluated at `uv`.
//! * [`bsdf`]: [`Bsdf`] (`diffuse`, `twosided`), a closed enum with `match` dispatch,
//!   generic over the number `N` of hero wavelengths.
//! * [`Frame`] (local shading frame) and [`sampling`] (warps, 1-D/2-D distributions), shared
//!   with the emitters in `plt-render`.
//! * [`wave`]: the wave BSDFs of `bdpt_plt` (envelope + full beam evaluation), built from the same
//!   `<bsdf>` elements, and the forward [`wave::LightState`] that both materials and integrators name.
//! * [`bsdf_test`]: the statistical BSDF tests (χ² of `sample` against `pdf`, pdf mass,
//!   sample/eval consistency, albedo), run by the BSDF unit tests and by `plt chi2`.
//!
//! # Conventions (pbrt's)
//! BSDFs work in the local shading frame (`+z` = shading normal; build it with
//! [`Frame::from_normal`] or [`Frame::from_normal_tangent`]). `wi` points towards the previous
//! vertex (the camera side), `wo` is the scattered direction; both leave the surface.
//! [`Bsdf::eval`] returns `f` **without** the cosine; [`Bsdf::sample`] returns
//! [`BsdfSample`] `{ wo, f, pdf (solid angle), delta, flags, eta }`; [`Bsdf::pdf`] is the
//! density of `sample`. `diffuse` is one-sided (black from the back) as in Mitsuba 0.6;
//! `twosided` mirrors both directions to the front.
//!
//! # Plugins
//! One table per kind maps the XML `type` to a constructor `fn(&Object, &mut BuildCache) ->
//! plt_xml::Result<T>`: [`BSDF_PLUGINS`], [`TEXTURE_PLUGINS`]. [`build_bsdf`] and
//! [`build_texture`] look them up (an unknown type is an error naming it and its location);
//! [`is_known_bsdf`] / [`is_known_texture`] let a front end list every unsupported plugin at
//! once. Constructors read their parameters through `plt_xml::Properties`' typed getters, so
//! the scene builder can warn about unused ones afterwards.

// `!(x > 0.0)` is the NaN-rejecting test throughout the BSDFs (a NaN must fail it).
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod bsdf;
pub mod bsdf_test;
mod cache;
pub mod frame;
pub mod fresnel;
pub mod math;
pub mod microfacet;
pub mod microfacet_visible;
pub mod sampling;
mod spectrum_value;
pub mod texture;
pub mod wave;

pub use bsdf::{
    build_bsdf, is_known_bsdf, Bsdf, BsdfContext, BsdfFlags, BsdfSample, ScalarBsdf, TransportMode,
    BSDF_PLUGINS,
};
pub use cache::BuildCache;
pub use frame::Frame;
pub use spectrum_value::{spectrum_from_value, try_spectrum_from_value};
#[cfg(test)]
mod bsdf_build_tests;
#[cfg(test)]
mod build_tests;

pub use texture::{
    build_texture, is_known_texture, spectrum_param_opt, texture_param, texture_param_opt, Texture,
    TEXTURE_PLUGINS,
};

//! plt-render: cameras, films, reconstruction filters, samplers, scene construction and the
//! integrators of plt.
//!
//! ```no_run
//! # fn main() -> anyhow::Result<()> {
//! # let (path, out) = (std::path::Path::new("scene.xml"), std::path::Path::new("scene.exr"));
//! let tree = plt_xml::load_file(path, &Default::default())?;
//! let scene = plt_render::Scene::build(&tree)?;          // every unsupported plugin in one error
//! for w in &scene.warnings { eprintln!("warning: {w}"); } // unused properties with file:line
//! let result = plt_render::render(&scene, &plt_render::RenderOptions::default(), &|p| {
//!     eprintln!("{}/{} tiles", p.tiles_done, p.tiles_total);
//! })?;
//! plt_image::write_exr(out, &result.image)?;
//! # Ok(())
//! # }
//! ```
//!
//! Modules by concept, plugin files named after their XML `type`: [`sensors`] (perspective,
//! thinlens), [`films`] (hdrfilm, ldrfilm, the image block), [`rfilters`], [`sampler`] (one sampler
//! behind every name), [`emitters`], [`integrators`] (path, bdpt; the forward light states of
//! `bdpt_plt` are `plt_materials::wave`'s, re-exported here), [`tiles`] (deterministic parallel tiles),
//! [`scene`] (construction), [`render`] (passes, time budgets), [`accumulation`] (sums and weights:
//! resume, merge), [`checkpoint`] (their EXR files and the settings fingerprint), [`memory`] (the
//! estimate checked before allocating, the peak RSS reported after).

// `!(x > 0.0)` is used on purpose throughout: unlike `x <= 0.0` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod accumulation;
pub mod check;
pub mod checkpoint;
pub mod emitters;
#[cfg(test)]
mod film_tests;
pub mod films;
pub mod gltf_bsdf;
#[cfg(test)]
mod gltf_film_tests;
pub mod gltf_images;
pub mod gltf_shapes;
#[cfg(test)]
mod gltf_tests;
#[cfg(test)]
mod instancing_tests;
pub mod integrators;
pub mod memory;
pub mod render;
pub mod rfilters;
pub mod sampler;
pub mod scene;
pub mod scene_shapes;
pub mod scene_wave;
pub mod sensors;
#[doc(hidden)]
pub mod test_scenes;
#[cfg(test)]
mod texture_tests;
pub mod tiles;

pub use accumulation::{Accumulation, SampleRange};
/// The forward light states (`bdpt_plt`), shared with the materials that scatter them.
pub use plt_materials::wave::{Coherent, LightState, Radiometric};
pub use render::{
    render, render_resumable, AfterPass, PassInfo, RenderOptions, RenderResult, RenderStats,
    SUPPORTED_WAVELENGTHS,
};
pub use scene::{BuildOptions, Scene};
pub use tiles::Progress;

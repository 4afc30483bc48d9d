//! Mitsuba 0.5/0.6 XML scene loader.
//!
//! Parses a scene file (with `<include>`, `<default>`, `$param` substitution, `<alias>`, `<ref>`,
//! `<null>`) into a tree of [`Object`]s whose [`Properties`] are typed and carry the file:line of
//! every value. The loader knows nothing of rendering: plugin crates read their parameters through
//! the typed getters, and the builder calls [`SceneTree::unused_warnings`] afterwards so that a
//! misspelt parameter is never silent. Unknown plugin *types* are the builder's to report; unknown
//! *tags*, malformed XML and unparsable values are errors here, with file:line:column.
//!
//! Loading runs in three stages, so that the command line's `--integrator` can replace an
//! integrator before its `$params` are substituted:
//! 1. `raw`: XML → element tree (quick-xml; byte offsets turned into line:column);
//! 2. `expand`: in document order, `<default>`, `$param` substitution, `<include>`, `--integrator`;
//! 3. `build`: typed values (`values`, `transform`), `<ref>`/`<alias>`/`<null>`, media rule.
//!
//! ```xml
//! <scene version="0.6.0">
//!     <default name="spp" value="64"/>
//!     <include filename="integrators/$integrator.xml"/>
//!     <bsdf type="diffuse" id="white"> <rgb name="reflectance" value="0.8"/> </bsdf>
//!     <shape type="sphere">
//!         <ref id="white"/>
//!         <emitter type="area"> <spectrum name="radiance" value="10"/> </emitter>
//!     </shape>
//! </scene>
//! ```
//!
//! Mitsuba 0.6's meanings are kept where Mitsuba 3 differs: a single-valued `<spectrum>` (and
//! `<rgb>`/`<srgb>`) directly inside an `<emitter>` gets [`Intent::Illuminant`] (D65 × value)
//! unless an `intent` attribute says otherwise; plugin types are lower-cased; `<rgb value="#hex">`
//! is linear.

mod build;
mod error;
mod expand;
mod location;
pub mod plugins;
mod properties;
mod raw;
mod subst;
mod transform;
mod tree;
mod upgrade;
mod values;

pub use error::{Error, Result};
pub use location::Location;
pub use properties::{Properties, Property, Value};
pub use tree::{Intent, Object, ObjectKind, SceneTree, SpectrumValue, Transform};

use std::path::{Path, PathBuf};
use std::sync::Arc;

/// What the command line adds to a scene file.
#[derive(Clone, Debug, Default)]
pub struct LoadOptions {
    /// `-D name=value`: scene parameters; they beat `<default>`; a later pair with the same name
    /// wins.
    pub defines: Vec<(String, String)>,
    /// `--integrator TYPE`: replaces the scene's integrator element(s) at scene level (also one
    /// pulled in by `<include>`) before their attributes are substituted or checked, keeping
    /// `maxDepth`/`rrDepth` (from the element, else from its first nested integrator; a `direct`
    /// integrator gives maxDepth 2). A scene without an integrator gets one.
    pub integrator_override: Option<String>,
}

impl LoadOptions {
    /// Adds a `-D name=value` definition (the value may be empty; the name may not).
    pub fn add_define(&mut self, spec: &str) -> std::result::Result<(), String> {
        match spec.split_once('=') {
            Some((name, value)) if !name.trim().is_empty() => {
                self.defines
                    .push((name.trim().to_string(), value.to_string()));
                Ok(())
            }
            _ => Err(format!("-D expects NAME=VALUE, found \"{spec}\"")),
        }
    }
}

/// Loads a scene file. Relative `<include>` and `.spd` file names are resolved against the
/// directory of the file that names them.
pub fn load_file(path: &Path, options: &LoadOptions) -> Result<SceneTree> {
    let bytes = std::fs::read(path)
        .map_err(|e| Error::new(format!("{}: cannot read scene file: {e}", path.display())))?;
    let file = Arc::new(path.to_path_buf());
    let text = raw::decode_utf8(&bytes, &file)?;
    load_text(&text, file, options)
}

/// Loads a scene from a string; `virtual_path` names it in messages and is the base for relative
/// `<include>` file names.
pub fn load_str(xml: &str, virtual_path: &Path, options: &LoadOptions) -> Result<SceneTree> {
    load_text(xml, Arc::new(PathBuf::from(virtual_path)), options)
}

fn load_text(text: &str, file: Arc<PathBuf>, options: &LoadOptions) -> Result<SceneTree> {
    let mut warnings = Vec::new();
    let mut root = raw::parse_document(text, &file, &mut warnings)?;
    warnings.extend(upgrade::upgrade(&mut root));
    let mut expander = expand::Expander::new(options, &file);
    let root = expander.expand_scene(root)?;
    warnings.append(&mut expander.warnings);
    let version = expand::check_version(&root)?;
    if let Some(major) = version
        .split('.')
        .next()
        .and_then(|m| m.trim().parse::<u32>().ok())
    {
        if major >= 2 {
            warnings.push(format!(
                "{}: scene version {version} is read with Mitsuba 0.6's meaning (plt loads \
                 Mitsuba 0.5/0.6 scenes)",
                root.location
            ));
        }
    }
    let builder = build::Builder::new(&root);
    let (root, mut build_warnings) = builder.build_scene(root)?;
    warnings.append(&mut build_warnings);
    Ok(SceneTree {
        root,
        version,
        warnings,
    })
}

//! The shape plugins: one closed enum over what the intersector knows, one table from the XML `type`
//! to its loader, and the parameters every mesh shares.

use crate::mesh::{MeshOptions, TriangleMesh};
use crate::shapes::{cube, cylinder, disk, gltf, obj, ply, rectangle, serialized, sphere};
use plt_xml::{Error, Location, Object, Properties, Result, Value};
use std::path::{Path, PathBuf};

pub use crate::shapes::cylinder::Cylinder;
pub use crate::shapes::disk::Disk;
pub use crate::shapes::sphere::Sphere;

/// The geometry of one `<shape>`, in world space.
#[derive(Clone, Debug)]
pub enum ShapeGeometry {
    /// `rectangle`, `cube`, `obj`, `ply`, `serialized`, `gltf`.
    Mesh(TriangleMesh),
    Sphere(Sphere),
    Disk(Disk),
    Cylinder(Cylinder),
}

impl ShapeGeometry {
    /// Surface area in world units².
    pub fn area(&self) -> f32 {
        match self {
            ShapeGeometry::Mesh(m) => (0..m.num_triangles())
                .map(|t| m.triangle_area(t) as f64)
                .sum::<f64>() as f32,
            ShapeGeometry::Sphere(s) => s.area(),
            ShapeGeometry::Disk(d) => d.area,
            ShapeGeometry::Cylinder(c) => c.area(),
        }
    }

    /// Non-fatal problems found while loading (already prefixed with the file or location).
    pub fn warnings(&self) -> &[String] {
        match self {
            ShapeGeometry::Mesh(m) => &m.warnings,
            ShapeGeometry::Sphere(s) => &s.warnings,
            ShapeGeometry::Disk(d) => &d.warnings,
            ShapeGeometry::Cylinder(c) => &c.warnings,
        }
    }
}

type Loader = fn(&Object) -> Result<ShapeGeometry>;

/// XML `type` → loader. Adding a shape = one file in `shapes/` + one line here.
pub const SHAPE_TYPES: &[(&str, Loader)] = &[
    ("rectangle", rectangle::load),
    ("cube", cube::load),
    ("disk", disk::load),
    ("sphere", sphere::load),
    ("cylinder", cylinder::load),
    ("obj", obj::load),
    ("ply", ply::load),
    ("serialized", serialized::load),
    ("gltf", gltf::load),
];

/// Builds the geometry of a `<shape>`. Reads (and marks used) only geometric parameters; the nested
/// `<bsdf>`/`<emitter>` are left to the renderer.
pub fn load_shape(obj: &Object) -> Result<ShapeGeometry> {
    let loader = plt_xml::plugins::constructor(SHAPE_TYPES, obj)?;
    // A broken file must never take the renderer down: a panic inside a third-party parser becomes
    // an error naming the shape.
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| loader(obj))) {
        Ok(r) => r,
        Err(_) => Err(Error::at(
            &obj.location,
            format!("internal error while loading the {} shape", obj.plugin_type),
        )),
    }
}

pub(crate) fn read_bool(props: &Properties, name: &str) -> Result<bool> {
    props.bool(name, false)
}

/// `toWorld`, `flipNormals`, `faceNormals`, `maxSmoothAngle`.
pub(crate) fn mesh_options(obj: &Object, mirror_swaps_winding: bool) -> Result<MeshOptions> {
    let props = &obj.props;
    let face_normals = props.bool("faceNormals", false)?;
    let max_smooth_angle_deg = props.float_opt("maxSmoothAngle")?;
    if face_normals && max_smooth_angle_deg.is_some() {
        return Err(Error::at(
            &obj.location,
            "the properties 'maxSmoothAngle' and 'faceNormals' can't be specified at the same time",
        ));
    }
    Ok(MeshOptions {
        to_world: props.transform("toWorld")?,
        flip_normals: props.bool("flipNormals", false)?,
        face_normals,
        max_smooth_angle_deg,
        mirror_swaps_winding,
    })
}

/// The `filename` property resolved against the directory of the XML file it was written in.
pub(crate) fn resolve_filename(obj: &Object) -> Result<(PathBuf, Location)> {
    let Some(p) = obj.props.get("filename") else {
        return Err(Error::at(
            &obj.location,
            format!(
                "{} requires the string property \"filename\"",
                obj.plugin_type
            ),
        ));
    };
    let Value::String(name) = &p.value else {
        return Err(Error::at(&p.location, "\"filename\" must be a string"));
    };
    Ok((resolve_relative(&p.location, name), p.location.clone()))
}

pub(crate) fn resolve_relative(location: &Location, name: &str) -> PathBuf {
    let path = Path::new(name);
    if path.is_absolute() {
        return path.to_path_buf();
    }
    match location.file.parent() {
        Some(dir) if !location.file.to_string_lossy().starts_with('<') => dir.join(path),
        _ => path.to_path_buf(),
    }
}

/// An error about a file: "`<xml location>`: `<file>`: `<message>`".
pub(crate) fn file_error(
    location: &Location,
    path: &Path,
    message: impl std::fmt::Display,
) -> Error {
    Error::at(location, format!("{}: {message}", path.display()))
}

/// Reads a whole file, with an error naming it.
pub(crate) fn read_file(location: &Location, path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path)
        .map_err(|e| file_error(location, path, format!("cannot read the file: {e}")))
}

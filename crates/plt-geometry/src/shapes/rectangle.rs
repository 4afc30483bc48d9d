//! `rectangle`: the square [−1, 1]² in the z = 0 plane, facing +z, as two triangles.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `toWorld` | transform | identity | object-to-world transform |
//! | `flipNormals` | boolean | false | the normal faces −z (object space) |
//!
//! As Mitsuba 0.6 (`rectangle.cpp`): uv = ((x + 1) / 2, (y + 1) / 2) — exact here, since uv is
//! affine in position and interpolated linearly; normal = normalize(M⁻ᵀ(0, 0, 1)) for any `toWorld`
//! (a mirroring transform does not turn it around); `flipNormals` is `toWorld · S(1, 1, −1)`.
//!
//! ```xml
//! <shape type="rectangle">
//!     <transform name="toWorld"><rotate x="1" angle="90"/><translate y="1"/></transform>
//!     <emitter type="area"><spectrum name="radiance" value="3"/></emitter>
//! </shape>
//! ```

use crate::mesh::{MeshOptions, RawMesh};
use crate::shape::ShapeGeometry;
use glam::{DMat4, DVec3, Vec2};
use plt_xml::{Error, Object, Result};

pub fn load(obj: &Object) -> Result<ShapeGeometry> {
    let mut to_world = obj.props.transform("toWorld")?;
    if obj.props.bool("flipNormals", false)? {
        to_world *= DMat4::from_scale(DVec3::new(1.0, 1.0, -1.0));
    }
    // Flat (no vertex normals); the winding follows M⁻ᵀ z even when M mirrors.
    let opts = MeshOptions {
        to_world,
        face_normals: true,
        mirror_swaps_winding: true,
        ..Default::default()
    };
    raw()
        .finish("rectangle", &opts)
        .map(ShapeGeometry::Mesh)
        .map_err(|e| Error::at(&obj.location, e))
}

pub(crate) fn raw() -> RawMesh {
    RawMesh {
        positions: vec![
            DVec3::new(-1.0, -1.0, 0.0),
            DVec3::new(1.0, -1.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(-1.0, 1.0, 0.0),
        ],
        normals: None,
        uvs: Some(vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(0.0, 1.0),
        ]),
        colors: None,
        indices: vec![[0, 1, 2], [2, 3, 0]],
    }
}

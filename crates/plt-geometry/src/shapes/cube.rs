//! `cube`: the cube [−1, 1]³ with outward normals, 12 triangles.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `toWorld` | transform | identity | object-to-world transform (any affine) |
//! | `flipNormals` | boolean | false | normals point inwards |
//!
//! Vertex data, winding and uvs are Mitsuba 0.6's `cube.cpp` tables (each face maps onto [0, 1]²);
//! its per-face vertex normals are kept (so `ns = ng`), transformed by M⁻ᵀ.
//!
//! ```xml
//! <shape type="cube">
//!     <transform name="toWorld"><scale z="2"/></transform>
//! </shape>
//! ```

use crate::mesh::{MeshOptions, RawMesh};
use crate::shape::ShapeGeometry;
use glam::{DVec3, Vec2};
use plt_xml::{Error, Object, Result};

const POSITIONS: [[f64; 3]; 24] = [
    [1., -1., -1.],
    [1., -1., 1.],
    [-1., -1., 1.],
    [-1., -1., -1.],
    [1., 1., -1.],
    [-1., 1., -1.],
    [-1., 1., 1.],
    [1., 1., 1.],
    [1., -1., -1.],
    [1., 1., -1.],
    [1., 1., 1.],
    [1., -1., 1.],
    [1., -1., 1.],
    [1., 1., 1.],
    [-1., 1., 1.],
    [-1., -1., 1.],
    [-1., -1., 1.],
    [-1., 1., 1.],
    [-1., 1., -1.],
    [-1., -1., -1.],
    [1., 1., -1.],
    [1., -1., -1.],
    [-1., -1., -1.],
    [-1., 1., -1.],
];
const NORMALS: [[f64; 3]; 6] = [
    [0., -1., 0.],
    [0., 1., 0.],
    [1., 0., 0.],
    [0., 0., 1.],
    [-1., 0., 0.],
    [0., 0., -1.],
];
const UVS: [[f32; 2]; 4] = [[0., 1.], [1., 1.], [1., 0.], [0., 0.]];
const TRIANGLES: [[u32; 3]; 12] = [
    [0, 1, 2],
    [3, 0, 2],
    [4, 5, 6],
    [7, 4, 6],
    [8, 9, 10],
    [11, 8, 10],
    [12, 13, 14],
    [15, 12, 14],
    [16, 17, 18],
    [19, 16, 18],
    [20, 21, 22],
    [23, 20, 22],
];

pub fn load(obj: &Object) -> Result<ShapeGeometry> {
    let opts = MeshOptions {
        to_world: obj.props.transform("toWorld")?,
        flip_normals: obj.props.bool("flipNormals", false)?,
        ..Default::default()
    };
    raw()
        .finish("cube", &opts)
        .map(ShapeGeometry::Mesh)
        .map_err(|e| Error::at(&obj.location, e))
}

pub(crate) fn raw() -> RawMesh {
    RawMesh {
        positions: POSITIONS.iter().map(|p| DVec3::from_array(*p)).collect(),
        normals: Some((0..24).map(|i| DVec3::from_array(NORMALS[i / 4])).collect()),
        uvs: Some((0..24).map(|i| Vec2::from_array(UVS[i % 4])).collect()),
        colors: None,
        indices: TRIANGLES.to_vec(),
    }
}

//! One file per shape plugin, named after its XML `type`.

pub mod cube;
pub mod cylinder;
pub mod disk;
pub mod gltf;
pub mod gltf_material;
pub mod obj;
pub mod ply;
mod ply_binary;
pub mod rectangle;
pub mod serialized;
pub mod sphere;

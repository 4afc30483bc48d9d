//! The primitives of one BVH in its leaf order, split by how often traversal touches them.
//!
//! Incoherent traversal of a large mesh is bound by cache misses on nodes and leaf data, so the
//! leaf slots are stored as two parallel arrays: the triangle vertices (36 bytes a slot, all that
//! the triangle test reads; a leaf's triangles are contiguous) and what each slot is (shape and
//! triangle index and its vertex indices, or an analytic shape or an instance), read only for a
//! hit or a non-triangle slot. The old 48-byte enum per slot mixed both. A triangle slot carries
//! its vertex indices so that the hit record's normal and uv gathers do not wait for a load of
//! the mesh's index buffer first (one cache miss instead of two in a row). A non-triangle slot's vertices are
//! [`NOT_TRIANGLE`], recognised by the bit pattern of its first coordinate (a NaN payload no mesh
//! vertex has: meshes reject non-finite positions).

use glam::Vec3;

/// What a leaf slot holds.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Prim {
    Triangle { shape: u32, tri: u32, idx: [u32; 3] },
    Analytic { shape: u32 },
    Instance { instance: u32 },
}

/// The bits of the first coordinate of a non-triangle slot's vertices.
const MARK: u32 = 0x7fc0_dead;

/// The vertices stored for a slot that is not a triangle (NaN, so they hit nothing anyway).
pub(crate) const NOT_TRIANGLE: [Vec3; 3] = [Vec3::splat(f32::from_bits(MARK)); 3];

/// Whether `v` are [`NOT_TRIANGLE`] (the slot is an analytic shape or an instance).
#[inline(always)]
pub(crate) fn is_not_triangle(v: &[Vec3; 3]) -> bool {
    v[0].x.to_bits() == MARK
}

/// Leaf slots in BVH leaf order: `verts[i]` and `prims[i]` describe slot `i`.
#[derive(Default)]
pub(crate) struct Leaves {
    pub verts: Vec<[Vec3; 3]>,
    pub prims: Vec<Prim>,
}

impl Leaves {
    pub fn memory_bytes(&self) -> u64 {
        (self.verts.len() * std::mem::size_of::<[Vec3; 3]>()
            + self.prims.len() * std::mem::size_of::<Prim>()) as u64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_marker_is_a_nan_no_vertex_equals() {
        assert!(NOT_TRIANGLE[0].x.is_nan() && is_not_triangle(&NOT_TRIANGLE));
        assert!(!is_not_triangle(&[Vec3::ZERO; 3]));
        assert!(!is_not_triangle(&[Vec3::splat(f32::NAN); 3]));
        // A marker slot is never hit by the triangle test.
        let r = crate::triangle::WatertightRay::new(Vec3::ZERO, Vec3::Z);
        let [a, b, c] = NOT_TRIANGLE;
        assert!(r.intersect(a, b, c, f32::INFINITY).is_none());
    }
}

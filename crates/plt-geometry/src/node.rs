//! The node the traversal reads: a CWBVH node (obvhs's, Ylitie et al. 2017) with its eight
//! children's boxes stored as float planes, structure of arrays (as Embree's BVH8 nodes), and
//! the ray test of the eight children.
//!
//! A CWBVH node stores each child box as bytes on a per-node grid, so its ray test first
//! turns 48 bytes into floats and moves the ray into the grid (per node: the grid origin's and
//! scale's products with the ray, six broadcasts). That was some 120 instructions a node, the
//! largest share of a closest-hit ray. Here the boxes are floats in world space, so the AVX2
//! test is the slab test itself: per plane array one subtraction with the load folded in and
//! one multiplication, then the max/min, one comparison and the mask (39 instructions fewer a
//! node visit on the 1 M-triangle bench mesh). The node is 256 bytes (four cache lines)
//! instead of 80: the price of not decoding. So only the top of the tree has this form
//! ([`PLANE_NODES`], `crate::traverse::Tree`): every ray visits it and the caches keep it. All
//! float-plane nodes on that mesh (26 MiB more than its 8 MiB of CWBVH nodes) were no faster
//! than the quantised ones in CPU time, and slower when other processes shared the last-level
//! cache: an incoherent ray there waits on its chain of node loads, not on the test.
//!
//! The tree, child order and leaf order are the CWBVH's ([`Node8::new`] converts node for
//! node), and so is the traversal order (by the ray's octant, not by distance), so the box
//! tests only decide which nodes are visited. The planes are the quantised boxes rounded
//! outwards, so that they contain them; the hit masks equal the CWBVH test's except for rays
//! that graze a box within rounding (see the test), which a triangle inside cannot change.

use glam::Vec3A;
use obvhs::cwbvh::node::CwBvhNode;
use obvhs::ray::Ray;

/// obvhs's lower bound on a child's entry distance (`cwbvh::node::EPSILON`, private there).
const EPSILON: f32 = 0.0001;

/// The rows of [`Node8::planes`]: the children's minima on x, y, z, then their maxima.
const MAX: usize = 3;

/// A CWBVH node with float child boxes; one per `CwBvhNode`, at the same index.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(64))]
pub(crate) struct Node8 {
    /// `planes[a][j]`: child `j`'s minimum on axis `a` (`a < 3`) or maximum on axis `a − 3`,
    /// the quantised box's bound rounded outwards to `f32`. An empty child slot has the
    /// node's origin (its bytes are zero); its mask bits are zero anyway.
    planes: [[f32; 8]; 6],
    /// Per child, a byte: obvhs's child bits (the unary primitive count of a leaf, 1 for an
    /// inner node, 0 for an empty slot).
    child_bits8: u64,
    /// Per child, a byte: a leaf's primitive offset, or an inner child's slot + 24 (where
    /// its bits go in the hit mask, before the ray's octant reorders the inner children).
    index8: u64,
    /// 7 in the bytes of inner children: the bits of their slots that the ray's octant flips.
    inner8: u64,
    /// Index of the first inner child in the node array (the CWBVH's).
    pub child_base_idx: u32,
    /// Index of the first primitive of the leaves (the CWBVH's).
    pub primitive_base_idx: u32,
    /// Which child slots are inner nodes (the CWBVH's).
    pub imask: u32,
}

impl Node8 {
    /// The float-plane form of `node`.
    pub fn new(node: &CwBvhNode) -> Node8 {
        let p = node.p;
        let extent = node.compute_extent();
        let q = [
            &node.child_min_x,
            &node.child_min_y,
            &node.child_min_z,
            &node.child_max_x,
            &node.child_max_y,
            &node.child_max_z,
        ];
        let planes = std::array::from_fn(|row| {
            let a = row % MAX;
            std::array::from_fn(|j| {
                // Exact: `q · 2^k` is exact, and the sum of two floats of a sane scene is exact
                // in f64 (their exponents differ by far less than 29).
                let exact = p[a] as f64 + q[row][j] as f64 * extent[a] as f64;
                outward(exact, row >= MAX)
            })
        });
        // obvhs's own decoding of the metadata, at the octant that flips no slot bit and at
        // the one that flips all three (their difference: the bits the octant flips).
        let (child_bits8, index8) = node.get_child_and_index_bits(0);
        let (_, flipped8) = node.get_child_and_index_bits(0x0707_0707);
        Node8 {
            planes,
            child_bits8,
            index8,
            inner8: index8 ^ flipped8,
            child_base_idx: node.child_base_idx,
            primitive_base_idx: node.primitive_base_idx,
            imask: node.imask as u32,
        }
    }

    /// The hit mask's part for child `j` (as obvhs's: its bits shifted to their place).
    #[inline(always)]
    fn child_mask(&self, j: usize, oct8: u64) -> u32 {
        let bit_index8 = self.index8 ^ (oct8 & self.inner8);
        let child_bits = (self.child_bits8 >> (8 * j)) as u32 & 0xff;
        child_bits << ((bit_index8 >> (8 * j)) as u32 & 0xff)
    }
}

/// `exact` as the nearest `f32` on its outer side: below it for a minimum, above for a maximum.
fn outward(exact: f64, up: bool) -> f32 {
    let f = exact as f32;
    match (up, (f as f64).partial_cmp(&exact)) {
        (true, Some(std::cmp::Ordering::Less)) => crate::ray::next_float_up(f),
        (false, Some(std::cmp::Ordering::Greater)) => crate::ray::next_float_down(f),
        _ => f,
    }
}

/// The per-ray part of the node test.
#[derive(Clone, Copy)]
pub(crate) struct NodeRay {
    /// The rows of [`Node8::planes`] of the near planes on x, y, z (the minima where the
    /// direction is positive, obvhs's rule: −0 counts as positive), then of the far planes.
    rows: [usize; 6],
    origin: Vec3A,
    /// −1/d (obvhs's inverse, which is finite: see `Geometry::obvhs_ray`): a plane's `t` is
    /// (o − plane)·(−1/d), so that the AVX2 form folds the plane's load into the subtraction.
    /// No NaN arises: o and the planes are finite and 1/d is finite and not zero.
    neg_inv: Vec3A,
    /// obvhs's octant code in every byte (`octant_inv4` twice).
    oct8: u64,
}

impl NodeRay {
    pub fn new(ray: &Ray, oct_inv4: u32) -> NodeRay {
        let d = ray.direction;
        let near = |a: usize, neg: bool| if neg { a + MAX } else { a };
        let far = |a: usize, neg: bool| if neg { a } else { a + MAX };
        let neg = [d.x < 0.0, d.y < 0.0, d.z < 0.0];
        NodeRay {
            rows: [
                near(0, neg[0]),
                near(1, neg[1]),
                near(2, neg[2]),
                far(0, neg[0]),
                far(1, neg[1]),
                far(2, neg[2]),
            ],
            origin: ray.origin,
            neg_inv: -ray.inv_direction,
            oct8: oct_inv4 as u64 | (oct_inv4 as u64) << 32,
        }
    }

    /// The children of `node` that the ray enters in `(EPSILON, tmax]`, as obvhs's hit mask:
    /// the traversal-ordered bits of the hit inner children in the top byte, the unary
    /// primitive counts of the hit leaves shifted to their primitive offsets below.
    #[inline(always)]
    pub fn intersect(&self, node: &Node8, tmax: f32) -> u32 {
        #[cfg(target_arch = "x86_64")]
        {
            self.intersect_sse2(node, tmax)
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            self.intersect_scalar(node, tmax)
        }
    }

    /// Child `j`'s slab test, one operation at a time (the reference form; the vector forms
    /// do the same operations per lane, so give the same masks).
    #[cfg_attr(target_arch = "x86_64", allow(dead_code))]
    #[inline(always)]
    fn hits_scalar(&self, node: &Node8, tmax: f32, j: usize) -> bool {
        let t = |row: usize, a: usize| (self.origin[a] - node.planes[row][j]) * self.neg_inv[a];
        let r = &self.rows;
        let near = t(r[0], 0).max(t(r[1], 1)).max(t(r[2], 2).max(EPSILON));
        let far = t(r[3], 0).min(t(r[4], 1)).min(t(r[5], 2).min(tmax));
        near <= far
    }

    /// [`NodeRay::intersect`] child by child, for targets without the vector forms.
    #[cfg_attr(target_arch = "x86_64", allow(dead_code))]
    #[inline(always)]
    fn intersect_scalar(&self, node: &Node8, tmax: f32) -> u32 {
        (0..8)
            .filter(|&j| self.hits_scalar(node, tmax, j))
            .fold(0, |m, j| m | node.child_mask(j, self.oct8))
    }

    /// [`NodeRay::intersect`] with SSE2 (part of x86-64), four children at a time.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn intersect_sse2(&self, node: &Node8, tmax: f32) -> u32 {
        use std::arch::x86_64::*;
        // SAFETY: SSE2 is part of the x86-64 baseline; the loads read `node.planes` rows
        // (`rows` are below 6), 16-byte aligned (the node is 64-byte aligned, rows 32 bytes).
        let mask = unsafe {
            let (o, n) = (self.origin, self.neg_inv);
            let (ox, oy, oz) = (_mm_set1_ps(o.x), _mm_set1_ps(o.y), _mm_set1_ps(o.z));
            let (nx, ny, nz) = (_mm_set1_ps(n.x), _mm_set1_ps(n.y), _mm_set1_ps(n.z));
            let (eps, tmax) = (_mm_set1_ps(EPSILON), _mm_set1_ps(tmax));
            let base = node.planes.as_ptr().cast::<f32>();
            let half = |h: usize| {
                let t = |k: usize, o, n| {
                    let plane = _mm_load_ps(base.add(self.rows[k] * 8 + h * 4));
                    _mm_mul_ps(_mm_sub_ps(o, plane), n)
                };
                let near = _mm_max_ps(
                    _mm_max_ps(t(0, ox, nx), t(1, oy, ny)),
                    _mm_max_ps(t(2, oz, nz), eps),
                );
                let far = _mm_min_ps(
                    _mm_min_ps(t(3, ox, nx), t(4, oy, ny)),
                    _mm_min_ps(t(5, oz, nz), tmax),
                );
                _mm_movemask_ps(_mm_cmple_ps(near, far)) as u32
            };
            half(0) | half(1) << 4
        };
        let mut hit_mask = 0;
        let mut m = mask;
        while m != 0 {
            let j = m.trailing_zeros() as usize;
            m &= m - 1;
            hit_mask |= node.child_mask(j, self.oct8);
        }
        hit_mask
    }

    /// [`NodeRay::intersect`] on all eight children at once, with AVX2: the same operations
    /// per child. Each plane array is one subtraction from the ray origin with the load folded
    /// in and one multiplication; the hit mask is built without a loop: each child's bits are
    /// shifted to their place in its own lane (`vpsllvd`), the missed children's lanes cleared
    /// by the comparison itself, and the lanes ORed together (they are disjoint: distinct
    /// traversal slots in the top byte, distinct primitive offsets below).
    ///
    /// SAFETY: only on a CPU with AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx,avx2")]
    #[inline]
    pub unsafe fn intersect_avx2(&self, node: &Node8, tmax: f32) -> u32 {
        use std::arch::x86_64::*;
        let (o, n) = (self.origin, self.neg_inv);
        let (ox, oy, oz) = (
            _mm256_set1_ps(o.x),
            _mm256_set1_ps(o.y),
            _mm256_set1_ps(o.z),
        );
        let (nx, ny, nz) = (
            _mm256_set1_ps(n.x),
            _mm256_set1_ps(n.y),
            _mm256_set1_ps(n.z),
        );
        let base = node.planes.as_ptr();
        let t = |k: usize, o, n| {
            // SAFETY: `rows` are rows of `planes` (below 6), 32-byte aligned (the node is
            // 64-byte aligned, a row 32 bytes).
            let plane = unsafe { _mm256_load_ps(base.add(self.rows[k]).cast::<f32>()) };
            _mm256_mul_ps(_mm256_sub_ps(o, plane), n)
        };
        let near = _mm256_max_ps(
            _mm256_max_ps(t(0, ox, nx), t(1, oy, ny)),
            _mm256_max_ps(t(2, oz, nz), _mm256_set1_ps(EPSILON)),
        );
        let far = _mm256_min_ps(
            _mm256_min_ps(t(3, ox, nx), t(4, oy, ny)),
            _mm256_min_ps(t(5, oz, nz), _mm256_set1_ps(tmax)),
        );
        // `cmpleps` of the baseline: ordered (no NaN arises, see `neg_inv`).
        let hit = _mm256_castps_si256(_mm256_cmp_ps::<_CMP_LE_OS>(near, far));
        // The 8 bytes of `w` as 8 integers.
        let ints = |w: u64| _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(w as i64));
        // The mask tells the compiler that the shifts are below 32 (else it clears their lanes).
        let bit_index8 = (node.index8 ^ (self.oct8 & node.inner8)) & 0x1f1f_1f1f_1f1f_1f1f;
        let bits = _mm256_sllv_epi32(ints(node.child_bits8), ints(bit_index8));
        let bits = _mm256_and_si256(bits, hit);
        let half = _mm_or_si128(
            _mm256_castsi256_si128(bits),
            _mm256_extracti128_si256::<1>(bits),
        );
        let quarter = _mm_or_si128(half, _mm_unpackhi_epi64(half, half));
        let eighth = _mm_or_si128(quarter, _mm_shuffle_epi32::<0b01>(quarter));
        _mm_cvtsi128_si32(eighth) as u32
    }
}

/// How many of a BVH's first nodes (the top of the tree, as they are numbered breadth first)
/// get the float-plane form: 1 MiB of them (4096). Every ray visits the top, which the caches
/// keep; below it, in a large tree, the CWBVH's 80-byte nodes keep more of the tree cached than
/// these 256-byte ones would.
pub(crate) const PLANE_NODES: usize = (1 << 20) / std::mem::size_of::<Node8>();

/// The float-plane forms of the first [`PLANE_NODES`] of `nodes`, in the same order (so CWBVH
/// child indices index them).
pub(crate) fn convert(nodes: &[CwBvhNode]) -> Vec<Node8> {
    nodes[..nodes.len().min(PLANE_NODES)]
        .iter()
        .map(Node8::new)
        .collect()
}

#[cfg(test)]
mod tests;

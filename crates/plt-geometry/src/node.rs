//! The ray test of a CWBVH node's eight children: obvhs's `CwBvhNode::intersect_ray_simd`, the
//! same floating-point operations in the same order (so the same hit masks, bit for bit), with
//! fewer instructions around them.
//!
//! A node stores its children's boxes as bytes on a per-node grid (Ylitie et al. 2017 §3.1). obvhs
//! converts them to floats one byte at a time (8 scalar loads, conversions and inserts per
//! coordinate, 48 per node), picks each axis' near and far planes by the ray's sign per group of
//! four children, and builds the hit mask with a branch per child. Here each coordinate's 8 bytes
//! are one 64-bit load, the near/far choice is made on those words (the ray's signs are known
//! before the node is read), the bytes become two vectors of four floats by unpacking (exact:
//! they are 0..=255), and the hit mask is built by visiting only the hit children. SSE2 is part
//! of x86-64, so this needs no run-time feature detection; other targets use obvhs's test.

use obvhs::cwbvh::node::CwBvhNode;
use obvhs::ray::Ray;

/// obvhs's lower bound on a child's entry distance (`cwbvh::node::EPSILON`, private there).
#[cfg(target_arch = "x86_64")]
const EPSILON: f32 = 0.0001;

/// The per-ray part of the node test: which of each axis' two plane arrays is the near one.
#[derive(Clone, Copy)]
pub(crate) struct NodeRay {
    /// `direction < 0` per axis (obvhs's rule: −0 counts as positive).
    negative: [bool; 3],
    /// Where in a node the near planes of x, y, z and then the far planes are (byte offsets of
    /// `child_min_*` or `child_max_*`): the AVX2 test loads them directly instead of loading
    /// both and choosing.
    planes: [usize; 6],
}

impl NodeRay {
    pub fn new(ray: &Ray) -> NodeRay {
        use std::mem::offset_of;
        let negative = [
            ray.direction.x < 0.0,
            ray.direction.y < 0.0,
            ray.direction.z < 0.0,
        ];
        let min = [
            offset_of!(CwBvhNode, child_min_x),
            offset_of!(CwBvhNode, child_min_y),
            offset_of!(CwBvhNode, child_min_z),
        ];
        let max = [
            offset_of!(CwBvhNode, child_max_x),
            offset_of!(CwBvhNode, child_max_y),
            offset_of!(CwBvhNode, child_max_z),
        ];
        let near = |a: usize| if negative[a] { max[a] } else { min[a] };
        let far = |a: usize| if negative[a] { min[a] } else { max[a] };
        NodeRay {
            negative,
            planes: [near(0), near(1), near(2), far(0), far(1), far(2)],
        }
    }

    /// The children of `node` that `ray` enters in `(EPSILON, ray.tmax]`, as obvhs's hit mask:
    /// the traversal-ordered bits of the hit inner children in the top byte, the unary
    /// primitive counts of the hit leaves shifted to their primitive offsets below.
    #[inline(always)]
    pub fn intersect(&self, node: &CwBvhNode, ray: &Ray, oct_inv4: u32) -> u32 {
        #[cfg(target_arch = "x86_64")]
        {
            self.intersect_sse2(node, ray, oct_inv4)
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            let _ = self;
            node.intersect_ray(ray, oct_inv4)
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn intersect_sse2(&self, node: &CwBvhNode, ray: &Ray, oct_inv4: u32) -> u32 {
        use std::arch::x86_64::*;
        let adj_dir_inv = node.compute_extent() * ray.inv_direction;
        let adj_origin = (glam::Vec3A::from(node.p) - ray.origin) * ray.inv_direction;
        let word = u64::from_le_bytes;
        // Near and far plane bytes of the 8 children per axis.
        let pick = |neg: bool, lo: &[u8; 8], hi: &[u8; 8]| {
            let (lo, hi) = (word(*lo), word(*hi));
            if neg {
                (hi, lo)
            } else {
                (lo, hi)
            }
        };
        let [nx, ny, nz] = self.negative;
        let (near_x, far_x) = pick(nx, &node.child_min_x, &node.child_max_x);
        let (near_y, far_y) = pick(ny, &node.child_min_y, &node.child_max_y);
        let (near_z, far_z) = pick(nz, &node.child_min_z, &node.child_max_z);
        // SAFETY: SSE2 is part of the x86-64 baseline; the intrinsics only touch registers.
        let mask = unsafe {
            let zero = _mm_setzero_si128();
            // The 8 bytes of `w` as floats: children 0..4 and 4..8.
            let floats = |w: u64| {
                let b16 = _mm_unpacklo_epi8(_mm_cvtsi64_si128(w as i64), zero);
                (
                    _mm_cvtepi32_ps(_mm_unpacklo_epi16(b16, zero)),
                    _mm_cvtepi32_ps(_mm_unpackhi_epi16(b16, zero)),
                )
            };
            let (dx, dy, dz) = (
                _mm_set1_ps(adj_dir_inv.x),
                _mm_set1_ps(adj_dir_inv.y),
                _mm_set1_ps(adj_dir_inv.z),
            );
            let (ox, oy, oz) = (
                _mm_set1_ps(adj_origin.x),
                _mm_set1_ps(adj_origin.y),
                _mm_set1_ps(adj_origin.z),
            );
            let (eps, tmax) = (_mm_set1_ps(EPSILON), _mm_set1_ps(ray.tmax));
            let t = |q: __m128, d: __m128, o: __m128| _mm_add_ps(_mm_mul_ps(q, d), o);
            let (nx, ny, nz) = (floats(near_x), floats(near_y), floats(near_z));
            let (fx, fy, fz) = (floats(far_x), floats(far_y), floats(far_z));
            // obvhs's order of the max/min operands (they decide which of two NaNs wins).
            let hits = |nx, ny, nz, fx, fy, fz| {
                let tmin = _mm_max_ps(t(nx, dx, ox), _mm_max_ps(t(ny, dy, oy), t(nz, dz, oz)));
                let tmax4 = _mm_min_ps(t(fx, dx, ox), _mm_min_ps(t(fy, dy, oy), t(fz, dz, oz)));
                let tmin = _mm_max_ps(tmin, eps);
                let tmax4 = _mm_min_ps(tmax4, tmax);
                _mm_movemask_ps(_mm_cmple_ps(tmin, tmax4)) as u32
            };
            hits(nx.0, ny.0, nz.0, fx.0, fy.0, fz.0) | hits(nx.1, ny.1, nz.1, fx.1, fy.1, fz.1) << 4
        };
        let (child_bits8, bit_index8) = node.get_child_and_index_bits(oct_inv4);
        let mut hit_mask = 0;
        let mut m = mask;
        while m != 0 {
            let j = m.trailing_zeros();
            m &= m - 1;
            let child_bits = (child_bits8 >> (8 * j)) as u32 & 0xff;
            let bit_index = (bit_index8 >> (8 * j)) as u32 & 0xff;
            hit_mask |= child_bits << bit_index;
        }
        hit_mask
    }
}

impl NodeRay {
    /// [`NodeRay::intersect`] on all eight children at once, with AVX2: the same operations on
    /// each child in the same order (so the same hit mask, bit for bit). The near and far plane
    /// bytes are loaded from the ray's offsets ([`NodeRay::planes`]; choosing between both
    /// loaded words per axis was 12 instructions a node) and become floats by one widening load
    /// per plane (`vpmovzxbd`), and the hit mask is built without a loop:
    /// each child's bits are shifted to their place in its own lane (`vpsllvd`), the missed
    /// children's lanes cleared by the comparison itself, and the lanes ORed together (they
    /// are disjoint: distinct traversal slots in the top byte, distinct primitive offsets
    /// below).
    ///
    /// SAFETY: only on a CPU with AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx,avx2")]
    #[inline]
    pub unsafe fn intersect_avx2(&self, node: &CwBvhNode, ray: &Ray, oct_inv4: u32) -> u32 {
        use std::arch::x86_64::*;
        let adj_dir_inv = node.compute_extent() * ray.inv_direction;
        let adj_origin = (glam::Vec3A::from(node.p) - ray.origin) * ray.inv_direction;
        // The 8 bytes of `w` as 8 integers.
        let ints = |w: u64| _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(w as i64));
        // The plane bytes at offset `k` of `self.planes`, as floats (exact: they are 0..=255).
        let base = (node as *const CwBvhNode).cast::<u8>();
        let plane = |k: usize| {
            // SAFETY: `planes` are offsets of 8-byte fields of a `CwBvhNode`.
            let w = unsafe { base.add(self.planes[k]).cast::<__m128i>() };
            _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(_mm_loadl_epi64(w)))
        };
        let (dx, dy, dz) = (
            _mm256_set1_ps(adj_dir_inv.x),
            _mm256_set1_ps(adj_dir_inv.y),
            _mm256_set1_ps(adj_dir_inv.z),
        );
        let (ox, oy, oz) = (
            _mm256_set1_ps(adj_origin.x),
            _mm256_set1_ps(adj_origin.y),
            _mm256_set1_ps(adj_origin.z),
        );
        let t = |q: __m256, d: __m256, o: __m256| _mm256_add_ps(_mm256_mul_ps(q, d), o);
        // obvhs's order of the max/min operands (they decide which of two NaNs wins).
        // Near planes 0, 1, 2 (x, y, z), far planes 3, 4, 5.
        let tmin = _mm256_max_ps(
            t(plane(0), dx, ox),
            _mm256_max_ps(t(plane(1), dy, oy), t(plane(2), dz, oz)),
        );
        let tmax = _mm256_min_ps(
            t(plane(3), dx, ox),
            _mm256_min_ps(t(plane(4), dy, oy), t(plane(5), dz, oz)),
        );
        let tmin = _mm256_max_ps(tmin, _mm256_set1_ps(EPSILON));
        let tmax = _mm256_min_ps(tmax, _mm256_set1_ps(ray.tmax));
        // `cmpleps` of the baseline: ordered, so a NaN misses.
        let hit = _mm256_castps_si256(_mm256_cmp_ps::<_CMP_LE_OS>(tmin, tmax));
        let (child_bits8, bit_index8) = node.get_child_and_index_bits(oct_inv4);
        let bits = _mm256_sllv_epi32(ints(child_bits8), ints(bit_index8));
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

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3A;
    use obvhs::aabb::Aabb;

    /// Hit masks equal obvhs's own test's on every node of a BVH, for rays of every octant,
    /// axis-parallel ones (±0 and huge inverse components), short and unbounded ones.
    #[test]
    fn hit_masks_equal_obvhs_own() {
        let mut s = 0x853c_49e6_748f_ea9bu64;
        let mut u = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 40) as f32 / (1u64 << 24) as f32
        };
        let boxes: Vec<Aabb> = (0..3000)
            .map(|_| {
                let c = Vec3A::new(u(), u(), u()) * 20.0 - 10.0;
                let e = Vec3A::new(u(), u(), u()) * 0.3;
                Aabb::new(c - e, c + e)
            })
            .collect();
        let bvh = crate::bvh::build(boxes);
        let inv = |x: f32| {
            if x.abs() < 1e-30 {
                1e30f32.copysign(x)
            } else {
                1.0 / x
            }
        };
        let (mut compared, mut hit, mut wide_tested) = (0, 0, 0);
        for k in 0..4000 {
            let mut d = Vec3A::new(u(), u(), u()) * 2.0 - 1.0;
            match k % 5 {
                0 => d.x = 0.0,
                1 => d = Vec3A::new(-0.0, 0.0, -1.0),
                _ => {}
            }
            let o = Vec3A::new(u(), u(), u()) * 24.0 - 12.0;
            let tmax = if k % 3 == 0 {
                f32::INFINITY
            } else {
                10.0 * u()
            };
            let ray = Ray {
                origin: o,
                direction: d,
                inv_direction: Vec3A::new(inv(d.x), inv(d.y), inv(d.z)),
                tmin: 0.0,
                tmax,
            };
            let nr = NodeRay::new(&ray);
            let oct = crate::traverse::octant_inv4(d);
            for node in &bvh.nodes {
                let ours = nr.intersect(node, &ray, oct);
                assert_eq!(ours, node.intersect_ray(&ray, oct), "ray {k}");
                #[cfg(target_arch = "x86_64")]
                if crate::isa::has_avx2() {
                    // SAFETY: the CPU has AVX2.
                    let wide = unsafe { nr.intersect_avx2(node, &ray, oct) };
                    assert_eq!(wide, ours, "ray {k}, AVX2");
                    wide_tested += 1;
                }
                compared += 1;
                hit += (ours != 0) as u32;
            }
        }
        assert!(
            compared > 100_000 && hit > 1000,
            "{compared} tests, {hit} hit"
        );
        assert!(wide_tested == compared || !crate::isa::has_avx2());
    }
}

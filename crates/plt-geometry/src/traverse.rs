//! CWBVH traversal with software prefetching, for large meshes whose incoherent traversal waits
//! on cache misses (node and leaf loads were the hottest instructions in `perf annotate`).
//!
//! This is obvhs's own traversal loop (its `traverse!` macro, the same node test, child order and
//! primitive order as `CwBvh::ray_traverse` and `ray_traverse_miss`), so hits are bit for bit the
//! same; the only addition is that as soon as a node's children are tested, the nodes of the hit
//! inner children and the leaf data of the hit leaves are prefetched, so their loads overlap the
//! work on the siblings before them.

use glam::UVec2;
use obvhs::cwbvh::node::CwBvhNode;
use obvhs::cwbvh::CwBvh;
use obvhs::ray::Ray;

/// Prefetches the cache lines of `len` bytes at `p` into all cache levels.
#[inline(always)]
pub(crate) fn prefetch<T>(p: *const T, len: usize) {
    #[cfg(target_arch = "x86_64")]
    unsafe {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        let p = p as *const i8;
        _mm_prefetch::<_MM_HINT_T0>(p);
        if len > 1 {
            _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(len - 1));
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (p, len);
}

/// Prefetches what traversal will load next below `node`, given its child `hitmask`: the hit
/// inner children's nodes and the first and last slot of `leaf` data of the hit leaves.
#[inline(always)]
fn prefetch_children<L>(bvh: &CwBvh, node: &CwBvhNode, hitmask: u32, oct_inv4: u32, leaf: &[L]) {
    let mut inner = hitmask >> 24;
    while inner != 0 {
        let bit = inner.trailing_zeros();
        inner &= inner - 1;
        // As the traversal computes the child index (obvhs's `traverse!`).
        let slot = bit ^ (oct_inv4 & 0xff);
        let rel = (node.imask as u32 & !(u32::MAX << slot)).count_ones();
        let i = (node.child_base_idx + rel) as usize;
        if let Some(n) = bvh.nodes.get(i) {
            prefetch(n, std::mem::size_of::<CwBvhNode>());
        }
    }
    let prims = hitmask & 0x00ff_ffff;
    if prims != 0 {
        let first = node.primitive_base_idx as usize + prims.trailing_zeros() as usize;
        let last = node.primitive_base_idx as usize + (31 - prims.leading_zeros()) as usize;
        if last < leaf.len() {
            let p = leaf[first..=last].as_ptr();
            prefetch(p, (last - first + 1) * std::mem::size_of::<L>());
        }
    }
}

/// The closest hit: `f(ray, slot)` intersects leaf slot `slot` for `t < ray.tmax` and returns its
/// `t` (∞ for a miss); returns the smallest such `t` (∞ if none), as `CwBvh::ray_traverse`.
/// `leaf` is the per-slot data `f` reads first (prefetched).
#[inline(always)]
pub fn closest<L, F: FnMut(&Ray, usize) -> f32>(
    bvh: &CwBvh,
    ray: Ray,
    leaf: &[L],
    mut f: F,
) -> f32 {
    let mut traverse_ray = ray;
    let mut best = f32::INFINITY;
    let mut state = bvh.new_traversal(ray.direction);
    let mut node;
    obvhs::traverse!(
        bvh,
        node,
        state,
        {
            let hm = node.intersect_ray(&traverse_ray, state.oct_inv4);
            prefetch_children(bvh, node, hm, state.oct_inv4, leaf);
            hm
        },
        {
            let t = f(&traverse_ray, state.primitive_id as usize);
            if t < traverse_ray.tmax {
                best = t;
                traverse_ray.tmax = t;
            }
        }
    );
    best
}

/// Whether any slot is hit: `f` as for [`closest`]; stops at the first `t < ray.tmax`, as
/// `CwBvh::ray_traverse_miss`.
#[inline(always)]
pub fn any<L, F: FnMut(&Ray, usize) -> f32>(bvh: &CwBvh, ray: Ray, leaf: &[L], mut f: F) -> bool {
    let mut state = bvh.new_traversal(ray.direction);
    let mut node;
    let mut hit = false;
    'outer: {
        obvhs::traverse!(
            bvh,
            node,
            state,
            {
                let hm = node.intersect_ray(&ray, state.oct_inv4);
                prefetch_children(bvh, node, hm, state.oct_inv4, leaf);
                hm
            },
            {
                if f(&ray, state.primitive_id as usize) < ray.tmax {
                    hit = true;
                    break 'outer;
                }
            }
        );
    }
    hit
}

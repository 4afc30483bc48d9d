//! CWBVH traversal with software prefetching, for large meshes whose incoherent traversal waits
//! on cache misses (node and leaf loads were the hottest instructions in `perf annotate`).
//!
//! This is obvhs's own traversal loop (its `traverse!` macro: the same child order and primitive
//! order as `CwBvh::ray_traverse` and `ray_traverse_miss`, with its node test in
//! [`crate::node`]), so hits are bit for bit the same. Two additions: as soon as a node's
//! children are tested, the nodes of the hit inner children and the leaf data of the hit leaves
//! are prefetched, so their loads overlap the work on the siblings before them (only in BVHs too
//! big for the caches: in a small scene they are cached anyway and the prefetch is a tenth of a
//! shadow ray's instructions); and the stack is not zeroed per ray (obvhs's is, 256 bytes).
//!
//! [`closest_many`] and [`any_many`] run the same loop for many rays, a round of each of
//! [`LANES`] rays in turn ([`Walker`]), so that one ray's prefetched loads overlap the others'
//! work ([`crate::batch`]).

use crate::node::NodeRay;
use glam::Vec3A;
use obvhs::cwbvh::node::CwBvhNode;
use obvhs::cwbvh::CwBvh;
use obvhs::ray::Ray;
use std::mem::MaybeUninit;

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

/// BVHs of at least this many nodes are traversed with prefetching (80 bytes each: 2.5 MiB, about
/// the L2 cache of a core, with their leaf data).
const PREFETCH_FROM_NODES: usize = 1 << 15;

/// obvhs's octant code of a direction (`ray_get_octant_inv4`, private there): per axis the bit
/// of the child order to flip, in every byte.
#[inline(always)]
pub(crate) fn octant_inv4(d: Vec3A) -> u32 {
    (if d.x < 0.0 { 0 } else { 0x0404_0404 })
        | if d.y < 0.0 { 0 } else { 0x0202_0202 }
        | if d.z < 0.0 { 0 } else { 0x0101_0101 }
}

/// Node groups still to visit: (first child index, hit bits | inner mask) as obvhs's `UVec2`.
/// Its 32 entries and its overflow (the last entry is overwritten) are obvhs's `StackStack`;
/// `crate::bvh` keeps trees shallow enough for it.
struct Stack {
    data: [MaybeUninit<(u32, u32)>; 32],
    len: usize,
}

impl Stack {
    #[inline(always)]
    fn new() -> Stack {
        Stack {
            data: [MaybeUninit::uninit(); 32],
            len: 0,
        }
    }

    #[inline(always)]
    fn push(&mut self, g: (u32, u32)) {
        self.data[self.len] = MaybeUninit::new(g);
        self.len = (self.len + 1).min(self.data.len() - 1);
    }

    /// The top entry; the stack must not be empty.
    #[inline(always)]
    fn pop(&mut self) -> (u32, u32) {
        debug_assert!(self.len > 0);
        self.len -= 1;
        // SAFETY: entries below `len` were written by `push` (`len` only grows by a push, which
        // writes the entry first).
        unsafe { self.data[self.len].assume_init() }
    }
}

/// One ray's traversal, as obvhs's `traverse!` loop, advanced a round at a time by
/// [`Walker::step`] so that the traversals of several rays can be interleaved.
pub(crate) struct Walker {
    pub ray: Ray,
    node_ray: NodeRay,
    oct_inv4: u32,
    stack: Stack,
    current: (u32, u32),
    prims: (u32, u32),
}

impl Walker {
    #[inline(always)]
    pub fn new(bvh: &CwBvh, ray: Ray) -> Walker {
        Walker {
            node_ray: NodeRay::new(&ray),
            oct_inv4: octant_inv4(ray.direction),
            ray,
            stack: Stack::new(),
            current: (0, if bvh.nodes.is_empty() { 0 } else { 0x8000_0000 }),
            prims: (0, 0),
        }
    }

    /// One round of the loop: the pending leaf slots, then the next node (its hit children's
    /// data prefetched if `prefetch`). `prim(ray, slot)` tests leaf slot `slot` (and may lower
    /// `ray.tmax`, which later node tests use); it returns true to end the traversal. Returns
    /// whether the traversal goes on.
    #[inline(always)]
    pub fn step<L>(
        &mut self,
        bvh: &CwBvh,
        leaf: &[L],
        prefetch: bool,
        mut prim: impl FnMut(&mut Ray, usize) -> bool,
    ) -> bool {
        let (ray, stack) = (&mut self.ray, &mut self.stack);
        let (current, prims) = (&mut self.current, &mut self.prims);
        while prims.1 != 0 {
            let local = 31 - prims.1.leading_zeros();
            prims.1 &= !(1 << local);
            if prim(ray, (prims.0 + local) as usize) {
                return false;
            }
        }
        if current.1 & 0xff00_0000 != 0 {
            let hits_imask = current.1;
            let child_index_offset = 31 - hits_imask.leading_zeros();
            current.1 &= !(1 << child_index_offset);
            if current.1 & 0xff00_0000 != 0 {
                stack.push(*current);
            }
            let slot_index = (child_index_offset - 24) ^ (self.oct_inv4 & 0xff);
            let relative_index = (hits_imask & !(u32::MAX << slot_index)).count_ones();
            let node = &bvh.nodes[(current.0 + relative_index) as usize];
            let hitmask = self.node_ray.intersect(node, ray, self.oct_inv4);
            if prefetch {
                prefetch_children(bvh, node, hitmask, self.oct_inv4, leaf);
            }
            *current = (
                node.child_base_idx,
                (hitmask & 0xff00_0000) | node.imask as u32,
            );
            *prims = (node.primitive_base_idx, hitmask & 0x00ff_ffff);
        } else {
            *current = (0, 0);
        }
        if prims.1 == 0 && current.1 & 0xff00_0000 == 0 {
            if stack.len == 0 {
                return false;
            }
            *current = stack.pop();
        }
        true
    }
}

/// obvhs's `traverse!` loop over `bvh` for `ray`: `prim(ray, slot)` tests leaf slot `slot` (and
/// may lower `ray.tmax`, which later node tests use); it returns true to end the traversal.
/// [`Walker::step`] is one round of this loop (for interleaved rays); in one function the
/// state stays in registers (as a `Walker`, a shadow ray took 15 % more instructions).
///
/// `WIDE`: the node test of the AVX2 form of the queries ([`NodeRay::intersect_avx2`]; the same
/// hit masks).
///
/// SAFETY: `WIDE` only on a CPU with AVX2 ([`crate::isa`]).
#[inline(always)]
unsafe fn walk<L, const WIDE: bool>(
    bvh: &CwBvh,
    ray: &mut Ray,
    leaf: &[L],
    mut prim: impl FnMut(&mut Ray, usize) -> bool,
) {
    if bvh.nodes.is_empty() {
        return;
    }
    let node_ray = NodeRay::new(ray);
    let oct_inv4 = octant_inv4(ray.direction);
    let prefetch = bvh.nodes.len() >= PREFETCH_FROM_NODES;
    let mut stack = Stack::new();
    let mut current = (0u32, 0x8000_0000u32);
    let mut prims = (0u32, 0u32);
    loop {
        while prims.1 != 0 {
            let local = 31 - prims.1.leading_zeros();
            prims.1 &= !(1 << local);
            if prim(ray, (prims.0 + local) as usize) {
                return;
            }
        }
        if current.1 & 0xff00_0000 != 0 {
            let hits_imask = current.1;
            let child_index_offset = 31 - hits_imask.leading_zeros();
            current.1 &= !(1 << child_index_offset);
            if current.1 & 0xff00_0000 != 0 {
                stack.push(current);
            }
            let slot_index = (child_index_offset - 24) ^ (oct_inv4 & 0xff);
            let relative_index = (hits_imask & !(u32::MAX << slot_index)).count_ones();
            let node = &bvh.nodes[(current.0 + relative_index) as usize];
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `WIDE` only with AVX2 (the caller's contract).
            let hitmask = if WIDE {
                unsafe { node_ray.intersect_avx2(node, ray, oct_inv4) }
            } else {
                node_ray.intersect(node, ray, oct_inv4)
            };
            #[cfg(not(target_arch = "x86_64"))]
            let hitmask = node_ray.intersect(node, ray, oct_inv4);
            if prefetch {
                prefetch_children(bvh, node, hitmask, oct_inv4, leaf);
            }
            current = (
                node.child_base_idx,
                (hitmask & 0xff00_0000) | node.imask as u32,
            );
            prims = (node.primitive_base_idx, hitmask & 0x00ff_ffff);
        } else {
            current = (0, 0);
        }
        if prims.1 == 0 && current.1 & 0xff00_0000 == 0 {
            if stack.len == 0 {
                return;
            }
            current = stack.pop();
        }
    }
}

/// How many traversals [`closest_many`] and [`any_many`] interleave.
const LANES: usize = 8;

/// Interleaves the traversals of rays `0..n`, a round of each in turn, so that one ray's
/// cache misses (prefetched as soon as its nodes are tested) overlap the other rays' work.
/// `start(i)` gives ray `i`'s obvhs ray and context (`None`: nothing to traverse);
/// `prim(context, ray, slot)` tests a slot as for [`Walker::step`]; `done(i, context, ray,
/// ended)` receives each traversal's end state (`ended`: `prim` returned true).
#[inline(always)]
fn interleave<C, L>(
    bvh: &CwBvh,
    leaf: &[L],
    n: usize,
    mut start: impl FnMut(usize) -> Option<(Ray, C)>,
    mut prim: impl FnMut(&mut C, &mut Ray, usize) -> bool,
    mut done: impl FnMut(usize, C, &Ray, bool),
) {
    // The live traversals are `lanes[..live]`, in a fixed array: no allocation per call (the
    // batches are per sample). A finished one is swapped with the last live one, as
    // `Vec::swap_remove`.
    let mut lanes: [Option<(usize, Walker, C)>; LANES] = std::array::from_fn(|_| None);
    let mut live = 0;
    let mut next = 0;
    loop {
        while live < LANES && next < n {
            if let Some((ray, c)) = start(next) {
                lanes[live] = Some((next, Walker::new(bvh, ray), c));
                live += 1;
            }
            next += 1;
        }
        if live == 0 {
            return;
        }
        let mut k = 0;
        while k < live {
            let Some((_, w, c)) = &mut lanes[k] else {
                unreachable!("lanes below `live` are occupied")
            };
            let mut ended = false;
            let alive = w.step(bvh, leaf, true, |r, slot| {
                ended = prim(c, r, slot);
                ended
            });
            if alive {
                k += 1;
            } else {
                live -= 1;
                lanes.swap(k, live);
                let (i, w, c) = lanes[live].take().expect("an occupied lane");
                done(i, c, &w.ray, ended);
            }
        }
    }
}

/// [`closest`] for rays `0..n` at once, interleaved (for BVHs too big for the caches; the
/// same hits): `start` and `done` as for `interleave`, `f(context, ray, slot)` as `f` of
/// [`closest`]; `done` gets the closest `t` (∞ if none).
#[inline(always)]
pub fn closest_many<C, L>(
    bvh: &CwBvh,
    leaf: &[L],
    n: usize,
    mut start: impl FnMut(usize) -> Option<(Ray, C)>,
    mut f: impl FnMut(&mut C, &Ray, usize) -> f32,
    mut done: impl FnMut(usize, C, f32),
) {
    let start_inf = |i| start(i).map(|(r, c)| (r, (c, f32::INFINITY)));
    interleave(
        bvh,
        leaf,
        n,
        start_inf,
        |(c, best), r, slot| {
            let t = f(c, r, slot);
            if t < r.tmax {
                *best = t;
                r.tmax = t;
            }
            false
        },
        |i, (c, best), _, _| done(i, c, best),
    );
}

/// [`any`] for rays `0..n` at once, interleaved: `start`, `f` as for [`closest_many`]; `done`
/// gets whether the ray is blocked.
#[inline(always)]
pub fn any_many<C, L>(
    bvh: &CwBvh,
    leaf: &[L],
    n: usize,
    start: impl FnMut(usize) -> Option<(Ray, C)>,
    mut f: impl FnMut(&mut C, &Ray, usize) -> f32,
    mut done: impl FnMut(usize, bool),
) {
    interleave(
        bvh,
        leaf,
        n,
        start,
        |c, r, slot| f(c, r, slot) < r.tmax,
        |i, _, _, ended| done(i, ended),
    );
}

/// The closest hit: `f(ray, slot)` intersects leaf slot `slot` for `t < ray.tmax` and returns its
/// `t` (∞ for a miss); returns the smallest such `t` (∞ if none), as `CwBvh::ray_traverse`.
/// `leaf` is the per-slot data `f` reads first (prefetched).
/// `WIDE` as for [`walk`].
///
/// SAFETY: `WIDE` only on a CPU with AVX2 ([`crate::isa`]).
#[inline(always)]
pub unsafe fn closest<L, F: FnMut(&Ray, usize) -> f32, const WIDE: bool>(
    bvh: &CwBvh,
    mut ray: Ray,
    leaf: &[L],
    mut f: F,
) -> f32 {
    let mut best = f32::INFINITY;
    // SAFETY: the caller's contract.
    unsafe {
        walk::<L, WIDE>(
            bvh,
            &mut ray,
            leaf,
            #[inline(always)]
            |r, slot| {
                let t = f(r, slot);
                if t < r.tmax {
                    best = t;
                    r.tmax = t;
                }
                false
            },
        )
    };
    best
}

/// Whether any slot is hit: `f` as for [`closest`]; stops at the first `t < ray.tmax`, as
/// `CwBvh::ray_traverse_miss`.
/// `WIDE` as for [`walk`].
///
/// SAFETY: `WIDE` only on a CPU with AVX2 ([`crate::isa`]).
#[inline(always)]
pub unsafe fn any<L, F: FnMut(&Ray, usize) -> f32, const WIDE: bool>(
    bvh: &CwBvh,
    mut ray: Ray,
    leaf: &[L],
    mut f: F,
) -> bool {
    let mut hit = false;
    // SAFETY: the caller's contract.
    unsafe {
        walk::<L, WIDE>(
            bvh,
            &mut ray,
            leaf,
            #[inline(always)]
            |r, slot| {
                hit = f(r, slot) < r.tmax;
                hit
            },
        )
    };
    hit
}

//! CWBVH traversal with software prefetching, for large meshes whose incoherent traversal waits
//! on cache misses (node and leaf loads were the hottest instructions in `perf annotate`).
//!
//! This is obvhs's own traversal loop (its `traverse!` macro: the same child order and primitive
//! order as `CwBvh::ray_traverse` and `ray_traverse_miss`), over the CWBVH's nodes ([`Tree`]:
//! the top of the tree as float planes, [`crate::node`], the rest quantised, [`crate::qnode`];
//! the box tests differ only for grazing rays), so hits are bit for bit the same. Two additions: as soon as a node's
//! children are tested, the nodes of the hit inner children and the leaf data of the hit leaves
//! are prefetched, so their loads overlap the work on the siblings before them (only in BVHs too
//! big for the caches: in a small scene they are cached anyway and the prefetch is a tenth of a
//! shadow ray's instructions); and the stack is not zeroed per ray (obvhs's is, 256 bytes).
//!
//! [`closest_many`] and [`any_many`] run the same loop for many rays, a round of each of
//! [`LANES`] rays in turn ([`Walker`]), so that one ray's prefetched loads overlap the others'
//! work ([`crate::batch`]).

use crate::node::{Node8, NodeRay};
use crate::qnode::QuantisedRay;
use glam::Vec3A;
use obvhs::cwbvh::node::CwBvhNode;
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

/// The nodes of a BVH as the traversal reads them: node `i` is `planes[i]` (float planes) where
/// `i < planes.len()`, the top of the tree, else `nodes[i]` (the CWBVH's, quantised), with the
/// same tree under both (the CWBVH numbered breadth first, `crate::breadth`).
#[derive(Clone, Copy)]
pub(crate) struct Tree<'a> {
    pub planes: &'a [Node8],
    pub nodes: &'a [CwBvhNode],
}

/// What the loop needs of a visited node: its children's hit mask, first inner child index,
/// first primitive index and inner mask.
struct Visit {
    hitmask: u32,
    child_base_idx: u32,
    primitive_base_idx: u32,
    imask: u32,
}

/// The ray's constants for both node tests; the quantised test's are made at its first
/// quantised node (a small tree has none: making them for every ray was a tenth of a shadow
/// ray's instructions on the Cornell box).
#[derive(Clone, Copy)]
struct NodeRays {
    planes: NodeRay,
    quantised: Option<QuantisedRay>,
    oct_inv4: u32,
}

impl NodeRays {
    #[inline(always)]
    fn new(ray: &Ray) -> NodeRays {
        let oct_inv4 = octant_inv4(ray.direction);
        NodeRays {
            planes: NodeRay::new(ray, oct_inv4),
            quantised: None,
            oct_inv4,
        }
    }

    /// The test of node `i` of `tree` in whichever form it has there. `WIDE` as for [`walk`];
    /// `ALL_PLANES`: every node of `tree` has the float-plane form.
    ///
    /// SAFETY: `WIDE` only on a CPU with AVX2.
    #[inline(always)]
    unsafe fn visit<const WIDE: bool, const ALL_PLANES: bool>(
        &mut self,
        tree: Tree,
        i: usize,
        ray: &Ray,
    ) -> Visit {
        if ALL_PLANES || i < tree.planes.len() {
            let n = &tree.planes[i];
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `WIDE` only with AVX2 (the caller's contract).
            let hitmask = if WIDE {
                unsafe { self.planes.intersect_avx2(n, ray.tmax) }
            } else {
                self.planes.intersect(n, ray.tmax)
            };
            #[cfg(not(target_arch = "x86_64"))]
            let hitmask = self.planes.intersect(n, ray.tmax);
            return Visit {
                hitmask,
                child_base_idx: n.child_base_idx,
                primitive_base_idx: n.primitive_base_idx,
                imask: n.imask,
            };
        }
        let n = &tree.nodes[i];
        let q = *self.quantised.get_or_insert_with(|| QuantisedRay::new(ray));
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above.
        let hitmask = if WIDE {
            unsafe { q.intersect_avx2(n, ray, self.oct_inv4) }
        } else {
            q.intersect(n, ray, self.oct_inv4)
        };
        #[cfg(not(target_arch = "x86_64"))]
        let hitmask = q.intersect(n, ray, self.oct_inv4);
        Visit {
            hitmask,
            child_base_idx: n.child_base_idx,
            primitive_base_idx: n.primitive_base_idx,
            imask: n.imask as u32,
        }
    }
}

/// Prefetches what traversal will load next below node `v`: the hit inner children's nodes (in
/// their form) and the first and last slot of `leaf` data of the hit leaves.
#[inline(always)]
fn prefetch_children<L>(tree: Tree, v: &Visit, oct_inv4: u32, leaf: &[L]) {
    let mut inner = v.hitmask >> 24;
    while inner != 0 {
        let bit = inner.trailing_zeros();
        inner &= inner - 1;
        // As the traversal computes the child index (obvhs's `traverse!`).
        let slot = bit ^ (oct_inv4 & 0xff);
        let rel = (v.imask & !(u32::MAX << slot)).count_ones();
        let i = (v.child_base_idx + rel) as usize;
        if let Some(n) = tree.planes.get(i) {
            let p = (n as *const Node8).cast::<u8>();
            for line in 0..std::mem::size_of::<Node8>() / 64 {
                prefetch(p.wrapping_add(64 * line), 1);
            }
        } else if let Some(n) = tree.nodes.get(i) {
            prefetch(n, std::mem::size_of::<CwBvhNode>());
        }
    }
    let prims = v.hitmask & 0x00ff_ffff;
    if prims != 0 {
        let first = v.primitive_base_idx as usize + prims.trailing_zeros() as usize;
        let last = v.primitive_base_idx as usize + (31 - prims.leading_zeros()) as usize;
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
    node_rays: NodeRays,
    stack: Stack,
    current: (u32, u32),
    prims: (u32, u32),
}

impl Walker {
    #[inline(always)]
    pub fn new(tree: Tree, ray: Ray) -> Walker {
        Walker {
            node_rays: NodeRays::new(&ray),
            ray,
            stack: Stack::new(),
            current: (
                0,
                if tree.nodes.is_empty() {
                    0
                } else {
                    0x8000_0000
                },
            ),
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
        tree: Tree,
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
            let oct_inv4 = self.node_rays.oct_inv4;
            let slot_index = (child_index_offset - 24) ^ (oct_inv4 & 0xff);
            let relative_index = (hits_imask & !(u32::MAX << slot_index)).count_ones();
            let i = (current.0 + relative_index) as usize;
            // SAFETY: the baseline form (`WIDE` false) runs anywhere.
            let v = unsafe { self.node_rays.visit::<false, false>(tree, i, ray) };
            if prefetch {
                prefetch_children(tree, &v, oct_inv4, leaf);
            }
            *current = (v.child_base_idx, (v.hitmask & 0xff00_0000) | v.imask);
            *prims = (v.primitive_base_idx, v.hitmask & 0x00ff_ffff);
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

/// obvhs's `traverse!` loop over `tree` for `ray`: `prim(ray, slot)` tests leaf slot `slot` (and
/// may lower `ray.tmax`, which later node tests use); it returns true to end the traversal.
/// [`Walker::step`] is one round of this loop (for interleaved rays); in one function the
/// state stays in registers (as a `Walker`, a shadow ray took 15 % more instructions).
///
/// `WIDE`: the node tests of the AVX2 form of the queries ([`NodeRay::intersect_avx2`],
/// [`QuantisedRay::intersect_avx2`]; the same hit masks as the baseline forms).
///
/// SAFETY: `WIDE` only on a CPU with AVX2 ([`crate::isa`]).
#[inline(always)]
unsafe fn walk<L, const WIDE: bool>(
    tree: Tree,
    ray: &mut Ray,
    leaf: &[L],
    prim: impl FnMut(&mut Ray, usize) -> bool,
) {
    // A tree of float planes only (a small scene) gets a loop without the quantised test: in
    // the loop holding both, the ray's plane constants did not stay in registers (the
    // Cornell box took 1 % more instructions a sample).
    // SAFETY: the caller's contract.
    unsafe {
        if tree.planes.len() == tree.nodes.len() {
            walk_in::<L, WIDE, true>(tree, ray, leaf, prim)
        } else {
            walk_in::<L, WIDE, false>(tree, ray, leaf, prim)
        }
    }
}

/// [`walk`]; `ALL_PLANES`: every node of `tree` has the float-plane form.
///
/// SAFETY: `WIDE` only on a CPU with AVX2 ([`crate::isa`]).
#[inline(always)]
unsafe fn walk_in<L, const WIDE: bool, const ALL_PLANES: bool>(
    tree: Tree,
    ray: &mut Ray,
    leaf: &[L],
    mut prim: impl FnMut(&mut Ray, usize) -> bool,
) {
    if tree.nodes.is_empty() {
        return;
    }
    let mut node_rays = NodeRays::new(ray);
    let oct_inv4 = node_rays.oct_inv4;
    let prefetch = tree.nodes.len() >= PREFETCH_FROM_NODES;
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
            let i = (current.0 + relative_index) as usize;
            // SAFETY: `WIDE` only with AVX2 (the caller's contract).
            let v = unsafe { node_rays.visit::<WIDE, ALL_PLANES>(tree, i, ray) };
            if prefetch {
                prefetch_children(tree, &v, oct_inv4, leaf);
            }
            current = (v.child_base_idx, (v.hitmask & 0xff00_0000) | v.imask);
            prims = (v.primitive_base_idx, v.hitmask & 0x00ff_ffff);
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
    tree: Tree,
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
                lanes[live] = Some((next, Walker::new(tree, ray), c));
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
            let alive = w.step(tree, leaf, true, |r, slot| {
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
    tree: Tree,
    leaf: &[L],
    n: usize,
    mut start: impl FnMut(usize) -> Option<(Ray, C)>,
    mut f: impl FnMut(&mut C, &Ray, usize) -> f32,
    mut done: impl FnMut(usize, C, f32),
) {
    let start_inf = |i| start(i).map(|(r, c)| (r, (c, f32::INFINITY)));
    interleave(
        tree,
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
    tree: Tree,
    leaf: &[L],
    n: usize,
    start: impl FnMut(usize) -> Option<(Ray, C)>,
    mut f: impl FnMut(&mut C, &Ray, usize) -> f32,
    mut done: impl FnMut(usize, bool),
) {
    interleave(
        tree,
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
    tree: Tree,
    mut ray: Ray,
    leaf: &[L],
    mut f: F,
) -> f32 {
    let mut best = f32::INFINITY;
    // SAFETY: the caller's contract.
    unsafe {
        walk::<L, WIDE>(
            tree,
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
    tree: Tree,
    mut ray: Ray,
    leaf: &[L],
    mut f: F,
) -> bool {
    let mut hit = false;
    // SAFETY: the caller's contract.
    unsafe {
        walk::<L, WIDE>(
            tree,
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

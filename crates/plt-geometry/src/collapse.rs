//! The BVH2 → CWBVH collapse of obvhs (`bvh2_to_cwbvh`, Ylitie et al. 2017 §3.1), in parallel.
//!
//! The collapse first fills, bottom-up, a table of 7 decisions per BVH2 node (the cheapest way to
//! cover its subtree with 1 to 7 + 1 CWBVH children: a leaf, an internal node, or distributing the
//! count over its two children), then walks the table top-down to emit the nodes ([`crate::emit`]).
//! On a 1 M-triangle mesh, on one thread, the table took 40 % of the collapse's time and the
//! emission the rest. A node's decisions depend only on its children's, so disjoint subtrees are
//! filled at once (`rayon::join`); this is obvhs's own arithmetic in its own order, so the table,
//! and the CWBVH emitted from it, are bit for bit `bvh2_to_cwbvh`'s, for any number of threads.

use crate::emit::Tree;
use obvhs::bvh2::Bvh2;
use obvhs::cwbvh::bvh2_to_cwbvh::{Decision, DecisionKind};
use obvhs::cwbvh::CwBvh;

/// obvhs's cost of a primitive relative to a node (`PRIM_COST` of `bvh2_to_cwbvh`).
const PRIM_COST: f32 = 0.3;

/// An unset distribution (obvhs's `INVALID`).
const INVALID: u8 = u8::MAX;

/// Subtrees below this depth are filled as parallel tasks, deeper ones on the task's thread.
const PARALLEL_DEPTH: u32 = 12;

/// `bvh2_to_cwbvh(bvh2, max_prims_per_leaf, true, false)`, the same CWBVH. `bvh2` must have one
/// primitive per leaf and be a tree (every node the child of one parent), as PLOC builds it.
pub fn collapse(bvh2: &Bvh2, max_prims_per_leaf: u32) -> CwBvh {
    if bvh2.nodes.is_empty() {
        return CwBvh::default();
    }
    let n = bvh2.nodes.len();
    let mut decisions = vec![Decision::default(); 7 * n];
    let table = Table(decisions.as_mut_ptr());
    fill(bvh2, table, 0, max_prims_per_leaf, 0);
    let tree = Tree {
        bvh2,
        decisions: &decisions,
    };
    let (nodes, primitive_indices) = tree.emit_all();
    CwBvh {
        nodes,
        primitive_indices,
        total_aabb: *bvh2.nodes[0].aabb(),
        exact_node_aabbs: None,
        uses_spatial_splits: bvh2.uses_spatial_splits,
    }
}

/// The decision table, 7 entries per BVH2 node, shared by the tasks that fill it.
#[derive(Clone, Copy)]
struct Table(*mut Decision);

// SAFETY: the tasks write the rows of disjoint subtrees (see `Table::row`).
unsafe impl Send for Table {}
unsafe impl Sync for Table {}

impl Table {
    /// The 7 decisions of `node`.
    ///
    /// SAFETY: the row must be in the table, and no other reference to it may be live: `fill`
    /// writes each node's row once, in the one task that visits the node (the BVH2 is a tree),
    /// and reads a child's row only after the child's task has ended (`rayon::join` returned).
    #[allow(clippy::mut_from_ref)]
    unsafe fn row(&self, node: usize) -> &mut [Decision; 7] {
        unsafe { &mut *(self.0.add(7 * node) as *mut [Decision; 7]) }
    }
}

/// Fills the decisions of `node`'s subtree (`calculate_cost_impl` of obvhs); returns the number
/// of primitives below it.
fn fill(bvh2: &Bvh2, table: Table, node: usize, max_prims_per_leaf: u32, depth: u32) -> u32 {
    let n = &bvh2.nodes[node];
    let half_area = n.aabb().half_area();
    if n.prim_count != 0 {
        assert_eq!(
            n.prim_count, 1,
            "the collapse expects one primitive per leaf"
        );
        let cost_leaf = half_area * (n.prim_count as f32) * PRIM_COST;
        // SAFETY: this task's node (see `Table::row`).
        for d in unsafe { table.row(node) } {
            d.kind = DecisionKind::LEAF;
            d.cost = cost_leaf;
        }
        return n.prim_count;
    }
    let (left, right) = (n.first_index as usize, n.first_index as usize + 1);
    let below = |child| fill(bvh2, table, child, max_prims_per_leaf, depth + 1);
    let num_primitives = if depth < PARALLEL_DEPTH {
        let (a, b) = rayon::join(|| below(left), || below(right));
        a + b
    } else {
        below(left) + below(right)
    };
    // SAFETY: the children's tasks have ended; this node's row is this task's.
    let (l, r, row) = unsafe { (*table.row(left), *table.row(right), table.row(node)) };

    // i = 0 (i = 1 in the paper): a leaf or an internal node.
    let cost_leaf = if num_primitives <= max_prims_per_leaf {
        (num_primitives as f32) * half_area * PRIM_COST
    } else {
        f32::INFINITY
    };
    let (mut cost_distribute, mut dl, mut dr) = (f32::INFINITY, INVALID, INVALID);
    for k in 0..7 {
        let c = l[k].cost + r[6 - k].cost;
        if c < cost_distribute {
            (cost_distribute, dl, dr) = (c, k as u8, 6 - k as u8);
        }
    }
    let cost_internal = cost_distribute + half_area;
    let d = &mut row[0];
    if cost_leaf < cost_internal {
        (d.kind, d.cost) = (DecisionKind::LEAF, cost_leaf);
    } else {
        (d.kind, d.cost) = (DecisionKind::INTERNAL, cost_internal);
    }
    (d.distribute_left, d.distribute_right) = (dl, dr);

    // i = 1..7 (2..8 in the paper): distribute i + 1 children over the two subtrees, or as i.
    for i in 1..7 {
        let (mut cost_distribute, mut dl, mut dr) = (row[i - 1].cost, INVALID, INVALID);
        for k in 0..i {
            let c = l[k].cost + r[i - k - 1].cost;
            if c < cost_distribute {
                (cost_distribute, dl, dr) = (c, k as u8, (i - k - 1) as u8);
            }
        }
        if dl != INVALID {
            let d = &mut row[i];
            d.cost = cost_distribute;
            d.kind = DecisionKind::DISTRIBUTE;
            (d.distribute_left, d.distribute_right) = (dl, dr);
        } else {
            row[i] = row[i - 1];
        }
    }
    num_primitives
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;
    use obvhs::aabb::Aabb;
    use obvhs::cwbvh::bvh2_to_cwbvh::bvh2_to_cwbvh;

    /// Random boxes of varied sizes (a triangle soup's), fixed seed.
    fn boxes(n: usize) -> Vec<Aabb> {
        let mut s = 0x9e37_79b9_7f4a_7c15u64;
        let mut u = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 40) as f32 / (1u64 << 24) as f32
        };
        (0..n)
            .map(|_| {
                let c = Vec3::new(u(), u(), u()) * 10.0;
                let e = Vec3::new(u(), u(), u()) * (0.02 + u() * u());
                Aabb::new((c - e).into(), (c + e).into())
            })
            .collect()
    }

    #[test]
    fn the_cwbvh_is_obvhs_own_for_any_thread_count() {
        for n in [1, 2, 3, 9, 1000, 60_000] {
            let b = boxes(n);
            let mut bvh2 = crate::bvh::ploc(&b);
            crate::bvh::reinsert(&mut bvh2);
            for tree in [bvh2, crate::bvh::median_bvh2(&b)] {
                for max_prims in [1, 2, 3] {
                    let theirs = bvh2_to_cwbvh(&tree, max_prims, true, false);
                    for threads in [1, 2, 3] {
                        let ours = rayon::ThreadPoolBuilder::new()
                            .num_threads(threads)
                            .build()
                            .unwrap()
                            .install(|| collapse(&tree, max_prims));
                        assert!(
                            ours == theirs,
                            "{n} boxes, {max_prims} per leaf, {threads} threads"
                        );
                    }
                }
            }
        }
    }
}

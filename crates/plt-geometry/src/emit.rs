//! The second half of the BVH2 → CWBVH collapse: emitting the CWBVH nodes from the decision table
//! ([`crate::collapse`]), in parallel, with obvhs's layout bit for bit.
//!
//! obvhs's converter (`Bvh2Converter::convert_to_cwbvh`) emits depth first on one thread: a node
//! takes the next free slots for its inner children and appends its leaves' primitives when it is
//! visited, then its inner children are visited in slot order. On a 1 M-triangle mesh that walk is
//! the largest serial part of the BVH build (a quarter of a second). Here the subtrees below
//! [`SPLIT_DEPTH`] are emitted first, each on its own by the same walk (in parallel, into buffers
//! of their own), and then the walk over the top levels splices each buffer in where the walk
//! would have emitted that subtree, shifting its node and primitive indices by where it lands.
//! Every node is computed with obvhs's arithmetic in its order (child gathering, octant order,
//! quantisation), so the result equals `bvh2_to_cwbvh`'s for any number of threads (tested in
//! [`crate::collapse`]); the table is read once, as there (it is large: 56 bytes a BVH2 node).

use glam::{UVec3, Vec3A};
use obvhs::bvh2::Bvh2;
use obvhs::cwbvh::bvh2_to_cwbvh::{Decision, DecisionKind};
use obvhs::cwbvh::node::CwBvhNode;
use obvhs::PerComponent;
use rayon::prelude::*;

/// obvhs's quantisation step: 1/255 of a node's extent (`cwbvh::DENOM`, private there).
const DENOM: f32 = 1.0 / 255.0;

/// An unused child slot (obvhs's `INVALID32`).
const EMPTY: u32 = u32::MAX;

/// The CWBVH depth of the subtrees emitted as parallel tasks: up to 8³ of them, below a top of
/// at most 73 nodes that is emitted twice (once to find the subtrees, once to splice them).
const SPLIT_DEPTH: u32 = 3;

/// The BVH2 with its decision table.
pub(crate) struct Tree<'a> {
    pub bvh2: &'a Bvh2,
    /// 7 decisions per BVH2 node ([`crate::collapse`]).
    pub decisions: &'a [Decision],
}

/// A CWBVH, or a subtree of one emitted on its own (its root at index 0, its first primitive at 0).
#[derive(Default)]
struct Part {
    nodes: Vec<CwBvhNode>,
    prims: Vec<u32>,
}

/// What the walk does on reaching a node at [`SPLIT_DEPTH`].
enum AtSplit<'p> {
    /// Go on (a subtree's own walk, or the whole tree on one task).
    Descend,
    /// Record the node's BVH2 index, emit nothing below it.
    Collect(&'p mut Vec<usize>),
    /// Splice in the next of these parts (the subtrees, in the order the walk meets them).
    Splice(std::slice::Iter<'p, Part>),
}

impl Tree<'_> {
    fn kind(&self, node: usize, i: usize) -> DecisionKind {
        self.decisions[7 * node + i].kind
    }

    /// The CWBVH children of BVH2 node `node` (obvhs's `get_children`: the subtrees its decision
    /// distributes over, left to right), appended to `children`.
    fn gather(&self, node: usize, i: usize, children: &mut [u32; 8], count: &mut usize) {
        let n = &self.bvh2.nodes[node];
        if n.is_leaf() {
            children[*count] = node as u32;
            *count += 1;
            return;
        }
        let d = &self.decisions[7 * node + i];
        let (left, right) = (n.first_index as usize, n.first_index as usize + 1);
        for (child, k) in [(left, d.distribute_left), (right, d.distribute_right)] {
            debug_assert!(k < 7);
            if self.kind(child, k as usize) == DecisionKind::DISTRIBUTE {
                self.gather(child, k as usize, children, count);
            } else {
                children[*count] = child as u32;
                *count += 1;
            }
        }
    }

    /// obvhs's `order_children`: the children in the slots of the octant order of their centroids
    /// about the node's (greedy assignment of the cheapest slot).
    fn order(&self, node: usize, children: &mut [u32; 8], count: usize) {
        let p = self.bvh2.nodes[node].aabb().center();
        // cost[c][s]: child c's centroid offset along octant s's diagonal.
        let mut cost = [[f32::MAX; 8]; 8];
        for (c, row) in cost.iter_mut().enumerate().take(count) {
            let v = self.bvh2.nodes[children[c] as usize].aabb().center() - p;
            for (s, slot) in row.iter_mut().enumerate() {
                let d = Vec3A::new(
                    if s & 0b100 != 0 { -1.0 } else { 1.0 },
                    if s & 0b010 != 0 { -1.0 } else { 1.0 },
                    if s & 0b001 != 0 { -1.0 } else { 1.0 },
                );
                *slot = d.dot(v);
            }
        }
        let mut assignment = [usize::MAX; 8];
        let mut filled = [false; 8];
        loop {
            let (mut min_cost, mut min_slot, mut min_index) = (f32::MAX, usize::MAX, usize::MAX);
            for c in 0..count {
                if assignment[c] == usize::MAX {
                    for (s, &f) in filled.iter().enumerate() {
                        if !f && cost[c][s] < min_cost {
                            (min_cost, min_slot, min_index) = (cost[c][s], s, c);
                        }
                    }
                }
            }
            if min_slot == usize::MAX {
                break;
            }
            filled[min_slot] = true;
            assignment[min_index] = min_slot;
        }
        let original = std::mem::replace(children, [EMPTY; 8]);
        for c in 0..count {
            children[assignment[c]] = original[c];
        }
    }

    /// Appends the primitives below BVH2 node `node`, left to right (obvhs's `count_primitives`);
    /// returns how many.
    fn push_prims(&self, prims: &mut Vec<u32>, node: usize) -> u32 {
        let n = &self.bvh2.nodes[node];
        if n.is_leaf() {
            debug_assert_eq!(n.prim_count, 1);
            prims.push(self.bvh2.primitive_indices[n.first_index as usize]);
            return 1;
        }
        self.push_prims(prims, n.first_index as usize)
            + self.push_prims(prims, n.first_index as usize + 1)
    }

    /// obvhs's `convert_to_cwbvh_impl`: writes the CWBVH node of BVH2 node `bvh2` at `index` of
    /// `out` (a slot its parent holds for it), then its inner children's subtrees, or at
    /// [`SPLIT_DEPTH`] what `split` says.
    fn walk(&self, out: &mut Part, index: usize, bvh2: usize, depth: u32, split: &mut AtSplit) {
        let aabb = self.bvh2.nodes[bvh2].aabb();
        let node_p = aabb.min;
        let e = ((aabb.max - aabb.min).max(Vec3A::splat(1e-20)) * DENOM)
            .log2()
            .ceil()
            .exp2();
        let rcp_e = 1.0 / e;
        let e: UVec3 = e.per_comp(|c: f32| c.to_bits() >> 23);
        let mut node = CwBvhNode {
            p: node_p.into(),
            e: [e.x as u8, e.y as u8, e.z as u8],
            imask: 0,
            child_base_idx: out.nodes.len() as u32,
            primitive_base_idx: out.prims.len() as u32,
            ..Default::default()
        };
        let (mut children, mut count) = ([EMPTY; 8], 0);
        self.gather(bvh2, 0, &mut children, &mut count);
        self.order(bvh2, &mut children, count);
        let (mut inner, mut num_inner, mut num_prims) = ([0usize; 8], 0, 0u32);
        for (i, &child) in children.iter().enumerate() {
            if child == EMPTY {
                continue;
            }
            let child_aabb = self.bvh2.nodes[child as usize].aabb();
            // obvhs's padding (0) kept in its place, so that signed zeros round as there.
            const PAD: f32 = 0.0;
            let min = ((child_aabb.min - node_p - PAD) * rcp_e).floor();
            let max = ((child_aabb.max - node_p + PAD) * rcp_e).ceil();
            let min = min.clamp(Vec3A::ZERO, Vec3A::splat(255.0));
            let max = max.clamp(Vec3A::ZERO, Vec3A::splat(255.0));
            node.child_min_x[i] = min.x as u8;
            node.child_min_y[i] = min.y as u8;
            node.child_min_z[i] = min.z as u8;
            node.child_max_x[i] = max.x as u8;
            node.child_max_y[i] = max.y as u8;
            node.child_max_z[i] = max.z as u8;
            match self.kind(child as usize, 0) {
                DecisionKind::LEAF => {
                    let n = self.push_prims(&mut out.prims, child as usize);
                    // The three highest bits: the primitive count in unary.
                    let unary = match n {
                        1 => 0b0010_0000,
                        2 => 0b0110_0000,
                        3 => 0b1110_0000,
                        _ => unreachable!("a CWBVH leaf of {n} primitives"),
                    };
                    node.child_meta[i] = num_prims as u8 | unary;
                    num_prims += n;
                }
                DecisionKind::INTERNAL => {
                    node.imask |= 1 << i;
                    node.child_meta[i] = (24 + i as u8) | 0b0010_0000;
                    inner[num_inner] = child as usize;
                    num_inner += 1;
                }
                DecisionKind::DISTRIBUTE => unreachable!("a distributing child"),
            }
        }
        let base = out.nodes.len();
        out.nodes.resize(base + num_inner, CwBvhNode::default());
        out.nodes[index] = node;
        for (j, &child) in inner[..num_inner].iter().enumerate() {
            if depth + 1 < SPLIT_DEPTH {
                self.walk(out, base + j, child, depth + 1, split);
                continue;
            }
            match split {
                AtSplit::Descend => self.walk(out, base + j, child, depth + 1, split),
                AtSplit::Collect(roots) => roots.push(child),
                AtSplit::Splice(parts) => {
                    let part = parts.next().expect("a part for every subtree");
                    splice(out, base + j, part);
                }
            }
        }
    }

    /// The subtree of BVH2 node `bvh2` on its own: its root at 0.
    fn part(&self, bvh2: usize) -> Part {
        let mut part = Part {
            nodes: vec![CwBvhNode::default()],
            prims: Vec::new(),
        };
        self.walk(&mut part, 0, bvh2, SPLIT_DEPTH, &mut AtSplit::Descend);
        part
    }

    /// The CWBVH's nodes and primitive indices (obvhs's converter's output for this table).
    pub fn emit_all(&self) -> (Vec<CwBvhNode>, Vec<u32>) {
        // The top levels, collecting the subtrees at the split depth in the order the walk meets
        // them; a tree that ends above the split is then whole.
        let mut roots = Vec::new();
        let mut top = Part {
            nodes: vec![CwBvhNode::default()],
            prims: Vec::new(),
        };
        self.walk(&mut top, 0, 0, 0, &mut AtSplit::Collect(&mut roots));
        if roots.is_empty() {
            return (top.nodes, top.prims);
        }
        let parts: Vec<Part> = roots.par_iter().map(|&r| self.part(r)).collect();
        let total: usize = parts.iter().map(|p| p.nodes.len()).sum();
        let mut out = Part {
            nodes: Vec::with_capacity(top.nodes.len() + total),
            prims: Vec::with_capacity(self.bvh2.primitive_indices.len()),
        };
        out.nodes.push(CwBvhNode::default());
        self.walk(&mut out, 0, 0, 0, &mut AtSplit::Splice(parts.iter()));
        (out.nodes, out.prims)
    }
}

/// Writes `part`'s root at `index` of `out` and appends the rest of its nodes and its primitives,
/// their indices shifted to where they land: a part's node k ≥ 1 goes to the end of `out` + k − 1,
/// its primitive p to the end of `out`'s primitives + p.
fn splice(out: &mut Part, index: usize, part: &Part) {
    let (nodes, prims) = (out.nodes.len() as u32, out.prims.len() as u32);
    let shift = |mut n: CwBvhNode| {
        // A node's child base is the next free slot when it was emitted: ≥ 1 in a part.
        n.child_base_idx = nodes + n.child_base_idx - 1;
        n.primitive_base_idx += prims;
        n
    };
    out.nodes[index] = shift(part.nodes[0]);
    out.nodes.extend(part.nodes[1..].iter().map(|&n| shift(n)));
    out.prims.extend_from_slice(&part.prims);
}

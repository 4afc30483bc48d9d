//! A CWBVH's nodes renumbered breadth first: the same tree (each node's children in the same
//! slots and order, the same leaves and primitive order, so traversal visits the same nodes in
//! the same order), with the top levels at the lowest indices. The traversal reads the first
//! nodes in float-plane form ([`crate::node`]); in obvhs's depth-first numbering the first
//! nodes would be one path down the tree, not its top.

use obvhs::cwbvh::CwBvh;

/// Renumbers the nodes of `bvh` breadth first, block by block: a node's inner children stay a
/// contiguous block in slot order (the traversal finds child `k` at `child_base_idx` + the
/// number of inner children before it). The nodes end up in huge pages where large.
pub(crate) fn renumber(bvh: &mut CwBvh) {
    let nodes = &bvh.nodes;
    let mut order: Vec<u32> = Vec::with_capacity(nodes.len());
    let mut out = crate::huge::vec(nodes.len());
    if let Some(&root) = nodes.first() {
        out.push(root);
        order.push(0);
    }
    let mut next = 0;
    while next < out.len() {
        let count = out[next].imask.count_ones();
        let first = out[next].child_base_idx;
        out[next].child_base_idx = out.len() as u32;
        out.extend_from_slice(&nodes[first as usize..(first + count) as usize]);
        order.extend(first..first + count);
        next += 1;
    }
    assert_eq!(
        out.len(),
        nodes.len(),
        "a CWBVH is a tree reached from its root"
    );
    if let Some(exact) = &mut bvh.exact_node_aabbs {
        *exact = order.iter().map(|&i| exact[i as usize]).collect();
    }
    bvh.nodes = out;
}

#[cfg(test)]
mod tests {
    use super::*;
    use obvhs::aabb::Aabb;
    use obvhs::cwbvh::node::CwBvhNode;

    /// The subtree of `nodes[i]` as nested fields, without the node indices.
    fn shape(nodes: &[CwBvhNode], i: usize, out: &mut Vec<u64>) {
        let n = &nodes[i];
        out.extend([
            u64::from_le_bytes(n.child_meta),
            n.imask as u64,
            n.primitive_base_idx as u64,
            n.p.x.to_bits() as u64,
            u64::from_le_bytes(n.child_min_x) ^ u64::from_le_bytes(n.child_max_z),
        ]);
        for k in 0..n.imask.count_ones() {
            shape(nodes, (n.child_base_idx + k) as usize, out);
        }
    }

    /// The renumbered tree is the same tree, and its nodes are in breadth-first order: each
    /// node's children come after it, and the depth never decreases along the array.
    #[test]
    fn renumbering_keeps_the_tree_and_puts_its_top_first() {
        let mut s = 0x2545_f491_4f6c_dd1du64;
        let mut u = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 40) as f32 / (1u64 << 24) as f32
        };
        let boxes: Vec<Aabb> = (0..20_000)
            .map(|_| {
                let c = glam::Vec3A::new(u(), u(), u()) * 50.0;
                Aabb::new(c, c + 0.2)
            })
            .collect();
        let mut bvh = crate::bvh::build(boxes);
        let before = bvh.nodes.clone();
        renumber(&mut bvh);
        assert_ne!(before, bvh.nodes, "obvhs numbers depth first");
        let (mut a, mut b) = (Vec::new(), Vec::new());
        shape(&before, 0, &mut a);
        shape(&bvh.nodes, 0, &mut b);
        assert_eq!(a, b);
        assert_eq!(a.len(), 5 * before.len(), "every node is in the tree once");
        let mut depth = vec![0usize; bvh.nodes.len()];
        for (i, n) in bvh.nodes.iter().enumerate() {
            for k in 0..n.imask.count_ones() {
                let c = (n.child_base_idx + k) as usize;
                assert!(c > i);
                depth[c] = depth[i] + 1;
            }
        }
        assert!(depth.windows(2).all(|w| w[0] <= w[1]));
        assert!(depth.last() > Some(&3));
    }
}

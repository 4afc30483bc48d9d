//! Building obvhs's CWBVH over primitive boxes, guarded against pathological inputs.
//!
//! The normal path is obvhs's own (`build_cwbvh`: PLOC, reinsertion, BVH2 → CWBVH collapse). PLOC
//! merges mutual nearest neighbours with a one-sided tie break, so many coincident boxes (duplicated
//! geometry) merge one pair per pass into a chain as deep as their number; that overflows obvhs's
//! 32-entry CWBVH traversal stack (a panic at render time). We therefore measure the BVH2's depth and,
//! when it exceeds what the traversal stack can hold, build a balanced object-median BVH2 instead
//! (depth ⌈log₂ n⌉), which obvhs then collapses as usual.

use glam::Vec3;
use obvhs::aabb::Aabb;
use obvhs::bvh2::node::Bvh2Node;
use obvhs::bvh2::reinsertion::ReinsertionOptimizer;
use obvhs::bvh2::Bvh2;
use obvhs::cwbvh::CwBvh;
use obvhs::ploc::{PlocBuilder, PlocSearchDistance};
use obvhs::BvhBuildParams;

/// BVH2 depth above which the CWBVH could exceed the traversal stack: collapsing into 8-wide nodes
/// divides the depth by at least 3 (balanced subtrees), and the stack holds 32 levels.
const MAX_BVH2_DEPTH: usize = 90;

/// Builds the CWBVH; `primitive_indices` of the result map leaf slots to indices into `boxes`.
///
/// obvhs's passes run in parallel in the caller's rayon pool, and give the same BVH for any
/// number of threads: PLOC's neighbour search and reinsertion's candidate search are per node,
/// its sorts are deterministic (rayon's quicksort splits the same way however many threads run
/// it; rdst's radix sorts below 4 M keys are stable or sequential per bucket). Above that, rdst
/// may pick its thread-dependent regions sort for reinsertion's candidates, so very large levels
/// are reinserted on one thread. The only recursive pass, the collapse, sees a BVH2 at most
/// [`MAX_BVH2_DEPTH`] deep, so the caller's stack suffices.
pub fn build(boxes: Vec<Aabb>) -> CwBvh {
    let mut bvh2 = ploc(&boxes);
    if boxes.len() > ONE_THREAD_REINSERTION_ABOVE {
        rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .expect("cannot start a one-thread pool")
            .install(|| reinsert(&mut bvh2));
    } else {
        reinsert(&mut bvh2);
    }
    if depth(&bvh2) > MAX_BVH2_DEPTH {
        bvh2 = median_bvh2(&boxes);
    }
    drop(boxes);
    collapse(&bvh2)
}

/// Primitives above which reinsertion could sort more than 4 M candidates (a fifth of the
/// primitives, see `ReinsertionOptimizer::find_candidates`), where rdst's choice depends on the
/// thread count.
const ONE_THREAD_REINSERTION_ABOVE: usize = 16_000_000;

/// The build parameters: obvhs's medium preset with PLOC's neighbour search over 6 nodes either
/// side instead of 14. On the 1 M-triangle bench mesh that is a third less PLOC time and a
/// slightly lower SAH cost of the collapsed tree (10.24 against 10.32 root areas), with the same
/// traversal speed and the same hits.
const PARAMS: BvhBuildParams = BvhBuildParams {
    ploc_search_distance: PlocSearchDistance::Low,
    ..BvhBuildParams::medium_build()
};

/// Stage 1 of [`build`]: PLOC's BVH2 over `boxes` (one primitive per leaf).
pub fn ploc(boxes: &[Aabb]) -> Bvh2 {
    let n = boxes.len();
    PlocBuilder::with_capacity(n).build(
        PARAMS.ploc_search_distance,
        boxes,
        (0..n as u32).collect(),
        PARAMS.sort_precision,
        PARAMS.search_depth_threshold,
    )
}

/// Stage 2 of [`build`]: reinsertion of the BVH2's nodes where they lower its SAH cost.
pub fn reinsert(bvh2: &mut Bvh2) {
    ReinsertionOptimizer::default().run(bvh2, PARAMS.reinsertion_batch_ratio, None);
}

/// Stage 3 of [`build`]: the BVH2 collapsed into the CWBVH (up to 3 primitives per leaf), as
/// obvhs's `bvh2_to_cwbvh` does it ([`crate::collapse`]).
pub fn collapse(bvh2: &Bvh2) -> CwBvh {
    crate::collapse::collapse(bvh2, PARAMS.max_prims_per_leaf.clamp(1, 3))
}

/// Depth of a BVH2 (leaves count 1), without recursion.
pub fn depth(bvh: &Bvh2) -> usize {
    if bvh.nodes.is_empty() {
        return 0;
    }
    let mut max = 0;
    let mut stack = vec![(0usize, 1usize)];
    while let Some((i, d)) = stack.pop() {
        max = max.max(d);
        let node = &bvh.nodes[i];
        if !node.is_leaf() {
            stack.push((node.first_index as usize, d + 1));
            stack.push((node.first_index as usize + 1, d + 1));
        }
    }
    max
}

/// A balanced BVH2: split at the median centroid along the widest centroid axis; one primitive per
/// leaf (what `bvh2_to_cwbvh` expects).
pub fn median_bvh2(boxes: &[Aabb]) -> Bvh2 {
    let n = boxes.len();
    let centroid = |i: u32| -> Vec3 { boxes[i as usize].center().into() };
    let mut idx: Vec<u32> = (0..n as u32).collect();
    let mut nodes = vec![Bvh2Node::default()];
    let mut stack = vec![(0usize, 0usize, n)];
    while let Some((node, s, e)) = stack.pop() {
        let mut aabb = Aabb::empty();
        let (mut clo, mut chi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        for &i in &idx[s..e] {
            aabb = aabb.union(&boxes[i as usize]);
            clo = clo.min(centroid(i));
            chi = chi.max(centroid(i));
        }
        if e - s == 1 {
            nodes[node] = Bvh2Node::new(aabb, 1, s as u32);
            continue;
        }
        let ext = chi - clo;
        let axis = if ext.x >= ext.y && ext.x >= ext.z {
            0
        } else if ext.y >= ext.z {
            1
        } else {
            2
        };
        let mid = (s + e) / 2;
        idx[s..e].select_nth_unstable_by(mid - s, |&a, &b| {
            centroid(a)[axis].total_cmp(&centroid(b)[axis])
        });
        let first = nodes.len();
        nodes.push(Bvh2Node::default());
        nodes.push(Bvh2Node::default());
        nodes[node] = Bvh2Node::new(aabb, 0, first as u32);
        stack.push((first, s, mid));
        stack.push((first + 1, mid, e));
    }
    Bvh2 {
        nodes,
        primitive_indices: idx,
        ..Default::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The triangle boxes of a bumpy 520² grid: 540 800, above every size at which obvhs's
    /// passes go parallel (500 000 for PLOC's first, 4000 for its search).
    fn terrain_boxes() -> Vec<Aabb> {
        const N: usize = 520;
        let p = |i: usize, j: usize| {
            let (x, z) = (i as f32 / N as f32, j as f32 / N as f32);
            Vec3::new(x, 0.05 * (9.0 * x).sin() * (7.0 * z).cos(), z)
        };
        let tri =
            |a: Vec3, b: Vec3, c: Vec3| Aabb::new(a.min(b).min(c).into(), a.max(b).max(c).into());
        (0..N * N)
            .flat_map(|k| {
                let (i, j) = (k % N, k / N);
                let (a, b, c, d) = (p(i, j), p(i + 1, j), p(i, j + 1), p(i + 1, j + 1));
                [tri(a, c, b), tri(b, c, d)]
            })
            .collect()
    }

    /// The nodes' float field (their origin) bit for bit: `==` takes −0 for +0.
    fn origin_bits(b: &CwBvh) -> Vec<[u32; 3]> {
        b.nodes
            .iter()
            .map(|n| n.p.to_array().map(f32::to_bits))
            .collect()
    }

    #[test]
    fn the_bvh_does_not_depend_on_the_thread_count() {
        let boxes = terrain_boxes();
        let with = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| build(boxes.clone()))
        };
        let one = with(1);
        for threads in [2, 3] {
            let other = with(threads);
            assert!(other == one, "{threads} threads build another BVH than one");
            assert!(
                origin_bits(&other) == origin_bits(&one),
                "{threads} threads: signs of zeros differ"
            );
        }
    }

    #[test]
    fn coincident_boxes_get_a_shallow_tree() {
        let b = Aabb::new(Vec3::ZERO.into(), Vec3::ONE.into());
        let boxes = vec![b; 5000];
        let m = median_bvh2(&boxes);
        assert_eq!(depth(&m), 14, "⌈log₂ 5000⌉ + 1 levels");
        let mut seen = m.primitive_indices.clone();
        seen.sort();
        assert_eq!(seen, (0..5000).collect::<Vec<u32>>());
    }
}

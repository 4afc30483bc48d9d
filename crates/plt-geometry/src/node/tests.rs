use super::*;
use obvhs::aabb::Aabb;
use obvhs::cwbvh::CwBvh;

/// A xorshift generator of floats in [0, 1).
fn uniform(mut s: u64) -> impl FnMut() -> f32 {
    move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 40) as f32 / (1u64 << 24) as f32
    }
}

/// A CWBVH over small random boxes, and the boxes.
fn scene(u: &mut impl FnMut() -> f32) -> (CwBvh, Vec<Aabb>) {
    let boxes: Vec<Aabb> = (0..3000)
        .map(|_| {
            let c = Vec3A::new(u(), u(), u()) * 20.0 - 10.0;
            let e = Vec3A::new(u(), u(), u()) * 0.3;
            Aabb::new(c - e, c + e)
        })
        .collect();
    (crate::bvh::build(boxes.clone()), boxes)
}

/// Child `j`'s quantised box, exactly (f64): per axis (min, max).
fn exact_box(n: &CwBvhNode, j: usize) -> [(f64, f64); 3] {
    let e = n.compute_extent();
    let q = |lo: &[u8; 8], hi: &[u8; 8], a: usize| {
        let at = |b: u8| n.p[a] as f64 + b as f64 * e[a] as f64;
        (at(lo[j]), at(hi[j]))
    };
    [
        q(&n.child_min_x, &n.child_max_x, 0),
        q(&n.child_min_y, &n.child_max_y, 1),
        q(&n.child_min_z, &n.child_max_z, 2),
    ]
}

/// The float planes contain the quantised boxes, and are the nearest floats that do.
#[test]
fn planes_are_the_quantised_boxes_rounded_outwards() {
    let (bvh, _) = scene(&mut uniform(0x9e37_79b9_7f4a_7c15));
    let mut inexact = 0;
    for n in &bvh.nodes {
        let f = Node8::new(n);
        for j in 0..8 {
            for (a, (lo, hi)) in exact_box(n, j).into_iter().enumerate() {
                let (flo, fhi) = (f.planes[a][j], f.planes[a + MAX][j]);
                assert!(flo as f64 <= lo && crate::ray::next_float_up(flo) as f64 > lo);
                assert!(fhi as f64 >= hi && (crate::ray::next_float_down(fhi) as f64) < hi);
                inexact += (flo as f64 != lo) as u32 + (fhi as f64 != hi) as u32;
            }
        }
    }
    // The scene's grids are not all float-aligned: some bounds had to be rounded.
    assert!(inexact > 0);
}

/// What the exact slab test says of a child, given the rounding both forms may make.
#[derive(PartialEq, Debug)]
enum Exact {
    /// The box shrunk by the rounding margin is entered in [ε, tmax]: both tests must hit.
    Hit,
    /// The box grown by the margin is not: both tests must miss.
    Miss,
    /// Within rounding of the box's surface (a grazing ray): either answer is right.
    Graze,
}

/// The exact (f64) slab test of child `j` of `n` for the ray `(o, inv, tmax)`, with a margin
/// per axis above the rounding of both forms (of `o − plane`, of the products, of the planes).
fn exact_test(n: &CwBvhNode, j: usize, o: Vec3A, inv: Vec3A, tmax: f32) -> Exact {
    let e = n.compute_extent();
    let slab = |grow: f64| {
        let (mut near, mut far) = (EPSILON as f64, tmax as f64);
        for (a, (lo, hi)) in exact_box(n, j).into_iter().enumerate() {
            let size = 256.0 * e[a] as f64;
            let m = grow
                * (1e-5 * ((n.p[a] - o[a]).abs() as f64 + size)
                    + 1e-6 * (n.p[a].abs() as f64 + size));
            let (lo, hi) = (lo - m, hi + m);
            if lo > hi {
                return false;
            }
            let (t0, t1) = (
                (lo - o[a] as f64) * inv[a] as f64,
                (hi - o[a] as f64) * inv[a] as f64,
            );
            near = near.max(t0.min(t1));
            far = far.min(t0.max(t1));
        }
        near <= far
    };
    match (slab(-1.0), slab(1.0)) {
        (true, _) => Exact::Hit,
        (_, false) => Exact::Miss,
        _ => Exact::Graze,
    }
}

/// The float-plane test gives obvhs's CWBVH test's child masks, bit for bit in their layout
/// (traversal slots, primitive offsets), on every node of a BVH for rays of every octant,
/// axis-parallel ones (±0 components: inverse ±10³⁰), rays starting inside boxes, short and
/// unbounded ones; where the two differ the ray grazes the box within rounding, and where the
/// exact test is clear both agree with it. The SSE2, AVX2 and scalar forms agree bit for bit.
#[test]
fn hit_masks_equal_the_cwbvh_test_but_for_grazing_rays() {
    let mut u = uniform(0x853c_49e6_748f_ea9b);
    let (bvh, boxes) = scene(&mut u);
    let nodes = convert(&bvh.nodes);
    let (mut hit, mut miss, mut graze, mut differ) = (0u32, 0u32, 0u32, 0u32);
    let (mut inside_hits, mut axis_hits) = (0u32, 0u32);
    for k in 0..4000 {
        let mut d = Vec3A::new(u(), u(), u()) * 2.0 - 1.0;
        match k % 6 {
            0 => d.x = 0.0,
            1 => d = Vec3A::new(-0.0, 0.0, -1.0),
            2 => (d.y, d.z) = (-0.0, 0.0),
            _ => {}
        }
        // Every other ray starts inside a box of the scene (so inside its ancestors' boxes).
        let inside = k % 2 == 1;
        let o = if inside {
            let b = &boxes[(u() * boxes.len() as f32) as usize];
            b.min + (b.max - b.min) * Vec3A::new(u(), u(), u())
        } else {
            Vec3A::new(u(), u(), u()) * 24.0 - 12.0
        };
        let t_max = if k % 3 == 0 {
            f32::INFINITY
        } else {
            10.0 * u()
        };
        let ray = crate::Geometry::obvhs_ray(&crate::Ray {
            o: o.into(),
            d: d.into(),
            t_max,
        })
        .expect("a finite ray");
        let oct = crate::traverse::octant_inv4(d);
        let nr = NodeRay::new(&ray, oct);
        for (n, f) in bvh.nodes.iter().zip(&nodes) {
            let theirs = n.intersect_ray(&ray, oct);
            let ours = nr.intersect(f, ray.tmax);
            assert_eq!(ours, nr.intersect_scalar(f, ray.tmax), "ray {k}: scalar");
            #[cfg(target_arch = "x86_64")]
            if crate::isa::has_avx2() {
                // SAFETY: the CPU has AVX2.
                let wide = unsafe { nr.intersect_avx2(f, ray.tmax) };
                assert_eq!(wide, ours, "ray {k}: AVX2");
            }
            // Each child's part of a mask, as obvhs decodes it.
            let (bits8, index8) = n.get_child_and_index_bits(oct);
            let byte = |w: u64, j: usize| (w >> (8 * j)) as u32 & 0xff;
            let (mut all, mut rebuilt) = (0, 0);
            for j in 0..8 {
                let part = byte(bits8, j) << byte(index8, j);
                assert_eq!(part, f.child_mask(j, nr.oct8), "ray {k}: child {j}'s bits");
                if part == 0 {
                    continue;
                }
                all |= part;
                let (o_hit, t_hit) = (ours & part != 0, theirs & part != 0);
                rebuilt |= if o_hit { part } else { 0 };
                differ += (o_hit != t_hit) as u32;
                match exact_test(n, j, ray.origin, ray.inv_direction, ray.tmax) {
                    Exact::Hit => {
                        assert!(o_hit && t_hit, "ray {k}: a clear hit of child {j} missed");
                        hit += 1;
                        inside_hits += inside as u32;
                        axis_hits += (k % 6 < 3) as u32;
                    }
                    Exact::Miss => {
                        assert!(!o_hit && !t_hit, "ray {k}: a clear miss of child {j} hit");
                        miss += 1;
                    }
                    Exact::Graze => graze += 1,
                }
            }
            assert_eq!(ours, rebuilt, "ray {k}: bits outside the hit children's");
            assert_eq!(theirs & !all, 0);
        }
    }
    assert!(
        hit > 20_000 && miss > 1_000_000 && inside_hits > 5_000 && axis_hits > 5_000,
        "{hit} hits ({inside_hits} from inside, {axis_hits} axis-parallel), {miss} misses"
    );
    // Grazing rays are rare, and the two tests differ on fewer still.
    assert!(
        differ <= graze && graze * 1000 < hit + miss,
        "{differ} of {graze} grazing"
    );
    eprintln!("{hit} hits, {miss} misses, {graze} grazing, {differ} differ");
}

//! The O(1) weight from prefix sums against the loop over every vertex it replaces.

use super::*;
use glam::Vec3;
use plt_spectrum::SampledSpectrum;

/// The weight as the loop over both subpaths computed it before the prefix sums (the recurrence
/// of pbrt-v4's `MISWeight`, squared).
#[allow(clippy::too_many_arguments)]
fn loop_weight(
    light_image: bool,
    light: &[Vertex<4>],
    camera: &[Vertex<4>],
    s: usize,
    t: usize,
    qs: Option<&Vertex<4>>,
    pt: &Vertex<4>,
    r: &Reverse,
) -> f32 {
    let mut sum = 0.0f32;
    let cam_at = |i: usize| -> (f32, f32, bool) {
        let v = &camera[i];
        if i + 1 == t {
            (pt.pdf_fwd, r.pt_rev, false)
        } else if i + 2 == t {
            (v.pdf_fwd, r.pt_minus_rev.unwrap_or(v.pdf_rev), v.delta)
        } else {
            (v.pdf_fwd, v.pdf_rev, v.delta)
        }
    };
    let mut ri = 1.0f32;
    for i in (1..t).rev() {
        let (fwd, rev, delta) = cam_at(i);
        ri *= ratio2(rev, fwd);
        if !delta && !cam_at(i - 1).2 && (i > 1 || light_image) {
            sum += ri;
        }
    }
    if let Some(q) = qs {
        let light_at = |i: usize| -> (f32, f32, bool) {
            if i + 1 == s {
                (q.pdf_fwd, r.qs_rev.unwrap_or(0.0), false)
            } else if i + 2 == s {
                let v = &light[i];
                (v.pdf_fwd, r.qs_minus_rev.unwrap_or(v.pdf_rev), v.delta)
            } else {
                let v = &light[i];
                (v.pdf_fwd, v.pdf_rev, v.delta)
            }
        };
        let delta_light = if s == 1 { q } else { &light[0] }.delta_light;
        let mut ri = 1.0f32;
        for i in (0..s).rev() {
            let (fwd, rev, delta) = light_at(i);
            ri *= ratio2(rev, fwd);
            let prev_delta = if i > 0 {
                light_at(i - 1).2
            } else {
                delta_light
            };
            if !delta && !prev_delta {
                sum += ri;
            }
        }
    }
    let w = 1.0 / (1.0 + sum);
    if w.is_finite() {
        w
    } else {
        0.0
    }
}

/// A small deterministic generator (xorshift) for the random subpaths.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }
    /// A density over several decades, 0 (a delta) now and then.
    fn pdf(&mut self) -> f32 {
        if self.next() < 0.1 {
            0.0
        } else {
            10f32.powf(4.0 * self.next() - 2.0)
        }
    }
}

fn subpath(rng: &mut Rng, n: usize) -> Vec<Vertex<4>> {
    (0..n)
        .map(|_| {
            let mut v = Vertex::light(0, Vec3::ZERO, Vec3::Z, SampledSpectrum::splat(1.0), 0.0);
            v.pdf_fwd = rng.pdf();
            v.pdf_rev = rng.pdf();
            v.delta = rng.next() < 0.2;
            v.delta_light = rng.next() < 0.2;
            v
        })
        .collect()
}

/// Every strategy of random subpaths (deltas, zero densities, densities over four decades, with
/// and without lightImage, resampled endpoints for s = 1 and t = 1): the O(1) weight equals the
/// loop's to f32 rounding, and the weights are not trivial.
#[test]
fn prefix_sum_weights_equal_the_loop() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let (mut compared, mut between) = (0, 0);
    for round in 0..400 {
        let light_image = round % 3 != 0;
        let mut light = subpath(&mut rng, 1 + round % 7);
        let mut camera = subpath(&mut rng, 1 + (round / 7) % 8);
        camera[0].delta = false;
        set_prefix_sums(light_image, &mut light, &mut camera);
        let sampled = subpath(&mut rng, 2);
        for t in 1..=camera.len() {
            for s in 0..=light.len() {
                if s + t < 3 {
                    continue;
                }
                let qs = match s {
                    0 => None,
                    1 => Some(&sampled[0]),
                    _ => Some(&light[s - 1]),
                };
                let pt = if t == 1 { &sampled[1] } else { &camera[t - 1] };
                let r = Reverse {
                    pt_rev: rng.pdf(),
                    pt_minus_rev: (t > 1).then(|| rng.pdf()),
                    qs_rev: qs.map(|_| rng.pdf()),
                    qs_minus_rev: (s > 1).then(|| rng.pdf()),
                };
                let want = loop_weight(light_image, &light, &camera, s, t, qs, pt, &r);
                let got = weight_of(light_image, &light, &camera, s, t, qs, pt, &r);
                assert!(
                    (got - want).abs() <= 2e-6 * want.max(1e-30) + 1e-30,
                    "s {s} t {t}: {got} vs {want}"
                );
                compared += 1;
                between += (want > 1e-3 && want < 0.999) as usize;
            }
        }
    }
    assert!(
        compared > 5000 && between > compared / 4,
        "{compared} {between}"
    );
}

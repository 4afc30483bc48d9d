//! Samplers: one low-discrepancy sampler behind every Mitsuba 0.6 sampler name.
//!
//! Mitsuba 0.6 offers `independent`, `stratified`, `ldsampler`, `halton`, `hammersley` and `sobol`.
//! They differ only in how quickly they converge, not in what they converge to, so plt maps every
//! name onto one good sampler: a *padded, Owen-scrambled Sobol'* sampler (pbrt-v4's
//! `PaddedSobolSampler` with the fast Owen scrambler of Burley 2020). Each pair of dimensions is a
//! (0, 2)-sequence in base 2 — the first two Sobol' dimensions — whose sample index is permuted and
//! whose digits are Owen-scrambled with a hash of (pixel, dimension, seed). So every 2D projection is
//! well stratified for any sample count (best for powers of two), the dimensions are decorrelated, and
//! the value depends only on (pixel, sample index, dimension, seed): images are bit-identical for any
//! number of threads and any tile order.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `sampleCount` | integer | 4 | samples per pixel (honoured exactly; no power-of-two rounding) |
//! | `seed` | integer | 0 | seed of the scrambling; `RenderOptions::seed` overrides it |
//! | `dimension`, `scramble`, `resolution`, `maxDimension` | — | — | accepted and ignored (they tune the original samplers) |
//!
//! ```xml
//! <sampler type="ldsampler">
//!     <integer name="sampleCount" value="64"/>
//! </sampler>
//! ```

use glam::Vec2;
use plt_xml::{Error, Object, Result};

/// Every sampler name Mitsuba 0.6 knows; all map onto [`SamplerSettings`].
pub const SAMPLER_TYPES: &[&str] = &[
    "independent",
    "stratified",
    "ldsampler",
    "halton",
    "hammersley",
    "sobol",
];

/// Sampler parameters read from the scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SamplerSettings {
    pub sample_count: u32,
    pub seed: u64,
}

impl Default for SamplerSettings {
    fn default() -> Self {
        SamplerSettings {
            sample_count: 4,
            seed: 0,
        }
    }
}

impl SamplerSettings {
    /// Builds the settings from a `<sampler>` of any supported type.
    pub fn from_object(obj: &Object) -> Result<Self> {
        if !SAMPLER_TYPES.contains(&obj.plugin_type.as_str()) {
            return Err(Error::at(
                &obj.location,
                format!(
                    "unknown sampler type \"{}\" (expected one of {})",
                    obj.plugin_type,
                    SAMPLER_TYPES.join(", ")
                ),
            ));
        }
        let p = &obj.props;
        let count = p.int("sampleCount", 4)?;
        if !(1..=(1 << 24)).contains(&count) {
            return Err(Error::at(
                &obj.location,
                format!("sampleCount must be in 1..=16777216, got {count}"),
            ));
        }
        let seed = p.int("seed", 0)?;
        // Parameters that tune the original samplers; they do not change the converged image.
        for ignored in ["dimension", "scramble", "resolution", "maxDimension"] {
            let _ = p.get(ignored);
        }
        Ok(SamplerSettings {
            sample_count: count as u32,
            seed: seed as u64,
        })
    }
}

/// Dimensions whose per-pixel scrambles [`PixelSampler`] keeps between the samples of a pixel.
const CACHED_DIMENSIONS: usize = 48;

/// The sample stream of one pixel sample: call [`PixelSampler::next_1d`] / [`PixelSampler::next_2d`]
/// in a fixed order; the n-th call always returns the same value for the same (pixel, index, seed).
///
/// The scrambles of a dimension (two hashes of pixel, dimension and seed) do not depend on the
/// sample index, so one sampler made by [`PixelSampler::for_pixel`] and restarted per sample with
/// [`PixelSampler::start`] computes them once per pixel (for the first [`CACHED_DIMENSIONS`]
/// dimensions) instead of once per sample: the values are exactly those of [`PixelSampler::new`].
#[derive(Clone, Debug)]
pub struct PixelSampler {
    x: u32,
    y: u32,
    seed: u64,
    /// The block of `spp` samples whose scrambles `pixel_hash` and `scrambles` hold.
    block: u32,
    pixel_hash: u64,
    index: u32,
    spp: u32,
    /// `spp − 1` with all bits below its highest set: the permutation's mask.
    mask: u32,
    /// Lemire's constant for `v % spp` without a division (`u64::MAX / spp + 1`).
    fastmod: u64,
    dimension: u32,
    /// (h, mix64(h)) of each dimension below `cached`, for the current pixel and block.
    scrambles: [(u64, u64); CACHED_DIMENSIONS],
    cached: u32,
}

impl PixelSampler {
    /// The stream of sample `index` of pixel `(x, y)` (full-film coordinates) in a sequence made of
    /// blocks of `spp` samples.
    ///
    /// Indices `0..spp` are one padded, scrambled Sobol' block (stratified over all `spp`); an index
    /// beyond it (a time-budgeted render, or one resumed or extended past its first sample count)
    /// falls into block `index / spp`, whose scrambling seed is the seed mixed with the block number:
    /// a fresh, independently scrambled block. So every index gives a new sample, never a repeat, and
    /// indices below `spp` give exactly what they always gave.
    pub fn new(x: u32, y: u32, index: u32, spp: u32, seed: u64) -> Self {
        let mut s = PixelSampler::for_pixel(x, y, spp, seed);
        s.start(index);
        s
    }

    /// A sampler for the samples of pixel `(x, y)`; [`PixelSampler::start`] selects the sample.
    /// Starts at sample 0.
    pub fn for_pixel(x: u32, y: u32, spp: u32, seed: u64) -> Self {
        let spp = spp.max(1);
        let mut mask = spp - 1;
        mask |= mask >> 1;
        mask |= mask >> 2;
        mask |= mask >> 4;
        mask |= mask >> 8;
        mask |= mask >> 16;
        PixelSampler {
            x,
            y,
            seed,
            block: 0,
            pixel_hash: pixel_hash(x, y, seed),
            index: 0,
            spp,
            mask,
            fastmod: (u64::MAX / spp as u64).wrapping_add(1),
            dimension: 0,
            scrambles: [(0, 0); CACHED_DIMENSIONS],
            cached: 0,
        }
    }

    /// Restarts the stream at dimension 0 of sample `index` of this sampler's pixel: the same
    /// values as `PixelSampler::new(x, y, index, spp, seed)`.
    #[inline]
    pub fn start(&mut self, index: u32) {
        let (block, index) = if index < self.spp {
            (0, index)
        } else {
            (index / self.spp, index % self.spp)
        };
        if block != self.block {
            let seed = if block == 0 {
                self.seed
            } else {
                mix64(self.seed ^ (block as u64).wrapping_mul(0xa076_1d64_78bd_642f))
            };
            self.block = block;
            self.pixel_hash = pixel_hash(self.x, self.y, seed);
            self.cached = 0;
        }
        self.index = index;
        self.dimension = 0;
    }

    /// The scrambles (h, mix64(h)) of the next dimension.
    #[inline]
    fn dimension_hashes(&mut self) -> (u64, u64) {
        let d = self.dimension;
        self.dimension += 1;
        if d < self.cached {
            return self.scrambles[d as usize];
        }
        let h = mix64(self.pixel_hash ^ (d as u64).wrapping_mul(0xd1b5_4a32_d192_ed03));
        let hs = (h, mix64(h));
        // dimensions are drawn in order from 0, so the first uncached one is `cached`
        if (d as usize) < CACHED_DIMENSIONS {
            self.scrambles[d as usize] = hs;
            self.cached = d + 1;
        }
        hs
    }

    /// Element `i` of the permutation of `0..spp` selected by `p` ([`permutation_element`],
    /// with the mask and the modulo precomputed).
    #[inline]
    fn permuted(&self, p: u32) -> u32 {
        if self.spp <= 1 {
            return 0;
        }
        let v = permute_masked(self.index, self.spp, self.mask, p);
        if self.spp & self.mask == 0 {
            v & self.mask
        } else {
            fast_mod(v, self.fastmod, self.spp)
        }
    }

    /// The next 1D sample in [0, 1).
    #[inline(always)]
    pub fn next_1d(&mut self) -> f32 {
        let (h, _) = self.dimension_hashes();
        let i = self.permuted(h as u32);
        to_unit(owen_scramble_reversed(i, (h >> 32) as u32))
    }

    /// The next 2D sample in [0, 1)².
    #[inline(always)]
    pub fn next_2d(&mut self) -> Vec2 {
        let (h, h2) = self.dimension_hashes();
        let i = self.permuted(h as u32);
        Vec2::new(
            to_unit(owen_scramble_reversed(i, h2 as u32)),
            to_unit(owen_scramble_reversed(
                sobol_dim1_reversed(i),
                (h2 >> 32) as u32,
            )),
        )
    }
}

fn pixel_hash(x: u32, y: u32, seed: u64) -> u64 {
    mix64(((x as u64) | ((y as u64) << 32)) ^ mix64(seed.wrapping_add(0x9e37_79b9_7f4a_7c15)))
}

/// `v % d` by Lemire's method (exact for every u32 `v` and 1 < `d`; `m = u64::MAX / d + 1`).
#[inline]
fn fast_mod(v: u32, m: u64, d: u32) -> u32 {
    let low = m.wrapping_mul(v as u64);
    ((low as u128 * d as u128) >> 64) as u32
}

const ONE_MINUS_EPSILON: f32 = 1.0 - f32::EPSILON / 2.0;

fn to_unit(v: u32) -> f32 {
    (v as f32 * (1.0 / 4_294_967_296.0)).min(ONE_MINUS_EPSILON)
}

/// A 64-bit finaliser (splitmix64 / Murmur3 style): a bijective, well-mixing hash.
pub(crate) fn mix64(mut v: u64) -> u64 {
    v ^= v >> 31;
    v = v.wrapping_mul(0x7fb5_d329_728e_a185);
    v ^= v >> 27;
    v = v.wrapping_mul(0x81da_def4_bc2d_d44d);
    v ^= v >> 33;
    v
}

/// Sobol' dimension 1 (Pascal matrix mod 2) *bit-reversed*; with dimension 0 (whose reversed form
/// is the index itself) it forms a (0, 2)-sequence. Working in the reversed domain saves the bit
/// reversals the Owen scrambler would otherwise undo.
fn sobol_dim1_reversed(i: u32) -> u32 {
    // In the reversed domain column k of the matrix is (1 + x)^k over GF(2), so the result is the
    // index's bit polynomial I(y) evaluated at y = 1 + x (a Taylor shift). Splitting
    // I = L + y^s·H gives I(1 + x) = [L(1 + x) + H(1 + x)] + x^s·H(1 + x), as (1 + x)^s = 1 + x^s
    // for s a power of two: shift both halves, then add the high half into the low one, at every
    // level from single bits up. Branch-free, five steps instead of a loop over the index's bits.
    let mut r = i;
    r ^= (r >> 1) & 0x5555_5555;
    r ^= (r >> 2) & 0x3333_3333;
    r ^= (r >> 4) & 0x0f0f_0f0f;
    r ^= (r >> 8) & 0x00ff_00ff;
    r ^= (r >> 16) & 0x0000_ffff;
    r
}

/// Burley's fast hash-based Owen scrambling (pbrt-v4's `FastOwenScrambler`) of the value whose
/// bit reversal is `v_reversed`; returns the scrambled value (not reversed).
#[inline]
fn owen_scramble_reversed(mut v: u32, seed: u32) -> u32 {
    v ^= v.wrapping_mul(0x3d20_adea);
    v = v.wrapping_add(seed);
    v = v.wrapping_mul((seed >> 16) | 1);
    v ^= v.wrapping_mul(0x0552_6c56);
    v ^= v.wrapping_mul(0x53a2_2864);
    v.reverse_bits()
}

/// Element `i` of a pseudo-random permutation of `0..l` selected by `p` (Kensler 2013).
#[cfg(test)]
fn permutation_element(i: u32, l: u32, p: u32) -> u32 {
    if l <= 1 {
        return 0;
    }
    let mut w = l - 1;
    w |= w >> 1;
    w |= w >> 2;
    w |= w >> 4;
    w |= w >> 8;
    w |= w >> 16;
    permute_masked(i, l, w, p) % l
}

/// Kensler's permutation before the final `% l`, with `w` the mask of `l − 1` (all bits below its
/// highest set bit); the caller reduces the result modulo `l`.
#[inline]
fn permute_masked(mut i: u32, l: u32, w: u32, p: u32) -> u32 {
    loop {
        i ^= p;
        i = i.wrapping_mul(0xe170_893d);
        i ^= p >> 16;
        i ^= (i & w) >> 4;
        i ^= p >> 8;
        i = i.wrapping_mul(0x0929_eb3f);
        i ^= p >> 23;
        i ^= (i & w) >> 1;
        i = i.wrapping_mul(1 | (p >> 27));
        i = i.wrapping_mul(0x6935_fa69);
        i ^= (i & w) >> 11;
        i = i.wrapping_mul(0x74dc_b303);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0x9e50_1cc3);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0xc860_a3df);
        i &= w;
        i ^= i >> 5;
        if i < l {
            break;
        }
    }
    i.wrapping_add(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deterministic_per_pixel_index_seed() {
        let draw = |x, y, i, seed| {
            let mut s = PixelSampler::new(x, y, i, 16, seed);
            (s.next_2d(), s.next_1d(), s.next_2d())
        };
        assert_eq!(draw(3, 5, 7, 1), draw(3, 5, 7, 1));
        assert_ne!(draw(3, 5, 7, 1), draw(3, 5, 7, 2));
        assert_ne!(draw(3, 5, 7, 1), draw(4, 5, 7, 1));
        assert_ne!(draw(3, 5, 7, 1), draw(3, 5, 8, 1));
    }

    /// The reversed-domain shortcuts equal the textbook definitions: Sobol' dimension 1 by
    /// direction numbers v₁ = 2³¹, vₖ₊₁ = vₖ ⊕ (vₖ ≫ 1), then Owen scrambling with the reversal.
    #[test]
    fn reversed_domain_matches_definition() {
        fn sobol_dim1(mut i: u32) -> u32 {
            let (mut r, mut v) = (0u32, 1u32 << 31);
            while i != 0 {
                if i & 1 != 0 {
                    r ^= v;
                }
                i >>= 1;
                v ^= v >> 1;
            }
            r
        }
        // pbrt-v4's FastOwenScrambler, verbatim in structure: reverse, hash, reverse.
        fn owen(v: u32, seed: u32) -> u32 {
            let mut v = v.reverse_bits();
            v ^= v.wrapping_mul(0x3d20_adea);
            v = v.wrapping_add(seed);
            v = v.wrapping_mul((seed >> 16) | 1);
            v ^= v.wrapping_mul(0x0552_6c56);
            v ^= v.wrapping_mul(0x53a2_2864);
            v.reverse_bits()
        }
        for i in [0u32, 1, 2, 3, 7, 100, 4095, 65_537, u32::MAX] {
            assert_eq!(sobol_dim1_reversed(i), sobol_dim1(i).reverse_bits(), "{i}");
            assert_eq!(owen_scramble_reversed(i.reverse_bits(), 99), owen(i, 99));
        }
    }

    /// Indices past the block length are fresh samples: no index of blocks 1 and 2 reproduces a
    /// sample of block 0 (or of each other), while each block is itself stratified.
    #[test]
    fn indices_past_the_block_never_repeat_and_stay_stratified() {
        let n = 16u32;
        let draw = |i: u32| {
            let mut s = PixelSampler::new(5, 9, i, n, 3);
            (s.next_2d(), s.next_1d())
        };
        let all: Vec<_> = (0..3 * n).map(draw).collect();
        for i in 0..all.len() {
            for j in 0..i {
                assert_ne!(all[i], all[j], "indices {i} and {j} repeat");
            }
        }
        for block in 0..3usize {
            let mut strata = vec![0; n as usize];
            for (_, u1) in &all[block * n as usize..(block + 1) * n as usize] {
                strata[(u1 * n as f32) as usize] += 1;
            }
            assert!(strata.iter().all(|&c| c == 1), "block {block}: {strata:?}");
        }
    }

    /// The per-pixel sampler restarted per sample gives bit for bit what a fresh sampler per sample
    /// gives, for power-of-two and other sample counts, past the cached dimensions and past the
    /// first block (whose scrambles it then recomputes), in any order of the indices.
    #[test]
    fn restarted_sampler_matches_fresh_ones() {
        for spp in [1u32, 2, 3, 7, 16, 100] {
            let mut s = PixelSampler::for_pixel(13, 4, spp, 9);
            let indices: Vec<u32> = (0..2 * spp + 1).chain([0, spp + 1, 1, 5 * spp]).collect();
            for &i in &indices {
                let mut fresh = PixelSampler::new(13, 4, i, spp, 9);
                s.start(i);
                // 1D and 2D dimensions, in an order that differs from sample to sample
                for d in 0..(CACHED_DIMENSIONS as u32 + 5) {
                    if (d + i) % 3 == 0 {
                        assert_eq!(s.next_1d().to_bits(), fresh.next_1d().to_bits());
                    } else {
                        let (a, b) = (s.next_2d(), fresh.next_2d());
                        assert_eq!(
                            (a.x.to_bits(), a.y.to_bits()),
                            (b.x.to_bits(), b.y.to_bits())
                        );
                    }
                }
            }
        }
    }

    /// The branch-free Taylor shift equals the loop over the index's bits; Lemire's modulo and
    /// the masked permutation equal `%` and [`permutation_element`].
    #[test]
    fn shortcuts_match_the_plain_definitions() {
        fn dim1_loop(mut i: u32) -> u32 {
            let (mut r, mut v) = (0u32, 1u32);
            while i != 0 {
                if i & 1 != 0 {
                    r ^= v;
                }
                i >>= 1;
                v ^= v << 1;
            }
            r
        }
        let mut v = 0x1234_5678u32;
        for i in 0..(1u32 << 16) {
            assert_eq!(sobol_dim1_reversed(i), dim1_loop(i), "{i}");
            v = (mix64(v as u64 ^ i as u64) >> 7) as u32;
            assert_eq!(sobol_dim1_reversed(v), dim1_loop(v), "{v}");
            for d in [2u32, 3, 7, 100, 1000, 65_537, 1 << 24] {
                let m = (u64::MAX / d as u64).wrapping_add(1);
                assert_eq!(fast_mod(v, m, d), v % d, "{v} % {d}");
            }
        }
        assert_eq!(fast_mod(u32::MAX, (u64::MAX / 3) + 1, 3), u32::MAX % 3);
        for spp in [2u32, 3, 7, 16, 100, 256] {
            let s = PixelSampler::for_pixel(0, 0, spp, 0);
            for p in [0u32, 1, 0x1234_5678, u32::MAX] {
                for i in 0..spp {
                    let s = PixelSampler {
                        index: i,
                        ..s.clone()
                    };
                    assert_eq!(s.permuted(p), permutation_element(i, spp, p));
                }
            }
        }
    }

    #[test]
    fn permutation_is_a_bijection() {
        for l in [1u32, 2, 3, 7, 16, 100] {
            let mut seen = vec![false; l as usize];
            for i in 0..l {
                let j = permutation_element(i, l, 0x1234_5678);
                assert!(!seen[j as usize], "duplicate {j} for l = {l}");
                seen[j as usize] = true;
            }
        }
    }

    /// With 16 samples, each of the 16 strata [k/16, (k+1)/16) of a 1D dimension holds exactly one
    /// sample, and each of the 4×4 cells of a 2D dimension pair holds exactly one: the (0, 2)-sequence
    /// property survives the index permutation and the Owen scrambling.
    #[test]
    fn samples_are_stratified() {
        let n = 16u32;
        let mut strata_1d = vec![0; n as usize];
        let mut cells_2d = vec![0; n as usize];
        for i in 0..n {
            let mut s = PixelSampler::new(11, 2, i, n, 5);
            let u2 = s.next_2d();
            let u1 = s.next_1d();
            assert!((0.0..1.0).contains(&u1) && (0.0..1.0).contains(&u2.x));
            strata_1d[(u1 * n as f32) as usize] += 1;
            cells_2d[(u2.x * 4.0) as usize + 4 * (u2.y * 4.0) as usize] += 1;
        }
        assert!(strata_1d.iter().all(|&c| c == 1), "{strata_1d:?}");
        assert!(cells_2d.iter().all(|&c| c == 1), "{cells_2d:?}");
    }

    /// The mean of many scrambled samples is 1/2 within the Monte Carlo error of a uniform variable
    /// (σ = 1/√12 per sample; 5σ/√n with n = 4096 is 0.023, far looser than stratification gives).
    #[test]
    fn uniform_mean() {
        let mut sum = 0.0f64;
        let n = 4096;
        for p in 0..n {
            let mut s = PixelSampler::new(p, 0, 0, 1, 0);
            sum += s.next_1d() as f64;
        }
        assert!((sum / n as f64 - 0.5).abs() < 0.023);
    }
}

//! Separable image downsampling with a 2-lobe Lanczos filter, as Mitsuba 0.6's
//! `ReconstructionFilter::Resampler` does when it builds a MIP level (`TMIPMap`, `bitmap.cpp`).
//!
//! For a source of `s` texels and a target of `t < s` texels the filter is widened by
//! `scale = s / t`; target texel `i` (centre `(i + ½)·scale` in source texels) sums the
//! `⌈2·2·scale⌉` source texels from `⌊centre − 2·scale + ½⌋` on, weighted by
//! `lanczos((j + ½ − centre) / scale)` and normalised. Out-of-range source texels follow the wrap
//! mode. The result is clamped to `[0, max]` (Mitsuba clamps to `[0, 1]`; plt keeps HDR values
//! up to the level-0 maximum, which is 1 for LDR images), which removes the filter's ringing.

use super::bitmap::WrapMode;
use rayon::prelude::*;

/// Lanczos windowed sinc with 2 lobes (Mitsuba's `lanczos` filter, `lobes` = 2).
fn lanczos2(x: f32) -> f32 {
    let x = x.abs();
    if x < 1e-4 {
        1.0
    } else if x > 2.0 {
        0.0
    } else {
        let x1 = std::f32::consts::PI * x;
        let x2 = x1 / 2.0;
        x1.sin() * x2.sin() / (x1 * x2)
    }
}

/// Start index and normalised weights of every target texel of one axis.
struct Taps {
    start: Vec<i64>,
    weights: Vec<f32>,
    taps: usize,
}

impl Taps {
    fn new(source: usize, target: usize) -> Taps {
        let scale = source as f32 / target as f32;
        let radius = 2.0 * scale;
        let taps = (radius * 2.0).ceil() as usize;
        let mut start = Vec::with_capacity(target);
        let mut weights = Vec::with_capacity(target * taps);
        for i in 0..target {
            let centre = (i as f32 + 0.5) * scale;
            let s = (centre - radius + 0.5).floor() as i64;
            let w0 = weights.len();
            let mut sum = 0.0;
            for j in 0..taps {
                let w = lanczos2((s as f32 + j as f32 + 0.5 - centre) / scale);
                weights.push(w);
                sum += w;
            }
            if sum != 0.0 {
                weights[w0..].iter_mut().for_each(|w| *w /= sum);
            }
            start.push(s);
        }
        Taps {
            start,
            weights,
            taps,
        }
    }
}

/// Value of source texel `x` of a row/column of `n`, with the wrap mode.
#[inline]
fn lookup(line: impl Fn(usize) -> [f32; 3], x: i64, n: usize, wrap: WrapMode) -> [f32; 3] {
    match wrap.wrap(x, n) {
        Ok(i) => line(i),
        Err(v) => [v; 3],
    }
}

/// Downsamples a `w × h` RGB image (row-major, top row first) to `tw × th` (each ≤ the source).
#[allow(clippy::too_many_arguments)]
pub fn downsample(
    src: &[[f32; 3]],
    w: usize,
    h: usize,
    tw: usize,
    th: usize,
    wrap_u: WrapMode,
    wrap_v: WrapMode,
    max: f32,
) -> Vec<[f32; 3]> {
    // horizontal pass: w × h → tw × h
    let horizontal: Vec<[f32; 3]> = if tw == w {
        src.to_vec()
    } else {
        let taps = Taps::new(w, tw);
        let mut out = vec![[0.0; 3]; tw * h];
        out.par_chunks_mut(tw).enumerate().for_each(|(y, row)| {
            let line = |x: usize| src[y * w + x];
            for (i, o) in row.iter_mut().enumerate() {
                let mut acc = [0.0f32; 3];
                for j in 0..taps.taps {
                    let wt = taps.weights[i * taps.taps + j];
                    let v = lookup(line, taps.start[i] + j as i64, w, wrap_u);
                    (0..3).for_each(|c| acc[c] += v[c] * wt);
                }
                *o = acc;
            }
        });
        out
    };
    // vertical pass: tw × h → tw × th
    let taps = if th == h {
        None
    } else {
        Some(Taps::new(h, th))
    };
    let mut out = vec![[0.0; 3]; tw * th];
    out.par_chunks_mut(tw).enumerate().for_each(|(y, row)| {
        for (x, o) in row.iter_mut().enumerate() {
            let mut acc = [0.0f32; 3];
            match &taps {
                None => acc = horizontal[y * tw + x],
                Some(t) => {
                    let column = |yy: usize| horizontal[yy * tw + x];
                    for j in 0..t.taps {
                        let wt = t.weights[y * t.taps + j];
                        let v = lookup(column, t.start[y] + j as i64, h, wrap_v);
                        (0..3).for_each(|c| acc[c] += v[c] * wt);
                    }
                }
            }
            *o = acc.map(|v| if v.is_nan() { 0.0 } else { v.clamp(0.0, max) });
        }
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_image_stays_constant_and_weights_sum_to_one() {
        let src = vec![[0.3, 0.5, 0.7]; 8 * 6];
        let out = downsample(&src, 8, 6, 4, 3, WrapMode::Repeat, WrapMode::Clamp, 1.0);
        assert_eq!(out.len(), 12);
        for v in out {
            for (c, e) in v.iter().zip([0.3, 0.5, 0.7]) {
                assert!((c - e).abs() < 1e-5, "{c} vs {e}");
            }
        }
        let t = Taps::new(7, 4);
        for i in 0..4 {
            let s: f32 = t.weights[i * t.taps..(i + 1) * t.taps].iter().sum();
            assert!((s - 1.0).abs() < 1e-5);
        }
    }

    #[test]
    fn halving_preserves_the_mean_of_a_periodic_image() {
        // a repeat-wrapped image: the normalised, symmetric filter keeps the image mean
        let (w, h) = (16, 8);
        let src: Vec<[f32; 3]> = (0..w * h)
            .map(|i| [((i % w) as f32 / w as f32), 0.5, ((i / w) % 2) as f32])
            .collect();
        let out = downsample(&src, w, h, 8, 4, WrapMode::Repeat, WrapMode::Repeat, 1.0);
        let mean = |v: &[[f32; 3]], c: usize| v.iter().map(|p| p[c]).sum::<f32>() / v.len() as f32;
        for c in 0..3 {
            assert!((mean(&src, c) - mean(&out, c)).abs() < 0.02, "channel {c}");
        }
    }
}

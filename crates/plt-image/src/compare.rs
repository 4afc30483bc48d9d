//! Image difference statistics with exactly the definitions of `exrdiff.py`
//! (`/work/shared/tools/exrdiff.py`), over R, G, B (alpha ignored).
//!
//! As in exrdiff.py's code, exclusion is per channel value: a value is used when it is finite
//! in both images (a pixel with a NaN in R still contributes its finite G and B). With `n` the
//! number of used values (at least 1) and `d = a − b` on used values (0 elsewhere):
//! `rmse = √(Σd²/n)`, `relmse = Σ d²/(b² + 10⁻²) / n`, `max_abs = max |d|`; per channel
//! `mean_a[c]` = mean of a over the values used in that channel, `mean_ratio` =
//! `mean(mean_a) / mean(mean_b)` (NaN when the reference mean is 0).

use crate::Image;
use anyhow::{bail, Result};

/// Result of [`compare`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CompareStats {
    /// `√(mean((a − b)²))`.
    pub rmse: f64,
    /// `mean((a − b)² / (b² + 0.01))`, b the reference.
    pub relmse: f64,
    /// `max |a − b|`.
    pub max_abs: f64,
    /// Mean of `a` over all channels / mean of `b` (NaN when the latter is 0).
    pub mean_ratio: f64,
    /// Per-channel (R, G, B) means of `a`.
    pub mean_a: [f64; 3],
    /// Per-channel (R, G, B) means of `b`.
    pub mean_b: [f64; 3],
    /// Number of NaN/Inf values in a's R, G, B.
    pub nonfinite_a: usize,
    /// Number of NaN/Inf values in b's R, G, B.
    pub nonfinite_b: usize,
}

impl std::fmt::Display for CompareStats {
    /// `plt compare`'s line: `rmse=… relmse=… max_abs=… mean_ratio=…` (+ non-finite counts
    /// when there are any).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "rmse={:.6} relmse={:.6} max_abs={:.6} mean_ratio={:.6}",
            self.rmse, self.relmse, self.max_abs, self.mean_ratio
        )?;
        if self.nonfinite_a + self.nonfinite_b > 0 {
            write!(
                f,
                " nonfinite_a={} nonfinite_b={}",
                self.nonfinite_a, self.nonfinite_b
            )?;
        }
        Ok(())
    }
}

/// Compares `a` (the test image) with `b` (the reference); an error if the sizes differ or an
/// image is malformed.
pub fn compare(a: &Image, b: &Image) -> Result<CompareStats> {
    a.validate()?;
    b.validate()?;
    if (a.width, a.height) != (b.width, b.height) {
        bail!(
            "size mismatch: {}x{} vs reference {}x{}",
            a.width,
            a.height,
            b.width,
            b.height
        );
    }
    let mut sum_d2 = 0.0f64;
    let mut sum_rel = 0.0f64;
    let mut max_abs = 0.0f64;
    let mut n_ok = 0usize;
    let mut sum_a = [0.0f64; 3];
    let mut sum_b = [0.0f64; 3];
    let mut n_c = [0usize; 3];
    let (mut nonfinite_a, mut nonfinite_b) = (0, 0);
    for (pa, pb) in a
        .data
        .chunks_exact(a.channels)
        .zip(b.data.chunks_exact(b.channels))
    {
        for c in 0..3 {
            let (va, vb) = (pa[c] as f64, pb[c] as f64);
            let (fa, fb) = (va.is_finite(), vb.is_finite());
            nonfinite_a += usize::from(!fa);
            nonfinite_b += usize::from(!fb);
            if !(fa && fb) {
                continue;
            }
            let d = va - vb;
            sum_d2 += d * d;
            sum_rel += d * d / (vb * vb + 1e-2);
            max_abs = max_abs.max(d.abs());
            n_ok += 1;
            sum_a[c] += va;
            sum_b[c] += vb;
            n_c[c] += 1;
        }
    }
    let n = n_ok.max(1) as f64;
    let mean_a = [0, 1, 2].map(|c| sum_a[c] / n_c[c].max(1) as f64);
    let mean_b = [0, 1, 2].map(|c| sum_b[c] / n_c[c].max(1) as f64);
    let all_a = mean_a.iter().sum::<f64>() / 3.0;
    let all_b = mean_b.iter().sum::<f64>() / 3.0;
    Ok(CompareStats {
        rmse: (sum_d2 / n).sqrt(),
        relmse: sum_rel / n,
        max_abs,
        mean_ratio: if all_b != 0.0 {
            all_a / all_b
        } else {
            f64::NAN
        },
        mean_a,
        mean_b,
        nonfinite_a,
        nonfinite_b,
    })
}

/// A false-colour image of the signed relative difference of `a` against the reference `b`, per
/// pixel `r = (ā − b̄) / √(b̄² + 10⁻²)` with ā, b̄ the means of R, G, B (the square root of
/// relmse's per-value term, with its sign). `r / scale` clamped to [−1, 1] is mapped on a
/// blue–grey–red diverging scale: blue where `a` is darker, red where it is brighter, grey where
/// they agree; pixels with a non-finite value are black. The colours are linear (as [`Image`]
/// is), so [`write_png`](crate::write_png) stores the scale's sRGB colours.
pub fn false_colour_difference(a: &Image, b: &Image, scale: f64) -> Result<Image> {
    a.validate()?;
    b.validate()?;
    if (a.width, a.height) != (b.width, b.height) {
        bail!(
            "size mismatch: {}x{} vs reference {}x{}",
            a.width,
            a.height,
            b.width,
            b.height
        );
    }
    if !(scale.is_finite() && scale > 0.0) {
        bail!("the difference scale must be a positive number, got {scale}");
    }
    // sRGB end points and middle of the scale (Moreland's cool–warm), decoded to linear.
    const COOL: [f32; 3] = [0.230, 0.299, 0.754];
    const MID: [f32; 3] = [0.865, 0.865, 0.865];
    const WARM: [f32; 3] = [0.706, 0.016, 0.150];
    let mut out = Image::new(a.width, a.height, 3);
    for ((pa, pb), po) in a
        .data
        .chunks_exact(a.channels)
        .zip(b.data.chunks_exact(b.channels))
        .zip(out.data.chunks_exact_mut(3))
    {
        let ma = (pa[0] as f64 + pa[1] as f64 + pa[2] as f64) / 3.0;
        let mb = (pb[0] as f64 + pb[1] as f64 + pb[2] as f64) / 3.0;
        let r = (ma - mb) / (mb * mb + 1e-2).sqrt();
        if !r.is_finite() {
            continue;
        }
        let t = (r / scale).clamp(-1.0, 1.0) as f32;
        let (end, u) = if t < 0.0 { (COOL, -t) } else { (WARM, t) };
        for c in 0..3 {
            po[c] = crate::srgb_to_linear(MID[c] + (end[c] - MID[c]) * u);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn img(channels: usize, data: Vec<f32>) -> Image {
        Image::from_data(2, 1, channels, data).unwrap()
    }

    #[test]
    fn hand_computed_statistics() {
        // a = [(1,2,3), (0,0,0)], b = [(1,1,1), (0,0,2)]
        // d = (0,1,2, 0,0,−2), Σd² = 9, n = 6 → rmse = √1.5
        // relmse = (0 + 1/1.01 + 4/1.01 + 0 + 0 + 4/4.01) / 6
        // means: a = (0.5, 1, 1.5), b = (0.5, 0.5, 1.5) → ratio 1.0/0.8333 = 1.2
        let a = img(3, vec![1.0, 2.0, 3.0, 0.0, 0.0, 0.0]);
        let b = img(3, vec![1.0, 1.0, 1.0, 0.0, 0.0, 2.0]);
        let s = compare(&a, &b).unwrap();
        assert!((s.rmse - 1.5f64.sqrt()).abs() < 1e-12);
        let relmse = (1.0 / 1.01 + 4.0 / 1.01 + 4.0 / 4.01) / 6.0;
        assert!((s.relmse - relmse).abs() < 1e-12, "{}", s.relmse);
        assert_eq!(s.max_abs, 2.0);
        assert_eq!(s.mean_a, [0.5, 1.0, 1.5]);
        assert_eq!(s.mean_b, [0.5, 0.5, 1.5]);
        assert!((s.mean_ratio - 1.2).abs() < 1e-12);
        assert_eq!((s.nonfinite_a, s.nonfinite_b), (0, 0));
        // identical images
        let z = compare(&a, &a).unwrap();
        assert_eq!(
            (z.rmse, z.relmse, z.max_abs, z.mean_ratio),
            (0.0, 0.0, 0.0, 1.0)
        );
    }

    #[test]
    fn alpha_is_ignored() {
        let a = img(4, vec![1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
        let b = img(3, vec![1.0, 1.0, 1.0, 0.0, 0.0, 2.0]);
        let c = img(3, vec![1.0, 2.0, 3.0, 0.0, 0.0, 0.0]);
        assert_eq!(compare(&a, &b).unwrap(), compare(&c, &b).unwrap());
    }

    #[test]
    fn non_finite_values_are_counted_and_excluded() {
        // a's R of pixel 0 is NaN, b's B of pixel 1 is +inf: those two values are left out,
        // n = 4 values remain: d = (·, 1, 2, 0, 0, ·) → Σd² = 5, rmse = √(5/4)
        let a = img(3, vec![f32::NAN, 2.0, 3.0, 0.0, 0.0, 0.0]);
        let b = img(3, vec![1.0, 1.0, 1.0, 0.0, 0.0, f32::INFINITY]);
        let s = compare(&a, &b).unwrap();
        assert_eq!((s.nonfinite_a, s.nonfinite_b), (1, 1));
        assert!((s.rmse - 1.25f64.sqrt()).abs() < 1e-12);
        assert!((s.relmse - (1.0 / 1.01 + 4.0 / 1.01) / 4.0).abs() < 1e-12);
        assert_eq!(s.max_abs, 2.0);
        // per-channel means over the values used in each channel:
        // R: only pixel 1 → a 0, b 0; G: (2+0)/2 = 1 vs 0.5; B: only pixel 0 → 3 vs 1
        assert_eq!(s.mean_a, [0.0, 1.0, 3.0]);
        assert_eq!(s.mean_b, [0.0, 0.5, 1.0]);
        assert!((s.mean_ratio - 4.0 / 1.5).abs() < 1e-12);
        assert!(s.rmse.is_finite() && s.relmse.is_finite());
    }

    #[test]
    fn all_non_finite_and_zero_reference() {
        let a = img(3, vec![f32::NAN; 6]);
        let b = img(3, vec![0.0; 6]);
        let s = compare(&a, &b).unwrap();
        // exrdiff.py: n = max(0, 1), sums 0 → 0; mean_ratio with a zero reference mean is NaN
        assert_eq!((s.rmse, s.relmse, s.max_abs), (0.0, 0.0, 0.0));
        assert_eq!(s.nonfinite_a, 6);
        assert!(s.mean_ratio.is_nan());
    }

    #[test]
    fn size_mismatch_is_an_error() {
        let a = Image::new(2, 1, 3);
        let b = Image::new(1, 2, 3);
        let err = compare(&a, &b).unwrap_err().to_string();
        assert!(err.contains("2x1") && err.contains("1x2"), "{err}");
    }

    #[test]
    fn display_line() {
        let a = img(3, vec![1.0, 2.0, 3.0, 0.0, 0.0, 0.0]);
        let b = img(3, vec![1.0, 1.0, 1.0, 0.0, 0.0, 2.0]);
        let line = compare(&a, &b).unwrap().to_string();
        assert!(line.starts_with("rmse=1.224745 relmse=") && line.contains("mean_ratio=1.200000"));
    }

    #[test]
    fn false_colour_difference_is_grey_where_equal_and_signed_elsewhere() {
        let b = Image::from_data(3, 1, 3, vec![1.0; 9]).unwrap();
        // equal, brighter (r = 1/√1.01 ≈ 0.995, saturates at scale 0.5), darker
        let a =
            Image::from_data(3, 1, 3, vec![1.0, 1.0, 1.0, 2.0, 2.0, 2.0, 0.0, 0.0, 0.0]).unwrap();
        let d = false_colour_difference(&a, &b, 0.5).unwrap();
        let srgb: Vec<f32> = d.data.iter().map(|&v| crate::linear_to_srgb(v)).collect();
        let close = |p: &[f32], q: [f32; 3]| p.iter().zip(q).all(|(x, y)| (x - y).abs() < 1e-3);
        assert!(close(&srgb[0..3], [0.865, 0.865, 0.865]), "{srgb:?}");
        assert!(close(&srgb[3..6], [0.706, 0.016, 0.150]), "{srgb:?}");
        assert!(close(&srgb[6..9], [0.230, 0.299, 0.754]), "{srgb:?}");
        assert!(false_colour_difference(&a, &b, 0.0).is_err());
        assert!(false_colour_difference(&a, &Image::new(1, 1, 3), 1.0).is_err());
    }
}

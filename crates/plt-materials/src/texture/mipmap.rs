//! [`MipMap`]: an image pyramid of linear RGB with Mitsuba 0.6's lookups (`TMIPMap`,
//! `include/mitsuba/render/mipmap.h`): nearest (`evalBox`), bilinear, trilinear and EWA
//! (elliptically weighted average, Heckbert 1989; Greene and Heckbert 1986) driven by the uv
//! footprint of a pixel (`d0 = ∂uv/∂x`, `d1 = ∂uv/∂y`).
//!
//! Levels: level 0 is the image (negative values clamped to 0, as Mitsuba); level `i + 1` has
//! `max(1, ⌈size/2⌉)` texels per axis and is level `i` resampled with a 2-lobe Lanczos filter
//! ([`super::resample`]). Each level is built with its rows in parallel. Filtering happens on RGB,
//! and the texture converts the filtered RGB to a spectrum once per lookup, exactly where Mitsuba
//! calls `fromLinearRGB`.
//!
//! EWA: the Jacobian, in level-0 texels, defines the ellipse `A u² + B u v + C v² = F`; an ellipse
//! more eccentric than `maxAnisotropy` gets its minor radius enlarged (extra blur instead of
//! unbounded work); the level is `log₂(minor radius)`, and the two neighbouring levels are each
//! filtered with the Gaussian `exp(−2 r²) − exp(−2)` over the ellipse (`r² = Q/F`, a 64-entry table)
//! and blended linearly.

use super::bitmap::WrapMode;
use super::resample::downsample;
use glam::Vec2;

/// Mitsuba's single-precision `Epsilon`.
const EPSILON: f32 = 1e-4;
/// Size of the Gaussian weight table (`MTS_MIPMAP_LUT_SIZE`).
const LUT_SIZE: usize = 64;

/// One level of the pyramid: RGB texels, row-major, top row first.
#[derive(Clone, Debug)]
pub struct Level {
    pub width: usize,
    pub height: usize,
    pub texels: Vec<[f32; 3]>,
}

/// An image pyramid with its wrap modes.
#[derive(Clone, Debug)]
pub struct MipMap {
    pub levels: Vec<Level>,
    pub wrap_u: WrapMode,
    pub wrap_v: WrapMode,
    /// The largest linear RGB component of level 0 (Mitsuba's `getMaximum`).
    pub max_rgb: f32,
    /// The mean linear luminance of level 0 (Mitsuba's `getAverage().getLuminance()`).
    pub mean_luminance: f32,
    /// `exp(−2 r²) − exp(−2)` at `r² = i / (LUT_SIZE − 1)`.
    weight_lut: [f32; LUT_SIZE],
}

impl MipMap {
    /// Builds the pyramid of `base` (all levels when `pyramid`, else level 0 only: nearest and
    /// bilinear never read the others). NaN and negative texels become 0.
    pub fn new(mut base: Level, wrap_u: WrapMode, wrap_v: WrapMode, pyramid: bool) -> MipMap {
        for t in &mut base.texels {
            *t = t.map(|v| if v.is_nan() { 0.0 } else { v.max(0.0) });
        }
        let max_rgb = base
            .texels
            .iter()
            .flatten()
            .copied()
            .filter(|v| v.is_finite())
            .fold(0.0f32, f32::max);
        let lum: f64 = base
            .texels
            .iter()
            .map(|t| {
                (0..3)
                    .map(|c| (super::rgb::LUMINANCE[c] * t[c]) as f64)
                    .sum::<f64>()
            })
            .filter(|v| v.is_finite())
            .sum();
        let mean_luminance = (lum / base.texels.len().max(1) as f64) as f32;
        let clamp_max = max_rgb.max(1.0);
        let mut levels = vec![base];
        while pyramid && levels.last().is_some_and(|l| l.width > 1 || l.height > 1) {
            let prev = levels.last().expect("level 0 exists");
            let (w, h) = (prev.width.div_ceil(2), prev.height.div_ceil(2));
            let (w, h) = (w.max(1), h.max(1));
            let texels = downsample(
                &prev.texels,
                prev.width,
                prev.height,
                w,
                h,
                wrap_u,
                wrap_v,
                clamp_max,
            );
            levels.push(Level {
                width: w,
                height: h,
                texels,
            });
        }
        let mut weight_lut = [0.0; LUT_SIZE];
        for (i, w) in weight_lut.iter_mut().enumerate() {
            let r2 = i as f32 / (LUT_SIZE - 1) as f32;
            *w = (-2.0 * r2).exp() - (-2.0f32).exp();
        }
        MipMap {
            levels,
            wrap_u,
            wrap_v,
            max_rgb,
            mean_luminance,
            weight_lut,
        }
    }

    /// Bytes of texel storage over all levels.
    pub fn bytes(&self) -> usize {
        self.levels
            .iter()
            .map(|l| l.texels.len() * std::mem::size_of::<[f32; 3]>())
            .sum()
    }

    /// Texel `(x, y)` of `level` with the wrap modes (zero/one outside give 0/1).
    #[inline]
    pub fn texel(&self, level: usize, x: i64, y: i64) -> [f32; 3] {
        let l = &self.levels[level];
        let xi = match self.wrap_u.wrap(x, l.width) {
            Ok(i) => i,
            Err(v) => return [v; 3],
        };
        let yi = match self.wrap_v.wrap(y, l.height) {
            Ok(i) => i,
            Err(v) => return [v; 3],
        };
        l.texels[yi * l.width + xi]
    }

    /// The texel of `level` containing `uv` (`evalBox`).
    #[inline]
    pub fn eval_box(&self, level: usize, uv: Vec2) -> [f32; 3] {
        if !uv.is_finite() {
            return [0.0; 3];
        }
        let l = &self.levels[level.min(self.levels.len() - 1)];
        let x = (uv.x * l.width as f32).floor() as i64;
        let y = (uv.y * l.height as f32).floor() as i64;
        self.texel(level.min(self.levels.len() - 1), x, y)
    }

    /// Bilinear interpolation on `level` (texel centres at `(x + ½)/w`); beyond the last level,
    /// the box lookup of the last level. Non-finite `uv` gives 0.
    #[inline]
    pub fn eval_bilinear(&self, level: usize, uv: Vec2) -> [f32; 3] {
        if !uv.is_finite() {
            return [0.0; 3];
        }
        if level >= self.levels.len() {
            return self.eval_box(self.levels.len() - 1, uv);
        }
        let l = &self.levels[level];
        let x = uv.x * l.width as f32 - 0.5;
        let y = uv.y * l.height as f32 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (xi, yi) = (x0 as i64, y0 as i64);
        let mut s = [0.0f32; 3];
        for (dx, dy, w) in [
            (0, 0, (1.0 - fx) * (1.0 - fy)),
            (1, 0, fx * (1.0 - fy)),
            (0, 1, (1.0 - fx) * fy),
            (1, 1, fx * fy),
        ] {
            if w > 0.0 {
                let t = self.texel(level, xi + dx, yi + dy);
                (0..3).for_each(|c| s[c] += t[c] * w);
            }
        }
        s
    }

    /// Trilinear blend of levels `⌊level⌋` and `⌊level⌋ + 1`; below 0, bilinear on level 0.
    fn eval_between(&self, level: f32, uv: Vec2) -> [f32; 3] {
        let il = level.floor();
        if !(il >= 0.0) {
            return self.eval_bilinear(0, uv);
        }
        let a = level - il;
        let il = il as usize;
        let lo = self.eval_bilinear(il, uv);
        let hi = self.eval_bilinear(il + 1, uv);
        [0, 1, 2].map(|c| lo[c] * (1.0 - a) + hi[c] * a)
    }

    /// Mitsuba 0.6's `TMIPMap::eval` for trilinear (`ewa = false`) and EWA filtering of the
    /// footprint `d0 = ∂uv/∂x`, `d1 = ∂uv/∂y` at `uv`.
    pub fn eval_filtered(
        &self,
        uv: Vec2,
        d0: Vec2,
        d1: Vec2,
        ewa: bool,
        max_anisotropy: f32,
    ) -> [f32; 3] {
        let (w0, h0) = (self.levels[0].width as f32, self.levels[0].height as f32);
        let (du0, dv0, du1, dv1) = (d0.x * w0, d0.y * h0, d1.x * w0, d1.y * h0);
        let mut a = dv0 * dv0 + dv1 * dv1;
        let mut b = -2.0 * (du0 * dv0 + du1 * dv1);
        let mut c = du0 * du0 + du1 * du1;
        let mut f = a * c - b * b * 0.25;
        let root = (a - c).hypot(b);
        let a_prime = 0.5 * (a + c - root);
        let c_prime = 0.5 * (a + c + root);
        let major = if a_prime != 0.0 {
            (f / a_prime).sqrt()
        } else {
            0.0
        };
        let mut minor = if c_prime != 0.0 {
            (f / c_prime).sqrt()
        } else {
            0.0
        };
        if !ewa || !(minor > 0.0) || !(major > 0.0) || f < 0.0 {
            // prefer blurring over aliasing: the level of the major radius
            return self.eval_between(major.max(EPSILON).log2(), uv);
        }
        if minor * max_anisotropy < major {
            minor = major / max_anisotropy;
            let theta = 0.5 * (b / (a - c)).atan();
            let (s, co) = theta.sin_cos();
            let (a2, b2) = (major * major, minor * minor);
            a = a2 * co * co + b2 * s * s;
            b = (a2 - b2) * 2.0 * s * co;
            c = a2 * s * s + b2 * co * co;
            f = a2 * b2;
        }
        let scale = 1.0 / f;
        let (a, b, c) = (a * scale, b * scale, c * scale);
        let level = minor.log2().max(0.0);
        let il = level as usize;
        let t = level - il as f32;
        if major < 1.0 || !(a > 0.0 && c > 0.0) {
            return self.eval_bilinear(il, uv);
        }
        let lo = self.ewa(il, uv, a, b, c);
        if t == 0.0 {
            return lo;
        }
        let hi = self.ewa(il + 1, uv, a, b, c);
        [0, 1, 2].map(|k| lo[k] * (1.0 - t) + hi[k] * t)
    }

    /// The Gaussian-weighted average over the ellipse `A u² + B u v + C v² < 1` (level-0 texel
    /// units) on `level` (`evalEWA`).
    fn ewa(&self, level: usize, uv: Vec2, a: f32, b: f32, c: f32) -> [f32; 3] {
        if !(a + b + c + uv.x + uv.y).is_finite() {
            return [0.0; 3];
        }
        if level >= self.levels.len() {
            return self.eval_box(self.levels.len() - 1, uv);
        }
        let l = &self.levels[level];
        let u = uv.x * l.width as f32 - 0.5;
        let v = uv.y * l.height as f32 - 0.5;
        let rx = l.width as f32 / self.levels[0].width as f32;
        let ry = l.height as f32 / self.levels[0].height as f32;
        let (a, b, c) = (a / (rx * rx), b / (rx * ry), c / (ry * ry));
        let inv_det = 1.0 / (-b * b + 4.0 * a * c);
        let delta_u = 2.0 * (c * inv_det).sqrt();
        let delta_v = 2.0 * (a * inv_det).sqrt();
        let (u0, u1) = ((u - delta_u).ceil() as i64, (u + delta_u).floor() as i64);
        let (v0, v1) = ((v - delta_v).ceil() as i64, (v + delta_v).floor() as i64);
        let n = LUT_SIZE as f32;
        let (as_, bs, cs) = (a * n, b * n, c * n);
        let mut result = [0.0f32; 3];
        let mut denominator = 0.0f32;
        for vt in v0..=v1 {
            let vv = vt as f32 - v;
            // Only the texels of this row near the ellipse are visited: Q < n where
            // as·uu² + bs·vv·uu + cs·vv² − n < 0, a range of uu about the roots, widened by two
            // texels on each side (`row_span`); the Q test below decides each texel exactly as over the
            // whole bounding box, so the sum is the same, in the same order. (An eccentric,
            // rotated ellipse fills a few percent of its bounding box.)
            let (ua, ub) = row_span(as_, bs * vv, cs * vv * vv - n, u, u0, u1);
            for ut in ua..=ub {
                let uu = ut as f32 - u;
                let q = as_ * uu * uu + (bs * uu + cs * vv) * vv;
                if q >= 0.0 && q < n {
                    let w = self.weight_lut[(q as usize).min(LUT_SIZE - 1)];
                    let t = self.texel(level, ut, vt);
                    (0..3).for_each(|k| result[k] += t[k] * w);
                    denominator += w;
                }
            }
        }
        if denominator == 0.0 {
            return self.eval_bilinear(level, uv);
        }
        result.map(|r| r / denominator)
    }
}

/// The texel columns `ut` of one EWA row that can hold `a uu² + b uu + c < 0`, `uu = ut − u`, within
/// the bounding box `u0..=u1`: the roots' range, truncated toward zero and widened by two texels
/// each side (truncation is off by at most one; rounding of the roots is far below a texel; no
/// `floor`, a library call on baseline x86-64), or the whole box where the roots are not finite.
#[inline]
fn row_span(a: f32, b: f32, c: f32, u: f32, u0: i64, u1: i64) -> (i64, i64) {
    let r = (b * b - 4.0 * a * c).max(0.0).sqrt();
    let (lo, hi) = ((-b - r) / (2.0 * a), (-b + r) / (2.0 * a));
    if !(lo.is_finite() && hi.is_finite()) {
        return (u0, u1);
    }
    (((u + lo) as i64 - 2).max(u0), ((u + hi) as i64 + 2).min(u1))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp(w: usize, h: usize) -> MipMap {
        // red = u at texel centres, green = v, blue constant
        let texels = (0..w * h)
            .map(|i| {
                let (x, y) = (i % w, i / w);
                [
                    (x as f32 + 0.5) / w as f32,
                    (y as f32 + 0.5) / h as f32,
                    0.5,
                ]
            })
            .collect();
        MipMap::new(
            Level {
                width: w,
                height: h,
                texels,
            },
            WrapMode::Clamp,
            WrapMode::Clamp,
            true,
        )
    }

    #[test]
    fn pyramid_sizes_follow_mitsuba() {
        let m = ramp(10, 3);
        let sizes: Vec<_> = m.levels.iter().map(|l| (l.width, l.height)).collect();
        assert_eq!(sizes, vec![(10, 3), (5, 2), (3, 1), (2, 1), (1, 1)]);
        // the 1×1 level is the mean of a linear ramp (≈ 0.5), within the Lanczos filter's
        // boundary effects under clamp
        let top = m.levels.last().unwrap().texels[0];
        assert!((top[0] - 0.5).abs() < 0.05 && (top[2] - 0.5).abs() < 1e-4);
    }

    /// EWA over a linear ramp equals the ramp's value at the footprint centre, which is the
    /// analytic mean of a linear function over any centrally symmetric footprint.
    #[test]
    fn ewa_of_a_linear_ramp_is_its_analytic_mean() {
        let m = ramp(256, 256);
        let footprints = [
            (Vec2::new(4.0, 0.0), Vec2::new(0.0, 4.0)), // isotropic, 4 texels
            (Vec2::new(12.0, 3.0), Vec2::new(-1.0, 2.0)), // anisotropic, rotated
            (Vec2::new(30.0, 30.0), Vec2::new(0.5, -0.5)), // clamped anisotropy
            (Vec2::new(0.3, 0.0), Vec2::new(0.0, 0.3)), // below a texel: bilinear
        ];
        for (d0, d1) in footprints {
            let (d0, d1) = (d0 / 256.0, d1 / 256.0);
            for uv in [
                Vec2::new(0.5, 0.5),
                Vec2::new(0.3, 0.62),
                Vec2::new(0.71, 0.4),
            ] {
                let v = m.eval_filtered(uv, d0, d1, true, 20.0);
                // exact for the texel-centre ramp up to the Lanczos levels' rounding (1e-3)
                assert!((v[0] - uv.x).abs() < 2e-3, "{uv} {d0} {d1}: {v:?}");
                assert!((v[1] - uv.y).abs() < 2e-3, "{uv} {d0} {d1}: {v:?}");
                assert!((v[2] - 0.5).abs() < 1e-4);
            }
        }
    }

    #[test]
    fn ewa_averages_a_checkerboard_to_its_mean() {
        // texel checkerboard; a footprint of many texels sees the mean 0.5
        let (w, h) = (64, 64);
        let texels = (0..w * h)
            .map(|i| [((i % w + i / w) % 2) as f32; 3])
            .collect();
        let m = MipMap::new(
            Level {
                width: w,
                height: h,
                texels,
            },
            WrapMode::Repeat,
            WrapMode::Repeat,
            true,
        );
        for (d0, d1) in [
            (Vec2::new(8.0, 0.0), Vec2::new(0.0, 8.0)),
            (Vec2::new(20.0, 1.0), Vec2::new(0.0, 1.5)),
        ] {
            let v = m.eval_filtered(Vec2::new(0.37, 0.81), d0 / 64.0, d1 / 64.0, true, 20.0);
            assert!((v[0] - 0.5).abs() < 0.03, "{v:?}");
            let t = m.eval_filtered(Vec2::new(0.37, 0.81), d0 / 64.0, d1 / 64.0, false, 1.0);
            assert!((t[0] - 0.5).abs() < 0.03, "{t:?}");
        }
        // no footprint: level 0 bilinear at a texel centre is the texel
        let v = m.eval_filtered(
            Vec2::new(0.5 / 64.0, 0.5 / 64.0),
            Vec2::ZERO,
            Vec2::ZERO,
            true,
            20.0,
        );
        assert_eq!(v[0], 0.0);
    }

    /// The EWA sum over the whole bounding box, as before the row spans: the reference the
    /// spans must reproduce bit for bit.
    fn ewa_over_the_bounding_box(m: &MipMap, level: usize, uv: Vec2, abc: [f32; 3]) -> [f32; 3] {
        let l = &m.levels[level];
        let (u, v) = (uv.x * l.width as f32 - 0.5, uv.y * l.height as f32 - 0.5);
        let rx = l.width as f32 / m.levels[0].width as f32;
        let ry = l.height as f32 / m.levels[0].height as f32;
        let (a, b, c) = (abc[0] / (rx * rx), abc[1] / (rx * ry), abc[2] / (ry * ry));
        let inv_det = 1.0 / (-b * b + 4.0 * a * c);
        let (delta_u, delta_v) = (2.0 * (c * inv_det).sqrt(), 2.0 * (a * inv_det).sqrt());
        let n = LUT_SIZE as f32;
        let (mut result, mut denominator) = ([0.0f32; 3], 0.0f32);
        for vt in (v - delta_v).ceil() as i64..=(v + delta_v).floor() as i64 {
            let vv = vt as f32 - v;
            for ut in (u - delta_u).ceil() as i64..=(u + delta_u).floor() as i64 {
                let uu = ut as f32 - u;
                let q = a * n * uu * uu + (b * n * uu + c * n * vv) * vv;
                if q >= 0.0 && q < n {
                    let w = m.weight_lut[(q as usize).min(LUT_SIZE - 1)];
                    let t = m.texel(level, ut, vt);
                    (0..3).for_each(|k| result[k] += t[k] * w);
                    denominator += w;
                }
            }
        }
        if denominator == 0.0 {
            return m.eval_bilinear(level, uv);
        }
        result.map(|r| r / denominator)
    }

    /// Visiting only each row's span of the ellipse gives the bounding box's sum bit for bit, for
    /// ellipses from round to 40:1 at every angle, tiny to larger than the texture, on every level.
    #[test]
    fn ewa_row_spans_equal_the_bounding_box_sum() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
        let (w, h) = (97, 61);
        let texels = (0..w * h)
            .map(|_| [rng.random(), rng.random(), rng.random()])
            .collect();
        let m = MipMap::new(
            Level {
                width: w,
                height: h,
                texels,
            },
            WrapMode::Repeat,
            WrapMode::Clamp,
            true,
        );
        for i in 0..20_000 {
            let major: f32 = 2f32.powf(rng.random_range(-1.0..7.0));
            let minor = major / rng.random_range(1.0..40.0);
            let theta: f32 = rng.random_range(0.0..std::f32::consts::PI);
            let (s, co) = theta.sin_cos();
            let (a2, b2) = (major * major, minor * minor);
            let f = a2 * b2;
            let abc = [
                (a2 * co * co + b2 * s * s) / f,
                (a2 - b2) * 2.0 * s * co / f,
                (a2 * s * s + b2 * co * co) / f,
            ];
            let level = i % m.levels.len();
            let uv = Vec2::new(rng.random_range(-0.5..1.5), rng.random_range(-0.2..1.2));
            let got = m.ewa(level, uv, abc[0], abc[1], abc[2]);
            let want = ewa_over_the_bounding_box(&m, level, uv, abc);
            assert_eq!(
                got.map(f32::to_bits),
                want.map(f32::to_bits),
                "level {level}, uv {uv}, major {major}, minor {minor}, θ {theta}"
            );
        }
    }
}

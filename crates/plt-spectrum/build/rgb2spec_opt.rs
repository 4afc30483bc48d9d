//! Jakob & Hanika 2019 table optimisation, ported from `rgb2spec_opt.cpp` (Mitsuba 2 /
//! pbrt-v4; also in the `rgb2spec` crate) for linear sRGB under D65, with three changes:
//!
//! 1. Brightness knots uniform in logit(z) (see [`z_knots`]) instead of
//!    `smoothstep(smoothstep(k/(res−1)))`: for dark colours the coefficients behave like
//!    `c₂ ∝ −z^(−1/2)`, so linear interpolation between knots far apart in ratio biases the
//!    reflectance (12 % low at z ≈ 0.01 with the crate's 32 knots); the same holds for 1 − z
//!    near 1, where the sigmoid saturates.
//! 2. Continuation from already-solved neighbours (several starting points when a fit is
//!    poor) and a trust region, instead of restarting from zero: the original Gauss–Newton
//!    diverges along the pure blue edge (r = g = 0) of the sRGB gamut (the crate's table maps
//!    (0, 0, 1) to a spectrum that reflects (1.35, 0.47, 0.78)).
//! 3. An analytic Jacobian and a backtracking line search; negative coefficients bounded at
//!    −2000 (positive ones at 200, as in the original).
//!
//! Residual as in the paper: the CIELAB difference between the target and the colour the
//! sigmoid reflectance reflects under D65, integrated with Simpson's 3/8 rule on the 5 nm
//! CIE 1931 tables (3 points per 5 nm segment).

// Small dense linear algebra reads best with explicit indices.
#![allow(clippy::needless_range_loop)]

/// Resolution of the two chromaticity axes (uniform in [0, 1]).
pub const RES_XY: usize = 32;
/// Number of brightness knots (the first is 0).
pub const RES_Z: usize = 64;
/// Smallest non-zero brightness knot.
pub const Z_MIN: f64 = 1e-3;
/// Distance of the last knot below 1 from 1.
pub const Z_TOP_GAP: f64 = 5e-3;
/// Largest Gauss–Newton step (normalised coefficients, max norm).
const MAX_STEP: f64 = 20.0;

const SAMPLES: usize = 95;
const FINE: usize = (SAMPLES - 1) * 3 + 1;

pub const XYZ_TO_RGB: [[f64; 3]; 3] = [
    [3.240_454_2, -1.537_138_5, -0.498_531_4],
    [-0.969_266, 1.876_010_8, 0.041_556],
    [0.055_643_4, -0.204_025_9, 1.057_225_2],
];
pub const RGB_TO_XYZ: [[f64; 3]; 3] = [
    [0.412_456_4, 0.357_576_1, 0.180_437_5],
    [0.212_672_9, 0.715_152_2, 0.072_175],
    [0.019_333_9, 0.119_192, 0.950_304_1],
];

/// The brightness knots: 0, then uniform in logit(z) from `Z_MIN` to `1 − Z_TOP_GAP`, then 1
/// (constant ratio in z for dark colours and in 1 − z for bright ones, where the sigmoid
/// saturates).
pub fn z_knots() -> Vec<f32> {
    let logit = |z: f64| (z / (1.0 - z)).ln();
    let (a, b) = (logit(Z_MIN), logit(1.0 - Z_TOP_GAP));
    (0..RES_Z)
        .map(|k| {
            if k == 0 {
                0.0
            } else if k == RES_Z - 1 {
                1.0
            } else {
                let u = a + (b - a) * (k - 1) as f64 / (RES_Z - 3) as f64;
                (1.0 / (1.0 + (-u).exp())) as f32
            }
        })
        .collect()
}

fn interp(table: &[f32], lambda: f64) -> f64 {
    let x = ((lambda - 360.0) / 5.0).clamp(0.0, (SAMPLES - 1) as f64);
    let i = (x as usize).min(SAMPLES - 2);
    let f = x - i as f64;
    table[i] as f64 * (1.0 - f) + table[i + 1] as f64 * f
}

pub struct Quadrature {
    t: Vec<f64>,
    w_rgb: [Vec<f64>; 3],
    white: [f64; 3],
}

impl Quadrature {
    /// `cmf` = (x̄, ȳ, z̄) and `illum` on the 5 nm grid from 360 nm.
    pub fn new(cmf: [&[f32]; 3], illum: &[f32]) -> Self {
        let h = 470.0 / (FINE - 1) as f64;
        let mut t = vec![0.0; FINE];
        let mut w_rgb = [vec![0.0; FINE], vec![0.0; FINE], vec![0.0; FINE]];
        let mut white = [0.0; 3];
        for i in 0..FINE {
            let lambda = 360.0 + i as f64 * h;
            let xyz = [0, 1, 2].map(|c| interp(cmf[c], lambda));
            let ill = interp(illum, lambda);
            let w = 3.0 / 8.0
                * h
                * if i == 0 || i == FINE - 1 {
                    1.0
                } else if (i - 1) % 3 == 2 {
                    2.0
                } else {
                    3.0
                };
            t[i] = (lambda - 360.0) / 470.0;
            for k in 0..3 {
                w_rgb[k][i] = (0..3).map(|j| XYZ_TO_RGB[k][j] * xyz[j]).sum::<f64>() * ill * w;
                white[k] += xyz[k] * ill * w;
            }
        }
        // normalise: a perfect white reflector has Y = 1
        let yw = white[1];
        for row in &mut w_rgb {
            row.iter_mut().for_each(|v| *v /= yw);
        }
        white.iter_mut().for_each(|v| *v /= yw);
        Self { t, w_rgb, white }
    }

    /// Reflected linear RGB of the sigmoid with normalised coefficients `c`, and its Jacobian.
    fn rgb(&self, c: [f64; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
        let mut out = [0.0; 3];
        let mut jac = [[0.0; 3]; 3];
        for i in 0..FINE {
            let t = self.t[i];
            let x = (c[0] * t + c[1]) * t + c[2];
            let q = 1.0 / (1.0 + x * x).sqrt();
            let s = 0.5 + 0.5 * x * q;
            let ds = 0.5 * q * q * q;
            let dx = [t * t, t, 1.0];
            for j in 0..3 {
                let w = self.w_rgb[j][i];
                out[j] += w * s;
                for m in 0..3 {
                    jac[j][m] += w * ds * dx[m];
                }
            }
        }
        (out, jac)
    }

    /// CIELAB of a linear RGB colour and d(Lab)/d(rgb).
    fn lab(&self, rgb: [f64; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
        let xyz = [0, 1, 2].map(|r| (0..3).map(|c| RGB_TO_XYZ[r][c] * rgb[c]).sum::<f64>());
        const D: f64 = 6.0 / 29.0;
        let f = |t: f64| {
            if t > D * D * D {
                t.cbrt()
            } else {
                t / (3.0 * D * D) + 4.0 / 29.0
            }
        };
        let df = |t: f64| {
            if t > D * D * D {
                1.0 / (3.0 * t.cbrt() * t.cbrt())
            } else {
                1.0 / (3.0 * D * D)
            }
        };
        let n = [0, 1, 2].map(|k| xyz[k] / self.white[k]);
        let (fx, fy, fz) = (f(n[0]), f(n[1]), f(n[2]));
        let lab = [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)];
        let d = [0, 1, 2].map(|k| df(n[k]) / self.white[k]); // d f(n_k) / d xyz_k
        let dxyz = [
            [0.0, 116.0 * d[1], 0.0],
            [500.0 * d[0], -500.0 * d[1], 0.0],
            [0.0, 200.0 * d[1], -200.0 * d[2]],
        ];
        let mut j = [[0.0; 3]; 3];
        for r in 0..3 {
            for c in 0..3 {
                j[r][c] = (0..3).map(|k| dxyz[r][k] * RGB_TO_XYZ[k][c]).sum();
            }
        }
        (lab, j)
    }

    /// Squared CIELAB error of `c` for `target_lab`, and the Gauss–Newton step to subtract.
    fn step(&self, c: [f64; 3], target_lab: [f64; 3]) -> (f64, Option<[f64; 3]>) {
        let (rgb, jr) = self.rgb(c);
        let (lab, jl) = self.lab(rgb);
        let r = [0, 1, 2].map(|k| lab[k] - target_lab[k]);
        let err = r.iter().map(|v| v * v).sum();
        let mut j = [[0.0; 3]; 3];
        for a in 0..3 {
            for b in 0..3 {
                j[a][b] = (0..3).map(|k| jl[a][k] * jr[k][b]).sum();
            }
        }
        (err, solve3(j, r))
    }

    fn error(&self, c: [f64; 3], target_lab: [f64; 3]) -> f64 {
        let (lab, _) = self.lab(self.rgb(c).0);
        (0..3).map(|k| (lab[k] - target_lab[k]).powi(2)).sum()
    }

    /// Gauss–Newton with backtracking from `c`; returns (coefficients, squared ΔE).
    pub fn fit(&self, target_rgb: [f64; 3], mut c: [f64; 3]) -> ([f64; 3], f64) {
        let target = self.lab(target_rgb).0;
        let mut err = self.error(c, target);
        for _ in 0..60 {
            if err < 1e-8 {
                break;
            }
            let (e0, Some(mut delta)) = self.step(c, target) else {
                break;
            };
            // trust region: small steps follow the branch continuation started on
            let len = delta.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if len > MAX_STEP {
                delta.iter_mut().for_each(|v| *v *= MAX_STEP / len);
            }
            err = e0;
            let mut scale = 1.0;
            let mut improved = false;
            for _ in 0..12 {
                let mut n = [0, 1, 2].map(|k| c[k] - scale * delta[k]);
                // As rgb2spec_opt.cpp: coefficients bounded by 200 (normalised λ), which keeps
                // the fits on the smooth branch (a sigmoid of 200 is 1 − 6·10⁻⁶); unlike it, on
                // the magnitude, so that dark colours cannot run off to −∞ either.
                let max = n[0].max(n[1]).max(n[2]);
                if max > 200.0 {
                    n.iter_mut().for_each(|v| *v *= 200.0 / max);
                }
                let min = n[0].min(n[1]).min(n[2]);
                if min < -2000.0 {
                    n.iter_mut().for_each(|v| *v *= -2000.0 / min);
                }
                let e = self.error(n, target);
                if e < err {
                    c = n;
                    err = e;
                    improved = true;
                    break;
                }
                scale *= 0.5;
            }
            if !improved {
                break;
            }
        }
        (c, err)
    }
}

fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let mut m = [[0.0; 4]; 3];
    for r in 0..3 {
        m[r][..3].copy_from_slice(&a[r]);
        m[r][3] = b[r];
    }
    for col in 0..3 {
        let p = (col..3).max_by(|&x, &y| m[x][col].abs().total_cmp(&m[y][col].abs()))?;
        if m[p][col].abs() < 1e-300 {
            return None;
        }
        m.swap(col, p);
        for r in 0..3 {
            if r != col {
                let f = m[r][col] / m[col][col];
                for k in col..4 {
                    m[r][k] -= f * m[col][k];
                }
            }
        }
    }
    let x = [m[0][3] / m[0][0], m[1][3] / m[1][1], m[2][3] / m[2][2]];
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Polynomial in normalised t = (λ − 360)/470 → polynomial in λ (nm).
fn to_nm(c: [f64; 3]) -> [f32; 3] {
    let (c0, c1) = (360.0, 1.0 / 470.0);
    let (a, b, c) = (c[0], c[1], c[2]);
    [
        (a * c1 * c1) as f32,
        (b * c1 - 2.0 * a * c0 * c1 * c1) as f32,
        (c - b * c0 * c1 + a * (c0 * c1) * (c0 * c1)) as f32,
    ]
}

/// Target RGB of table entry (l = largest channel, brightness z, chromaticity x, y).
fn target(l: usize, z: f64, x: f64, y: f64) -> [f64; 3] {
    let mut rgb = [0.0; 3];
    rgb[l] = z;
    rgb[(l + 1) % 3] = x * z;
    rgb[(l + 2) % 3] = y * z;
    rgb
}

/// The whole table, `data[(((l·RES_Z + k)·RES_XY + j)·RES_XY + i)·3 + c]` (λ in nm), and the
/// worst squared ΔE over entries with z ≥ Z_MIN.
pub fn optimise(q: &Quadrature, l: usize) -> (Vec<f32>, f64) {
    let zk = z_knots();
    let n = RES_XY;
    let idx = |k: usize, j: usize, i: usize| (k * n + j) * n + i;
    let mut sol: Vec<Option<[f64; 3]>> = vec![None; RES_Z * n * n];
    let k_start = zk.iter().position(|&z| z >= 0.2).unwrap();
    let mut worst = 0.0f64;
    let good = 1e-6; // squared ΔE: far below visibility (ΔE ≈ 1 is just noticeable)
    for j in (0..n).rev() {
        for i in (0..n).rev() {
            let (x, y) = (i as f64 / (n - 1) as f64, j as f64 / (n - 1) as f64);
            let order: Vec<usize> = (k_start..RES_Z).chain((0..k_start).rev()).collect();
            for (step, &k) in order.iter().enumerate() {
                let rgb = target(l, zk[k] as f64, x, y);
                let mut starts: Vec<[f64; 3]> = Vec::with_capacity(5);
                // continuation along z (previous step of this sweep)
                if step > 0 {
                    let prev = if k >= k_start { k - 1 } else { k + 1 };
                    if let Some(c) = sol[idx(prev, j, i)] {
                        starts.push(c);
                    }
                }
                for (di, dj) in [(1, 0), (0, 1)] {
                    if i + di < n && j + dj < n {
                        if let Some(c) = sol[idx(k, j + dj, i + di)] {
                            starts.push(c);
                        }
                    }
                }
                starts.push([0.0; 3]);
                let mut best = ([0.0; 3], f64::INFINITY);
                for s in starts {
                    let r = q.fit(rgb, s);
                    if r.1 < best.1 {
                        best = r;
                    }
                    if best.1 < good {
                        break;
                    }
                }
                if zk[k] as f64 >= Z_MIN {
                    worst = worst.max(best.1);
                }
                sol[idx(k, j, i)] = Some(best.0);
            }
        }
    }
    let mut data = Vec::with_capacity(RES_Z * n * n * 3);
    for c in &sol {
        data.extend_from_slice(&to_nm(c.expect("every entry solved")));
    }
    (data, worst)
}

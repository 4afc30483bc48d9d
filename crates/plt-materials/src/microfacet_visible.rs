//! Sampling the visible normals of a [`Microfacet`] distribution seen from one incident direction
//! (Heitz & d'Eon 2014): GGX by the hemisphere-section construction of Heitz 2018, Beckmann by
//! inverting the CDF of the visible slope marginal (Newton steps safeguarded by bisection, in the
//! erf domain).
//!
//! [`VisibleNormals`] holds what depends on the incident direction alone — the stretched
//! direction, GGX's section frame, Beckmann's marginal normalisation (an erf and an exponential),
//! the exact G1 of the pdf (another erf and exponential) — so that a caller drawing many normals
//! for one direction, as the rough-transmittance tables do (4096 a direction), computes it once.
//! [`Microfacet::sample`] draws one normal through it: the same arithmetic in the same order,
//! so the same normals and densities bit for bit.

use crate::math::{erf, erf_inv};
use crate::microfacet::{Microfacet, MicrofacetType};
use glam::{Vec2, Vec3};
use std::f32::consts::PI;

/// The visible normals of `d` seen from `wi` (local frame, `wi.z > 0`).
#[derive(Clone, Copy, Debug)]
pub struct VisibleNormals<'a> {
    d: &'a Microfacet,
    wi: Vec3,
    /// `wi` stretched to the α = 1 configuration.
    v: Vec3,
    form: Form,
    /// The exact Smith G1 of `wi` for every normal it sees the front of (the pdf's).
    g1_exact: f32,
}

/// The per-direction part of each distribution's construction.
#[derive(Clone, Copy, Debug)]
enum Form {
    /// The section's frame (t1, t2) about v and its blend h = (1 + v.z)/2.
    Ggx { t1: Vec3, t2: Vec3, h: f32 },
    /// The slope marginal and the rotation into wi's azimuth (cos, sin).
    Beckmann {
        slopes: BeckmannSlopes,
        cp: f32,
        sp: f32,
    },
}

impl<'a> VisibleNormals<'a> {
    /// None where nothing can be drawn: `wi` at or below the horizon, or a distribution without a
    /// visible-normal sampler (Phong).
    pub fn new(d: &'a Microfacet, wi: Vec3) -> Option<Self> {
        if !(wi.z > 0.0) {
            return None;
        }
        let (au, av) = (d.alpha_u, d.alpha_v);
        // Stretch to the α = 1 configuration.
        let v = Vec3::new(au * wi.x, av * wi.y, wi.z).normalize();
        let form = match d.kind {
            MicrofacetType::Ggx => {
                let len2 = v.x * v.x + v.y * v.y;
                let t1 = if len2 > 0.0 {
                    Vec3::new(-v.y, v.x, 0.0) / len2.sqrt()
                } else {
                    Vec3::X
                };
                Form::Ggx {
                    t1,
                    t2: v.cross(t1),
                    h: 0.5 * (1.0 + v.z),
                }
            }
            MicrofacetType::Beckmann => {
                let cos_t = v.z.min(1.0);
                let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
                let (cp, sp) = if sin_t > 1e-7 {
                    (v.x / sin_t, v.y / sin_t)
                } else {
                    (1.0, 0.0)
                };
                Form::Beckmann {
                    slopes: BeckmannSlopes::new(cos_t, sin_t),
                    cp,
                    sp,
                }
            }
            MicrofacetType::Phong => return None,
        };
        Some(VisibleNormals {
            d,
            wi,
            v,
            form,
            g1_exact: d.g1_exact_front(wi),
        })
    }

    /// A visible normal (exact).
    #[inline]
    pub fn normal(&self, u: Vec2) -> Option<Vec3> {
        let (au, av) = (self.d.alpha_u, self.d.alpha_v);
        let m = match self.form {
            Form::Ggx { t1, t2, h } => {
                // Heitz 2018: a point on the projected hemisphere section seen from v.
                let r = u.x.sqrt();
                let (s, c) = (2.0 * PI * u.y).sin_cos();
                let p1 = r * c;
                let p2 = (1.0 - h) * (1.0 - p1 * p1).max(0.0).sqrt() + h * r * s;
                let pn = (1.0 - p1 * p1 - p2 * p2).max(0.0).sqrt();
                let n = p1 * t1 + p2 * t2 + pn * self.v;
                Vec3::new(au * n.x, av * n.y, n.z.max(0.0))
            }
            Form::Beckmann { slopes, cp, sp } => {
                let slope = slopes.sample(u);
                // Rotate into wi's azimuth and unstretch.
                let sx = (cp * slope.x - sp * slope.y) * au;
                let sy = (sp * slope.x + cp * slope.y) * av;
                Vec3::new(-sx, -sy, 1.0)
            }
        };
        let len = m.length();
        (len > 0.0 && len.is_finite()).then(|| m / len)
    }

    /// [`Microfacet::sample`] for this direction, with D(m) beside the density (a caller that
    /// weights by D too need not evaluate it again): `(m, pdf, D(m))`.
    #[inline]
    pub fn sample(&self, u: Vec2) -> Option<(Vec3, f32, f32)> {
        let m = self.normal(u)?;
        let dm = self.d.d(m);
        // Microfacet::pdf_visible: G1(wi, m) |wi·m| D(m) / |wi.z|.
        let g1 = if self.wi.dot(m) * self.wi.z <= 0.0 {
            0.0
        } else {
            self.g1_exact
        };
        let pdf = g1 * self.wi.dot(m).abs() * dm / self.wi.z.abs();
        (pdf > 0.0 && pdf.is_finite() && m.is_finite()).then_some((m, pdf, dm))
    }
}

/// The visible slopes (x along the incident azimuth) of the α = 1 Beckmann surface for incidence
/// at polar angle θ: the x marginal ∝ (cot θ − x) e^{−x²} on x < cot θ, whose CDF in b = erf(x)
/// is (1 + b + tan θ/√π e^{−x²}) / (1 + erf(cot θ) + tan θ/√π e^{−cot²θ}), with derivative
/// (1 − x tan θ) / norm; the y slope is Gaussian.
#[derive(Clone, Copy, Debug)]
struct BeckmannSlopes {
    /// None at normal incidence (sin θ < 1e−4): plain Gaussian slopes.
    oblique: Option<Oblique>,
}

#[derive(Clone, Copy, Debug)]
struct Oblique {
    tan_t: f32,
    /// tan θ / √π.
    k: f32,
    /// erf(cot θ): the upper end of the b range.
    hi: f32,
    norm: f32,
}

impl BeckmannSlopes {
    fn new(cos_t: f32, sin_t: f32) -> Self {
        if sin_t < 1e-4 {
            return BeckmannSlopes { oblique: None };
        }
        let tan_t = sin_t / cos_t;
        let cot_t = cos_t / sin_t;
        let k = tan_t / PI.sqrt();
        let hi = erf(cot_t);
        let norm = 1.0 / (1.0 + hi + k * (-cot_t * cot_t).exp());
        BeckmannSlopes {
            oblique: Some(Oblique { tan_t, k, hi, norm }),
        }
    }

    fn sample(&self, u: Vec2) -> Vec2 {
        let u1 = u.x.clamp(1e-6, 1.0 - 1e-6);
        let u2 = u.y.clamp(1e-6, 1.0 - 1e-6);
        let Some(Oblique { tan_t, k, hi, norm }) = self.oblique else {
            // Normal incidence: the visible slopes are the plain Gaussian slopes.
            let r = (-(1.0 - u1).ln()).sqrt();
            let (s, c) = (2.0 * PI * u2).sin_cos();
            return Vec2::new(r * c, r * s);
        };
        // Invert the x marginal's CDF by Newton steps kept inside a bisection bracket.
        let (mut lo, mut hi) = (-1.0f32, hi);
        let mut b = lo + (hi - lo) * u1;
        // erf⁻¹ of the b the loop stopped at, when it stopped on convergence.
        let mut converged = None;
        for _ in 0..24 {
            if !(b >= lo && b <= hi) {
                b = 0.5 * (lo + hi);
            }
            let x = erf_inv(b);
            let value = norm * (1.0 + b + k * (-x * x).exp()) - u1;
            if value.abs() < 1e-6 {
                converged = Some(x);
                break;
            }
            if value > 0.0 {
                hi = b;
            } else {
                lo = b;
            }
            let deriv = norm * (1.0 - x * tan_t);
            b -= value / deriv;
        }
        let x = converged.unwrap_or_else(|| erf_inv(b));
        Vec2::new(x, erf_inv(2.0 * u2 - 1.0))
    }
}

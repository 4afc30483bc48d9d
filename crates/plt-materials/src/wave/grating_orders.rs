//! The diffraction orders of a `grating` (plt-spec §6) at one wavelength: the grating axis ĝ at a
//! surface point, and every propagating order's direction and efficiency.
//!
//! - Direction (vector grating equation, local frame, ŝ toward the light): order n leaves along
//!   r̂⊥ = −ŝ⊥ + (n λ0 / (ηi Λ)) ĝ, ηi the index on the light's side (λ0/ηi the wavelength there);
//!   in the plane of incidence with ĝ = x̂ and ŝ = (−sin ϑi, 0, cos ϑi) this is
//!   sin ϑo = sin ϑi + nλ/Λ (signed angles measured from the normal toward +x̂; the spec's
//!   sin ϑo + sin ϑi = nλ/Λ counts ϑi on the other side of the normal). An order exists only if
//!   |r̂⊥| ≤ 1; evanescent orders are dropped, and so is their energy.
//! - Efficiency (`height` b): J_n(υ_n)², υ_n = k (b/2)(cos ϑi + cos ϑo,n), k = k0 ηi, cos ϑo,n of the
//!   order's own direction (Kirchhoff's thin phase grating). With one υ, Σ_n J_n² = 1 over all
//!   orders; because υ_n varies with n the propagating sum can exceed 1 (grazing light, orders
//!   leaving near the normal), and then the efficiencies are scaled to sum to 1 — energy is never
//!   created. (`lobes`): the fixed efficiencies of [`crate::bsdf::grating`].
//! - Orders are kept for |n| ≤ N (`lobeCount`).

use crate::bsdf::grating::{Efficiencies, GratingParams, GratingType, MAX_LOBE_COUNT};
use glam::{DVec2, DVec3, Vec2};
use plt_beam::diffraction::{grating_efficiency, grating_upsilon};
use std::f64::consts::TAU;

/// Most orders a grating can have: −N…N for the largest N.
pub const MAX_ORDERS: usize = 2 * MAX_LOBE_COUNT + 1;

/// ĝ (a unit vector of the tangent plane, local frame) at texture coordinates `uv` (see
/// [`crate::bsdf::grating`]): uv gratings ŷ (grooves along ∂p/∂u) or x̂; radial ones along
/// (u − ½, v − ½), ŷ at the centre.
pub fn grating_axis(kind: GratingType, uv: Vec2) -> DVec2 {
    match kind {
        GratingType::Uv { along_u: true } => DVec2::Y,
        GratingType::Uv { along_u: false } => DVec2::X,
        GratingType::Radial => {
            let d = uv.as_dvec2() - DVec2::splat(0.5);
            let l = d.length();
            if l > 1e-9 && l.is_finite() {
                d / l
            } else {
                DVec2::Y
            }
        }
    }
}

/// One propagating order.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Order {
    pub n: i32,
    /// Its direction's tangent part r̂⊥ (|r̂⊥| ≤ 1).
    pub centre: DVec2,
    /// Its share of the incident power (before the base's Fresnel factor).
    pub efficiency: f64,
}

/// The propagating orders |n| ≤ N of one incident direction and wavelength: their n and efficiency
/// (a centre is −ŝ⊥ + nΔ ĝ, recomputed when read). Built several times per path vertex, so kept
/// small (under 700 bytes for up to [`MAX_ORDERS`] orders, where a list of [`Order`]s took 2 KiB
/// to clear and to move).
#[derive(Clone, Copy, Debug)]
pub struct Orders {
    len: usize,
    /// −ŝ⊥, ĝ and Δ = λ0/(ηi Λ).
    minus_s: DVec2,
    g: DVec2,
    step: f64,
    n: [i8; MAX_ORDERS],
    efficiency: [f64; MAX_ORDERS],
}

impl Orders {
    /// The orders for light from `s` (local, s.z > 0) of vacuum wavelength `lambda_m` on the side of
    /// index `n_s`, grating axis `g`.
    pub fn new(p: &GratingParams, s: DVec3, g: DVec2, lambda_m: f64, n_s: f64) -> Self {
        let step = lambda_m / (n_s * p.pitch_m);
        let mut o = Orders {
            len: 0,
            minus_s: -s.truncate(),
            g,
            step,
            n: [0; MAX_ORDERS],
            efficiency: [0.0; MAX_ORDERS],
        };
        if !(s.z > 0.0) || !(lambda_m > 0.0) || !(n_s > 0.0) {
            return o;
        }
        let k = TAU * n_s / lambda_m;
        let n_max = p.lobe_count.min(MAX_LOBE_COUNT) as i32;
        for n in -n_max..=n_max {
            let centre = o.centre(n);
            let m2 = centre.length_squared();
            if !(m2 <= 1.0) {
                continue;
            }
            let efficiency = match &p.efficiencies {
                Efficiencies::Height { b_m } => {
                    let cos_o = (1.0 - m2).max(0.0).sqrt();
                    grating_efficiency(n, grating_upsilon(k, *b_m, s.z, cos_o))
                }
                Efficiencies::Fixed { q, lobes } => match n.unsigned_abs() as usize {
                    0 => *q,
                    m => lobes.get(m - 1).copied().unwrap_or(0.0),
                },
            };
            o.n[o.len] = n as i8;
            o.efficiency[o.len] = if efficiency.is_finite() {
                efficiency.max(0.0)
            } else {
                0.0
            };
            o.len += 1;
        }
        let sum = o.total();
        if sum > 1.0 {
            o.efficiency[..o.len].iter_mut().for_each(|x| *x /= sum);
        }
        o
    }

    /// Order n's direction: r̂⊥ = −ŝ⊥ + nΔ ĝ.
    fn centre(&self, n: i32) -> DVec2 {
        self.minus_s + self.g * (n as f64 * self.step)
    }

    /// How many orders propagate.
    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The propagating orders, in increasing n.
    pub fn iter(&self) -> impl Iterator<Item = Order> + '_ {
        (0..self.len).map(|i| {
            let n = self.n[i] as i32;
            Order {
                n,
                centre: self.centre(n),
                efficiency: self.efficiency[i],
            }
        })
    }

    /// Σ efficiencies.
    pub fn total(&self) -> f64 {
        self.efficiency[..self.len].iter().sum()
    }

    /// The probability of choosing each order when sampling: `w`·efficiency/Σ + (1 − `w`)/count
    /// (uniform where every efficiency is 0).
    pub fn selection(&self, w: f64) -> impl Iterator<Item = (Order, f64)> + '_ {
        let total = self.total();
        let uniform = 1.0 / self.len.max(1) as f64;
        let w = if total > 0.0 { w.clamp(0.0, 1.0) } else { 0.0 };
        self.iter().map(move |o| {
            let by_eff = if total > 0.0 {
                o.efficiency / total
            } else {
                0.0
            };
            (o, w * by_eff + (1.0 - w) * uniform)
        })
    }
}

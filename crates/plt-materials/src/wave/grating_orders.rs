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

use super::prefix::Prefix;
use crate::bsdf::grating::{Efficiencies, GratingParams, GratingType, MAX_LOBE_COUNT};
use glam::{DVec2, DVec3, Vec2};
use plt_beam::diffraction::{grating_efficiency_lanes, grating_upsilon};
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

/// The propagating orders |n| ≤ N of one incident direction and wavelength: their efficiencies, from
/// the first propagating n on (they are consecutive: the line of centres −ŝ⊥ + nΔ ĝ meets the disk in
/// one segment, and order 0 always propagates); a centre is recomputed when read. Built several
/// times per path vertex, so kept small and never cleared beyond what it holds ([`Prefix`]), and
/// built in place by the hot paths ([`Self::set`]): a set returned or moved is copied whole,
/// capacity and all.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Orders {
    first: i32,
    /// −ŝ⊥, ĝ and Δ = λ0/(ηi Λ).
    minus_s: DVec2,
    g: DVec2,
    step: f64,
    efficiency: Prefix<f64, MAX_ORDERS>,
}

impl Orders {
    /// The orders for light from `s` (local, s.z > 0) of vacuum wavelength `lambda_m` on the side of
    /// index `n_s`, grating axis `g`.
    pub fn new(p: &GratingParams, s: DVec3, g: DVec2, lambda_m: f64, n_s: f64) -> Self {
        let mut o = Self::default();
        o.set(p, s, g, lambda_m, n_s);
        o
    }

    /// [`Self::new`] into `self`, replacing what it held.
    pub fn set(&mut self, p: &GratingParams, s: DVec3, g: DVec2, lambda_m: f64, n_s: f64) {
        // One lane of the many-wavelength build (the same operations: one code for both).
        let mut lanes = OrdersLanes::<1>::empty();
        lanes.set(p, s, g, &[lambda_m], &[n_s]);
        lanes.lane_into(0, self);
    }

    /// Order n's direction: r̂⊥ = −ŝ⊥ + nΔ ĝ.
    fn centre(&self, n: i32) -> DVec2 {
        self.minus_s + self.g * (n as f64 * self.step)
    }

    /// How many orders propagate.
    pub fn len(&self) -> usize {
        self.efficiency.len()
    }

    pub fn is_empty(&self) -> bool {
        self.efficiency.is_empty()
    }

    /// The propagating orders, in increasing n.
    pub fn iter(&self) -> impl Iterator<Item = Order> + '_ {
        self.efficiency
            .as_slice()
            .iter()
            .enumerate()
            .map(|(i, &efficiency)| {
                let n = self.first + i as i32;
                Order {
                    n,
                    centre: self.centre(n),
                    efficiency,
                }
            })
    }

    /// Σ efficiencies.
    pub fn total(&self) -> f64 {
        self.efficiency.as_slice().iter().sum()
    }

    /// The probability of choosing each order when sampling: `w`·efficiency/Σ + (1 − `w`)/count
    /// (uniform where every efficiency is 0).
    pub fn selection(&self, w: f64) -> impl Iterator<Item = (Order, f64)> + '_ {
        let total = self.total();
        let uniform = 1.0 / self.len().max(1) as f64;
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

/// A fixed efficiency (the paper renderer's `lobes`): order 0 carries `q`, ±m `lobes[m − 1]`.
fn fixed_efficiency(q: f64, lobes: &[f64], n: i32) -> f64 {
    match n.unsigned_abs() as usize {
        0 => q,
        m => lobes.get(m - 1).copied().unwrap_or(0.0),
    }
}

/// An efficiency as kept: finite and ≥ 0.
fn clean(e: f64) -> f64 {
    if e.is_finite() {
        e.max(0.0)
    } else {
        0.0
    }
}

/// The propagating orders of `N` wavelengths at once (lane i: wavelength i), for the evaluations
/// that need every wavelength's orders at one pair of directions (the envelope spectrum, the full
/// evaluation): each order n is computed for all lanes together, so the efficiencies' power series
/// runs over the lanes at once. [`Orders::new`] is its one-lane case, and [`Self::lane`] is
/// [`Orders::new`] at that wavelength bit for bit. Built in place as [`Orders`] is ([`Self::set`]:
/// 2 kB of capacity for four lanes).
#[derive(Clone, Copy, Debug)]
pub struct OrdersLanes<const N: usize> {
    /// Row j holds order `lo` + j, for the orders that propagate in any lane (consecutive: each
    /// lane's are, and all hold order 0).
    lo: i32,
    minus_s: DVec2,
    g: DVec2,
    step: [f64; N],
    /// Per lane: its first propagating order and how many.
    first: [i32; N],
    len: [usize; N],
    /// Per row and lane, the efficiency (0 where that lane's order does not propagate).
    efficiency: Prefix<[f64; N], MAX_ORDERS>,
}

impl<const N: usize> OrdersLanes<N> {
    /// [`Orders::new`] at `lambda_m[i]`, `n_s[i]` for every lane i (the same `s`, `g`).
    pub fn new(p: &GratingParams, s: DVec3, g: DVec2, lambda_m: &[f64; N], n_s: &[f64; N]) -> Self {
        let mut o = Self::empty();
        o.set(p, s, g, lambda_m, n_s);
        o
    }

    /// No orders, to [`Self::set`].
    pub fn empty() -> Self {
        OrdersLanes {
            lo: 0,
            minus_s: DVec2::ZERO,
            g: DVec2::ZERO,
            step: [0.0; N],
            first: [0; N],
            len: [0; N],
            efficiency: Prefix::new(),
        }
    }

    /// [`Self::new`] into `self`, replacing what it held.
    pub fn set(
        &mut self,
        p: &GratingParams,
        s: DVec3,
        g: DVec2,
        lambda_m: &[f64; N],
        n_s: &[f64; N],
    ) {
        self.lo = 0;
        self.minus_s = -s.truncate();
        self.g = g;
        self.step = std::array::from_fn(|i| lambda_m[i] / (n_s[i] * p.pitch_m));
        self.first = [0; N];
        self.len = [0; N];
        self.efficiency.clear();
        let valid: [bool; N] =
            std::array::from_fn(|i| s.z > 0.0 && lambda_m[i] > 0.0 && n_s[i] > 0.0);
        if valid.iter().any(|&v| v) {
            self.push_orders(p, s, &valid, lambda_m, n_s);
        }
    }

    /// The propagating orders of the `valid` lanes, pushed onto an empty set, then each lane's
    /// efficiencies scaled to sum to at most 1 (see [`Orders`]).
    fn push_orders(
        &mut self,
        p: &GratingParams,
        s: DVec3,
        valid: &[bool; N],
        lambda_m: &[f64; N],
        n_s: &[f64; N],
    ) {
        let k: [f64; N] = std::array::from_fn(|i| TAU * n_s[i] / lambda_m[i]);
        let n_max = p.lobe_count.min(MAX_LOBE_COUNT) as i32;
        for n in -n_max..=n_max {
            let mut propagates = [false; N];
            let mut cos_o = [0.0; N];
            for i in 0..N {
                let centre = self.minus_s + self.g * (n as f64 * self.step[i]);
                let m2 = centre.length_squared();
                propagates[i] = valid[i] && m2 <= 1.0;
                cos_o[i] = (1.0 - m2).max(0.0).sqrt();
            }
            if !propagates.iter().any(|&v| v) {
                if self.efficiency.is_empty() {
                    continue;
                }
                break;
            }
            let efficiency = match &p.efficiencies {
                Efficiencies::Height { b_m } => {
                    let upsilon =
                        std::array::from_fn(|i| grating_upsilon(k[i], *b_m, s.z, cos_o[i]));
                    grating_efficiency_lanes(n, &upsilon)
                }
                Efficiencies::Fixed { q, lobes } => [fixed_efficiency(*q, lobes, n); N],
            };
            if self.efficiency.is_empty() {
                self.lo = n;
            }
            let mut row = [0.0; N];
            for i in 0..N {
                if propagates[i] {
                    if self.len[i] == 0 {
                        self.first[i] = n;
                    }
                    debug_assert_eq!(
                        self.first[i] + self.len[i] as i32,
                        n,
                        "a lane's orders are consecutive"
                    );
                    self.len[i] += 1;
                    row[i] = clean(efficiency[i]);
                }
            }
            self.efficiency.push(row);
        }
        for i in 0..N {
            let rows = self.rows_of(i);
            let sum: f64 = self.efficiency.as_slice()[rows.clone()]
                .iter()
                .map(|r| r[i])
                .sum();
            if sum > 1.0 {
                self.efficiency.as_mut_slice()[rows]
                    .iter_mut()
                    .for_each(|r| r[i] /= sum);
            }
        }
    }

    /// The rows of lane i's orders.
    fn rows_of(&self, i: usize) -> std::ops::Range<usize> {
        let j0 = (self.first[i] - self.lo).max(0) as usize;
        j0..j0 + self.len[i]
    }

    /// Lane i's orders, as [`Orders::new`] gives them.
    pub fn lane(&self, i: usize) -> Orders {
        let mut o = Orders::default();
        self.lane_into(i, &mut o);
        o
    }

    /// [`Self::lane`] into `out`, replacing what it held.
    pub fn lane_into(&self, i: usize, out: &mut Orders) {
        out.first = if self.len[i] > 0 { self.first[i] } else { 0 };
        out.minus_s = self.minus_s;
        out.g = self.g;
        out.step = self.step[i];
        out.efficiency.clear();
        for r in &self.efficiency.as_slice()[self.rows_of(i)] {
            out.efficiency.push(r[i]);
        }
    }

    /// The orders of any lane, in increasing n: n, and per lane the centre's r̂⊥ and the
    /// efficiency (0 where that lane's order does not propagate).
    pub fn rows(&self) -> impl Iterator<Item = (i32, [DVec2; N], [f64; N])> + '_ {
        self.efficiency
            .as_slice()
            .iter()
            .enumerate()
            .map(move |(j, &e)| {
                let n = self.lo + j as i32;
                let centre =
                    std::array::from_fn(|i| self.minus_s + self.g * (n as f64 * self.step[i]));
                (n, centre, e)
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wave::tests_grating::{grating, toward_az};

    /// Each lane is [`Orders::new`] at its wavelength bit for bit — efficiencies by height (the
    /// power series, and the recurrences for υ > 5 on a tall grating) and fixed — at normal,
    /// oblique and grazing incidence, for 1 to 32 lobes, across the spectrum (a lane can lose
    /// orders the others keep), in air and water; a lane with no valid wavelength has no orders.
    #[test]
    fn lanes_are_each_wavelengths_orders() {
        let mut lanes_compared = 0;
        for bsdf in [
            r#"<float name="pitch" value="4"/><float name="height" value="0.25"/>"#,
            r#"<float name="pitch" value="1.2"/><float name="height" value="0.9"/><integer name="lobeCount" value="10"/>"#,
            r#"<float name="pitch" value="30"/><float name="height" value="0.2"/><integer name="lobeCount" value="32"/>"#,
            r#"<float name="pitch" value="0.8"/><float name="height" value="0.3"/><integer name="lobeCount" value="1"/>"#,
            r#"<float name="pitch" value="2"/><string name="lobes" value="0.2, 0.1"/><float name="q" value="0.5"/>"#,
        ] {
            let gr = grating(&format!(r#"<bsdf type="grating">{bsdf}</bsdf>"#));
            for (th, az) in [(0.0, 0.0), (30.0, 40.0), (65.0, 200.0), (89.0, 300.0)] {
                let s = toward_az(th, az);
                let g = DVec2::new(0.6, -0.8);
                for n_s in [1.0, 1.33] {
                    let lambda = [360e-9, 480e-9, 655e-9, 830e-9];
                    let lanes = OrdersLanes::new(&gr.params, s, g, &lambda, &[n_s; 4]);
                    for (i, &l) in lambda.iter().enumerate() {
                        let one = Orders::new(&gr.params, s, g, l, n_s);
                        assert_eq!(lanes.lane(i), one, "λ {l} at {th}°/{az}°");
                        let n: Vec<i32> = one.iter().map(|o| o.n).collect();
                        assert!(
                            n.windows(2).all(|w| w[1] == w[0] + 1) && n.contains(&0),
                            "{n:?}"
                        );
                        lanes_compared += 1;
                    }
                }
            }
            let none = OrdersLanes::new(&gr.params, DVec3::Z, DVec2::X, &[0.0, -1.0], &[1.0; 2]);
            assert!(none.lane(0).is_empty() && none.lane(1).is_empty() && none.rows().count() == 0);
        }
        assert_eq!(lanes_compared, 5 * 4 * 2 * 4);
    }
}

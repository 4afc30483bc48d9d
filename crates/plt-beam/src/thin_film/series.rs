//! The beams a film reflects or transmits as a geometric series of Jones amplitudes, and their
//! partially coherent sum (the coherency rule of the [module doc](super)).

use crate::mueller::Mueller;
use num_complex::Complex64;

type C = Complex64;

/// Largest number of beams the tests list (the sums themselves run to infinity).
pub const MAX_BEAMS: usize = 256;

/// Largest lag between two beams visited (γ or ρ^Δ has vanished long before, except at exactly
/// grazing incidence on a lossless film with almost coherent light).
const MAX_LAG: i32 = 1 << 15;

/// One wavelength at one angle, reflected or transmitted: beam 0, beam 1 and the ratio of consecutive
/// beams after it, per component (s, p).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilmSeries {
    /// Beam 0 (s, p): r01 in reflection, t01 t12 e^(iδ/2) in transmission.
    pub a0: [C; 2],
    /// Beam 1 (s, p).
    pub a1: [C; 2],
    /// Ratio of consecutive beams from beam 1 on (s, p): r10 r12 e^(iδ).
    pub ratio: [C; 2],
    /// exp(−[(shear)²/σ⊥² + (path)²/σzz²]/2) for one step: γ(Δ) = gᐞ^(Δ²).
    pub g: f64,
    /// The power factor (1 in reflection; Re(η_s cos ϑ_s)/(n0 cos ϑ0) in transmission).
    pub power: f64,
    /// cos ϑ_f inside the film (0 for an evanescent wave).
    pub cos_f: f64,
}

impl FilmSeries {
    /// Fully coherent light (γ ≡ 1) needs only the series' sum, a0 + a1/(1 − ratio): the closed form
    /// replaces the beams by one. It is also the only valid form when the film's wave is evanescent:
    /// the Fresnel coefficients from the evanescent side can exceed 1 in modulus, and the beam series
    /// diverges where its sum does not.
    pub(super) fn collapsed(mut self) -> FilmSeries {
        if self.g < 1.0 {
            return self;
        }
        for c in 0..2 {
            let sum = self.a0[c] + self.a1[c] / (C::new(1.0, 0.0) - self.ratio[c]);
            if sum.is_finite() {
                self.a0[c] = sum;
                self.a1[c] = C::new(0.0, 0.0);
                self.ratio[c] = C::new(0.0, 0.0);
            }
        }
        self
    }

    /// The amplitudes a_0 … a_{M−1} of component `c` (0 = s, 1 = p) into `out`; returns M.
    #[cfg(test)]
    pub(super) fn amplitudes(&self, c: usize, out: &mut [C; MAX_BEAMS]) -> usize {
        out[0] = self.a0[c];
        let mut a = self.a1[c];
        let rho = self.ratio[c].norm();
        let mut n = 1;
        while n < MAX_BEAMS {
            out[n] = a;
            n += 1;
            a *= self.ratio[c];
            if a.norm() < 1e-12 * (self.a1[c].norm() + 1e-300) || rho == 0.0 {
                break;
            }
        }
        n
    }

    /// Σ_{m,n ≥ 0} γ(m − n) x_m y_n* for the series of components `cx` and `cy`, in closed form: with
    /// x_m = x₁ ρx^(m−1) (m ≥ 1), the pairs m, n ≥ 1 at lag Δ = m − n ≥ 0 sum to
    /// x₁ y₁* ρx^Δ/(1 − ρx ρy*) (ρy*^|Δ| for Δ < 0), so the series is summed to infinity and only the
    /// lags where γ(Δ) = g^(Δ²) and ρ^Δ are not negligible are visited (one for incoherent light).
    #[cfg(test)]
    pub(super) fn cross(&self, cx: usize, cy: usize) -> C {
        let one = C::new(1.0, 0.0);
        let (x0, x1, rx) = (self.a0[cx], self.a1[cx], self.ratio[cx]);
        let (y0, y1, ry) = (
            self.a0[cy].conj(),
            self.a1[cy].conj(),
            self.ratio[cy].conj(),
        );
        let den = one - rx * ry;
        // |den| > 0, without the hypot of `norm`.
        let pairs = if den.re != 0.0 || den.im != 0.0 {
            x1 * y1 / den
        } else {
            C::new(0.0, 0.0)
        };
        let mut sum = x0 * y0 + pairs;
        // ρx^(Δ−1) and ρy*^(Δ−1), then ρ^Δ.
        let (mut px, mut py) = (one, one);
        for lag in 1..MAX_LAG {
            let g = self.g.powi(lag * lag);
            if !(g > 1e-300) {
                break;
            }
            let (xl, yl) = (x1 * px, y1 * py);
            px *= rx;
            py *= ry;
            sum += (xl * y0 + x0 * yl + pairs * (px + py)) * g;
            // |ρ^Δ| < 1e−17, by the squared moduli (hypot costs as much as the rest of the lag).
            if px.norm_sqr() < 1e-34 && py.norm_sqr() < 1e-34 {
                break;
            }
        }
        sum
    }

    /// [`Self::cross`] for the pairs (s, s), (p, p) and (s, p), from two lag series instead of three
    /// pair loops. The lag Δ ≥ 1 of pair (x, y) adds γ(Δ)[x₁ρx^(Δ−1) y₀* + x₀ y₁* ρy*^(Δ−1) +
    /// P(ρx^Δ + ρy*^Δ)], P = x₁y₁*/(1 − ρx ρy*), and γ is real, so every pair's lags are made of
    /// S_c = Σ_{Δ≥1} γ(Δ) ρc^(Δ−1) for c = s, p (ρ* gives S_c*):
    ///   Σ = x₀y₀* + P + x₁y₀* S_x + x₀y₁* S_y* + P (ρx S_x + (ρy S_y)*).
    /// Per lag that is one complex multiply-add per component instead of nine complex products per
    /// pair. The same numbers re-associated (within 1e−14 of [`Self::cross`] relative to the terms'
    /// moduli, tested; γ(Δ) = g^(Δ²) by running products, whose relative error grows by ≤ 2ε a lag).
    /// Without `with_sp` the (s, p) pair is left 0 (what [`Self::powers`] needs).
    pub(super) fn crosses(&self, with_sp: bool) -> [C; 3] {
        let zero = C::new(0.0, 0.0);
        let lag_s = lag_series(self.g, self.ratio[0]);
        // At normal incidence s and p are one series.
        let lag_p = if self.ratio[1] == self.ratio[0] {
            lag_s
        } else {
            lag_series(self.g, self.ratio[1])
        };
        let lags = [lag_s, lag_p];
        let pair = |cx: usize, cy: usize| {
            let (x0, x1, rx) = (self.a0[cx], self.a1[cx], self.ratio[cx]);
            let (y0, y1, ry) = (self.a0[cy].conj(), self.a1[cy].conj(), self.ratio[cy]);
            let den = C::new(1.0, 0.0) - rx * ry.conj();
            let p = if den.re != 0.0 || den.im != 0.0 {
                x1 * y1 / den
            } else {
                zero
            };
            let (sx, sy) = (lags[cx], lags[cy]);
            if sx == zero && sy == zero {
                // Incoherent light (γ(1) = 0): beam 0 and the pairs only.
                return x0 * y0 + p;
            }
            x0 * y0 + p + x1 * y0 * sx + x0 * y1 * sy.conj() + p * (rx * sx + (ry * sy).conj())
        };
        [
            pair(0, 0),
            pair(1, 1),
            if with_sp { pair(0, 1) } else { zero },
        ]
    }

    /// The three sums |s|², |p|², s p* (times the power factor), with a passive film's bounds applied;
    /// s p* = 0 without `with_sp`.
    fn sums(&self, with_sp: bool) -> (f64, f64, C) {
        let k = if self.power.is_finite() {
            self.power
        } else {
            0.0
        };
        // A passive film returns at most what arrives; the clamp only removes rounding (≤ 1e−6,
        // seen for lossless substrates at grazing incidence).
        let [c_ss, c_pp, c_sp] = self.crosses(with_sp);
        let ss = (k * c_ss.re).clamp(0.0, 1.0);
        let pp = (k * c_pp.re).clamp(0.0, 1.0);
        let mut sp = c_sp * k;
        // |Σγ a_s a_p*| ≤ √(ss·pp) (Cauchy–Schwarz for the PSD form γ); guard rounding.
        // Compared squared (no hypot unless it clamps); 0 without `with_sp`.
        let bound2 = ss * pp;
        if !sp.is_finite() {
            sp = C::new(0.0, 0.0);
        } else if with_sp && sp.norm_sqr() > bound2 {
            sp *= bound2.sqrt() / sp.norm();
        }
        (ss, pp, sp)
    }

    /// (s, p): the power reflectances or transmittances of s- and p-polarised light.
    pub fn powers(&self) -> (f64, f64) {
        let (ss, pp, _) = self.sums(false);
        (ss, pp)
    }

    /// The s/p average: what unpolarised light sees.
    pub fn unpolarised(&self) -> f64 {
        let (ss, pp) = self.powers();
        0.5 * (ss + pp)
    }

    /// The Mueller matrix in the s/p frames (x̂ = s), as [`crate::fresnel::sp_mueller`] with the
    /// partially coherent sums (module doc), times the power factor.
    pub fn mueller(&self) -> Mueller {
        let (ss, pp, sp) = self.sums(true);
        let m00 = 0.5 * (ss + pp);
        let m01 = 0.5 * (ss - pp);
        Mueller::from_rows([
            [m00, m01, 0.0, 0.0],
            [m01, m00, 0.0, 0.0],
            [0.0, 0.0, sp.re, sp.im],
            [0.0, 0.0, -sp.im, sp.re],
        ])
    }
}

/// S = Σ_{Δ≥1} γ(Δ) ρ^(Δ−1), γ(Δ) = g^(Δ²) (see [`FilmSeries::crosses`]): γ by the running products
/// g^(Δ²) = g^((Δ−1)²)·g^(2Δ−1), g^(2Δ+1) = g^(2Δ−1)·g²; stopped where γ has underflowed (≤ 1e−300)
/// or |ρ^Δ| < 1e−17 (by its squared modulus), as [`FilmSeries::cross`] stops.
fn lag_series(g: f64, rho: C) -> C {
    let mut sum = C::new(0.0, 0.0);
    // ρ^(Δ−1), γ(Δ − 1) and g^(2Δ−1).
    let (mut power, mut gamma, mut step) = (C::new(1.0, 0.0), 1.0, g);
    let g2 = g * g;
    for _ in 1..MAX_LAG {
        gamma *= step;
        step *= g2;
        if !(gamma > 1e-300) {
            break;
        }
        sum += power * gamma;
        power *= rho;
        if power.norm_sqr() < 1e-34 {
            break;
        }
    }
    sum
}

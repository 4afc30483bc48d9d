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

    /// [`Self::cross`] for the pairs (s, s), (p, p) and (s, p) in one pass over the lags, bit for bit
    /// (tested): γ(Δ) once per lag instead of once per pair, and the powers of ρs, ρs*, ρp, ρp* and
    /// the products x₁ρ^(Δ−1) the pairs share computed once; each pair stops where [`Self::cross`]
    /// would.
    pub(super) fn crosses(&self) -> [C; 3] {
        let one = C::new(1.0, 0.0);
        let zero = C::new(0.0, 0.0);
        // Per component c: x = (a0, a1, ρ) and y = their conjugates, as cross(·, c) takes them.
        let x = |c: usize| (self.a0[c], self.a1[c], self.ratio[c]);
        let y = |c: usize| (self.a0[c].conj(), self.a1[c].conj(), self.ratio[c].conj());
        let (xs, xp, ys, yp) = (x(0), x(1), y(0), y(1));
        // The pairs (x component, y component): (s, s), (p, p), (s, p).
        let pairs_of = |(_, x1, rx): (C, C, C), (_, y1, ry): (C, C, C)| {
            let den = one - rx * ry;
            if den.re != 0.0 || den.im != 0.0 {
                x1 * y1 / den
            } else {
                zero
            }
        };
        let pairs = [pairs_of(xs, ys), pairs_of(xp, yp), pairs_of(xs, yp)];
        let mut sum = [
            xs.0 * ys.0 + pairs[0],
            xp.0 * yp.0 + pairs[1],
            xs.0 * yp.0 + pairs[2],
        ];
        let mut active = [true; 3];
        // ρ^(Δ−1) of ρs, ρp (the x side) and ρs*, ρp* (the y side).
        let (mut pxs, mut pxp, mut pys, mut pyp) = (one, one, one, one);
        for lag in 1..MAX_LAG {
            let g = self.g.powi(lag * lag);
            if !(g > 1e-300) {
                break;
            }
            let (xls, xlp) = (xs.1 * pxs, xp.1 * pxp);
            let (yls, ylp) = (ys.1 * pys, yp.1 * pyp);
            pxs *= xs.2;
            pxp *= xp.2;
            pys *= ys.2;
            pyp *= yp.2;
            let terms = [
                (xls, yls, xs.0, ys.0, pxs, pys),
                (xlp, ylp, xp.0, yp.0, pxp, pyp),
                (xls, ylp, xs.0, yp.0, pxs, pyp),
            ];
            for (k, (xl, yl, x0, y0, px, py)) in terms.into_iter().enumerate() {
                if active[k] {
                    sum[k] += (xl * y0 + x0 * yl + pairs[k] * (px + py)) * g;
                    // |ρ^Δ| < 1e−17, by the squared moduli (hypot costs as much as the rest).
                    if px.norm_sqr() < 1e-34 && py.norm_sqr() < 1e-34 {
                        active[k] = false;
                    }
                }
            }
            if active == [false; 3] {
                break;
            }
        }
        sum
    }

    /// The three sums |s|², |p|², s p* (times the power factor), with a passive film's bounds applied.
    fn sums(&self) -> (f64, f64, C) {
        let k = if self.power.is_finite() {
            self.power
        } else {
            0.0
        };
        // A passive film returns at most what arrives; the clamp only removes rounding (≤ 1e−6,
        // seen for lossless substrates at grazing incidence).
        let [c_ss, c_pp, c_sp] = self.crosses();
        let ss = (k * c_ss.re).clamp(0.0, 1.0);
        let pp = (k * c_pp.re).clamp(0.0, 1.0);
        let mut sp = c_sp * k;
        // |Σγ a_s a_p*| ≤ √(ss·pp) (Cauchy–Schwarz for the PSD form γ); guard rounding.
        let bound = (ss * pp).sqrt();
        if !sp.is_finite() {
            sp = C::new(0.0, 0.0);
        } else if sp.norm() > bound && sp.norm() > 0.0 {
            sp *= bound / sp.norm();
        }
        (ss, pp, sp)
    }

    /// (s, p): the power reflectances or transmittances of s- and p-polarised light.
    pub fn powers(&self) -> (f64, f64) {
        let (ss, pp, _) = self.sums();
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
        let (ss, pp, sp) = self.sums();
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

//! Mueller matrices: frame rotation T (Eq. 59), linear polariser, retarder, ideal depolariser, and the
//! decomposition of non-depolarising Mueller matrices (App. D, Eqs. 51–54, corrected in plt-spec §5).
//!
//! Rotation (spec §1): S1′ = cos2φ S1 + sin2φ S2, S2′ = −sin2φ S1 + cos2φ S2 for a frame turned by φ
//! (the paper's R_T of Eq. 59 with φ → −φ; the spec's check "light along x̂′ → (1,1,0,0)" decides).
//!
//! Decomposition (spec §5): M = m00 M_d M_r with the diattenuation vector the first **column**
//! d = (m10, m20, m30)/m00, D = √(1−d²)(I − d̂d̂ᵀ) + d̂d̂ᵀ, D⁻¹ = (1−d²)^(−½)(I − d̂d̂ᵀ) + d̂d̂ᵀ, M̂3 =
//! lower-right 3×3 / m00, R_M = D⁻¹ M̂3 (Eq. 54). φz, the frame angle encoded by R_M, is read from the
//! S1 row of R_M: (R11, R12) = (cos 2φz, sin 2φz). For M = M_F T (Fresnel × rotation) this is exactly
//! the φ of T, because the Fresnel retardance acts about the S1 axis.

use crate::frame::Frame;
use crate::stokes::Stokes;
use glam::{DMat3, DMat4, DVec3, DVec4};

/// A real 4×4 Mueller matrix (glam column-major storage; use [`Mueller::m`] for M_ij).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mueller(pub DMat4);

impl Default for Mueller {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Mueller {
    pub const IDENTITY: Mueller = Mueller(DMat4::IDENTITY);
    pub const ZERO: Mueller = Mueller(DMat4::ZERO);

    /// From rows: `rows[i][j]` = M_ij.
    pub fn from_rows(rows: [[f64; 4]; 4]) -> Self {
        Self(DMat4::from_cols_array_2d(&rows).transpose())
    }

    /// Element M_ij (row i, column j).
    #[inline]
    pub fn m(&self, i: usize, j: usize) -> f64 {
        self.0.col(j)[i]
    }

    /// Rows as an array.
    pub fn to_rows(&self) -> [[f64; 4]; 4] {
        self.0.transpose().to_cols_array_2d()
    }

    /// M S.
    #[inline]
    pub fn apply(&self, s: Stokes) -> Stokes {
        Stokes(self.0 * s.0)
    }

    /// `self · other` (apply `other` first).
    #[inline]
    pub fn mul(&self, other: &Mueller) -> Mueller {
        Mueller(self.0 * other.0)
    }

    /// The Stokes vector x with (I − self) x = y, by Gaussian elimination with partial pivoting:
    /// what (I − X)⁻¹ y is, without the inverse (a third of its products, and no matrix product
    /// after it). None when the system is singular or the result is not finite.
    ///
    /// When I − X is diagonally dominant by columns with a clear margin (the slab's orders, where
    /// |X| ≪ 1), partial pivoting would not swap a row at any step: elimination keeps each column's
    /// margin (Golub & Van Loan, Thm. 3.4.3), and the margin asked for is far above rounding. The
    /// elimination then runs without the pivot search and row swaps, on the same arithmetic in the
    /// same order: the same result bit for bit (tested), for about half the cost.
    pub fn solve_one_minus(&self, y: Stokes) -> Option<Stokes> {
        // Rows of [I − self | y].
        let c = self.0.to_cols_array_2d();
        let a: [[f64; 5]; 4] = std::array::from_fn(|i| {
            std::array::from_fn(|j| match j {
                4 => y.0[i],
                _ => f64::from(u8::from(i == j)) - c[j][i],
            })
        });
        let x = if column_dominant(&a) {
            eliminate::<false>(a)?
        } else {
            eliminate::<true>(a)?
        };
        let x = DVec4::from_array(x);
        x.is_finite().then_some(Stokes(x))
    }

    /// Scales every element.
    pub fn scale(&self, s: f64) -> Mueller {
        Mueller(self.0 * s)
    }

    /// T(φ) = diag(1, R, 1) for re-expressing Stokes vectors in a frame turned by φ (Eq. 59, spec §1).
    pub fn rotation(phi: f64) -> Mueller {
        let (s, c) = (2.0 * phi).sin_cos();
        Mueller::from_rows([
            [1.0, 0.0, 0.0, 0.0],
            [0.0, c, s, 0.0],
            [0.0, -s, c, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ])
    }

    /// T(φ) with φ = `from.rotation_angle_to(to)` (Eq. 58–59): re-expresses Stokes vectors of `from`
    /// in `to` (same propagation axis).
    pub fn rotation_between(from: &Frame, to: &Frame) -> Mueller {
        Mueller::rotation(from.rotation_angle_to(to))
    }

    /// A Mueller matrix `m_sp` given between the s/p frames (`sp_in` → `sp_out`, e.g. Eq. 29 with
    /// [`Frame::sp_frames`]) expressed between arbitrary beam frames with the same axes `z`:
    /// T(sp_out → beam_out) · m_sp · T(beam_in → sp_in).
    pub fn in_frames(
        m_sp: &Mueller,
        beam_in: &Frame,
        sp_in: &Frame,
        sp_out: &Frame,
        beam_out: &Frame,
    ) -> Mueller {
        Mueller::rotation_between(sp_out, beam_out)
            .mul(m_sp)
            .mul(&Mueller::rotation_between(beam_in, sp_in))
    }

    /// Ideal linear polariser, transmission axis at `theta` from x̂ (uses cos 2θ, sin 2θ).
    pub fn linear_polariser(theta: f64) -> Mueller {
        let (s, c) = (2.0 * theta).sin_cos();
        Mueller::linear_polariser_cs((c, s))
    }

    /// [`Mueller::linear_polariser`] from (cos 2θ, sin 2θ), e.g. [`crate::Frame::double_angle_to`]'s:
    /// no trigonometric function.
    pub fn linear_polariser_cs((c, s): (f64, f64)) -> Mueller {
        Mueller::from_rows([
            [0.5, 0.5 * c, 0.5 * s, 0.0],
            [0.5 * c, 0.5 * c * c, 0.5 * c * s, 0.0],
            [0.5 * s, 0.5 * c * s, 0.5 * s * s, 0.0],
            [0.0, 0.0, 0.0, 0.0],
        ])
    }

    /// Linear retarder (fast axis `theta`, retardance `delta`), e^(−iωt) convention
    /// (equals `Jones::retarder(theta, delta).to_mueller()`).
    pub fn retarder(theta: f64, delta: f64) -> Mueller {
        crate::jones::Jones::retarder(theta, delta).to_mueller()
    }

    /// The ideal depolariser `m00 · diag(1, 0, 0, 0)` (perfectly diffuse surfaces, spec §6).
    pub fn depolariser(m00: f64) -> Mueller {
        Mueller::from_rows([[m00, 0.0, 0.0, 0.0], [0.0; 4], [0.0; 4], [0.0; 4]])
    }

    /// Decomposes a non-depolarising M = m00 M_d M_r (App. D / spec §5). Returns `None` if
    /// m00 ≤ 0 or non-finite entries.
    pub fn decompose(&self) -> Option<Decomposition> {
        let (m00, dv, polariser) = self.diattenuation()?;
        let m3 = DMat3::from_cols(
            DVec3::new(self.m(1, 1), self.m(2, 1), self.m(3, 1)),
            DVec3::new(self.m(1, 2), self.m(2, 2), self.m(3, 2)),
            DVec3::new(self.m(1, 3), self.m(2, 3), self.m(3, 3)),
        ) / m00;
        let r = if polariser {
            // A (near-)perfect polariser: R_M is undetermined (0/0); callers take φz from T (spec §5).
            DMat3::IDENTITY
        } else {
            diattenuator_block_inverse(dv).mul_mat3(&m3)
        };
        let phi_z = if polariser {
            0.0
        } else {
            0.5 * r.col(1).x.atan2(r.col(0).x)
        };
        Some(Decomposition {
            m00,
            d: dv,
            r,
            phi_z,
            polariser,
        })
    }
}

impl Mueller {
    /// What [`Self::decompose`] finds before the retarder: m00, the diattenuation vector d and
    /// whether M is a (near-)perfect polariser (|d| > 1 − 1e−6), bit for bit its `m00`, `d` and
    /// `polariser`; None where it returns None. For callers that need no more (Eq. 18's U is I for
    /// a polariser, whatever R_M is).
    pub fn diattenuation(&self) -> Option<(f64, DVec3, bool)> {
        let m00 = self.m(0, 0);
        if !(m00 > 0.0) || !self.0.is_finite() {
            return None;
        }
        let dv = DVec3::new(self.m(1, 0), self.m(2, 0), self.m(3, 0)) / m00;
        let d = dv.length().min(1.0);
        Some((m00, dv, d > 1.0 - 1e-6))
    }
}

/// 1 − |d|², computed without cancellation for |d| near 1 as (1 − d)(1 + d).
fn one_minus_d2(d: f64) -> f64 {
    ((1.0 - d) * (1.0 + d)).max(0.0)
}

/// D = √(1−d²)(I − d̂d̂ᵀ) + d̂d̂ᵀ (Eq. 52).
pub fn diattenuator_block(dv: DVec3) -> DMat3 {
    let d = dv.length();
    if d == 0.0 {
        return DMat3::IDENTITY;
    }
    let u = dv / d;
    let p = DMat3::from_cols(u * u.x, u * u.y, u * u.z);
    (DMat3::IDENTITY - p) * one_minus_d2(d.min(1.0)).sqrt() + p
}

/// D⁻¹ = (1−d²)^(−½)(I − d̂d̂ᵀ) + d̂d̂ᵀ (closed form; spec §5, no Sherman–Morrison). Requires d < 1.
pub fn diattenuator_block_inverse(dv: DVec3) -> DMat3 {
    let d = dv.length();
    if d == 0.0 {
        return DMat3::IDENTITY;
    }
    let u = dv / d;
    let p = DMat3::from_cols(u * u.x, u * u.y, u * u.z);
    (DMat3::IDENTITY - p) * (1.0 / one_minus_d2(d.min(1.0)).sqrt().max(f64::MIN_POSITIVE)) + p
}

/// Result of [`Mueller::decompose`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Decomposition {
    /// Mean intensity coefficient m00.
    pub m00: f64,
    /// Diattenuation vector (first column / m00).
    pub d: DVec3,
    /// Retarder block R_M (3×3, orthogonal for a physical non-depolarising M); identity when `polariser`.
    pub r: DMat3,
    /// Frame angle φz encoded by R_M (half the S1-row rotation angle); 0 when `polariser`.
    pub phi_z: f64,
    /// d > 1 − 1e−6: a perfect polariser; take φz from T and U = I (spec §5).
    pub polariser: bool,
}

impl Decomposition {
    /// m00 M_d M_r: the matrix this decomposition represents (Eqs. 51, 53).
    pub fn recompose(&self) -> Mueller {
        let dm = diattenuator_block(self.d);
        let md = DMat4::from_cols(
            DVec4::new(1.0, self.d.x, self.d.y, self.d.z),
            DVec4::new(self.d.x, dm.col(0).x, dm.col(0).y, dm.col(0).z),
            DVec4::new(self.d.y, dm.col(1).x, dm.col(1).y, dm.col(1).z),
            DVec4::new(self.d.z, dm.col(2).x, dm.col(2).y, dm.col(2).z),
        );
        let r = self.r;
        let mr = DMat4::from_cols(
            DVec4::X,
            DVec4::new(0.0, r.col(0).x, r.col(0).y, r.col(0).z),
            DVec4::new(0.0, r.col(1).x, r.col(1).y, r.col(1).z),
            DVec4::new(0.0, r.col(2).x, r.col(2).y, r.col(2).z),
        );
        Mueller(md * mr * self.m00)
    }
}

/// True when each column j of the 4×4 part of `a` has |a_jj| above the sum of its other entries'
/// magnitudes by a margin of 10⁻⁶ |a_jj| (see [`Mueller::solve_one_minus`]).
fn column_dominant(a: &[[f64; 5]; 4]) -> bool {
    (0..4).all(|j| {
        let off: f64 = (0..4).filter(|&i| i != j).map(|i| a[i][j].abs()).sum();
        let d = a[j][j].abs();
        off < d * (1.0 - 1e-6)
    })
}

/// Gaussian elimination of the augmented 4×5 system `a`, then back substitution; with `PIVOT`
/// the row of the largest pivot is swapped up first at each step. None for a zero (or NaN) pivot.
#[inline(always)]
fn eliminate<const PIVOT: bool>(mut a: [[f64; 5]; 4]) -> Option<[f64; 4]> {
    for k in 0..4 {
        if PIVOT {
            let p = (k..4)
                .max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))
                .unwrap_or(k);
            a.swap(k, p);
        }
        let pivot = a[k][k];
        if !(pivot != 0.0) {
            return None;
        }
        let row = a[k];
        for r in &mut a[k + 1..] {
            let f = r[k] / pivot;
            for (v, p) in r[k + 1..].iter_mut().zip(&row[k + 1..]) {
                *v -= f * p;
            }
        }
    }
    let mut x = [0.0; 4];
    for k in (0..4).rev() {
        let mut v = a[k][4];
        for (p, xj) in a[k][k + 1..4].iter().zip(&x[k + 1..]) {
            v -= p * xj;
        }
        x[k] = v / a[k][k];
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::jones::Jones;
    use num_complex::Complex64 as C;

    #[test]
    fn solve_one_minus_is_the_inverse_applied() {
        // A strongly non-symmetric X with a zero leading entry of I − X (so the pivot must move),
        // a small one (the slab's orders, |X| ≪ 1) and a singular one.
        let y = Stokes::new(1.0, -0.4, 0.25, 0.7);
        let xs = [
            Mueller::from_rows([
                [1.0, 0.3, -0.2, 0.1],
                [0.5, 0.2, 0.4, -0.6],
                [0.0, -0.7, 0.1, 0.3],
                [0.2, 0.1, -0.5, 0.9],
            ]),
            Mueller::retarder(0.3, 1.1).scale(0.04),
        ];
        for x in xs {
            let want = Mueller((DMat4::IDENTITY - x.0).inverse()).apply(y);
            let got = x.solve_one_minus(y).unwrap();
            assert!(
                (got.0 - want.0).abs().max_element() < 1e-14,
                "{got:?} vs {want:?}"
            );
            // And it solves the system.
            let back = got.0 - x.apply(got).0;
            assert!((back - y.0).abs().max_element() < 1e-14);
        }
        assert!(Mueller(DMat4::IDENTITY).solve_one_minus(y).is_none());
        assert!(Mueller::ZERO.scale(f64::NAN).solve_one_minus(y).is_none());
    }
    use proptest::prelude::*;

    fn max_diff(a: &Mueller, b: &Mueller) -> f64 {
        let mut m: f64 = 0.0;
        for i in 0..4 {
            for j in 0..4 {
                m = m.max((a.m(i, j) - b.m(i, j)).abs());
            }
        }
        m
    }

    #[test]
    fn polariser_is_its_jones_derivation_and_obeys_malus() {
        for theta in [0.0, 0.4, -1.1, 2.0] {
            let m = Mueller::linear_polariser(theta);
            assert!(max_diff(&m, &Jones::linear_polariser(theta).to_mueller()) < 1e-15);
            // Malus: light polarised at 0 passes cos²θ.
            let out = m.apply(Stokes::LHP);
            assert!((out.0.x - theta.cos().powi(2)).abs() < 1e-15);
        }
    }

    #[test]
    fn mueller_in_beam_frames() {
        use crate::fresnel::Fresnel;
        // Glass at 56°: beam frames turned by 90° from s/p see s-light as ŷ-light.
        let s_hat = glam::DVec3::new(0.0, 0.829, 0.559).normalize();
        let r_hat = glam::DVec3::new(0.0, -s_hat.y, s_hat.z);
        let (fi, fo) = Frame::sp_frames(s_hat, r_hat, glam::DVec3::X);
        let m_sp = Fresnel::new(s_hat.z, 1.0, C::new(1.5, 0.0)).reflection_mueller();
        let (bi, bo) = (
            fi.rotated(std::f64::consts::FRAC_PI_2),
            fo.rotated(std::f64::consts::FRAC_PI_2),
        );
        let m = Mueller::in_frames(&m_sp, &bi, &fi, &fo, &bo);
        // Unpolarised in, mostly s out: in the turned frame S1 < 0 with the same magnitude.
        let (a, b) = (m_sp.apply(Stokes::S0), m.apply(Stokes::S0));
        assert!((a.0.x - b.0.x).abs() < 1e-15 && (a.0.y + b.0.y).abs() < 1e-15 && a.0.y > 0.0);
        // Same frames: unchanged.
        assert!(max_diff(&Mueller::in_frames(&m_sp, &fi, &fi, &fo, &fo), &m_sp) < 1e-15);
    }

    #[test]
    fn depolariser_kills_polarisation() {
        let out = Mueller::depolariser(0.7).apply(Stokes::new(1.0, 0.5, 0.3, -0.2));
        assert_eq!(out, Stokes::new(0.7, 0.0, 0.0, 0.0));
    }

    #[test]
    fn decomposition_of_fresnel_times_rotation_reads_phi() {
        // Glass-like s/p reflection with a retardance, times a frame rotation.
        let j = Jones::diag(C::new(-0.4, 0.1), C::new(0.2, -0.05));
        for phi in [0.0, 0.3, -0.7, 1.4] {
            let m = j.to_mueller().mul(&Mueller::rotation(phi));
            let dec = m.decompose().unwrap();
            assert!((dec.phi_z - phi).abs() < 1e-12, "{phi} {}", dec.phi_z);
            assert!(max_diff(&dec.recompose(), &m) < 1e-14);
        }
    }

    #[test]
    fn decomposition_is_stable_as_d_goes_to_one() {
        // J = diag(1, ε) R(0.5): d = (1−ε²)/(1+ε²) → 1. Reproduction to 1e−9 relative while d < 1 − 1e−6,
        // then the polariser fallback (finite, flagged).
        for eps in [1e-1, 1e-2, 1e-3, 3e-4, 1e-4, 1e-5, 1e-8, 0.0] {
            let j =
                Jones::diag(C::new(1.0, 0.0), C::new(eps, 0.0)).mul(&Jones::frame_rotation(0.5));
            let m = j.to_mueller();
            let dec = m.decompose().unwrap();
            assert!(dec.r.is_finite() && dec.phi_z.is_finite());
            if dec.polariser {
                assert!(eps < 1e-3);
            } else {
                let err = max_diff(&dec.recompose(), &m) / dec.m00;
                assert!(err < 1e-9, "eps {eps}: {err}");
                assert!((dec.phi_z - 0.5).abs() < 1e-6, "eps {eps}: {}", dec.phi_z);
            }
        }
    }

    fn arb_jones() -> impl Strategy<Value = Jones> {
        proptest::array::uniform8(-1.0f64..1.0).prop_map(|a| {
            Jones([
                [C::new(a[0], a[1]), C::new(a[2], a[3])],
                [C::new(a[4], a[5]), C::new(a[6], a[7])],
            ])
        })
    }

    fn arb_stokes() -> impl Strategy<Value = Stokes> {
        // Physical by construction: a random point in the Poincaré ball times intensity.
        (
            0.0f64..10.0,
            -1.0f64..1.0,
            0.0f64..std::f64::consts::TAU,
            0.0f64..1.0,
        )
            .prop_map(|(i, z, a, p)| {
                let r = (1.0 - z * z).sqrt();
                Stokes::new(i, i * p * r * a.cos(), i * p * r * a.sin(), i * p * z)
            })
    }

    proptest! {
        #[test]
        fn jones_mueller_outputs_are_physical(j in arb_jones(), s in arb_stokes()) {
            let out = j.to_mueller().apply(s);
            // S0² ≥ S1²+S2²+S3² up to rounding of O(1e−12) relative to the (≤ 4·10) entries.
            prop_assert!(out.is_physical(1e-12), "{:?}", out);
        }

        #[test]
        fn dominant_solve_is_the_pivoting_one_bit_for_bit(
            j1 in arb_jones(), j2 in arb_jones(), k in 0.001f64..0.6, s in arb_stokes(),
        ) {
            // X = k J₁J₂ Mueller matrices: slab-like orders from |X| ≪ 1 up to ones where I − X is
            // no longer dominant (then both paths are the pivoting one).
            let x = j1.to_mueller().mul(&j2.to_mueller()).scale(k);
            let c = x.0.to_cols_array_2d();
            let a: [[f64; 5]; 4] = std::array::from_fn(|i| {
                std::array::from_fn(|j| if j == 4 { s.0[i] } else { f64::from(u8::from(i == j)) - c[j][i] })
            });
            prop_assume!(column_dominant(&a));
            let (fast, pivoting) = (eliminate::<false>(a), eliminate::<true>(a));
            prop_assert_eq!(fast.map(|v| v.map(f64::to_bits)), pivoting.map(|v| v.map(f64::to_bits)));
        }

        #[test]
        fn decomposition_reproduces_random_non_depolarising(j in arb_jones()) {
            let m = j.to_mueller();
            prop_assume!(m.m(0, 0) > 1e-3);
            let dec = m.decompose().unwrap();
            prop_assume!(!dec.polariser);
            let amp = 1.0 / ((1.0 - dec.d.length()) * (1.0 + dec.d.length())).sqrt();
            // Rounding in D⁻¹ is amplified by (1−d²)^(−½).
            prop_assert!(max_diff(&dec.recompose(), &m) / dec.m00 < 1e-13 * amp.max(1.0));
            // R_M is a rotation: RᵀR = I.
            let rtr = dec.r.transpose() * dec.r;
            prop_assert!((rtr - DMat3::IDENTITY).to_cols_array().iter().all(|e| e.abs() < 1e-11 * amp * amp));
        }
    }
}

//! Jones matrices and the Mueller matrices derived from them through the coherency formalism.
//!
//! plt-spec §1: "derive every Mueller matrix from its Jones matrix": C′ = J C J†, with C ↔ S by
//! Eq. (8) ([`crate::stokes::Coherency`]). [`Jones::to_mueller`] applies that map to the four basis
//! Stokes vectors, so signs (S3, m23) are consistent by construction. Wave convention e^(−iωt):
//! a retarder's slow axis accumulates the larger phase, e^(+iδ/2) (see [`Jones::retarder`]).

use crate::mueller::Mueller;
use crate::stokes::{Coherency, Stokes};
use glam::{DMat4, DVec4};
use num_complex::Complex64;

type C = Complex64;

/// A 2×2 complex Jones matrix acting on (Ex, Ey), rows = output components.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jones(pub [[C; 2]; 2]);

impl Jones {
    pub const IDENTITY: Jones = Jones([
        [C::new(1.0, 0.0), C::new(0.0, 0.0)],
        [C::new(0.0, 0.0), C::new(1.0, 0.0)],
    ]);

    /// diag(a, b): e.g. Fresnel reflection diag(r_s, r_p) between s/p frames (x̂ = s).
    pub fn diag(a: C, b: C) -> Self {
        Self([[a, C::new(0.0, 0.0)], [C::new(0.0, 0.0), b]])
    }

    /// Components in a frame turned by φ about the propagation axis: E′ = R(φ)ᵀ E,
    /// R(φ) = [[cos φ, −sin φ], [sin φ, cos φ]] (its Mueller matrix is T(φ), Eq. 59).
    pub fn frame_rotation(phi: f64) -> Self {
        let (s, c) = phi.sin_cos();
        Self([
            [C::new(c, 0.0), C::new(s, 0.0)],
            [C::new(-s, 0.0), C::new(c, 0.0)],
        ])
    }

    /// The rotation R(φ) itself (turns a field by φ in a fixed frame).
    fn rotation_matrix(phi: f64) -> Self {
        Self::frame_rotation(-phi)
    }

    /// Ideal linear polariser with transmission axis at `theta` from x̂: [[c², cs], [cs, s²]].
    pub fn linear_polariser(theta: f64) -> Self {
        let (s, c) = theta.sin_cos();
        Self([
            [C::new(c * c, 0.0), C::new(c * s, 0.0)],
            [C::new(c * s, 0.0), C::new(s * s, 0.0)],
        ])
    }

    /// Linear retarder, fast axis at `theta` from x̂, retardance `delta`:
    /// R(θ) diag(e^(−iδ/2), e^(+iδ/2)) R(θ)ᵀ (e^(−iωt): the slow axis gains phase).
    pub fn retarder(theta: f64, delta: f64) -> Self {
        let r = Self::rotation_matrix(theta);
        let d = Self::diag(
            C::from_polar(1.0, -0.5 * delta),
            C::from_polar(1.0, 0.5 * delta),
        );
        r.mul(&d).mul(&r.transpose())
    }

    /// Matrix product `self · other` (apply `other` first).
    pub fn mul(&self, o: &Jones) -> Jones {
        let a = &self.0;
        let b = &o.0;
        Jones([
            [
                a[0][0] * b[0][0] + a[0][1] * b[1][0],
                a[0][0] * b[0][1] + a[0][1] * b[1][1],
            ],
            [
                a[1][0] * b[0][0] + a[1][1] * b[1][0],
                a[1][0] * b[0][1] + a[1][1] * b[1][1],
            ],
        ])
    }

    /// Transpose (no conjugation).
    pub fn transpose(&self) -> Jones {
        let a = &self.0;
        Jones([[a[0][0], a[1][0]], [a[0][1], a[1][1]]])
    }

    /// Conjugate transpose J†.
    pub fn adjoint(&self) -> Jones {
        let a = &self.0;
        Jones([
            [a[0][0].conj(), a[1][0].conj()],
            [a[0][1].conj(), a[1][1].conj()],
        ])
    }

    /// Scales every element.
    pub fn scale(&self, s: C) -> Jones {
        let a = &self.0;
        Jones([[a[0][0] * s, a[0][1] * s], [a[1][0] * s, a[1][1] * s]])
    }

    /// Applies J to a Jones vector.
    pub fn apply(&self, e: [C; 2]) -> [C; 2] {
        let a = &self.0;
        [
            a[0][0] * e[0] + a[0][1] * e[1],
            a[1][0] * e[0] + a[1][1] * e[1],
        ]
    }

    /// C′ = J C J†.
    pub fn apply_coherency(&self, c: &Coherency) -> Coherency {
        let jc = self.mul(&Jones(c.0));
        Coherency(jc.mul(&self.adjoint()).0)
    }

    /// The Mueller matrix of J by the coherency formalism: column j = S(J C(e_j) J†).
    pub fn to_mueller(&self) -> Mueller {
        let mut cols = [DVec4::ZERO; 4];
        for (j, col) in cols.iter_mut().enumerate() {
            let mut e = [0.0; 4];
            e[j] = 1.0;
            let c = Coherency::from_stokes(Stokes(DVec4::from_array(e)));
            *col = self.apply_coherency(&c).to_stokes().0;
        }
        Mueller(DMat4::from_cols(cols[0], cols[1], cols[2], cols[3]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

    fn close(a: &Mueller, b: &Mueller, tol: f64) -> bool {
        (0..4).all(|i| (0..4).all(|j| (a.m(i, j) - b.m(i, j)).abs() <= tol))
    }

    #[test]
    fn mueller_via_coherency_matches_direct_stokes_of_output_field() {
        // Independent route: S of (J E) computed from the field, vs M · S(E).
        let j = Jones([
            [C::new(0.3, -0.2), C::new(0.1, 0.5)],
            [C::new(-0.7, 0.05), C::new(0.2, 0.9)],
        ]);
        let m = j.to_mueller();
        for e in [
            [C::new(1.0, 0.0), C::new(0.0, 0.0)],
            [C::new(0.3, 0.4), C::new(-0.5, 0.7)],
        ] {
            let s_in = Stokes::from_jones_vector(e[0], e[1]);
            let out = j.apply(e);
            let s_direct = Stokes::from_jones_vector(out[0], out[1]);
            let s_m = m.apply(s_in);
            assert!((s_direct.0 - s_m.0).abs().max_element() < 1e-14);
        }
    }

    #[test]
    fn frame_rotation_jones_gives_t() {
        for phi in [0.0, 0.3, -1.2, FRAC_PI_2] {
            assert!(close(
                &Jones::frame_rotation(phi).to_mueller(),
                &Mueller::rotation(phi),
                1e-15
            ));
        }
    }

    #[test]
    fn quarter_wave_plate_at_45_makes_circular_light() {
        // Hand derivation (e^(−iωt)): x-polarised light through a λ/4 plate with fast axis at +45°
        // leaves as E = (1, −i)/√2, whose S3 = −1 by Eq. 8.
        let m = Jones::retarder(FRAC_PI_4, FRAC_PI_2).to_mueller();
        let out = m.apply(Stokes::LHP);
        assert!(
            (out.0 - DVec4::new(1.0, 0.0, 0.0, -1.0))
                .abs()
                .max_element()
                < 1e-15,
            "{out:?}"
        );
    }

    #[test]
    fn retarder_matches_closed_form() {
        // Textbook linear retarder (Collett, written for e^(+iωt)); for e^(−iωt) the sin δ terms
        // change sign. c = cos 2θ, s = sin 2θ.
        for (theta, delta) in [(0.3, 1.1), (-0.7, 2.5), (1.2, 0.0)] {
            let (s, c) = (2.0f64 * theta).sin_cos();
            let (sd, cd) = f64::sin_cos(delta);
            let rows = [
                [1.0, 0.0, 0.0, 0.0],
                [0.0, c * c + s * s * cd, c * s * (1.0 - cd), s * sd],
                [0.0, c * s * (1.0 - cd), s * s + c * c * cd, -c * sd],
                [0.0, -s * sd, c * sd, cd],
            ];
            assert!(close(
                &Jones::retarder(theta, delta).to_mueller(),
                &Mueller::from_rows(rows),
                1e-14
            ));
        }
    }
}

//! The partially coherent two-route rule of a birefringent pass (plt-spec §6): the light split on
//! two routes A, B (Jones matrices) recombines as C ↦ A C A† + B C B† + γ(A C B† + B C A†), γ the
//! incident light's coherence between the routes' entry points. [`two_route_mueller`] is the general
//! rule as a Mueller matrix, [`pass_mueller`] its closed form for a pass through a uniaxial bulk
//! (orthogonal real projectors, the e route retarded by δ), used by
//! [`crate::birefringent_slab`].

use crate::jones::Jones;
use crate::mueller::Mueller;
use glam::{DMat4, DVec4};
use num_complex::Complex64;

type C = Complex64;

const ZERO_JONES: Jones = Jones([[C::new(0.0, 0.0); 2]; 2]);

/// The Mueller matrix of the two-route rule C ↦ A C A† + B C B† + γ(A C B† + B C A†)
/// (column j = S(map(C(e_j))), Eq. 8), evaluated as A C U† + B C V† with U = A + γB, V = B + γA.
/// Every column is made of the same sixteen products Q[r][k][l][m] = A[r][k] U[l][m]* +
/// B[r][k] V[l][m]*: with C(e_j) = [`crate::stokes::Coherency::from_stokes`] of the basis Stokes
/// vectors (½ times I, diag(1, −1), the swap, [[0, −i], [i, 0]]), X_j[r][l] = Σ_km C(e_j)[k][m]
/// Q[r][k][l][m] is ½(Q_r0l0 ± Q_r1l1), ½(Q_r0l1 + Q_r1l0) or (i/2)(Q_r1l0 − Q_r0l1). That is 32
/// complex products per call instead of 64 (this runs for every pass of every birefringent event;
/// equal to the four-sandwich form to rounding, tested).
pub fn two_route_mueller(a: &Jones, b: &Jones, gamma: f64) -> Mueller {
    let g = if gamma.is_nan() {
        0.0
    } else {
        gamma.clamp(0.0, 1.0)
    };
    let (a, b) = (&a.0, &b.0);
    let mix = |x: &[[C; 2]; 2], y: &[[C; 2]; 2]| -> [[C; 2]; 2] {
        std::array::from_fn(|r| std::array::from_fn(|k| x[r][k] + y[r][k] * g))
    };
    let (u, v) = (mix(a, b), mix(b, a));
    // q(r, k, l, m) = A[r][k] conj(U[l][m]) + B[r][k] conj(V[l][m]).
    let mut q = [[[[C::new(0.0, 0.0); 2]; 2]; 2]; 2];
    for (r, qr) in q.iter_mut().enumerate() {
        for (k, qrk) in qr.iter_mut().enumerate() {
            for (l, qrkl) in qrk.iter_mut().enumerate() {
                for (m, z) in qrkl.iter_mut().enumerate() {
                    *z = a[r][k] * u[l][m].conj() + b[r][k] * v[l][m].conj();
                }
            }
        }
    }
    // X_j[r][l] of each basis coherency, then Eq. 8: S0 = Xxx + Xyy, S1 = Xxx − Xyy,
    // S2 = Re(Xxy + Xyx), S3 = Im(Xyx − Xxy).
    let x = |j: usize, r: usize, l: usize| -> C {
        let h = match j {
            0 => q[r][0][l][0] + q[r][1][l][1],
            1 => q[r][0][l][0] - q[r][1][l][1],
            2 => q[r][0][l][1] + q[r][1][l][0],
            _ => {
                let d = q[r][1][l][0] - q[r][0][l][1];
                C::new(-d.im, d.re)
            }
        };
        h * 0.5
    };
    let mut cols = [DVec4::ZERO; 4];
    for (j, col) in cols.iter_mut().enumerate() {
        let (x00, x01, x10, x11) = (x(j, 0, 0), x(j, 0, 1), x(j, 1, 0), x(j, 1, 1));
        *col = DVec4::new(
            x00.re + x11.re,
            x00.re - x11.re,
            x01.re + x10.re,
            x10.im - x01.im,
        );
    }
    Mueller(DMat4::from_cols(cols[0], cols[1], cols[2], cols[3]))
}

/// A pass's two-route matrix ([`two_route_mueller`] of A = û_o û_oᵀ and B = e^(iδ) û_e û_eᵀ, û_e ⊥ û_o
/// real, with γ if the routes split, else 1) in closed form: in the (û_o, û_e) frame it is the
/// partially coherent linear retarder [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, γ cos δ, −γ sin δ],
/// [0, 0, γ sin δ, γ cos δ]] (C_uv → γ e^(−iδ) C_uv), re-expressed in the slab frame by the
/// rotation of 2θ, θ the angle of û_o (cos 2θ = o₀₀ − o₁₁, sin 2θ = 2 o₀₁ from the projector A = `o`).
/// An e route that carries nothing (B = 0) takes the general rule. The same matrix as
/// [`two_route_mueller`] to rounding (tested), at a fraction of its 32 complex products.
pub(crate) fn pass_mueller(o: &Jones, e: &Jones, delta: f64, split: bool, gamma: f64) -> Mueller {
    pass_mueller_sc(o, e, delta.sin_cos(), split, gamma)
}

/// [`pass_mueller_sc`] of the mirrored pass ([`crate::birefringent_slab`]'s `BulkPass::mirrored`:
/// the projectors' off-diagonal entries negated) from the pass's own closed-form matrix `m` (its e
/// route carries something), at the same retardance and γ: s2 changes sign and c2 does not, so the
/// entries linear in s2 — (1, 2), (2, 1), (1, 3), (3, 1) — change sign exactly and the others are the
/// same numbers, bit for bit (tested).
pub(crate) fn mirrored_pass_mueller(m: &Mueller) -> Mueller {
    let mut c = m.0;
    c.z_axis.y = -c.z_axis.y;
    c.y_axis.z = -c.y_axis.z;
    c.w_axis.y = -c.w_axis.y;
    c.y_axis.w = -c.y_axis.w;
    Mueller(c)
}

/// [`pass_mueller`] with (sin δ, cos δ) given (shared by passes of equal retardance).
pub(crate) fn pass_mueller_sc(
    o: &Jones,
    e: &Jones,
    (sd, cd): (f64, f64),
    split: bool,
    gamma: f64,
) -> Mueller {
    if *e == ZERO_JONES {
        return two_route_mueller(o, e, if split { gamma } else { 1.0 });
    }
    let g = if !split {
        1.0
    } else if gamma.is_nan() {
        0.0
    } else {
        gamma.clamp(0.0, 1.0)
    };
    let (gc, gs) = (g * cd, g * sd);
    let c2 = o.0[0][0].re - o.0[1][1].re;
    let s2 = 2.0 * o.0[0][1].re;
    // S1′ = (c2² + γc s2²) S1 + c2 s2 (1 − γc) S2 + γs s2 S3, S2′ = c2 s2 (1 − γc) S1 +
    // (s2² + γc c2²) S2 − γs c2 S3, S3′ = −γs s2 S1 + γs c2 S2 + γc S3 (rows).
    let cross = c2 * s2 * (1.0 - gc);
    Mueller::from_rows([
        [1.0, 0.0, 0.0, 0.0],
        [0.0, c2 * c2 + gc * s2 * s2, cross, gs * s2],
        [0.0, cross, s2 * s2 + gc * c2 * c2, -gs * c2],
        [0.0, -gs * s2, gs * c2, gc],
    ])
}

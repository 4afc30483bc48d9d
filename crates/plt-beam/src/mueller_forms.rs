//! Mueller products that skip the known zeros of their factors, bit for bit glam's products up to
//! the sign of a zero (and without 0·∞ for a non-finite other factor): the s/p form of a smooth
//! face ([`crate::fresnel::sp_mueller`]) and the pass form of a non-diattenuating bulk pass
//! ([`crate::two_route::pass_mueller`]), which the slab's order sum ([`crate::birefringent_slab`])
//! multiplies for every beam.

use crate::mueller::Mueller;
use crate::stokes::Stokes;
use glam::{DMat4, DVec4};

/// True when `m` has the s/p form of [`crate::fresnel::sp_mueller`]: zero outside its two 2×2
/// diagonal blocks.
pub(crate) fn is_sp_form(m: &Mueller) -> bool {
    let c = m.0.to_cols_array_2d();
    (0..2).all(|j| c[j][2] == 0.0 && c[j][3] == 0.0 && c[j + 2][0] == 0.0 && c[j + 2][1] == 0.0)
}

/// `l · r` for an s/p-form face matrix `l` ([`is_sp_form`]): glam's column sums Σ_k l_ik r_kj, in
/// its order (k = 0 … 3), without the products by l's exact zeros, so the same numbers except
/// perhaps the sign of a zero (and no 0·∞ for a non-finite `r`). Half the products of `Mueller::mul`.
pub(crate) fn sp_times(l: &Mueller, r: &Mueller) -> Mueller {
    debug_assert!(is_sp_form(l));
    let (a, b) = (l.0.x_axis, l.0.y_axis);
    let (c, d) = (l.0.z_axis, l.0.w_axis);
    let col = |v: DVec4| {
        DVec4::new(
            a.x * v.x + b.x * v.y,
            a.y * v.x + b.y * v.y,
            c.z * v.z + d.z * v.w,
            c.w * v.z + d.w * v.w,
        )
    };
    Mueller(DMat4::from_cols(
        col(r.0.x_axis),
        col(r.0.y_axis),
        col(r.0.z_axis),
        col(r.0.w_axis),
    ))
}

/// `l · r` for an s/p-form face matrix `r`, as [`sp_times`]: column j of the product is
/// l_0 r_0j + l_1 r_1j (j < 2) or l_2 r_2j + l_3 r_3j (j ≥ 2), l_k the columns of `l`.
pub(crate) fn times_sp(l: &Mueller, r: &Mueller) -> Mueller {
    debug_assert!(is_sp_form(r));
    let (l0, l1, l2, l3) = (l.0.x_axis, l.0.y_axis, l.0.z_axis, l.0.w_axis);
    let (c0, c1, c2, c3) = (r.0.x_axis, r.0.y_axis, r.0.z_axis, r.0.w_axis);
    Mueller(DMat4::from_cols(
        l0 * c0.x + l1 * c0.y,
        l0 * c1.x + l1 * c1.y,
        l2 * c2.z + l3 * c2.w,
        l2 * c3.z + l3 * c3.w,
    ))
}

/// `m · v` for an s/p-form face matrix `m` ([`is_sp_form`]): glam's row sums Σ_k m_ik v_k in its
/// order without the products by m's exact zeros, as [`sp_times`] (half the products of
/// `Mueller::apply`).
#[inline]
pub(crate) fn sp_apply(m: &Mueller, v: Stokes) -> Stokes {
    debug_assert!(is_sp_form(m));
    let (a, b) = (m.0.x_axis, m.0.y_axis);
    let (c, d) = (m.0.z_axis, m.0.w_axis);
    let v = v.0;
    Stokes(DVec4::new(
        a.x * v.x + b.x * v.y,
        a.y * v.x + b.y * v.y,
        c.z * v.z + d.z * v.w,
        c.w * v.z + d.w * v.w,
    ))
}

/// True when `m` has the pass form diag(1, M₃): first row and column (1, 0, 0, 0).
pub(crate) fn is_pass_form(m: &Mueller) -> bool {
    let (c0, m) = (m.0.x_axis, &m.0);
    c0 == DVec4::X && m.y_axis.x == 0.0 && m.z_axis.x == 0.0 && m.w_axis.x == 0.0
}

/// `b · v` for a pass-form `b` ([`is_pass_form`]): v₀ passes, component i ≥ 1 is
/// b_i1 v₁ + b_i2 v₂ + b_i3 v₃ — glam's sums in its order without the terms of b's exact zeros and
/// unit, as [`times_pass`].
#[inline]
pub(crate) fn pass_apply(b: &Mueller, v: Stokes) -> Stokes {
    debug_assert!(is_pass_form(b));
    let v = v.0;
    let (c1, c2, c3) = (b.0.y_axis, b.0.z_axis, b.0.w_axis);
    let row = |i: usize| c1[i] * v.y + c2[i] * v.z + c3[i] * v.w;
    Stokes(DVec4::new(v.x, row(1), row(2), row(3)))
}

/// `l · b` for a pass-form `b` ([`is_pass_form`]): column 0 is l's, column j ≥ 1 is
/// l_1 b_1j + l_2 b_2j + l_3 b_3j — glam's sums in its order without the terms of b's exact zeros
/// and unit, 36 products instead of 64.
pub(crate) fn times_pass(l: &Mueller, b: &Mueller) -> Mueller {
    debug_assert!(is_pass_form(b));
    let (l1, l2, l3) = (l.0.y_axis, l.0.z_axis, l.0.w_axis);
    let col = |c: DVec4| l1 * c.y + l2 * c.z + l3 * c.w;
    Mueller(DMat4::from_cols(
        l.0.x_axis,
        col(b.0.y_axis),
        col(b.0.z_axis),
        col(b.0.w_axis),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_complex::Complex64 as C;
    use rand::{Rng, SeedableRng};

    fn same(got: &Mueller, want: &Mueller) {
        same_values(&got.0.to_cols_array(), &want.0.to_cols_array());
    }

    fn same_values(g: &[f64], w: &[f64]) {
        let (got, want) = (g, w);
        for (a, b) in g.iter().zip(w) {
            assert!(
                a.to_bits() == b.to_bits() || (*a == 0.0 && *b == 0.0),
                "{got:?} vs {want:?}"
            );
        }
    }

    /// The products without the zero blocks are glam's products bit for bit (up to the sign of a
    /// zero), for random general matrices, s/p-form face matrices in both orders and pass-form
    /// matrices (the closed-form retarder of random axes, retardances and γ) on the right.
    #[test]
    fn sparse_products_are_the_full_products() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(11);
        for _ in 0..500 {
            let mut x = || rng.random_range(-2.0..2.0);
            let general = Mueller(DMat4::from_cols_array(&std::array::from_fn(|_| x())));
            let face =
                crate::fresnel::sp_mueller(C::new(x(), x()), C::new(x(), x())).scale(x().abs());
            let (th, delta, g): (f64, f64, f64) = (x() * 2.0, x() * 50.0, x().abs() / 2.0);
            let u = [th.cos(), th.sin()];
            let pass = crate::two_route::pass_mueller(
                &projector(u),
                &projector([-u[1], u[0]]).scale(C::from_polar(1.0, delta)),
                delta,
                true,
                g,
            );
            assert!(is_sp_form(&face) && !is_sp_form(&general));
            assert!(is_pass_form(&pass) && !is_pass_form(&general));
            same(&sp_times(&face, &general), &face.mul(&general));
            same(&times_sp(&general, &face), &general.mul(&face));
            same(&times_pass(&general, &pass), &general.mul(&pass));
            let v = Stokes(DVec4::new(x(), x(), x(), x()));
            let sv = sp_apply(&face, v).0.to_array();
            same_values(&sv, &face.apply(v).0.to_array());
            let pv = pass_apply(&pass, v).0.to_array();
            same_values(&pv, &pass.apply(v).0.to_array());
        }
    }

    fn projector(u: [f64; 2]) -> crate::jones::Jones {
        let c = |v: f64| C::new(v, 0.0);
        crate::jones::Jones([
            [c(u[0] * u[0]), c(u[0] * u[1])],
            [c(u[1] * u[0]), c(u[1] * u[1])],
        ])
    }
}

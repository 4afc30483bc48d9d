//! Scattered coherence shape matrices (Theorem 3.2, Eqs. 18–20, plt-spec §5), and 2×2 SPD helpers.
//!
//! - Tensor rule (spec §1): in a frame turned by φ, θ′ = R(φ)ᵀ θ R(φ), R(φ) = [[cos φ, −sin φ], [sin φ, cos φ]]
//!   (an ellipse keeps its orientation in space): [`rotate_tensor`].
//! - Mixing + rotation (Eq. 20 with U = I): θo_x = Rot(cos²φz θx + sin²φz θy), θo_y = Rot(cos²φz θy +
//!   sin²φz θx): [`mix_and_rotate`]. It obeys Minkowski's inequality √|θo| ≥ cos²φz √|θx| + sin²φz √|θy|
//!   and conserves |θ| when θx = θy (it is an approximation; area is not conserved in general).
//! - Deformation (Eq. 18): U = Ũ⁻¹/√|det Ũ⁻¹| (unit determinant) from the Hessian Ũ (Eq. 19) of
//!   cos ϑo·(intensity of one component after M) with respect to a transverse offset ρ of r̂; with x̂ = s,
//!   Ũx = Hess(cos ϑo |f_ss|²), Ũy = Hess(cos ϑo |f_pp|²) (spec §5; the paper's Eq. 30 swaps them for
//!   x̂ = p). Ũ definite of either sign is accepted (U θ Uᵀ is sign-blind; we return the positive-definite
//!   U); indefinite or nearly singular Ũ gives U = I. [`hessian_fd`] uses 5 extra evaluations.
//! - Full update (Eq. 20): θo = U · Rot(mix) · Uᵀ: [`scatter`]. Specular and grating lobes: U = I.
//!   For a (near-)perfect polariser (d > 1 − 1e−6) callers take φz from T and U = I.

use glam::{DMat2, DVec2, DVec3};

/// R(φ) = [[cos φ, −sin φ], [sin φ, cos φ]].
pub fn rotation2(phi: f64) -> DMat2 {
    let (s, c) = phi.sin_cos();
    rotation2_cs(c, s)
}

/// R(φ) from (cos φ, sin φ).
#[inline]
pub fn rotation2_cs(c: f64, s: f64) -> DMat2 {
    DMat2::from_cols(DVec2::new(c, s), DVec2::new(-s, c))
}

/// θ′ = R(φ)ᵀ θ R(φ): the tensor in a frame turned by φ (spec §1).
pub fn rotate_tensor(theta: DMat2, phi: f64) -> DMat2 {
    let r = rotation2(phi);
    symmetrise(r.transpose() * theta * r)
}

/// [`rotate_tensor`] by the rotation R(φ) (from [`rotation2_cs`]).
#[inline]
fn rotate_tensor_by(theta: DMat2, r: DMat2) -> DMat2 {
    symmetrise(r.transpose() * theta * r)
}

/// (A + Aᵀ)/2.
#[inline]
pub fn symmetrise(a: DMat2) -> DMat2 {
    let off = 0.5 * (a.x_axis.y + a.y_axis.x);
    DMat2::from_cols(DVec2::new(a.x_axis.x, off), DVec2::new(off, a.y_axis.y))
}

/// True if symmetric positive definite (finite, a11 > 0, det > 0).
pub fn is_spd(a: DMat2) -> bool {
    a.is_finite() && a.x_axis.x > 0.0 && a.y_axis.y > 0.0 && a.determinant() > 0.0
}

/// Inverse of an SPD 2×2 matrix; a non-SPD or singular input is regularised (its eigenvalues floored at
/// 1e−300 relative to the trace) so that the result is finite and SPD.
pub fn inverse_spd(a: DMat2) -> DMat2 {
    let a = symmetrise(a);
    let det = a.determinant();
    let tr = a.x_axis.x + a.y_axis.y;
    if det > 0.0 && tr > 0.0 && det.is_finite() {
        let inv = DMat2::from_cols(
            DVec2::new(a.y_axis.y, -a.x_axis.y),
            DVec2::new(-a.y_axis.x, a.x_axis.x),
        ) / det;
        if inv.is_finite() {
            return inv;
        }
    }
    let (l1, l2, v1) = eigen_sym(a);
    let floor = (tr.abs() * 1e-300).max(f64::MIN_POSITIVE);
    let (i1, i2) = (1.0 / l1.max(floor), 1.0 / l2.max(floor));
    let v2 = DVec2::new(-v1.y, v1.x);
    let m = DMat2::from_cols(
        v1 * (i1 * v1.x) + v2 * (i2 * v2.x),
        v1 * (i1 * v1.y) + v2 * (i2 * v2.y),
    );
    if m.is_finite() {
        m
    } else {
        DMat2::IDENTITY
    }
}

/// Eigen-decomposition of a symmetric 2×2: (λ1 ≥ λ2, unit eigenvector of λ1).
pub fn eigen_sym(a: DMat2) -> (f64, f64, DVec2) {
    let (p, q, r) = (a.x_axis.x, 0.5 * (a.x_axis.y + a.y_axis.x), a.y_axis.y);
    let m = 0.5 * (p + r);
    let h = (0.5 * (p - r)).hypot(q);
    let (l1, l2) = (m + h, m - h);
    let v = if q != 0.0 {
        DVec2::new(l1 - r, q).normalize_or(DVec2::X)
    } else if p >= r {
        DVec2::X
    } else {
        DVec2::Y
    };
    (l1, l2, v)
}

/// Eq. 20 without the deformation: mix by cos²φz/sin²φz, then re-express in the outgoing frame.
pub fn mix_and_rotate(theta_x: DMat2, theta_y: DMat2, phi_z: f64) -> (DMat2, DMat2) {
    let (s, c) = phi_z.sin_cos();
    mix_and_rotate_cs(theta_x, theta_y, (c, s))
}

/// [`mix_and_rotate`] given (cos φz, sin φz) (one sine and cosine for the mix and both rotations).
pub fn mix_and_rotate_cs(theta_x: DMat2, theta_y: DMat2, (c, s): (f64, f64)) -> (DMat2, DMat2) {
    let (c2, s2) = (c * c, s * s);
    let mx = theta_x * c2 + theta_y * s2;
    let r = rotation2_cs(c, s);
    // Equal components (all light until a diattenuating event) mix to one tensor, the same
    // operations in the same order: rotate it once.
    if theta_x == theta_y {
        let m = rotate_tensor_by(mx, r);
        return (m, m);
    }
    let my = theta_y * c2 + theta_x * s2;
    (rotate_tensor_by(mx, r), rotate_tensor_by(my, r))
}

/// U = Ũ⁻¹/√|det Ũ⁻¹| (Eq. 18), positive definite with det U = 1; I if Ũ is indefinite, nearly
/// singular (|det| ≤ 1e−12 · trace²) or non-finite.
pub fn deformation(u_tilde: DMat2) -> DMat2 {
    let a = symmetrise(u_tilde);
    if !a.is_finite() {
        return DMat2::IDENTITY;
    }
    let det = a.determinant();
    let tr = a.x_axis.x + a.y_axis.y;
    if !(det > 1e-12 * tr * tr) || tr == 0.0 {
        return DMat2::IDENTITY;
    }
    // Definite: make it positive definite (sign-blind), then Ũ⁻¹ √det Ũ = adj(Ũ)/√det Ũ.
    let a = if tr < 0.0 { -a } else { a };
    let adj = DMat2::from_cols(
        DVec2::new(a.y_axis.y, -a.x_axis.y),
        DVec2::new(-a.y_axis.x, a.x_axis.x),
    );
    let u = adj / det.sqrt();
    if u.is_finite() {
        u
    } else {
        DMat2::IDENTITY
    }
}

/// Finite-difference Hessian of `f` at ρ = 0 with step `h` in each transverse coordinate:
/// f(0), f(±h,0), f(0,±h), f(h,h): 5 evaluations beyond the centre (spec §5).
pub fn hessian_fd(mut f: impl FnMut(DVec2) -> f64, h: f64) -> DMat2 {
    hessian_fd_pair(|p| (f(p), 0.0), h).0
}

/// [`hessian_fd`] of two functions evaluated together (one pBSDF call gives both components).
pub fn hessian_fd_pair(mut f: impl FnMut(DVec2) -> (f64, f64), h: f64) -> (DMat2, DMat2) {
    const OFFSETS: [(f64, f64); 6] = [
        (0.0, 0.0),
        (1.0, 0.0),
        (-1.0, 0.0),
        (0.0, 1.0),
        (0.0, -1.0),
        (1.0, 1.0),
    ];
    let mut v = [(0.0, 0.0); 6];
    for (o, out) in OFFSETS.iter().zip(v.iter_mut()) {
        *out = f(DVec2::new(o.0 * h, o.1 * h));
    }
    let h2 = h * h;
    let hess = |g: [f64; 6]| {
        let fxx = (g[1] - 2.0 * g[0] + g[2]) / h2;
        let fyy = (g[3] - 2.0 * g[0] + g[4]) / h2;
        // Forward mixed difference: O(h) accurate, enough for a matrix renormalised to unit determinant.
        let fxy = (g[5] - g[1] - g[3] + g[0]) / h2;
        DMat2::from_cols(DVec2::new(fxx, fxy), DVec2::new(fxy, fyy))
    };
    (hess(v.map(|p| p.0)), hess(v.map(|p| p.1)))
}

/// The outgoing direction r̂ + ρ (normalised) for a transverse offset ρ in the beam frame (x̂, ŷ) of r̂.
pub fn offset_direction(r_hat: DVec3, x_hat: DVec3, y_hat: DVec3, rho: DVec2) -> DVec3 {
    (r_hat + x_hat * rho.x + y_hat * rho.y).normalize_or(r_hat)
}

/// Eq. 20: θo_{x,y} = U_{x,y} · Rot(cos²φz θi_{x,y} + sin²φz θi_{y,x}) · U_{x,y}ᵀ. Outputs are
/// symmetrised; a non-SPD result (impossible in exact arithmetic) falls back to the undeformed tensor.
pub fn scatter(
    theta_x: DMat2,
    theta_y: DMat2,
    phi_z: f64,
    u_x: DMat2,
    u_y: DMat2,
) -> (DMat2, DMat2) {
    let (s, c) = phi_z.sin_cos();
    scatter_cs(theta_x, theta_y, (c, s), u_x, u_y)
}

/// [`scatter`] given (cos φz, sin φz).
pub fn scatter_cs(
    theta_x: DMat2,
    theta_y: DMat2,
    cs: (f64, f64),
    u_x: DMat2,
    u_y: DMat2,
) -> (DMat2, DMat2) {
    let (mx, my) = mix_and_rotate_cs(theta_x, theta_y, cs);
    // No deformation (delta, diffuse, sheet and grating lobes): U θ Uᵀ = θ, and the mixed tensors
    // are already symmetric, so the products below would return them (up to the sign of a zero).
    if u_x == DMat2::IDENTITY && u_y == DMat2::IDENTITY {
        return (mx, my);
    }
    let ox = symmetrise(u_x * mx * u_x.transpose());
    let oy = symmetrise(u_y * my * u_y.transpose());
    (
        if is_spd(ox) { ox } else { mx },
        if is_spd(oy) { oy } else { my },
    )
}

/// Result of [`scatter_from_pbsdf`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScatteredShapes {
    pub theta_x: DMat2,
    pub theta_y: DMat2,
    /// The frame angle used.
    pub phi_z: f64,
    pub u_x: DMat2,
    pub u_y: DMat2,
}

/// Eqs. 17–20 end to end. `m` is the pBSDF Mueller matrix at the scattered direction (incident frame →
/// outgoing frame); `frame_angle` is φ of T when M = M_F T is known (spec §5: read φz from T), else
/// φz comes from the decomposition. `pbsdf(ρ)` returns cos ϑo · M at the outgoing direction offset by ρ
/// in r̂'s transverse plane (see [`offset_direction`]); it is called 6 times with offsets of size `h`.
/// Ũx,y = Hess(m00 ± m10) (Eq. 57 with d from the first column; = cos ϑo |f_ss|², cos ϑo |f_pp|² for
/// Fresnel with x̂ = s). Guards: no decomposition (m00 ≤ 0) or a perfect polariser (d > 1 − 1e−6): U = I;
/// indefinite / singular Ũ: U = I. Pass `h = 0` for specular and grating lobes (U = I, no calls).
pub fn scatter_from_pbsdf(
    theta_x: DMat2,
    theta_y: DMat2,
    m: &crate::mueller::Mueller,
    frame_angle: Option<f64>,
    mut pbsdf: impl FnMut(DVec2) -> crate::mueller::Mueller,
    h: f64,
) -> ScatteredShapes {
    scatter_from_pbsdf_sp(
        theta_x,
        theta_y,
        m,
        frame_angle,
        |rho| {
            let mm = pbsdf(rho);
            (mm.m(0, 0) + mm.m(1, 0), mm.m(0, 0) - mm.m(1, 0))
        },
        h,
    )
}

/// [`scatter_from_pbsdf`] with `pbsdf_sp(ρ)` returning only the two entries the Hessians use,
/// (m00 + m10, m00 − m10) of cos ϑo · M at the offset direction (for Fresnel, cos ϑo |f_ss|² and
/// cos ϑo |f_pp|²): callers that can compute them without the whole Mueller matrix save its cost.
pub fn scatter_from_pbsdf_sp(
    theta_x: DMat2,
    theta_y: DMat2,
    m: &crate::mueller::Mueller,
    frame_angle: Option<f64>,
    pbsdf_sp: impl FnMut(DVec2) -> (f64, f64),
    h: f64,
) -> ScatteredShapes {
    let dec = m.decompose();
    let hessians = (h > 0.0).then_some(move || hessian_fd_pair(pbsdf_sp, h));
    scatter_with_hessians_of(theta_x, theta_y, frame_angle, dec, hessians)
}

/// [`scatter_from_pbsdf_sp`] with the two Hessians Ũx, Ũy of Eq. 19 from `hessians` (called only
/// where M is not a polariser), e.g. in closed form ([`crate::fresnel::half_vector_reflection_hessians`]).
pub fn scatter_with_hessians(
    theta_x: DMat2,
    theta_y: DMat2,
    m: &crate::mueller::Mueller,
    frame_angle: Option<f64>,
    hessians: impl FnOnce() -> (DMat2, DMat2),
) -> ScatteredShapes {
    let dec = m.decompose();
    scatter_with_hessians_of(theta_x, theta_y, frame_angle, dec, Some(hessians))
}

fn scatter_with_hessians_of(
    theta_x: DMat2,
    theta_y: DMat2,
    frame_angle: Option<f64>,
    dec: Option<crate::mueller::Decomposition>,
    hessians: Option<impl FnOnce() -> (DMat2, DMat2)>,
) -> ScatteredShapes {
    let phi_z = match (frame_angle, dec) {
        (Some(p), _) => p,
        (None, Some(d)) => d.phi_z,
        (None, None) => 0.0,
    };
    let (u_x, u_y) = deformations_of(dec.map(|d| d.polariser), hessians);
    let (tx, ty) = scatter(theta_x, theta_y, phi_z, u_x, u_y);
    ScatteredShapes {
        theta_x: tx,
        theta_y: ty,
        phi_z,
        u_x,
        u_y,
    }
}

/// U_x, U_y of Eq. 18 from the Hessians, I where M does not decompose (`polariser` None) or is a
/// (near-)perfect polariser (Some(true)); `hessians` is called only where they are used.
fn deformations_of(
    polariser: Option<bool>,
    hessians: Option<impl FnOnce() -> (DMat2, DMat2)>,
) -> (DMat2, DMat2) {
    match hessians {
        Some(hess) if polariser == Some(false) => {
            let (hx, hy) = hess();
            (deformation(hx), deformation(hy))
        }
        _ => (DMat2::IDENTITY, DMat2::IDENTITY),
    }
}

/// The deformations (U_x, U_y) of [`scatter_with_hessians`], bit for bit, without the shapes: for
/// callers that turn and mix the shape matrices themselves (by the event's (cos φ, sin φ)), so that
/// neither φz nor M's retarder is needed — only whether M is a polariser.
pub fn deformations(
    m: &crate::mueller::Mueller,
    hessians: impl FnOnce() -> (DMat2, DMat2),
) -> (DMat2, DMat2) {
    deformations_of(m.diattenuation().map(|d| d.2), Some(hessians))
}

/// The deformations (U_x, U_y) of [`scatter_from_pbsdf_sp`], bit for bit, without the shapes
/// (see [`deformations`]).
pub fn deformations_from_pbsdf_sp(
    m: &crate::mueller::Mueller,
    pbsdf_sp: impl FnMut(DVec2) -> (f64, f64),
    h: f64,
) -> (DMat2, DMat2) {
    let hessians = (h > 0.0).then_some(move || hessian_fd_pair(pbsdf_sp, h));
    deformations_of(m.diattenuation().map(|d| d.2), hessians)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;
    use std::f64::consts::FRAC_PI_2;

    fn close(a: DMat2, b: DMat2, tol: f64) -> bool {
        (a - b).abs().to_cols_array().iter().all(|e| *e <= tol)
    }

    fn random_spd(rng: &mut Pcg64, scale: f64) -> DMat2 {
        let (l1, l2) = (
            rng.random_range(0.01..10.0) * scale,
            rng.random_range(0.01..10.0) * scale,
        );
        let a: f64 = rng.random_range(0.0..std::f64::consts::PI);
        let r = rotation2(a);
        symmetrise(r * DMat2::from_diagonal(DVec2::new(l1, l2)) * r.transpose())
    }

    #[test]
    fn rotation_by_90_degrees_swaps_axes() {
        let t = DMat2::from_diagonal(DVec2::new(2.0, 5.0));
        assert!(close(
            rotate_tensor(t, FRAC_PI_2),
            DMat2::from_diagonal(DVec2::new(5.0, 2.0)),
            1e-15
        ));
        assert!(close(rotate_tensor(t, 0.0), t, 0.0));
    }

    #[test]
    fn tensor_keeps_its_orientation_in_space() {
        // The quadratic form of a fixed world vector is frame-independent: v_oldᵀ θ v_old = v_newᵀ θ′ v_new.
        let t = DMat2::from_cols(DVec2::new(3.0, 0.7), DVec2::new(0.7, 1.0));
        let v = DVec2::new(0.3, -1.1);
        for phi in [0.3, -2.0, 1.0] {
            let vn = rotation2(phi).transpose() * v; // components in the turned frame
            let tn = rotate_tensor(t, phi);
            assert!((v.dot(t * v) - vn.dot(tn * vn)).abs() < 1e-13);
        }
    }

    /// Without deformation the result is the mixed, rotated tensors: what the U θ Uᵀ products with
    /// U = I give (same values; at most the sign of a zero differs).
    #[test]
    fn identity_deformation_is_the_mix() {
        let mut rng = Pcg64::seed_from_u64(5);
        for _ in 0..500 {
            let (tx, ty) = (random_spd(&mut rng, 1e-3), random_spd(&mut rng, 1e3));
            let phi: f64 = rng.random_range(-4.0..4.0);
            let cs = (phi.cos(), phi.sin());
            let (ox, oy) = scatter_cs(tx, ty, cs, DMat2::IDENTITY, DMat2::IDENTITY);
            let (mx, my) = mix_and_rotate_cs(tx, ty, cs);
            let i = DMat2::IDENTITY;
            let (px, py) = (symmetrise(i * mx * i), symmetrise(i * my * i));
            assert_eq!((ox, oy), (mx, my));
            assert!(ox == px && oy == py, "{ox} vs {px}, {oy} vs {py}");
        }
    }

    #[test]
    fn deformation_has_unit_determinant_and_guards() {
        let u = deformation(DMat2::from_cols(
            DVec2::new(-4.0, 1.0),
            DVec2::new(1.0, -2.0),
        ));
        assert!((u.determinant() - 1.0).abs() < 1e-14 && is_spd(u));
        // Ũ⁻¹ ∝ U: U Ũ is a positive multiple of I.
        let p = u * DMat2::from_cols(DVec2::new(4.0, -1.0), DVec2::new(-1.0, 2.0));
        assert!(close(p, DMat2::IDENTITY * p.x_axis.x, 1e-13) && p.x_axis.x > 0.0);
        assert_eq!(
            deformation(DMat2::from_diagonal(DVec2::new(1.0, -1.0))),
            DMat2::IDENTITY
        );
        assert_eq!(
            deformation(DMat2::from_diagonal(DVec2::new(1.0, 1e-14))),
            DMat2::IDENTITY
        );
        assert_eq!(deformation(DMat2::ZERO), DMat2::IDENTITY);
        assert_eq!(
            deformation(DMat2::from_diagonal(DVec2::new(f64::NAN, 1.0))),
            DMat2::IDENTITY
        );
    }

    #[test]
    fn hessian_fd_of_a_quadratic() {
        // f = 3 + x − 2y + ½(4x² + 2·1.5xy + 6y²): Hessian [[4, 1.5], [1.5, 6]]; the forward mixed
        // difference has error O(h)·third derivatives = 0 for a quadratic.
        let f = |p: DVec2| {
            3.0 + p.x - 2.0 * p.y + 0.5 * (4.0 * p.x * p.x + 3.0 * p.x * p.y + 6.0 * p.y * p.y)
        };
        let h = hessian_fd(f, 1e-3);
        assert!(
            close(
                h,
                DMat2::from_cols(DVec2::new(4.0, 1.5), DVec2::new(1.5, 6.0)),
                1e-6
            ),
            "{h:?}"
        );
    }

    #[test]
    fn deformation_step_conserves_area() {
        let mut rng = Pcg64::seed_from_u64(7);
        for _ in 0..1000 {
            let t = random_spd(&mut rng, 1e12);
            let u = deformation(
                random_spd(&mut rng, 1.0) * if rng.random_bool(0.5) { -1.0 } else { 1.0 },
            );
            let o = symmetrise(u * t * u.transpose());
            assert!((o.determinant() / t.determinant() - 1.0).abs() < 1e-9);
        }
    }

    #[test]
    fn equal_components_take_the_general_mix_bit_for_bit() {
        let t = DMat2::from_cols(DVec2::new(2.0e-3, 0.3e-3), DVec2::new(0.3e-3, 0.7e-3));
        for phi in [0.0f64, 0.4, -1.3, 2.9] {
            let (c, s) = (phi.cos(), phi.sin());
            let (c2, s2) = (c * c, s * s);
            let r = rotation2_cs(c, s);
            let want = rotate_tensor_by(t * c2 + t * s2, r);
            assert_eq!(mix_and_rotate_cs(t, t, (c, s)), (want, want), "{phi}");
        }
    }

    #[test]
    fn mixing_obeys_minkowski_and_keeps_equal_tensors() {
        let mut rng = Pcg64::seed_from_u64(11);
        for _ in 0..1000 {
            let (tx, ty) = (random_spd(&mut rng, 1.0), random_spd(&mut rng, 1.0));
            let phi: f64 = rng.random_range(-3.2..3.2);
            let (ox, oy) = mix_and_rotate(tx, ty, phi);
            let (c2, s2) = (phi.cos().powi(2), phi.sin().powi(2));
            let (dx, dy) = (tx.determinant().sqrt(), ty.determinant().sqrt());
            assert!(ox.determinant().sqrt() >= (c2 * dx + s2 * dy) * (1.0 - 1e-12));
            assert!(oy.determinant().sqrt() >= (c2 * dy + s2 * dx) * (1.0 - 1e-12));
            let (ex, ey) = mix_and_rotate(tx, tx, phi);
            assert!((ex.determinant() / tx.determinant() - 1.0).abs() < 1e-12);
            assert!(close(
                ex,
                ey,
                1e-12 * tx.abs().to_cols_array().iter().cloned().fold(0.0, f64::max)
            ));
        }
    }

    #[test]
    fn shape_matrices_stay_spd_over_1000_scatterings() {
        let mut rng = Pcg64::seed_from_u64(3);
        let (mut tx, mut ty) = (DMat2::IDENTITY * 2.5e7, DMat2::IDENTITY * 2.5e7);
        for _ in 0..1000 {
            let phi = rng.random_range(-3.2..3.2);
            let mk = |rng: &mut Pcg64| {
                let m = DMat2::from_cols(
                    DVec2::new(rng.random_range(-5.0..5.0), rng.random_range(-1.0..1.0)),
                    DVec2::new(0.0, rng.random_range(-5.0..5.0)),
                );
                deformation(m + m.transpose()) // often indefinite → I
            };
            let (ux, uy) = (mk(&mut rng), mk(&mut rng));
            (tx, ty) = scatter(tx, ty, phi, ux, uy);
            assert!(is_spd(tx) && is_spd(ty), "{tx:?} {ty:?}");
        }
    }

    #[test]
    fn scatter_from_synthetic_pbsdf() {
        use crate::fresnel::sp_mueller;
        use crate::mueller::Mueller;
        use num_complex::Complex64 as C;
        // |f_ss|² cos ϑo = exp(−½ρᵀAρ), |f_pp|² cos ϑo = 0.5 exp(−½ρᵀBρ): Ũx = −A, Ũy = −B/2 at ρ = 0,
        // so U_x = A⁻¹√|A| and U_y = B⁻¹√|B| exactly (Eq. 18).
        let a = DMat2::from_cols(DVec2::new(40.0, 5.0), DVec2::new(5.0, 10.0));
        let b = DMat2::from_diagonal(DVec2::new(3.0, 30.0));
        let pb = |rho: DVec2| {
            let fs = (-0.25 * rho.dot(a * rho)).exp();
            let fp = (0.5f64).sqrt() * (-0.25 * rho.dot(b * rho)).exp();
            sp_mueller(C::new(fs, 0.0), C::new(fp, 0.0)).mul(&Mueller::rotation(0.4))
        };
        let (tx, ty) = (
            DMat2::from_diagonal(DVec2::new(1.0, 2.0)),
            DMat2::from_diagonal(DVec2::new(3.0, 1.0)),
        );
        let out = scatter_from_pbsdf(tx, ty, &pb(DVec2::ZERO), Some(0.4), pb, 1e-4);
        let ux = a.inverse() * a.determinant().sqrt();
        let uy = b.inverse() * b.determinant().sqrt();
        assert!(
            close(out.u_x, ux, 1e-3) && close(out.u_y, uy, 1e-3),
            "{:?} vs {ux:?}",
            out.u_x
        );
        let (mx, my) = mix_and_rotate(tx, ty, 0.4);
        assert!(close(
            out.theta_x,
            symmetrise(out.u_x * mx * out.u_x.transpose()),
            1e-12
        ));
        assert!(close(
            out.theta_y,
            symmetrise(out.u_y * my * out.u_y.transpose()),
            1e-12
        ));
        // Without the frame angle, φz is read from the decomposition: the same 0.4.
        let out2 = scatter_from_pbsdf(tx, ty, &pb(DVec2::ZERO), None, pb, 1e-4);
        assert!((out2.phi_z - 0.4).abs() < 1e-12);
        // A perfect polariser (f_pp = 0): U = I and φz from T.
        let pol = |rho: DVec2| {
            sp_mueller(
                C::new((-0.25 * rho.dot(a * rho)).exp(), 0.0),
                C::new(0.0, 0.0),
            )
        };
        let out3 = scatter_from_pbsdf(tx, ty, &pol(DVec2::ZERO), Some(-0.3), pol, 1e-4);
        assert_eq!(
            (out3.u_x, out3.u_y, out3.phi_z),
            (DMat2::IDENTITY, DMat2::IDENTITY, -0.3)
        );
        // h = 0 (specular lobe): U = I, pure Eq. 20 mixing.
        let out4 = scatter_from_pbsdf(tx, ty, &pb(DVec2::ZERO), Some(0.4), |_| unreachable!(), 0.0);
        assert!(close(out4.theta_x, mx, 0.0) && close(out4.theta_y, my, 0.0));
    }

    #[test]
    fn inverse_spd_is_inverse_and_guards() {
        let a = DMat2::from_cols(DVec2::new(1e-20, 3e-21), DVec2::new(3e-21, 2e-20));
        assert!(close(inverse_spd(a) * a, DMat2::IDENTITY, 1e-12));
        let bad = inverse_spd(DMat2::from_diagonal(DVec2::new(1.0, 0.0)));
        assert!(bad.is_finite() && is_spd(bad));
        assert!(inverse_spd(DMat2::ZERO).is_finite());
    }
}

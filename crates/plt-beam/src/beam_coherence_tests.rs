//! The transverse coherence a birefringent slab or a film reads off a beam: its width along a
//! displacement ([`Beam::coherence_width_along`]) and the squared number of widths of a
//! displacement ([`Beam::transverse_exponents`]), against the full 3×3 shape matrix.

use super::*;

#[test]
fn coherence_width_along_is_the_shape_matrix_form() {
    // 1/√(pᵀ Θ½⁻¹ p) with the full 3×3 Θ½⁻¹, bit for bit, for an anisotropic tilted shape, in a
    // rotated frame, at the extreme wavelengths, for σ from sub-wavelength to metres, and
    // displacements with a longitudinal part (which Θ's transverse width ignores).
    let frame = Frame::from_z(DVec3::new(0.3, -0.2, 0.9)).rotated(0.4);
    for lambda in [360e-9, 830e-9] {
        for (area, r) in [(1e-6, 1e-3), (1e-6, 1.0), (1e-12, 30.0), (1.0, 1e-6)] {
            let mut b = Beam::emitted(lambda, 1.0, frame, area, 1e-6);
            b.propagate(r, 1.0);
            b.theta_x = DMat2::from_cols(DVec2::new(3.0, 0.7), DVec2::new(0.7, 1.0)) * b.theta_x;
            for w in [
                frame.x,
                frame.y * 1e-6 + frame.z,
                DVec3::new(1.0, 2.0, -0.5) * 1e-7,
                frame.z,
            ] {
                let u = w.normalize();
                let p = DVec3::new(u.dot(b.frame.x), u.dot(b.frame.y), 0.0);
                let q = p.dot(b.shape_matrix_inverse(Component::Half) * p);
                let want = if q > 0.0 {
                    1.0 / q.sqrt()
                } else {
                    f64::INFINITY
                };
                assert_eq!(b.coherence_width_along(w), want, "{lambda} {area} {r} {w}");
            }
            assert_eq!(b.coherence_width_along(DVec3::ZERO), f64::INFINITY);
        }
    }
}

#[test]
fn transverse_exponents_are_the_squared_widths() {
    // (|w|/σ⊥)² against coherence_width_along, for shapes from incoherent (σ ≈ 1e−11 m) to
    // coherent over metres, anisotropic, at the extreme wavelengths; zero displacements and
    // those along the propagation give 0.
    let frame = Frame::from_z(DVec3::new(-0.4, 0.1, 0.9)).rotated(1.1);
    for lambda in [360e-9, 830e-9] {
        for (area, r) in [(1e-6, 1e-3), (1e-6, 1.0), (1e-12, 30.0), (1.0, 1e-6)] {
            let mut b = Beam::emitted(lambda, 1.0, frame, area, 1e-6);
            b.propagate(r, 1.0);
            b.theta_y = DMat2::from_cols(DVec2::new(0.2, -0.1), DVec2::new(-0.1, 2.0)) * b.theta_y;
            let ws = [
                frame.x * 1e-6,
                (frame.y + frame.z) * 3e-4,
                DVec3::new(1.0, 2.0, -0.5) * 1e-9,
                frame.z,
                DVec3::ZERO,
            ];
            let got = b.transverse_exponents(ws);
            let with = b.transverse_exponents_with(ws, inverse_spd(b.theta_half()));
            assert_eq!(got.map(f64::to_bits), with.map(f64::to_bits));
            for (w, e) in ws.iter().zip(got) {
                let width = b.coherence_width_along(*w);
                let want = if width.is_finite() {
                    (w.length() / width).powi(2)
                } else {
                    0.0
                };
                // Relative to the form's scale |w|² tr Θ⊥⁻¹ (a w along ẑ leaves only rounding).
                let t = b.shape_matrix_inverse(Component::Half);
                let scale = w.length_squared() * (t.x_axis.x + t.y_axis.y);
                assert!(
                    (e - want).abs() <= 1e-14 * scale,
                    "{lambda} {area} {r} {w}: {e} vs {want}"
                );
            }
        }
    }
}

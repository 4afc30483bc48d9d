//! The coherence left between two copies of a beam that split and recombine (a thin film's successive
//! reflections, a birefringent slab's o and e routes): γ = exp(−½[(shear/σ⊥)² + (path/σzz)²]) for a
//! transverse offset `shear` and a path difference `path` against the beam's transverse and
//! longitudinal coherence widths (plt-spec §5).

/// γ for the offsets `shear`, `path` (m) and the widths `sigma_perp_m`, `sigma_zz_m` (m;
/// `f64::INFINITY` is coherent). A zero offset adds nothing; a zero width (incoherent light)
/// decorrelates any other offset fully; NaN input gives 0.
pub fn gamma(shear: f64, path: f64, sigma_perp_m: f64, sigma_zz_m: f64) -> f64 {
    gamma_of_squared(squared(shear, sigma_perp_m), path, sigma_zz_m)
}

/// γ for a transverse offset given as its squared number of widths, (shear/σ⊥)² (what a quadratic
/// form pᵀ Θ⁻¹ p gives without the width itself), and the path difference `path` against
/// `sigma_zz_m`, as [`gamma`].
pub fn gamma_of_squared(shear_squared: f64, path: f64, sigma_zz_m: f64) -> f64 {
    let e = 0.5 * (shear_squared + squared(path, sigma_zz_m));
    if e.is_nan() {
        0.0
    } else {
        (-e).exp()
    }
}

/// (x/σ)²: 0 for a zero offset, infinite for a zero width.
fn squared(x: f64, sigma: f64) -> f64 {
    if x == 0.0 {
        0.0
    } else if !(sigma > 0.0) {
        f64::INFINITY
    } else {
        (x / sigma).powi(2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gamma_at_its_limits() {
        // exp(−½(1 + 4)) for one width of shear and two of path.
        assert!((gamma(2e-6, 6e-6, 2e-6, 3e-6) - (-2.5f64).exp()).abs() < 1e-15);
        // Coherent light and zero offsets keep everything; incoherent light keeps only zero offsets.
        assert_eq!(gamma(1.0, 1.0, f64::INFINITY, f64::INFINITY), 1.0);
        assert_eq!(gamma(0.0, 0.0, 0.0, 0.0), 1.0);
        assert_eq!(gamma(1e-9, 0.0, 0.0, 1.0), 0.0);
        assert_eq!(gamma(0.0, 1e-9, 1.0, 0.0), 0.0);
        assert_eq!(gamma(f64::NAN, 0.0, 1.0, 1.0), 0.0);
    }
}

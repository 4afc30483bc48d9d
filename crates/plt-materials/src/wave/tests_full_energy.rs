//! Energy of the **full evaluation** of rough dielectrics (Gaussian and K-correlation) for a real
//! incident beam, whose coherence on the surface is anisotropic at oblique incidence (the transverse
//! coherence projected onto the surface, cos² ϑ narrower across the plane of incidence): direct and
//! scattered reflection plus transmission sum to 1 within 1 %, from either side, up to 75°.

use super::tests::{beam, dielectric_total, one_wl, wave};
use super::*;
use glam::{DVec2, DVec3};

/// The coarse disk quadrature (64 radii × 128 angles): the lobes here are ≥ 0.1 wide.
fn disk(f: impl Fn(DVec2) -> f64) -> f64 {
    super::tests::disk_quad(64, 128, f)
}

fn s0(b: &WaveBsdf, lambda: f32, s: DVec3, r: DVec3, delta: bool) -> f64 {
    let wl = one_wl(lambda);
    let ctx = WaveContext::new(Vec2::ZERO, &wl);
    let mut beams = [beam(lambda, s)];
    b.scatter_beams(&mut beams, s, r, delta, &ctx);
    assert!(beams[0].is_valid(), "{beams:?}");
    beams[0].radiance()
}

#[test]
fn full_evaluation_of_rough_dielectrics_conserves_energy() {
    let rough = "<float name=\"q\" value=\"0.2\"/><float name=\"sigma2\" value=\"1\"/>";
    let fractal = "<float name=\"q\" value=\"0.2\"/><string name=\"psd\" value=\"kcorrelation\"/>\
                   <float name=\"B\" value=\"1\"/><float name=\"C\" value=\"2\"/>";
    for surface in [rough, fractal] {
        let b = wave(&format!(
            "<bsdf type=\"dielectric\"><float name=\"intIOR\" value=\"1.5\"/><float name=\"extIOR\" value=\"1\"/>{surface}</bsdf>"
        ));
        for lambda in [400.0f32, 700.0] {
            for (deg, n_s, n_t) in [
                (0.0, 1.0, 1.5),
                (45.0, 1.0, 1.5),
                (75.0, 1.0, 1.5),
                (30.0, 1.5, 1.0),
            ] {
                let value = |s: DVec3, r: DVec3, delta: bool| s0(&b, lambda, s, r, delta);
                let total = dielectric_total(deg, n_s, n_t, value, |f| disk(f));
                assert!(
                    (total - 1.0).abs() < 0.01,
                    "{} {lambda} nm {deg}° from n={n_s}: {total}",
                    b.model_name()
                );
            }
        }
    }
}

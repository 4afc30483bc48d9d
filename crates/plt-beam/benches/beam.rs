//! Per-call cost of the beam math that bdpt_plt will run per vertex and wavelength:
//! `cargo bench -p plt-beam`.

use criterion::{criterion_group, criterion_main, Criterion};
use glam::{DMat2, DVec2, DVec3};
use num_complex::Complex64;
use plt_beam::disk::DiskCov;
use plt_beam::{DiskGaussian, EnvelopeSampler, Fresnel, GaussianSurface, LobeGeometry};
use std::f64::consts::TAU;
use std::hint::black_box;

fn envelope(c: &mut Criterion) {
    let surf = GaussianSurface {
        q_m: 0.1e-6,
        sigma_s2_m2: 1e-12,
    };
    // σ²_min = (15 nm)², the default global bound of plt-spec §3.
    let w = surf.envelope_w(2.25e-16);
    let geom = LobeGeometry::reflection(TAU / 500e-9, DVec2::new(0.3, 0.2));
    let smp = EnvelopeSampler::from_envelope(w, &geom, false);
    c.bench_function("EnvelopeSampler::from_envelope", |b| {
        b.iter(|| EnvelopeSampler::from_envelope(black_box(w), black_box(&geom), false))
    });
    c.bench_function("EnvelopeSampler::sample", |b| {
        b.iter(|| smp.sample(black_box(DVec2::new(0.31, 0.77))))
    });
    c.bench_function("EnvelopeSampler::pdf", |b| {
        b.iter(|| smp.pdf(black_box(DVec3::new(0.1, 0.2, 0.97))))
    });
}

fn disk_mass(c: &mut Criterion) {
    for (name, cov) in [
        ("disk_mass wide envelope", DMat2::IDENTITY * 20.0),
        ("disk_mass lobe sigma 0.2", DMat2::IDENTITY * 0.04),
        (
            "disk_mass anisotropic",
            DMat2::from_diagonal(DVec2::new(0.0025, 0.0004)),
        ),
    ] {
        c.bench_function(name, |b| {
            b.iter(|| DiskGaussian::new(black_box(DVec2::new(0.3, 0.1)), cov).disk_mass())
        });
    }
    // A weakly coherent grating order (std ≈ 0.4, cos² projected), a lobe near the rim and a TIR
    // lobe centred outside the disk.
    for (name, mean, cov) in [
        (
            "disk_mass LED grating order",
            DVec2::new(0.45, -0.2),
            DMat2::from_cols(DVec2::new(0.16, 0.03), DVec2::new(0.03, 0.11)),
        ),
        (
            "disk_mass near rim",
            DVec2::new(0.9, 0.2),
            DMat2::from_diagonal(DVec2::new(0.01, 0.004)),
        ),
        (
            "disk_mass outside (TIR)",
            DVec2::new(1.2, 0.1),
            DMat2::IDENTITY * 0.09,
        ),
    ] {
        c.bench_function(name, |b| {
            b.iter(|| DiskGaussian::new(black_box(mean), black_box(cov)).disk_mass())
        });
    }
}

/// The seven orders of a weakly coherent grating (`lobeCount` 3, std ≈ 0.4, steps λ/Λ ≈ 0.14) one
/// at a time and on one line (`DiskCov::masses_on_line`).
fn disk_mass_line(c: &mut Criterion) {
    let cov = DiskCov::new(DMat2::from_cols(
        DVec2::new(0.16, 0.03),
        DVec2::new(0.03, 0.11),
    ));
    let (mu0, d) = (DVec2::new(-0.45, -0.2), DVec2::new(0.14, 0.02));
    c.bench_function("disk_mass 7 grating orders, one by one", |b| {
        b.iter(|| {
            let mut out = [0.0; 7];
            for (j, o) in out.iter_mut().enumerate() {
                *o = cov.mass(black_box(mu0) + d * j as f64);
            }
            out
        })
    });
    c.bench_function("disk_mass 7 grating orders, on one line", |b| {
        b.iter(|| {
            let mut out = [0.0; 7];
            cov.masses_on_line(black_box(mu0), d, &[true; 7], &mut out);
            out
        })
    });
}

fn fresnel(c: &mut Criterion) {
    let gold = Complex64::new(0.2, 3.0);
    let glass = Complex64::new(1.5, 0.0);
    c.bench_function("Fresnel::new conductor", |b| {
        b.iter(|| Fresnel::new(black_box(0.5), 1.0, gold))
    });
    c.bench_function("Fresnel reflection Jones to Mueller", |b| {
        b.iter(|| {
            Fresnel::new(black_box(0.5), 1.0, glass)
                .reflection_jones()
                .to_mueller()
        })
    });
    c.bench_function("Mueller::decompose", |b| {
        let m = Fresnel::new(0.5, 1.0, glass).reflection_mueller();
        b.iter(|| black_box(&m).decompose())
    });
}

/// The hot spots of the coherent demos' materials: the birefringent slab's two-route Mueller matrix
/// (stressed-window: two per event) and the partially coherent thin-film sum (gltf/iridescent,
/// twin-scarab: one per beam per event).
fn slab_and_film(c: &mut Criterion) {
    use plt_beam::birefringent_slab::{two_route_mueller, BirefringentSlab};
    use plt_beam::thin_film::ThinFilm;
    let slab = BirefringentSlab {
        n_ext: 1.0,
        n_o: 1.5,
        delta_n: 1e-4,
        d_m: 5e-3,
        axis: DVec3::new(0.6, 0.8, 0.0),
    };
    let o = slab.optics(DVec3::new(0.3, 0.2, -0.93).normalize(), 550e-9);
    c.bench_function("two_route_mueller (slab pass)", |b| {
        b.iter(|| two_route_mueller(black_box(&o.down.o), black_box(&o.down.e), black_box(0.6)))
    });
    c.bench_function("BirefringentSlab transmission_mueller", |b| {
        b.iter(|| black_box(&o).transmission_mueller(black_box([0.6, 0.5])))
    });
    let film = ThinFilm {
        n0: 1.0,
        n_f: 1.45,
        d_m: 420e-9,
        eta_s: Complex64::new(2.8, 3.2),
    };
    c.bench_function("ThinFilm reflection mueller (partially coherent)", |b| {
        b.iter(|| {
            film.reflection(black_box(0.8), 550e-9, black_box(3e-6), black_box(2e-6))
                .mueller()
        })
    });
}

criterion_group!(
    benches,
    envelope,
    disk_mass,
    disk_mass_line,
    fresnel,
    slab_and_film
);
criterion_main!(benches);

//! The mass over the propagating disk |r̂⊥| ≤ 1 of an isotropic Gaussian (centre at distance `m` from
//! the origin, per-axis standard deviation `std`), tabulated once per process: the envelope lobes of
//! plt-spec §4 are renormalised by it on every evaluation, and the exact adaptive quadrature of
//! [`plt_beam::DiskGaussian::disk_mass`] costs microseconds.
//!
//! Table: m ∈ [0, 4] in steps of 1/128, ln std ∈ [ln ½, ln 1000] in steps of 0.05, interpolated (linear in m, quadratic in ln std)
//! on the log of the mass (tested against the exact mass to 3e−4 relative + 1e−6 absolute). Narrower lobes (std < ½) and
//! centres beyond m = 4 use the exact quadrature; for std > 1000 the density is constant over the disk
//! to 1e−6: mass = exp(−m²/2std²)/(2 std²).

use glam::{DMat2, DVec2};
use plt_beam::DiskGaussian;
use rayon::prelude::*;
use std::sync::OnceLock;

const M_MAX: f64 = 4.0;
const M_STEPS: usize = 512;
const LN_STD_MIN: f64 = -std::f64::consts::LN_2; // ln ½
const LN_STD_MAX: f64 = 6.907_755_278_982_137; // ln 1000
const LN_STEP: f64 = 0.05;

struct Table {
    n_std: usize,
    /// ln of the mass, row-major: [std index][m index] (the tails are near-quadratic in log).
    v: Vec<f64>,
}

fn exact(m: f64, std: f64) -> f64 {
    DiskGaussian::new(DVec2::new(m, 0.0), DMat2::IDENTITY * (std * std)).disk_mass()
}

fn table() -> &'static Table {
    static T: OnceLock<Table> = OnceLock::new();
    T.get_or_init(|| {
        let n_std = ((LN_STD_MAX - LN_STD_MIN) / LN_STEP).ceil() as usize + 1;
        // Rows in parallel (the same values whatever the thread count).
        let v = (0..n_std)
            .into_par_iter()
            .flat_map_iter(|j| {
                let std = (LN_STD_MIN + j as f64 * LN_STEP).exp();
                (0..=M_STEPS).map(move |i| {
                    exact(i as f64 * M_MAX / M_STEPS as f64, std)
                        .max(1e-300)
                        .ln()
                })
            })
            .collect();
        Table { n_std, v }
    })
}

/// ∫_{|r|≤1} N(r; c, std² I) d²r for |c| = `m`, through a small per-thread memo: a vertex's
/// envelope is renormalised by the same (m, std) — one incident direction, one wavelength — in its
/// value, its pdf and the reverse pdf, each time with a logarithm and an exponential (or the exact
/// quadrature). The memo returns [`isotropic_disk_mass_direct`]'s number bit for bit.
pub fn isotropic_disk_mass(m: f64, std: f64) -> f64 {
    let key = [m.to_bits(), std.to_bits()];
    let h = (key[0] ^ key[1].rotate_left(29)).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    let slot = (h >> (64 - MEMO_BITS)) as usize;
    MEMO.with(|memo| {
        let e = memo[slot].get();
        if e.key == key {
            return e.mass;
        }
        let mass = isotropic_disk_mass_direct(m, std);
        memo[slot].set(MemoEntry { key, mass });
        mass
    })
}

/// [`isotropic_disk_mass`] without the memo (the tests' reference).
pub fn isotropic_disk_mass_direct(m: f64, std: f64) -> f64 {
    IsotropicDiskMass::new(std).mass(m)
}

/// One entry of [`isotropic_disk_mass`]'s memo: the bits of (m, std) and the mass.
#[derive(Clone, Copy)]
struct MemoEntry {
    key: [u64; 2],
    mass: f64,
}

const MEMO_BITS: u32 = 6;

thread_local! {
    /// Direct-mapped by a hash of the key; an empty entry's key (all ones: NaN bits in both) is
    /// never looked up by a finite pair, and a NaN input's mass is 0 either way.
    static MEMO: [std::cell::Cell<MemoEntry>; 1 << MEMO_BITS] = const {
        [const { std::cell::Cell::new(MemoEntry { key: [u64::MAX; 2], mass: 0.0 }) }; 1 << MEMO_BITS]
    };
}

/// [`isotropic_disk_mass`] at one standard deviation, prepared for many centres (a grating's
/// orders share their envelope's width): the ln std axis's node and weights are found once.
#[derive(Clone, Copy, Debug)]
pub struct IsotropicDiskMass {
    std: f64,
    /// The first of the three ln std nodes and their Lagrange weights, where the table serves.
    axis: Option<(usize, [f64; 3])>,
}

impl IsotropicDiskMass {
    pub fn new(std: f64) -> Self {
        let axis = if std > 0.0 && std <= 1000.0 {
            let ln = std.ln();
            (ln >= LN_STD_MIN).then(|| {
                let n_std = table().n_std;
                let fy = (ln - LN_STD_MIN) / LN_STEP;
                // Quadratic Lagrange through the three nodes nearest in ln std (the log-mass curves
                // like −(m − 1)²/2std², too much for linear interpolation at small std), linear in m.
                let j0 = (fy.round() as usize).clamp(1, n_std - 2) - 1;
                let x = fy - j0 as f64; // in [0.5, 1.5] inside, up to 2 at the last node
                let w = [
                    0.5 * (x - 1.0) * (x - 2.0),
                    -x * (x - 2.0),
                    0.5 * x * (x - 1.0),
                ];
                (j0, w)
            })
        } else {
            None
        };
        Self { std, axis }
    }

    /// ln of [`Self::mass`] (−∞ where it is 0), without the exponential where the table serves:
    /// `ln_mass(m).exp()` is `mass(m)` there (the table holds ln mass; a value above 0, mass 1, is 0).
    pub fn ln_mass(&self, m: f64) -> f64 {
        let (m, std) = (m.abs(), self.std);
        match self
            .axis
            .filter(|_| std <= 1000.0 && m < M_MAX && std > 0.0)
        {
            Some((j0, w)) => self.table_ln(j0, w, m).min(0.0),
            None => self.mass(m).ln(),
        }
    }

    /// The table's interpolated ln mass at `m` < [`M_MAX`] (quadratic in ln std, linear in m).
    fn table_ln(&self, j0: usize, w: [f64; 3], m: f64) -> f64 {
        let t = table();
        let fx = m * M_STEPS as f64 / M_MAX;
        let i = fx as usize;
        let tx = fx - i as f64;
        let row = M_STEPS + 1;
        let mut v = 0.0;
        for (k, wk) in w.iter().enumerate() {
            let base = (j0 + k) * row;
            v += wk * (t.v[base + i] * (1.0 - tx) + t.v[base + i + 1] * tx);
        }
        v
    }

    /// The mass for a centre at distance `m` from the origin.
    pub fn mass(&self, m: f64) -> f64 {
        let (m, std) = (m.abs(), self.std);
        if !(std > 0.0) || !m.is_finite() {
            return 0.0;
        }
        if std > 1000.0 {
            return (-(m * m) / (2.0 * std * std)).exp() / (2.0 * std * std);
        }
        let Some((j0, w)) = self.axis.filter(|_| m < M_MAX) else {
            return exact(m, std);
        };
        self.table_ln(j0, w, m).exp().clamp(0.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ln_mass is the log of mass (to the rounding of exp∘ln, |ln| ulps) where the table serves, on
    /// the exact quadrature (narrow lobes, far centres) and in the flat limit; −∞ for a zero mass.
    #[test]
    fn ln_mass_is_the_log_of_the_mass() {
        for std in [0.1, 0.6, 3.0, 80.0, 2000.0] {
            let d = IsotropicDiskMass::new(std);
            for m in [0.0, 0.5, 0.99, 1.7, 3.9, 4.5] {
                let (ln, mass) = (d.ln_mass(m), d.mass(m));
                // exp(ln x) rounds to x within |ln x| ulps.
                let tol = 1e-15 * (1.0 + ln.abs()) * mass;
                assert!(
                    (ln.exp() - mass).abs() <= tol,
                    "std {std} m {m}: {ln} vs {mass}"
                );
            }
        }
        assert_eq!(IsotropicDiskMass::new(0.0).ln_mass(0.5), f64::NEG_INFINITY);
    }

    /// The memo returns the direct evaluation's bits, for repeated, interleaved and colliding keys
    /// (more than the memo holds), across the table, the exact-quadrature and the flat ranges.
    #[test]
    fn memoised_mass_is_the_direct_mass() {
        let pairs: Vec<(f64, f64)> = [0.0, 0.3, 0.6, 0.999, 1.0, 1.7, 2.5, 4.0, 5.5, 7.0, 9.0]
            .iter()
            .flat_map(|&m| [0.05, 0.4, 0.5, 3.0, 999.0, 1500.0, 0.0].map(|s| (m, s)))
            .collect();
        assert!(pairs.len() > 1 << MEMO_BITS);
        for round in 0..3 {
            for &(m, s) in pairs.iter().chain(pairs.iter().rev()) {
                let (got, want) = (isotropic_disk_mass(m, s), isotropic_disk_mass_direct(m, s));
                assert_eq!(got.to_bits(), want.to_bits(), "round {round} m {m} std {s}");
            }
        }
        assert_eq!(isotropic_disk_mass(f64::NAN, 1.0), 0.0);
        assert_eq!(isotropic_disk_mass(0.5, f64::NAN), 0.0);
    }

    #[test]
    fn table_matches_the_exact_mass() {
        let mut worst = 0.0f64;
        for j in 0..40 {
            let std = (LN_STD_MIN + (j as f64 + 0.37) * 0.21).exp();
            for i in 0..60 {
                let m = (i as f64 + 0.41) * 0.066;
                let (got, want) = (isotropic_disk_mass(m, std), exact(m, std));
                let err = (got - want).abs();
                assert!(
                    err <= 3e-4 * want + 1e-6,
                    "m {m} std {std}: {got} vs {want}"
                );
                worst = worst.max(err / want.max(1e-300));
            }
        }
        assert!(worst > 0.0, "the table interpolates, it does not look up");
    }

    #[test]
    fn limits() {
        // Narrow lobe well inside: all mass; centred on the rim: half; far outside: none.
        assert!((isotropic_disk_mass(0.0, 1e-3) - 1.0).abs() < 1e-9);
        assert!((isotropic_disk_mass(1.0, 1e-4) - 0.5).abs() < 1e-3);
        assert!(isotropic_disk_mass(2.0, 1e-3) < 1e-12);
        // Very wide: the disk's area times the central density.
        let s = 5000.0;
        assert!((isotropic_disk_mass(0.3, s) * 2.0 * s * s - 1.0).abs() < 1e-6);
        assert_eq!(isotropic_disk_mass(0.5, 0.0), 0.0);
        assert_eq!(isotropic_disk_mass(f64::NAN, 1.0), 0.0);
    }
}

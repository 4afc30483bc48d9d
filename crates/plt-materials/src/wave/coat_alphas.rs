//! Davies' α = exp(−(2 k q μ)²) at the nodes of a coat's ∫T 2μ dμ rule
//! ([`super::gaussian::GaussianInterface::coat_mean_at`]), kept per thread. The 16 values depend on
//! the light's wavenumber k = k₀ n_s and the rms height q only — not on the light's coherence, which
//! sets only the lobe width the rule also reads — yet every evaluation of the rule (the envelope's,
//! each beam's, at every vertex of a path at the same wavelengths) computed its 16 exponentials anew.
//! A small direct-mapped memo keyed by the bits of (k, q) returns them, the same numbers bit for bit
//! ([`node_alphas`] at the nodes). Every coat's rule is the same 16-point Gauss–Legendre rule on
//! [0, 1] (its nodes are the key's third part, by the first and last node, in case one is not).
//!
//! A miss (each new wavelength: one per lane and coat in a sample) takes the 16 exponentials
//! together, branch-free ([`exp_neg_parts`]), not by 16 calls of libm's `exp`: within 1e−15
//! relative of [`alpha_direct`](plt_beam::diffraction::alpha_direct) (tested), which moves a coat's ∫T 2μ dμ by as much.

use plt_beam::fast_exp::exp_neg_parts;
use std::cell::RefCell;

const BITS: u32 = 6;

#[derive(Clone, Copy)]
struct Entry {
    key: [u64; 4],
    alphas: [f64; 16],
}

thread_local! {
    /// An empty entry's key (all ones: NaN bits) matches no finite k.
    static MEMO: RefCell<[Entry; 1 << BITS]> = const {
        RefCell::new([Entry { key: [u64::MAX; 4], alphas: [0.0; 16] }; 1 << BITS])
    };
}

/// [`alpha_direct`](plt_beam::diffraction::alpha_direct)`(k, q_m, mu(i))` at the 16 nodes to
/// 1e−15 relative (exactly 1 for a smooth surface, 0 where it underflows: exp(−x²) ≤ e^(−700)):
/// the exponentials of the nodes together, branch-free, so they vectorise.
pub(super) fn node_alphas(k: f64, q_m: f64, mu: impl Fn(usize) -> f64) -> [f64; 16] {
    let mut alphas = [0.0; 16];
    for (i, a) in alphas.iter_mut().enumerate() {
        let x = 2.0 * k * q_m * mu(i).abs();
        let e = exp_neg_parts(x * x).0;
        *a = if e.is_nan() { 0.0 } else { e };
    }
    alphas
}

/// `f` of the α at the rule's nodes `mu` for wavenumber `k` and rms height `q_m`
/// ([`node_alphas`]), from the memo when it holds them.
pub(super) fn with_node_alphas<R>(
    k: f64,
    q_m: f64,
    mu: impl Fn(usize) -> f64,
    f: impl FnOnce(&[f64; 16]) -> R,
) -> R {
    let key = [k, q_m, mu(0), mu(15)].map(f64::to_bits);
    let h = key
        .iter()
        .fold(0u64, |h, k| (h ^ k).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    let slot = (h >> (64 - BITS)) as usize;
    MEMO.with(|memo| {
        let mut memo = memo.borrow_mut();
        let e = &mut memo[slot];
        if e.key != key {
            e.alphas = node_alphas(k, q_m, mu);
            e.key = key;
        }
        f(&e.alphas)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use plt_beam::diffraction::alpha_direct;

    /// Within 1e−15 relative of libm's α (or both below 1e−300), from a smooth surface (exactly 1)
    /// through tiny, typical and large k q to complete underflow, at the rule's nodes and at μ = 0
    /// and 1.
    #[test]
    fn node_alphas_are_libms_to_1e_15() {
        let nodes = |i: usize| (i as f64 + 0.5) / 16.0;
        let ends = |i: usize| if i.is_multiple_of(2) { 0.0 } else { 1.0 };
        let mut worst: f64 = 0.0;
        for mu in [&nodes as &dyn Fn(usize) -> f64, &ends] {
            for k in [1.0e6, 1.2e7, 2.5e7, 4.0e7] {
                for q in [0.0, 1e-12, 1e-10, 1e-9, 3e-9, 1e-8, 3e-8, 1e-7, 1e-6] {
                    let got = node_alphas(k, q, mu);
                    for (i, g) in got.iter().enumerate() {
                        let want = alpha_direct(k, q, mu(i));
                        if q == 0.0 || mu(i) == 0.0 {
                            assert_eq!(*g, 1.0, "{k} {q} {i}");
                        }
                        if want < 1e-300 {
                            assert!(*g < 1e-300, "{k} {q} {i}: {g} vs {want}");
                            continue;
                        }
                        let rel = (g - want).abs() / want;
                        worst = worst.max(rel);
                        assert!(rel <= 1e-15, "{k} {q} {i}: {g} vs {want} ({rel:e})");
                    }
                }
            }
        }
        assert!(worst > 0.0, "the fast form differs from libm somewhere");
    }

    #[test]
    fn memoised_alphas_are_computed_ones() {
        let mu = |i: usize| (i as f64 + 0.5) / 16.0;
        // Repeated keys, colliding and alternating ones, a smooth surface, huge k q (α underflows),
        // and more keys than the memo holds.
        let many = (0..3 << BITS).map(|j| (1.0e7 + 1.0e5 * j as f64, 1e-8));
        let keys: Vec<(f64, f64)> = [
            (1.2e7, 1e-8),
            (2.5e7, 3e-9),
            (1.2e7, 0.0),
            (1.7e7, 1e-6),
            (1.2e7, 1e-8),
        ]
        .into_iter()
        .chain(many)
        .collect();
        for round in 0..3 {
            for &(k, q) in keys.iter().chain(keys.iter().rev()) {
                let got = with_node_alphas(k, q, mu, |a| *a);
                for (i, a) in got.iter().enumerate() {
                    assert_eq!(
                        a.to_bits(),
                        node_alphas(k, q, mu)[i].to_bits(),
                        "{round} {k} {q} {i}"
                    );
                }
            }
        }
        // Different nodes at the same (k, q) are another key.
        let other = |i: usize| 1.0 - (i as f64 + 0.5) / 16.0;
        let a = with_node_alphas(2e7, 1e-8, mu, |a| *a);
        let b = with_node_alphas(2e7, 1e-8, other, |a| *a);
        assert_eq!(b[0].to_bits(), node_alphas(2e7, 1e-8, other)[0].to_bits());
        assert_ne!(a[0], b[0]);
    }
}

//! Indices of refraction by name, as Mitsuba 0.6 knows them:
//!
//! * [`dielectric`]: the named media of Mitsuba 0.6's `intIOR`/`extIOR` (real indices at ≈ 589 nm,
//!   0–20 °C, mostly from Hecht, *Optics*, 4th ed.), e.g. `"bk7"` → 1.5046;
//! * [`conductor`]: the measured complex indices η + iκ of the `material` parameter of
//!   `conductor`/`roughconductor` (`"Au"`, `"Cu"`, …), spectral curves from the tables in
//!   `data/ior/` (source and coverage in its README). Outside a table's measured range the nearest
//!   measured value is held.
//!
//! Names of dielectrics are case-insensitive (as in Mitsuba); conductor names are matched exactly
//! first and then case-insensitively (Mitsuba 0.6 resolves them as file names).

use crate::{Spectrum, LAMBDA_MAX_NM, LAMBDA_MIN_NM};

include!("ior_tables.rs");

/// Mitsuba 0.6's named dielectric media and their indices of refraction.
pub const DIELECTRICS: &[(&str, f32)] = &[
    ("vacuum", 1.0),
    ("helium", 1.000036),
    ("hydrogen", 1.000132),
    ("air", 1.000277),
    ("carbon dioxide", 1.00045),
    ("water", 1.3330),
    ("acetone", 1.36),
    ("ethanol", 1.361),
    ("carbon tetrachloride", 1.461),
    ("glycerol", 1.4729),
    ("benzene", 1.501),
    ("silicone oil", 1.52045),
    ("bromine", 1.661),
    ("water ice", 1.31),
    ("fused quartz", 1.458),
    ("pyrex", 1.470),
    ("acrylic glass", 1.49),
    ("polypropylene", 1.49),
    ("bk7", 1.5046),
    ("sodium chloride", 1.544),
    ("amber", 1.55),
    ("pet", 1.5750),
    ("diamond", 2.419),
];

/// The index of refraction of a named dielectric medium (case-insensitive), `None` if unknown.
pub fn dielectric(name: &str) -> Option<f32> {
    let lower = name.to_ascii_lowercase();
    DIELECTRICS
        .iter()
        .find(|(n, _)| *n == lower)
        .map(|&(_, v)| v)
}

/// The names [`dielectric`] accepts, comma-separated (for error messages).
pub fn dielectric_names() -> String {
    DIELECTRICS
        .iter()
        .map(|(n, _)| format!("\"{n}\""))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A conductor's complex index of refraction η(λ) + iκ(λ).
#[derive(Clone, Debug, PartialEq)]
pub struct ConductorIor {
    /// Real part η (n).
    pub eta: Spectrum,
    /// Extinction coefficient κ (k).
    pub k: Spectrum,
}

/// The measured index of a named conductor (`"Au"`, `"Cu_palik"`, …). `"none"` is not a table:
/// the BSDFs treat it as an ideal mirror. `None` if unknown.
pub fn conductor(name: &str) -> Option<ConductorIor> {
    let entry = CONDUCTOR_TABLES
        .iter()
        .find(|(n, _, _)| *n == name)
        .or_else(|| {
            CONDUCTOR_TABLES
                .iter()
                .find(|(n, _, _)| n.eq_ignore_ascii_case(name))
        })?;
    Some(ConductorIor {
        eta: parse_spd(entry.1),
        k: parse_spd(entry.2),
    })
}

/// The names [`conductor`] accepts plus `none`, comma-separated (for error messages).
pub fn conductor_names() -> String {
    let mut names: Vec<&str> = CONDUCTOR_TABLES.iter().map(|(n, _, _)| *n).collect();
    names.push("none");
    names.join(", ")
}

/// Parses a `wavelength_nm value` table (lines starting with `#` are comments) into a
/// piecewise-linear spectrum held constant beyond its ends over 360–830 nm. The embedded tables
/// are tested to parse; a malformed line is skipped.
fn parse_spd(text: &str) -> Spectrum {
    let mut lambdas = Vec::new();
    let mut values = Vec::new();
    for line in text.lines() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let mut it = line.split_whitespace().map(str::parse::<f32>);
        if let (Some(Ok(l)), Some(Ok(v))) = (it.next(), it.next()) {
            if lambdas.last().is_none_or(|&last| l > last) {
                lambdas.push(l);
                values.push(v);
            }
        }
    }
    if let (Some(&first), Some(&v0)) = (lambdas.first(), values.first()) {
        if first > LAMBDA_MIN_NM {
            lambdas.insert(0, LAMBDA_MIN_NM);
            values.insert(0, v0);
        }
    }
    if let (Some(&last), Some(&vn)) = (lambdas.last(), values.last()) {
        if last < LAMBDA_MAX_NM {
            lambdas.push(LAMBDA_MAX_NM);
            values.push(vn);
        }
    }
    Spectrum::piecewise_linear(&lambdas, &values).unwrap_or(Spectrum::Constant(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_table_parses_and_covers_the_visible_range() {
        for (name, _, _) in CONDUCTOR_TABLES {
            let ior = conductor(name).unwrap();
            for l in [LAMBDA_MIN_NM, 450.0, 550.0, 650.0, LAMBDA_MAX_NM] {
                let (n, k) = (ior.eta.eval(l), ior.k.eval(l));
                assert!(n.is_finite() && n > 0.0, "{name} η({l}) = {n}");
                assert!(k.is_finite() && k >= 0.0, "{name} κ({l}) = {k}");
            }
        }
        // Mitsuba 0.6's documented list of presets is all there.
        for name in [
            "a-C", "Ag", "Al", "AlAs", "AlSb", "Au", "Be", "Cr", "CsI", "Cu", "Cu2O", "CuO", "d-C",
            "Hg", "HgTe", "Ir", "K", "Li", "MgO", "Mo", "Na_palik", "Nb", "Ni_palik", "Rh", "Se",
            "SiC", "SnTe", "Ta", "Te", "ThF4", "TiC", "TiN", "TiO2", "VC", "V_palik", "VN", "W",
        ] {
            assert!(conductor(name).is_some(), "{name}");
        }
        assert!(conductor("unobtainium").is_none());
        assert_eq!(conductor("au"), conductor("Au"));
    }

    #[test]
    fn values_are_the_tables() {
        // Cu.eta.spd begins "302.400421 1.380000" / "306.133759 1.358438": a knot and a midpoint
        // (the table starts below 360 nm, so nothing is prepended there).
        let cu = conductor("Cu").unwrap();
        assert_eq!(cu.eta.eval(302.400_42), 1.38);
        let mid = 0.5 * (302.400_42 + 306.133_76);
        assert!((cu.eta.eval(mid) - 0.5 * (1.38 + 1.358438)).abs() < 1e-5);
        // Copper's normal-incidence reflectance is low in the blue and high in the red
        // ((n−1)² + k²)/((n+1)² + k²): about 0.6 at 450 nm and 0.95 at 700 nm.
        let r = |l: f32| {
            let (n, k) = (cu.eta.eval(l), cu.k.eval(l));
            ((n - 1.0).powi(2) + k * k) / ((n + 1.0).powi(2) + k * k)
        };
        assert!((0.5..0.7).contains(&r(450.0)), "{}", r(450.0));
        assert!(r(700.0) > 0.93, "{}", r(700.0));
    }

    #[test]
    fn short_tables_are_held_at_their_ends() {
        // AlSb is measured up to 590.4 nm.
        let a = conductor("AlSb").unwrap();
        assert_eq!(a.eta.eval(700.0), a.eta.eval(590.4));
        assert_eq!(a.eta.eval(LAMBDA_MAX_NM), a.eta.eval(590.4));
        assert!(a.eta.eval(700.0) > 0.0);
    }

    #[test]
    fn dielectric_names() {
        assert_eq!(dielectric("bk7"), Some(1.5046));
        assert_eq!(dielectric("Water Ice"), Some(1.31));
        assert_eq!(dielectric("air"), Some(1.000277));
        assert_eq!(dielectric("glass"), None);
        assert!(super::dielectric_names().contains("\"polypropylene\""));
        assert!(conductor_names().contains("none"));
    }
}

//! Building wave BSDFs from `<bsdf>` elements, and the mapping of every classical plugin.
//!
//! | XML type | wave model |
//! |---|---|
//! | `diffuse` | ideal depolariser (Lambertian) |
//! | `conductor`, `dielectric` | rough surface with `q` and `psd`: Gaussian (`sigma2`) or K-correlation (`B`, `C`); smooth for q = 0 |
//! | `roughconductor`, `roughdielectric` | Gaussian surface whose lobe matches the microfacet lobe (below) |
//! | `polarizer`, `retarder` | thin sheets |
//! | `thindielectric` | a thin slab with all internal reflections, polarising; with `birefringence` a uniaxial retarder with the light's coherence ([`super::birefringent`]); with `q` > 0 Gaussian-rough faces: the fraction α specular, the rest in reflected and transmitted lobes ([`super::birefringent_rough`]) |
//! | `thinfilm`, `steinberg2021coating` | a film on a smooth or rough conductor or dielectric, all internal reflections weighted by the light's coherence ([`super::thinfilm`]); on a (rough) plastic's coat, the coat's reflection so, the diffuse base unpolarised ([`super::thinfilm_plastic`]) |
//! | `grating` | diffraction orders −N…N on its base, each broadened by the light's coherence ([`super::grating`]): its own conductor, or a nested `conductor`/`dielectric` (smooth or rough) or `roughconductor`/`roughdielectric`, whose rough lobe is shifted onto every order; on a nested `diffuse` the base alone (no visible orders; warned); other bases are refused |
//! | `null` | invisible |
//! | `twosided`, `mask`, `mixturebsdf`, `blendbsdf`, `bumpmap`, `normalmap` | the same wrapper of the wave children |
//! | `plastic`, `roughplastic` | a dielectric coat (smooth, or the Gaussian surface matching the microfacet lobe) over an ideal depolariser ([`super::coated`]) |
//! | `coating` | the classical lobes, with the coat's mirror polarising by its Fresnel matrix ([`super::incoherent`]) |
//! | every other plugin (`phong`, `ward`, `roughdiffuse`, `difftrans`, `roughcoating`) | its classical lobe as an unpolarised, incoherent scatterer |
//!
//! **Rough microfacet plugins.** σs is chosen so that the lobe width 1/(k σs) at 550 nm equals the
//! microfacet width α/√2 (α the mean of `alphaU`/`alphaV`, the largest texel of a textured α), and q so
//! that Davies' α_direct = exp(−(2kq)²) at normal incidence is 1e−3 at 830 nm (smaller at every shorter
//! wavelength), so nearly everything is scattered. The wave lobe then narrows ∝ λ (1/(kσs)), a physical
//! dispersion the microfacet model lacks: at 400 nm it is 0.73×, at 700 nm 1.27× the microfacet width.

use super::coated::{Base, Coated};
use super::gaussian::{GaussianInterface, Interface, ReflectanceTable};
use super::grating::WaveGrating;
use super::wrappers::{MixWeights, PerturbMap, Wrapper};
use super::{depolariser::Depolariser, incoherent::Incoherent, WaveBsdf};
use crate::bsdf::conductor::ConductorIndex;
use crate::bsdf::params::ior_param;
use crate::texture::Texture;
use crate::{build_bsdf, Bsdf, BuildCache};
use plt_beam::psd::KCorrelationPsd;
use plt_beam::{GaussianSurface, PsdKind, RoughSurface};
use plt_xml::{Error, Object, ObjectKind, Result};
use std::f64::consts::TAU;
use std::sync::Arc;

/// Scene-wide settings of the wave materials (from the integrator and the emitters).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaveSettings {
    /// σ²_min (m²), the envelope's incident coherence variance (plt-spec §3).
    pub sigma2_min_m2: f64,
}

impl Default for WaveSettings {
    /// σ²_min = r²λ²Ω/(2πA) with r = 10 cm, λ = 360 nm and the default Ω = A = 1e−6: ≈ (14 nm)².
    fn default() -> Self {
        let (r, l) = (0.1f64, 360e-9f64);
        WaveSettings {
            sigma2_min_m2: r * r * l * l / TAU,
        }
    }
}

/// The wave number at 550 nm and 830 nm (rad/m).
const K_550: f64 = TAU / 550e-9;
const K_830: f64 = TAU / 830e-9;

/// (q, σs²) in metres of the Gaussian surface standing in for a microfacet lobe of roughness `alpha`.
pub fn gaussian_for_microfacet(alpha: f64) -> GaussianSurface {
    let alpha = alpha.clamp(1e-4, 2.0);
    let sigma_s = std::f64::consts::SQRT_2 / (K_550 * alpha);
    let q = (1000f64).ln().sqrt() / (2.0 * K_830);
    GaussianSurface {
        q_m: q,
        sigma_s2_m2: sigma_s * sigma_s,
    }
}

/// The largest wavenumber k0·η a surface between media of indices `etas` sees (360 nm).
fn k_max(etas: &[f64]) -> f64 {
    let n = etas.iter().copied().fold(1.0, f64::max);
    TAU / 360e-9 * n
}

/// The absolute indices on the two sides of an interface (the exterior only for a conductor).
fn indices(i: &Interface) -> [f64; 2] {
    match i {
        Interface::Conductor { ext_eta, .. } => [*ext_eta, 1.0],
        Interface::Dielectric {
            int_ior, ext_ior, ..
        } => [*int_ior, *ext_ior],
    }
}

fn surface_params(obj: &Object, etas: &[f64]) -> Result<RoughSurface> {
    let props = &obj.props;
    let q = props.float("q", 0.0)?;
    let psd = props.string("psd", "gaussian")?;
    let loc = |n: &str| {
        props
            .get(n)
            .map(|p| p.location.clone())
            .unwrap_or(obj.location.clone())
    };
    let positive = |name: &str, v: f64, unit: &str, min: f64| {
        if v > min && v.is_finite() {
            Ok(v)
        } else {
            Err(Error::at(
                &loc(name),
                format!("{}: {name} must be > {min}{unit}, got {v}", obj.plugin_type),
            ))
        }
    };
    if !(q >= 0.0) || !q.is_finite() {
        return Err(Error::at(
            &loc("q"),
            format!("{}: q must be ≥ 0 µm, got {q}", obj.plugin_type),
        ));
    }
    match psd.as_str() {
        "gaussian" => {
            let sigma2 = positive("sigma2", props.float("sigma2", 1.0)?, " µm²", 0.0)?;
            Ok(GaussianSurface::from_um(q, sigma2).into())
        }
        "kcorrelation" => {
            let b = positive("B", props.float("B", 1.0)?, " µm", 0.0)?;
            let c = positive("C", props.float("C", 2.0)?, "", 1.0)?;
            let psd = KCorrelationPsd {
                q_m: q * 1e-6,
                b_m: b * 1e-6,
                c,
            };
            Ok(RoughSurface::k_correlation(psd, k_max(etas)))
        }
        other => Err(Error::at(
            &loc("psd"),
            format!(
                "{}: unknown psd \"{other}\"; expected \"gaussian\" or \"kcorrelation\"",
                obj.plugin_type
            ),
        )),
    }
}

fn reflectance_tables(
    int_ior: f64,
    ext_ior: f64,
    cache: &mut BuildCache,
) -> Arc<[ReflectanceTable; 2]> {
    cache
        .reflectance_tables
        .entry((int_ior.to_bits(), ext_ior.to_bits()))
        .or_insert_with(|| {
            Arc::new([
                ReflectanceTable::new(int_ior / ext_ior),
                ReflectanceTable::new(ext_ior / int_ior),
            ])
        })
        .clone()
}

fn dielectric_interface(obj: &Object, cache: &mut BuildCache) -> Result<Interface> {
    let int_ior = ior_param(&obj.props, "intIOR", "bk7")? as f64;
    let ext_ior = ior_param(&obj.props, "extIOR", "air")? as f64;
    Ok(Interface::Dielectric {
        int_ior,
        ext_ior,
        rho: reflectance_tables(int_ior, ext_ior, cache),
    })
}

fn conductor_interface(obj: &Object, index: &ConductorIndex) -> Result<Interface> {
    Ok(Interface::Conductor {
        index: index.clone(),
        ext_eta: ior_param(&obj.props, "extEta", "air")? as f64,
    })
}

fn gaussian(
    interface: Interface,
    surface: impl Into<RoughSurface>,
    settings: &WaveSettings,
    spec_r: Texture,
    spec_t: Texture,
) -> WaveBsdf {
    // Build the process-wide disk-mass table now, at load, not on the first render-time call.
    super::disk_table::isotropic_disk_mass(0.3, 1.0);
    WaveBsdf::Gaussian(Box::new(GaussianInterface {
        interface,
        surface: surface.into(),
        sigma2_min_m2: settings.sigma2_min_m2,
        specular_reflectance: spec_r,
        specular_transmittance: spec_t,
        reflect_only: false,
    }))
}

fn one() -> Texture {
    Texture::Constant(plt_spectrum::Spectrum::Constant(1.0))
}

/// Builds the wave BSDF of a `<bsdf>` (and its children), pushing one line per plugin to `log`
/// (`file:line:col type → model, parameters`), which `plt check --integrator bdpt_plt` prints.
pub fn build_wave_bsdf(
    obj: &Object,
    cache: &mut BuildCache,
    settings: &WaveSettings,
    log: &mut Vec<String>,
) -> Result<WaveBsdf> {
    let classical = build_bsdf(obj, cache)?;
    let children = obj.props.objects(ObjectKind::Bsdf);
    let mut line =
        |what: String| log.push(format!("{} {} → {what}", obj.location, obj.plugin_type));
    let wave = match classical {
        Bsdf::Diffuse(d) => {
            line("ideal depolariser (Lambertian)".into());
            WaveBsdf::Depolariser(Depolariser { lambert: d })
        }
        Bsdf::Conductor(c) => {
            let interface = conductor_interface(obj, &c.index)?;
            let surface = surface_params(obj, &indices(&interface))?;
            let b = gaussian(interface, surface, settings, c.specular_reflectance, one());
            line(describe_gaussian(&b));
            b
        }
        Bsdf::Dielectric(d) => {
            let interface = dielectric_interface(obj, cache)?;
            let surface = surface_params(obj, &indices(&interface))?;
            let b = gaussian(
                interface,
                surface,
                settings,
                d.specular_reflectance,
                d.specular_transmittance,
            );
            line(describe_gaussian(&b));
            b
        }
        Bsdf::RoughConductor(c) => {
            let alpha = c.distribution.alpha_range().1 as f64;
            let interface = conductor_interface(obj, &c.index)?;
            let b = gaussian(
                interface,
                gaussian_for_microfacet(alpha),
                settings,
                c.specular_reflectance,
                one(),
            );
            line(format!(
                "{} (microfacet α = {alpha:.4})",
                describe_gaussian(&b)
            ));
            b
        }
        Bsdf::RoughDielectric(d) => {
            let alpha = d.distribution.alpha_range().1 as f64;
            let interface = dielectric_interface(obj, cache)?;
            let b = gaussian(
                interface,
                gaussian_for_microfacet(alpha),
                settings,
                d.specular_reflectance,
                d.specular_transmittance,
            );
            line(format!(
                "{} (microfacet α = {alpha:.4})",
                describe_gaussian(&b)
            ));
            b
        }
        Bsdf::ThinDielectric(mut sheet) => {
            // The rough faces' envelope lobes use the scene's σ²_min.
            if let Some(f) = &mut sheet.rough {
                f.sigma2_min_m2 = settings.sigma2_min_m2;
            }
            let b = super::birefringent::WaveThinDielectric { sheet };
            line(b.describe());
            WaveBsdf::ThinDielectric(Box::new(b))
        }
        Bsdf::ThinFilm(f) => {
            let b = WaveBsdf::ThinFilm(Box::new(super::thinfilm::WaveThinFilm::new(
                &f.substrate,
                &f.coat,
            )));
            line(b.model_name().into());
            b
        }
        Bsdf::Grating(g) => {
            // This element's line goes before its base's.
            let at = log.len();
            let line = |what: String| format!("{} {} → {what}", obj.location, obj.plugin_type);
            match grating_base(obj, &g, &children, cache, settings, log)? {
                GratingBase::Surface(base) => {
                    let b = WaveBsdf::Grating(Box::new(WaveGrating {
                        base,
                        params: g.params,
                        sigma2_min_m2: settings.sigma2_min_m2,
                    }));
                    log.insert(at, line(describe_grating(&b)));
                    b
                }
                GratingBase::Diffuse(b) => {
                    cache.warn(format!(
                        "{}: grating: the diffraction orders of a grating on a diffuse base are not visible (a Lambertian lobe convolved with the orders is Lambertian); bdpt_plt renders the base alone",
                        obj.location
                    ));
                    log.insert(
                        at,
                        line("its diffuse base alone (no visible orders)".into()),
                    );
                    b
                }
            }
        }
        // build_bsdf never returns the internal variant.
        Bsdf::Wave(w) => *w,
        Bsdf::Null(_) => {
            line("invisible".into());
            WaveBsdf::Null
        }
        Bsdf::Sheet(s) => {
            let b = WaveBsdf::Sheet(s);
            line(format!(
                "{}, θ = {:.3}°",
                b.model_name(),
                s.theta_rad.to_degrees()
            ));
            b
        }
        Bsdf::TwoSided(_) => {
            line("two-sided (back mirrored z → −z, as Mitsuba)".into());
            let front = build_wave_bsdf(children[0], cache, settings, log)?;
            let back = match children.get(1) {
                Some(b) => build_wave_bsdf(b, cache, settings, log)?,
                None => front.clone(),
            };
            WaveBsdf::Wrapper(Box::new(Wrapper::TwoSided { front, back }))
        }
        Bsdf::Mask(m) => {
            line("mask over its wave child".into());
            let nested = build_wave_bsdf(children[0], cache, settings, log)?;
            WaveBsdf::Wrapper(Box::new(Wrapper::Mask {
                opacity: m.opacity,
                nested,
            }))
        }
        Bsdf::Mixture(m) => {
            line("incoherent mixture of its wave children".into());
            let parts = children
                .iter()
                .map(|c| build_wave_bsdf(c, cache, settings, log))
                .collect::<Result<Vec<_>>>()?;
            WaveBsdf::Wrapper(Box::new(Wrapper::Mix {
                parts,
                weights: MixWeights::Constant {
                    weights: m.weights,
                    probs: m.probs,
                },
            }))
        }
        Bsdf::Blend(b) => {
            line("incoherent blend of its wave children".into());
            let parts = children
                .iter()
                .map(|c| build_wave_bsdf(c, cache, settings, log))
                .collect::<Result<Vec<_>>>()?;
            WaveBsdf::Wrapper(Box::new(Wrapper::Mix {
                parts,
                weights: MixWeights::Blend(b.weight),
            }))
        }
        Bsdf::BumpMap(b) => {
            line("bump-mapped frame over its wave child".into());
            let nested = build_wave_bsdf(child(&children, obj)?, cache, settings, log)?;
            WaveBsdf::Wrapper(Box::new(Wrapper::Perturbed {
                map: PerturbMap::Bump(b),
                nested,
            }))
        }
        Bsdf::NormalMap(n) => {
            line("normal-mapped frame over its wave child".into());
            let nested = build_wave_bsdf(child(&children, obj)?, cache, settings, log)?;
            WaveBsdf::Wrapper(Box::new(Wrapper::Perturbed {
                map: PerturbMap::Normal(n),
                nested,
            }))
        }
        Bsdf::Plastic(p) => {
            let coat = coat_interface(obj, cache, None, settings, &p.specular_reflectance)?;
            let b = WaveBsdf::Coated(Box::new(Coated {
                coat,
                base: Base::Smooth(p),
            }));
            line(format!(
                "{} (η = {:.4}), incoherent base",
                b.model_name(),
                coat_eta(&b)
            ));
            b
        }
        Bsdf::RoughPlastic(p) => {
            let alpha = p.distribution.alpha_range().1 as f64;
            let surface = gaussian_for_microfacet(alpha);
            let coat =
                coat_interface(obj, cache, Some(surface), settings, &p.specular_reflectance)?;
            let b = WaveBsdf::Coated(Box::new(Coated {
                coat,
                base: Base::Rough(p),
            }));
            line(format!(
                "{} (η = {:.4}, q = {:.4} µm, σs² = {:.4e} µm², microfacet α = {alpha:.4}), incoherent base",
                b.model_name(),
                coat_eta(&b),
                surface.q_m * 1e6,
                surface.sigma_s2_m2 * 1e12
            ));
            b
        }
        Bsdf::Coating(c) => {
            let eta = c.eta as f64;
            line(format!(
                "smooth dielectric coat (η = {eta:.4}, no interference) over its base as an incoherent lobe"
            ));
            WaveBsdf::Incoherent(Incoherent {
                bsdf: Bsdf::Coating(c),
                coat_eta: Some(eta),
            })
        }
        other @ (Bsdf::RoughDiffuse(_)
        | Bsdf::DiffTrans(_)
        | Bsdf::RoughCoating(_)
        | Bsdf::Phong(_)
        | Bsdf::Ward(_)) => {
            line("classical lobe, unpolarised and incoherent".into());
            WaveBsdf::Incoherent(Incoherent {
                bsdf: other,
                coat_eta: None,
            })
        }
    };
    Ok(wave)
}

/// The reflecting coat of a plastic: its dielectric interface (`intIOR`/`extIOR` as the classical
/// plugin reads them), smooth or the given rough surface.
fn coat_interface(
    obj: &Object,
    cache: &mut BuildCache,
    surface: Option<GaussianSurface>,
    settings: &WaveSettings,
    spec_r: &Texture,
) -> Result<GaussianInterface> {
    let int_ior = ior_param(&obj.props, "intIOR", "polypropylene")? as f64;
    let ext_ior = ior_param(&obj.props, "extIOR", "air")? as f64;
    let interface = Interface::Dielectric {
        int_ior,
        ext_ior,
        rho: reflectance_tables(int_ior, ext_ior, cache),
    };
    let surface = surface.unwrap_or(GaussianSurface::from_um(0.0, 1.0));
    let WaveBsdf::Gaussian(g) = gaussian(interface, surface, settings, spec_r.clone(), one())
    else {
        unreachable!("gaussian() builds a Gaussian interface")
    };
    Ok(GaussianInterface {
        reflect_only: true,
        ..*g
    })
}

fn coat_eta(b: &WaveBsdf) -> f64 {
    match b {
        WaveBsdf::Coated(c) => match &c.coat.interface {
            Interface::Dielectric {
                int_ior, ext_ior, ..
            } => int_ior / ext_ior,
            Interface::Conductor { .. } => f64::NAN,
        },
        _ => f64::NAN,
    }
}

/// The base of a grating under `bdpt_plt` (see [`super::grating`]).
enum GratingBase {
    /// A smooth or Gaussian-rough conductor or dielectric: the orders are its lobes shifted.
    Surface(GaussianInterface),
    /// An ideal depolariser, rendered as itself (the orders convolved with a Lambertian vanish).
    Diffuse(WaveBsdf),
}

/// The base of a grating: its own (smooth) conductor, or its nested bsdf's wave model if that is a
/// conductor or dielectric, smooth or Gaussian-rough (the rough microfacet plugins included), whose
/// Fresnel matrix and lobe about every order's direction are known, or an ideal depolariser.
fn grating_base(
    obj: &Object,
    g: &crate::bsdf::grating::Grating,
    children: &[&Arc<Object>],
    cache: &mut BuildCache,
    settings: &WaveSettings,
    log: &mut Vec<String>,
) -> Result<GratingBase> {
    let wave = match (g.own_base, children.first(), g.base.as_ref()) {
        (true, _, Bsdf::Conductor(c)) => {
            let interface = conductor_interface(obj, &c.index)?;
            let smooth = GaussianSurface::from_um(0.0, 1.0);
            gaussian(
                interface,
                smooth,
                settings,
                c.specular_reflectance.clone(),
                one(),
            )
        }
        (false, Some(child), _) => match build_wave_bsdf(child, cache, settings, log)? {
            w @ (WaveBsdf::Gaussian(_) | WaveBsdf::Depolariser(_)) => w,
            other => {
                return Err(Error::at(
                    &child.location,
                    format!(
                        "grating: under bdpt_plt the base must be a conductor or dielectric (smooth, or rough: q > 0, roughconductor, roughdielectric), a diffuse surface, or the grating's own conductor parameters; got {} ({})",
                        child.plugin_type,
                        other.model_name()
                    ),
                ))
            }
        },
        _ => unreachable!("the classical grating has its own conductor or one nested base"),
    };
    Ok(match wave {
        WaveBsdf::Gaussian(gi) => GratingBase::Surface(*gi),
        other => GratingBase::Diffuse(other),
    })
}

fn describe_grating(b: &WaveBsdf) -> String {
    let WaveBsdf::Grating(g) = b else {
        return b.model_name().to_string();
    };
    let p = &g.params;
    let eff = match &p.efficiencies {
        crate::bsdf::grating::Efficiencies::Height { b_m } => format!("b = {:.4} µm", b_m * 1e6),
        crate::bsdf::grating::Efficiencies::Fixed { q, .. } => format!("q = {q:.4}, fixed lobes"),
    };
    let kind = match p.kind {
        crate::bsdf::grating::GratingType::Uv { along_u: true } => "ĝ = ŷ (grooves along ∂p/∂u)",
        crate::bsdf::grating::GratingType::Uv { along_u: false } => "ĝ = x̂ (grooves along ∂p/∂v)",
        crate::bsdf::grating::GratingType::Radial => "radial about uv (0.5, 0.5)",
    };
    format!(
        "{}, Λ = {:.4} µm, {eff}, orders ±{}, {kind}",
        g.model_name(),
        p.pitch_m * 1e6,
        p.lobe_count
    )
}

/// The one nested `<bsdf>` of a wrapper (the classical build has already checked it exists).
fn child<'a>(children: &'a [&'a Arc<Object>], obj: &Object) -> Result<&'a Object> {
    children.first().map(|c| c.as_ref()).ok_or_else(|| {
        Error::at(
            &obj.location,
            format!("{} needs a nested bsdf", obj.plugin_type),
        )
    })
}

fn describe_gaussian(b: &WaveBsdf) -> String {
    let WaveBsdf::Gaussian(g) = b else {
        return b.model_name().to_string();
    };
    let s = &g.surface;
    if s.q_m() <= 0.0 {
        return g.model_name().to_string();
    }
    match (s.kind(), s.as_gaussian()) {
        (PsdKind::KCorrelation { b_m, c }, _) => format!(
            "{}, q = {:.4} µm, B = {:.4} µm, C = {:.4} ({} Gaussian components)",
            g.model_name(),
            s.q_m() * 1e6,
            b_m * 1e6,
            c,
            s.components().len()
        ),
        (_, Some(gs)) => format!(
            "{}, q = {:.4} µm, σs² = {:.4e} µm²",
            g.model_name(),
            gs.q_m * 1e6,
            gs.sigma_s2_m2 * 1e12
        ),
        _ => g.model_name().to_string(),
    }
}

/// The mapping lines of every `<bsdf>` directly in `objs` (see [`build_wave_bsdf`]).
pub fn describe(objs: &[&Object], settings: &WaveSettings) -> Result<Vec<String>> {
    let mut cache = BuildCache::new();
    let mut log = Vec::new();
    for o in objs {
        build_wave_bsdf(o, &mut cache, settings, &mut log)?;
    }
    Ok(log)
}

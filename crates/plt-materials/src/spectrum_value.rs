//! Mitsuba 0.6's rules for turning a scene's spectrum values into render-time [`Spectrum`]s.
//!
//! | value as written | intent | spectrum |
//! |---|---|---|
//! | `<spectrum value="v"/>`, `<float>` | Illuminant (inside an `<emitter>`) | D65 × v (D65 of luminance 1) |
//! | same | Reflectance / Unbounded | constant v |
//! | `<rgb>` / `<srgb>` (decoded to linear) | Illuminant | Jakob–Hanika unbounded upsampling × D65, so (1, 1, 1) is D65 |
//! | same | Reflectance, all components in [0, 1] | Jakob–Hanika albedo upsampling |
//! | same | Reflectance with a component > 1, or Unbounded | Jakob–Hanika unbounded upsampling |
//! | `λ:v, λ:v, …` | any | piecewise linear, zero outside its range (Mitsuba 0.6's `InterpolatedSpectrum`) |
//! | `<blackbody temperature= scale=>` | any | scale × Planck's law, W·m⁻²·sr⁻¹·nm⁻¹ |
//!
//! The intent is the loader's (`plt-xml`): the `intent` attribute, else Illuminant inside an
//! `<emitter>`, else Reflectance. Mitsuba 0.6 (spectral build) multiplies single values inside
//! emitters by D65; Mitsuba 3 does not (see `shared/scenes/README.md`), so plt follows 0.6.

use plt_image::srgb_to_linear;
use plt_spectrum::{RgbIntent, Spectrum, SpectrumError};
use plt_xml::{Intent, SpectrumValue};

/// The render-time spectrum of a scene value (table above). Never fails: a sampled spectrum
/// that [`try_spectrum_from_value`] rejects (fewer than two points, wavelengths not
/// increasing) becomes black. Plugins use [`try_spectrum_from_value`] to report it instead.
pub fn spectrum_from_value(value: &SpectrumValue) -> Spectrum {
    try_spectrum_from_value(value).unwrap_or(Spectrum::Constant(0.0))
}

/// [`spectrum_from_value`], with an error for an invalid `λ:v` list.
pub fn try_spectrum_from_value(value: &SpectrumValue) -> Result<Spectrum, SpectrumError> {
    Ok(match value {
        SpectrumValue::Constant { value, intent } => match intent {
            Intent::Illuminant => Spectrum::d65().scaled(*value as f32),
            Intent::Reflectance | Intent::Unbounded => Spectrum::constant(*value as f32),
        },
        SpectrumValue::Rgb { rgb, srgb, intent } => {
            let lin = rgb.map(|c| {
                let c = c as f32;
                if *srgb {
                    srgb_to_linear(c)
                } else {
                    c
                }
            });
            let rgb_intent = match intent {
                Intent::Illuminant => RgbIntent::Illuminant,
                Intent::Reflectance if lin.iter().all(|&c| c <= 1.0) => RgbIntent::Albedo,
                Intent::Reflectance | Intent::Unbounded => RgbIntent::Unbounded,
            };
            Spectrum::from_rgb(lin, rgb_intent)
        }
        SpectrumValue::Sampled {
            wavelengths_nm,
            values,
        } => {
            let l: Vec<f32> = wavelengths_nm.iter().map(|&x| x as f32).collect();
            let v: Vec<f32> = values.iter().map(|&x| x as f32).collect();
            Spectrum::piecewise_linear(&l, &v)?
        }
        SpectrumValue::Blackbody {
            temperature_k,
            scale,
        } => Spectrum::blackbody(*temperature_k as f32, *scale as f32),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use plt_spectrum::named::d65;

    const LAMBDAS: [f32; 6] = [380.0, 450.0, 500.0, 555.0, 610.0, 780.0];

    #[test]
    fn emitter_constant_is_d65_scaled() {
        let s = spectrum_from_value(&SpectrumValue::Constant {
            value: 5000.0,
            intent: Intent::Illuminant,
        });
        for l in LAMBDAS {
            let want = 5000.0 * d65(l);
            assert!((s.eval(l) - want).abs() <= 1e-5 * want, "λ={l}");
        }
        // and the same value as a reflectance is flat
        let r = spectrum_from_value(&SpectrumValue::Constant {
            value: 0.5,
            intent: Intent::Reflectance,
        });
        for l in LAMBDAS {
            assert_eq!(r.eval(l), 0.5);
        }
    }

    #[test]
    fn white_rgb_illuminant_is_d65() {
        for (rgb, srgb) in [([1.0, 1.0, 1.0], false), ([1.0, 1.0, 1.0], true)] {
            let s = spectrum_from_value(&SpectrumValue::Rgb {
                rgb,
                srgb,
                intent: Intent::Illuminant,
            });
            for l in LAMBDAS {
                // grey RGB upsamples to an exact constant (rgb2spec table property), so the
                // only error is f32 rounding.
                assert!((s.eval(l) - d65(l)).abs() < 1e-4 * d65(l).max(1.0), "λ={l}");
            }
        }
        // (10, 10, 10) in an emitter: 10 × D65
        let s = spectrum_from_value(&SpectrumValue::Rgb {
            rgb: [10.0; 3],
            srgb: false,
            intent: Intent::Illuminant,
        });
        assert!((s.eval(555.0) - 10.0 * d65(555.0)).abs() < 1e-3);
    }

    #[test]
    fn rgb_reflectance_is_bounded_and_srgb_is_decoded() {
        let s = spectrum_from_value(&SpectrumValue::Rgb {
            rgb: [0.8, 0.1, 0.1],
            srgb: false,
            intent: Intent::Reflectance,
        });
        for l in LAMBDAS {
            let v = s.eval(l);
            assert!((0.0..=1.0).contains(&v));
        }
        // red reflects more at 650 nm than at 450 nm
        assert!(s.eval(650.0) > 2.0 * s.eval(450.0));
        // srgb grey 0.5 decodes to linear 0.214
        let g = spectrum_from_value(&SpectrumValue::Rgb {
            rgb: [0.5; 3],
            srgb: true,
            intent: Intent::Reflectance,
        });
        assert!((g.eval(500.0) - 0.21404).abs() < 1e-3);
        // a reflectance above 1 is not clamped (Mitsuba 0.6 does not clamp)
        let b = spectrum_from_value(&SpectrumValue::Rgb {
            rgb: [2.0; 3],
            srgb: false,
            intent: Intent::Reflectance,
        });
        assert!((b.eval(500.0) - 2.0).abs() < 1e-3);
    }

    #[test]
    fn sampled_is_piecewise_linear_zero_outside() {
        let v = SpectrumValue::Sampled {
            wavelengths_nm: vec![400.0, 500.0, 600.0],
            values: vec![1.0, 3.0, 2.0],
        };
        let s = spectrum_from_value(&v);
        assert_eq!(s.eval(399.0), 0.0);
        assert_eq!(s.eval(601.0), 0.0);
        assert!((s.eval(450.0) - 2.0).abs() < 1e-6);
        assert!((s.eval(550.0) - 2.5).abs() < 1e-6);
        let bad = SpectrumValue::Sampled {
            wavelengths_nm: vec![500.0],
            values: vec![1.0],
        };
        assert!(try_spectrum_from_value(&bad).is_err());
        assert_eq!(spectrum_from_value(&bad).eval(500.0), 0.0);
    }

    #[test]
    fn blackbody_follows_planck() {
        let s = spectrum_from_value(&SpectrumValue::Blackbody {
            temperature_k: 5000.0,
            scale: 2.0,
        });
        // Planck at 500 nm, 5000 K: 2hc²/λ⁵ / (exp(hc/λkT) − 1) = 1.2107e13 W·m⁻²·sr⁻¹·m⁻¹
        // = 1.2107e4 per nm (hand computation, 4 digits).
        let want = 2.0 * 1.2107e4;
        assert!(
            (s.eval(500.0) - want).abs() < 2e-3 * want,
            "{}",
            s.eval(500.0)
        );
    }
}

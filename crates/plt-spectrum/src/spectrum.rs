//! [`Spectrum`]: a spectral distribution, as a closed enum evaluated with `match`.

use crate::named::{Tabulated, D65};
use crate::rgb::{rgb_upsampler, RgbIntent, RgbSigmoid};
use crate::{named, planck_nm, SampledSpectrum, SampledWavelengths};
use std::fmt;
use std::sync::Arc;

/// A spectrum given by `(λ, v)` pairs, linearly interpolated, zero outside `[λ_first, λ_last]`
/// (Mitsuba's `<spectrum value="λ:v, λ:v, …">`).
#[derive(Clone, Debug, PartialEq)]
pub struct PiecewiseLinear {
    lambda_nm: Vec<f32>,
    values: Vec<f32>,
    /// 1 / knot spacing where the knots are evenly spaced (to 1e−4 of a step; Mitsuba scenes
    /// list spectra every 4, 5 or 10 nm), else 0: the knot search starts at its guess.
    inv_step: f32,
}

impl PiecewiseLinear {
    /// Knots (strictly increasing, at least two, checked by the caller) and values.
    fn from_knots(lambda_nm: Vec<f32>, values: Vec<f32>) -> Self {
        let step = (lambda_nm[lambda_nm.len() - 1] - lambda_nm[0]) / (lambda_nm.len() - 1) as f32;
        let even = lambda_nm
            .windows(2)
            .all(|w| ((w[1] - w[0]) - step).abs() <= 1e-4 * step);
        PiecewiseLinear {
            lambda_nm,
            values,
            inv_step: if even && step > 0.0 { 1.0 / step } else { 0.0 },
        }
    }

    /// Wavelengths (nm, strictly increasing).
    pub fn lambdas(&self) -> &[f32] {
        &self.lambda_nm
    }
    /// Values.
    pub fn values(&self) -> &[f32] {
        &self.values
    }
    /// Value at `lambda_nm` (no allocation).
    #[inline]
    pub fn eval(&self, lambda_nm: f32) -> f32 {
        let l = &self.lambda_nm;
        let (first, last) = (l[0], l[l.len() - 1]);
        if !(lambda_nm >= first && lambda_nm <= last) {
            return 0.0;
        }
        let i = self.segment(lambda_nm);
        let hi = i + 1;
        let t = (lambda_nm - l[i]) / (l[hi] - l[i]);
        self.values[i] + t * (self.values[hi] - self.values[i])
    }

    /// The segment `i` (knots `i`, `i + 1`) holding `first ≤ λ ≤ last`: the last knot ≤ λ, or the
    /// last segment at λ = last. Evenly spaced knots: the guess from the spacing, moved to the
    /// exact knot (at most a step, for rounding); otherwise a binary search.
    #[inline]
    fn segment(&self, lambda_nm: f32) -> usize {
        let l = &self.lambda_nm;
        let n = l.len();
        if self.inv_step > 0.0 {
            let mut g = (((lambda_nm - l[0]) * self.inv_step) as usize).min(n - 1);
            while g > 0 && l[g] > lambda_nm {
                g -= 1;
            }
            while g + 1 < n && l[g + 1] <= lambda_nm {
                g += 1;
            }
            g.min(n - 2)
        } else {
            // the first knot > λ, in 1..len (λ ≥ first), clamped so i + 1 exists
            l.partition_point(|&x| x <= lambda_nm).clamp(1, n - 1) - 1
        }
    }
}

/// `f` at each sampled wavelength.
#[inline(always)]
fn fill<const N: usize>(wl: &SampledWavelengths<N>, f: impl Fn(f32) -> f32) -> SampledSpectrum<N> {
    let mut s = SampledSpectrum::zero();
    for i in 0..N {
        s[i] = f(wl.lambda(i));
    }
    s
}

/// Why a spectrum could not be built.
#[derive(Clone, Debug, PartialEq)]
pub enum SpectrumError {
    /// `wavelengths` and `values` have different lengths.
    LengthMismatch { wavelengths: usize, values: usize },
    /// Fewer than two `(λ, v)` pairs.
    TooFewPoints(usize),
    /// Wavelengths not strictly increasing at this index (or not finite / not positive).
    BadWavelength { index: usize, lambda_nm: f32 },
    /// A non-finite value at this index.
    BadValue { index: usize, value: f32 },
}

impl fmt::Display for SpectrumError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::LengthMismatch {
                wavelengths,
                values,
            } => write!(
                f,
                "sampled spectrum has {wavelengths} wavelengths but {values} values"
            ),
            Self::TooFewPoints(n) => {
                write!(
                    f,
                    "sampled spectrum needs at least 2 wavelength:value pairs, got {n}"
                )
            }
            Self::BadWavelength { index, lambda_nm } => write!(
                f,
                "sampled spectrum wavelength #{} = {lambda_nm} nm: expected positive, finite \
                 and strictly increasing wavelengths",
                index + 1
            ),
            Self::BadValue { index, value } => {
                write!(
                    f,
                    "sampled spectrum value #{} = {value}: expected a finite number",
                    index + 1
                )
            }
        }
    }
}

impl std::error::Error for SpectrumError {}

/// A spectral distribution. `Send + Sync`; [`sample`](Self::sample) and [`eval`](Self::eval)
/// never allocate. Cloning is cheap (the piecewise-linear data is shared).
#[derive(Clone, Debug, PartialEq)]
pub enum Spectrum {
    /// The same value at every wavelength.
    Constant(f32),
    /// `(λ, v)` pairs.
    PiecewiseLinear(Arc<PiecewiseLinear>),
    /// `scale` × Planck's law (W·m⁻²·sr⁻¹·nm⁻¹).
    Blackbody { temperature_k: f32, scale: f32 },
    /// `scale · sigmoid(λ)`: RGB albedo (`scale` 1) and unbounded RGB.
    Rgb { sigmoid: RgbSigmoid, scale: f32 },
    /// `scale · sigmoid(λ) · D65(λ)`: RGB illuminant.
    RgbIlluminant { sigmoid: RgbSigmoid, scale: f32 },
    /// `scale` × a static table (D65, later the IOR tables).
    Tabulated {
        table: &'static Tabulated,
        scale: f32,
    },
}

impl Spectrum {
    /// The constant spectrum `v`.
    pub fn constant(v: f32) -> Self {
        Self::Constant(v)
    }

    /// Linear interpolation between `(λᵢ, vᵢ)`, zero outside; wavelengths strictly increasing.
    pub fn piecewise_linear(lambda_nm: &[f32], values: &[f32]) -> Result<Self, SpectrumError> {
        if lambda_nm.len() != values.len() {
            return Err(SpectrumError::LengthMismatch {
                wavelengths: lambda_nm.len(),
                values: values.len(),
            });
        }
        if lambda_nm.len() < 2 {
            return Err(SpectrumError::TooFewPoints(lambda_nm.len()));
        }
        for (i, &l) in lambda_nm.iter().enumerate() {
            let increasing = i == 0 || l > lambda_nm[i - 1];
            if !(l.is_finite() && l > 0.0 && increasing) {
                return Err(SpectrumError::BadWavelength {
                    index: i,
                    lambda_nm: l,
                });
            }
        }
        if let Some((i, &v)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(SpectrumError::BadValue { index: i, value: v });
        }
        Ok(Self::PiecewiseLinear(Arc::new(
            PiecewiseLinear::from_knots(lambda_nm.to_vec(), values.to_vec()),
        )))
    }

    /// `scale` × Planck's law at `temperature_k` (W·m⁻²·sr⁻¹·nm⁻¹, Mitsuba 0.6's `<blackbody>`).
    pub fn blackbody(temperature_k: f32, scale: f32) -> Self {
        Self::Blackbody {
            temperature_k,
            scale,
        }
    }

    /// CIE D65, luminance 1.
    pub fn d65() -> Self {
        Self::Tabulated {
            table: &D65,
            scale: 1.0,
        }
    }

    /// A linear sRGB triple upsampled with Jakob–Hanika 2019 under `intent` (see
    /// [`crate::rgb`]). A table look-up, no allocation: cheap enough per texel.
    pub fn from_rgb(rgb_linear: [f32; 3], intent: RgbIntent) -> Self {
        let up = rgb_upsampler();
        match intent {
            RgbIntent::Albedo => Self::Rgb {
                sigmoid: up.albedo(rgb_linear),
                scale: 1.0,
            },
            RgbIntent::Unbounded => {
                let (sigmoid, scale) = up.unbounded(rgb_linear);
                Self::Rgb { sigmoid, scale }
            }
            RgbIntent::Illuminant => {
                let (sigmoid, scale) = up.unbounded(rgb_linear);
                Self::RgbIlluminant { sigmoid, scale }
            }
        }
    }

    /// A named spectrum (see [`named()`](crate::named::named)).
    pub fn named(name: &str) -> Option<Self> {
        named::named(name)
    }

    /// This spectrum multiplied by `k` (e.g. D65 × the value of an emitter's `<spectrum>`).
    pub fn scaled(&self, k: f32) -> Self {
        match self {
            Self::Constant(v) => Self::Constant(v * k),
            Self::PiecewiseLinear(p) => Self::PiecewiseLinear(Arc::new(PiecewiseLinear {
                lambda_nm: p.lambda_nm.clone(),
                values: p.values.iter().map(|v| v * k).collect(),
                inv_step: p.inv_step,
            })),
            Self::Blackbody {
                temperature_k,
                scale,
            } => Self::Blackbody {
                temperature_k: *temperature_k,
                scale: scale * k,
            },
            Self::Rgb { sigmoid, scale } => Self::Rgb {
                sigmoid: *sigmoid,
                scale: scale * k,
            },
            Self::RgbIlluminant { sigmoid, scale } => Self::RgbIlluminant {
                sigmoid: *sigmoid,
                scale: scale * k,
            },
            Self::Tabulated { table, scale } => Self::Tabulated {
                table,
                scale: scale * k,
            },
        }
    }

    /// Value at one wavelength (nm).
    #[inline]
    pub fn eval(&self, lambda_nm: f32) -> f32 {
        match self {
            Self::Constant(v) => *v,
            Self::PiecewiseLinear(p) => p.eval(lambda_nm),
            Self::Blackbody {
                temperature_k,
                scale,
            } => scale * planck_nm(lambda_nm, *temperature_k),
            Self::Rgb { sigmoid, scale } => scale * sigmoid.eval(lambda_nm),
            Self::RgbIlluminant { sigmoid, scale } => {
                scale * sigmoid.eval(lambda_nm) * D65.eval(lambda_nm)
            }
            Self::Tabulated { table, scale } => scale * table.eval(lambda_nm),
        }
    }

    /// Values at the sampled wavelengths.
    #[inline]
    pub fn sample<const N: usize>(&self, wl: &SampledWavelengths<N>) -> SampledSpectrum<N> {
        // One match, then a loop over the wavelengths per kind (the same expressions as `eval`,
        // so the same values), rather than a dispatch per wavelength.
        match self {
            Self::Constant(v) => SampledSpectrum::splat(*v),
            Self::PiecewiseLinear(p) => fill(wl, |l| p.eval(l)),
            Self::Rgb { sigmoid, scale } => fill(wl, |l| scale * sigmoid.eval(l)),
            Self::RgbIlluminant { sigmoid, scale } => {
                fill(wl, |l| scale * sigmoid.eval(l) * D65.eval(l))
            }
            _ => fill(wl, |l| self.eval(l)),
        }
    }

    /// An upper bound of the values over 360–830 nm (exact for constant, RGB and tables; a
    /// 1 nm grid maximum for blackbody). For light-power estimates and majorants.
    pub fn max_value(&self) -> f32 {
        match self {
            Self::Constant(v) => *v,
            Self::PiecewiseLinear(p) => p.values.iter().copied().fold(0.0, f32::max),
            Self::Tabulated { table, scale } => {
                scale * table.values.iter().copied().fold(0.0, f32::max)
            }
            _ => (0..=470)
                .map(|i| self.eval(360.0 + i as f32))
                .fold(0.0, f32::max),
        }
    }

    /// True for a [`Spectrum::Constant`].
    pub fn is_constant(&self) -> bool {
        matches!(self, Self::Constant(_))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cie::integrate_xyz;
    use crate::xyz_to_linear_srgb;

    fn assert_send_sync<T: Send + Sync>() {}

    #[test]
    fn spectrum_is_send_sync() {
        assert_send_sync::<Spectrum>();
        assert_send_sync::<SampledSpectrum<4>>();
        assert_send_sync::<SampledWavelengths<4>>();
    }

    #[test]
    fn piecewise_linear_interpolates_and_is_zero_outside() {
        let s = Spectrum::piecewise_linear(&[400.0, 500.0, 600.0], &[1.0, 3.0, 2.0]).unwrap();
        assert_eq!(s.eval(400.0), 1.0);
        assert_eq!(s.eval(450.0), 2.0);
        assert_eq!(s.eval(500.0), 3.0);
        assert_eq!(s.eval(575.0), 2.25);
        assert_eq!(s.eval(600.0), 2.0);
        assert_eq!(s.eval(399.9), 0.0);
        assert_eq!(s.eval(600.1), 0.0);
        assert_eq!(s.eval(f32::NAN), 0.0);
        assert_eq!(s.scaled(2.0).eval(450.0), 4.0);
    }

    #[test]
    fn piecewise_linear_rejects_bad_input() {
        use SpectrumError::*;
        assert_eq!(
            Spectrum::piecewise_linear(&[400.0], &[1.0, 2.0]),
            Err(LengthMismatch {
                wavelengths: 1,
                values: 2
            })
        );
        assert_eq!(
            Spectrum::piecewise_linear(&[400.0], &[1.0]),
            Err(TooFewPoints(1))
        );
        assert!(matches!(
            Spectrum::piecewise_linear(&[500.0, 400.0], &[1.0, 1.0]),
            Err(BadWavelength { index: 1, .. })
        ));
        assert!(matches!(
            Spectrum::piecewise_linear(&[400.0, 500.0], &[1.0, f32::NAN]),
            Err(BadValue { index: 1, .. })
        ));
        let msg = Spectrum::piecewise_linear(&[500.0, 500.0], &[1.0, 1.0])
            .unwrap_err()
            .to_string();
        assert!(msg.contains("#2") && msg.contains("increasing"), "{msg}");
    }

    #[test]
    fn sample_matches_eval() {
        let wl = SampledWavelengths::<4>::sample_uniform(0.37);
        for s in [
            Spectrum::constant(0.5),
            Spectrum::d65(),
            Spectrum::blackbody(3000.0, 1e-6),
            Spectrum::from_rgb([0.2, 0.4, 0.8], RgbIntent::Illuminant),
        ] {
            let v = s.sample(&wl);
            for i in 0..4 {
                assert_eq!(v[i], s.eval(wl.lambda(i)));
            }
        }
    }

    #[test]
    fn white_albedo_is_flat_one() {
        for rgb in [[1.0, 1.0, 1.0], [1.0, 1.0, 0.999], [0.999, 1.0, 1.0]] {
            let s = Spectrum::from_rgb(rgb, RgbIntent::Albedo);
            for i in 0..=94 {
                let l = 360.0 + 5.0 * i as f32;
                assert!(
                    (s.eval(l) - 1.0).abs() < 0.01,
                    "{rgb:?} at {l} nm: {}",
                    s.eval(l)
                );
            }
        }
    }

    /// `sample` (one match, a loop per kind) gives `eval`'s value at each wavelength, bit for bit,
    /// for every kind of spectrum.
    #[test]
    fn sample_equals_eval_at_each_wavelength() {
        let kinds = [
            Spectrum::constant(0.3),
            Spectrum::piecewise_linear(&[400.0, 404.0, 408.0, 700.0], &[0.1, 0.5, 0.2, 0.9])
                .unwrap(),
            Spectrum::blackbody(3200.0, 2.0),
            Spectrum::from_rgb([0.2, 0.4, 0.8], RgbIntent::Albedo),
            Spectrum::from_rgb([0.2, 0.4, 0.8], RgbIntent::Illuminant),
            Spectrum::from_rgb([2.0, 0.4, 8.0], RgbIntent::Unbounded),
            Spectrum::named("D65").unwrap().scaled(3.0),
        ];
        for s in &kinds {
            for u in [0.0, 0.123, 0.5, 0.999] {
                let wl = SampledWavelengths::<4>::sample_visible(u);
                let got = s.sample(&wl);
                for i in 0..4 {
                    assert_eq!(
                        got[i].to_bits(),
                        s.eval(wl.lambda(i)).to_bits(),
                        "{s:?} at {u}"
                    );
                }
            }
        }
    }

    /// The spacing guess finds the same segment as a binary search: at every knot, one ulp to
    /// either side of it, between knots and at random, for evenly spaced knots (4 nm, 0.25 nm,
    /// and knots only nearly even within the 1e−4 test) and uneven ones; and the values agree.
    #[test]
    fn knot_search_by_spacing_equals_the_binary_search() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_pcg::Pcg64::seed_from_u64(3);
        let cases: Vec<Vec<f32>> = vec![
            (0..76).map(|i| 400.0 + 4.0 * i as f32).collect(),
            (0..=1880).map(|i| 360.0 + 0.25 * i as f32).collect(),
            (0..40)
                .map(|i| 380.0 + 10.0 * i as f32 + [0.0, 5e-4, -5e-4][i % 3])
                .collect(),
            vec![360.0, 361.0, 400.0, 555.5, 556.0, 830.0],
            vec![500.0, 600.0],
        ];
        for (c, knots) in cases.into_iter().enumerate() {
            let values: Vec<f32> = knots.iter().map(|_| rng.random()).collect();
            let p = PiecewiseLinear::from_knots(knots.clone(), values);
            assert_eq!(p.inv_step > 0.0, c != 3, "case {c}: evenly spaced?");
            let n = knots.len();
            let reference = |l: f32| knots.partition_point(|&x| x <= l).clamp(1, n - 1) - 1;
            let mut probes: Vec<f32> = knots
                .iter()
                .flat_map(|&k| {
                    [
                        k,
                        f32::from_bits(k.to_bits() - 1),
                        f32::from_bits(k.to_bits() + 1),
                    ]
                })
                .chain(knots.windows(2).map(|w| 0.5 * (w[0] + w[1])))
                .collect();
            probes.extend((0..2000).map(|_| rng.random_range(knots[0]..=knots[n - 1])));
            for l in probes
                .into_iter()
                .filter(|&l| l >= knots[0] && l <= knots[n - 1])
            {
                assert_eq!(p.segment(l), reference(l), "λ {l} over {n} knots");
            }
        }
    }

    /// XYZ → RGB of what a reflectance `s` sends back under D65 (the illuminant the sRGB
    /// table is fitted for), by quadrature.
    fn reflected_rgb(s: &Spectrum) -> [f32; 3] {
        let lit = Spectrum::PiecewiseLinear(Arc::new(PiecewiseLinear::from_knots(
            (0..=1880).map(|i| 360.0 + 0.25 * i as f32).collect(),
            (0..=1880)
                .map(|i| {
                    let l = 360.0 + 0.25 * i as f32;
                    s.eval(l) * D65.eval(l)
                })
                .collect(),
        )));
        xyz_to_linear_srgb(integrate_xyz(&lit))
    }

    fn assert_rgb_close(got: [f32; 3], want: [f32; 3], what: &str) {
        // 1 % of the largest component (absolute for the near-zero components of primaries,
        // which Jakob–Hanika's smooth sigmoids cannot reproduce exactly)
        let tol = 0.01 * want.iter().copied().fold(0.0, f32::max);
        for k in 0..3 {
            assert!(
                (got[k] - want[k]).abs() <= tol,
                "{what}: {want:?} -> {got:?}"
            );
        }
    }

    #[test]
    fn albedo_round_trips_through_xyz() {
        for rgb in [
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.5, 0.5, 0.5],
            [0.8, 0.3, 0.1],
            [0.1, 0.6, 0.9],
            [0.9, 0.9, 0.2],
            [0.05, 0.02, 0.01],
        ] {
            let s = Spectrum::from_rgb(rgb, RgbIntent::Albedo);
            assert_rgb_close(reflected_rgb(&s), rgb, "albedo");
        }
    }

    #[test]
    fn illuminant_and_unbounded_round_trip() {
        for rgb in [
            [1.0, 1.0, 1.0],
            [10.0, 5.0, 1.0],
            [0.0, 3.0, 0.0],
            [0.3, 0.2, 0.9],
        ] {
            let e = Spectrum::from_rgb(rgb, RgbIntent::Illuminant);
            assert_rgb_close(xyz_to_linear_srgb(integrate_xyz(&e)), rgb, "illuminant");
            let u = Spectrum::from_rgb(rgb, RgbIntent::Unbounded);
            assert_rgb_close(reflected_rgb(&u), rgb, "unbounded");
        }
        assert!(Spectrum::from_rgb([0.0; 3], RgbIntent::Illuminant).max_value() == 0.0);
        // an RGB (1, 1, 1) illuminant is exactly D65 (grey → constant sigmoid ½, scale 2)
        let white = Spectrum::from_rgb([1.0; 3], RgbIntent::Illuminant);
        for l in [360.0, 455.5, 560.0, 830.0] {
            assert!((white.eval(l) - crate::named::d65(l)).abs() < 1e-6 * crate::named::d65(l));
        }
        // unbounded keeps its scale: (2, 2, 2) is flat 2
        let two = Spectrum::from_rgb([2.0; 3], RgbIntent::Unbounded);
        assert!((two.eval(500.0) - 2.0).abs() < 1e-6);
    }

    #[test]
    fn extremes_of_range_are_finite() {
        for s in [
            Spectrum::d65(),
            Spectrum::blackbody(6500.0, 1.0),
            Spectrum::from_rgb([0.0, 0.0, 1.0], RgbIntent::Albedo),
            Spectrum::from_rgb([1.0, 0.0, 0.0], RgbIntent::Illuminant),
            Spectrum::from_rgb([1e6, 0.0, 1e-6], RgbIntent::Unbounded),
        ] {
            for l in [crate::LAMBDA_MIN_NM, crate::LAMBDA_MAX_NM] {
                let v = s.eval(l);
                assert!(v.is_finite() && v >= 0.0, "{s:?} at {l}: {v}");
            }
        }
    }
}

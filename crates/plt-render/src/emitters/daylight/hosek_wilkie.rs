//! The Hosek–Wilkie 2012 spectral sky model: L. Hošek and A. Wilkie, "An Analytic Model for
//! Full Spectral Sky-Dome Radiance", ACM TOG 31(4), 2012, with the authors' coefficient tables
//! (version 1.1, radiance in W·m⁻²·sr⁻¹·nm⁻¹; `data/hosek_wilkie_2012_spectral.rs`).
//!
//! Per wavelength channel (320, 360, …, 720 nm) the radiance towards a direction at zenith
//! angle θ and angle γ from the sun is `F(θ, γ) · L_M` with the extended Perez function (Eq. 9)
//!
//! ```text
//! F(θ, γ) = (1 + A e^{B / (cos θ + 0.01)}) · (C + D e^{E γ} + F cos²γ + G χ(H, γ) + I √cos θ),
//! χ(g, α) = (1 + cos²α) / (1 + g² − 2 g cos α)^{3/2}
//! ```
//!
//! The nine parameters A…I and `L_M` are interpolated from the tables (Section 5): a quintic
//! Bézier curve in `(elevation / 90°)^{1/3}` of the sun, linear in turbidity between integer
//! rows and linear in ground albedo between 0 and 1.
//!
//! Wavelengths (the tables cover 320–720 nm, plt renders 360–830 nm): inside the table the
//! channels are interpolated linearly, as the authors' code does. Above 720 nm Mitsuba 0.6's
//! spectral build fades the sky linearly to black at 760 nm; plt instead continues each
//! direction's own spectral trend, `L(λ) = L₇₂₀ · r^{(λ − 720)/40}` with `r = L₇₂₀ / L₆₈₀` capped
//! at 1. Past 720 nm the extraterrestrial sun gets dimmer (≈ −25 % to 830 nm) and both Rayleigh
//! (λ⁻⁴) and aerosol (≈ λ⁻¹·³) scattering get weaker, so sky radiance keeps falling there: the
//! cap never lets the extrapolation grow, and the 680→720 nm ratio (typically 0.85 in a blue
//! sky, giving 0.64 × L₇₂₀ at 830 nm) lies between the pure-Rayleigh (≈ 0.45) and pure-aerosol
//! (≈ 0.65) estimates.

mod data {
    include!("../../../data/hosek_wilkie_2012_spectral.rs");
}

/// Number of spectral channels of the tables.
pub const CHANNELS: usize = 11;
/// Wavelength of channel `c`: `320 + 40 c` nm.
pub const FIRST_NM: f32 = 320.0;
pub const STEP_NM: f32 = 40.0;

/// The model for one sun elevation, turbidity and ground albedo (per channel).
#[derive(Clone, Debug, PartialEq)]
pub struct SkyModel {
    /// The nine parameters per channel, in the tables' order A, B, C, D, E, F, G, I, H.
    params: [[f32; 9]; CHANNELS],
    /// `L_M` per channel, W·m⁻²·sr⁻¹·nm⁻¹.
    scale: [f32; CHANNELS],
}

/// A direction's geometry, shared by all channels.
#[derive(Clone, Copy, Debug)]
pub struct SkyDirection {
    /// cos θ (> 0: above the horizon).
    pub cos_theta: f32,
    /// γ, radians.
    pub gamma: f32,
}

/// Quintic Bernstein weights at `t` (the elevation curve of Section 5).
fn bernstein5(t: f64) -> [f64; 6] {
    let s = 1.0 - t;
    [
        s.powi(5),
        5.0 * s.powi(4) * t,
        10.0 * s.powi(3) * t * t,
        10.0 * s * s * t.powi(3),
        5.0 * s * t.powi(4),
        t.powi(5),
    ]
}

/// Blends a table laid out as albedo (2) × turbidity (10) × control point (6) × `stride`
/// values, returning the `stride` interpolated values.
fn blend<const S: usize>(table: &[f64], turbidity: f64, albedo: f64, b: &[f64; 6]) -> [f64; S] {
    let t_int = (turbidity.floor() as usize).clamp(1, 10);
    let t_rem = turbidity - t_int as f64;
    let mut out = [0.0; S];
    for (a, wa) in [(0usize, 1.0 - albedo), (1, albedo)] {
        for (t, wt) in [(t_int, 1.0 - t_rem), (t_int + 1, t_rem)] {
            if t > 10 || wt == 0.0 || wa == 0.0 {
                continue;
            }
            let base = (a * 10 + (t - 1)) * 6 * S;
            for (k, wk) in b.iter().enumerate() {
                for (i, o) in out.iter_mut().enumerate() {
                    *o += wa * wt * wk * table[base + k * S + i];
                }
            }
        }
    }
    out
}

impl SkyModel {
    /// `turbidity` in [1, 10], `albedo[c]` in [0, 1] per channel, the sun's elevation above
    /// the horizon in [0, π/2] radians (callers validate).
    pub fn new(turbidity: f64, albedo: &[f64; CHANNELS], solar_elevation_rad: f64) -> SkyModel {
        let t = (solar_elevation_rad / std::f64::consts::FRAC_PI_2)
            .clamp(0.0, 1.0)
            .cbrt();
        let b = bernstein5(t);
        let mut params = [[0.0f32; 9]; CHANNELS];
        let mut scale = [0.0f32; CHANNELS];
        for c in 0..CHANNELS {
            let p: [f64; 9] = blend(&data::COEFFICIENTS[c], turbidity, albedo[c], &b);
            let l: [f64; 1] = blend(&data::RADIANCES[c], turbidity, albedo[c], &b);
            params[c] = p.map(|v| v as f32);
            scale[c] = l[0] as f32;
        }
        SkyModel { params, scale }
    }

    /// Radiance of channel `c` towards `d` (W·m⁻²·sr⁻¹·nm⁻¹; may be slightly negative for
    /// extreme parameters — callers clamp).
    #[inline]
    pub fn channel(&self, c: usize, d: &SkyDirection) -> f32 {
        // Stored order (the tables'): A, B, C, D, E, F, G, I, H.
        let [a, b, cc, dd, e, f, g, i, h] = self.params[c];
        let cos_gamma = d.gamma.cos();
        let mie_denom = 1.0 + h * h - 2.0 * h * cos_gamma;
        let mie = (1.0 + cos_gamma * cos_gamma) / (mie_denom * mie_denom.sqrt());
        let zenith = d.cos_theta.max(0.0).sqrt();
        let fa = 1.0 + a * (b / (d.cos_theta + 0.01)).exp();
        let fb = cc + dd * (e * d.gamma).exp() + f * cos_gamma * cos_gamma + g * mie + i * zenith;
        fa * fb * self.scale[c]
    }

    /// All channels towards `d`.
    pub fn channels(&self, d: &SkyDirection) -> [f32; CHANNELS] {
        std::array::from_fn(|c| self.channel(c, d))
    }

    /// Radiance at `lambda_nm` towards `d` (see the module doc for λ outside 320–720 nm).
    #[inline]
    pub fn radiance(&self, lambda_nm: f32, d: &SkyDirection) -> f32 {
        match spectral_position(lambda_nm) {
            Spectral::Table(c, t) => {
                let lo = self.channel(c, d);
                if t > 0.0 {
                    (1.0 - t) * lo + t * self.channel(c + 1, d)
                } else {
                    lo
                }
            }
            Spectral::Beyond(x) => extrapolate(self.channel(9, d), self.channel(10, d), x),
        }
    }
}

/// Where a wavelength falls relative to the channels.
enum Spectral {
    /// Between channel `c` and `c + 1`, at fraction `t` ∈ [0, 1).
    Table(usize, f32),
    /// Past the last channel, by `x = (λ − 720) / 40` steps.
    Beyond(f32),
}

#[inline]
fn spectral_position(lambda_nm: f32) -> Spectral {
    let x = ((lambda_nm - FIRST_NM) / STEP_NM).max(0.0);
    let last = (CHANNELS - 1) as f32;
    if x >= last {
        return Spectral::Beyond(x - last);
    }
    let c = x as usize;
    Spectral::Table(c, x - c as f32)
}

/// The continuation above 720 nm from the 680 and 720 nm values (module doc).
#[inline]
fn extrapolate(l680: f32, l720: f32, x: f32) -> f32 {
    if !(l720 > 0.0) {
        return 0.0;
    }
    if x == 0.0 || !(l680 > l720) {
        return l720;
    }
    l720 * (l720 / l680).powf(x)
}

/// [`SkyModel::radiance`] from precomputed channel values (for building sampling tables).
pub fn radiance_from_channels(values: &[f32; CHANNELS], lambda_nm: f32) -> f32 {
    match spectral_position(lambda_nm) {
        Spectral::Table(c, t) => {
            if t > 0.0 {
                (1.0 - t) * values[c] + t * values[c + 1]
            } else {
                values[c]
            }
        }
        Spectral::Beyond(x) => extrapolate(values[9], values[10], x),
    }
}

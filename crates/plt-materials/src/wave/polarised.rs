//! The polarimetric model's light at a vertex: every wavelength's Stokes vector in one frame.
//!
//! The beams of a walk travel the same path, so their frames are always the same; a coherence-blind
//! walk (zero shape matrices, plt-spec §7's polarimetric model) needs nothing else of a [`Beam`]. So
//! [`super::WaveBsdf::scatter_polarised`] scatters one frame and N Stokes vectors: the s/p frames are
//! built once (the beams' [`Event`]), the rotation into them comes from the frames' projections
//! ([`Frame::angle_cs_to`]), and each wavelength costs one Mueller product. The materials whose
//! full evaluation is a Mueller matrix in closed form (ideal depolarisers, incoherent lobes, sheets,
//! the delta lobes of smooth interfaces and coats, two-sided wrappers of these) scatter it directly;
//! every other one goes through [`Polarised::through_beams`], the full evaluation on coherence-blind
//! beams, so the model's value is the same whichever way a material takes.

use super::apply::Event;
use glam::{DMat2, DVec3};
use plt_beam::{Beam, Frame, Mueller, Stokes};
use plt_spectrum::{SampledSpectrum, SampledWavelengths};

/// Polarised, coherence-blind light: one frame (ẑ = the direction of travel) and a Stokes vector
/// per wavelength in it; the path length and σzz that coherence-blind beams carry, for the
/// materials that take the beams' way.
#[derive(Clone, Copy, Debug)]
pub struct Polarised<const N: usize> {
    pub frame: Frame,
    pub stokes: [Stokes; N],
    /// Cumulative path length (m) as a coherence-blind beam keeps it (the emitter's distance).
    pub r_m: f64,
    /// Longitudinal coherence length (m).
    pub sigma_zz_m: f64,
}

impl<const N: usize> Polarised<N> {
    /// Dark light in the world frame.
    pub fn dark() -> Self {
        Polarised {
            frame: Frame::IDENTITY,
            stokes: [Stokes::default(); N],
            r_m: 0.0,
            sigma_zz_m: plt_beam::beam::DEFAULT_SIGMA_ZZ_M,
        }
    }

    /// Nothing scatters: every wavelength dark (the frame is kept).
    pub fn darken(&mut self) {
        self.stokes = [Stokes::default(); N];
    }

    /// Multiplies wavelength `i` by `k` (NaN or negative gives dark, as [`super::scale_beam`]).
    #[inline]
    pub fn scale(&mut self, i: usize, k: f64) {
        let k = if k > 0.0 && k.is_finite() { k } else { 0.0 };
        self.stokes[i] = Stokes(self.stokes[i].0 * k);
    }

    /// Light leaving along `fo.z` unpolarised with S₀ = f·S₀(incident) (ideal depolarisers and
    /// incoherent lobes); f ≤ 0 or NaN gives dark.
    pub fn depolarise(&mut self, f: &SampledSpectrum<N>, fo: Frame) {
        for (i, st) in self.stokes.iter_mut().enumerate() {
            let k = f[i] as f64;
            *st = if k > 0.0 {
                Stokes::unpolarised(k * st.0.x)
            } else {
                Stokes::default()
            };
        }
        self.frame = fo;
    }

    /// Applies `m(i)` (a Mueller matrix between the event's s/p frames, cached by the caller) to
    /// every wavelength's Stokes vector re-expressed in the incident s/p frame, and leaves in the
    /// outgoing one. Non-finite results are dark.
    #[inline]
    pub fn apply(&mut self, ev: &Event, mut m: impl FnMut(usize) -> Mueller) {
        self.apply_with(ev, |i, st| m(i).apply(st));
    }

    /// [`Self::apply`] with the scattering given as a map of each wavelength's Stokes vector (in
    /// the incident s/p frame) to the outgoing one: for materials that apply a shared matrix and a
    /// per-wavelength scale without forming the scaled matrix.
    #[inline]
    pub fn apply_with(&mut self, ev: &Event, mut scatter: impl FnMut(usize, Stokes) -> Stokes) {
        for (i, st) in self.stokes.iter_mut().enumerate() {
            let out = scatter(i, ev.rotate(*st));
            *st = if out.0.is_finite() {
                out
            } else {
                Stokes::default()
            };
        }
        self.frame = ev.fo;
    }

    /// Every wavelength unpolarised (S1 = S2 = S3 = 0): light that is the same in every frame about
    /// its direction of travel (emitted light, and what depolarisers leave).
    #[inline]
    pub fn is_unpolarised(&self) -> bool {
        self.stokes
            .iter()
            .all(|st| st.0.y == 0.0 && st.0.z == 0.0 && st.0.w == 0.0)
    }

    /// Whether [`Self::apply_unpolarised`] stands for `m`'s full product: the columns that meet the
    /// rotated zeros (1–3) are finite, probed by their sum (finite only if every entry is; a sum
    /// that overflows merely sends the light the full way).
    #[inline]
    pub fn unpolarised_through(m: &Mueller) -> bool {
        (m.0.y_axis + m.0.z_axis + m.0.w_axis).is_finite()
    }

    /// [`Self::apply_with`] of one Mueller matrix `m` ([`Self::unpolarised_through`]), scaled by
    /// `k(i)` per wavelength, for unpolarised light ([`Self::is_unpolarised`]), leaving in `fo`:
    /// unpolarised light needs no rotation into the incident s/p frame (it is the same in every
    /// frame: the event's angle is not needed), and M·(S0, 0, 0, 0) is S0 times M's first column.
    /// The values are those of `apply_with(ev, |i, st| Stokes(m.apply(st).0 * k(i)))`: the rotated
    /// zeros are signed zeros, which finite columns 1–3 turn into signed zeros added, so at most the
    /// sign of a zero component differs (the two compare equal; tested).
    #[inline]
    pub fn apply_unpolarised(&mut self, fo: Frame, m: &Mueller, mut k: impl FnMut(usize) -> f64) {
        debug_assert!(self.is_unpolarised() && Self::unpolarised_through(m));
        let column = m.0.x_axis;
        for (i, st) in self.stokes.iter_mut().enumerate() {
            let out = Stokes(column * st.0.x * k(i));
            *st = if out.0.is_finite() {
                out
            } else {
                Stokes::default()
            };
        }
        self.frame = fo;
    }

    /// This light seen in the world mirrored by z → −z, in the right-handed frame (Mx̂, −Mŷ, Mẑ):
    /// S2 and S3 change sign (as `wrappers::mirror_beam` does for beams). Its own inverse.
    pub fn mirror(&mut self) {
        let f = self.frame;
        let m = |v: DVec3| DVec3::new(v.x, v.y, -v.z);
        self.frame = Frame::new(m(f.x), -m(f.y), m(f.z));
        for st in &mut self.stokes {
            st.0.z = -st.0.z;
            st.0.w = -st.0.w;
        }
    }

    /// Scatters through the full evaluation on coherence-blind beams (zero shape matrices, this
    /// light's r and σzz): `scatter` is a material's `scatter_beams_scalar`, whose scalar value is
    /// returned. The lit beams leave in one frame; a dark beam may keep another, and is dark in it.
    pub fn through_beams(
        &mut self,
        wl: &SampledWavelengths<N>,
        scatter: impl FnOnce(&mut [Beam; N]) -> SampledSpectrum<N>,
    ) -> SampledSpectrum<N> {
        let mut beams: [Beam; N] = std::array::from_fn(|i| {
            Beam {
                lambda_m: wl.lambda(i) as f64 * 1e-9,
                lx: 0.0,
                ly: 0.0,
                chi: 0.0,
                varsigma: 0.0,
                theta_x: DMat2::ZERO,
                theta_y: DMat2::ZERO,
                sigma_zz: self.sigma_zz_m,
                r: self.r_m,
                frame: self.frame,
            }
            .with_stokes(self.stokes[i])
        });
        let f = scatter(&mut beams);
        let lit = beams.iter().find(|b| b.radiance() > 0.0);
        self.frame = lit.map_or(beams[0].frame, |b| b.frame);
        for (st, b) in self.stokes.iter_mut().zip(&beams) {
            *st = if b.frame == self.frame {
                b.stokes()
            } else {
                b.stokes().rotated_by(b.frame.double_angle_to(&self.frame))
            };
        }
        f
    }
}

//! `polarizer` and `retarder` under `bdpt_plt` (see [`crate::bsdf::sheet`] for the plugins): a beam
//! passing straight through is re-expressed in the sheet's frame for its direction of travel d̂ (ẑ = d̂,
//! x̂ = the shading x̂), the axis angle is measured there from the shading-frame axis
//! a = cos θ x̂ + sin θ ŷ (so light crossing from the back sees the mirrored angle, as a physical sheet
//! does), and the Mueller matrix of the sheet is applied. Shape matrices only change frame (U = I).

use super::apply::Event;
use super::polarised::Polarised;
use super::{darken, pass_through_scalar};
use crate::bsdf::sheet::{Sheet, SheetKind};
use crate::{BsdfFlags, BsdfSample};
use glam::{DMat2, DVec3, Vec3};
use plt_beam::{Beam, Frame, Mueller};
use plt_spectrum::SampledSpectrum;

impl Sheet {
    /// The envelope's only lobe: straight through, weight ½ (polariser) or 1 (retarder).
    pub(crate) fn wave_sample<const N: usize>(&self, wi: Vec3) -> Option<BsdfSample<N>> {
        let t = SampledSpectrum::splat(self.unpolarised_transmission());
        BsdfSample::delta(-wi, t, 1.0, BsdfFlags::NULL | BsdfFlags::TRANSMISSION, 1.0)
    }

    pub(crate) fn eval_scalar<const N: usize>(
        &self,
        to_light: Vec3,
        to_sensor: Vec3,
        delta: bool,
    ) -> SampledSpectrum<N> {
        pass_through_scalar::<N>(to_light, to_sensor, delta) * self.unpolarised_transmission()
    }

    /// The sheet's Mueller matrix for light travelling along `d` (local frame), in the frame
    /// `Frame::from_z_x(d, x̂)`.
    pub fn mueller_along(&self, d: DVec3) -> (Mueller, Frame) {
        let f = Frame::from_z_x(d, DVec3::X);
        let (sn, cs) = self.theta_rad.sin_cos();
        let a = DVec3::new(cs, sn, 0.0);
        // The axis's angle θ in `f` has ρ(cos θ, sin θ) = (a·x̂, a·ŷ).
        let (p, q) = (a.dot(f.x), a.dot(f.y));
        let m = match self.kind {
            // (cos 2θ, sin 2θ) from the projections: no atan2, sin or cos ((1, 0) where the axis
            // is along the travel, θ = 0 by convention as atan2(0, 0) gives it).
            SheetKind::Polarizer => {
                let rho2 = p * p + q * q;
                let c2s2 = if rho2 > 0.0 {
                    ((p * p - q * q) / rho2, 2.0 * p * q / rho2)
                } else {
                    (1.0, 0.0)
                };
                Mueller::linear_polariser_cs(c2s2)
            }
            SheetKind::Retarder { delta_rad } => Mueller::retarder(q.atan2(p), delta_rad),
        };
        (m, f)
    }

    pub(crate) fn scatter_beams<const N: usize>(
        &self,
        beams: &mut [Beam; N],
        s: DVec3,
        r: DVec3,
        delta: bool,
    ) {
        let c = r.z.abs();
        if !delta || !(c > 0.0) || (s + r).length_squared() > 1e-6 {
            beams.iter_mut().for_each(darken);
            return;
        }
        let (m, f) = self.mueller_along(r);
        // The beams of a walk share their frame: its angle to the sheet's is found once.
        let mut last: Option<(Frame, Event)> = None;
        for b in beams.iter_mut() {
            let ev = match last {
                Some((from, ev)) if from == b.frame => ev,
                _ => {
                    // Straight through: the "s/p frames" are the sheet frame itself.
                    let ev = Event::between(&b.frame, f, f);
                    last = Some((b.frame, ev));
                    ev
                }
            };
            let out = m.apply(ev.incident_stokes(b));
            let out = plt_beam::Stokes(out.0 / c);
            ev.finish(b, out, DMat2::IDENTITY, DMat2::IDENTITY);
        }
    }

    /// [`Self::scatter_beams`] for polarised, coherence-blind light, returning the scalar value.
    pub(crate) fn scatter_polarised<const N: usize>(
        &self,
        light: &mut Polarised<N>,
        s: DVec3,
        r: DVec3,
        delta: bool,
    ) -> SampledSpectrum<N> {
        let f = self.eval_scalar(s.as_vec3(), r.as_vec3(), delta);
        let c = r.z.abs();
        if !delta || !(c > 0.0) || (s + r).length_squared() > 1e-6 {
            light.darken();
            return f;
        }
        let (m, frame) = self.mueller_along(r);
        // Straight through: the "s/p frames" are the sheet frame itself.
        light.apply(&Event::between(&light.frame, frame, frame), |_| {
            m.scale(1.0 / c)
        });
        f
    }

    pub(crate) fn model_name(&self) -> &'static str {
        match self.kind {
            SheetKind::Polarizer => "ideal linear polariser",
            SheetKind::Retarder { .. } => "linear retarder",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::sheet::{Sheet, SheetKind};

    /// The polariser's matrix from the projections is M_P at the axis's angle θ = atan2 of them (the
    /// rule it replaces) to rounding, over axis angles and directions of travel from normal to
    /// grazing and along the axis itself (θ = 0 by convention there); the retarder keeps the angle.
    #[test]
    fn polariser_matrix_from_projections_is_the_angle_rule() {
        let dirs = [
            DVec3::Z,
            -DVec3::Z,
            DVec3::new(0.3, -0.4, 0.866),
            DVec3::new(-0.7, 0.1, -0.2),
            DVec3::new(0.999, 0.0, 0.0447),
            DVec3::X,
        ];
        let mut compared = 0;
        for deg in [0.0f64, 17.0, 45.0, 90.0, 133.0, -60.0] {
            let theta_rad = deg.to_radians();
            for d in dirs.map(|d| d.normalize()) {
                for kind in [SheetKind::Polarizer, SheetKind::Retarder { delta_rad: 1.1 }] {
                    let sheet = Sheet { kind, theta_rad };
                    let (m, f) = sheet.mueller_along(d);
                    let a = DVec3::new(theta_rad.cos(), theta_rad.sin(), 0.0);
                    let theta = a.dot(f.y).atan2(a.dot(f.x));
                    let want = match kind {
                        SheetKind::Polarizer => Mueller::linear_polariser(theta),
                        SheetKind::Retarder { delta_rad } => Mueller::retarder(theta, delta_rad),
                    };
                    let (got, want) = (m.to_rows(), want.to_rows());
                    for i in 0..4 {
                        for j in 0..4 {
                            let e = (got[i][j] - want[i][j]).abs();
                            assert!(
                                e <= 1e-15,
                                "{deg}° {d}: [{i}][{j}] {} vs {}",
                                got[i][j],
                                want[i][j]
                            );
                        }
                    }
                    compared += 1;
                }
            }
        }
        assert_eq!(compared, 72);
    }
}

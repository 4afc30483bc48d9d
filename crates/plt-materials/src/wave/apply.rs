//! The frame bookkeeping every wave BSDF shares: the incident and outgoing s/p frames of a scattering
//! event (plt-spec §6, x̂ = s), the angle φ from the incident beam frame to the incident s/p frame
//! (Eq. 58), and the outgoing beam: Stokes in the outgoing s/p frame, shape matrices by Eq. 20
//! (θo = U · Rot(cos²φ θ + sin²φ θ′) · Uᵀ, the frame rule θ′ = R(φ)ᵀ θ R(φ)).

use super::last::Last;
use glam::{DMat2, DVec3};
use plt_beam::shape_matrix::scatter_cs;
use plt_beam::{Beam, Frame, Stokes};
use plt_spectrum::SampledSpectrum;

/// One scattering event seen by one beam (local matter frame).
#[derive(Clone, Copy, Debug)]
pub struct Event {
    /// Incident s/p frame (s, (−ŝ) × s, −ŝ).
    pub fi: Frame,
    /// Outgoing s/p frame (s, r̂ × s, r̂).
    pub fo: Frame,
    /// ρ (cos φ, sin φ), the projections φ is found from ([`Event::phi`]): most events need only
    /// `cs`, so the atan2 is taken when asked for.
    proj: (f64, f64),
    /// (cos φ, sin φ), from the same projections as φ: every beam's Stokes rotation and shape
    /// matrices turn by it without a sine or cosine.
    pub cs: (f64, f64),
}

impl Event {
    /// The event for `beam` (travelling along −`s`) scattered into `r`.
    #[inline]
    pub fn new(beam: &Beam, s: DVec3, r: DVec3) -> Event {
        Event::of_frame(&beam.frame, s, r)
    }

    /// The event for light in `frame` (travelling along −`s`) scattered into `r`: the beams' event
    /// for the polarimetric model's light ([`super::polarised::Polarised`]), whose wavelengths
    /// share one frame.
    #[inline]
    pub fn of_frame(frame: &Frame, s: DVec3, r: DVec3) -> Event {
        let (fi, fo) = Frame::sp_frames(s, r, frame.x);
        Event::between(frame, fi, fo)
    }

    /// The event from a beam in `frame` into the incident s/p frame `fi`, leaving in `fo`.
    #[inline]
    pub fn between(frame: &Frame, fi: Frame, fo: Frame) -> Event {
        let (proj, cs) = frame.projections_cs_to(&fi);
        Event { fi, fo, proj, cs }
    }

    /// The angle φ from the beam's frame to `fi` about the propagation axis
    /// ([`Frame::angle_cs_to`]'s, bit for bit).
    #[inline]
    pub fn phi(&self) -> f64 {
        self.proj.1.atan2(self.proj.0)
    }

    /// A Stokes vector of the beam's frame re-expressed in the incident s/p frame (Eq. 59).
    #[inline]
    pub fn rotate(&self, s: Stokes) -> Stokes {
        let (c, sn) = self.cs;
        s.rotated_by((c * c - sn * sn, 2.0 * c * sn))
    }

    /// The beam's Stokes vector re-expressed in the incident s/p frame.
    #[inline]
    pub fn incident_stokes(&self, beam: &Beam) -> Stokes {
        self.rotate(beam.stokes())
    }

    /// Replaces `beam` by the scattered beam: Stokes `out` (outgoing s/p frame), shapes by Eq. 20 with
    /// deformations `u_x`, `u_y` (identity for specular, diffuse and sheet lobes).
    /// A coherence-blind beam (zero shape matrices, the polarimetric state's) stays one.
    #[inline]
    pub fn finish(&self, beam: &mut Beam, out: Stokes, u_x: DMat2, u_y: DMat2) {
        self.finish_by(beam, out, |tx, ty| scatter_cs(tx, ty, self.cs, u_x, u_y));
    }

    /// [`Self::finish`] with the scattered shapes from `shapes(θx, θy)`.
    #[inline(always)]
    fn finish_by(
        &self,
        beam: &mut Beam,
        out: Stokes,
        shapes: impl FnOnce(DMat2, DMat2) -> (DMat2, DMat2),
    ) {
        if beam.theta_x != DMat2::ZERO || beam.theta_y != DMat2::ZERO {
            let (tx, ty) = shapes(beam.theta_x, beam.theta_y);
            beam.theta_x = tx;
            beam.theta_y = ty;
        }
        beam.frame = self.fo;
        beam.set_stokes(out);
    }
}

/// The last shape step of [`Events::finish`]: its inputs (θx, θy, U_x, U_y, cos φ, sin φ) and the
/// scattered shapes.
#[derive(Clone, Copy, Debug)]
struct ShapeStep {
    input: [f64; 18],
    output: (DMat2, DMat2),
}

impl ShapeStep {
    #[inline]
    fn input(m: [DMat2; 4], (c, s): (f64, f64)) -> [f64; 18] {
        let mut input = [0.0; 18];
        for (slot, m) in input.chunks_exact_mut(4).zip(m) {
            slot.copy_from_slice(&m.to_cols_array());
        }
        (input[16], input[17]) = (c, s);
        input
    }

    /// The same inputs, bit for bit (branch-free).
    #[inline]
    fn is_for(&self, input: &[f64; 18]) -> bool {
        let differ = self
            .input
            .iter()
            .zip(input)
            .fold(0, |d, (a, b)| d | (a.to_bits() ^ b.to_bits()));
        differ == 0
    }
}

/// The events of the beams at one vertex. The beams of a walk all travel the same path, so they share
/// their frame and with it the event's geometry (s/p frames, φ): it is computed for the first beam and
/// reused, bit for bit, by every following beam with the same frame.
#[derive(Clone, Copy, Debug, Default)]
pub struct Events {
    last: Option<(Frame, Event)>,
    shapes: Option<ShapeStep>,
}

impl Events {
    /// [`Event::new`] for `beam`, from the previous beam's when their frames are equal.
    #[inline]
    pub fn of(&mut self, beam: &Beam, s: DVec3, r: DVec3) -> Event {
        match &self.last {
            Some((f, e)) if *f == beam.frame => *e,
            _ => {
                let e = Event::new(beam, s, r);
                self.last = Some((beam.frame, e));
                e
            }
        }
    }

    /// [`Event::finish`] for `ev`, with the shapes from the previous beam's step when it scattered
    /// the same shapes by the same deformations and angle, bit for bit: the beams of a walk keep
    /// equal shapes until a dispersive interaction deforms them apart (θ is emitted alike at every
    /// wavelength), and an interface without dispersion deforms them alike. For deforming lobes:
    /// with U = I the step (a mix and a turn) costs no more than comparing its inputs.
    #[inline]
    pub fn finish(&mut self, ev: &Event, beam: &mut Beam, out: Stokes, u_x: DMat2, u_y: DMat2) {
        let last = &mut self.shapes;
        ev.finish_by(beam, out, |tx, ty| {
            let input = ShapeStep::input([tx, ty, u_x, u_y], ev.cs);
            match last {
                Some(step) if step.is_for(&input) => step.output,
                _ => {
                    let output = scatter_cs(tx, ty, ev.cs, u_x, u_y);
                    *last = Some(ShapeStep { input, output });
                    output
                }
            }
        });
    }
}

/// The shape step of the delta lobes that do not deform (U = I) for the beams at one vertex: each
/// beam's shapes mixed and turned into the outgoing frame ([`scatter_cs`] with U = I), found once for
/// every run of beams with the same shapes and event angle and reused bit for bit. The beams of a
/// walk keep equal shapes until a dispersive interaction deforms them apart (θ is emitted alike at
/// every wavelength), so at a slab or sheet the first beam turns them for all.
#[derive(Clone, Copy, Debug, Default)]
pub struct Turns {
    /// Keyed by the bits of the two shapes and the event's (cos, sin).
    last: Last<[u64; 10], (DMat2, DMat2)>,
}

impl Turns {
    /// [`Event::finish`] with U = I.
    #[inline]
    pub fn finish(&mut self, ev: &Event, beam: &mut Beam, out: Stokes) {
        let last = &mut self.last;
        ev.finish_by(beam, out, |tx, ty| {
            let mut key = [0u64; 10];
            for (k, v) in key.iter_mut().zip(
                tx.to_cols_array()
                    .into_iter()
                    .chain(ty.to_cols_array())
                    .chain([ev.cs.0, ev.cs.1]),
            ) {
                *k = v.to_bits();
            }
            *last.get_or(key, || {
                scatter_cs(tx, ty, ev.cs, DMat2::IDENTITY, DMat2::IDENTITY)
            })
        });
    }
}

/// The proper rotation by π about x̂: turns a frame to the other side of the surface and keeps its
/// handedness (two-sided materials and light from inside a dielectric).
#[inline]
pub fn turn(v: DVec3) -> DVec3 {
    DVec3::new(v.x, -v.y, -v.z)
}

/// Scatters every beam into unpolarised light of S₀ = f·S₀(incident) (ideal depolarisers and incoherent
/// classical lobes), shapes only re-expressed in the outgoing frame; beams with f ≤ 0 go dark.
pub fn scatter_unpolarised<const N: usize>(
    beams: &mut [Beam; N],
    f: &SampledSpectrum<N>,
    s: DVec3,
    r: DVec3,
) {
    let mut events = Events::default();
    for (i, b) in beams.iter_mut().enumerate() {
        if !(f[i] > 0.0) {
            super::darken(b);
            continue;
        }
        let ev = events.of(b, s, r);
        let out = Stokes::unpolarised(f[i] as f64 * b.radiance());
        ev.finish(b, out, DMat2::IDENTITY, DMat2::IDENTITY);
    }
}

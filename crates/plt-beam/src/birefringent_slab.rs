//! A thin uniaxial birefringent slab (plt-spec §6 "Birefringent thin slab", issue 12): the o and e
//! routes through the slab, their retardance and walk-off, the partially coherent recombination
//! C_out = J_o C J_o† + J_e C J_e† + γ (J_o C J_e† + J_e C J_o†), and all internal reflections.
//!
//! **Geometry.** The slab (thickness d, smooth parallel faces, ẑ = the normal of the local frame) lies
//! in a medium of index n₁ on both sides; its ordinary index is n_o, its extraordinary n_e = n_o + Δn,
//! its optic axis â a unit vector of the local frame. Light travelling along d̂ (from either side)
//! has the tangential wave vector t = n₁ d̂⊥ (units of k₀), which every wave inside keeps; transmitted
//! light leaves parallel to d̂ (as Mitsuba's `thindielectric`). One pass through the bulk
//! ([`BulkPass`]):
//! - o: k_o = t + k_zo ẑ, |k_o| = n_o, the ray along k_o, the polarisation ∥ k̂_o × â;
//! - e: k_e = t + k_ze ẑ on the index surface (|k|² − (k·â)²)/n_e² + (k·â)²/n_o² = 1, solved for
//!   k_ze − k_zo without cancellation (exactly 0 for Δn = 0); the ray (Poynting vector) along the
//!   surface normal k/n_e² + (1/n_o² − 1/n_e²)(k·â) â, which walks off k_e when â is tilted;
//! - retardance δ = k₀ d (k_ze − k_zo) (signed along the propagation; at normal incidence with â in
//!   the slab plane exactly 2πΔn d/λ), optical path difference δ/k₀, and the walk-off w = the
//!   separation of the two routes' exit points, projected on the incident beam's transverse plane
//!   (0 at normal incidence with â in the plane or along the normal).
//!
//! **Coherence.** The light leaving a point by the two routes entered w apart: the cross terms carry
//! the incident coherence there, γ = exp(−½[(|w|/σ⊥)² + (OPD/σzz)²]) ([`BulkPass::gamma`]; σ⊥ the
//! incident beam's transverse coherence width along ŵ, σzz its longitudinal one, as
//! [`crate::thin_film`] does for its shear and extra path). A pass whose routes do not split
//! (Δn = 0 or d = 0) has γ = 1 whatever is passed.
//!
//! **Internal reflections** are summed incoherently (the orders are sheared by 2d tan ϑ and delayed
//! by 2n d cos ϑ, ≫ the usual coherence, and a millimetre slab's fringes are 0.1 nm apart), with
//! every pass through the bulk a two-route pass: with the face matrices T_in (entry), T_out (leaving
//! through either face), R_b, R_t (inner faces), R_0 (outer top face) and the passes B↓, B↑ (the
//! reflected wave has its own o/e split, retardance and walk-off), X = R_t B↑ R_b B↓ and
//!   M_T = T_out B↓ (I − X)⁻¹ T_in,   M_R = R_0 + T_out B↑ R_b B↓ (I − X)⁻¹ T_in,
//! Mueller matrices in the s/p frames. Each face conserves intensity and each pass conserves it, so
//! M_T + M_R has the first row (1, 0, 0, 0): a lossless slab. Neglected: the coherence between the
//! orders and, within an order, between routes of different passes (each pass recombines its own two
//! routes with its own γ).
//!
//! **Approximations.**
//! - *Isotropic faces*: both faces refract and reflect with the isotropic Fresnel coefficients of n_o
//!   at the o refraction angle (s/p, power-normalised); the faces' own anisotropy (the e mode meeting
//!   n_e,eff, O(Δn/n) in amplitude: 1.7 % in power for calcite at normal incidence, 0.03 % for
//!   quartz) is neglected, so that Δn = 0 **or d = 0** is exactly the plain sheet.
//! - *Orthogonal modes*: inside, the field (in the o wave's refracted s/p basis) is split on the
//!   orthonormal pair û_o ∥ k̂_o × â (exact) and û_e ⊥ û_o (the projection of â; the true e
//!   polarisation is ⊥ k̂_e, an O(Δn) tilt away). The split conserves energy; along the axis
//!   (k̂_o ∥ â) δ = 0 and the split is immaterial.
//! - An e wave that cannot propagate (n₁ > n_e,eff at steep angles) carries nothing: its share is
//!   lost, not reflected (the only case where energy is not conserved).
//!
//! **Frames.** Light along d̂ is described in the slab frame (s, d̂ × s, d̂), s = normalize(ẑ × d̂)
//! (⊥ the plane of incidence, the s axis of [`crate::Frame::sp_frames`]) or the projection of x̂ at
//! normal incidence ([`slab_frame`]); the transmitted light shares the incident frame, the reflected
//! light has the slab frame of the mirrored direction.

use crate::frame::Frame;
use crate::fresnel::Fresnel;
use crate::fresnel_real::dielectric_fresnel;
use crate::jones::Jones;
use crate::mueller::Mueller;
use crate::mueller_forms::{is_pass_form, pass_apply, sp_apply, sp_times, times_pass, times_sp};
use crate::stokes::Stokes;
pub use crate::two_route::two_route_mueller;
use crate::two_route::{mirrored_pass_mueller, pass_mueller, pass_mueller_sc};
use glam::{DMat4, DVec3, DVec4};
use num_complex::Complex64;
use std::f64::consts::TAU;

type C = Complex64;

const ZERO_JONES: Jones = Jones([[C::new(0.0, 0.0); 2]; 2]);

/// A uniaxial slab in a medium `n_ext`: ordinary index `n_o`, birefringence `delta_n` = n_e − n_o,
/// thickness `d_m`, optic axis `axis` (local frame, ẑ = the normal; normalised on use, x̂ if zero).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BirefringentSlab {
    pub n_ext: f64,
    pub n_o: f64,
    pub delta_n: f64,
    pub d_m: f64,
    pub axis: DVec3,
}

/// One pass through the bulk along a direction, in that direction's slab frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BulkPass {
    /// The o route: the projector on û_o (no phase: the o route is the reference).
    pub o: Jones,
    /// The e route: the projector on û_e times e^(iδ) (zero if the e wave cannot propagate).
    pub e: Jones,
    /// Retardance δ = φ_e − φ_o (rad).
    pub delta: f64,
    /// e exit point minus o exit point, projected on the incident beam's transverse plane (m, local).
    pub walk_off: DVec3,
    /// Optical path difference δ/k₀ (m).
    pub opd_m: f64,
    /// The routes differ (Δn ≠ 0 and d > 0); otherwise γ is irrelevant and taken as 1.
    pub split: bool,
}

/// The slab at one direction and wavelength: the passes, the direct routes and the faces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlabOptics {
    /// Slab frame of the incident (and transmitted) light.
    pub frame: Frame,
    /// Slab frame of the reflected light (the mirrored direction).
    pub frame_reflected: Frame,
    /// The first pass (along the incident direction) and the reflected one.
    pub down: BulkPass,
    pub up: BulkPass,
    /// The direct routes with both faces (power-normalised Jones matrices, frame → frame): the
    /// J_o, J_e of plt-spec §6.
    pub j_o: Jones,
    pub j_e: Jones,
    entry: Fresnel,
    inner: Fresnel,
    transmits: bool,
}

/// The slab frame for light travelling along `d` (unit).
pub fn slab_frame(d: DVec3) -> Frame {
    let s = DVec3::Z.cross(d);
    if s.length_squared() > 1e-24 {
        let s = s.normalize();
        Frame {
            x: s,
            y: d.cross(s),
            z: d,
        }
    } else {
        Frame::from_z_x(d, DVec3::X)
    }
}

/// u uᵀ as a real Jones matrix.
fn projector(u: [f64; 2]) -> Jones {
    let c = |v: f64| C::new(v, 0.0);
    Jones([
        [c(u[0] * u[0]), c(u[0] * u[1])],
        [c(u[1] * u[0]), c(u[1] * u[1])],
    ])
}

impl BirefringentSlab {
    /// n_e = n_o + Δn.
    pub fn n_e(&self) -> f64 {
        self.n_o + self.delta_n
    }

    /// The pass of the light that travels along `d_pass` outside (unit), whose slab frame is
    /// `frame` ([`slab_frame`]`(d_pass)`, which the caller holds), |k_zo| = `kzo` inside; `d_in` is
    /// the incident direction (the walk-off is projected on its transverse plane). The e route's
    /// phase e^(iδ), the only part that depends on the wavelength, is left to [`with_phase`]: the
    /// second value says whether the pass takes one.
    fn pass(&self, d_pass: DVec3, frame: &Frame, kzo: f64, d_in: DVec3) -> (BulkPass, bool) {
        let (n_o, n_e) = (self.n_o, self.n_e());
        let fwd = if d_pass.z > 0.0 { 1.0 } else { -1.0 };
        let t = DVec3::new(d_pass.x, d_pass.y, 0.0) * self.n_ext;
        let k_o = t + DVec3::Z * (fwd * kzo);
        let ko_hat = k_o / n_o;
        let (s, p_t) = (frame.x, ko_hat.cross(frame.x));
        let a = self.axis.try_normalize().unwrap_or(DVec3::X);
        let po = ko_hat.cross(a);
        let po = if po.length_squared() > 1e-24 {
            po.normalize()
        } else {
            s // along the axis: both waves see n_o, any split
        };
        let (al_s, al_p) = (po.dot(s), po.dot(p_t));
        let norm = (al_s * al_s + al_p * al_p).sqrt();
        let u_o = [al_s / norm, al_p / norm];
        let u_e = [-u_o[1], u_o[0]];
        let mut pass = BulkPass {
            o: projector(u_o),
            e: projector(u_e),
            delta: 0.0,
            walk_off: DVec3::ZERO,
            opd_m: 0.0,
            split: false,
        };
        // F(k_z) = (|t|² + k_z²)/n_e² + ε (t·â + â_z k_z)² − 1 = 0, ε = 1/n_o² − 1/n_e², expanded
        // about k_zo: A Δ² + F′ Δ + F₀ = 0 with F₀ = −ε |k_o × â|².
        let eps = self.delta_n * (n_o + n_e) / (n_o * n_o * n_e * n_e);
        if eps == 0.0 || !(self.d_m > 0.0) {
            return (pass, false);
        }
        pass.split = true;
        let aa = 1.0 / (n_e * n_e) + eps * a.z * a.z;
        let fp = 2.0 * aa * k_o.z + 2.0 * eps * t.dot(a) * a.z;
        let f0 = -eps * k_o.cross(a).length_squared();
        let disc = fp * fp - 4.0 * aa * f0;
        // The forward root (its ray, 2A k_z + B = ±√D, runs along the propagation).
        let sq = fwd * disc.max(0.0).sqrt();
        let dk = if fp * fwd > 0.0 {
            -2.0 * f0 / (fp + sq)
        } else {
            (sq - fp) / (2.0 * aa)
        };
        let k_e = t + DVec3::Z * (k_o.z + dk);
        let ray = k_e / (n_e * n_e) + a * (eps * k_e.dot(a));
        if !(disc >= 0.0) || !(ray.z * fwd > 0.0) || !dk.is_finite() {
            pass.e = ZERO_JONES; // the e wave is evanescent: it carries nothing
            return (pass, false);
        }
        pass.opd_m = self.d_m * fwd * dk;
        let lateral = |v: DVec3| DVec3::new(v.x, v.y, 0.0) * (self.d_m / v.z.abs());
        let dx = lateral(ray) - lateral(k_o);
        pass.walk_off = dx - d_in * dx.dot(d_in);
        (pass, true)
    }

    /// The slab seen by light travelling along `dir` (local frame, either side) at vacuum wavelength
    /// `lambda_m`. Grazing light, total internal reflection at the entrance or bad input transmit
    /// nothing.
    pub fn optics(&self, dir: DVec3, lambda_m: f64) -> SlabOptics {
        self.direction(dir).at(lambda_m)
    }

    /// [`Self::optics`] along `dir` for every wavelength at once: everything but the e routes'
    /// phases (frames, faces, the passes' splits, walk-offs and path differences) depends on the
    /// direction only, so a vertex computes it once for all its beams.
    pub fn direction(&self, dir: DVec3) -> SlabDirection {
        let d = dir.try_normalize().unwrap_or(-DVec3::Z);
        let d_r = DVec3::new(d.x, d.y, -d.z);
        let (n1, n_o) = (self.n_ext, self.n_o);
        let cos_i = if d.z.is_finite() { d.z.abs() } else { 0.0 };
        // Both faces are real interfaces: Fresnel::new in real arithmetic.
        let entry = dielectric_fresnel(cos_i, n1, n_o);
        let kzo = entry.eta_t_cos_t.re; // |k_zo| = n_o cos ϑ_o
        let inner = dielectric_fresnel(kzo / n_o, n_o, n1);
        let mut out = SlabOptics {
            frame: slab_frame(d),
            frame_reflected: slab_frame(d_r),
            down: UNSPLIT,
            up: UNSPLIT,
            j_o: ZERO_JONES,
            j_e: ZERO_JONES,
            entry,
            inner,
            transmits: false,
        };
        let faces_m = FaceMuellers::of(&entry, &inner);
        let valid = n1 > 0.0 && n_o > 0.0 && self.n_e() > 0.0;
        if !valid || !d.is_finite() || !(kzo > 0.0) || !(entry.transmittance().0 > 0.0) {
            return SlabDirection {
                optics: out,
                phased: [false; 2],
                mirrored_up: false,
                faces_m,
            };
        }
        let (down, down_phased) = self.pass(d, &out.frame, kzo, d);
        let mirrored_up = self.axis.z == 0.0;
        let (up, up_phased) = if mirrored_up {
            (down.mirrored(), down_phased)
        } else {
            self.pass(d_r, &out.frame_reflected, kzo, d)
        };
        out.down = down;
        out.up = up;
        out.transmits = true;
        SlabDirection {
            optics: out,
            phased: [down_phased, up_phased],
            mirrored_up,
            faces_m,
        }
    }
}

/// The faces' Mueller matrices, which depend on the direction only: R_b (inner reflection),
/// T_in (entry), T_out (leaving), R_0 (outer top face).
#[derive(Clone, Copy, Debug)]
struct FaceMuellers {
    rb: Mueller,
    t_in: Mueller,
    t_out: Mueller,
    top: Mueller,
}

impl FaceMuellers {
    fn of(entry: &Fresnel, inner: &Fresnel) -> Self {
        FaceMuellers {
            rb: inner.reflection_mueller(),
            t_in: entry.transmission_mueller(),
            t_out: inner.transmission_mueller(),
            top: entry.reflection_mueller(),
        }
    }
}

/// S = (I − X)⁻¹ T_in with X = R_t B↑ R_b B↓ (R_t = R_b): what every order shares.
fn orders_with(bd: &Mueller, bu: &Mueller, rb: &Mueller, t_in: &Mueller) -> Option<Mueller> {
    let x = times_sp(&sp_times(rb, bu), rb).mul(bd);
    let inv = (DMat4::IDENTITY - x.0).inverse();
    if !inv.is_finite() {
        return None;
    }
    Some(times_sp(&Mueller(inv), t_in))
}

/// M_T = T_out B↓ S.
fn transmission_with(bd: &Mueller, s: &Mueller, t_out: &Mueller) -> Mueller {
    sp_times(t_out, bd).mul(s)
}

/// M_R = R_0 + T_out B↑ R_b B↓ S.
fn reflection_with(f: &FaceMuellers, bd: &Mueller, bu: &Mueller, s: &Mueller) -> Mueller {
    let through = times_sp(&sp_times(&f.t_out, bu), &f.rb).mul(bd).mul(s);
    Mueller(f.top.0 + through.0)
}

/// A pass whose routes do not split and that carries nothing on its e route.
const UNSPLIT: BulkPass = BulkPass {
    o: Jones::IDENTITY,
    e: ZERO_JONES,
    delta: 0.0,
    walk_off: DVec3::ZERO,
    opd_m: 0.0,
    split: false,
};

/// The slab along one direction for any wavelength ([`BirefringentSlab::direction`]).
#[derive(Clone, Copy, Debug)]
pub struct SlabDirection {
    /// The optics without the e routes' phases and without J_e.
    optics: SlabOptics,
    /// Whether each pass (down, up) takes the phase e^(iδ), δ = 2π OPD/λ, on its e route.
    phased: [bool; 2],
    /// The reflected pass is the first one mirrored ([`BulkPass::mirrored`]: the optic axis lies in
    /// the slab's plane).
    mirrored_up: bool,
    /// The faces' Mueller matrices.
    faces_m: FaceMuellers,
}

impl SlabDirection {
    /// The optics at vacuum wavelength `lambda_m`: the e routes' phases and J_e (bit for bit the
    /// direct evaluation's, tested); nothing is transmitted for a wavelength that is not positive.
    pub fn at(&self, lambda_m: f64) -> SlabOptics {
        let mut out = self.optics;
        if !out.transmits {
            return out;
        }
        // The faces' transmission Jones matrices, which only the direct routes read (formed here,
        // not per direction: the walk's Stokes evaluation never asks for them).
        let (te, tx) = (
            out.entry.transmission_jones(),
            out.inner.transmission_jones(),
        );
        if !(lambda_m > 0.0) {
            out.down = UNSPLIT;
            out.up = UNSPLIT;
            out.j_o = ZERO_JONES;
            out.transmits = false;
            return out;
        }
        let phase = |p: &mut BulkPass, phased: bool| {
            if phased {
                p.delta = TAU / lambda_m * p.opd_m;
                p.e = p.e.scale(C::from_polar(1.0, p.delta));
            }
        };
        phase(&mut out.down, self.phased[0]);
        phase(&mut out.up, self.phased[1]);
        // The direct routes (what only [`SlabOptics::direct_mueller`] reads: not per direction).
        out.j_o = tx.mul(&out.down.o).mul(&te);
        out.j_e = tx.mul(&out.down.e).mul(&te);
        out
    }

    /// Slab frame of the incident (and transmitted) light.
    pub fn frame(&self) -> &Frame {
        &self.optics.frame
    }

    /// Slab frame of the reflected light.
    pub fn frame_reflected(&self) -> &Frame {
        &self.optics.frame_reflected
    }

    /// The passes (down, up) without the e routes' phases: their walk-offs, path differences and
    /// splits (what [`BulkPass::gamma`] reads) are those of every wavelength.
    pub fn passes(&self) -> (&BulkPass, &BulkPass) {
        (&self.optics.down, &self.optics.up)
    }

    /// The pass's Mueller matrix at `lambda_m` (> 0) with its e phase: `self.at(λ)`'s pass's
    /// [`BulkPass::mueller`], without building the optics.
    fn pass_mueller(&self, p: &BulkPass, phased: bool, lambda_m: f64, gamma: f64) -> Mueller {
        pass_mueller(&p.o, &p.e, self.delta(p, phased, lambda_m), p.split, gamma)
    }

    /// The pass's retardance at `lambda_m`. The phase only enters through δ (the e route's
    /// projector is kept for the B = 0 test).
    fn delta(&self, p: &BulkPass, phased: bool, lambda_m: f64) -> f64 {
        if phased {
            TAU / lambda_m * p.opd_m
        } else {
            p.delta
        }
    }

    /// (B↓, B↑, S) at `lambda_m` ([`SlabOptics::orders`] of `self.at(λ)`), None when nothing is
    /// transmitted.
    fn orders_at(&self, lambda_m: f64, g: [f64; 2]) -> Option<(Mueller, Mueller, Mueller)> {
        if !self.optics.transmits || !(lambda_m > 0.0) {
            return None;
        }
        let (d, u) = (&self.optics.down, &self.optics.up);
        let bd = self.pass_mueller(d, self.phased[0], lambda_m, g[0]);
        let bu = self.pass_mueller(u, self.phased[1], lambda_m, g[1]);
        let s = orders_with(&bd, &bu, &self.faces_m.rb, &self.faces_m.t_in)?;
        Some((bd, bu, s))
    }

    /// `self.at(lambda_m).transmission_mueller(g)`, bit for bit (tested), with the faces' Mueller
    /// matrices computed once for the direction and no per-wavelength copy of the optics.
    pub fn transmission_mueller(&self, lambda_m: f64, g: [f64; 2]) -> Mueller {
        match self.orders_at(lambda_m, g) {
            Some((bd, _, s)) => transmission_with(&bd, &s, &self.faces_m.t_out),
            None => Mueller::ZERO,
        }
    }

    /// `self.at(lambda_m).reflection_mueller(g)`, bit for bit (tested), as
    /// [`Self::transmission_mueller`].
    pub fn reflection_mueller(&self, lambda_m: f64, g: [f64; 2]) -> Mueller {
        match self.orders_at(lambda_m, g) {
            Some((bd, bu, s)) => reflection_with(&self.faces_m, &bd, &bu, &s),
            None => self.faces_m.top,
        }
    }
}

impl SlabDirection {
    /// (B↓, B↑, z = (I − X)⁻¹ T_in s) at `lambda_m` for the incident Stokes vector `s`, by one linear
    /// solve instead of [`orders_with`]'s inverse and matrix products; None when nothing is
    /// transmitted. The products skip the faces' and the pass form's known zeros
    /// ([`crate::mueller_forms`]: glam's up to the sign of a zero).
    #[inline(always)]
    fn orders_applied(
        &self,
        lambda_m: f64,
        g: [f64; 2],
        s: Stokes,
    ) -> Option<(Pass, Mueller, Stokes)> {
        if !self.optics.transmits || !(lambda_m > 0.0) {
            return None;
        }
        let (d, u) = (&self.optics.down, &self.optics.up);
        let (dd, du) = (
            self.delta(d, self.phased[0], lambda_m),
            self.delta(u, self.phased[1], lambda_m),
        );
        // With the optic axis in the slab's plane the reflected pass retards as the first.
        let sc_d = crate::fast_trig::sin_cos(dd);
        let sc_u = if du == dd {
            sc_d
        } else {
            crate::fast_trig::sin_cos(du)
        };
        let bd = pass_mueller_sc(&d.o, &d.e, sc_d, d.split, g[0]);
        // The mirrored pass at the same retardance and γ: the first one's matrix, four signs
        // changed (bit for bit its own).
        let bu = if self.mirrored_up
            && du == dd
            && g[1].to_bits() == g[0].to_bits()
            && d.e != ZERO_JONES
        {
            mirrored_pass_mueller(&bd)
        } else {
            pass_mueller_sc(&u.o, &u.e, sc_u, u.split, g[1])
        };
        let rb = &self.faces_m.rb;
        let l = times_sp(&sp_times(rb, &bu), rb);
        // B↓ has the pass form unless its e wave is evanescent (a polariser then).
        let bd = Pass::of(bd);
        let x = if bd.pass_form {
            times_pass(&l, &bd.m)
        } else {
            l.mul(&bd.m)
        };
        let z = x.solve_one_minus(sp_apply(&self.faces_m.t_in, s))?;
        Some((bd, bu, z))
    }

    /// `self.transmission_mueller(lambda_m, g).apply(s)` to rounding (tested), without forming the
    /// matrix: the order sum as one linear solve, then matrix–vector products only.
    pub fn transmission_stokes(&self, lambda_m: f64, g: [f64; 2], s: Stokes) -> Stokes {
        match self.orders_applied(lambda_m, g, s) {
            Some((bd, _, z)) => sp_apply(&self.faces_m.t_out, bd.apply(z)),
            None => Stokes(DVec4::ZERO),
        }
    }

    /// `self.reflection_mueller(lambda_m, g).apply(s)` to rounding (tested), as
    /// [`Self::transmission_stokes`].
    pub fn reflection_stokes(&self, lambda_m: f64, g: [f64; 2], s: Stokes) -> Stokes {
        let top = sp_apply(&self.faces_m.top, s);
        match self.orders_applied(lambda_m, g, s) {
            Some((bd, bu, z)) => {
                let f = &self.faces_m;
                let at_bottom = sp_apply(&f.rb, bd.apply(z));
                let through = sp_apply(&f.t_out, Pass::of(bu).apply(at_bottom));
                Stokes(top.0 + through.0)
            }
            None => top,
        }
    }
}

/// A pass's Mueller matrix and whether it has the pass form diag(1, M₃) (its e wave propagates),
/// which its products then skip the known zeros of ([`crate::mueller_forms`]).
#[derive(Clone, Copy, Debug)]
struct Pass {
    m: Mueller,
    pass_form: bool,
}

impl Pass {
    #[inline]
    fn of(m: Mueller) -> Pass {
        Pass {
            m,
            pass_form: is_pass_form(&m),
        }
    }

    /// `m · v`: glam's product up to the sign of a zero.
    #[inline]
    fn apply(&self, v: Stokes) -> Stokes {
        if self.pass_form {
            pass_apply(&self.m, v)
        } else {
            self.m.apply(v)
        }
    }
}

impl BulkPass {
    /// The pass along the mirrored direction (d_x, d_y, −d_z) when the optic axis lies in the slab's
    /// plane (â_z = 0): the mirror M = diag(1, 1, −1) keeps â and the slab frame's s, takes k_o to
    /// M k_o and û_o to (−u_s, u_p), so the projectors change the sign of their off-diagonal
    /// entries, while the walk-off, the path difference and the split are the same. Every operation
    /// of [`BirefringentSlab::pass`] commutes with those sign changes, so this is the computed pass
    /// bit for bit (tested), for half the cost.
    fn mirrored(&self) -> BulkPass {
        // The projectors are real (the e phase comes later, in `at`).
        let neg = |z: C| C::new(-z.re, z.im);
        let flip = |j: &Jones| Jones([[j.0[0][0], neg(j.0[0][1])], [neg(j.0[1][0]), j.0[1][1]]]);
        BulkPass {
            o: flip(&self.o),
            e: flip(&self.e),
            ..*self
        }
    }

    /// Angle of the o polarisation from the frame's x̂, about the propagation direction (rad, in
    /// (−π/2, π/2]: an axis), from the o route's projector û_o û_oᵀ.
    pub fn o_angle(&self) -> f64 {
        let o = &self.o.0;
        0.5 * (2.0 * o[0][1].re).atan2(o[0][0].re - o[1][1].re)
    }

    /// γ = exp(−½[(|w|/σ⊥)² + (OPD/σzz)²]) for the incident beam's transverse coherence width
    /// `sigma_perp_m` along the walk-off and longitudinal `sigma_zz_m` (`f64::INFINITY`: coherent);
    /// 1 when the routes do not split.
    pub fn gamma(&self, sigma_perp_m: f64, sigma_zz_m: f64) -> f64 {
        crate::decorrelation::gamma(self.walk_off.length(), self.opd_m, sigma_perp_m, sigma_zz_m)
    }

    /// [`Self::gamma`] from the walk-off's squared number of transverse widths (|w|/σ⊥)² (e.g.
    /// [`crate::Beam::transverse_exponents`] of the walk-off): the same to rounding.
    pub fn gamma_of_squared(&self, shear_squared: f64, sigma_zz_m: f64) -> f64 {
        if !self.split {
            return 1.0;
        }
        crate::decorrelation::gamma_of_squared(shear_squared, self.opd_m, sigma_zz_m)
    }

    /// The pass's Mueller matrix (no faces) for cross coherence `gamma` (1 if the routes do not split).
    pub fn mueller(&self, gamma: f64) -> Mueller {
        pass_mueller(&self.o, &self.e, self.delta, self.split, gamma)
    }
}

impl SlabOptics {
    /// The direct routes' Mueller matrix (no internal reflections) for cross coherence `gamma`: the
    /// C_out rule of plt-spec §6 with J_o, J_e.
    pub fn direct_mueller(&self, gamma: f64) -> Mueller {
        two_route_mueller(
            &self.j_o,
            &self.j_e,
            if self.down.split { gamma } else { 1.0 },
        )
    }

    /// (B↓, S = (I − X)⁻¹ T_in): what every order shares.
    fn orders(&self, g: [f64; 2]) -> Option<(Mueller, Mueller, Mueller)> {
        if !self.transmits {
            return None;
        }
        let (bd, bu) = (self.down.mueller(g[0]), self.up.mueller(g[1]));
        let rb = self.inner.reflection_mueller();
        let s = orders_with(&bd, &bu, &rb, &self.entry.transmission_mueller())?;
        Some((bd, bu, s))
    }

    /// The transmission's Mueller matrix, incident slab frame → the same frame, with cross
    /// coherences `g` = [γ of the first pass, γ of the reflected pass] (all internal reflections).
    pub fn transmission_mueller(&self, g: [f64; 2]) -> Mueller {
        match self.orders(g) {
            Some((bd, _, s)) => transmission_with(&bd, &s, &self.inner.transmission_mueller()),
            None => Mueller::ZERO,
        }
    }

    /// The reflection's Mueller matrix, incident slab frame → reflected slab frame (the s/p frames of
    /// [`crate::Frame::sp_frames`] away from normal incidence), with cross coherences `g`.
    pub fn reflection_mueller(&self, g: [f64; 2]) -> Mueller {
        let faces = FaceMuellers::of(&self.entry, &self.inner);
        match self.orders(g) {
            Some((bd, bu, s)) => reflection_with(&faces, &bd, &bu, &s),
            None => faces.top,
        }
    }
}

#[cfg(test)]
#[path = "birefringent_slab_tests.rs"]
mod tests;

#[cfg(test)]
#[path = "birefringent_slab_stokes_tests.rs"]
mod stokes_tests;

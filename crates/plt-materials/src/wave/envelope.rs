//! The maximally incoherent envelope (plt-spec §4, Eq. 31) of a rough surface made of Gaussian
//! components ([`plt_beam::RoughSurface`]: one for `psd = gaussian`, a gamma mixture for
//! `kcorrelation`), on one side of the interface.
//!
//! Component i is an isotropic Gaussian over r̂⊥ about the mirror/Snell centre c with standard
//! deviation sᵢ = √wᵢ / k_out, wᵢ = 1/σ²_min + 1/σ²_s,i; its weight is q_i²/q². The envelope lobe is the
//! mixture renormalised over the propagating disk as a whole: Σ wᵢ N(r̂⊥ − c; sᵢ²) / Σ wᵢ massᵢ (masses
//! from the process-wide [`isotropic_disk_mass`] table). It is sampled exactly that way: a component
//! with probability ∝ wᵢ massᵢ, then plt-beam's square-truncated sampler of that component, so the pdf
//! is Σ Pᵢ pdfᵢ (each pdfᵢ a sub-probability density, failed samples count as zero). For one component
//! all of this is the Gaussian surface's own envelope and sampler.
//!
//! Within a component, three quarters of the samples come from a [`ScaleMixture`] of widths between
//! the component's coherent limit and its envelope, two thirds of those at the limit itself (that
//! module's doc: the full lobe of coherent light is far narrower than the envelope), so
//! pdfᵢ = ¼ envelopeᵢ + ¾ mixtureᵢ wherever the mixture has a range. Only sampling changes;
//! [`Envelope::density`], the envelope's value, does not.

use super::disk_table::isotropic_disk_mass;
use super::gaussian::ReflectanceTable;
use super::scale_mixture::{ScaleMixture, MIXTURE_SHARE};
use glam::{DVec2, DVec3};
use plt_beam::{DirectionSample, EnvelopeSampler, RoughSurface};
use std::f64::consts::TAU;

/// The envelope of `surface` for outgoing wavenumber `k_out` about `centre` (r̂⊥).
#[derive(Clone, Copy, Debug)]
pub struct Envelope<'a> {
    pub surface: &'a RoughSurface,
    pub sigma2_min_m2: f64,
    pub k_out: f64,
    pub centre: DVec2,
}

/// The isotropic 2D normal density of standard deviation `std` at offset `d`.
pub(super) fn gaussian_2d(d: DVec2, std: f64) -> f64 {
    let v = std * std;
    (-0.5 * d.length_squared() / v).exp() / (TAU * v)
}

impl Envelope<'_> {
    /// (weight, standard deviation in r̂⊥) per component.
    fn parts(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.surface.weighted().map(|(w, g)| {
            (
                w,
                g.envelope_w(self.sigma2_min_m2).sqrt() / self.k_out.max(1e-300),
            )
        })
    }

    /// Σ wᵢ massᵢ: the mixture's mass over the propagating disk.
    pub fn mass(&self) -> f64 {
        let m = self.centre.length();
        self.parts()
            .map(|(w, s)| w * isotropic_disk_mass(m, s))
            .sum()
    }

    /// The lobe density over r̂⊥, renormalised over the disk (0 outside it or without mass).
    pub fn density(&self, r_perp: DVec2) -> f64 {
        if r_perp.length_squared() > 1.0 {
            return 0.0;
        }
        let mass = self.mass();
        if !(mass > 0.0) {
            return 0.0;
        }
        let d = r_perp - self.centre;
        let num: f64 = self.parts().map(|(w, s)| w * gaussian_2d(d, s)).sum();
        let v = num / mass;
        if v.is_finite() {
            v
        } else {
            0.0
        }
    }

    fn sampler(&self, std: f64, transmitted: bool) -> EnvelopeSampler {
        EnvelopeSampler::new(self.centre, std, transmitted)
    }

    /// (weight, envelope standard deviation, scale mixture) per component: the mixture spans the
    /// per-axis variances from the coherent limit 1/(σs² k²) to the envelope's.
    fn proposal_parts(
        &self,
        transmitted: bool,
    ) -> impl Iterator<Item = (f64, f64, Option<ScaleMixture>)> + '_ {
        let k2 = (self.k_out * self.k_out).max(1e-300);
        self.surface.weighted().map(move |(w, g)| {
            let w_env = g.envelope_w(self.sigma2_min_m2);
            let coherent = 1.0 / (g.sigma_s2_m2.max(1e-300) * k2);
            let mix = ScaleMixture::new(self.centre, coherent, w_env / k2, transmitted);
            (w, w_env.sqrt() / self.k_out.max(1e-300), mix)
        })
    }

    /// Samples a direction (matter frame; z < 0 when `transmitted`): the component from `u_pick`, and
    /// from what is left of it the envelope or the scale mixture (and the mixture's width); the
    /// direction from `u2`. The returned pdf is [`Self::pdf`]'s.
    pub fn sample(&self, u_pick: f64, u2: DVec2, transmitted: bool) -> Option<DirectionSample> {
        let m = self.centre.length();
        let mass = self.mass();
        if !(mass > 0.0) {
            return None;
        }
        let mut acc = 0.0;
        let mut chosen = None;
        for (w, s, mix) in self.proposal_parts(transmitted) {
            let p = w * isotropic_disk_mass(m, s) / mass;
            chosen = Some((s, mix, ((u_pick - acc) / p).clamp(0.0, 1.0)));
            acc += p;
            if u_pick < acc {
                break;
            }
        }
        let (s, mix, u) = chosen?;
        let ds = match mix {
            Some(mix) if u >= 1.0 - MIXTURE_SHARE => {
                mix.sample((u - (1.0 - MIXTURE_SHARE)) / MIXTURE_SHARE, u2)?
            }
            _ => self.sampler(s, transmitted).sample(u2)?,
        };
        let pdf = self.pdf(ds.dir, transmitted);
        (pdf > 0.0).then_some(DirectionSample { dir: ds.dir, pdf })
    }

    /// pdf in solid angle of [`Self::sample`]: Σ Pᵢ pdfᵢ, pdfᵢ = (1 − share) envelopeᵢ + share
    /// mixtureᵢ (envelopeᵢ alone where the mixture has no range).
    pub fn pdf(&self, dir: DVec3, transmitted: bool) -> f64 {
        let m = self.centre.length();
        let mass = self.mass();
        if !(mass > 0.0) {
            return 0.0;
        }
        let p: f64 = self
            .proposal_parts(transmitted)
            .map(|(w, s, mix)| {
                let env = self.sampler(s, transmitted).pdf(dir);
                let own = match mix {
                    Some(mix) => (1.0 - MIXTURE_SHARE) * env + MIXTURE_SHARE * mix.pdf(dir),
                    None => env,
                };
                w * isotropic_disk_mass(m, s) / mass * own
            })
            .sum();
        if p.is_finite() {
            p
        } else {
            0.0
        }
    }
}

/// ρ_R of a mixture of isotropic lobes (weights, standard deviations in r̂⊥ about the mirror direction
/// at distance `m` = |ŝ⊥| from the disk centre): Σ wᵢ massᵢ ρ(cos, sᵢ) / Σ wᵢ massᵢ.
pub fn mixture_reflectance(
    table: &ReflectanceTable,
    cos: f64,
    m: f64,
    parts: impl Iterator<Item = (f64, f64)>,
) -> f64 {
    let mut parts = parts.peekable();
    let first = parts.next();
    if parts.peek().is_none() {
        // One lobe: its own disk mass cancels (and is costly for narrow lobes near the rim).
        return first.map_or(table.lookup(cos, 1e-3), |(_, s)| table.lookup(cos, s));
    }
    let (mut num, mut den) = (0.0, 0.0);
    for (w, s) in first.into_iter().chain(parts) {
        let wm = w * isotropic_disk_mass(m, s);
        num += wm * table.lookup(cos, s);
        den += wm;
    }
    if den > 0.0 {
        (num / den).clamp(0.0, 1.0)
    } else {
        table.lookup(cos, 1e-3)
    }
}

impl Envelope<'_> {
    /// ρ_R of this envelope (a reflection-side envelope, `centre` = −ŝ⊥).
    pub fn reflectance(&self, table: &ReflectanceTable, cos: f64) -> f64 {
        mixture_reflectance(table, cos, self.centre.length(), self.parts())
    }
}

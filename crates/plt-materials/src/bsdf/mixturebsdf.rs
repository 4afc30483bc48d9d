//! `mixturebsdf`: a weighted sum of BSDFs, Mitsuba 0.6's `MixtureBSDF`.
//!
//! `f = Σ wᵢ fᵢ` with the `weights` as given (a sum below 1 absorbs the rest; above 1 is scaled
//! down to 1 with a warning unless `ensureEnergyConservation` is false); component `i` is
//! sampled with probability `wᵢ / Σ w`.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `weights` | string | required | comma/space separated non-negative weights, one per nested BSDF |
//! | (nested) | bsdf | ≥ 1 | the components, in order |
//!
//! ```xml
//! <bsdf type="mixturebsdf">
//!     <string name="weights" value="0.7, 0.3"/>
//!     <bsdf type="diffuse"/>
//!     <bsdf type="roughconductor"/>
//! </bsdf>
//! ```

use super::{build_bsdf, mix, Bsdf, BsdfContext, BsdfFlags, BsdfModel, BsdfSample};
use crate::BuildCache;
use glam::{Vec2, Vec3};
use plt_spectrum::SampledSpectrum;
use plt_xml::{Error, Object, ObjectKind, Result};

#[derive(Clone, Debug)]
pub struct Mixture {
    pub parts: Vec<Bsdf>,
    /// Evaluation weights wᵢ.
    pub weights: Vec<f32>,
    /// Sampling probabilities wᵢ / Σ w.
    pub probs: Vec<f32>,
}

impl BsdfModel for Mixture {
    fn eval<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> SampledSpectrum<N> {
        mix::eval(&self.parts, |i| self.weights[i], wi, wo, ctx)
    }

    fn sample<const N: usize>(
        &self,
        wi: Vec3,
        u: f32,
        u2: Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        let (w, p) = (&self.weights, &self.probs);
        mix::sample(&self.parts, |i| w[i], |i| p[i], wi, u, u2, ctx)
    }

    fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
        mix::pdf(&self.parts, |i| self.probs[i], wi, wo, ctx)
    }

    fn flags(&self) -> BsdfFlags {
        self.parts
            .iter()
            .fold(BsdfFlags::NONE, |f, b| f | b.flags())
    }

    fn is_lossless(&self) -> bool {
        let sum: f32 = self.weights.iter().sum();
        (sum - 1.0).abs() < 1e-6 && self.parts.iter().all(Bsdf::is_lossless)
    }
}

/// Builds a `mixturebsdf`.
pub fn build(obj: &Object, cache: &mut BuildCache) -> Result<Bsdf> {
    let props = &obj.props;
    let loc = props
        .get("weights")
        .map(|p| p.location.clone())
        .unwrap_or_else(|| obj.location.clone());
    let text = props.string_required("weights")?;
    let mut weights = Vec::new();
    for tok in text
        .split([',', ' ', ';', '\t', '\n'])
        .filter(|t| !t.is_empty())
    {
        let w: f32 = tok.parse().map_err(|_| {
            Error::at(
                &loc,
                format!("mixturebsdf: cannot parse the weight \"{tok}\""),
            )
        })?;
        if !(w >= 0.0 && w.is_finite()) {
            return Err(Error::at(
                &loc,
                format!("mixturebsdf: weights must be non-negative numbers, got {tok}"),
            ));
        }
        weights.push(w);
    }
    let nested = props.objects(ObjectKind::Bsdf);
    if nested.len() != weights.len() || nested.is_empty() {
        return Err(Error::at(
            &obj.location,
            format!(
                "mixturebsdf: {} nested BSDFs but {} weights",
                nested.len(),
                weights.len()
            ),
        ));
    }
    let sum: f32 = weights.iter().sum();
    if !(sum > 0.0) {
        return Err(Error::at(
            &loc,
            "mixturebsdf: the weights must not all be zero",
        ));
    }
    if sum > 1.0 && props.bool("ensureEnergyConservation", true)? {
        cache.warn(format!(
            "{}: mixturebsdf: the weights sum to {sum} > 1 and are scaled to sum to 1 (set \
             ensureEnergyConservation to false to keep them)",
            obj.location
        ));
        for w in &mut weights {
            *w /= sum;
        }
    }
    let total: f32 = weights.iter().sum();
    let probs = weights.iter().map(|w| w / total).collect();
    let parts = nested
        .iter()
        .map(|o| build_bsdf(o, cache))
        .collect::<Result<Vec<_>>>()?;
    Ok(Bsdf::Mixture(Mixture {
        parts,
        weights,
        probs,
    }))
}

#[cfg(test)]
mod tests {
    use super::super::diffuse::Diffuse;
    use super::super::roughconductor::tests::mirror_metal;
    use super::super::test_extra::*;
    use super::super::test_util::*;
    use super::*;
    use crate::microfacet::MicrofacetType;

    #[test]
    fn mixture_of_diffuse_and_metal() {
        let d = Bsdf::Diffuse(Diffuse {
            reflectance: constant(0.8),
        });
        let m = mirror_metal(MicrofacetType::Ggx, 0.2, 0.2, true);
        let b = Bsdf::Mixture(Mixture {
            parts: vec![d, m],
            weights: vec![0.3, 0.5],
            probs: vec![0.375, 0.625],
        });
        for wi in [Vec3::new(0.1, 0.2, 0.97), Vec3::new(0.7, 0.0, 0.71)] {
            let wi = wi.normalize();
            chi2_check(&b, wi);
            sample_matches_eval(&b, wi);
        }
        // albedo = Σ wᵢ albedoᵢ
        let (a, se) = albedo_se(&b, Vec3::Z);
        let Bsdf::Mixture(mix) = &b else {
            unreachable!()
        };
        let (a0, s0) = albedo_se(&mix.parts[0], Vec3::Z);
        let (a1, s1) = albedo_se(&mix.parts[1], Vec3::Z);
        let want = 0.3 * a0 + 0.5 * a1;
        let tol = 4.0 * (se * se + 0.09 * s0 * s0 + 0.25 * s1 * s1).sqrt();
        assert!((a - want).abs() < tol, "{a} vs {want}");
        assert!(!b.is_lossless());
        no_nan_at_grazing(&b);
    }
}

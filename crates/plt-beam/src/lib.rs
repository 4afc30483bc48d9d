//! plt-beam — the coherence-beam mathematics of physical light transport (issue 4).
//!
//! Pure `f64` mathematics, no rendering dependencies, implementing `shared/design/plt-spec.md`
//! (Steinberg, Sen, Yan 2022, "Towards Practical Physical-Optics Rendering"; equation numbers are
//! the paper's; where the paper and the spec disagree this crate follows the spec).
//! SI units throughout: metres, radians, vacuum wavelength `lambda_m`, wavenumber k = 2π/λ in rad/m.
//!
//! One concept per module:
//! - [`frame`]: reference frames and the signed rotation angle between them (Eq. 58);
//! - [`stokes`]: Stokes vectors, the coherency matrix (Eq. 8), named states (Eq. 4), DoP (Eq. 39);
//! - [`jones`]: Jones matrices and their Mueller matrices via the coherency formalism;
//! - [`mueller`]: Mueller matrices, frame rotation T (Eq. 59), polariser, retarder, depolariser,
//!   the non-depolarising decomposition (App. D, Eqs. 51–54, as corrected in spec §5);
//! - [`fresnel`]: complex Fresnel coefficients and their Mueller forms in the s/p frame (Eq. 29, x̂ = s);
//! - [`fresnel_real`]: the unpolarised reflectance in closed real form (the classical BSDFs' fast path);
//! - [`beam`]: the generalised radiance with Gaussian coherence (Definition 3.1, Eqs. 11–12, 25, App. A);
//! - [`shape_matrix`]: scattered coherence shape matrices (Eqs. 18–20, spec §5);
//! - [`psd`]: surface power spectral densities (Gaussian Eq. 27; K-correlation/ABC);
//! - [`rough_surface`]: any PSD as Gaussian components (the K-correlation as a gamma scale mixture);
//! - [`diffraction`]: the Gaussian-surface diffraction operator (Eq. 28 with spec §4), lobe, α (Davies),
//!   the maximally-incoherent envelope (Eq. 31), grating efficiencies;
//! - [`sampling`]: the envelope truncated to the propagating disk and its pdf in solid angle;
//! - [`disk`]: Gaussian masses over the propagating disk, Gauss–Legendre quadrature;
//! - [`disk_flux`]: the boundary (flux) form of those masses, for broad lobes;
//! - [`fast_exp`]: the vectorisable e^(−x), 1 − e^(−x) of their inner loops;
//! - [`birefringent_slab`]: a uniaxial thin slab, o/e routes, retardance, walk-off, partial coherence;
//! - [`thin_film`]: a film on a substrate, all internal reflections, partially coherent (Airy at γ = 1);
//! - [`special`]: thin wrappers over crate special functions (libm erf/erfc, puruspe erf⁻¹, J_n).
//!
//! Hot-path functions allocate nothing. No function panics on finite input; non-finite results are
//! guarded (see each function's doc), and the tests sweep the extremes of issue 4.

// `!(x > 0.0)` is used deliberately throughout: it is true for NaN, which is how bad input is rejected.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod beam;
pub mod birefringent_slab;
pub mod decorrelation;
pub mod diffraction;
pub mod disk;
pub mod disk_flux;
pub mod disk_flux_line;
pub mod fast_exp;
pub mod fast_trig;
pub mod frame;
pub mod fresnel;
pub mod fresnel_real;
pub mod jones;
pub mod mueller;
mod mueller_forms;
pub mod psd;
pub mod rough_surface;
pub mod sampling;
pub mod shape_matrix;
pub mod special;
pub mod stokes;
pub mod thin_film;
pub mod two_route;

pub use beam::{Beam, Component, FrameChange};
pub use diffraction::{GaussianSurface, LobeGeometry};
pub use disk::DiskGaussian;
pub use frame::Frame;
pub use fresnel::Fresnel;
pub use jones::Jones;
pub use mueller::{Decomposition, Mueller};
pub use rough_surface::{PsdKind, RoughSurface};
pub use sampling::{DirectionSample, EnvelopeSampler, EnvelopeWidth, NormalisedEnvelope};
pub use shape_matrix::{scatter_from_pbsdf, ScatteredShapes};
pub use stokes::{FramedStokes, Stokes};

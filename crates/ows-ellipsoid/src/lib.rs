//! The object wrench space (OWS, eq. 6.4), the mass wrench space (MWS, eq. 6.5), the
//! OWS-enclosing ellipsoid of §6.4.2 and the quality Q_BF of eq. (6.6) measured
//! against it, plus the exact Q_BF over a sampled OWS as the reference.
//!
//! ```
//! use grasp::{Contact, Friction, Grasp};
//! use ows_ellipsoid::{ObjectWrenchSpace, OwsConfig, OwsEllipsoid};
//! use rand::SeedableRng;
//! let cube = object::primitives::cube().mesh;
//! let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
//! let ows = ObjectWrenchSpace::sample(&cube, &OwsConfig { samples: 500, ..OwsConfig::default() }, &mut rng)?;
//! let ellipsoid = OwsEllipsoid::new(&ows, None)?;
//! // Every OWS sample is inside the ellipsoid.
//! assert!(ows.wrenches().iter().all(|w| ellipsoid.level(w) <= 1.0 + 1e-9));
//! # Ok::<(), ows_ellipsoid::Error>(())
//! ```

mod ellipsoid;
mod mvee;
mod ows;

pub use ellipsoid::{MAX_AXIS_RATIO, OwsEllipsoid, OwsEvaluator, SampledOws, ows_quality};
pub use mvee::{Ellipsoid3, MveeConfig, mvee};
pub use ows::{MAX_SAMPLES, MassWrenchSpace, ObjectWrenchSpace, OwsConfig};

/// The errors of OWS computations.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// No samples to enclose.
    #[error("the wrench space has no samples")]
    NoSamples,
    /// More surface samples than [`MAX_SAMPLES`].
    #[error("{samples} OWS samples asked for; at most {max} (10⁶ take 0.2 GB)", max = ows::MAX_SAMPLES)]
    TooManySamples { samples: usize },
    /// A sample was NaN or infinite.
    #[error("a sample is not finite: {value:?}")]
    NonFiniteSample { value: [f64; 3] },
    /// The floor semi-axis must be positive.
    #[error("the floor semi-axis must be positive and finite, got {value}")]
    FloorSemiAxis { value: f64 },
    /// An [`MveeConfig`] tolerance out of range: the tolerance must be positive and
    /// finite, the rank tolerance in [0, 1).
    #[error(
        "the ellipsoid's {what} is {value}, out of range (the tolerance must be positive and finite, the rank \
         tolerance in [0, 1))"
    )]
    MveeSetting { what: &'static str, value: f64 },
    /// Khachiyan's iteration stopped at [`MveeConfig::max_iterations`] with a point
    /// still beyond the current ellipsoid's level by more than the tolerance.
    #[error(
        "the minimum-volume ellipsoid did not converge in {iterations} iterations: a point is {beyond:.3e} beyond \
         the level, above the tolerance (raise `MveeConfig::max_iterations`)"
    )]
    EllipsoidNotConverged { iterations: usize, beyond: f64 },
    /// The ellipsoid computation met a singular matrix.
    #[error("the enclosing ellipsoid is degenerate")]
    Degenerate,
    /// The mesh has no area to sample.
    #[error("the mesh has no surface area to sample")]
    NoArea,
    /// A mass wrench space parameter is invalid.
    #[error("{what} must be positive and finite, got {value}")]
    MassParameter { what: &'static str, value: f64 },
    /// The mesh is not a closed solid, so it has no volume or centre of mass.
    #[error("the mesh is not a closed solid ({reason}); the mass wrench space needs its volume")]
    NotSolid { reason: String },
    /// The ellipsoid's longest and shortest semi-axes are too far apart for the mapped
    /// measure to resolve both: its support sums lose the short axes' digits.
    #[error(
        "the ellipsoid's semi-axes are {ratio:.3e} apart, beyond {max:e}: the measure cannot resolve forces and \
         torques together (a gravity weight far above the unit disturbance?)",
        max = ellipsoid::MAX_AXIS_RATIO
    )]
    AxisRatio { ratio: f64 },
    /// A grasp or core value was invalid.
    #[error(transparent)]
    Grasp(#[from] grasp::Error),
    /// The quality computation failed.
    #[error(transparent)]
    Wrench(#[from] wrench::Error),
    /// The hull of the samples failed.
    #[error("hull of the OWS samples: {0}")]
    Hull(#[from] hull::HullError),
}

#[cfg(test)]
mod tests;

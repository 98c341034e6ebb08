//! The one error type of the crate.

use granular_core::ParameterError;
use thiserror::Error;

/// Why a growth model could not be built or run. Every message names the bad value.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum AggregationError {
    /// A parameter failed validation (particle count, radius, sticking probability, η, …).
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// The requested combination of rules does not exist.
    #[error("{what} is not supported: {why}")]
    Unsupported {
        /// The rule or option asked for.
        what: &'static str,
        /// Why it cannot be honoured.
        why: String,
    },
    /// The substrate cannot hold the growth asked for.
    #[error("impossible substrate: {what}")]
    Substrate {
        /// What is wrong, with the values.
        what: String,
    },
    /// A fixed lattice is too small for the number of sites asked for.
    #[error("lattice too small: {what}")]
    LatticeTooSmall {
        /// What is wrong, with the values.
        what: String,
    },
    /// An iterative solve stopped short of its tolerance (its residual and iteration count
    /// named); the growth it served is abandoned rather than continued on a wrong field.
    #[error("not converged: {what}")]
    NotConverged {
        /// What did not converge, with the residual reached and the one asked for.
        what: String,
    },
    /// A paused growth that this model cannot continue (another model's, or already past
    /// the count asked for).
    #[error("cannot resume: {what}")]
    Resume {
        /// What does not match, with the values.
        what: String,
    },
    /// The cluster outgrew what the grids or the index types can address.
    #[error("cluster too large: {what}")]
    TooLarge {
        /// What limit was reached, with the values.
        what: String,
    },
}

/// Checks a sticking probability p ∈ (0, 1].
///
/// # Errors
/// [`ParameterError::OutOfRange`] naming the value.
pub(crate) fn sticking_probability(p: f64) -> Result<f64, AggregationError> {
    if p.is_finite() && p > 0.0 && p <= 1.0 {
        Ok(p)
    } else {
        Err(ParameterError::OutOfRange {
            name: "sticking probability",
            value: p,
            range: "(0, 1]",
        }
        .into())
    }
}

/// Checks that an origin is finite.
///
/// # Errors
/// [`ParameterError::NotFinite`] naming the origin.
pub(crate) fn finite_origin<V: granular_core::Vector>(origin: V) -> Result<V, AggregationError> {
    if origin.is_finite() {
        Ok(origin)
    } else {
        Err(ParameterError::NotFinite {
            name: "origin",
            value: origin.length(),
        }
        .into())
    }
}

/// Checks a particle count n ≥ 1 that fits the `u32` parent indices.
///
/// # Errors
/// [`ParameterError::TooFew`] for n = 0, [`AggregationError::TooLarge`] beyond `u32`.
pub(crate) fn particle_count(n: usize) -> Result<usize, AggregationError> {
    if n == 0 {
        return Err(ParameterError::TooFew {
            name: "particles",
            value: n,
            min: 1,
        }
        .into());
    }
    if n >= u32::MAX as usize {
        return Err(AggregationError::TooLarge {
            what: format!(
                "{n} particles do not fit 32-bit parent indices (at most {})",
                u32::MAX - 1
            ),
        });
    }
    Ok(n)
}

//! What can go wrong in a soft-potential simulation.

use granular_core::ParameterError;
use granular_scene::{BackwardsInTime, SceneError, UnknownPair};
use thiserror::Error;

/// Errors of granular-soft. Every message names the offending value.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum SoftError {
    /// A parameter failed validation (k ≤ 0, γ < 0, e outside (0, 1], μ_d > μ_s, NaN…).
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// A per-pair law names a material pair the scene does not have.
    #[error(transparent)]
    UnknownPair(#[from] UnknownPair),
    /// The scene is unusable (wraps a scene error).
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The time step exceeds the limit of the stiffest contact, found at the build or at a
    /// list rebuild: t_c/5 for head-on contacts at the current approach speeds, and for each
    /// spring of each touching contact the smaller of t_c/5 and half its stability limit. The
    /// engine stands at the last good step.
    #[error("time step {dt} exceeds {limit}, the limit set by {what}")]
    TimeStepTooLarge {
        /// The step.
        dt: f64,
        /// The largest allowed step.
        limit: f64,
        /// The contact and spring that set the limit, with its values.
        what: String,
    },
    /// During a run an overlap grew beyond the allowed fraction of the smaller radius: the
    /// contact is too soft for the impact speeds, or the step too large. The engine stands
    /// at the last good step (the one before), and a retry fails alike.
    #[error(
        "overlap {overlap} between {what} at t = {time} exceeds {fraction} × radius {radius}: contact too soft or time step too large"
    )]
    OverlapTooLarge {
        /// Which contact ("particles 3 and 7", "particle 2 and wall 0").
        what: String,
        /// The overlap.
        overlap: f64,
        /// The smaller radius of the two.
        radius: f64,
        /// The allowed fraction.
        fraction: f64,
        /// When it happened.
        time: f64,
    },
    /// A periodic box is too short for the neighbour search (fewer than three cells).
    #[error(
        "periodic axis {axis} has length {length}, less than 3 × the neighbour cut-off {cutoff}"
    )]
    PeriodicBoxTooSmall {
        /// The axis.
        axis: usize,
        /// Its length.
        length: f64,
        /// Largest contact distance plus the skin.
        cutoff: f64,
    },
    /// More particles or list entries than the engine's 32-bit indices can number.
    #[error("{count} {what} exceed the {limit} that 32-bit indices can number")]
    TooMany {
        /// What was counted ("particles", "Verlet-list entries", "wall-list entries").
        what: &'static str,
        /// How many there are.
        count: usize,
        /// The most there may be, u32::MAX.
        limit: usize,
    },
    /// A particle to insert overlaps a particle or a wall (or touches it: the gap must be
    /// positive). The engine is unchanged.
    #[error("particle {index} of the insertion overlaps {with}: surface gap {gap}")]
    InsertionOverlap {
        /// Its position in the batch.
        index: usize,
        /// What it overlaps ("particle 7", "wall 2").
        with: String,
        /// The surface gap (≤ 0).
        gap: f64,
    },
    /// The engine cannot take a new particle: its material has no law in the engine, or the
    /// integrator keeps state it cannot extend. The engine is unchanged.
    #[error("cannot insert particles: {reason}")]
    CannotInsert {
        /// Why.
        reason: String,
    },
    /// `advance_to` a time in the past or not finite.
    #[error(transparent)]
    BackwardsInTime(#[from] BackwardsInTime),
    /// A state column (position, velocity, angular velocity, force or torque) became
    /// non-finite: a law returned NaN, or a run with the overlap check disabled diverged. The
    /// engine stands at the last good step.
    #[error("the {quantity} of particle {index} became non-finite at t = {time}")]
    NonFinite {
        /// The particle (the scene's numbering).
        index: usize,
        /// Which column: "position", "velocity", "angular velocity", "force" or "torque".
        quantity: &'static str,
        /// When.
        time: f64,
    },
}

/// Refuses `count` items numbered by u32 indices (and counted by u32 offsets) beyond u32::MAX.
pub(crate) fn fits_u32(count: usize, what: &'static str) -> Result<(), SoftError> {
    let limit = u32::MAX as usize;
    if count > limit {
        Err(SoftError::TooMany { what, count, limit })
    } else {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_beyond_u32_are_refused_by_name() {
        let limit = u32::MAX as usize;
        assert!(fits_u32(limit, "particles").is_ok());
        let e = fits_u32(limit + 1, "Verlet-list entries").unwrap_err();
        assert!(matches!(e, SoftError::TooMany { count, .. } if count == limit + 1));
        let msg = e.to_string();
        assert!(msg.contains("4294967296 Verlet-list entries"), "{msg}");
    }
}

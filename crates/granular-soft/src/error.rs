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
    /// The time step exceeds the stability limit t_c / 5 of the stiffest contact.
    #[error(
        "time step {dt} exceeds t_c/5 = {limit} (contact time t_c = {contact_time} of the stiffest contact)"
    )]
    TimeStepTooLarge {
        /// The requested step.
        dt: f64,
        /// The contact time t_c of the stiffest, lightest contact.
        contact_time: f64,
        /// The largest allowed step, t_c / 5.
        limit: f64,
    },
    /// During a run an overlap grew beyond the allowed fraction of the smaller radius: the
    /// contact is too soft for the impact speeds, or the step too large. The state is left
    /// at the last step, which is finite.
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
    /// `advance_to` a time in the past or not finite.
    #[error(transparent)]
    BackwardsInTime(#[from] BackwardsInTime),
    /// A state became non-finite (should not happen: the overlap check fires first).
    #[error("the state of particle {index} became non-finite at t = {time}")]
    NonFinite {
        /// The particle.
        index: usize,
        /// When.
        time: f64,
    },
}

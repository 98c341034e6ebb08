//! The one error type of the crate.

use granular_core::ParameterError;
use granular_scene::BackwardsInTime;
use thiserror::Error;

/// What can go wrong building or running a contact-dynamics engine. Each message names the
/// bad value, particle or pair.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ContactError {
    /// A parameter failed validation (restitution outside [0, 1], μ < 0, θ outside [½, 1],
    /// a time step or tolerance that is not positive, …).
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// Two particles overlap at the start by more than the tolerance: rigid bodies cannot
    /// interpenetrate, so the state has no meaning.
    #[error("particles {i} and {j} overlap by {overlap} (tolerance {tolerance})")]
    Overlap {
        /// Lower index of the pair.
        i: usize,
        /// Higher index of the pair.
        j: usize,
        /// Overlap a_i + a_j − |r_i − r_j|.
        overlap: f64,
        /// The allowed overlap.
        tolerance: f64,
    },
    /// A particle penetrates a wall at the start by more than the tolerance.
    #[error("particle {particle} penetrates wall {wall} by {depth} (tolerance {tolerance})")]
    WallOverlap {
        /// The particle.
        particle: usize,
        /// The wall's index in the scene.
        wall: usize,
        /// Penetration depth.
        depth: f64,
        /// The allowed penetration.
        tolerance: f64,
    },
    /// A particle's state is not finite.
    #[error("particle {index}: {what} is not finite ({value})")]
    NotFinite {
        /// The particle.
        index: usize,
        /// `"position"`, `"velocity"` or `"angular velocity"`.
        what: &'static str,
        /// The offending value, formatted.
        value: String,
    },
    /// The solver stopped at its iteration cap above the tolerance, and the settings ask for
    /// that to be an error.
    #[error(
        "contact solver did not converge in the step ending at t = {time}: residual {residual} \
         after {iterations} iterations (tolerance {tolerance})"
    )]
    NotConverged {
        /// End time of the step.
        time: f64,
        /// Iterations done.
        iterations: usize,
        /// Residual reached.
        residual: f64,
        /// The tolerance asked for.
        tolerance: f64,
    },
    /// The solver met the residual tolerance but stopped at its iteration cap with a predicted
    /// end-of-step penetration above the penetration tolerance, and the settings ask for that
    /// to be an error.
    #[error(
        "contact solver left a predicted penetration of {penetration} in the step ending at \
         t = {time} after {iterations} iterations (penetration tolerance {tolerance})"
    )]
    TooDeep {
        /// End time of the step.
        time: f64,
        /// Iterations done.
        iterations: usize,
        /// Deepest predicted overlap (a length).
        penetration: f64,
        /// The penetration tolerance asked for.
        tolerance: f64,
    },
    /// The solve produced a non-finite residual (an impulse overflowed).
    #[error("contact solver diverged in the step ending at t = {time}: residual {residual}")]
    Diverged {
        /// End time of the step.
        time: f64,
        /// The residual.
        residual: f64,
    },
    /// A periodic axis is shorter than twice the search reach (the largest centre distance
    /// of a candidate pair, 2 a_max + alert distance): a pair could then touch through two
    /// images at once.
    #[error(
        "periodic axis {axis} has length {length}, less than twice the pair search reach \
         {reach} (2 × largest radius + alert distance)"
    )]
    PeriodicBoxTooSmall {
        /// The axis (0 = x).
        axis: usize,
        /// Its length.
        length: f64,
        /// The search reach of the step.
        reach: f64,
    },
    /// A wall of the scene turns (a drum with Ω ≠ 0): contact dynamics models only
    /// translating walls.
    #[error("wall {wall} turns; contact dynamics models only translating walls")]
    RotatingWall {
        /// The scene's index of the wall.
        wall: usize,
    },
    /// The scene uses something this engine does not model.
    #[error("not supported by contact dynamics: {0}")]
    Unsupported(&'static str),
    /// A local problem whose sizes or values are inconsistent (naming the first).
    #[error("invalid local problem: {0}")]
    InvalidProblem(String),
    /// An FCLIB file that cannot be written or read.
    #[error("FCLIB file {file}, dataset {dataset}: {reason}")]
    Fclib {
        /// The file.
        file: String,
        /// The HDF5 dataset or group.
        dataset: String,
        /// What went wrong.
        reason: String,
    },
    /// Time would run backwards.
    #[error(transparent)]
    Backwards(#[from] BackwardsInTime),
}

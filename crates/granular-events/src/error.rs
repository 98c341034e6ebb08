//! The one error type of the crate.

use granular_collision::CollisionError;
use granular_core::ParameterError;
use granular_scene::BackwardsInTime;
use thiserror::Error;

/// What can go wrong building or running an event-driven simulation. Each message names the
/// bad value, particle or pair.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum EventsError {
    /// A parameter failed validation (detector thresholds, TC duration, speeds…).
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// A collision law refused a collision (it names the quantity).
    #[error(transparent)]
    Collision(#[from] CollisionError),
    /// `advance_to` a time before the engine's time, or not finite.
    #[error(transparent)]
    BackwardsInTime(#[from] BackwardsInTime),
    /// Two particles overlap at the start: rigid particles never interpenetrate.
    #[error(
        "particles {i} and {j} overlap by {overlap} at the start (rigid particles may overlap by at most {tolerance})"
    )]
    Overlap {
        /// First particle.
        i: usize,
        /// Second particle.
        j: usize,
        /// a_i + a_j − |r_i − r_j|.
        overlap: f64,
        /// Allowed overlap.
        tolerance: f64,
    },
    /// A particle penetrates a wall at the start.
    #[error("particle {index} penetrates wall {wall} by {depth} at the start")]
    OutsideWall {
        /// Particle.
        index: usize,
        /// Wall.
        wall: usize,
        /// Penetration depth.
        depth: f64,
    },
    /// A particle's state is not finite.
    #[error("particle {index}: {what} is not finite")]
    NotFinite {
        /// Particle.
        index: usize,
        /// `"position"` or `"velocity"`.
        what: &'static str,
    },
    /// A table of laws per material pair does not cover a material the scene uses.
    #[error(
        "the {what} law table covers {materials} materials, but the scene uses material {material}"
    )]
    LawTable {
        /// `"particle–particle"` or `"particle–wall"`.
        what: &'static str,
        /// The material id without a law.
        material: granular_scene::MaterialId,
        /// Materials the table covers.
        materials: usize,
    },
    /// A wall of the scene turns (a drum with Ω ≠ 0): the event-driven engine models only
    /// translating walls.
    #[error("wall {wall} turns; the event-driven engine models only translating walls")]
    RotatingWall {
        /// The scene's index of the wall.
        wall: usize,
    },
    /// The scene uses something this engine does not simulate.
    #[error("unsupported scene: {0}")]
    Unsupported(String),
    /// The collapse detector saw infinitely many collisions in finite time coming.
    #[error(
        "inelastic collapse at t = {time}: particles {particles:?} after {collisions} collisions \
         ({reason}); choose a remedy (TC model, velocity threshold, velocity-dependent restitution, \
         resting contact) to continue"
    )]
    InelasticCollapse {
        /// The particles of the collision that tripped the detector.
        particles: Vec<usize>,
        /// Simulated time of detection.
        time: f64,
        /// Collisions (particle–particle and particle–wall) since the engine started.
        collisions: u64,
        /// Which criterion fired.
        reason: CollapseReason,
    },
    /// An earlier call stopped at this error; the engine refuses to run on (its
    /// predictions may be stale). The scene shows the state at the error.
    #[error("the engine stopped at an earlier error and runs no further: {0}")]
    Halted(Box<EventsError>),
    /// The resting-contact remedy was chosen, but the particle whose collapse the detector
    /// saw coming touches no fixed floor: it is collapsing onto other particles (the upper
    /// layers of a pile), which [`CollapsePolicy::Rest`](crate::CollapsePolicy::Rest)
    /// cannot rest on.
    #[error(
        "inelastic collapse of particle {particle} at t = {time} ({reason}) away from any fixed \
         floor (partner {partner:?}): resting contact rests particles on fixed floors only, not \
         on other particles; for piles use the TC model or a velocity threshold"
    )]
    CannotRest {
        /// The particle that could not be put to rest.
        particle: usize,
        /// Its partner in the collision that tripped the detector (`None`: a wall).
        partner: Option<usize>,
        /// Simulated time of detection.
        time: f64,
        /// Which criterion fired.
        reason: CollapseReason,
    },
}

/// The criterion of the collapse detector that fired.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum CollapseReason {
    /// A particle's inter-collision times shrank geometrically for the configured streak.
    Shrinking,
    /// A particle had more collisions than allowed in one time window.
    Window,
    /// A particle collided repeatedly with intervals below the resolution of f64 time.
    Roundoff,
    /// Simulated time stopped advancing over many events.
    Stalled,
}

impl core::fmt::Display for CollapseReason {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Self::Shrinking => "inter-collision times shrinking geometrically",
            Self::Window => "too many collisions in one window",
            Self::Roundoff => "inter-collision times below f64 resolution",
            Self::Stalled => "simulated time no longer advancing",
        })
    }
}

//! # granular-events
//!
//! Event-driven simulation of rigid disks and spheres: particles fly ballistically between
//! instantaneous binary collisions, handled one event at a time in time order.
//!
//! - [`EventDriven`]: the engine (an [`Engine`](granular_scene::Engine) of
//!   granular-scene), built by [`EventDriven::builder`] from a [`Scene`](granular_scene::Scene)
//!   and a collision law of granular-collision. Particle–particle collisions in free flight
//!   and under gravity, walls through their time-of-impact query (exact planes and boxes,
//!   parry shapes, vibrating plates), cell crossings, periodic images, Lees–Edwards
//!   (sliding-brick) boundaries for uniform shear flow, delayed states. A law per pair of
//!   the scene's materials ([`EngineBuilder::laws`], [`EventDriven::from_materials`]).
//!   Angular state exists only when the scene's spin model is
//!   [`Spinning`](granular_core::Spinning), which frictional laws require.
//! - [`calendar`]: the [`EventCalendar`] trait, [`TournamentTree`] (default) and
//!   [`LazyHeap`].
//! - [`CollapseDetector`] and [`CollapsePolicy`]: inelastic collapse is an error
//!   ([`EventsError::InelasticCollapse`]) unless a remedy is chosen: the TC model, a
//!   velocity threshold, velocity-dependent restitution (a law), resting contact. Laws
//!   that conserve energy cannot collapse: for them only the guard against a stalled
//!   clock runs, with no per-particle history.
//! - [`Stats`]: collisions, events, collision virial and its tensor (pressure tensor),
//!   dissipation, mean free time, speed; [`EventDriven::unwrapped_positions`] for the mean
//!   squared displacement.
//! - [`gas::periodic_gas`] and [`gas::lattice_gas`]: the hard-sphere gas in a periodic box,
//!   ready to run (random or lattice start).
//!
//! ```
//! use granular_events::{EventDriven, EventsError, CollapseReason};
//! use granular_collision::PerfectSlip;
//! use granular_core::Restitution;
//! use granular_scene::{Engine, ParticleInit, Scene, SceneWall, wall::Plane};
//! use glam::DVec2;
//!
//! // A ball of radius 0.1 dropped from height h = 1 (centre at 1.1) under g = 1, e = 0.5.
//! let (h, g, e) = (1.0, 1.0, 0.5);
//! let scene = Scene::<DVec2>::builder()
//!     .gravity(DVec2::new(0.0, -g))
//!     .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::Y)?))
//!     .particle(ParticleInit::new(DVec2::new(0.0, 1.1), 0.1))
//!     .build()?;
//! let mut engine = EventDriven::builder(scene, PerfectSlip::new(Restitution::new(e)?)).build()?;
//! // First bounce at √(2h/g), the second 2e√(2h/g) later.
//! engine.advance_to(2.0)?;
//! assert_eq!(engine.totals().wall_collisions, 1);
//! // Infinitely many bounces before t_tot = √(2h/g)(1+e)/(1−e) = 4.24: an error, not a hang.
//! let t_tot = (2.0 * h / g).sqrt() * (1.0 + e) / (1.0 - e);
//! match engine.advance_to(10.0) {
//!     Err(EventsError::InelasticCollapse { time, .. }) => assert!(time < t_tot),
//!     other => panic!("expected a collapse, got {other:?}"),
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod calendar;
mod cells;
pub mod collapse;
pub mod engine;
pub mod error;
pub mod gas;
pub mod stats;

pub use calendar::{EventCalendar, LazyHeap, TournamentTree};
pub use collapse::{CollapseDetector, CollapsePolicy};
pub use engine::{
    DEFAULT_RENUMBER_EVERY, EngineBuilder, Event, EventDriven, EventKind, START_TOLERANCE,
};
pub use error::{CollapseReason, EventsError};
pub use stats::Stats;

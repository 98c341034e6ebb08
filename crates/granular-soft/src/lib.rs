//! # granular-soft
//!
//! Soft-potential DEM: particles overlap slightly, feel a contact force of the overlap and
//! its rate, and are advanced with a fixed time step.
//!
//! - [`law`]: the [`ContactForce`] laws — linear spring–dashpot (tensile or clipped, with
//!   exact (e, t_c) mappings), Hertz, Hertz–Kuwabara–Kono, the Cundall–Strack tangential
//!   spring with static and dynamic Coulomb friction, and optional rolling resistance;
//! - [`integrator`]: velocity Verlet, symplectic Euler, Gear's fifth-order
//!   predictor–corrector behind one [`Integrator`] trait;
//! - a cell list + Verlet list with a skin (rebuilt when a particle has moved half the skin),
//!   in compressed rows with per-pair history only for laws that have it, and within it a
//!   near list of the pairs within a thinner skin, the only ones the force pass measures
//!   (rebuilt from the Verlet list when a particle has moved half of that); at each rebuild the
//!   engine renumbers its copy of the particles in cell order, keeping the user's numbering
//!   in everything it shows;
//! - [`SoftEngine`]: implements [`Engine`](granular_scene::Engine) in 2D and 3D with walls
//!   (moving too), periodic axes and Lees–Edwards shear; checks the step at every list
//!   rebuild against the contacts of the current state (t_c/5 at the current approach
//!   speeds, and every spring of every contact) and stops with an error, never NaN, when a
//!   step fails (too deep an overlap, a non-finite value), standing at the last good step;
//! - laws per material pair from the scene's materials ([`SoftEngine::from_materials`]),
//!   walls rigid or of a named material;
//! - the force and torque on each wall ([`SoftEngine::wall_loads`]), walls driven by a force
//!   ([`Servo`]), and the stress tensor in a region ([`SoftEngine::stress`]);
//! - [`timestep`]: contact times, the step for a target error, the Rayleigh time;
//! - [`contacts`]: the contacts of the current state on request ([`SoftEngine::contacts`]),
//!   for contact forces, coordination numbers and the contact stress.
//!
//! ```
//! use granular_scene::{Engine, Mass, ParticleInit, Scene, wall::{Plane, SceneWall}};
//! use granular_soft::{SoftEngine, law::{LinearSpringDashpot, LinearVariant}};
//! use glam::DVec2;
//!
//! // A disk of mass 1 dropped on a floor with e = 0.5 and t_c = 0.01.
//! let scene = Scene::<DVec2>::builder()
//!     .gravity(DVec2::new(0.0, -9.81))
//!     .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::Y)?))
//!     .particle(ParticleInit::new(DVec2::new(0.0, 0.2), 0.1).mass(Mass::Given(1.0)))
//!     .build()?;
//! let law = LinearSpringDashpot::from_restitution(0.5, 0.01, 1.0, LinearVariant::Tensile)?;
//! let mut engine = SoftEngine::builder(scene, law, 0.01 / 50.0).build()?;
//! engine.advance_to(0.15)?; // falls 0.1 in 0.143, bounces
//! let v = engine.scene().particles().velocities()[0].y;
//! assert!(v > 0.0);
//! // Rebound at half the impact speed √(2 g h) = 1.40 (minus a little gravity during contact).
//! assert!((v - 0.5 * (2.0f64 * 9.81 * 0.1).sqrt()).abs() < 0.08, "{v}");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod contacts;
pub mod engine;
pub mod error;
mod finite;
pub mod impact;
pub mod integrator;
pub mod law;
mod near;
mod neighbour;
mod pair_laws;
mod pairs;
mod reorder;
pub mod servo;
pub mod timestep;
mod wall_load;
mod walls;

pub use contacts::PairContact;
pub use engine::{
    DEFAULT_MAX_OVERLAP, DEFAULT_NEAR_SKIN, SoftEngine, SoftEngineBuilder, SoftStats,
};
pub use error::SoftError;
pub use integrator::{Gear5, Integrator, State, SymplecticEuler, VelocityVerlet};
pub use law::ContactForce;
pub use servo::Servo;
pub use wall_load::WallLoad;

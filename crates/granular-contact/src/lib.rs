//! # granular-contact
//!
//! Non-smooth contact dynamics (Moreau, Jean): perfectly rigid disks and spheres, perfect
//! volume exclusion and Coulomb friction, solved at the velocity level with Moreau–Jean
//! θ-stepping — no stiffness, no time scale of the contact, and no infinite sequence of
//! collisions when a bouncing ball comes to rest.
//!
//! - The laws as graphs ([`graph`]): [`SignoriniGraph`], [`CoulombGraph`] and the combined
//!   [`CoulombCone`] (De Saxcé's bipotential, with Alart–Curnier's residual too), each with
//!   its projection, proximal map and residual; vectors in a contact's frame are [`Local`].
//! - One contact alone ([`local`]): its [`Delassus`] block and the exact solution
//!   [`solve_local`].
//! - The law of a scene ([`law`]): [`Frictionless`] (any spin model) or [`NewtonCoulomb`]
//!   (spinning bodies only), both with a Newton impact law whose restitution is any
//!   [`NormalRestitution`](granular_collision::NormalRestitution) of granular-collision, or
//!   [`PairwiseNewtonCoulomb`]: restitution and friction per material pair from the scene's
//!   materials. Any law can be made [`Cohesive`] (a constant tensile threshold per contact)
//!   and a frictional one given [`Rolling`] resistance (a rolling-friction cone).
//! - The engine [`ContactDynamics`], an [`Engine`](granular_scene::Engine) in 2D and 3D,
//!   with its [`Settings`] and a choice of [`Solver`] (nonlinear Gauss–Seidel, or damped
//!   projected Jacobi); every step returns a [`StepReport`] (iterations, residual,
//!   penetration, cone violation, open/sticking/sliding counts), and
//!   [`ContactDynamics::wall_forces`] the force each wall took.
//! - A step that fails leaves the engine exactly as before the call; a solve that stops at
//!   the iteration cap is an error unless [`Settings::accept_unconverged`] asks to accept
//!   it, and then it is counted ([`Totals`]).
//! - Volume exclusion beyond the solver's tolerance: a bound on the predicted end-of-step
//!   penetration as a stopping criterion ([`Settings::penetration_tolerance`]), or a
//!   frictionless projection of the positions that removes the overlaps an inexact solve
//!   leaves ([`Settings::position_correction`], post-stabilisation; docs/theory.md).
//! - The local problem of a step, u = W r + q with its Delassus operator W
//!   ([`ContactDynamics::local_problem`], [`LocalProblem`]), solved again by the engine's
//!   Gauss–Seidel ([`LocalProblem::solve`]); with the `fclib` feature, written and read in
//!   the FCLIB HDF5 layout that Siconos and LMGC90 exchange (`export_fclib`, `import_fclib`).
//! - Scenes: any walls of granular-scene (planes, boxes face by face, parry shapes), moving
//!   or not; periodic axes; gravity. Lees–Edwards boundaries are not modelled (an error).
//!
//! docs/theory.md derives the scheme and defines the residual; docs/validation.md lists the
//! tests against analytic results (incline, resting column, bouncing ball, Newton's cradle,
//! vibrating plate, Walton's law, settling pile).
//!
//! ```
//! use granular_contact::{ContactDynamics, NewtonCoulomb, Settings};
//! use granular_core::{Spinning, glam::DVec2};
//! use granular_scene::{Engine, ParticleInit, Scene, wall::{Plane, SceneWall}};
//!
//! // A disk (q = 1/2) on a 20° incline with μ = 0.5 rolls without slipping
//! // (tan 20° ≤ μ(1 + q)/q = 1.5) at a = g sin θ/(1 + q).
//! let (theta, g, a) = (20f64.to_radians(), 9.81, 0.1);
//! let n = DVec2::new(-theta.sin(), theta.cos());
//! let scene = Scene::<DVec2, Spinning>::builder()
//!     .gravity(DVec2::new(0.0, -g))
//!     .wall(SceneWall::new(Plane::new(DVec2::ZERO, n)?))
//!     .particle(ParticleInit::new(n * a, a))
//!     .build()?;
//! let mut engine = ContactDynamics::builder(scene, NewtonCoulomb::constant(0.0, 0.5)?, Settings::new(1e-3)).build()?;
//! let report = engine.advance_to(0.5)?;
//! let v = engine.scene().particles().velocities()[0].length();
//! let expected = g * theta.sin() / 1.5;
//! assert!((v / 0.5 - expected).abs() < 1e-9 * expected);
//! assert_eq!(report.last.sticking, 1);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod assembly;
mod builder;
pub mod contact;
mod correction;
pub mod engine;
pub mod error;
#[cfg(feature = "fclib")]
pub mod fclib;
pub mod graph;
mod grid;
mod jacobi;
pub mod law;
pub mod local;
pub mod problem;
mod problem_solve;
pub mod report;
pub mod settings;
mod shift;
mod solver;

pub use builder::ContactBuilder;
pub use contact::{Contact, Partner};
pub use engine::ContactDynamics;
pub use error::ContactError;
#[cfg(feature = "fclib")]
pub use fclib::{export_fclib, import_fclib};
pub use graph::{ContactState, CoulombCone, CoulombGraph, Local, SignoriniGraph};
pub use law::{
    Cohesion, Cohesive, ContactLaw, Frictionless, MaterialPair, NewtonCoulomb,
    PairwiseNewtonCoulomb, Rolling,
};
pub use local::{Delassus, solve_local, solve_local_normal};
pub use problem::{LocalProblem, ProblemInfo, Reactions, SparseMatrix};
pub use problem_solve::LocalSolve;
pub use report::{AdvanceReport, StepReport, Totals};
pub use settings::{Settings, Solver};

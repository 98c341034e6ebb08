//! # granular-scene
//!
//! What a granular simulation is made of, independent of the method that advances it:
//!
//! - [`Particles`]: struct of arrays; angular columns only for [`Spinning`] scenes;
//! - [`Material`]s and their pair rule, and [`PairTable`], the law per material pair that
//!   every engine builds from them;
//! - walls ([`wall`]): analytic planes and boxes, any parry shape, prescribed motion, each
//!   with a contact query and a time-of-impact query;
//! - [`Boundaries`]: periodic axes and Lees–Edwards shear;
//! - [`Scene`], validated by its [`SceneBuilder`];
//! - the [`Engine`] trait the event-driven, soft and contact-dynamics engines implement;
//! - [`generate`]: lattice packings, random placement, Maxwell–Boltzmann velocities;
//! - [`observables`]: energies, momenta, temperature, packing fraction, coordination;
//!   [`observables_rdf`]: the radial distribution function and its contact value;
//! - [`stress`]: the contact and kinetic stress tensor in a region, from any method's
//!   contacts;
//! - [`io`]: CSV and legacy VTK output, LAMMPS data files.
//!
//! ```
//! use granular_scene::{generate, observables, Scene, wall::{AxisBox, SceneWall}};
//! use granular_core::rng;
//! use glam::DVec3;
//!
//! // 500 spheres of radius 0.5 at packing fraction 0.2 in a 10³ box, at temperature 1.
//! let mut rng = rng::stream(1, 0);
//! let lo = DVec3::ZERO;
//! let hi = DVec3::splat(10.0);
//! let inits = generate::random_packing(lo, hi, 0.5, 0.2, &mut rng)?;
//! let mut scene = Scene::<DVec3>::builder()
//!     .wall(SceneWall::new(AxisBox::new(lo, hi)?))
//!     .particles(inits)
//!     .reject_overlaps(0.0)
//!     .build()?;
//! generate::maxwell_boltzmann(scene.particles_mut(), 1.0, &mut rng)?;
//! let t = observables::granular_temperature(scene.particles());
//! assert!((t - 1.0).abs() < 0.2);
//! # Ok::<(), granular_scene::SceneError>(())
//! ```
//!
//! [`Spinning`]: granular_core::Spinning

pub mod bits;
pub mod boundary;
pub mod engine;
pub mod error;
pub mod generate;
pub mod io;
pub mod material;
pub mod observables;
pub mod observables_rdf;
pub mod pair_table;
pub mod particles;
pub mod scene;
pub mod stress;
pub mod wall;

pub use boundary::{Boundaries, LeesEdwards};
pub use engine::Engine;
pub use error::{BackwardsInTime, SceneError};
pub use material::{Material, PairMaterial};
pub use pair_table::{PairTable, UnknownPair};
pub use particles::{Mass, MaterialId, ParticleInit, Particles, ball_volume};
pub use scene::{Scene, SceneBuilder};
pub use wall::{ParryVector, SceneWall, Wall, WallContact};

/// parry's 2D geometry, re-exported: [`wall::ParryWall`] takes its shapes and poses, so a
/// program needs no parry dependency of its own (nor a version that must match).
pub use parry2d_f64;
/// parry's 3D geometry, re-exported for the same reason as [`parry2d_f64`].
pub use parry3d_f64;

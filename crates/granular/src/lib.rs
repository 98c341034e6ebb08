//! # granular
//!
//! Granular matter by three methods — event-driven rigid particles, soft-potential time
//! stepping, non-smooth contact dynamics — and fractal growth by random-walk aggregation,
//! with estimators of the fractal dimension that work on any point set.
//!
//! This facade re-exports each crate of the workspace as a module; each is behind a cargo
//! feature of the same name, all on by default.
//!
//! | module | crate | what it holds |
//! |---|---|---|
//! | [`core`] | `granular-core` | `Vector` over DVec2/DVec3, spin markers, validated parameters, RNG streams, cell grid, point sets |
//! | `scene` | `granular-scene` | particles, materials, walls, boundaries, scenes, the `Engine` trait, observables, IO |
//! | `collision` | `granular-collision` | impulse laws for rigid particles: restitution, perfect slip, stick, rough spheres, Coulomb (Walton), velocity-dependent restitution |
//! | `events` | `granular-events` | event calendars, the event-driven engine, inelastic-collapse detection and remedies |
//! | `soft` | `granular-soft` | soft-potential DEM: linear and Hertzian contact laws, tangential friction, rolling resistance, integrators, Verlet lists, the soft engine |
//! | `contact` | `granular-contact` | non-smooth contact dynamics: Signorini and Coulomb graphs, Moreau–Jean stepping, nonlinear Gauss–Seidel |
//! | `aggregation` | `granular-aggregation` | diffusion-limited aggregation on and off lattice, 2D and 3D, exact returns and large steps; dielectric breakdown |
//! | `fractal` | `granular-fractal` | fractal dimension of any point set: box counting, sandbox, correlation function, radius of gyration, with fits, ranges and error bars; exact test fractals |
//!
//! Every method starts from the same [`scene::Scene`]: particles (struct of arrays),
//! walls, boundaries and gravity, validated when built. An engine takes the scene and
//! implements [`scene::Engine`] (`advance_to`, `time`, `scene`), so one scene can be run
//! by the three methods and compared. One example per family follows; each crate's own
//! front page goes further.
//!
//! ## A scene
//!
//! ```
//! use granular::prelude::*;
//! use granular::scene::{Scene, ParticleInit, wall::{Plane, SceneWall}, observables};
//!
//! // A ball above a floor: the scene every granular method starts from.
//! let scene = Scene::<DVec2>::builder()
//!     .gravity(DVec2::new(0.0, -1.0))
//!     .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::Y)?))
//!     .particle(ParticleInit::new(DVec2::new(0.0, 1.0), 0.05).velocity(DVec2::new(1.0, 0.0)))
//!     .build()?;
//! let p = scene.particles();
//! assert!((observables::kinetic_energy(p) - 0.5 * p.mass(0)).abs() < 1e-12);
//! # Ok::<(), granular::scene::SceneError>(())
//! ```
//!
//! ## Collision laws ([`collision`])
//!
//! ```
//! use granular::collision::{Body, CollisionLaw, Coulomb};
//! use granular::core::{Friction, InertiaFactor, Restitution, TangentialRestitution, UnitVector};
//! use granular::prelude::*;
//!
//! // A spinning bead hits a resting one head-on: momentum is conserved, energy is lost.
//! let bead = |v, w| Body::spinning(1.0, 0.5, InertiaFactor::SOLID_SPHERE, v, w);
//! let (mut i, mut j) = (bead(DVec3::ZERO, DVec3::ZERO)?, bead(DVec3::X, DVec3::Z * 4.0)?);
//! let law = Coulomb::new(Restitution::new(0.9)?, Friction::new(0.3)?, TangentialRestitution::new(0.0)?);
//! let outcome = law.resolve(&mut i, &mut j, UnitVector::new("normal", DVec3::X)?)?;
//! assert!((i.velocity + j.velocity - DVec3::X).length() < 1e-12);
//! assert!(((i.velocity.x - j.velocity.x) - 0.9).abs() < 1e-12); // e = 0.9 along the normal
//! assert!(outcome.dissipated > 0.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## Event-driven rigid particles and the inelastic collapse ([`events`])
//!
//! ```
//! use granular::collision::PerfectSlip;
//! use granular::events::{CollapsePolicy, EventDriven};
//! use granular::prelude::*;
//! use granular::scene::wall::Plane;
//!
//! // A ball dropped from h = 1 with e = 0.5 bounces infinitely often before
//! // t_tot = √(2h/g)(1+e)/(1−e); the resting-contact remedy puts it to rest there.
//! let (h, e) = (1.0, 0.5);
//! let scene = Scene::<DVec2>::builder()
//!     .gravity(DVec2::new(0.0, -1.0))
//!     .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::Y)?))
//!     .particle(ParticleInit::new(DVec2::new(0.0, h + 0.1), 0.1))
//!     .build()?;
//! let mut engine = EventDriven::builder(scene, PerfectSlip::new(Restitution::new(e)?))
//!     .on_collapse(CollapsePolicy::Rest)
//!     .build()?;
//! let t_tot = (2.0 * h).sqrt() * (1.0 + e) / (1.0 - e);
//! engine.advance_to(1.5 * t_tot)?;
//! assert_eq!(engine.is_resting(0), Some(true));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## Soft potentials ([`soft`])
//!
//! ```
//! use granular::prelude::*;
//! use granular::scene::{Mass, wall::Plane};
//! use granular::soft::{SoftEngine, law::{LinearSpringDashpot, LinearVariant}};
//!
//! // A disk of mass 1 dropped on a floor; the linear law is set for e = 0.5, t_c = 0.01.
//! let scene = Scene::<DVec2>::builder()
//!     .gravity(DVec2::new(0.0, -9.81))
//!     .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::Y)?))
//!     .particle(ParticleInit::new(DVec2::new(0.0, 0.2), 0.1).mass(Mass::Given(1.0)))
//!     .build()?;
//! let law = LinearSpringDashpot::from_restitution(0.5, 0.01, 1.0, LinearVariant::Tensile)?;
//! let mut engine = SoftEngine::builder(scene, law, 0.01 / 50.0).build()?;
//! engine.advance_to(0.15)?;
//! let v = engine.scene().particles().velocities()[0].y;
//! assert!((v - 0.5 * (2.0f64 * 9.81 * 0.1).sqrt()).abs() < 0.08); // half the impact speed
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## Non-smooth contact dynamics ([`contact`])
//!
//! ```
//! use granular::contact::{ContactDynamics, NewtonCoulomb, Settings};
//! use granular::prelude::*;
//! use granular::scene::wall::Plane;
//!
//! // A disk (q = 1/2) on a 20° incline with μ = 0.5 rolls without slipping at g sin θ/(1+q).
//! let (theta, g, a) = (20f64.to_radians(), 9.81, 0.1);
//! let n = DVec2::new(-theta.sin(), theta.cos());
//! let scene = Scene::<DVec2, Spinning>::builder()
//!     .gravity(DVec2::new(0.0, -g))
//!     .wall(SceneWall::new(Plane::new(DVec2::ZERO, n)?))
//!     .particle(ParticleInit::new(n * a, a))
//!     .build()?;
//! let mut engine = ContactDynamics::builder(scene, NewtonCoulomb::constant(0.0, 0.5)?, Settings::new(1e-3)).build()?;
//! engine.advance_to(0.5)?;
//! let v = engine.scene().particles().velocities()[0].length();
//! assert!((v / 0.5 - g * theta.sin() / 1.5).abs() < 1e-9);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## Aggregation and fractal dimension ([`aggregation`], [`fractal`])
//!
//! ```
//! use granular::aggregation::{Growth, OffLattice};
//! use granular::fractal::{BoxCounting, Estimator, test_fractals};
//! use granular::prelude::*;
//!
//! // The estimators on an exact fractal: the Sierpinski triangle, D = ln 3 / ln 2.
//! let triangle = test_fractals::sierpinski_triangle(9)?;
//! let estimate = BoxCounting::default().estimate(&triangle)?;
//! assert!((estimate.dimension() - triangle.dimension()).abs() < 0.05, "{estimate}");
//!
//! // A DLA cluster of 2 000 disks: any point set goes into the same estimators.
//! let cluster = OffLattice::<DVec2>::new(2_000, 1.0)?.seed(1).grow()?;
//! let d = BoxCounting::default().estimate(&cluster)?.dimension();
//! assert!(d > 1.4 && d < 1.9, "{d}"); // small clusters read below the asymptotic 1.71
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub use granular_core as core;

/// Particles, materials, walls, boundaries, scenes, the `Engine` trait (feature `scene`).
#[cfg(feature = "scene")]
pub use granular_scene as scene;

/// Impulse laws for rigid particles (feature `collision`).
#[cfg(feature = "collision")]
pub use granular_collision as collision;

/// Event-driven rigid particles and inelastic-collapse detection (feature `events`).
#[cfg(feature = "events")]
pub use granular_events as events;

/// Soft-potential time stepping (feature `soft`).
#[cfg(feature = "soft")]
pub use granular_soft as soft;

/// Non-smooth contact dynamics (feature `contact`).
#[cfg(feature = "contact")]
pub use granular_contact as contact;

/// Random-walk aggregation (feature `aggregation`).
#[cfg(feature = "aggregation")]
pub use granular_aggregation as aggregation;

/// Fractal-dimension estimators with honest fits (feature `fractal`).
#[cfg(feature = "fractal")]
pub use granular_fractal as fractal;

/// parry's 2D shapes and poses, which [`scene::wall::ParryWall`] takes (feature `scene`).
#[cfg(feature = "scene")]
pub use granular_scene::parry2d_f64;

/// parry's 3D shapes and poses, which [`scene::wall::ParryWall`] takes (feature `scene`).
#[cfg(feature = "scene")]
pub use granular_scene::parry3d_f64;

/// The names a first program needs: vectors and spin markers, the scene and its walls, the
/// engines, and the traits whose methods programs call (`Engine`, `CollisionLaw`,
/// `ContactForce`, `Growth`, `Estimator`), each with the feature that brings it.
///
/// Every public name is unique across the workspace, so this prelude can be glob-imported
/// beside any crate's names.
pub mod prelude {
    #[cfg(feature = "aggregation")]
    pub use granular_aggregation::Growth;
    #[cfg(feature = "collision")]
    pub use granular_collision::{CollisionLaw, PerfectSlip};
    #[cfg(feature = "contact")]
    pub use granular_contact::ContactDynamics;
    pub use granular_core::glam::{DVec2, DVec3};
    pub use granular_core::{
        Friction, PointCloud, PointSet, Restitution, Spin, Spinless, Spinning, Vector,
    };
    #[cfg(feature = "events")]
    pub use granular_events::EventDriven;
    #[cfg(feature = "fractal")]
    pub use granular_fractal::Estimator;
    #[cfg(feature = "scene")]
    pub use granular_scene::wall::{AxisBox, ParryWall, Plane};
    #[cfg(feature = "scene")]
    pub use granular_scene::{Engine, Material, ParticleInit, Scene, SceneWall, Wall};
    #[cfg(feature = "soft")]
    pub use granular_soft::{ContactForce, SoftEngine};
}

/// The README's snippet, compiled and run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

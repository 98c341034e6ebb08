//! # granular-core
//!
//! The vocabulary every crate of the `granular` workspace shares:
//!
//! - [`Vector`]: one sealed trait over `glam::DVec2` and `glam::DVec3`, with [`Angular`]
//!   quantities (`f64` in 2D, `DVec3` in 3D) and [`Lattice`] sites (`IVec2` / `IVec3`);
//! - [`Spin`]: whether bodies carry angular state ([`Spinless`] / [`Spinning`]), decided at
//!   compile time;
//! - validated parameters ([`Restitution`], [`Friction`], [`PoissonRatio`], …) whose
//!   constructors return a [`ParameterError`] naming the bad value;
//! - seeded random streams ([`rng::stream`]) and the normal distribution;
//! - a uniform [`CellGrid`] for neighbour search, with periodic wrap;
//! - [`PointSet`], what the fractal estimators measure;
//! - with the `serde` feature, every value type serialises and [`checkpoint`] frames an
//!   engine's state as a file that restores it bit for bit.
//!
//! ```
//! use granular_core::{rng, CellGrid, Restitution, Vector};
//! use glam::DVec3;
//!
//! let e = Restitution::new(0.9)?;
//! let mut rng = rng::stream(42, 0);
//! let points: Vec<DVec3> = (0..1000).map(|_| DVec3::random_in_ball(&mut rng) * 10.0).collect();
//! let mut grid = CellGrid::new(DVec3::splat(-10.0), DVec3::splat(10.0), 1.0, [false; 3])?;
//! grid.rebuild(&points);
//! let mut close_pairs = 0;
//! grid.for_each_pair_within(1.0, &points, |_, _, _, _| close_pairs += 1);
//! assert!(close_pairs > 0 && e.get() == 0.9);
//! # Ok::<(), granular_core::ParameterError>(())
//! ```

pub mod angular;
pub mod cell_grid;
#[cfg(feature = "serde")]
pub mod checkpoint;
pub mod error;
pub mod lattice;
pub mod params;
pub mod point_set;
pub mod rng;
pub mod serial;
pub mod spin;
pub mod testing;
pub mod vector;

pub use angular::Angular;
pub use cell_grid::CellGrid;
pub use error::ParameterError;
pub use glam;
pub use lattice::Lattice;
pub use params::{
    Friction, InertiaFactor, PoissonRatio, Positive, Restitution, TangentialRestitution, UnitVector,
};
pub use point_set::{PointCloud, PointSet};
pub use rand;
pub use rng::Xoshiro256PlusPlus;
pub use serial::Serial;
pub use spin::{Spin, Spinless, Spinning};
pub use vector::Vector;

//! # granular-aggregation
//!
//! Random-walk aggregation, fast and exact: diffusion-limited aggregation (DLA) of discs
//! and spheres off the lattice and of sites on the square and simple cubic lattices, in
//! 2D and 3D, about a seed or on a substrate, with sticking probability, noise reduction
//! and the dielectric breakdown model.
//!
//! ```
//! use granular_aggregation::{Growth, OffLattice, ensemble};
//! use glam::DVec2;
//!
//! // One cluster of 5000 discs of radius 1: every particle touches its parent at 2a.
//! let cluster = OffLattice::<DVec2>::new(5_000, 1.0)?.seed(1).grow()?;
//! // Mass–radius scaling over growth order, R_g(N) ~ N^{1/D}: 2D DLA has D ≈ 1.71. One
//! // cluster's two-point slope over a decade scatters by 0.06 (60 clusters measured), so
//! // four of those: compact growth (D = 2) or a chain (D = 1) fails.
//! let rg = cluster.gyration_radii(&[500, 5_000]);
//! let d = 10f64.ln() / (rg[1] / rg[0]).ln();
//! assert!((d - 1.71).abs() < 0.25, "D = {d}");
//! let (i, j) = (4_999, cluster.parent(4_999).unwrap());
//! assert!(((cluster.positions()[i] - cluster.positions()[j]).length() - 2.0).abs() < 1e-12);
//!
//! // An ensemble: member k is the same cluster however it is grown.
//! let members = ensemble(&OffLattice::<DVec2>::new(1_000, 1.0)?.seed(2), 3)?;
//! assert_eq!(members.len(), 3);
//! # Ok::<(), granular_aggregation::AggregationError>(())
//! ```
//!
//! ## Models
//!
//! - [`OffLattice`]: discs (2D) and spheres (3D) sticking exactly at contact. Walkers start
//!   on a circle/sphere just outside the aggregate and come back exactly when they wander
//!   off ([`harmonic`]: the exterior Poisson kernel in 2D, the hitting probability R/r and
//!   angle law in 3D); far from the aggregate they jump to uniform points on the largest
//!   sphere free of capture surfaces, bounded by hierarchical distance grids; near it the
//!   2D walk ends by the exact [`lune`] step, the 3D walk by a minimum step cut at the
//!   contact point ([`StepRule`]). Options: sticking probability, a periodic substrate,
//!   a kill ring (for comparison only), the grid depth.
//!   [`OffLattice::harmonic_measure`] samples a grown cluster's growth probabilities with
//!   probe walkers of the same growth loop.
//! - [`LatticeDla`]: the square and simple cubic lattices, with exact jumps to where a
//!   lattice walk first leaves a square (cube), sticking probability, noise reduction and
//!   a substrate.
//! - [`DielectricBreakdown`]: Laplacian growth ∝ u^η on the square lattice.
//!
//! Each model implements [`Growth`]; [`ensemble`] grows independent members (on all cores
//! with the `parallel` feature). A grown [`Cluster`] holds positions in growth order, the
//! parent of each particle, the radius, and statistics, and is a
//! [`PointSet`](granular_core::PointSet) for the fractal estimators. The derivations are in
//! `docs/theory.md`, the validation in `docs/validation.md`, the measured speed and memory
//! in `docs/performance.md`.

pub mod cluster;
pub mod dbm;
mod ensemble;
pub mod error;
mod grid;
pub mod harmonic;
pub mod lattice;
pub mod launch;
pub mod lune;
pub mod near;
pub mod off_lattice;
mod paused;
pub mod progress;
pub mod space;

pub use cluster::{Cluster, Geometry, GrowthStats, NO_PARENT};
pub use dbm::DielectricBreakdown;
pub use ensemble::ensemble;
pub use error::AggregationError;
pub use lattice::LatticeDla;
pub use launch::Launch;
pub use off_lattice::{OffLattice, StepRule};
pub use paused::{PausedGrowth, Resumable};
pub use progress::Progress;
pub use space::Space;

use granular_core::Vector;

/// A growth model that can grow independent members of an ensemble: member `k` draws from
/// random stream `k` of the model's seed, so it is the same cluster however many threads
/// grow the ensemble.
pub trait Growth<V: Vector> {
    /// Grows ensemble member `member`, reporting progress to `progress`.
    ///
    /// # Errors
    /// Whatever the model's growth can fail with.
    fn grow_member(
        &self,
        member: u64,
        progress: &mut dyn FnMut(&Progress),
    ) -> Result<Cluster<V>, AggregationError>;

    /// Grows the cluster (ensemble member 0).
    ///
    /// # Errors
    /// Whatever the model's growth can fail with.
    fn grow(&self) -> Result<Cluster<V>, AggregationError> {
        self.grow_member(0, &mut |_| {})
    }

    /// Grows the cluster (member 0), calling `progress` every `progress_every` particles of
    /// the model and at the end.
    ///
    /// # Errors
    /// Whatever the model's growth can fail with.
    fn grow_with_progress(
        &self,
        mut progress: impl FnMut(&Progress),
    ) -> Result<Cluster<V>, AggregationError>
    where
        Self: Sized,
    {
        self.grow_member(0, &mut progress)
    }
}

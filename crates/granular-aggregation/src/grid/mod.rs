//! The grids that tell a walker how far it is from the aggregate: the box they cover, the
//! hierarchical occupancy pyramid (a safe lower bound in O(1) expected lookups), and sparse
//! fine cells with particle lists (exact distances near the aggregate).

pub(crate) mod domain;
pub(crate) mod pyramid;
pub(crate) mod sparse;
pub(crate) mod tiles;

pub(crate) use domain::{Domain, Located};
pub(crate) use pyramid::{Metric, Pyramid};
pub(crate) use sparse::EMPTY;
pub(crate) use tiles::ContactGrid;

/// Most particles (sites) whose lists are reserved up front; larger aggregates grow their
/// lists as they grow, so that a huge count asked for is not allocated before it is grown.
pub(crate) const RESERVE: usize = 1 << 24;

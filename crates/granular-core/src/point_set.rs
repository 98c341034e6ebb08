//! Point sets: what the fractal estimators measure.

use crate::vector::Vector;

/// Any set of points, optionally with a radius per point: a DLA cluster, particle positions,
/// a lattice set. Positions are given in a meaningful order where one exists (growth order
/// for an aggregate), which the radius-of-gyration estimator uses.
pub trait PointSet<V: Vector> {
    /// The positions.
    fn positions(&self) -> &[V];
    /// One radius per point, if the points are discs or spheres rather than points.
    fn radii(&self) -> Option<&[f64]> {
        None
    }
    /// The index of the point a radially grown set grew from (the seed of a DLA or Eden
    /// cluster), if the set is one. Such a set is measured about its seed: only its frozen
    /// core, well inside the radius the growth has reached, has stopped changing, so
    /// estimators that place centres take them there rather than over the bounding box.
    fn growth_seed(&self) -> Option<usize> {
        None
    }
    /// Number of points.
    fn len(&self) -> usize {
        self.positions().len()
    }
    /// True if there are no points.
    fn is_empty(&self) -> bool {
        self.positions().is_empty()
    }
}

/// A plain owned point set.
///
/// ```
/// use granular_core::{PointCloud, PointSet};
/// use glam::DVec2;
/// let set = PointCloud::new(vec![DVec2::ZERO, DVec2::X]).with_radius(0.5);
/// assert_eq!(set.len(), 2);
/// assert_eq!(set.radii(), Some(&[0.5, 0.5][..]));
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PointCloud<V> {
    positions: Vec<V>,
    radii: Option<Vec<f64>>,
}

impl<V: Vector> PointCloud<V> {
    /// Points without radii.
    #[must_use]
    pub fn new(positions: Vec<V>) -> Self {
        Self {
            positions,
            radii: None,
        }
    }

    /// Gives every point the same radius.
    #[must_use]
    pub fn with_radius(mut self, radius: f64) -> Self {
        self.radii = Some(vec![radius; self.positions.len()]);
        self
    }

    /// Gives each point its own radius; `None` if the lengths differ.
    #[must_use]
    pub fn with_radii(mut self, radii: Vec<f64>) -> Option<Self> {
        (radii.len() == self.positions.len()).then(|| {
            self.radii = Some(radii);
            self
        })
    }

    /// Consumes the set, returning the positions.
    #[must_use]
    pub fn into_positions(self) -> Vec<V> {
        self.positions
    }
}

impl<V: Vector> PointSet<V> for PointCloud<V> {
    fn positions(&self) -> &[V] {
        &self.positions
    }
    fn radii(&self) -> Option<&[f64]> {
        self.radii.as_deref()
    }
}

impl<V: Vector> PointSet<V> for [V] {
    fn positions(&self) -> &[V] {
        self
    }
}

impl<V: Vector> PointSet<V> for Vec<V> {
    fn positions(&self) -> &[V] {
        self
    }
}

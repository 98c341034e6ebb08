//! Point sets of exact dimension: the deterministic fractals of docs/references.md §6, a random
//! Cantor dust, and a line, square and cube.
//!
//! Each set at depth k is the image of one point (the centre of the initial cell, of unit
//! size) under the k-fold compositions of its similarity maps: one point per smallest copy,
//! each carrying the radius of half that copy's size, so the set's particle size is the
//! smallest copy and its body box is the initial cell. Points come in the order of the
//! iterated maps (the outermost map slowest), so the first b^j points form one copy of
//! level j: a hierarchical growth order, for which the radius of gyration scales exactly.
//!
//! ```
//! use granular_fractal::test_fractals::{self, RigidMotion};
//! use granular_core::{rng, PointSet};
//! let koch = test_fractals::koch_curve(6)?;
//! assert_eq!(koch.len(), 4usize.pow(6));
//! assert!((koch.dimension() - 4f64.ln() / 3f64.ln()).abs() < 1e-15);
//! let moved = koch.moved(&RigidMotion::random(&mut rng::stream(1, 0), 100.0));
//! assert_eq!(moved.len(), koch.len());
//! # Ok::<(), granular_fractal::FractalError>(())
//! ```

mod measures;
mod motion;
mod sets;

pub use measures::{TestMeasure, binomial_cascade, weighted_sierpinski};

pub use motion::{RigidMotion, Rotation};
pub use sets::{
    cantor_dust, cantor_set, filled_cube, filled_square, koch_curve, line, menger_sponge,
    random_cantor_dust, sierpinski_carpet, sierpinski_gasket, sierpinski_triangle, vicsek,
};

use granular_core::{PointCloud, PointSet, Vector};

use crate::error::FractalError;
use motion::Similarity;

/// The largest number of points a test fractal may have.
pub const MAX_POINTS: usize = 1 << 27;

/// A point set of exact dimension.
#[derive(Debug, Clone, PartialEq)]
pub struct TestFractal<V> {
    name: &'static str,
    positions: Vec<V>,
    radii: Vec<f64>,
    dimension: f64,
    depth: u32,
    spacing: f64,
}

impl<V: Vector> TestFractal<V> {
    /// The fractal's name.
    #[must_use]
    pub fn name(&self) -> &'static str {
        self.name
    }

    /// Its exact (similarity) dimension.
    #[must_use]
    pub fn dimension(&self) -> f64 {
        self.dimension
    }

    /// The depth of the construction.
    #[must_use]
    pub fn depth(&self) -> u32 {
        self.depth
    }

    /// Size of the smallest copies, the set's particle size; the whole set has size 1.
    #[must_use]
    pub fn spacing(&self) -> f64 {
        self.spacing
    }

    /// The same set under a rigid motion.
    #[must_use]
    pub fn moved(&self, motion: &RigidMotion<V>) -> Self {
        Self {
            positions: self.positions.iter().map(|&p| motion.apply(p)).collect(),
            ..self.clone()
        }
    }

    /// The same points in the order of growth outward from a seed: sorted by distance from
    /// the point nearest the centre of the set's bounding box, as a cluster grown from a
    /// central seed adds mass at ever larger radii.
    #[must_use]
    pub fn grown_from_centre(&self) -> Self {
        let (lo, hi) = self.positions.iter().fold(
            (V::splat(f64::INFINITY), V::splat(f64::NEG_INFINITY)),
            |(l, h), &p| (l.min(p), h.max(p)),
        );
        let middle = (lo + hi) * 0.5;
        let seed = self
            .positions
            .iter()
            .copied()
            .min_by(|a, b| {
                (*a - middle)
                    .length_squared()
                    .total_cmp(&(*b - middle).length_squared())
            })
            .unwrap_or(middle);
        let mut keyed: Vec<(f64, V)> = self
            .positions
            .iter()
            .map(|&p| ((p - seed).length_squared(), p))
            .collect();
        keyed.sort_by(|a, b| a.0.total_cmp(&b.0));
        Self {
            positions: keyed.into_iter().map(|(_, p)| p).collect(),
            ..self.clone()
        }
    }

    /// The set as a plain point cloud with its radii.
    #[must_use]
    pub fn into_cloud(self) -> PointCloud<V> {
        let n = self.positions.len();
        PointCloud::new(self.positions)
            .with_radii(self.radii)
            .unwrap_or_else(|| unreachable!("one radius per point, {n} of each"))
    }
}

impl<V: Vector> PointSet<V> for TestFractal<V> {
    fn positions(&self) -> &[V] {
        &self.positions
    }
    fn radii(&self) -> Option<&[f64]> {
        Some(&self.radii)
    }
}

/// An iterated function system of `maps` with one contraction `ratio`, started from `seed`.
struct Ifs<V> {
    name: &'static str,
    maps: Vec<Similarity<V>>,
    ratio: f64,
    seed: V,
}

impl<V: Vector> Ifs<V> {
    /// The depth-`depth` set, with `choose(children)` picking which maps to apply at each
    /// node (all of them for a deterministic fractal) and `dimension` its exact dimension.
    fn build(
        self,
        depth: u32,
        dimension: f64,
        per_node: usize,
        mut choose: impl FnMut(&mut Vec<usize>),
    ) -> Result<TestFractal<V>, FractalError> {
        let count = per_node
            .checked_pow(depth)
            .filter(|&n| n <= MAX_POINTS)
            .ok_or_else(|| granular_core::ParameterError::Inconsistent {
                what: format!(
                    "{} at depth {depth} would have {per_node}^{depth} points, more than {MAX_POINTS}",
                    self.name
                ),
            })?;
        let mut positions = Vec::with_capacity(count);
        self.emit(&Similarity::identity(), depth, &mut positions, &mut choose);
        let spacing = self.ratio.powi(depth as i32);
        Ok(TestFractal {
            name: self.name,
            radii: vec![0.5 * spacing; positions.len()],
            positions,
            dimension,
            depth,
            spacing,
        })
    }

    fn emit(
        &self,
        map: &Similarity<V>,
        left: u32,
        out: &mut Vec<V>,
        choose: &mut impl FnMut(&mut Vec<usize>),
    ) {
        if left == 0 {
            out.push(map.apply(self.seed));
            return;
        }
        let mut children = Vec::with_capacity(self.maps.len());
        choose(&mut children);
        for &k in &children {
            self.emit(&map.compose(&self.maps[k]), left - 1, out, choose);
        }
    }
}

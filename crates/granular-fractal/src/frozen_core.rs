//! The frozen core of a cluster grown from a seed: the ball about the seed that later growth
//! no longer changes, where ball methods place their centres and balls.
//!
//! A radial cluster (DLA, Eden, any growth from a seed) keeps growing at its edge, its
//! unscreened tips at r ~ R, while screening freezes its inside: the mass within r of the
//! seed stops changing once the cluster's radius R is a few times r. A ball that reaches
//! into the growing zone meets less mass than the fractal would put there and reads D low;
//! one judged against the bounding box does, since the box's corners hold the sparse tips.
//! The core is the ball of radius f·R about the seed, R the largest distance of a point from
//! it. The centres are the points within f·R/2 of the seed and the radii run up to f·R/4, so
//! every ball lies inside the core and every centre reaches every radius: the population of
//! centres is the same at every radius. Were each centre used up to its own room f·R − ρ,
//! the largest radii would be measured only about centres near the seed, where a radial
//! cluster is densest, and the slope would climb towards d at the upper end.

use granular_core::{ParameterError, Vector};

use crate::error::FractalError;

/// Default core radius as a fraction of the cluster's radius: mass–radius's default upper
/// radius, the core's extent in the local slopes of 2D DLA (docs/theory.md, "Frozen core").
pub const CORE_FRACTION: f64 = 0.5;

/// The frozen core about a seed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct FrozenCore<V> {
    /// The seed's position.
    pub seed: V,
    /// The core's radius f·R.
    pub radius: f64,
}

impl<V: Vector> FrozenCore<V> {
    /// The core of fraction `fraction` of the cluster's radius about point `seed`.
    ///
    /// # Errors
    /// A seed that is not a point of the set.
    pub fn of(
        method: &'static str,
        positions: &[V],
        seed: usize,
        fraction: f64,
    ) -> Result<Self, FractalError> {
        let centre = *positions
            .get(seed)
            .ok_or_else(|| ParameterError::Inconsistent {
                what: format!(
                    "{method} seed {seed} is not a point of a set of {}",
                    positions.len()
                ),
            })?;
        let reach2 = positions
            .iter()
            .map(|&p| (p - centre).length_squared())
            .fold(0.0, f64::max);
        Ok(Self {
            seed: centre,
            radius: fraction * reach2.sqrt(),
        })
    }

    /// The largest radius measured: a quarter of the core's radius.
    pub fn largest_radius(&self) -> f64 {
        0.25 * self.radius
    }

    /// The last index, if `p` is a centre (within half the core's radius of the seed; every
    /// radius up to [`FrozenCore::largest_radius`] then stays inside the core), else `None`.
    pub fn reach(&self, p: V, edges: &[f64]) -> Option<usize> {
        ((p - self.seed).length() <= 0.5 * self.radius).then(|| edges.len() - 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    #[test]
    fn balls_stay_inside_the_core() {
        // Points on the x axis out to 10 from the seed at 0: core radius 5 at f = 1/2, centres
        // within 2.5 of the seed, radii to 1.25.
        let points: Vec<DVec2> = (0..=10).map(|k| DVec2::new(f64::from(k), 0.0)).collect();
        let core = FrozenCore::of("test", &points, 0, 0.5).unwrap();
        assert_eq!((core.radius, core.largest_radius()), (5.0, 1.25));
        let edges = [1.0, 2.0, 2.5];
        assert_eq!(core.reach(points[0], &edges), Some(2));
        assert_eq!(core.reach(points[2], &edges), Some(2));
        assert_eq!(core.reach(points[3], &edges), None);
        assert!(FrozenCore::of("test", &points, 11, 0.5).is_err());
    }
}

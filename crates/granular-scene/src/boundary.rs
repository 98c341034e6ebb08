//! Periodic and Lees–Edwards (sliding-brick) boundaries.

use granular_core::{CellGrid, ParameterError, Vector};

/// Lees–Edwards shear: the periodic images above and below the box (along
/// `gradient_axis`) slide along `flow_axis` at ± `shear_rate` × L_gradient, which drives
/// uniform simple shear u_flow = γ̇ (x_gradient − centre) without walls.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LeesEdwards {
    /// Shear rate γ̇.
    pub shear_rate: f64,
    /// Axis of the flow velocity (e.g. 0 for x).
    pub flow_axis: usize,
    /// Axis of the velocity gradient (e.g. 1 for y).
    pub gradient_axis: usize,
}

/// The domain and its periodic axes.
///
/// Periodic axes and Lees–Edwards shear need the domain `[lo, hi)`; without them a scene may
/// have no domain at all, and engines size their grids from the particles and walls.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct Boundaries<V: Vector> {
    /// The box `[lo, hi)`, if any.
    pub domain: Option<(V, V)>,
    /// Periodic axes (only the first `V::DIM` count).
    pub periodic: [bool; 3],
    /// Sliding-brick shear, if any (both its axes are periodic).
    pub lees_edwards: Option<LeesEdwards>,
}

impl<V: Vector> Default for Boundaries<V> {
    fn default() -> Self {
        Self {
            domain: None,
            periodic: [false; 3],
            lees_edwards: None,
        }
    }
}

impl<V: Vector> Boundaries<V> {
    /// True if any axis is periodic.
    #[must_use]
    pub fn any_periodic(&self) -> bool {
        self.periodic[..V::DIM].iter().any(|&p| p)
    }

    /// Box lengths (zero without a domain).
    #[must_use]
    pub fn lengths(&self) -> V {
        self.domain.map_or(V::ZERO, |(lo, hi)| hi - lo)
    }

    /// Flow-axis offset of the image above the box at time `t`: γ̇ L_gradient t, wrapped into
    /// the box length along the flow axis.
    #[must_use]
    pub fn shear_offset(&self, t: f64) -> f64 {
        match self.lees_edwards {
            None => 0.0,
            Some(le) => {
                let l = self.lengths();
                (le.shear_rate * l.get(le.gradient_axis) * t).rem_euclid(l.get(le.flow_axis))
            }
        }
    }

    /// Separation `a − b` as a minimum image through periodic (and sliding) boundaries at
    /// time `t`.
    #[inline]
    #[must_use]
    pub fn separation(&self, a: V, b: V, t: f64) -> V {
        let mut d = a - b;
        let Some((lo, hi)) = self.domain else {
            return d;
        };
        let l = hi - lo;
        if let Some(le) = self.lees_edwards {
            let lg = l.get(le.gradient_axis);
            let k = (d.get(le.gradient_axis) / lg).round();
            if k != 0.0 {
                d.set(le.gradient_axis, d.get(le.gradient_axis) - k * lg);
                d.set(le.flow_axis, d.get(le.flow_axis) - k * self.shear_offset(t));
            }
        }
        for axis in 0..V::DIM {
            if self.periodic[axis] {
                let la = l.get(axis);
                d.set(axis, d.get(axis) - la * (d.get(axis) / la).round());
            }
        }
        d
    }

    /// Velocity difference `v_a − v_b` of the images that [`separation`](Self::separation)
    /// pairs: across a sliding boundary the image moves with ± γ̇ L_gradient.
    #[inline]
    #[must_use]
    pub fn relative_velocity(&self, a: V, b: V, va: V, vb: V) -> V {
        let mut dv = va - vb;
        if let (Some(le), Some((lo, hi))) = (self.lees_edwards, self.domain) {
            let lg = (hi - lo).get(le.gradient_axis);
            let k = ((a - b).get(le.gradient_axis) / lg).round();
            if k != 0.0 {
                dv.set(le.flow_axis, dv.get(le.flow_axis) - k * le.shear_rate * lg);
            }
        }
        dv
    }

    /// A cell grid holding `positions`, for finding every pair closer than `reach` (> 0):
    /// over the domain with its periodic axes at their exact lengths, or over the positions'
    /// bounding box without a domain. Cells have side ≥ `reach` and number about one per
    /// particle, so a dilute scene in a large box costs memory in proportion to its
    /// particles, not its volume. Ignores Lees–Edwards sliding (right at zero offset).
    pub(crate) fn pair_grid(
        &self,
        positions: &[V],
        reach: f64,
    ) -> Result<CellGrid<V>, ParameterError> {
        let (lo, hi) = self.domain.unwrap_or_else(|| {
            let first = positions.first().copied().unwrap_or(V::ZERO);
            let lo = positions.iter().copied().fold(first, V::min);
            let hi = positions.iter().copied().fold(first, V::max);
            // Non-periodic grid axes keep outliers in their edge cells, so any pad > 0 works.
            (lo, hi + V::splat(reach))
        });
        let extent = hi - lo;
        let volume: f64 = (0..V::DIM).map(|a| extent.get(a)).product();
        let per_particle = (volume / positions.len().max(1) as f64).powf(1.0 / V::DIM as f64);
        let mut grid = CellGrid::new(lo, hi, reach.max(per_particle), self.periodic)?;
        grid.rebuild(positions);
        Ok(grid)
    }

    /// Puts a particle that left the box back into it through the periodic axes at time `t`,
    /// adjusting its flow velocity when it crosses a sliding boundary.
    #[inline]
    pub fn wrap(&self, position: &mut V, velocity: &mut V, t: f64) {
        let Some((lo, hi)) = self.domain else {
            return;
        };
        let l = hi - lo;
        if let Some(le) = self.lees_edwards {
            let g = le.gradient_axis;
            let k = ((position.get(g) - lo.get(g)) / l.get(g)).floor();
            if k != 0.0 {
                position.set(g, position.get(g) - k * l.get(g));
                let f = le.flow_axis;
                position.set(f, position.get(f) - k * self.shear_offset(t));
                velocity.set(f, velocity.get(f) - k * le.shear_rate * l.get(g));
            }
        }
        for axis in 0..V::DIM {
            if self.periodic[axis] {
                let (a, la) = (lo.get(axis), l.get(axis));
                let x = position.get(axis);
                if x < a || x >= a + la {
                    let mut wrapped = a + (x - a).rem_euclid(la);
                    // rem_euclid can round up to exactly la for x just below a.
                    if wrapped >= a + la {
                        wrapped = a;
                    }
                    position.set(axis, wrapped);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    fn sheared() -> Boundaries<DVec2> {
        Boundaries {
            domain: Some((DVec2::ZERO, DVec2::new(10.0, 5.0))),
            periodic: [true, true, false],
            lees_edwards: Some(LeesEdwards {
                shear_rate: 0.1,
                flow_axis: 0,
                gradient_axis: 1,
            }),
        }
    }

    #[test]
    fn periodic_minimum_image() {
        let b = Boundaries {
            lees_edwards: None,
            ..sheared()
        };
        let d = b.separation(DVec2::new(9.5, 4.8), DVec2::new(0.5, 0.2), 0.0);
        assert!((d - DVec2::new(-1.0, -0.4)).length() < 1e-12);
    }

    #[test]
    fn lees_edwards_image_slides() {
        // At t = 2 the image above is shifted by γ̇ L_y t = 0.1·5·2 = 1 along x.
        let b = sheared();
        assert!((b.shear_offset(2.0) - 1.0).abs() < 1e-12);
        // A particle near the top at x = 3 sees the image of one near the bottom at x = 3
        // shifted to x = 4: separation (3 − 4, 4.9 − 5.1) = (−1, −0.2).
        let d = b.separation(DVec2::new(3.0, 4.9), DVec2::new(3.0, 0.1), 2.0);
        assert!((d - DVec2::new(-1.0, -0.2)).length() < 1e-12, "{d:?}");
        // Its image moves at +γ̇ L_y = 0.5 relative to the box.
        let dv = b.relative_velocity(
            DVec2::new(3.0, 4.9),
            DVec2::new(3.0, 0.1),
            DVec2::ZERO,
            DVec2::ZERO,
        );
        assert!((dv - DVec2::new(-0.5, 0.0)).length() < 1e-12);
        // Leaving through the top re-enters at the bottom, shifted back and slowed.
        let (mut p, mut v) = (DVec2::new(3.0, 5.2), DVec2::new(0.0, 1.0));
        b.wrap(&mut p, &mut v, 2.0);
        assert!((p - DVec2::new(2.0, 0.2)).length() < 1e-12, "{p:?}");
        assert!((v - DVec2::new(-0.5, 1.0)).length() < 1e-12);
    }
}

//! The frame the box-counting grids are laid in: the coordinate axes of the input, or the
//! axes of the set's minimal bounding box, which move with the set.
//!
//! A grid laid along the coordinate axes sees a rotated set differently from the same set
//! unrotated: a straight edge of the set crosses an oblique grid through about L/ℓ extra
//! boxes, so a rotated filled square reads 1.9 instead of 2 and a rotated Sierpinski carpet
//! up to 0.12 off. Attached to the set's own minimal bounding box, the grid turns and moves
//! with the set, and the count depends on the set alone.

mod planar;
mod spatial;

use std::borrow::Cow;

use granular_core::{PointSet, Vector};

use crate::error::FractalError;
use spatial::{Axes, P};

/// Which frame the box-counting grids are laid in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum GridFrame {
    /// The coordinate axes of the input, the grid starting at the lower corner of the
    /// axis-aligned box holding the set. Right for sets aligned with the axes by
    /// construction (lattice data); a rotated set with straight edges reads differently.
    Axes,
    /// The axes of the set's minimal bounding box: in 2D the minimum-area rectangle (exact,
    /// by rotating calipers over the convex hull), in 3D a minimal-volume box found by local
    /// search over rotations from many starts, refined to 10⁻¹⁰ rad. A rigid motion of the set
    /// moves the frame with it, so the answer is invariant up to roundoff. The default.
    ///
    /// The frame is fixed to the set: axes ordered by decreasing extent, each pointing
    /// towards the set's skewed side (positive third moment of the projections); where the
    /// set gives no preference (equal extents, a symmetric projection) the axis nearest the
    /// matching coordinate axis is taken, and a frame within 10⁻⁹ of the coordinate axes is
    /// the coordinate axes, so an aligned set is counted exactly as with [`GridFrame::Axes`].
    /// It is computed once per estimate, O(N log N) at worst in 2D (the hull's sort, on the
    /// points not excluded by an eight-point polygon) and O(N) passes in 3D.
    #[default]
    MinimalBox,
}

impl GridFrame {
    /// The frame's axes for `set`, as unit vectors in the set's coordinates (the coordinate
    /// axes for [`GridFrame::Axes`]).
    ///
    /// ```
    /// use granular_fractal::{GridFrame, test_fractals::{self, RigidMotion, Rotation}};
    /// use glam::DVec2;
    /// let square = test_fractals::filled_square::<DVec2>(5)?;
    /// let turned = square.moved(&RigidMotion::new(Rotation::about_z(0.4), DVec2::new(7.0, 3.0)));
    /// let axes = GridFrame::MinimalBox.axes(&turned)?;
    /// // Along the square's sides, whichever two.
    /// let side = DVec2::from_angle(0.4);
    /// assert!(axes.iter().all(|a| a.dot(side).abs() > 1.0 - 1e-12 || a.dot(side).abs() < 1e-12));
    /// # Ok::<(), granular_fractal::FractalError>(())
    /// ```
    ///
    /// # Errors
    /// A set that cannot be measured: empty, one point, all points equal, or non-finite
    /// coordinates or radii.
    pub fn axes<V: Vector, S: PointSet<V> + ?Sized>(self, set: &S) -> Result<Vec<V>, FractalError> {
        crate::geometry::validate(set)?;
        let frame = self.frame(set.positions());
        Ok((0..V::DIM)
            .map(|a| match frame.axes {
                Some(axes) => V::from_fn(|k| axes[a][k]),
                None => V::unit(a),
            })
            .collect())
    }

    /// The frame for a validated set of positions.
    pub(crate) fn frame<V: Vector>(self, positions: &[V]) -> Frame<V> {
        let n = positions.len().max(1) as f64;
        let centre = positions.iter().fold(V::ZERO, |s, &p| s + p) * (1.0 / n);
        let axes = match self {
            Self::Axes => None,
            Self::MinimalBox => {
                let found = if V::DIM == 2 {
                    planar_axes(positions, centre)
                } else {
                    let points = spatial::centred(positions, centre);
                    let radius = points
                        .iter()
                        .map(|p| (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt())
                        .fold(0.0, f64::max);
                    spatial::minimal_box_axes(&points, radius)
                };
                fixed_to_the_set(found, positions, centre)
            }
        };
        Frame { centre, axes }
    }
}

/// The minimum-area rectangle's sides as the first two axes.
fn planar_axes<V: Vector>(positions: &[V], centre: V) -> Axes {
    let points = positions.iter().map(move |&p| {
        let d = p - centre;
        [d.get(0), d.get(1)]
    });
    let hull = planar::convex_hull(points);
    let [x, y] = planar::minimal_rectangle_side(&hull).unwrap_or([1.0, 0.0]);
    [[x, y, 0.0], [-y, x, 0.0], [0.0, 0.0, 1.0]]
}

/// Orders and orients `axes` by the set itself (see [`GridFrame::MinimalBox`]); `None` if the
/// result is the coordinate frame.
fn fixed_to_the_set<V: Vector>(mut axes: Axes, positions: &[V], centre: V) -> Option<Axes> {
    let d = V::DIM;
    let project = |axis: &P, p: V| {
        (0..d)
            .map(|k| axis[k] * (p.get(k) - centre.get(k)))
            .sum::<f64>()
    };
    let mut extent = [0.0; 3];
    let mut m2 = [0.0; 3];
    let mut m3 = [0.0; 3];
    for a in 0..d {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for &p in positions {
            let x = project(&axes[a], p);
            lo = lo.min(x);
            hi = hi.max(x);
            m2[a] += x * x;
            m3[a] += x * x * x;
        }
        extent[a] = hi - lo;
    }
    // The coordinate axis an axis is nearest to breaks ties the set leaves open.
    let nearest = |axis: &P| {
        (0..d)
            .max_by(|&i, &j| axis[i].abs().total_cmp(&axis[j].abs()))
            .unwrap_or(0)
    };
    let tie = 1e-9 * extent.iter().copied().fold(0.0, f64::max);
    let mut order: Vec<usize> = (0..d).collect();
    for pass in 0..d {
        for i in 0..d - 1 - pass.min(d - 1) {
            let (a, b) = (order[i], order[i + 1]);
            let swap = if (extent[a] - extent[b]).abs() <= tie {
                nearest(&axes[a]) > nearest(&axes[b])
            } else {
                extent[a] < extent[b]
            };
            if swap {
                order.swap(i, i + 1);
            }
        }
    }
    let mut fixed = axes;
    let n = positions.len() as f64;
    for (slot, &a) in order.iter().enumerate() {
        let (s2, s3) = (m2[a] / n, m3[a] / n);
        let skewed = s3.abs() > 1e-7 * s2.powf(1.5);
        let flip = if skewed {
            s3 < 0.0
        } else {
            axes[a][nearest(&axes[a])] < 0.0
        };
        fixed[slot] = if flip { axes[a].map(|x| -x) } else { axes[a] };
    }
    axes[..d].copy_from_slice(&fixed[..d]);
    let aligned =
        (0..d).all(|a| (0..d).all(|k| (axes[a][k] - f64::from(u8::from(a == k))).abs() < 1e-9));
    (!aligned).then_some(axes)
}

/// A frame: positions relative to a centre, projected on orthonormal axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Frame<V> {
    centre: V,
    /// Rows are the axes; `None` for the coordinate axes.
    axes: Option<Axes>,
}

impl<V: Vector> Frame<V> {
    /// The positions in this frame, borrowed if it is the coordinate frame.
    pub(crate) fn positions<'a>(&self, positions: &'a [V]) -> Cow<'a, [V]> {
        match self.axes {
            None => Cow::Borrowed(positions),
            Some(axes) => Cow::Owned(
                positions
                    .iter()
                    .map(|&p| {
                        let d = p - self.centre;
                        V::from_fn(|a| (0..V::DIM).map(|k| axes[a][k] * d.get(k)).sum())
                    })
                    .collect(),
            ),
        }
    }
}

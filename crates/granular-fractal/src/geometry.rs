//! The validated geometry of a point set: extent, size and particle size, from which every
//! estimator sets its cut-offs.

use granular_core::{CellGrid, PointSet, Vector};

use crate::error::FractalError;

/// Nearest-neighbour distances are measured on at most this many points.
const SPACING_SAMPLE: usize = 512;
/// Upper bound on the cells of the spacing grid (16 MiB of cell heads).
const SPACING_CELLS: f64 = (1u64 << 22) as f64;

/// How the particle size of a set was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum ParticleSizeSource {
    /// Twice the mean radius the set carries.
    Radii,
    /// The median distance from a point to its nearest distinct neighbour.
    NearestNeighbour,
    /// Given by the caller.
    Given,
}

/// Extent, size and particle size of a validated point set.
///
/// The *set size* is the largest side of the axis-aligned box holding the bodies (positions
/// widened by their radii, if any); no scale above it is ever measured. The *particle size* is
/// the unit of the lower cut-off.
///
/// ```
/// use granular_fractal::SetGeometry;
/// use granular_core::PointCloud;
/// use glam::DVec2;
/// let set = PointCloud::new(vec![DVec2::ZERO, DVec2::new(3.0, 0.0), DVec2::new(3.0, 1.0)]);
/// let g = SetGeometry::of(&set)?;
/// assert_eq!(g.size(), 3.0);
/// assert_eq!(g.particle_size(), 1.0); // median nearest-neighbour distance
/// # Ok::<(), granular_fractal::FractalError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SetGeometry<V> {
    lo: V,
    hi: V,
    body_lo: V,
    body_hi: V,
    len: usize,
    particle_size: f64,
    source: ParticleSizeSource,
}

impl<V: Vector> SetGeometry<V> {
    /// Validates `set` and measures it.
    ///
    /// # Errors
    /// An empty set, a single point, NaN or infinite coordinates, bad radii, or all points at
    /// one position.
    pub fn of<S: PointSet<V> + ?Sized>(set: &S) -> Result<Self, FractalError> {
        let positions = set.positions();
        let radii = validate(set)?;
        let (lo, hi, body_lo, body_hi) = body_bounds(positions, radii);
        let mean_radius = radii.map_or(0.0, |r| r.iter().sum::<f64>() / r.len() as f64);
        let (particle_size, source) = if mean_radius > 0.0 {
            (2.0 * mean_radius, ParticleSizeSource::Radii)
        } else {
            (
                median_spacing(positions, lo, hi),
                ParticleSizeSource::NearestNeighbour,
            )
        };
        Ok(Self {
            lo,
            hi,
            body_lo,
            body_hi,
            len: positions.len(),
            particle_size,
            source,
        })
    }

    /// Replaces the particle size by a known one.
    ///
    /// # Errors
    /// A size that is not finite and positive.
    pub fn with_particle_size(mut self, size: f64) -> Result<Self, FractalError> {
        self.particle_size = granular_core::params::positive("particle size", size)?;
        self.source = ParticleSizeSource::Given;
        Ok(self)
    }

    /// The same geometry with the boxes measured on `positions`, the set's positions in
    /// another orthonormal frame (the particle size is unchanged by a rigid motion).
    pub(crate) fn in_frame(self, positions: &[V], radii: Option<&[f64]>) -> Self {
        let (lo, hi, body_lo, body_hi) = body_bounds(positions, radii);
        Self {
            lo,
            hi,
            body_lo,
            body_hi,
            ..self
        }
    }

    /// Lower corner of the box holding the positions.
    #[must_use]
    pub fn lower_corner(&self) -> V {
        self.lo
    }

    /// Upper corner of the box holding the positions.
    #[must_use]
    pub fn upper_corner(&self) -> V {
        self.hi
    }

    /// Lower corner of the box holding the bodies (positions widened by their radii).
    #[must_use]
    pub fn body_lower_corner(&self) -> V {
        self.body_lo
    }

    /// Sides of the box holding the bodies.
    #[must_use]
    pub fn body_extent(&self) -> V {
        self.body_hi - self.body_lo
    }

    /// The set size: the largest side of the box holding the bodies.
    #[must_use]
    pub fn size(&self) -> f64 {
        self.body_extent().max_element()
    }

    /// The particle size, unit of the lower cut-off.
    #[must_use]
    pub fn particle_size(&self) -> f64 {
        self.particle_size
    }

    /// How the particle size was found.
    #[must_use]
    pub fn particle_size_source(&self) -> ParticleSizeSource {
        self.source
    }

    /// Number of points.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Always false: a validated set has at least two points.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// True if the ball of `radius` around `p` stays inside the set's extent.
    ///
    /// "Inside" is checked on every axis along which the box holding the positions is wider
    /// than the ball's diameter; along a narrower axis (a line's width, a thin curve's
    /// height) the set does not fill the ball at this scale anyway, and requiring it would
    /// leave no centre.
    #[must_use]
    pub fn inside(&self, p: V, radius: f64) -> bool {
        (0..V::DIM).all(|a| {
            let (lo, hi) = (self.lo.get(a), self.hi.get(a));
            hi - lo < 2.0 * radius || (p.get(a) - lo >= radius && hi - p.get(a) >= radius)
        })
    }
}

/// Checks the points and radii, returning the radii.
pub(crate) fn validate<V: Vector, S: PointSet<V> + ?Sized>(
    set: &S,
) -> Result<Option<&[f64]>, FractalError> {
    let positions = set.positions();
    match positions.len() {
        0 => return Err(FractalError::EmptySet),
        1 => return Err(FractalError::TooFewPoints { got: 1, min: 2 }),
        _ => {}
    }
    if let Some(index) = positions.iter().position(|p| !p.is_finite()) {
        return Err(FractalError::NonFinitePoint {
            index,
            position: positions[index].to_array3(),
        });
    }
    let radii = set.radii();
    if let Some(r) = radii {
        if r.len() != positions.len() {
            return Err(FractalError::RadiiLength {
                positions: positions.len(),
                radii: r.len(),
            });
        }
        if let Some(index) = r.iter().position(|a| !(a.is_finite() && *a >= 0.0)) {
            return Err(FractalError::BadRadius {
                index,
                radius: r[index],
            });
        }
    }
    let first = positions[0];
    if positions.iter().all(|&p| p == first) {
        return Err(FractalError::Degenerate {
            count: positions.len(),
            position: first.to_array3(),
        });
    }
    Ok(radii)
}

/// The boxes holding the positions and the bodies (positions widened by their radii).
fn body_bounds<V: Vector>(positions: &[V], radii: Option<&[f64]>) -> (V, V, V, V) {
    let (lo, hi) = bounds(positions);
    let (body_lo, body_hi) = match radii {
        Some(r) => positions.iter().zip(r).fold(
            (V::splat(f64::INFINITY), V::splat(f64::NEG_INFINITY)),
            |(l, h), (&p, &a)| (l.min(p - V::splat(a)), h.max(p + V::splat(a))),
        ),
        None => (lo, hi),
    };
    (lo, hi, body_lo, body_hi)
}

fn bounds<V: Vector>(positions: &[V]) -> (V, V) {
    positions.iter().fold(
        (V::splat(f64::INFINITY), V::splat(f64::NEG_INFINITY)),
        |(l, h), &p| (l.min(p), h.max(p)),
    )
}

/// Median over a strided sample of the distance from a point to its nearest distinct
/// neighbour, found with a cell grid of about one point per cell.
fn median_spacing<V: Vector>(positions: &[V], lo: V, hi: V) -> f64 {
    let n = positions.len();
    let size = (hi - lo).max_element();
    let mut side = size / (n as f64).powf(1.0 / V::DIM as f64);
    let cells = |side: f64| {
        (0..V::DIM)
            .map(|a| (hi.get(a) - lo.get(a)) / side + 3.0)
            .product::<f64>()
    };
    while cells(side) > SPACING_CELLS {
        side *= 2.0;
    }
    let pad = V::splat(side);
    let Ok(mut grid) = CellGrid::new(lo - pad, hi + pad, side, [false; 3]) else {
        return size;
    };
    grid.rebuild(positions);
    let stride = n.div_ceil(SPACING_SAMPLE).max(1);
    let mut nearest: Vec<f64> = (0..n)
        .step_by(stride)
        .map(|i| {
            let p = positions[i];
            let mut r = side;
            // An isolated point is given the search limit: it only has to rank above the
            // typical spacing for the median.
            while r <= 64.0 * side {
                let mut best = f64::INFINITY;
                grid.for_each_within(p, r, positions, |_, _, d2| {
                    if d2 > 0.0 && d2 < best {
                        best = d2;
                    }
                });
                if best.is_finite() {
                    return best.sqrt();
                }
                r *= 2.0;
            }
            64.0 * side
        })
        .collect();
    nearest.sort_unstable_by(f64::total_cmp);
    nearest[nearest.len() / 2]
}

//! The sandbox method: the mass M(L) within distance L of centres in the set, M(L) ~ L^D.

use granular_core::{PointSet, Vector};

use crate::error::FractalError;
use crate::estimate::{Curve, Estimate, Method, Relation, ScalePoint};
use crate::estimator::{Estimator, common_setters, self_similar_setter};
use crate::fit::FitRange;
use crate::frame::GridFrame;
use crate::frozen_core::FrozenCore;
use crate::radial::{self, BatchSums, Bins};
use crate::scales::Scales;
use crate::tree::KdTree;

/// How the masses around the centres are averaged at each radius.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum SandboxAverage {
    /// ⟨M(L)⟩, the arithmetic mean: the sandbox of Tél, Fülöp and Vicsek (1989) at q = 2.
    /// With centres drawn uniformly from the points it scales with the correlation
    /// dimension D₂, which equals D for a uniform (mono)fractal. The default.
    Arithmetic,
    /// exp⟨ln M(L)⟩, the geometric mean: less sensitive to dense clumps; scales with the
    /// information dimension D₁ on a multifractal measure.
    Geometric,
}

/// The frame in which the sandbox judges a set's core, in 2D and 3D. In 2D the minimal
/// rectangle is exact and moves with the set, so a rigid motion picks the same centres with
/// the same reach (but for lattice points that roundoff moves across the core's edge); in 3D
/// the minimal box of a cross lies oblique to its arms, and a core judged there reads the
/// 3D Vicsek fractal 0.07 high, so the core is judged on the axis-aligned box.
const CORE_FRAME: [GridFrame; 2] = [GridFrame::MinimalBox, GridFrame::Axes];

/// Where the sandbox places its centres.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
enum Core {
    /// About the set's growth seed if it has one ([`PointSet::growth_seed`]), else the box.
    Auto,
    /// Inside the box holding the points.
    Box,
    /// Inside the frozen core about point `seed`, of radius `fraction` of the cluster's.
    Radial { seed: usize, fraction: f64 },
}

/// The sandbox method.
///
/// On a cluster grown from a seed (one whose [`PointSet::growth_seed`] names it, as a radial
/// `granular_aggregation::Cluster` does, or after [`Sandbox::radial`]) the centres and balls
/// stay instead inside its frozen core, the ball about the seed of half the cluster's radius
/// R ([`crate::frozen_core`]): the centres are drawn from the points within R/4 of the seed
/// and the radii run from the lower cut-off to R/8 (at most the upper cut-off), so every ball
/// lies within 3R/8 of the seed and every centre reaches every radius. The growing tips near
/// R, which hold less mass than the fractal would, are never reached.
///
/// Up to `centres` centres are drawn uniformly from the points whose smallest ball stays
/// inside the set's extent (all of them if there are fewer), and each centre is used up to
/// its largest ball that stays inside (see [`crate::SetGeometry::inside`]; the extent is the
/// box holding the points, in 2D in the frame of their minimal rectangle, which moves with the
/// set, in 3D along the coordinate axes): no ball reaches past the edge of the set, where
/// the mass would fall short, and at small radii the centres sample the whole set, not only
/// its middle. The masses, counted as the number of
/// points within L including the centre, are averaged by [`SandboxAverage`] over the
/// centres that reach L; radii reached by fewer than 8 centres are dropped. The scatter
/// between 8 batches of centres gives [`Estimate::sampling_error`].
///
/// Where the set's copies touch along large contacts (the Menger sponge's carpet faces), a
/// ball near a contact reaches into both copies and the slope reads low up to a good
/// fraction of the set size: lower the upper cut-off (`Cutoff::SetFraction(1.0 / 12.0)`
/// reads the sponge within 0.02 at 6.4·10⁷ points, where L/4 is 0.03 low).
///
/// ```
/// use granular_fractal::{Estimator, Sandbox, test_fractals};
/// let triangle = test_fractals::sierpinski_triangle(9)?;
/// let e = Sandbox::default().estimate(&triangle)?;
/// assert!((e.dimension() - triangle.dimension()).abs() < 0.05, "{e}");
/// assert!(e.sampling_error().is_some());
/// # Ok::<(), granular_fractal::FractalError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Sandbox {
    scales: Scales,
    centres: usize,
    seed: u64,
    average: SandboxAverage,
    fit: FitRange,
    core: Core,
}

impl Default for Sandbox {
    /// 24 radii from 4 particle sizes to a quarter of the set size, 1000 centres, seed 0,
    /// arithmetic mean, automatic range with tolerance 0.15.
    fn default() -> Self {
        Self {
            scales: Scales::standard(4.0, 0.25, 24),
            centres: 1000,
            seed: 0,
            average: SandboxAverage::Arithmetic,
            fit: FitRange::default_auto(),
            core: Core::Auto,
        }
    }
}

common_setters!(Sandbox, "sandbox");
self_similar_setter!(
    Sandbox,
    "let e = granular_fractal::Sandbox::default().self_similar(1.0 / 3.0, 4)?.estimate(&dust)?;"
);

impl Sandbox {
    /// Sets the largest number of centres.
    ///
    /// # Errors
    /// Fewer than 2 centres.
    pub fn centres(mut self, centres: usize) -> Result<Self, FractalError> {
        if centres < 2 {
            return Err(granular_core::ParameterError::TooFew {
                name: "sandbox centres",
                value: centres,
                min: 2,
            }
            .into());
        }
        self.centres = centres;
        Ok(self)
    }

    /// Sets the seed of the centre sampling.
    #[must_use]
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Sets the average.
    #[must_use]
    pub fn average(mut self, average: SandboxAverage) -> Self {
        self.average = average;
        self
    }

    /// Places the centres in the frozen core about point `seed` (the set's first point for a
    /// cluster in growth order), whatever the set says of its growth.
    ///
    /// ```
    /// use granular_fractal::{Estimator, Sandbox, test_fractals};
    /// let square = test_fractals::filled_square::<glam::DVec2>(8)?.grown_from_centre();
    /// let e = Sandbox::default().radial(0).estimate(&square)?;
    /// assert!((e.dimension() - 2.0).abs() < 0.02, "{e}");
    /// # Ok::<(), granular_fractal::FractalError>(())
    /// ```
    #[must_use]
    pub fn radial(mut self, seed: usize) -> Self {
        self.core = Core::Radial {
            seed,
            fraction: crate::frozen_core::CORE_FRACTION,
        };
        self
    }

    /// Places the centres inside the set's bounding box even on a set grown from a seed.
    #[must_use]
    pub fn bounding_box(mut self) -> Self {
        self.core = Core::Box;
        self
    }

    /// The frozen core the centres are drawn from, if they are drawn from one.
    fn frozen_core<V: Vector, S: PointSet<V> + ?Sized>(
        &self,
        set: &S,
    ) -> Result<Option<FrozenCore<V>>, FractalError> {
        let (seed, fraction) = match self.core {
            Core::Box => return Ok(None),
            Core::Radial { seed, fraction } => (seed, fraction),
            Core::Auto => match set.growth_seed() {
                Some(seed) => (seed, crate::frozen_core::CORE_FRACTION),
                None => return Ok(None),
            },
        };
        FrozenCore::of("sandbox", set.positions(), seed, fraction).map(Some)
    }
}

impl Estimator for Sandbox {
    fn method(&self) -> Method {
        Method::Sandbox
    }

    fn estimate<V: Vector, S: PointSet<V> + ?Sized>(
        &self,
        set: &S,
    ) -> Result<Estimate, FractalError> {
        let method = Method::Sandbox;
        let geometry = self.scales.geometry(set)?;
        let core = self.frozen_core(set)?;
        let radii = match &core {
            None => self.scales.lengths(method.name(), &geometry)?,
            Some(core) => {
                let (lower, upper) = self.scales.resolve(method.name(), &geometry)?;
                let upper = upper.min(core.largest_radius());
                if lower >= upper {
                    return Err(FractalError::TooFewScales {
                        method: method.name(),
                        got: 0,
                        lower,
                        upper,
                    });
                }
                crate::scales::geometric(lower, upper, self.scales.count())
            }
        };
        let bins = Bins::new(radii);
        let framed;
        let (positions, centres) = match core {
            None => {
                let positions = set.positions();
                framed = CORE_FRAME[V::DIM - 2].frame(positions).positions(positions);
                let geometry = geometry.in_frame(&framed, set.radii());
                let centres = radial::sample_centres(
                    method.name(),
                    &geometry,
                    &framed,
                    &bins,
                    self.centres,
                    self.seed,
                )?;
                (&framed[..], centres)
            }
            Some(core) => {
                let positions = set.positions();
                let centres = radial::sample_centres_by(
                    method.name(),
                    positions,
                    &bins,
                    self.centres,
                    self.seed,
                    |p| core.reach(p, &bins.edges),
                )?;
                (positions, centres)
            }
        };
        let largest = bins.edges[bins.edges.len() - 1];
        let tree = KdTree::new(positions);
        let mut sums = BatchSums::new(bins.edges.len(), centres.index.len());
        radial::for_each_centre(positions, &tree, &centres, &bins, |b, hist| {
            let mut m = 0u64;
            sums.add(
                b,
                hist.iter().map(|&h| {
                    m += h;
                    match self.average {
                        SandboxAverage::Arithmetic => m as f64,
                        SandboxAverage::Geometric => (m as f64).ln(),
                    }
                }),
            );
        });
        let undo = |v: f64| match self.average {
            SandboxAverage::Arithmetic => v,
            SandboxAverage::Geometric => v.exp(),
        };
        let (means, counts) = sums.overall();
        let mut batches: Vec<Vec<f64>> = sums
            .per_batch()
            .into_iter()
            .map(|b| b.into_iter().map(undo).collect())
            .collect();
        let points = bins
            .edges
            .iter()
            .zip(means.into_iter().zip(counts))
            .map(|(&scale, (m, n))| ScalePoint {
                scale,
                measure: if n >= radial::MIN_CENTRES {
                    undo(m)
                } else {
                    f64::NAN
                },
            })
            .collect();
        let mut curve = Curve {
            method,
            relation: Relation::DIRECT,
            cutoffs: (bins.edges[0], largest),
            points,
        };
        curve.retain_positive(&mut batches);
        curve.fit(self.fit, &batches, centres.population)
    }
}

//! The density–density correlation function c(r) ~ r^−α, D = d − α, over every point.

mod fft;
mod window;

use granular_core::{PointSet, Vector};

use crate::error::FractalError;
use crate::estimate::{Curve, Estimate, Method, Relation, ScalePoint};
use crate::estimator::{Estimator, common_setters, self_similar_setter};
use crate::fit::FitRange;
use crate::frame::GridFrame;
use crate::radial::Bins;
use crate::scales::Scales;
use crate::tree::KdTree;

/// The default budget of the occupancy grid in 2D and in 3D: 2^23 cells (64 MiB as its half
/// spectrum) and 2^24 cells (128 MiB).
///
/// A finer grid moves the switch to the grid to smaller radii, where fewer pairs are counted
/// exactly, at the cost of a larger transform. Measured on the 10⁶-particle off-lattice DLA
/// clusters, correlation with its defaults, CPU seconds on one core at a load of 7: in 3D,
/// whose exact pairs lead (≈ 3500 neighbours a point), 2^24 cells take 9.0 s against 11.0 s
/// at 2^23; in 2D 2^24 cells take 1.37–1.50 s against 1.28 s at 2^23 (15 % fewer
/// instructions, but a transform twice as large through memory). D moved by at most 0.002
/// in 2D and 0.0008 in 3D on ten clusters each. A smaller set has fewer exact pairs to save:
/// on a 10⁵-particle 3D cluster 2^24 cells take 3.60·10⁹ instructions against 3.26·10⁹.
pub const DEFAULT_FFT_CELLS: [usize; 2] = [1 << 23, 1 << 24];

/// Shells at least this many grid cells out are counted from the occupancy grid.
const CELLS_PER_SWITCH: f64 = 8.0;

/// The density–density correlation function of a point set.
///
/// c(r) = ⟨ρ(x)ρ(x + r)⟩/ρ̄ is measured as the number of ordered pairs of points at distance
/// in the shell (r₋, r₊], divided by the number of points N (every point is a centre), by
/// the shell's volume and by the edge correction E(r), at the shell's geometric-mean
/// radius; c(r) ~ r^−α and D = d − α. The correction ([`EdgeCorrection`]) is by default
/// none, c(r) of the finite set as it is: right for clusters grown from a seed and sparse
/// fractals, whose mass thins out towards their edge. A set that fills its box on average
/// (a sample of a larger set, a filled square, the carpet) loses the pairs that would reach
/// past the box, and c(r) bends down well below the set size; for it
/// [`EdgeCorrection::Window`] divides by the isotropised set covariance of the box holding
/// the points in the frame of their minimal bounding box ([`GridFrame`]): the fraction of
/// pairs at distance r of a homogeneous set in that box whose both ends lie inside it (the
/// translation correction; docs/theory.md, "Correlation function"). Axes along which the
/// box is narrower than the largest shell (a curve's width) are left out of the window.
///
/// Pairs are counted completely and fast: exactly, through a cell grid, in the shells out to
/// the first radius at least 8 cells of an occupancy grid, and beyond it from the grid's
/// autocorrelation by FFT, all pairs in O(G log G) for G cells (at most
/// [`DEFAULT_FFT_CELLS`] unless set). A pair is then binned at the distance between its
/// cells' corners, within √d cells of its own; over shells many cells wide the errors
/// either way cancel to O((h/r)²) (docs/theory.md).
///
/// Pair distances on an exact fractal cluster at the lengths of its construction, so c(r)
/// wobbles from shell to shell; the local slopes average over a factor 4 in r, and
/// [`Correlation::self_similar`] fits the wobble out.
///
/// ```
/// use granular_fractal::{Correlation, Estimator, test_fractals};
/// let triangle = test_fractals::sierpinski_triangle(10)?;
/// let e = Correlation::default().estimate(&triangle)?;
/// assert!((e.dimension() - triangle.dimension()).abs() < 0.05, "{e}");
/// # Ok::<(), granular_fractal::FractalError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Correlation {
    scales: Scales,
    fit: FitRange,
    frame: GridFrame,
    edge: EdgeCorrection,
    /// The occupancy grid's budget; `None`: [`DEFAULT_FFT_CELLS`] of the set's dimension.
    fft_cells: Option<usize>,
}

/// How the shell counts are corrected for the pairs the set's finite extent cuts off.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum EdgeCorrection {
    /// None: c(r) of the finite set itself. Right for a cluster grown from a seed, whose
    /// density falls off outward so that no box is its window, and for sparse fractals
    /// (Vicsek, Cantor dusts, the Koch curve, the triangle); the automatic range stops below
    /// the bend at the set size. The default.
    None,
    /// Divided by the isotropised set covariance of the window (the box holding the points
    /// in the estimator's frame): right for a set that fills its box homogeneously on
    /// average (a filled square, a line, the carpet, a sample of a larger set); it
    /// over-corrects a set that leaves much of its box empty (the triangle reads 0.05 high).
    Window,
}

impl Default for Correlation {
    /// 24 shells from 4 particle sizes to a quarter of the set size, no edge correction
    /// (the window, if set, in the minimal-box frame), [`DEFAULT_FFT_CELLS`], automatic range
    /// with tolerance 0.15.
    fn default() -> Self {
        Self {
            scales: Scales::standard(4.0, 0.25, 24),
            fit: FitRange::default_auto(),
            frame: GridFrame::MinimalBox,
            edge: EdgeCorrection::None,
            fft_cells: None,
        }
    }
}

common_setters!(Correlation, "correlation estimator");
self_similar_setter!(
    Correlation,
    "let e = granular_fractal::Correlation::default().self_similar(1.0 / 3.0, 4)?.estimate(&dust)?;"
);

impl Correlation {
    /// Sets the frame whose axis-aligned box is the window of the edge correction.
    #[must_use]
    pub fn frame(mut self, frame: GridFrame) -> Self {
        self.frame = frame;
        self
    }

    /// Sets the edge correction.
    #[must_use]
    pub fn edge_correction(mut self, edge: EdgeCorrection) -> Self {
        self.edge = edge;
        self
    }

    /// Sets the largest number of cells of the occupancy grid (more cells: finer cells,
    /// more shells counted from the grid, fewer exactly).
    ///
    /// # Errors
    /// Fewer than 2^10 cells.
    pub fn fft_cells(mut self, cells: usize) -> Result<Self, FractalError> {
        if cells < 1 << 10 {
            return Err(granular_core::ParameterError::TooFew {
                name: "occupancy grid cells",
                value: cells,
                min: 1 << 10,
            }
            .into());
        }
        self.fft_cells = Some(cells);
        Ok(self)
    }
}

/// Volume of the unit ball in `d` dimensions (2 or 3).
fn ball_volume(d: usize) -> f64 {
    if d == 2 {
        core::f64::consts::PI
    } else {
        4.0 / 3.0 * core::f64::consts::PI
    }
}

impl Estimator for Correlation {
    fn method(&self) -> Method {
        Method::Correlation
    }

    fn estimate<V: Vector, S: PointSet<V> + ?Sized>(
        &self,
        set: &S,
    ) -> Result<Estimate, FractalError> {
        let method = Method::Correlation;
        let geometry = self.scales.geometry(set)?;
        let mut edges = self.scales.lengths(method.name(), &geometry)?;
        if self.scales.commensurate().is_none() {
            // One more edge than shells, so that there are as many shells as scales asked. A
            // commensurate series keeps its edges: the shells' geometric-mean radii then
            // repeat their phases too.
            let (lo, hi) = (edges[0], edges[edges.len() - 1]);
            edges = crate::scales::geometric(lo, hi, edges.len() + 1);
        }
        let positions = set.positions();
        let framed = self.frame.frame(positions).positions(positions);
        let (lo, hi) = bounds(&framed);
        let largest = edges[edges.len() - 1];
        let sides: Vec<f64> = (0..V::DIM)
            .map(|a| hi.get(a) - lo.get(a))
            .filter(|&s| s >= largest)
            .collect();
        let bins = Bins::new(edges);
        let pairs = PairCounter {
            bins: &bins,
            budget: self.fft_cells.unwrap_or(DEFAULT_FFT_CELLS[V::DIM - 2]),
        }
        .count(positions, &framed, lo, hi);
        let n = positions.len() as f64;
        let e = &bins.edges;
        let d = V::DIM as i32;
        let points = (1..e.len())
            .map(|k| {
                let scale = (e[k] * e[k - 1]).sqrt();
                let shell = ball_volume(V::DIM) * (e[k].powi(d) - e[k - 1].powi(d));
                let correction = match self.edge {
                    EdgeCorrection::Window => window::covariance_fraction(&sides, scale),
                    EdgeCorrection::None => 1.0,
                };
                ScalePoint {
                    scale,
                    measure: pairs[k] / (n * shell * correction),
                }
            })
            .collect();
        let mut curve = Curve {
            method,
            relation: Relation::embedding(V::DIM),
            cutoffs: (e[0], largest),
            points,
        };
        curve.retain_positive(&mut []);
        curve.fit(self.fit, &[], 1.0)
    }
}

/// Lower and upper corner of the box holding `positions`.
fn bounds<V: Vector>(positions: &[V]) -> (V, V) {
    positions.iter().fold(
        (V::splat(f64::INFINITY), V::splat(f64::NEG_INFINITY)),
        |(l, h), &p| (l.min(p), h.max(p)),
    )
}

/// Ordered pair counts per bin, exact at small distances and from the occupancy grid's
/// autocorrelation beyond.
struct PairCounter<'a> {
    bins: &'a Bins,
    budget: usize,
}

impl PairCounter<'_> {
    /// Ordered pairs per bin (bin k: distances in (edges[k−1], edges[k]]).
    fn count<V: Vector>(&self, positions: &[V], framed: &[V], lo: V, hi: V) -> Vec<f64> {
        let e = &self.bins.edges;
        let last = e.len() - 1;
        let largest = e[last];
        let (h, padded, reach) = self.grid(lo, hi);
        // The last bin counted exactly: the first edge at least 8 cells out.
        let switch = e
            .iter()
            .position(|&r| r >= CELLS_PER_SWITCH * h)
            .unwrap_or(last);
        let mut pairs = vec![0.0; e.len()];
        KdTree::new(positions).pair_counts(self.bins, switch, &mut pairs);
        if switch == last {
            return pairs;
        }
        let mut occupancy = fft::Occupancy::new(padded);
        let mut cell = vec![0usize; V::DIM];
        for &p in framed {
            for (a, c) in cell.iter_mut().enumerate() {
                *c = ((p.get(a) - lo.get(a)) / h).floor().max(0.0) as usize;
            }
            occupancy.add(&cell);
        }
        occupancy.autocorrelate(&reach);
        let (inner2, outer2) = (e[switch] * e[switch], largest * largest);
        occupancy.for_each_offset(&reach, |v, count| {
            let d2 = v.iter().map(|&c| (c as f64 * h).powi(2)).sum::<f64>();
            if d2 > inner2
                && d2 <= outer2
                && let Some(b) = self.bins.of(d2)
            {
                // Roundoff of the transform leaves ~10⁻⁹ where no pair is.
                pairs[b] += count.round();
            }
        });
        pairs
    }

    /// Cell side, padded cells per axis and the largest offset per axis of the occupancy
    /// grid: the finest side from an eighth of the first edge up whose padded grid fits the
    /// budget.
    fn grid<V: Vector>(&self, lo: V, hi: V) -> (f64, Vec<usize>, Vec<usize>) {
        let largest = self.bins.edges[self.bins.edges.len() - 1];
        let layout = |h: f64| {
            let reach_all = (largest / h).ceil() as usize;
            let mut padded = Vec::with_capacity(V::DIM);
            let mut reach = Vec::with_capacity(V::DIM);
            for a in 0..V::DIM {
                let n = ((hi.get(a) - lo.get(a)) / h).floor() as usize + 1;
                let r = reach_all.min(n - 1);
                // The first axis is packed into pairs of reals: even.
                padded.push(if a == 0 {
                    fft::smooth_even_size(n + r)
                } else {
                    fft::smooth_size(n + r)
                });
                reach.push(r);
            }
            (padded, reach)
        };
        let mut h = self.bins.edges[0] / CELLS_PER_SWITCH;
        loop {
            let (padded, reach) = layout(h);
            let cells = padded.iter().map(|&n| n as f64).product::<f64>();
            if cells <= self.budget as f64 {
                return (h, padded, reach);
            }
            h *= 1.1;
        }
    }
}

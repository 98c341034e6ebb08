//! Generalized dimensions D_q and the f(α) spectrum of a measure on a point set.
//!
//! A [`Measure`] gives each point a non-negative weight (a growth probability, a hit count,
//! a mass). Its generalized dimensions D_q weigh the regions of the support by μ^q: D_0 is
//! the dimension of the support, D_1 the information dimension, D_2 the correlation
//! dimension; q > 1 favours the dense parts and q < 0 the sparse ones. The mass exponent is
//! τ(q) = (q − 1)·D_q and the singularity spectrum f(α) is its Legendre transform,
//! α = dτ/dq, f = qα − τ. Two independent estimators:
//!
//! - [`BoxMoments`]: the moments Z_q(ℓ) = Σ_boxes p^q of the box masses, Z_q ~ ℓ^τ(q), and
//!   f(α) directly from the μ_q-weighted averages of ln p (Chhabra and Jensen 1989);
//! - [`FixedMass`]: the radii r(p) of the balls around μ-distributed centres that hold mass
//!   p, ⟨r(p)^−τ⟩ ~ p^{1−q} (Badii and Politi 1985), solved for τ at each q.
//!
//! ```
//! use granular_fractal::multifractal::{BoxMoments, standard_q};
//! use granular_fractal::test_fractals;
//! let cascade = test_fractals::binomial_cascade(14, 0.3)?;
//! let spectrum = BoxMoments::default().spectrum(cascade.measure(), &standard_q())?;
//! for point in spectrum.points().iter().filter(|p| (0.0..=4.0).contains(&p.q)) {
//!     let exact = cascade.generalized_dimension(point.q);
//!     assert!((point.dimension - exact).abs() < 0.02, "D_{} = {point:?}", point.q);
//! }
//! # Ok::<(), granular_fractal::FractalError>(())
//! ```

mod box_moments;
mod fixed_mass;

pub use box_moments::BoxMoments;
pub use fixed_mass::{FixedMass, RESOLVED};

use granular_core::{ParameterError, PointSet, Vector};

use crate::error::FractalError;

/// The orders q from −4 to 8 in steps of 1/2: the range the spectrum is validated over.
#[must_use]
pub fn standard_q() -> Vec<f64> {
    (-8..=16).map(|k| 0.5 * f64::from(k)).collect()
}

/// A measure on a point set: the points of positive weight and their weights as fractions
/// of the total.
///
/// ```
/// use granular_fractal::multifractal::Measure;
/// use granular_core::PointSet;
/// use glam::DVec2;
/// let m = Measure::new(vec![DVec2::ZERO, DVec2::X, DVec2::Y], &[3.0, 1.0, 0.0])?;
/// assert_eq!(m.len(), 2); // the support: the zero weight is dropped
/// assert_eq!(m.weights(), &[0.75, 0.25]);
/// # Ok::<(), granular_fractal::FractalError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Measure<V> {
    positions: Vec<V>,
    weights: Vec<f64>,
}

impl<V: Vector> Measure<V> {
    /// The measure with `weights[i]` at `positions[i]`; points of zero weight are left out.
    ///
    /// # Errors
    /// Lengths that differ, a weight that is negative or not finite, a non-finite position,
    /// or fewer than two points of positive weight at distinct positions.
    pub fn new(positions: Vec<V>, weights: &[f64]) -> Result<Self, FractalError> {
        if positions.len() != weights.len() {
            return Err(ParameterError::Inconsistent {
                what: format!(
                    "a measure needs one weight per point: {} points, {} weights",
                    positions.len(),
                    weights.len()
                ),
            }
            .into());
        }
        for &w in weights {
            granular_core::params::non_negative("measure weight", w)?;
        }
        let (positions, weights): (Vec<V>, Vec<f64>) = positions
            .into_iter()
            .zip(weights.iter().copied())
            .filter(|&(_, w)| w > 0.0)
            .unzip();
        crate::geometry::validate(&positions)?;
        let total: f64 = weights.iter().sum();
        let weights = weights.into_iter().map(|w| w / total).collect();
        Ok(Self { positions, weights })
    }

    /// The measure from hit counts (a harmonic-measure probe's tally), `counts[i]` at
    /// `positions[i]`.
    ///
    /// # Errors
    /// As [`Measure::new`].
    pub fn from_counts(positions: &[V], counts: &[u64]) -> Result<Self, FractalError> {
        let w: Vec<f64> = counts.iter().map(|&c| c as f64).collect();
        Self::new(positions.to_vec(), &w)
    }

    /// The uniform measure on a point set: every point weighs 1/N.
    ///
    /// # Errors
    /// As [`Measure::new`].
    pub fn uniform<S: PointSet<V> + ?Sized>(set: &S) -> Result<Self, FractalError> {
        Self::new(set.positions().to_vec(), &vec![1.0; set.len()])
    }

    /// The weights of the support's points, summing to 1.
    #[must_use]
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }
}

impl<V: Vector> PointSet<V> for Measure<V> {
    fn positions(&self) -> &[V] {
        &self.positions
    }
}

/// Which estimator produced a [`Spectrum`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum SpectrumMethod {
    /// Box-counting moments, [`BoxMoments`].
    BoxMoments,
    /// Fixed-mass radii, [`FixedMass`].
    FixedMass,
}

/// The spectrum at one order q.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SpectrumPoint {
    /// The order q.
    pub q: f64,
    /// The generalized dimension D_q.
    pub dimension: f64,
    /// Standard error of D_q from the least-squares fit.
    pub fit_error: f64,
    /// Half the spread of D_q over the family of fit ranges (ends moved by a factor 2).
    pub systematic_error: f64,
    /// The mass exponent τ(q) = (q − 1)·D_q.
    pub tau: f64,
    /// The singularity strength α(q) = dτ/dq.
    pub alpha: f64,
    /// The spectrum f(α(q)) = qα − τ.
    pub f: f64,
}

impl SpectrumPoint {
    /// Fit and systematic errors of D_q in quadrature: the ± to quote.
    #[must_use]
    pub fn error(&self) -> f64 {
        self.fit_error.hypot(self.systematic_error)
    }
}

/// D_q, τ(q) and f(α) over a list of orders, with the range of scales (box sides, or
/// masses for [`FixedMass`]) fitted.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Spectrum {
    method: SpectrumMethod,
    points: Vec<SpectrumPoint>,
    range: (f64, f64),
}

impl Spectrum {
    /// The estimator.
    #[must_use]
    pub fn method(&self) -> SpectrumMethod {
        self.method
    }

    /// One point per order asked, in the order asked.
    #[must_use]
    pub fn points(&self) -> &[SpectrumPoint] {
        &self.points
    }

    /// The point at order `q` (to 10⁻¹²), if it was asked for.
    #[must_use]
    pub fn at(&self, q: f64) -> Option<&SpectrumPoint> {
        self.points.iter().find(|p| (p.q - q).abs() < 1e-12)
    }

    /// Smallest and largest fitted scale: box side for [`BoxMoments`], mass fraction for
    /// [`FixedMass`].
    #[must_use]
    pub fn range(&self) -> (f64, f64) {
        self.range
    }
}

/// Checks the orders asked for: at least one, all finite.
fn check_orders(qs: &[f64]) -> Result<(), FractalError> {
    if qs.is_empty() {
        return Err(ParameterError::TooFew {
            name: "orders q of the spectrum",
            value: 0,
            min: 1,
        }
        .into());
    }
    if let Some(&q) = qs.iter().find(|q| !q.is_finite()) {
        return Err(ParameterError::OutOfRange {
            name: "order q",
            value: q,
            range: "finite",
        }
        .into());
    }
    Ok(())
}

//! The honest error bar: the scatter of estimates between independent sets.

use granular_core::{PointSet, Vector};

use crate::error::FractalError;
use crate::estimate::Estimate;
use crate::estimator::Estimator;

/// Mean and standard error of the dimension over independent sets.
///
/// One fit's standard error says how straight one set's log–log plot is; the scatter
/// between realisations (clusters grown with different seeds) says how far a single
/// measurement may be from the ensemble's dimension. docs/references.md §6 asks for the latter.
///
/// ```
/// use granular_fractal::{BoxCounting, Ensemble, test_fractals};
/// let sets: Vec<_> = (0..4)
///     .map(|seed| test_fractals::random_cantor_dust::<glam::DVec2>(6, 4, seed))
///     .collect::<Result<_, _>>()?;
/// let e = Ensemble::measure(&BoxCounting::default(), &sets)?;
/// assert_eq!(e.count(), 4);
/// assert!((e.mean() - 4f64.ln() / 3f64.ln()).abs() < 0.05, "{e:?}");
/// # Ok::<(), granular_fractal::FractalError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Ensemble {
    dimensions: Vec<f64>,
    mean: f64,
    std_dev: f64,
}

impl Ensemble {
    /// The ensemble of given dimensions.
    ///
    /// # Errors
    /// Fewer than 2 dimensions, or a non-finite one.
    pub fn from_dimensions(
        dimensions: impl IntoIterator<Item = f64>,
    ) -> Result<Self, FractalError> {
        let dimensions: Vec<f64> = dimensions.into_iter().collect();
        let n = dimensions.len();
        if n < 2 {
            return Err(FractalError::EnsembleTooSmall { got: n });
        }
        for &d in &dimensions {
            granular_core::params::non_negative("ensemble dimension", d)?;
        }
        let mean = dimensions.iter().sum::<f64>() / n as f64;
        let var = dimensions.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        Ok(Self {
            dimensions,
            mean,
            std_dev: var.sqrt(),
        })
    }

    /// The ensemble of the estimates' dimensions.
    ///
    /// # Errors
    /// Fewer than 2 estimates.
    pub fn from_estimates<'a>(
        estimates: impl IntoIterator<Item = &'a Estimate>,
    ) -> Result<Self, FractalError> {
        Self::from_dimensions(estimates.into_iter().map(Estimate::dimension))
    }

    /// Runs `estimator` on every set.
    ///
    /// # Errors
    /// The first set that cannot be measured, or fewer than 2 sets.
    pub fn measure<E, V, S>(estimator: &E, sets: &[S]) -> Result<Self, FractalError>
    where
        E: Estimator,
        V: Vector,
        S: PointSet<V>,
    {
        let estimates = sets
            .iter()
            .map(|s| estimator.estimate(s))
            .collect::<Result<Vec<_>, _>>()?;
        Self::from_estimates(&estimates)
    }

    /// Number of sets.
    #[must_use]
    pub fn count(&self) -> usize {
        self.dimensions.len()
    }

    /// Mean dimension.
    #[must_use]
    pub fn mean(&self) -> f64 {
        self.mean
    }

    /// Sample standard deviation between sets.
    #[must_use]
    pub fn std_dev(&self) -> f64 {
        self.std_dev
    }

    /// Standard error of the mean, σ/√n.
    #[must_use]
    pub fn standard_error(&self) -> f64 {
        self.std_dev / (self.count() as f64).sqrt()
    }

    /// The individual dimensions.
    #[must_use]
    pub fn dimensions(&self) -> &[f64] {
        &self.dimensions
    }
}

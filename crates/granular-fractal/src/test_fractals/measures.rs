//! Exact multifractal measures: self-similar sets whose maps carry unequal weights.

use glam::DVec2;
use granular_core::{PointSet, params};

use super::{TestFractal, line, sierpinski_gasket};
use crate::error::FractalError;
use crate::multifractal::Measure;

/// A self-similar measure of known spectrum: b maps of one ratio r, map k carrying the
/// fraction p_k of the mass of every copy.
///
/// Its moments at the copies' size ℓ = r^j are Z_q = (Σ_k p_k^q)^j, so
/// τ(q) = ln Σ p_k^q / ln r and D_q = ln Σ p_k^q / ((1 − q)·ln(1/r)), with
/// D_1 = −Σ p_k ln p_k / ln(1/r); α(q) = dτ/dq = Σ μ_k ln p_k / ln r with
/// μ_k = p_k^q/Σ p^q, and f = qα − τ (docs/theory.md, "Exact multifractals").
#[derive(Debug, Clone, PartialEq)]
pub struct TestMeasure {
    name: &'static str,
    measure: Measure<DVec2>,
    weights: Vec<f64>,
    ratio: f64,
    depth: u32,
}

impl TestMeasure {
    /// The measure's name.
    #[must_use]
    pub fn name(&self) -> &'static str {
        self.name
    }

    /// The measure on the points of the depth-`depth` construction.
    #[must_use]
    pub fn measure(&self) -> &Measure<DVec2> {
        &self.measure
    }

    /// The depth of the construction.
    #[must_use]
    pub fn depth(&self) -> u32 {
        self.depth
    }

    /// ln Σ p_k^q.
    fn ln_sum(&self, q: f64) -> f64 {
        self.weights.iter().map(|p| p.powf(q)).sum::<f64>().ln()
    }

    /// The exact mass exponent τ(q) = ln Σ p_k^q / ln r.
    #[must_use]
    pub fn tau(&self, q: f64) -> f64 {
        self.ln_sum(q) / self.ratio.ln()
    }

    /// The exact generalized dimension D_q.
    #[must_use]
    pub fn generalized_dimension(&self, q: f64) -> f64 {
        if (q - 1.0).abs() < 1e-12 {
            let h: f64 = self.weights.iter().map(|p| -p * p.ln()).sum();
            h / (1.0 / self.ratio).ln()
        } else {
            self.tau(q) / (q - 1.0)
        }
    }

    /// The exact (α(q), f(α(q))).
    #[must_use]
    pub fn alpha_f(&self, q: f64) -> (f64, f64) {
        let z: f64 = self.weights.iter().map(|p| p.powf(q)).sum();
        let mean_ln_p: f64 = self.weights.iter().map(|p| p.powf(q) / z * p.ln()).sum();
        let alpha = mean_ln_p / self.ratio.ln();
        (alpha, q * alpha - self.tau(q))
    }
}

/// Weight Π_j p_{k_j} of each point of `set`, whose index's base-b digits name its maps.
fn weighted(
    name: &'static str,
    set: &TestFractal<DVec2>,
    weights: &[f64],
    ratio: f64,
) -> Result<TestMeasure, FractalError> {
    let sum: f64 = weights.iter().sum();
    for &p in weights {
        params::in_range("map weight", p, 0.0, 1.0, "(0, 1)")?;
        if p == 0.0 {
            return Err(granular_core::ParameterError::OutOfRange {
                name: "map weight",
                value: p,
                range: "(0, 1)",
            }
            .into());
        }
    }
    if (sum - 1.0).abs() > 1e-12 {
        return Err(granular_core::ParameterError::Inconsistent {
            what: format!("map weights must sum to 1, not {sum}"),
        }
        .into());
    }
    let mut w = vec![1.0];
    for _ in 0..set.depth() {
        w = w
            .iter()
            .flat_map(|&a| weights.iter().map(move |&p| a * p))
            .collect();
    }
    Ok(TestMeasure {
        name,
        measure: Measure::new(set.positions().to_vec(), &w)?,
        weights: weights.to_vec(),
        ratio,
        depth: set.depth(),
    })
}

/// The binomial cascade on the unit interval (the x axis): each half of every interval
/// receives the fractions `p` and 1 − p of its mass; 2^depth points.
/// D_q = log₂(p^q + (1 − p)^q)/(1 − q).
///
/// ```
/// let c = granular_fractal::test_fractals::binomial_cascade(10, 0.25)?;
/// assert!((c.generalized_dimension(0.0) - 1.0).abs() < 1e-15);
/// assert!((c.generalized_dimension(2.0) + (0.25f64.powi(2) + 0.75f64.powi(2)).log2()).abs() < 1e-15);
/// # Ok::<(), granular_fractal::FractalError>(())
/// ```
///
/// # Errors
/// `p` not in (0, 1), or more than [`super::MAX_POINTS`] points.
pub fn binomial_cascade(depth: u32, p: f64) -> Result<TestMeasure, FractalError> {
    weighted("binomial cascade", &line(depth)?, &[p, 1.0 - p], 0.5)
}

/// The right-angled Sierpinski gasket ([`super::sierpinski_gasket`]) with its three
/// half-size copies (lower left, lower right, upper left) carrying the fractions `weights`
/// of the mass; 3^depth points. D_q = log₂(Σ p_k^q)/(1 − q), D_0 = log₂ 3.
///
/// # Errors
/// A weight not in (0, 1), weights that do not sum to 1, or more than
/// [`super::MAX_POINTS`] points.
pub fn weighted_sierpinski(depth: u32, weights: [f64; 3]) -> Result<TestMeasure, FractalError> {
    weighted(
        "weighted Sierpinski gasket",
        &sierpinski_gasket(depth)?,
        &weights,
        0.5,
    )
}

//! The fixed-mass method: radii of the balls that hold a given mass, ⟨r(p)^−τ⟩ ~ p^{1−q}.

use core::ops::Range;

use granular_core::{ParameterError, PointSet, Vector, params, rng};
use rand::RngExt;

use super::{Measure, Spectrum, SpectrumMethod, SpectrumPoint, check_orders};
use crate::error::FractalError;
use crate::fit::{self, FitRange};
use crate::radial::Bins;
use crate::scales::geometric;
use crate::tree::KdTree;

/// Generalized dimensions from the radii of balls of fixed mass (Badii and Politi 1985).
///
/// `centres` centres are drawn from the measure (point i with probability μ_i, with
/// replacement); around each, r(p) is the smallest radius whose ball holds mass p of the
/// other points, for `count` masses p in geometric progression from the lower mass to the
/// fraction `upper`. The lower mass is `lower` mean point weights (lower/N) or
/// [`RESOLVED`] times the heaviest point's weight, whichever is larger: a ball of mass p
/// around a point of weight w holds about p/w points of its neighbourhood, and below a few
/// the radius measures the spacing of the points, not the measure. Averages over centres drawn from μ are
/// μ-weighted, so ⟨r(p)^−τ⟩ ~ p^{1−q} with τ = (q − 1)·D_q: at fixed τ the slope s of
/// ln⟨r^−τ⟩^{−1/τ} against ln p is 1/D_q and q = 1 + τs (τ = 0: the slope of ⟨ln r⟩). Each
/// asked q is reached by bisection on τ, and α = dτ/dq by a central difference (h = 0.05),
/// f = qα − τ. Every mass is fitted (or the [`FitRange`] given, in units of mass).
///
/// Small masses sample the measure's singularities directly where box moments meet
/// partly filled boxes, which makes this the method of choice for q < 0; at large q both
/// agree.
///
/// ```
/// use granular_fractal::multifractal::FixedMass;
/// use granular_fractal::test_fractals;
/// let gasket = test_fractals::weighted_sierpinski(10, [0.5, 0.3, 0.2])?;
/// let s = FixedMass::default().spectrum(gasket.measure(), &[1.0, 2.0])?;
/// for p in s.points() {
///     assert!((p.dimension - gasket.generalized_dimension(p.q)).abs() < 0.05, "{p:?}");
/// }
/// # Ok::<(), granular_fractal::FractalError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FixedMass {
    lower: f64,
    upper: f64,
    count: usize,
    centres: usize,
    seed: u64,
    fit: FitRange,
}

impl Default for FixedMass {
    /// Masses from 16 mean point weights (or [`RESOLVED`] heaviest weights) to 1/16 of the
    /// total, 16 of them, 2000 centres, seed 0, every mass fitted.
    fn default() -> Self {
        Self {
            lower: 16.0,
            upper: 1.0 / 16.0,
            count: 16,
            centres: 2000,
            seed: 0,
            fit: FitRange::ALL,
        }
    }
}

/// The smallest mass fitted is at least this many times the heaviest point's weight.
pub const RESOLVED: f64 = 8.0;

/// Half-step of the central difference α = dτ/dq.
const DQ: f64 = 0.05;

impl FixedMass {
    /// The default fixed-mass estimator.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Masses from `lower` mean point weights to the fraction `upper` of the total, `count`
    /// of them.
    ///
    /// # Errors
    /// A lower end that is not finite and positive, an upper fraction outside (0, 1), or
    /// fewer than 3 masses.
    pub fn masses(mut self, lower: f64, upper: f64, count: usize) -> Result<Self, FractalError> {
        params::positive("lower mass in mean point weights", lower)?;
        params::in_range("upper mass fraction", upper, 0.0, 1.0, "(0, 1)")?;
        if count < 3 {
            return Err(ParameterError::TooFew {
                name: "number of masses",
                value: count,
                min: 3,
            }
            .into());
        }
        (self.lower, self.upper, self.count) = (lower, upper, count);
        Ok(self)
    }

    /// Sets the number of centres.
    ///
    /// # Errors
    /// Fewer than 2 centres.
    pub fn centres(mut self, centres: usize) -> Result<Self, FractalError> {
        if centres < 2 {
            return Err(ParameterError::TooFew {
                name: "fixed-mass centres",
                value: centres,
                min: 2,
            }
            .into());
        }
        self.centres = centres;
        Ok(self)
    }

    /// Sets the seed of the centre draw.
    #[must_use]
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Sets the fitted masses (a [`FitRange`] over mass fractions).
    #[must_use]
    pub fn fit(mut self, fit: FitRange) -> Self {
        self.fit = fit;
        self
    }

    /// D_q, τ, α and f at each order in `qs`.
    ///
    /// # Errors
    /// No order or a non-finite one, a lower mass not below the upper one for this
    /// measure, or a τ that no bisection reaches (a measure with no scaling).
    pub fn spectrum<V: Vector>(
        &self,
        measure: &Measure<V>,
        qs: &[f64],
    ) -> Result<Spectrum, FractalError> {
        check_orders(qs)?;
        let n = measure.len();
        let heaviest = measure.weights().iter().copied().fold(0.0, f64::max);
        let lower = (self.lower / n as f64).max(RESOLVED * heaviest);
        if lower >= self.upper {
            return Err(FractalError::EmptyRange {
                what: "fixed masses",
                lower,
                upper: self.upper,
            });
        }
        let masses = geometric(lower, self.upper, self.count);
        let x: Vec<f64> = masses.iter().map(|m| m.ln()).collect();
        let fitted = fit::choose("fixed mass", self.fit, &x, &x, |s| s)?;
        let radii = self.radii(measure, &masses)?;
        let curves = Curves {
            x,
            ln_r: radii,
            range: self.fit,
        };
        let points = qs
            .iter()
            .map(|&q| curves.point(q, fitted.clone()))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Spectrum {
            method: SpectrumMethod::FixedMass,
            points,
            range: (masses[fitted.start], masses[fitted.end - 1]),
        })
    }

    /// ln r(p) for each centre (rows) and mass (columns); centres whose ball has zero
    /// radius at some mass (coincident points) are left out.
    fn radii<V: Vector>(
        &self,
        measure: &Measure<V>,
        masses: &[f64],
    ) -> Result<Vec<Vec<f64>>, FractalError> {
        let positions = measure.positions();
        let weights = measure.weights();
        let geometry = crate::geometry::SetGeometry::of(measure)?;
        let top = masses[masses.len() - 1];
        // Most centres lie where the measure is dense, and their balls are small: the search
        // starts at a few particle sizes and widens by factors of 2 until it holds `top`.
        let start = 2.0 * geometry.particle_size();
        let tree = KdTree::weighted(positions, weights);
        let cumulative: Vec<f64> = weights
            .iter()
            .scan(0.0, |s, &w| {
                *s += w;
                Some(*s)
            })
            .collect();
        let mut rng = rng::stream(self.seed, 0);
        let mut rows = Vec::with_capacity(self.centres);
        for _ in 0..self.centres {
            let u = rng.random::<f64>() * cumulative[cumulative.len() - 1];
            let c = cumulative
                .partition_point(|&s| s < u)
                .min(positions.len() - 1);
            let ball = Ball {
                tree: &tree,
                centre: c,
                at: positions[c],
                own: weights[c],
            };
            let mut r = start;
            while ball.mass_within(r) < top && r <= 2.0 * geometry.size() {
                r *= 2.0;
            }
            if let Some(row) = ball.radii(r, start, masses) {
                rows.push(row);
            }
        }
        if rows.len() < 2 {
            return Err(FractalError::TooFewCentres {
                method: "fixed mass",
                got: rows.len(),
                min: 2,
                radius: start,
            });
        }
        Ok(rows)
    }
}

/// Shells per factor 2 in radius on which a ball's mass is histogrammed.
const SHELLS_PER_OCTAVE: f64 = 8.0;

/// The ball around one centre, over the tree of the measure.
struct Ball<'a, V> {
    tree: &'a KdTree<'a, V>,
    centre: usize,
    at: V,
    own: f64,
}

impl<V: Vector> Ball<'_, V> {
    /// The weight of the other points within `r`.
    fn mass_within(&self, r: f64) -> f64 {
        let bins = Bins::new(vec![0.5 * r, r]);
        let mut hist = [0.0; 2];
        self.tree.shell_weights(self.at, &bins, 1, &mut hist);
        hist[0] + hist[1] - self.own
    }

    /// ln of the smallest distance at which the other points within `reach` (`start`·2^k),
    /// taken nearest first, hold each mass; `None` if a mass is never reached or is reached
    /// at distance 0.
    ///
    /// The ball's mass is histogrammed on [`SHELLS_PER_OCTAVE`] shells per octave, whole
    /// tree nodes at once, and only the shells in which a mass is reached are sorted point
    /// by point: the radii of a full sort of the ball at the cost of a few shells.
    fn radii(&self, reach: f64, start: f64, masses: &[f64]) -> Option<Vec<f64>> {
        let octaves = (reach / start).log2().round().max(1.0);
        let shells = (SHELLS_PER_OCTAVE * octaves) as usize;
        let bins = Bins::new(geometric(reach * (-octaves).exp2(), reach, shells + 1));
        let mut mass = vec![0.0; shells + 1];
        self.tree.shell_weights(self.at, &bins, shells, &mut mass);
        // The centre itself, at d² = 0, is not part of its ball.
        mass[0] -= self.own;
        let mut out = Vec::with_capacity(masses.len());
        let mut walk = Walk::default();
        for &m in masses {
            loop {
                if let Some(d2) = walk.last.filter(|_| walk.held >= m) {
                    if d2 <= 0.0 {
                        return None;
                    }
                    out.push(0.5 * d2.ln());
                    break;
                }
                if walk.run.is_empty() {
                    let k = walk.shell;
                    if k > shells {
                        return None;
                    }
                    if walk.held + mass[k] < m {
                        (walk.held, walk.last, walk.shell) = (walk.held + mass[k], None, k + 1);
                        continue;
                    }
                    let inner = if k == 0 { -1.0 } else { bins.squared[k - 1] };
                    self.tree
                        .for_each_in_shell(self.at, inner, bins.squared[k], |j, d2, w| {
                            if j != self.centre {
                                walk.run.push((d2, w));
                            }
                        });
                    // Farthest first, taken from the back.
                    walk.run.sort_unstable_by(|a, b| b.0.total_cmp(&a.0));
                    walk.shell += 1;
                    continue;
                }
                if let Some((d2, w)) = walk.run.pop() {
                    walk.held += w;
                    walk.last = Some(d2);
                }
            }
        }
        Some(out)
    }
}

/// Where the walk out from a centre has got to: the mass held, the shell to open next, the
/// sorted points of the open shell not yet taken, and the last point taken.
#[derive(Default)]
struct Walk {
    held: f64,
    shell: usize,
    run: Vec<(f64, f64)>,
    last: Option<f64>,
}

/// The measured ln r over ln p, from which every q is solved.
struct Curves {
    x: Vec<f64>,
    ln_r: Vec<Vec<f64>>,
    range: FitRange,
}

impl Curves {
    /// y(p) = ln⟨r^−τ⟩^{−1/τ} (τ ≠ 0) or ⟨ln r⟩ (τ = 0) at each mass.
    fn y(&self, tau: f64) -> Vec<f64> {
        let n = self.ln_r.len() as f64;
        (0..self.x.len())
            .map(|k| {
                let logs = self.ln_r.iter().map(|row| row[k]);
                if tau.abs() < 1e-12 {
                    return logs.sum::<f64>() / n;
                }
                let top = logs
                    .clone()
                    .map(|l| -tau * l)
                    .fold(f64::NEG_INFINITY, f64::max);
                let sum: f64 = logs.map(|l| (-tau * l - top).exp()).sum();
                -(top + (sum / n).ln()) / tau
            })
            .collect()
    }

    /// D and its fit error at `tau` over `r`.
    fn dimension(&self, tau: f64, r: Range<usize>) -> Option<(f64, f64)> {
        let y = self.y(tau);
        let l = fit::line(self.range, &self.x[r.clone()], &y[r])?;
        (l.slope > 0.0).then(|| (1.0 / l.slope, l.slope_error / (l.slope * l.slope)))
    }

    /// q(τ) = 1 + τ/D(τ).
    fn order(&self, tau: f64, r: Range<usize>) -> Option<f64> {
        self.dimension(tau, r).map(|(d, _)| 1.0 + tau / d)
    }

    /// The τ with q(τ) = q, by bracketing and bisection.
    fn solve(&self, q: f64, r: Range<usize>) -> Result<f64, FractalError> {
        let fail = || FractalError::NoScalingRange {
            method: "fixed mass",
            tolerance: 0.0,
            best: f64::INFINITY,
        };
        let d1 = self.dimension(0.0, r.clone()).ok_or_else(fail)?.0;
        let guess = (q - 1.0) * d1;
        let below = |t: f64| self.order(t, r.clone()).map(|v| v < q);
        let (mut lo, mut hi) = (guess - 0.5, guess + 0.5);
        for _ in 0..60 {
            match (below(lo), below(hi)) {
                (Some(true), Some(false)) => break,
                (Some(false), _) => lo -= 2.0 * (hi - lo),
                (_, Some(true)) => hi += 2.0 * (hi - lo),
                _ => return Err(fail()),
            }
        }
        if below(lo) != Some(true) || below(hi) != Some(false) {
            return Err(fail());
        }
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            match below(mid) {
                Some(true) => lo = mid,
                Some(false) => hi = mid,
                None => return Err(fail()),
            }
            if hi - lo < 1e-12 * (1.0 + mid.abs()) {
                break;
            }
        }
        Ok(0.5 * (lo + hi))
    }

    fn point(&self, q: f64, fitted: Range<usize>) -> Result<SpectrumPoint, FractalError> {
        let tau = if (q - 1.0).abs() < 1e-12 {
            0.0
        } else {
            self.solve(q, fitted.clone())?
        };
        let (d_tau, fit_error) = self
            .dimension(tau, fitted.clone())
            .unwrap_or((f64::NAN, f64::NAN));
        let dimension = if tau == 0.0 { d_tau } else { tau / (q - 1.0) };
        let systematic_error = fit::range_spread(&self.x, fitted.clone(), |r| {
            self.dimension(tau, r).map(|d| d.0)
        });
        let alpha =
            (self.solve(q + DQ, fitted.clone())? - self.solve(q - DQ, fitted)?) / (2.0 * DQ);
        Ok(SpectrumPoint {
            q,
            dimension,
            fit_error,
            systematic_error,
            tau,
            alpha,
            f: q * alpha - tau,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;
    use proptest::prelude::*;

    /// The reference: every other point within `reach`, sorted by distance, summed nearest
    /// first.
    fn by_full_sort(
        points: &[DVec2],
        weights: &[f64],
        c: usize,
        reach: f64,
        masses: &[f64],
    ) -> Option<Vec<f64>> {
        let mut near: Vec<(f64, f64)> = (0..points.len())
            .filter(|&j| j != c)
            .map(|j| ((points[j] - points[c]).length_squared(), weights[j]))
            .filter(|&(d2, _)| d2 <= reach * reach)
            .collect();
        near.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut held = 0.0;
        let mut taken = near.iter();
        let mut out = Vec::new();
        let mut last = None;
        for &m in masses {
            while held < m {
                let &(d2, w) = taken.next()?;
                held += w;
                last = Some(d2);
            }
            let d2 = last?;
            if d2 <= 0.0 {
                return None;
            }
            out.push(0.5 * d2.ln());
        }
        Some(out)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        /// Weights are multiples of 1/64, so every sum is exact in any order and the two
        /// must agree to the last bit; lattice points give ties with the shell edges.
        #[test]
        fn ball_radii_equal_those_of_a_full_sort(
            raw in prop::collection::vec((0u8..40, 0u8..40, 1u8..8), 2..250),
            octaves in 1i32..5,
        ) {
            let points: Vec<DVec2> = raw
                .iter()
                .map(|&(x, y, _)| DVec2::new(f64::from(x), f64::from(y)) * 0.25)
                .collect();
            let weights: Vec<f64> = raw.iter().map(|&(_, _, w)| f64::from(w) / 64.0).collect();
            let total: f64 = weights.iter().sum();
            let tree = KdTree::weighted(&points, &weights);
            let start = 0.5;
            let reach = start * 2f64.powi(octaves);
            let masses: Vec<f64> = [1.0, 3.0, 8.0, 20.0, 64.0]
                .iter()
                .map(|&k| k / 64.0)
                .filter(|&m| m < total)
                .collect();
            for c in (0..points.len()).step_by(5) {
                let ball = Ball { tree: &tree, centre: c, at: points[c], own: weights[c] };
                let want = by_full_sort(&points, &weights, c, reach, &masses);
                prop_assert_eq!(ball.radii(reach, start, &masses), want);
                let inside: f64 = (0..points.len())
                    .filter(|&j| j != c && (points[j] - points[c]).length_squared() <= reach * reach)
                    .map(|j| weights[j])
                    .sum();
                // Exact sums of multiples of 1/64: equal to the bit (an empty sum is −0).
                prop_assert_eq!(ball.mass_within(reach).to_bits(), (inside + 0.0).to_bits());
            }
        }
    }
}

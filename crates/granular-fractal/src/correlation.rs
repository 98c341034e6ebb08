//! The pair correlation function: C(r) ~ r^−α with D = d − α, or its integral ~ r^D.

use granular_core::{PointSet, Vector};

use crate::error::FractalError;
use crate::estimate::{Curve, Estimate, Method, Relation, ScalePoint};
use crate::estimator::{Estimator, common_setters, self_similar_setter};
use crate::fit::FitRange;
use crate::geometry::SetGeometry;
use crate::radial::{self, BatchSums, Bins, Centres};
use crate::scales::Scales;

/// Which form of the correlation function is fitted.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CorrelationForm {
    /// The density–density correlation C(r) = ⟨ρ(r)ρ(0)⟩: pairs per reference point in the
    /// shell (r₋, r₊], divided by the shell's volume, at the shell's geometric-mean radius.
    /// C(r) ~ r^−α and D = d − α. On exact fractals pair distances cluster at the
    /// construction's lengths, so shell counts wobble strongly from shell to shell.
    Density,
    /// The correlation integral: pairs per reference point within r, ~ r^D (Grassberger and
    /// Procaccia), the integral of the density over the ball. Neighbouring scales share most
    /// of their pairs, which smooths the wobble; the default. With sampled references it is
    /// the arithmetic sandbox over all points (not only those far from the edge at every r).
    Integrated,
}

/// Which reference points the pairs are counted from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PairSampling {
    /// Every point as a reference: each pair within the largest r is visited once through
    /// the cell grid. No sampling error; cost ∝ N·M(r_max).
    Exact,
    /// `count` reference points drawn at random (all of them if fewer); the
    /// sampling error is the scatter between 8 batches of references, reported in
    /// [`Estimate::sampling_error`].
    Sampled {
        /// Number of reference points.
        count: usize,
        /// Seed of the draw.
        seed: u64,
    },
}

/// The correlation-function estimator.
///
/// Reference points are points of the set, each used up to the largest r whose ball stays
/// inside the set's extent (see [`crate::SetGeometry::inside`]), so shells are never cut by
/// the edge of the set; their partners are any points of the set. Scales reached by fewer
/// than 8 references are dropped.
///
/// Where the set's copies touch along large contacts (the Menger sponge's carpet faces), a
/// ball near a contact reaches into both copies and the slope reads low up to a good
/// fraction of the set size: lower the upper cut-off (`Cutoff::SetFraction(1.0 / 12.0)`
/// reads the sponge within 0.02 at 6.4·10⁷ points, where L/4 is 0.03 low).
///
/// ```
/// use granular_fractal::{Correlation, Estimator, test_fractals};
/// let dust = test_fractals::cantor_dust::<glam::DVec2>(7)?;
/// let e = Correlation::default().estimate(&dust)?;
/// assert!((e.dimension() - dust.dimension()).abs() < 0.05, "{e}");
/// # Ok::<(), granular_fractal::FractalError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Correlation {
    scales: Scales,
    sampling: PairSampling,
    form: CorrelationForm,
    fit: FitRange,
}

impl Default for Correlation {
    /// 24 scales from 4 particle sizes to a quarter of the set size, 1000 sampled
    /// references (seed 1, so not the sandbox's centres), integrated form, automatic range
    /// with tolerance 0.15.
    fn default() -> Self {
        Self {
            scales: Scales::standard(4.0, 0.25, 24),
            sampling: PairSampling::Sampled {
                count: 1000,
                seed: 1,
            },
            form: CorrelationForm::Integrated,
            fit: FitRange::default_auto(),
        }
    }
}

common_setters!(Correlation, "correlation estimator");
self_similar_setter!(
    Correlation,
    "let e = granular_fractal::Correlation::default().self_similar(1.0 / 3.0, 4)?.estimate(&dust)?;"
);

impl Correlation {
    /// Sets how reference points are chosen.
    ///
    /// # Errors
    /// A sample of fewer than 2 references.
    pub fn sampling(mut self, sampling: PairSampling) -> Result<Self, FractalError> {
        if let PairSampling::Sampled { count, .. } = sampling
            && count < 2
        {
            return Err(granular_core::ParameterError::TooFew {
                name: "correlation reference points",
                value: count,
                min: 2,
            }
            .into());
        }
        self.sampling = sampling;
        Ok(self)
    }

    /// Sets the form.
    #[must_use]
    pub fn form(mut self, form: CorrelationForm) -> Self {
        self.form = form;
        self
    }

    /// Turns per-reference pair counts (per shell, or cumulative for the integral) into the
    /// measured points.
    fn points<V: Vector>(&self, bins: &Bins, per_reference: &[f64]) -> Vec<ScalePoint> {
        let e = &bins.edges;
        match self.form {
            CorrelationForm::Integrated => e
                .iter()
                .zip(per_reference)
                .map(|(&scale, &measure)| ScalePoint { scale, measure })
                .collect(),
            CorrelationForm::Density => (1..e.len())
                .map(|k| {
                    let shell = e[k].powi(V::DIM as i32) - e[k - 1].powi(V::DIM as i32);
                    ScalePoint {
                        scale: (e[k] * e[k - 1]).sqrt(),
                        measure: per_reference[k] / (ball_volume(V::DIM) * shell),
                    }
                })
                .collect(),
        }
    }

    fn relation<V: Vector>(&self) -> Relation {
        match self.form {
            CorrelationForm::Density => Relation::embedding(V::DIM),
            CorrelationForm::Integrated => Relation::DIRECT,
        }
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
        if self.form == CorrelationForm::Density && self.scales.commensurate().is_none() {
            // One more edge than shells, so that there are as many shells as scales asked. A
            // commensurate series keeps its edges: the shells' geometric-mean radii then
            // repeat their phases too.
            let (lo, hi) = (edges[0], edges[edges.len() - 1]);
            edges = crate::scales::geometric(lo, hi, edges.len() + 1);
        }
        let positions = set.positions();
        let largest = edges[edges.len() - 1];
        let cutoffs = (edges[0], largest);
        let bins = Bins::new(edges);
        let k = bins.edges.len();
        let (count, seed) = match self.sampling {
            PairSampling::Exact => (usize::MAX, 0),
            PairSampling::Sampled { count, seed } => (count, seed),
        };
        let centres =
            radial::sample_centres(method.name(), &geometry, positions, &bins, count, seed)?;
        let integrated = self.form == CorrelationForm::Integrated;
        let (means, counts, batches) = if self.sampling == PairSampling::Exact {
            let (means, counts) = exact_pairs(&geometry, positions, &centres, &bins, integrated)?;
            (means, counts, Vec::new())
        } else {
            let grid = radial::ball_grid(&geometry, positions, 0.5 * largest)?;
            let mut sums = BatchSums::new(k, centres.index.len());
            radial::for_each_centre(positions, &grid, &centres, &bins, |b, hist| {
                let mut m = 0.0;
                sums.add(
                    b,
                    hist.iter().map(|&h| {
                        m += h as f64;
                        if integrated { m } else { h as f64 }
                    }),
                );
            });
            let (means, counts) = sums.overall();
            (means, counts, sums.per_batch())
        };
        let means: Vec<f64> = means
            .into_iter()
            .zip(counts)
            .map(|(m, n)| {
                if n >= radial::MIN_CENTRES {
                    m
                } else {
                    f64::NAN
                }
            })
            .collect();
        let mut batch_points: Vec<Vec<f64>> = batches
            .iter()
            .map(|b| {
                self.points::<V>(&bins, b)
                    .iter()
                    .map(|p| p.measure)
                    .collect()
            })
            .collect();
        let mut curve = Curve {
            method,
            relation: self.relation::<V>(),
            cutoffs,
            points: self.points::<V>(&bins, &means),
        };
        curve.retain_positive(&mut batch_points);
        curve.fit(self.fit, &batch_points, centres.population)
    }
}

/// Pair counts per reference over every pair within the largest radius, visited once each
/// through the cell grid. Returns, per bin, the mean count over the references that reach
/// it (in the shell, or within the radius if `integrated`) and the number of those
/// references.
fn exact_pairs<V: Vector>(
    geometry: &SetGeometry<V>,
    positions: &[V],
    centres: &Centres,
    bins: &Bins,
    integrated: bool,
) -> Result<(Vec<f64>, Vec<usize>), FractalError> {
    let k = bins.edges.len();
    let largest = bins.edges[k - 1];
    let mut reach = vec![usize::MAX; positions.len()];
    for (&i, &r) in centres.index.iter().zip(&centres.reach) {
        reach[i] = r;
    }
    // table[b][r]: partners in bin b of the references that reach bin r exactly; each
    // reference is its own partner at distance 0.
    let mut table = vec![vec![0u64; k]; k];
    let mut references = vec![0usize; k];
    for &r in &centres.reach {
        table[0][r] += 1;
        references[r] += 1;
    }
    let grid = radial::ball_grid(geometry, positions, largest)?;
    grid.for_each_pair_within(largest, positions, |i, j, _, d2| {
        if let Some(b) = bins.of(d2) {
            for r in [reach[i], reach[j]] {
                if r != usize::MAX && b <= r {
                    table[b][r] += 1;
                }
            }
        }
    });
    // References reaching at least bin c, and their partners in bin b.
    let at_least = |c: usize| references[c..].iter().sum::<usize>();
    let partners = |b: usize, c: usize| table[b][c..].iter().sum::<u64>() as f64;
    Ok((0..k)
        .map(|c| {
            let n = at_least(c);
            let total = if integrated {
                (0..=c).map(|b| partners(b, c)).sum::<f64>()
            } else {
                partners(c, c)
            };
            (total / n as f64, n)
        })
        .unzip())
}

//! Which scales an estimator measures: a geometric series between two cut-offs.

use granular_core::{PointSet, Vector, params};

use crate::error::FractalError;
use crate::geometry::SetGeometry;

/// The most scales per period of a commensurate series ([`Scales::per_period`]).
pub const MAX_PER_PERIOD: usize = 64;

/// One end of the measured scales.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Cutoff {
    /// A multiple of the particle size (the usual lower cut-off: a few particle sizes).
    ParticleSizes(f64),
    /// A fraction of the set size (the usual upper cut-off).
    SetFraction(f64),
    /// An absolute length.
    Length(f64),
}

impl Cutoff {
    fn value(self) -> f64 {
        match self {
            Self::ParticleSizes(v) | Self::SetFraction(v) | Self::Length(v) => v,
        }
    }

    fn resolve<V: Vector>(self, geometry: &SetGeometry<V>) -> f64 {
        match self {
            Self::ParticleSizes(k) => k * geometry.particle_size(),
            Self::SetFraction(f) => f * geometry.size(),
            Self::Length(l) => l,
        }
    }
}

/// The measured scales: `count` lengths in geometric progression from the lower to the upper
/// cut-off. The upper cut-off is never taken above the set size, whatever is asked.
///
/// ```
/// use granular_fractal::{Cutoff, Scales};
/// let scales = Scales::new(Cutoff::ParticleSizes(4.0), Cutoff::SetFraction(0.25), 24)?;
/// assert_eq!(scales.count(), 24);
/// # Ok::<(), granular_fractal::FractalError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Scales {
    lower: Cutoff,
    upper: Cutoff,
    count: usize,
    particle_size: Option<f64>,
    /// Similarity ratio r and scales per period ln(1/r), if the series is commensurate.
    per_period: Option<(f64, usize)>,
}

impl Scales {
    /// Scales from `lower` to `upper`, `count` of them.
    ///
    /// # Errors
    /// A cut-off that is not finite and positive, a set fraction above 1, fewer than 3
    /// scales, or two absolute lengths with lower ≥ upper.
    pub fn new(lower: Cutoff, upper: Cutoff, count: usize) -> Result<Self, FractalError> {
        params::positive("lower cut-off", lower.value())?;
        params::positive("upper cut-off", upper.value())?;
        for c in [lower, upper] {
            if let Cutoff::SetFraction(f) = c {
                params::in_range("set fraction of a cut-off", f, 0.0, 1.0, "(0, 1]")?;
            }
        }
        if count < 3 {
            return Err(granular_core::ParameterError::TooFew {
                name: "number of scales",
                value: count,
                min: 3,
            }
            .into());
        }
        if let (Cutoff::Length(l), Cutoff::Length(u)) = (lower, upper)
            && l >= u
        {
            return Err(FractalError::EmptyRange {
                what: "scales",
                lower: l,
                upper: u,
            });
        }
        Ok(Self {
            lower,
            upper,
            count,
            particle_size: None,
            per_period: None,
        })
    }

    /// Scales commensurate with a self-similar set of similarity ratio `ratio`: the lengths
    /// L·r^{k/s} (L the set size, s = `per_period`, k any integer) between the same
    /// cut-offs, instead of `count` of them. Every phase of the log-periodic modulation then
    /// recurs at the same points of each period, which [`crate::FitRange::log_periodic`]
    /// fits out. Box counting takes the sides L/m with m = q·(1/r)^j for s fixed integers
    /// q, the divisors of L nearest to this series, so it needs 1/r to be an integer.
    ///
    /// ```
    /// use granular_fractal::{Cutoff, Scales};
    /// let scales = Scales::new(Cutoff::ParticleSizes(2.0), Cutoff::SetFraction(0.25), 24)?
    ///     .per_period(1.0 / 3.0, 4)?;
    /// assert_eq!(scales.commensurate(), Some((1.0 / 3.0, 4)));
    /// # Ok::<(), granular_fractal::FractalError>(())
    /// ```
    ///
    /// # Errors
    /// A ratio outside (0, 1), or `per_period` not in 1..=[`MAX_PER_PERIOD`].
    pub fn per_period(mut self, ratio: f64, per_period: usize) -> Result<Self, FractalError> {
        crate::periodic::log_period(ratio)?;
        if !(1..=MAX_PER_PERIOD).contains(&per_period) {
            return Err(granular_core::ParameterError::Inconsistent {
                what: format!("scales per period must be 1 to {MAX_PER_PERIOD}, not {per_period}"),
            }
            .into());
        }
        self.per_period = Some((ratio, per_period));
        Ok(self)
    }

    /// The similarity ratio and scales per period of a commensurate series, if set.
    #[must_use]
    pub fn commensurate(&self) -> Option<(f64, usize)> {
        self.per_period
    }

    /// Uses a known particle size instead of the one measured from the set (twice the mean
    /// radius, or the median nearest-neighbour distance).
    ///
    /// # Errors
    /// A size that is not finite and positive.
    pub fn particle_size(mut self, size: f64) -> Result<Self, FractalError> {
        self.particle_size = Some(params::positive("particle size", size)?);
        Ok(self)
    }

    /// The validated geometry of `set`, with this particle size if one was given.
    ///
    /// # Errors
    /// As [`SetGeometry::of`].
    pub fn geometry<V: Vector, S: PointSet<V> + ?Sized>(
        &self,
        set: &S,
    ) -> Result<SetGeometry<V>, FractalError> {
        let g = SetGeometry::of(set)?;
        match self.particle_size {
            Some(a) => g.with_particle_size(a),
            None => Ok(g),
        }
    }

    /// Scales from `lower` particle sizes to `upper` of the set size: the estimators'
    /// defaults, valid by construction.
    pub(crate) fn standard(lower: f64, upper: f64, count: usize) -> Self {
        Self {
            lower: Cutoff::ParticleSizes(lower),
            upper: Cutoff::SetFraction(upper),
            count,
            particle_size: None,
            per_period: None,
        }
    }

    /// The lower cut-off.
    #[must_use]
    pub fn lower(&self) -> Cutoff {
        self.lower
    }

    /// The upper cut-off.
    #[must_use]
    pub fn upper(&self) -> Cutoff {
        self.upper
    }

    /// Number of scales (not used by a commensurate series, whose cut-offs fix it).
    #[must_use]
    pub fn count(&self) -> usize {
        self.count
    }

    /// The same cut-offs with another number of scales.
    ///
    /// # Errors
    /// Fewer than 3 scales.
    pub fn with_count(self, count: usize) -> Result<Self, FractalError> {
        Ok(Self {
            count: Self::new(self.lower, self.upper, count)?.count,
            ..self
        })
    }

    /// The cut-offs as lengths for `geometry`: (lower, upper), upper at most the set size.
    ///
    /// # Errors
    /// [`FractalError::TooFewScales`] if the lower cut-off is not below the upper one.
    pub fn resolve<V: Vector>(
        &self,
        method: &'static str,
        geometry: &SetGeometry<V>,
    ) -> Result<(f64, f64), FractalError> {
        let lower = self.lower.resolve(geometry);
        let upper = self.upper.resolve(geometry).min(geometry.size());
        if lower < upper {
            Ok((lower, upper))
        } else {
            Err(FractalError::TooFewScales {
                method,
                got: 0,
                lower,
                upper,
            })
        }
    }

    /// The geometric series of lengths for `geometry`, smallest first.
    ///
    /// # Errors
    /// As [`Scales::resolve`].
    pub fn lengths<V: Vector>(
        &self,
        method: &'static str,
        geometry: &SetGeometry<V>,
    ) -> Result<Vec<f64>, FractalError> {
        let (lower, upper) = self.resolve(method, geometry)?;
        let Some((ratio, per_period)) = self.per_period else {
            return Ok(geometric(lower, upper, self.count));
        };
        let size = geometry.size();
        let lengths = commensurate(size, lower, upper, ratio, per_period);
        if lengths.len() < 3 {
            return Err(FractalError::TooFewScales {
                method,
                got: lengths.len(),
                lower,
                upper,
            });
        }
        Ok(lengths)
    }
}

/// `count ≥ 2` values from `lower` to `upper` in geometric progression, ends exact.
#[must_use]
pub(crate) fn geometric(lower: f64, upper: f64, count: usize) -> Vec<f64> {
    let ratio = (upper / lower).ln() / (count - 1) as f64;
    (0..count)
        .map(|k| {
            if k + 1 == count {
                upper
            } else {
                lower * (ratio * k as f64).exp()
            }
        })
        .collect()
}

/// Relative slack on the cut-offs of a commensurate series, so that a cut-off that is itself
/// one of its lengths (L/4 = L·2^−2) is kept whatever the roundoff in L.
const CUTOFF_SLACK: f64 = 1e-9;

/// The lengths `size`·ratio^{k/s} in [lower, upper] (to [`CUTOFF_SLACK`]), smallest first.
fn commensurate(size: f64, lower: f64, upper: f64, ratio: f64, per_period: usize) -> Vec<f64> {
    let s = per_period as f64;
    let step = (1.0 / ratio).ln() / s;
    // k counts steps down from the set size.
    let k_min = ((size / upper).ln() / step - CUTOFF_SLACK / step).ceil() as i64;
    let k_max = ((size / lower).ln() / step + CUTOFF_SLACK / step).floor() as i64;
    (k_min..=k_max)
        .rev()
        .map(|k| size * (-step * k as f64).exp())
        .collect()
}

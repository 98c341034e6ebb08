//! The radial distribution function g(r) and its contact value.

use granular_core::{ParameterError, Spin, Vector};

use crate::boundary::Boundaries;
use crate::particles::Particles;

/// g(r) accumulated over snapshots: a histogram of pair distances r < `r_max` in `bins`
/// equal bins, normalised by the pairs an ideal gas of the same N and volume puts in each
/// shell, N(N − 1)/2 · V_shell / V (the N − 1 removes the O(1/N) bias of N²).
///
/// ```
/// use granular_scene::{observables_rdf::RadialDistribution, Boundaries};
/// use granular_scene::{ParticleInit, Scene};
/// use glam::DVec2;
/// let scene = Scene::<DVec2>::builder()
///     .domain(DVec2::ZERO, DVec2::splat(10.0))
///     .periodic([true, true])
///     .particles((0..100).map(|k| {
///         ParticleInit::new(DVec2::new((k % 10) as f64 + 0.5, (k / 10) as f64 + 0.5), 0.4)
///     }))
///     .build()?;
/// let mut g = RadialDistribution::new(3.0, 20, 100.0)?;
/// g.add(scene.particles(), scene.boundaries(), 0.0);
/// // The square lattice: 4 neighbours at r = 1, in the bin [0.90, 1.05): 200 pairs where
/// // an ideal gas of N = 100 in V = 100 puts N(N − 1)/(2V) · π(1.05² − 0.9²).
/// let (r, value) = g.values().nth(6).unwrap();
/// assert!((r - 0.975).abs() < 1e-12);
/// let ideal = 100.0 * 99.0 / 200.0 * core::f64::consts::PI * (1.05f64.powi(2) - 0.81);
/// assert!((value - 200.0 / ideal).abs() < 1e-9 * value);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RadialDistribution {
    r_max: f64,
    width: f64,
    counts: Vec<u64>,
    /// Σ over snapshots of N(N − 1)/(2V), the ideal pair density of each.
    ideal: f64,
    volume: f64,
    dim: usize,
}

impl RadialDistribution {
    /// An empty histogram of `bins` bins up to `r_max`, for a system of volume `volume`.
    ///
    /// # Errors
    /// `r_max` or `volume` not positive and finite, or no bins.
    pub fn new(r_max: f64, bins: usize, volume: f64) -> Result<Self, ParameterError> {
        use granular_core::params::positive;
        let r_max = positive("largest distance of g(r)", r_max)?;
        let volume = positive("volume", volume)?;
        positive("bins of g(r)", bins as f64)?;
        Ok(Self {
            r_max,
            width: r_max / bins as f64,
            counts: vec![0; bins],
            ideal: 0.0,
            volume,
            dim: 0,
        })
    }

    /// Adds the pair distances of `particles` at time `t` (minimum images through the
    /// periodic and sliding boundaries). With a periodic box, `r_max` should not exceed half
    /// its shortest side: beyond it a pair has more than one image within reach and only
    /// the nearest is counted.
    pub fn add<V: Vector, S: Spin>(
        &mut self,
        particles: &Particles<V, S>,
        boundaries: &Boundaries<V>,
        t: f64,
    ) {
        let pos = particles.positions();
        let n = pos.len();
        self.dim = V::DIM;
        self.ideal += (n * n.saturating_sub(1)) as f64 / (2.0 * self.volume);
        let (r_max, width) = (self.r_max, self.width);
        let counts = &mut self.counts;
        let mut record = |d2: f64| {
            if d2 < r_max * r_max {
                let k = ((d2.sqrt() / width) as usize).min(counts.len() - 1);
                counts[k] += 1;
            }
        };
        match boundaries.pair_grid(pos, r_max) {
            Ok(grid) if boundaries.lees_edwards.is_none() => {
                grid.for_each_pair_within(r_max, pos, |_, _, _, d2| record(d2));
            }
            _ => {
                for i in 0..n {
                    for j in i + 1..n {
                        record(boundaries.separation(pos[i], pos[j], t).length_squared());
                    }
                }
            }
        }
    }

    /// (bin centre r, g(r)) for every bin (g = 0 before any snapshot).
    pub fn values(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.counts.iter().enumerate().map(move |(k, &c)| {
            let (r0, r1) = (k as f64 * self.width, (k + 1) as f64 * self.width);
            let shell = shell_volume(self.dim, r0, r1);
            let expected = self.ideal * shell;
            let g = if expected > 0.0 {
                c as f64 / expected
            } else {
                0.0
            };
            (0.5 * (r0 + r1), g)
        })
    }

    /// The contact value g(σ⁺): a least-squares quadratic through the bins lying wholly in
    /// [σ, σ + `reach`], evaluated at σ, and its standard error from the counting
    /// (Poisson) noise of those bins. The quadratic absorbs the curvature of g(r) near
    /// contact over a reach of about 0.1–0.2 σ; the bins must be narrow against it.
    ///
    /// # Errors
    /// Fewer than four bins in the range.
    pub fn contact_value(&self, sigma: f64, reach: f64) -> Result<(f64, f64), ParameterError> {
        let points: Vec<(f64, f64, f64)> = self
            .values()
            .zip(&self.counts)
            .filter(|((r, _), _)| {
                r - 0.5 * self.width >= sigma * (1.0 - 1e-12)
                    && r + 0.5 * self.width <= sigma + reach
            })
            .map(|((r, g), &c)| {
                // Var g = g² / counts for a Poisson count.
                let var = if c > 0 {
                    g * g / c as f64
                } else {
                    f64::INFINITY
                };
                (r - sigma, g, var)
            })
            .collect();
        if points.len() < 4 {
            return Err(ParameterError::Inconsistent {
                what: format!(
                    "{} bins of g(r) within [σ, σ + {reach}]: the contact fit needs four",
                    points.len()
                ),
            });
        }
        Ok(weighted_quadratic_intercept(&points))
    }
}

/// Volume of the shell r0 ≤ r < r1 in `dim` (2 or 3) dimensions.
fn shell_volume(dim: usize, r0: f64, r1: f64) -> f64 {
    use core::f64::consts::PI;
    match dim {
        2 => PI * (r1 * r1 - r0 * r0),
        _ => 4.0 / 3.0 * PI * (r1.powi(3) - r0.powi(3)),
    }
}

/// Intercept of the weighted least-squares quadratic a + b x + c x² through (x, y, var y),
/// and its standard error √((AᵀWA)⁻¹)₀₀.
fn weighted_quadratic_intercept(points: &[(f64, f64, f64)]) -> (f64, f64) {
    // Normal equations M p = v with M_kl = Σ w x^(k+l), v_k = Σ w x^k y.
    let mut m = [[0.0f64; 3]; 3];
    let mut v = [0.0f64; 3];
    for &(x, y, var) in points {
        let w = 1.0 / var;
        let powers = [1.0, x, x * x];
        for k in 0..3 {
            v[k] += w * powers[k] * y;
            for l in 0..3 {
                m[k][l] += w * powers[k] * powers[l];
            }
        }
    }
    let inv = invert3(&m);
    let a: f64 = (0..3).map(|l| inv[0][l] * v[l]).sum();
    (a, inv[0][0].max(0.0).sqrt())
}

/// Inverse of a symmetric positive definite 3×3 matrix by cofactors.
fn invert3(m: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let c = |r: usize, s: usize| {
        let (r1, r2) = ((r + 1) % 3, (r + 2) % 3);
        let (s1, s2) = ((s + 1) % 3, (s + 2) % 3);
        m[r1][s1] * m[r2][s2] - m[r1][s2] * m[r2][s1]
    };
    let det = m[0][0] * c(0, 0) + m[0][1] * c(0, 1) + m[0][2] * c(0, 2);
    let mut inv = [[0.0; 3]; 3];
    for (r, row) in inv.iter_mut().enumerate() {
        for (s, x) in row.iter_mut().enumerate() {
            *x = c(s, r) / det;
        }
    }
    inv
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_quadratic_fit_recovers_a_quadratic_exactly() {
        // y = 2.5 − 3x + 4x²: the intercept 2.5 whatever the weights.
        let points: Vec<_> = (0..8)
            .map(|k| {
                let x = 0.01 * (k as f64 + 0.5);
                (x, 2.5 - 3.0 * x + 4.0 * x * x, 1.0 + k as f64)
            })
            .collect();
        let (a, _) = weighted_quadratic_intercept(&points);
        assert!((a - 2.5).abs() < 1e-9, "{a}");
    }

    #[test]
    fn shells_sum_to_the_ball() {
        use core::f64::consts::PI;
        let total: f64 = (0..10)
            .map(|k| shell_volume(3, 0.1 * k as f64, 0.1 * (k + 1) as f64))
            .sum();
        assert!((total - 4.0 / 3.0 * PI).abs() < 1e-12);
        assert!((shell_volume(2, 0.0, 2.0) - 4.0 * PI).abs() < 1e-12);
    }
}

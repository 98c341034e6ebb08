//! Exact first-hitting laws of Brownian motion that let a walker come back from far away in
//! one move instead of being killed (docs/references.md §5, derived in docs/theory.md).
//!
//! - 2D, circle of radius R seen from distance r > R: the walker surely hits it, at an angle
//!   θ from its own direction distributed by the exterior Poisson kernel
//!   P(θ) = (ρ² − 1)/(2π(ρ² + 1 − 2ρ cos θ)), ρ = r/R: a wrapped Cauchy law of
//!   concentration q = R/r, sampled as θ = 2 atan(((1 − q)/(1 + q)) tan(π(U − ½))).
//! - 3D, sphere of radius R: hit with probability R/r (else the walker escapes to infinity);
//!   given a hit, u = cos θ has density ∝ (a − b u)^(−3/2), a = r² + R², b = 2rR, and
//!   s = (a − b u)^(−1/2) is uniform on [1/(r + R), 1/(r − R)].
//! - A line (2D) at distance h: the hitting point is Cauchy with scale h about the foot of
//!   the perpendicular. A plane (3D): the lateral offset has P(|offset| > ρ) = h/√(h² + ρ²),
//!   in a uniform direction.

use core::f64::consts::{PI, TAU};
use rand::{Rng, RngExt};

/// Angle from the walker's own direction at which a 2D walker at distance `r` from the
/// centre first hits the circle of radius `radius < r`: a sample of the exterior Poisson
/// kernel.
///
/// ```
/// use granular_aggregation::harmonic::circle_hit_angle;
/// let mut rng = granular_core::rng::stream(1, 0);
/// let theta = circle_hit_angle(10.0, 1.0, &mut rng);
/// assert!(theta.abs() <= std::f64::consts::PI);
/// ```
#[inline]
#[must_use]
pub fn circle_hit_angle<R: Rng + ?Sized>(r: f64, radius: f64, rng: &mut R) -> f64 {
    // (1 − q)/(1 + q) with q = R/r, written without forming q to keep r ≈ R accurate.
    let k = (r - radius) / (r + radius);
    let u: f64 = rng.random();
    2.0 * (k * (PI * (u - 0.5)).tan()).atan()
}

/// Whether a 3D walker at distance `r` from the centre ever hits the sphere of radius
/// `radius < r` and, if so, the cosine of the hitting angle from its own direction.
///
/// ```
/// use granular_aggregation::harmonic::sphere_hit_cosine;
/// let mut rng = granular_core::rng::stream(1, 0);
/// let hits = (0..10_000).filter(|_| sphere_hit_cosine(4.0, 1.0, &mut rng).is_some()).count();
/// assert!((hits as f64 / 10_000.0 - 0.25).abs() < 0.02); // P(hit) = R/r
/// ```
#[inline]
#[must_use]
pub fn sphere_hit_cosine<R: Rng + ?Sized>(r: f64, radius: f64, rng: &mut R) -> Option<f64> {
    let hit: f64 = rng.random();
    if hit * r >= radius {
        return None;
    }
    let xi: f64 = rng.random();
    let (lo, hi) = (1.0 / (r + radius), 1.0 / (r - radius));
    let s = lo + xi * (hi - lo);
    let (a, b) = (r * r + radius * radius, 2.0 * r * radius);
    Some(((a - 1.0 / (s * s)) / b).clamp(-1.0, 1.0))
}

/// Offset along a line, from the foot of the perpendicular, at which a 2D walker at
/// distance `height` first hits the line: Cauchy with scale `height`.
#[inline]
#[must_use]
pub fn line_hit_offset<R: Rng + ?Sized>(height: f64, rng: &mut R) -> f64 {
    let u: f64 = rng.random();
    height * (PI * (u - 0.5)).tan()
}

/// Offset in a plane, from the foot of the perpendicular, at which a 3D walker at distance
/// `height` first hits the plane: radius with P(> ρ) = h/√(h² + ρ²), uniform direction.
#[inline]
#[must_use]
pub fn plane_hit_offset<R: Rng + ?Sized>(height: f64, rng: &mut R) -> (f64, f64) {
    // 1 − U ∈ (0, 1] keeps the radius finite.
    let u = 1.0 - rng.random::<f64>();
    let rho = height * ((1.0 - u) * (1.0 + u)).sqrt() / u;
    let (s, c) = (TAU * rng.random::<f64>()).sin_cos();
    (rho * c, rho * s)
}

/// Exterior Poisson kernel of the circle: density of the hitting angle θ (from the walker's
/// direction) for a walker at `ratio` = r/R > 1.
#[must_use]
pub fn poisson_kernel(ratio: f64, theta: f64) -> f64 {
    (ratio * ratio - 1.0) / (TAU * (ratio * ratio + 1.0 - 2.0 * ratio * theta.cos()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use granular_core::rng::stream;

    #[test]
    fn poisson_kernel_is_normalised() {
        // Midpoint rule over [−π, π]; the kernel is smooth and periodic, so this converges
        // spectrally.
        for ratio in [1.1, 2.0, 10.0] {
            let n = 20_000;
            let h = TAU / n as f64;
            let total: f64 = (0..n)
                .map(|i| poisson_kernel(ratio, -PI + (i as f64 + 0.5) * h) * h)
                .sum();
            assert!((total - 1.0).abs() < 1e-10, "ratio {ratio}: {total}");
        }
    }

    #[test]
    fn plane_offset_median_is_height_root_three() {
        // P(ρ > m) = 1/2 ⇔ h/√(h² + m²) = 1/2 ⇔ m = √3 h.
        let mut rng = stream(3, 0);
        let n = 40_000;
        let below = (0..n)
            .filter(|_| {
                let (x, y) = plane_hit_offset(2.0, &mut rng);
                x.hypot(y) < 2.0 * 3f64.sqrt()
            })
            .count();
        // Binomial standard error √(n/4) = 100; 5σ.
        assert!((below as f64 - n as f64 / 2.0).abs() < 500.0, "{below}");
    }
}

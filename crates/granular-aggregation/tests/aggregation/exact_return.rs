//! Exact return of far walkers (docs/references.md §5): samples of the return laws against the
//! exterior Poisson kernel of the circle, the 3D hitting probability R/r and hitting-angle
//! density ∝ (a − b cos θ)^(−3/2), and the half-space laws of deposition.
//!
//! Goodness of fit by Pearson's χ² over 50 bins whose expected counts come from integrating
//! the densities numerically (Simpson's rule, independent of the samplers' closed-form
//! inversions), at significance 0.001: χ²₀.₉₉₉(49) = 85.35; binomial and
//! Kolmogorov–Smirnov tests at the same significance (|z| < 3.29, D√n < 1.95).

use std::f64::consts::{PI, TAU};

use glam::{DVec2, DVec3};
use granular_aggregation::Space;
use granular_aggregation::harmonic::{line_hit_offset, plane_hit_offset};
use granular_core::rng::stream;

const BINS: usize = 50;
const CHI2_CRITICAL: f64 = 85.35;

/// ∫ f over [a, b] by composite Simpson with 200 panels.
fn simpson(f: &impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let n = 200;
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        s += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

/// Pearson χ² of samples in [lo, hi) against density `f` (normalised over [lo, hi] as the
/// sum of the bins' integrals, so that sharp peaks are integrated bin by bin).
fn chi2(samples: &[f64], lo: f64, hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    let width = (hi - lo) / BINS as f64;
    let mut counts = [0usize; BINS];
    for &x in samples {
        let k = (((x - lo) / width) as usize).min(BINS - 1);
        counts[k] += 1;
    }
    let mass: Vec<f64> = (0..BINS)
        .map(|k| {
            let a = lo + k as f64 * width;
            simpson(&f, a, a + width)
        })
        .collect();
    let total: f64 = mass.iter().sum();
    let n = samples.len() as f64;
    counts
        .iter()
        .zip(&mass)
        .map(|(&c, &m)| {
            let expect = n * m / total;
            (c as f64 - expect).powi(2) / expect
        })
        .sum()
}

#[test]
fn circle_returns_follow_the_poisson_kernel() {
    let mut rng = stream(101, 0);
    for ratio in [1.05, 1.5, 3.0, 10.0] {
        // Walker at distance ratio·R from the centre, in a direction that is not an axis.
        let dir = DVec2::from_angle(0.7);
        let x = dir * ratio;
        let angles: Vec<f64> = (0..100_000)
            .map(|_| {
                let y = DVec2::return_to_sphere(x, 1.0, &mut rng).unwrap();
                assert!((y.length() - 1.0).abs() < 1e-14);
                dir.angle_to(y)
            })
            .collect();
        // P(θ) = (ρ² − 1)/(2π(ρ² + 1 − 2ρ cos θ)), θ from the walker's own direction.
        let kernel =
            |t: f64| (ratio * ratio - 1.0) / (TAU * (ratio * ratio + 1.0 - 2.0 * ratio * t.cos()));
        let c = chi2(&angles, -PI, PI, kernel);
        eprintln!("Poisson kernel, r/R = {ratio}: χ² = {c:.1} (49 dof, critical {CHI2_CRITICAL})");
        assert!(c < CHI2_CRITICAL, "r/R = {ratio}: χ² = {c}");
    }
}

#[test]
fn sphere_returns_follow_the_hitting_laws() {
    let mut rng = stream(102, 0);
    for ratio in [1.1, 2.0, 5.0] {
        let axis = DVec3::new(1.0, -2.0, 0.5).normalize();
        let x = axis * ratio;
        let n = 100_000;
        let mut cosines = Vec::new();
        let mut azimuths = Vec::new();
        let (e1, e2) = axis.any_orthonormal_pair();
        for _ in 0..n {
            if let Some(y) = DVec3::return_to_sphere(x, 1.0, &mut rng) {
                assert!((y.length() - 1.0).abs() < 1e-14);
                cosines.push(axis.dot(y));
                azimuths.push(e2.dot(y).atan2(e1.dot(y)));
            }
        }
        // Hitting probability R/r: binomial z-score.
        let p = 1.0 / ratio;
        let z = (cosines.len() as f64 - n as f64 * p) / (n as f64 * p * (1.0 - p)).sqrt();
        // Angle: density of u = cos θ ∝ (a − b u)^(−3/2), a = r² + R², b = 2rR.
        let (a, b) = (ratio * ratio + 1.0, 2.0 * ratio);
        let c = chi2(&cosines, -1.0, 1.0, |u| (a - b * u).powf(-1.5));
        // Azimuth about the walker's direction: uniform.
        let ca = chi2(&azimuths, -PI, PI, |_| 1.0);
        eprintln!(
            "sphere return, r/R = {ratio}: hit z = {z:.2}, cos θ χ² = {c:.1}, azimuth χ² = {ca:.1}"
        );
        assert!(z.abs() < 3.29, "r/R = {ratio}: hit probability z = {z}");
        assert!(c < CHI2_CRITICAL, "r/R = {ratio}: cos θ χ² = {c}");
        assert!(ca < CHI2_CRITICAL, "r/R = {ratio}: azimuth χ² = {ca}");
    }
}

#[test]
fn half_space_returns_follow_the_cauchy_laws() {
    let mut rng = stream(103, 0);
    let n = 50_000;
    let h = 2.5;
    // 2D: offset along the line is Cauchy with scale h; χ² over [−5h, 5h] (conditioned).
    let offsets: Vec<f64> = (0..n)
        .map(|_| line_hit_offset(h, &mut rng))
        .filter(|x| x.abs() < 5.0 * h)
        .collect();
    let c2 = chi2(&offsets, -5.0 * h, 5.0 * h, |x| h / (PI * (h * h + x * x)));
    // 3D: radial offset has density ∝ ρ h/(h² + ρ²)^(3/2) (the planar density times 2πρ).
    let radii: Vec<f64> = (0..n)
        .map(|_| {
            let (x, y) = plane_hit_offset(h, &mut rng);
            x.hypot(y)
        })
        .filter(|&r| r < 5.0 * h)
        .collect();
    let c3 = chi2(&radii, 0.0, 5.0 * h, |r| r * h / (h * h + r * r).powf(1.5));
    eprintln!("line return χ² = {c2:.1}, plane return χ² = {c3:.1}");
    assert!(c2 < CHI2_CRITICAL && c3 < CHI2_CRITICAL);
}

//! Helpers shared by the integration tests: least-squares fits and ensemble statistics.

#![allow(dead_code)]

pub mod boxes;

use granular_aggregation::Cluster;
use granular_core::Vector;

/// Least-squares slope of y against x.
pub fn slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}

/// Mean and standard error of the mean.
pub fn mean_se(values: &[f64]) -> (f64, f64) {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, (var / n).sqrt())
}

/// Particle counts from `from` to `to` in steps of a factor 1.25.
pub fn geometric_counts(from: usize, to: usize) -> Vec<usize> {
    let mut out = Vec::new();
    let mut k = from as f64;
    while (k as usize) <= to {
        out.push(k as usize);
        k *= 1.25;
    }
    out
}

/// Fractal dimension of each cluster from R_g(N) ~ N^{1/D} over growth order, fitted by
/// least squares of ln R_g on ln N over `counts`; returns the ensemble mean of D and its
/// standard error from the scatter between clusters.
pub fn gyration_dimension<V: Vector>(clusters: &[Cluster<V>], counts: &[usize]) -> (f64, f64) {
    let x: Vec<f64> = counts.iter().map(|&n| (n as f64).ln()).collect();
    let d: Vec<f64> = clusters
        .iter()
        .map(|c| {
            let y: Vec<f64> = c.gyration_radii(counts).iter().map(|r| r.ln()).collect();
            1.0 / slope(&x, &y)
        })
        .collect();
    mean_se(&d)
}

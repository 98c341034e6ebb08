//! The least-squares fits of the silo: Beverloo's law for the discharge rate and Janssen's
//! saturation for the floor load.

/// A straight line y = intercept + slope x fitted by weighted least squares, with the
/// covariance of its two parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    /// Value at x = 0.
    pub intercept: f64,
    /// dy/dx.
    pub slope: f64,
    /// Variance of the intercept.
    pub var_intercept: f64,
    /// Variance of the slope.
    pub var_slope: f64,
    /// Covariance of intercept and slope.
    pub covariance: f64,
}

/// Weighted least squares of y on x, weights 1/σ². The covariance is scaled by the reduced
/// χ² when that exceeds 1 (scatter larger than the stated errors counts), so the errors are
/// never smaller than the points' own scatter says. `None` for fewer than 3 points or a
/// degenerate x.
#[must_use]
pub fn weighted_line(x: &[f64], y: &[f64], sigma: &[f64]) -> Option<Line> {
    let n = x.len();
    if n < 3 || y.len() != n || sigma.len() != n || sigma.iter().any(|s| s.is_nan() || *s <= 0.0) {
        return None;
    }
    let w: Vec<f64> = sigma.iter().map(|s| 1.0 / (s * s)).collect();
    let sum = |f: &dyn Fn(usize) -> f64| (0..n).map(f).sum::<f64>();
    let (s, sx, sy) = (sum(&|i| w[i]), sum(&|i| w[i] * x[i]), sum(&|i| w[i] * y[i]));
    let (sxx, sxy) = (sum(&|i| w[i] * x[i] * x[i]), sum(&|i| w[i] * x[i] * y[i]));
    let det = s * sxx - sx * sx;
    if det.is_nan() || det <= 0.0 {
        return None;
    }
    let slope = (s * sxy - sx * sy) / det;
    let intercept = (sxx * sy - sx * sxy) / det;
    let chi2 = sum(&|i| w[i] * (y[i] - intercept - slope * x[i]).powi(2));
    let scale = (chi2 / (n - 2) as f64).max(1.0);
    Some(Line {
        intercept,
        slope,
        var_intercept: scale * sxx / det,
        var_slope: scale * s / det,
        covariance: -scale * sx / det,
    })
}

/// Beverloo's law W = C (D − k d)^b fitted to rates `w` ± `sigma` at orifice widths `d`
/// (in grain diameters).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Beverloo {
    /// C of the fit with b = 3/2.
    pub c: f64,
    /// k of the fit with b = 3/2.
    pub k: f64,
    /// Standard error of k.
    pub k_error: f64,
    /// The exponent b fitted with k fixed at the value above.
    pub exponent: f64,
    /// Its statistical error (the log–log regression's).
    pub exponent_stat: f64,
    /// Its systematic error: the largest change of b when k moves by ± its error.
    pub exponent_sys: f64,
}

impl Beverloo {
    /// Two linear fits: W^{2/3} = C^{2/3} (D − k) against D gives C and k at b = 3/2; then
    /// ln W = ln C′ + b ln(D − k) with that k gives b. `None` for fewer than 3 widths, a rate
    /// that is not positive, or a width not above the fitted k.
    #[must_use]
    pub fn fit(d: &[f64], w: &[f64], sigma: &[f64]) -> Option<Self> {
        if w.iter().any(|w| w.is_nan() || *w <= 0.0) {
            return None;
        }
        // σ(W^{2/3}) = (2/3) W^{−1/3} σ(W).
        let y: Vec<f64> = w.iter().map(|w| w.powf(2.0 / 3.0)).collect();
        let sy: Vec<f64> = w
            .iter()
            .zip(sigma)
            .map(|(w, s)| 2.0 / 3.0 * w.powf(-1.0 / 3.0) * s)
            .collect();
        let line = weighted_line(d, &y, &sy)?;
        let k = -line.intercept / line.slope;
        // k = −α/β: ∂k/∂α = −1/β, ∂k/∂β = α/β² = −k/β.
        let var_k = (line.var_intercept + k * k * line.var_slope + 2.0 * k * line.covariance)
            / (line.slope * line.slope);
        let k_error = var_k.max(0.0).sqrt();
        let exponent_at = |k: f64| exponent_with(d, w, sigma, k);
        let (exponent, exponent_stat) = exponent_at(k)?;
        let exponent_sys = [k - k_error, k + k_error]
            .iter()
            .filter_map(|&k| exponent_at(k))
            .map(|(b, _)| (b - exponent).abs())
            .fold(0.0, f64::max);
        Some(Self {
            c: line.slope.powf(1.5),
            k,
            k_error,
            exponent,
            exponent_stat,
            exponent_sys,
        })
    }

    /// The exponent's error, statistical and systematic in quadrature.
    #[must_use]
    pub fn exponent_error(&self) -> f64 {
        self.exponent_stat.hypot(self.exponent_sys)
    }

    /// The law with b = 3/2 at orifice width `d`.
    #[must_use]
    pub fn rate(&self, d: f64) -> f64 {
        self.c * (d - self.k).max(0.0).powf(1.5)
    }
}

/// Beverloo's law with C, k and the exponent all free: for each k on a grid of 2000 points
/// in [−3, D_min − 0.05] the weighted straight line of ln W against ln(D − k) gives C(k),
/// b(k) and χ²(k); the fit is the k of least χ².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeBeverloo {
    /// k of least χ².
    pub k: f64,
    /// The exponent there.
    pub exponent: f64,
    /// Its error: the log fit's at that k and, in quadrature, the largest change of b over
    /// the k whose χ² is within max(1, χ²_min/(n − 3)) of the minimum (the profile interval).
    pub exponent_error: f64,
}

impl FreeBeverloo {
    /// `None` for fewer than 4 widths (three parameters) or a rate that is not positive.
    #[must_use]
    pub fn fit(d: &[f64], w: &[f64], sigma: &[f64]) -> Option<Self> {
        if d.len() < 4 || w.iter().any(|w| w.is_nan() || *w <= 0.0) {
            return None;
        }
        let d_min = d.iter().copied().fold(f64::INFINITY, f64::min);
        let (lo, hi) = (-3.0, d_min - 0.05);
        let profile: Vec<(f64, f64, f64, f64)> = (0..2000)
            .map(|i| lo + (hi - lo) * f64::from(i) / 1999.0)
            .filter_map(|k| {
                let (b, stat, chi2) = log_fit(d, w, sigma, k)?;
                Some((k, b, stat, chi2))
            })
            .collect();
        let &(k, exponent, stat, chi2) = profile.iter().min_by(|a, b| a.3.total_cmp(&b.3))?;
        let allowance = (chi2 / (d.len() - 3) as f64).max(1.0);
        let spread = profile
            .iter()
            .filter(|p| p.3 <= chi2 + allowance)
            .map(|p| (p.1 - exponent).abs())
            .fold(0.0, f64::max);
        Some(Self {
            k,
            exponent,
            exponent_error: stat.hypot(spread),
        })
    }
}

/// The slope b of ln W against ln(D − k), its standard error, and the fit's χ².
fn log_fit(d: &[f64], w: &[f64], sigma: &[f64], k: f64) -> Option<(f64, f64, f64)> {
    if d.iter().any(|d| d.is_nan() || *d <= k) {
        return None;
    }
    let x: Vec<f64> = d.iter().map(|d| (d - k).ln()).collect();
    let y: Vec<f64> = w.iter().map(|w| w.ln()).collect();
    let s: Vec<f64> = w.iter().zip(sigma).map(|(w, s)| s / w).collect();
    let line = weighted_line(&x, &y, &s)?;
    let chi2 = (0..x.len())
        .map(|i| ((y[i] - line.intercept - line.slope * x[i]) / s[i]).powi(2))
        .sum();
    Some((line.slope, line.var_slope.sqrt(), chi2))
}

/// The slope b of ln W against ln(D − k), with its standard error.
fn exponent_with(d: &[f64], w: &[f64], sigma: &[f64], k: f64) -> Option<(f64, f64)> {
    if d.iter().any(|d| d.is_nan() || *d <= k) {
        return None;
    }
    let x: Vec<f64> = d.iter().map(|d| (d - k).ln()).collect();
    let y: Vec<f64> = w.iter().map(|w| w.ln()).collect();
    let s: Vec<f64> = w.iter().zip(sigma).map(|(w, s)| s / w).collect();
    let line = weighted_line(&x, &y, &s)?;
    Some((line.slope, line.var_slope.sqrt()))
}

/// Janssen's saturation p(H) = p_∞ (1 − exp(−H/λ)) fitted to floor pressures `p` at fill
/// heights `h` by least squares in both parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Janssen {
    /// The saturated pressure p_∞.
    pub p_sat: f64,
    /// Standard error of p_∞.
    pub p_sat_error: f64,
    /// The saturation length λ.
    pub lambda: f64,
    /// Standard error of λ.
    pub lambda_error: f64,
}

impl Janssen {
    /// For a given λ the best p_∞ is linear (Σ p u / Σ u², u = 1 − e^{−H/λ}); λ minimises
    /// the remaining sum of squares, found by golden-section search on ln λ between H_min/20
    /// and 100 H_max. The errors come from the Jacobian at the minimum, σ² (JᵀJ)⁻¹ with
    /// σ² the residual variance over n − 2. `None` for fewer than 3 heights.
    #[must_use]
    pub fn fit(h: &[f64], p: &[f64]) -> Option<Self> {
        let n = h.len();
        if n < 3 || p.len() != n || h.iter().any(|h| h.is_nan() || *h <= 0.0) {
            return None;
        }
        let best_p = |lambda: f64| {
            let u = h.iter().map(|h| 1.0 - (-h / lambda).exp());
            let (pu, uu) = u
                .zip(p)
                .fold((0.0, 0.0), |(pu, uu), (u, p)| (pu + p * u, uu + u * u));
            pu / uu
        };
        let residual = |lambda: f64| {
            let ps = best_p(lambda);
            h.iter()
                .zip(p)
                .map(|(h, p)| (p - ps * (1.0 - (-h / lambda).exp())).powi(2))
                .sum::<f64>()
        };
        let h_min = h.iter().copied().fold(f64::INFINITY, f64::min);
        let h_max = h.iter().copied().fold(0.0, f64::max);
        let ln_lambda = golden_min(
            |x| residual(x.exp()),
            (h_min / 20.0).ln(),
            (100.0 * h_max).ln(),
        );
        let lambda = ln_lambda.exp();
        let p_sat = best_p(lambda);
        let sigma2 = residual(lambda) / (n - 2) as f64;
        // Jacobian columns: ∂p/∂p_∞ = u, ∂p/∂λ = −p_∞ (H/λ²) e^{−H/λ}.
        let (mut a, mut b, mut c) = (0.0, 0.0, 0.0);
        for &h in h {
            let e = (-h / lambda).exp();
            let (ju, jl) = (1.0 - e, -p_sat * h / (lambda * lambda) * e);
            a += ju * ju;
            b += ju * jl;
            c += jl * jl;
        }
        let det = a * c - b * b;
        if det.is_nan() || det <= 0.0 {
            return None;
        }
        Some(Self {
            p_sat,
            p_sat_error: (sigma2 * c / det).sqrt(),
            lambda,
            lambda_error: (sigma2 * a / det).sqrt(),
        })
    }

    /// The fitted pressure at fill height `h`.
    #[must_use]
    pub fn pressure(&self, h: f64) -> f64 {
        self.p_sat * (1.0 - (-h / self.lambda).exp())
    }
}

/// The minimum of a unimodal `f` on [lo, hi] by golden-section search, to 10⁻¹⁰ of the
/// interval.
fn golden_min(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut x1, mut x2) = (hi - r * (hi - lo), lo + r * (hi - lo));
    let (mut f1, mut f2) = (f(x1), f(x2));
    while hi - lo > 1e-10 * (1.0 + lo.abs().max(hi.abs())) {
        if f1 < f2 {
            hi = x2;
            (x2, f2) = (x1, f1);
            x1 = hi - r * (hi - lo);
            f1 = f(x1);
        } else {
            lo = x1;
            (x1, f1) = (x2, f2);
            x2 = lo + r * (hi - lo);
            f2 = f(x2);
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn beverloo_fit_recovers_the_law_it_was_given() {
        // Exact rates of W = 2 (D − 1.4)^{3/2} with 1 % errors: C, k and b come back to
        // rounding (the data lie on the law, so the residuals vanish).
        let d = [4.0, 5.5, 7.0, 9.0, 12.0];
        let w: Vec<f64> = d.iter().map(|d: &f64| 2.0 * (d - 1.4).powf(1.5)).collect();
        let s: Vec<f64> = w.iter().map(|w| 0.01 * w).collect();
        let fit = Beverloo::fit(&d, &w, &s).unwrap();
        assert!((fit.c - 2.0).abs() < 1e-9, "{fit:?}");
        assert!((fit.k - 1.4).abs() < 1e-9, "{fit:?}");
        assert!((fit.exponent - 1.5).abs() < 1e-9, "{fit:?}");
        // The errors follow from the stated 1 %: σ_b ≈ 0.01/√(Σ (x − x̄)²) of the log fit.
        assert!(
            fit.exponent_stat > 1e-3 && fit.exponent_stat < 0.05,
            "{fit:?}"
        );
    }

    #[test]
    fn a_law_of_another_power_shows_in_the_free_fit_only() {
        // W = (D − 1)^2: the b = 3/2 fit misplaces k, and the exponent refitted at that k
        // is far from 3/2, so the exponent check can fail.
        let d = [4.0, 5.5, 7.0, 9.0, 12.0];
        let w: Vec<f64> = d.iter().map(|d: &f64| (d - 1.0).powi(2)).collect();
        let s: Vec<f64> = w.iter().map(|w| 0.01 * w).collect();
        // The two-step fit with b = 3/2 fixed first moves k until the refitted exponent is
        // close to 3/2 again (1.52 here): it cannot tell the power, which is why the scene
        // also fits all three parameters.
        let fit = Beverloo::fit(&d, &w, &s).unwrap();
        assert!((fit.exponent - 1.5).abs() < 0.1, "{fit:?}");
        let free = FreeBeverloo::fit(&d, &w, &s).unwrap();
        assert!((free.exponent - 2.0).abs() < 0.01, "{free:?}");
        assert!((free.k - 1.0).abs() < 0.01, "{free:?}");
        // And the 3/2 law back from the free fit.
        let w: Vec<f64> = d.iter().map(|d: &f64| 2.0 * (d - 1.4).powf(1.5)).collect();
        let free = FreeBeverloo::fit(&d, &w, &s).unwrap();
        assert!((free.exponent - 1.5).abs() < 0.01, "{free:?}");
    }

    #[test]
    fn janssen_fit_recovers_the_saturation_it_was_given() {
        let (p_sat, lambda) = (3.0, 7.0);
        let h = [2.0, 5.0, 10.0, 20.0, 35.0, 50.0];
        let p: Vec<f64> = h
            .iter()
            .map(|h: &f64| p_sat * (1.0 - (-h / lambda).exp()))
            .collect();
        let fit = Janssen::fit(&h, &p).unwrap();
        assert!((fit.lambda - lambda).abs() < 1e-6 * lambda, "{fit:?}");
        assert!((fit.p_sat - p_sat).abs() < 1e-6 * p_sat, "{fit:?}");
        // With ± 0.05 alternating noise λ moves, and stays within 3 of its stated errors.
        let noisy: Vec<f64> = p
            .iter()
            .enumerate()
            .map(|(i, p)| p + if i % 2 == 0 { 0.05 } else { -0.05 })
            .collect();
        let fit = Janssen::fit(&h, &noisy).unwrap();
        assert!(fit.lambda_error > 0.0);
        assert!(
            (fit.lambda - lambda).abs() < 3.0 * fit.lambda_error,
            "{fit:?}"
        );
    }

    #[test]
    fn weighted_line_through_exact_points() {
        let x = [0.0, 1.0, 2.0, 3.0];
        let y = [1.0, 3.0, 5.0, 7.0];
        let line = weighted_line(&x, &y, &[1.0; 4]).unwrap();
        assert!((line.slope - 2.0).abs() < 1e-12 && (line.intercept - 1.0).abs() < 1e-12);
        // Unit errors, no scatter: var(slope) = S/det = 4/(4·14 − 36) = 0.2.
        assert!((line.var_slope - 0.2).abs() < 1e-12);
    }
}

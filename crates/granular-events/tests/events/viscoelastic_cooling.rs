//! Free cooling of a dilute gas of viscoelastic spheres: T ∝ t^{−5/3} at late times
//! (Brilliantov & Pöschel), against T ∝ t^{−2} (Haff) for a constant e, in the same scene.
//!
//! Kinetic theory (σ = m = 1, Maxwellian velocities): a collision with normal approach
//! speed g removes (1 − e(g)²) g²/4, and collisions arrive with g distributed as
//! g e^{−g²/4T}/√(4πT) per unit flux, so the cooling rate ζ = −d ln T/dt is
//! ζ(T) ∝ T^{−3/2} ∫₀^∞ g³ (1 − e(g)²) e^{−g²/4T} dg = 16 √T ∫₀^∞ u³ (1 − e(2√T u)²) e^{−u²} du.
//! Constant e: ζ ∝ T^{1/2}, so dT/dt ∝ −T^{3/2} and T ∝ (t + τ)^{−2}. With
//! 1 − e ∝ g^{1/5}: ζ ∝ T^{1/2 + 1/10} = T^{3/5}, dT/dt ∝ −T^{8/5} and T ∝ (t + τ)^{−5/3}.
//!
//! The test fits the slope of ln T against ln t over a late window (T/T₀ from 10⁻³ to
//! 10⁻⁵) and compares it with the slope the same window has on the solution of
//! dT/dt = −ζ(T) T with the law's own ζ(T) (the integral above, with e(g) written out from
//! its series): for a constant e that is −2 times ln((t₂ + τ)/(t₁ + τ))/ln(t₂/t₁), the
//! finite-τ factor (−1.975 here); for the viscoelastic law it also carries the
//! next order of the series, C₂x² (−1.66). Both are within 1.5 % of the pure exponents
//! −2 and −5/3, which differ by 17 %.

use glam::DVec3;
use granular_collision::viscoelastic::{C1, C2};
use granular_collision::{CollisionLaw, NormalRestitution, PerfectSlip, ViscoelasticRestitution};
use granular_core::{Restitution, Spinless};
use granular_events::EventDriven;
use granular_scene::{Engine, observables};

use crate::common;

/// Particles, packing fraction: L ≈ 30σ is five mean free paths, far below the ≈ 140σ
/// beyond which the shear mode of the cooling gas is unstable (clustering) at
/// 1 − e² ≈ 0.1, so the gas stays homogeneous.
const N: usize = 1000;
const PACKING: f64 = 0.02;
/// The late window, as temperatures.
const WINDOW: (f64, f64) = (1e-3, 1e-5);
/// Dissipation of the viscoelastic law: 1 − e ≈ 0.05 at the thermal speed of T = 1.
const BETA: f64 = 0.04;
/// The constant restitution of the comparison (1 − e² ≈ 0.1 as well).
const E_CONST: f64 = 0.95;

/// e(g) from the series, written out: e = 1 − C₁x + C₂x², x = β g^{1/5}.
fn e_viscoelastic(g: f64) -> f64 {
    let x = BETA * g.powf(0.2);
    1.0 - C1 * x + C2 * x * x
}

/// ζ(T) up to a constant factor, by the integral above (trapezoid rule in u on [0, 8],
/// where e^{−u²} < 10⁻²⁷; the integrand is smooth, so 800 points agree with 4000 to 10⁻¹⁰).
fn cooling_rate(temp: f64, e: impl Fn(f64) -> f64) -> f64 {
    let (m, top) = (800, 8.0);
    let h = top / f64::from(m);
    let sum: f64 = (1..m)
        .map(|k| {
            let u = h * f64::from(k);
            let r = e(2.0 * temp.sqrt() * u);
            u.powi(3) * (1.0 - r * r) * (-u * u).exp()
        })
        .sum();
    16.0 * temp.sqrt() * h * sum
}

/// The slope d ln T/d ln t between the window's temperatures on the solution of
/// dT/dt = −ζ(T) T from T = 1 at t = 0: t(T) = ∫_{ln T}^{0} d ln T′/ζ(T′) (midpoint rule in
/// ln T, 2000 steps: 500 give a slope 3·10⁻⁶ away, and the error falls as the step squared;
/// the slope does not depend on ζ's constant factor).
fn window_slope(e: impl Fn(f64) -> f64 + Copy) -> f64 {
    let time_to = |temp: f64| {
        let steps = 2000;
        let h = -temp.ln() / f64::from(steps);
        (0..steps)
            .map(|k| h / cooling_rate((-(f64::from(k) + 0.5) * h).exp(), e))
            .sum::<f64>()
    };
    let (t1, t2) = (time_to(WINDOW.0), time_to(WINDOW.1));
    (WINDOW.1 / WINDOW.0).ln() / (t2 / t1).ln()
}

/// Cooling run: (ln t, ln T) at every step of 2 % in t within the late window, and
/// the number of collisions. Times are found by stepping on in small factors of t.
fn cool<L: CollisionLaw<DVec3, Spinless>>(law: L, seed: u64) -> (Vec<(f64, f64)>, u64) {
    let scene = common::periodic_gas::<DVec3>(N, PACKING, seed);
    let t0 = observables::granular_temperature(scene.particles());
    let mut engine = EventDriven::builder(scene, law).build().unwrap();
    let mut samples = Vec::new();
    let mut t = 1.0;
    loop {
        t *= 1.02;
        engine.advance_to(t).unwrap();
        let ratio = observables::granular_temperature(engine.scene().particles()) / t0;
        if ratio <= WINDOW.0 {
            samples.push((t.ln(), ratio.ln()));
        }
        if ratio <= WINDOW.1 {
            return (samples, engine.totals().collisions);
        }
    }
}

/// Least-squares slope of y against x and its standard error, the latter inflated for the
/// correlation of neighbouring residuals (ρ the lag-one autocorrelation): the effective
/// number of independent samples is n (1 − ρ)/(1 + ρ).
fn fit(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x / n, b + y / n));
    let sxx: f64 = points.iter().map(|(x, _)| (x - mx).powi(2)).sum();
    let sxy: f64 = points.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let slope = sxy / sxx;
    let res: Vec<f64> = points
        .iter()
        .map(|(x, y)| y - my - slope * (x - mx))
        .collect();
    let var = res.iter().map(|r| r * r).sum::<f64>() / (n - 2.0);
    let rho = res.windows(2).map(|w| w[0] * w[1]).sum::<f64>() / (var * (n - 2.0));
    let rho = rho.clamp(0.0, 0.99);
    let se = (var / sxx).sqrt() * ((1.0 + rho) / (1.0 - rho)).sqrt();
    (slope, se)
}

#[test]
fn viscoelastic_gas_cools_as_t_to_the_minus_five_thirds_not_as_haff() {
    let viscoelastic = ViscoelasticRestitution::from_dissipation(BETA).unwrap();
    // The law agrees with the series written out (a check of the reading).
    assert!((viscoelastic.at(0.7) - e_viscoelastic(0.7)).abs() < 1e-15);
    let cases = [
        (
            "e(v)",
            window_slope(e_viscoelastic),
            cool(PerfectSlip::new(viscoelastic), 31),
        ),
        (
            "constant e",
            window_slope(|_| E_CONST),
            cool(PerfectSlip::new(Restitution::new(E_CONST).unwrap()), 31),
        ),
    ];
    let mut slopes = Vec::new();
    for (name, expected, (samples, collisions)) in &cases {
        let (slope, se) = fit(samples);
        // Tolerance: four standard errors of the fit, plus 0.5 % of the exponent for what
        // the kinetic theory above leaves out (the departure of the velocity distribution
        // from the Maxwellian, a₂ ≈ −0.01 for 1 − e ≈ 0.05, moves ζ by (3/16)|a₂| ≈ 0.2 %,
        // and only its drift enters the slope; the collision frequency's density factor is
        // constant in time).
        let tol = 4.0 * se + 0.005 * expected.abs();
        eprintln!(
            "{name}: d ln T/d ln t = {slope:.4} ± {se:.4} over T/T₀ = 1e-3 … 1e-5 \
             ({} samples, {collisions} collisions); expected {expected:.4}, tolerance {tol:.4}",
            samples.len()
        );
        assert!(
            (slope - expected).abs() < tol,
            "{name}: slope {slope}, expected {expected} ± {tol}"
        );
        slopes.push((slope, tol));
    }
    // The window's expectations are the pure exponents up to the finite-τ factor (and the
    // series' next order): within 1.5 %.
    assert!(
        (cases[0].1 + 5.0 / 3.0).abs() < 0.015 * 5.0 / 3.0,
        "{}",
        cases[0].1
    );
    assert!((cases[1].1 + 2.0).abs() < 0.015 * 2.0, "{}", cases[1].1);
    // And the test tells the two apart: the slopes differ by far more than the tolerances.
    let ((a, ta), (b, tb)) = (slopes[0], slopes[1]);
    assert!(
        (a - b).abs() > 3.0 * (ta + tb),
        "e(v) {a} ± {ta}, constant {b} ± {tb}"
    );
}

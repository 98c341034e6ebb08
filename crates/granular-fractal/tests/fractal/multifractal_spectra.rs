//! Generalized dimensions and f(α) of exact multifractals against their closed forms
//! (docs/theory.md, "Exact multifractals"): D_q within 0.02 for 0 ≤ q ≤ 4, the required
//! accuracy; box sides commensurate with the similarity ratio hold whole copies, where the
//! moments are exact to roundoff.

use glam::DVec2;
use granular_fractal::multifractal::{BoxMoments, FixedMass, Measure, Spectrum, standard_q};
use granular_fractal::test_fractals::{self as tf, TestMeasure};
use granular_fractal::{Cutoff, FitRange, FractalError, Scales};

/// The required accuracy of D_q for 0 ≤ q ≤ 4.
const REQUIRED: f64 = 0.02;

fn report(m: &TestMeasure, how: &str, s: &Spectrum) {
    for p in s.points() {
        let exact = m.generalized_dimension(p.q);
        let (alpha, f) = m.alpha_f(p.q);
        eprintln!(
            "{:26} {how:12} q {:5.2}: D {:.4} ± {:.4} exact {exact:.4} ({:+.4}); α {:.4} ({alpha:.4}) f {:.4} ({f:.4})",
            m.name(),
            p.q,
            p.dimension,
            p.error(),
            p.dimension - exact,
            p.alpha,
            p.f
        );
    }
}

fn within_required(m: &TestMeasure, how: &str, s: &Spectrum) {
    report(m, how, s);
    for p in s.points().iter().filter(|p| (0.0..=4.0).contains(&p.q)) {
        let exact = m.generalized_dimension(p.q);
        assert!(
            (p.dimension - exact).abs() <= REQUIRED,
            "{} by {how}: D_{} = {} ± {}, exact {exact}",
            m.name(),
            p.q,
            p.dimension,
            p.error()
        );
    }
}

fn measures() -> [TestMeasure; 2] {
    [
        tf::binomial_cascade(18, 0.3).unwrap(),
        tf::weighted_sierpinski(11, [0.5, 0.3, 0.2]).unwrap(),
    ]
}

/// Sides L/2^j hold whole copies of level j, so Z_q = (Σ p_k^q)^j exactly and every q from
/// −4 to 8 reads τ, D_q, α and f to roundoff (10⁻⁹ allows for the logs of 10⁻²⁰ masses).
#[test]
fn commensurate_box_moments_are_exact() {
    let dyadic = Scales::new(Cutoff::ParticleSizes(2.0), Cutoff::SetFraction(0.25), 24)
        .and_then(|s| s.per_period(0.5, 1))
        .unwrap();
    for m in measures() {
        let s = BoxMoments::default()
            .scales(dyadic)
            .fit(FitRange::ALL)
            .spectrum(m.measure(), &standard_q())
            .unwrap();
        report(&m, "dyadic boxes", &s);
        for p in s.points() {
            let (alpha, f) = m.alpha_f(p.q);
            let exact = [m.generalized_dimension(p.q), m.tau(p.q), alpha, f];
            for (got, want) in [p.dimension, p.tau, p.alpha, p.f].into_iter().zip(exact) {
                assert!((got - want).abs() < 1e-9, "{} q {}: {p:?}", m.name(), p.q);
            }
        }
    }
}

#[test]
fn box_moments_with_the_defaults_on_the_cascade() {
    let cascade = &measures()[0];
    let s = BoxMoments::default()
        .spectrum(cascade.measure(), &standard_q())
        .unwrap();
    within_required(cascade, "box moments", &s);
}

/// The cascade at depth 20: its heaviest point weighs 0.7^20, and the smallest mass fitted
/// is 8 of those (a ball must hold several points wherever it sits), so depth 20 is the
/// first to leave a decade of masses below 1/16.
#[test]
fn fixed_mass_with_the_defaults() {
    let deep = [
        tf::binomial_cascade(20, 0.3).unwrap(),
        measures()[1].clone(),
    ];
    for m in deep {
        let s = FixedMass::default()
            .spectrum(m.measure(), &standard_q())
            .unwrap();
        within_required(&m, "fixed mass", &s);
    }
}

#[test]
fn measures_are_validated() {
    let p = vec![DVec2::ZERO, DVec2::X, DVec2::Y];
    let m = Measure::new(p.clone(), &[2.0, 0.0, 6.0]).unwrap();
    assert_eq!(m.weights(), &[0.25, 0.75]);
    assert!(Measure::new(p.clone(), &[1.0, 2.0]).is_err());
    assert!(Measure::new(p.clone(), &[1.0, -2.0, 1.0]).is_err());
    assert!(Measure::new(p.clone(), &[1.0, f64::NAN, 1.0]).is_err());
    assert!(matches!(
        Measure::new(p.clone(), &[1.0, 0.0, 0.0]),
        Err(FractalError::TooFewPoints { got: 1, .. })
    ));
    let cascade = tf::binomial_cascade(8, 0.3).unwrap();
    assert!(
        BoxMoments::default()
            .spectrum(cascade.measure(), &[])
            .is_err()
    );
    assert!(
        BoxMoments::default()
            .spectrum(cascade.measure(), &[f64::INFINITY])
            .is_err()
    );
    assert!(tf::binomial_cascade(8, 1.0).is_err());
    assert!(tf::weighted_sierpinski(4, [0.5, 0.3, 0.3]).is_err());
    assert!(FixedMass::default().masses(16.0, 1.5, 16).is_err());
    // 2^8 points of largest weight 0.7^8: 8 of them exceed 1/16 of the mass.
    assert!(matches!(
        FixedMass::default().spectrum(cascade.measure(), &[1.0]),
        Err(FractalError::EmptyRange { .. })
    ));
}

//! The viscoelastic restitution series against a direct numerical integration of the
//! Hertz–Kuwabara–Kono contact m* ξ̈ = −m* ρ (ξ^{3/2} + (3/2) A ξ^{1/2} ξ̇),
//! ρ = (4/3) E* √R* / m*, from ξ = 0, ξ̇ = v until the surfaces separate.
//!
//! The integrator here is classical RK4 with a fixed step of 1/20 000 of the elastic time
//! scale (v²/ρ)^{2/5}/v and linear interpolation of the separation instant; its own error is
//! below 10⁻⁸ (checked against the elastic case, where e must be 1).

use granular_collision::viscoelastic::{C1, C2, X_ACCURATE};
use granular_collision::{NormalRestitution, ViscoelasticRestitution};

/// Glass-like pair: E* = 30 GPa, R* = 2.5 mm, m* = 0.1 g.
const E_STAR: f64 = 3.0e10;
const R_STAR: f64 = 2.5e-3;
const M_STAR: f64 = 1.0e-4;

fn rho() -> f64 {
    4.0 / 3.0 * E_STAR * R_STAR.sqrt() / M_STAR
}

/// How the contact ends.
#[derive(Clone, Copy)]
enum End {
    /// When the overlap returns to zero (the force may turn attractive just before).
    Overlap,
    /// When the total force first vanishes during recovery (surfaces separate then).
    Force,
}

/// e = −ξ̇_end / v from integrating the contact at impact speed `v` with dissipative
/// constant `a_diss`.
fn integrate(v: f64, a_diss: f64, end: End) -> f64 {
    let rho = rho();
    let accel = |xi: f64, u: f64| {
        let s = xi.max(0.0).sqrt();
        -rho * (xi.max(0.0) * s + 1.5 * a_diss * s * u)
    };
    let time_scale = (v * v / rho).powf(0.4) / v;
    let h = time_scale / 20_000.0;
    let (mut xi, mut u) = (0.0f64, v);
    for _ in 0..2_000_000 {
        let (k1x, k1u) = (u, accel(xi, u));
        let (k2x, k2u) = (
            u + 0.5 * h * k1u,
            accel(xi + 0.5 * h * k1x, u + 0.5 * h * k1u),
        );
        let (k3x, k3u) = (
            u + 0.5 * h * k2u,
            accel(xi + 0.5 * h * k2x, u + 0.5 * h * k2u),
        );
        let (k4x, k4u) = (u + h * k3u, accel(xi + h * k3x, u + h * k3u));
        let xi2 = xi + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        let u2 = u + h / 6.0 * (k1u + 2.0 * k2u + 2.0 * k3u + k4u);
        // Signed quantity whose zero ends the contact, before and after the step.
        let (f1, f2) = match end {
            End::Overlap => (xi, xi2),
            End::Force => (xi + 1.5 * a_diss * u, xi2 + 1.5 * a_diss * u2),
        };
        if u2 < 0.0 && f2 <= 0.0 && f1 > 0.0 {
            let s = f1 / (f1 - f2);
            return -(u + s * (u2 - u)) / v;
        }
        xi = xi2;
        u = u2;
    }
    panic!("contact did not end");
}

/// Dissipative constant A that makes x = β v^{1/5} = (3/2) A ρ^{2/5} v^{1/5} equal `x`.
fn a_for(x: f64, v: f64) -> f64 {
    x / (1.5 * rho().powf(0.4) * v.powf(0.2))
}

#[test]
fn integrator_is_exact_for_elastic_contact() {
    let e = integrate(1.0, 0.0, End::Overlap);
    eprintln!("elastic Hertz contact: |1 − e| = {:.2e}", (1.0 - e).abs());
    assert!((1.0 - e).abs() < 1e-8, "{e}");
}

#[test]
fn series_matches_hertz_kuwabara_kono_integration_at_small_dissipation() {
    // Tolerances: 10⁻⁴ at small dissipation (the required accuracy), 10⁻³ up to X_ACCURATE (the
    // crate's documented range), and the documented size of the failure beyond it.
    let v = 1.0;
    for (x, tol) in [
        (0.005, 1e-5),
        (0.01, 1e-5),
        (0.02, 1e-4),
        (0.05, 1e-4),
        (X_ACCURATE, 1e-3),
        (0.2, 5e-3),
        (0.4, 3e-2),
        (0.7, 0.13),
    ] {
        let a = a_for(x, v);
        let law = ViscoelasticRestitution::new(E_STAR, R_STAR, M_STAR, a).expect("material");
        let series = law.at(v);
        let overlap = integrate(v, a, End::Overlap);
        let force = integrate(v, a, End::Force);
        let err = (series - overlap).abs();
        eprintln!(
            "x = {x}: e_series = {series:.7}, e(ξ = 0 end) = {overlap:.7} (error {err:.1e}), \
             e(F = 0 end) = {force:.7} (error {:.1e})",
            (series - force).abs()
        );
        assert!(
            err < tol,
            "x = {x}: series {series} vs integration {overlap}"
        );
        // Truncation leaves out −0.5 x³ and beyond: the series overestimates e.
        assert!(x <= 0.02 || series > overlap, "x = {x}");
    }
}

#[test]
fn series_is_universal_in_beta_v_to_the_one_fifth() {
    // The same x reached by different (A, v) gives the same integrated e.
    let x = 0.05;
    let e_slow = integrate(0.1, a_for(x, 0.1), End::Overlap);
    let e_fast = integrate(10.0, a_for(x, 10.0), End::Overlap);
    eprintln!(
        "universality: |e(v = 0.1) − e(v = 10)| = {:.1e}",
        (e_slow - e_fast).abs()
    );
    assert!((e_slow - e_fast).abs() < 1e-8);
}

#[test]
fn prefactor_three_halves_to_three_fifths_is_seventeen_percent_off() {
    // The slip docs/references.md §1 warns of: (3/2)^{3/5} A ρ^{2/5} in place of (3/2) A ρ^{2/5}.
    let (x, v) = (0.01, 1.0);
    let a = a_for(x, v);
    let one_minus_e = 1.0 - integrate(v, a, End::Overlap);
    let wrong_x = 1.5f64.powf(0.6) * a * rho().powf(0.4) * v.powf(0.2);
    let wrong = C1 * wrong_x - C2 * wrong_x * wrong_x;
    let right = 1.0
        - ViscoelasticRestitution::new(E_STAR, R_STAR, M_STAR, a)
            .expect("material")
            .at(v);
    eprintln!(
        "1 − e: integrated {one_minus_e:.6e}, series {right:.6e}, mis-quoted series \
         {wrong:.6e} ({:.1}% off)",
        100.0 * (one_minus_e - wrong) / wrong
    );
    assert!(((right - one_minus_e) / one_minus_e).abs() < 1e-3);
    assert!(((one_minus_e - wrong) / wrong - 0.176).abs() < 0.01);
}

#[test]
fn restitution_tends_to_one_and_falls_with_speed() {
    let law = ViscoelasticRestitution::new(E_STAR, R_STAR, M_STAR, 2e-7).expect("material");
    assert!((law.at(0.0) - 1.0).abs() < 1e-15);
    assert!(1.0 - law.at(1e-12) < 1e-3);
    let mut last = 1.0;
    for k in 0..60 {
        let v = 1e-6 * 1.5f64.powi(k);
        let e = law.at(v);
        assert!(e <= last && (0.0..=1.0).contains(&e), "v = {v}: e = {e}");
        last = e;
    }
    // Held at its minimum beyond the series' turning point instead of rising again.
    let huge = law.at(1e30);
    assert!((huge - ViscoelasticRestitution::MIN_RESTITUTION).abs() < 1e-12);
}

//! Newton's cradle with e = 1: a ball hits a row of two touching balls at rest.
//!
//! Reference: for equal masses the three contacts are solved *simultaneously* by Moreau–Jean.
//! With velocities (1, 0, 0), the Newton law U⁺ = −e U⁻ on both active contacts and
//! complementarity give impulses p₀₁ = 4/3, p₁₂ = 2/3 (m = 1) and the outcome
//! (−1/3, 2/3, 2/3): momentum 1 and energy ½ are conserved, but it is not the sequential
//! event-driven outcome (0, 0, 1) of two binary collisions in a row, which real cradles
//! approach because their balls are not rigid (the pulse travels through them). docs/theory.md
//! explains why a simultaneous impact law cannot distinguish the two.

use granular_contact::{ContactDynamics, Frictionless, Settings};
use granular_core::glam::DVec2;
use granular_scene::{Engine, Mass, ParticleInit, Scene, observables};

#[test]
fn simultaneous_impact_gives_minus_a_third_two_thirds_two_thirds() {
    let a = 0.5;
    let scene = Scene::<DVec2>::builder()
        .particles((0..3).map(|i| {
            let v = if i == 0 { DVec2::X } else { DVec2::ZERO };
            ParticleInit::new(DVec2::new(2.0 * a * i as f64, 0.0), a)
                .mass(Mass::Given(1.0))
                .velocity(v)
        }))
        .build()
        .unwrap();
    let settings = Settings::new(1e-3).tolerance(1e-14).max_iterations(10_000);
    let mut engine =
        ContactDynamics::builder(scene, Frictionless::constant(1.0).unwrap(), settings)
            .build()
            .unwrap();
    let before = (
        observables::momentum(engine.scene().particles()),
        observables::kinetic_energy(engine.scene().particles()),
    );
    let report = engine.advance_to(0.1).unwrap();
    let p = engine.scene().particles();
    let v: Vec<f64> = p.velocities().iter().map(|v| v.x).collect();
    let expected = [-1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0];
    let error = v
        .iter()
        .zip(expected)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let momentum = observables::momentum(p);
    let energy = observables::kinetic_energy(p);
    eprintln!(
        "Newton's cradle e = 1: velocities {v:?}, max error {error:.2e}; momentum {:.2e} off, energy {:.2e} off",
        (momentum - before.0).length(),
        (energy - before.1).abs()
    );
    assert!(error < 1e-10);
    assert!((momentum - before.0).length() < 1e-12);
    assert!((energy - before.1).abs() < 1e-10 * before.1);
    // The sequential answer is excluded: the last ball does not leave alone at speed 1.
    assert!((v[2] - 1.0).abs() > 0.3);
    assert_eq!(report.unconverged_steps, 0);
}

//! Homogeneous cooling of a dilute inelastic gas: Haff's law T(t) = T₀/(1 + t/t₀)² with
//! 1/t₀ = (1 − e²) ω_E(T₀)/(2d) and the Enskog collision frequency (docs/references.md §2).

use crate::common;

use glam::{DVec2, DVec3};
use granular_collision::PerfectSlip;
use granular_core::Restitution;
use granular_events::EventDriven;
use granular_scene::{Engine, ParryVector, observables};

/// Largest relative deviation of T(t) from Haff's law on [0, t₀].
fn haff<V: ParryVector>(n: usize, eta: f64, e: f64, seed: u64) -> f64 {
    let scene = common::periodic_gas::<V>(n, eta, seed);
    let n = scene.particles().len() as f64;
    let volume = common::volume(&scene);
    let density = n / volume;
    let t0_temp = observables::granular_temperature(scene.particles());
    let d = V::DIM as f64;
    // σ = m = 1.
    let omega = if V::DIM == 3 {
        let chi = (1.0 - eta / 2.0) / (1.0 - eta).powi(3);
        4.0 * density * chi * (core::f64::consts::PI * t0_temp).sqrt()
    } else {
        let chi = (1.0 - 7.0 * eta / 16.0) / (1.0 - eta).powi(2);
        2.0 * density * chi * (core::f64::consts::PI * t0_temp).sqrt()
    };
    let t0 = 2.0 * d / ((1.0 - e * e) * omega);
    let mut engine = EventDriven::builder(scene, PerfectSlip::new(Restitution::new(e).unwrap()))
        .build()
        .unwrap();
    let mut worst: f64 = 0.0;
    for k in 1..=10 {
        let t = t0 * f64::from(k) / 10.0;
        engine.advance_to(t).unwrap();
        let temp = observables::granular_temperature(engine.scene().particles());
        let haff = t0_temp / (1.0 + t / t0).powi(2);
        worst = worst.max((temp - haff).abs() / haff);
    }
    eprintln!(
        "Haff {}D, N = {n}, eta = {eta}, e = {e}: t0 = {t0:.2}, {} collisions, worst deviation {worst:.2e}",
        V::DIM,
        engine.totals().collisions
    );
    worst
}

#[test]
fn haff_law_in_three_dimensions() {
    assert!(haff::<DVec3>(8000, 0.05, 0.9, 21) < 0.05);
}

#[test]
fn haff_law_in_two_dimensions() {
    assert!(haff::<DVec2>(8000, 0.05, 0.9, 22) < 0.05);
}

//! A hanging chain of cohesive disks.
//!
//! Reference: statics. N disks of mass m hang in a column from a ceiling, every contact
//! cohesive up to the tensile force c. The contact to the ceiling carries the whole weight
//! N m g, the one below disk i the weight (N − i − 1) m g of the disks under it, so the chain
//! holds while N m g ≤ c — the ceiling then takes N m g — and breaks at the ceiling above,
//! where the whole chain falls together (a falling chain carries no internal force).

use granular_contact::{Cohesive, ContactDynamics, NewtonCoulomb, Settings};
use granular_core::Spinning;
use granular_core::glam::DVec2;
use granular_scene::wall::{Plane, SceneWall};
use granular_scene::{Engine, Mass, ParticleInit, Scene};

const G: f64 = 9.81;
const M: f64 = 1.5;
const A: f64 = 0.5;
const N: usize = 8;

/// The chain after `t`, with cohesive force `c`: (largest displacement, ceiling force).
fn hang(c: f64, t: f64) -> (f64, DVec2) {
    let scene = Scene::<DVec2, Spinning>::builder()
        .gravity(DVec2::new(0.0, -G))
        .wall(SceneWall::new(Plane::new(DVec2::ZERO, -DVec2::Y).unwrap()))
        .particles((0..N).map(|i| {
            ParticleInit::new(DVec2::new(0.0, -A - 2.0 * A * i as f64), A).mass(Mass::Given(M))
        }))
        .build()
        .unwrap();
    let start = scene.particles().positions().to_vec();
    let law = Cohesive::new(NewtonCoulomb::constant(0.0, 0.5).unwrap(), c, 1e-3 * A).unwrap();
    let settings = Settings::new(1e-3).tolerance(1e-12).max_iterations(100_000);
    let mut engine = ContactDynamics::builder(scene, law, settings)
        .build()
        .unwrap();
    let report = engine.advance_to(t).unwrap();
    eprintln!(
        "c = {c:.2}: {} steps, {} sweeps (max {}), residual ≤ {:.1e}",
        report.steps, report.iterations, report.max_iterations, report.max_residual
    );
    let moved = engine
        .scene()
        .particles()
        .positions()
        .iter()
        .zip(&start)
        .map(|(x, x0)| (*x - *x0).length())
        .fold(0.0, f64::max);
    (moved, engine.wall_forces()[0])
}

#[test]
fn chain_holds_below_the_threshold_and_breaks_above() {
    let weight = N as f64 * M * G;
    let (held, force) = hang(weight / 0.9, 1.0);
    let (fell, _) = hang(weight / 1.1, 1.0);
    eprintln!(
        "chain of {N}: weight 0.9 c moved {held:.2e} a, ceiling force {force:?} (weight {weight}); weight 1.1 c moved {:.3} a",
        fell / A
    );
    // At rest to the solver's tolerance; the ceiling takes the weight (pulled down).
    assert!(held < 1e-9 * A, "{held}");
    assert!(
        (force - DVec2::new(0.0, -weight)).length() < 1e-9 * weight,
        "{force:?}"
    );
    // Broken: the chain falls; in free fall it would drop g/2 = 4.9 (9.8 a) in 1 s, held
    // back only while the gap is below the cohesion distance.
    assert!(fell > 9.0 * A, "{}", fell / A);
}

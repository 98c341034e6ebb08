//! A ball on a vertically vibrating plate: the contact with a moving wall.
//!
//! Reference (the classic bouncing-ball threshold, e.g. Luck & Mehta 1993): a plate moving
//! as A sin ωt pushes the ball but cannot pull it, so the ball leaves the plate as soon as
//! the plate decelerates faster than gravity, −Aω² sin ωt < −g. Below Γ = Aω²/g = 1 it rides
//! on the plate for ever; above, it takes off every cycle. Also: on a plate moving at
//! constant velocity the ball rides along and the contact carries exactly its weight.

use granular_contact::{ContactDynamics, Frictionless, Settings};
use granular_core::glam::DVec2;
use granular_scene::wall::{Motion, Plane, SceneWall};
use granular_scene::{Engine, ParticleInit, Scene};

const G: f64 = 9.81;
const A: f64 = 0.01;
const RADIUS: f64 = 0.005;

/// Largest gap between the ball and the plate over one second of vibration at `gamma`.
fn largest_gap(gamma: f64) -> f64 {
    let omega = (gamma * G / A).sqrt();
    let plate = Plane::new(DVec2::ZERO, DVec2::Y).unwrap().moving(
        Motion::sinusoidal(DVec2::new(0.0, A), omega / std::f64::consts::TAU, 0.0).unwrap(),
    );
    let scene = Scene::<DVec2>::builder()
        .gravity(DVec2::new(0.0, -G))
        .wall(SceneWall::new(plate))
        .particle(ParticleInit::new(DVec2::new(0.0, RADIUS), RADIUS))
        .build()
        .unwrap();
    let h = 1e-5;
    let mut engine = ContactDynamics::builder(
        scene,
        Frictionless::constant(0.0).unwrap(),
        Settings::new(h).tolerance(1e-12),
    )
    .build()
    .unwrap();
    let (mut gap_max, mut penetration) = (0.0f64, 0.0f64);
    while engine.time() < 1.0 {
        let r = engine.step().unwrap();
        penetration = penetration.max(r.max_penetration);
        let y = engine.scene().particles().positions()[0].y;
        gap_max = gap_max.max(y - RADIUS - A * (omega * engine.time()).sin());
    }
    eprintln!(
        "vibrated plate Γ = {gamma}: largest gap {:.3e} A, max penetration {:.1e} A",
        gap_max / A,
        penetration / A
    );
    assert!(penetration < 1e-6 * A);
    gap_max
}

#[test]
fn ball_rides_below_gamma_one_and_takes_off_above() {
    // Below the threshold the ball follows the plate to within the predicted-gap band.
    assert!(largest_gap(0.5) < 1e-3 * A);
    assert!(largest_gap(0.9) < 1e-3 * A);
    // Above it the ball flies: gaps of the order of the amplitude.
    assert!(largest_gap(1.2) > 0.01 * A);
    assert!(largest_gap(2.0) > 0.3 * A);
}

#[test]
fn plate_at_constant_velocity_carries_the_ball() {
    let w = 0.3;
    let plate = Plane::new(DVec2::ZERO, DVec2::Y)
        .unwrap()
        .moving(Motion::linear(DVec2::new(0.0, w)).unwrap());
    let scene = Scene::<DVec2>::builder()
        .gravity(DVec2::new(0.0, -G))
        .wall(SceneWall::new(plate))
        .particle(ParticleInit::new(DVec2::new(0.0, RADIUS), RADIUS).velocity(DVec2::new(0.0, w)))
        .build()
        .unwrap();
    let h = 1e-3;
    let mut engine = ContactDynamics::builder(
        scene,
        Frictionless::constant(0.0).unwrap(),
        Settings::new(h).tolerance(1e-12),
    )
    .build()
    .unwrap();
    let report = engine.advance_to(0.5).unwrap();
    let p = engine.scene().particles();
    let impulse = engine.contacts()[0].impulse().normal / (p.mass(0) * G * h);
    let height_error = (p.positions()[0].y - RADIUS - w * 0.5).abs();
    eprintln!(
        "plate at constant velocity: impulse {impulse:.12} m g h, ball {height_error:.1e} off the plate"
    );
    assert!((impulse - 1.0).abs() < 1e-9);
    assert!((p.velocities()[0].y - w).abs() < 1e-12);
    assert!(height_error < 1e-12 && report.max_penetration < 1e-12);
}

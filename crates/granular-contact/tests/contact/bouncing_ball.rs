//! A ball dropped on a floor with restitution e < 1 comes to rest in finite time.
//!
//! Reference (docs/references.md §2, the inelastic collapse of a bouncing ball): dropped from a
//! gap h₀ at rest, the ball bounces infinitely often but stops at
//! t_tot = √(2h₀/g) (1 + e)/(1 − e). An event-driven method must resolve every one of the
//! infinitely many bounces (granular-events detects the collapse); Moreau–Jean takes the
//! accumulation point in its stride: once the rebound speed e|U| falls below what gravity
//! adds in one step, g h, the contact stays closed. The rest time differs from t_tot by a few
//! steps per resolved bounce.

use granular_contact::{ContactDynamics, Frictionless, Settings};
use granular_core::glam::{DVec2, DVec3};
use granular_scene::wall::{ParryVector, Plane, SceneWall};
use granular_scene::{Engine, ParticleInit, Scene};

const G: f64 = 9.81;
const A: f64 = 0.01;
const DROP: f64 = 0.5;

/// Drops the ball; returns (rest time, bounces resolved, max penetration, final impulse/(m g h)).
#[allow(clippy::float_cmp)]
fn drop<V: ParryVector>(e: f64, h: f64) -> (f64, usize, f64, f64) {
    let mut up = V::ZERO;
    up.set(1, 1.0);
    let scene = Scene::<V>::builder()
        .gravity(up * -G)
        .wall(SceneWall::new(Plane::new(V::ZERO, up).unwrap()))
        .particle(ParticleInit::new(up * (A + DROP), A))
        .build()
        .unwrap();
    let settings = Settings::new(h).tolerance(1e-12);
    let mut engine = ContactDynamics::builder(scene, Frictionless::constant(e).unwrap(), settings)
        .build()
        .unwrap();
    let t_tot = (2.0 * DROP / G).sqrt() * (1.0 + e) / (1.0 - e);
    let (mut rest_since, mut bounces, mut falling, mut penetration) = (0.0, 0, true, 0.0f64);
    while engine.time() < 2.0 * t_tot {
        let report = engine.step().unwrap();
        penetration = penetration.max(report.max_penetration);
        let p = engine.scene().particles();
        let v = p.velocities()[0].get(1);
        let height = p.positions()[0].get(1) - A;
        // A rebound that lifts the ball for at least a step.
        if falling && v > G * h {
            bounces += 1;
        }
        falling = v < 0.0;
        // At rest: still, within the predicted-gap band 0 ≤ gap < g h² where the Newton law
        // stops a ball whose next free step would close the gap (docs/theory.md).
        if height < 0.0 || height > G * h * h || v.abs() > 1e-12 {
            rest_since = engine.time();
        }
    }
    let m = engine.scene().particles().mass(0);
    let impulse = engine.contacts()[0].impulse().normal / (m * G * h);
    (rest_since, bounces, penetration, impulse)
}

#[test]
fn ball_comes_to_rest_near_t_tot() {
    for (e, h) in [(0.5, 1e-4), (0.8, 1e-4), (0.5, 1e-5)] {
        let t_tot = (2.0 * DROP / G).sqrt() * (1.0 + e) / (1.0 - e);
        let (rest, bounces, penetration, impulse) = drop::<DVec2>(e, h);
        let error = (rest - t_tot).abs() / t_tot;
        eprintln!(
            "bouncing ball e = {e}, h = {h:.0e}: at rest from t = {rest:.5} (t_tot = {t_tot:.5}, rel. error {error:.2e}) after {bounces} bounces; max penetration {penetration:.1e}, resting impulse {impulse:.12} m g h"
        );
        // A finite number of bounces: those faster than a few g h.
        assert!(bounces > 3 && bounces < 100, "{bounces}");
        assert!(error < 1e-2);
        // Each resolved bounce is early or late by at most three steps (impact detected up to a step early, and the θ = 1 flight arcs).
        assert!(
            (rest - t_tot).abs() < 3.0 * h * bounces as f64,
            "rest time {rest} vs t_tot {t_tot}"
        );
        // At rest the floor carries the weight: one m g h per step.
        assert!((impulse - 1.0).abs() < 1e-9, "{impulse}");
        // The predicted gap stops the ball before the floor: no penetration.
        assert!(penetration <= 1e-12 * A, "{penetration}");
    }
}

#[test]
fn ball_comes_to_rest_in_3d_too() {
    let e = 0.6;
    let t_tot = (2.0 * DROP / G).sqrt() * (1.0 + e) / (1.0 - e);
    let (rest, bounces, ..) = drop::<DVec3>(e, 1e-4);
    assert!(
        (rest - t_tot).abs() < 3.0 * 1e-4 * bounces as f64,
        "{rest} vs {t_tot}"
    );
}

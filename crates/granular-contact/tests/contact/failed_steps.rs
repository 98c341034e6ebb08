//! A step that fails leaves the engine exactly as it was: velocities, spins, positions,
//! time, contacts and the impulses kept for the warm start. A retry with looser settings
//! then matches, bit for bit, a run that switched to those settings at the same time
//! without the failed attempt.

use granular_contact::{Contact, ContactDynamics, ContactError, NewtonCoulomb, Settings};
use granular_core::glam::DVec2;
use granular_core::rand::RngExt;
use granular_core::{Spinning, rng};
use granular_scene::wall::{AxisBox, Plane, SceneWall};
use granular_scene::{Engine, ParticleInit, Scene};

type Pile = ContactDynamics<DVec2, Spinning, NewtonCoulomb>;

/// 40 frictional disks of radii in [0.8, 1] falling into a box 8 wide, with random spins so
/// that the tangential impulses and spins are all in play.
fn pile() -> Pile {
    let mut r = rng::stream(5, 0);
    let inits = (0..40).map(|k| {
        let (col, row) = ((k % 8) as f64, (k / 8) as f64);
        ParticleInit::new(
            DVec2::new(2.1 * col + 1.05, 2.1 * row + 1.05),
            0.8 + 0.2 * r.random::<f64>(),
        )
        .velocity(DVec2::new(r.random::<f64>() - 0.5, 0.0))
        .omega(r.random::<f64>() - 0.5)
    });
    let scene = Scene::<DVec2, Spinning>::builder()
        .gravity(DVec2::new(0.0, -1.0))
        .wall(SceneWall::new(
            AxisBox::new(DVec2::ZERO, DVec2::new(16.8, 30.0)).unwrap(),
        ))
        .particles(inits)
        .build()
        .unwrap();
    let mut engine =
        ContactDynamics::builder(scene, NewtonCoulomb::constant(0.0, 0.5).unwrap(), loose())
            .build()
            .unwrap();
    // Into dense contact: loaded contacts, warm-start impulses and spins.
    engine.advance_to(3.0).unwrap();
    engine
}

fn loose() -> Settings {
    Settings::new(0.01).tolerance(1e-6).max_iterations(5000)
}

/// Everything a step may change.
#[derive(Debug, PartialEq)]
struct State {
    time: f64,
    positions: Vec<DVec2>,
    velocities: Vec<DVec2>,
    omegas: Vec<f64>,
    contacts: Vec<Contact<DVec2>>,
}

fn state(e: &Pile) -> State {
    let p = e.scene().particles();
    State {
        time: e.time(),
        positions: p.positions().to_vec(),
        velocities: p.velocities().to_vec(),
        omegas: p.omegas().to_vec(),
        contacts: e.contacts().to_vec(),
    }
}

/// Fails a step of `engine` with `strict`, checks nothing changed, then retries with
/// `loose()` and compares with a twin that switched to `loose()` directly.
fn fail_then_retry(strict: Settings, is_expected: impl Fn(&ContactError) -> bool) {
    let mut engine = pile();
    let mut twin = engine.clone();
    let before = state(&engine);
    engine.set_settings(strict).unwrap();
    let err = engine.step().unwrap_err();
    assert!(is_expected(&err), "{err}");
    assert!(
        state(&engine) == before,
        "a failed step changed the state ({err})"
    );
    // The same failure again: the state it starts from is the same.
    assert_eq!(engine.step().unwrap_err(), err);
    engine.set_settings(loose()).unwrap();
    twin.set_settings(loose()).unwrap();
    for _ in 0..20 {
        let (a, b) = (engine.step().unwrap(), twin.step().unwrap());
        assert_eq!(a, b);
    }
    assert!(
        state(&engine) == state(&twin),
        "the retry differs from the run without the failed attempt"
    );
}

#[test]
fn not_converged_step_changes_nothing_and_a_retry_matches() {
    fail_then_retry(loose().max_iterations(1).tolerance(1e-14), |e| {
        matches!(e, ContactError::NotConverged { iterations: 1, .. })
    });
}

#[test]
fn too_deep_step_changes_nothing_and_a_retry_matches() {
    // A residual tolerance the first sweep meets, a penetration bound three sweeps cannot.
    fail_then_retry(
        loose()
            .max_iterations(3)
            .tolerance(1e3)
            .penetration_tolerance(1e-300),
        |e| matches!(e, ContactError::TooDeep { iterations: 3, .. }),
    );
}

#[test]
fn diverged_step_changes_nothing() {
    // A disk hitting a floor at 1e160: the impulse is finite, its square is not.
    let scene = Scene::<DVec2, Spinning>::builder()
        .gravity(DVec2::new(0.0, -1.0))
        .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::Y).unwrap()))
        .particle(
            ParticleInit::new(DVec2::new(0.0, 1.5), 0.5)
                .velocity(DVec2::new(1e159, -1e160))
                .omega(1.0),
        )
        .build()
        .unwrap();
    let mut engine =
        ContactDynamics::builder(scene, NewtonCoulomb::constant(0.5, 0.5).unwrap(), loose())
            .build()
            .unwrap();
    let p = engine.scene().particles();
    let (x, v, w) = (
        p.positions().to_vec(),
        p.velocities().to_vec(),
        p.omegas().to_vec(),
    );
    let err = engine.step().unwrap_err();
    assert!(matches!(err, ContactError::Diverged { .. }), "{err}");
    let p = engine.scene().particles();
    assert!(
        (p.positions(), p.velocities(), p.omegas()) == (&x[..], &v[..], &w[..]),
        "a diverged step changed the state"
    );
    assert_eq!(engine.time().to_bits(), 0f64.to_bits());
    assert!(engine.contacts().is_empty());
}

//! The TC model and the velocity threshold make collisions elastic in the normal direction
//! only: the law's tangential impulse (Coulomb friction here) stays.

use glam::DVec3;
use granular_collision::{Body, CollisionLaw, Coulomb};
use granular_core::{Friction, Restitution, Spinning, TangentialRestitution, UnitVector};
use granular_events::EventDriven;
use granular_scene::{Engine, Mass, ParticleInit, Scene};

fn coulomb(e: f64) -> Coulomb {
    Coulomb::new(
        Restitution::new(e).unwrap(),
        Friction::new(0.3).unwrap(),
        TangentialRestitution::new(0.0).unwrap(),
    )
}

fn body(scene: &Scene<DVec3, Spinning>, i: usize, v: DVec3, w: DVec3) -> Body<DVec3, Spinning> {
    let p = scene.particles();
    Body {
        inv_mass: p.inv_masses()[i],
        radius: p.radii()[i],
        inv_inertia: p.inv_inertias()[i],
        velocity: v,
        omega: w,
    }
}

/// Two unit spheres, b at rest with spin (0, 0, 2), a flying at it with impact parameter
/// 0.6 so the contact is oblique: with `elastic_below` above the impact speed the engine's
/// result is the Coulomb law's with e = 1, computed here by the law itself.
#[test]
fn velocity_threshold_keeps_coulomb_friction() {
    let (va, wb) = (DVec3::new(1.0, 0.0, 0.0), DVec3::new(0.0, 0.0, 2.0));
    let inits = [
        ParticleInit::new(DVec3::new(-2.0, 0.6, 0.0), 0.5).velocity(va),
        ParticleInit::new(DVec3::ZERO, 0.5).omega(wb),
    ]
    .map(|p| p.mass(Mass::Given(1.0)));
    let scene = Scene::<DVec3, Spinning>::builder()
        .particles(inits)
        .build()
        .unwrap();
    // Contact when the x gap closes to √(1 − 0.36) = 0.8, from 2 at speed 1: t = 1.2.
    let n = DVec3::new(-0.8, 0.6, 0.0);
    let (a, b) = (
        body(&scene, 0, va, DVec3::ZERO),
        body(&scene, 1, DVec3::ZERO, wb),
    );
    let mut expect = (a, b);
    coulomb(1.0)
        .resolve(&mut expect.0, &mut expect.1, UnitVector::new_unchecked(n))
        .unwrap();
    assert!(
        expect.0.omega.length() > 0.1,
        "the test needs friction to act"
    );
    let mut engine = EventDriven::builder(scene, coulomb(0.5))
        .elastic_below(10.0)
        .build()
        .unwrap();
    engine.advance_to(1.5).unwrap();
    assert_eq!(engine.totals().collisions, 1);
    // Roundoff of the contact normal (1e-15) and of the impulse: 1e-12.
    let p = engine.scene().particles();
    assert!((p.velocities()[0] - expect.0.velocity).length() < 1e-12);
    assert!((p.velocities()[1] - expect.1.velocity).length() < 1e-12);
    assert!((p.omegas()[0] - expect.0.omega).length() < 1e-12);
    assert!((p.omegas()[1] - expect.1.omega).length() < 1e-12);
}

/// Three spheres: a hits b head-on at t = 1 (e = 0.5, no tangential slip); b, touching c at
/// 60° off the x axis, then hits c at once, less than t_c after its first collision: the
/// TC model makes that impact elastic in the normal direction, with Coulomb friction from
/// c's spin.
#[test]
fn tc_model_keeps_coulomb_friction() {
    let wc = DVec3::new(0.0, 0.0, 3.0);
    let nbc = DVec3::new(0.5, 0.75f64.sqrt(), 0.0);
    let inits = [
        ParticleInit::new(DVec3::new(-2.0, 0.0, 0.0), 0.5).velocity(DVec3::X),
        ParticleInit::new(DVec3::ZERO, 0.5),
        ParticleInit::new(nbc * (1.0 + 1e-12), 0.5).omega(wc),
    ]
    .map(|p| p.mass(Mass::Given(1.0)));
    let scene = Scene::<DVec3, Spinning>::builder()
        .particles(inits)
        .build()
        .unwrap();
    let (mut a, mut b, mut c) = (
        body(&scene, 0, DVec3::X, DVec3::ZERO),
        body(&scene, 1, DVec3::ZERO, DVec3::ZERO),
        body(&scene, 2, DVec3::ZERO, wc),
    );
    coulomb(0.5)
        .resolve(&mut a, &mut b, UnitVector::new_unchecked(DVec3::NEG_X))
        .unwrap();
    coulomb(1.0)
        .resolve(&mut b, &mut c, UnitVector::new_unchecked(-nbc))
        .unwrap();
    assert!(c.omega.distance(wc) > 0.1, "the test needs friction to act");
    let mut engine = EventDriven::builder(scene, coulomb(0.5))
        .tc_model(0.1)
        .build()
        .unwrap();
    engine.advance_to(1.05).unwrap();
    assert_eq!(engine.totals().collisions, 2);
    // The gap of 1e-12 at the start shifts the second contact by 1e-12 / 0.375 in time;
    // normals and impulses agree to 1e-11.
    let p = engine.scene().particles();
    for (k, body) in [a, b, c].iter().enumerate() {
        assert!((p.velocities()[k] - body.velocity).length() < 1e-10, "{k}");
        assert!((p.omegas()[k] - body.omega).length() < 1e-10, "{k}");
    }
}

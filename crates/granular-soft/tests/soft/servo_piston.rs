//! A servo piston: 64 polydisperse frictionless disks in a square box whose lid is a piston
//! of mass 10 pushed down with F = 20. The lid falls, compresses the disks and comes to rest
//! where they bear F: the load on the lid and on the floor (no gravity: the same) must both be
//! F. The dashpots (e = 0.3) stop the motion within the 4 000 contact times run, leaving
//! residual accelerations far below 10⁻⁶ F/M, so 10⁻⁶ relative.

use glam::DVec2;
use granular_core::rng;
use granular_scene::wall::{Plane, SceneWall};
use granular_scene::{Engine, Mass, ParticleInit, Scene};
use granular_soft::law::{LinearSpringDashpot, LinearVariant};
use granular_soft::{Servo, SoftEngine};
use rand::RngExt;

#[test]
fn a_servo_lid_comes_to_rest_at_its_target_force() {
    let (side, tc, force) = (8.0, 0.05, 20.0);
    let mut g = rng::stream(23, 0);
    let inits = (0..64).map(|k| {
        let centre = DVec2::new(0.5 + (k % 8) as f64, 0.5 + (k / 8) as f64);
        ParticleInit::new(centre, 0.42 + 0.05 * g.random::<f64>()).mass(Mass::Given(1.0))
    });
    let plane = |p: DVec2, n: DVec2| SceneWall::new(Plane::new(p, n).unwrap());
    let scene = Scene::<DVec2>::builder()
        .wall(plane(DVec2::ZERO, DVec2::X))
        .wall(plane(DVec2::new(side, 0.0), -DVec2::X))
        .wall(plane(DVec2::ZERO, DVec2::Y))
        .wall(plane(DVec2::new(0.0, side), -DVec2::Y))
        .particles(inits)
        .build()
        .unwrap();
    let law = LinearSpringDashpot::from_restitution(0.3, tc, 0.5, LinearVariant::Tensile).unwrap();
    let mut engine = SoftEngine::builder(scene, law, tc / 50.0)
        .servo(3, Servo::new(force, 10.0).unwrap())
        .build()
        .unwrap();
    engine.advance_to(4000.0 * tc).unwrap();
    let loads = engine.wall_loads();
    // The lid's normal is −y: the particles push it along +y.
    let (lid, floor) = (loads[3].force.y, -loads[2].force.y);
    let moved = engine.servo_displacement(3).unwrap();
    eprintln!(
        "lid moved {moved:.4}; load on the lid {lid:.9} ({:.1e}), on the floor {floor:.9} ({:.1e})",
        (lid - force).abs() / force,
        (floor - force).abs() / force
    );
    assert!(moved > 0.1, "the lid must have come down: {moved}");
    assert!((lid - force).abs() < 1e-6 * force, "{lid}");
    assert!((floor - force).abs() < 1e-6 * force, "{floor}");
    assert!(engine.servo_displacement(0).is_none());
}

#[test]
fn a_servo_needs_a_fixed_plane() {
    let scene = Scene::<DVec2>::builder()
        .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::Y).unwrap()))
        .particle(ParticleInit::new(DVec2::new(0.0, 1.0), 0.5).mass(Mass::Given(1.0)))
        .build()
        .unwrap();
    let law = LinearSpringDashpot::new(100.0, 1.0, LinearVariant::Tensile).unwrap();
    let e = SoftEngine::builder(scene, law, 1e-3)
        .servo(1, Servo::new(1.0, 1.0).unwrap())
        .build()
        .unwrap_err();
    assert!(e.to_string().contains("servo wall 1"), "{e}");
    assert!(Servo::new(-1.0, 1.0).is_err() && Servo::new(1.0, 0.0).is_err());
}

//! Walls under gravity: a parry shape, a vibrating plate, an elastic ball in a box.

use glam::{DVec2, DVec3};
use granular_collision::PerfectSlip;
use granular_core::Restitution;
use granular_events::{EventDriven, EventKind};
use granular_scene::wall::{AxisBox, Motion, ParryWall, Plane};
use granular_scene::{Engine, ParticleInit, Scene, SceneWall};

#[test]
fn ball_falls_onto_a_parry_cuboid_at_the_free_fall_time() {
    // A cuboid with its top face at z = 0; a ball of radius 0.1 dropped from centre height
    // 1.1 under g = 2 touches after falling 1: t = √(2·1/2) = 1.
    let cuboid = parry3d_like_cuboid();
    let scene = Scene::<DVec3>::builder()
        .gravity(DVec3::new(0.0, 0.0, -2.0))
        .wall(SceneWall::new(cuboid))
        .particle(ParticleInit::new(DVec3::new(0.2, -0.3, 1.1), 0.1))
        .build()
        .unwrap();
    let law = PerfectSlip::new(Restitution::new(0.5).unwrap());
    let mut engine = EventDriven::builder(scene, law).build().unwrap();
    let hit = loop {
        let ev = engine.step(5.0).unwrap().expect("an impact before t = 5");
        if let EventKind::WallCollision { .. } = ev.kind {
            break ev.time;
        }
    };
    eprintln!("parry cuboid impact at {hit:.12}, exact 1");
    assert!((hit - 1.0).abs() < 1e-9);
    // It leaves with e × the impact speed 2: v_z = +1.
    engine.advance_to(hit).unwrap();
    assert!((engine.scene().particles().velocities()[0].z - 1.0).abs() < 1e-6);
}

fn parry3d_like_cuboid() -> ParryWall<DVec3> {
    let shape = parry3d_f64::shape::Cuboid::new(DVec3::new(5.0, 5.0, 1.0));
    ParryWall::<DVec3>::new(
        shape,
        parry3d_f64::math::Pose::from_translation(DVec3::new(0.0, 0.0, -1.0)),
    )
}

#[test]
fn first_contact_with_a_vibrating_plate_is_the_first_root() {
    // Plate y = A sin(ωt), ball of radius a dropped from centre height y0 at rest under g.
    // Contact when y0 − g t²/2 − a = A sin ωt: the first root, found here by a fine scan.
    let (amp, freq, g, a, y0) = (0.05, 3.0, 1.0, 0.1, 0.7);
    let omega = core::f64::consts::TAU * freq;
    let plate = Plane::new(DVec2::ZERO, DVec2::Y)
        .unwrap()
        .moving(Motion::sinusoidal(DVec2::new(0.0, amp), freq, 0.0).unwrap());
    let scene = Scene::<DVec2>::builder()
        .gravity(DVec2::new(0.0, -g))
        .wall(SceneWall::new(plate))
        .particle(ParticleInit::new(DVec2::new(0.0, y0), a))
        .build()
        .unwrap();
    let law = PerfectSlip::new(Restitution::new(0.8).unwrap());
    let mut engine = EventDriven::builder(scene, law).build().unwrap();
    let hit = loop {
        let ev = engine.step(5.0).unwrap().expect("an impact");
        if let EventKind::WallCollision { .. } = ev.kind {
            break ev.time;
        }
    };
    let gap = |t: f64| y0 - 0.5 * g * t * t - a - amp * (omega * t).sin();
    let mut scan = 0.0;
    while gap(scan) > 0.0 {
        scan += 1e-7;
    }
    eprintln!("vibrating plate: first contact {hit:.9}, scan {scan:.9}");
    assert!((hit - scan).abs() < 2e-7);
}

#[test]
fn elastic_ball_in_a_box_keeps_its_energy_over_1e5_bounces() {
    let g = 1.0;
    let scene = Scene::<DVec2>::builder()
        .gravity(DVec2::new(0.0, -g))
        .wall(SceneWall::new(
            AxisBox::new(DVec2::ZERO, DVec2::new(1.0, 1.0)).unwrap(),
        ))
        .particle(ParticleInit::new(DVec2::new(0.3, 0.6), 0.05).velocity(DVec2::new(0.731, 0.2)))
        .build()
        .unwrap();
    let energy = |s: &Scene<DVec2>| {
        let p = s.particles();
        p.mass(0) * (0.5 * p.velocities()[0].length_squared() + g * p.positions()[0].y)
    };
    let e0 = energy(&scene);
    let mut engine = EventDriven::builder(scene, PerfectSlip::new(Restitution::ELASTIC))
        .build()
        .unwrap();
    let mut t = 0.0;
    while engine.totals().wall_collisions < 100_000 {
        t += 100.0;
        engine.advance_to(t).unwrap();
    }
    let drift = (energy(engine.scene()) - e0).abs() / e0;
    eprintln!(
        "ball in a box: {} bounces, relative energy drift {drift:.2e}",
        engine.totals().wall_collisions
    );
    assert!(drift < 1e-10);
    // Still inside the box.
    let y = engine.scene().particles().positions()[0];
    assert!(y.min_element() >= 0.05 - 1e-9 && y.max_element() <= 0.95 + 1e-9);
}

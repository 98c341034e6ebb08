//! Parry shapes as walls: a sphere bouncing on the top face of a parry cuboid behaves as on the
//! analytic plane, and one dropped on a parry ball rebounds elastically along the line of
//! centres.

use glam::DVec3;
use granular_scene::wall::{ParryWall, Plane, SceneWall};
use granular_scene::{Engine, Mass, ParticleInit, Scene};
use granular_soft::SoftEngine;
use granular_soft::law::{LinearSpringDashpot, LinearVariant};
use parry3d_f64::math::Pose;
use parry3d_f64::shape::{Ball, Cuboid};

fn bounce(wall: SceneWall<DVec3>, start: DVec3, v: DVec3) -> DVec3 {
    let scene = Scene::<DVec3>::builder()
        .wall(wall)
        .particle(
            ParticleInit::new(start, 0.5)
                .velocity(v)
                .mass(Mass::Given(1.0)),
        )
        .build()
        .unwrap();
    // Elastic, t_c = 0.01 against a wall (m* = m).
    let law =
        LinearSpringDashpot::from_restitution(1.0, 0.01, 1.0, LinearVariant::Tensile).unwrap();
    let mut engine = SoftEngine::builder(scene, law, 0.01 / 100.0)
        .build()
        .unwrap();
    engine.advance_to(0.2).unwrap();
    engine.scene().particles().velocities()[0]
}

#[test]
fn parry_cuboid_face_equals_the_plane() {
    let v = DVec3::new(0.0, 0.0, -1.0);
    let start = DVec3::new(0.1, 0.2, 0.55);
    let plane = bounce(
        SceneWall::new(Plane::new(DVec3::ZERO, DVec3::Z).unwrap()),
        start,
        v,
    );
    // A 10 × 10 × 2 block whose top face is the plane z = 0.
    let block = ParryWall::<DVec3>::new(
        Cuboid::new(DVec3::new(5.0, 5.0, 1.0)),
        Pose::from_translation(DVec3::new(0.0, 0.0, -1.0)),
    );
    let parry = bounce(SceneWall::new(block), start, v);
    eprintln!("parry cuboid vs plane: {parry:?} vs {plane:?}");
    assert!((parry - plane).length() < 1e-12, "{parry:?} vs {plane:?}");
    assert!((plane.z - 1.0).abs() < 1e-3, "elastic rebound: {plane:?}");
}

#[test]
fn parry_ball_rebounds_along_the_line_of_centres() {
    let ball = ParryWall::<DVec3>::new(Ball::new(1.0), Pose::IDENTITY);
    // Approach along (1, 1, 1)/√3, touching at t = 0.05.
    let u = DVec3::ONE.normalize();
    let v = bounce(SceneWall::new(ball), u * (1.5 + 0.05), -u);
    eprintln!("parry ball rebound: {v:?}");
    assert!((v - u).length() < 1e-3, "{v:?}");
}

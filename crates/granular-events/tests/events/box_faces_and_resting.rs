//! Resting on the floor of an `AxisBox` suppresses only that face: a ball sliding on the
//! floor still bounces off the side walls.

use glam::DVec2;
use granular_collision::PerfectSlip;
use granular_core::Restitution;
use granular_events::{CollapsePolicy, EventDriven, EventKind};
use granular_scene::wall::AxisBox;
use granular_scene::{Engine, ParticleInit, Scene, SceneWall};

/// A ball of radius 0.1 in the box [−1, 1] × [0, 2] under g = 1, dropped from centre height
/// 0.5 with horizontal speed 0.05 and e = 0.5: it bounces to rest on the floor (the resting
/// remedy) well before reaching the side wall at x = 0.9 (t = 18), then slides at 0.05 and
/// must come back off the right face with e × 0.05: at t = 25 it moves at −0.025 and is at
/// x = 0.9 − 0.025 (25 − 18) = 0.725.
#[test]
fn resting_ball_slides_into_a_side_face_and_bounces() {
    let scene = Scene::<DVec2>::builder()
        .gravity(DVec2::new(0.0, -1.0))
        .wall(SceneWall::new(
            AxisBox::new(DVec2::new(-1.0, 0.0), DVec2::new(1.0, 2.0)).unwrap(),
        ))
        .particle(ParticleInit::new(DVec2::new(0.0, 0.5), 0.1).velocity(DVec2::new(0.05, 0.0)))
        .build()
        .unwrap();
    let law = PerfectSlip::new(Restitution::new(0.5).unwrap());
    let mut engine = EventDriven::builder(scene, law)
        .on_collapse(CollapsePolicy::Rest)
        .build()
        .unwrap();
    engine.advance_to(17.0).unwrap();
    assert_eq!(engine.is_resting(0), Some(true));
    let mut side = None;
    while let Some(ev) = engine.step(25.0).unwrap() {
        if let EventKind::WallCollision { wall: 0, face, .. } = ev.kind {
            side = Some((ev.time, face));
        }
    }
    engine.advance_to(25.0).unwrap();
    let (t, face) = side.expect("the ball hit the right face");
    // The right face is the box's face 1 (ordered −x, +x, −y, +y); it is hit at
    // x = 0.9 at t = 18 (x = 0.05 t throughout: the floor never changes the tangential
    // velocity); 1e-9 allows for the roundoff of the bounce series.
    assert_eq!(face, Some(1));
    assert!((t - 18.0).abs() < 1e-9, "side impact at {t}");
    let p = engine.scene().particles();
    let (x, v) = (p.positions()[0], p.velocities()[0]);
    assert!((v.x + 0.025).abs() < 1e-12, "velocity {v}");
    assert!(
        (x.x - 0.725).abs() < 1e-9 && (x.y - 0.1).abs() < 1e-9,
        "position {x}"
    );
}

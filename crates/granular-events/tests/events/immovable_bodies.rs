//! Immovable bodies (`Mass::Infinite`) under gravity stay where they are; a ball dropped on
//! one touches it at the free-fall time.

use glam::DVec2;
use granular_collision::PerfectSlip;
use granular_core::Restitution;
use granular_events::{EventDriven, EventKind};
use granular_scene::{Engine, Mass, ParticleInit, Scene};

/// Under g = 1 a ball of radius 0.5 with its centre 3 above an immovable ball of radius 0.5
/// touches it after falling 2: t = √(2·2/1) = 2. The obstacle does not move at all.
#[test]
fn ball_dropped_on_an_immovable_ball() {
    let scene = Scene::<DVec2>::builder()
        .gravity(DVec2::new(0.0, -1.0))
        .particle(ParticleInit::new(DVec2::ZERO, 0.5).mass(Mass::Infinite))
        .particle(ParticleInit::new(DVec2::new(0.0, 3.0), 0.5))
        .build()
        .unwrap();
    let law = PerfectSlip::new(Restitution::new(0.5).unwrap());
    let mut engine = EventDriven::builder(scene, law).build().unwrap();
    let hit = loop {
        let ev = engine.step(3.0).unwrap().expect("an impact before t = 3");
        if let EventKind::Collision { .. } = ev.kind {
            break ev.time;
        }
    };
    // The contact search stops within 1e-12 σ of the contact, 1e-12 in time at speed 2.
    assert!((hit - 2.0).abs() < 1e-9, "impact at {hit}, exact 2");
    engine.advance_to(2.5).unwrap();
    let p = engine.scene().particles();
    assert_eq!(p.positions()[0], DVec2::ZERO);
    assert_eq!(p.velocities()[0], DVec2::ZERO);
    // Rebound at e × 2 = 1 upwards, then free flight for 0.5: v = 1 − 0.5.
    assert!(
        (p.velocities()[1].y - 0.5).abs() < 1e-9,
        "{}",
        p.velocities()[1]
    );
}

//! Particle indices out of range give `None`, not a panic.

use glam::DVec2;
use granular_collision::PerfectSlip;
use granular_core::Restitution;
use granular_events::EventDriven;
use granular_scene::{ParticleInit, Scene};

#[test]
fn out_of_range_indices_are_none() {
    let scene = Scene::<DVec2>::builder()
        .particle(ParticleInit::new(DVec2::ZERO, 0.5))
        .build()
        .unwrap();
    let engine = EventDriven::builder(scene, PerfectSlip::new(Restitution::ELASTIC))
        .build()
        .unwrap();
    assert_eq!(engine.collisions_of(0), Some(0));
    assert_eq!(engine.is_resting(0), Some(false));
    assert_eq!(engine.collisions_of(1), None);
    assert_eq!(engine.is_resting(1), None);
    assert_eq!(engine.collisions_of(usize::MAX), None);
}

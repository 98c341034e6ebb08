//! `step` with an unbounded limit and with limits that are not times.

use glam::DVec2;
use granular_collision::PerfectSlip;
use granular_core::Restitution;
use granular_events::{EventDriven, EventsError};
use granular_scene::{Engine, ParticleInit, Scene};

/// A single ball at rest in empty space has no event ahead: `step(∞)` returns `None` and
/// leaves the time at 0; NaN and −∞ are refused; the engine runs on.
#[test]
fn unbounded_step_without_events_keeps_the_state() {
    let scene = Scene::<DVec2>::builder()
        .particle(ParticleInit::new(DVec2::ZERO, 0.5))
        .build()
        .unwrap();
    let mut engine = EventDriven::builder(scene, PerfectSlip::new(Restitution::ELASTIC))
        .build()
        .unwrap();
    assert_eq!(engine.step(f64::INFINITY).unwrap(), None);
    assert_eq!(engine.time().to_bits(), 0.0f64.to_bits());
    for bad in [f64::NAN, f64::NEG_INFINITY] {
        assert!(matches!(
            engine.step(bad),
            Err(EventsError::BackwardsInTime(_))
        ));
    }
    engine.advance_to(1.0).unwrap();
    assert_eq!(engine.time().to_bits(), 1.0f64.to_bits());
    assert_eq!(engine.scene().particles().positions()[0], DVec2::ZERO);
}

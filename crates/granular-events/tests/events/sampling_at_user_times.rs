//! Sampling at user times: the engine stops at each time with every delayed state brought
//! up to it, so observables see one instant.

use glam::DVec2;
use granular_collision::PerfectSlip;
use granular_core::Restitution;
use granular_events::{EventDriven, EventsError};
use granular_scene::{Engine, Mass, ParticleInit, Scene};

#[test]
fn samples_see_free_flight_and_the_collision_at_their_own_times() {
    // Two unit disks approaching head-on at speed 1 each from a gap of 3: elastic contact
    // at t = 1.5, where they swap velocities. A third far away flies freely.
    let scene = Scene::<DVec2>::builder()
        .particle(
            ParticleInit::new(DVec2::new(-2.0, 0.0), 0.5)
                .velocity(DVec2::X)
                .mass(Mass::Given(1.0)),
        )
        .particle(
            ParticleInit::new(DVec2::new(2.0, 0.0), 0.5)
                .velocity(-DVec2::X)
                .mass(Mass::Given(1.0)),
        )
        .particle(ParticleInit::new(DVec2::new(0.0, 50.0), 0.5).velocity(DVec2::new(0.3, 0.0)))
        .build()
        .unwrap();
    let mut engine = EventDriven::builder(scene, PerfectSlip::new(Restitution::ELASTIC))
        .build()
        .unwrap();
    let mut seen = Vec::new();
    engine
        .sample_at([0.5, 2.5, 4.0], |e, stats| {
            let p = e.scene().particles();
            seen.push((
                e.time(),
                p.positions()[0].x,
                p.positions()[2].x,
                stats.collisions,
            ));
            Ok::<(), EventsError>(())
        })
        .unwrap();
    // Exact: x₀ = −2 + t before the contact, −0.5 − (t − 1.5) after; x₂ = 0.3 t.
    let expected = [
        (0.5, -1.5, 0.15, 0),
        (2.5, -1.5, 0.75, 1),
        (4.0, -3.0, 1.2, 0),
    ];
    for (s, x) in seen.iter().zip(expected) {
        eprintln!("sample {s:?} expected {x:?}");
        assert!((s.0 - x.0).abs() < 1e-15);
        assert!((s.1 - x.1).abs() < 1e-12 && (s.2 - x.2).abs() < 1e-12);
        assert_eq!(s.3, x.3);
    }
}

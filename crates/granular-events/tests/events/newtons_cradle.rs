//! Newton's cradle of three touching balls, e = 1: sequential binary collisions give
//! v = (0, 0, 1) (docs/references.md §2; a simultaneous solve would give (−1/3, 2/3, 2/3)).

use glam::{DVec2, DVec3};
use granular_collision::PerfectSlip;
use granular_core::Restitution;
use granular_events::{CollapseDetector, CollapseReason, EventDriven, EventsError};
use granular_scene::{Engine, Mass, ParryVector, ParticleInit, Scene};

fn cradle<V: ParryVector>() -> [f64; 3] {
    let inits = (0..3).map(|i| {
        let p = ParticleInit::new(V::unit(0) * (i as f64), 0.5).mass(Mass::Given(1.0));
        if i == 0 { p.velocity(V::unit(0)) } else { p }
    });
    let scene = Scene::<V>::builder().particles(inits).build().unwrap();
    let mut engine = EventDriven::builder(scene, PerfectSlip::new(Restitution::ELASTIC))
        .build()
        .unwrap();
    engine.advance_to(5.0).unwrap();
    assert_eq!(engine.totals().collisions, 2);
    let v = engine.scene().particles().velocities();
    [v[0].get(0), v[1].get(0), v[2].get(0)]
}

#[test]
fn three_balls_give_zero_zero_one() {
    for v in [cradle::<DVec2>(), cradle::<DVec3>()] {
        eprintln!("Newton's cradle: {v:?}");
        assert!(v[0].abs() < 1e-15 && v[1].abs() < 1e-15 && (v[2] - 1.0).abs() < 1e-15);
    }
}

/// An elastic cradle of `n` touching balls, the first moving into the row, under a stall
/// guard of `stall_events`: the collisions all happen at t = 0.
fn elastic_row(n: usize, stall_events: u64) -> Result<u64, granular_events::EventsError> {
    let inits = (0..n).map(|i| {
        let p = ParticleInit::new(DVec2::X * (i as f64), 0.5).mass(Mass::Given(1.0));
        if i == 0 { p.velocity(DVec2::X) } else { p }
    });
    let scene = Scene::<DVec2>::builder().particles(inits).build().unwrap();
    let detector = CollapseDetector::default()
        .roundoff(3, stall_events)
        .unwrap();
    let mut engine = EventDriven::builder(scene, PerfectSlip::new(Restitution::ELASTIC))
        .collapse(detector)
        .build()?;
    engine.advance_to(5.0)?;
    Ok(engine.totals().collisions)
}

/// Elastic laws keep no collapse history (no dissipation, no collapse), but the guard
/// against a simulated time that stops advancing still counts: five touching balls make
/// four sequential collisions at one instant, three of them without the time advancing, so
/// a guard of three stalled collisions fires and one of four does not.
#[test]
fn elastic_stall_guard_counts_collisions_at_one_instant() {
    assert_eq!(elastic_row(5, 4).unwrap(), 4);
    match elastic_row(5, 3) {
        Err(EventsError::InelasticCollapse { reason, time, .. }) => {
            assert_eq!(reason, CollapseReason::Stalled);
            assert!(time.abs() < 1e-15, "{time}");
        }
        other => panic!("expected a stall, got {other:?}"),
    }
}

//! McNamara & Young's three particles on a line: collapse iff r < 7 − 4√3 (docs/references.md §2).

use glam::DVec2;
use granular_collision::PerfectSlip;
use granular_core::Restitution;
use granular_events::{CollapseDetector, EventDriven, EventsError};
use granular_scene::{Engine, Mass, ParticleInit, Scene};

/// Rods of length 2a reproduce point particles: shift centre i by 2a·i.
const A: f64 = 1e-3;

fn three(x: [f64; 3], v: [f64; 3]) -> Scene<DVec2> {
    let inits = (0..3).map(|i| {
        ParticleInit::new(DVec2::new(x[i] + 2.0 * A * i as f64, 0.0), A)
            .velocity(DVec2::new(v[i], 0.0))
            .mass(Mass::Given(1.0))
    });
    Scene::<DVec2>::builder().particles(inits).build().unwrap()
}

/// Runs to a long time: `Ok(collisions)` if the three escape, `Err` if collapse is found.
fn run(r: f64, x: [f64; 3], v: [f64; 3], detector: CollapseDetector) -> Result<u64, EventsError> {
    let law = PerfectSlip::new(Restitution::new(r).unwrap());
    let mut engine = EventDriven::builder(three(x, v), law)
        .collapse(detector)
        .build()
        .unwrap();
    engine.advance_to(1e3)?;
    let vx: Vec<f64> = engine
        .scene()
        .particles()
        .velocities()
        .iter()
        .map(|v| v.x)
        .collect();
    // Escaped: ordered velocities, nobody will meet again.
    assert!(vx[0] <= vx[1] && vx[1] <= vx[2], "{vx:?}");
    Ok(engine.totals().collisions)
}

const CRITICAL: f64 = 0.071_796_769_724_490_96; // 7 − 4√3

#[test]
fn critical_restitution_is_seven_minus_four_root_three() {
    assert!((CRITICAL - (7.0 - 4.0 * 3f64.sqrt())).abs() < 1e-15);
    let x = [-1.0, 0.0, 1.37];
    let v = [1.0, 0.0, -1.0];
    for r in [0.03, 0.06, 0.07] {
        let out = run(r, x, v, CollapseDetector::default());
        eprintln!("r = {r}: {out:?}");
        assert!(
            matches!(out, Err(EventsError::InelasticCollapse { .. })),
            "r = {r}: {out:?}"
        );
    }
    for r in [0.074, 0.08, 0.15, 0.5] {
        let out = run(r, x, v, CollapseDetector::default());
        eprintln!("r = {r}: {out:?}");
        assert!(out.is_ok(), "r = {r}: {out:?}");
    }
}

#[test]
fn roundoff_case_is_reported_as_collapse_not_escape() {
    // x = (−1, 0, 1.37), v = (1, 0, −1), r = 0.05: exact arithmetic collides for ever, a
    // naive f64 code escapes after ~87 collisions once the gaps round to zero. With the
    // geometric criterion off, the roundoff criterion must still catch it.
    let x = [-1.0, 0.0, 1.37];
    let v = [1.0, 0.0, -1.0];
    let default = run(0.05, x, v, CollapseDetector::default());
    eprintln!("r = 0.05, default detector: {default:?}");
    assert!(matches!(
        default,
        Err(EventsError::InelasticCollapse { .. })
    ));
    let roundoff_only = CollapseDetector::default()
        .shrinking(u32::MAX, 1.0)
        .unwrap();
    let late = run(0.05, x, v, roundoff_only);
    eprintln!("r = 0.05, roundoff criteria only: {late:?}");
    assert!(matches!(late, Err(EventsError::InelasticCollapse { .. })));
}

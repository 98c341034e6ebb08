//! Errors during a run leave the engine refusing further calls, naming the error that
//! stopped it, with the scene it shows unchanged: a retry is consistent, never a run on
//! stale predictions.

use glam::DVec2;
use granular_collision::PerfectSlip;
use granular_core::Restitution;
use granular_events::{CollapseDetector, CollapsePolicy, EventDriven, EventsError};
use granular_scene::wall::Plane;
use granular_scene::{Engine, Mass, ParticleInit, Scene, SceneWall};

type Gas = EventDriven<DVec2, granular_core::Spinless, PerfectSlip>;

/// Runs to `t` expecting an error; then checks that a retry by `advance_to` and by `step`
/// is refused with [`EventsError::Halted`] naming that error, and that neither changes
/// the time, the scene or the totals.
fn retry_is_refused(engine: &mut Gas, t: f64) -> EventsError {
    let first = engine.advance_to(t).expect_err("the run fails");
    let (time, totals) = (engine.time(), *engine.totals());
    let (x, v) = {
        let p = engine.scene().particles();
        (p.positions().to_vec(), p.velocities().to_vec())
    };
    for again in [engine.advance_to(t).map(|_| ()), engine.step(t).map(|_| ())] {
        match again {
            Err(EventsError::Halted(cause)) => assert_eq!(*cause, first),
            other => panic!("expected a refusal naming {first:?}, got {other:?}"),
        }
    }
    assert_eq!(engine.time().to_bits(), time.to_bits());
    assert_eq!(*engine.totals(), totals);
    let p = engine.scene().particles();
    assert_eq!(p.positions(), &x[..]);
    assert_eq!(p.velocities(), &v[..]);
    first
}

fn bouncing_ball(policy: CollapsePolicy) -> Gas {
    let scene = Scene::<DVec2>::builder()
        .gravity(DVec2::new(0.0, -1.0))
        .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::Y).unwrap()))
        .particle(ParticleInit::new(DVec2::new(0.0, 1.1), 0.1))
        .build()
        .unwrap();
    EventDriven::builder(scene, PerfectSlip::new(Restitution::new(0.5).unwrap()))
        .on_collapse(policy)
        .build()
        .unwrap()
}

#[test]
fn collapse_error_then_retry() {
    let mut engine = bouncing_ball(CollapsePolicy::Fail);
    let err = retry_is_refused(&mut engine, 10.0);
    assert!(
        matches!(err, EventsError::InelasticCollapse { .. }),
        "{err}"
    );
}

#[test]
fn cannot_rest_error_then_retry() {
    // McNamara & Young's collapsing row of three (r = 0.03) without gravity: there is no
    // floor to rest on.
    let inits = [(-1.0, 1.0), (0.002, 0.0), (1.374, -1.0)].map(|(x, v)| {
        ParticleInit::new(DVec2::new(x, 0.0), 1e-3)
            .velocity(DVec2::new(v, 0.0))
            .mass(Mass::Given(1.0))
    });
    let scene = Scene::<DVec2>::builder().particles(inits).build().unwrap();
    let mut engine = EventDriven::builder(scene, PerfectSlip::new(Restitution::new(0.03).unwrap()))
        .on_collapse(CollapsePolicy::Rest)
        .build()
        .unwrap();
    let err = retry_is_refused(&mut engine, 1e3);
    assert!(matches!(err, EventsError::CannotRest { .. }), "{err}");
}

#[test]
fn stall_error_then_retry() {
    // An elastic row of 12 touching balls, the first moving in: 11 collisions at t = 0,
    // beyond a stall guard of 5.
    let inits = (0..12).map(|i| {
        let p = ParticleInit::new(DVec2::X * f64::from(i), 0.5).mass(Mass::Given(1.0));
        if i == 0 { p.velocity(DVec2::X) } else { p }
    });
    let scene = Scene::<DVec2>::builder().particles(inits).build().unwrap();
    let mut engine = EventDriven::builder(scene, PerfectSlip::new(Restitution::ELASTIC))
        .collapse(CollapseDetector::default().roundoff(3, 5).unwrap())
        .build()
        .unwrap();
    let err = retry_is_refused(&mut engine, 5.0);
    assert!(
        matches!(
            err,
            EventsError::InelasticCollapse {
                reason: granular_events::CollapseReason::Stalled,
                ..
            }
        ),
        "{err}"
    );
}

/// Errors about the arguments of a call change nothing and do not halt the engine.
#[test]
fn argument_errors_leave_the_engine_running() {
    let mut engine = bouncing_ball(CollapsePolicy::Fail);
    engine.advance_to(0.5).unwrap();
    assert!(matches!(
        engine.advance_to(0.2),
        Err(EventsError::BackwardsInTime(_))
    ));
    assert!(matches!(
        engine.step(f64::NAN),
        Err(EventsError::BackwardsInTime(_))
    ));
    assert_eq!(engine.time().to_bits(), 0.5f64.to_bits());
    engine.advance_to(1.0).unwrap();
}

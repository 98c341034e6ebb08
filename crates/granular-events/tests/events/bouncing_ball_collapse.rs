//! A ball bouncing on a floor with constant restitution: infinitely many bounces before
//! t_tot = √(2h/g)(1+e)/(1−e) (docs/references.md §2).

use glam::DVec2;
use granular_collision::PerfectSlip;
use granular_core::Restitution;
use granular_events::{CollapsePolicy, CollapseReason, EventDriven, EventKind, EventsError};
use granular_scene::{Engine, ParticleInit, Scene, SceneWall, wall::Plane};

const A: f64 = 0.05;

fn ball(h: f64, g: f64) -> Scene<DVec2> {
    Scene::<DVec2>::builder()
        .gravity(DVec2::new(0.0, -g))
        .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::Y).unwrap()))
        .particle(ParticleInit::new(DVec2::new(0.3, h + A), A))
        .build()
        .unwrap()
}

/// Time of bounce k (1-based): √(2h/g) (1 + 2 Σ_{m=1}^{k−1} e^m).
fn bounce_time(k: i32, h: f64, g: f64, e: f64) -> f64 {
    let t0 = (2.0 * h / g).sqrt();
    t0 * (1.0 + 2.0 * e * (1.0 - e.powi(k - 1)) / (1.0 - e))
}

#[test]
fn bounce_times_follow_the_geometric_series_until_collapse_is_detected() {
    for (e, h, g) in [(0.9f64, 1.0f64, 9.81f64), (0.5, 2.0, 1.0), (0.98, 0.3, 1.0)] {
        let t_tot = (2.0 * h / g).sqrt() * (1.0 + e) / (1.0 - e);
        let law = PerfectSlip::new(Restitution::new(e).unwrap());
        let mut engine = EventDriven::builder(ball(h, g), law).build().unwrap();
        let mut k = 0;
        let mut worst: f64 = 0.0;
        let detected = loop {
            match engine.step(10.0 * t_tot) {
                Ok(Some(ev)) => {
                    if let EventKind::WallCollision { .. } = ev.kind {
                        k += 1;
                        let exact = bounce_time(k, h, g, e);
                        worst = worst.max((ev.time - exact).abs() / exact);
                    }
                }
                Ok(None) => panic!("ran out of events without detecting the collapse"),
                Err(EventsError::InelasticCollapse {
                    time,
                    particles,
                    reason,
                    ..
                }) => {
                    assert_eq!(particles, vec![0]);
                    assert_eq!(reason, CollapseReason::Shrinking);
                    break time;
                }
                Err(other) => panic!("{other}"),
            }
        };
        eprintln!(
            "e = {e}: {k} bounces match the series to {worst:.1e} relative; collapse detected at {detected:.6}, {:.2e} before t_tot = {t_tot:.6}",
            t_tot - detected
        );
        assert!(worst < 1e-10);
        assert!(detected < t_tot);
    }
}

#[test]
fn with_resting_contact_the_ball_comes_to_rest_at_t_tot() {
    let (e, h, g): (f64, f64, f64) = (0.9, 1.0, 9.81);
    let t_tot = (2.0 * h / g).sqrt() * (1.0 + e) / (1.0 - e);
    let law = PerfectSlip::new(Restitution::new(e).unwrap());
    let mut engine = EventDriven::builder(ball(h, g), law)
        .on_collapse(CollapsePolicy::Rest)
        .build()
        .unwrap();
    let mut rest = None;
    while let Some(ev) = engine.step(2.0 * t_tot).unwrap() {
        if engine.is_resting(0) == Some(true) && rest.is_none() {
            rest = Some(ev.time);
        }
    }
    let rest = rest.expect("the ball comes to rest");
    engine.advance_to(2.0 * t_tot).unwrap();
    let p = engine.scene().particles();
    let err = (rest - t_tot).abs() / t_tot;
    eprintln!("resting contact from t = {rest:.6}, t_tot = {t_tot:.6}, relative {err:.1e}");
    assert!(err < 0.01);
    // At rest on the floor: centre at height a, no vertical velocity.
    assert!((p.positions()[0].y - A).abs() < 1e-9 && p.velocities()[0].y.abs() < 1e-12);
}

#[test]
fn tc_model_and_threshold_keep_the_ball_bouncing() {
    // Both remedies make slow collisions elastic, so the ball never collapses: it keeps
    // bouncing at the speed where the remedy took over, and no error is raised.
    let (e, h, g): (f64, f64, f64) = (0.8, 1.0, 1.0);
    let t_tot = (2.0 * h / g).sqrt() * (1.0 + e) / (1.0 - e);
    for policy in [CollapsePolicy::Tc(1e-3), CollapsePolicy::Threshold(1e-3)] {
        let law = PerfectSlip::new(Restitution::new(e).unwrap());
        let mut engine = EventDriven::builder(ball(h, g), law)
            .on_collapse(policy)
            .build()
            .unwrap();
        engine.advance_to(3.0 * t_tot).unwrap();
        let v = engine.scene().particles().velocities()[0].y.abs();
        let y = engine.scene().particles().positions()[0].y - A;
        // Energy left: of the order of the bounce where the remedy switched on, far below
        // the start (v = √(2gh) = 1.41) and not zero.
        let energy = 0.5 * v * v + g * y;
        eprintln!("{policy:?}: energy per mass after 3 t_tot {energy:.3e}");
        assert!(energy > 0.0 && energy < 1e-3 * g * h);
    }
}

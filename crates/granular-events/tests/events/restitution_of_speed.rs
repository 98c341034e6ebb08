//! What velocity-dependent restitution e(v) → 1 (v → 0) cures and what it does not.
//!
//! It cures the inelastic collapse of free particles, which needs e below a threshold at
//! ever smaller relative speeds (McNamara–Young's column): there e(v) climbs past the
//! threshold and the cluster escapes. It does not cure a ball on a floor under gravity:
//! with 1 − e ∝ v^{1/5} the rebound speeds obey v_{k+1} = v_k − c v_k^{6/5}, so
//! v_k ≈ (5/(c k))⁵ ∝ k⁻⁵, and the flight times 2v_k/g still sum to a finite time: infinitely
//! many bounces before it, which the detector reports.

use glam::DVec2;
use granular_collision::viscoelastic::{C1, C2};
use granular_collision::{NormalRestitution, PerfectSlip, ViscoelasticRestitution};
use granular_core::Restitution;
use granular_events::{EventDriven, EventKind, EventsError};
use granular_scene::wall::Plane;
use granular_scene::{Engine, Mass, ParticleInit, Scene, SceneWall};

const BETA: f64 = 0.05;

/// The rebound speeds of a ball on a floor under e(v), from the law's formula written out:
/// e = 1 − C₁ x + C₂ x², x = β v^{1/5}.
fn rebound(v: f64) -> f64 {
    let x = BETA * v.powf(0.2);
    v * (1.0 - C1 * x + C2 * x * x)
}

#[test]
fn bounce_speeds_fall_as_k_to_the_minus_five_and_sum_to_a_finite_time() {
    // The law agrees with the formula (a check of the reading, to roundoff).
    let law = ViscoelasticRestitution::from_dissipation(BETA).unwrap();
    assert!((law.at(0.7) * 0.7 - rebound(0.7)).abs() < 1e-15);
    // k⁵ v_k → (5/(C₁β))⁵: the next order, C₂x², changes v_k by a relative O(k⁻¹), and
    // the start by O(k⁻¹) too; at k = 10⁶ both are below 1e-2.
    let mut v = 1.0;
    let mut flight = 0.0;
    let n = 1_000_000;
    for _ in 0..n {
        flight += 2.0 * v;
        v = rebound(v);
    }
    let limit = (5.0 / (C1 * BETA)).powi(5);
    let ratio = (n as f64).powi(5) * v / limit;
    eprintln!("k⁵ v_k / (5/(C₁β))⁵ at k = 10⁶: {ratio:.6}; Σ 2v_k = {flight:.6}");
    assert!((ratio - 1.0).abs() < 1e-2, "k⁵ v_k / limit = {ratio}");
    // The tail beyond k = 10⁶ adds Σ 2v_k ≈ 2·limit/(4 k⁴): negligible, so the flights
    // sum to a finite time.
    let tail = 2.0 * limit / (4.0 * (n as f64).powi(4));
    assert!(tail < 1e-6 * flight, "tail {tail}, sum {flight}");
}

/// The ball dropped with impact speed 1 (g = 1, from height ½) under e(v): the engine
/// bounces it as the series says and then reports the collapse before the series ends.
#[test]
fn ball_on_a_floor_still_collapses_under_restitution_of_speed() {
    let scene = Scene::<DVec2>::builder()
        .gravity(DVec2::new(0.0, -1.0))
        .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::Y).unwrap()))
        .particle(ParticleInit::new(DVec2::new(0.0, 0.6), 0.1))
        .build()
        .unwrap();
    let law = PerfectSlip::new(ViscoelasticRestitution::from_dissipation(BETA).unwrap());
    let mut engine = EventDriven::builder(scene, law).build().unwrap();
    // Impacts: t₀ = 1, then t_{k+1} = t_k + 2 v_k (g = 1) with v₀ = 1.
    let (mut t, mut v) = (1.0, 1.0);
    let mut t_end = 1.0;
    let mut w = 1.0;
    for _ in 0..2_000_000 {
        t_end += 2.0 * rebound(w);
        w = rebound(w);
    }
    for k in 0..5 {
        let hit = loop {
            let ev = engine.step(1e3).unwrap().expect("a bounce");
            if let EventKind::WallCollision { .. } = ev.kind {
                break ev.time;
            }
        };
        // Roots of quadratics, accumulated over k flights: 1e-12.
        assert!(
            (hit - t).abs() < 1e-12 * t,
            "bounce {k} at {hit}, series {t}"
        );
        v = rebound(v);
        t += 2.0 * v;
    }
    match engine.advance_to(2.0 * t_end) {
        Err(EventsError::InelasticCollapse {
            time,
            reason,
            collisions,
            ..
        }) => {
            eprintln!(
                "e(v) ball: collapse ({reason}) at {time} after {collisions} bounces; series ends at {t_end}"
            );
            assert!(
                time < t_end,
                "collapse at {time}, the bounces end at {t_end}"
            );
        }
        other => panic!("expected the collapse error, got {other:?}"),
    }
}

/// McNamara & Young's column: particle 0 moving at 1 into a row of nine at rest. With a
/// constant e = 0.5 the row collapses; with e(v) = 1 − C₁ x + C₂ x² (x = β v^{1/5}, β = 0.5,
/// e = 0.62 at v = 1 and → 1 as v → 0) it escapes after finitely many collisions, the
/// velocities left in increasing order.
#[test]
fn restitution_of_speed_cures_the_mcnamara_young_column() {
    let column = |i: usize| {
        ParticleInit::new(DVec2::new(0.5 * i as f64, 0.0), 1e-3)
            .velocity(DVec2::new(if i == 0 { 1.0 } else { 0.0 }, 0.0))
            .mass(Mass::Given(1.0))
    };
    let scene = || {
        Scene::<DVec2>::builder()
            .particles((0..10).map(column))
            .build()
            .unwrap()
    };
    let constant = PerfectSlip::new(Restitution::new(0.5).unwrap());
    let mut engine = EventDriven::builder(scene(), constant).build().unwrap();
    assert!(matches!(
        engine.advance_to(1e4),
        Err(EventsError::InelasticCollapse { .. })
    ));
    let of_speed = PerfectSlip::new(ViscoelasticRestitution::from_dissipation(0.5).unwrap());
    let mut engine = EventDriven::builder(scene(), of_speed).build().unwrap();
    engine.advance_to(1e4).unwrap();
    eprintln!(
        "column with e(v): escaped after {} collisions",
        engine.totals().collisions
    );
    let v: Vec<f64> = engine
        .scene()
        .particles()
        .velocities()
        .iter()
        .map(|v| v.x)
        .collect();
    assert!(v.windows(2).all(|w| w[0] <= w[1]), "not escaped: {v:?}");
    assert!(engine.totals().collisions < 100_000);
}

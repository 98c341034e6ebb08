//! The time-step check runs at every Verlet-list rebuild on the contacts of the current
//! state: the head-on contact time at the current approach speeds (limit t_c/5), and every
//! spring of every touching contact (normal, tangential) at its current overlap, damping
//! included (limit: the smaller of t_c/5 of that spring–dashpot and half its stability limit
//! 2/Ω, Ω = β + √(ω₀² + β²), β = γ/2m). Each case below was accepted silently before.

use core::f64::consts::PI;

use glam::DVec3;
use granular_core::{InertiaFactor, Spinning};
use granular_scene::wall::{Plane, SceneWall};
use granular_scene::{Engine, Mass, ParticleInit, Scene};
use granular_soft::law::{
    CundallStrack, Frictional, Hertz, LinearSpringDashpot, LinearVariant, TangentialStiffness,
};
use granular_soft::{SoftEngine, SoftError};

/// Two unit-mass spheres of radius 0.5 at distance `distance`, closing at `speed`.
fn pair(distance: f64, speed: f64) -> Scene<DVec3, Spinning> {
    let sphere = |x: f64, v: f64| {
        ParticleInit::new(DVec3::new(x, 0.0, 0.0), 0.5)
            .velocity(DVec3::new(v, 0.0, 0.0))
            .mass(Mass::Given(1.0))
            .inertia(InertiaFactor::SOLID_SPHERE)
    };
    Scene::<DVec3, Spinning>::builder()
        .particle(sphere(0.0, 0.5 * speed))
        .particle(sphere(distance, -0.5 * speed))
        .build()
        .unwrap()
}

fn limit_of(e: &SoftError) -> f64 {
    match e {
        SoftError::TimeStepTooLarge { limit, .. } => *limit,
        other => panic!("expected TimeStepTooLarge, got {other}"),
    }
}

#[test]
fn hertz_at_rest_in_compression_is_checked() {
    // Overlap ξ = 0.05 at rest: k = dF/dξ = 2 E* √(R* ξ) = 2e6 √(0.25 · 0.05) = 2.236e5,
    // m* = 0.5, ω₀ = 668.7: limit min(π/(5 ω₀), 1/ω₀) = π/(5 ω₀) = 9.40e-4. No impact speed:
    // the head-on contact time does not exist, the spring does.
    let law = Hertz::new(1e6).unwrap();
    let omega = (2.0 * 1e6 * (0.25f64 * 0.05).sqrt() / 0.5).sqrt();
    let e = SoftEngine::builder(pair(0.95, 0.0), law, 2e-3)
        .build()
        .unwrap_err();
    let limit = limit_of(&e);
    assert!(
        (limit - PI / (5.0 * omega)).abs() < 1e-12 * limit,
        "{limit} vs {}",
        PI / (5.0 * omega)
    );
    assert!(e.to_string().contains("particles 0 and 1"), "{e}");
    assert!(
        SoftEngine::builder(pair(0.95, 0.0), law, 9e-4)
            .build()
            .is_ok()
    );
}

#[test]
fn overdamped_tensile_law_is_checked() {
    // ζ = 2 at m* = 0.5: the law has no contact time; its spring–dashpot has Ω = β + √(ω₀² + β²)
    // with ω₀ = √(k/m*) = 141.4, β = ζ ω₀ = 282.8: Ω = 599.0, limit 1/Ω = 1.669e-3. (The step
    // 4e-3 is beyond even the stability limit 2/Ω = 3.34e-3.)
    let k = 1e4;
    let omega0 = (k / 0.5f64).sqrt();
    let gamma = 2.0 * 2.0 * (k * 0.5f64).sqrt();
    let law = LinearSpringDashpot::new(k, gamma, LinearVariant::Tensile).unwrap();
    assert!(law.collision_time(0.5).is_none());
    let big = (omega0 * omega0 + (2.0 * omega0).powi(2)).sqrt() + 2.0 * omega0;
    let e = SoftEngine::builder(pair(1.5, 1.0), law, 4e-3)
        .build()
        .unwrap_err();
    let limit = limit_of(&e);
    assert!((limit - 1.0 / big).abs() < 1e-12 * limit, "{limit}");
    assert!(
        SoftEngine::builder(pair(1.5, 1.0), law, 1.6e-3)
            .build()
            .is_ok()
    );
}

#[test]
fn tangential_stiffness_is_checked() {
    // k_t = 10 k_n: the normal contact time π √(m*/k_n) = 0.0222 allows 4.4e-3, but the
    // tangential spring of two solid spheres moves the mass 1/m_t = Σ (1/m + a²/I) = 7:
    // ω_t = √(7 k_t) = 836.7, limit π/(5 ω_t) = 7.51e-4.
    let kn = 1e4;
    let normal = LinearSpringDashpot::new(kn, 0.0, LinearVariant::Tensile).unwrap();
    let tangential =
        CundallStrack::new(TangentialStiffness::Constant(10.0 * kn), 0.5, 0.5).unwrap();
    let law = Frictional::new(normal, tangential);
    let e = SoftEngine::builder(pair(1.5, 1.0), law, 2e-3)
        .build()
        .unwrap_err();
    let limit = limit_of(&e);
    let expect = PI / (5.0 * (7.0 * 10.0 * kn).sqrt());
    assert!(
        (limit - expect).abs() < 1e-12 * expect,
        "{limit} vs {expect}"
    );
    assert!(e.to_string().contains("tangential"), "{e}");
    assert!(
        SoftEngine::builder(pair(1.5, 1.0), law, 7e-4)
            .build()
            .is_ok()
    );
}

#[test]
fn a_fall_that_speeds_up_is_caught_at_a_rebuild() {
    // A Hertz sphere (a = 0.01, m = 1e-3) falls 1 m onto a floor. The build judges the impact
    // at √(4 g a) = 0.626 m/s; the step is 0.95 of that t_c/5. The sphere lands at 4.43 m/s,
    // where t_c is 7.07^{1/5} = 1.48 times shorter. Since t_c ∝ v^{−1/5}, the step exceeds
    // t_c(v)/5 once v > 0.626/0.95⁵ = 0.809 m/s, at t = 0.0825 s; the list is rebuilt every
    // half skin of fall (2 mm, 2.4 ms at that speed), so the check fires by t = 0.086.
    let (a, m, g): (f64, f64, f64) = (0.01, 1e-3, 9.81);
    let law = Hertz::new(1e8).unwrap();
    let fall = (4.0 * g * a).sqrt();
    let pair = granular_soft::law::PairProperties::wall(m, a);
    let tc = granular_soft::law::NormalLaw::contact_time(&law, &pair, fall).unwrap();
    let dt = 0.95 * tc / 5.0;
    let scene = Scene::<DVec3, Spinning>::builder()
        .gravity(DVec3::new(0.0, 0.0, -g))
        .wall(SceneWall::new(Plane::new(DVec3::ZERO, DVec3::Z).unwrap()))
        .particle(ParticleInit::new(DVec3::new(0.0, 0.0, 1.0 + a), a).mass(Mass::Given(m)))
        .build()
        .unwrap();
    let mut engine = SoftEngine::builder(scene, law, dt).build().unwrap();
    let e = engine.advance_to(0.5).unwrap_err();
    assert!(matches!(e, SoftError::TimeStepTooLarge { .. }), "{e}");
    let t = engine.time();
    assert!(t > 0.0825 - 2.0 * dt && t < 0.086, "stopped at {t}");
    assert!(e.to_string().contains("particle 0"), "{e}");
}

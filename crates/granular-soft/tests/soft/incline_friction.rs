//! Static against dynamic friction on an incline: a sphere with strong rolling resistance
//! (μ_r = 0.6, above μ_s, so the contact cannot roll and the sphere is a sliding block) on a
//! plane, under gravity tilted by θ, with μ_s = 0.5 and μ_d = 0.3.
//!
//! - At rest with tan θ = 0.4 < μ_s it holds: the tangential spring (damped) takes
//!   m g sin θ; the sphere moves by the spring's deflection δ = m g sin θ / k_t plus a slow
//!   creep from the rocking of the type-A rolling torque, within 1 % of its radius in 1 s
//!   where sliding would carry it 0.46 m.
//! - At tan θ = 0.55 > μ_s it slides with a = g (sin θ − μ_d cos θ).
//! - At tan θ = 0.4, once sliding (started at 1 m/s), it keeps sliding with the same law:
//!   μ_d < tan θ < μ_s.
//!
//! The acceleration is measured as the slope of the velocity between 0.2 s and 1 s (after the
//! normal contact has settled, t_c = 0.01 s) and must be within 1 % of the law.

use glam::DVec3;
use granular_core::{InertiaFactor, Spinning};
use granular_scene::wall::{Plane, SceneWall};
use granular_scene::{Engine, Mass, ParticleInit, Scene};
use granular_soft::SoftEngine;
use granular_soft::law::{
    CundallStrack, Frictional, LinearSpringDashpot, LinearVariant, RollingResistance,
    TangentialStiffness,
};

const G: f64 = 9.81;
const A: f64 = 0.5;
const M: f64 = 1.0;
const MU_S: f64 = 0.5;
const MU_D: f64 = 0.3;
const TC: f64 = 0.01;
const ZETA_T: f64 = 0.5;
// Type A rolling resistance flips sign every step at rest, rocking the sphere by
// μ_r a F_n dt / I; a fine step (t_c/500) and a ring's inertia keep that slip below
// 1.2e-4 m/s, whose dashpot force (0.02 N) is far below the static margin (0.3 N).
const DT: f64 = TC / 500.0;
const MU_R: f64 = 0.6;

/// (displacement along the slope at 1 s, velocity at 0.2 s, velocity at 1 s).
fn run(tan: f64, v0: f64) -> (f64, f64, f64) {
    let theta = tan.atan();
    let normal = LinearSpringDashpot::from_restitution(0.5, TC, M, LinearVariant::Clipped).unwrap();
    let kn = normal.stiffness();
    // A damped tangential spring (ζ_t = 0.5 for the mass m): loaded suddenly by gravity, an
    // undamped one would overshoot to twice the load, 0.8 F_n at tan θ = 0.4, and break loose;
    // at ζ_t = 0.5 the overshoot is e^{−πζ/√(1−ζ²)} = 16 %, a peak of 0.465 F_n < μ_s F_n.
    let kt = 2.0 / 7.0 * kn;
    let friction = CundallStrack::new(TangentialStiffness::Constant(kt), MU_S, MU_D)
        .unwrap()
        .with_damping(2.0 * ZETA_T * (kt * M).sqrt(), 0.0)
        .unwrap();
    let law = RollingResistance::constant_torque(Frictional::new(normal, friction), MU_R).unwrap();
    let sag = M * G * theta.cos() / kn;
    let scene = Scene::<DVec3, Spinning>::builder()
        .gravity(DVec3::new(G * theta.sin(), 0.0, -G * theta.cos()))
        .wall(SceneWall::new(Plane::new(DVec3::ZERO, DVec3::Z).unwrap()))
        .wall_tolerance(1e-3)
        .particle(
            ParticleInit::new(DVec3::new(0.0, 0.0, A - sag), A)
                .velocity(DVec3::new(v0, 0.0, 0.0))
                .mass(Mass::Given(M))
                .inertia(InertiaFactor::new(1.0).unwrap()),
        )
        .build()
        .unwrap();
    let mut engine = SoftEngine::builder(scene, law, DT).build().unwrap();
    engine.advance_to(0.2).unwrap();
    let v1 = engine.scene().particles().velocities()[0].x;
    engine.advance_to(1.0).unwrap();
    let p = engine.scene().particles();
    (p.positions()[0].x, v1, p.velocities()[0].x)
}

fn sliding_acceleration(tan: f64) -> f64 {
    let theta = tan.atan();
    G * (theta.sin() - MU_D * theta.cos())
}

#[test]
fn holds_below_the_static_coefficient() {
    let tan: f64 = 0.4;
    let (x, _, v) = run(tan, 0.0);
    let kn = LinearSpringDashpot::from_restitution(0.5, TC, M, LinearVariant::Clipped)
        .unwrap()
        .stiffness();
    let deflection = M * G * tan.atan().sin() / (2.0 / 7.0 * kn);
    // Sliding from rest it would have moved ½ a t² and reached a t at t = 1 s.
    let a = sliding_acceleration(tan);
    eprintln!(
        "incline tan θ = {tan}: moved {x:.3e} (spring deflection {deflection:.3e}; sliding \
         would give {:.3}), v = {v:.2e} (sliding {a:.3})",
        0.5 * a
    );
    // Held: within 1 % of the radius (the spring's deflection plus the creep of the rocking
    // torque), three orders below sliding, and at a speed below 10⁻³ of the sliding one.
    assert!(x.abs() <= 0.01 * A, "moved {x}");
    assert!(
        x > 0.0 && x >= deflection * 0.5,
        "the spring did not load: {x}"
    );
    assert!(v.abs() < 1e-3 * a, "v = {v}");
}

#[test]
fn slides_above_it_with_the_dynamic_coefficient() {
    for (tan, v0) in [(0.55, 0.0), (0.4, 1.0)] {
        let (_, v1, v2) = run(tan, v0);
        let a = (v2 - v1) / 0.8;
        let expect = sliding_acceleration(tan);
        eprintln!(
            "incline tan θ = {tan}, v₀ = {v0}: a = {a:.5}, g(sin θ − μ_d cos θ) = {expect:.5}, rel. error {:.1e}",
            a / expect - 1.0
        );
        assert!(
            (a / expect - 1.0).abs() < 0.01,
            "tan θ = {tan}: a = {a} vs {expect}"
        );
    }
}

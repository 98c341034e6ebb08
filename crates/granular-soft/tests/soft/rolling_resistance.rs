//! Rolling resistance of constant directional torque (type A, M_r = −μ_r R F_n ω̂): a sphere
//! rolling without slipping on a plane decelerates at (5/7) μ_r g and stops after
//! 7 v₀²/(10 μ_r g), a disk in 2D at (2/3) μ_r g after 3 v₀²/(4 μ_r g) (derived in docs/theory.md § granular-soft, rolling resistance); without
//! rolling resistance it rolls on at constant speed.

use glam::{DVec2, DVec3};
use granular_core::Spinning;
use granular_scene::wall::{ParryVector, Plane, SceneWall};
use granular_scene::{Engine, ParticleInit, Scene, ball_volume};
use granular_soft::SoftEngine;
use granular_soft::law::{
    CundallStrack, Frictional, LinearSpringDashpot, LinearVariant, RollingResistance,
    TangentialStiffness,
};

const RADIUS: f64 = 0.5;
const G: f64 = 1.0;
const KN: f64 = 2000.0;
const V0: f64 = 0.5;
const DT: f64 = 1e-3;

fn law() -> Frictional<LinearSpringDashpot> {
    // The chute's contact: k_n = 2000, γ_n = 50 per unit mass, k_t = 2/7 k_n, μ = 0.5.
    let normal = LinearSpringDashpot::mass_scaled(KN, 50.0, LinearVariant::Tensile).unwrap();
    let tangential =
        CundallStrack::new(TangentialStiffness::Constant(2.0 / 7.0 * KN), 0.5, 0.5).unwrap();
    Frictional::new(normal, tangential)
}

/// A unit-density sphere (disk in 2D) resting on the floor at its static overlap m g/k_n,
/// rolling along +x at v₀ without slipping (ω = n × v/R: v₀/R about +y in 3D, −v₀/R in 2D).
fn scene<V: ParryVector>() -> Scene<V, Spinning> {
    let mass = ball_volume::<V>(RADIUS);
    let sag = mass * G / KN;
    let up = V::unit(V::DIM - 1);
    let v = V::unit(0) * V0;
    Scene::<V, Spinning>::builder()
        .gravity(up * -G)
        .wall(SceneWall::new(Plane::new(V::ZERO, up).unwrap()))
        .particle(
            ParticleInit::new(up * (RADIUS - sag), RADIUS)
                .velocity(v)
                .omega(up.cross(v) * (1.0 / RADIUS)),
        )
        .wall_tolerance(0.01)
        .build()
        .unwrap()
}

fn state<V: ParryVector, E: Engine<V, Spinning>>(e: &E) -> (f64, f64) {
    let p = e.scene().particles();
    (p.positions()[0].get(0), p.velocities()[0].get(0))
}

/// Rolls with type A resistance μ_r; returns the relative errors of x and v at T/2, of the
/// stopping distance, and |v|/v₀ at 1.3 T.
fn roll_to_rest<V: ParryVector>(mu_r: f64) -> [f64; 4] {
    let law = RollingResistance::constant_torque(law(), mu_r).unwrap();
    let mut engine = SoftEngine::builder(scene::<V>(), law, DT).build().unwrap();
    // a = μ_r g/(1 + I/(m R²)): I/(m R²) = 2/5 for a solid sphere, 1/2 for a disk.
    let inertia = if V::DIM == 3 { 0.4 } else { 0.5 };
    let decel = mu_r * G / (1.0 + inertia);
    let stop_time = V0 / decel;
    let stop_distance = V0 * V0 / (2.0 * decel);
    // Halfway in time: v = v₀/2 and x = (3/4) of the stopping distance.
    engine.advance_to(0.5 * stop_time).unwrap();
    let (x, v) = state::<V, _>(&engine);
    // Well past the stop it stays put.
    engine.advance_to(1.3 * stop_time).unwrap();
    let (x_end, v_end) = state::<V, _>(&engine);
    [
        x / (0.75 * stop_distance) - 1.0,
        v / (0.5 * V0) - 1.0,
        x_end / stop_distance - 1.0,
        v_end.abs() / V0,
    ]
}

#[test]
fn type_a_rolling_resistance_stops_a_sphere_within_the_predicted_distance() {
    let mu_r = 0.1;
    for (dim, [dx, dv, d_end, v_end]) in [
        (3, roll_to_rest::<DVec3>(mu_r)),
        (2, roll_to_rest::<DVec2>(mu_r)),
    ] {
        eprintln!(
            "{dim}D type A, μ_r = {mu_r}: at T/2 x {dx:.2e}, v {dv:.2e} (relative); stop \
             distance {d_end:.2e}; |v| at 1.3 T = {v_end:.2e} v₀"
        );
        // Tolerances: the soft contact adds a tangential-spring transient of order
        // m a/k_t ≈ 10⁻⁵ in position; 10⁻³ on x and v at T/2, 10⁻³ on the stop distance.
        assert!(
            dx.abs() < 1e-3 && dv.abs() < 1e-3,
            "{dim}D: x {dx:e}, v {dv:e}"
        );
        assert!(d_end.abs() < 1e-3, "{dim}D: stop distance off by {d_end:e}");
        // At rest the type-A torque flips every step: it rocks the body by
        // ~ μ_r R m g dt/I · R ≈ 2.5·10⁻⁴ in speed, which must not make it creep.
        assert!(v_end < 1e-3, "{dim}D: still moving at {v_end} v₀");
    }
}

#[test]
fn without_rolling_resistance_the_sphere_rolls_on() {
    let mut engine = SoftEngine::builder(scene::<DVec3>(), law(), DT)
        .build()
        .unwrap();
    let t = 10.0;
    engine.advance_to(t).unwrap();
    let (x, v) = state::<DVec3, _>(&engine);
    eprintln!(
        "μ_r = 0: after {t} the speed is {:.2e} off v₀, the distance {:.2e} off v₀ t",
        v / V0 - 1.0,
        x / (V0 * t) - 1.0
    );
    // Rolling without slipping needs no friction, so nothing acts along x: exact to roundoff.
    assert!((v / V0 - 1.0).abs() < 1e-9, "speed {v}");
    assert!((x / (V0 * t) - 1.0).abs() < 1e-9, "distance {x}");
}

//! A sphere inside a turning drum (no gravity), started touching the drum wall with a
//! tangential speed v₀ below the drum's surface speed Ω R: friction drags it along until its
//! contact point moves with the drum's surface, Ω â × p (the wall's surface velocity, not its
//! translation, enters the tangential force). The drum's normal force is radial, so it exerts
//! no torque about the axis and cannot change the sliding speed; only the friction force F
//! along the tangent does: m dv/dt = F and, for a spinning sphere, I dω/dt = a F.
//!
//! Sticking means the sphere's contact point moves at the surface speed: v + ω a = Ω R. With
//! I = κ m a² (a solid sphere, κ = 2/5) and no spin at the start, a dω = dv/κ, so
//! v = (κ Ω R + v₀)/(1 + κ) and ω a = Ω R − v.
//!
//! Both hold up to O(δ/a) ≈ 1e-4 (the overlap δ moves the lever arm and the orbit radius),
//! so the bound is 1e-3. The torque the sphere exerts on the drum about its axis, summed
//! over the steps, is minus the change of the sphere's angular momentum about the axis
//! (orbital m r × v plus spin I ω), to the same 1e-3 (O(δ/R) and the O(dt/T) of summing
//! end-of-step loads).

use glam::DVec3;
use granular_core::{InertiaFactor, Spinning};
use granular_scene::wall::{Drum, SceneWall};
use granular_scene::{Engine, Mass, ParticleInit, Scene};
use granular_soft::SoftEngine;
use granular_soft::law::{
    CundallStrack, Frictional, LinearSpringDashpot, LinearVariant, TangentialStiffness,
};

const R: f64 = 1.0;
const A: f64 = 0.1;
const M: f64 = 1.0;
const OMEGA: f64 = 1.0;
const V0: f64 = 0.5;
const TC: f64 = 0.01;

fn law() -> Frictional<LinearSpringDashpot> {
    let normal = LinearSpringDashpot::from_restitution(0.5, TC, M, LinearVariant::Clipped).unwrap();
    let tangential = CundallStrack::new(TangentialStiffness::Constant(3e4), 0.5, 0.5)
        .unwrap()
        .with_damping(0.0, 100.0)
        .unwrap();
    Frictional::new(normal, tangential)
}

fn drum_scene() -> Scene<DVec3, Spinning> {
    let drum = Drum::new(DVec3::ZERO, DVec3::Z, R)
        .unwrap()
        .rotating(OMEGA)
        .unwrap();
    Scene::<DVec3, Spinning>::builder()
        .wall(SceneWall::new(drum))
        // Touching the drum: its gap is zero up to roundoff.
        .wall_tolerance(1e-12)
        .particle(
            ParticleInit::new(DVec3::new(R - A, 0.0, 0.0), A)
                .velocity(DVec3::new(0.0, V0, 0.0))
                .mass(Mass::Given(M))
                .inertia(InertiaFactor::SOLID_SPHERE),
        )
        .build()
        .unwrap()
}

/// The sphere's speed and its angular momentum about the drum's axis (orbital plus spin).
fn speed_and_momentum(
    engine: &SoftEngine<DVec3, Spinning, Frictional<LinearSpringDashpot>>,
    spin: f64,
) -> (f64, f64) {
    let p = engine.scene().particles();
    let (x, v) = (p.positions()[0], p.velocities()[0]);
    (v.length(), M * x.cross(v).z + spin)
}

#[test]
fn a_spinning_sphere_rolls_with_the_drum_and_loads_it_with_the_torque_it_gains() {
    let kappa = 0.4;
    let inertia = kappa * M * A * A;
    let mut engine = SoftEngine::builder(drum_scene(), law(), TC / 50.0)
        .build()
        .unwrap();
    let dt = engine.dt();
    let (_, l0) = speed_and_momentum(&engine, 0.0);
    let mut drum_impulse = 0.0;
    while engine.time() < 3.0 {
        let t = engine.time();
        engine.advance_to(t + dt).unwrap();
        drum_impulse += engine.wall_loads()[0].torque.z * dt;
    }
    let spin = |e: &SoftEngine<DVec3, Spinning, _>| e.scene().particles().omegas()[0].z;
    let (_, l1) = speed_and_momentum(&engine, inertia * spin(&engine));
    let gained = l1 - l0;
    let err = (drum_impulse + gained).abs() / gained.abs();
    eprintln!(
        "drum angular impulse {drum_impulse} vs −ΔL = {}: relative error {err:.1e}",
        -gained
    );
    assert!(err < 1e-3, "{drum_impulse} vs {gained}");
    engine.advance_to(10.0).unwrap();
    let (v, _) = speed_and_momentum(&engine, 0.0);
    let expect = (kappa * OMEGA * R + V0) / (1.0 + kappa);
    let err = (v - expect).abs() / expect;
    let w = spin(&engine);
    let err_w = (w * A - (OMEGA * R - expect)).abs() / (OMEGA * R - expect);
    eprintln!(
        "rolling: speed {v} vs {expect} ({err:.1e}), ω a = {} ({err_w:.1e})",
        w * A
    );
    assert!(err < 1e-3, "{v} vs {expect}");
    assert!(err_w < 1e-3, "ω = {w}");
}

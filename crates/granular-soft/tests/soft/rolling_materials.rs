//! Rolling friction from the scene's materials: a glass-like sphere with μ_r rolling on a
//! rigid floor, its laws built by `SoftEngine::from_materials` with
//! `RollingResistance::hertz_mindlin` (Hertz–Mindlin plus the constant directional torque
//! μ_r R* F_n, R* = R against the floor), stops after d = 7 v₀²/(10 μ_r g): the rolling
//! torque decelerates a sphere rolling without slip at (5/7) μ_r g (docs/theory.md § Soft
//! potentials, rolling resistance). Tolerance 1 %: the sphere sits on a Hertz spring, whose
//! static sag and the rocking of type A at rest move the contact by ≪ 1 % of d.

use glam::DVec3;
use granular_core::Spinning;
use granular_scene::wall::{Plane, SceneWall};
use granular_scene::{Engine, Material, ParticleInit, Scene};
use granular_soft::SoftEngine;
use granular_soft::law::{DampedHertz, Frictional, RollingResistance};

const R: f64 = 0.01;
const G: f64 = 9.81;
const V0: f64 = 0.1;
const MU_R: f64 = 0.1;

fn material(mu_r: f64) -> Material {
    Material::new(2500.0, 1e7, 0.3, 0.5)
        .unwrap()
        .with_friction(0.5, 0.5)
        .unwrap()
        .with_rolling_friction(mu_r)
        .unwrap()
}

/// The sphere on the floor at its static Hertz overlap, rolling along +x without slip.
fn scene(mu_r: f64) -> Scene<DVec3, Spinning> {
    let m = material(mu_r);
    let mass = m.density() * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    // Rigid floor: E* = E/(1 − ν²); m g = (4/3) E* √R ξ^{3/2}.
    let e_star = m.young() / (1.0 - m.poisson() * m.poisson());
    let sag = (mass * G / (4.0 / 3.0 * e_star * R.sqrt())).powf(2.0 / 3.0);
    Scene::<DVec3, Spinning>::builder()
        .material(m)
        .gravity(DVec3::new(0.0, 0.0, -G))
        .wall(SceneWall::new(Plane::new(DVec3::ZERO, DVec3::Z).unwrap()))
        .particle(
            ParticleInit::new(DVec3::new(0.0, 0.0, R - sag), R)
                .velocity(DVec3::new(V0, 0.0, 0.0))
                .omega(DVec3::new(0.0, V0 / R, 0.0)),
        )
        .wall_tolerance(0.01)
        .build()
        .unwrap()
}

#[test]
fn a_sphere_of_a_rolling_friction_material_stops_at_the_closed_form_distance() {
    let dt = 2e-5;
    let mut engine = SoftEngine::from_materials(scene(MU_R), dt, RollingResistance::hertz_mindlin)
        .unwrap()
        .build()
        .unwrap();
    let decel = 5.0 / 7.0 * MU_R * G;
    let stop_time = V0 / decel;
    let distance = V0 * V0 / (2.0 * decel);
    engine.advance_to(1.3 * stop_time).unwrap();
    let p = engine.scene().particles();
    let (x, v) = (p.positions()[0].x, p.velocities()[0].x);
    let err = x / distance - 1.0;
    eprintln!(
        "rolling from materials: stopped at {x:.6e}, 7v₀²/(10 μ_r g) = {distance:.6e}, relative {err:.1e}, v {v:.1e}"
    );
    assert!(err.abs() < 1e-2, "stopped at {x}, expected {distance}");
    assert!(v.abs() < 1e-2 * V0);
}

#[test]
fn rolling_friction_needs_a_law_that_resists_rolling() {
    // The plain rule would ignore μ_r: refused, naming the material and value.
    let e = SoftEngine::from_materials(scene(MU_R), 2e-5, Frictional::<DampedHertz>::hertz_mindlin)
        .unwrap_err()
        .to_string();
    assert!(e.contains("rolling friction") && e.contains("0.1"), "{e}");
    // Without rolling friction the plain rule is the one to take, and the sphere rolls on.
    let mut engine =
        SoftEngine::from_materials(scene(0.0), 2e-5, Frictional::<DampedHertz>::hertz_mindlin)
            .unwrap()
            .build()
            .unwrap();
    engine.advance_to(0.1).unwrap();
    let v = engine.scene().particles().velocities()[0].x;
    assert!((v / V0 - 1.0).abs() < 1e-3, "v {v}");
}

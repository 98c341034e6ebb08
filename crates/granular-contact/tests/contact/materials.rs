//! Restitution and friction per material pair, from the scene's materials
//! (`PairwiseNewtonCoulomb`, through granular-scene's `PairTable`; geometric means).
//!
//! References: a disk (q = 1/2) on an incline of angle θ rolls without slipping at
//! a = g sin θ/(1 + q) when tan θ ≤ μ(1 + q)/q, and slides at a = g(sin θ − μ cos θ) otherwise
//! (docs/references.md §4, as `incline.rs`); a Newton impact with restitution e reverses the normal
//! relative velocity times e.

use granular_contact::{ContactDynamics, PairwiseNewtonCoulomb, Settings};
use granular_core::Spinning;
use granular_core::glam::DVec2;
use granular_scene::wall::{Plane, SceneWall};
use granular_scene::{Engine, Material, ParticleInit, Scene};

fn material(e: f64, mu: f64) -> Material {
    Material::new(1.0, 1.0, 0.25, e)
        .unwrap()
        .with_friction(mu, mu)
        .unwrap()
}

#[test]
fn each_disk_on_an_incline_feels_its_own_pair_friction() {
    // The incline is material 0 (μ = 0.5); disk 1 of μ = 0.5 (pair μ = 0.5, 3μ = 1.5 >
    // tan 30°) rolls, disk 2 of μ = 0.02 (pair μ = √(0.5 · 0.02) = 0.1, 3μ < tan 30°) slides.
    let (theta, g, a, t) = (30f64.to_radians(), 9.81, 0.1, 0.5);
    let n = DVec2::new(-theta.sin(), theta.cos());
    let along = DVec2::new(n.y, -n.x);
    let scene = Scene::<DVec2, Spinning>::builder()
        .material(material(0.0, 0.5))
        .material(material(0.0, 0.5))
        .material(material(0.0, 0.02))
        .gravity(DVec2::new(0.0, -g))
        .wall(SceneWall::new(Plane::new(DVec2::ZERO, n).unwrap()).material(0))
        .particle(ParticleInit::new(n * a, a).material(1))
        .particle(ParticleInit::new(n * a + along * 10.0, a).material(2))
        .build()
        .unwrap();
    let law = PairwiseNewtonCoulomb::from_materials(scene.materials()).unwrap();
    let mut engine = ContactDynamics::builder(scene, law, Settings::new(1e-3))
        .build()
        .unwrap();
    engine.advance_to(t).unwrap();
    let v = engine.scene().particles().velocities();
    let rolling = g * theta.sin() / 1.5;
    let sliding = g * (theta.sin() - 0.1 * theta.cos());
    let (a1, a2) = (v[0].length() / t, v[1].length() / t);
    eprintln!(
        "incline by material pair: rolling a = {a1:.12} (expected {rolling:.12}), sliding a = {a2:.12} (expected {sliding:.12})"
    );
    // The step is exact for uniform acceleration; 1e-9 leaves room for the solver's 1e-8.
    assert!((a1 - rolling).abs() < 1e-9 * rolling, "{a1}");
    assert!((a2 - sliding).abs() < 1e-9 * sliding, "{a2}");
}

#[test]
fn impacts_take_the_pair_restitution() {
    // A ball of e = 1 hits a floor of e = 0.81 (pair e = 0.9) at 1; two disks of e = 0.64
    // and 1 (pair e = 0.8) meet head-on at relative speed 2.
    let scene = Scene::<DVec2, Spinning>::builder()
        .material(material(0.81, 0.3))
        .material(material(1.0, 0.3))
        .material(material(0.64, 0.3))
        .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::Y).unwrap()).material(0))
        .particle(
            ParticleInit::new(DVec2::new(0.0, 0.6), 0.5)
                .velocity(-DVec2::Y)
                .material(1),
        )
        .particle(
            ParticleInit::new(DVec2::new(10.0, 5.0), 0.5)
                .velocity(DVec2::X)
                .material(2),
        )
        .particle(
            ParticleInit::new(DVec2::new(11.1, 5.0), 0.5)
                .velocity(-DVec2::X)
                .material(1),
        )
        .build()
        .unwrap();
    let law = PairwiseNewtonCoulomb::from_materials(scene.materials()).unwrap();
    let mut engine = ContactDynamics::builder(scene, law, Settings::new(1e-3).tolerance(1e-14))
        .build()
        .unwrap();
    engine.advance_to(0.3).unwrap();
    let v = engine.scene().particles().velocities();
    eprintln!(
        "pair restitution: ball {:?}, disks {:?} {:?}",
        v[0], v[1], v[2]
    );
    assert!((v[0] - DVec2::new(0.0, 0.9)).length() < 1e-12, "{:?}", v[0]);
    // Equal masses: each disk ends at ∓0.8 after the exchange of momentum.
    assert!(
        (v[1] - DVec2::new(-0.8, 0.0)).length() < 1e-12,
        "{:?}",
        v[1]
    );
    assert!((v[2] - DVec2::new(0.8, 0.0)).length() < 1e-12, "{:?}", v[2]);
}

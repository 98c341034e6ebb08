//! A column of 20 spheres resting on a floor under gravity (linear law): once the motion has
//! damped out, contact k from the bottom carries the N − k spheres above it, so its overlap
//! is m g (N − k)/k_n (to 10⁻⁶ relative).

use glam::DVec3;
use granular_scene::wall::{Plane, SceneWall};
use granular_scene::{Engine, Mass, ParticleInit, Scene};
use granular_soft::SoftEngine;
use granular_soft::law::{LinearSpringDashpot, LinearVariant};

#[test]
fn static_overlaps_carry_the_weight_above() {
    let (n, m, g, a) = (20usize, 1.0, 9.81, 0.5);
    // e = 0.1, t_c = 0.01 for a pair: k_n ≈ 2.2e5, so the bottom overlap is 20 g/k_n ≈ 9e-4.
    let law =
        LinearSpringDashpot::from_restitution(0.1, 0.01, 0.5 * m, LinearVariant::Tensile).unwrap();
    let k = law.stiffness();
    let scene = Scene::<DVec3>::builder()
        .gravity(DVec3::new(0.0, 0.0, -g))
        .wall(SceneWall::new(Plane::new(DVec3::ZERO, DVec3::Z).unwrap()))
        .particles((0..n).map(|i| {
            ParticleInit::new(DVec3::new(0.0, 0.0, a + 2.0 * a * i as f64), a).mass(Mass::Given(m))
        }))
        .build()
        .unwrap();
    let mut engine = SoftEngine::builder(scene, law, 0.01 / 50.0)
        .build()
        .unwrap();
    engine.advance_to(60.0).unwrap();
    let z: Vec<f64> = engine
        .scene()
        .particles()
        .positions()
        .iter()
        .map(|p| p.z)
        .collect();
    let mut worst = 0.0f64;
    for kk in 0..n {
        let overlap = if kk == 0 {
            a - z[0]
        } else {
            2.0 * a - (z[kk] - z[kk - 1])
        };
        let expect = m * g * (n - kk) as f64 / k;
        let err = (overlap - expect).abs() / expect;
        worst = worst.max(err);
        assert!(err < 1e-6, "contact {kk}: overlap {overlap} vs {expect}");
    }
    eprintln!("resting column of 20: worst relative overlap error {worst:.2e}");
}

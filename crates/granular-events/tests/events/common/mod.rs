//! Scenes shared by the integration tests.

#![allow(dead_code)]

use glam::DVec2;
use granular_scene::wall::AxisBox;
use granular_scene::{ParryVector, ParticleInit, Scene, SceneWall, generate};

/// `n` unit-diameter particles of unit mass in a periodic cube (square) at packing fraction
/// `packing`, Maxwell–Boltzmann at temperature 1, zero total momentum.
pub fn periodic_gas<V: ParryVector>(n: usize, packing: f64, seed: u64) -> Scene<V> {
    granular_events::gas::periodic_gas(n, 0.5, packing, 1.0, seed).expect("reachable packing")
}

/// Volume of the scene's domain.
pub fn volume<V: ParryVector>(scene: &Scene<V>) -> f64 {
    let (lo, hi) = scene.boundaries().domain.expect("domain");
    (0..V::DIM).map(|a| (hi - lo).get(a)).product()
}

/// Disks `inits` under gravity g = 1 (along −y) in the box `[lo, hi]`, Maxwell–Boltzmann at
/// temperature 1 with zero total momentum from `rng`.
pub fn disks_in_a_box(
    lo: DVec2,
    hi: DVec2,
    inits: Vec<ParticleInit<DVec2>>,
    rng: &mut impl rand::Rng,
) -> Scene<DVec2> {
    let mut scene = Scene::<DVec2>::builder()
        .gravity(DVec2::new(0.0, -1.0))
        .wall(SceneWall::new(AxisBox::new(lo, hi).expect("a box")))
        .particles(inits)
        .build()
        .expect("valid scene");
    generate::maxwell_boltzmann(scene.particles_mut(), 1.0, rng).expect("valid temperature");
    scene
}

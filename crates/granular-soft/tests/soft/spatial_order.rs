//! Renumbering the particles in cell order at list rebuilds changes nothing
//! but the order in which contact forces are summed: a frictional, polydisperse bed on a
//! floor, periodic along x, runs to the same trajectory (to roundoff) with and without it,
//! for each integrator, while the lists are rebuilt many times with the tangential springs
//! of persistent contacts carried across (including pairs whose bodies swap places).

use glam::DVec3;
use granular_core::{Spinning, rng};
use granular_scene::wall::{Plane, SceneWall};
use granular_scene::{Engine, ParticleInit, Scene};
use granular_soft::law::{
    CundallStrack, Frictional, LinearSpringDashpot, LinearVariant, TangentialStiffness,
};
use granular_soft::{Gear5, Integrator, SoftEngine, SymplecticEuler, VelocityVerlet};
use rand::RngExt;

fn bed() -> Scene<DVec3, Spinning> {
    let mut g = rng::stream(5, 0);
    let (lx, ly) = (8.0, 8.0);
    // Spheres of radius 0.35–0.5 on a jittered lattice of spacing 1, three layers: they fall
    // onto the floor and each other, so contacts form, persist and slide.
    let mut inits = Vec::new();
    for k in 0..3 {
        for j in 0..8 {
            for i in 0..8 {
                let p = DVec3::new(
                    0.5 + f64::from(i) + 0.1 * (g.random::<f64>() - 0.5),
                    0.5 + f64::from(j) + 0.1 * (g.random::<f64>() - 0.5),
                    0.55 + 1.05 * f64::from(k),
                );
                let v = DVec3::new(
                    g.random::<f64>() - 0.5,
                    g.random::<f64>() - 0.5,
                    g.random::<f64>() - 0.5,
                );
                let a = 0.35 + 0.15 * g.random::<f64>();
                inits.push(ParticleInit::new(p, a).velocity(v));
            }
        }
    }
    // The user's order is random, far from any spatial order.
    for k in (1..inits.len()).rev() {
        inits.swap(k, g.random_range(0..=k));
    }
    Scene::<DVec3, Spinning>::builder()
        .domain(DVec3::ZERO, DVec3::new(lx, ly, 10.0))
        .periodic([true, true, false])
        .gravity(DVec3::new(0.3, 0.0, -1.0))
        .wall(SceneWall::new(Plane::new(DVec3::ZERO, DVec3::Z).unwrap()))
        .particles(inits)
        .build()
        .unwrap()
}

fn run<I: Integrator<DVec3, Spinning>>(integrator: I, reorder: bool) -> (Vec<[f64; 9]>, u64) {
    let normal =
        LinearSpringDashpot::from_restitution(0.5, 0.02, 0.2, LinearVariant::Tensile).unwrap();
    let kt = 2.0 / 7.0 * normal.stiffness();
    let law = Frictional::new(
        normal,
        CundallStrack::new(TangentialStiffness::Constant(kt), 0.5, 0.4).unwrap(),
    );
    let mut engine = SoftEngine::builder(bed(), law, 0.02 / 50.0)
        .integrator(integrator)
        .skin(0.05)
        .spatial_order(reorder)
        .build()
        .unwrap();
    engine.advance_to(1.2).unwrap();
    let p = engine.scene().particles();
    let state = (0..p.len())
        .map(|i| {
            let (x, v, w) = (p.positions()[i], p.velocities()[i], p.omegas()[i]);
            [x.x, x.y, x.z, v.x, v.y, v.z, w.x, w.y, w.z]
        })
        .collect();
    (state, engine.rebuilds())
}

fn same_trajectory<I: Integrator<DVec3, Spinning>>(integrator: I) {
    let (sorted, builds) = run(integrator.clone(), true);
    let (plain, plain_builds) = run(integrator, false);
    let mut worst = 0.0f64;
    let mut identical = true;
    for (a, b) in sorted.iter().zip(&plain) {
        for (x, y) in a.iter().zip(b) {
            worst = worst.max((x - y).abs());
            identical &= x.to_bits() == y.to_bits();
        }
    }
    eprintln!(
        "{}: {builds} builds, largest difference {worst:.2e}",
        I::NAME
    );
    assert_eq!(builds, plain_builds);
    assert!(builds > 20, "{builds} builds");
    // Positions are O(1), speeds O(1), spins O(1): roundoff amplified over 3000 steps of a
    // dense frictional bed stays far below 1e-8, while a lost or mis-signed tangential
    // history changes the state at O(1e-3) or more.
    assert!(worst < 1e-8, "{}: largest difference {worst:e}", I::NAME);
    // The renumbered run did sum the forces in another order.
    assert!(!identical, "{}: the renumbering had no effect", I::NAME);
}

#[test]
fn renumbered_velocity_verlet_follows_the_same_trajectory() {
    same_trajectory(VelocityVerlet::new());
}

#[test]
fn renumbered_gear_follows_the_same_trajectory() {
    same_trajectory(Gear5::new());
}

#[test]
fn renumbered_symplectic_euler_follows_the_same_trajectory() {
    same_trajectory(SymplecticEuler);
}

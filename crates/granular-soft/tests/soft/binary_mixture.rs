//! A binary mixture set up from materials: species A (e = 0.9) and B (e = 0.5), of different
//! sizes, densities and moduli, collide head-on with each other and with walls. Every pair
//! must rebound with the restitution its materials give by the mixing rule, e_AB = √(e_A e_B),
//! and against a rigid wall with the particle's own e; a wall of material B gives
//! √(e e_B). The law is Hertz with the Tsuji dashpot (`DampedHertz::from_pair`), whose e is
//! exact at any speed and pair; what is left is the integration error of velocity Verlet at
//! dt = t_c/50 of the fastest contact, asked below 10⁻³.

use glam::DVec3;
use granular_scene::wall::{Plane, SceneWall};
use granular_scene::{Engine, Material, ParticleInit, Scene};
use granular_soft::SoftEngine;
use granular_soft::law::{ContactForce, DampedHertz, PairProperties};

const E_A: f64 = 0.9;
const E_B: f64 = 0.5;
const R_A: f64 = 1e-3;
const R_B: f64 = 1.5e-3;
const SPEED: f64 = 0.5;

fn species() -> [Material; 2] {
    [
        Material::new(2500.0, 5e7, 0.25, E_A).unwrap(),
        Material::new(1100.0, 1e7, 0.4, E_B).unwrap(),
    ]
}

/// The shortest elastic contact time of the pairs `pairs` (material ids) and of each species
/// against a rigid wall, from the Hertz law of the materials, at `SPEED`.
fn shortest_contact_time() -> f64 {
    let m = species();
    let radius = [R_A, R_B];
    let mass = |s: usize| m[s].density() * 4.0 / 3.0 * std::f64::consts::PI * radius[s].powi(3);
    let mut tc = f64::INFINITY;
    for a in 0..2 {
        for b in 0..2 {
            let law = DampedHertz::from_pair(&m[a].pair(&m[b])).unwrap();
            let pair = PairProperties::new(mass(a), radius[a], mass(b), radius[b]);
            let t =
                ContactForce::<DVec3, granular_core::Spinless>::contact_time(&law, &pair, SPEED);
            tc = tc.min(t.unwrap());
        }
        let wall = DampedHertz::from_pair(&m[a].against_rigid()).unwrap();
        let pair = PairProperties::wall(mass(a), radius[a]);
        let t = ContactForce::<DVec3, granular_core::Spinless>::contact_time(&wall, &pair, SPEED);
        tc = tc.min(t.unwrap());
    }
    tc
}

fn particle(species: u16, x: DVec3, v: DVec3) -> ParticleInit<DVec3> {
    let r = if species == 0 { R_A } else { R_B };
    ParticleInit::new(x, r).velocity(v).material(species)
}

#[test]
fn mixed_pairs_rebound_with_the_restitution_of_their_materials() {
    let [a, b] = species();
    let dt = shortest_contact_time() / 50.0;
    // Three head-on pairs far apart in one scene (a mixture: the engine reads the law of
    // each contact from its table), each starting 0.1 mm apart, closing at SPEED.
    let gap = 1e-4;
    let pairs = [(0u16, 0u16, E_A), (0, 1, (E_A * E_B).sqrt()), (1, 1, E_B)];
    let mut builder = Scene::<DVec3>::builder().material(a).material(b);
    for (k, &(p, q, _)) in pairs.iter().enumerate() {
        let (rp, rq) = ([R_A, R_B][p as usize], [R_A, R_B][q as usize]);
        let y = 0.1 * k as f64;
        builder = builder
            .particle(particle(
                p,
                DVec3::new(-rp, y, 0.0),
                DVec3::new(0.5 * SPEED, 0.0, 0.0),
            ))
            .particle(particle(
                q,
                DVec3::new(rq + gap, y, 0.0),
                DVec3::new(-0.5 * SPEED, 0.0, 0.0),
            ));
    }
    let scene = builder.build().unwrap();
    let mut engine = SoftEngine::from_materials(scene, dt, DampedHertz::from_pair)
        .unwrap()
        .build()
        .unwrap();
    // Touching after gap/SPEED; every contact is over within 3 of the slowest contact times
    // (the slowest, B–B, is under 3× the fastest).
    engine.advance_to(gap / SPEED + 500.0 * dt).unwrap();
    let v = engine.scene().particles().velocities();
    for (k, &(p, q, expect)) in pairs.iter().enumerate() {
        let e = -(v[2 * k].x - v[2 * k + 1].x) / SPEED;
        eprintln!(
            "pair ({p}, {q}): e = {e:.6}, expected {expect:.6}, error {:.1e}",
            (e - expect).abs()
        );
        assert!(
            (e - expect).abs() < 1e-3,
            "pair ({p}, {q}): e = {e} vs {expect}"
        );
    }
}

#[test]
fn walls_give_the_restitution_of_their_material() {
    let [a, b] = species();
    let dt = shortest_contact_time() / 50.0;
    let gap = 1e-4;
    let height = 0.05;
    let scene = || {
        Scene::<DVec3>::builder()
            .material(a)
            .material(b)
            // A rigid floor and a ceiling of material B.
            .wall(SceneWall::new(Plane::new(DVec3::ZERO, DVec3::Z).unwrap()))
            .wall(
                SceneWall::new(Plane::new(DVec3::new(0.0, 0.0, height), -DVec3::Z).unwrap())
                    .material(1),
            )
            .particle(particle(
                0,
                DVec3::new(0.0, 0.0, R_A + gap),
                -DVec3::Z * SPEED,
            ))
            .particle(particle(
                1,
                DVec3::new(0.01, 0.0, R_B + gap),
                -DVec3::Z * SPEED,
            ))
            .particle(particle(
                0,
                DVec3::new(0.02, 0.0, height - R_A - gap),
                DVec3::Z * SPEED,
            ))
            .build()
            .unwrap()
    };
    let run = |own: bool| {
        let mut builder = SoftEngine::from_materials(scene(), dt, DampedHertz::from_pair).unwrap();
        if own {
            builder = builder.walls_of_particle_material();
        }
        let mut engine = builder.build().unwrap();
        engine.advance_to(gap / SPEED + 500.0 * dt).unwrap();
        engine
            .scene()
            .particles()
            .velocities()
            .iter()
            .map(|v| v.z.abs() / SPEED)
            .collect::<Vec<_>>()
    };
    let e = run(false);
    for (got, expect) in e.iter().zip([E_A, E_B, (E_A * E_B).sqrt()]) {
        eprintln!(
            "wall: e = {got:.6}, expected {expect:.6}, error {:.1e}",
            (got - expect).abs()
        );
        assert!((got - expect).abs() < 1e-3, "{e:?}");
    }
    // Stated at the call site, the walls take the particles' own material: the ceiling
    // gives A its own e.
    let own = run(true);
    assert!((own[2] - E_A).abs() < 1e-3, "{own:?}");
}

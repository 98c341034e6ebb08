//! The Verlet list finds exactly the touching pairs a brute-force minimum-image search finds:
//! polydisperse spheres (size ratio 5) in a box periodic on every axis, with and without
//! Lees–Edwards shear, while the list ages and is rebuilt; and in the smallest periodic box
//! the grid allows (three cells per axis, where a cell sees its neighbours on both sides
//! through different images), periodic on some axes only.

use glam::{DVec2, DVec3};
use granular_core::{Spinless, rng};
use granular_scene::wall::ParryVector;
use granular_scene::{Engine, Mass, ParticleInit, Scene};
use granular_soft::SoftEngine;
use granular_soft::law::{LinearSpringDashpot, LinearVariant};
use rand::RngExt;

fn brute_force<V: ParryVector>(e: &SoftEngine<V, Spinless, LinearSpringDashpot>) -> usize {
    let s = e.scene();
    let (x, r) = (s.particles().positions(), s.particles().radii());
    let mut n = 0;
    for i in 0..x.len() {
        for j in i + 1..x.len() {
            let d = s.boundaries().separation(x[i], x[j], e.time());
            if d.length_squared() <= (r[i] + r[j]).powi(2) {
                n += 1;
            }
        }
    }
    n
}

/// A box of `side` periodic on the axes `periodic` holding `count` spheres.
struct Case {
    side: f64,
    count: usize,
    periodic: [bool; 3],
    sheared: bool,
}

fn check<V: ParryVector>(case: &Case) -> (u64, usize) {
    let mut g = rng::stream(11, 0);
    let Case {
        side,
        count,
        periodic,
        sheared,
    } = *case;
    let inits: Vec<ParticleInit<V>> = (0..count)
        .map(|_| {
            let p = V::from_fn(|_| g.random::<f64>() * side);
            let v = V::from_fn(|_| g.random::<f64>() - 0.5);
            let a = 0.1 + 0.4 * g.random::<f64>();
            ParticleInit::new(p, a).velocity(v).mass(Mass::Given(1.0))
        })
        .collect();
    let mut b = Scene::<V>::builder()
        .domain(V::ZERO, V::splat(side))
        .periodic(periodic)
        .particles(inits);
    if sheared {
        b = b.lees_edwards(0.5, 0, 1);
    }
    let scene = b.build().unwrap();
    // A soft elastic spring: overlapping starts are allowed and the particles stay fast.
    let law = LinearSpringDashpot::new(1.0, 0.0, LinearVariant::Tensile).unwrap();
    let mut engine = SoftEngine::builder(scene, law, 0.01)
        .skin(0.3)
        .max_overlap(f64::INFINITY)
        .build()
        .unwrap();
    let mut most = 0;
    for k in 1..=20 {
        engine.advance_to(k as f64 * 0.37).unwrap();
        let found = engine.last_step().contacts;
        assert_eq!(found, brute_force(&engine), "step {}", engine.steps());
        most = most.max(found);
    }
    (engine.rebuilds(), most)
}

#[test]
fn verlet_list_matches_brute_force() {
    for sheared in [false, true] {
        let case = Case {
            side: 12.0,
            count: 400,
            periodic: [true; 3],
            sheared,
        };
        let (builds3, c3) = check::<DVec3>(&case);
        let (builds2, c2) = check::<DVec2>(&case);
        eprintln!(
            "neighbour search (Lees–Edwards {sheared}): 3D {c3} contacts, {builds3} builds; 2D {c2} contacts, {builds2} builds"
        );
        assert!(builds3 > 2 && builds2 > 2 && c3 > 0 && c2 > 0);
    }
}

#[test]
fn verlet_list_matches_brute_force_in_three_cells_per_axis() {
    // Cut-off 2 · 0.5 + 0.3 = 1.3: a box of side 4 holds three cells per periodic axis.
    for periodic in [[true; 3], [true, false, true]] {
        let case = Case {
            side: 4.0,
            count: 40,
            periodic,
            sheared: false,
        };
        let (builds3, c3) = check::<DVec3>(&case);
        let (builds2, c2) = check::<DVec2>(&case);
        assert!(builds3 > 2 && builds2 > 2 && c3 > 0 && c2 > 0, "{c3} {c2}");
    }
}

#[test]
fn crossing_the_sliding_boundary_shifts_the_velocity_for_every_integrator() {
    // A lone particle rising through the top of a Lees–Edwards box (γ̇ = 0.5, L_y = 12)
    // re-enters at the bottom with its flow velocity lowered by γ̇ L_y = 6 (the sliding-brick
    // rule), whatever the integrator.
    use granular_soft::{Gear5, Integrator, SymplecticEuler, VelocityVerlet};
    fn run<I: Integrator<DVec2, Spinless>>(integrator: I) -> DVec2 {
        let scene = Scene::<DVec2>::builder()
            .domain(DVec2::ZERO, DVec2::splat(12.0))
            .lees_edwards(0.5, 0, 1)
            .particle(ParticleInit::new(DVec2::new(6.0, 11.0), 0.5).velocity(DVec2::new(0.0, 1.0)))
            .build()
            .unwrap();
        let law = LinearSpringDashpot::new(1.0, 0.0, LinearVariant::Tensile).unwrap();
        let mut engine = SoftEngine::builder(scene, law, 0.01)
            .skin(0.3)
            .integrator(integrator)
            .build()
            .unwrap();
        engine.advance_to(3.0).unwrap();
        engine.scene().particles().velocities()[0]
    }
    for v in [
        run(VelocityVerlet::new()),
        run(SymplecticEuler),
        run(Gear5::new()),
    ] {
        assert!((v - DVec2::new(-6.0, 1.0)).length() < 1e-9, "{v:?}");
    }
}

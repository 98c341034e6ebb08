//! The contacts the engine reports: their forces add up to the forces the engine integrated,
//! particle by particle and in the scene's numbering after the engine has renumbered its
//! particles; and the contact virial of a compressed simple cubic lattice gives the
//! analytic pressure p = k ξ / a².

use glam::DVec3;
use granular_core::{Spinless, Spinning, rng};
use granular_scene::{Engine, Mass, ParticleInit, Scene};
use granular_soft::SoftEngine;
use granular_soft::law::{
    CundallStrack, Frictional, LinearSpringDashpot, LinearVariant, TangentialStiffness,
};
use rand::RngExt;

#[test]
fn contact_forces_add_up_to_the_particle_forces() {
    // 300 polydisperse spheres (radii 0.3–0.6) at random in a periodic box of side 8, some
    // overlapping, random velocities and spins: a frictional law without dashpots, whose
    // force depends on the positions and the stored tangential springs only.
    let mut g = rng::stream(5, 0);
    let side = 8.0;
    let inits: Vec<ParticleInit<DVec3>> = (0..300)
        .map(|_| {
            let p = DVec3::new(g.random(), g.random(), g.random()) * side;
            let v = DVec3::new(g.random(), g.random(), g.random()) - 0.5;
            let w = DVec3::new(g.random(), g.random(), g.random()) - 0.5;
            ParticleInit::new(p, 0.3 + 0.3 * g.random::<f64>())
                .velocity(v)
                .omega(w)
                .mass(Mass::Given(1.0))
        })
        .collect();
    let scene = Scene::<DVec3, Spinning>::builder()
        .domain(DVec3::ZERO, DVec3::splat(side))
        .periodic([true; 3])
        .particles(inits)
        .build()
        .unwrap();
    let law = Frictional::new(
        LinearSpringDashpot::new(100.0, 0.0, LinearVariant::Tensile).unwrap(),
        CundallStrack::new(TangentialStiffness::Constant(30.0), 0.4, 0.3).unwrap(),
    );
    let mut engine = SoftEngine::builder(scene, law, 2e-3)
        .skin(0.2)
        .max_overlap(f64::INFINITY)
        .build()
        .unwrap();
    engine.advance_to(1.0).unwrap();
    assert!(engine.rebuilds() > 1, "the list was rebuilt and renumbered");
    let contacts = engine.contacts();
    assert_eq!(contacts.len(), engine.last_step().contacts);
    let mut sums = vec![DVec3::ZERO; 300];
    let mut sliding = 0;
    for c in &contacts {
        sums[c.i] += c.force;
        sums[c.j] -= c.force;
        assert!(c.overlap >= 0.0 && c.normal.is_normalized());
        // Coulomb: |f_t| ≤ μ_s f_n.
        let tangential = c.force - c.normal * c.normal_force;
        assert!(tangential.length() <= 0.4 * c.normal_force.max(0.0) * (1.0 + 1e-12));
        if tangential.length() > 0.299 * c.normal_force {
            sliding += 1;
        }
    }
    let scale = contacts
        .iter()
        .map(|c| c.force.length())
        .fold(0.0, f64::max);
    let worst = sums
        .iter()
        .zip(engine.forces())
        .map(|(s, f)| (*s - *f).length())
        .fold(0.0, f64::max);
    eprintln!(
        "largest |Σ contacts − engine force| / largest contact force: {:.1e}",
        worst / scale
    );
    for (k, (sum, f)) in sums.iter().zip(engine.forces()).enumerate() {
        assert!(
            (*sum - *f).length() <= 1e-12 * scale,
            "particle {k}: contacts {sum} against the engine's {f}"
        );
    }
    eprintln!("{} contacts, {sliding} at the dynamic cap", contacts.len());
    assert!(contacts.len() > 50 && sliding > 0);
}

#[test]
fn virial_pressure_of_a_compressed_cubic_lattice() {
    // A simple cubic lattice of spheres of radius 1/2 at spacing a = 0.99 (overlap
    // ξ = 0.01) filling a periodic box: every particle has six contacts of force k ξ along
    // the lattice axes, so p = (1/3V) Σ branch · force = 3N a k ξ / (3 N a³) = k ξ / a².
    let (cells, a, k) = (6usize, 0.99, 1000.0);
    let side = cells as f64 * a;
    let mut inits = Vec::new();
    for x in 0..cells {
        for y in 0..cells {
            for z in 0..cells {
                let p = DVec3::new(x as f64, y as f64, z as f64) * a + 0.5 * a;
                inits.push(ParticleInit::new(p, 0.5).mass(Mass::Given(1.0)));
            }
        }
    }
    let n = inits.len();
    let scene = Scene::<DVec3, Spinless>::builder()
        .domain(DVec3::ZERO, DVec3::splat(side))
        .periodic([true; 3])
        .particles(inits)
        .build()
        .unwrap();
    let law = LinearSpringDashpot::new(k, 0.0, LinearVariant::Tensile).unwrap();
    let engine = SoftEngine::builder(scene, law, 1e-4)
        .skin(0.1)
        .build()
        .unwrap();
    let contacts = engine.contacts();
    assert_eq!(contacts.len(), 3 * n, "six contacts per particle");
    let virial: f64 = contacts.iter().map(|c| c.branch.dot(c.force)).sum();
    let pressure = virial / (3.0 * side.powi(3));
    let expected = k * (1.0 - a) / (a * a);
    eprintln!(
        "contact virial pressure {pressure}, analytic {expected}, relative error {:.1e}",
        pressure / expected - 1.0
    );
    assert!(
        (pressure / expected - 1.0).abs() < 1e-10,
        "{pressure} against {expected}"
    );
}

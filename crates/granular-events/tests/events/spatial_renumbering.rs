//! Renumbering the particles in cell order as they diffuse is invisible: the same
//! collisions, the same trajectories and the same particles, in the user's numbering, as a
//! run that keeps the user's order throughout (`spatial_order(false)`, where the internal
//! numbering is the user's, so no permutation can hide an error in the other).

use crate::common;

use glam::{DVec2, DVec3};
use granular_collision::PerfectSlip;
use granular_core::{Restitution, rng};
use granular_events::{EventDriven, EventKind};
use granular_scene::{Engine, Mass, ParryVector, ParticleInit, Scene};

/// Collisions as (time bits, lower, higher particle): the partners' roles swap when a
/// calendar breaks the tie of their shared event time the other way.
fn collision_log<V: ParryVector, Q: granular_events::EventCalendar>(
    engine: &mut EventDriven<V, granular_core::Spinless, PerfectSlip, Q>,
    until: f64,
) -> Vec<(u64, usize, usize)> {
    let mut log = Vec::new();
    while let Some(ev) = engine.step(until).unwrap() {
        if let EventKind::Collision { i, j } = ev.kind {
            log.push((ev.time.to_bits(), i.min(j), i.max(j)));
        }
    }
    engine.advance_to(until).unwrap();
    log
}

/// Positions and velocities of all particles, in the scene's (user) numbering, as bits.
fn kinematics<V: ParryVector>(scene: &Scene<V>) -> Vec<[u64; 2]> {
    let p = scene.particles();
    p.positions()
        .iter()
        .zip(p.velocities())
        .flat_map(|(x, v)| (0..V::DIM).map(|a| [x.get(a).to_bits(), v.get(a).to_bits()]))
        .collect()
}

#[test]
fn renumbered_elastic_gas_has_the_same_collisions_and_trajectories() {
    // 1000 spheres placed at random (the worst order), elastic, packing 0.30: renumbered
    // every 0.05 collisions per particle (≈ 80 renumberings) against never.
    let scene = common::periodic_gas::<DVec3>(1000, 0.30, 5);
    let n = scene.particles().len();
    let law = PerfectSlip::new(Restitution::ELASTIC);
    let mut plain = EventDriven::builder(scene.clone(), law)
        .spatial_order(false)
        .build()
        .unwrap();
    let mut sorted = EventDriven::builder(scene, law)
        .renumber_every(0.05)
        .build()
        .unwrap();
    // A tagged particle, sampled at user times in both runs.
    let tag = 417;
    let (mut path_plain, mut path_sorted) = (Vec::new(), Vec::new());
    let mut t = 0.0;
    let (mut log_plain, mut log_sorted) = (Vec::new(), Vec::new());
    for _ in 0..20 {
        t += 0.1;
        log_plain.extend(collision_log(&mut plain, t));
        log_sorted.extend(collision_log(&mut sorted, t));
        path_plain.push(plain.scene().particles().positions()[tag]);
        path_sorted.push(sorted.scene().particles().positions()[tag]);
    }
    // Four collisions per particle: long enough for every particle to move to other
    // cells and be renumbered many times.
    assert!(
        plain.totals().collisions as usize > 4 * n,
        "{}",
        plain.totals().collisions
    );
    assert_eq!(log_plain, log_sorted);
    assert_eq!(plain.totals().collisions, sorted.totals().collisions);
    assert_eq!(plain.totals().crossings, sorted.totals().crossings);
    assert_eq!(kinematics(plain.scene()), kinematics(sorted.scene()));
    // The pressure's virial and the kinetic energy are sums over the collisions in which the
    // calendar's tie-break decides which partner is "i": the same to roundoff.
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs();
    assert!(close(plain.totals().virial, sorted.totals().virial));
    assert!(close(plain.kinetic_energy(), sorted.kinetic_energy()));
    for u in 0..n {
        assert_eq!(
            plain.collisions_of(u),
            sorted.collisions_of(u),
            "particle {u}"
        );
    }
    // The tagged particle moved (it is not a fixed point of both runs) the same way.
    assert_eq!(path_plain, path_sorted);
    assert!((path_plain[19] - path_plain[0]).length() > 0.1);
}

#[test]
fn renumbered_polydisperse_gas_under_gravity_in_a_box_is_unchanged() {
    // Radii 0.3–0.5 (masses ∝ area) in a box under gravity, e = 0.9 with the TC model:
    // radii, masses, walls and collapse histories move with the renumbering.
    let (lo, hi) = (DVec2::ZERO, DVec2::new(30.0, 30.0));
    let mut r = rng::stream(12, 0);
    let inits: Vec<ParticleInit<DVec2>> = (0..400)
        .map(|k| {
            let c = DVec2::new(
                f64::from(k % 20) * 1.5 + 0.75,
                f64::from(k / 20) * 1.5 + 0.75,
            );
            let a = 0.3 + 0.2 * f64::from((k * 7919) % 13) / 12.0;
            ParticleInit::new(c, a).mass(Mass::Given(a * a))
        })
        .collect();
    let scene = common::disks_in_a_box(lo, hi, inits, &mut r);
    let law = PerfectSlip::new(Restitution::new(0.9).unwrap());
    let build = |order: bool| {
        EventDriven::builder(scene.clone(), law)
            .tc_model(1e-2)
            .spatial_order(order)
            .renumber_every(0.1)
            .build()
            .unwrap()
    };
    let (mut plain, mut sorted) = (build(false), build(true));
    let (log_plain, log_sorted) = (
        collision_log(&mut plain, 4.0),
        collision_log(&mut sorted, 4.0),
    );
    assert!(
        plain.totals().collisions > 2_000,
        "{}",
        plain.totals().collisions
    );
    assert!(plain.totals().wall_collisions > 100);
    assert_eq!(log_plain, log_sorted);
    assert_eq!(
        plain.totals().wall_collisions,
        sorted.totals().wall_collisions
    );
    let d = plain.totals().dissipated;
    assert!((d - sorted.totals().dissipated).abs() <= 1e-12 * d);
    assert_eq!(kinematics(plain.scene()), kinematics(sorted.scene()));
}

#[test]
fn invalid_renumbering_interval_is_rejected() {
    let scene = common::periodic_gas::<DVec3>(100, 0.2, 1);
    let law = PerfectSlip::new(Restitution::ELASTIC);
    for bad in [0.0, -1.0, f64::NAN, f64::NEG_INFINITY] {
        let err = EventDriven::builder(scene.clone(), law)
            .renumber_every(bad)
            .build()
            .unwrap_err();
        assert!(err.to_string().contains("renumberings"), "{err}");
    }
}

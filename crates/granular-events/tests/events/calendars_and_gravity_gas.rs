//! The two calendars give the same trajectories; an inelastic gas settling under gravity in
//! a box runs with a remedy, never leaves the box and only loses energy.

use crate::common;

use glam::{DVec2, DVec3};
use granular_collision::PerfectSlip;
use granular_core::{Restitution, rng};
use granular_events::{EventDriven, LazyHeap};
use granular_scene::{Engine, Scene, generate, observables};

#[test]
fn lazy_heap_and_tournament_tree_agree_bit_for_bit() {
    let scene = common::periodic_gas::<DVec3>(500, 0.25, 31);
    let law = PerfectSlip::new(Restitution::new(0.95).unwrap());
    let mut tree = EventDriven::builder(scene.clone(), law).build().unwrap();
    let mut heap = EventDriven::builder(scene, law)
        .calendar::<LazyHeap>()
        .build()
        .unwrap();
    tree.advance_to(5.0).unwrap();
    heap.advance_to(5.0).unwrap();
    assert!(tree.totals().collisions > 5_000);
    assert_eq!(tree.totals().collisions, heap.totals().collisions);
    let (a, b) = (tree.scene().particles(), heap.scene().particles());
    for (p, q) in a.positions().iter().zip(b.positions()) {
        assert_eq!(
            p.to_array().map(f64::to_bits),
            q.to_array().map(f64::to_bits)
        );
    }
}

#[test]
fn inelastic_gas_settles_in_a_box_under_gravity() {
    let (lo, hi) = (DVec2::ZERO, DVec2::new(40.0, 60.0));
    let mut r = rng::stream(41, 0);
    let inits = generate::random_packing(lo, hi, 0.5, 0.3, &mut r).unwrap();
    let scene = common::disks_in_a_box(lo, hi, inits, &mut r);
    let n = scene.particles().len();
    let energy = |s: &Scene<DVec2>| {
        let p = s.particles();
        observables::kinetic_energy(p) + (0..n).map(|i| p.mass(i) * p.positions()[i].y).sum::<f64>()
    };
    let e0 = energy(&scene);
    let law = PerfectSlip::new(Restitution::new(0.8).unwrap());
    // The TC model keeps the settling bed from collapsing (the default would stop with an
    // error once particles pile up on the floor).
    let mut engine = EventDriven::builder(scene, law)
        .tc_model(1e-2)
        .build()
        .unwrap();
    let mut previous = e0;
    for k in 1..=10 {
        engine.advance_to(f64::from(k)).unwrap();
        let e = energy(engine.scene());
        assert!(
            e <= previous * (1.0 + 1e-12),
            "energy grew from {previous} to {e}"
        );
        previous = e;
    }
    let p = engine.scene().particles();
    let inside = p
        .positions()
        .iter()
        .all(|x| x.min_element() >= 0.5 - 1e-9 && x.x <= 39.5 + 1e-9 && x.y <= 59.5 + 1e-9);
    eprintln!(
        "settling gas: N = {n}, {} collisions, energy {e0:.1} → {previous:.1}",
        engine.totals().all_collisions()
    );
    assert!(inside && previous < e0);
}

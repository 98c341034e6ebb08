//! Contact geometry of off-lattice aggregates: every particle touches its parent at centre
//! distance 2a(1 ± 1e−9), no two particles come closer than 2a(1 − 1e−9), substrate
//! contacts sit at height a(1 ± 1e−9), in 2D and 3D, about a seed or on a substrate, with
//! and without a minimum step, with sticking probability below one, and far from the origin.
//!
//! Overlaps are looked for with the core crate's `CellGrid`, independent of the growth's own
//! grids.

use glam::{DVec2, DVec3};
use granular_aggregation::{Cluster, Geometry, Growth, OffLattice, StepRule};
use granular_core::{CellGrid, Vector};

const TOL: f64 = 1e-9;

/// Largest relative deviation of a parent distance from 2a, and of a substrate contact's
/// height from a; panics on an overlap.
fn check<V: Vector>(cluster: &Cluster<V>) -> f64 {
    let a = cluster.particle_radius();
    let contact = 2.0 * a;
    let p = cluster.positions();
    let origin = cluster.origin();
    let mut worst = 0.0f64;
    for i in 0..p.len() {
        match cluster.parent(i) {
            Some(j) => {
                assert!(j < i, "parent {j} of {i} is not older");
                let d = match cluster.geometry() {
                    Geometry::Substrate { width } => periodic_distance(p[i], p[j], width),
                    Geometry::Radial => (p[i] - p[j]).length(),
                };
                worst = worst.max((d / contact - 1.0).abs());
            }
            None if i > 0 || matches!(cluster.geometry(), Geometry::Substrate { .. }) => {
                let h = p[i].get(V::DIM - 1) - origin.get(V::DIM - 1);
                worst = worst.max((h / a - 1.0).abs());
            }
            None => {}
        }
    }
    // No pair closer than 2a(1 − TOL).
    let rel: Vec<V> = p.iter().map(|&x| x - origin).collect();
    let (lo, hi, periodic) = match cluster.geometry() {
        Geometry::Radial => {
            let r = cluster.extent() + 4.0 * contact;
            (V::splat(-r), V::splat(r), [false; 3])
        }
        Geometry::Substrate { width } => {
            let top = cluster.extent() + 4.0 * contact;
            let mut hi = V::splat(width);
            hi.set(V::DIM - 1, top);
            let mut periodic = [true; 3];
            periodic[V::DIM - 1] = false;
            (V::ZERO, hi, periodic)
        }
    };
    let mut grid = CellGrid::new(lo, hi, contact, periodic).expect("grid");
    grid.rebuild(&rel);
    let limit = contact * (1.0 - TOL);
    let mut overlaps = 0;
    grid.for_each_pair_within(limit, &rel, |i, j, _, d2| {
        if d2 < limit * limit {
            overlaps += 1;
            eprintln!("overlap {i}–{j}: {}", d2.sqrt());
        }
    });
    assert_eq!(overlaps, 0, "{overlaps} pairs closer than 2a(1 − 1e−9)");
    worst
}

fn periodic_distance<V: Vector>(a: V, b: V, width: f64) -> f64 {
    let mut d = a - b;
    for axis in 0..V::DIM - 1 {
        d.set(axis, d.get(axis) - width * (d.get(axis) / width).round());
    }
    d.length()
}

fn report(label: &str, worst: f64) {
    eprintln!("{label}: largest relative contact error {worst:.2e}");
    assert!(
        worst < TOL,
        "{label}: contact error {worst:e} above {TOL:e}"
    );
}

#[test]
fn disc_aggregate_touches_exactly_2d() {
    let c = OffLattice::<DVec2>::new(20_000, 0.5)
        .unwrap()
        .seed(11)
        .grow()
        .unwrap();
    report("2D exact lune", check(&c));
}

#[test]
fn minimum_step_touches_exactly_2d() {
    let c = OffLattice::<DVec2>::new(10_000, 1.0)
        .unwrap()
        .step_rule(StepRule::Minimum(0.3))
        .unwrap()
        .seed(12)
        .grow()
        .unwrap();
    report("2D minimum step 0.3a", check(&c));
}

#[test]
fn sphere_aggregate_touches_exactly_3d() {
    let c = OffLattice::<DVec3>::new(8_000, 1.0)
        .unwrap()
        .seed(13)
        .grow()
        .unwrap();
    report("3D minimum step 0.1a", check(&c));
}

#[test]
fn partial_sticking_keeps_contacts_exact() {
    let c = OffLattice::<DVec2>::new(5_000, 1.0)
        .unwrap()
        .sticking(0.2)
        .unwrap()
        .seed(14)
        .grow()
        .unwrap();
    assert!(c.stats().rejected > 0);
    report("2D sticking 0.2", check(&c));
    let c = OffLattice::<DVec3>::new(3_000, 1.0)
        .unwrap()
        .sticking(0.3)
        .unwrap()
        .seed(15)
        .grow()
        .unwrap();
    report("3D sticking 0.3", check(&c));
}

#[test]
fn deposits_touch_exactly() {
    let c = OffLattice::<DVec2>::new(6_000, 1.0)
        .unwrap()
        .substrate(150.0)
        .unwrap()
        .seed(16)
        .grow()
        .unwrap();
    report("2D deposit", check(&c));
    let c = OffLattice::<DVec3>::new(4_000, 1.0)
        .unwrap()
        .substrate(40.0)
        .unwrap()
        .seed(17)
        .grow()
        .unwrap();
    report("3D deposit", check(&c));
}

#[test]
fn clusters_far_from_the_origin_touch_exactly() {
    // The seed 10⁴ radii from the origin, and a deposit whose particles lie up to 2·10⁴
    // radii from it: absolute coordinates of that size still resolve 2a to 1e−12.
    let origin = DVec2::new(1.0e4, -1.0e4);
    let far = OffLattice::<DVec2>::new(5_000, 1.0)
        .unwrap()
        .origin(origin)
        .unwrap()
        .seed(18)
        .grow()
        .unwrap();
    report("2D seed at 1e4 a", check(&far));
    let near = OffLattice::<DVec2>::new(5_000, 1.0)
        .unwrap()
        .seed(18)
        .grow()
        .unwrap();
    // Growth runs relative to the seed: the same cluster wherever it sits.
    for (a, b) in far.positions().iter().zip(near.positions()) {
        assert!((*a - origin - *b).length() < 1e-11);
    }
    let wide = OffLattice::<DVec2>::new(3_000, 1.0)
        .unwrap()
        .substrate(2.0e4)
        .unwrap()
        .origin(DVec2::new(-3.0e4, 5.0e3))
        .unwrap()
        .seed(19)
        .grow()
        .unwrap();
    report("2D deposit 2e4 a wide", check(&wide));
    let c3 = OffLattice::<DVec3>::new(2_000, 1.0)
        .unwrap()
        .origin(DVec3::new(1.0e4, 1.0e4, -1.0e4))
        .unwrap()
        .seed(20)
        .grow()
        .unwrap();
    report("3D seed at 1.7e4 a", check(&c3));
}

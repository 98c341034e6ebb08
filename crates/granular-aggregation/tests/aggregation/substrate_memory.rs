//! Deposits on wide substrates: the grids hold the deposit, not the width to the power d.
//! A thin deposit of a few hundred particles needs grids over the lateral period times the
//! deposit's height (a few fine cells), so its memory must not depend on how tall a cube
//! of the period would be; a period whose first layer of grids cannot fit is refused with
//! `TooLarge` before anything is allocated.

use glam::{DVec2, DVec3};
use granular_aggregation::{AggregationError, Growth, LatticeDla, OffLattice};

/// 64 MiB: the largest deposit below needs about 40 MiB of grids (a 2048² layer of the
/// 3D lattice's distance pyramid, 8 cells tall, and its finer layers); a cube of the
/// period needs from 150 MiB (width 1024) to 17 GiB.
const BUDGET: usize = 64 << 20;

fn check<V: granular_core::Vector>(label: &str, c: &granular_aggregation::Cluster<V>, n: usize) {
    let bytes = c.stats().memory_bytes;
    eprintln!(
        "{label}: {} particles, {:.1} MiB",
        c.len(),
        bytes as f64 / (1 << 20) as f64
    );
    assert_eq!(c.len(), n);
    assert!(bytes < BUDGET, "{label}: {bytes} bytes");
}

#[test]
fn wide_off_lattice_deposits_hold_only_their_height() {
    // Width 10⁶ in 2D used to allocate 17 GB; width 10⁴ in 3D about 1.6 GB.
    let c2 = OffLattice::<DVec2>::new(300, 1.0)
        .unwrap()
        .substrate(1.0e6)
        .unwrap()
        .seed(1)
        .grow()
        .unwrap();
    check("2D off-lattice, width 1e6", &c2, 300);
    let c3 = OffLattice::<DVec3>::new(300, 1.0)
        .unwrap()
        .substrate(1.0e4)
        .unwrap()
        .seed(2)
        .grow()
        .unwrap();
    check("3D off-lattice, width 1e4", &c3, 300);
}

#[test]
fn wide_lattice_deposits_hold_only_their_height() {
    // Power-of-two periods used to get as many pyramid levels as the period allows and a
    // box as tall as wide: width 1024 in 3D needed 150 MiB, 4096 about 9 GiB.
    for width in [1024, 4096] {
        let c = LatticeDla::<DVec3>::new(300)
            .unwrap()
            .substrate(width)
            .unwrap()
            .seed(3)
            .grow()
            .unwrap();
        check(&format!("3D lattice, width {width}"), &c, 300);
    }
    let c = LatticeDla::<DVec2>::new(300)
        .unwrap()
        .substrate(1 << 20)
        .unwrap()
        .seed(4)
        .grow()
        .unwrap();
    check("2D lattice, width 2^20", &c, 300);
}

#[test]
fn periods_whose_grids_cannot_fit_are_refused() {
    // One layer of 3D grids over a period of 10⁵ sites or 10⁷ radii takes tens of GB.
    let lattice = LatticeDla::<DVec3>::new(10)
        .unwrap()
        .substrate(100_000)
        .unwrap();
    let off = OffLattice::<DVec3>::new(10, 1.0)
        .unwrap()
        .substrate(1.0e7)
        .unwrap();
    for e in [lattice.grow().unwrap_err(), off.grow().unwrap_err()] {
        assert!(matches!(e, AggregationError::TooLarge { .. }), "{e}");
        let m = e.to_string();
        assert!(m.contains("bytes"), "{m}");
    }
    // Refusing leaves the model as it was: a narrow deposit with the same settings grows.
    let narrow = LatticeDla::<DVec3>::new(10).unwrap().substrate(64).unwrap();
    assert_eq!(narrow.grow().unwrap().len(), 10);
}

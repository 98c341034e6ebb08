//! The variants that share the growth loop: sticking probability below one (denser
//! clusters: walkers that bounce off explore deeper before they stick, so at a given size
//! the radius of gyration shrinks and the effective dimension grows — Meakin 1983),
//! noise reduction on the square lattice (counting m hits per site suppresses noise and
//! brings out the lattice's four-fold anisotropy), and deposition on a periodic substrate
//! (contacts with the substrate spread uniformly over the period; branches connect across
//! the periodic boundary). Differences are asserted at 5 combined standard errors of the
//! ensembles.

use crate::common;

use common::{geometric_counts, gyration_dimension, mean_se};
use glam::{DVec2, DVec3};
use granular_aggregation::{Geometry, Growth, LatticeDla, OffLattice, ensemble};

#[test]
fn low_sticking_probability_grows_denser_clusters() {
    let n = 4_000;
    let counts = geometric_counts(200, n);
    let stick = OffLattice::<DVec2>::new(n, 1.0).unwrap().seed(501);
    // A rebound of one radius makes the Robin length rebound·(1 − p)/p ≈ 19 radii, so the
    // compact regime reaches well into the fitted range.
    let bouncy = stick.clone().sticking(0.05).unwrap().rebound(1.0).unwrap();
    let a = ensemble(&stick, 12).unwrap();
    let b = ensemble(&bouncy, 12).unwrap();
    let rg = |cs: &[granular_aggregation::Cluster<DVec2>]| {
        mean_se(
            &cs.iter()
                .map(|c| c.radius_of_gyration())
                .collect::<Vec<_>>(),
        )
    };
    let ((ra, sa), (rb, sb)) = (rg(&a), rg(&b));
    let ((da, dsa), (db, dsb)) = (
        gyration_dimension(&a, &counts),
        gyration_dimension(&b, &counts),
    );
    eprintln!(
        "off-lattice, {n} particles: p = 1: R_g = {ra:.2} ± {sa:.2}, D = {da:.3} ± {dsa:.3}; \
         p = 0.05: R_g = {rb:.2} ± {sb:.2}, D = {db:.3} ± {dsb:.3}"
    );
    assert!(ra - rb > 5.0 * (sa * sa + sb * sb).sqrt());
    assert!(db - da > 5.0 * (dsa * dsa + dsb * dsb).sqrt());
    assert!(b.iter().all(|c| c.stats().rejected > 0));

    let lattice = LatticeDla::<DVec2>::new(n).unwrap().seed(502);
    let la = ensemble(&lattice, 12).unwrap();
    let lb = ensemble(&lattice.clone().sticking(0.05).unwrap(), 12).unwrap();
    let ((ra, sa), (rb, sb)) = (rg(&la), rg(&lb));
    eprintln!(
        "square lattice, {n} sites: p = 1: R_g = {ra:.2} ± {sa:.2}; p = 0.05: R_g = {rb:.2} ± {sb:.2}"
    );
    assert!(ra - rb > 5.0 * (sa * sa + sb * sb).sqrt());
}

#[test]
fn noise_reduction_brings_out_the_lattice_anisotropy() {
    let moment = |m: u32| {
        let model = LatticeDla::<DVec2>::new(4_000)
            .unwrap()
            .noise_reduction(m)
            .unwrap()
            .seed(503);
        let values: Vec<f64> = ensemble(&model, 8)
            .unwrap()
            .iter()
            .map(|c| {
                let p = c.positions();
                p[1..]
                    .iter()
                    .map(|x| (4.0 * x.y.atan2(x.x)).cos())
                    .sum::<f64>()
                    / (p.len() - 1) as f64
            })
            .collect();
        mean_se(&values)
    };
    let ((a1, s1), (a4, s4)) = (moment(1), moment(4));
    eprintln!("mass ⟨cos 4θ⟩: m = 1: {a1:.3} ± {s1:.3}; m = 4: {a4:.3} ± {s4:.3}");
    assert!(a4 - a1 > 5.0 * (s1 * s1 + s4 * s4).sqrt());
}

#[test]
fn deposits_cover_the_period_uniformly() {
    let width = 1000.0;
    let c = OffLattice::<DVec2>::new(6_000, 1.0)
        .unwrap()
        .substrate(width)
        .unwrap()
        .seed(504)
        .grow()
        .unwrap();
    assert_eq!(c.geometry(), Geometry::Substrate { width });
    let p = c.positions();
    // Substrate contacts in 10 bins: χ² below χ²₀.₉₉₉(9) = 27.88.
    let feet: Vec<f64> = (0..p.len())
        .filter(|&i| c.parent(i).is_none())
        .map(|i| p[i].x)
        .collect();
    let mut bins = [0.0f64; 10];
    for x in &feet {
        bins[((x / width * 10.0) as usize).min(9)] += 1.0;
    }
    let expect = feet.len() as f64 / 10.0;
    let chi2: f64 = bins.iter().map(|b| (b - expect).powi(2) / expect).sum();
    // Bonds across the periodic boundary.
    let across = (0..p.len())
        .filter_map(|i| c.parent(i).map(|j| (p[i].x - p[j].x).abs() > width / 2.0))
        .filter(|&x| x)
        .count();
    eprintln!(
        "2D deposit: {} substrate contacts, χ² = {chi2:.1}; {across} bonds across the boundary",
        feet.len()
    );
    assert!(feet.len() > 50 && chi2 < 27.88 && across > 0);
    assert!(
        p.iter()
            .all(|x| (0.0..width).contains(&x.x) && x.y >= 1.0 - 1e-12)
    );

    // 3D on a plane, and on the square lattice: same picture.
    let c3 = OffLattice::<DVec3>::new(3_000, 1.0)
        .unwrap()
        .substrate(60.0)
        .unwrap()
        .seed(505)
        .grow()
        .unwrap();
    let l2 = LatticeDla::<DVec2>::new(3_000)
        .unwrap()
        .substrate(128)
        .unwrap()
        .seed(506)
        .grow()
        .unwrap();
    let feet3 = (0..c3.len()).filter(|&i| c3.parent(i).is_none()).count();
    let feet_l = (0..l2.len()).filter(|&i| l2.parent(i).is_none()).count();
    eprintln!("3D deposit: {feet3} substrate contacts; lattice deposit: {feet_l}");
    assert!(feet3 > 20 && feet_l > 20);
    assert!(
        l2.positions()
            .iter()
            .all(|x| x.y >= 1.0 && (0.0..128.0).contains(&x.x))
    );
}

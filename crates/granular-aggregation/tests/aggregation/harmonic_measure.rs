//! The growth-probability (harmonic) measure of grown off-lattice clusters, sampled by
//! probe walkers of the growth loop, against two exact facts (docs/references.md §5):
//!
//! - Makarov's theorem: the harmonic measure of a planar boundary has information
//!   dimension D_1 = 1 exactly. Measured here from the entropy S = −Σ p_i ln p_i of the
//!   per-particle probabilities against ln R_g over cluster sizes (S ≈ D_1 ln(R_g/a) + c at
//!   the fixed resolution of one particle), with the test's own arithmetic, no
//!   granular-fractal code.
//! - Halsey's electrostatic scaling law for DLA: D_3 = D/2, from Σ p_i³ ~ (R_g/a)^(−2D_3)
//!   over the same clusters (estimated without bias from the counts).
//! - The measure is positive on every particle (a DLA tree encloses nothing), so its
//!   support is the whole cluster and has the cluster's D_0. A finite sample sees only the
//!   particles with measure above about 1/M, so the sampled support's box-counting D_0 must
//!   lie below the cluster's and rise towards it as the probes multiply.

use crate::common::{self, boxes};
use glam::{DVec2, DVec3};
use granular_aggregation::{AggregationError, Growth, OffLattice};

/// Unbiased estimate of Σ p_i³ from hit counts: E[h(h − 1)(h − 2)] = M(M − 1)(M − 2) p³.
fn third_moment(hits: &[u64]) -> f64 {
    let m = hits.iter().sum::<u64>() as f64;
    hits.iter()
        .map(|&h| {
            let h = h as f64;
            h * (h - 1.0) * (h - 2.0)
        })
        .sum::<f64>()
        / (m * (m - 1.0) * (m - 2.0))
}

/// Plug-in entropy −Σ p ln p of hit counts.
fn entropy(hits: &[u64]) -> f64 {
    let m = hits.iter().sum::<u64>() as f64;
    -hits
        .iter()
        .filter(|&&h| h > 0)
        .map(|&h| {
            let p = h as f64 / m;
            p * p.ln()
        })
        .sum::<f64>()
}

#[test]
fn information_dimension_of_the_harmonic_measure_is_one() {
    // Four clusters per size 500, 1000, 2000, 4000, 5·10⁴ probes each; D_1 per seed from the
    // least-squares slope of S on ln R_g. The ensemble mean must lie within three standard
    // errors (from the scatter between seeds) of 1, and the standard error must resolve it
    // to 0.04 at least (8 seeds of 500–4000 particles with 10⁵ probes gave 1.009 ± 0.015;
    // the sampling bias of the plug-in entropy, (K − 1)/2M, is below 10⁻³ here).
    let sizes = [500, 1_000, 2_000, 4_000];
    let probes = 50_000;
    let (mut d1, mut d3) = (Vec::new(), Vec::new());
    for seed in 0..4 {
        let (mut x, mut y, mut z) = (Vec::new(), Vec::new(), Vec::new());
        for n in sizes {
            let model = OffLattice::<DVec2>::new(n, 1.0).unwrap().seed(900 + seed);
            let cluster = model.grow().unwrap();
            let hits = model.harmonic_measure(&cluster, probes, seed).unwrap();
            assert_eq!(hits.len(), n);
            assert_eq!(hits.iter().sum::<u64>(), probes);
            x.push(cluster.radius_of_gyration().ln());
            y.push(entropy(&hits));
            z.push(third_moment(&hits).ln());
        }
        d1.push(common::slope(&x, &y));
        // Σ p³ ~ (R_g/a)^(−2 D_3).
        d3.push(-0.5 * common::slope(&x, &z));
    }
    let (d, se) = common::mean_se(&d1);
    let (e, se3) = common::mean_se(&d3);
    eprintln!(
        "harmonic measure, 4 seeds × 500–4000 particles: D_1 = {d:.4} ± {se:.4} (Makarov: 1); \
         D_3 = {e:.4} ± {se3:.4} (Halsey: D/2 = 0.855)"
    );
    assert!(se < 0.04, "D_1 = {d} ± {se}: too noisy to test");
    assert!((d - 1.0).abs() < 3.0 * se, "D_1 = {d} ± {se}");
    // Halsey's electrostatic scaling law τ(3) = 2D_3 = D, with D = 1.71 (docs/references.md §5):
    // the same three standard errors, the tips' large probabilities being well sampled.
    assert!(se3 < 0.08, "D_3 = {e} ± {se3}: too noisy to test");
    assert!((e - 0.855).abs() < 3.0 * se3, "D_3 = {e} ± {se3}");
}

#[test]
fn sampled_support_approaches_the_cluster() {
    // One cluster of 3000 discs; box sides 8 … R/4 radii (√2 apart), four grid offsets.
    let model = OffLattice::<DVec2>::new(3_000, 1.0).unwrap().seed(910);
    let cluster = model.grow().unwrap();
    let r = cluster.extent();
    let mut sides = Vec::new();
    let mut s = 8.0;
    while s <= r / 4.0 {
        sides.push(s);
        s *= 2f64.sqrt();
    }
    let all = vec![1.0; cluster.len()];
    let (d_cluster, _) = boxes::dimensions(cluster.positions(), &all, &sides);
    let support = |probes| {
        let hits = model.harmonic_measure(&cluster, probes, 3).unwrap();
        let w: Vec<f64> = hits.iter().map(|&h| h as f64).collect();
        boxes::dimensions(cluster.positions(), &w, &sides).0
    };
    let (few, many) = (support(5_000), support(80_000));
    eprintln!(
        "support D_0: {few:.4} (5·10³ probes), {many:.4} (8·10⁴ probes); cluster {d_cluster:.4}"
    );
    assert!(
        few < many && many <= d_cluster + 1e-9,
        "{few} {many} {d_cluster}"
    );
}

#[test]
fn probes_repeat_and_refuse_what_they_cannot_measure() {
    let model = OffLattice::<DVec3>::new(400, 1.0).unwrap().seed(920);
    let cluster = model.grow().unwrap();
    let a = model.harmonic_measure(&cluster, 2_000, 4).unwrap();
    assert_eq!(a, model.harmonic_measure(&cluster, 2_000, 4).unwrap());
    assert_ne!(a, model.harmonic_measure(&cluster, 2_000, 5).unwrap());
    // In 3D too the growing tips take the growth: the first half of the particles, the
    // screened core, gets less than half the probes (a uniform measure would give half).
    let core: u64 = a[..200].iter().sum();
    assert!(core < 1_000, "{core}");
    let other = OffLattice::<DVec3>::new(400, 0.5).unwrap();
    let e = other.harmonic_measure(&cluster, 10, 0).unwrap_err();
    assert!(matches!(e, AggregationError::Unsupported { .. }) && e.to_string().contains("radius"));
    assert!(
        model
            .harmonic_measure(&cluster, 0, 0)
            .unwrap_err()
            .to_string()
            .contains("probe")
    );
    let deposit = OffLattice::<DVec2>::new(50, 1.0)
        .unwrap()
        .substrate(100.0)
        .unwrap();
    let grown = deposit.grow().unwrap();
    assert!(
        deposit
            .harmonic_measure(&grown, 10, 0)
            .unwrap_err()
            .to_string()
            .contains("deposit")
    );
}

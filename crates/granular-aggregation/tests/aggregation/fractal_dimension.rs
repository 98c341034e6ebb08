//! Fractal dimension from the radius of gyration over growth order, R_g(N) ~ N^{1/D},
//! fitted per cluster and averaged over an ensemble; the quoted error is the standard
//! error from the scatter between clusters (docs/references.md §6).
//!
//! References (docs/references.md §5): 2D off-lattice DLA D = 1.71 ± 0.01 (Tolman & Meakin
//! 1.715 ± 0.004), 3D ≈ 2.50, the square lattice 1.71 while small, Eden growth 2, the
//! dielectric breakdown model from 2 (η = 0) through 1.7 (η = 1) towards 1 (η ≥ 4).
//! Tolerances are the required accuracy of each model; sizes chosen so that the standard error is at most a
//! third of the tolerance.

use crate::common;

use common::{geometric_counts, gyration_dimension};
use glam::{DVec2, DVec3};
use granular_aggregation::{DielectricBreakdown, LatticeDla, OffLattice, ensemble};

#[test]
fn off_lattice_dla_2d_has_dimension_1_71() {
    let model = OffLattice::<DVec2>::new(20_000, 1.0).unwrap().seed(301);
    let clusters = ensemble(&model, 24).unwrap();
    let (d, se) = gyration_dimension(&clusters, &geometric_counts(100, 20_000));
    eprintln!("2D off-lattice DLA, 24 × 2·10⁴: D = {d:.4} ± {se:.4} (reference 1.71 ± 0.03)");
    assert!(se < 0.01);
    assert!((d - 1.71).abs() < 0.03, "D = {d} ± {se}");
}

#[test]
fn off_lattice_dla_3d_has_dimension_2_50() {
    let model = OffLattice::<DVec3>::new(12_000, 1.0).unwrap().seed(302);
    let clusters = ensemble(&model, 40).unwrap();
    let (d, se) = gyration_dimension(&clusters, &geometric_counts(300, 12_000));
    eprintln!("3D off-lattice DLA, 40 × 1.2·10⁴: D = {d:.4} ± {se:.4} (reference 2.50 ± 0.06)");
    assert!(se < 0.025);
    assert!((d - 2.50).abs() < 0.06, "D = {d} ± {se}");
}

#[test]
fn square_lattice_dla_has_dimension_1_71() {
    let model = LatticeDla::<DVec2>::new(10_000).unwrap().seed(303);
    let clusters = ensemble(&model, 20).unwrap();
    let (d, se) = gyration_dimension(&clusters, &geometric_counts(100, 10_000));
    eprintln!("square-lattice DLA, 20 × 10⁴: D = {d:.4} ± {se:.4} (reference 1.71 ± 0.05)");
    assert!(se < 0.017);
    assert!((d - 1.71).abs() < 0.05, "D = {d} ± {se}");
}

#[test]
fn dielectric_breakdown_dimension_falls_with_eta() {
    // η = 0 is Eden growth: compact, D = 2, approached from above as the rough surface
    // of the young cluster smooths out (local slope 2.12 near N = 500, 2.02 near 2·10⁴),
    // hence the fit over 5·10³ … 5·10⁴ sites.
    let eden = ensemble(&DielectricBreakdown::new(50_000, 0.0).unwrap().seed(304), 6).unwrap();
    let (d0, se0) = gyration_dimension(&eden, &geometric_counts(5_000, 50_000));
    // η = 2 grows sparser than DLA (D ≈ 1.4 in the literature). Small clusters look
    // denser (D over 25 … 250 sites ≈ 1.49, over 50 … 500 ≈ 1.46, means of five seeds),
    // but a 500-site cluster costs about five times a 250-site one (4–6 s against 1 s): twelve
    // 250-site clusters resolve the gap to 1.71 by more standard errors (4.5 to 13 over
    // five seeds, against 2.7 to 13 for four 500-site clusters) at half the cost.
    let sparse = ensemble(&DielectricBreakdown::new(250, 2.0).unwrap().seed(305), 12).unwrap();
    let (d2, se2) = gyration_dimension(&sparse, &geometric_counts(25, 250));
    eprintln!(
        "dielectric breakdown: η = 0 (6 × 5·10⁴ sites) D = {d0:.3} ± {se0:.3}; \
         η = 2 (12 × 250 sites) D = {d2:.3} ± {se2:.3}"
    );
    assert!((d0 - 2.0).abs() < 0.05, "Eden D = {d0}");
    // Clearly below DLA's 1.71: by more than three standard errors.
    assert!(
        d2 + 3.0 * se2 < 1.71,
        "η = 2 must grow sparser than DLA: D = {d2} ± {se2}"
    );
}

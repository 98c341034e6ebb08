//! Bad input is refused with an error that names the bad value: n = 0, radius ≤ 0, p outside
//! (0, 1], η < 0, lattices too small for the asked size, impossible substrates, and rule
//! combinations that do not exist.

use glam::{DVec2, DVec3};
use granular_aggregation::{
    AggregationError, DielectricBreakdown, Growth, LatticeDla, Launch, OffLattice, StepRule,
};

fn message<T: std::fmt::Debug>(r: Result<T, AggregationError>) -> String {
    r.expect_err("expected an error").to_string()
}

#[test]
fn counts_and_radii_are_checked() {
    assert!(message(OffLattice::<DVec2>::new(0, 1.0)).contains("particles"));
    assert!(message(LatticeDla::<DVec3>::new(0)).contains("particles"));
    assert!(message(DielectricBreakdown::new(0, 1.0)).contains("particles"));
    for r in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let m = message(OffLattice::<DVec3>::new(10, r));
        assert!(m.contains("radius"), "{m}");
    }
    assert!(message(OffLattice::<DVec2>::new(10, -2.5)).contains("-2.5"));
    assert!(
        message(
            OffLattice::<DVec2>::new(10, 1.0)
                .unwrap()
                .origin(DVec2::new(f64::NAN, 0.0))
        )
        .contains("origin")
    );
}

#[test]
fn sticking_probability_must_lie_in_0_1() {
    for p in [0.0, -0.1, 1.5, f64::NAN] {
        let m = message(OffLattice::<DVec2>::new(10, 1.0).unwrap().sticking(p));
        assert!(
            m.contains("sticking probability") && m.contains("(0, 1]"),
            "{m}"
        );
        assert!(LatticeDla::<DVec2>::new(10).unwrap().sticking(p).is_err());
    }
    assert!(message(OffLattice::<DVec2>::new(10, 1.0).unwrap().sticking(1.5)).contains("1.5"));
    assert!(
        OffLattice::<DVec2>::new(10, 1.0)
            .unwrap()
            .sticking(1.0)
            .is_ok()
    );
    assert!(message(OffLattice::<DVec2>::new(10, 1.0).unwrap().rebound(3.0)).contains("rebound"));
    assert!(message(LatticeDla::<DVec2>::new(10).unwrap().noise_reduction(0)).contains("noise"));
}

#[test]
fn eta_and_solver_tolerance_are_checked() {
    let m = message(DielectricBreakdown::new(10, -0.5));
    assert!(m.contains("eta") && m.contains("-0.5"), "{m}");
    assert!(DielectricBreakdown::new(10, f64::NAN).is_err());
    assert!(DielectricBreakdown::new(10, 0.0).is_ok());
    assert!(
        DielectricBreakdown::new(10, 1.0)
            .unwrap()
            .tolerance(0.5)
            .is_err()
    );
    assert!(
        DielectricBreakdown::new(10, 1.0)
            .unwrap()
            .tolerance(-1e-6)
            .is_err()
    );
    for ratio in [1.0, 20.0, f64::NAN] {
        let m = message(
            DielectricBreakdown::new(10, 1.0)
                .unwrap()
                .outer_ratio(ratio),
        );
        assert!(m.contains("outer-circle ratio"), "{m}");
    }
}

#[test]
fn lattices_too_small_are_refused() {
    // 10⁴ sites cannot fit within half of a radius-30 circle (≈ 707 sites).
    let m = message(
        DielectricBreakdown::new(10_000, 1.0)
            .unwrap()
            .lattice_radius(30),
    );
    assert!(m.contains("lattice too small") && m.contains("30"), "{m}");
    // A radius that admits the count at the start but not the grown aggregate: η = 4 grows
    // thin fingers that reach the outer circle long before it holds 600 sites.
    let r = DielectricBreakdown::new(600, 4.0)
        .unwrap()
        .lattice_radius(40)
        .unwrap()
        .seed(1)
        .grow();
    let m = message(r);
    assert!(m.contains("reached the outer circle"), "{m}");
}

#[test]
fn impossible_substrates_are_refused() {
    // Narrower than three fine cells of 4 radii.
    let m = message(OffLattice::<DVec2>::new(10, 1.0).unwrap().substrate(10.0));
    assert!(
        m.contains("impossible substrate") && m.contains("10"),
        "{m}"
    );
    assert!(
        OffLattice::<DVec2>::new(10, 1.0)
            .unwrap()
            .substrate(f64::NAN)
            .is_err()
    );
    assert!(
        OffLattice::<DVec2>::new(10, 1.0)
            .unwrap()
            .substrate(-5.0)
            .is_err()
    );
    assert!(message(LatticeDla::<DVec2>::new(10).unwrap().substrate(3)).contains("3 sites"));
    // A kill ring has no meaning over a substrate.
    let killed = OffLattice::<DVec2>::new(10, 1.0)
        .unwrap()
        .launch(Launch::KillRing { factor: 2.0 })
        .unwrap();
    assert!(message(killed.substrate(100.0)).contains("kill ring"));
    let deposit = LatticeDla::<DVec2>::new(10).unwrap().substrate(16).unwrap();
    assert!(message(deposit.launch(Launch::KillRing { factor: 2.0 })).contains("kill ring"));
}

#[test]
fn rules_that_do_not_exist_are_refused() {
    let m = message(
        OffLattice::<DVec3>::new(10, 1.0)
            .unwrap()
            .step_rule(StepRule::Exact),
    );
    assert!(m.contains("not supported") && m.contains("3D"), "{m}");
    assert!(
        OffLattice::<DVec2>::new(10, 1.0)
            .unwrap()
            .step_rule(StepRule::Exact)
            .is_ok()
    );
    for eps in [0.0, -0.1, 2.5, f64::NAN] {
        let m = message(
            OffLattice::<DVec2>::new(10, 1.0)
                .unwrap()
                .step_rule(StepRule::Minimum(eps)),
        );
        assert!(m.contains("minimum step"), "{m}");
    }
    for factor in [1.0, 0.5, f64::INFINITY] {
        let m = message(
            OffLattice::<DVec2>::new(10, 1.0)
                .unwrap()
                .launch(Launch::KillRing { factor }),
        );
        assert!(m.contains("kill-ring factor"), "{m}");
    }
}

#[test]
fn laplace_solves_that_do_not_converge_are_errors() {
    // A tolerance far below roundoff cannot be met: the growth must say so (naming the
    // residual reached), not go on with an unconverged field.
    let r = DielectricBreakdown::new(30, 1.0)
        .unwrap()
        .tolerance(1e-30)
        .unwrap()
        .seed(7)
        .grow();
    let e = r.expect_err("an unconverged solve must be an error");
    assert!(matches!(e, AggregationError::NotConverged { .. }), "{e}");
    let m = e.to_string();
    assert!(m.contains("residual") && m.contains("1e-30"), "{m}");
}

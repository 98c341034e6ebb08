//! Linear spring–dashpot collisions against the analytic e_n and t_c (docs/references.md §3):
//! tensile e = exp(−πζ/√(1−ζ²)), t_c = π/(ω₀√(1−ζ²)); clipped from the closed-form
//! force-free end of contact.

use glam::DVec3;
use granular_core::Spinless;
use granular_soft::law::{LinearSpringDashpot, LinearVariant};
use granular_soft::timestep::simulate_collision;
use granular_soft::{Gear5, SymplecticEuler, VelocityVerlet};

const MASS: f64 = 2.0;
const RADIUS: f64 = 0.5;
const SPEED: f64 = 1.0;
const TC: f64 = 0.01;

fn law(e: f64, variant: LinearVariant) -> LinearSpringDashpot {
    // Effective mass of two equal particles: m/2. The design overlap is small: v t_c/π ≈ 0.3 %.
    LinearSpringDashpot::from_restitution(e, TC, 0.5 * MASS, variant).unwrap()
}

#[test]
fn restitution_and_contact_time_at_dt_tc_over_50() {
    for variant in [LinearVariant::Tensile, LinearVariant::Clipped] {
        for e in [0.1, 0.5, 0.9] {
            let l = law(e, variant);
            let (e_exact, tc_exact) = (
                l.restitution(0.5 * MASS).unwrap(),
                l.collision_time(0.5 * MASS).unwrap(),
            );
            let got = simulate_collision::<DVec3, _, Spinless, _>(
                l,
                VelocityVerlet::new(),
                MASS,
                RADIUS,
                SPEED,
                tc_exact / 50.0,
            )
            .unwrap();
            let de = (got.restitution - e_exact).abs();
            let dtc = (got.contact_time - tc_exact).abs() / tc_exact;
            eprintln!(
                "linear {variant:?} e = {e}: e_sim = {:.6} (|Δe| = {de:.2e}), t_c error {dtc:.2e}",
                got.restitution
            );
            assert!(
                de < 1e-3,
                "{variant:?} e = {e}: {} vs {e_exact}",
                got.restitution
            );
            assert!(
                dtc < 1e-3,
                "{variant:?} e = {e}: t_c {} vs {tc_exact}",
                got.contact_time
            );
        }
    }
}

#[test]
fn other_integrators_converge_to_the_same_values() {
    // Symplectic Euler is first order, Gear fifth order in smooth regions; both approach the
    // analytic values as dt shrinks (here at t_c/200 within 1 %).
    for variant in [LinearVariant::Tensile, LinearVariant::Clipped] {
        let l = law(0.5, variant);
        let e_exact = l.restitution(0.5 * MASS).unwrap();
        let tc = l.collision_time(0.5 * MASS).unwrap();
        let se = simulate_collision::<DVec3, _, Spinless, _>(
            l,
            SymplecticEuler,
            MASS,
            RADIUS,
            SPEED,
            tc / 200.0,
        )
        .unwrap();
        let gear = simulate_collision::<DVec3, _, Spinless, _>(
            l,
            Gear5::new(),
            MASS,
            RADIUS,
            SPEED,
            tc / 200.0,
        )
        .unwrap();
        for (name, got) in [("symplectic Euler", se), ("Gear", gear)] {
            let de = (got.restitution - e_exact).abs() / e_exact;
            let dtc = (got.contact_time - tc).abs() / tc;
            eprintln!(
                "{name} {variant:?} e = 0.5 at t_c/200: Δe/e = {de:.2e}, Δt_c/t_c = {dtc:.2e}"
            );
            assert!(de < 1e-2 && dtc < 1e-2, "{name} {variant:?}: {got:?}");
        }
    }
}

#[test]
fn step_for_a_target_error() {
    // The helper's step meets the target against the fine reference, and the first-order
    // scheme needs a smaller step than the second-order one for the same target.
    use granular_soft::timestep::step_for_error;
    let l = law(0.5, LinearVariant::Tensile);
    let target = 1e-3;
    let (dt_vv, de, dtc) = step_for_error::<DVec3, _, Spinless, _>(
        &l,
        &VelocityVerlet::new(),
        MASS,
        RADIUS,
        SPEED,
        target,
    )
    .unwrap();
    let (dt_se, ..) =
        step_for_error::<DVec3, _, Spinless, _>(&l, &SymplecticEuler, MASS, RADIUS, SPEED, target)
            .unwrap();
    eprintln!(
        "step for 1e-3: velocity Verlet t_c/{:.0} (errors {de:.1e}, {dtc:.1e}), symplectic Euler t_c/{:.0}",
        TC / dt_vv,
        TC / dt_se
    );
    assert!(de < target && dtc < target);
    assert!(dt_vv <= TC / 5.0 && dt_se < dt_vv);
}

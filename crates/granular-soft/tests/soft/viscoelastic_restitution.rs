//! Velocity-dependent restitution of viscoelastic (Hertz–Kuwabara–Kono) spheres: simulated
//! e(v) against the series 1 − C₁ κ + C₂ κ² (κ = β v^{1/5}, docs/references.md §1) at small
//! dissipation, within 10⁻³.

use glam::DVec3;
use granular_core::Spinless;
use granular_soft::law::{HertzKuwabaraKono, PairProperties, viscoelastic_restitution_series};
use granular_soft::timestep::simulate_collision;
use granular_soft::{ContactForce, VelocityVerlet};

#[test]
fn restitution_falls_with_speed_as_the_series() {
    // Steel-like spheres, R = 1 mm, E* = 100 GPa, τ_d chosen so κ ≈ 0.05 at 1 m/s.
    let (mass, radius) = (7800.0 * 4.0 / 3.0 * core::f64::consts::PI * 1e-9, 1e-3);
    let pair = PairProperties::new(mass, radius, mass, radius);
    let probe = HertzKuwabaraKono::new(100e9, 1.0).unwrap();
    let tau = 0.05 / probe.dissipation(&pair, 1.0);
    let law = HertzKuwabaraKono::new(100e9, tau).unwrap();
    let mut last = 1.0;
    for v in [0.01, 0.1, 1.0, 3.0, 10.0] {
        let kappa = law.dissipation(&pair, v);
        let tc = <HertzKuwabaraKono as ContactForce<DVec3, Spinless>>::contact_time(&law, &pair, v)
            .unwrap();
        let got = simulate_collision::<DVec3, _, Spinless, _>(
            law,
            VelocityVerlet::new(),
            mass,
            radius,
            v,
            tc / 200.0,
        )
        .unwrap();
        let series = viscoelastic_restitution_series(kappa);
        eprintln!(
            "viscoelastic v = {v}: κ = {kappa:.4}, e_sim = {:.5}, series {series:.5}, diff {:.1e}",
            got.restitution,
            got.restitution - series
        );
        assert!((got.restitution - series).abs() < 1e-3, "v = {v}");
        assert!(got.restitution < last, "e must fall with speed");
        last = got.restitution;
    }
}

//! A tangential spring whose contact normal turns without slip (a rolling contact, or a pair
//! turning together) keeps its length: the stored force is turned into each new tangent
//! plane and rescaled to its former length. Checked over full rotations of the normal at
//! the step sizes of a slowly rolling contact (turns of 10⁻⁴–10⁻³ rad per step), where a
//! rescale skipped for small turns would lose ≈ π δθ of the force per rotation.

use glam::DVec3;
use granular_core::Spinning;
use granular_soft::law::{
    ContactForce, CundallStrack, Frictional, Kinematics, LinearSpringDashpot, LinearVariant,
    PairProperties, TangentialHistory, TangentialStiffness,
};

#[test]
fn the_spring_keeps_its_length_through_full_rotations() {
    let normal = LinearSpringDashpot::new(1e3, 0.0, LinearVariant::Tensile).unwrap();
    let tangential = CundallStrack::new(TangentialStiffness::Constant(300.0), 1.0, 1.0).unwrap();
    let law = Frictional::new(normal, tangential);
    for steps in [6_283usize, 20_000, 62_832] {
        let turn = core::f64::consts::TAU / steps as f64;
        // Spring 0.3 along y, normal along z, turning about x: the spring stays tangent and
        // turns with it (far below the Coulomb cap μ k ξ = 1).
        let mut h = TangentialHistory {
            spring: DVec3::new(0.0, 0.3, 0.0),
            sliding: false,
        };
        for k in 1..=steps {
            let a = turn * k as f64;
            let c = Kinematics {
                normal: DVec3::new(0.0, -a.sin(), a.cos()),
                overlap: 1e-3,
                rate: 0.0,
                tangential_velocity: DVec3::ZERO,
                relative_spin: DVec3::ZERO,
                pair: PairProperties::new(1.0, 0.5, 1.0, 0.5),
            };
            let _ = <_ as ContactForce<DVec3, Spinning>>::force(&law, &c, &mut h, 1e-4);
        }
        // Roundoff: one rescale per step moves the length by ~1e-16, a random walk of
        // √steps such moves (≈ 2.5e-14 at 62 832 steps); 1e-12 is the bar per rotation.
        let loss = 1.0 - h.spring.length() / 0.3;
        eprintln!("{steps} steps per rotation: relative change of the spring {loss:.2e}");
        assert!(loss.abs() < 1e-12, "{steps} steps: {loss:e}");
        // And it is back where it started, along y.
        assert!(
            (h.spring - DVec3::new(0.0, 0.3, 0.0)).length() < 1e-9,
            "{:?}",
            h.spring
        );
    }
}

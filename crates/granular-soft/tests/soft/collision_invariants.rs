//! Property test (64 cases): any frictional two-sphere collision — random sizes, spins,
//! oblique approach, e ∈ [0.1, 1], μ ∈ [0, 1) — conserves linear momentum and never gains
//! kinetic plus rotational energy.

use glam::DVec3;
use granular_soft::VelocityVerlet;
use granular_soft::impact::{ImpactBody, sphere_impact};
use granular_soft::law::{
    CundallStrack, Frictional, LinearSpringDashpot, LinearVariant, PairProperties,
    TangentialStiffness,
};
use proptest::prelude::*;

fn energy(b: &ImpactBody, v: DVec3, w: DVec3) -> f64 {
    0.5 * b.mass * v.length_squared()
        + 0.5 * 0.4 * b.mass * b.radius * b.radius * w.length_squared()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn momentum_conserved_energy_never_gained(
        e in 0.1f64..=1.0,
        mu in 0.0f64..1.0,
        ratio in 0.3f64..3.0,
        vx in -2.0f64..2.0,
        vy in -2.0f64..2.0,
        vn in 0.2f64..2.0,
        wa in prop::array::uniform3(-20.0f64..20.0),
        wb in prop::array::uniform3(-20.0f64..20.0),
    ) {
        let a = ImpactBody::sphere(0.1, 1000.0).velocity(DVec3::new(vx, vy, -vn)).omega(DVec3::from_array(wa));
        let b = ImpactBody::sphere(0.1 * ratio, 1000.0).omega(DVec3::from_array(wb));
        let pair = PairProperties::new(a.mass, a.radius, b.mass, b.radius);
        let normal = LinearSpringDashpot::from_restitution(e, 1e-3, pair.effective_mass, LinearVariant::Clipped).unwrap();
        let kt = 2.0 / 7.0 * normal.stiffness();
        let law = Frictional::new(normal, CundallStrack::new(TangentialStiffness::Constant(kt), mu, mu).unwrap());
        let got = sphere_impact(law, VelocityVerlet::new(), a, b, 100.0).unwrap();
        let p0 = a.velocity * a.mass + b.velocity * b.mass;
        let p1 = got.velocity[0] * a.mass + got.velocity[1] * b.mass;
        prop_assert!((p1 - p0).length() <= 1e-9 * a.mass * (a.velocity.length() + 1.0));
        let e0 = energy(&a, a.velocity, a.omega) + energy(&b, b.velocity, b.omega);
        let e1 = energy(&a, got.velocity[0], got.omega[0]) + energy(&b, got.velocity[1], got.omega[1]);
        prop_assert!(e1 <= e0 * (1.0 + 1e-6), "energy {e0} -> {e1}");
    }
}

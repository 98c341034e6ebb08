//! One frictional impact between two spinning bodies, solved by the contact engine, against
//! the binary Coulomb collision law of granular-collision.
//!
//! Reference: for a single contact the Moreau–Jean step with e and μ is Walton's Coulomb law
//! with sticking tangential restitution β₀ = 0 (the contact point stops sliding if the cone
//! allows, else slides with |J_t| = μ J_n) — an independent implementation in
//! granular-collision. Without gravity the two must agree to roundoff, in 2D and 3D.

use granular_collision::{Body, CollisionLaw, Coulomb};
use granular_contact::{ContactDynamics, NewtonCoulomb, Settings};
use granular_core::glam::{DVec2, DVec3};
use granular_core::{
    Friction, InertiaFactor, Restitution, Spinning, TangentialRestitution, UnitVector,
};
use granular_scene::{Engine, Mass, ParticleInit, Scene};

fn law(e: f64, mu: f64) -> Coulomb {
    Coulomb::new(
        Restitution::new(e).unwrap(),
        Friction::new(mu).unwrap(),
        TangentialRestitution::new(0.0).unwrap(),
    )
}

#[test]
fn agrees_with_walton_coulomb_in_2d() {
    for (e, mu, vt, w) in [
        (0.0, 0.3, 0.8, 5.0),
        (0.5, 0.1, 2.0, -3.0),
        (1.0, 1.0, 0.3, 0.0),
    ] {
        // Body j (index 0) at rest at the origin, body i (index 1) approaching from +x.
        let (ai, aj, mi, mj) = (0.4, 0.6, 1.5, 2.5);
        let qi = InertiaFactor::new(0.5).unwrap();
        let vi = DVec2::new(-1.0, vt);
        let scene = Scene::<DVec2, Spinning>::builder()
            .particle(ParticleInit::new(DVec2::ZERO, aj).mass(Mass::Given(mj)))
            .particle(
                ParticleInit::new(DVec2::new(ai + aj, 0.0), ai)
                    .mass(Mass::Given(mi))
                    .inertia(qi)
                    .velocity(vi)
                    .omega(w),
            )
            .build()
            .unwrap();
        let settings = Settings::new(1e-3).tolerance(1e-14);
        let mut engine =
            ContactDynamics::builder(scene, NewtonCoulomb::constant(e, mu).unwrap(), settings)
                .build()
                .unwrap();
        engine.step().unwrap();
        let p = engine.scene().particles();
        let mut bi = Body::spinning(mi, ai, qi, vi, w).unwrap();
        let mut bj = Body::spinning(mj, aj, InertiaFactor::SOLID_DISK, DVec2::ZERO, 0.0).unwrap();
        law(e, mu)
            .resolve(&mut bi, &mut bj, UnitVector::new("n", DVec2::X).unwrap())
            .unwrap();
        let err = (p.velocities()[1] - bi.velocity).length()
            + (p.velocities()[0] - bj.velocity).length()
            + (p.omega(1) - bi.omega).abs()
            + (p.omega(0) - bj.omega).abs();
        eprintln!(
            "single impact 2D e = {e}, μ = {mu}: engine vs Walton–Coulomb, summed velocity error {err:.2e}"
        );
        assert!(err < 1e-12, "{err}");
        assert!(
            (p.velocities()[1] - vi).length() > 0.1,
            "the impact happened"
        );
    }
}

#[test]
fn agrees_with_walton_coulomb_in_3d() {
    let (e, mu) = (0.3, 0.4);
    let (a, m) = (0.5, 1.0);
    let vi = DVec3::new(-1.0, 0.4, -0.7);
    let wi = DVec3::new(1.0, -2.0, 3.0);
    let scene = Scene::<DVec3, Spinning>::builder()
        .particle(ParticleInit::new(DVec3::ZERO, a).mass(Mass::Given(m)))
        .particle(
            ParticleInit::new(DVec3::new(2.0 * a, 0.0, 0.0), a)
                .mass(Mass::Given(m))
                .velocity(vi)
                .omega(wi),
        )
        .build()
        .unwrap();
    let mut engine = ContactDynamics::builder(
        scene,
        NewtonCoulomb::constant(e, mu).unwrap(),
        Settings::new(1e-3).tolerance(1e-14),
    )
    .build()
    .unwrap();
    engine.step().unwrap();
    let p = engine.scene().particles();
    let mut bi = Body::spinning(m, a, InertiaFactor::SOLID_SPHERE, vi, wi).unwrap();
    let mut bj =
        Body::spinning(m, a, InertiaFactor::SOLID_SPHERE, DVec3::ZERO, DVec3::ZERO).unwrap();
    law(e, mu)
        .resolve(&mut bi, &mut bj, UnitVector::new("n", DVec3::X).unwrap())
        .unwrap();
    let err = (p.velocities()[1] - bi.velocity).length()
        + (p.velocities()[0] - bj.velocity).length()
        + (p.omega(1) - bi.omega).length()
        + (p.omega(0) - bj.omega).length();
    eprintln!("single impact 3D e = {e}, μ = {mu}: summed velocity error {err:.2e}");
    assert!(err < 1e-12, "{err}");
}

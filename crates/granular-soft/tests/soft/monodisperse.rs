//! A monodisperse scene takes the engine's path for particles that are all alike (no radius
//! or mass loads per contact). It must give bitwise the trajectory of the general path: the
//! same spheres with one more particle of another size, far away and at rest, which makes
//! the scene polydisperse without touching anything.

use glam::DVec3;
use granular_core::{Spinning, rng};
use granular_scene::{Engine, Mass, ParticleInit, Scene, generate};
use granular_soft::SoftEngine;
use granular_soft::law::{
    CundallStrack, Frictional, LinearSpringDashpot, LinearVariant, TangentialStiffness,
};

fn run(extra: bool) -> Scene<DVec3, Spinning> {
    let mut g = rng::stream(3, 0);
    let (lo, hi) = (DVec3::ZERO, DVec3::splat(8.0));
    let mut inits = generate::random_packing(lo, hi, 0.5, 0.25, &mut g).unwrap();
    // Converging velocities and spins, so that contacts form, slide and part.
    for (k, p) in inits.iter_mut().enumerate() {
        let towards = (DVec3::splat(4.0) - p.position) * 0.5;
        let spin = DVec3::new((k % 3) as f64, (k % 5) as f64, (k % 7) as f64) - 2.0;
        *p = p.velocity(towards).omega(spin).mass(Mass::Given(1.0));
    }
    if extra {
        inits.push(ParticleInit::new(DVec3::splat(1000.0), 0.3).mass(Mass::Given(0.2)));
    }
    let scene = Scene::<DVec3, Spinning>::builder()
        .particles(inits)
        .build()
        .unwrap();
    let law = Frictional::new(
        LinearSpringDashpot::mass_scaled(2000.0, 50.0, LinearVariant::Tensile).unwrap(),
        CundallStrack::new(TangentialStiffness::Constant(2.0 / 7.0 * 2000.0), 0.5, 0.4)
            .unwrap()
            .with_damping(0.0, 10.0)
            .unwrap(),
    );
    let mut engine = SoftEngine::builder(scene, law, 1e-3)
        .skin(0.2)
        .spatial_order(false)
        .build()
        .unwrap();
    let mut most = 0;
    for k in 1..=30 {
        engine.advance_to(k as f64 * 0.05).unwrap();
        most = most.max(engine.last_step().contacts);
    }
    assert!(most > 50 && engine.rebuilds() > 2, "{most} contacts");
    eprintln!(
        "{} spheres, up to {most} contacts, {} rebuilds",
        engine.scene().particles().len(),
        engine.rebuilds()
    );
    engine.scene().clone()
}

#[test]
fn the_monodisperse_path_is_bitwise_the_general_one() {
    let (alike, mixed) = (run(false), run(true));
    let (a, b) = (alike.particles(), mixed.particles());
    assert_eq!(a.len() + 1, b.len());
    for k in 0..a.len() {
        let bits = |v: DVec3| v.to_array().map(f64::to_bits);
        let same = bits(a.positions()[k]) == bits(b.positions()[k])
            && bits(a.velocities()[k]) == bits(b.velocities()[k])
            && bits(a.omega(k)) == bits(b.omega(k));
        assert!(same, "particle {k} differs");
    }
    // The far particle never moved.
    assert_eq!(b.positions()[a.len()], DVec3::splat(1000.0));
}

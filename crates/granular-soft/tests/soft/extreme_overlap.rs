//! A small particle entirely inside a large one (docs/references.md §3, hard cases): the force stays
//! finite and repulsive, action equals reaction, and the expelled particle carries away no
//! more energy than the compressed spring held.

use glam::DVec3;
use granular_core::Spinless;
use granular_scene::{Engine, Mass, ParticleInit, Scene, observables};
use granular_soft::law::{Hertz, LinearSpringDashpot, LinearVariant};
use granular_soft::{ContactForce, SoftEngine};

fn run<L: ContactForce<DVec3, Spinless>>(law: L, offset: f64, dt: f64) -> (f64, f64, f64) {
    // Large sphere R = 1 (mass 10), small r = 0.1 (mass 0.01) at `offset` from its centre:
    // overlap 1.1 − offset, far beyond 2r.
    let scene = Scene::<DVec3>::builder()
        .particle(ParticleInit::new(DVec3::ZERO, 1.0).mass(Mass::Given(10.0)))
        .particle(ParticleInit::new(DVec3::new(offset, 0.0, 0.0), 0.1).mass(Mass::Given(0.01)))
        .build()
        .unwrap();
    let mut engine = SoftEngine::builder(scene, law, dt)
        .max_overlap(f64::INFINITY)
        .build()
        .unwrap();
    let f = engine.forces();
    assert!(f.iter().all(|v| v.is_finite()));
    // Repulsive: the small particle is pushed away from the large one's centre; with
    // coinciding centres the normal is the fixed fallback x axis, so the push is along ±x.
    if offset > 0.0 {
        assert!(f[1].x > 0.0, "force on the small particle {:?}", f[1]);
    } else {
        assert!(
            f[1].x.abs() > 0.0 && f[1].y.abs() + f[1].z.abs() < 1e-12,
            "{:?}",
            f[1]
        );
    }
    assert!(
        (f[0] + f[1]).length() <= 1e-12 * f[1].length(),
        "action ≠ reaction: {f:?}"
    );
    let stored = engine.elastic_energy();
    let mut t = 0.0;
    while engine.elastic_energy() > 0.0 || t < 1e-3 {
        t += 100.0 * dt;
        engine.advance_to(t).unwrap();
        assert!(engine.forces().iter().all(|v| v.is_finite()));
        assert!(t < 10.0, "never expelled");
    }
    let kinetic = observables::kinetic_energy(engine.scene().particles());
    let p = observables::momentum(engine.scene().particles());
    (stored, kinetic, p.length())
}

#[test]
fn small_particle_inside_a_large_one() {
    let law = LinearSpringDashpot::new(1e4, 0.0, LinearVariant::Tensile).unwrap();
    // t_c of the light pair: π √(m*/k) ≈ 3.1e-3.
    for offset in [0.3, 0.0] {
        let (stored, kinetic, p) = run(law, offset, 3e-5);
        let gain = kinetic / stored - 1.0;
        eprintln!(
            "linear, small particle {offset} from the centre: E_kin/E_spring − 1 = {gain:.2e}, |p| = {p:.1e}"
        );
        assert!(gain < 1e-3, "energy created: {gain}");
        assert!(gain > -1e-3, "elastic law lost energy: {gain}");
        assert!(p < 1e-12, "momentum {p}");
    }
    let (stored, kinetic, _) = run(Hertz::new(1e6).unwrap(), 0.3, 1e-5);
    let gain = kinetic / stored - 1.0;
    eprintln!("Hertz, small particle 0.3 from the centre: E_kin/E_spring − 1 = {gain:.2e}");
    assert!(gain.abs() < 1e-3);
}

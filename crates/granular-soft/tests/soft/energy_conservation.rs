//! Energy: an elastic frictionless gas conserves kinetic + elastic energy per integrator over
//! 10⁵ steps; a grazing frictional wall impact (~76°, μ = 0.5) never gains energy.

use glam::DVec3;
use granular_core::{Spinless, Spinning, rng};
use granular_scene::wall::{AxisBox, SceneWall};
use granular_scene::{Engine, Scene, generate, observables};
use granular_soft::impact::{ImpactBody, wall_impact};
use granular_soft::law::{
    CundallStrack, Frictional, Hertz, LinearSpringDashpot, LinearVariant, PairProperties,
    TangentialStiffness,
};
use granular_soft::{Gear5, Integrator, SoftEngine, SymplecticEuler, VelocityVerlet};

fn gas() -> Scene<DVec3> {
    let mut r = rng::stream(7, 0);
    let side = (64.0 * core::f64::consts::PI / 6.0 / 0.2f64).cbrt();
    let (lo, hi) = (DVec3::ZERO, DVec3::splat(side));
    let inits = generate::random_packing(lo, hi, 0.5, 0.2, &mut r).unwrap();
    assert_eq!(inits.len(), 64);
    let mut scene = Scene::<DVec3>::builder()
        .wall(SceneWall::new(AxisBox::new(lo, hi).unwrap()))
        .particles(inits)
        .reject_overlaps(0.0)
        .build()
        .unwrap();
    generate::maxwell_boltzmann(scene.particles_mut(), 1.0, &mut r).expect("valid temperature");
    scene
}

fn drift<I: Integrator<DVec3, Spinless>>(integrator: I) -> (f64, u64) {
    let scene = gas();
    let m = scene.particles().mass(0);
    // t_c = 0.02 for a pair (m* = m/2), so an impact at the thermal speed (~1.7) overlaps
    // by ≈ v t_c/π ≈ 1 % of the radius. dt = t_c/50.
    let law =
        LinearSpringDashpot::from_restitution(1.0, 0.02, 0.5 * m, LinearVariant::Tensile).unwrap();
    let dt = 0.02 / 50.0;
    let mut engine = SoftEngine::builder(scene, law, dt)
        .integrator(integrator)
        .build()
        .unwrap();
    let e0 = observables::kinetic_energy(engine.scene().particles()) + engine.elastic_energy();
    let mut worst = 0.0f64;
    for k in 1..=100 {
        engine.advance_to(k as f64 * 1000.0 * dt).unwrap();
        let e = observables::kinetic_energy(engine.scene().particles()) + engine.elastic_energy();
        worst = worst.max((e - e0).abs() / e0);
    }
    assert_eq!(engine.steps(), 100_000);
    (worst, engine.rebuilds())
}

#[test]
fn elastic_gas_conserves_energy_per_integrator() {
    // Bounds: second- and fifth-order schemes keep the energy within 3·10⁻³, first-order
    // symplectic Euler within 10⁻². The error is made inside the short contacts, which begin
    // and end between steps, and adds up over the ~10⁴ collisions like a random walk: two
    // runs that differ only by roundoff (the order in which forces are summed) give 6.0e-4
    // and 1.5e-3 for velocity Verlet, the same walk sampled along two chaotic trajectories.
    let (vv, builds) = drift(VelocityVerlet::new());
    let (gear, _) = drift(Gear5::new());
    let (se, _) = drift(SymplecticEuler);
    eprintln!(
        "elastic gas, 64 spheres, 1e5 steps at t_c/50: max |ΔE|/E velocity Verlet {vv:.2e}, Gear {gear:.2e}, symplectic Euler {se:.2e} ({builds} list builds)"
    );
    assert!(vv < 3e-3, "velocity Verlet {vv}");
    assert!(gear < 3e-3, "Gear {gear}");
    assert!(se < 1e-2, "symplectic Euler {se}");
}

fn total_energy(b: &ImpactBody, v: DVec3, w: DVec3) -> f64 {
    0.5 * b.mass * v.length_squared()
        + 0.5 * 0.4 * b.mass * b.radius * b.radius * w.length_squared()
}

#[test]
fn grazing_frictional_wall_impact_gains_no_energy() {
    // A sphere hits a plane at 76° from the normal with μ = 0.5 and an elastic normal law:
    // friction can only take energy (docs/references.md §3: one code gained +34 % here).
    let a = 0.01;
    let speed = 1.0;
    let th = 76f64.to_radians();
    let body = ImpactBody::sphere(a, 2500.0).velocity(DVec3::new(
        speed * th.sin(),
        0.0,
        -speed * th.cos(),
    ));
    let pair = PairProperties::wall(body.mass, a);
    let e_in = total_energy(&body, body.velocity, body.omega);
    // Linear normal law with a constant tangential spring (k_t = 2/7 k_n).
    let linear =
        LinearSpringDashpot::from_restitution(1.0, 1e-4, body.mass, LinearVariant::Tensile)
            .unwrap();
    let kt = 2.0 / 7.0 * linear.stiffness();
    let law = Frictional::new(
        linear,
        CundallStrack::new(TangentialStiffness::Constant(kt), 0.5, 0.5).unwrap(),
    );
    let out = wall_impact(law, VelocityVerlet::new(), body, 100.0).unwrap();
    let ratio_linear = total_energy(&body, out.velocity[0], out.omega[0]) / e_in;
    // Hertz–Mindlin (the stiffness grows with the overlap; the incremental spring keeps it
    // from creating energy).
    let hertz = Hertz::new(30e9).unwrap();
    let law = Frictional::new(
        hertz,
        CundallStrack::new(TangentialStiffness::Mindlin(12e9), 0.5, 0.5).unwrap(),
    );
    let out = wall_impact(law, VelocityVerlet::new(), body, 100.0).unwrap();
    let ratio_hertz = total_energy(&body, out.velocity[0], out.omega[0]) / e_in;
    let _ = pair;
    eprintln!(
        "grazing 76° μ = 0.5: E_out/E_in linear {ratio_linear:.6}, Hertz–Mindlin {ratio_hertz:.6}"
    );
    assert!(ratio_linear <= 1.0 + 1e-6 && ratio_hertz <= 1.0 + 1e-6);
    // It does dissipate: the contact slides for part of the impact.
    assert!(ratio_linear < 1.0 && ratio_hertz < 1.0);
}

#[test]
fn frictional_gas_in_2d_with_spin_never_gains_energy() {
    // Property check in 2D with rotation: frictional inelastic disks in a box lose energy
    // monotonically (checked every 100 steps; kinetic + rotational + elastic).
    use glam::DVec2;
    let mut r = rng::stream(3, 0);
    let side = 12.0;
    let (lo, hi) = (DVec2::ZERO, DVec2::splat(side));
    let inits = generate::random_packing(lo, hi, 0.5, 0.4, &mut r).unwrap();
    let mut scene = Scene::<DVec2, Spinning>::builder()
        .wall(SceneWall::new(AxisBox::new(lo, hi).unwrap()))
        .particles(inits)
        .reject_overlaps(0.0)
        .build()
        .unwrap();
    generate::maxwell_boltzmann(scene.particles_mut(), 1.0, &mut r).expect("valid temperature");
    let m = scene.particles().mass(0);
    let normal =
        LinearSpringDashpot::from_restitution(0.8, 0.02, 0.5 * m, LinearVariant::Clipped).unwrap();
    let kt = 2.0 / 7.0 * normal.stiffness();
    let law = Frictional::new(
        normal,
        CundallStrack::new(TangentialStiffness::Constant(kt), 0.5, 0.4).unwrap(),
    );
    let dt = 0.02 / 50.0;
    let mut engine = SoftEngine::builder(scene, law, dt).build().unwrap();
    let energy = |e: &SoftEngine<DVec2, Spinning, _, _>| {
        observables::kinetic_energy(e.scene().particles())
            + observables::rotational_energy(e.scene().particles())
            + e.elastic_energy()
    };
    let mut last = energy(&engine);
    let first = last;
    for k in 1..=100 {
        engine.advance_to(k as f64 * 100.0 * dt).unwrap();
        let e = energy(&engine);
        assert!(
            e <= last * (1.0 + 1e-6),
            "energy rose from {last} to {e} at block {k}"
        );
        last = e;
    }
    eprintln!(
        "frictional 2D gas: E/E0 = {:.4} after 1e4 steps",
        last / first
    );
    assert!(last < 0.9 * first);
}

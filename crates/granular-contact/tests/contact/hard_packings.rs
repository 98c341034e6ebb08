//! Hard cases for the Gauss–Seidel solver: a tall stack and a hexagonal packing with
//! redundant contacts in a box.
//!
//! References: a column of N beads needs O(N²) cold sweeps (docs/references.md §4, spectral radius
//! cos²(π/(2N+1))); the hexagonal packing in a box is hyperstatic (more contacts than
//! degrees of freedom), so its impulses are not unique, but every solution must balance the
//! weight: the walls' vertical impulses sum to M g h per step (momentum balance), the packing
//! stays at rest and nothing penetrates.

use granular_contact::{ContactDynamics, Frictionless, NewtonCoulomb, Partner, Settings};
use granular_core::glam::{DVec2, DVec3};
use granular_core::{Spin, Spinning};
use granular_scene::generate::{LatticeKind, lattice_packing};
use granular_scene::wall::{AxisBox, ParryVector, Plane, SceneWall};
use granular_scene::{Engine, ParticleInit, Scene};

const G: f64 = 9.81;

#[test]
fn tall_stack_of_100_converges() {
    let n = 100;
    let scene = Scene::<DVec2>::builder()
        .gravity(DVec2::new(0.0, -G))
        .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::Y).unwrap()))
        .particles((0..n).map(|i| ParticleInit::new(DVec2::new(0.0, 0.5 + i as f64), 0.5)))
        .build()
        .unwrap();
    let settings = Settings::new(1e-3).tolerance(1e-10).max_iterations(400_000);
    let mut engine =
        ContactDynamics::builder(scene, Frictionless::constant(0.0).unwrap(), settings)
            .build()
            .unwrap();
    let cold = engine.step().unwrap();
    let warm = engine.advance_to(0.02).unwrap();
    let m = engine.scene().particles().mass(0);
    let floor = engine
        .contacts()
        .iter()
        .find(|c| matches!(c.partner(), Partner::Wall { .. }))
        .unwrap();
    let weight_error = (floor.impulse().normal / (n as f64 * m * G * 1e-3) - 1.0).abs();
    eprintln!(
        "tall stack N = {n}: cold first step {} iterations (residual {:.1e}); warm steps mean {:.1} max {}; floor impulse rel. error {weight_error:.1e}; max penetration {:.1e}",
        cold.iterations,
        cold.residual,
        warm.iterations as f64 / warm.steps as f64,
        warm.max_iterations,
        warm.max_penetration
    );
    assert!(cold.converged && warm.unconverged_steps == 0);
    assert!(weight_error < 1e-6);
    assert!(warm.max_penetration < 1e-9 * 0.5);
}

/// A dense lattice packing in a box under gravity (hexagonal in 2D, fcc in 3D): it stays
/// at rest, and the vertical momentum balance holds: Σ wall impulses = M g h.
fn check_hexagonal<V: ParryVector, S: Spin, L: granular_contact::ContactLaw<S>>(
    hi: V,
    law: L,
    label: &str,
) {
    let (lo, a) = (V::ZERO, 0.5);
    let inits = lattice_packing(lo, hi, a, 2.0 * a, LatticeKind::Dense).unwrap();
    let n = inits.len();
    let scene = Scene::<V, S>::builder()
        .gravity(V::from_fn(|k| if k == 1 { -G } else { 0.0 }))
        .wall(SceneWall::new(AxisBox::new(lo, hi).unwrap()))
        .particles(inits)
        .build()
        .unwrap();
    let h = 1e-3;
    let settings = Settings::new(h)
        .tolerance(1e-8)
        .max_iterations(100_000)
        .overlap_tolerance(1e-9);
    let mut engine = ContactDynamics::builder(scene, law, settings)
        .build()
        .unwrap();
    let report = engine.advance_to(20.0 * h).unwrap();
    let total_mass: f64 = (0..n).map(|i| engine.scene().particles().mass(i)).sum();
    let wall_impulse: f64 = engine
        .contacts()
        .iter()
        .filter(|c| matches!(c.partner(), Partner::Wall { .. }))
        .map(|c| c.impulse_vector().get(1))
        .sum();
    let balance = (wall_impulse / (total_mass * G * h) - 1.0).abs();
    let v_max = engine
        .scene()
        .particles()
        .velocities()
        .iter()
        .map(|v| v.length())
        .fold(0.0, f64::max);
    let pairs = engine
        .contacts()
        .iter()
        .filter(|c| c.impulse().normal > 0.0)
        .count();
    eprintln!(
        "dense packing {label}: {n} bodies, {} candidate contacts, {pairs} loaded ({} translational degrees of freedom); first step {} iterations, later mean {:.1}; weight balance error {balance:.1e}; v_max {v_max:.1e}; penetration {:.1e}",
        report.last.contacts,
        V::DIM * n,
        report.max_iterations,
        report.iterations as f64 / report.steps as f64,
        report.max_penetration
    );
    assert_eq!(report.unconverged_steps, 0);
    assert!(balance < 1e-6, "{balance}");
    assert!(v_max < 1e-6 * G * h * 20.0, "{v_max}");
    assert!(report.max_penetration < 1e-9);
    assert!(pairs > V::DIM * n, "the packing is hyperstatic");
}

#[test]
fn hexagonal_packing_with_redundant_contacts_converges() {
    let hi = DVec2::new(20.0, 12.0);
    check_hexagonal::<_, granular_core::Spinless, _>(
        hi,
        Frictionless::constant(0.0).unwrap(),
        "2D hexagonal, frictionless",
    );
    check_hexagonal::<_, Spinning, _>(
        hi,
        NewtonCoulomb::constant(0.0, 0.5).unwrap(),
        "2D hexagonal, μ = 0.5",
    );
}

#[test]
fn fcc_packing_of_spheres_converges() {
    // The 3D counterpart: face-centred cubic spheres (12 neighbours) in a box that fits
    // 2½ conventional cells of side √2 d exactly, so that the walls hold every layer.
    let hi = DVec3::splat(1.0 + 2.5 * 2f64.sqrt());
    check_hexagonal::<_, granular_core::Spinless, _>(
        hi,
        Frictionless::constant(0.0).unwrap(),
        "3D fcc, frictionless",
    );
    check_hexagonal::<_, Spinning, _>(
        hi,
        NewtonCoulomb::constant(0.0, 0.5).unwrap(),
        "3D fcc, μ = 0.5",
    );
}

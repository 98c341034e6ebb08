//! Elastic hard spheres and disks in periodic boxes: the collision-virial pressure against
//! the equations of state, and energy conservation.

use crate::common;

use glam::{DVec2, DVec3};
use granular_collision::PerfectSlip;
use granular_core::{Restitution, Vector};
use granular_events::EventDriven;
use granular_scene::{Engine, ParryVector, observables};

/// Z = PV/(N kT) measured over `collisions_per_particle` after `warm` of equilibration.
fn compressibility<V: ParryVector>(
    n: usize,
    packing: f64,
    warm: f64,
    collisions: u64,
    seed: u64,
) -> f64 {
    let scene = common::periodic_gas::<V>(n, packing, seed);
    let volume = common::volume(&scene);
    let n = scene.particles().len();
    let law = PerfectSlip::new(Restitution::ELASTIC);
    let mut engine = EventDriven::builder(scene, law).build().unwrap();
    // Equilibrate: the random sequential packing is not an equilibrium structure.
    let mut t = 0.0;
    while engine.totals().collisions < warm as u64 * n as u64 {
        t += 1.0;
        engine.advance_to(t).unwrap();
    }
    let mut sum = granular_events::Stats {
        start: t,
        end: t,
        ..Default::default()
    };
    while sum.collisions < collisions {
        t += 1.0;
        let s = engine.advance_to(t).unwrap();
        sum.absorb(&s);
    }
    let ke = observables::kinetic_energy(engine.scene().particles());
    let kt = 2.0 * ke / (V::DIM * n) as f64;
    sum.pressure(volume, V::DIM) * volume / (n as f64 * kt)
}

#[test]
fn hard_spheres_pressure_at_density_one_half() {
    // docs/references.md §2: P = 1.6347 at ρσ³ = 0.5, kT = 1 (Hansen-Goos); Z = P/ρ.
    let rho: f64 = 0.5;
    let eta = core::f64::consts::PI / 6.0 * rho;
    let z = compressibility::<DVec3>(1372, eta, 20.0, 1_500_000, 3);
    let z_ref = 1.6347 / rho;
    let err = (z - z_ref).abs() / z_ref;
    eprintln!("hard spheres rho=0.5: Z = {z:.4}, reference {z_ref:.4}, relative error {err:.2e}");
    assert!(err < 0.01);
}

#[test]
fn hard_spheres_pressure_at_packing_030_against_carnahan_starling() {
    let eta: f64 = 0.30;
    let z_cs = (1.0 + eta + eta * eta - eta.powi(3)) / (1.0 - eta).powi(3);
    let z = compressibility::<DVec3>(1372, eta, 20.0, 1_500_000, 5);
    let err = (z - z_cs).abs() / z_cs;
    eprintln!(
        "hard spheres eta=0.30: Z = {z:.4}, Carnahan–Starling {z_cs:.4}, relative error {err:.2e}"
    );
    assert!(err < 0.01);
}

#[test]
fn hard_disks_pressure_against_henderson() {
    let eta: f64 = 0.40;
    let z_h = (1.0 + eta * eta / 8.0) / (1.0 - eta).powi(2);
    let z = compressibility::<DVec2>(2000, eta, 20.0, 1_500_000, 7);
    let err = (z - z_h).abs() / z_h;
    eprintln!("hard disks eta=0.40: Z = {z:.4}, Henderson {z_h:.4}, relative error {err:.2e}");
    assert!(err < 0.01);
}

#[test]
fn elastic_energy_is_conserved_over_a_million_collisions() {
    // Elastic perfect-slip collisions conserve kinetic energy exactly; what remains is
    // roundoff, which must stay below 1e-10 relative.
    let n = 256;
    let scene = common::periodic_gas::<DVec3>(n, 0.25, 11);
    let n = scene.particles().len();
    let e0 = observables::kinetic_energy(scene.particles());
    let p0 = observables::momentum(scene.particles());
    let mut engine = EventDriven::builder(scene, PerfectSlip::new(Restitution::ELASTIC))
        .build()
        .unwrap();
    let mut t = 0.0;
    while engine.totals().collisions < 1_000_000 {
        t += 10.0;
        engine.advance_to(t).unwrap();
    }
    let p = engine.scene().particles();
    let drift = (observables::kinetic_energy(p) - e0).abs() / e0;
    let momentum = (observables::momentum(p) - p0).length();
    eprintln!(
        "energy drift over {} collisions: {drift:.2e}, momentum change {momentum:.2e}",
        engine.totals().collisions
    );
    assert!(drift < 1e-10);
    assert!(momentum < 1e-9);
    // Overlaps stay at the roundoff level.
    let pos = p.positions();
    let (lo, hi) = engine.scene().boundaries().domain.unwrap();
    let l = hi - lo;
    let mut worst: f64 = 0.0;
    for i in 0..n {
        for j in i + 1..n {
            let mut d = pos[i] - pos[j];
            for a in 0..3 {
                d.set(a, d.get(a) - l.get(a) * (d.get(a) / l.get(a)).round());
            }
            worst = worst.max(1.0 - d.length());
        }
    }
    eprintln!("largest overlap after the run: {worst:.2e}");
    assert!(worst < 1e-9);
}

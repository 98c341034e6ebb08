//! JKR adhesion (`Jkr`) in the engine: a sphere pulled slowly off a fixed sphere of the same
//! radius at imposed separation (a mass so large that the contact force changes its speed by
//! < 10⁻⁹), and a sphere brought onto a fixed one from a gap.
//!
//! Closed forms, derived in docs/theory.md § Soft potentials (JKR) and recomputed here from
//! the JKR relations in the contact radius a (ξ = a²/R* − √(2π w a/E*),
//! F = 4E*a³/(3R*) − √(8π w E* a³)), not from the law's own root:
//! - the largest tension F_c = (3/2) π w R*, at a³ = 9π w R*²/(8E*);
//! - the snap at a_c³ = π w R*²/(8E*), ξ_c = −3a_c²/R*;
//! - no force on approach before contact; at w = 0 the force is Hertz's (4/3)E*√R* ξ^{3/2}.

use std::f64::consts::PI;

use glam::DVec3;
use granular_scene::{Engine, Mass, ParticleInit, Scene};
use granular_soft::SoftEngine;
use granular_soft::law::{Hertz, Jkr};

const R: f64 = 1e-3;
const E_STAR: f64 = 1e7;
const W: f64 = 0.05;
const R_STAR: f64 = 0.5 * R;
// So heavy that the pull hardly changes its speed (F_c t/(M v) ≈ 2·10⁻⁶ over the pull;
// the overlaps are read from the positions in any case).
const M: f64 = 1e9;

/// A scene of a fixed sphere at the origin and a free one of mass M at overlap `overlap`
/// along −z, moving along −z at `speed`.
fn pair_scene(overlap: f64, speed: f64) -> Scene<DVec3> {
    Scene::<DVec3>::builder()
        .particle(ParticleInit::new(DVec3::ZERO, R).mass(Mass::Infinite))
        .particle(
            ParticleInit::new(DVec3::new(0.0, 0.0, -(2.0 * R - overlap)), R)
                .mass(Mass::Given(M))
                .velocity(DVec3::new(0.0, 0.0, -speed)),
        )
        .build()
        .unwrap()
}

/// (overlap, normal force on the free sphere, repulsive positive) after each of `steps`
/// steps.
fn run<L>(
    engine: &mut SoftEngine<DVec3, granular_core::Spinless, L>,
    steps: usize,
) -> Vec<(f64, f64)>
where
    L: granular_soft::law::ContactForce<DVec3, granular_core::Spinless>,
{
    let dt = engine.dt();
    (1..=steps)
        .map(|k| {
            engine.advance_to(k as f64 * dt).unwrap();
            let z = engine.scene().particles().positions()[1].z;
            (2.0 * R + z, -engine.forces()[1].z)
        })
        .collect()
}

#[test]
#[allow(clippy::float_cmp)] // a snapped neck gives exactly zero force
fn slow_pull_holds_the_pull_off_force_and_snaps_at_the_critical_overlap() {
    let a_c = (PI * W * R_STAR * R_STAR / (8.0 * E_STAR)).cbrt();
    let xi_c = -3.0 * a_c * a_c / R_STAR;
    let pull_off = 1.5 * PI * W * R_STAR;
    // From ξ₀ = |ξ_c| to beyond the snap in 4 000 steps of Δξ = 1.5|ξ_c|/2000.
    let step = 1.5 * xi_c.abs() / 2000.0;
    let dt = 1e-3;
    let law = Jkr::new(E_STAR, W).unwrap();
    let mut engine = SoftEngine::builder(pair_scene(xi_c.abs(), step / dt), law, dt)
        .impact_speed(step / dt)
        .build()
        .unwrap();
    let trace = run(&mut engine, 4000);
    let (max_tension, _) = trace
        .iter()
        .map(|&(xi, f)| (-f, xi))
        .fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a });
    // The sampled maximum misses the peak by at most F'' Δξ²/8 (≈ 10⁻⁷ F_c here).
    let err = (max_tension - pull_off).abs() / pull_off;
    eprintln!(
        "JKR pull: max tension {max_tension:.6e}, (3/2)π w R* = {pull_off:.6e}, relative {err:.1e}"
    );
    assert!(err < 1e-3, "max tension {max_tension} vs {pull_off}");
    // The last step with force and the first without bracket ξ_c.
    let snap = trace.iter().position(|&(_, f)| f == 0.0).unwrap();
    let (before, after) = (trace[snap - 1].0, trace[snap].0);
    eprintln!("JKR snap between ξ = {before:.6e} and {after:.6e}, ξ_c = {xi_c:.6e}");
    assert!(
        before >= xi_c && after < xi_c,
        "snap {before}..{after}, ξ_c {xi_c}"
    );
    assert!(before - after < 1.01 * step);
    // Once snapped, nothing pulls though the gap stays within the neck's reach a while.
    assert!(trace[snap..].iter().all(|&(_, f)| f == 0.0));
}

#[test]
#[allow(clippy::float_cmp)] // no force before contact means exactly zero
fn approach_feels_nothing_before_contact_and_is_hertz_without_adhesion() {
    let law = Jkr::new(E_STAR, W).unwrap();
    let a_c = (PI * W * R_STAR * R_STAR / (8.0 * E_STAR)).cbrt();
    let xi_c = -3.0 * a_c * a_c / R_STAR;
    // From a gap of |ξ_c|/2 (inside the neck's reach), approaching.
    let speed = xi_c.abs() / 1000.0 / 1e-3;
    let mut engine = SoftEngine::builder(pair_scene(0.5 * xi_c, -speed), law, 1e-3)
        .impact_speed(speed)
        .build()
        .unwrap();
    let trace = run(&mut engine, 1000);
    for &(xi, f) in &trace {
        if xi < 0.0 {
            assert_eq!(f, 0.0, "a force {f} at gap {xi} before contact");
        } else {
            assert!(f < 0.0, "contact at ξ = {xi} pulls ({f})");
        }
    }
    assert!(trace.last().unwrap().0 > 0.0);

    // w = 0: Hertz, against the Hertz law's own closed form (4/3) E* √R* ξ^{3/2}.
    let plain = Jkr::new(E_STAR, 0.0).unwrap();
    let start = 1e-6;
    let mut engine = SoftEngine::builder(pair_scene(start, -1e-3), plain, 1e-3)
        .impact_speed(1e-3)
        .build()
        .unwrap();
    let hertz = Hertz::new(E_STAR).unwrap();
    assert_eq!(hertz.effective_young(), E_STAR);
    let worst = run(&mut engine, 100)
        .iter()
        .map(|&(xi, f)| {
            let expect = 4.0 / 3.0 * E_STAR * R_STAR.sqrt() * xi.powf(1.5);
            (f - expect).abs() / expect
        })
        .fold(0.0, f64::max);
    eprintln!("JKR at w = 0 against Hertz: relative {worst:.1e}");
    // Roundoff of ξ^{3/2} through √(√(R* ξ)) and its cube.
    assert!(worst < 1e-14, "{worst}");
}

//! Pull-off of two adhesive spheres (DMT, `ConstantPull`): a sphere hangs under a fixed
//! sphere of the same radius, pulled away by its weight m g. Below the pull-off force
//! F_adh = 2π w R* (R* = R/2) it must hang at the overlap where the Hertz force
//! (4/3) E* √R* ξ^{3/2} equals F_adh − m g; above it, it must fall off. Hand formulas,
//! tolerance 10⁻⁶ on the overlap once the dashpot (e = 0.3) has stopped the motion
//! (10³ oscillation periods), and loads 1 % on either side of F_adh for the threshold.

use glam::DVec3;
use granular_scene::{Engine, Mass, ParticleInit, Scene};
use granular_soft::SoftEngine;
use granular_soft::law::{ConstantPull, DampedHertz};

const R: f64 = 1e-3;
const E_STAR: f64 = 1e7;
const W: f64 = 0.05;
const M: f64 = 1e-5;

/// The overlap after hanging for 10³ oscillation periods of the contact at load m g, starting
/// from the equilibrium overlap of the load `start` (a fraction of F_adh).
fn hang(load: f64, start: f64) -> f64 {
    let r_star = 0.5 * R;
    let pull = 2.0 * std::f64::consts::PI * W * r_star;
    let g = load * pull / M;
    let a = 4.0 / 3.0 * E_STAR * r_star.sqrt();
    let xi0 = (((1.0 - start) * pull) / a).powf(2.0 / 3.0);
    let scene = Scene::<DVec3>::builder()
        .gravity(DVec3::new(0.0, 0.0, -g))
        .particle(ParticleInit::new(DVec3::ZERO, R).mass(Mass::Infinite))
        .particle(ParticleInit::new(DVec3::new(0.0, 0.0, -(2.0 * R - xi0)), R).mass(Mass::Given(M)))
        .build()
        .unwrap();
    // The linearised stiffness (3/2) A √ξ sets the period: 60 steps a period at the overlap of
    // zero load, deeper than any met here (and within the engine's head-on check, which
    // assumes a fall through a diameter).
    let xi_max = (pull / a).powf(2.0 / 3.0);
    let period = 2.0 * std::f64::consts::PI * (M / (1.5 * a * xi_max.sqrt())).sqrt();
    let law = ConstantPull::dmt(DampedHertz::from_restitution(E_STAR, 0.3).unwrap(), W).unwrap();
    let mut engine = SoftEngine::builder(scene, law, period / 60.0)
        .impact_speed(1e-3)
        .build()
        .unwrap();
    engine.advance_to(1000.0 * period).unwrap();
    let z = engine.scene().particles().positions()[1].z;
    2.0 * R + z
}

#[test]
fn a_hanging_sphere_holds_below_the_pull_off_force_and_falls_above() {
    let r_star = 0.5 * R;
    let pull = 2.0 * std::f64::consts::PI * W * r_star;
    let a = 4.0 / 3.0 * E_STAR * r_star.sqrt();
    for load in [0.5, 0.99] {
        let xi = hang(load, load);
        let expect = ((1.0 - load) * pull / a).powf(2.0 / 3.0);
        eprintln!(
            "load {load} F_adh: overlap {xi:.6e}, expected {expect:.6e}, relative {:.1e}",
            (xi - expect).abs() / expect
        );
        assert!(
            (xi - expect).abs() < 1e-6 * expect,
            "load {load}: {xi} vs {expect}"
        );
    }
    // 1 % above the pull-off force, from the same start, the sphere leaves.
    let xi = hang(1.01, 0.99);
    assert!(xi < 0.0, "still attached at 1.01 F_adh: overlap {xi}");
}

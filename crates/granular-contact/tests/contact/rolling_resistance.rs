//! A disk rolling on a flat floor against rolling resistance.
//!
//! Reference: a disk (I = q m a², q = 1/2) rolling without slip at v₀ meets a resisting
//! moment μ_r a N = μ_r a m g. With the friction force F keeping the contact from slipping,
//! m v̇ = F and I ω̇ = a F + M with v = −a ω give v̇ = −μ_r g/(1 + q): it stops after
//! t = (1 + q) v₀/(μ_r g), having rolled d = (1 + q) v₀²/(2 μ_r g) — the kinetic energy
//! ½(1 + q) m v₀² spent by the moment over the angle d/a. The friction it needs,
//! m μ_r g/(1 + q), is inside the cone (μ = 0.5), and once stopped it stays.

use granular_contact::{ContactDynamics, NewtonCoulomb, Rolling, Settings, Solver};
use granular_core::Spinning;
use granular_core::glam::DVec2;
use granular_scene::wall::{Plane, SceneWall};
use granular_scene::{Engine, ParticleInit, Scene};

#[test]
fn disk_stops_within_the_rolling_distance() {
    let (g, a, v0, mu_r, h) = (9.81, 0.1, 1.0, 0.05, 1e-3);
    let scene = Scene::<DVec2, Spinning>::builder()
        .gravity(DVec2::new(0.0, -g))
        .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::Y).unwrap()))
        .particle(
            ParticleInit::new(DVec2::new(0.0, a), a)
                .velocity(DVec2::new(v0, 0.0))
                .omega(-v0 / a),
        )
        .build()
        .unwrap();
    let law = Rolling::new(NewtonCoulomb::constant(0.0, 0.5).unwrap(), mu_r).unwrap();
    let settings = Settings::new(h).tolerance(1e-12);
    assert!(
        ContactDynamics::builder(scene.clone(), law.clone(), settings.solver(Solver::Jacobi))
            .build()
            .is_err()
    );
    let mut engine = ContactDynamics::builder(scene, law, settings)
        .build()
        .unwrap();
    let q = 0.5;
    let (t_stop, d) = (
        (1.0 + q) * v0 / (mu_r * g),
        (1.0 + q) * v0 * v0 / (2.0 * mu_r * g),
    );
    engine.advance_to(t_stop + 0.5).unwrap();
    let p = engine.scene().particles();
    let (x, v, w) = (p.positions()[0].x, p.velocities()[0], p.omega(0));
    eprintln!(
        "rolling resistance μ_r = {mu_r}: stopped after {x:.6} (expected {d:.6}, error {:.1e}), v = {v:?}, ω = {w:.1e}",
        (x - d).abs() / d
    );
    // θ = 1 moves by h v_{k+1}: the distance differs from the integral by less than h v₀.
    assert!((x - d).abs() <= h * v0, "{x} vs {d}");
    assert!(v.length() < 1e-9 && w.abs() < 1e-9 / a, "{v:?} {w}");
    assert_eq!(engine.last_step().sticking, 1);
    // Still at rest half a second later: the moment within the bound holds it.
    assert!((p.positions()[0].y - a).abs() < 1e-12);
}

//! Moving walls: a plane advancing at speed U onto a particle at rest throws it off at 2U
//! (elastic reversal in the wall frame); a sinusoidally vibrating plate lifts a resting
//! particle once its peak acceleration A ω² exceeds g.

use glam::DVec3;
use granular_scene::wall::{Motion, Plane, SceneWall};
use granular_scene::{Engine, Mass, ParticleInit, Scene};
use granular_soft::SoftEngine;
use granular_soft::law::{LinearSpringDashpot, LinearVariant};

#[test]
fn advancing_wall_throws_a_particle_at_twice_its_speed() {
    let u = 0.3;
    let wall = Plane::new(DVec3::ZERO, DVec3::Z)
        .unwrap()
        .moving(Motion::linear(DVec3::new(0.0, 0.0, u)).unwrap());
    let scene = Scene::<DVec3>::builder()
        .wall(SceneWall::new(wall))
        .particle(ParticleInit::new(DVec3::new(0.0, 0.0, 0.6), 0.5).mass(Mass::Given(1.0)))
        .build()
        .unwrap();
    let law =
        LinearSpringDashpot::from_restitution(1.0, 0.01, 1.0, LinearVariant::Tensile).unwrap();
    let mut engine = SoftEngine::builder(scene, law, 0.01 / 100.0)
        .build()
        .unwrap();
    engine.advance_to(1.0).unwrap();
    let v = engine.scene().particles().velocities()[0].z;
    eprintln!("advancing wall: v = {v:.6} vs 2U = {}", 2.0 * u);
    assert!((v - 2.0 * u).abs() < 1e-3 * u, "{v}");
}

#[test]
fn vibrating_plate_lifts_a_particle_above_one_g() {
    // Γ = A ω² / g = 0.5: the particle rides the plate (gap = the static overlap, below
    // 10⁻⁷); Γ = 2: it leaves it.
    let lifted = |gamma: f64| {
        let f = 10.0;
        let w = core::f64::consts::TAU * f;
        let amp = gamma * 9.81 / (w * w);
        let plate = Plane::new(DVec3::ZERO, DVec3::Z).unwrap().moving(
            Motion::sinusoidal(DVec3::new(0.0, 0.0, amp), f, core::f64::consts::FRAC_PI_2).unwrap(),
        );
        let scene = Scene::<DVec3>::builder()
            .gravity(DVec3::new(0.0, 0.0, -9.81))
            .wall(SceneWall::new(plate))
            .wall_tolerance(1e-12)
            // Start at rest on the plate at its top, where it is momentarily at rest too.
            .particle(
                ParticleInit::new(DVec3::new(0.0, 0.0, 0.01 + amp), 0.01).mass(Mass::Given(1e-3)),
            )
            .build()
            .unwrap();
        let law =
            LinearSpringDashpot::from_restitution(0.5, 1e-4, 1e-3, LinearVariant::Clipped).unwrap();
        let mut engine = SoftEngine::builder(scene, law, 1e-4 / 50.0)
            .build()
            .unwrap();
        let mut highest: f64 = 0.0;
        for k in 1..=100 {
            engine.advance_to(k as f64 * 0.002).unwrap();
            let plate = amp * (w * engine.time()).cos();
            let gap = engine.scene().particles().positions()[0].z - 0.01 - plate;
            highest = highest.max(gap);
        }
        highest
    };
    let (low, high) = (lifted(0.5), lifted(2.0));
    eprintln!("vibrating plate: largest gap at Γ = 0.5 {low:.2e}, at Γ = 2 {high:.2e}");
    assert!(low < 1e-7, "rode the plate: {low}");
    assert!(high > 1e-4, "left the plate: {high}");
}

//! Energies and time averages under gravity: the kinetic-energy integral follows the
//! parabolas between events, the energy a floor takes from resting particles counts as
//! dissipated, and E_kin + E_pot + dissipated stays at its start value.

use glam::DVec2;
use granular_collision::PerfectSlip;
use granular_core::Restitution;
use granular_events::{CollapsePolicy, EventDriven, EventsError};
use granular_scene::wall::{AxisBox, Plane};
use granular_scene::{Engine, Mass, ParticleInit, Scene, SceneWall};

/// A unit mass falling from rest under g = 1 with nothing to hit: E_kin = g² t²/2, so
/// ∫₀ᵀ E_kin dt = T³/6 and the mean over [0, T] is T²/6.
#[test]
fn kinetic_integral_of_free_fall() {
    let scene = Scene::<DVec2>::builder()
        .gravity(DVec2::new(0.0, -1.0))
        .particle(ParticleInit::new(DVec2::ZERO, 0.1).mass(Mass::Given(1.0)))
        .build()
        .unwrap();
    let mut engine = EventDriven::builder(scene, PerfectSlip::new(Restitution::ELASTIC))
        .build()
        .unwrap();
    let stats = engine.advance_to(2.0).unwrap();
    // A cubic integrated in closed form: roundoff only (1e-14 relative).
    assert!((stats.kinetic_integral - 8.0 / 6.0).abs() < 1e-14 * 8.0);
    assert!((stats.mean_kinetic_energy() - 4.0 / 6.0).abs() < 1e-14);
    assert!((engine.kinetic_energy() - 2.0).abs() < 1e-14);
    assert!((engine.potential_energy() + 2.0).abs() < 1e-14);
}

/// Balls bouncing to rest on the floor of a box (resting remedy), sliding and hitting
/// each other and the side walls: E_kin + E_pot + dissipated is conserved, with the normal
/// velocity the floor absorbs from resting balls counted as dissipated.
#[test]
fn energy_balance_of_balls_coming_to_rest() {
    let inits = (0..4).map(|i| {
        let x = -1.2 + 0.8 * f64::from(i);
        ParticleInit::new(DVec2::new(x, 0.4 + 0.3 * f64::from(i)), 0.1)
            .velocity(DVec2::new(0.1 * f64::from(i) - 0.15, 0.0))
            .mass(Mass::Given(1.0 + 0.5 * f64::from(i)))
    });
    let scene = Scene::<DVec2>::builder()
        .gravity(DVec2::new(0.0, -1.0))
        .wall(SceneWall::new(
            AxisBox::new(DVec2::new(-1.5, 0.0), DVec2::new(1.5, 3.0)).unwrap(),
        ))
        .particles(inits)
        .build()
        .unwrap();
    let law = PerfectSlip::new(Restitution::new(0.6).unwrap());
    let mut engine = EventDriven::builder(scene, law)
        .on_collapse(CollapsePolicy::Rest)
        .build()
        .unwrap();
    let energy = |e: &EventDriven<_, _, _>| {
        e.kinetic_energy() + e.potential_energy() + e.totals().dissipated
    };
    let start = energy(&engine);
    let mut resting = 0;
    for k in 1..=40 {
        engine.advance_to(f64::from(k)).unwrap();
        // Sums of a few hundred terms of size 1: roundoff below 1e-12.
        let now = energy(&engine);
        assert!(
            (now - start).abs() < 1e-12 * start.abs(),
            "t = {k}: {now} vs {start}"
        );
        resting = (0..4)
            .filter(|&i| engine.is_resting(i) == Some(true))
            .count();
    }
    assert!(resting > 0, "the test needs resting balls");
}

/// The collision-virial pressure is the pressure of a homogeneous periodic system: under
/// gravity (or with walls) it is refused with a reason.
#[test]
fn pressure_under_gravity_is_refused() {
    let scene = Scene::<DVec2>::builder()
        .gravity(DVec2::new(0.0, -1.0))
        .domain(DVec2::ZERO, DVec2::splat(4.0))
        .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::Y).unwrap()))
        .particle(ParticleInit::new(DVec2::new(1.0, 1.0), 0.1))
        .build()
        .unwrap();
    let mut engine = EventDriven::builder(scene, PerfectSlip::new(Restitution::ELASTIC))
        .build()
        .unwrap();
    let stats = engine.advance_to(1.0).unwrap();
    assert!(matches!(
        engine.pressure(&stats),
        Err(EventsError::Unsupported(_))
    ));
}

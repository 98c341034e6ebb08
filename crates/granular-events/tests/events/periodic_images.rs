//! Periodic images on axes of few cells: a collision through an image that is not the
//! nearest one when the pair is predicted.

use glam::DVec2;
use granular_collision::PerfectSlip;
use granular_core::Restitution;
use granular_events::{EventDriven, EventKind};
use granular_scene::{Mass, ParticleInit, Scene};

/// Disks of diameter 1 in a periodic strip of length 2.9 along x (two cells of 1.45): A at
/// rest at x = 0.2, B at x = 1.5 moving at +1. The nearest image of B is 1.3 to the right of
/// A and receding; the image one length to the left, at −1.4, approaches A and touches it
/// when the separation reaches −1, at t = 0.6 exactly, while B is still in its cell (it
/// leaves it only at t = 1.4). Elastic equal masses then exchange velocities.
#[test]
fn collision_through_the_far_image_of_a_two_cell_axis() {
    let inits = [(0.2, 0.0), (1.5, 1.0)].map(|(x, v)| {
        ParticleInit::new(DVec2::new(x, 1.0), 0.5)
            .velocity(DVec2::new(v, 0.0))
            .mass(Mass::Given(1.0))
    });
    let scene = Scene::<DVec2>::builder()
        .domain(DVec2::ZERO, DVec2::new(2.9, 2.0))
        .periodic([true, false])
        .particles(inits)
        .build()
        .unwrap();
    let mut engine = EventDriven::builder(scene, PerfectSlip::new(Restitution::ELASTIC))
        .build()
        .unwrap();
    let hit = loop {
        let ev = engine.step(2.0).unwrap().expect("a collision before t = 2");
        if let EventKind::Collision { .. } = ev.kind {
            break ev.time;
        }
    };
    // The contact time is a root of a quadratic solved to roundoff: 1e-14 of the time.
    assert!((hit - 0.6).abs() < 1e-14, "collision at {hit}, exact 0.6");
}

//! Contact times with parry walls in free flight (no gravity): a sphere thrown at a face,
//! an edge and a vertex of a parry cuboid, fixed and moving, against the closed form.
//!
//! The contact with a feature of a cuboid is where the centre's distance to the feature
//! (a plane, a line, a point) equals the radius: for the centre c + w s (w the velocity
//! relative to the cuboid) and the feature's subspace, |P(c − q) + P(w) s|² = a² with P the
//! projection onto the directions normal to the feature — a quadratic in s, solved here
//! without parry. The tolerance, 1e-12 relative, is a few hundred ulp of the time: the
//! quadratic's root and the engine's answer each carry a few ulp of the coordinates (≈ 4),
//! divided by the approach speed relative to |w| (≥ 0.3 here).

use glam::DVec3;
use granular_collision::PerfectSlip;
use granular_core::Restitution;
use granular_events::{EventDriven, EventKind};
use granular_scene::wall::{Motion, ParryWall};
use granular_scene::{ParticleInit, Scene, SceneWall};

/// Cuboid of half extents (1, 1, 1) centred at the origin.
fn cube(motion: Motion<DVec3>) -> ParryWall<DVec3> {
    let shape = parry3d_f64::shape::Cuboid::new(DVec3::ONE);
    ParryWall::<DVec3>::new(shape, parry3d_f64::math::Pose::IDENTITY).moving(motion)
}

/// First time s ≥ 0 at which |d + w s| = a (d, w already projected), approaching.
fn closed_form(d: DVec3, w: DVec3, a: f64) -> f64 {
    // |w|² s² + 2 (d·w) s + |d|² − a² = 0, the smaller root without cancellation.
    let (qa, qb, qc) = (w.length_squared(), d.dot(w), d.length_squared() - a * a);
    let disc = qb * qb - qa * qc;
    assert!(qb < 0.0 && disc > 0.0, "the case must hit");
    qc / (-qb + disc.sqrt())
}

/// The engine's first wall collision time for a sphere of radius `a` at `x` with `v`.
fn engine_time(x: DVec3, v: DVec3, a: f64, motion: Motion<DVec3>) -> f64 {
    let scene = Scene::<DVec3>::builder()
        .wall(SceneWall::new(cube(motion)))
        .particle(ParticleInit::new(x, a).velocity(v))
        .build()
        .unwrap();
    let law = PerfectSlip::new(Restitution::new(0.5).unwrap());
    let mut engine = EventDriven::builder(scene, law).build().unwrap();
    loop {
        let ev = engine
            .step(100.0)
            .unwrap()
            .expect("an impact before t = 100");
        if let EventKind::WallCollision { .. } = ev.kind {
            return ev.time;
        }
    }
}

/// Face, edge and vertex hits, each with the feature it must meet: the projection keeps
/// the axes along which the centre lies beyond the face at contact.
#[test]
fn parry_contact_times_are_the_roots_of_the_distance() {
    let a = 0.5;
    let fixed = Motion::Fixed;
    let drift = DVec3::new(0.1, -0.05, 0.2);
    let moving = Motion::linear(drift).unwrap();
    let corner = DVec3::ONE;
    let cases = [
        // (start, velocity, axes normal to the feature, wall motion)
        // Oblique onto the top face z = 1.
        (
            DVec3::new(0.1, -0.2, 3.0),
            DVec3::new(0.13, 0.07, -0.9),
            [false, false, true],
            fixed,
        ),
        // Onto the edge x = z = 1 (along y), oblique.
        (
            DVec3::new(3.0, 0.2, 2.5),
            DVec3::new(-1.0, 0.11, -0.7),
            [true, false, true],
            fixed,
        ),
        // Onto the vertex (1, 1, 1).
        (
            DVec3::new(3.0, 2.7, 3.2),
            DVec3::new(-1.0, -0.8, -1.1),
            [true, true, true],
            fixed,
        ),
        // The edge again, the cuboid moving at constant velocity.
        (
            DVec3::new(3.0, 0.2, 2.5),
            DVec3::new(-1.0, 0.11, -0.7),
            [true, false, true],
            moving,
        ),
    ];
    let mut worst: f64 = 0.0;
    for (k, (x, v, normal_axes, motion)) in cases.into_iter().enumerate() {
        let w = v - motion.velocity(0.0);
        let keep = |u: DVec3| {
            DVec3::from_array(core::array::from_fn(|i| {
                if normal_axes[i] { u.to_array()[i] } else { 0.0 }
            }))
        };
        let exact = closed_form(keep(x - corner), keep(w), a);
        // The feature must be the one assumed: the contact point lies on it.
        let hit = x + w * exact;
        for (c, normal) in hit.to_array().into_iter().zip(normal_axes) {
            assert!(
                if normal { c > 1.0 } else { c.abs() < 1.0 },
                "case {k}: contact not on the assumed feature"
            );
        }
        let got = engine_time(x, v, a, motion);
        let rel = (got - exact).abs() / exact;
        eprintln!("parry contact {k}: engine {got:.16}, closed form {exact:.16}, {rel:.1e}");
        worst = worst.max(rel);
    }
    assert!(worst < 1e-12, "contact times off by {worst:e} relative");
}

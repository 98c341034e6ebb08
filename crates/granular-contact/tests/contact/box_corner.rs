//! A disk pressed into the corner of a box by oblique gravity.
//!
//! Reference: momentum balance at rest. Gravity g = (−g_x, −g_y) holds the disk in the
//! lower-left corner; a box wall is a set of faces and the disk touches two of them, whose
//! impulses per step must be m g_x h on the −x face and m g_y h on the −y face, with no
//! penetration of either (a wall answering only its nearest face would let the other one be
//! crossed).

use granular_contact::{ContactDynamics, Frictionless, Partner, Settings};
use granular_core::glam::DVec2;
use granular_scene::wall::{AxisBox, Plane, SceneWall};
use granular_scene::{Engine, Mass, ParticleInit, Scene};

#[test]
fn both_faces_of_the_corner_carry_their_share() {
    let (gx, gy, a, h) = (3.0, 4.0, 0.5, 1e-3);
    let scene = Scene::<DVec2>::builder()
        .gravity(DVec2::new(-gx, -gy))
        .wall(SceneWall::new(
            AxisBox::new(DVec2::ZERO, DVec2::splat(10.0)).unwrap(),
        ))
        .particle(ParticleInit::new(DVec2::splat(a), a).mass(Mass::Given(2.0)))
        .build()
        .unwrap();
    let mut engine = ContactDynamics::builder(
        scene,
        Frictionless::constant(0.0).unwrap(),
        Settings::new(h).tolerance(1e-12),
    )
    .build()
    .unwrap();
    let report = engine.advance_to(0.1).unwrap();
    let m = engine.scene().particles().mass(0);
    let face = |f: usize| {
        engine
            .contacts()
            .iter()
            .find(|c| c.partner() == Partner::Wall { wall: 0, face: f })
            .map_or(0.0, |c| c.impulse().normal)
    };
    let (px, py) = (face(0), face(2));
    eprintln!(
        "box corner: −x face {px:.6e} (m g_x h = {:.6e}), −y face {py:.6e} (m g_y h = {:.6e}), penetration {:.1e}",
        m * gx * h,
        m * gy * h,
        report.max_penetration
    );
    assert!((px - m * gx * h).abs() < 1e-12 * m * gx * h);
    assert!((py - m * gy * h).abs() < 1e-12 * m * gy * h);
    assert!(report.max_penetration < 1e-12);
    assert!(engine.scene().particles().velocities()[0].length() < 1e-12);
}

#[test]
fn walls_report_the_forces_they_take() {
    // A column of 5 beads on a floor between two side walls, under gravity tilted by 10°:
    // at rest the floor takes the weight's component along −y, the right wall its component
    // along +x (momentum balance: the walls take Σ m g), the left wall nothing.
    let (g, m, a, n) = (9.81, 2.0, 0.5, 5);
    let tilt = 10f64.to_radians();
    let gravity = DVec2::new(g * tilt.sin(), -g * tilt.cos());
    let scene = Scene::<DVec2>::builder()
        .gravity(gravity)
        .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::Y).unwrap()))
        .wall(SceneWall::new(
            Plane::new(DVec2::new(-a, 0.0), DVec2::X).unwrap(),
        ))
        .wall(SceneWall::new(
            Plane::new(DVec2::new(a, 0.0), -DVec2::X).unwrap(),
        ))
        .particles((0..n).map(|i| {
            ParticleInit::new(DVec2::new(0.0, a + 2.0 * a * i as f64), a).mass(Mass::Given(m))
        }))
        .build()
        .unwrap();
    let settings = Settings::new(1e-3).tolerance(1e-12).max_iterations(100_000);
    let mut engine =
        ContactDynamics::builder(scene, Frictionless::constant(0.0).unwrap(), settings)
            .build()
            .unwrap();
    engine.advance_to(0.05).unwrap();
    let f = engine.wall_forces();
    let weight = gravity * (m * n as f64);
    eprintln!("wall forces {f:?}, weight {weight:?}");
    let scale = weight.length();
    assert!(
        (f[0] - DVec2::new(0.0, weight.y)).length() < 1e-9 * scale,
        "{:?}",
        f[0]
    );
    assert!(f[1].length() < 1e-9 * scale, "{:?}", f[1]);
    assert!(
        (f[2] - DVec2::new(weight.x, 0.0)).length() < 1e-9 * scale,
        "{:?}",
        f[2]
    );
}

//! Two equal disks meeting through a periodic boundary.
//!
//! Reference: an elastic (e = 1) head-on collision of equal masses exchanges the velocities.
//! Here the disks touch only through the periodic x axis, so the exchange proves that pairs
//! are found and resolved through minimum images, and that the disks wrap back into the box.

use granular_contact::{ContactDynamics, Frictionless, Settings};
use granular_core::glam::DVec2;
use granular_scene::{Engine, ParticleInit, Scene};

#[test]
fn elastic_collision_through_the_periodic_boundary_exchanges_velocities() {
    let l = 10.0;
    let scene = Scene::<DVec2>::builder()
        .domain(DVec2::ZERO, DVec2::splat(l))
        .periodic([true, true])
        // Disk 0 near the left edge moving left, disk 1 near the right edge at rest: they
        // are 0.2 apart through the boundary.
        .particle(ParticleInit::new(DVec2::new(0.6, 5.0), 0.5).velocity(DVec2::new(-1.0, 0.0)))
        .particle(ParticleInit::new(DVec2::new(l - 0.6, 5.0), 0.5))
        .build()
        .unwrap();
    let settings = Settings::new(1e-3).tolerance(1e-14);
    let mut engine =
        ContactDynamics::builder(scene, Frictionless::constant(1.0).unwrap(), settings)
            .build()
            .unwrap();
    engine.advance_to(1.0).unwrap();
    let p = engine.scene().particles();
    let (v0, v1) = (p.velocities()[0], p.velocities()[1]);
    eprintln!(
        "periodic collision: velocities after {v0:?}, {v1:?}; positions {:?}",
        p.positions()
    );
    assert!(v0.length() < 1e-12, "{v0:?}");
    assert!((v1 - DVec2::new(-1.0, 0.0)).length() < 1e-12, "{v1:?}");
    assert!(
        p.positions()
            .iter()
            .all(|x| (0.0..l).contains(&x.x) && (0.0..l).contains(&x.y))
    );
}

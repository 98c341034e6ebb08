//! The stress of a confined packing: 64 polydisperse frictionless disks squeezed into a
//! square of four walls relax to rest. The contact stress over the whole box, wall contacts
//! included, must then equal the boundary traction: σ_xx = F_x/L_y on the right wall and
//! σ_yy = F_y/L_x on the top one (each particle's balance of forces makes Σ b ⊗ f the sum
//! −Σ x_c ⊗ f_c over the wall contacts; docs/theory.md), and it is symmetric (balance of
//! torques). The residual motion after 2 000 contact times at e = 0.3 leaves the kinetic
//! stress and the residual forces below 10⁻⁹ of the pressure, so 10⁻⁶ relative holds with
//! margin.

use glam::DVec2;
use granular_core::rng;
use granular_scene::stress::Region;
use granular_scene::wall::{Plane, SceneWall};
use granular_scene::{Engine, Mass, ParticleInit, Scene};
use granular_soft::SoftEngine;
use granular_soft::law::{LinearSpringDashpot, LinearVariant};
use rand::RngExt;

#[test]
fn contact_stress_of_a_confined_packing_is_the_wall_traction() {
    let (side, tc) = (8.0, 0.05);
    let mut g = rng::stream(17, 0);
    let inits = (0..64).map(|k| {
        let centre = DVec2::new(0.5 + (k % 8) as f64, 0.5 + (k / 8) as f64);
        ParticleInit::new(centre, 0.5 + 0.06 * g.random::<f64>()).mass(Mass::Given(1.0))
    });
    let plane = |p: DVec2, n: DVec2| SceneWall::new(Plane::new(p, n).unwrap());
    let scene = Scene::<DVec2>::builder()
        .wall(plane(DVec2::ZERO, DVec2::X))
        .wall(plane(DVec2::new(side, 0.0), -DVec2::X))
        .wall(plane(DVec2::ZERO, DVec2::Y))
        .wall(plane(DVec2::new(0.0, side), -DVec2::Y))
        .wall_tolerance(0.1)
        .particles(inits)
        .build()
        .unwrap();
    let law = LinearSpringDashpot::from_restitution(0.3, tc, 0.5, LinearVariant::Tensile).unwrap();
    let mut engine = SoftEngine::builder(scene, law, tc / 50.0).build().unwrap();
    engine.advance_to(2000.0 * tc).unwrap();
    // The region holds the whole box, contact points on its walls included.
    let margin = 0.5;
    let region = Region::new(DVec2::splat(-margin), DVec2::splat(side + margin)).unwrap();
    let s = engine.stress(&region);
    let scale = region.volume() / (side * side);
    let (sxx, syy) = (s.contact.get(0, 0) * scale, s.contact.get(1, 1) * scale);
    let loads = engine.wall_loads();
    let (px, py) = (loads[1].force.x / side, loads[3].force.y / side);
    eprintln!(
        "σ_xx = {sxx:.9}, F_x/L = {px:.9} (relative {:.1e}); σ_yy = {syy:.9}, F_y/L = {py:.9} ({:.1e}); kinetic {:.1e}",
        (sxx - px).abs() / px,
        (syy - py).abs() / py,
        s.kinetic.trace() / px
    );
    assert!(
        px > 0.1 && py > 0.1,
        "the packing must be compressed: {px}, {py}"
    );
    assert!((sxx - px).abs() < 1e-6 * px, "{sxx} vs {px}");
    assert!((syy - py).abs() < 1e-6 * py, "{syy} vs {py}");
    let (sxy, syx) = (s.contact.get(0, 1), s.contact.get(1, 0));
    assert!((sxy - syx).abs() < 1e-6 * px, "{sxy} vs {syx}");
    assert!(s.kinetic.trace() < 1e-9 * px, "{:?}", s.kinetic);
    // Opposite walls carry the same load.
    assert!((loads[0].force.x + loads[1].force.x).abs() < 1e-6 * px * side);
}

//! The load on walls: a column of 10 spheres resting on a floor under gravity presses on it
//! with its weight N m g (Newton's third law at rest), applied under the column, so about the
//! origin the torque is x_c × (−W ẑ). Once the motion has damped out (60 s, 10⁴ contact times
//! at e = 0.1) the residual accelerations are far below 10⁻⁶ g, so both agree to 10⁻⁶
//! relative; a side wall nobody touches feels nothing.

use glam::DVec3;
use granular_scene::wall::{Plane, SceneWall};
use granular_scene::{Engine, Mass, ParticleInit, Scene};
use granular_soft::SoftEngine;
use granular_soft::law::{LinearSpringDashpot, LinearVariant};

#[test]
fn a_resting_column_presses_on_the_floor_with_its_weight() {
    let (n, m, g, a, x) = (10usize, 1.0, 9.81, 0.5, 0.3);
    let law =
        LinearSpringDashpot::from_restitution(0.1, 0.01, 0.5 * m, LinearVariant::Tensile).unwrap();
    let scene = Scene::<DVec3>::builder()
        .gravity(DVec3::new(0.0, 0.0, -g))
        .wall(SceneWall::new(
            Plane::new(DVec3::new(-5.0, 0.0, 0.0), DVec3::X).unwrap(),
        ))
        .wall(SceneWall::new(Plane::new(DVec3::ZERO, DVec3::Z).unwrap()))
        .particles((0..n).map(|i| {
            ParticleInit::new(DVec3::new(x, 0.0, a + 2.0 * a * i as f64), a).mass(Mass::Given(m))
        }))
        .build()
        .unwrap();
    let mut engine = SoftEngine::builder(scene, law, 0.01 / 50.0)
        .build()
        .unwrap();
    engine.advance_to(60.0).unwrap();
    let weight = n as f64 * m * g;
    let floor = engine.wall_loads()[1];
    let expect = DVec3::new(0.0, 0.0, -weight);
    let err = (floor.force - expect).length() / weight;
    eprintln!(
        "floor force {:?} vs {expect:?}: relative error {err:.1e}",
        floor.force
    );
    assert!(err < 1e-6, "{:?}", floor.force);
    let torque = DVec3::new(x, 0.0, 0.0).cross(expect);
    let err = (floor.torque - torque).length() / (x * weight);
    assert!(err < 1e-6, "{:?} vs {torque:?}", floor.torque);
    assert_eq!(floor.contacts, 1);
    let side = engine.wall_loads()[0];
    assert_eq!(side.force, DVec3::ZERO);
    assert_eq!(side.contacts, 0);
}

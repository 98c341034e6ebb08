//! Bad input is an error naming the value, never a panic or a silent wrong answer.

use glam::{DVec2, DVec3};
use granular_collision::PerfectSlip;
use granular_core::Restitution;
use granular_events::{CollapseDetector, CollapsePolicy, EventDriven, EventsError};
use granular_scene::wall::Plane;
use granular_scene::{BackwardsInTime, Engine, ParticleInit, Scene, SceneWall};

fn law() -> PerfectSlip {
    PerfectSlip::new(Restitution::new(0.9).unwrap())
}

#[test]
fn overlapping_particles_are_named() {
    let scene = Scene::<DVec3>::builder()
        .particle(ParticleInit::new(DVec3::ZERO, 0.5))
        .particle(ParticleInit::new(DVec3::new(5.0, 0.0, 0.0), 0.5))
        .particle(ParticleInit::new(DVec3::new(5.9, 0.0, 0.0), 0.5))
        .build()
        .unwrap();
    let err = EventDriven::builder(scene, law()).build().unwrap_err();
    match err {
        EventsError::Overlap {
            i: 1,
            j: 2,
            overlap,
            ..
        } => assert!((overlap - 0.1).abs() < 1e-12),
        other => panic!("{other:?}"),
    }
    assert!(
        err_text(
            Scene::<DVec3>::builder()
                .particle(ParticleInit::new(DVec3::ZERO, 0.5))
                .particle(ParticleInit::new(DVec3::new(0.9, 0.0, 0.0), 0.5))
        )
        .contains("particles 0 and 1")
    );
}

fn err_text(b: granular_scene::SceneBuilder<DVec3>) -> String {
    EventDriven::builder(b.build().unwrap(), law())
        .build()
        .unwrap_err()
        .to_string()
}

#[test]
fn particles_inside_a_wall_are_rejected() {
    let scene = Scene::<DVec2>::builder()
        .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::Y).unwrap()))
        .particle(ParticleInit::new(DVec2::new(0.0, 2.0), 0.5))
        .particle(ParticleInit::new(DVec2::new(3.0, 0.3), 0.5))
        .wall_tolerance(1.0)
        .build()
        .unwrap();
    let err = EventDriven::builder(scene, law()).build().unwrap_err();
    assert!(
        matches!(
            err,
            EventsError::OutsideWall {
                index: 1,
                wall: 0,
                ..
            }
        ),
        "{err:?}"
    );
}

#[test]
fn non_finite_state_is_rejected() {
    let mut scene = Scene::<DVec2>::builder()
        .particle(ParticleInit::new(DVec2::ZERO, 0.5))
        .build()
        .unwrap();
    scene.particles_mut().velocities_mut()[0] = DVec2::new(f64::NAN, 0.0);
    let err = EventDriven::builder(scene, law()).build().unwrap_err();
    assert!(
        matches!(
            err,
            EventsError::NotFinite {
                index: 0,
                what: "velocity"
            }
        ),
        "{err:?}"
    );
}

#[test]
fn advancing_into_the_past_is_an_error() {
    let scene = Scene::<DVec2>::builder()
        .particle(ParticleInit::new(DVec2::ZERO, 0.5).velocity(DVec2::X))
        .build()
        .unwrap();
    let mut engine = EventDriven::builder(scene, law()).build().unwrap();
    engine.advance_to(2.0).unwrap();
    let err = engine.advance_to(1.0).unwrap_err();
    assert_eq!(
        err,
        EventsError::BackwardsInTime(BackwardsInTime {
            now: 2.0,
            target: 1.0
        })
    );
    assert!(engine.advance_to(f64::NAN).is_err());
    // Nothing moved backwards: the particle is where free flight puts it at t = 2.
    assert!((engine.scene().particles().positions()[0].x - 2.0).abs() < 1e-15);
}

#[test]
fn invalid_remedies_and_detector_settings_are_rejected() {
    let scene = || {
        Scene::<DVec2>::builder()
            .particle(ParticleInit::new(DVec2::ZERO, 0.5))
            .build()
            .unwrap()
    };
    assert!(
        EventDriven::builder(scene(), law())
            .tc_model(-1.0)
            .build()
            .is_err()
    );
    assert!(
        EventDriven::builder(scene(), law())
            .elastic_below(f64::NAN)
            .build()
            .is_err()
    );
    assert!(
        EventDriven::builder(scene(), law())
            .on_collapse(CollapsePolicy::Tc(0.0))
            .build()
            .is_err()
    );
    assert!(
        EventDriven::builder(scene(), law())
            .wall_lookahead(0.0)
            .build()
            .is_err()
    );
    let e = CollapseDetector::default().shrinking(0, 0.5).unwrap_err();
    assert!(e.to_string().contains("streak"), "{e}");
    assert!(CollapseDetector::default().window(0.0, 3).is_err());
}

#[test]
fn lees_edwards_with_gravity_or_few_cells_and_tiny_periodic_boxes_are_unsupported() {
    let sheared = |side: f64, gravity: f64| {
        Scene::<DVec2>::builder()
            .domain(DVec2::ZERO, DVec2::splat(side))
            .lees_edwards(0.1, 0, 1)
            .gravity(DVec2::new(0.0, -gravity))
            .particle(ParticleInit::new(DVec2::splat(0.5 * side), 0.5))
            .build()
            .unwrap()
    };
    assert!(
        EventDriven::builder(sheared(10.0, 0.0), law())
            .build()
            .is_ok()
    );
    for (side, gravity) in [(10.0, 1.0), (3.5, 0.0)] {
        assert!(matches!(
            EventDriven::builder(sheared(side, gravity), law()).build(),
            Err(EventsError::Unsupported(_))
        ));
    }
    let tiny = Scene::<DVec2>::builder()
        .domain(DVec2::ZERO, DVec2::splat(1.5))
        .periodic([true, true])
        .particle(ParticleInit::new(DVec2::splat(0.7), 0.5))
        .build()
        .unwrap();
    assert!(matches!(
        EventDriven::builder(tiny, law()).build(),
        Err(EventsError::Unsupported(_))
    ));
}

#[test]
fn a_turning_drum_is_refused_by_name_and_a_fixed_one_is_accepted() {
    use granular_scene::wall::Drum;
    let scene = |omega: f64| {
        let drum = Drum::new(DVec2::ZERO, 1.0, 5.0)
            .unwrap()
            .rotating(omega)
            .unwrap();
        Scene::<DVec2>::builder()
            .wall(SceneWall::new(
                Plane::new(DVec2::new(0.0, -10.0), DVec2::Y).unwrap(),
            ))
            .wall(SceneWall::new(drum))
            .particle(ParticleInit::new(DVec2::ZERO, 0.5).velocity(DVec2::new(1.0, 0.0)))
            .build()
            .unwrap()
    };
    // The fixed drum holds the disk: it returns from the far wall, 4.5 away, at t = 4.5.
    let mut fixed = EventDriven::builder(scene(0.0), law()).build().unwrap();
    fixed.advance_to(6.0).unwrap();
    let x = fixed.scene().particles().positions()[0].x;
    // After the bounce at t = 4.5 with e = 0.9 it moves back at 0.9 for 1.5.
    assert!((x - (4.5 - 0.9 * 1.5)).abs() < 1e-9, "{x}");
    let err = EventDriven::builder(scene(0.3), law()).build().unwrap_err();
    assert!(
        matches!(err, EventsError::RotatingWall { wall: 1 }),
        "{err}"
    );
    assert!(err.to_string().contains("wall 1 turns"), "{err}");
}

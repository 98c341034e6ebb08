//! Invalid parameters, overlapping or non-finite start states and failed solves are errors
//! that name the bad value.

use granular_contact::{ContactDynamics, ContactError, Frictionless, NewtonCoulomb, Settings};
use granular_core::glam::DVec2;
use granular_core::{ParameterError, Spinless};
use granular_scene::wall::{Plane, SceneWall};
use granular_scene::{Engine, ParticleInit, Scene};

fn pair(gap: f64) -> Scene<DVec2, Spinless> {
    Scene::<DVec2>::builder()
        .particle(ParticleInit::new(DVec2::ZERO, 0.5))
        .particle(ParticleInit::new(DVec2::new(1.0 + gap, 0.0), 0.5))
        .build()
        .unwrap()
}

fn engine(
    scene: Scene<DVec2, Spinless>,
    settings: Settings,
) -> Result<ContactDynamics<DVec2, Spinless, Frictionless>, ContactError> {
    ContactDynamics::builder(scene, Frictionless::constant(0.5).unwrap(), settings).build()
}

#[test]
fn invalid_restitution_and_friction() {
    let e = Frictionless::constant(1.5).unwrap_err().to_string();
    assert!(e.contains("restitution") && e.contains("1.5"), "{e}");
    assert!(Frictionless::constant(f64::NAN).is_err());
    let mu = NewtonCoulomb::constant(0.5, -0.1).unwrap_err().to_string();
    assert!(mu.contains("friction") && mu.contains("-0.1"), "{mu}");
    assert!(NewtonCoulomb::constant(-0.1, 0.3).is_err());
}

#[test]
fn invalid_settings() {
    let cases: [(Settings, &str); 9] = [
        (Settings::new(0.0), "time step"),
        (Settings::new(f64::NAN), "time step"),
        (Settings::new(1e-3).theta(0.3), "theta"),
        (Settings::new(1e-3).theta(1.2), "theta"),
        (Settings::new(1e-3).tolerance(-1.0), "tolerance"),
        (Settings::new(1e-3).relaxation(2.0), "relaxation"),
        (Settings::new(1e-3).max_iterations(0), "iterations"),
        (
            Settings::new(1e-3).penetration_tolerance(0.0),
            "penetration tolerance",
        ),
        (
            Settings::new(1e-3).position_correction(f64::NAN),
            "position correction",
        ),
    ];
    for (settings, name) in cases {
        let message = engine(pair(0.1), settings).unwrap_err().to_string();
        assert!(message.contains(name), "{message} should name {name}");
    }
    assert!(matches!(
        engine(pair(0.1), Settings::new(1e-3).alert_distance(0.0)),
        Err(ContactError::Parameter(ParameterError::NotPositive {
            name: "alert distance",
            ..
        }))
    ));
}

#[test]
fn overlapping_start_names_the_pair() {
    let err = engine(pair(-0.01), Settings::new(1e-3)).unwrap_err();
    assert!(
        matches!(err, ContactError::Overlap { i: 0, j: 1, overlap, .. } if (overlap - 0.01).abs() < 1e-12),
        "{err}"
    );
    assert!(err.to_string().contains("particles 0 and 1"));
    // Within the tolerance it is accepted.
    assert!(engine(pair(-0.01), Settings::new(1e-3).overlap_tolerance(0.02)).is_ok());
}

#[test]
fn particle_in_a_wall_is_named() {
    let scene = Scene::<DVec2>::builder()
        .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::Y).unwrap()))
        .wall_tolerance(1.0)
        .particle(ParticleInit::new(DVec2::new(0.0, 0.4), 0.5))
        .build()
        .unwrap();
    let err = engine(scene, Settings::new(1e-3)).unwrap_err();
    assert!(
        matches!(
            err,
            ContactError::WallOverlap {
                particle: 0,
                wall: 0,
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn non_finite_state() {
    let mut scene = pair(0.1);
    scene.particles_mut().velocities_mut()[1] = DVec2::new(f64::INFINITY, 0.0);
    let err = engine(scene, Settings::new(1e-3)).unwrap_err();
    assert!(
        matches!(
            err,
            ContactError::NotFinite {
                index: 1,
                what: "velocity",
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn time_never_runs_backwards() {
    let mut e = engine(pair(0.1), Settings::new(1e-3)).unwrap();
    e.advance_to(0.01).unwrap();
    assert!(matches!(
        e.advance_to(0.005),
        Err(ContactError::Backwards(_))
    ));
    assert!(e.advance_to(f64::NAN).is_err());
}

#[test]
fn non_convergence_is_reported_or_an_error() {
    // A cold column of 30 beads needs thousands of sweeps; allow 3.
    let column = || {
        Scene::<DVec2>::builder()
            .gravity(DVec2::new(0.0, -1.0))
            .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::Y).unwrap()))
            .particles((0..30).map(|i| ParticleInit::new(DVec2::new(0.0, 0.5 + i as f64), 0.5)))
            .build()
            .unwrap()
    };
    let settings = Settings::new(1e-3).warm_start(false).max_iterations(3);
    // Accepted only when asked for, and then counted.
    let mut reported = engine(column(), settings.accept_unconverged(true)).unwrap();
    let step = reported.step().unwrap();
    assert!(!step.converged && step.iterations == 3 && step.residual > 1e-8);
    let advanced = reported.advance_to(3e-3).unwrap();
    assert_eq!(advanced.unconverged_steps, 2);
    assert_eq!(reported.totals().unconverged_steps, 3);
    assert_eq!(reported.totals().steps, 3);
    // By default an error.
    let mut failing = engine(column(), settings).unwrap();
    let err = failing.step().unwrap_err();
    assert!(
        matches!(err, ContactError::NotConverged { iterations: 3, .. }),
        "{err}"
    );
    // A residual tolerance the first sweep meets, but a penetration bound it cannot: the
    // error names the predicted depth against the bound.
    let deep = settings.tolerance(1e3).penetration_tolerance(1e-15);
    let step = engine(column(), deep.accept_unconverged(true))
        .unwrap()
        .step()
        .unwrap();
    assert!(!step.converged && step.residual <= 1e3);
    let err = engine(column(), deep).unwrap().step().unwrap_err();
    assert!(
        matches!(err, ContactError::TooDeep { iterations: 3, penetration, tolerance, .. }
            if penetration > tolerance && tolerance.to_bits() == 1e-15f64.to_bits()),
        "{err}"
    );
}

#[test]
fn lees_edwards_is_not_modelled() {
    let scene = Scene::<DVec2>::builder()
        .domain(DVec2::ZERO, DVec2::splat(10.0))
        .lees_edwards(0.1, 0, 1)
        .particle(ParticleInit::new(DVec2::splat(5.0), 0.5))
        .build()
        .unwrap();
    assert!(matches!(
        engine(scene, Settings::new(1e-3)),
        Err(ContactError::Unsupported(_))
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
            .particle(ParticleInit::new(DVec2::ZERO, 0.5))
            .build()
            .unwrap()
    };
    assert!(engine(scene(0.0), Settings::new(1e-3)).is_ok());
    let err = engine(scene(0.3), Settings::new(1e-3)).unwrap_err();
    assert!(
        matches!(err, ContactError::RotatingWall { wall: 1 }),
        "{err}"
    );
    assert!(err.to_string().contains("wall 1 turns"), "{err}");
}

#[test]
fn a_velocity_set_between_steps_is_checked_and_then_taken_by_the_step() {
    let mut e = engine(pair(0.1), Settings::new(1e-3)).unwrap();
    let before = e.scene().particles().velocities().to_vec();
    let err = e.set_velocity(2, DVec2::X, ()).unwrap_err();
    assert!(
        err.to_string().contains("particle index") && err.to_string().contains('2'),
        "{err}"
    );
    let err = e
        .set_velocity(1, DVec2::new(f64::NAN, 0.0), ())
        .unwrap_err();
    assert!(
        matches!(
            err,
            ContactError::NotFinite {
                index: 1,
                what: "velocity",
                ..
            }
        ),
        "{err}"
    );
    assert_eq!(
        e.scene().particles().velocities(),
        &before[..],
        "errors change nothing"
    );
    // Particle 0 sent at 2 towards particle 1 (equal mass, at rest) across a gap of 0.1:
    // free flight until t = 0.05, then an impact that conserves the pair's momentum 2 m.
    e.set_velocity(0, DVec2::new(2.0, 0.0), ()).unwrap();
    e.step().unwrap();
    let x = e.scene().particles().positions()[0].x;
    assert!(
        (x - 2e-3).abs() < 1e-12,
        "free flight over one step: x = {x}"
    );
    e.advance_to(0.2).unwrap();
    let v = e.scene().particles().velocities();
    let momentum = v[0].x + v[1].x;
    assert!((momentum - 2.0).abs() < 1e-9, "momentum {momentum}");
    // Newton's law with e = 0.5: the relative velocity reverses to 0.5 × 2 = 1.
    assert!(((v[1].x - v[0].x) - 1.0).abs() < 1e-6, "{v:?}");
}

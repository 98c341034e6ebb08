//! Bad input gives errors that name the value; too large a step and too soft a contact give
//! the documented errors, and a failed run leaves a finite state.

use glam::DVec2;
use granular_scene::{Engine, Mass, ParticleInit, Scene};
use granular_soft::law::{
    CundallStrack, HertzKuwabaraKono, LinearSpringDashpot, LinearVariant, TangentialStiffness,
};
use granular_soft::{SoftEngine, SoftError};

fn pair(speed: f64) -> Scene<DVec2> {
    Scene::<DVec2>::builder()
        .particle(
            ParticleInit::new(DVec2::new(-0.5, 0.0), 0.5)
                .velocity(DVec2::new(0.5 * speed, 0.0))
                .mass(Mass::Given(1.0)),
        )
        .particle(
            ParticleInit::new(DVec2::new(0.5, 0.0), 0.5)
                .velocity(DVec2::new(-0.5 * speed, 0.0))
                .mass(Mass::Given(1.0)),
        )
        .build()
        .unwrap()
}

#[test]
fn parameters_are_validated_and_named() {
    let t = LinearVariant::Tensile;
    let msg = |e: granular_core::ParameterError| e.to_string();
    assert!(msg(LinearSpringDashpot::new(-1.0, 0.0, t).unwrap_err()).contains("spring constant k"));
    assert!(msg(LinearSpringDashpot::new(1.0, -2.0, t).unwrap_err()).contains("γ"));
    assert!(msg(LinearSpringDashpot::new(f64::INFINITY, 0.0, t).unwrap_err()).contains("finite"));
    assert!(
        msg(LinearSpringDashpot::from_restitution(1.2, 1.0, 1.0, t).unwrap_err()).contains("1.2")
    );
    assert!(
        msg(LinearSpringDashpot::from_restitution(0.0, 1.0, 1.0, t).unwrap_err())
            .contains("(0, 1]")
    );
    let e = CundallStrack::new(TangentialStiffness::Constant(1.0), 0.2, 0.4).unwrap_err();
    assert!(msg(e).contains("μ_d = 0.4"));
    assert!(HertzKuwabaraKono::new(f64::NAN, 0.0).is_err());
    let law = LinearSpringDashpot::new(1e3, 0.0, t).unwrap();
    for dt in [0.0, -1e-3, f64::NAN] {
        let e = SoftEngine::builder(pair(1.0), law, dt).build().unwrap_err();
        assert!(
            matches!(e, SoftError::Parameter(_)) && e.to_string().contains("time step dt"),
            "{e}"
        );
    }
    // Skins: not positive, or a near skin thicker than the skin.
    for (skin, near) in [(0.0, 0.01), (0.1, -0.01), (0.1, f64::NAN), (0.1, 0.2)] {
        let e = SoftEngine::builder(pair(1.0), law, 1e-4)
            .skin(skin)
            .near_skin(near)
            .build()
            .unwrap_err();
        assert!(
            matches!(e, SoftError::Parameter(_)) && e.to_string().contains("skin"),
            "{e}"
        );
    }
    let e = SoftEngine::builder(pair(1.0), law, 1e-4)
        .skin(0.1)
        .near_skin(0.2)
        .build()
        .unwrap_err();
    assert!(
        e.to_string().contains("0.2") && e.to_string().contains("0.1"),
        "{e}"
    );
}

#[test]
fn too_large_a_step_is_refused() {
    // k = 1e3, m* = 0.5: t_c = π √(m*/k) = 0.0702; the limit is t_c/5 = 0.0140.
    let law = LinearSpringDashpot::new(1e3, 0.0, LinearVariant::Tensile).unwrap();
    let e = SoftEngine::builder(pair(1.0), law, 0.02)
        .build()
        .unwrap_err();
    match e {
        SoftError::TimeStepTooLarge { dt, limit, what } => {
            assert!((dt - 0.02).abs() < 1e-15);
            let contact_time = core::f64::consts::PI * (0.5f64 / 1e3).sqrt();
            assert!((limit - contact_time / 5.0).abs() < 1e-15, "{limit}");
            assert!(what.contains("particle 0"), "{what}");
        }
        other => panic!("{other}"),
    }
    assert!(SoftEngine::builder(pair(1.0), law, 0.013).build().is_ok());
}

#[test]
fn too_soft_a_contact_stops_the_run_before_nan() {
    // A soft spring hit hard: the overlap would reach v/ω₀ ≈ 0.7 of the radius. The run stops
    // with OverlapTooLarge once it passes 0.3, and the state stays finite.
    let law = LinearSpringDashpot::new(1e2, 0.0, LinearVariant::Tensile).unwrap();
    let mut engine = SoftEngine::builder(pair(5.0), law, 1e-3).build().unwrap();
    let e = engine.advance_to(1.0).unwrap_err();
    match &e {
        SoftError::OverlapTooLarge {
            overlap,
            radius,
            fraction,
            ..
        } => {
            assert!(*overlap > fraction * radius && *overlap < 0.35);
        }
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("particles 0 and 1"), "{e}");
    let p = engine.scene().particles();
    assert!(
        p.positions()
            .iter()
            .chain(p.velocities())
            .all(|v| v.is_finite())
    );
    // Backwards in time is an error too.
    assert!(engine.advance_to(-1.0).is_err());
}

#[test]
fn empty_and_single_particle_scenes_run() {
    let law = LinearSpringDashpot::new(1e3, 0.0, LinearVariant::Tensile).unwrap();
    let empty = Scene::<DVec2>::builder().build().unwrap();
    let mut e = SoftEngine::builder(empty, law, 1e-3).build().unwrap();
    assert_eq!(e.advance_to(0.1).unwrap().steps, 100);
    let one = Scene::<DVec2>::builder()
        .particle(ParticleInit::new(DVec2::ZERO, 0.5).velocity(DVec2::new(1.0, 0.0)))
        .build()
        .unwrap();
    let mut e = SoftEngine::builder(one, law, 1e-3).build().unwrap();
    e.advance_to(1.0).unwrap();
    // Free flight: x = v t.
    assert!((e.scene().particles().positions()[0].x - 1.0).abs() < 1e-12);
}

//! Bad input is rejected with an error naming the value; nothing returns NaN.

use granular_collision::{
    Body, CollisionError, CollisionLaw, Coulomb, PerfectSlip, Stick, Threshold,
    ViscoelasticRestitution, inverse_inertia,
};
use granular_core::glam::{DVec2, DVec3};
use granular_core::{
    Friction, InertiaFactor, ParameterError, Restitution, Spinless, Spinning,
    TangentialRestitution, UnitVector,
};

fn message<T: std::fmt::Debug>(r: Result<T, impl Into<CollisionError>>) -> String {
    match r {
        Ok(v) => panic!("accepted: {v:?}"),
        Err(e) => e.into().to_string(),
    }
}

#[test]
fn law_parameters_out_of_range_are_named() {
    for (msg, needle) in [
        (message(Restitution::new(1.5)), "1.5"),
        (message(Restitution::new(-0.1)), "-0.1"),
        (message(Restitution::new(f64::NAN)), "NaN"),
        (message(Friction::new(-0.2)), "-0.2"),
        (message(TangentialRestitution::new(1.2)), "1.2"),
        (message(TangentialRestitution::new(-1.01)), "-1.01"),
        (
            message(Threshold::new(Restitution::ELASTIC, -1e-3)),
            "-0.001",
        ),
        (
            message(ViscoelasticRestitution::new(-3e9, 1e-3, 1e-3, 1e-7)),
            "-3000000000",
        ),
        (
            message(ViscoelasticRestitution::new(3e9, 0.0, 1e-3, 1e-7)),
            "radius",
        ),
        (
            message(ViscoelasticRestitution::new(3e9, 1e-3, f64::INFINITY, 1e-7)),
            "inf",
        ),
        (
            message(ViscoelasticRestitution::from_dissipation(-0.5)),
            "-0.5",
        ),
    ] {
        assert!(msg.contains(needle), "{msg:?} should name {needle}");
    }
    let series = ViscoelasticRestitution::from_dissipation(0.2).expect("β");
    let msg = message(series.ensure_accurate_up_to(1.0));
    assert!(msg.contains("0.2") && msg.contains("0.1"), "{msg}");
}

#[test]
fn bad_normals_are_named() {
    let msg = message(UnitVector::new("normal", DVec3::new(1.0, 1.0, 0.0)));
    assert!(msg.contains("normal") && msg.contains("1.414"), "{msg}");
    let msg = message(UnitVector::new("normal", DVec2::new(f64::NAN, 1.0)));
    assert!(msg.contains("normal") && msg.contains("finite"), "{msg}");
    let msg = message(UnitVector::normalize("normal", DVec2::ZERO));
    assert!(msg.contains("normal"), "{msg}");
}

#[test]
fn bad_bodies_are_named() {
    let msg = message(Body::<DVec2, Spinless>::spinless(0.0, 1.0, DVec2::ZERO));
    assert!(msg.contains("mass") && msg.contains('0'), "{msg}");
    let msg = message(Body::<DVec3, Spinless>::spinless(1.0, -2.0, DVec3::ZERO));
    assert!(msg.contains("radius") && msg.contains("-2"), "{msg}");
    let msg = message(Body::<DVec3, Spinless>::spinless(
        1.0,
        1.0,
        DVec3::new(f64::NAN, 0.0, 0.0),
    ));
    assert!(msg.contains("velocity"), "{msg}");
    let q = InertiaFactor::SOLID_SPHERE;
    let msg = message(Body::<DVec3, Spinning>::spinning(
        1.0,
        1.0,
        q,
        DVec3::ZERO,
        DVec3::INFINITY,
    ));
    assert!(msg.contains("angular velocity"), "{msg}");
    assert!(matches!(
        InertiaFactor::new(1.5).map_err(CollisionError::from),
        Err(CollisionError::Parameter(ParameterError::OutOfRange { .. }))
    ));
    let msg = message(inverse_inertia(1.0, f64::NAN, q));
    assert!(msg.contains("radius"), "{msg}");
    // 1/(q m a²) overflows for a vanishingly small body.
    let msg = message(inverse_inertia(1e-200, 1e-100, q));
    assert!(msg.contains("inertia"), "{msg}");
}

#[test]
fn two_immovable_partners_are_rejected() {
    let n = UnitVector::new("normal", DVec2::Y).expect("unit");
    let (a, b) = (
        Body::<DVec2, Spinless>::wall(DVec2::NEG_Y),
        Body::wall(DVec2::Y),
    );
    let err = PerfectSlip::new(Restitution::ELASTIC)
        .collide(&a, &b, n)
        .unwrap_err();
    assert!(matches!(err, CollisionError::BothImmovable { .. }));
    assert!(err.to_string().contains("infinite mass"), "{err}");
    let (a, b) = (
        Body::<DVec2, Spinning>::wall(DVec2::NEG_Y),
        Body::wall(DVec2::Y),
    );
    let err = Stick::new(Restitution::ELASTIC)
        .collide(&a, &b, n)
        .unwrap_err();
    assert!(matches!(err, CollisionError::BothImmovable { .. }), "{err}");
}

#[test]
fn corrupted_body_fields_give_errors_not_nan() {
    let n = UnitVector::new("normal", DVec3::Z).expect("unit");
    let law = Coulomb::new(
        Restitution::new(0.9).expect("e"),
        Friction::new(0.4).expect("μ"),
        TangentialRestitution::new(0.0).expect("β₀"),
    );
    let good = Body::<DVec3, Spinning>::spinning(
        1.0,
        0.5,
        InertiaFactor::SOLID_SPHERE,
        DVec3::new(0.5, 0.0, -1.0),
        DVec3::ZERO,
    )
    .expect("body");
    let wall = Body::wall(DVec3::ZERO);
    type Corruption = fn(&mut Body<DVec3, Spinning>);
    let cases: [(Corruption, &str); 6] = [
        (|b| b.inv_mass = -1.0, "inverse mass"),
        (|b| b.inv_mass = f64::NAN, "inverse mass"),
        (|b| b.radius = -0.5, "radius"),
        (
            |b| b.inv_inertia = f64::INFINITY,
            "inverse moment of inertia",
        ),
        (|b| b.velocity.x = f64::NAN, "contact velocity"),
        (|b| b.omega.y = f64::INFINITY, "contact velocity"),
    ];
    for (corrupt, needle) in cases {
        let mut bad = good;
        corrupt(&mut bad);
        let msg = law.collide(&bad, &wall, n).unwrap_err().to_string();
        assert!(msg.contains(needle), "{msg:?} should name {needle}");
    }
    // An impulse that overflows is reported, not returned as infinity.
    let mut fast = good;
    fast.velocity = DVec3::new(0.0, 0.0, -1e308);
    fast.inv_mass = 1e-10;
    let msg = law.collide(&fast, &wall, n).unwrap_err().to_string();
    assert!(msg.contains("impulse"), "{msg}");
}

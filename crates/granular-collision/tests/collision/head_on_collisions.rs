//! Head-on collisions with exact answers, and pairs that must not interact. Exact (bitwise
//! up to the sign of zero) comparisons use `abs_diff_eq(…, 0.0)`.

use granular_collision::{
    Body, CollisionLaw, Coulomb, PerfectSlip, Regime, RoughSpheres, Stick, Threshold,
};
use granular_core::glam::{DVec2, DVec3};
use granular_core::{
    Friction, InertiaFactor, Restitution, Spinless, Spinning, TangentialRestitution, UnitVector,
};

#[test]
fn elastic_equal_masses_swap_velocities_exactly() {
    // Textbook: an elastic head-on collision of equal masses exchanges the velocities.
    let law = PerfectSlip::new(Restitution::ELASTIC);
    let n = UnitVector::new("normal", DVec3::new(0.0, 0.6, 0.8)).expect("unit");
    for (u, w) in [(3.0, -1.0), (0.0, -2.5), (1.25, 0.5), (-0.75, -4.0)] {
        let mut i = Body::spinless(2.0, 0.5, n.get() * u).expect("i");
        let mut j = Body::spinless(2.0, 0.5, n.get() * w).expect("j");
        let outcome = law.resolve(&mut i, &mut j, n).expect("collision");
        if u < w {
            assert_eq!(outcome.regime, Regime::Sliding);
            assert!(i.velocity.abs_diff_eq(n.get() * w, 0.0), "{:?}", i.velocity);
            assert!(j.velocity.abs_diff_eq(n.get() * u, 0.0), "{:?}", j.velocity);
        } else {
            assert_eq!(outcome.regime, Regime::Separating);
        }
    }
}

#[test]
fn head_on_collision_of_unequal_masses_matches_textbook() {
    // 1D: u_i' = ((m_i − e m_j) u_i + (1 + e) m_j u_j)/(m_i + m_j), and symmetrically.
    let (m_i, m_j, u_i, u_j, e) = (1.0, 3.0, -2.0, 1.0, 0.6);
    let law = PerfectSlip::new(Restitution::new(e).expect("e"));
    let n = UnitVector::new("normal", DVec2::X).expect("unit");
    let mut i = Body::spinless(m_i, 0.1, DVec2::new(u_i, 0.0)).expect("i");
    let mut j = Body::spinless(m_j, 0.2, DVec2::new(u_j, 0.0)).expect("j");
    let outcome = law.resolve(&mut i, &mut j, n).expect("collision");
    let ui2 = ((m_i - e * m_j) * u_i + (1.0 + e) * m_j * u_j) / (m_i + m_j);
    let uj2 = ((m_j - e * m_i) * u_j + (1.0 + e) * m_i * u_i) / (m_i + m_j);
    let lost = 0.5 * m_i * m_j / (m_i + m_j) * (1.0 - e * e) * (u_i - u_j).powi(2);
    assert!((i.velocity.x - ui2).abs() < 1e-14 && (j.velocity.x - uj2).abs() < 1e-14);
    assert!((outcome.dissipated - lost).abs() < 1e-14);
}

#[test]
fn separating_and_grazing_pairs_get_no_impulse() {
    let n = UnitVector::new("normal", DVec3::Z).expect("unit");
    let ball = |v: DVec3, w: DVec3| {
        Body::spinning(1.0, 0.1, InertiaFactor::SOLID_SPHERE, v, w).expect("ball")
    };
    let coulomb = Coulomb::new(
        Restitution::new(0.5).expect("e"),
        Friction::new(0.5).expect("μ"),
        TangentialRestitution::new(0.2).expect("β₀"),
    );
    let rough = RoughSpheres::new(
        Restitution::ELASTIC,
        TangentialRestitution::new(1.0).expect("β"),
    );
    let stick = Stick::new(Restitution::new(0.1).expect("e"));
    // i above j moving up (separating), and moving sideways only (grazing, g·n = 0), with
    // spins that make a tangential slip: still nothing happens.
    for v in [DVec3::new(0.3, 0.0, 1.0), DVec3::new(2.0, -1.0, 0.0)] {
        let (i, j) = (
            ball(v, DVec3::new(0.0, 7.0, 0.0)),
            ball(DVec3::ZERO, DVec3::X),
        );
        for outcome in [
            coulomb.collide(&i, &j, n).expect("ok"),
            rough.collide(&i, &j, n).expect("ok"),
            stick.collide(&i, &j, n).expect("ok"),
        ] {
            assert_eq!(outcome.regime, Regime::Separating);
            assert!(outcome.impulse.abs_diff_eq(DVec3::ZERO, 0.0));
            assert!(outcome.spin_impulse.abs_diff_eq(DVec3::ZERO, 0.0));
            assert_eq!(outcome.dissipated.to_bits(), 0.0f64.to_bits());
        }
    }
}

#[test]
fn ball_on_floor_bounces_with_e_and_threshold_makes_slow_bounces_elastic() {
    // A ball dropped on a floor leaves with e times its impact speed; below v_min, with 1.
    let e = Restitution::new(0.7).expect("e");
    let law = PerfectSlip::new(Threshold::new(e, 0.05).expect("v_min"));
    let n = UnitVector::new("normal", DVec2::Y).expect("unit");
    for (speed, expected) in [(1.0, 0.7), (0.0499, 1.0), (0.05, 0.7)] {
        let mut ball: Body<DVec2, Spinless> =
            Body::spinless(0.3, 0.02, DVec2::new(0.0, -speed)).expect("ball");
        let mut floor = Body::wall(DVec2::ZERO);
        law.resolve(&mut ball, &mut floor, n).expect("bounce");
        assert!(
            (ball.velocity.y - expected * speed).abs() < 1e-15,
            "speed {speed}"
        );
        assert!(floor.velocity.abs_diff_eq(DVec2::ZERO, 0.0));
    }
}

#[test]
fn moving_wall_reflects_in_its_own_frame() {
    // A plate moving up at 0.5 hits a ball falling at 1: relative speed 1.5 → ball leaves
    // at 0.5 + e·1.5 (Galilean invariance of the law).
    let e = 0.8;
    let law = Stick::new(Restitution::new(e).expect("e"));
    let n = UnitVector::new("normal", DVec3::Z).expect("unit");
    let mut ball: Body<DVec3, Spinning> = Body::spinning(
        1.0,
        0.1,
        InertiaFactor::SOLID_SPHERE,
        DVec3::new(0.0, 0.0, -1.0),
        DVec3::ZERO,
    )
    .expect("ball");
    let mut plate = Body::wall(DVec3::new(0.0, 0.0, 0.5));
    law.resolve(&mut ball, &mut plate, n).expect("bounce");
    assert!((ball.velocity.z - (0.5 + e * 1.5)).abs() < 1e-14);
    assert!(plate.velocity.abs_diff_eq(DVec3::new(0.0, 0.0, 0.5), 0.0));
}

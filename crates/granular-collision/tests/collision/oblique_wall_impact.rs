//! Rigid-limit oblique impact of a sphere (or disk, or shell) on a fixed wall under
//! Walton's Coulomb law with β₀ = 0, against rigid-body impact theory (Maw, Barber &
//! Fawcett 1976; the rigid limits quoted in docs/references.md §3 and used by Chung & Ooi 2011):
//!
//! - gross sliding (V_t/V_n ≥ (1 + 1/q) μ (1 + e)): V_t' = V_t − μ(1+e)V_n and
//!   Δω = μ(1+e)V_n/(q a), i.e. (5/2)μ(1+e)V_n/a for a solid sphere;
//! - otherwise the sphere leaves rolling: V_t' = V_t/(1 + q), ω' a = V_t';
//! - the threshold V_t/V_n = 3.5 μ(1+e) for spheres, 3 μ(1+e) for disks.
//!
//! The Chung & Ooi test 4 sweep (aluminium oxide sphere, μ = 0.092, e = 0.98,
//! |v| = 3.9 m/s, incidence 5°–85° from the normal, gross sliding above 32.5°) is compared
//! point by point.

use crate::common;

use common::{Dim, contact_point_velocity, vec};
use granular_collision::{Body, CollisionLaw, Coulomb, Regime};
use granular_core::glam::{DVec2, DVec3};
use granular_core::{
    Friction, InertiaFactor, Restitution, Spinning, TangentialRestitution, UnitVector,
};

/// One impact; returns (V_t', ω' about the axis that turns +x into the wall, regime,
/// tangential contact-point velocity after).
fn impact<V: Dim>(
    mu: f64,
    e: f64,
    q: f64,
    radius: f64,
    speed: f64,
    angle_deg: f64,
) -> (f64, f64, Regime, f64) {
    let (s, c) = angle_deg.to_radians().sin_cos();
    // Wall normal along the last axis (y in 2D, z in 3D), tangential motion along x.
    let up = V::unit(V::DIM - 1);
    let velocity = vec::<V>([speed * s, 0.0, 0.0]) - up * (speed * c);
    let mut ball = Body::<V, Spinning>::spinning(
        0.2618e-3,
        radius,
        InertiaFactor::new(q).expect("q"),
        velocity,
        <V::Angular as common::FromComponents>::from3([0.0; 3]),
    )
    .expect("ball");
    let mut wall = Body::wall(V::ZERO);
    let law = Coulomb::new(
        Restitution::new(e).expect("e"),
        Friction::new(mu).expect("μ"),
        TangentialRestitution::new(0.0).expect("β₀"),
    );
    let n = UnitVector::new("normal", up).expect("unit");
    let outcome = law.resolve(&mut ball, &mut wall, n).expect("impact");
    // The spin that turns the contact point (at −a n) against +x: ω_y in 3D, −ω_z in 2D.
    let omega = {
        let c = <V::Angular as granular_core::Angular>::components(ball.omega);
        if V::DIM == 3 { c[1] } else { -c[2] }
    };
    let slip_after = contact_point_velocity(&ball, &wall, up).get(0);
    (ball.velocity.get(0), omega, outcome.regime, slip_after)
}

/// Rigid-body theory for the same impact.
fn theory(mu: f64, e: f64, q: f64, radius: f64, speed: f64, angle_deg: f64) -> (f64, f64, bool) {
    let (s, c) = angle_deg.to_radians().sin_cos();
    let (v_t, v_n) = (speed * s, speed * c);
    let sliding = v_t / v_n > (1.0 + 1.0 / q) * mu * (1.0 + e);
    if sliding {
        let v_t2 = v_t - mu * (1.0 + e) * v_n;
        (v_t2, mu * (1.0 + e) * v_n / (q * radius), true)
    } else {
        let v_t2 = v_t / (1.0 + q);
        (v_t2, v_t2 / radius, false)
    }
}

fn sweep<V: Dim>(mu: f64, e: f64, q: f64, label: &str) {
    let (radius, speed) = (2.5e-3, 3.9);
    let mut max_err: f64 = 0.0;
    let mut angle = 5.0;
    while angle <= 85.0 + 1e-9 {
        let (v_t2, omega2, regime, slip) = impact::<V>(mu, e, q, radius, speed, angle);
        let (v_t_ref, omega_ref, sliding) = theory(mu, e, q, radius, speed, angle);
        assert_eq!(
            regime,
            if sliding {
                Regime::Sliding
            } else {
                Regime::Sticking
            },
            "{label} at {angle}°"
        );
        let err_v = (v_t2 - v_t_ref).abs() / speed;
        let err_w = (omega2 - omega_ref).abs() * radius / speed;
        max_err = max_err.max(err_v).max(err_w);
        assert!(
            err_v < 1e-13 && err_w < 1e-13,
            "{label} at {angle}°: {err_v:e} {err_w:e}"
        );
        if !sliding {
            // Rolling without slip at the end of a sticking impact.
            assert!(
                slip.abs() < 1e-13 * speed,
                "{label} at {angle}°: slip {slip}"
            );
        } else {
            assert!(slip > 0.0, "{label} at {angle}°: still sliding forward");
        }
        angle += 5.0;
    }
    eprintln!("{label}: max relative error of V_t', a ω' over 5°–85°: {max_err:.2e}");
}

#[test]
fn chung_ooi_test4_sphere_sweep_matches_rigid_body_theory() {
    // Aluminium oxide sphere on an aluminium alloy plate, Chung & Ooi (2011) test 4.
    sweep::<DVec3>(0.092, 0.98, 0.4, "sphere, μ = 0.092, e = 0.98");
}

#[test]
fn disk_and_shell_sweeps_match_rigid_body_theory() {
    sweep::<DVec2>(0.092, 0.98, 0.5, "disk, μ = 0.092, e = 0.98");
    sweep::<DVec3>(0.3, 0.5, 2.0 / 3.0, "spherical shell, μ = 0.3, e = 0.5");
    sweep::<DVec2>(0.3, 0.5, 1.0, "ring, μ = 0.3, e = 0.5");
}

/// The sliding/rolling threshold: just below V_t/V_n = (1 + 1/q) μ (1 + e) the impact sticks,
/// just above it slides. Spheres 3.5 μ(1+e), disks 3 μ(1+e).
fn threshold<V: Dim>(q: f64, factor: f64) {
    let (mu, e) = (0.092, 0.98);
    let critical = factor * mu * (1.0 + e);
    for (ratio, expect) in [
        (critical * (1.0 - 1e-9), Regime::Sticking),
        (critical * (1.0 + 1e-9), Regime::Sliding),
    ] {
        let angle = ratio.atan().to_degrees();
        let (.., regime, _) = impact::<V>(mu, e, q, 2.5e-3, 3.9, angle);
        assert_eq!(regime, expect, "V_t/V_n = {ratio}");
    }
    eprintln!(
        "critical V_t/V_n = {critical:.6} ({:.3}° from the normal)",
        critical.atan().to_degrees()
    );
}

#[test]
fn sliding_rolling_threshold_is_three_and_a_half_mu_one_plus_e_for_spheres() {
    threshold::<DVec3>(0.4, 3.5);
    // Chung & Ooi quote gross sliding above 32.5° for test 4.
    let critical = (3.5f64 * 0.092 * 1.98).atan().to_degrees();
    assert!((critical - 32.5).abs() < 0.05, "{critical}");
}

#[test]
fn sliding_rolling_threshold_is_three_mu_one_plus_e_for_disks() {
    threshold::<DVec2>(0.5, 3.0);
}

#[test]
fn gross_sliding_spin_up_is_five_halves_mu_one_plus_e_vn_over_a() {
    // A steeply grazing sphere: Δω = (5/2) μ (1+e) V_n / a, V_t' = V_t − μ(1+e)V_n.
    let (mu, e, a, speed, angle) = (0.5, 0.7, 0.01, 2.0, 76.0);
    let (v_t2, omega2, regime, _) = impact::<DVec3>(mu, e, 0.4, a, speed, angle);
    let (s, c) = f64::to_radians(angle).sin_cos();
    assert_eq!(regime, Regime::Sliding);
    let omega_ref = 2.5 * mu * (1.0 + e) * speed * c / a;
    let v_ref = speed * s - mu * (1.0 + e) * speed * c;
    let err = ((omega2 - omega_ref) / omega_ref)
        .abs()
        .max(((v_t2 - v_ref) / v_ref).abs());
    eprintln!("grazing 76°, μ = 0.5: relative error {err:.2e}");
    assert!(err < 1e-13);
    // The 76° grazing case is where a known soft code gained energy; here none is gained.
    let m = 1.0;
    let e_in = 0.5 * m * speed * speed;
    let v_n2 = e * speed * c;
    let e_out = 0.5 * m * (v_t2 * v_t2 + v_n2 * v_n2) + 0.5 * 0.4 * m * a * a * omega2 * omega2;
    assert!(e_out < e_in, "{e_out} ≥ {e_in}");
}

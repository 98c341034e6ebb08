//! A disk (2D) and a sphere (3D) released at rest on an inclined plane under gravity.
//!
//! Reference (docs/references.md §4, any mechanics text): a body of inertia factor q = I/(m a²)
//! rolls without slipping at a = g sin θ/(1 + q) iff tan θ ≤ μ (1 + q)/q; above that it
//! slides with a = g (sin θ − μ cos θ) while friction spins it up at
//! α = μ g cos θ/(q a). The contact problem of a single body on a plane is solved exactly by
//! the local solver, so the measured acceleration must agree to roundoff; the test asks
//! 1e-6 relative.

use granular_contact::{ContactDynamics, ContactState, NewtonCoulomb, Settings};
use granular_core::glam::{DVec2, DVec3};
use granular_core::{InertiaFactor, Spinning};
use granular_scene::wall::{ParryVector, Plane, SceneWall};
use granular_scene::{Engine, ParticleInit, Scene};

const G: f64 = 9.81;
const RADIUS: f64 = 0.05;
const DURATION: f64 = 0.4;

struct Outcome {
    acceleration: f64,
    /// a ω / v along the roll: 1 when rolling without slip.
    roll_ratio: f64,
    state: ContactState,
    max_penetration: f64,
}

/// Releases a body on a plane through the origin inclined by `theta` about the z axis.
fn release<V: ParryVector>(theta: f64, mu: f64, h: f64, scheme: f64) -> Outcome {
    let mut normal = V::ZERO;
    normal.set(0, -theta.sin());
    normal.set(1, theta.cos());
    // Downhill: along the plane towards −x.
    let mut downhill = V::ZERO;
    downhill.set(0, -theta.cos());
    downhill.set(1, -theta.sin());
    let mut gravity = V::ZERO;
    gravity.set(1, -G);
    let scene = Scene::<V, Spinning>::builder()
        .gravity(gravity)
        .wall(SceneWall::new(Plane::new(V::ZERO, normal).unwrap()))
        .particle(ParticleInit::new(normal * RADIUS, RADIUS).inertia(InertiaFactor::solid::<V>()))
        .build()
        .unwrap();
    let settings = Settings::new(h).theta(scheme).tolerance(1e-12);
    let law = NewtonCoulomb::constant(0.0, mu).unwrap();
    let mut engine = ContactDynamics::builder(scene, law, settings)
        .build()
        .unwrap();
    let report = engine.advance_to(DURATION).unwrap();
    let p = engine.scene().particles();
    let v = p.velocities()[0].dot(downhill);
    // Contact-point speed from spin: −a ω × n projected downhill.
    let spin_speed = V::spin_velocity(p.omega(0), normal * (-RADIUS)).dot(downhill);
    Outcome {
        acceleration: v / DURATION,
        roll_ratio: -spin_speed / v,
        state: engine.contacts()[0].state(),
        max_penetration: report.max_penetration,
    }
}

fn check_rolls<V: ParryVector>(theta_deg: f64, mu: f64, scheme: f64) {
    let theta = theta_deg.to_radians();
    let q = InertiaFactor::solid::<V>().get();
    assert!(
        theta.tan() <= mu * (1.0 + q) / q,
        "case must be in the rolling regime"
    );
    let o = release::<V>(theta, mu, 1e-3, scheme);
    let expected = G * theta.sin() / (1.0 + q);
    let error = (o.acceleration - expected).abs() / expected;
    eprintln!(
        "incline {}D θ = {theta_deg}° μ = {mu} scheme θ = {scheme}: rolling a = {} (theory {expected}), rel. error {error:.2e}, a ω/v = {}, penetration {:.1e}",
        V::DIM,
        o.acceleration,
        o.roll_ratio,
        o.max_penetration
    );
    assert!(error < 1e-6);
    assert_eq!(o.state, ContactState::Sticking);
    assert!(
        (o.roll_ratio - 1.0).abs() < 1e-6,
        "rolls without slip: {}",
        o.roll_ratio
    );
    assert!(o.max_penetration < 1e-12 * RADIUS);
}

fn check_slides<V: ParryVector>(theta_deg: f64, mu: f64, scheme: f64) {
    let theta = theta_deg.to_radians();
    let q = InertiaFactor::solid::<V>().get();
    assert!(
        theta.tan() > mu * (1.0 + q) / q,
        "case must be in the slipping regime"
    );
    let o = release::<V>(theta, mu, 1e-3, scheme);
    let expected = G * (theta.sin() - mu * theta.cos());
    let error = (o.acceleration - expected).abs() / expected;
    // Spin-up by the friction torque: a ω = μ g cos θ t/q, against v = a_slide t.
    let roll_expected = mu * theta.cos() / q / (theta.sin() - mu * theta.cos());
    eprintln!(
        "incline {}D θ = {theta_deg}° μ = {mu} scheme θ = {scheme}: sliding a = {} (theory {expected}), rel. error {error:.2e}, a ω/v = {} (theory {roll_expected})",
        V::DIM,
        o.acceleration,
        o.roll_ratio
    );
    assert!(error < 1e-6);
    assert_eq!(o.state, ContactState::Sliding);
    assert!((o.roll_ratio - roll_expected).abs() < 1e-6 * roll_expected);
}

#[test]
fn disk_rolls_below_the_threshold() {
    // tan 20° = 0.36 ≤ 0.5 · 3 = 1.5.
    check_rolls::<DVec2>(20.0, 0.5, 1.0);
    check_rolls::<DVec2>(20.0, 0.5, 0.5);
    // Just below the threshold tan θ = μ (1 + q)/q = 3 μ for μ = 0.3: θ = 41.99°.
    check_rolls::<DVec2>(41.9, 0.3, 1.0);
}

#[test]
fn disk_slides_above_the_threshold() {
    check_slides::<DVec2>(42.1, 0.3, 1.0);
    check_slides::<DVec2>(60.0, 0.2, 0.5);
}

#[test]
fn sphere_rolls_below_the_threshold() {
    // tan 30° = 0.58 ≤ 0.3 · 3.5 = 1.05.
    check_rolls::<DVec3>(30.0, 0.3, 1.0);
    check_rolls::<DVec3>(30.0, 0.3, 0.5);
}

#[test]
fn sphere_slides_above_the_threshold() {
    // tan 45° = 1 > 0.2 · 3.5 = 0.7.
    check_slides::<DVec3>(45.0, 0.2, 1.0);
    check_slides::<DVec3>(70.0, 0.5, 0.5);
}

#[test]
fn frictionless_block_slides_at_g_sin_theta() {
    // μ = 0: a = g sin θ and no spin-up at all.
    let o = release::<DVec2>(30f64.to_radians(), 0.0, 1e-3, 1.0);
    let expected = G * 0.5;
    assert!(
        (o.acceleration - expected).abs() < 1e-9 * expected,
        "{}",
        o.acceleration
    );
    assert!(o.roll_ratio.abs() < 1e-12);
}

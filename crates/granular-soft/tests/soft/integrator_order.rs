//! The integrators evaluate walls and Lees–Edwards shifts at the time of the state the forces
//! are taken at: the end of the step for velocity Verlet and Gear (their predicted state), its
//! start for symplectic Euler (forces at (x_n, v_n)). Two consequences are checked:
//!
//! - Galilean invariance: a particle pressed on a floor that moves at constant velocity U,
//!   starting at rest relative to it, follows in the floor's frame the same trajectory, to
//!   roundoff, as on a floor at rest. (Walls at the wrong time level shift every force by
//!   k U dt.)
//! - The order of convergence on a case with a known answer: the pressed particle oscillates
//!   about its static overlap g/ω², ξ(t) = g/ω² + (ξ₀ − g/ω²) cos ωt (linear spring, no
//!   damping, contact never lost). Halving dt divides the error at t = 1.25 periods by 2^p,
//!   p = 1 for symplectic Euler and 2 for velocity Verlet.

use glam::DVec3;
use granular_core::Spinless;
use granular_scene::wall::{Motion, Plane, SceneWall};
use granular_scene::{Engine, Mass, ParticleInit, Scene};
use granular_soft::law::{LinearSpringDashpot, LinearVariant};
use granular_soft::{Integrator, SoftEngine, SymplecticEuler, VelocityVerlet};

const A: f64 = 0.5;
const K: f64 = 1e4;
const G: f64 = 1.0;
// ω = √(k/m) = 100; the initial overlap 1.5 g/ω² keeps the contact (it swings 0.5–1.5 g/ω²).
const XI0: f64 = 1.5 * G / K;

fn pressed(floor_speed: f64) -> Scene<DVec3, Spinless> {
    let floor = Plane::new(DVec3::ZERO, DVec3::Z)
        .unwrap()
        .moving(Motion::linear(DVec3::new(0.0, 0.0, floor_speed)).unwrap());
    Scene::<DVec3>::builder()
        .gravity(DVec3::new(0.0, 0.0, -G))
        .wall(SceneWall::new(floor))
        // The particle starts pressed into the floor.
        .wall_tolerance(1e-3)
        .particle(
            ParticleInit::new(DVec3::new(0.0, 0.0, A - XI0), A)
                .velocity(DVec3::new(0.0, 0.0, floor_speed))
                .mass(Mass::Given(1.0)),
        )
        .build()
        .unwrap()
}

/// Height above the floor (centre minus the floor's offset) at each of `samples` times.
fn relative_heights<I: Integrator<DVec3, Spinless>>(
    integrator: I,
    floor_speed: f64,
    dt: f64,
    samples: &[f64],
) -> Vec<f64> {
    let law = LinearSpringDashpot::new(K, 0.0, LinearVariant::Tensile).unwrap();
    let mut engine = SoftEngine::builder(pressed(floor_speed), law, dt)
        .integrator(integrator)
        .build()
        .unwrap();
    samples
        .iter()
        .map(|&t| {
            engine.advance_to(t).unwrap();
            engine.scene().particles().positions()[0].z - floor_speed * engine.time()
        })
        .collect()
}

#[test]
fn a_moving_floor_gives_the_trajectory_of_a_floor_at_rest() {
    // 400 steps of 1e-4 (0.64 periods), sampled every 50. Roundoff: positions ≈ 0.5 and
    // offsets U t ≤ 0.012 carry ~1e-16 per step, ≲ 1e-13 over 400 steps; a wall one step
    // off would move the overlap by U dt = 3e-5 per step.
    let samples: Vec<f64> = (1..=8).map(|k| k as f64 * 50.0 * 1e-4).collect();
    for (name, rest, moving) in [
        (
            "symplectic Euler",
            relative_heights(SymplecticEuler, 0.0, 1e-4, &samples),
            relative_heights(SymplecticEuler, 0.3, 1e-4, &samples),
        ),
        (
            "velocity Verlet",
            relative_heights(VelocityVerlet::new(), 0.0, 1e-4, &samples),
            relative_heights(VelocityVerlet::new(), 0.3, 1e-4, &samples),
        ),
    ] {
        let worst = rest
            .iter()
            .zip(&moving)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        eprintln!("{name}: moving against resting floor, largest difference {worst:.1e}");
        assert!(worst < 1e-12, "{name}: {worst:e}");
    }
}

/// Error of the height at t = 1.25 periods against the analytic oscillation.
fn error_at<I: Integrator<DVec3, Spinless>>(integrator: I, steps: u32) -> f64 {
    let omega = K.sqrt();
    let t = 1.25 * core::f64::consts::TAU / omega;
    let z = relative_heights(integrator, 0.0, t / f64::from(steps), &[t])[0];
    let static_overlap = G / (omega * omega);
    let exact = A - (static_overlap + (XI0 - static_overlap) * (omega * t).cos());
    (z - exact).abs()
}

#[test]
fn orders_of_convergence() {
    for (name, order, errors) in [
        (
            "symplectic Euler",
            1.0,
            [200, 400, 800].map(|n| error_at(SymplecticEuler, n)),
        ),
        (
            "velocity Verlet",
            2.0,
            [200, 400, 800].map(|n| error_at(VelocityVerlet::new(), n)),
        ),
    ] {
        let rates = [
            (errors[0] / errors[1]).log2(),
            (errors[1] / errors[2]).log2(),
        ];
        eprintln!("{name}: errors {errors:?}, rates {rates:.3?}");
        // The leading error term dominates to a few per cent at 200–800 steps per 1.25
        // periods (the next term is smaller by ω dt ≈ 0.05–0.01).
        for r in rates {
            assert!((r - order).abs() < 0.1, "{name}: rate {r} vs {order}");
        }
    }
}

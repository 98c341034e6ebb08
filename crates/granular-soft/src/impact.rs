//! One impact, measured: the harness behind the Chung & Ooi benchmarks and the `impact`
//! example.
//!
//! A sphere hits a flat wall (the plane z = 0) or a second sphere. The impact is simulated
//! with the soft engine until the contact force has vanished and the bodies separate; the
//! outcome holds the contact time, peak force and overlap, and the rebound.

use glam::DVec3;
use granular_core::{InertiaFactor, Spinning};
use granular_scene::wall::{Plane, SceneWall};
use granular_scene::{Engine, Mass, ParticleInit, Scene};

use crate::engine::SoftEngine;
use crate::error::SoftError;
use crate::integrator::Integrator;
use crate::law::ContactForce;

/// One body of an impact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpactBody {
    /// Radius.
    pub radius: f64,
    /// Mass.
    pub mass: f64,
    /// Velocity before the impact.
    pub velocity: DVec3,
    /// Angular velocity before the impact.
    pub omega: DVec3,
}

impl ImpactBody {
    /// A solid sphere of `radius` and `density`, at rest.
    #[must_use]
    pub fn sphere(radius: f64, density: f64) -> Self {
        Self {
            radius,
            mass: density * 4.0 / 3.0 * core::f64::consts::PI * radius.powi(3),
            velocity: DVec3::ZERO,
            omega: DVec3::ZERO,
        }
    }

    /// With this velocity.
    #[must_use]
    pub fn velocity(mut self, v: DVec3) -> Self {
        self.velocity = v;
        self
    }

    /// With this angular velocity.
    #[must_use]
    pub fn omega(mut self, w: DVec3) -> Self {
        self.omega = w;
        self
    }
}

/// What an impact did. The contact normal is +z (from the wall or the lower sphere towards
/// the first body).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpactOutcome {
    /// Duration of the contact force.
    pub contact_time: f64,
    /// Largest normal force.
    pub peak_force: f64,
    /// Largest overlap.
    pub peak_overlap: f64,
    /// Velocities after the impact (first body, second body; the wall's is zero).
    pub velocity: [DVec3; 2],
    /// Angular velocities after the impact.
    pub omega: [DVec3; 2],
    /// Contact normal at the end (it turns when spheres slide past each other).
    pub normal: DVec3,
}

/// Body `a` falls on the rigid plane z = 0 (it starts touching it, centre at z = a.radius);
/// `step_fraction` sets dt = t_c/`step_fraction` from the law's contact time at the normal
/// speed.
///
/// # Errors
/// Invalid bodies, a law without contact time at that speed, or an engine error.
pub fn wall_impact<L, I>(
    law: L,
    integrator: I,
    a: ImpactBody,
    step_fraction: f64,
) -> Result<ImpactOutcome, SoftError>
where
    L: ContactForce<DVec3, Spinning>,
    I: Integrator<DVec3, Spinning>,
{
    let scene = Scene::<DVec3, Spinning>::builder()
        .wall(SceneWall::new(Plane::new(DVec3::ZERO, DVec3::Z)?))
        .particle(init(a, DVec3::new(0.0, 0.0, a.radius)))
        .build()?;
    let pair = crate::law::PairProperties::wall(a.mass, a.radius);
    run(
        scene,
        law,
        integrator,
        pair,
        -a.velocity.z,
        step_fraction,
        |s| {
            let p = s.particles();
            p.positions()[0].z - a.radius
        },
    )
}

/// Body `a` (above) meets body `b` (below) along z; they start touching.
///
/// # Errors
/// As [`wall_impact`].
pub fn sphere_impact<L, I>(
    law: L,
    integrator: I,
    a: ImpactBody,
    b: ImpactBody,
    step_fraction: f64,
) -> Result<ImpactOutcome, SoftError>
where
    L: ContactForce<DVec3, Spinning>,
    I: Integrator<DVec3, Spinning>,
{
    let scene = Scene::<DVec3, Spinning>::builder()
        .particle(init(a, DVec3::new(0.0, 0.0, a.radius + b.radius)))
        .particle(init(b, DVec3::ZERO))
        .build()?;
    let pair = crate::law::PairProperties::new(a.mass, a.radius, b.mass, b.radius);
    let closing = b.velocity.z - a.velocity.z;
    run(scene, law, integrator, pair, closing, step_fraction, |s| {
        let p = s.particles();
        (p.positions()[0] - p.positions()[1]).length() - a.radius - b.radius
    })
}

fn init(b: ImpactBody, at: DVec3) -> ParticleInit<DVec3> {
    ParticleInit::new(at, b.radius)
        .velocity(b.velocity)
        .omega(b.omega)
        .mass(Mass::Given(b.mass))
        .inertia(InertiaFactor::SOLID_SPHERE)
}

fn run<L, I>(
    scene: Scene<DVec3, Spinning>,
    law: L,
    integrator: I,
    pair: crate::law::PairProperties,
    closing: f64,
    step_fraction: f64,
    gap: impl Fn(&Scene<DVec3, Spinning>) -> f64,
) -> Result<ImpactOutcome, SoftError>
where
    L: ContactForce<DVec3, Spinning>,
    I: Integrator<DVec3, Spinning>,
{
    let closing = granular_core::params::positive("closing speed", closing)?;
    let fraction = granular_core::params::positive("step fraction", step_fraction)?;
    let tc =
        law.contact_time(&pair, closing)
            .ok_or(granular_core::ParameterError::Inconsistent {
                what: format!("the law has no contact time at speed {closing}"),
            })?;
    let dt = tc / fraction;
    let mut engine = SoftEngine::builder(scene, law, dt)
        .integrator(integrator)
        .impact_speed(closing)
        .max_overlap(1.0)
        .build()?;
    let (mut peak_force, mut peak_overlap) = (0.0f64, 0.0f64);
    let mut last_touch = 0.0;
    let mut prev_gap = 0.0;
    let mut touched = false;
    for step in 1..=(100.0 * fraction) as u64 {
        engine.advance_to(step as f64 * dt)?;
        let f = engine.forces()[0].z;
        let g = gap(engine.scene());
        peak_force = peak_force.max(f);
        peak_overlap = peak_overlap.max(-g);
        // A tensile tail (negative force) still counts as contact.
        if f.abs() > 0.0 {
            touched = true;
            last_touch = step as f64 * dt;
        } else if touched {
            // The force ended inside this step: where the overlap crossed zero, or (clipped
            // laws, released while still overlapping) at the last step with force plus half.
            let end = if g > 0.0 && prev_gap < 0.0 {
                last_touch + dt * (-prev_gap / (g - prev_gap))
            } else {
                last_touch + 0.5 * dt
            };
            // Fly on until apart, so the rebound velocities are final.
            let p = engine.scene().particles();
            let n = p.len();
            let velocity = [
                p.velocities()[0],
                if n > 1 {
                    p.velocities()[1]
                } else {
                    DVec3::ZERO
                },
            ];
            let omega = [
                p.omegas()[0],
                if n > 1 { p.omegas()[1] } else { DVec3::ZERO },
            ];
            let normal = if n > 1 {
                (p.positions()[0] - p.positions()[1]).normalize_or(DVec3::Z)
            } else {
                DVec3::Z
            };
            return Ok(ImpactOutcome {
                contact_time: end,
                peak_force,
                peak_overlap,
                velocity,
                omega,
                normal,
            });
        }
        prev_gap = g;
    }
    Err(granular_core::ParameterError::Inconsistent {
        what: "the contact did not end within 100 contact times".into(),
    }
    .into())
}

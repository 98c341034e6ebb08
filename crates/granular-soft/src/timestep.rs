//! Time scales: the contact time of a law in a scene, and the step for a target error.

use granular_core::Spin;
use granular_scene::wall::ParryVector;
use granular_scene::{Engine, Mass, ParticleInit, Scene};

use crate::engine::SoftEngine;
use crate::error::SoftError;
use crate::integrator::Integrator;
use crate::law::{ContactForce, Kinematics, PairProperties};

/// A conservative impact speed for a scene: twice the fastest particle plus the fastest
/// wall, and at least √(4 |g| a_max) (a fall through one diameter). The engine's own check
/// uses the speeds of the current state at every list rebuild instead (see
/// [`SoftError::TimeStepTooLarge`]).
#[must_use]
pub fn default_impact_speed<V: ParryVector, S: Spin>(scene: &Scene<V, S>) -> f64 {
    let p = scene.particles();
    let vmax = p
        .velocities()
        .iter()
        .map(|v| v.length())
        .fold(0.0, f64::max);
    let wmax = scene
        .walls()
        .iter()
        .map(|w| granular_scene::Wall::motion(w).max_speed())
        .fold(0.0, f64::max);
    let amax = p.radii().iter().copied().fold(0.0, f64::max);
    let fall = scene
        .gravity()
        .map_or(0.0, |g| (4.0 * g.length() * amax).sqrt());
    (2.0 * vmax + wmax).max(fall)
}

/// Shortest head-on contact time over the particles of the scene, each against an equal
/// partner and against a wall, at `speed` (`None` if the law has no contact time there,
/// e.g. Hertz at zero speed). This is the head-on part of the engine's check only: the
/// engine also checks every spring of every contact (see
/// [`SoftError::TimeStepTooLarge`]).
#[must_use]
pub fn shortest_contact_time<V: ParryVector, S: Spin, L: ContactForce<V, S>>(
    scene: &Scene<V, S>,
    law: &L,
    wall_law: &L,
    speed: f64,
) -> Option<f64> {
    let p = scene.particles();
    let mut best: Option<f64> = None;
    let has_walls = !scene.walls().is_empty();
    for (&im, &r) in p.inv_masses().iter().zip(p.radii()) {
        if im <= 0.0 {
            continue;
        }
        let m = 1.0 / im;
        let mut consider = |t: Option<f64>| {
            if let Some(t) = t {
                best = Some(best.map_or(t, |b| b.min(t)));
            }
        };
        consider(law.contact_time(&PairProperties::new(m, r, m, r), speed));
        if has_walls {
            consider(wall_law.contact_time(&PairProperties::wall(m, r), speed));
        }
    }
    best
}

/// Restitution and contact time of a simulated head-on collision.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CollisionOutcome {
    /// Normal restitution: separation speed over approach speed at the end of the contact.
    pub restitution: f64,
    /// Duration of the contact force.
    pub contact_time: f64,
    /// Largest overlap.
    pub peak_overlap: f64,
    /// Largest normal force.
    pub peak_force: f64,
}

/// Simulates a head-on collision of two equal particles (mass `mass`, radius `radius`,
/// approach speed `speed`, touching at t = 0) with step `dt`, and measures it.
///
/// The end of the contact is located inside the last step, on the Taylor expansion of the
/// last contact state (acceleration from its force, jerk from the last two): where the
/// overlap returns to zero or, for laws whose force vanishes first, where the law's force
/// stops being positive. The restitution is the relative speed there. This measures the collision the integrator computed, without the O(dt) kick that
/// a force ending inside a step leaves on the free flight afterwards.
///
/// # Errors
/// Invalid values, or an engine error (dt too large, overlap too deep).
pub fn simulate_collision<V: ParryVector, L: ContactForce<V, S>, S: Spin, I: Integrator<V, S>>(
    law: L,
    integrator: I,
    mass: f64,
    radius: f64,
    speed: f64,
    dt: f64,
) -> Result<CollisionOutcome, SoftError> {
    let axis = V::unit(0);
    let a = ParticleInit::new(axis * (-radius), radius)
        .velocity(axis * (0.5 * speed))
        .mass(Mass::Given(mass));
    let b = ParticleInit::new(axis * radius, radius)
        .velocity(axis * (-0.5 * speed))
        .mass(Mass::Given(mass));
    let scene = Scene::<V, S>::builder().particle(a).particle(b).build()?;
    let m_eff = 0.5 * mass;
    let law_end = law.clone();
    let mut engine = SoftEngine::builder(scene, law, dt)
        .integrator(integrator)
        .impact_speed(speed)
        .max_overlap(1.0)
        .build()?;
    let state = |e: &SoftEngine<V, S, L, I>| {
        let p = e.scene().particles();
        let gap = (p.positions()[1] - p.positions()[0]).dot(axis) - 2.0 * radius;
        let closing = (p.velocities()[0] - p.velocities()[1]).dot(axis);
        // Force on particle 0 along −axis is the repulsion.
        let f = -e.forces()[0].dot(axis);
        (-gap, closing, f)
    };
    let (mut peak_overlap, mut peak_force) = (0.0f64, 0.0f64);
    let mut prev = state(&engine);
    let mut prev_force = 0.0;
    let limit = 1_000_000u64;
    for step in 1..=limit {
        engine.advance_to(step as f64 * dt)?;
        let now = state(&engine);
        peak_overlap = peak_overlap.max(now.0);
        peak_force = peak_force.max(now.2);
        let t_prev = (step - 1) as f64 * dt;
        let released = prev.2 > 0.0 && now.2.abs() <= f64::MIN_POSITIVE && now.0 > 0.0;
        if step > 1 && (released || now.0 <= 0.0) {
            // Locate the end inside the step on the Taylor expansion of the last contact
            // state, with the jerk from the last two forces: ξ(τ), ξ̇(τ). The contact ends
            // where ξ returns to zero or, for a force that vanishes first, where the law's
            // force at (ξ(τ), ξ̇(τ)) stops being positive.
            let (x, xd) = (prev.0, prev.1);
            let acc = -prev.2 / m_eff;
            let jerk = (-prev.2 + prev_force) / (m_eff * dt);
            let overlap_at =
                |tau: f64| x + xd * tau + 0.5 * acc * tau * tau + jerk * tau.powi(3) / 6.0;
            let rate_at = |tau: f64| xd + acc * tau + 0.5 * jerk * tau * tau;
            let pair = PairProperties::new(mass, radius, mass, radius);
            let touching = |tau: f64| {
                let overlap = overlap_at(tau);
                if released {
                    let kin = Kinematics {
                        normal: axis,
                        overlap: overlap.max(0.0),
                        rate: rate_at(tau),
                        tangential_velocity: V::ZERO,
                        relative_spin: Default::default(),
                        pair,
                    };
                    overlap > 0.0
                        && law_end.force(&kin, &mut L::History::default(), 0.0).normal > 0.0
                } else {
                    overlap > 0.0
                }
            };
            let (mut lo, mut hi) = (0.0, dt);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if touching(mid) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let tau = 0.5 * (lo + hi);
            return Ok(CollisionOutcome {
                restitution: -rate_at(tau) / speed,
                contact_time: t_prev + tau,
                peak_overlap,
                peak_force,
            });
        }
        prev_force = prev.2;
        prev = now;
    }
    Err(granular_core::ParameterError::Inconsistent {
        what: format!("the collision did not end within {limit} steps of {dt}"),
    }
    .into())
}

/// The largest step t_c/n (n = 5, 6, 8, 10, 13, … growing by ~25%) whose simulated
/// head-on collision has relative errors in e and t_c below `target`, measured against a
/// run at t_c/2000. Returns (dt, error in e, error in t_c).
///
/// # Errors
/// No contact time at this speed, or no step down to t_c/2000 meets the target.
pub fn step_for_error<V: ParryVector, L: ContactForce<V, S>, S: Spin, I: Integrator<V, S>>(
    law: &L,
    integrator: &I,
    mass: f64,
    radius: f64,
    speed: f64,
    target: f64,
) -> Result<(f64, f64, f64), SoftError> {
    let pair = PairProperties::new(mass, radius, mass, radius);
    let tc = law
        .contact_time(&pair, speed)
        .ok_or(granular_core::ParameterError::Inconsistent {
            what: format!("the law has no contact time at speed {speed}"),
        })?;
    let reference = simulate_collision::<V, _, S, _>(
        law.clone(),
        integrator.clone(),
        mass,
        radius,
        speed,
        tc / 2000.0,
    )?;
    let mut n = 5.0f64;
    while n < 2000.0 {
        let got = simulate_collision::<V, _, S, _>(
            law.clone(),
            integrator.clone(),
            mass,
            radius,
            speed,
            tc / n,
        )?;
        let de = (got.restitution - reference.restitution).abs() / reference.restitution;
        let dt_err = (got.contact_time - reference.contact_time).abs() / reference.contact_time;
        if de < target && dt_err < target {
            return Ok((tc / n, de, dt_err));
        }
        n = (n * 1.25).ceil();
    }
    Err(granular_core::ParameterError::Inconsistent {
        what: format!("no step down to t_c/2000 reaches relative error {target}"),
    }
    .into())
}

/// Rayleigh time T_R = π a √(ρ/G)/(0.1631 ν + 0.8766), the period of surface waves that
/// limits steps for Hertzian contacts (common steps 0.01–0.2 T_R).
#[must_use]
pub fn rayleigh_time(radius: f64, density: f64, shear_modulus: f64, poisson: f64) -> f64 {
    core::f64::consts::PI * radius * (density / shear_modulus).sqrt() / (0.1631 * poisson + 0.8766)
}

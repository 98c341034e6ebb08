//! The contact-dynamics engine: Moreau–Jean θ-stepping with a Gauss–Seidel contact solve.

use granular_core::{Angular, ParameterError, Spin, Vector, Xoshiro256PlusPlus, rng};
use granular_scene::wall::{ParryVector, Wall};
use granular_scene::{BackwardsInTime, Engine, Scene};

use crate::builder::ContactBuilder;
use crate::contact::{Contact, MAX_PARTICLES, Partner, detect, end_gaps};
use crate::correction::PositionProjection;
use crate::error::ContactError;
use crate::jacobi::Jacobi;
use crate::law::ContactLaw;
use crate::report::{AdvanceReport, StepReport, Totals};
use crate::settings::Settings;
use crate::settings::Solver;
use crate::shift::{Materials, Shift, prepare};
use crate::solver::{Bodies, Outcome, Stopping, Sweeper, classify, solve, warm_start};

#[cfg(feature = "serde")]
mod checkpoint;

/// Non-smooth contact dynamics of a scene of rigid disks (2D) or spheres (3D).
///
/// Each step of length h (Moreau–Jean, docs/theory.md):
///
/// 1. finds the candidate contacts, pairs and walls closer than the alert distance;
/// 2. adds gravity to the velocities, v_free = v_k + h g;
/// 3. predicts each gap at the end of the step, g_k + h ((1 − θ) U_k + θ U_free); where it
///    closes the contact is *active* and obeys the Newton impact law
///    0 ≤ U_{k+1} + e U_k ⊥ P_n ≥ 0, elsewhere the impulse only keeps the end-of-step gap
///    non-negative;
/// 4. solves all contacts together for the impulses by nonlinear Gauss–Seidel, each contact
///    exactly on its Signorini–Coulomb graph, warm-started from the previous step;
/// 5. moves the particles, q_{k+1} = q_k + h ((1 − θ) v_k + θ v_{k+1}).
///
/// `L` is the law: [`Frictionless`](crate::Frictionless) on any scene, or
/// [`NewtonCoulomb`](crate::NewtonCoulomb), which needs a [`Spinning`](granular_core::Spinning) one.
#[derive(Debug, Clone)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound(
        serialize = "L: serde::Serialize",
        deserialize = "L: serde::Deserialize<'de>"
    ))
)]
pub struct ContactDynamics<V: ParryVector, S: Spin, L> {
    scene: Scene<V, S>,
    law: L,
    settings: Settings,
    alert: f64,
    overlap_tolerance: f64,
    /// The time reported: the end of the last `advance_to` or step.
    time: f64,
    /// The step grid: steps end at `origin + k h`, k counted from `origin` (the start, the
    /// end of a shortened step, or a change of h), not at a time summed step by step, so a
    /// stop on the grid leaves the steps after it as they would have been.
    origin: f64,
    /// Whole steps since [`Self::origin`].
    steps_since: u64,
    inv_mass: Vec<f64>,
    inv_inertia: Vec<S::InvInertia>,
    contacts: Vec<Contact<V>>,
    warm: Vec<(u64, V)>,
    warm_step: f64,
    rng: Option<Xoshiro256PlusPlus>,
    last: StepReport,
    totals: Totals,
    wall_forces: Vec<V>,
    // Scratch of a step.
    trial: Trial<V, S>,
    wall_velocity: Vec<(V, V)>,
    wall_materials: Vec<granular_scene::MaterialId>,
    start_normal: Vec<f64>,
    order: Vec<usize>,
    jacobi: Jacobi<V>,
    projection: PositionProjection<V>,
}

/// What a step computes before it is accepted: the candidate contacts and the particles'
/// new velocities, spins and positions.
#[derive(Debug, Clone)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
struct Trial<V: Vector, S: Spin> {
    contacts: Vec<Contact<V>>,
    velocity: Vec<V>,
    omega: Vec<S::Omega<V>>,
    position: Vec<V>,
}

/// The engine's state between steps, kept by `advance_to` to undo the steps it took before
/// one failed.
#[derive(Debug, Clone)]
struct Saved<V: Vector, S: Spin> {
    positions: Vec<V>,
    velocities: Vec<V>,
    omegas: Vec<S::Omega<V>>,
    contacts: Vec<Contact<V>>,
    warm: Vec<(u64, V)>,
    warm_step: f64,
    rng: Option<Xoshiro256PlusPlus>,
    time: f64,
    origin: f64,
    steps_since: u64,
    last: StepReport,
    totals: Totals,
    wall_forces: Vec<V>,
}

impl<V: ParryVector, S: Spin, L: ContactLaw<S>> ContactDynamics<V, S, L> {
    /// An engine of `scene` under `law` with `settings` (the step h among them), to be
    /// finished by [`ContactBuilder::build`].
    pub fn builder(scene: Scene<V, S>, law: L, settings: Settings) -> ContactBuilder<V, S, L> {
        ContactBuilder::new(scene, law, settings)
    }

    /// The engine at t = 0 ([`ContactBuilder::build`] documents the errors).
    pub(crate) fn new(
        scene: Scene<V, S>,
        law: L,
        settings: Settings,
    ) -> Result<Self, ContactError> {
        settings.validate()?;
        check_solver::<S, L>(&settings)?;
        if scene.boundaries().lees_edwards.is_some() {
            return Err(ContactError::Unsupported("Lees–Edwards boundaries"));
        }
        // Each wall's velocity is taken as one vector for all its contacts: a turning drum's
        // is not.
        if let Some(wall) = scene
            .walls()
            .iter()
            .position(granular_scene::wall::SceneWall::is_rotating)
        {
            return Err(ContactError::RotatingWall { wall });
        }
        let p = scene.particles();
        if p.len() >= MAX_PARTICLES {
            return Err(ContactError::Unsupported("2^31 particles or more"));
        }
        let p = scene.particles();
        check_finite::<V, S>(p.positions(), p.velocities(), p.omegas())?;
        let a_min = p.radii().iter().copied().fold(f64::INFINITY, f64::min);
        let a_min = if a_min.is_finite() { a_min } else { 1.0 };
        let alert = settings.alert_distance.unwrap_or(0.1 * a_min);
        let overlap_tolerance = settings.overlap_tolerance.unwrap_or(1e-9 * a_min);
        let mut contacts = Vec::new();
        detect(&scene, alert, 0.0, &mut contacts)?;
        check_overlaps(&contacts, overlap_tolerance)?;
        let inv_mass = p.inv_masses().to_vec();
        let inv_inertia = p.inv_inertias().to_vec();
        let rng = settings.shuffle.map(|seed| rng::stream(seed, 0));
        let walls = scene.walls().len();
        Ok(Self {
            scene,
            law,
            settings,
            alert,
            overlap_tolerance,
            time: 0.0,
            origin: 0.0,
            steps_since: 0,
            inv_mass,
            inv_inertia,
            contacts: Vec::new(),
            warm: Vec::new(),
            warm_step: settings.step,
            rng,
            last: StepReport::default(),
            totals: Totals::default(),
            wall_forces: vec![V::ZERO; walls],
            trial: Trial {
                contacts: Vec::new(),
                velocity: Vec::new(),
                omega: Vec::new(),
                position: Vec::new(),
            },
            wall_velocity: Vec::new(),
            wall_materials: Vec::new(),
            start_normal: Vec::new(),
            order: Vec::new(),
            jacobi: Jacobi::default(),
            projection: PositionProjection::new(),
        })
    }

    /// Replaces the settings (a new tolerance, step, order…) keeping the state and the
    /// impulses to warm-start from.
    ///
    /// # Errors
    /// An invalid setting, as for [`ContactBuilder::build`].
    pub fn set_settings(&mut self, settings: Settings) -> Result<(), ContactError> {
        settings.validate()?;
        check_solver::<S, L>(&settings)?;
        let a_min = self
            .scene
            .particles()
            .radii()
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        let a_min = if a_min.is_finite() { a_min } else { 1.0 };
        self.alert = settings.alert_distance.unwrap_or(0.1 * a_min);
        self.overlap_tolerance = settings.overlap_tolerance.unwrap_or(1e-9 * a_min);
        self.rng = settings.shuffle.map(|seed| rng::stream(seed, 0));
        if settings.step.to_bits() != self.settings.step.to_bits() {
            // A new step length starts a new grid where the old one stands.
            (self.origin, self.steps_since) = (self.clock(), 0);
        }
        self.settings = settings;
        Ok(())
    }

    /// Sets one particle's velocity and angular velocity between steps: an impulse from
    /// outside the engine, which the next step starts from (its impact law takes the new
    /// velocity as the pre-step one). A scene uses it to change the state of a particle it
    /// re-inserts, as a silo does with a disk that re-enters at the top.
    ///
    /// # Errors
    /// A particle index out of range, or a velocity that is not finite; the engine is then
    /// unchanged.
    pub fn set_velocity(
        &mut self,
        particle: usize,
        velocity: V,
        omega: S::Omega<V>,
    ) -> Result<(), ContactError> {
        let n = self.scene.particles().len();
        if particle >= n {
            return Err(ParameterError::OutOfRange {
                name: "particle index",
                value: particle as f64,
                range: "[0, number of particles)",
            }
            .into());
        }
        let position = self.scene.particles().positions()[particle];
        check_particle::<V, S>(particle, position, velocity, omega)?;
        let (v, w) = self.scene.particles_mut().velocities_and_omegas_mut();
        v[particle] = velocity;
        w[particle] = omega;
        Ok(())
    }

    /// The law.
    #[must_use]
    pub fn law(&self) -> &L {
        &self.law
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// The alert distance in use.
    #[must_use]
    pub fn alert_distance(&self) -> f64 {
        self.alert
    }

    /// The candidate contacts of the last step, with their impulses and end-of-step gaps,
    /// sorted by particle and partner.
    #[must_use]
    pub fn contacts(&self) -> &[Contact<V>] {
        &self.contacts
    }

    /// The frictional contact problem of the last step in local form, u = W r + q, with the
    /// step's impulses as its solution: W assembled from the contact graph and the bodies'
    /// masses and inertias, q the free velocity (the impact law's shift included), μ per
    /// contact, each contact in its frame (n, t₁[, t₂]) (docs/theory.md). Empty before the
    /// first step.
    ///
    /// # Errors
    /// A law with rolling resistance or cohesion, which the local form of FCLIB lacks.
    pub fn local_problem(&self) -> Result<crate::LocalProblem, ContactError> {
        crate::assembly::local_problem::<V, S, L>(
            &self.contacts,
            &self.inv_mass,
            &self.inv_inertia,
            self.time,
        )
    }

    /// The last step's report.
    #[must_use]
    pub fn last_step(&self) -> StepReport {
        self.last
    }

    /// The mean force each wall took over the last step, by wall index: minus the sum of
    /// the impulses of its contacts over the step length (a box's faces summed). Zero
    /// before the first step.
    #[must_use]
    pub fn wall_forces(&self) -> &[V] {
        &self.wall_forces
    }

    /// Steps, sweeps and accepted unconverged steps since the engine was built.
    #[must_use]
    pub fn totals(&self) -> Totals {
        self.totals
    }

    /// The scene, given back.
    #[must_use]
    pub fn into_scene(self) -> Scene<V, S> {
        self.scene
    }

    /// Where the step grid stands: the end of the last step.
    fn clock(&self) -> f64 {
        self.origin + self.steps_since as f64 * self.settings.step
    }

    /// Advances by one step: a whole step h onto the next time of the grid (`to` = `None`),
    /// or a shorter one ending exactly at `to`. Everything is computed into the trial
    /// buffers; the engine's state changes only once the step has succeeded, so an error
    /// leaves it as it was.
    fn step_by(&mut self, to: Option<f64>) -> Result<StepReport, ContactError> {
        let theta = self.settings.theta;
        let t0 = self.clock();
        let (h, t1) = match to {
            None => {
                let h = self.settings.step;
                (h, self.origin + (self.steps_since + 1) as f64 * h)
            }
            Some(t) => (t - t0, t),
        };
        let alert = self.alert.max(2.5 * self.fastest_closing(h) * h);
        let Trial {
            contacts,
            velocity,
            omega,
            position,
        } = &mut self.trial;
        detect(&self.scene, alert, t0, contacts)?;
        let p = self.scene.particles();
        velocity.clear();
        velocity.extend_from_slice(p.velocities());
        omega.clear();
        omega.extend_from_slice(p.omegas());
        let mut bodies = Bodies::<V, S> {
            velocity,
            omega,
            inv_mass: &self.inv_mass,
            inv_inertia: &self.inv_inertia,
        };
        let shift = Shift {
            h,
            theta,
            overlap_tolerance: self.overlap_tolerance,
        };
        self.wall_velocity.clear();
        self.wall_velocity.extend(
            self.scene
                .walls()
                .iter()
                .map(|w| (w.motion().velocity(t0), w.motion().velocity(t1))),
        );
        self.wall_materials.clear();
        self.wall_materials
            .extend(self.scene.walls().iter().map(|w| w.material));
        let materials = Materials {
            particles: self.scene.particles().materials(),
            walls: &self.wall_materials,
        };
        prepare::<V, S, L>(
            contacts,
            &self.law,
            materials,
            shift,
            &self.wall_velocity,
            self.scene.gravity(),
            &mut self.start_normal,
            &mut bodies,
        );
        if self.settings.warm_start {
            let scale = h / self.warm_step;
            warm_start::<V, S, L>(contacts, &self.warm, scale, &mut bodies);
        }
        let mut rng = self.rng.clone();
        let sweeper = match self.settings.solver {
            Solver::GaussSeidel => {
                self.order.clear();
                self.order.extend(0..contacts.len());
                Sweeper::GaussSeidel {
                    order: &mut self.order,
                    rng: &mut rng,
                }
            }
            Solver::Jacobi => {
                self.jacobi
                    .prepare(contacts, self.inv_mass.len(), &self.inv_mass);
                Sweeper::Jacobi(&mut self.jacobi)
            }
        };
        let stop = Stopping {
            tolerance: self.settings.tolerance,
            max_iterations: self.settings.max_iterations,
            depth: self.settings.penetration_tolerance.unwrap_or(f64::INFINITY),
            relaxation: self.settings.relaxation,
            h,
            theta,
        };
        let solved = solve::<V, S, L>(contacts, sweeper, stop, &self.start_normal, &mut bodies)
            .map_err(|residual| ContactError::Diverged { time: t1, residual })?;
        let converged = solved.residual <= stop.tolerance && solved.penetration <= stop.depth;
        if !converged && !self.settings.accept_unconverged {
            return Err(unconverged(t1, solved, stop));
        }
        let mut report = StepReport {
            iterations: solved.iterations,
            residual: solved.residual,
            converged,
            contacts: contacts.len(),
            alert,
            ..StepReport::default()
        };
        classify::<V, S, L>(contacts, stop.tolerance, &bodies, &mut report);

        // Positions, then periodic wrap.
        let boundaries = *self.scene.boundaries();
        let p = self.scene.particles();
        position.clear();
        position.extend(
            p.positions()
                .iter()
                .zip(p.velocities())
                .zip(velocity.iter())
                .map(|((&q, &v0), &v)| q + (v0 * (1.0 - theta) + v * theta) * h),
        );
        if boundaries.any_periodic() {
            for (q, v) in position.iter_mut().zip(velocity.iter_mut()) {
                boundaries.wrap(q, v, t1);
            }
        }

        // End-of-step gaps, and the position correction.
        report.max_penetration = end_gaps(contacts, &self.scene, position, t1);
        report.solver_penetration = report.max_penetration;
        if let Some(depth) = self.settings.position_correction {
            report.correction_sweeps = self.projection.apply(
                contacts,
                &self.scene,
                position,
                velocity,
                &self.inv_mass,
                t1,
                depth,
                self.settings.max_iterations,
            );
            if report.correction_sweeps > 0 {
                report.max_penetration = end_gaps(contacts, &self.scene, position, t1);
            }
        }
        check_finite::<V, S>(position, velocity, omega)?;
        self.commit(h, t1, rng, report);
        (self.origin, self.steps_since) = match to {
            None => (self.origin, self.steps_since + 1),
            Some(t) => (t, 0),
        };
        Ok(report)
    }

    /// The fastest any pair can close, for the alert distance: the fastest particle with the
    /// speed gravity adds in a step, plus the fastest wall.
    fn fastest_closing(&self, h: f64) -> f64 {
        let particles = self
            .scene
            .particles()
            .velocities()
            .iter()
            .map(|v| v.length())
            .fold(0.0, f64::max);
        let walls = self
            .scene
            .walls()
            .iter()
            .map(|w| w.motion().max_speed())
            .fold(0.0, f64::max);
        particles + self.scene.gravity().map_or(0.0, |g| g.length() * h) + walls
    }

    /// Makes the trial state the engine's: positions, velocities, spins, contacts and the
    /// impulses to warm-start the next step from.
    fn commit(&mut self, h: f64, t1: f64, rng: Option<Xoshiro256PlusPlus>, report: StepReport) {
        let particles = self.scene.particles_mut();
        particles
            .positions_mut()
            .copy_from_slice(&self.trial.position);
        let (velocity, omega) = particles.velocities_and_omegas_mut();
        velocity.copy_from_slice(&self.trial.velocity);
        omega.copy_from_slice(&self.trial.omega);
        core::mem::swap(&mut self.contacts, &mut self.trial.contacts);
        self.warm.clear();
        self.warm.extend(
            self.contacts
                .iter()
                .filter(|c| c.impulse.normal + c.hold > 0.0)
                .map(|c| (c.key, c.impulse_vector())),
        );
        self.warm_step = h;
        if !self.wall_forces.is_empty() {
            self.wall_forces.fill(V::ZERO);
            for c in &self.contacts {
                if let Partner::Wall { wall, .. } = c.partner {
                    self.wall_forces[wall] -= c.impulse_vector() * (1.0 / h);
                }
            }
        }
        self.rng = rng;
        self.time = t1;
        self.last = report;
        self.totals.add(report);
    }

    /// Advances by one step of the settings' length.
    ///
    /// # Errors
    /// Non-convergence when the settings make it an error, a diverging solve, or a state
    /// that became non-finite.
    pub fn step(&mut self) -> Result<StepReport, ContactError> {
        self.step_by(None)
    }
}

impl<V: ParryVector, S: Spin, L: ContactLaw<S>> Engine<V, S> for ContactDynamics<V, S, L> {
    type Stats = AdvanceReport;
    type Error = ContactError;

    fn scene(&self) -> &Scene<V, S> {
        &self.scene
    }

    fn time(&self) -> f64 {
        self.time
    }

    /// Takes whole steps of h on the grid of step times, and a last shortened one to end
    /// exactly at `t` unless `t` lies within 10⁻⁹ h of the grid (a step of h(1 − ε) would
    /// rescale the warm start and move the grid: a stop on the grid is invisible to the
    /// run). On an error the engine is as it was before the call, the steps already taken
    /// undone.
    fn advance_to(&mut self, t: f64) -> Result<AdvanceReport, ContactError> {
        BackwardsInTime::check(self.time, t)?;
        let h = self.settings.step;
        let mut report = AdvanceReport::default();
        // Only a call of several steps has steps to undo (one step undoes itself).
        let saved = (t - self.clock() > h * (1.0 + 1e-9)).then(|| self.save());
        loop {
            let next = self.origin + (self.steps_since + 1) as f64 * h;
            let to = if next <= t + 1e-9 * h {
                None
            } else if t - self.clock() > 1e-9 * h {
                Some(t)
            } else {
                // A remainder below 10⁻⁹ h is roundoff of the step count, not a step.
                break;
            };
            match self.step_by(to) {
                Ok(r) => report.add(r),
                Err(e) => {
                    if let Some(saved) = saved {
                        self.roll_back(saved);
                    }
                    return Err(e);
                }
            }
        }
        self.time = t;
        Ok(report)
    }
}

impl<V: ParryVector, S: Spin, L: ContactLaw<S>> ContactDynamics<V, S, L> {
    fn save(&self) -> Saved<V, S> {
        let p = self.scene.particles();
        Saved {
            positions: p.positions().to_vec(),
            velocities: p.velocities().to_vec(),
            omegas: p.omegas().to_vec(),
            contacts: self.contacts.clone(),
            warm: self.warm.clone(),
            warm_step: self.warm_step,
            rng: self.rng.clone(),
            time: self.time,
            origin: self.origin,
            steps_since: self.steps_since,
            last: self.last,
            totals: self.totals,
            wall_forces: self.wall_forces.clone(),
        }
    }

    fn roll_back(&mut self, saved: Saved<V, S>) {
        let particles = self.scene.particles_mut();
        particles.positions_mut().copy_from_slice(&saved.positions);
        let (velocity, omega) = particles.velocities_and_omegas_mut();
        velocity.copy_from_slice(&saved.velocities);
        omega.copy_from_slice(&saved.omegas);
        self.contacts = saved.contacts;
        self.warm = saved.warm;
        self.warm_step = saved.warm_step;
        self.rng = saved.rng;
        self.time = saved.time;
        (self.origin, self.steps_since) = (saved.origin, saved.steps_since);
        self.last = saved.last;
        self.totals = saved.totals;
        self.wall_forces = saved.wall_forces;
    }
}

/// Rolling resistance is solved contact by contact, in the Gauss–Seidel sweep only.
fn check_solver<S: Spin, L: ContactLaw<S>>(settings: &Settings) -> Result<(), ContactError> {
    if L::ROLLING && settings.solver == Solver::Jacobi {
        return Err(ContactError::Unsupported(
            "rolling resistance with the Jacobi solver (use Gauss–Seidel)",
        ));
    }
    Ok(())
}

/// The error of a solve that stopped at the iteration cap.
fn unconverged(time: f64, solved: Outcome, stop: Stopping) -> ContactError {
    if solved.residual <= stop.tolerance {
        ContactError::TooDeep {
            time,
            iterations: solved.iterations,
            penetration: solved.penetration,
            tolerance: stop.depth,
        }
    } else {
        ContactError::NotConverged {
            time,
            iterations: solved.iterations,
            residual: solved.residual,
            tolerance: stop.tolerance,
        }
    }
}

fn check_finite<V: Vector, S: Spin>(
    positions: &[V],
    velocities: &[V],
    omegas: &[S::Omega<V>],
) -> Result<(), ContactError> {
    for (i, (&x, &v)) in positions.iter().zip(velocities).enumerate() {
        check_particle::<V, S>(i, x, v, omegas[i])?;
    }
    Ok(())
}

/// Particle `index`'s state, refused with the first quantity that is not finite.
fn check_particle<V: Vector, S: Spin>(
    index: usize,
    x: V,
    v: V,
    omega: S::Omega<V>,
) -> Result<(), ContactError> {
    let bad = |what: &'static str, value: &dyn core::fmt::Debug| ContactError::NotFinite {
        index,
        what,
        value: format!("{value:?}"),
    };
    if !x.is_finite() {
        return Err(bad("position", &x));
    }
    if !v.is_finite() {
        return Err(bad("velocity", &v));
    }
    let w = S::omega::<V>(omega);
    if S::ROTATES && !w.is_finite() {
        return Err(bad("angular velocity", &w));
    }
    Ok(())
}

fn check_overlaps<V: Vector>(contacts: &[Contact<V>], tolerance: f64) -> Result<(), ContactError> {
    // Contacts are sorted by (i, partner): the first offender is the lowest pair.
    match contacts.iter().find(|c| -c.gap > tolerance) {
        None => Ok(()),
        Some(c) => Err(match c.partner {
            Partner::Particle(j) => ContactError::Overlap {
                i: c.i,
                j,
                overlap: -c.gap,
                tolerance,
            },
            Partner::Wall { wall, .. } => ContactError::WallOverlap {
                particle: c.i,
                wall,
                depth: -c.gap,
                tolerance,
            },
        }),
    }
}

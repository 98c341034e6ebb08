//! Time step, scheme and solver settings.

use granular_core::ParameterError;
use granular_core::params::{in_range, non_negative, positive};

use crate::error::ContactError;

/// How the engine steps and solves. Built with [`Settings::new`] and refined by the setters;
/// [`ContactBuilder::build`](crate::ContactBuilder::build) validates every value.
///
/// ```
/// use granular_contact::Settings;
/// let s = Settings::new(1e-3).theta(0.5).tolerance(1e-10).max_iterations(500).shuffle(7);
/// assert_eq!(s.step(), 1e-3);
/// assert!(s.validate().is_ok());
/// assert!(Settings::new(1e-3).theta(0.3).validate().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    pub(crate) step: f64,
    pub(crate) theta: f64,
    pub(crate) tolerance: f64,
    pub(crate) max_iterations: usize,
    pub(crate) warm_start: bool,
    pub(crate) shuffle: Option<u64>,
    pub(crate) relaxation: f64,
    pub(crate) alert_distance: Option<f64>,
    pub(crate) overlap_tolerance: Option<f64>,
    pub(crate) penetration_tolerance: Option<f64>,
    pub(crate) position_correction: Option<f64>,
    pub(crate) accept_unconverged: bool,
    pub(crate) solver: Solver,
}

/// The iterative method that solves the contacts of a step together; each solves every
/// contact's local problem exactly ([`solve_local`](crate::solve_local)) and stops on the
/// same residual.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Solver {
    /// Nonlinear Gauss–Seidel (NSGS): each contact in turn, from the velocities its
    /// predecessors in the sweep left; shuffled and relaxed as the settings say.
    #[default]
    GaussSeidel,
    /// Damped projected Jacobi: every contact from the same velocities, the changes applied
    /// together and damped by 1/max(k_i, k_j), k the bodies' contact counts. Slower to
    /// converge, but each sweep is independent of the order (docs/theory.md).
    Jacobi,
}

impl Settings {
    /// Time step `h`, θ = 1, tolerance 10⁻⁸, at most 1000 iterations, warm start on, the
    /// contacts swept in a fixed order without relaxation, an alert distance of a tenth of
    /// the smallest radius, a start overlap tolerance of 10⁻⁹ of it, and a solve that stops
    /// at the iteration cap above the tolerance an error.
    #[must_use]
    pub fn new(step: f64) -> Self {
        Self {
            step,
            theta: 1.0,
            tolerance: 1e-8,
            max_iterations: 1000,
            warm_start: true,
            shuffle: None,
            relaxation: 1.0,
            alert_distance: None,
            overlap_tolerance: None,
            penetration_tolerance: None,
            position_correction: None,
            accept_unconverged: false,
            solver: Solver::GaussSeidel,
        }
    }

    /// The θ of the θ-method, in [½, 1]: q_{k+1} = q_k + h ((1 − θ) v_k + θ v_{k+1}).
    #[must_use]
    pub fn theta(mut self, theta: f64) -> Self {
        self.theta = theta;
        self
    }

    /// Stop when the residual (docs/theory.md) falls below this.
    #[must_use]
    pub fn tolerance(mut self, tolerance: f64) -> Self {
        self.tolerance = tolerance;
        self
    }

    /// Iteration cap of the Gauss–Seidel solver (≥ 1).
    #[must_use]
    pub fn max_iterations(mut self, max_iterations: usize) -> Self {
        self.max_iterations = max_iterations;
        self
    }

    /// Start each solve from the previous step's impulses (default) or from zero.
    #[must_use]
    pub fn warm_start(mut self, warm_start: bool) -> Self {
        self.warm_start = warm_start;
        self
    }

    /// Sweep the contacts in a fresh random order every iteration, from this seed.
    #[must_use]
    pub fn shuffle(mut self, seed: u64) -> Self {
        self.shuffle = Some(seed);
        self
    }

    /// Relaxation ω ∈ (0, 2): each local solution r is blended as ω r + (1 − ω) r_old and
    /// projected back onto the cone.
    #[must_use]
    pub fn relaxation(mut self, relaxation: f64) -> Self {
        self.relaxation = relaxation;
        self
    }

    /// Pairs and walls closer than this (surface to surface) are candidate contacts. It must
    /// exceed the distance bodies close in one step.
    #[must_use]
    pub fn alert_distance(mut self, distance: f64) -> Self {
        self.alert_distance = Some(distance);
        self
    }

    /// Largest overlap of the start state that is accepted (a length).
    #[must_use]
    pub fn overlap_tolerance(mut self, tolerance: f64) -> Self {
        self.overlap_tolerance = Some(tolerance);
        self
    }

    /// Also sweep until no contact's end-of-step gap, predicted from the current velocities,
    /// g_k + h((1 − θ)U_k + θU_{k+1}), is below −`depth` (a length). The predicted gap is a
    /// lower bound of the true one for sphere–sphere and plane contacts (|d + δ| ≥ n·(d + δ)),
    /// so this bounds the penetration the step leaves, whatever the residual tolerance; a
    /// solve that stops at the iteration cap above it is unconverged (docs/theory.md).
    #[must_use]
    pub fn penetration_tolerance(mut self, depth: f64) -> Self {
        self.penetration_tolerance = Some(depth);
        self
    }

    /// After each step, remove every overlap deeper than `depth` (a length) by projecting the
    /// positions (frictionless Gauss–Seidel on the normal Delassus operator, at most the
    /// iteration cap of sweeps), leaving the velocities as solved. The overlaps an inexact
    /// velocity solve leaves, of the order of h × tolerance × impulse scale, then cost a few
    /// sweeps instead of a tighter solve (docs/theory.md, post-stabilisation).
    #[must_use]
    pub fn position_correction(mut self, depth: f64) -> Self {
        self.position_correction = Some(depth);
        self
    }

    /// Accept a solve that stops at the iteration cap above the tolerance (or above the
    /// penetration tolerance) instead of returning [`NotConverged`] or [`TooDeep`]. Each such
    /// step says so in its report (`converged: false`) and is counted in
    /// [`AdvanceReport::unconverged_steps`] and the engine's
    /// [`totals`](crate::ContactDynamics::totals).
    ///
    /// [`NotConverged`]: crate::ContactError::NotConverged
    /// [`TooDeep`]: crate::ContactError::TooDeep
    /// [`AdvanceReport::unconverged_steps`]: crate::AdvanceReport::unconverged_steps
    #[must_use]
    pub fn accept_unconverged(mut self, accept: bool) -> Self {
        self.accept_unconverged = accept;
        self
    }

    /// The solver (Gauss–Seidel by default).
    #[must_use]
    pub fn solver(mut self, solver: Solver) -> Self {
        self.solver = solver;
        self
    }

    /// The time step h.
    #[must_use]
    pub fn step(&self) -> f64 {
        self.step
    }

    /// θ.
    #[must_use]
    pub fn theta_value(&self) -> f64 {
        self.theta
    }

    /// The solver tolerance.
    #[must_use]
    pub fn tolerance_value(&self) -> f64 {
        self.tolerance
    }

    /// Checks every value.
    ///
    /// # Errors
    /// A [`ContactError::Parameter`] naming the first bad value.
    pub fn validate(&self) -> Result<(), ContactError> {
        positive("time step", self.step)?;
        in_range("theta", self.theta, 0.5, 1.0, "[1/2, 1]")?;
        positive("solver tolerance", self.tolerance)?;
        if self.max_iterations == 0 {
            return Err(ParameterError::TooFew {
                name: "maximum iterations",
                value: 0,
                min: 1,
            }
            .into());
        }
        let omega = positive("relaxation", self.relaxation)?;
        if omega >= 2.0 {
            return Err(ParameterError::OutOfRange {
                name: "relaxation",
                value: omega,
                range: "(0, 2)",
            }
            .into());
        }
        if let Some(d) = self.alert_distance {
            positive("alert distance", d)?;
        }
        if let Some(t) = self.overlap_tolerance {
            non_negative("overlap tolerance", t)?;
        }
        if let Some(d) = self.penetration_tolerance {
            positive("penetration tolerance", d)?;
        }
        if let Some(d) = self.position_correction {
            positive("position correction depth", d)?;
        }
        Ok(())
    }
}

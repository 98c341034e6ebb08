//! What a step and an `advance_to` report.

/// The solver's account of one time step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StepReport {
    /// Gauss–Seidel sweeps done.
    pub iterations: usize,
    /// Residual reached (docs/theory.md: the De Saxcé natural-map residual, relative).
    pub residual: f64,
    /// Whether the residual fell below the tolerance (and the predicted penetration below
    /// the penetration tolerance, if one is set). A step is unconverged only when the settings
    /// accept it ([`Settings::accept_unconverged`](crate::Settings::accept_unconverged));
    /// otherwise it is an error.
    pub converged: bool,
    /// Candidate contacts (within the alert distance).
    pub contacts: usize,
    /// Contacts without impulse.
    pub open: usize,
    /// Contacts pushing without slip.
    pub sticking: usize,
    /// Contacts pushing and slipping (every pushing frictionless contact that slips).
    pub sliding: usize,
    /// Largest overlap of a candidate contact at the end of the step (a length), after the
    /// position correction if the settings ask for one.
    pub max_penetration: f64,
    /// Largest overlap the velocity solve left, before any position correction.
    pub solver_penetration: f64,
    /// Sweeps of the position correction (0 without one, or when nothing overlapped).
    pub correction_sweeps: usize,
    /// Largest distance of an impulse from its Coulomb cone (an impulse).
    pub max_cone_violation: f64,
    /// The alert distance of the step: the settings' own, or wider when the fastest bodies
    /// could close more than it within the step.
    pub alert: f64,
}

/// What one [`advance_to`](granular_scene::Engine::advance_to) did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AdvanceReport {
    /// Steps taken.
    pub steps: usize,
    /// Sweeps summed over the steps.
    pub iterations: usize,
    /// Most sweeps in one step.
    pub max_iterations: usize,
    /// Largest residual at the end of a step.
    pub max_residual: f64,
    /// Steps that stopped at the iteration cap above the tolerance, accepted because the
    /// settings ask for it.
    pub unconverged_steps: usize,
    /// Largest penetration at the end of a step.
    pub max_penetration: f64,
    /// Largest overlap a velocity solve left, before any position correction.
    pub max_solver_penetration: f64,
    /// Sweeps of the position correction summed over the steps.
    pub correction_sweeps: usize,
    /// Largest cone violation.
    pub max_cone_violation: f64,
    /// The last step's report.
    pub last: StepReport,
}

impl AdvanceReport {
    pub(crate) fn add(&mut self, step: StepReport) {
        self.steps += 1;
        self.iterations += step.iterations;
        self.max_iterations = self.max_iterations.max(step.iterations);
        self.max_residual = self.max_residual.max(step.residual);
        self.unconverged_steps += usize::from(!step.converged);
        self.max_penetration = self.max_penetration.max(step.max_penetration);
        self.max_solver_penetration = self.max_solver_penetration.max(step.solver_penetration);
        self.correction_sweeps += step.correction_sweeps;
        self.max_cone_violation = self.max_cone_violation.max(step.max_cone_violation);
        self.last = step;
    }
}

/// What an engine did since it was built.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Totals {
    /// Steps taken.
    pub steps: u64,
    /// Sweeps summed over the steps.
    pub iterations: u64,
    /// Steps that stopped at the iteration cap above the tolerance and were accepted
    /// ([`Settings::accept_unconverged`](crate::Settings::accept_unconverged)).
    pub unconverged_steps: u64,
}

impl Totals {
    pub(crate) fn add(&mut self, step: StepReport) {
        self.steps += 1;
        self.iterations += step.iterations as u64;
        self.unconverged_steps += u64::from(!step.converged);
    }
}

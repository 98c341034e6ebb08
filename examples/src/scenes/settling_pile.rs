//! A 2D pile of frictionless disks settling onto a floor, by the three granular methods.
//!
//! n disks of radii in [0.8, 1] (mass ∝ a², g = 1, restitution e) start on a loose square
//! lattice of spacing 2.1, jittered sideways, in a box `width` disks wide, and fall. The
//! walls are frictionless and vertical or horizontal, so once the pile is still the floor
//! carries exactly its weight M g (pair forces cancel in the sum; the side walls push
//! sideways only): the floor force against the weight is the method's static error. Also
//! measured: the time to rest (from when the kinetic energy per disk stays below
//! 10⁻⁶ m̄ g ā, sampled every 0.1 √(ā/g)), the bed's packing fraction (disk area over width × 2 × mean centre
//! height, which a uniform bed gives), and the time each method took.
//!
//! The floor force as each method sees it: the soft engine's contact forces at the last
//! step, summed (Σᵢ Fᵢ = the wall forces); contact dynamics' wall impulses of the last step
//! over the step; the event-driven engine's momentum balance over the last 10 % of the run,
//! F̄ = ΔP/Δt + M g (its impulses are instantaneous). The event-driven run needs the TC
//! model to get through the collapse of the pile; it then keeps a residual agitation of
//! elastic collisions and does not come to rest.

use std::path::Path;

use granular::collision::PerfectSlip;
use granular::contact::{ContactDynamics, Frictionless, Partner, Settings};
use granular::core::rand::RngExt;
use granular::core::{Restitution, Spinless, rng};
use granular::events::{CollapsePolicy, EventDriven};
use granular::prelude::*;
use granular::scene::wall::AxisBox;
use granular::scene::{Engine, observables};
use granular::soft::SoftEngine;
use granular::soft::law::{LinearSpringDashpot, LinearVariant};

use super::timing::{Timing, timed};
use crate::Report;

/// Gravity (units of length ā and time √(ā/g)).
const G: f64 = 1.0;

/// Options of the scene.
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct Options {
    /// Number of disks.
    #[arg(long = "particles", default_value_t = Options::default().n)]
    pub n: usize,
    /// Disks per row of the starting lattice (the box's width in lattice spacings).
    #[arg(long, default_value_t = Options::default().width)]
    pub width: usize,
    /// Restitution e, in (0, 1).
    #[arg(long = "restitution", default_value_t = Options::default().e)]
    pub e: f64,
    /// Run length.
    #[arg(long, default_value_t = Options::default().t_end)]
    pub t_end: f64,
    /// Soft contact time.
    #[arg(long = "contact-time", default_value_t = Options::default().soft_contact_time)]
    pub soft_contact_time: f64,
    /// Soft time steps per contact.
    #[arg(long, default_value_t = Options::default().steps_per_contact)]
    pub steps_per_contact: f64,
    /// Moreau–Jean time step.
    #[arg(long, default_value_t = Options::default().contact_step)]
    pub contact_step: f64,
    /// Solver tolerance of contact dynamics.
    #[arg(long, default_value_t = Options::default().tolerance)]
    pub tolerance: f64,
    /// TC duration of the event-driven run.
    #[arg(long = "tc-duration", default_value_t = Options::default().tc)]
    pub tc: f64,
    /// Seed of the jitter and radii.
    #[arg(long, default_value_t = Options::default().seed)]
    pub seed: u64,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            n: 120,
            width: 12,
            e: 0.5,
            t_end: 40.0,
            soft_contact_time: 0.05,
            steps_per_contact: 20.0,
            contact_step: 0.01,
            tolerance: 1e-6,
            tc: 0.01,
            seed: 3,
        }
    }
}

impl Options {
    /// A short version for the tour: 60 disks for 30 time units.
    #[must_use]
    pub fn tour() -> Self {
        Self {
            n: 60,
            width: 10,
            t_end: 30.0,
            ..Self::default()
        }
    }

    /// Checks every option.
    ///
    /// # Errors
    /// The first option out of range, with its value.
    pub fn validate(&self) -> Result<(), String> {
        if self.n < 2 || self.width < 2 {
            return Err(format!(
                "--particles {} --width {}: at least 2 disks and 2 per row",
                self.n, self.width
            ));
        }
        if !(self.e > 0.0 && self.e < 1.0) {
            return Err(format!(
                "--restitution {}: expected a value in (0, 1)",
                self.e
            ));
        }
        for (name, value, max) in [
            ("t-end", self.t_end, 1e4),
            ("contact-time", self.soft_contact_time, 1.0),
            ("contact-step", self.contact_step, 0.5),
            ("tolerance", self.tolerance, 0.1),
            ("tc-duration", self.tc, 1.0),
        ] {
            if !(value > 0.0 && value <= max) {
                return Err(format!("--{name} {value}: expected a value in (0, {max}]"));
            }
        }
        if !(self.steps_per_contact >= 5.0 && self.steps_per_contact <= 1e4) {
            return Err(format!(
                "--steps-per-contact {}: expected 5 to 10⁴",
                self.steps_per_contact
            ));
        }
        Ok(())
    }

    /// The starting scene.
    ///
    /// # Errors
    /// Invalid options.
    pub fn scene<S: granular::core::Spin>(&self) -> Result<Scene<DVec2, S>, String> {
        self.validate()?;
        let mut r = rng::stream(self.seed, 0);
        let spacing = 2.1;
        let rows = self.n.div_ceil(self.width);
        let hi = DVec2::new(spacing * self.width as f64, spacing * (rows as f64 + 2.0));
        let inits: Vec<_> = (0..self.n)
            .map(|k| {
                let (col, row) = ((k % self.width) as f64, (k / self.width) as f64);
                let radius = 0.8 + 0.2 * r.random::<f64>();
                let jitter = (spacing - 2.0 * radius) * (r.random::<f64>() - 0.5);
                ParticleInit::new(
                    DVec2::new(spacing * (col + 0.5) + jitter, spacing * (row + 0.5)),
                    radius,
                )
            })
            .collect();
        Scene::<DVec2, S>::builder()
            .gravity(DVec2::new(0.0, -G))
            .wall(SceneWall::new(
                AxisBox::new(DVec2::ZERO, hi).map_err(|e| e.to_string())?,
            ))
            .particles(inits)
            .build()
            .map_err(|e| e.to_string())
    }
}

/// What one method did.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Short name of the method.
    pub method: &'static str,
    /// Floor (wall) force over the total weight, minus one.
    pub floor_force_error: f64,
    /// First sampled time from which the kinetic energy per disk stays below 10⁻⁶ m̄ g ā to
    /// the end of the run; `None` if it is above at the end.
    pub time_to_rest: Option<f64>,
    /// Kinetic energy per disk at the end, in units of m̄ g ā.
    pub final_kinetic_energy: f64,
    /// Packing fraction of the bed.
    pub packing: f64,
    /// Collisions (event-driven) or time steps.
    pub work: u64,
    /// Wall and CPU time of the run.
    pub timing: Timing,
}

/// Scales of the pile: total weight, mean mass, mean radius.
struct Scales {
    weight: f64,
    mass: f64,
    radius: f64,
}

fn scales<S: granular::core::Spin>(scene: &Scene<DVec2, S>) -> Scales {
    let p = scene.particles();
    let n = p.len() as f64;
    let total: f64 = (0..p.len()).map(|i| p.mass(i)).sum();
    Scales {
        weight: total * G,
        mass: total / n,
        radius: p.radii().iter().sum::<f64>() / n,
    }
}

fn packing<S: granular::core::Spin>(scene: &Scene<DVec2, S>, width: f64) -> f64 {
    let p = scene.particles();
    let mean_y = p.positions().iter().map(|x| x.y).sum::<f64>() / p.len() as f64;
    let area: f64 = p.radii().iter().map(|a| std::f64::consts::PI * a * a).sum();
    area / (width * 2.0 * mean_y)
}

fn width(o: &Options) -> f64 {
    2.1 * o.width as f64
}

/// Samples the kinetic energy every 0.1 while advancing to `t_end`; returns the first time
/// from which it stays below the rest threshold and the final energy (per disk, units
/// m̄ g ā).
fn settle<E: Engine<DVec2, Spinless>>(
    engine: &mut E,
    t_end: f64,
    s: &Scales,
    mut each: impl FnMut(&mut E) -> Result<(), String>,
) -> Result<(Option<f64>, f64), String> {
    let unit = s.mass * G * s.radius;
    let (mut rest, mut energy) = (None, f64::NAN);
    let samples = (t_end / 0.1).round() as usize;
    for k in 1..=samples {
        let t = t_end * k as f64 / samples as f64;
        engine.advance_to(t).map_err(|e| e.to_string())?;
        each(engine)?;
        let p = engine.scene().particles();
        energy = observables::kinetic_energy(p) / p.len() as f64 / unit;
        if energy < 1e-6 {
            rest.get_or_insert(t);
        } else {
            rest = None;
        }
    }
    Ok((rest, energy))
}

/// Soft: tensile linear spring–dashpot with exact e for the mean pair.
///
/// # Errors
/// Invalid options or an engine error.
pub fn soft(o: &Options, contact_time: f64, steps: f64) -> Result<Outcome, String> {
    let scene = o.scene::<Spinless>()?;
    let s = scales(&scene);
    let law = LinearSpringDashpot::from_restitution(
        o.e,
        contact_time,
        0.5 * s.mass,
        LinearVariant::Tensile,
    )
    .map_err(|e| e.to_string())?;
    let mut engine = SoftEngine::builder(scene, law, contact_time / steps)
        .build()
        .map_err(|e| e.to_string())?;
    let (run, timing) = timed(|| settle(&mut engine, o.t_end, &s, |_| Ok(())));
    let (time_to_rest, final_kinetic_energy) = run?;
    let floor: f64 = engine.forces().iter().map(|f| f.y).sum();
    Ok(Outcome {
        method: "soft, linear",
        floor_force_error: floor / s.weight - 1.0,
        time_to_rest,
        final_kinetic_energy,
        packing: packing(engine.scene(), width(o)),
        work: engine.steps(),
        timing,
    })
}

/// Contact dynamics: Moreau–Jean with Newton's law, step `step`, tolerance `tolerance`.
///
/// # Errors
/// Invalid options or an engine error.
pub fn contact(o: &Options, step: f64, tolerance: f64) -> Result<Outcome, String> {
    let scene = o.scene::<Spinless>()?;
    let s = scales(&scene);
    let law = Frictionless::constant(o.e).map_err(|e| e.to_string())?;
    let settings = Settings::new(step)
        .tolerance(tolerance)
        .max_iterations(5000);
    let mut engine = ContactDynamics::builder(scene, law, settings)
        .build()
        .map_err(|e| e.to_string())?;
    let (run, timing) = timed(|| settle(&mut engine, o.t_end, &s, |_| Ok(())));
    let (time_to_rest, final_kinetic_energy) = run?;
    let floor: f64 = engine
        .contacts()
        .iter()
        .filter(|c| matches!(c.partner(), Partner::Wall { .. }))
        .map(|c| c.impulse_vector().y)
        .sum::<f64>()
        / step;
    Ok(Outcome {
        method: "contact dynamics",
        floor_force_error: floor / s.weight - 1.0,
        time_to_rest,
        final_kinetic_energy,
        packing: packing(engine.scene(), width(o)),
        work: (o.t_end / step).round() as u64,
        timing,
    })
}

/// Event-driven with the TC model of duration `tc` from the start.
///
/// # Errors
/// Invalid options or an engine error.
pub fn events(o: &Options, tc: f64) -> Result<Outcome, String> {
    let scene = o.scene::<Spinless>()?;
    let s = scales(&scene);
    let law = PerfectSlip::new(Restitution::new(o.e).map_err(|e| e.to_string())?);
    let mut engine = EventDriven::builder(scene, law)
        .tc_model(tc)
        .on_collapse(CollapsePolicy::Tc(tc))
        .build()
        .map_err(|e| e.to_string())?;
    let window_start = 0.9 * o.t_end;
    let mut momentum = None;
    let (run, timing) = timed(|| {
        settle(&mut engine, o.t_end, &s, |e| {
            if momentum.is_none() && e.time() >= window_start {
                momentum = Some((e.time(), total_momentum(e.scene())));
            }
            Ok(())
        })
    });
    let (time_to_rest, final_kinetic_energy) = run?;
    let (t1, p1) = momentum.ok_or("the run is shorter than its window")?;
    let floor = (total_momentum(engine.scene()) - p1) / (engine.time() - t1) + s.weight;
    Ok(Outcome {
        method: "event-driven, TC",
        floor_force_error: floor / s.weight - 1.0,
        time_to_rest,
        final_kinetic_energy,
        packing: packing(engine.scene(), width(o)),
        work: engine.totals().collisions + engine.totals().wall_collisions,
        timing,
    })
}

fn total_momentum(scene: &Scene<DVec2, Spinless>) -> f64 {
    observables::momentum(scene.particles()).y
}

/// The three methods with the options' settings.
///
/// # Errors
/// Invalid options or an engine error.
pub fn all_methods(o: &Options) -> Result<Vec<Outcome>, String> {
    Ok(vec![
        events(o, o.tc)?,
        soft(o, o.soft_contact_time, o.steps_per_contact)?,
        contact(o, o.contact_step, o.tolerance)?,
    ])
}

/// Runs the scene and returns the report (the pile writes no files; `out` is unused but
/// kept for the scene contract).
///
/// # Errors
/// Invalid options or an engine error.
pub fn run(options: &Options, _out: &Path) -> Result<Report, Box<dyn std::error::Error>> {
    let outcomes = all_methods(options)?;
    let mut report = Report::new();
    report.line("disks", options.n);
    for (key, m) in ["events", "soft", "contact"].iter().zip(&outcomes) {
        report
            .num(&format!("{key}_floor_force_error"), m.floor_force_error, 3)
            .line(
                &format!("{key}_time_to_rest"),
                m.time_to_rest
                    .map_or("never".to_string(), |t| format!("{t:.1}")),
            )
            .num(&format!("{key}_packing"), m.packing, 4)
            .num(&format!("{key}_wall_seconds"), m.timing.wall, 3);
    }
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contact_dynamics_pile_rests_on_a_floor_that_carries_its_weight() {
        // Frictionless walls: at rest the floor force is the total weight (statics).
        let o = Options::tour();
        let m = contact(&o, o.contact_step, o.tolerance).unwrap();
        assert!(m.time_to_rest.is_some());
        assert!(m.floor_force_error.abs() < 1e-3, "{}", m.floor_force_error);
        // Disks of radii in [0.8, 1]: a disordered bed between loose and dense packing.
        assert!(m.packing > 0.7 && m.packing < 0.91, "{}", m.packing);
    }
}

//! Dilute homogeneous cooling of inelastic disks by the three granular methods, against
//! Haff's law.
//!
//! A periodic box of n disks of unit diameter and mass at packing fraction η, temperature
//! T₀ = 1, restitution e: while the gas stays homogeneous, T(t) = T₀/(1 + t/t₀)² with
//! 1/t₀ = (1 − e²) ω_E(T₀)/(2d) and the Enskog collision frequency
//! ω_E = 2n(1 − 7η/16)/(1 − η)² √(πT) in 2D (docs/references.md §2). The same initial gas (random
//! sequential addition, Maxwell–Boltzmann velocities) runs event-driven, soft (tensile
//! linear spring–dashpot with exact e, contact time a fraction of the mean free time) and
//! by contact dynamics (Moreau–Jean with Newton's law); each is sampled at logarithmically
//! spaced times up to `t_end` t₀ and scored by its worst relative deviation from Haff's law.

use std::fmt::Write as _;
use std::path::Path;

use granular::collision::PerfectSlip;
use granular::contact::{ContactDynamics, Frictionless, Settings};
use granular::core::Restitution;
use granular::events::EventDriven;
use granular::events::gas::periodic_gas;
use granular::prelude::*;
use granular::scene::{Engine, observables};
use granular::soft::SoftEngine;
use granular::soft::law::{LinearSpringDashpot, LinearVariant};

use super::timing::{Timing, timed};
use crate::Report;
use crate::svg::{Plot, Series, Style};

/// Options of the scene.
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct Options {
    /// Number of disks.
    #[arg(long = "particles", default_value_t = Options::default().n)]
    pub n: usize,
    /// Packing fraction η.
    #[arg(long, default_value_t = Options::default().packing)]
    pub packing: f64,
    /// Restitution e, in (0, 1).
    #[arg(long = "restitution", default_value_t = Options::default().e)]
    pub e: f64,
    /// Run length in units of Haff's time t₀.
    #[arg(long, default_value_t = Options::default().t_end)]
    pub t_end: f64,
    /// Soft contact time in units of the mean free time 1/ω_E(T₀).
    #[arg(long = "contact-time", default_value_t = Options::default().soft_contact_time)]
    pub soft_contact_time: f64,
    /// Soft time steps per contact.
    #[arg(long, default_value_t = Options::default().steps_per_contact)]
    pub steps_per_contact: f64,
    /// Moreau–Jean time step in units of the mean free time.
    #[arg(long, default_value_t = Options::default().contact_step)]
    pub contact_step: f64,
    /// Seed of the initial gas.
    #[arg(long, default_value_t = Options::default().seed)]
    pub seed: u64,
    /// Sampled times.
    #[arg(long, default_value_t = Options::default().samples)]
    pub samples: usize,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            n: 2000,
            packing: 0.05,
            e: 0.9,
            t_end: 1.0,
            soft_contact_time: 0.02,
            steps_per_contact: 20.0,
            contact_step: 0.01,
            seed: 1,
            samples: 25,
        }
    }
}

impl Options {
    /// A short version for the tour: 500 disks to a quarter of t₀.
    #[must_use]
    pub fn tour() -> Self {
        Self {
            n: 500,
            t_end: 0.25,
            samples: 12,
            ..Self::default()
        }
    }

    /// Checks every option.
    ///
    /// # Errors
    /// The first option out of range, with its value.
    pub fn validate(&self) -> Result<(), String> {
        if self.n < 50 {
            return Err(format!("--particles {}: at least 50 disks", self.n));
        }
        if !(self.packing > 0.0 && self.packing <= 0.3) {
            return Err(format!(
                "--packing {}: a dilute gas, in (0, 0.3]",
                self.packing
            ));
        }
        if !(self.e > 0.0 && self.e < 1.0) {
            return Err(format!(
                "--restitution {}: expected a value in (0, 1)",
                self.e
            ));
        }
        for (name, value) in [
            ("t-end", self.t_end),
            ("contact-time", self.soft_contact_time),
            ("contact-step", self.contact_step),
        ] {
            if !(value > 0.0 && value <= 10.0) {
                return Err(format!("--{name} {value}: expected a value in (0, 10]"));
            }
        }
        if !(self.steps_per_contact >= 5.0 && self.steps_per_contact <= 1e4) {
            return Err(format!(
                "--steps-per-contact {}: expected 5 to 10⁴",
                self.steps_per_contact
            ));
        }
        if self.samples < 2 {
            return Err(format!("--samples {}: at least 2", self.samples));
        }
        Ok(())
    }
}

/// The gas and its Haff reference.
#[derive(Debug, Clone)]
pub struct Gas {
    /// The initial scene (periodic, unit diameter and mass).
    pub scene: Scene<DVec2>,
    /// Initial temperature T₀ (measured).
    pub temperature: f64,
    /// Enskog collision frequency ω_E(T₀).
    pub collision_frequency: f64,
    /// Haff's time t₀.
    pub haff_time: f64,
}

impl Gas {
    /// The gas of the options.
    ///
    /// # Errors
    /// Invalid options.
    pub fn new(o: &Options) -> Result<Self, String> {
        o.validate()?;
        let scene =
            periodic_gas::<DVec2>(o.n, 0.5, o.packing, 1.0, o.seed).map_err(|e| e.to_string())?;
        let (lo, hi) = scene
            .boundaries()
            .domain
            .ok_or("periodic gas has a domain")?;
        let area = (hi.x - lo.x) * (hi.y - lo.y);
        let density = scene.particles().len() as f64 / area;
        let temperature = observables::granular_temperature(scene.particles());
        let eta = o.packing;
        let omega = 2.0 * density * (1.0 - 7.0 * eta / 16.0) / (1.0 - eta).powi(2)
            * (std::f64::consts::PI * temperature).sqrt();
        Ok(Self {
            scene,
            temperature,
            collision_frequency: omega,
            haff_time: 4.0 / ((1.0 - o.e * o.e) * omega),
        })
    }

    /// Haff's T(t).
    #[must_use]
    pub fn haff(&self, t: f64) -> f64 {
        self.temperature / (1.0 + t / self.haff_time).powi(2)
    }

    /// The sample times: logarithmic from 10⁻² t_end to t_end (in units of t₀).
    #[must_use]
    pub fn times(&self, o: &Options) -> Vec<f64> {
        (0..o.samples)
            .map(|k| {
                let f = k as f64 / (o.samples - 1) as f64;
                o.t_end * self.haff_time * 100f64.powf(f - 1.0)
            })
            .collect()
    }
}

/// One method's cooling curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Short name of the method.
    pub method: &'static str,
    /// (t, T) at the sample times.
    pub samples: Vec<(f64, f64)>,
    /// Largest |T/T_Haff − 1| over the samples.
    pub worst_deviation: f64,
    /// Collisions (event-driven) or time steps (soft, contact dynamics).
    pub work: u64,
    /// Wall and CPU time of the run.
    pub timing: Timing,
}

impl Outcome {
    /// Largest |T/T_ref − 1| against another run at the same sample times (the event-driven
    /// run: the exact hard-disk dynamics of the same initial gas, which Haff's law with the
    /// Enskog frequency only approximates).
    #[must_use]
    pub fn worst_deviation_from(&self, reference: &Outcome) -> f64 {
        self.samples
            .iter()
            .zip(&reference.samples)
            .map(|(a, b)| (a.1 / b.1 - 1.0).abs())
            .fold(0.0, f64::max)
    }
}

fn score(gas: &Gas, samples: &[(f64, f64)]) -> f64 {
    samples
        .iter()
        .map(|&(t, temp)| (temp / gas.haff(t) - 1.0).abs())
        .fold(0.0, f64::max)
}

/// Runs `engine` through the sample times.
fn cool<E: Engine<DVec2, granular::core::Spinless>>(
    engine: &mut E,
    times: &[f64],
) -> Result<Vec<(f64, f64)>, String> {
    times
        .iter()
        .map(|&t| {
            engine.advance_to(t).map_err(|e| e.to_string())?;
            Ok((
                t,
                observables::granular_temperature(engine.scene().particles()),
            ))
        })
        .collect()
}

/// Event-driven, exact binary collisions.
///
/// # Errors
/// Invalid options or an engine error.
pub fn events(o: &Options, gas: &Gas) -> Result<Outcome, String> {
    let law = PerfectSlip::new(Restitution::new(o.e).map_err(|e| e.to_string())?);
    let mut engine = EventDriven::builder(gas.scene.clone(), law)
        .build()
        .map_err(|e| e.to_string())?;
    let (samples, timing) = timed(|| cool(&mut engine, &gas.times(o)));
    let samples = samples?;
    Ok(Outcome {
        method: "event-driven",
        worst_deviation: score(gas, &samples),
        samples,
        work: engine.totals().collisions,
        timing,
    })
}

/// Soft: tensile linear spring–dashpot with exact e and contact time `contact_time` (in
/// mean free times), `steps` steps per contact.
///
/// # Errors
/// Invalid options or an engine error.
pub fn soft(o: &Options, gas: &Gas, contact_time: f64, steps: f64) -> Result<Outcome, String> {
    let tc = contact_time / gas.collision_frequency;
    // Equal unit masses: m* = 1/2.
    let law = LinearSpringDashpot::from_restitution(o.e, tc, 0.5, LinearVariant::Tensile)
        .map_err(|e| e.to_string())?;
    let mut engine = SoftEngine::builder(gas.scene.clone(), law, tc / steps)
        .build()
        .map_err(|e| e.to_string())?;
    let (samples, timing) = timed(|| cool(&mut engine, &gas.times(o)));
    let samples = samples?;
    Ok(Outcome {
        method: "soft, linear",
        worst_deviation: score(gas, &samples),
        samples,
        work: engine.steps(),
        timing,
    })
}

/// Contact dynamics: Moreau–Jean with Newton's law, step `step` (in mean free times),
/// solver tolerance `tolerance`.
///
/// # Errors
/// Invalid options or an engine error.
pub fn contact(o: &Options, gas: &Gas, step: f64, tolerance: f64) -> Result<Outcome, String> {
    let h = step / gas.collision_frequency;
    let law = Frictionless::constant(o.e).map_err(|e| e.to_string())?;
    let settings = Settings::new(h).tolerance(tolerance);
    let mut engine = ContactDynamics::builder(gas.scene.clone(), law, settings)
        .build()
        .map_err(|e| e.to_string())?;
    let times = gas.times(o);
    let (samples, timing) = timed(|| cool(&mut engine, &times));
    let samples = samples?;
    Ok(Outcome {
        method: "contact dynamics",
        worst_deviation: score(gas, &samples),
        samples,
        work: (times.last().copied().unwrap_or(0.0) / h).ceil() as u64,
        timing,
    })
}

/// The three methods with the options' settings.
///
/// # Errors
/// Invalid options or an engine error.
pub fn all_methods(o: &Options) -> Result<(Gas, Vec<Outcome>), String> {
    let gas = Gas::new(o)?;
    let outcomes = vec![
        events(o, &gas)?,
        soft(o, &gas, o.soft_contact_time, o.steps_per_contact)?,
        contact(o, &gas, o.contact_step, 1e-8)?,
    ];
    Ok((gas, outcomes))
}

/// Runs the scene, writes `cooling.csv` and `cooling.svg` into `out`, returns the report.
///
/// # Errors
/// Invalid options, an engine error, or a file that cannot be written.
pub fn run(options: &Options, out: &Path) -> Result<Report, Box<dyn std::error::Error>> {
    let (gas, outcomes) = all_methods(options)?;
    let mut csv = String::from("time,haff");
    for m in &outcomes {
        write!(csv, ",\"{}\"", m.method)?;
    }
    csv.push('\n');
    for (k, t) in gas.times(options).into_iter().enumerate() {
        write!(csv, "{t:.6e},{:.6e}", gas.haff(t))?;
        for m in &outcomes {
            write!(csv, ",{:.6e}", m.samples[k].1)?;
        }
        csv.push('\n');
    }
    std::fs::write(out.join("cooling.csv"), csv)?;
    let scaled = |s: &[(f64, f64)]| -> Vec<(f64, f64)> {
        s.iter()
            .map(|&(t, temp)| (t / gas.haff_time, temp / gas.temperature))
            .collect()
    };
    let mut plot = Plot::new(
        &format!(
            "homogeneous cooling, {} disks, η = {}, e = {}",
            options.n, options.packing, options.e
        ),
        "t / t₀",
        "T / T₀",
    )
    .log(true, true);
    for m in &outcomes {
        plot.add(Series::new(m.method, scaled(&m.samples), Style::Points));
    }
    let haff: Vec<(f64, f64)> = gas
        .times(options)
        .iter()
        .map(|&t| (t, gas.haff(t)))
        .collect();
    plot.add(Series::new(
        "Haff 1/(1 + t/t₀)²",
        scaled(&haff),
        Style::Dashed,
    ));
    plot.write(&out.join("cooling.svg"))?;
    let mut report = Report::new();
    report
        .line("disks", gas.scene.particles().len())
        .num("haff_time_t0", gas.haff_time, 5);
    for (key, m) in ["events", "soft", "contact"].iter().zip(&outcomes) {
        report
            .num(
                &format!("{key}_worst_deviation_from_haff"),
                m.worst_deviation,
                3,
            )
            .num(&format!("{key}_wall_seconds"), m.timing.wall, 3);
    }
    report.line("output", out.display());
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_methods_follow_haff_early_on() {
        // 500 disks to a quarter of Haff's time: T/T₀ = 0.64 by Haff's law (docs/references.md §2);
        // the event-driven gas within 3 %, soft and contact dynamics within 3 % of it.
        let o = Options::tour();
        let (gas, outcomes) = all_methods(&o).unwrap();
        let exact = &outcomes[0];
        assert!(exact.worst_deviation < 0.03, "{}", exact.worst_deviation);
        let last = exact.samples.last().unwrap();
        assert!((gas.haff(last.0) / gas.temperature - 0.64).abs() < 1e-9);
        for m in &outcomes[1..] {
            let d = m.worst_deviation_from(exact);
            assert!(d < 0.03, "{}: {d}", m.method);
        }
    }
}

//! Newton's cradle: one ball strikes a row of touching balls, solved by every method.
//!
//! N equal spheres (steel by default) touch in a row; the first arrives at speed v. Four
//! answers for the same scene:
//!
//! - **event-driven** (granular-events): instantaneous binary collisions one after the
//!   other, the sequential outcome (0, …, 0, v) at e = 1;
//! - **contact dynamics** (granular-contact, Moreau–Jean with the Newton impact law): all
//!   contacts of the row solved at once. The Delassus matrix of the chain couples them; the
//!   contacts that are closed but not approaching (U⁻ = 0) stay closed, the N − 1 struck
//!   balls move as one rigid block, and the outcome is the binary collision of a ball with a
//!   block of mass (N − 1) m: v₁ = v (1 + e − N e)/N, the others v (1 + e)/N;
//! - **soft, Hertz** (granular-soft): the physical cradle, F = (4/3) E* √R* ξ^{3/2}
//!   (Kuwabara–Kono damping fitted to e when e < 1). The pulse travels through the chain and
//!   leaves nearly (0, …, 0, v), with a small dispersion (Herrmann & Seitz 1982; Hinch &
//!   Saint-Jean 1999);
//! - **soft, linear springs** with the same contact time, for contrast: the harmonic chain
//!   disperses the pulse much more.
//!
//! docs/scenes/newton_cradle.md derives the outcomes.

use std::error::Error;
use std::fmt::Write as _;
use std::path::Path;

use granular::collision::PerfectSlip;
use granular::contact::{ContactDynamics, Frictionless, Settings};
use granular::events::{CollapseDetector, EventDriven};
use granular::prelude::*;
use granular::scene::{Mass, Particles, observables};
use granular::soft::SoftEngine;
use granular::soft::law::{
    ContactForce, Hertz, HertzKuwabaraKono, LinearSpringDashpot, LinearVariant, NormalLaw,
    PairProperties,
};

use crate::Report;
use crate::svg::{Plot, Series, Style};

/// Options of the cradle.
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct Options {
    /// Number of balls N (2 to 30).
    #[arg(long = "particles", default_value_t = Options::default().balls)]
    pub balls: usize,
    /// Normal restitution e in (0, 1].
    #[arg(long, default_value_t = Options::default().restitution)]
    pub restitution: f64,
    /// Speed v of the striking ball (m/s).
    #[arg(long, default_value_t = Options::default().speed)]
    pub speed: f64,
    /// Ball radius a (m).
    #[arg(long, default_value_t = Options::default().radius)]
    pub radius: f64,
    /// Young's modulus E in Pa (soft methods).
    #[arg(long, default_value_t = Options::default().young)]
    pub young: f64,
    /// Poisson ratio ν (soft methods).
    #[arg(long, default_value_t = Options::default().poisson)]
    pub poisson: f64,
    /// Density ρ (kg m⁻³).
    #[arg(long, default_value_t = Options::default().density)]
    pub density: f64,
    /// Soft time steps per binary contact time t_c.
    #[arg(long, default_value_t = Options::default().steps_per_contact)]
    pub steps_per_contact: f64,
}

impl Default for Options {
    /// Three steel balls of 25 mm diameter, elastic, struck at 0.5 m/s.
    fn default() -> Self {
        Self {
            balls: 3,
            restitution: 1.0,
            speed: 0.5,
            radius: 0.0125,
            young: 200e9,
            poisson: 0.3,
            density: 7850.0,
            steps_per_contact: 1000.0,
        }
    }
}

impl Options {
    /// The tour's version: five balls, 200 steps per contact time.
    #[must_use]
    pub fn tour() -> Self {
        Self {
            balls: 5,
            steps_per_contact: 200.0,
            ..Self::default()
        }
    }

    /// Checks every option.
    ///
    /// # Errors
    /// The first option out of range, with its value.
    pub fn validate(&self) -> Result<(), String> {
        // Beyond about 30 balls the slow balls a Hertz pulse leaves behind take thousands of
        // contact times to stop meeting each other.
        if !(2..=30).contains(&self.balls) {
            return Err(format!("--particles {} must be in 2..=30", self.balls));
        }
        if !(self.restitution > 0.0 && self.restitution <= 1.0) {
            return Err(format!(
                "--restitution {} must be in (0, 1]",
                self.restitution
            ));
        }
        for (name, value) in [
            ("speed", self.speed),
            ("radius", self.radius),
            ("young", self.young),
            ("density", self.density),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(format!("--{name} {value} must be positive and finite"));
            }
        }
        if !(self.steps_per_contact.is_finite() && self.steps_per_contact >= 5.0) {
            return Err(format!(
                "--steps-per-contact {} must be at least 5",
                self.steps_per_contact
            ));
        }
        Ok(())
    }
}

/// One method's answer.
#[derive(Debug, Clone)]
struct Outcome {
    name: &'static str,
    key: &'static str,
    velocities: Vec<f64>,
    /// Relative change of the momentum.
    momentum_error: f64,
    /// Relative change of the kinetic energy.
    energy_change: f64,
    /// Simulated time until the row stopped interacting.
    time: f64,
    /// The reference outcome, where there is one.
    reference: Option<Vec<f64>>,
}

/// Everything the four runs found.
#[derive(Debug, Clone)]
struct Cradle {
    outcomes: Vec<Outcome>,
    /// Methods that could not finish (an event-driven inelastic collapse), with the reason.
    failures: Vec<(&'static str, String)>,
    /// The Hertz and the linear chain's velocities every t_c/50, as (t/t_c, v_i).
    pulses: [Vec<(f64, Vec<f64>)>; 2],
    /// Hertz contact time of a binary impact at v.
    contact_time: f64,
    /// Soft time step.
    dt: f64,
    /// The rigid-block (Moreau) outcome.
    block: Vec<f64>,
}

/// Runs the four methods, writes `newton_cradle.svg` (final velocities),
/// `newton_cradle_pulse.svg` (the soft chains' velocities against time) and two CSV files.
///
/// # Errors
/// Invalid options or a failure of an engine.
pub fn run(options: &Options, out: &Path) -> Result<Report, Box<dyn Error>> {
    let o = options;
    let c = solve(o)?;
    let n = o.balls;
    let files = write_outputs(out, o, &c.outcomes, &c.pulses, c.contact_time)?;
    let mut report = Report::new();
    report
        .line(
            "scene",
            "Newton's cradle: one ball strikes a row of touching balls",
        )
        .line("balls", n)
        .num("restitution", o.restitution, 4)
        .num("speed", o.speed, 4)
        .num("hertz_contact_time", c.contact_time, 4)
        .num("soft_dt", c.dt, 4);
    let over_v = |v: &[f64]| {
        v.iter()
            .map(|v| crate::report::format_sig(v / o.speed, 4))
            .collect::<Vec<_>>()
            .join(" ")
    };
    for r in &c.outcomes {
        report
            .line(
                &format!("{}_velocities_over_v", r.key),
                over_v(&r.velocities),
            )
            .num(&format!("{}_momentum_error", r.key), r.momentum_error, 3)
            .num(&format!("{}_energy_change", r.key), r.energy_change, 3);
        if let Some(error) = r.deviation(o.speed) {
            report.num(&format!("{}_max_deviation_from_reference", r.key), error, 3);
        }
    }
    for (key, why) in &c.failures {
        report.line(&format!("{key}_failed"), why);
    }
    report.line("rigid_block_reference_over_v", over_v(&c.block));
    if let Some(lin) = c.outcomes.iter().find(|r| r.key == "soft_linear")
        && let Some(reference) = &lin.reference
    {
        report.line("linear_chain_exact_over_v", over_v(reference));
    }
    for f in files {
        report.line("file", f.display());
    }
    Ok(report)
}

impl Outcome {
    /// Largest |v_i − v_i,ref| / v, if there is a reference.
    fn deviation(&self, speed: f64) -> Option<f64> {
        self.reference.as_ref().map(|reference| {
            self.velocities
                .iter()
                .zip(reference)
                .map(|(a, b)| (a - b).abs() / speed)
                .fold(0.0, f64::max)
        })
    }
}

/// Runs the row through the four methods.
fn solve(o: &Options) -> Result<Cradle, Box<dyn Error>> {
    o.validate()?;
    let material = Material::new(o.density, o.young, o.poisson, o.restitution)?;
    let scene = row(o, &material)?;
    let p0 = observables::momentum(scene.particles()).x;
    let e0 = observables::kinetic_energy(scene.particles());
    let mass = 1.0 / scene.particles().inv_masses()[0];
    let pair = PairProperties::new(mass, o.radius, mass, o.radius);
    let hertz = Hertz::between(&material, &material)?;
    let t_c = NormalLaw::contact_time(&hertz, &pair, o.speed)
        .ok_or("no Hertz contact time at this speed")?;
    let dt = t_c / o.steps_per_contact;
    let n = o.balls;
    let elastic = o.restitution >= 1.0;
    let sequential = elastic.then(|| {
        let mut v = vec![0.0; n];
        v[n - 1] = o.speed;
        v
    });
    let block = {
        let e = o.restitution;
        let mut v = vec![o.speed * (1.0 + e) / n as f64; n];
        v[0] = o.speed * (1.0 + e - n as f64 * e) / n as f64;
        v
    };
    let mut outcomes = Vec::new();
    let mut failures = Vec::new();
    // Rigid methods: a time long enough for any sequence of collisions at speed v.
    let rigid_chunk = 0.1 * o.radius / o.speed;
    {
        let law = PerfectSlip::new(Restitution::new(o.restitution)?);
        // With e < 1 the touching balls collide again and again at the same instant: a
        // finite cascade above the collapse threshold (McNamara–Young: e > 0.27 for three
        // balls), so the roundoff detector may count many zero intervals before it fires.
        let detector = CollapseDetector::default().roundoff(10_000, 1_000_000)?;
        let mut engine = EventDriven::builder(scene.clone(), law)
            .collapse(detector)
            .build()?;
        match until_separated(
            "event-driven",
            &mut engine,
            rigid_chunk,
            -1e-9 * o.radius,
            |_| {},
        ) {
            Ok(time) => outcomes.push(outcome(
                "event-driven",
                "event_driven",
                engine.scene().particles(),
                (p0, e0),
                time,
                sequential.clone(),
            )),
            Err(e) => failures.push(("event_driven", e.to_string())),
        }
    }
    {
        let settings = Settings::new(rigid_chunk / 10.0)
            .tolerance(1e-14)
            .max_iterations(100_000);
        let law = Frictionless::constant(o.restitution)?;
        let mut engine = ContactDynamics::builder(scene.clone(), law, settings).build()?;
        let time = until_separated(
            "contact dynamics",
            &mut engine,
            rigid_chunk,
            -1e-9 * o.radius,
            |_| {},
        )?;
        outcomes.push(outcome(
            "contact dynamics",
            "contact_dynamics",
            engine.scene().particles(),
            (p0, e0),
            time,
            Some(block.clone()),
        ));
    }
    let mut pulse = Vec::new();
    let (time, particles) = if elastic {
        soft("soft Hertz", &scene, hertz, dt, t_c, &mut pulse)?
    } else {
        let damped =
            HertzKuwabaraKono::fitted(hertz.effective_young(), &pair, o.restitution, o.speed)?;
        soft("soft Hertz", &scene, damped, dt, t_c, &mut pulse)?
    };
    outcomes.push(outcome(
        "soft, Hertz",
        "soft_hertz",
        &particles,
        (p0, e0),
        time,
        sequential.clone(),
    ));
    let linear = LinearSpringDashpot::from_restitution(
        o.restitution,
        t_c,
        pair.effective_mass,
        LinearVariant::Clipped,
    )?;
    let mut linear_pulse = Vec::new();
    let (time, particles) = soft("soft linear", &scene, linear, dt, t_c, &mut linear_pulse)?;
    // Three elastic balls on linear springs have a closed-form answer.
    let harmonic = (n == 3 && elastic).then(|| linear_three_balls(o.speed).to_vec());
    outcomes.push(outcome(
        "soft, linear spring",
        "soft_linear",
        &particles,
        (p0, e0),
        time,
        harmonic,
    ));

    Ok(Cradle {
        outcomes,
        failures,
        pulses: [pulse, linear_pulse],
        contact_time: t_c,
        dt,
        block,
    })
}

/// N touching balls along x, the first moving at +v.
fn row(o: &Options, material: &Material) -> Result<Scene<DVec3>, Box<dyn Error>> {
    let a = o.radius;
    let balls = (0..o.balls).map(|i| {
        let ball =
            ParticleInit::new(DVec3::new(2.0 * a * i as f64, 0.0, 0.0), a).mass(Mass::FromDensity);
        if i == 0 {
            ball.velocity(DVec3::new(o.speed, 0.0, 0.0))
        } else {
            ball
        }
    });
    Ok(Scene::<DVec3>::builder()
        .material(*material)
        .particles(balls)
        .build()?)
}

/// True once the row can no longer interact: every gap at least `min_gap` and the
/// velocities non-decreasing along the row (each ball at least as fast as the one behind).
fn separated(p: &Particles<DVec3>, min_gap: f64) -> bool {
    let (x, v, a) = (p.positions(), p.velocities(), p.radii());
    (1..x.len()).all(|i| v[i].x >= v[i - 1].x && x[i].x - x[i - 1].x - a[i] - a[i - 1] >= min_gap)
}

/// Advances `engine` in steps of `chunk` until the row has separated; calls `sample` after
/// each step. Returns the time reached.
fn until_separated<E>(
    method: &str,
    engine: &mut E,
    chunk: f64,
    min_gap: f64,
    mut sample: impl FnMut(&E),
) -> Result<f64, Box<dyn Error>>
where
    E: Engine<DVec3, Spinless>,
    E::Error: 'static,
{
    // A pulse crosses a ball in about a contact time (50 soft chunks), and the slowest balls
    // drift apart at a few per cent of v: a hundred contact times per ball is ample.
    let balls = engine.scene().particles().len();
    for _ in 0..5_000 * balls {
        engine.advance_to(engine.time() + chunk)?;
        sample(engine);
        if separated(engine.scene().particles(), min_gap) {
            return Ok(engine.time());
        }
    }
    Err(format!(
        "{method}: the row still interacts at t = {} (slow re-collisions of the balls left behind)",
        engine.time()
    )
    .into())
}

/// Runs the row with a soft law until every contact has opened and the balls separate;
/// records the velocities every t_c/50 into `pulse` as (t/t_c, v_i).
fn soft<L: ContactForce<DVec3, Spinless>>(
    name: &str,
    scene: &Scene<DVec3>,
    law: L,
    dt: f64,
    t_c: f64,
    pulse: &mut Vec<(f64, Vec<f64>)>,
) -> Result<(f64, Particles<DVec3>), Box<dyn Error>> {
    let mut engine = SoftEngine::builder(scene.clone(), law, dt).build()?;
    let record = |e: &SoftEngine<DVec3, Spinless, L>, pulse: &mut Vec<(f64, Vec<f64>)>| {
        pulse.push((e.time() / t_c, along_row(e.scene().particles())));
    };
    record(&engine, pulse);
    let time = until_separated(name, &mut engine, t_c / 50.0, f64::MIN_POSITIVE, |e| {
        record(e, pulse)
    })?;
    Ok((time, engine.scene().particles().clone()))
}

/// The velocities along the row (x).
fn along_row(p: &Particles<DVec3>) -> Vec<f64> {
    p.velocities().iter().map(|v| v.x).collect()
}

fn outcome(
    name: &'static str,
    key: &'static str,
    p: &Particles<DVec3>,
    (p0, e0): (f64, f64),
    time: f64,
    reference: Option<Vec<f64>>,
) -> Outcome {
    Outcome {
        name,
        key,
        velocities: along_row(p),
        momentum_error: (observables::momentum(p).x - p0).abs() / p0.abs(),
        energy_change: (observables::kinetic_energy(p) - e0) / e0,
        time,
        reference,
    }
}

/// The final velocities of every method (SVG, CSV) and the soft chains' velocities against
/// time (SVG: Hertz solid, linear dashed; CSV).
fn write_outputs(
    out: &Path,
    o: &Options,
    outcomes: &[Outcome],
    pulses: &[Vec<(f64, Vec<f64>)>; 2],
    t_c: f64,
) -> Result<Vec<std::path::PathBuf>, Box<dyn Error>> {
    let mut plot = Plot::new(
        &format!("Newton's cradle, {} balls, e = {}", o.balls, o.restitution),
        "ball",
        "final velocity / v",
    );
    let mut csv = String::from("method,ball,final_velocity_over_v,time_to_separate_s\n");
    for r in outcomes {
        let points: Vec<(f64, f64)> = r
            .velocities
            .iter()
            .enumerate()
            .map(|(i, v)| ((i + 1) as f64, v / o.speed))
            .collect();
        for (i, v) in &points {
            let _ = writeln!(csv, "{},{i},{v},{}", r.name, r.time);
        }
        plot.add(Series::new(r.name, points, Style::Line));
    }
    let final_svg = out.join("newton_cradle.svg");
    let final_csv = out.join("newton_cradle.csv");
    plot.write(&final_svg)?;
    std::fs::write(&final_csv, csv)?;

    let mut plot = Plot::new(
        &format!(
            "Soft chains: velocities (Hertz solid, linear dashed), t_c = {}",
            crate::report::format_sig(t_c, 3)
        ),
        "t / t_c",
        "velocity / v",
    );
    let mut csv = String::from("law,t_over_tc");
    for i in 0..o.balls {
        let _ = write!(csv, ",v{}_over_v", i + 1);
    }
    csv.push('\n');
    for (pulse, (law, style)) in pulses
        .iter()
        .zip([("hertz", Style::Line), ("linear", Style::Dashed)])
    {
        for i in 0..o.balls {
            let points = pulse.iter().map(|(t, v)| (*t, v[i] / o.speed)).collect();
            plot.add(Series::new(
                &format!("{law}, ball {}", i + 1),
                points,
                style,
            ));
        }
        for (t, v) in pulse {
            let _ = write!(csv, "{law},{t}");
            for x in v {
                let _ = write!(csv, ",{}", x / o.speed);
            }
            csv.push('\n');
        }
    }
    let pulse_svg = out.join("newton_cradle_pulse.svg");
    let pulse_csv = out.join("newton_cradle_pulse.csv");
    plot.write(&pulse_svg)?;
    std::fs::write(&pulse_csv, csv)?;
    Ok(vec![final_svg, final_csv, pulse_svg, pulse_csv])
}

/// The exact outcome for three equal elastic balls on linear (clipped) springs, the first
/// striking at `v`.
///
/// While both contacts are closed the compressions ξ₁ = u₁ − u₂, ξ₂ = u₂ − u₃ obey
/// ξ̈ = −ω² [[2, −1], [−1, 2]] ξ, whose modes ξ₁ ± ξ₂ have frequencies ω and √3 ω; from
/// ξ(0) = 0, ξ̇(0) = (v, 0): ξ₁ = (v/2ω)(sin ωt + sin(√3 ωt)/√3). The first contact opens at
/// the first zero of sin x + sin(√3 x)/√3 (x = ωt ≈ 2.5548); ball 1 then flies free while
/// balls 2 and 3 finish their own harmonic half-oscillation at √2 ω, which swaps their
/// relative velocity. The outcome does not depend on ω.
#[must_use]
pub fn linear_three_balls(v: f64) -> [f64; 3] {
    let r3 = 3f64.sqrt();
    let f = |x: f64| x.sin() + (r3 * x).sin() / r3;
    // f > 0 on (0, x₀) with its first root x₀ in (2.4, 2.7): bisection.
    let (mut lo, mut hi) = (2.4, 2.7);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 { lo = mid } else { hi = mid }
    }
    let x = 0.5 * (lo + hi);
    // Compressions and their rates at the opening (in units with ω = 1).
    let xi2 = 0.5 * v * (x.sin() - (r3 * x).sin() / r3);
    let rate1 = 0.5 * v * (x.cos() + (r3 * x).cos());
    let rate2 = 0.5 * v * (x.cos() - (r3 * x).cos());
    // Velocities from the rates and the total momentum v (unit masses).
    let u2 = (v - rate1 + rate2) / 3.0;
    let (u1, u3) = (u2 + rate1, u2 - rate2);
    // Balls 2 and 3 alone: ξ₂ = A cos(√2 t) + B sin(√2 t) until ξ₂ returns to zero, when
    // its rate is −√(ξ̇₂² + 2 ξ₂²) (energy of the pair's relative motion).
    let release = -(rate2 * rate2 + 2.0 * xi2 * xi2).sqrt();
    let centre = 0.5 * (u2 + u3);
    [u1, centre + 0.5 * release, centre - 0.5 * release]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::scene_options;

    fn velocities(c: &Cradle, key: &str) -> Vec<f64> {
        c.outcomes
            .iter()
            .find(|r| r.key == key)
            .unwrap()
            .velocities
            .clone()
    }

    #[test]
    fn harmonic_three_ball_answer_conserves_momentum_and_energy() {
        // Independent check of the closed form: momentum v and energy ½ v² (m = 1).
        let u = linear_three_balls(1.0);
        assert!((u.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        assert!((u.iter().map(|x| x * x).sum::<f64>() - 1.0).abs() < 1e-12);
        // Separating: each ball at least as fast as the one behind.
        assert!(u[0] < u[1] && u[1] < u[2], "{u:?}");
    }

    #[test]
    fn each_method_gives_its_theoretical_outcome() {
        let o = Options {
            steps_per_contact: 200.0,
            ..Options::default()
        };
        let r = solve(&o).unwrap();
        let v = o.speed;
        // Sequential binary collisions, e = 1: (0, 0, v) (docs/references.md §2).
        let ed = velocities(&r, "event_driven");
        assert!(ed[0].abs() < 1e-12 && ed[1].abs() < 1e-12 && (ed[2] - v).abs() < 1e-12);
        // Simultaneous Newton law: the ball against a rigid block of two,
        // (−1/3, 2/3, 2/3) v (docs/references.md §2), to the solver tolerance.
        let cd = velocities(&r, "contact_dynamics");
        for (a, b) in cd.iter().zip([-1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0]) {
            assert!((a - b * v).abs() < 1e-10 * v, "{cd:?}");
        }
        // Linear springs against the closed form; velocity Verlet at 200 steps per contact
        // time is good to a few 10⁻⁵ v.
        let lin = velocities(&r, "soft_linear");
        for (a, b) in lin.iter().zip(linear_three_balls(v)) {
            assert!((a - b).abs() < 1e-4 * v, "{lin:?}");
        }
        // Hertz: nearly sequential, the last ball leaving with more than 99 % of v
        // (Herrmann & Seitz 1982), more cleanly than the harmonic chain, energy conserved
        // to the integration error.
        let hz = velocities(&r, "soft_hertz");
        assert!(hz[2] > 0.99 * v && hz[2] > lin[2], "{hz:?}");
        let energy: f64 = hz.iter().map(|x| x * x).sum();
        assert!((energy - v * v).abs() < 1e-4 * v * v);
    }

    #[test]
    fn inelastic_block_outcome_for_four_balls() {
        // e = 0.6, N = 4: v₁ = (1 + e − N e)/N = −0.2, the block (1 + e)/N = 0.4.
        let o = Options {
            balls: 4,
            restitution: 0.6,
            steps_per_contact: 50.0,
            ..Options::default()
        };
        let cd = velocities(&solve(&o).unwrap(), "contact_dynamics");
        for (a, b) in cd.iter().zip([-0.2, 0.4, 0.4, 0.4]) {
            assert!((a - b * o.speed).abs() < 1e-10 * o.speed, "{cd:?}");
        }
    }

    #[test]
    fn inelastic_sequence_of_binary_collisions() {
        // e = 0.8, three balls, by hand: 1→2 gives (0.1, 0.9, 0) v, 2→3 gives
        // (0.1, 0.09, 0.81) v, then ball 1 catches ball 2 at relative speed 0.01 v:
        // (0.091, 0.099, 0.81) v, after which the row separates.
        let o = Options {
            restitution: 0.8,
            steps_per_contact: 50.0,
            ..Options::default()
        };
        let ed = velocities(&solve(&o).unwrap(), "event_driven");
        for (a, b) in ed.iter().zip([0.091, 0.099, 0.81]) {
            assert!((a - b * o.speed).abs() < 1e-12 * o.speed, "{ed:?}");
        }
    }

    #[test]
    fn bad_options_are_errors() {
        let parse = |words: &[&str]| scene_options(words, Options::validate);
        assert!(parse(&["--particles", "1"]).is_err());
        assert!(parse(&["--restitution", "0"]).is_err());
        assert!(parse(&[]).is_ok());
    }
}

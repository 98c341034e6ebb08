//! The lecture's three ways out of the inelastic collapse, on one scene: a ball dropped from
//! rest at height h onto a floor under gravity g with restitution e.
//!
//! With instantaneous collisions the ball bounces infinitely often, at times
//! t_k = t₀(1 + 2e(1 − e^{k−1})/(1 − e)), t₀ = √(2h/g), which accumulate at
//! t_tot = t₀(1 + e)/(1 − e). Five runs, each against t_tot:
//!
//! - **event-driven, resting contact** (`CollapsePolicy::Rest`): the collapse detector sees
//!   the intervals shrink geometrically and puts the ball into resting contact; at rest from
//!   that event.
//! - **event-driven, TC model** (Luding & McNamara): a collision less than t_c after the
//!   previous one is elastic, so the ball ends bouncing elastically with an apex ≈ g t_c²/8;
//!   at rest from the first elastic bounce (the first interval that does not shrink).
//! - **soft, linear spring–dashpot** (tensile, exact e and t_c) and **soft, Hertz with
//!   Kuwabara–Kono damping** (τ_d fitted to e at the first impact speed √(2gh)): at rest from
//!   the last touchdown after which the ball never again rises more than δ = 10⁻⁶ h above
//!   the floor. Each contact lasts t_c, so the rest time is later than t_tot by about
//!   (bounces) × t_c; Hertz–Kuwabara–Kono's e grows as the impact speed falls
//!   (1 − e ∝ v^{1/5}), so it bounces longer still: its own reference is the flight series
//!   with e(v), [`kuwabara_kono_time_to_rest`].
//! - **contact dynamics** (Moreau–Jean, θ = 1, Newton's impact law): at rest by the same δ
//!   rule; the scheme closes the contact once the rebound speed falls below what gravity adds
//!   in one step, g h_step, so it resolves a finite number of bounces.

use std::fmt::Write as _;
use std::path::Path;

use granular::collision::PerfectSlip;
use granular::contact::{ContactDynamics, Frictionless, Settings};
use granular::core::Restitution;
use granular::events::{CollapsePolicy, EventDriven, EventKind};
use granular::prelude::*;
use granular::scene::Mass;
use granular::scene::wall::Plane;
use granular::soft::SoftEngine;
use granular::soft::law::{
    Hertz, HertzKuwabaraKono, LinearSpringDashpot, LinearVariant, NormalLaw, PairProperties,
};

use super::timing::{Timing, timed};
use crate::Report;
use crate::svg::{Plot, Series, Style};

/// The ball's mass; every result is independent of it.
const MASS: f64 = 1.0;

/// Options of the scene.
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct Options {
    /// Restitution e, in (0, 1).
    #[arg(long = "restitution", default_value_t = Options::default().e)]
    pub e: f64,
    /// Drop height h of the ball's lowest point above the floor.
    #[arg(long = "height", default_value_t = Options::default().h)]
    pub h: f64,
    /// Gravity g.
    #[arg(long = "gravity", default_value_t = Options::default().g)]
    pub g: f64,
    /// Ball radius.
    #[arg(long, default_value_t = Options::default().radius)]
    pub radius: f64,
    /// Duration t_c of the TC model, in units of t₀ = √(2h/g).
    #[arg(long = "tc-duration", default_value_t = Options::default().tc)]
    pub tc: f64,
    /// Contact time of the soft laws at the first impact speed, in units of t₀.
    #[arg(long = "contact-time", default_value_t = Options::default().soft_contact_time)]
    pub soft_contact_time: f64,
    /// Soft time steps per contact time.
    #[arg(long, default_value_t = Options::default().steps_per_contact)]
    pub steps_per_contact: f64,
    /// Moreau–Jean time step, in units of t₀.
    #[arg(long, default_value_t = Options::default().contact_step)]
    pub contact_step: f64,
    /// Height δ/h above which the ball counts as in flight (the rest rule of the soft laws
    /// and of contact dynamics).
    #[arg(long, default_value_t = Options::default().rest_height)]
    pub rest_height: f64,
    /// Points per trajectory in the SVG and the CSV.
    #[arg(long, default_value_t = Options::default().samples)]
    pub samples: usize,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            e: 0.8,
            h: 1.0,
            g: 9.81,
            radius: 0.01,
            tc: 1e-3,
            soft_contact_time: 1e-3,
            steps_per_contact: 50.0,
            contact_step: 2e-4,
            rest_height: 1e-6,
            samples: 3000,
        }
    }
}

impl Options {
    /// A short version for the tour: softer contacts and a coarser Moreau–Jean step (a tenth
    /// of a second in release), still 50 steps per contact.
    #[must_use]
    pub fn tour() -> Self {
        Self {
            soft_contact_time: 3e-3,
            contact_step: 1e-3,
            samples: 600,
            ..Self::default()
        }
    }

    /// Checks every option.
    ///
    /// # Errors
    /// The first option out of range, with its value.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.e > 0.0 && self.e < 1.0) {
            return Err(format!(
                "--restitution {}: the restitution must lie in (0, 1) for the ball to come to rest",
                self.e
            ));
        }
        // Soft contacts too slow for the steps, or too long for the first flight, would
        // no longer be the scene the analytic time to rest describes.
        let positive = [
            ("height", self.h, f64::INFINITY),
            ("gravity", self.g, f64::INFINITY),
            ("radius", self.radius, f64::INFINITY),
            ("tc-duration", self.tc, 0.1),
            ("contact-time", self.soft_contact_time, 0.1),
            ("steps-per-contact", self.steps_per_contact, 1e5),
            ("contact-step", self.contact_step, 0.1),
            ("rest-height", self.rest_height, 0.1),
        ];
        for (name, value, max) in positive {
            if !(value > 0.0 && value <= max) {
                return Err(format!("--{name} {value}: expected a value in (0, {max}]"));
            }
        }
        if self.steps_per_contact < 5.0 {
            return Err(format!(
                "--steps-per-contact {}: at least 5 steps per contact are needed",
                self.steps_per_contact
            ));
        }
        if self.samples < 2 {
            return Err(format!("--samples {}: at least 2", self.samples));
        }
        Ok(())
    }

    /// Free-fall time t₀ = √(2h/g) to the first impact.
    #[must_use]
    pub fn fall_time(&self) -> f64 {
        (2.0 * self.h / self.g).sqrt()
    }

    /// First impact speed √(2gh).
    #[must_use]
    pub fn impact_speed(&self) -> f64 {
        (2.0 * self.g * self.h).sqrt()
    }

    /// The analytic time to rest t_tot = √(2h/g)(1 + e)/(1 − e) of instantaneous collisions.
    #[must_use]
    pub fn time_to_rest(&self) -> f64 {
        self.fall_time() * (1.0 + self.e) / (1.0 - self.e)
    }

    /// How long each method runs: past t_tot by half, and past the Kuwabara–Kono estimate.
    fn duration(&self) -> f64 {
        1.5 * self.time_to_rest()
    }

    fn rest_delta(&self) -> f64 {
        self.rest_height * self.h
    }
}

/// What one method did.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Short name of the method.
    pub method: &'static str,
    /// When the method counts the ball as at rest.
    pub rest_rule: &'static str,
    /// Time to rest by that rule; `None` if the ball was still bouncing at the end.
    pub time_to_rest: Option<f64>,
    /// Bounces (wall collisions, or touchdowns after a flight above δ) before rest.
    pub bounces: usize,
    /// Time steps taken (0 for the event-driven runs).
    pub steps: u64,
    /// Wall and CPU time of the run.
    pub timing: Timing,
    /// Height of the ball's lowest point above the floor at evenly spaced times.
    pub trajectory: Vec<(f64, f64)>,
}

impl Outcome {
    /// Relative error of the time to rest against `reference`; NaN if it never rested.
    #[must_use]
    pub fn relative_error(&self, reference: f64) -> f64 {
        self.time_to_rest
            .map_or(f64::NAN, |t| (t - reference) / reference)
    }
}

/// Keeps the trajectory at evenly spaced times.
struct Sampler {
    every: f64,
    next: f64,
    points: Vec<(f64, f64)>,
}

impl Sampler {
    fn new(o: &Options) -> Self {
        Self {
            every: o.duration() / (o.samples - 1) as f64,
            next: 0.0,
            points: Vec::with_capacity(o.samples),
        }
    }

    fn observe(&mut self, t: f64, height: f64) {
        if t >= self.next {
            self.points.push((t, height));
            self.next += self.every;
        }
    }
}

/// The δ rule of the time-stepping methods: at rest from the last touchdown after a flight
/// above δ.
struct RestRule {
    delta: f64,
    lifted: bool,
    touchdown: Option<f64>,
    bounces: usize,
}

impl RestRule {
    fn new(delta: f64) -> Self {
        // The ball starts in flight, above δ.
        Self {
            delta,
            lifted: true,
            touchdown: None,
            bounces: 0,
        }
    }

    fn observe(&mut self, t: f64, height: f64) {
        if height > self.delta {
            self.lifted = true;
        } else if height <= 0.0 && self.lifted {
            self.lifted = false;
            self.touchdown = Some(t);
            self.bounces += 1;
        }
    }

    fn rest(&self) -> Option<f64> {
        if self.lifted { None } else { self.touchdown }
    }
}

fn ball_scene<S: granular::core::Spin>(o: &Options) -> Result<Scene<DVec2, S>, String> {
    Scene::<DVec2, S>::builder()
        .gravity(DVec2::new(0.0, -o.g))
        .wall(SceneWall::new(
            Plane::new(DVec2::ZERO, DVec2::Y).map_err(|e| e.to_string())?,
        ))
        .particle(
            ParticleInit::new(DVec2::new(0.0, o.h + o.radius), o.radius).mass(Mass::Given(MASS)),
        )
        .build()
        .map_err(|e| e.to_string())
}

/// Event-driven with the resting-contact remedy.
///
/// # Errors
/// Invalid options or an engine error.
pub fn events_rest(o: &Options) -> Result<Outcome, String> {
    events(o, CollapsePolicy::Rest)
}

/// Event-driven with the TC model of duration `tc` (an absolute time) from the start.
///
/// # Errors
/// Invalid options or an engine error.
pub fn events_tc(o: &Options, tc: f64) -> Result<Outcome, String> {
    events(o, CollapsePolicy::Tc(tc))
}

/// Event-driven with collisions slower than `speed` elastic, from the start; at rest, as
/// with the TC model, from the first elastic bounce.
///
/// # Errors
/// Invalid options or an engine error.
pub fn events_threshold(o: &Options, speed: f64) -> Result<Outcome, String> {
    events(o, CollapsePolicy::Threshold(speed))
}

fn events(o: &Options, policy: CollapsePolicy) -> Result<Outcome, String> {
    o.validate()?;
    let scene = ball_scene::<granular::core::Spinless>(o)?;
    let law = PerfectSlip::new(Restitution::new(o.e).map_err(|e| e.to_string())?);
    let mut builder = EventDriven::builder(scene, law).on_collapse(policy);
    match policy {
        CollapsePolicy::Tc(tc) => builder = builder.tc_model(tc),
        CollapsePolicy::Threshold(v) => builder = builder.elastic_below(v),
        _ => {}
    }
    let mut engine = builder.build().map_err(|e| e.to_string())?;
    let mut sampler = Sampler::new(o);
    let (run, timing) = timed(|| -> Result<_, String> {
        let (mut bounces, mut resting) = (Vec::new(), None);
        for k in 0..o.samples {
            let t = sampler.every * k as f64;
            while let Some(ev) = engine.step(t).map_err(|e| e.to_string())? {
                if let EventKind::WallCollision { .. } = ev.kind {
                    bounces.push(ev.time);
                }
                if resting.is_none() && engine.is_resting(0) == Some(true) {
                    resting = Some((ev.time, bounces.len()));
                }
            }
            engine.advance_to(t).map_err(|e| e.to_string())?;
            let y = engine.scene().particles().positions()[0].y - o.radius;
            sampler.observe(t, y);
        }
        Ok((bounces, resting))
    });
    let (bounces, resting) = run?;
    let elastic_tail = matches!(policy, CollapsePolicy::Tc(_) | CollapsePolicy::Threshold(_));
    let (method, rest_rule, time_to_rest, count) = if !elastic_tail {
        (
            "event-driven, resting contact",
            "the collapse detector puts the ball into resting contact",
            resting.map(|(t, _)| t),
            resting.map_or(bounces.len(), |(_, k)| k),
        )
    } else {
        // The first bounce whose following flight is not shorter than the one before:
        // from there on every collision is elastic under the TC model.
        let shrink = 0.5 * (1.0 + o.e);
        let first_elastic = (2..bounces.len())
            .find(|&k| bounces[k] - bounces[k - 1] > shrink * (bounces[k - 1] - bounces[k - 2]));
        let k = first_elastic.map(|k| k - 1);
        let (method, rule) = if matches!(policy, CollapsePolicy::Tc(_)) {
            (
                "event-driven, TC model",
                "first elastic bounce (apex ≈ g t_c²/8 from then on)",
            )
        } else {
            (
                "event-driven, velocity threshold",
                "first elastic bounce (apex ≈ v_th²/2g from then on)",
            )
        };
        (
            method,
            rule,
            k.map(|k| bounces[k]),
            k.map_or(bounces.len(), |k| k + 1),
        )
    };
    Ok(Outcome {
        method,
        rest_rule,
        time_to_rest,
        bounces: count,
        steps: 0,
        timing,
        trajectory: sampler.points,
    })
}

/// The linear law with exact e and contact time `tc` (absolute), stepped with `tc / steps`.
///
/// # Errors
/// Invalid options or an engine error.
pub fn soft_linear(o: &Options, tc: f64, steps: f64) -> Result<Outcome, String> {
    let law = LinearSpringDashpot::from_restitution(o.e, tc, MASS, LinearVariant::Tensile)
        .map_err(|e| e.to_string())?;
    soft(o, law, tc / steps, "soft, linear spring–dashpot")
}

/// The Hertz law of modulus E* chosen so that the contact at the first impact speed lasts
/// `tc` (absolute), with Kuwabara–Kono damping fitted to e at that speed.
///
/// # Errors
/// Invalid options or an engine error.
pub fn soft_hertz(o: &Options, tc: f64, steps: f64) -> Result<Outcome, String> {
    let law = kuwabara_kono_law(o, tc)?;
    soft(o, law, tc / steps, "soft, Hertz–Kuwabara–Kono")
}

/// The Hertz–Kuwabara–Kono law of the scene: t_c ∝ E*^{−2/5} at fixed speed, so E* follows
/// from the contact time of E* = 1.
fn kuwabara_kono_law(o: &Options, tc: f64) -> Result<HertzKuwabaraKono, String> {
    let pair = PairProperties::wall(MASS, o.radius);
    let v0 = o.impact_speed();
    let unit_law = Hertz::new(1.0).map_err(|e| e.to_string())?;
    let unit = NormalLaw::contact_time(&unit_law, &pair, v0).ok_or("no Hertz contact time")?;
    let young = (unit / tc).powf(2.5);
    HertzKuwabaraKono::fitted(young, &pair, o.e, v0).map_err(|e| e.to_string())
}

/// The time to rest of the Hertz–Kuwabara–Kono ball under the δ rule, from its bounce map:
/// each contact is the one-dimensional collision under gravity,
/// ξ'' = g − max(0, A√ξ(ξ + (3/2)τ_d ξ'))/m from ξ = 0, ξ' = v, integrated by classical RK4
/// with 4 000 steps per elastic Hertz duration t_c(v) ∝ v^{−1/5} until ξ returns to zero;
/// flights 2v'/g in between. The restitution e(v) of this map rises as the impact speed
/// falls (1 − e ∝ v^{1/5}), which is why the ball rests well after t_tot. Independent of the
/// engine (another integrator, far finer steps): the reference of the soft Hertz run.
///
/// # Errors
/// Invalid options.
pub fn kuwabara_kono_time_to_rest(o: &Options, tc: f64) -> Result<f64, String> {
    let law = kuwabara_kono_law(o, tc)?;
    let pair = PairProperties::wall(MASS, o.radius);
    let rho = law.elastic().prefactor(&pair) / MASS;
    let b = 1.5 * law.dissipative_time();
    let accel = |x: f64, u: f64| o.g - rho * (x.max(0.0).sqrt() * (x + b * u)).max(0.0);
    let (mut t, mut v) = (o.fall_time(), o.impact_speed());
    let mut touchdown = t;
    for _ in 0..100_000 {
        let h = NormalLaw::contact_time(&law, &pair, v).unwrap_or(tc) / 4000.0;
        let (mut x, mut u, mut s) = (0.0f64, v, 0.0);
        loop {
            let (k1x, k1u) = (u, accel(x, u));
            let (k2x, k2u) = (
                u + 0.5 * h * k1u,
                accel(x + 0.5 * h * k1x, u + 0.5 * h * k1u),
            );
            let (k3x, k3u) = (
                u + 0.5 * h * k2u,
                accel(x + 0.5 * h * k2x, u + 0.5 * h * k2u),
            );
            let (k4x, k4u) = (u + h * k3u, accel(x + h * k3x, u + h * k3u));
            let (x1, u1) = (
                x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x),
                u + h / 6.0 * (k1u + 2.0 * k2u + 2.0 * k3u + k4u),
            );
            if x1 <= 0.0 {
                // Leaves the floor between the two points: interpolate.
                let f = x / (x - x1);
                s += f * h;
                u += f * (u1 - u);
                break;
            }
            (x, u, s) = (x1, u1, s + h);
            if s > 1e4 * h {
                return Ok(touchdown); // stays on the floor
            }
        }
        t += s;
        v = -u;
        if v * v / (2.0 * o.g) <= o.rest_height * o.h {
            break;
        }
        t += 2.0 * v / o.g;
        touchdown = t;
    }
    Ok(touchdown)
}

fn soft<L>(o: &Options, law: L, dt: f64, method: &'static str) -> Result<Outcome, String>
where
    L: granular::soft::ContactForce<DVec2, granular::core::Spinless>,
{
    o.validate()?;
    let scene = ball_scene::<granular::core::Spinless>(o)?;
    let mut engine = SoftEngine::builder(scene, law, dt)
        .impact_speed(o.impact_speed())
        .build()
        .map_err(|e| e.to_string())?;
    let (mut sampler, mut rule) = (Sampler::new(o), RestRule::new(o.rest_delta()));
    let (run, timing) = timed(|| -> Result<(), String> {
        while engine.time() < o.duration() {
            engine
                .advance_to(engine.time() + dt)
                .map_err(|e| e.to_string())?;
            let y = engine.scene().particles().positions()[0].y - o.radius;
            rule.observe(engine.time(), y);
            sampler.observe(engine.time(), y);
        }
        Ok(())
    });
    run?;
    Ok(Outcome {
        method,
        rest_rule: "last touchdown after a flight above δ",
        time_to_rest: rule.rest(),
        bounces: rule.bounces,
        steps: engine.steps(),
        timing,
        trajectory: sampler.points,
    })
}

/// Contact dynamics (Moreau–Jean, Newton's law e) with step `step` (absolute).
///
/// At rest, as in granular-contact's `bouncing_ball` test, from the last step after which
/// the ball stays still (|v| ≤ 10⁻¹² g t₀) in the predicted-gap band 0 ≤ gap < g h² where the
/// Newton law stops a ball whose next free step would close the gap; a bounce is a reversal
/// to an upward speed above g h.
///
/// # Errors
/// Invalid options or an engine error.
pub fn contact(o: &Options, step: f64) -> Result<Outcome, String> {
    o.validate()?;
    let scene = ball_scene::<granular::core::Spinless>(o)?;
    let law = Frictionless::constant(o.e).map_err(|e| e.to_string())?;
    let settings = Settings::new(step).tolerance(1e-12);
    let mut engine = ContactDynamics::builder(scene, law, settings)
        .build()
        .map_err(|e| e.to_string())?;
    let band = o.g * step * step;
    let still = 1e-12 * o.g * o.fall_time();
    let mut sampler = Sampler::new(o);
    let (mut steps, mut bounces, mut falling, mut moving_until) = (0, 0, true, 0.0);
    let (run, timing) = timed(|| -> Result<(), String> {
        while engine.time() < o.duration() {
            engine.step().map_err(|e| e.to_string())?;
            steps += 1;
            let p = engine.scene().particles();
            let (y, v) = (p.positions()[0].y - o.radius, p.velocities()[0].y);
            if falling && v > o.g * step {
                bounces += 1;
            }
            falling = v < 0.0;
            if !(0.0..band).contains(&y) || v.abs() > still {
                moving_until = engine.time();
            }
            sampler.observe(engine.time(), y);
        }
        Ok(())
    });
    run?;
    Ok(Outcome {
        method: "contact dynamics, Moreau–Jean + Newton",
        rest_rule: "still in the predicted-gap band [0, g h²) from then on",
        time_to_rest: (moving_until < engine.time() - step).then_some(moving_until),
        bounces,
        steps,
        timing,
        trajectory: sampler.points,
    })
}

/// The analytic time to rest of instantaneous collisions under the δ rule: the touchdown
/// that ends the last flight whose apex h e^{2k} exceeds δ, t_{k+1} = t₀(1 + 2e(1 − e^k)/(1 − e)).
#[must_use]
pub fn series_time_to_rest(o: &Options) -> f64 {
    let (e, t0) = (o.e, o.fall_time());
    // Apex after bounce k is h e^{2k}; the last above δ:
    let k = ((o.rest_height).ln() / (2.0 * e.ln())).ceil() - 1.0;
    t0 * (1.0 + 2.0 * e * (1.0 - e.powf(k)) / (1.0 - e))
}

/// The time to rest of the linear spring–dashpot ball under the δ rule from the bounce map
/// of the damped oscillator under gravity, solved in closed form for each contact: with
/// overlap ξ, ξ'' + 2ζω₀ξ' + ω₀²ξ = g from ξ = 0, ξ' = v, the ball leaves when ξ returns to
/// zero, at the speed v' = −ξ', and flies for 2v'/g. Finite contacts add their duration;
/// gravity acting during them lowers each rebound below e v, which shortens all later
/// flights. Independent of the engine: the reference of the soft linear run.
///
/// # Errors
/// Invalid options or contact time.
pub fn linear_time_to_rest(o: &Options, tc: f64) -> Result<f64, String> {
    let law = LinearSpringDashpot::from_restitution(o.e, tc, MASS, LinearVariant::Tensile)
        .map_err(|e| e.to_string())?;
    let zeta = law.damping_ratio(MASS);
    let w0 = law.natural_frequency(MASS);
    let wd = w0 * (1.0 - zeta * zeta).sqrt();
    let xg = o.g / (w0 * w0);
    let (mut t, mut v) = (o.fall_time(), o.impact_speed());
    let mut touchdown = t;
    for _ in 0..10_000 {
        let (a, b) = (-xg, (v - zeta * w0 * xg) / wd);
        let xi = |s: f64| xg + (-zeta * w0 * s).exp() * (a * (wd * s).cos() + b * (wd * s).sin());
        // The first return to ξ = 0 lies within the first period of the damped oscillation.
        let period = std::f64::consts::TAU / wd;
        let scan = 2000;
        let Some(k) = (1..=scan).find(|&k| xi(period * k as f64 / scan as f64) <= 0.0) else {
            break; // the ball stays in contact
        };
        let (mut lo, mut hi) = (
            period * (k - 1) as f64 / scan as f64,
            period * k as f64 / scan as f64,
        );
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if xi(mid) > 0.0 { lo = mid } else { hi = mid }
        }
        let s = 0.5 * (lo + hi);
        let h = 1e-7 * period;
        let rebound = (xi(s - h) - xi(s + h)) / (2.0 * h);
        t += s;
        if rebound * rebound / (2.0 * o.g) <= o.rest_height * o.h {
            break;
        }
        t += 2.0 * rebound / o.g;
        touchdown = t;
        v = rebound;
    }
    Ok(touchdown)
}

/// All five methods with the options' settings.
///
/// # Errors
/// Invalid options or an engine error.
pub fn all_methods(o: &Options) -> Result<Vec<Outcome>, String> {
    let t0 = o.fall_time();
    let tc = o.soft_contact_time * t0;
    Ok(vec![
        events_rest(o)?,
        events_tc(o, o.tc * t0)?,
        soft_linear(o, tc, o.steps_per_contact)?,
        soft_hertz(o, tc, o.steps_per_contact)?,
        contact(o, o.contact_step * t0)?,
    ])
}

/// Runs the scene, writes `trajectories.csv`, `methods.csv` and `trajectories.svg` into
/// `out`, returns the closing report.
///
/// # Errors
/// Invalid options, an engine error, or a file that cannot be written.
pub fn run(options: &Options, out: &Path) -> Result<Report, Box<dyn std::error::Error>> {
    let o = options;
    let outcomes = all_methods(o)?;
    let t_tot = o.time_to_rest();
    let t0 = o.fall_time();
    let tc = o.soft_contact_time * t0;
    let t_kk = kuwabara_kono_time_to_rest(o, tc)?;
    let t_linear = linear_time_to_rest(o, tc)?;
    let t_delta = series_time_to_rest(o);

    let mut csv = String::from("time");
    for m in &outcomes {
        write!(csv, ",\"{}\"", m.method)?;
    }
    csv.push('\n');
    for k in 0..o.samples {
        let t = outcomes[0].trajectory.get(k).map_or(f64::NAN, |p| p.0);
        write!(csv, "{t:.9e}")?;
        for m in &outcomes {
            write!(
                csv,
                ",{:.9e}",
                m.trajectory.get(k).map_or(f64::NAN, |p| p.1)
            )?;
        }
        csv.push('\n');
    }
    std::fs::write(out.join("trajectories.csv"), csv)?;

    let mut csv = String::from(
        "method,rest_rule,time_to_rest,t_tot,relative_error,bounces,steps,wall_seconds,cpu_seconds\n",
    );
    for m in &outcomes {
        writeln!(
            csv,
            "\"{}\",\"{}\",{},{t_tot},{},{},{},{},{}",
            m.method,
            m.rest_rule,
            m.time_to_rest.unwrap_or(f64::NAN),
            m.relative_error(t_tot),
            m.bounces,
            m.steps,
            m.timing.wall,
            m.timing.cpu
        )?;
    }
    std::fs::write(out.join("methods.csv"), csv)?;

    // Apex after a bounce at t: h((1 − e)(t_tot − t)/(2t₀))², the analytic envelope.
    let envelope: Vec<(f64, f64)> = (0..=400)
        .map(|k| {
            let t = t0 + (t_tot - t0) * f64::from(k) / 400.0;
            (t, o.h * ((1.0 - o.e) * (t_tot - t) / (2.0 * t0)).powi(2))
        })
        .collect();
    let mut plot = Plot::new(
        &format!(
            "ball dropped from h = {}, e = {}: height of its lowest point",
            o.h, o.e
        ),
        "time",
        "height above the floor",
    );
    for m in &outcomes {
        plot.add(Series::new(m.method, m.trajectory.clone(), Style::Line));
    }
    plot.add(Series::new(
        "analytic apex envelope h((1−e)(t_tot−t)/2t₀)²",
        envelope,
        Style::Dashed,
    ));
    plot.write(&out.join("trajectories.svg"))?;

    let mut report = Report::new();
    report
        .num("restitution", o.e, 3)
        .num("drop_height", o.h, 4)
        .num("gravity", o.g, 4)
        .num("t_tot_analytic", t_tot, 7)
        .num("soft_contact_time", tc, 4)
        .num("contact_dynamics_step", o.contact_step * t0, 4);
    let keys = [
        "events_rest",
        "events_tc",
        "soft_linear",
        "soft_hertz",
        "contact",
    ];
    for (key, m) in keys.iter().zip(&outcomes) {
        match m.time_to_rest {
            Some(t) => report.num(&format!("{key}_time_to_rest"), t, 7),
            None => report.line(&format!("{key}_time_to_rest"), "never within the run"),
        };
        report
            .num(&format!("{key}_relative_error"), m.relative_error(t_tot), 3)
            .line(&format!("{key}_bounces"), m.bounces)
            .num(&format!("{key}_wall_seconds"), m.timing.wall, 3);
    }
    // Each method against the reference of its own rest rule and contact model.
    report
        .num("t_rest_delta_rule_instantaneous", t_delta, 7)
        .num("t_rest_linear_bounce_map", t_linear, 7)
        .num("t_rest_kuwabara_kono_bounce_map", t_kk, 7)
        .num(
            "soft_linear_error_against_bounce_map",
            outcomes[2].relative_error(t_linear),
            3,
        )
        .num(
            "soft_hertz_error_against_bounce_map",
            outcomes[3].relative_error(t_kk),
            3,
        )
        .line("output", out.display());
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::scene_options;

    #[test]
    fn delta_rule_series_is_the_geometric_series_cut_at_delta() {
        // e = 0.5, δ = 10⁻⁶ h: apexes h/4^k, the last above δ is k = 9 (4⁻⁹ = 3.8·10⁻⁶,
        // 4⁻¹⁰ = 9.5·10⁻⁷), so rest comes at bounce 10: t₀(1 + 2(1 − 2⁻⁹)) (docs/references.md §2).
        let o = Options {
            e: 0.5,
            ..Options::default()
        };
        let expected = o.fall_time() * (1.0 + 2.0 * (1.0 - 0.5f64.powi(9)));
        assert!((series_time_to_rest(&o) - expected).abs() < 1e-12 * expected);
        assert!(series_time_to_rest(&o) < o.time_to_rest());
    }

    #[test]
    fn linear_bounce_map_tends_to_the_instantaneous_series_as_contacts_shorten() {
        // With t_c → 0 the damped oscillator's rebound is e v exactly and contacts take no
        // time: the map must give the δ-rule series.
        let o = Options::default();
        let series = series_time_to_rest(&o);
        let short = linear_time_to_rest(&o, 1e-7 * o.fall_time()).unwrap();
        assert!(
            (short - series).abs() < 1e-5 * series,
            "{short} vs {series}"
        );
    }

    #[test]
    fn each_method_rests_where_its_reference_says() {
        let o = Options::tour();
        let t0 = o.fall_time();
        let (t_tot, tc) = (o.time_to_rest(), o.soft_contact_time * t0);
        // Resting contact: early by the tail left when the detector fires (< 10⁻³ t_tot).
        let rest = events_rest(&o).unwrap().relative_error(t_tot);
        assert!(rest < 0.0 && rest > -1e-3, "{rest}");
        // TC: early by about e t_c/(1 − e) = 4 t_c.
        let tc_run = events_tc(&o, o.tc * t0).unwrap();
        let early = t_tot - tc_run.time_to_rest.unwrap();
        assert!(early > 0.0 && early < 8.0 * o.tc * t0, "{early}");
        // Soft laws against their bounce maps at t_c/50 (O(dt), 1.3·10⁻³ for the linear law
        // at the defaults: docs/scenes/bouncing_ball_methods.md).
        let linear = soft_linear(&o, tc, o.steps_per_contact).unwrap();
        let map = linear_time_to_rest(&o, tc).unwrap();
        assert!(
            linear.relative_error(map).abs() < 1e-2,
            "{:?} vs {map}",
            linear.time_to_rest
        );
        let hertz = soft_hertz(&o, tc, o.steps_per_contact).unwrap();
        let map = kuwabara_kono_time_to_rest(&o, tc).unwrap();
        assert!(
            hertz.relative_error(map).abs() < 1e-2,
            "{:?}",
            hertz.time_to_rest
        );
        // Hertz–Kuwabara–Kono's e rises at low speed: it rests well after t_tot.
        assert!(hertz.relative_error(t_tot) > 0.1);
        // Moreau–Jean: within three steps per resolved bounce (granular-contact's test).
        let step = o.contact_step * t0;
        let mj = contact(&o, step).unwrap();
        let late = mj.time_to_rest.unwrap() - t_tot;
        assert!(late.abs() < 3.0 * step * mj.bounces as f64, "{late}");
    }

    #[test]
    fn bad_options_are_refused_with_their_value() {
        let parse = |words: &[&str]| scene_options(words, Options::validate);
        let err = parse(&["--restitution", "1"]).unwrap_err();
        assert!(err.contains("--restitution 1"), "{err}");
        let err = parse(&["--height", "-2"]).unwrap_err();
        assert!(err.contains("--height -2"), "{err}");
        assert!(parse(&["--steps-per-contact", "2"]).is_err());
        assert!(parse(&[]).is_ok());
    }
}

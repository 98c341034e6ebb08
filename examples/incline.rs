//! A disk or a sphere released on an incline: rolling or slipping, against theory.
//!
//! ```text
//! cargo run --release --example incline [-- --theta 30 --friction 0.2 --shape disk|sphere --out DIR]
//! ```
//!
//! A body of inertia factor q rolls without slip at a = g sin θ/(1 + q) iff
//! tan θ ≤ μ (1 + q)/q, and slides at a = g (sin θ − μ cos θ) above. Writes the trajectory
//! (t, distance, speed, a ω) as CSV.

use std::fmt::Write as _;
use std::time::Instant;

use clap::Parser;
use granular::contact::{ContactDynamics, ContactState, NewtonCoulomb, Settings};
use granular::core::{InertiaFactor, Spinning};
use granular::prelude::*;
use granular::scene::wall::{ParryVector, Plane};
use granular_examples::{Output, Report, cli};

const G: f64 = 9.81;
const RADIUS: f64 = 0.05;
const DURATION: f64 = 1.0;

/// A disk or a sphere released on an incline: rolling or slipping, against theory.
#[derive(Debug, Parser)]
#[command(name = "incline")]
struct Cli {
    /// Incline angle θ (degrees)
    #[arg(long, default_value_t = 30.0)]
    theta: f64,
    /// Coulomb friction μ between body and incline
    #[arg(long, default_value_t = 0.2)]
    friction: f64,
    /// Body: disk or sphere
    #[arg(long, default_value = "disk")]
    shape: String,
    #[command(flatten)]
    output: Output,
}

fn main() {
    if let Err(e) = run() {
        eprintln!("incline: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let cli = cli::parse::<Cli>();
    let (theta_deg, mu, shape) = (cli.theta, cli.friction, cli.shape);
    let out = cli.output.dir("incline")?;
    let started = Instant::now();
    let (measured, csv, state) = match shape.as_str() {
        "disk" => roll::<DVec2>(theta_deg, mu)?,
        "sphere" => roll::<DVec3>(theta_deg, mu)?,
        other => return Err(format!("--shape must be disk or sphere, got {other:?}").into()),
    };
    let q = if shape == "disk" {
        InertiaFactor::SOLID_DISK
    } else {
        InertiaFactor::SOLID_SPHERE
    }
    .get();
    let theta = theta_deg.to_radians();
    let rolls = theta.tan() <= mu * (1.0 + q) / q;
    let theory = if rolls {
        G * theta.sin() / (1.0 + q)
    } else {
        G * (theta.sin() - mu * theta.cos())
    };
    let path = out.join("incline.csv");
    std::fs::write(&path, csv)?;
    let mut report = Report::new();
    report
        .line("shape", &shape)
        .num("theta_deg", theta_deg, 4)
        .num("mu", mu, 4)
        .num("inertia_factor", q, 4)
        .num("threshold_tan_theta", mu * (1.0 + q) / q, 6)
        .line("regime_theory", if rolls { "rolling" } else { "slipping" })
        .line(
            "regime_measured",
            match state {
                ContactState::Sticking => "rolling",
                ContactState::Sliding => "slipping",
                ContactState::Open => "flying",
            },
        )
        .num("acceleration", measured, 10)
        .num("acceleration_theory", theory, 10)
        .num("relative_error", ((measured - theory) / theory).abs(), 3)
        .line("csv", path.display())
        .num("seconds", started.elapsed().as_secs_f64(), 3);
    report.print();
    Ok(())
}

/// Releases the body; returns its acceleration, the CSV and the contact's final state.
fn roll<V: ParryVector>(
    theta_deg: f64,
    mu: f64,
) -> Result<(f64, String, ContactState), Box<dyn std::error::Error>> {
    let theta = theta_deg.to_radians();
    let normal = V::from_fn(|a| [-theta.sin(), theta.cos(), 0.0][a]);
    let downhill = V::from_fn(|a| [-theta.cos(), -theta.sin(), 0.0][a]);
    let scene = Scene::<V, Spinning>::builder()
        .gravity(V::from_fn(|a| if a == 1 { -G } else { 0.0 }))
        .wall(SceneWall::new(Plane::new(V::ZERO, normal)?))
        .particle(ParticleInit::new(normal * RADIUS, RADIUS))
        .build()?;
    let law = NewtonCoulomb::constant(0.0, mu)?;
    let mut engine =
        ContactDynamics::builder(scene, law, Settings::new(1e-3).tolerance(1e-12)).build()?;
    let start = engine.scene().particles().positions()[0];
    let mut csv = String::from("t,distance,speed,spin_speed\n");
    for k in 1..=100 {
        engine.advance_to(DURATION * f64::from(k) / 100.0)?;
        let p = engine.scene().particles();
        let spin = V::spin_velocity(p.omega(0), normal * (-RADIUS)).dot(downhill);
        writeln!(
            csv,
            "{},{},{},{}",
            engine.time(),
            (p.positions()[0] - start).dot(downhill),
            p.velocities()[0].dot(downhill),
            -spin
        )?;
    }
    let v = engine.scene().particles().velocities()[0].dot(downhill);
    let state = engine
        .contacts()
        .first()
        .map_or(ContactState::Open, |c| c.state());
    Ok((v / DURATION, csv, state))
}

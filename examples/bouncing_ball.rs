//! A ball bouncing on a floor with constant restitution: infinitely many bounces before
//! t_tot = √(2h/g)(1+e)/(1−e), which the event-driven engine detects as inelastic collapse.
//!
//! ```text
//! cargo run --release --example bouncing_ball [-- --restitution 0.9 --height 1.0 --remedy none|tc|threshold|rest --out DIR]
//! ```
//!
//! Writes `bounces.csv` (simulated against analytic bounce times), `height.csv` and
//! `height.svg` (height against time with the analytic envelope of the apex heights).

use std::fmt::Write as _;

use clap::Parser;
use granular::collision::PerfectSlip;
use granular::core::Restitution;
use granular::events::{CollapsePolicy, EventDriven, EventKind, EventsError};
use granular::prelude::*;
use granular::scene::wall::Plane;
use granular_examples::svg::{Plot, Series, Style};
use granular_examples::{Output, Report, cli};

const RADIUS: f64 = 0.01;
const G: f64 = 9.81;

/// A ball bouncing on a floor with constant restitution until inelastic collapse.
#[derive(Debug, Parser)]
#[command(name = "bouncing_ball")]
struct Cli {
    /// Restitution e of a bounce, in (0, 1]
    #[arg(long, default_value_t = 0.9)]
    restitution: f64,
    /// Drop height h of the ball's lowest point above the floor (m)
    #[arg(long, default_value_t = 1.0)]
    height: f64,
    /// What ends the collapse: none (fail), tc, threshold or rest
    #[arg(long, default_value = "none")]
    remedy: String,
    #[command(flatten)]
    output: Output,
}

fn main() {
    if let Err(e) = run() {
        eprintln!("bouncing_ball: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let cli = cli::parse::<Cli>();
    let (e, h, remedy) = (cli.restitution, cli.height, cli.remedy);
    let out = cli.output.dir("bouncing_ball")?;

    let t0 = (2.0 * h / G).sqrt();
    let t_tot = t0 * (1.0 + e) / (1.0 - e);
    let v0 = (2.0 * G * h).sqrt();
    let policy = match remedy.as_str() {
        "none" => CollapsePolicy::Fail,
        // Elastic below 10⁻³ of the first impact's time scale or speed.
        "tc" => CollapsePolicy::Tc(1e-3 * t0),
        "threshold" => CollapsePolicy::Threshold(1e-3 * v0),
        "rest" => CollapsePolicy::Rest,
        other => {
            return Err(format!("--remedy {other:?}: expected none, tc, threshold or rest").into());
        }
    };
    let scene = Scene::<DVec2>::builder()
        .gravity(DVec2::new(0.0, -G))
        .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::Y)?))
        .particle(ParticleInit::new(DVec2::new(0.0, h + RADIUS), RADIUS))
        .build()?;
    let law = PerfectSlip::new(Restitution::new(e)?);
    let mut engine = EventDriven::builder(scene, law)
        .on_collapse(policy)
        .build()?;

    let t_end = 1.5 * t_tot;
    let samples = 3000;
    let mut bounces = Vec::new();
    let mut heights = Vec::new();
    let mut collapse = None;
    let mut rest = None;
    'run: for k in 0..=samples {
        let t = t_end * f64::from(k) / f64::from(samples);
        loop {
            match engine.step(t) {
                Ok(Some(ev)) => {
                    if let EventKind::WallCollision { .. } = ev.kind {
                        bounces.push(ev.time);
                    }
                    if rest.is_none() && engine.is_resting(0) {
                        rest = Some(ev.time);
                    }
                }
                Ok(None) => break,
                Err(EventsError::InelasticCollapse { time, .. }) => {
                    collapse = Some(time);
                    break 'run;
                }
                Err(other) => return Err(other.into()),
            }
        }
        engine.advance_to(t)?;
        heights.push((t, engine.scene().particles().positions()[0].y - RADIUS));
    }

    let exact = |k: usize| t0 * (1.0 + 2.0 * e * (1.0 - e.powi(k as i32 - 1)) / (1.0 - e));
    let mut csv = String::from("bounce,time,exact,relative_error\n");
    let mut worst: f64 = 0.0;
    for (k, &t) in bounces.iter().enumerate() {
        let x = exact(k + 1);
        let err = (t - x).abs() / x;
        // The first 40 bounces, before any remedy changes the physics.
        if k < 40 {
            worst = worst.max(err);
        }
        writeln!(csv, "{},{t:.15e},{x:.15e},{err:.3e}", k + 1)?;
    }
    std::fs::write(out.join("bounces.csv"), csv)?;
    let mut csv = String::from("time,height\n");
    for (t, y) in &heights {
        writeln!(csv, "{t:.9e},{y:.9e}")?;
    }
    std::fs::write(out.join("height.csv"), csv)?;

    // Apex after a bounce at t: h ((1 − e)(t_tot − t)/(2 t0))², the analytic envelope.
    let envelope: Vec<(f64, f64)> = (0..=400)
        .map(|k| {
            let t = t0 + (t_tot - t0) * f64::from(k) / 400.0;
            (t, h * ((1.0 - e) * (t_tot - t) / (2.0 * t0)).powi(2))
        })
        .collect();
    let mut plot = Plot::new(&format!("bouncing ball, e = {e}"), "time", "height");
    plot.add(Series::new("event-driven", heights, Style::Line));
    plot.add(Series::new(
        "apex envelope h((1−e)(t_tot−t)/2t₀)²",
        envelope,
        Style::Dashed,
    ));
    plot.write(&out.join("height.svg"))?;

    let mut report = Report::new();
    report
        .num("restitution", e, 3)
        .num("drop_height", h, 4)
        .line("remedy", &remedy)
        .num("t_tot_analytic", t_tot, 9)
        .line("bounces", bounces.len())
        .num("first_40_bounces_worst_relative_error", worst, 2)
        .line("collapse_detected", collapse.is_some());
    if let Some(t) = collapse {
        report
            .num("collapse_time", t, 9)
            .num("collapse_before_t_tot", t_tot - t, 3);
    }
    match rest {
        Some(t) => report
            .num("time_to_rest", t, 9)
            .num("rest_relative_to_t_tot", t / t_tot, 6),
        None => report.line(
            "time_to_rest",
            "never (ball keeps bouncing or the run stopped)",
        ),
    };
    report.line("output", out.display());
    report.print();
    Ok(())
}

//! A resting column of N frictionless beads on a floor: impulses, penetration, iterations.
//!
//! ```text
//! cargo run --release --example column [-- --particles 20 --warm true|false --steps 100 --out DIR]
//! ```
//!
//! At rest the contact under bead i carries the weight above it: p_i = m g h (N − i) per
//! step. Cold Gauss–Seidel needs O(N²) sweeps a step; warm-started from the previous step's
//! impulses, O(1). Writes the impulses (CSV) and the iterations of every step (CSV).

use std::fmt::Write as _;
use std::time::Instant;

use clap::{ArgAction, Parser};
use granular::contact::{ContactDynamics, Frictionless, Partner, Settings};
use granular::prelude::*;
use granular::scene::Mass;
use granular::scene::wall::Plane;
use granular_examples::{Output, Report, cli};

const G: f64 = 9.81;
const A: f64 = 0.5;
const H: f64 = 1e-3;

fn main() {
    if let Err(e) = run() {
        eprintln!("column: {e}");
        std::process::exit(1);
    }
}

/// A resting column of frictionless beads on a floor, solved by contact dynamics.
#[derive(Debug, Parser)]
#[command(name = "column")]
struct Cli {
    /// Beads in the column
    #[arg(long, default_value_t = 20)]
    particles: usize,
    /// Warm-start each step from the previous step's impulses (true or false)
    #[arg(long, default_value_t = true, action = ArgAction::Set)]
    warm: bool,
    /// Time steps
    #[arg(long, default_value_t = 100)]
    steps: usize,
    #[command(flatten)]
    output: Output,
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let cli = cli::parse::<Cli>();
    let (n, warm, steps) = (cli.particles, cli.warm, cli.steps);
    let out = cli.output.dir("column")?;
    if n == 0 {
        return Err("--particles must be at least 1".into());
    }
    let started = Instant::now();
    let scene = Scene::<DVec2>::builder()
        .gravity(DVec2::new(0.0, -G))
        .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::Y)?))
        .particles((0..n).map(|i| {
            ParticleInit::new(DVec2::new(0.0, A + 2.0 * A * i as f64), A).mass(Mass::Given(1.0))
        }))
        .build()?;
    let settings = Settings::new(H)
        .warm_start(warm)
        .tolerance(1e-10)
        .max_iterations(10_000_000);
    let mut engine =
        ContactDynamics::builder(scene, Frictionless::constant(0.0)?, settings).build()?;
    let mut iterations_csv = String::from("step,iterations,residual\n");
    let mut iterations = Vec::with_capacity(steps);
    let mut penetration: f64 = 0.0;
    for k in 0..steps {
        let r = engine.step()?;
        writeln!(iterations_csv, "{k},{},{:e}", r.iterations, r.residual)?;
        iterations.push(r.iterations);
        penetration = penetration.max(r.max_penetration);
    }
    let mut impulses_csv = String::from("bead,impulse_below,expected\n");
    let mut worst: f64 = 0.0;
    for c in engine.contacts() {
        let bead = match c.partner() {
            Partner::Wall { .. } => 0,
            Partner::Particle(j) => j,
        };
        let expected = G * H * (n - bead) as f64;
        worst = worst.max((c.impulse().normal - expected).abs() / expected);
        writeln!(impulses_csv, "{bead},{},{expected}", c.impulse().normal)?;
    }
    std::fs::write(out.join("impulses.csv"), impulses_csv)?;
    std::fs::write(out.join("iterations.csv"), iterations_csv)?;
    let later = &iterations[1.min(steps)..];
    let mean_later = later.iter().sum::<usize>() as f64 / later.len().max(1) as f64;
    let mut report = Report::new();
    report
        .line("beads", n)
        .line("warm_start", warm)
        .line("steps", steps)
        .line(
            "first_step_iterations",
            iterations.first().copied().unwrap_or(0),
        )
        .num("mean_iterations_after_first", mean_later, 4)
        .line(
            "max_iterations_after_first",
            later.iter().copied().max().unwrap_or(0),
        )
        .num("worst_impulse_relative_error", worst, 3)
        .num("max_penetration_over_radius", penetration / A, 3)
        .line("csv", out.display())
        .num("seconds", started.elapsed().as_secs_f64(), 3);
    report.print();
    Ok(())
}

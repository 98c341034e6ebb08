//! Homogeneous cooling of an inelastic gas: T(t) against Haff's law
//! T₀/(1 + t/t₀)², 1/t₀ = (1 − e²) ω_E(T₀)/(2d), with the Enskog collision frequency.
//!
//! ```text
//! cargo run --release --example homogeneous_cooling [-- --dim 2 --particles 10000 --packing 0.1 --restitution 0.9 --seed 1 --out DIR]
//! ```
//!
//! Writes `temperature.csv` and `temperature.svg` (log–log, with Haff's law). Haff's law
//! holds until clustering sets in, which a dense or strongly inelastic gas reaches sooner.

use std::fmt::Write as _;

use clap::Parser;
use granular::collision::PerfectSlip;
use granular::core::Restitution;
use granular::events::EventDriven;
use granular::events::gas::periodic_gas;
use granular::prelude::*;
use granular::scene::{ParryVector, observables};
use granular_examples::svg::{Plot, Series, Style};
use granular_examples::{Output, Report, cli, progress};

fn main() {
    if let Err(e) = run() {
        eprintln!("homogeneous_cooling: {e}");
        std::process::exit(1);
    }
}

/// Homogeneous cooling of an inelastic gas against Haff's law.
#[derive(Debug, Parser)]
#[command(name = "homogeneous_cooling")]
struct Cli {
    /// Dimension, 2 or 3
    #[arg(long, default_value_t = 2)]
    dim: usize,
    /// Number of particles
    #[arg(long, default_value_t = 10_000)]
    particles: usize,
    /// Packing fraction η
    #[arg(long, default_value_t = 0.1)]
    packing: f64,
    /// Restitution e, in (0, 1)
    #[arg(long, default_value_t = 0.9)]
    restitution: f64,
    /// Seed of the initial gas
    #[arg(long, default_value_t = 1)]
    seed: u64,
    #[command(flatten)]
    output: Output,
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let cli = cli::parse::<Cli>();
    let (dim, n, packing, e, seed) = (
        cli.dim,
        cli.particles,
        cli.packing,
        cli.restitution,
        cli.seed,
    );
    let out = cli.output.dir("homogeneous_cooling")?;
    match dim {
        2 => cool::<DVec2>(n, packing, e, seed, &out),
        3 => cool::<DVec3>(n, packing, e, seed, &out),
        other => Err(format!("--dim {other}: expected 2 or 3").into()),
    }
}

fn cool<V: ParryVector>(
    n: usize,
    eta: f64,
    e: f64,
    seed: u64,
    out: &std::path::Path,
) -> Result<(), Box<dyn std::error::Error>> {
    // Unit diameter and mass, temperature 1.
    let scene = periodic_gas::<V>(n, 0.5, eta, 1.0, seed)?;
    let (lo, hi) = scene
        .boundaries()
        .domain
        .ok_or("periodic gas has a domain")?;
    let volume: f64 = (0..V::DIM).map(|a| (hi - lo).get(a)).product();
    let n = scene.particles().len() as f64;
    let density = n / volume;
    let temp0 = observables::granular_temperature(scene.particles());
    // Enskog collision frequency at T₀ (σ = m = 1).
    let omega = if V::DIM == 3 {
        4.0 * density * (1.0 - eta / 2.0) / (1.0 - eta).powi(3)
            * (std::f64::consts::PI * temp0).sqrt()
    } else {
        2.0 * density * (1.0 - 7.0 * eta / 16.0) / (1.0 - eta).powi(2)
            * (std::f64::consts::PI * temp0).sqrt()
    };
    let d = V::DIM as f64;
    let t0 = 2.0 * d / ((1.0 - e * e) * omega);
    let mut engine = EventDriven::builder(scene, PerfectSlip::new(Restitution::new(e)?)).build()?;
    let mut csv = String::from("time,temperature,haff\n");
    let (mut simulated, mut haff) = (vec![], vec![]);
    let mut worst_to_t0: f64 = 0.0;
    let samples = 60;
    // Logarithmic sampling from 0.01 t₀ to 3 t₀.
    let bar = progress::bar(samples as u64 + 1, "cooling");
    for k in 0..=samples {
        let t = 0.01 * t0 * 300f64.powf(f64::from(k) / f64::from(samples));
        engine.advance_to(t)?;
        bar.inc(1);
        let temp = observables::granular_temperature(engine.scene().particles());
        let h = temp0 / (1.0 + t / t0).powi(2);
        if t <= t0 {
            worst_to_t0 = worst_to_t0.max((temp - h).abs() / h);
        }
        writeln!(csv, "{t:.6e},{temp:.6e},{h:.6e}")?;
        simulated.push((t / t0, temp / temp0));
        haff.push((t / t0, h / temp0));
    }
    std::fs::write(out.join("temperature.csv"), csv)?;
    let mut plot = Plot::new(
        &format!("homogeneous cooling, {}D, e = {e}", V::DIM),
        "t / t₀",
        "T / T₀",
    )
    .log(true, true);
    plot.add(Series::new("event-driven", simulated, Style::Points));
    plot.add(Series::new("Haff 1/(1 + t/t₀)²", haff, Style::Dashed));
    plot.write(&out.join("temperature.svg"))?;
    let stats = engine.totals();
    let mut report = Report::new();
    report
        .line("dimension", V::DIM)
        .line("particles", n as usize)
        .num("packing_fraction", eta, 3)
        .num("restitution", e, 3)
        .num("haff_time_t0", t0, 5)
        .num("worst_relative_deviation_up_to_t0", worst_to_t0, 2)
        .line("collisions", stats.collisions)
        .num("collisions_per_second", stats.collisions_per_second(), 3)
        .line("output", out.display());
    report.print();
    Ok(())
}

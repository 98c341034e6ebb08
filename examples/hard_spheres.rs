//! Elastic (or inelastic) hard spheres or disks in a periodic box: pressure from the
//! collision virial against Carnahan–Starling (3D) or Henderson (2D), and the speed.
//!
//! ```text
//! cargo run --release --example hard_spheres [-- --dim 3 --particles 32000 --packing 0.30 --t-end 20 --restitution 1.0 --seed 1 --out DIR]
//! ```
//!
//! Writes `pressure.csv` and `pressure.svg`: Z = PV/(NkT) per unit time interval.

use std::fmt::Write as _;

use clap::Parser;
use granular::collision::PerfectSlip;
use granular::core::Restitution;
use granular::events::gas::periodic_gas;
use granular::events::{EventDriven, Stats};
use granular::prelude::*;
use granular::scene::{ParryVector, observables};
use granular_examples::svg::{Plot, Series, Style};
use granular_examples::{Output, Report, cli, progress};

fn main() {
    if let Err(e) = run() {
        eprintln!("hard_spheres: {e}");
        std::process::exit(1);
    }
}

/// Hard spheres or disks in a periodic box: collision-virial pressure and speed.
#[derive(Debug, Parser)]
#[command(name = "hard_spheres")]
struct Cli {
    /// Dimension, 2 or 3
    #[arg(long, default_value_t = 3)]
    dim: usize,
    /// Number of particles
    #[arg(long, default_value_t = 32_000)]
    particles: usize,
    /// Packing fraction η
    #[arg(long, default_value_t = 0.30)]
    packing: f64,
    /// Simulated time (in d √(m/kT), unit diameter, mass and temperature)
    #[arg(long, default_value_t = 20.0)]
    t_end: f64,
    /// Restitution e, in (0, 1]
    #[arg(long, default_value_t = 1.0)]
    restitution: f64,
    /// Seed of the initial positions and velocities
    #[arg(long, default_value_t = 1)]
    seed: u64,
    #[command(flatten)]
    output: Output,
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let cli = cli::parse::<Cli>();
    let (dim, n, packing, time) = (cli.dim, cli.particles, cli.packing, cli.t_end);
    let (e, seed) = (cli.restitution, cli.seed);
    let out = cli.output.dir("hard_spheres")?;
    match dim {
        2 => simulate::<DVec2>(n, packing, time, e, seed, &out),
        3 => simulate::<DVec3>(n, packing, time, e, seed, &out),
        other => Err(format!("--dim {other}: expected 2 or 3").into()),
    }
}

fn simulate<V: ParryVector>(
    n: usize,
    packing: f64,
    time: f64,
    e: f64,
    seed: u64,
    out: &std::path::Path,
) -> Result<(), Box<dyn std::error::Error>> {
    // Unit diameter and mass, temperature 1.
    let scene = periodic_gas::<V>(n, 0.5, packing, 1.0, seed)?;
    let (lo, hi) = scene
        .boundaries()
        .domain
        .ok_or("periodic gas has a domain")?;
    let volume: f64 = (0..V::DIM).map(|a| (hi - lo).get(a)).product();
    let n = scene.particles().len();
    let law = PerfectSlip::new(Restitution::new(e)?);
    let mut engine = EventDriven::builder(scene, law).build()?;
    // Melt the random packing for a tenth of the run, then measure.
    let warm = 0.1 * time;
    engine.advance_to(warm)?;
    let mut total = Stats {
        start: warm,
        end: warm,
        ..Stats::default()
    };
    let mut csv = String::from("time,compressibility\n");
    let mut series = Vec::new();
    let steps = (time - warm).ceil().max(1.0) as usize;
    let bar = progress::TimeBar::new(time, "colliding");
    for k in 1..=steps {
        let t = warm + (time - warm) * k as f64 / steps as f64;
        let s = engine.advance_to(t)?;
        bar.set(t);
        let kt = 2.0 * s.mean_kinetic_energy() / (V::DIM * n) as f64;
        let z = s.pressure(volume, V::DIM) * volume / (n as f64 * kt);
        writeln!(csv, "{t:.6},{z:.6}")?;
        series.push((t, z));
        total.absorb(&s);
    }
    bar.finish();
    std::fs::write(out.join("pressure.csv"), csv)?;
    let eta = packing;
    let (z_ref, reference) = if V::DIM == 3 {
        (
            (1.0 + eta + eta * eta - eta.powi(3)) / (1.0 - eta).powi(3),
            "Carnahan–Starling",
        )
    } else {
        ((1.0 + eta * eta / 8.0) / (1.0 - eta).powi(2), "Henderson")
    };
    let kt = 2.0 * total.mean_kinetic_energy() / (V::DIM * n) as f64;
    let pressure = total.pressure(volume, V::DIM);
    let z = pressure * volume / (n as f64 * kt);
    let mut plot = Plot::new(
        &format!(
            "hard {}, packing {packing}",
            if V::DIM == 3 { "spheres" } else { "disks" }
        ),
        "time",
        "Z = PV/NkT",
    );
    plot.add(Series::new("collision virial", series, Style::Points));
    plot.add(Series::new(
        reference,
        vec![(warm, z_ref), (time, z_ref)],
        Style::Dashed,
    ));
    plot.write(&out.join("pressure.svg"))?;

    let mut report = Report::new();
    report
        .line("dimension", V::DIM)
        .line("particles", n)
        .num(
            "packing_fraction",
            observables::packing_fraction(engine.scene().particles(), volume),
            4,
        )
        .num("restitution", e, 3)
        .num("pressure", pressure, 6)
        .num("temperature", kt, 6)
        .num("compressibility", z, 5)
        .num(
            &format!(
                "compressibility_{}",
                reference.replace('–', "_").to_lowercase()
            ),
            z_ref,
            5,
        )
        .num("relative_difference", (z - z_ref) / z_ref, 2)
        .line("collisions", engine.totals().collisions)
        .num("mean_free_time", total.mean_free_time(n), 4)
        .num(
            "collisions_per_second",
            engine.totals().collisions_per_second(),
            3,
        )
        .num("events_per_second", engine.totals().events_per_second(), 3)
        .line("output", out.display());
    report.print();
    Ok(())
}

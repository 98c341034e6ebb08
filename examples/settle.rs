//! A 3D bed of frictional spheres settling in a box under gravity, with VTK snapshots.
//!
//! ```text
//! cargo run --release --example settle [-- --particles 1000 --t-end 8 --snapshots 6 --out DIR --seed S]
//!     [--base 10] [--periodic] [--lammps-data FILE] [--box-height H]
//! ```
//!
//! `--periodic --lammps-data FILE` makes the bed of the `chute` example and of the LAMMPS
//! peer comparison (`benches/peers/make_chute_bed.sh` runs it).
//!
//! Spheres of diameter 1 start as a loose random gas in a tall box and fall; contacts are a
//! clipped linear spring–dashpot (e = 0.3, t_c = 0.02) with a 2/7 k_n tangential spring and
//! μ = 0.5. Prints the final height, packing fraction of the bed, coordination number and
//! kinetic energy; writes `settle_K.vtk` snapshots that ParaView opens.

use std::time::Instant;

use clap::Parser;
use granular::core::rng;
use granular::prelude::*;
use granular::scene::{Engine, generate, io, observables, wall::AxisBox, wall::Plane};
use granular::soft::SoftEngine;
use granular::soft::law::{
    CundallStrack, Frictional, LinearSpringDashpot, LinearVariant, TangentialStiffness,
};
use granular_examples::{Output, Report, cli, progress};

/// A 3D bed of frictional spheres settling in a box under gravity, with VTK snapshots.
#[derive(Debug, Parser)]
#[command(name = "settle")]
struct Cli {
    /// Number of spheres (diameter 1)
    #[arg(long, default_value_t = 1000)]
    particles: usize,
    /// Simulated time (s; diameter 1 m, g = 9.81 m/s²)
    #[arg(long, default_value_t = 8.0)]
    t_end: f64,
    /// VTK snapshots over the run
    #[arg(long, default_value_t = 6)]
    snapshots: usize,
    /// Seed of the initial gas
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Side of the square base (in d)
    #[arg(long, default_value_t = 10.0)]
    base: f64,
    /// Periodic in x and y over the base, with a floor, instead of a closed box
    #[arg(long)]
    periodic: bool,
    /// Height of the box written into --lammps-data (in d) [default: the starting gas's]
    #[arg(long)]
    box_height: Option<f64>,
    /// Also write the settled bed as a LAMMPS data file (atom_style sphere)
    #[arg(long, value_name = "FILE")]
    lammps_data: Option<std::path::PathBuf>,
    #[command(flatten)]
    output: Output,
}

fn main() {
    if let Err(e) = run() {
        eprintln!("settle: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let cli = cli::parse::<Cli>();
    let (count, t_end, snapshots, seed) = (cli.particles, cli.t_end, cli.snapshots, cli.seed);
    let out = cli.output.dir("settle")?;
    let started = Instant::now();

    // A square base, tall enough to hold the gas at packing fraction 0.15.
    let base = cli.base;
    let height = count as f64 * core::f64::consts::PI / 6.0 / 0.15 / (base * base);
    let (lo, hi) = (DVec3::ZERO, DVec3::new(base, base, height));
    let mut r = rng::stream(seed, 0);
    let mut inits = generate::random_packing(lo, hi, 0.5, 0.15, &mut r)?;
    inits.truncate(count);
    let builder = Scene::<DVec3, Spinning>::builder().gravity(DVec3::new(0.0, 0.0, -9.81));
    let builder = if cli.periodic {
        builder
            .domain(lo, hi)
            .periodic([true, true, false])
            .wall(SceneWall::new(Plane::new(DVec3::ZERO, DVec3::Z)?))
    } else {
        builder.wall(SceneWall::new(AxisBox::new(lo, hi)?))
    };
    let mut scene = builder.particles(inits).reject_overlaps(0.0).build()?;
    generate::maxwell_boltzmann(scene.particles_mut(), 0.1, &mut r)?;
    let m = scene.particles().mass(0);
    let normal = LinearSpringDashpot::from_restitution(0.3, 0.02, 0.5 * m, LinearVariant::Clipped)?;
    let tangential = CundallStrack::new(
        TangentialStiffness::Constant(2.0 / 7.0 * normal.stiffness()),
        0.5,
        0.5,
    )?;
    let mut engine =
        SoftEngine::builder(scene, Frictional::new(normal, tangential), 0.02 / 30.0).build()?;
    let mut rebuilds = 0;
    let bar = progress::TimeBar::new(t_end, "settling");
    for k in 1..=snapshots.max(1) {
        let stats = engine.advance_to(t_end * k as f64 / snapshots.max(1) as f64)?;
        bar.set(engine.time());
        rebuilds += stats.rebuilds;
        io::write_vtk_file(
            engine.scene().particles(),
            engine.time(),
            &out.join(format!("settle_{k}.vtk")),
        )?;
    }
    bar.finish();
    let p = engine.scene().particles();
    let n = p.len();
    let top = p
        .positions()
        .iter()
        .zip(p.radii())
        .map(|(x, r)| x.z + r)
        .fold(0.0, f64::max);
    let mean_z = p.positions().iter().map(|x| x.z).sum::<f64>() / n as f64;
    // A uniform bed of height H has mean centre height H/2.
    let bed = 2.0 * mean_z;
    let volume: f64 = p
        .radii()
        .iter()
        .map(|r| 4.0 / 3.0 * core::f64::consts::PI * r.powi(3))
        .sum();
    let steps = engine.steps();
    let seconds = started.elapsed().as_secs_f64();
    let mut report = Report::new();
    report
        .line("scene", "frictional spheres settling in a box")
        .line("particles", n)
        .line("steps", steps)
        .line("list_rebuilds", rebuilds)
        .num("bed_height", bed, 4)
        .num("top", top, 4)
        .num("packing_fraction", volume / (base * base * bed), 4)
        .num(
            "coordination_number",
            2.0 * engine.last_step().contacts as f64 / n as f64,
            4,
        )
        .num(
            "kinetic_energy_per_particle",
            observables::kinetic_energy(p) / n as f64,
            4,
        )
        .num("seconds", seconds, 3)
        .num(
            "particle_steps_per_second",
            n as f64 * steps as f64 / seconds,
            4,
        )
        .line("snapshots", out.display());
    if let Some(path) = &cli.lammps_data {
        let top_of_box = cli.box_height.unwrap_or(height);
        let frame = io::FrameBox {
            lo,
            hi: DVec3::new(base, base, top_of_box),
            periodic: [cli.periodic, cli.periodic, false],
        };
        let mut file = std::io::BufWriter::new(std::fs::File::create(path)?);
        io::LammpsData::from_particles(p, &frame)?.write(&mut file)?;
        report.line("lammps_data", path.display());
    }
    report.print();
    Ok(())
}

//! Writes one small 2D and one small 3D scene in every file format of `granular::scene::io`,
//! for the readers users have (`.ci/check_formats` reads them with LAMMPS, VTK and ASE).
//!
//! ```text
//! cargo run --release --example write_formats [-- --particles 20 --out DIR]
//! ```
//!
//! Writes `bed_3d.data`, `bed_2d.data` (LAMMPS data), `bed_3d.dump`, `bed_2d.dump` (LAMMPS
//! dump, two frames each), `bed_3d.extxyz`, `bed_2d.extxyz` (extended XYZ) and the VTU
//! series `bed_3d_NNNN.vtu` + `bed_3d.pvd` (and the same for 2D), and ends with the
//! `name: value` block of what it wrote.

use clap::Parser;
use granular::core::{Spinning, Vector, rng};
use granular::prelude::{DVec2, DVec3};
use granular::scene::io::{self, FrameBox, LammpsData, VtuSeries};
use granular::scene::{ParticleInit, Particles};
use granular_examples::{Output, Report, cli};

/// Writes a small scene in every file format of the library.
#[derive(Debug, Parser)]
#[command(name = "write_formats")]
struct Cli {
    /// Particles per scene (on a simple lattice, radius 0.4, unit spacing)
    #[arg(long, default_value_t = 20)]
    particles: usize,
    #[command(flatten)]
    output: Output,
}

fn main() {
    if let Err(e) = run() {
        eprintln!("write_formats: {e}");
        std::process::exit(1);
    }
}

/// Particles on a lattice of spacing 1 (radius 0.4), with random velocities and spins.
fn bed<V: Vector>(n: usize) -> Result<Particles<V, Spinning>, Box<dyn std::error::Error>> {
    let side = (n as f64).powf(1.0 / V::DIM as f64).ceil() as usize;
    let mut r = rng::stream(1, 0);
    let mut p = Particles::<V, Spinning>::new();
    for k in 0..n {
        let site = V::from_fn(|a| 0.5 + ((k / side.pow(a as u32)) % side) as f64);
        let spin = V::gaussian(&mut r).cross(V::gaussian(&mut r));
        let init = ParticleInit::new(site, 0.4)
            .velocity(V::gaussian(&mut r))
            .omega(spin)
            .material((k % 2) as u16);
        p.push(init, 1.0)?;
    }
    Ok(p)
}

fn write_all<V: Vector>(
    n: usize,
    tag: &str,
    out: &std::path::Path,
    report: &mut Report,
) -> Result<(), Box<dyn std::error::Error>> {
    let p = bed::<V>(n)?;
    let side = (n as f64).powf(1.0 / V::DIM as f64).ceil();
    let frame = FrameBox {
        lo: V::splat(0.0),
        hi: V::splat(side),
        periodic: [true, true, V::DIM == 2],
    };
    let stem = format!("bed_{tag}");
    let mut data = Vec::new();
    LammpsData::from_particles(&p, &frame)?.write(&mut data)?;
    std::fs::write(out.join(format!("{stem}.data")), data)?;
    let mut dump = Vec::new();
    io::write_lammps_dump(&p, 0, 0.0, &frame, &mut dump)?;
    io::write_lammps_dump(&p, 100, 0.1, &frame, &mut dump)?;
    std::fs::write(out.join(format!("{stem}.dump")), dump)?;
    io::write_extxyz_file(&p, 0.0, &frame, &out.join(format!("{stem}.extxyz")))?;
    let mut series = VtuSeries::new(out, &stem);
    series.write(&p, 0.0)?;
    series.write(&p, 0.1)?;
    report.line(&format!("particles_{tag}"), p.len());
    Ok(())
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let cli = cli::parse::<Cli>();
    let out = cli.output.dir("write_formats")?;
    let mut report = Report::new();
    write_all::<DVec3>(cli.particles, "3d", &out, &mut report)?;
    write_all::<DVec2>(cli.particles, "2d", &out, &mut report)?;
    report.line("output", out.display());
    report.print();
    Ok(())
}

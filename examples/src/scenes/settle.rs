//! A 3D bed of frictional spheres settling in a box under gravity, with VTK snapshots and
//! checkpoints.
//!
//! Spheres of diameter 1 start as a loose random gas in a tall box and fall; contacts are a
//! clipped linear spring–dashpot (e = 0.3, t_c = 0.02) with a 2/7 k_n tangential spring and
//! μ = 0.5. The closing block gives the final height, packing fraction of the bed,
//! coordination number and kinetic energy; `settle_K.vtk` snapshots open in ParaView.
//!
//! With `--checkpoint-every S` the engine's state goes to `settle.ckpt` in the output folder
//! every S seconds of simulated time (replaced each time, never left half written);
//! `--resume FILE` continues a run from such a file with the same options, and ends with
//! the closing block of the uninterrupted run, bit for bit in every simulated number: the
//! run stops at the same times (snapshots and checkpoints), and the checkpoint holds the
//! engine's complete state.

use std::path::{Path, PathBuf};

use granular::core::rng;
use granular::prelude::*;
use granular::scene::{Engine, generate, io, observables, wall::AxisBox, wall::Plane};
use granular::soft::SoftEngine;
use granular::soft::law::{
    CundallStrack, Frictional, LinearSpringDashpot, LinearVariant, TangentialStiffness,
};

use crate::{Report, progress};

/// The engine of the bed.
pub type Bed = SoftEngine<DVec3, Spinning, Frictional<LinearSpringDashpot>>;

/// Name of the checkpoint file in the output folder.
pub const CHECKPOINT: &str = "settle.ckpt";

/// Options of the scene.
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct Options {
    /// Number of spheres (diameter 1)
    #[arg(long, default_value_t = 1000)]
    pub particles: usize,
    /// Simulated time (s; diameter 1 m, g = 9.81 m/s²)
    #[arg(long, default_value_t = 8.0)]
    pub t_end: f64,
    /// VTK snapshots over the run
    #[arg(long, default_value_t = 6)]
    pub snapshots: usize,
    /// Seed of the initial gas
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Side of the square base (in d)
    #[arg(long, default_value_t = 10.0)]
    pub base: f64,
    /// Periodic in x and y over the base, with a floor, instead of a closed box
    #[arg(long)]
    pub periodic: bool,
    /// Height of the box written into --lammps-data (in d) [default: the starting gas's]
    #[arg(long)]
    pub box_height: Option<f64>,
    /// Also write the settled bed as a LAMMPS data file (atom_style sphere)
    #[arg(long, value_name = "FILE")]
    pub lammps_data: Option<PathBuf>,
    /// Write the engine's state to settle.ckpt in the output folder every S seconds of
    /// simulated time
    #[arg(long, value_name = "S")]
    pub checkpoint_every: Option<f64>,
    /// Continue the run saved in this checkpoint (same options as the run that wrote it)
    #[arg(long, value_name = "FILE")]
    pub resume: Option<PathBuf>,
    /// Stop at this simulated time (s), as an interrupted run would, after its checkpoint
    #[arg(long, value_name = "T")]
    pub stop_at: Option<f64>,
}

/// Checks the options.
///
/// # Errors
/// A checkpoint interval that is not a positive number.
pub fn validate(o: &Options) -> Result<(), String> {
    match o.checkpoint_every {
        Some(s) if !(s.is_finite() && s > 0.0) => Err(format!(
            "--checkpoint-every must be a positive time, not {s}"
        )),
        _ => Ok(()),
    }
}

/// The height of the box that holds the starting gas at packing fraction 0.15.
fn gas_height(o: &Options) -> f64 {
    o.particles as f64 * core::f64::consts::PI / 6.0 / 0.15 / (o.base * o.base)
}

/// The bed at t = 0.
fn fresh(o: &Options) -> Result<Bed, Box<dyn std::error::Error>> {
    let (lo, hi) = (DVec3::ZERO, DVec3::new(o.base, o.base, gas_height(o)));
    let mut r = rng::stream(o.seed, 0);
    let mut inits = generate::random_packing(lo, hi, 0.5, 0.15, &mut r)?;
    inits.truncate(o.particles);
    let builder = Scene::<DVec3, Spinning>::builder().gravity(DVec3::new(0.0, 0.0, -9.81));
    let builder = if o.periodic {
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
    let law = Frictional::new(normal, tangential);
    Ok(SoftEngine::builder(scene, law, 0.02 / 30.0).build()?)
}

/// The times the run stops at: each snapshot, and each checkpoint, in order; `Some(k)` marks
/// snapshot k.
fn stops(o: &Options) -> Vec<(f64, Option<usize>)> {
    let count = o.snapshots.max(1);
    let mut stops: Vec<(f64, Option<usize>)> = (1..=count)
        .map(|k| (o.t_end * k as f64 / count as f64, Some(k)))
        .collect();
    if let Some(every) = o.checkpoint_every {
        let mut k = 1.0;
        while k * every < o.t_end {
            stops.push((k * every, None));
            k += 1.0;
        }
    }
    stops.sort_by(|a, b| a.0.total_cmp(&b.0).then(b.1.cmp(&a.1)));
    // A checkpoint at a snapshot's time is the same stop (the snapshot sorts first).
    stops.dedup_by(|later, earlier| later.0.to_bits() == earlier.0.to_bits());
    stops
}

/// Writes the checkpoint through a temporary file, so that an interrupted write leaves the
/// previous checkpoint in place.
fn save(engine: &Bed, out: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let partial = out.join(format!("{CHECKPOINT}.partial"));
    let mut file = std::io::BufWriter::new(std::fs::File::create(&partial)?);
    engine.checkpoint(&mut file)?;
    drop(file);
    std::fs::rename(&partial, out.join(CHECKPOINT))?;
    Ok(())
}

/// Runs the scene into `out` and returns the closing report.
///
/// # Errors
/// A bad scene, a failed step, a checkpoint that cannot be read or written, or a file that
/// cannot be written.
pub fn run(o: &Options, out: &Path) -> Result<Report, Box<dyn std::error::Error>> {
    let started = std::time::Instant::now();
    let mut engine = match &o.resume {
        Some(path) => {
            let file = std::fs::File::open(path)
                .map_err(|e| format!("cannot open {}: {e}", path.display()))?;
            Bed::restore(std::io::BufReader::new(file))?
        }
        None => fresh(o)?,
    };
    let first_step = engine.steps();
    let stop_at = o.stop_at.unwrap_or(f64::INFINITY);
    let bar = progress::TimeBar::new(o.t_end, "settling");
    for (t, snapshot) in stops(o) {
        if t <= engine.time() || t > stop_at {
            continue;
        }
        engine.advance_to(t)?;
        bar.set(engine.time());
        if let Some(k) = snapshot {
            let path = out.join(format!("settle_{k}.vtk"));
            io::write_vtk_file(engine.scene().particles(), engine.time(), &path)?;
        }
        if o.checkpoint_every.is_some() {
            save(&engine, out)?;
        }
    }
    bar.finish();
    let seconds = started.elapsed().as_secs_f64();
    let mut report = closing(o, &engine);
    let steps = engine.steps() - first_step;
    report
        .num("seconds", seconds, 3)
        .num(
            "particle_steps_per_second",
            engine.scene().particles().len() as f64 * steps as f64 / seconds,
            4,
        )
        .line("snapshots", out.display());
    if let Some(path) = &o.lammps_data {
        let frame = io::FrameBox {
            lo: DVec3::ZERO,
            hi: DVec3::new(o.base, o.base, o.box_height.unwrap_or(gas_height(o))),
            periodic: [o.periodic, o.periodic, false],
        };
        let mut file = std::io::BufWriter::new(std::fs::File::create(path)?);
        io::LammpsData::from_particles(engine.scene().particles(), &frame)?.write(&mut file)?;
        report.line("lammps_data", path.display());
    }
    Ok(report)
}

/// The simulated numbers of the closing block.
fn closing(o: &Options, engine: &Bed) -> Report {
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
    let mut report = Report::new();
    report
        .line("scene", "frictional spheres settling in a box")
        .line("particles", n)
        .num("time", engine.time(), 6)
        .line("steps", engine.steps())
        .line("list_rebuilds", engine.rebuilds())
        .num("bed_height", bed, 4)
        .num("top", top, 4)
        .num("packing_fraction", volume / (o.base * o.base * bed), 4)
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
        .line(
            "kinetic_energy_bits",
            format!("{:#018x}", observables::kinetic_energy(p).to_bits()),
        );
    report
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::scene_options;

    fn options(words: &[&str]) -> Options {
        scene_options::<Options>(words, validate).unwrap()
    }

    /// The closing block without the wall-clock lines and the output folder.
    fn simulated(report: &Report) -> Vec<(String, String)> {
        let clock = ["seconds", "particle_steps_per_second", "snapshots"];
        report
            .lines()
            .iter()
            .filter(|(name, _)| !clock.contains(&name.as_str()))
            .cloned()
            .collect()
    }

    #[test]
    fn a_resumed_settle_ends_with_the_closing_block_of_a_straight_run() {
        let dir = std::env::temp_dir().join(format!("settle-resume-{}", std::process::id()));
        let (straight, parts) = (dir.join("straight"), dir.join("parts"));
        std::fs::create_dir_all(&straight).unwrap();
        std::fs::create_dir_all(&parts).unwrap();
        let run_words = [
            "--particles",
            "40",
            "--base",
            "4",
            "--t-end",
            "0.3",
            "--snapshots",
            "2",
            "--checkpoint-every",
            "0.1",
        ];
        let whole = run(&options(&run_words), &straight).unwrap();

        let mut interrupted = run_words.to_vec();
        interrupted.extend(["--stop-at", "0.2"]);
        let first = run(&options(&interrupted), &parts).unwrap();
        let checkpoint = parts.join(CHECKPOINT);
        let mut resumed = run_words.to_vec();
        resumed.extend(["--resume", checkpoint.to_str().unwrap()]);
        let rest = run(&options(&resumed), &parts).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();

        assert_eq!(
            first.get("time"),
            Some("0.200000"),
            "the first part stops at 0.2"
        );
        assert_eq!(simulated(&rest), simulated(&whole));
    }

    #[test]
    fn a_checkpoint_interval_must_be_positive() {
        let error = scene_options::<Options>(&["--checkpoint-every", "0"], validate).unwrap_err();
        assert!(error.contains("--checkpoint-every"), "{error}");
    }
}

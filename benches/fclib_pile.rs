//! Writes the local problems of a contact-dynamics pile's steps as FCLIB files, and solves
//! each file again with the engine's Gauss–Seidel, for `benches/peers/siconos.py` to solve
//! the same files with Siconos' NSGS.
//!
//! ```text
//! cargo run --release -p granular-benches --features fclib --bin fclib_pile -- \
//!     [--side 100] [--settle 60] [--steps 3] [--tolerance 1e-4] [--dim 2] --out DIR
//! ```
//!
//! The pile is the benches' (`hexagonal_pile`: side² disks of radii in [0.9, 1], μ = 0.5,
//! e = 0, g = 1, h = 0.01), compacted for `--settle` steps at tolerance 10⁻³; then each of
//! `--steps` steps is taken at `--tolerance` and its problem written as `DIR/step_K.h5`,
//! with the engine's impulses as `/solution`. In 3D the pile is one layer of spheres on the
//! same lattice, between two planes of the box (a 3D problem of the same graph).
//!
//! Each file is then read back and solved from zero by [`LocalProblem::solve`] at the same
//! tolerance; `DIR/engine.csv` gets, per file, the contacts, sweeps, residual and the best
//! of three solve times (seconds).

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use clap::Parser;
use granular::contact::{LocalProblem, Settings, export_fclib, import_fclib};
use granular_benches::{hexagonal_pile, sphere_layer};

#[derive(Parser, Debug)]
#[command(about = "Write a pile's step problems as FCLIB files and solve them with the engine")]
struct Options {
    /// Disks per row and rows of the pile (side² disks).
    #[arg(long, default_value_t = 100)]
    side: usize,
    /// Compaction steps before the exported ones.
    #[arg(long, default_value_t = 60)]
    settle: usize,
    /// Steps whose problems are written.
    #[arg(long, default_value_t = 3)]
    steps: usize,
    /// Solver tolerance of the exported steps and of the solves.
    #[arg(long, default_value_t = 1e-4)]
    tolerance: f64,
    /// 2 (disks) or 3 (one layer of spheres).
    #[arg(long, default_value_t = 2)]
    dim: usize,
    /// Output folder.
    #[arg(long)]
    out: PathBuf,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let o = Options::parse();
    std::fs::create_dir_all(&o.out)?;
    let files = match o.dim {
        2 => write_steps(&mut hexagonal_pile(o.side, 1e-3)?, &o)?,
        3 => write_steps(&mut sphere_layer(o.side, 1e-3)?, &o)?,
        d => return Err(format!("--dim {d}: 2 or 3").into()),
    };
    let mut csv = std::fs::File::create(o.out.join("engine.csv"))?;
    writeln!(csv, "file,contacts,sweeps,residual,seconds")?;
    let settings = Settings::new(0.01)
        .tolerance(o.tolerance)
        .max_iterations(100_000);
    for file in files {
        let problem = import_fclib(&file)?;
        let (solve, seconds) = timed(&problem, &settings)?;
        let name = file.file_name().map(|s| s.to_string_lossy().into_owned());
        let name = name.unwrap_or_default();
        println!(
            "{name}: {} contacts, {} sweeps, residual {:.3e}, {:.4} s",
            problem.contacts(),
            solve.sweeps,
            solve.residual,
            seconds
        );
        writeln!(
            csv,
            "{name},{},{},{:e},{:e}",
            problem.contacts(),
            solve.sweeps,
            solve.residual,
            seconds
        )?;
    }
    Ok(())
}

/// Compacts the pile, then takes the exported steps; returns the files written.
fn write_steps<E>(engine: &mut E, o: &Options) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>>
where
    E: Exporting,
{
    for _ in 0..o.settle {
        engine.step_once()?;
    }
    engine.set_tolerance(o.tolerance)?;
    let mut files = Vec::new();
    for k in 0..o.steps {
        engine.step_once()?;
        let problem = engine.problem()?;
        let file = o.out.join(format!("step_{k}.h5"));
        export_fclib(&file, &problem)?;
        files.push(file);
    }
    Ok(files)
}

/// The best of three solves from zero.
fn timed(
    problem: &LocalProblem,
    settings: &Settings,
) -> Result<(granular::contact::LocalSolve, f64), Box<dyn std::error::Error>> {
    let mut best = f64::INFINITY;
    let mut last = None;
    for _ in 0..3 {
        let start = Instant::now();
        let solve = problem.solve(settings, None)?;
        best = best.min(start.elapsed().as_secs_f64());
        last = Some(solve);
    }
    Ok((last.ok_or("no solve")?, best))
}

/// The engine calls the export needs, in 2D and 3D alike.
trait Exporting {
    fn step_once(&mut self) -> Result<(), Box<dyn std::error::Error>>;
    fn set_tolerance(&mut self, tolerance: f64) -> Result<(), Box<dyn std::error::Error>>;
    fn problem(&self) -> Result<LocalProblem, Box<dyn std::error::Error>>;
}

impl<V, L> Exporting for granular::contact::ContactDynamics<V, granular::core::Spinning, L>
where
    V: granular::scene::wall::ParryVector,
    L: granular::contact::ContactLaw<granular::core::Spinning>,
{
    fn step_once(&mut self) -> Result<(), Box<dyn std::error::Error>> {
        self.step()?;
        Ok(())
    }

    fn set_tolerance(&mut self, tolerance: f64) -> Result<(), Box<dyn std::error::Error>> {
        let settings = (*self.settings())
            .tolerance(tolerance)
            .max_iterations(100_000);
        self.set_settings(settings)?;
        Ok(())
    }

    fn problem(&self) -> Result<LocalProblem, Box<dyn std::error::Error>> {
        Ok(self.local_problem()?)
    }
}

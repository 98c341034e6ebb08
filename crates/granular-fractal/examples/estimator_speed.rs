//! CPU seconds of every estimator, with its defaults, on a 2D off-lattice DLA cluster.
//!
//! ```text
//! cargo run --release -p granular-fractal --example estimator_speed -- \
//!     [--particles N] [--seed S] [--cache FILE] [--only NAME]
//! ```
//!
//! The cluster (10⁶ particles of radius 1 by default, grown by granular-aggregation's
//! off-lattice walkers) is written once as CSV to the cache file (default
//! `/tmp/granular-dla2d-N-S.csv`) and read back on later runs, so that the timings compare
//! estimators, not growth. Each estimator is timed by the CPU time of this thread, which a
//! loaded machine stretches far less than the wall clock. `--only` times one estimator:
//! `box`, `sandbox`, `correlation`, `gyration` or `mass-radius`.

use std::fmt::Write as _;
use std::path::PathBuf;

use glam::DVec2;
use granular_aggregation::{Growth, OffLattice};
use granular_core::PointCloud;
use granular_fractal::read::read_points_file;
use granular_fractal::{
    BoxCounting, Correlation, Estimate, Estimator, FractalError, Gyration, MassRadius, Sandbox,
};

struct Options {
    particles: usize,
    seed: u64,
    cache: Option<PathBuf>,
    only: Option<String>,
}

fn options() -> Result<Options, String> {
    let mut o = Options {
        particles: 1_000_000,
        seed: 1,
        cache: None,
        only: None,
    };
    let mut args = std::env::args().skip(1);
    while let Some(flag) = args.next() {
        let mut value = || args.next().ok_or(format!("{flag} needs a value"));
        match flag.as_str() {
            "--particles" => o.particles = value()?.parse().map_err(|e| format!("{e}"))?,
            "--seed" => o.seed = value()?.parse().map_err(|e| format!("{e}"))?,
            "--cache" => o.cache = Some(PathBuf::from(value()?)),
            "--only" => o.only = Some(value()?),
            _ => return Err(format!("unknown option {flag}")),
        }
    }
    Ok(o)
}

/// The cluster from the cache file, grown and written there first if absent.
fn cluster(o: &Options) -> Result<PointCloud<DVec2>, String> {
    let path = o.cache.clone().unwrap_or_else(|| {
        PathBuf::from(format!(
            "/tmp/granular-dla2d-{}-{}.csv",
            o.particles, o.seed
        ))
    });
    if !path.exists() {
        let started = thread_seconds();
        let grown = OffLattice::<DVec2>::new(o.particles, 1.0)
            .map_err(|e| e.to_string())?
            .seed(o.seed)
            .grow()
            .map_err(|e| e.to_string())?;
        eprintln!("grown in {:.1} CPU s", thread_seconds() - started);
        let mut text = String::from("x,y\n");
        for p in granular_core::PointSet::positions(&grown) {
            // Display of f64 is the shortest string that reads back to the same value.
            writeln!(text, "{},{}", p.x, p.y).map_err(|e| e.to_string())?;
        }
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    let table = read_points_file(&path, 2).map_err(|e| e.to_string())?;
    table.cloud().map_err(|e| e.to_string())
}

/// One estimator on the cluster.
type Run<'a> = dyn Fn() -> Result<Estimate, FractalError> + 'a;

fn thread_seconds() -> f64 {
    cpu_time::ThreadTime::try_now().map_or(f64::NAN, |t| t.as_duration().as_secs_f64())
}

fn main() {
    let run = || -> Result<(), String> {
        let o = options()?;
        let set = cluster(&o)?;
        let estimators: [(&str, &Run); 5] = [
            ("box", &|| BoxCounting::default().estimate(&set)),
            ("sandbox", &|| Sandbox::default().estimate(&set)),
            ("correlation", &|| Correlation::default().estimate(&set)),
            ("gyration", &|| Gyration::default().estimate(&set)),
            ("mass-radius", &|| MassRadius::default().estimate(&set)),
        ];
        let mut total = 0.0;
        for (name, estimate) in estimators {
            if o.only.as_deref().is_some_and(|only| only != name) {
                continue;
            }
            let started = thread_seconds();
            let e = estimate().map_err(|e| format!("{name}: {e}"))?;
            let cpu = thread_seconds() - started;
            total += cpu;
            println!("{name:12} {cpu:7.3} CPU s   D = {e}");
        }
        println!("{:12} {total:7.3} CPU s", "total");
        Ok(())
    };
    if let Err(e) = run() {
        eprintln!("estimator_speed: {e}");
        std::process::exit(1);
    }
}

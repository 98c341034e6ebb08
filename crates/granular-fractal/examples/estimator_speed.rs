//! CPU seconds of every estimator, with its defaults, on an off-lattice DLA cluster.
//!
//! ```text
//! cargo run --release -p granular-fractal --example estimator_speed -- \
//!     [--particles N] [--seed S] [--dim 2|3] [--cache FILE] [--only NAME] [--raw3 FILE] \
//!     [--raw2 FILE] [--fft-cells N] [--dump FILE]
//! ```
//!
//! The 2D cluster (10⁶ particles of radius 1 by default, grown by granular-aggregation's
//! off-lattice walkers) is written once as CSV to the cache file (default
//! `/tmp/granular-dla2d-N-S.csv`) and read back on later runs, so that the timings compare
//! estimators, not growth. Each estimator is timed by the CPU time of this thread, which a
//! loaded machine stretches far less than the wall clock. `--only` times one estimator:
//! `box`, `sandbox`, `correlation`, `gyration` or `mass-radius`. `--dim 3` grows a 3D
//! cluster instead and keeps it as little-endian f64 triples in growth order (default
//! `/tmp/granular-dla3d-N-S.f64`), the format of `dla_dimension_targets --cache`, whose
//! files `--raw3 FILE` reads; a 3D cluster is read as that harness reads it: grown from its
//! first point. `--raw2 FILE` reads a 2D cluster of that harness (little-endian f64 pairs in
//! growth order) the same way. `--fft-cells N` sets the correlation's occupancy-grid budget
//! instead of its default. `--dump FILE` writes every estimate's dimension, errors and measured points
//! in full precision, to compare two builds of the estimators on the same cluster.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use glam::{DVec2, DVec3};
use granular_aggregation::{Growth, OffLattice};
use granular_core::{PointCloud, PointSet, Vector};
use granular_fractal::read::read_points_file;
use granular_fractal::{
    BoxCounting, Correlation, Estimate, Estimator, FractalError, Gyration, MassRadius, Sandbox,
};

struct Options {
    particles: usize,
    seed: u64,
    cache: Option<PathBuf>,
    only: Option<String>,
    raw3: Option<PathBuf>,
    raw2: Option<PathBuf>,
    fft_cells: Option<usize>,
    dim: usize,
    dump: Option<PathBuf>,
}

fn options() -> Result<Options, String> {
    let mut o = Options {
        particles: 1_000_000,
        seed: 1,
        cache: None,
        only: None,
        raw3: None,
        raw2: None,
        fft_cells: None,
        dim: 2,
        dump: None,
    };
    let mut args = std::env::args().skip(1);
    while let Some(flag) = args.next() {
        let mut value = || args.next().ok_or(format!("{flag} needs a value"));
        match flag.as_str() {
            "--particles" => o.particles = value()?.parse().map_err(|e| format!("{e}"))?,
            "--seed" => o.seed = value()?.parse().map_err(|e| format!("{e}"))?,
            "--cache" => o.cache = Some(PathBuf::from(value()?)),
            "--only" => o.only = Some(value()?),
            "--raw3" => o.raw3 = Some(PathBuf::from(value()?)),
            "--raw2" => o.raw2 = Some(PathBuf::from(value()?)),
            "--fft-cells" => o.fft_cells = Some(value()?.parse().map_err(|e| format!("{e}"))?),
            "--dim" => o.dim = value()?.parse().map_err(|e| format!("{e}"))?,
            "--dump" => o.dump = Some(PathBuf::from(value()?)),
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

/// The 3D cluster of the cache file, grown and written there first if absent.
fn cluster3(o: &Options) -> Result<Grown<DVec3>, String> {
    let path = o.cache.clone().unwrap_or_else(|| {
        PathBuf::from(format!(
            "/tmp/granular-dla3d-{}-{}.f64",
            o.particles, o.seed
        ))
    });
    if !path.exists() {
        let started = thread_seconds();
        let grown = OffLattice::<DVec3>::new(o.particles, 1.0)
            .map_err(|e| e.to_string())?
            .seed(o.seed)
            .grow()
            .map_err(|e| e.to_string())?;
        eprintln!("grown in {:.1} CPU s", thread_seconds() - started);
        let bytes: Vec<u8> = PointSet::positions(&grown)
            .iter()
            .flat_map(|p| p.to_array())
            .flat_map(f64::to_le_bytes)
            .collect();
        std::fs::write(&path, bytes).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    raw_cluster(&path)
}

/// A cluster in growth order, grown from its first point.
struct Grown<V>(Vec<V>);

impl<V: Vector> PointSet<V> for Grown<V> {
    fn positions(&self) -> &[V] {
        &self.0
    }

    fn growth_seed(&self) -> Option<usize> {
        Some(0)
    }
}

/// The coordinates of a raw file of little-endian f64 values.
fn raw_values(path: &Path) -> Result<Vec<f64>, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(bytes
        .chunks_exact(8)
        .map(|b| f64::from_le_bytes(b.try_into().unwrap_or([0; 8])))
        .collect())
}

/// The 3D cluster of a raw file of little-endian f64 triples.
fn raw_cluster(path: &Path) -> Result<Grown<DVec3>, String> {
    let x = raw_values(path)?;
    Ok(Grown(
        x.chunks_exact(3)
            .map(|c| DVec3::new(c[0], c[1], c[2]))
            .collect(),
    ))
}

/// The 2D cluster of a raw file of little-endian f64 pairs.
fn raw_cluster2(path: &Path) -> Result<Grown<DVec2>, String> {
    let x = raw_values(path)?;
    Ok(Grown(
        x.chunks_exact(2).map(|c| DVec2::new(c[0], c[1])).collect(),
    ))
}

/// One estimator on the cluster.
type Run<'a> = dyn Fn() -> Result<Estimate, FractalError> + 'a;

fn thread_seconds() -> f64 {
    cpu_time::ThreadTime::try_now().map_or(f64::NAN, |t| t.as_duration().as_secs_f64())
}

/// Times every estimator (or the one of `--only`) on `set`.
fn time_all<V: Vector, S: PointSet<V>>(o: &Options, set: &S) -> Result<(), String> {
    let estimators: [(&str, &Run); 5] = [
        ("box", &|| BoxCounting::default().estimate(set)),
        ("sandbox", &|| Sandbox::default().estimate(set)),
        ("correlation", &|| {
            let c = Correlation::default();
            match o.fft_cells {
                Some(cells) => c.fft_cells(cells)?.estimate(set),
                None => c.estimate(set),
            }
        }),
        ("gyration", &|| Gyration::default().estimate(set)),
        ("mass-radius", &|| MassRadius::default().estimate(set)),
    ];
    let mut total = 0.0;
    let mut dump = String::new();
    for (name, estimate) in estimators {
        if o.only.as_deref().is_some_and(|only| only != name) {
            continue;
        }
        let started = thread_seconds();
        let e = estimate().map_err(|e| format!("{name}: {e}"))?;
        let cpu = thread_seconds() - started;
        total += cpu;
        println!("{name:12} {cpu:7.3} CPU s   D = {e}");
        write_estimate(&mut dump, name, &e).map_err(|e| e.to_string())?;
    }
    println!("{:12} {total:7.3} CPU s", "total");
    if let Some(path) = &o.dump {
        std::fs::write(path, dump).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    Ok(())
}

/// Appends an estimate in full precision (`{:?}` of an f64 reads back to the same value).
fn write_estimate(out: &mut String, name: &str, e: &Estimate) -> std::fmt::Result {
    writeln!(
        out,
        "{name} D {:?} standard {:?} systematic {:?} sampling {:?} range {:?}",
        e.dimension(),
        e.standard_error(),
        e.systematic_error(),
        e.sampling_error(),
        e.range()
    )?;
    for p in e.points() {
        writeln!(out, "{name} {:?} {:?}", p.scale, p.measure)?;
    }
    Ok(())
}

fn main() {
    let run = || -> Result<(), String> {
        let o = options()?;
        match (&o.raw3, &o.raw2, o.dim) {
            (Some(path), _, _) => time_all(&o, &raw_cluster(path)?),
            (None, Some(path), _) => time_all(&o, &raw_cluster2(path)?),
            (None, None, 3) => time_all(&o, &cluster3(&o)?),
            (None, None, 2) => time_all(&o, &cluster(&o)?),
            (None, None, d) => Err(format!("--dim must be 2 or 3, not {d}")),
        }
    };
    if let Err(e) = run() {
        eprintln!("estimator_speed: {e}");
        std::process::exit(1);
    }
}

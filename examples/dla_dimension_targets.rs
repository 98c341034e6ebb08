//! Every fractal estimator, with its defaults, on independent off-lattice DLA clusters:
//! each cluster's D ± stated error, the ensemble mean and spread, and whether the stated
//! errors cover the spread.
//!
//! ```text
//! cargo run --release --example dla_dimension_targets -- [--particles N] [--clusters M]
//!     [--dim 2|3] [--seed S] [--cache DIR] [--fit auto|least-uncertain] [--out DIR]
//! ```
//!
//! Member k of `OffLattice::new(N, 1.0).seed(S)` (random stream k of seed S, the same cluster
//! however it is grown) is grown for k = 0 … M − 1 and measured by box counting, the sandbox,
//! the correlation function, mass–radius about the seed and the radius of gyration over
//! growth order, each with its `default()`. The radius of gyration is also fitted on the
//! ensemble's R_g(N) (`Gyration::ensemble`, R_g² averaged over the members at each N), the
//! natural estimator for growth order. The targets are those of the accepted values: D = 1.71
//! in 2D within 0.02, 2.50 in 3D within 0.05, on every single cluster; and the stated ± of a
//! cluster should cover the ensemble spread σ (its mean at least σ). `--cache DIR` keeps the
//! grown clusters as raw little-endian f64 files and reads them back on the next run.
//! `--fit least-uncertain` fits every estimator over `FitRange::least_uncertain(0.15)` instead
//! of its automatic range. Writes `table.md`, the local slopes of cluster 0 (`local_slopes.md`)
//! and every measured point of every estimate (`curves.tsv`) to `--out` (default
//! `out/dla_dimension_targets`).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use clap::Parser;
use granular::aggregation::{Growth, OffLattice, Space};
use granular::core::{PointSet, Vector};
use granular::fractal::{
    BoxCounting, Correlation, Estimate, Estimator, FitRange, FractalError, Gyration, MassRadius,
    Sandbox,
};
use granular::prelude::{DVec2, DVec3};
use granular_examples::scenes::timing::cpu_seconds;
use granular_examples::{Output, Report, cli, progress};

/// Every estimator on independent off-lattice DLA clusters.
#[derive(Debug, Parser)]
#[command(name = "dla_dimension_targets")]
struct Cli {
    /// Particles per cluster (at least 1000)
    #[arg(long, default_value_t = 1_000_000)]
    particles: usize,
    /// Independent clusters (at least 2)
    #[arg(long, default_value_t = 10)]
    clusters: usize,
    /// Space dimension, 2 or 3
    #[arg(long, default_value_t = 2)]
    dim: usize,
    /// Seed of the growth; cluster k is its random stream k
    #[arg(long, default_value_t = 2026)]
    seed: u64,
    /// Folder in which grown clusters are kept and from which they are read back
    #[arg(long, value_name = "DIR")]
    cache: Option<PathBuf>,
    /// Automatic fit range: `auto` (the default, widest steady window) or
    /// `least-uncertain` (`FitRange::least_uncertain`), both with tolerance 0.15
    #[arg(long, default_value = "auto")]
    fit: String,
    #[command(flatten)]
    output: Output,
}

/// The estimators measured, in the order printed.
const METHODS: [&str; 5] = [
    "box_counting",
    "sandbox",
    "correlation",
    "mass_radius",
    "gyration",
];

fn main() {
    if let Err(e) = run() {
        eprintln!("dla_dimension_targets: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), String> {
    let cli = cli::parse::<Cli>();
    if cli.particles < 1000 || cli.clusters < 2 {
        return Err("need --particles ≥ 1000 and --clusters ≥ 2".to_string());
    }
    let out = cli.output.dir("dla_dimension_targets")?;
    match cli.dim {
        2 => targets::<DVec2>(&cli, 1.71, 0.02, &out),
        3 => targets::<DVec3>(&cli, 2.50, 0.05, &out),
        d => Err(format!("--dim must be 2 or 3, got {d}")),
    }
}

/// One estimator's results over the ensemble.
#[derive(Default)]
struct Column {
    estimates: Vec<Result<Estimate, FractalError>>,
    cpu: f64,
}

fn targets<V: Space>(cli: &Cli, target: f64, bar: f64, out: &Path) -> Result<(), String> {
    let fit = match cli.fit.as_str() {
        "auto" => None,
        "least-uncertain" => Some(FitRange::least_uncertain(0.15).map_err(|e| e.to_string())?),
        other => {
            return Err(format!(
                "--fit must be auto or least-uncertain, got {other}"
            ));
        }
    };
    let model = OffLattice::<V>::new(cli.particles, 1.0)
        .map_err(|e| e.to_string())?
        .seed(cli.seed);
    let mut columns: Vec<Column> = METHODS.iter().map(|_| Column::default()).collect();
    let mut sets = Vec::with_capacity(cli.clusters);
    let mut growth_cpu = 0.0;
    let progress = progress::bar(cli.clusters as u64, "clusters");
    for k in 0..cli.clusters {
        let start = cpu_seconds();
        let set = cluster(&model, k as u64, cli)?;
        growth_cpu += cpu_seconds() - start;
        for (column, name) in columns.iter_mut().zip(METHODS) {
            let start = cpu_seconds();
            let estimate = estimate(name, fit, &set);
            column.cpu += cpu_seconds() - start;
            column.estimates.push(estimate);
        }
        sets.push(set);
        progress.inc(1);
    }
    progress.finish_and_clear();
    let ensemble_gyration = match fit {
        None => Gyration::default().ensemble(&sets),
        Some(f) => Gyration::default().fit(f).ensemble(&sets),
    };
    let mut report = Report::new();
    report
        .line("dimension", V::DIM)
        .line("particles_per_cluster", cli.particles)
        .line("clusters", cli.clusters)
        .line("seed", cli.seed)
        .num("target_d", target, 3)
        .num("target_within", bar, 2)
        .num(
            "growth_cpu_seconds_per_cluster",
            growth_cpu / cli.clusters as f64,
            3,
        );
    let mut table = format!(
        "{}D off-lattice DLA, {} clusters of {} (seed {}), target D = {target} within {bar}\n\n\
         | estimator | per cluster D ± stated | mean | σ | mean stated ± | stated ≥ σ | \
         worst |D − {target}| | CPU s per cluster |\n|---|---|---|---|---|---|---|---|\n",
        V::DIM,
        cli.clusters,
        cli.particles,
        cli.seed
    );
    for (column, name) in columns.iter().zip(METHODS) {
        summarise(name, column, cli.clusters, target, &mut report, &mut table);
    }
    match &ensemble_gyration {
        Ok(e) => {
            report.line("gyration_ensemble", e);
            let _ = writeln!(
                table,
                "| gyration, ensemble R_g(N) | — | {:.4} ± {:.4} | — | — | — | {:.4} | — |",
                e.dimension(),
                e.total_error(),
                (e.dimension() - target).abs()
            );
        }
        Err(err) => {
            report.line("gyration_ensemble", format!("no estimate: {err}"));
        }
    }
    std::fs::write(out.join("table.md"), &table).map_err(|e| e.to_string())?;
    std::fs::write(out.join("local_slopes.md"), local_slopes(&columns))
        .map_err(|e| e.to_string())?;
    std::fs::write(out.join("curves.tsv"), curves(&columns)).map_err(|e| e.to_string())?;
    report.line("output", out.display());
    report.print();
    Ok(())
}

/// Runs estimator `name` with its defaults, or with automatic range `fit` if given.
fn estimate<V: Vector, S: PointSet<V>>(
    name: &str,
    fit: Option<FitRange>,
    set: &S,
) -> Result<Estimate, FractalError> {
    match (name, fit) {
        ("box_counting", None) => BoxCounting::default().estimate(set),
        ("box_counting", Some(f)) => BoxCounting::default().fit(f).estimate(set),
        ("sandbox", None) => Sandbox::default().estimate(set),
        ("sandbox", Some(f)) => Sandbox::default().fit(f).estimate(set),
        ("correlation", None) => Correlation::default().estimate(set),
        ("correlation", Some(f)) => Correlation::default().fit(f).estimate(set),
        ("mass_radius", None) => MassRadius::default().estimate(set),
        ("mass_radius", Some(f)) => MassRadius::default().fit(f).estimate(set),
        (_, None) => Gyration::default().estimate(set),
        (_, Some(f)) => Gyration::default().fit(f).estimate(set),
    }
}

/// Adds one estimator's lines to the report and its row to the table.
fn summarise(
    name: &str,
    column: &Column,
    clusters: usize,
    target: f64,
    report: &mut Report,
    table: &mut String,
) {
    let mut cells = Vec::new();
    let (mut d, mut stated) = (Vec::new(), Vec::new());
    for (k, e) in column.estimates.iter().enumerate() {
        match e {
            Ok(e) => {
                report.line(&format!("{name}_{k}"), e);
                cells.push(format!("{:.3} ± {:.3}", e.dimension(), e.total_error()));
                d.push(e.dimension());
                stated.push(e.total_error());
            }
            Err(err) => {
                report.line(&format!("{name}_{k}"), format!("no estimate: {err}"));
                cells.push("—".to_string());
            }
        }
    }
    let n = d.len() as f64;
    let mean = d.iter().sum::<f64>() / n;
    let sigma = (d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    let mean_stated = stated.iter().sum::<f64>() / n;
    let worst = d.iter().map(|x| (x - target).abs()).fold(0.0, f64::max);
    let covers = mean_stated >= sigma;
    let cpu = column.cpu / clusters as f64;
    report
        .num(&format!("{name}_mean"), mean, 4)
        .num(&format!("{name}_sigma"), sigma, 2)
        .num(&format!("{name}_mean_stated_error"), mean_stated, 2)
        .line(&format!("{name}_stated_covers_sigma"), covers)
        .num(&format!("{name}_worst_distance_to_target"), worst, 2)
        .line(
            &format!("{name}_measured"),
            format!("{} of {clusters}", d.len()),
        )
        .num(&format!("{name}_cpu_seconds_per_cluster"), cpu, 3);
    let _ = writeln!(
        table,
        "| {name} | {} | {mean:.4} | {sigma:.4} | {mean_stated:.4} | {covers} | {worst:.4} | {cpu:.1} |",
        cells.join(", ")
    );
}

/// A grown cluster's positions in growth order, the seed first: a radial set.
struct Grown<V>(Vec<V>);

impl<V: Vector> PointSet<V> for Grown<V> {
    fn positions(&self) -> &[V] {
        &self.0
    }

    fn growth_seed(&self) -> Option<usize> {
        Some(0)
    }
}

/// Member `k` of `model`, read from the cache if it holds it, else grown (and cached).
fn cluster<V: Space>(model: &OffLattice<V>, k: u64, cli: &Cli) -> Result<Grown<V>, String> {
    let file = cli.cache.as_ref().map(|dir| {
        dir.join(format!(
            "dla_{}d_{}_{}_{k}.f64",
            V::DIM,
            cli.particles,
            cli.seed
        ))
    });
    if let Some(points) = file
        .as_deref()
        .and_then(|f| read_cached::<V>(f, cli.particles))
    {
        return Ok(Grown(points));
    }
    let grown = model
        .grow_member(k, &mut |_| {})
        .map_err(|e| e.to_string())?;
    let points = grown.positions().to_vec();
    if let Some(f) = file {
        write_cached(&f, &points).map_err(|e| format!("{}: {e}", f.display()))?;
    }
    Ok(Grown(points))
}

fn write_cached<V: Vector>(file: &Path, points: &[V]) -> std::io::Result<()> {
    if let Some(dir) = file.parent() {
        std::fs::create_dir_all(dir)?;
    }
    let bytes: Vec<u8> = points
        .iter()
        .flat_map(|p| (0..V::DIM).flat_map(|a| p.get(a).to_le_bytes()))
        .collect();
    std::fs::write(file, bytes)
}

/// The cached cluster, if the file exists and holds exactly `n` points.
fn read_cached<V: Vector>(file: &Path, n: usize) -> Option<Vec<V>> {
    let bytes = std::fs::read(file).ok()?;
    if bytes.len() != n * V::DIM * 8 {
        return None;
    }
    let values: Vec<f64> = bytes
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
        .collect();
    Some(
        values
            .chunks_exact(V::DIM)
            .map(|c| V::from_fn(|a| c[a]))
            .collect(),
    )
}

/// The local slopes of every estimator on the first cluster, with the fitted range marked.
fn local_slopes(columns: &[Column]) -> String {
    let mut text = String::from("Local slopes on cluster 0 (* fitted)\n");
    for (column, name) in columns.iter().zip(METHODS) {
        let _ = writeln!(text, "\n{name}");
        if let Some(Ok(e)) = column.estimates.first() {
            let fitted = e.fitted();
            for (i, s) in e.local_slopes().iter().enumerate() {
                let mark = if fitted.contains(&i) { "*" } else { " " };
                let _ = writeln!(text, "{mark} {:>10.2} {:.4}", s.scale, s.dimension);
            }
        }
    }
    text
}

/// Every measured point of every estimate, one line each: estimator, cluster, scale,
/// measure, and whether the automatic range fitted it (tab-separated).
fn curves(columns: &[Column]) -> String {
    let mut text = String::from("estimator\tcluster\tscale\tmeasure\tfitted\n");
    for (column, name) in columns.iter().zip(METHODS) {
        for (k, e) in column.estimates.iter().enumerate() {
            let Ok(e) = e else { continue };
            let fitted = e.fitted();
            for (i, p) in e.points().iter().enumerate() {
                let _ = writeln!(
                    text,
                    "{name}\t{k}\t{:e}\t{:e}\t{}",
                    p.scale,
                    p.measure,
                    u8::from(fitted.contains(&i))
                );
            }
        }
    }
    text
}

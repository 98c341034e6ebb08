//! Speed against error of the shortcuts a DLA code can take: the minimum step near the
//! aggregate, the depth of the distance grids, and a kill ring instead of the exact return.
//!
//! ```text
//! cargo run --release --example dla_speed_error -- [--particles N] [--clusters M] [--out DIR]
//! ```
//!
//! For each setting an ensemble of 2D (and, for the minimum step, 3D) off-lattice clusters
//! gives D from R_g(N) with its standard error, the mean R_g at N, moves and CPU time per
//! particle. The kill ring's bias on the return law is measured directly: walkers started
//! at 1.1 R outside the circle R are followed by walk on spheres in the annulus up to the
//! kill radius (relaunched uniformly if killed), and the Kolmogorov–Smirnov distance of
//! their landing angles from the exterior Poisson kernel is reported. Writes `table.md`,
//! `table.csv` and `speed_error.svg` to `--out` (default `out/dla_speed_error`).

use std::f64::consts::{PI, TAU};
use std::fmt::Write as _;
use std::path::Path;

use clap::Parser;
use granular::aggregation::harmonic::poisson_kernel;
use granular::aggregation::{Cluster, Launch, OffLattice, Space, StepRule, ensemble};
use granular::core::{Vector, rng};
use granular::prelude::{DVec2, DVec3};
use granular_examples::scenes::timing::cpu_seconds;
use granular_examples::svg::{Plot, Series, Style};
use granular_examples::{Output, Report, cli, progress};

/// Start radius of the return-law walkers, in units of the circle's radius.
const START: f64 = 1.1;

/// One measured setting.
struct Row {
    family: &'static str,
    setting: String,
    dim: usize,
    d: f64,
    d_se: f64,
    rg: f64,
    rg_se: f64,
    moves: f64,
    cpu_us: f64,
    kernel_ks: Option<f64>,
}

fn main() {
    if let Err(e) = run() {
        eprintln!("dla_speed_error: {e}");
        std::process::exit(1);
    }
}

/// Speed against error of the shortcuts a DLA code can take.
#[derive(Debug, Parser)]
#[command(name = "dla_speed_error")]
struct Cli {
    /// Particles per cluster (at least 500)
    #[arg(long, default_value_t = 5_000)]
    particles: usize,
    /// Clusters per setting (at least 2)
    #[arg(long, default_value_t = 8)]
    clusters: usize,
    #[command(flatten)]
    output: Output,
}

fn run() -> Result<(), String> {
    let cli = cli::parse::<Cli>();
    let (n, clusters) = (cli.particles, cli.clusters);
    let out = cli.output.dir("dla_speed_error")?;
    if n < 500 || clusters < 2 {
        return Err("need --particles ≥ 500 and --clusters ≥ 2".to_string());
    }
    let base = OffLattice::<DVec2>::new(n, 1.0)
        .map_err(|e| e.to_string())?
        .seed(1);
    let mut rows = Vec::new();
    rows.push(measure(
        "reference",
        "exact return, lune step, all levels",
        &base,
        clusters,
        None,
    )?);
    for eps in [0.05, 0.2, 0.5, 1.0, 2.0] {
        let m = base
            .clone()
            .step_rule(StepRule::Minimum(eps))
            .map_err(|e| e.to_string())?;
        rows.push(measure(
            "minimum step",
            &format!("ε = {eps} a"),
            &m,
            clusters,
            None,
        )?);
    }
    for depth in [0usize, 1, 2, 4] {
        let m = base.clone().grid_depth(depth);
        rows.push(measure(
            "grid depth",
            &format!("{depth} levels"),
            &m,
            clusters,
            None,
        )?);
    }
    for factor in [1.2, 1.5, 2.0, 4.0] {
        let m = base
            .clone()
            .launch(Launch::KillRing { factor })
            .map_err(|e| e.to_string())?;
        let ks = kill_ring_kernel_distance(factor, 20_000);
        rows.push(measure(
            "kill ring",
            &format!("{factor} × R_launch"),
            &m,
            clusters,
            Some(ks),
        )?);
    }
    let base3 = OffLattice::<DVec3>::new(n, 1.0)
        .map_err(|e| e.to_string())?
        .seed(1);
    for eps in [0.02, 0.1, 0.5, 2.0] {
        let m = base3
            .clone()
            .step_rule(StepRule::Minimum(eps))
            .map_err(|e| e.to_string())?;
        rows.push(measure(
            "3D minimum step",
            &format!("ε = {eps} a"),
            &m,
            clusters,
            None,
        )?);
    }
    // The exact return's own Kolmogorov–Smirnov distance: the statistical floor.
    let exact_ks = exact_kernel_distance(20_000);

    write_outputs(&rows, exact_ks, n, clusters, &out).map_err(|e| e.to_string())?;
    let reference = &rows[0];
    let worst_eps = rows.iter().rfind(|r| r.family == "minimum step");
    let mut report = Report::new();
    report
        .line("particles_per_cluster", n)
        .line("clusters_per_setting", clusters)
        .num("reference_d", reference.d, 4)
        .num("reference_d_standard_error", reference.d_se, 2)
        .num(
            "reference_cpu_microseconds_per_particle",
            reference.cpu_us,
            3,
        );
    if let Some(r) = worst_eps {
        report.num("d_at_minimum_step_2a", r.d, 4);
    }
    report
        .num("kernel_ks_distance_exact_return", exact_ks, 2)
        .num(
            "kernel_ks_distance_kill_ring",
            rows.iter().find_map(|r| r.kernel_ks).unwrap_or(f64::NAN),
            2,
        )
        .line("output", out.display());
    report.print();
    Ok(())
}

fn measure<V: Space>(
    family: &'static str,
    setting: &str,
    model: &OffLattice<V>,
    clusters: usize,
    kernel_ks: Option<f64>,
) -> Result<Row, String> {
    let bar = progress::bar(1, &format!("{family}: {setting}"));
    let start = cpu_seconds();
    let members = ensemble(model, clusters).map_err(|e| e.to_string())?;
    let cpu = cpu_seconds() - start;
    bar.finish_and_clear();
    let n = model.particles();
    let (d, d_se) = dimension(&members, n);
    let (rg, rg_se) = mean_se(
        &members
            .iter()
            .map(Cluster::radius_of_gyration)
            .collect::<Vec<_>>(),
    );
    let moves = members.iter().map(|c| c.stats().steps as f64).sum::<f64>() / (clusters * n) as f64;
    Ok(Row {
        family,
        setting: setting.to_string(),
        dim: V::DIM,
        d,
        d_se,
        rg,
        rg_se,
        moves,
        cpu_us: cpu / (clusters * n) as f64 * 1e6,
        kernel_ks,
    })
}

fn mean_se(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, (var / n).sqrt())
}

/// D per cluster from a least-squares fit of ln R_g on ln N over 100 … N; ensemble mean
/// and standard error.
fn dimension<V: Vector>(clusters: &[Cluster<V>], n: usize) -> (f64, f64) {
    let mut counts = Vec::new();
    let mut k = 100.0f64;
    while (k as usize) <= n {
        counts.push(k as usize);
        k *= 1.25;
    }
    let x: Vec<f64> = counts.iter().map(|&c| (c as f64).ln()).collect();
    let d: Vec<f64> = clusters
        .iter()
        .map(|c| {
            let y: Vec<f64> = c.gyration_radii(&counts).iter().map(|r| r.ln()).collect();
            let m = x.len() as f64;
            let (mx, my) = (x.iter().sum::<f64>() / m, y.iter().sum::<f64>() / m);
            let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
            let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
            sxx / sxy
        })
        .collect();
    mean_se(&d)
}

/// Kolmogorov–Smirnov distance of sampled angles from the exterior Poisson kernel at
/// r/R = `ratio`, the kernel's CDF integrated numerically on a fine grid.
fn kernel_distance(mut angles: Vec<f64>, ratio: f64) -> f64 {
    angles.sort_by(f64::total_cmp);
    let grid = 20_000;
    let h = TAU / grid as f64;
    let mut cdf = Vec::with_capacity(grid + 1);
    let mut acc = 0.0;
    cdf.push(0.0);
    for i in 0..grid {
        acc += poisson_kernel(ratio, -PI + (i as f64 + 0.5) * h) * h;
        cdf.push(acc);
    }
    let n = angles.len() as f64;
    angles
        .iter()
        .enumerate()
        .map(|(i, &t)| {
            let pos = ((t + PI) / h).clamp(0.0, grid as f64 - 1e-9);
            let k = pos as usize;
            let f = cdf[k] + (cdf[k + 1] - cdf[k]) * (pos - k as f64);
            (f - i as f64 / n).abs().max((f - (i + 1) as f64 / n).abs())
        })
        .fold(0.0, f64::max)
}

/// Landing angles of walkers started at 1.1 R with a kill ring at `factor`·R: walk on
/// spheres in the annulus (stopped 10⁻⁹ R from either circle); a killed walker is
/// relaunched uniformly on the circle, as a kill-ring code does.
fn kill_ring_kernel_distance(factor: f64, samples: usize) -> f64 {
    let mut r = rng::stream(77, 0);
    let start = DVec2::new(START, 0.0);
    let angles = (0..samples)
        .map(|_| {
            let mut x = start;
            loop {
                let d = x.length();
                let gap = (d - 1.0).min(factor - d);
                if gap < 1e-9 {
                    if d < 0.5 * (1.0 + factor) {
                        return x.y.atan2(x.x);
                    }
                    let u = DVec2::direction(&mut r);
                    return u.y.atan2(u.x);
                }
                x += DVec2::direction(&mut r) * gap;
            }
        })
        .collect();
    kernel_distance(angles, START)
}

/// The same distance for the exact return sampler: the statistical floor.
fn exact_kernel_distance(samples: usize) -> f64 {
    let mut r = rng::stream(78, 0);
    let x = DVec2::new(START, 0.0);
    let angles = (0..samples)
        .map(|_| {
            let y = DVec2::return_to_sphere(x, 1.0, &mut r).unwrap_or(DVec2::X);
            y.y.atan2(y.x)
        })
        .collect();
    kernel_distance(angles, START)
}

fn write_outputs(
    rows: &[Row],
    exact_ks: f64,
    n: usize,
    clusters: usize,
    out: &Path,
) -> std::io::Result<()> {
    let mut md = format!(
        "| family | setting | dim | D ± se | R_g at {n} ± se | moves / particle | CPU µs / particle | \
         return-law KS |\n|---|---|---|---|---|---|---|---|\n"
    );
    let mut csv = String::from("family,setting,dim,D,D_se,Rg,Rg_se,moves,cpu_us,kernel_ks\n");
    for r in rows {
        let ks = r.kernel_ks.map_or("—".to_string(), |k| format!("{k:.3}"));
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.3} ± {:.3} | {:.1} ± {:.1} | {:.1} | {:.2} | {} |",
            r.family, r.setting, r.dim, r.d, r.d_se, r.rg, r.rg_se, r.moves, r.cpu_us, ks
        );
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{},{},{}",
            r.family,
            r.setting,
            r.dim,
            r.d,
            r.d_se,
            r.rg,
            r.rg_se,
            r.moves,
            r.cpu_us,
            r.kernel_ks.unwrap_or(f64::NAN)
        );
    }
    let _ = writeln!(
        md,
        "\n{clusters} clusters of {n} particles per setting; exact return KS distance \
         {exact_ks:.3} (statistical floor for 20 000 samples: ≈ {:.3}).",
        1.36 / (20_000f64).sqrt()
    );
    std::fs::write(out.join("table.md"), &md)?;
    std::fs::write(out.join("table.csv"), csv)?;
    let mut plot = Plot::new(
        "2D off-lattice DLA: dimension against cost",
        "CPU µs per particle",
        "D",
    );
    for family in ["reference", "minimum step", "grid depth", "kill ring"] {
        let points: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r.family == family && r.dim == 2)
            .map(|r| (r.cpu_us, r.d))
            .collect();
        plot.add(Series::new(family, points, Style::Points));
    }
    plot.write(&out.join("speed_error.svg"))?;
    print!("{md}");
    Ok(())
}

//! Diffusion-limited aggregation: grows one cluster and writes it out.
//!
//! ```text
//! cargo run --release --example dla -- --dim 2|3 --particles N [--lattice] [--sticking P]
//!     [--substrate] [--width W] [--seed S] [--dbm ETA] [--out DIR]
//!     [--checkpoint-every N] [--resume FILE] [--stop-at N]
//! ```
//!
//! Writes `cluster.csv` (columns `x,y[,z],radius,parent` in growth order; parent −1 for the
//! seed and for substrate contacts; `--width` is the substrate's period, by default about
//! the deposit's height) and `cluster.png` (coloured by growth order; in 3D a
//! projection along z, nearer particles on top), shows a progress bar on a terminal,
//! `--dbm ETA` grows the dielectric breakdown model on the square lattice instead. It
//! ends with the `name: value` block: particles, radius of gyration, D from R_g(N),
//! seconds (wall clock; and CPU seconds, which a loaded machine does not inflate),
//! particles per second, bytes per particle (held by the growth, and peak resident).
//!
//! `--checkpoint-every N` pauses the growth every N particles and writes it to `dla.ckpt` in
//! the output folder; `--resume FILE` with the same options grows on from such a file to
//! the cluster of the uninterrupted growth, bit for bit (see
//! `granular_examples::scenes::dla_pieces`); `--stop-at N` stops after N particles.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use clap::Parser;
use granular::aggregation::{
    Cluster, DielectricBreakdown, Geometry, Growth, LatticeDla, NO_PARENT, OffLattice, Progress,
    Resumable, Space,
};
use granular::core::Vector;
use granular::prelude::{DVec2, DVec3};
use granular_examples::scenes::dla_pieces::{self, CHECKPOINT, Pieces};
use granular_examples::scenes::timing::cpu_seconds;
use granular_examples::{Output, Report, cli, png::Image, progress, svg::viridis};

/// Diffusion-limited aggregation: grows one cluster and writes it out.
#[derive(Debug, Parser)]
#[command(name = "dla")]
struct Cli {
    /// Dimension, 2 or 3
    #[arg(long, default_value_t = 2)]
    dim: usize,
    /// Particles (or lattice sites) of the cluster
    #[arg(long, default_value_t = 20_000)]
    particles: usize,
    /// On the square (cubic) lattice instead of off-lattice
    #[arg(long)]
    lattice: bool,
    /// Sticking probability per contact, in (0, 1]
    #[arg(long, default_value_t = 1.0)]
    sticking: f64,
    /// Grow a deposit on a periodic substrate line (plane) instead of around a seed
    #[arg(long)]
    substrate: bool,
    /// Period of the substrate (length unit: the particle radius, or the lattice spacing) [default: about the deposit's height]
    #[arg(long)]
    width: Option<f64>,
    /// Random seed
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Dielectric breakdown model with exponent η on the square lattice (bare: η = 1)
    #[arg(long, value_name = "ETA", num_args = 0..=1, default_missing_value = "1.0")]
    dbm: Option<f64>,
    /// Pause and write `dla.ckpt` every N particles (walker growths)
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    checkpoint_every: Option<u64>,
    /// Continue the growth from a checkpoint written with the same options
    #[arg(long, value_name = "FILE")]
    resume: Option<PathBuf>,
    /// Stop (writing the checkpoint) after N particles
    #[arg(long, value_name = "N")]
    stop_at: Option<usize>,
    #[command(flatten)]
    output: Output,
}

/// What the command line asks for.
struct Options {
    n: usize,
    lattice: bool,
    sticking: f64,
    substrate: Option<f64>,
    seed: u64,
    dbm: Option<f64>,
    pieces: Pieces,
}

fn main() {
    if let Err(e) = run() {
        eprintln!("dla: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), String> {
    let cli = cli::parse::<Cli>();
    let (dim, n, lattice) = (cli.dim, cli.particles, cli.lattice);
    let options = Options {
        n,
        lattice,
        sticking: cli.sticking,
        substrate: cli
            .substrate
            .then(|| cli.width.unwrap_or_else(|| default_width(dim, n, lattice))),
        seed: cli.seed,
        dbm: cli.dbm,
        pieces: Pieces {
            every: cli.checkpoint_every.map(|n| n as usize),
            resume: cli.resume,
            stop_at: cli.stop_at,
        },
    };
    let out = cli.output.dir("dla")?;
    let in_pieces = options.pieces != Pieces::default();
    match (dim, options.dbm) {
        (_, Some(_)) if in_pieces => Err(
            "--checkpoint-every, --resume and --stop-at are for walker growths, not --dbm".into(),
        ),
        (2, Some(eta)) => {
            let model = DielectricBreakdown::new(options.n, eta)
                .map_err(|e| e.to_string())?
                .seed(options.seed)
                .progress_every((options.n / 20).max(1));
            let (cluster, cpu) = timed(|progress| model.grow_member(0, progress), options.n)?;
            write_and_report(&cluster, cpu, &out)
        }
        (2, None) => match grow::<DVec2>(&options, &out)? {
            Some((cluster, cpu)) => write_and_report(&cluster, cpu, &out),
            None => stopped(&out),
        },
        (3, None) => match grow::<DVec3>(&options, &out)? {
            Some((cluster, cpu)) => write_and_report(&cluster, cpu, &out),
            None => stopped(&out),
        },
        (d, _) => Err(format!("--dim must be 2 or 3 (and 2 for --dbm), got {d}")),
    }
}

/// A period that leaves a deposit about as wide as it is tall: 10√N radii (5√N sites) in 2D,
/// 4∛N radii (2∛N sites) in 3D.
fn default_width(dim: usize, n: usize, lattice: bool) -> f64 {
    let n = n as f64;
    let w = if dim == 2 {
        10.0 * n.sqrt()
    } else {
        4.0 * n.cbrt()
    };
    (if lattice { 0.5 * w } else { w }).round().max(16.0)
}

/// Runs a growth with a progress bar (on a terminal); returns the cluster and the CPU
/// seconds the growth took.
fn timed<T, E: std::fmt::Display>(
    grow: impl FnOnce(&mut dyn FnMut(&Progress)) -> Result<T, E>,
    n: usize,
) -> Result<(T, f64), String> {
    let bar = progress::bar(n as u64, "growing");
    let mut show = |p: &Progress| {
        bar.set_position(p.particles as u64);
        bar.set_message(format!("extent {:.0}", p.radius));
    };
    let start = cpu_seconds();
    let cluster = grow(&mut show).map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    Ok((cluster, cpu_seconds() - start))
}

/// The closing line of a growth stopped by `--stop-at`.
fn stopped(out: &Path) -> Result<(), String> {
    let mut report = Report::new();
    report.line("checkpoint", out.join(CHECKPOINT).display());
    report.print();
    Ok(())
}

/// Grows `model` whole, or in the pieces the options ask for; `None` if it stopped early.
fn grow_model<V: Space, G>(
    model: &G,
    o: &Options,
    out: &Path,
) -> Result<Option<(Cluster<V>, f64)>, String>
where
    G: Resumable<V>,
    G::Site: serde::Serialize + serde::de::DeserializeOwned,
{
    if o.pieces == Pieces::default() {
        return timed(|progress| model.grow_member(0, progress), o.n).map(Some);
    }
    let (cluster, cpu) = timed(
        |progress| dla_pieces::grow(model, &o.pieces, out, progress),
        o.n,
    )?;
    Ok(cluster.map(|c| (c, cpu)))
}

/// Lattice or off-lattice DLA as the options say; `None` if it stopped early.
fn grow<V: Space>(o: &Options, out: &Path) -> Result<Option<(Cluster<V>, f64)>, String> {
    let every = (o.n / 20).max(1);
    if o.lattice {
        let mut model = LatticeDla::<V>::new(o.n)
            .and_then(|m| m.sticking(o.sticking))
            .map_err(|e| e.to_string())?
            .seed(o.seed)
            .progress_every(every);
        if let Some(w) = o.substrate {
            model = model.substrate(w as usize).map_err(|e| e.to_string())?;
        }
        grow_model(&model, o, out)
    } else {
        let mut model = OffLattice::<V>::new(o.n, 1.0)
            .and_then(|m| m.sticking(o.sticking))
            .map_err(|e| e.to_string())?
            .seed(o.seed)
            .progress_every(every);
        if let Some(w) = o.substrate {
            model = model.substrate(w).map_err(|e| e.to_string())?;
        }
        grow_model(&model, o, out)
    }
}

/// Writes the CSV and the picture and prints the closing block.
fn write_and_report<V: Vector>(cluster: &Cluster<V>, cpu: f64, out: &Path) -> Result<(), String> {
    let peak = peak_memory_bytes();
    write_csv(cluster, &out.join("cluster.csv")).map_err(|e| e.to_string())?;
    picture(cluster)
        .write(&out.join("cluster.png"))
        .map_err(|e| e.to_string())?;

    let stats = cluster.stats();
    let mut report = Report::new();
    report
        .line("particles", cluster.len())
        .num("radius_of_gyration", cluster.radius_of_gyration(), 5)
        .line(
            "gyration_dimension",
            gyration_dimension(cluster).map_or("not defined for a deposit".to_string(), |d| {
                format!("{d:.4}")
            }),
        )
        .num("seconds", stats.seconds, 4)
        .num("cpu_seconds", cpu, 4)
        .num(
            "particles_per_second",
            cluster.len() as f64 / stats.seconds,
            4,
        )
        .num("bytes_per_particle", cluster.bytes_per_particle(), 4);
    if let Some(peak) = peak {
        report.num(
            "peak_resident_bytes_per_particle",
            peak as f64 / cluster.len() as f64,
            4,
        );
    }
    report
        .num(
            "moves_per_particle",
            stats.steps as f64 / cluster.len() as f64,
            4,
        )
        .line("output", out.display());
    report.print();
    Ok(())
}

/// D from a least-squares fit of ln R_g against ln N over growth order, from
/// max(100, N/1000) particles to all of them; a deposit has no such scaling.
fn gyration_dimension<V: Vector>(c: &Cluster<V>) -> Option<f64> {
    if c.geometry() != Geometry::Radial {
        return None;
    }
    let mut counts = Vec::new();
    let mut k = (c.len() / 1000).max(100) as f64;
    while (k as usize) <= c.len() {
        counts.push(k as usize);
        k *= 1.2;
    }
    if counts.len() < 3 {
        return None;
    }
    let x: Vec<f64> = counts.iter().map(|&n| (n as f64).ln()).collect();
    let y: Vec<f64> = c.gyration_radii(&counts).iter().map(|r| r.ln()).collect();
    let m = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / m, y.iter().sum::<f64>() / m);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    Some(sxx / sxy)
}

fn write_csv<V: Vector>(c: &Cluster<V>, path: &Path) -> std::io::Result<()> {
    let mut w = BufWriter::new(File::create(path)?);
    writeln!(
        w,
        "{},radius,parent",
        if V::DIM == 2 { "x,y" } else { "x,y,z" }
    )?;
    let a = c.particle_radius();
    for (p, &parent) in c.positions().iter().zip(c.parents()) {
        let q = p.to_array3();
        let parent = if parent == NO_PARENT {
            -1
        } else {
            i64::from(parent)
        };
        if V::DIM == 2 {
            writeln!(w, "{},{},{a},{parent}", q[0], q[1])?;
        } else {
            writeln!(w, "{},{},{},{a},{parent}", q[0], q[1], q[2])?;
        }
    }
    w.flush()
}

/// The cluster seen along z, coloured by growth order (viridis, dark first).
fn picture<V: Vector>(c: &Cluster<V>) -> Image {
    let size = 900usize;
    let p = c.positions();
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for x in p {
        for k in 0..2 {
            lo[k] = lo[k].min(x.get(k));
            hi[k] = hi[k].max(x.get(k));
        }
    }
    let a = c.particle_radius();
    let span = (hi[0] - lo[0]).max(hi[1] - lo[1]) + 2.0 * a;
    let scale = (size as f64 - 20.0) / span;
    let mut image = Image::new(size, size, [255, 255, 255]);
    let mut order: Vec<usize> = (0..p.len()).collect();
    if V::DIM == 3 {
        // Painter's order: far (low z) first, so nearer particles end on top.
        order.sort_by(|&i, &j| p[i].get(2).total_cmp(&p[j].get(2)));
    }
    let n = p.len().max(2) as f64;
    for i in order {
        let (r, g, b) = viridis(i as f64 / (n - 1.0));
        let x = 10.0 + (p[i].get(0) - lo[0] + a) * scale;
        let y = size as f64 - 10.0 - (p[i].get(1) - lo[1] + a) * scale;
        image.disk(x, y, a * scale, [r, g, b]);
    }
    image
}

/// Peak resident memory of this process, from /proc/self/status (Linux).
fn peak_memory_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

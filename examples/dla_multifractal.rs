//! The growth-probability (harmonic) measure of an off-lattice DLA cluster: grows one 2D
//! cluster, samples where the next particle would stick with probe walkers of the growth
//! loop, and pictures the measure.
//!
//! ```text
//! cargo run --release --example dla_multifractal -- [--particles 20000]
//!     [--probes 1000000] [--seed 1] [--out out/dla_multifractal]
//! ```
//!
//! Writes `measure.png` (the cluster, each disc coloured by the log of its hit count, grey
//! where no probe stuck: the screened fjords), `ranked.svg` (the per-particle probabilities
//! in decreasing order, log-log: a few tips take most of the growth) and `hits.csv`
//! (`x,y,hits` in growth order). Ends with the `name: value` block: particles, probes, the
//! share of particles hit, the entropy S = −Σ p ln p of the per-particle measure and the
//! share of the growth taken by the 1 % most probable particles.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use clap::Parser;
use granular::aggregation::{Cluster, Growth, OffLattice};
use granular::prelude::DVec2;
use granular_examples::scenes::timing::cpu_seconds;
use granular_examples::svg::{Plot, Series, Style, viridis};
use granular_examples::{Output, Report, cli, png::Image};

/// The harmonic measure of a 2D off-lattice DLA cluster, sampled by probe walkers.
#[derive(Debug, Parser)]
#[command(name = "dla_multifractal")]
struct Cli {
    /// Particles of the cluster (discs of radius 1)
    #[arg(long, default_value_t = 20_000)]
    particles: usize,
    /// Probe walkers that sample the measure
    #[arg(long, default_value_t = 1_000_000)]
    probes: u64,
    /// Random seed (of the growth and of the probes)
    #[arg(long, default_value_t = 1)]
    seed: u64,
    #[command(flatten)]
    output: Output,
}

fn main() {
    if let Err(e) = run() {
        eprintln!("dla_multifractal: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), String> {
    let options: Cli = cli::parse();
    let (n, probes, seed) = (options.particles, options.probes, options.seed);
    let out = options.output.dir("dla_multifractal")?;

    let start = cpu_seconds();
    let model = OffLattice::<DVec2>::new(n, 1.0)
        .map_err(|e| e.to_string())?
        .seed(seed);
    let cluster = model.grow().map_err(|e| e.to_string())?;
    let grown = cpu_seconds();
    let hits = model
        .harmonic_measure(&cluster, probes, seed)
        .map_err(|e| e.to_string())?;
    let probed = cpu_seconds();

    picture(&cluster, &hits)
        .write(&out.join("measure.png"))
        .map_err(|e| e.to_string())?;
    ranked(&hits, probes)
        .write(&out.join("ranked.svg"))
        .map_err(|e| e.to_string())?;
    write_csv(&cluster, &hits, &out.join("hits.csv")).map_err(|e| e.to_string())?;

    let m = probes as f64;
    let hit = hits.iter().filter(|&&h| h > 0).count();
    let entropy: f64 = -hits
        .iter()
        .filter(|&&h| h > 0)
        .map(|&h| h as f64 / m * (h as f64 / m).ln())
        .sum::<f64>();
    let mut sorted = hits.clone();
    sorted.sort_unstable_by(|a, b| b.cmp(a));
    let top = sorted[..(n / 100).max(1)].iter().sum::<u64>() as f64 / m;
    let mut report = Report::new();
    report
        .line("particles", cluster.len())
        .num("radius of gyration", cluster.radius_of_gyration(), 5)
        .line("probes", probes)
        .num("share of particles hit", hit as f64 / n as f64, 4)
        .num("entropy of the measure", entropy, 5)
        .num("growth share of the top 1 %", top, 4)
        .num("cpu seconds growing", grown - start, 4)
        .num("cpu seconds probing", probed - grown, 4)
        .line("output", out.display());
    report.print();
    Ok(())
}

/// The cluster, each disc coloured by ln(hits) on the viridis scale (dark: rarely hit);
/// grey if never hit.
fn picture(c: &Cluster<DVec2>, hits: &[u64]) -> Image {
    let size = 900usize;
    let p = c.positions();
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    for &x in p {
        lo = lo.min(x);
        hi = hi.max(x);
    }
    let a = c.particle_radius();
    let span = (hi - lo).max_element() + 2.0 * a;
    let scale = (size as f64 - 20.0) / span;
    // Centred on the square.
    let margin = (DVec2::splat(span) - (hi - lo)) * 0.5 - DVec2::splat(a);
    lo -= margin;
    let mut image = Image::new(size, size, [255, 255, 255]);
    let top = (hits.iter().copied().max().unwrap_or(1).max(2) as f64).ln();
    // Unhit discs first, so that the measured surface stays on top.
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_by_key(|&i| hits[i]);
    for i in order {
        // Hit discs drawn larger, so that the thin growing surface shows at this scale;
        // the scale stops short of viridis' pale yellow, which white would swallow.
        let (colour, radius) = if hits[i] == 0 {
            ([215, 215, 215], (a * scale).max(0.7))
        } else {
            let (r, g, b) = viridis(0.85 * (hits[i] as f64).ln() / top);
            ([r, g, b], (2.0 * a * scale).max(1.6))
        };
        let x = 10.0 + (p[i].x - lo.x + a) * scale;
        let y = size as f64 - 10.0 - (p[i].y - lo.y + a) * scale;
        image.disk(x, y, radius, colour);
    }
    image
}

/// Probabilities hits/M in decreasing order against their rank, log-log.
fn ranked(hits: &[u64], probes: u64) -> Plot {
    let mut sorted: Vec<u64> = hits.iter().copied().filter(|&h| h > 0).collect();
    sorted.sort_unstable_by(|a, b| b.cmp(a));
    let points = sorted
        .iter()
        .enumerate()
        .map(|(k, &h)| ((k + 1) as f64, h as f64 / probes as f64))
        .collect();
    let mut plot = Plot::new(
        "Growth probabilities of a DLA cluster, ranked",
        "rank",
        "probability per particle",
    )
    .log(true, true);
    plot.add(Series::new("hits / probes", points, Style::Line));
    plot
}

fn write_csv(c: &Cluster<DVec2>, hits: &[u64], path: &Path) -> std::io::Result<()> {
    let mut w = BufWriter::new(File::create(path)?);
    writeln!(w, "x,y,hits")?;
    for (p, h) in c.positions().iter().zip(hits) {
        writeln!(w, "{},{},{h}", p.x, p.y)?;
    }
    w.flush()
}

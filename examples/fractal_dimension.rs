//! Fractal dimension of a point set by box counting, sandbox, correlation function and
//! (for a set in growth order) radius of gyration, each with its fit and range.
//!
//! ```text
//! cargo run --release --example fractal_dimension -- --input cluster.csv [--dim 2|3]
//!     [--radius A] [--ordered] [--ratio R] [--out DIR]
//! cargo run --release --example fractal_dimension -- --demo sierpinski|koch|carpet|vicsek|
//!     cantor|dust|random-dust|menger|line|square|cube [--depth K] [--ratio R]
//! ```
//!
//! The set is read by `granular::fractal::read`: a `.xyz` file as (extended) XYZ, anything
//! else as CSV with columns x,y[,z]; a header line is allowed and further columns are ignored.
//! A file with a `parent` column whose entries all precede their own row (the DLA example's
//! cluster.csv) is in growth order, as is any file passed with `--ordered`. The demos are in
//! their construction order, a hierarchical growth whose radius of gyration is read at
//! completed generations. `--radius A` gives the particles radius A (the particle size 2A sets
//! the lower cut-off) and counts boxes overlapped by them. `--ratio R` names the set's
//! similarity ratio, if it has one (1/3 for the carpet, 1/2 for the triangle): the three mass
//! methods then measure four scales per period ln(1/R) and fit out the log-periodic wobble
//! (docs/theory.md); box counting needs 1/R to be an integer. An estimator that cannot
//! measure the set prints its error on its line. With neither `--input` nor `--demo` it runs
//! the Sierpinski demo.

use std::path::Path;

use clap::Parser;
use granular::core::{PointSet, Vector};
use granular::fractal::read::read_points_file;
use granular::fractal::test_fractals as tf;
use granular::fractal::{
    BoxCounting, Correlation, Estimate, Estimator, FractalError, Gyration, Occupant, Sandbox,
};
use granular::prelude::{DVec2, DVec3};
use granular_examples::svg::{Plot, Series, Style};
use granular_examples::{Output, Report, cli};

/// Fractal dimension of a point set by box counting, sandbox, correlation function and
/// radius of gyration.
#[derive(Debug, Parser)]
#[command(name = "fractal_dimension")]
struct Cli {
    /// Point set to measure: CSV (x,y[,z], header allowed) or XYZ
    #[arg(long, value_name = "FILE", conflicts_with = "demo")]
    input: Option<String>,
    /// A built-in set: sierpinski, koch, carpet, vicsek, cantor, dust, random-dust, menger,
    /// line, square or cube [default: sierpinski when no --input]
    #[arg(long)]
    demo: Option<String>,
    /// Dimension of the --input set, 2 or 3
    #[arg(long, default_value_t = 2)]
    dim: usize,
    /// Construction depth of the demo set [default: the set's own]
    #[arg(long)]
    depth: Option<u32>,
    /// Particle radius A (length unit of the set): boxes overlapped by the particles count
    #[arg(long)]
    radius: Option<f64>,
    /// The --input set is in growth order
    #[arg(long)]
    ordered: bool,
    /// The set's similarity ratio R (a number or p/q), to fit out the log-periodic wobble
    #[arg(long)]
    ratio: Option<String>,
    #[command(flatten)]
    output: Output,
}

fn main() {
    if let Err(e) = run() {
        eprintln!("fractal_dimension: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), String> {
    let cli = cli::parse::<Cli>();
    let out = cli.output.dir("fractal_dimension")?;
    let radius = cli.radius;
    let input = cli.input.unwrap_or_default();
    // With neither option the example measures the Sierpinski triangle, so that it runs
    // with its defaults like every other example.
    let demo = cli.demo.unwrap_or_else(|| {
        if input.is_empty() {
            "sierpinski".into()
        } else {
            String::new()
        }
    });
    let (dim, depth, ordered) = (cli.dim, cli.depth, cli.ordered);
    let ratio: Option<f64> = cli.ratio.as_deref().map(parse_ratio).transpose()?;
    let methods = Methods::new(radius, ratio).map_err(|e| e.to_string())?;
    let mut report = Report::new();
    if !demo.is_empty() {
        report.line("set", &demo);
        return match demo.as_str() {
            "menger" | "cube" => {
                let set = demo3(&demo, depth)?;
                report.num("exact_dimension", set.dimension(), 5);
                measure(&set, &methods, generations(&set)?, &out, &mut report)
            }
            _ => {
                let set = demo2(&demo, depth)?;
                report.num("exact_dimension", set.dimension(), 5);
                measure(&set, &methods, generations(&set)?, &out, &mut report)
            }
        }
        .map(|()| report.print());
    }
    let table = read_points_file(Path::new(&input), dim).map_err(|e| format!("{input}: {e}"))?;
    report.line("set", &input);
    let gyration = (ordered || table.growth_order()).then(Gyration::default);
    match dim {
        2 => measure(
            &table.cloud::<DVec2>().map_err(|e| e.to_string())?,
            &methods,
            gyration,
            &out,
            &mut report,
        )?,
        3 => measure(
            &table.cloud::<DVec3>().map_err(|e| e.to_string())?,
            &methods,
            gyration,
            &out,
            &mut report,
        )?,
        d => return Err(format!("--dim must be 2 or 3, got {d}")),
    }
    report.print();
    Ok(())
}

fn demo2(name: &str, depth: Option<u32>) -> Result<tf::TestFractal<DVec2>, String> {
    let r = match name {
        "sierpinski" => tf::sierpinski_triangle(depth.unwrap_or(10)),
        "koch" => tf::koch_curve(depth.unwrap_or(8)),
        "carpet" => tf::sierpinski_carpet(depth.unwrap_or(5)),
        "vicsek" => tf::vicsek(depth.unwrap_or(7)),
        "cantor" => tf::cantor_set(depth.unwrap_or(16)),
        "dust" => tf::cantor_dust(depth.unwrap_or(8)),
        "random-dust" => tf::random_cantor_dust(depth.unwrap_or(8), 4, 1),
        "line" => tf::line(depth.unwrap_or(16)),
        "square" => tf::filled_square(depth.unwrap_or(8)),
        other => return Err(format!("unknown demo {other:?}")),
    };
    r.map_err(|e| e.to_string())
}

fn demo3(name: &str, depth: Option<u32>) -> Result<tf::TestFractal<DVec3>, String> {
    match name {
        "menger" => tf::menger_sponge(depth.unwrap_or(4)),
        _ => tf::filled_cube(depth.unwrap_or(6)),
    }
    .map_err(|e| e.to_string())
}

/// A similarity ratio in (0, 1), given as a number or a fraction such as `1/3`.
fn parse_ratio(text: &str) -> Result<f64, String> {
    let number = |t: &str| {
        t.trim()
            .parse::<f64>()
            .map_err(|e| format!("--ratio {text:?}: {e}"))
    };
    let r = match text.split_once('/') {
        Some((a, b)) => number(a)? / number(b)?,
        None => number(text)?,
    };
    if r > 0.0 && r < 1.0 {
        Ok(r)
    } else {
        Err(format!("--ratio must lie in (0, 1), got {text}"))
    }
}

/// A demo's construction order read at completed generations of its number of maps.
fn generations<V: Vector>(set: &tf::TestFractal<V>) -> Result<Option<Gyration>, String> {
    let maps = (set.len() as f64).powf(1.0 / f64::from(set.depth().max(1)));
    Gyration::default()
        .generations(maps.round() as usize)
        .map(Some)
        .map_err(|e| e.to_string())
}

/// The three mass methods as the options ask for them.
struct Methods {
    boxes: BoxCounting,
    sandbox: Sandbox,
    correlation: Correlation,
}

impl Methods {
    fn new(radius: Option<f64>, ratio: Option<f64>) -> Result<Self, FractalError> {
        let mut m = Self {
            boxes: BoxCounting::default(),
            sandbox: Sandbox::default(),
            correlation: Correlation::default(),
        };
        if let Some(a) = radius {
            m.boxes = m.boxes.occupant(Occupant::Balls(a))?;
        }
        if let Some(r) = ratio {
            // The defaults' cut-offs, four scales per period, one intercept per phase.
            m.boxes = m.boxes.self_similar(r, 4)?;
            m.sandbox = m.sandbox.self_similar(r, 4)?;
            m.correlation = m.correlation.self_similar(r, 4)?;
        }
        Ok(m)
    }
}

/// Runs every estimator, adds its line to the report (its error, if it cannot measure the
/// set) and writes its log–log plot.
fn measure<V: Vector, S: PointSet<V>>(
    set: &S,
    methods: &Methods,
    gyration: Option<Gyration>,
    out: &Path,
    report: &mut Report,
) -> Result<(), String> {
    report.line("points", set.len());
    let mut results = vec![
        (
            "box_counting",
            methods.boxes.estimate(set),
            "box side ℓ",
            "occupied boxes N(ℓ)",
        ),
        (
            "sandbox",
            methods.sandbox.estimate(set),
            "radius L",
            "mean mass M(L)",
        ),
        (
            "correlation",
            methods.correlation.estimate(set),
            "distance r",
            "pairs per point within r",
        ),
    ];
    if let Some(g) = gyration {
        results.push((
            "gyration",
            g.estimate(set),
            "radius of gyration R_g",
            "particles N",
        ));
    }
    for (name, result, x, y) in &results {
        match result {
            Ok(e) => {
                report.line(name, e);
                plot(e, x, y, &out.join(format!("{name}.svg")))
                    .map_err(|err| format!("cannot write plot: {err}"))?;
            }
            Err(err) => {
                report.line(name, format!("no estimate: {err}"));
            }
        }
    }
    report.line("plots", out.display());
    Ok(())
}

fn plot(e: &Estimate, x: &str, y: &str, path: &Path) -> std::io::Result<()> {
    let (lo, hi) = e.range();
    let mut p = Plot::new(&format!("{}: D = {e}", e.method().name()), x, y).log(true, true);
    p.add(Series::new(
        "measured",
        e.points().iter().map(|q| (q.scale, q.measure)).collect(),
        Style::Points,
    ));
    p.add(Series::new(
        "fit",
        vec![(lo, e.fitted_measure(lo)), (hi, e.fitted_measure(hi))],
        Style::Line,
    ));
    p.write(path)
}

//! Speed against error of every method, in one place: the accuracy knob of each method
//! against its error from a reference and the time it took, and the three granular methods
//! side by side on the same scenes.
//!
//! ```text
//! cargo run --release -p granular-benches --bin speed_vs_error [-- --out DIR --write-docs --only LIST]
//! ```
//!
//! Writes `speed_vs_error.md` (the tables) and `speed_vs_error.svg` (error against CPU time,
//! one series per method) into `--out` (default `out/speed_vs_error`); with `--write-docs`
//! also into the section between the `speed_vs_error` markers of docs/speed_vs_error.md and
//! into docs/img/speed_vs_error.svg. `--only events,soft,contact,aggregation,fractal,cross`
//! runs some of the sections. The scenes are those of the criterion benches and of the
//! examples (`bouncing_ball_methods`, `dla_speed_error`), so the figures here replace their
//! printed tables. Times are the thread's CPU time (`/proc/thread-self/schedstat`), which a
//! loaded machine inflates far less than the wall clock; both are given where it matters.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use clap::Parser;
use granular::contact::Settings;
use granular::core::{PointSet, Spinless, Spinning};
use granular::fractal::test_fractals as tf;
use granular::fractal::{BoxCounting, Estimator, OffsetCount, Sandbox};
use granular::prelude::{DVec2, DVec3};
use granular::scene::Engine;
use granular::soft::law::{LinearSpringDashpot, LinearVariant};
use granular::soft::timestep::simulate_collision;
use granular::soft::{Gear5, Integrator, SoftEngine, SymplecticEuler, VelocityVerlet};
use granular_benches::{BED_CONTACT_TIME, bed_law, dense_bed, hexagonal_pile};
use granular_examples::scenes::timing::{Timing, timed};
use granular_examples::scenes::{bouncing_ball_methods as ball, cooling, settling_pile};
use granular_examples::svg::{Plot, Series, Style};
use granular_examples::{Report, cli};

const BEGIN: &str = "<!-- speed_vs_error:begin -->";
const END: &str = "<!-- speed_vs_error:end -->";

/// One point of the error-against-time plot.
struct Point {
    family: &'static str,
    seconds: f64,
    error: f64,
}

/// The markdown and the plot points the sections produce.
#[derive(Default)]
struct Output {
    markdown: String,
    points: Vec<Point>,
}

impl Output {
    fn point(&mut self, family: &'static str, seconds: f64, error: f64) {
        // A reference row (error exactly zero) has no place on a log scale.
        if seconds > 0.0 && error.is_finite() && error != 0.0 {
            self.points.push(Point {
                family,
                seconds,
                error: error.abs(),
            });
        }
    }
}

fn main() {
    if let Err(e) = run() {
        eprintln!("speed_vs_error: {e}");
        std::process::exit(1);
    }
}

type Section = fn(&mut Output) -> Result<(), String>;

/// Speed against error of every method of the workspace, section by section.
#[derive(Debug, Parser)]
#[command(name = "speed_vs_error")]
struct Cli {
    /// Rewrite the speed-against-error section of docs/speed_vs_error.md with the results
    #[arg(long)]
    write_docs: bool,
    /// Sections to run, comma-separated
    #[arg(long, default_value = "events,soft,contact,aggregation,fractal,cross")]
    only: String,
    #[command(flatten)]
    output: granular_examples::Output,
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let cli = cli::parse::<Cli>();
    let out = cli.output.dir("speed_vs_error")?;
    let (write_docs, only) = (cli.write_docs, cli.only);
    let sections: [(&str, Section); 6] = [
        ("events", events),
        ("soft", soft),
        ("contact", contact),
        ("aggregation", aggregation),
        ("fractal", fractal),
        ("cross", cross_method),
    ];
    let wanted: Vec<&str> = only.split(',').map(str::trim).collect();
    if let Some(bad) = wanted
        .iter()
        .find(|w| !sections.iter().any(|(name, _)| name == *w))
    {
        return Err(format!(
            "--only {bad:?}: expected a list of events, soft, contact, aggregation, fractal, cross"
        )
        .into());
    }
    // The docs section and the plot hold every method: writing them from some sections
    // would drop the others' tables.
    if write_docs && sections.iter().any(|(name, _)| !wanted.contains(name)) {
        return Err(format!(
            "--write-docs regenerates the whole section and plot; --only {only:?} would drop \
             the other methods' tables (run without --only, or without --write-docs)"
        )
        .into());
    }
    let mut output = Output::default();
    output.markdown.push_str(INTRO);
    let (result, timing) = timed(|| -> Result<(), String> {
        for (name, section) in sections {
            if wanted.contains(&name) {
                eprintln!("speed_vs_error: {name}");
                section(&mut output)?;
            }
        }
        Ok(())
    });
    result?;
    let svg = plot(&output.points);
    std::fs::write(out.join("speed_vs_error.md"), &output.markdown)?;
    std::fs::write(out.join("speed_vs_error.svg"), &svg)?;
    if write_docs {
        let docs = docs_dir();
        splice(&docs.join("speed_vs_error.md"), &output.markdown)?;
        std::fs::create_dir_all(docs.join("img"))?;
        std::fs::write(docs.join("img").join("speed_vs_error.svg"), &svg)?;
    }
    let mut report = Report::new();
    report
        .line("sections", &only)
        .line("points", output.points.len())
        .num("wall_seconds", timing.wall, 3)
        .num("cpu_seconds", timing.cpu, 3)
        .line("tables", out.join("speed_vs_error.md").display())
        .line("plot", out.join("speed_vs_error.svg").display())
        .line("docs_written", write_docs);
    report.print();
    Ok(())
}

const INTRO: &str = "Regenerate with `cargo run --release -p granular-benches --bin speed_vs_error -- \
--write-docs` (a few minutes on one core; `--only events,soft,…` for some sections, without `--write-docs`). Times \
are the thread's CPU time unless marked wall. Plot: docs/img/speed_vs_error.svg (error \
against CPU seconds, one series per method).\n\n![error against time](img/speed_vs_error.svg)\n";

fn docs_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("docs")
}

/// Replaces the text between the markers of `path` (or appends a marked section).
fn splice(path: &Path, body: &str) -> Result<(), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let section = format!("{BEGIN}\n{body}\n{END}");
    let new = match (text.find(BEGIN), text.find(END)) {
        (Some(a), Some(b)) if a < b => format!("{}{section}{}", &text[..a], &text[b + END.len()..]),
        _ => format!(
            "{}\n\n## Speed against error, across methods\n\n{section}\n",
            text.trim_end()
        ),
    };
    std::fs::write(path, new).map_err(|e| format!("{}: {e}", path.display()))
}

fn plot(points: &[Point]) -> String {
    let mut plot = Plot::new(
        "speed against error, every method",
        "CPU seconds per run",
        "relative error (or |ΔD|)",
    )
    .log(true, true);
    let mut families: Vec<&str> = points.iter().map(|p| p.family).collect();
    families.dedup();
    families.sort_unstable();
    families.dedup();
    for f in families {
        let pts = points
            .iter()
            .filter(|p| p.family == f)
            .map(|p| (p.seconds, p.error))
            .collect();
        plot.add(Series::new(f, pts, Style::Points));
    }
    plot.render()
}

fn sig(x: f64) -> String {
    granular_examples::report::format_sig(x, 2)
}

/// The scheduler's CPU account advances in ticks: below 10 ms it is not resolved, and the
/// wall clock is the better figure.
fn cpu_resolved(t: Timing) -> bool {
    t.cpu.is_finite() && t.cpu >= 0.01
}

fn cpu(t: Timing) -> String {
    if cpu_resolved(t) {
        sig(t.cpu)
    } else {
        format!("{} (wall)", sig(t.wall))
    }
}

fn seconds(t: Timing) -> f64 {
    if cpu_resolved(t) { t.cpu } else { t.wall }
}

// ---------------------------------------------------------------------------------------
// Event-driven: the remedy's knob on the bouncing ball.

fn events(out: &mut Output) -> Result<(), String> {
    let o = ball::Options::default();
    let (t0, t_tot) = (o.fall_time(), o.time_to_rest());
    let md = &mut out.markdown;
    let _ = writeln!(
        md,
        "\n### Event-driven: the collapse remedy against the time to rest\n\n\
         Ball dropped from h = {} under g = {}, e = {}; t₀ = √(2h/g) = {:.4}, t_tot = {:.5}. \
         Rest: the resting-contact event, or the first elastic bounce of the TC model / the \
         threshold (the ball then bounces on elastically with apex ≈ g t_c²/8 or v²/2g). \
         Times: the whole run to 1.5 t_tot, sampled 3000 times.\n\n\
         | remedy | knob | time to rest | rel. error vs t_tot | bounces | CPU s |\n|---|---|---|---|---|---|",
        o.h, o.g, o.e, t0, t_tot
    );
    let rest = ball::events_rest(&o)?;
    let row = |md: &mut String, name: &str, knob: &str, m: &ball::Outcome| {
        let _ = writeln!(
            md,
            "| {name} | {knob} | {} | {} | {} | {} |",
            m.time_to_rest.map_or("never".into(), |t| format!("{t:.6}")),
            sig(m.relative_error(t_tot)),
            m.bounces,
            cpu(m.timing)
        );
    };
    row(md, "resting contact", "detector defaults", &rest);
    out.point(
        "event-driven",
        seconds(rest.timing),
        rest.relative_error(t_tot),
    );
    let v0 = o.impact_speed();
    let knobs = [1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6];
    let runs = knobs
        .iter()
        .map(|&f| {
            (
                "TC model",
                format!("t_c = {f:.0e} t₀"),
                ball::events_tc(&o, f * t0),
            )
        })
        .chain(knobs.iter().map(|&f| {
            (
                "threshold",
                format!("v = {f:.0e} √(2gh)"),
                ball::events_threshold(&o, f * v0),
            )
        }));
    for (name, knob, run) in runs {
        match run {
            Ok(m) => {
                row(&mut out.markdown, name, &knob, &m);
                out.point("event-driven", seconds(m.timing), m.relative_error(t_tot));
            }
            // A knob too small to act before the collapse detector fires: the run stops
            // with the detector's error, which is the remedy's limit.
            Err(e) => {
                let _ = writeln!(out.markdown, "| {name} | {knob} | fails: {e} | | | |");
            }
        }
    }
    out.markdown.push_str(
        "\nThe TC model and the threshold cut the geometric tail of bounces after the one \
         where they take over, so the error is that tail, ∝ the knob (t_tot − t_k = \
         2e^k t₀/(1 − e), with the elastic switch at 2e^k t₀ ≈ t_c); the cost grows only with \
         the logarithm of the knob (one event per bounce). The resting-contact remedy fires \
         when the detector does (an interval shrunk 10⁻³-fold over at least 24 bounces), so it \
         is early by the tail left then, 2e^k/(1 + e) of t_tot after k bounces: 7·10⁻⁴ at \
         e = 0.8, 10⁻⁸ at e = 0.5 (`bouncing_ball_methods --restitution 0.5`).\n",
    );
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Soft: dt/t_c per integrator, the scenes of benches/benches/soft.rs.

const TC: f64 = BED_CONTACT_TIME;

/// CPU ns per particle-step of the 3D frictional bed of side 12 with `integrator` at
/// dt = t_c/50 (a step's cost does not depend on dt, and the bed's dense contacts need
/// fine steps to stay within the overlap limit).
fn bed_cost<I: Integrator<DVec3, Spinning>>(integrator: I) -> Result<f64, String> {
    let fraction = 50.0;
    let scene = dense_bed::<DVec3>(12.0).map_err(|e| e.to_string())?;
    let n = scene.particles().len();
    let law = bed_law(scene.particles().mass(0)).map_err(|e| e.to_string())?;
    let dt = TC / fraction;
    let mut engine = SoftEngine::builder(scene, law, dt)
        .integrator(integrator)
        .build()
        .map_err(|e| e.to_string())?;
    engine.advance_to(20.0 * dt).map_err(|e| e.to_string())?;
    let steps = 200.0;
    let (r, t) = timed(|| engine.advance_to(engine.time() + steps * dt));
    r.map_err(|e| e.to_string())?;
    Ok(seconds(t) * 1e9 / (steps * n as f64))
}

fn collision_errors<I: Integrator<DVec3, Spinless>>(
    integrator: I,
    fraction: f64,
) -> Result<(f64, f64), String> {
    let law = LinearSpringDashpot::from_restitution(0.5, TC, 1.0, LinearVariant::Tensile)
        .map_err(|e| e.to_string())?;
    let got =
        simulate_collision::<DVec3, _, Spinless, _>(law, integrator, 2.0, 0.5, 1.0, TC / fraction)
            .map_err(|e| e.to_string())?;
    Ok((
        (got.restitution - 0.5).abs() / 0.5,
        (got.contact_time - TC).abs() / TC,
    ))
}

fn soft(out: &mut Output) -> Result<(), String> {
    out.markdown.push_str(
        "\n### Soft: time step per integrator\n\n\
         Errors of one head-on linear collision (e = 0.5, tensile; relative to the analytic e and \
         t_c, measured at the end of the contact force, `timestep::simulate_collision`); cost of \
         200 steps of the 3D frictional bed of side 12 (the soft bench's dense lattice, μ = 0.5) at t_c/50 \
         (a step costs the same at any dt). \
         Time to simulate one t_c of the bed = ns/particle-step × dt⁻¹ t_c.\n\n\
         | integrator | dt/t_c | rel. error e_n | rel. error t_c | CPU ns / particle-step | CPU µs per particle per t_c |\n|---|---|---|---|---|---|\n",
    );
    let costs = [
        bed_cost(VelocityVerlet::new())?,
        bed_cost(SymplecticEuler)?,
        bed_cost(Gear5::new())?,
    ];
    for fraction in [10.0, 20.0, 50.0, 100.0] {
        let rows: [(&str, (f64, f64), f64); 3] = [
            (
                "velocity Verlet",
                collision_errors(VelocityVerlet::<DVec3, Spinless>::new(), fraction)?,
                costs[0],
            ),
            (
                "symplectic Euler",
                collision_errors(SymplecticEuler, fraction)?,
                costs[1],
            ),
            (
                "Gear 5",
                collision_errors(Gear5::<DVec3, Spinless>::new(), fraction)?,
                costs[2],
            ),
        ];
        for (name, (de, dtc), ns) in rows {
            let per_tc = ns * fraction * 1e-3;
            let _ = writeln!(
                out.markdown,
                "| {name} | 1/{fraction} | {} | {} | {ns:.0} | {per_tc:.1} |",
                sig(de),
                sig(dtc)
            );
            // Plotted: the cost of one contact time of the bed per particle, against the e_n error.
            out.point("soft (collision error, bed cost)", per_tc * 1e-6, de);
        }
    }
    out.markdown.push_str(
        "\nThe cost of a step hardly depends on the integrator (the contact forces dominate), so \
         per unit of accuracy velocity Verlet wins from dt = t_c/50 on, Gear 5 gives t_c best at \
         coarse steps, symplectic Euler is first order and never wins. These errors exclude the \
         O(dt) kick that a force ending inside a step leaves on the flight after it; the \
         bouncing ball below carries it (its rest time converges as dt, see \
         docs/scenes/bouncing_ball_methods.md).\n",
    );
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Contact dynamics: the solver tolerance, the pile of benches/benches/contact.rs.

fn contact(out: &mut Output) -> Result<(), String> {
    let side = 100;
    out.markdown.push_str(
        "\n### Contact dynamics: solver tolerance\n\n\
         The 10⁴-disk pile of the `contact` bench (radii in [0.9, 1], hexagonal lattice of \
         spacing 2, μ = 0.5, e = 0, g = 1, h = 0.01), compacted for 60 steps at tolerance 10⁻³; \
         then ten steps at each tolerance from that state. Residual: the worst De Saxcé \
         residual reached; penetration: the worst overlap at the end of a step.\n\n\
         | tolerance | CPU ms / step | sweeps / step | residual | max penetration / a_min |\n|---|---|---|---|---|\n",
    );
    let mut start = hexagonal_pile(side, 1e-3).map_err(|e| e.to_string())?;
    for _ in 0..60 {
        start.step().map_err(|e| e.to_string())?;
    }
    // One untimed step first: the first clone pays the page faults of its fresh memory.
    start.clone().step().map_err(|e| e.to_string())?;
    for tol in [1e-2, 1e-3, 1e-4, 1e-5, 1e-6] {
        let mut engine = start.clone();
        engine
            .set_settings(Settings::new(0.01).tolerance(tol).max_iterations(5000))
            .map_err(|e| e.to_string())?;
        let (r, t) = timed(|| -> Result<(usize, f64, f64), String> {
            let (mut its, mut res, mut pen) = (0, 0.0f64, 0.0f64);
            for _ in 0..10 {
                let s = engine.step().map_err(|e| e.to_string())?;
                its += s.iterations;
                res = res.max(s.residual);
                pen = pen.max(s.max_penetration);
            }
            Ok((its, res, pen))
        });
        let (its, res, pen) = r?;
        let penetration = pen / 0.9;
        let _ = writeln!(
            out.markdown,
            "| {tol:.0e} | {:.1} | {:.1} | {} | {} |",
            seconds(t) / 10.0 * 1e3,
            its as f64 / 10.0,
            sig(res),
            sig(penetration)
        );
        out.point(
            "contact dynamics (10⁴-disk pile)",
            seconds(t) / 10.0,
            penetration,
        );
    }
    out.markdown.push_str(
        "\nA step costs a fixed part (detection, assembly, warm start) plus a part per sweep; the \
         sweeps grow as the tolerance falls, and the penetration an inexact solve leaves \
         (closed in the next step) follows the tolerance.\n",
    );
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Aggregation: the dla_speed_error example, run as it is.

fn aggregation(out: &mut Output) -> Result<(), String> {
    let (n, clusters) = (5000, 8);
    let dir = std::env::temp_dir().join(format!("speed_vs_error_dla_{}", std::process::id()));
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let status = std::process::Command::new(cargo)
        .args([
            "run",
            "--release",
            "-q",
            "-p",
            "granular-examples",
            "--example",
            "dla_speed_error",
            "--",
        ])
        .args([
            "--particles",
            &n.to_string(),
            "--clusters",
            &clusters.to_string(),
            "--out",
        ])
        .arg(&dir)
        .stdout(std::process::Stdio::null())
        .status()
        .map_err(|e| format!("cannot run the dla_speed_error example: {e}"))?;
    if !status.success() {
        return Err(format!("dla_speed_error failed: {status}"));
    }
    let table = std::fs::read_to_string(dir.join("table.md")).map_err(|e| e.to_string())?;
    let csv = std::fs::read_to_string(dir.join("table.csv")).map_err(|e| e.to_string())?;
    let _ = write!(
        out.markdown,
        "\n### Aggregation: minimum step, grid depth, kill ring\n\n\
         The `dla_speed_error` example (`--particles {n} --clusters {clusters}`; the figures of the \
         aggregation section above use 2·10⁴ and 16): D from R_g(N) with its standard error, \
         R_g at N, moves and CPU time per particle, and the kill ring's Kolmogorov–Smirnov \
         distance from the exact return law. Plotted: |R_g/R_g(exact) − 1| against the CPU time \
         of one cluster.\n\n{table}"
    );
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let reference = |dim: &str| {
        rows.iter()
            .find(|r| r[2] == dim && (r[0] == "reference" || r[1].starts_with("ε = 0.02")))
            .and_then(|r| r[5].parse::<f64>().ok())
    };
    for r in &rows {
        let (Ok(rg), Ok(cpu_us)) = (r[5].parse::<f64>(), r[8].parse::<f64>()) else {
            continue;
        };
        if let Some(reference) = reference(r[2]) {
            out.point(
                "aggregation (R_g bias)",
                cpu_us * 1e-6 * n as f64,
                rg / reference - 1.0,
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Fractal estimators on the Sierpinski triangle (the table of benches/benches/fractal.rs).

/// The plot's series of the fractal estimators (box counting, sandbox, correlation).
const FRACTAL: &str = "fractal estimators (|ΔD|)";

fn median_run(run: impl Fn() -> Result<f64, String>, exact: f64) -> Result<(f64, f64), String> {
    let mut times = Vec::new();
    let mut error = 0.0;
    for _ in 0..3 {
        let (d, t) = timed(&run);
        error = d? - exact;
        times.push(seconds(t));
    }
    times.sort_by(f64::total_cmp);
    Ok((error, times[1]))
}

fn fractal(out: &mut Output) -> Result<(), String> {
    let set = tf::sierpinski_triangle(11).map_err(|e| e.to_string())?;
    let exact = set.dimension();
    let _ = writeln!(
        out.markdown,
        "\n### Fractal estimators: box offsets, sandbox centres, correlation references\n\n\
         Sierpinski triangle of depth 11 ({} points), error against ln 3/ln 2; time the median \
         of three runs.\n\n| estimator | setting | error in D | sampling error | CPU ms |\n|---|---|---|---|---|",
        set.len()
    );
    let e = |e: granular::fractal::FractalError| e.to_string();
    for (combine, label) in [(OffsetCount::Minimum, "min"), (OffsetCount::Mean, "mean")] {
        for offsets in [1, 2, 4, 8, 16] {
            let b = BoxCounting::default()
                .offsets(offsets)
                .map_err(e)?
                .combine(combine);
            let (err, t) = median_run(|| Ok(b.estimate(&set).map_err(e)?.dimension()), exact)?;
            let _ = writeln!(
                out.markdown,
                "| box counting | {offsets} offsets, {label} | {err:+.4} | — | {:.0} |",
                t * 1e3
            );
            out.point(FRACTAL, t, err);
        }
    }
    for centres in [10, 30, 100, 300, 1000, 3000] {
        let s = Sandbox::default().centres(centres).map_err(e)?;
        sampled_row(
            out,
            &set,
            exact,
            &s,
            "sandbox",
            &format!("{centres} centres"),
        )?;
    }
    out.markdown.push_str(
        "\nOn an exact fractal the aligned grid alone is already good; the minimum over offsets \
         stays there while the mean drifts low as offsets are added. Sandbox and correlation \
         reach their fit bias from a few hundred centres; their stated sampling error tracks \
         the scatter, and their time is linear in the centres.\n",
    );
    Ok(())
}

/// One row of a sampled estimator (sandbox, correlation): its error, stated sampling error
/// and median time.
fn sampled_row(
    out: &mut Output,
    set: &tf::TestFractal<DVec2>,
    exact: f64,
    estimator: &impl Estimator,
    name: &'static str,
    setting: &str,
) -> Result<(), String> {
    let e = |e: granular::fractal::FractalError| e.to_string();
    let (err, t) = median_run(
        || Ok(estimator.estimate(set).map_err(e)?.dimension()),
        exact,
    )?;
    let se = estimator
        .estimate(set)
        .map_err(e)?
        .sampling_error()
        .unwrap_or(f64::NAN);
    let _ = writeln!(
        out.markdown,
        "| {name} | {setting} | {err:+.4} | ±{se:.4} | {:.0} |",
        t * 1e3
    );
    out.point(FRACTAL, t, err);
    Ok(())
}

// ---------------------------------------------------------------------------------------
// The three granular methods on the same scenes.

fn cross_method(out: &mut Output) -> Result<(), String> {
    let md = &mut out.markdown;
    md.push_str(
        "\n### Across methods: the same scenes by event-driven, soft and contact dynamics\n\n\
         Scenes of `examples/src/scenes/` with their defaults (wall and CPU seconds of the \
         whole run). Bouncing ball: time to rest against the reference of the method's own \
         contact model — t_tot for instantaneous collisions, the closed-form bounce map of \
         the damped oscillator under gravity for the linear law, the RK4 bounce map with \
         e(v) for Hertz–Kuwabara–Kono (docs/scenes/bouncing_ball_methods.md). Pile: floor \
         force against the weight at the end. Cooling: worst deviation of T(t) from Haff's \
         law up to t₀, and from the event-driven run of the same initial gas (the exact \
         hard-disk dynamics, which Haff's law with the Enskog frequency only approximates).\n\n\
         | scene | method | error measure | error | also | wall s | CPU s | work |\n|---|---|---|---|---|---|---|---|\n",
    );

    let o = ball::Options::default();
    let t0 = o.fall_time();
    let tc = o.soft_contact_time * t0;
    let t_tot = o.time_to_rest();
    let t_linear = ball::linear_time_to_rest(&o, tc)?;
    let t_kk = ball::kuwabara_kono_time_to_rest(&o, tc)?;
    let mut runs = ball::all_methods(&o)?
        .into_iter()
        .map(|m| (String::new(), m))
        .collect::<Vec<_>>();
    for steps in [20.0, 200.0] {
        runs.push((format!("t_c/{steps}"), ball::soft_linear(&o, tc, steps)?));
        runs.push((format!("t_c/{steps}"), ball::soft_hertz(&o, tc, steps)?));
    }
    for step in [1e-3, 5e-5] {
        runs.push((format!("h = {step:.0e} t₀"), ball::contact(&o, step * t0)?));
    }
    for (setting, m) in runs {
        let (reference, name) = if m.method.contains("linear") {
            (t_linear, "rest time vs linear bounce map")
        } else if m.method.contains("Hertz") {
            (t_kk, "rest time vs Kuwabara–Kono bounce map")
        } else {
            (t_tot, "rest time vs t_tot")
        };
        let work = if m.steps > 0 {
            format!("{} steps", m.steps)
        } else {
            format!("{} bounces", m.bounces)
        };
        let setting = if setting.is_empty() {
            String::new()
        } else {
            format!(", {setting}")
        };
        let _ = writeln!(
            out.markdown,
            "| bouncing ball (e = {}) | {}{setting} | {name} | {} | vs t_tot: {} | {} | {} | {work} |",
            o.e,
            m.method,
            sig(m.relative_error(reference)),
            sig(m.relative_error(t_tot)),
            sig(m.timing.wall),
            cpu(m.timing)
        );
        out.point(
            "across methods: bouncing ball",
            seconds(m.timing),
            m.relative_error(reference),
        );
    }

    let p = settling_pile::Options::default();
    for m in settling_pile::all_methods(&p)? {
        let rest = m.time_to_rest.map_or("never at rest".to_string(), |t| {
            format!("at rest t = {t:.1}")
        });
        let _ = writeln!(
            out.markdown,
            "| settling pile ({} disks, e = {}) | {} | floor force / weight − 1 | {} | {rest}; packing {:.3}; KE/disk {} m̄gā | {} | {} | {} |",
            p.n,
            p.e,
            m.method,
            sig(m.floor_force_error),
            m.packing,
            sig(m.final_kinetic_energy),
            sig(m.timing.wall),
            cpu(m.timing),
            m.work
        );
        out.point(
            "across methods: settling pile",
            seconds(m.timing),
            m.floor_force_error,
        );
    }

    let c = cooling::Options::default();
    let gas = cooling::Gas::new(&c)?;
    let exact = cooling::events(&c, &gas)?;
    let runs = [
        ("", Ok(exact.clone())),
        (
            "t_c = 0.02/ω_E, t_c/20",
            cooling::soft(&c, &gas, 0.02, 20.0),
        ),
        (
            "t_c = 0.02/ω_E, t_c/80",
            cooling::soft(&c, &gas, 0.02, 80.0),
        ),
        (
            "t_c = 0.005/ω_E, t_c/20",
            cooling::soft(&c, &gas, 0.005, 20.0),
        ),
        ("h = 0.01/ω_E", cooling::contact(&c, &gas, 0.01, 1e-8)),
        ("h = 0.003/ω_E", cooling::contact(&c, &gas, 0.003, 1e-8)),
    ];
    for (setting, run) in runs {
        let m = run?;
        let _ = writeln!(
            out.markdown,
            "| dilute cooling ({} disks, η = {}, e = {}) | {}{}{} | max \\|T/T_event-driven − 1\\| to t₀ | {} | vs Haff: {} (t₀ = {:.1}) | {} | {} | {} |",
            gas.scene.particles().len(),
            c.packing,
            c.e,
            m.method,
            if setting.is_empty() { "" } else { ", " },
            setting,
            if setting.is_empty() {
                "reference".to_string()
            } else {
                sig(m.worst_deviation_from(&exact))
            },
            sig(m.worst_deviation),
            gas.haff_time,
            sig(m.timing.wall),
            cpu(m.timing),
            m.work
        );
        if !setting.is_empty() {
            out.point(
                "across methods: cooling",
                seconds(m.timing),
                m.worst_deviation_from(&exact),
            );
        }
    }
    out.markdown.push_str(CROSS_READING);
    Ok(())
}

const CROSS_READING: &str = "\nReading. *Bouncing ball*: the event-driven engine resolves each \
bounce exactly and its remedy decides where the series is cut, at a cost of one event per \
bounce, two to three orders of magnitude below the time-stepping methods; the soft laws converge \
to their own bounce maps as dt (velocity Verlet, with the O(dt) kick of a contact that ends \
inside a step), not to t_tot, from which finite contacts (and, for Hertz–Kuwabara–Kono, a \
restitution that grows at low speed) move them; Moreau–Jean is first order in h (about two \
steps per resolved bounce). *Settling pile*: only contact dynamics comes to rest (rigid \
contacts, e = 0.5 absorbed by the Newton law, the floor carrying the weight to the solver \
tolerance); the soft pile has not come to rest by the end of the run (its kinetic energy \
still 10⁻⁵–10⁻⁴ m̄gā per disk, and the floor force of its last step off by the remaining \
oscillation), and the event-driven pile under the TC \
model keeps an elastic agitation and many collisions per unit time, so it is the most \
expensive route to a static state; packings agree within the soft overlaps. *Dilute \
cooling*: the event-driven run is the exact dynamics of the hard-disk gas and the cheapest \
by an order of magnitude; soft and contact dynamics approach it as t_c and h fall, at a \
cost ∝ 1/t_c and 1/h. Haff's law with the Enskog frequency is itself off by the \
event-driven run's deviation, a few per cent at these sizes.\n";

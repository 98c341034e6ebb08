//! The tour: a short run of every scene of the workspace and of the fractal estimators,
//! with one summary table.
//!
//! ```text
//! cargo run --release --example tour [-- --out DIR]
//! ```
//!
//! Each stop runs the scene's `Options::tour()` — the same code as the scene's own example,
//! smaller — and writes its pictures and CSV into `DIR/<scene>/`. The table lists, per
//! stop, the method(s), the headline results with their references and the wall time; the
//! closing block repeats them as `scene.name: value` lines. A stop that fails prints its
//! error in the table and the tour exits with status 1 after the others have run.

use std::error::Error;
use std::path::Path;
use std::time::Instant;

use clap::Parser;
use granular::collision::PerfectSlip;
use granular::core::Restitution;
use granular::events::EventDriven;
use granular::events::gas::periodic_gas;
use granular::fractal::{BoxCounting, Correlation, Estimator, Sandbox, test_fractals};
use granular::prelude::*;
use granular_examples::scenes;
use granular_examples::{Output, Report, cli, progress};

/// One stop of the tour.
struct Stop {
    /// The scene's name (its example and output folder).
    name: &'static str,
    /// The method(s) it runs.
    methods: &'static str,
    /// The report lines shown in the summary.
    headline: &'static [&'static str],
    /// Runs the short version into the given folder.
    run: fn(&Path) -> Result<Report, Box<dyn Error>>,
}

fn stops() -> Vec<Stop> {
    vec![
        Stop {
            name: "hard_spheres",
            methods: "event-driven",
            headline: &["compressibility", "compressibility_carnahan_starling"],
            run: hard_spheres,
        },
        Stop {
            name: "bouncing_ball_methods",
            methods: "event-driven, soft, contact dynamics",
            headline: &[
                "t_tot_analytic",
                "events_rest_relative_error",
                "soft_linear_error_against_bounce_map",
                "soft_hertz_error_against_bounce_map",
                "contact_relative_error",
            ],
            run: |out| {
                use scenes::bouncing_ball_methods::{Options, run};
                run(&Options::tour(), out)
            },
        },
        Stop {
            name: "newton_cradle",
            methods: "event-driven, contact dynamics, soft",
            headline: &[
                "event_driven_velocities_over_v",
                "contact_dynamics_velocities_over_v",
                "soft_hertz_velocities_over_v",
            ],
            run: |out| {
                use scenes::newton_cradle::{Options, run};
                run(&Options::tour(), out)
            },
        },
        Stop {
            name: "cooling",
            methods: "event-driven, soft, contact dynamics",
            headline: &[
                "events_worst_deviation_from_haff",
                "soft_worst_deviation_from_haff",
                "contact_worst_deviation_from_haff",
            ],
            run: |out| {
                use scenes::cooling::{Options, run};
                run(&Options::tour(), out)
            },
        },
        Stop {
            name: "settling_pile",
            methods: "event-driven, soft, contact dynamics",
            headline: &[
                "events_floor_force_error",
                "soft_floor_force_error",
                "contact_floor_force_error",
                "contact_time_to_rest",
            ],
            run: |out| {
                use scenes::settling_pile::{Options, run};
                run(&Options::tour(), out)
            },
        },
        Stop {
            name: "pile",
            methods: "contact dynamics, soft",
            headline: &[
                "contact_angle_of_repose_deg",
                "soft_angle_of_repose_deg",
                "contact_max_penetration_over_a_min",
            ],
            run: |out| {
                use scenes::pile::{Options, run};
                run(&Options::tour(), out)
            },
        },
        Stop {
            name: "vibrated_bed",
            methods: "event-driven",
            headline: &[
                "gamma",
                "mean_temperature",
                "decay_length_over_tz_over_mg",
                "Enskog pressure / weight above",
            ],
            run: |out| {
                use scenes::vibrated_bed::{Options, run};
                run(&Options::tour(), out)
            },
        },
        Stop {
            name: "shear_cell",
            methods: "soft",
            headline: &[
                "profile_slope_over_imposed",
                "effective_friction",
                "bagnold_shear_stress_ratio",
                "bagnold_expected_ratio",
            ],
            run: |out| {
                use scenes::shear_cell::{Options, run};
                run(&Options::tour(), out)
            },
        },
        Stop {
            name: "dla_gallery",
            methods: "aggregation",
            headline: &[
                "off_lattice_d_box_counting",
                "off_lattice_d_radius_of_gyration",
                "dbm_eta2_d_box_counting",
            ],
            run: |out| {
                use scenes::dla_gallery::{Options, run};
                run(&Options::tour(), out)
            },
        },
        Stop {
            name: "fractal_estimators",
            methods: "fractal",
            headline: &["exact_dimension", "box_counting", "sandbox", "correlation"],
            run: fractal_estimators,
        },
    ]
}

fn main() {
    match tour() {
        Ok(true) => {}
        Ok(false) => std::process::exit(1),
        Err(e) => {
            eprintln!("tour: {e}");
            std::process::exit(1);
        }
    }
}

/// The tour: a short run of every scene of the workspace, with one summary table.
#[derive(Debug, Parser)]
#[command(name = "tour")]
struct Cli {
    #[command(flatten)]
    output: Output,
}

/// Runs every stop; `Ok(false)` if one of them failed.
fn tour() -> Result<bool, Box<dyn Error>> {
    let out = cli::parse::<Cli>().output.dir("tour")?;
    let started = Instant::now();
    let mut rows = Vec::new();
    let mut closing = Report::new();
    let mut all_ok = true;
    let stops = stops();
    let bar = progress::bar(stops.len() as u64, "tour");
    for stop in stops {
        bar.set_message(stop.name);
        let dir = out.join(stop.name);
        std::fs::create_dir_all(&dir)?;
        let t0 = Instant::now();
        let result = (stop.run)(&dir);
        let seconds = t0.elapsed().as_secs_f64();
        let summary = match result {
            Ok(report) => {
                let shown: Vec<&(String, String)> = report
                    .lines()
                    .iter()
                    .filter(|(n, _)| stop.headline.contains(&n.as_str()))
                    .collect();
                for (n, v) in &shown {
                    closing.line(&format!("{}.{n}", stop.name), v);
                }
                shown
                    .iter()
                    .map(|(n, v)| format!("{n} = {v}"))
                    .collect::<Vec<_>>()
                    .join("; ")
            }
            Err(e) => {
                all_ok = false;
                closing.line(&format!("{}.error", stop.name), &e);
                format!("FAILED: {e}")
            }
        };
        closing.num(&format!("{}.seconds", stop.name), seconds, 3);
        rows.push((stop.name, stop.methods, summary, seconds));
        bar.inc(1);
    }
    bar.finish_and_clear();
    print_table(&rows);
    closing
        .num("total_seconds", started.elapsed().as_secs_f64(), 3)
        .line("output", out.display());
    closing.print();
    Ok(all_ok)
}

/// The summary table: scene, methods, headline results, wall time.
fn print_table(rows: &[(&str, &str, String, f64)]) {
    let w0 = rows.iter().map(|r| r.0.len()).max().unwrap_or(5).max(5);
    let w1 = rows
        .iter()
        .map(|r| r.1.chars().count())
        .max()
        .unwrap_or(7)
        .max(7);
    println!(
        "{:<w0$}  {:<w1$}  {:>8}  results",
        "scene", "methods", "seconds"
    );
    for (name, methods, summary, seconds) in rows {
        let pad = w1 - methods.chars().count();
        println!(
            "{name:<w0$}  {methods}{:pad$}  {seconds:>8.2}  {summary}",
            ""
        );
    }
    println!();
}

/// 4 000 elastic spheres at packing 0.30, periodic: the collision-virial pressure against
/// Carnahan–Starling.
fn hard_spheres(_out: &Path) -> Result<Report, Box<dyn Error>> {
    let packing = 0.30;
    let scene = periodic_gas::<DVec3>(4_000, 0.5, packing, 1.0, 1)?;
    let (lo, hi) = scene
        .boundaries()
        .domain
        .ok_or("periodic gas has a domain")?;
    let volume = (hi - lo).x * (hi - lo).y * (hi - lo).z;
    let n = scene.particles().len() as f64;
    let mut engine =
        EventDriven::builder(scene, PerfectSlip::new(Restitution::new(1.0)?)).build()?;
    engine.advance_to(0.5)?;
    let stats = engine.advance_to(4.0)?;
    let kt = 2.0 * stats.mean_kinetic_energy() / (3.0 * n);
    let z = stats.pressure(volume, 3) * volume / (n * kt);
    let eta: f64 = packing;
    let z_cs = (1.0 + eta + eta * eta - eta.powi(3)) / (1.0 - eta).powi(3);
    let mut r = Report::new();
    r.num("compressibility", z, 5)
        .num("compressibility_carnahan_starling", z_cs, 5)
        .line("collisions", stats.collisions);
    Ok(r)
}

/// Box counting, sandbox and correlation function on the Sierpinski triangle (3⁹ points).
fn fractal_estimators(_out: &Path) -> Result<Report, Box<dyn Error>> {
    let triangle = test_fractals::sierpinski_triangle(9)?;
    let mut r = Report::new();
    r.num("exact_dimension", triangle.dimension(), 5)
        .line("box_counting", BoxCounting::default().estimate(&triangle)?)
        .line("sandbox", Sandbox::default().estimate(&triangle)?)
        .line("correlation", Correlation::default().estimate(&triangle)?);
    Ok(r)
}

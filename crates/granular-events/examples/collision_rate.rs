//! Collisions per CPU-second of the elastic hard-sphere gas (packing 0.30, periodic cube,
//! melted from fcc), for profiling: `cargo run --release -p granular-events --example
//! collision_rate -- --cells K --collisions C [--renumber-every EVERY] [--melt MELT]` (or
//! positionally, `K C [EVERY] [MELT]`, as `benches/side_by_side.sh` runs older builds too)
//! with N = 4K³ (default K = 20, N = 32 000),
//! renumbering in cell order every EVERY collisions per particle (default 10; `inf`: only
//! at the start, `off`: never, `shuffled`: never, numbered at random) after MELT collisions
//! per particle (default 3). Several EVERY separated by commas are compared interleaved in
//! one process (ten rounds of chunks in turn). Prints the rate and the events per
//! collision; for load-independent counts run it under `valgrind --tool=callgrind
//! --cache-sim=yes --LL=1048576,8,64 --collect-atstart=no --toggle-collect='*measure*'`.

use std::time::Duration;

use clap::Parser;
use glam::DVec3;
use granular_collision::PerfectSlip;
use granular_core::Restitution;
use granular_events::EventDriven;
use granular_events::gas::lattice_gas;
use granular_scene::Engine;

/// Time this thread has spent on a CPU (0 where the system has no thread CPU clock).
fn on_cpu() -> Duration {
    cpu_time::ThreadTime::try_now().map_or(Duration::ZERO, |t| t.as_duration())
}

/// The elastic gas of the probe.
type Gas = EventDriven<DVec3, granular_core::Spinless, PerfectSlip>;

/// Processes events until `collisions` collisions in all; a function of its own so that
/// `valgrind --tool=callgrind --toggle-collect='*measure*'` counts only this part.
#[inline(never)]
fn measure(engine: &mut Gas, collisions: u64) -> Result<(), granular_events::EventsError> {
    while engine.totals().collisions < collisions {
        engine.step(f64::INFINITY)?;
    }
    Ok(())
}

/// Numbers the (equal) particles of `scene` at random: the worst memory order.
fn shuffle(scene: &mut granular_scene::Scene<DVec3>) {
    let (pos, vel) = scene.particles_mut().kinematics_mut();
    let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
    for i in (1..pos.len()).rev() {
        // A 64-bit linear congruential step; its high bits pick the partner.
        x = x
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        let j = ((x >> 32) as usize) % (i + 1);
        pos.swap(i, j);
        vel.swap(i, j);
    }
}

/// The gas of `k`³ fcc cells, renumbered every `every` collisions per particle (`off`: kept
/// in the lattice's order, `shuffled`: numbered at random and kept so), melted for `melt`
/// collisions per particle.
fn gas(k: usize, every: &str, melt: f64) -> Result<Gas, Box<dyn std::error::Error>> {
    let mut scene = lattice_gas::<DVec3>(k, 0.5, 0.30, 1.0, 7)?;
    let n = scene.particles().len();
    if every == "shuffled" {
        shuffle(&mut scene);
    }
    let builder = EventDriven::builder(scene, PerfectSlip::new(Restitution::ELASTIC));
    let mut engine = match every {
        "off" | "shuffled" => builder.spatial_order(false).build()?,
        k => builder.renumber_every(k.parse()?).build()?,
    };
    let mut t = 0.0;
    while (engine.totals().collisions as f64) < melt * n as f64 {
        t += 0.1;
        engine.advance_to(t)?;
    }
    Ok(engine)
}

/// Collisions per CPU second of the elastic hard-sphere gas (packing 0.30, N = 4K³).
///
/// Each quantity is given by name or, in the same order, positionally.
#[derive(Debug, Parser)]
#[command(name = "collision_rate")]
struct Cli {
    /// fcc cells K per side of the periodic cube (N = 4K³) [default: 20]
    #[arg(long, value_name = "K", conflicts_with = "k")]
    cells: Option<usize>,
    /// Collisions measured [default: 1000000]
    #[arg(long, value_name = "C", conflicts_with = "c")]
    collisions: Option<u64>,
    /// Collisions per particle between renumberings in cell order; several separated by
    /// commas are compared interleaved; `inf`: only at the start; `off`: never (the
    /// lattice's order); `shuffled`: numbered at random, never renumbered [default: 10]
    #[arg(long, value_name = "EVERY", conflicts_with = "e")]
    renumber_every: Option<String>,
    /// Collisions per particle before measuring (3 melt the lattice) [default: 3]
    #[arg(long, value_name = "MELT", conflicts_with = "m")]
    melt: Option<f64>,
    #[arg(value_name = "K", hide = true)]
    k: Option<usize>,
    #[arg(value_name = "C", hide = true)]
    c: Option<u64>,
    #[arg(value_name = "EVERY", hide = true)]
    e: Option<String>,
    #[arg(value_name = "MELT", hide = true)]
    m: Option<f64>,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let cli = Cli::parse();
    let k = cli.cells.or(cli.k).unwrap_or(20);
    let collisions = cli.collisions.or(cli.c).unwrap_or(1_000_000);
    let every = cli.renumber_every.or(cli.e).unwrap_or_else(|| "10".into());
    let configs: Vec<&str> = every.split(',').collect();
    let melt = cli.melt.or(cli.m).unwrap_or(3.0);
    let mut engines = configs
        .iter()
        .map(|e| gas(k, e, melt))
        .collect::<Result<Vec<_>, _>>()?;
    let n = engines[0].scene().particles().len();
    let before: Vec<_> = engines.iter().map(|e| *e.totals()).collect();
    // One engine: one stretch. Several: rounds of chunks in turn, so that the load of a
    // shared machine falls on all alike.
    let rounds = if engines.len() > 1 { 10 } else { 1 };
    let mut cpu = vec![0.0; engines.len()];
    for round in 1..=rounds {
        for (e, engine) in engines.iter_mut().enumerate() {
            let start = on_cpu();
            measure(engine, before[e].collisions + collisions * round / rounds)?;
            cpu[e] += (on_cpu() - start).as_secs_f64();
        }
    }
    println!("particles: {n}");
    for (e, engine) in engines.iter().enumerate() {
        let s = engine.totals();
        let b = before[e];
        let c = (s.collisions - b.collisions) as f64;
        let tag = if engines.len() > 1 {
            format!("[{}]", configs[e])
        } else {
            String::new()
        };
        println!("collisions{tag}: {c}");
        println!("cpu_seconds{tag}: {:.3}", cpu[e]);
        println!("collisions_per_cpu_second{tag}: {:.0}", c / cpu[e]);
        println!(
            "events_per_collision{tag}: {:.3}",
            (s.events - b.events) as f64 / c
        );
        println!(
            "crossings_per_collision{tag}: {:.3}",
            (s.crossings - b.crossings) as f64 / c
        );
        println!(
            "stale_per_collision{tag}: {:.3}",
            (s.stale - b.stale) as f64 / c
        );
    }
    Ok(())
}

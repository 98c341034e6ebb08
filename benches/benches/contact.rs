//! Contact dynamics: Gauss–Seidel throughput and the cost of a step of a 10⁴-disk pile
//! against the solver tolerance.
//!
//! The pile: 10⁴ disks of radii in [0.9, 1] on a hexagonal lattice of spacing 2 in a box
//! (so neighbours start up to 0.2 apart), μ = 0.5, e = 0, g = 1, h = 0.01. It compacts under
//! gravity for 60 steps at tolerance 10⁻³ — the lower rows are then loaded and the upper
//! ones still landing — and from that state (cloned) the bench times one step at each
//! tolerance. The report printed first gives, per tolerance, the mean over three steps of
//! the time per step, iterations, contact iterations per second, and the worst residual and
//! penetration reached.
//!
//! Before it, a table for the settling pile of the tests (`settling_pile.rs`): 1000 disks
//! of radii in [0.8, 1], 100 wide and 10 deep on a loose lattice, μ = 0.5, h = 0.01, with the
//! position projection down to 5·10⁻⁷ a_min; per tolerance, 800 steps (the fall and the
//! dense flow that follows): the overlap the solve left, the overlap after the projection,
//! the worst residual, sweeps and projection sweeps per step, and the CPU time per step
//! (`/proc/thread-self/schedstat`; wall time where that is missing).
//!
//! The smoke test (`cargo test --bench contact`) runs the benchmark once on a pile of 400
//! disks, without the settling table.

#![allow(missing_docs)]

use std::hint::black_box;
use std::time::Instant;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use granular::contact::{ContactDynamics, NewtonCoulomb, Settings};
use granular::core::rand::RngExt;
use granular::core::{Spinning, rng};
use granular::prelude::{DVec2, ParticleInit, Scene, SceneWall};
use granular::scene::wall::AxisBox;
use granular_benches::{benchmarking, hexagonal_pile};
use granular_examples::scenes::timing::on_cpu;

type Pile = ContactDynamics<DVec2, Spinning, NewtonCoulomb>;

/// The particles `inits` under gravity 1 along −y in the box [0, hi].
fn boxed(
    inits: impl IntoIterator<Item = ParticleInit<DVec2>>,
    hi: DVec2,
) -> Scene<DVec2, Spinning> {
    Scene::<DVec2, Spinning>::builder()
        .gravity(DVec2::new(0.0, -1.0))
        .wall(SceneWall::new(AxisBox::new(DVec2::ZERO, hi).expect("box")))
        .particles(inits)
        .build()
        .expect("scene")
}

fn pile(side: usize, tolerance: f64) -> Pile {
    hexagonal_pile(side, tolerance).expect("pile")
}

fn compacting(side: usize) -> Pile {
    let mut engine = pile(side, 1e-3);
    for _ in 0..60 {
        engine.step().expect("step");
    }
    engine
}

/// 1000 disks, 100 wide, on a loose square lattice of spacing 2.1 (as `settling_pile.rs`).
fn settling(settings: Settings) -> Pile {
    let mut r = rng::stream(3, 0);
    let (n, width, spacing) = (1000usize, 100usize, 2.1);
    let rows = n.div_ceil(width);
    let hi = DVec2::new(spacing * width as f64, spacing * (rows as f64 + 2.0));
    let inits = (0..n).map(|k| {
        let (col, row) = ((k % width) as f64, (k / width) as f64);
        let radius = 0.8 + 0.2 * r.random::<f64>();
        let jitter = (spacing - 2.0 * radius) * (r.random::<f64>() - 0.5);
        ParticleInit::new(
            DVec2::new(spacing * (col + 0.5) + jitter, spacing * (row + 0.5)),
            radius,
        )
    });
    let scene = boxed(inits, hi);
    ContactDynamics::builder(
        scene,
        NewtonCoulomb::constant(0.0, 0.5).expect("law"),
        settings,
    )
    .build()
    .expect("engine")
}

fn settling_table() {
    let a_min = 0.8;
    eprintln!(
        "| tolerance | solver penetration / a_min | after projection / a_min | worst residual (converged steps) | unconverged | sweeps/step | projection sweeps/step | CPU ms/step |"
    );
    eprintln!("|---|---|---|---|---|---|---|---|");
    for tol in [1e-2, 1e-3, 1e-4, 1e-5] {
        let settings = Settings::new(0.01)
            .tolerance(tol)
            .max_iterations(5000)
            .position_correction(5e-7 * a_min)
            .accept_unconverged(true);
        let mut engine = settling(settings);
        let steps = 800;
        let (cpu, wall) = (on_cpu(), Instant::now());
        let (mut solver, mut after, mut residual, mut unconverged) = (0.0f64, 0.0f64, 0.0f64, 0);
        let (mut sweeps, mut projection) = (0usize, 0usize);
        for _ in 0..steps {
            let r = engine.step().expect("step");
            solver = solver.max(r.solver_penetration);
            after = after.max(r.max_penetration);
            if r.converged {
                residual = residual.max(r.residual);
            }
            unconverged += usize::from(!r.converged);
            sweeps += r.iterations;
            projection += r.correction_sweeps;
        }
        let seconds = match (cpu, on_cpu()) {
            (Some(a), Some(b)) => (b - a).as_secs_f64(),
            _ => wall.elapsed().as_secs_f64(),
        };
        eprintln!(
            "| {tol:.0e} | {:.2e} | {:.2e} | {residual:.1e} | {unconverged} | {:.1} | {:.1} | {:.2} |",
            solver / a_min,
            after / a_min,
            sweeps as f64 / steps as f64,
            projection as f64 / steps as f64,
            seconds / steps as f64 * 1e3
        );
    }
}

fn benches(c: &mut Criterion) {
    // The smoke test runs each step once, on a pile of 400 disks (the settling table alone
    // is 3200 steps of 1000 disks).
    if benchmarking() {
        settling_table();
    }
    let side = if benchmarking() { 100 } else { 20 };
    let tolerances = [1e-2, 1e-3, 1e-4, 1e-5];
    eprintln!(
        "| tolerance | ms/step | iterations | contacts | contact iterations/s | residual | max penetration / a_min |"
    );
    eprintln!("|---|---|---|---|---|---|---|");
    let start_state = compacting(side);
    let mut states = Vec::new();
    for &tol in &tolerances {
        let mut engine = start_state.clone();
        engine
            .set_settings(
                Settings::new(0.01)
                    .tolerance(tol)
                    .max_iterations(2000)
                    .accept_unconverged(true),
            )
            .expect("settings");
        // Three steps, timed by hand for the table.
        let mut timed = engine.clone();
        let (mut its, mut contacts, mut residual, mut penetration) =
            (0usize, 0usize, 0.0f64, 0.0f64);
        let start = Instant::now();
        for _ in 0..3 {
            let r = timed.step().expect("step");
            its += r.iterations;
            contacts += r.contacts * r.iterations;
            residual = residual.max(r.residual);
            penetration = penetration.max(r.max_penetration);
        }
        let seconds = start.elapsed().as_secs_f64();
        eprintln!(
            "| {tol:.0e} | {:.1} | {:.1} | {} | {:.2e} | {residual:.1e} | {:.1e} |",
            seconds / 3.0 * 1e3,
            its as f64 / 3.0,
            timed.last_step().contacts,
            contacts as f64 / seconds,
            penetration / 0.9
        );
        states.push((tol, engine));
    }
    let mut group = c.benchmark_group("contact_pile_10k_step");
    group.sample_size(10);
    for (tol, engine) in states {
        group.bench_with_input(
            BenchmarkId::new("tolerance", format!("{tol:.0e}")),
            &engine,
            |b, engine| {
                b.iter_batched(
                    || engine.clone(),
                    |mut e| black_box(e.step().expect("step").iterations),
                    criterion::BatchSize::LargeInput,
                );
            },
        );
    }
    group.finish();
}

criterion_group!(contact, benches);
criterion_main!(contact);

//! Event-driven engine: collisions per second against N for elastic spheres at packing
//! 0.30 in a periodic cube (melted from fcc), the two event calendars side by side (in the
//! gas and alone, in the hold model), and an inelastic gas under gravity in a box.
//!
//! `GRANULAR_BENCH_LARGE=1` adds N = 10⁶ (about a minute of set-up).
//!
//! Times are the benchmark thread's CPU time (the `cpu-time` crate): the machines are
//! shared, and time spent waiting for a core says nothing about the engine.

#![allow(missing_docs)]

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use granular::collision::PerfectSlip;
use granular::core::{Restitution, rng};
use granular::events::gas::lattice_gas;
use granular::events::{EventCalendar, EventDriven, LazyHeap, TournamentTree};
use granular::prelude::*;
use granular::scene::wall::AxisBox;
use granular::scene::{Mass, generate};
use granular_examples::scenes::timing::on_cpu;
use std::time::{Duration, Instant};

/// Runs `f` `iters` times and returns the CPU time it took (wall time as a fallback).
fn cpu_timed(iters: u64, mut f: impl FnMut()) -> Duration {
    let (cpu, wall) = (on_cpu(), Instant::now());
    for _ in 0..iters {
        f();
    }
    match (cpu, on_cpu()) {
        (Some(a), Some(b)) => b - a,
        _ => wall.elapsed(),
    }
}

/// N = 4k³ unit spheres of unit mass on an fcc lattice at packing `eta` in a periodic
/// cube, temperature 1 (the lattice melts within a few collisions per particle).
fn gas(k: usize, eta: f64) -> Scene<DVec3> {
    lattice_gas::<DVec3>(k, 0.5, eta, 1.0, 7).expect("valid lattice gas")
}

/// Melts the lattice: a few collisions per particle.
fn melt<Q: EventCalendar>(engine: &mut EventDriven<DVec3, Spinless, PerfectSlip, Q>) {
    let n = engine.scene().particles().len() as u64;
    let mut t = engine.time();
    while engine.totals().collisions < 3 * n {
        t += 0.1;
        engine.advance_to(t).expect("elastic gas runs");
    }
}

/// Processes events until `collisions` more (particle–particle and wall) have happened.
fn run_collisions<Q: EventCalendar>(
    engine: &mut EventDriven<DVec3, Spinless, PerfectSlip, Q>,
    collisions: u64,
) {
    let target = engine.totals().all_collisions() + collisions;
    while engine.totals().all_collisions() < target {
        engine.step(f64::INFINITY).expect("runs");
    }
}

fn bench_elastic<Q: EventCalendar>(c: &mut Criterion, group_name: &str, sizes: &[usize]) {
    let mut group = c.benchmark_group(group_name);
    group.sample_size(10);
    for &k in sizes {
        let scene = gas(k, 0.30);
        let n = scene.particles().len();
        let law = PerfectSlip::new(Restitution::ELASTIC);
        let mut engine = EventDriven::builder(scene, law)
            .calendar::<Q>()
            .build()
            .expect("valid");
        let per_iter = 50_000u64.max(n as u64 / 2);
        melt(&mut engine);
        group.throughput(Throughput::Elements(per_iter));
        group.bench_function(BenchmarkId::new("collisions", n), |b| {
            b.iter_custom(|iters| cpu_timed(iters, || run_collisions(&mut engine, per_iter)));
        });
    }
    group.finish();
}

fn elastic_vs_n(c: &mut Criterion) {
    // N = 4k³: 864, 10 976, 32 000, 97 556 (and 1 000 188).
    let mut sizes = vec![6, 14, 20, 29];
    if std::env::var_os("GRANULAR_BENCH_LARGE").is_some() {
        sizes.push(63);
    }
    bench_elastic::<TournamentTree>(c, "events_elastic_spheres_0.30", &sizes);
}

fn calendars(c: &mut Criterion) {
    bench_elastic::<TournamentTree>(c, "events_calendar_tournament", &[20]);
    bench_elastic::<LazyHeap>(c, "events_calendar_lazy_heap", &[20]);
    let mut group = c.benchmark_group("events_calendar_hold");
    group.sample_size(10);
    hold::<TournamentTree>(&mut group, "tournament_tree", 32_000);
    hold::<LazyHeap>(&mut group, "lazy_heap", 32_000);
    group.finish();
}

/// The hold model of priority queues (J. G. Vaucher and P. Duval, Commun. ACM 18, 223
/// (1975)): take the earliest of `n` times and set it to that time plus a random increment
/// (exponential, mean 1), the calendar alone and in cache (the engine's runs above add its
/// memory traffic and the neighbours' updates). The increments are drawn beforehand.
fn hold<Q: EventCalendar>(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    n: usize,
) {
    let mut r = rng::stream(5, 0);
    let mut exponential = move || -(1.0 - rand::RngExt::random::<f64>(&mut r)).ln();
    let mut queue = Q::with_particles(n);
    for p in 0..n {
        queue.set(p, exponential());
    }
    let increments: Vec<f64> = (0..4096).map(|_| exponential()).collect();
    let holds = 100_000u64;
    group.throughput(Throughput::Elements(holds));
    group.bench_function(BenchmarkId::new(name, n), |b| {
        b.iter_custom(|iters| {
            cpu_timed(iters, || {
                for &dt in increments.iter().cycle().take(holds as usize) {
                    let (p, t) = queue.earliest().expect("n > 0");
                    queue.set(p, t + dt);
                }
            })
        });
    });
}

/// A box twice as tall as wide at packing 0.25 of unit spheres, e = 0.9, gravity 1, the TC
/// model with t_c = 10⁻², temperature 1 at the start.
fn settling_gas(n: usize) -> EventDriven<DVec3, Spinless, PerfectSlip> {
    let width = (n as f64 * std::f64::consts::PI / 6.0 / 0.25 / 2.0).cbrt();
    let (lo, hi) = (DVec3::ZERO, DVec3::new(width, width, 2.0 * width));
    let mut r = rng::stream(9, 0);
    let inits = generate::random_packing(lo, hi, 0.5, 0.25, &mut r).expect("reachable");
    let mut scene = Scene::<DVec3>::builder()
        .gravity(DVec3::new(0.0, 0.0, -1.0))
        .wall(SceneWall::new(AxisBox::new(lo, hi).expect("box")))
        .particles(inits.into_iter().map(|p| p.mass(Mass::Given(1.0))))
        .build()
        .expect("valid scene");
    generate::maxwell_boltzmann(scene.particles_mut(), 1.0, &mut r).expect("valid temperature");
    let law = PerfectSlip::new(Restitution::new(0.9).expect("valid"));
    EventDriven::builder(scene, law)
        .tc_model(1e-2)
        .build()
        .expect("valid")
}

fn gravity_box(c: &mut Criterion) {
    let mut group = c.benchmark_group("events_inelastic_gravity_box");
    group.sample_size(10);
    for n in [1_000usize, 10_000, 32_000] {
        // Each iteration: the first N collisions (at least 20 000) of a fresh gas, which
        // starts to settle meanwhile; building it is not timed.
        let per_iter = 20_000u64.max(n as u64);
        group.throughput(Throughput::Elements(per_iter));
        group.bench_function(BenchmarkId::new("collisions", n), |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    let mut engine = settling_gas(n);
                    total += cpu_timed(1, || run_collisions(&mut engine, per_iter));
                }
                total
            });
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_secs(1));
    targets = elastic_vs_n, calendars, gravity_box
}
criterion_main!(benches);

//! Fractal-dimension estimators: box counting of 10^6 points over 12 sizes and 8 offsets,
//! sandbox with 1000 centres, correlation function (sampled and exact), and the
//! speed-against-error table on the Sierpinski triangle and, for the log-periodic fit, on the
//! Sierpinski carpet (printed once, before the timings).

#![allow(missing_docs)]

use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use granular::core::PointSet;
use granular::fractal::test_fractals as tf;
use granular::fractal::{
    BoxCounting, Correlation, Cutoff, Estimator, OffsetCount, Sandbox, Scales,
};
use granular::prelude::DVec2;

fn scales(count: usize) -> Scales {
    Scales::new(Cutoff::ParticleSizes(2.0), Cutoff::SetFraction(0.25), count).expect("valid")
}

fn bench_estimators(c: &mut Criterion) {
    // 3^12 = 531 441 and 4^10 = 1 048 576 points.
    let triangle = tf::sierpinski_triangle(12).expect("valid depth");
    let square = tf::filled_square::<DVec2>(10).expect("valid depth");
    let mut group = c.benchmark_group("fractal");
    group.sample_size(10);
    let set = square.into_cloud();
    group.throughput(Throughput::Elements((set.len() * 12 * 8) as u64));
    let boxes = BoxCounting::default()
        .scales(scales(12))
        .offsets(8)
        .expect("valid");
    group.bench_function("box_counting_12x8/square_1M", |b| {
        b.iter(|| black_box(boxes.estimate(&set).expect("measurable")));
    });
    let carpet = tf::sierpinski_carpet(6).expect("valid depth");
    for (name, b) in [
        ("box_counting_default/carpet_262k", BoxCounting::default()),
        (
            "box_counting_log_periodic_4/carpet_262k",
            log_periodic(1.0 / 3.0, 4),
        ),
    ] {
        group.throughput(Throughput::Elements(carpet.len() as u64));
        group.bench_function(name, |bench| {
            bench.iter(|| black_box(b.estimate(&carpet).expect("measurable")));
        });
    }
    let sandbox = Sandbox::default().centres(1000).expect("valid");
    group.throughput(Throughput::Elements(1000));
    group.bench_function("sandbox_1000_centres/triangle_531k", |b| {
        b.iter(|| black_box(sandbox.estimate(&triangle).expect("measurable")));
    });
    let pairs = Correlation::default();
    group.bench_function("correlation_all_pairs/triangle_531k", |b| {
        b.iter(|| black_box(pairs.estimate(&triangle).expect("measurable")));
    });
    let small = tf::sierpinski_triangle(9).expect("valid depth");
    let exact = Correlation::default().scales(
        Scales::new(Cutoff::ParticleSizes(4.0), Cutoff::SetFraction(0.125), 16).expect("valid"),
    );
    group.throughput(Throughput::Elements(small.len() as u64));
    group.bench_function("correlation_exact_r_max_L8/triangle_19683", |b| {
        b.iter(|| black_box(exact.estimate(&small).expect("measurable")));
    });
    group.finish();
}

/// Box counting at sides commensurate with `ratio`, `per_period` per period, fitted with one
/// intercept per phase; cut-offs as the defaults'.
fn log_periodic(ratio: f64, per_period: usize) -> BoxCounting {
    BoxCounting::default()
        .self_similar(ratio, per_period)
        .expect("valid")
}

/// Median of five timed runs, in milliseconds, with the dimension's error.
fn timed(run: impl Fn() -> f64, exact: f64) -> (f64, f64) {
    let mut times = Vec::new();
    let mut error = 0.0;
    for _ in 0..5 {
        let t = Instant::now();
        error = run() - exact;
        times.push(t.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    (error, times[2])
}

/// The speed-against-error table of docs/performance.md.
fn speed_against_error() {
    let set = tf::sierpinski_triangle(11).expect("valid depth");
    let exact = set.dimension();
    println!("\n| estimator | setting | error in D | time (ms) |\n|---|---|---|---|");
    for (combine, label) in [(OffsetCount::Minimum, "min"), (OffsetCount::Mean, "mean")] {
        for offsets in [1, 2, 4, 8, 16] {
            let b = BoxCounting::default()
                .offsets(offsets)
                .expect("valid")
                .combine(combine);
            let (e, t) = timed(|| b.estimate(&set).expect("measurable").dimension(), exact);
            println!("| box counting | {offsets} offsets, {label} | {e:+.4} | {t:.0} |");
        }
    }
    for centres in [10, 30, 100, 300, 1000, 3000] {
        let s = Sandbox::default().centres(centres).expect("valid");
        let (e, t) = timed(|| s.estimate(&set).expect("measurable").dimension(), exact);
        let se = s
            .estimate(&set)
            .expect("measurable")
            .sampling_error()
            .unwrap_or(0.0);
        println!("| sandbox | {centres} centres | {e:+.4} (sampling ±{se:.4}) | {t:.0} |");
    }
    let carpet = tf::sierpinski_carpet(6).expect("valid depth");
    let exact = carpet.dimension();
    println!("\nSierpinski carpet, depth 6 (262 144 points):\n");
    println!("| estimator | setting | error in D | time (ms) |\n|---|---|---|---|");
    let b = BoxCounting::default();
    let (e, t) = timed(
        || b.estimate(&carpet).expect("measurable").dimension(),
        exact,
    );
    println!("| box counting | defaults (24 divisor sizes) | {e:+.4} | {t:.0} |");
    for per_period in [2, 4, 8] {
        let b = log_periodic(1.0 / 3.0, per_period);
        let (e, t) = timed(
            || b.estimate(&carpet).expect("measurable").dimension(),
            exact,
        );
        println!("| box counting | log-periodic, {per_period} per period | {e:+.4} | {t:.0} |");
    }
    println!();
}

fn benches(c: &mut Criterion) {
    if std::env::var_os("FRACTAL_TABLE").is_some() {
        speed_against_error();
    }
    bench_estimators(c);
}

criterion_group!(fractal, benches);
criterion_main!(fractal);

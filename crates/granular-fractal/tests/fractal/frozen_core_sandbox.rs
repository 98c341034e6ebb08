//! The sandbox on a set grown from a seed: centres and balls in the frozen core.
//!
//! The synthetic radial set has a known answer: a filled disc of lattice points (D = 2)
//! about the seed, out to half the set's radius, and beyond it sparse straight arms (D = 1),
//! the growing tips. Every ball of the frozen-core sandbox (centres within R/4 of the seed,
//! radii to R/8) lies in the disc, where the mass
//! within L of a lattice point is the number of lattice points in a disc of radius L,
//! πL² to a boundary term of relative order 1/L (Gauss's circle problem), so D = 2 within
//! 0.02 over radii from 4 spacings. Balls judged against the bounding box reach the arms and
//! read low.

use glam::DVec2;
use granular_core::PointSet;
use granular_fractal::{Estimator, Sandbox};

/// Core radius in lattice spacings; the arms run from there to twice it.
const CORE: f64 = 120.0;
const ARMS: usize = 64;

/// Points in growth order from the seed at the origin: the disc, then the arms.
struct Grown(Vec<DVec2>);

impl PointSet<DVec2> for Grown {
    fn positions(&self) -> &[DVec2] {
        &self.0
    }
    fn growth_seed(&self) -> Option<usize> {
        Some(0)
    }
}

fn disc_with_arms() -> Vec<DVec2> {
    let k = CORE as i32;
    let mut disc: Vec<DVec2> = (-k..=k)
        .flat_map(|i| (-k..=k).map(move |j| DVec2::new(f64::from(i), f64::from(j))))
        .filter(|p| p.length() <= CORE)
        .collect();
    disc.sort_by(|a, b| a.length_squared().total_cmp(&b.length_squared()));
    for a in 0..ARMS {
        let (s, c) = (std::f64::consts::TAU * a as f64 / ARMS as f64).sin_cos();
        let mut r = CORE + 1.0;
        while r <= 2.0 * CORE {
            disc.push(DVec2::new(c, s) * r);
            r += 1.0;
        }
    }
    disc
}

#[test]
fn frozen_core_sandbox_reads_the_core() {
    let points = disc_with_arms();
    let grown = Grown(points.clone());
    // Told by the set (growth_seed) and told by the caller (radial(0)): the same centres.
    let auto = Sandbox::default().estimate(&grown).unwrap();
    let told = Sandbox::default().radial(0).estimate(&points).unwrap();
    assert_eq!(auto, told);
    eprintln!("frozen core: {auto}");
    assert!((auto.dimension() - 2.0).abs() < 0.02, "{auto}");
    // Every radius stays inside the core: R/8 at most, R the distance of the farthest arm tip.
    assert!(auto.cutoffs().1 <= 2.0 * CORE / 8.0 + 1e-9, "{auto}");
    // The bounding box's core takes centres on the arms (a seventh of the points), whose
    // balls meet mass ~ L: more than twice the tolerance low.
    let boxed = Sandbox::default().bounding_box().estimate(&grown).unwrap();
    eprintln!("bounding box: {boxed}");
    assert!(boxed.dimension() < 1.95, "{boxed}");
}

#[test]
fn frozen_core_needs_a_seed_in_the_set() {
    let points = disc_with_arms();
    let n = points.len();
    assert!(Sandbox::default().radial(n).estimate(&points).is_err());
}

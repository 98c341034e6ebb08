//! The test sets, each with its exact dimension.

use glam::{DVec2, DVec3};
use granular_core::{ParameterError, Vector, rng};
use rand::RngExt;

use super::motion::{Rotation, Similarity};
use super::{Ifs, TestFractal};
use crate::error::FractalError;

/// The maps onto the sub-cells of an `n`-per-axis grid of the unit cell over the first
/// `axes` axes whose indices pass `keep`.
fn grid_maps<V: Vector>(
    n: usize,
    axes: usize,
    keep: impl Fn(&[usize]) -> bool,
) -> Vec<Similarity<V>> {
    let mut maps = Vec::new();
    let mut index = vec![0usize; axes];
    'cells: loop {
        if keep(&index) {
            let shift = V::from_fn(|a| {
                if a < axes {
                    index[a] as f64 / n as f64
                } else {
                    0.0
                }
            });
            maps.push(Similarity::scale_shift(1.0 / n as f64, shift));
        }
        let mut a = 0;
        while index[a] + 1 == n {
            index[a] = 0;
            a += 1;
            if a == axes {
                break 'cells;
            }
        }
        index[a] += 1;
    }
    maps
}

/// The centre of the unit cell over the first `axes` axes (0 along the others).
fn centre<V: Vector>(axes: usize) -> V {
    V::from_fn(|a| if a < axes { 0.5 } else { 0.0 })
}

fn all(children: &mut Vec<usize>, n: usize) {
    children.extend(0..n);
}

/// Builds a deterministic self-similar set whose `b` maps share the ratio `r`; its
/// dimension is ln b / ln(1/r).
fn deterministic<V: Vector>(
    name: &'static str,
    maps: Vec<Similarity<V>>,
    ratio: f64,
    seed: V,
    depth: u32,
) -> Result<TestFractal<V>, FractalError> {
    let b = maps.len();
    let dimension = (b as f64).ln() / (1.0 / ratio).ln();
    Ifs {
        name,
        maps,
        ratio,
        seed,
    }
    .build(depth, dimension, b, |c| all(c, b))
}

/// The middle-thirds Cantor set along the x axis: D = ln 2/ln 3 = 0.63093.
///
/// # Errors
/// More than [`super::MAX_POINTS`] points (2^depth).
pub fn cantor_set<V: Vector>(depth: u32) -> Result<TestFractal<V>, FractalError> {
    let maps = grid_maps(3, 1, |i| i[0] != 1);
    deterministic("Cantor set", maps, 1.0 / 3.0, centre(1), depth)
}

/// The Cantor dust, the d-fold product of Cantor sets: D = d ln 2/ln 3 (1.26186 in 2D,
/// 1.89279 in 3D).
///
/// # Errors
/// More than [`super::MAX_POINTS`] points (2^(d·depth)).
pub fn cantor_dust<V: Vector>(depth: u32) -> Result<TestFractal<V>, FractalError> {
    let maps = grid_maps(3, V::DIM, |i| i.iter().all(|&k| k != 1));
    deterministic("Cantor dust", maps, 1.0 / 3.0, centre(V::DIM), depth)
}

/// A random Cantor dust: each cell is split into 3^d sub-cells of which `kept`, chosen at
/// random independently in every cell, are kept. Every realisation is exactly self-similar
/// in measure, with D = ln(kept)/ln 3 (kept = 2^d gives the Cantor dust's dimension).
///
/// # Errors
/// `kept` outside [2, 3^d], or more than [`super::MAX_POINTS`] points (kept^depth).
pub fn random_cantor_dust<V: Vector>(
    depth: u32,
    kept: usize,
    seed: u64,
) -> Result<TestFractal<V>, FractalError> {
    let cells = 3usize.pow(V::DIM as u32);
    if !(2..=cells).contains(&kept) {
        return Err(ParameterError::Inconsistent {
            what: format!("a random Cantor dust keeps 2 to {cells} sub-cells, not {kept}"),
        }
        .into());
    }
    let maps = grid_maps(3, V::DIM, |_| true);
    let mut rng = rng::stream(seed, 0);
    let mut pool: Vec<usize> = (0..cells).collect();
    Ifs {
        name: "random Cantor dust",
        maps,
        ratio: 1.0 / 3.0,
        seed: centre(V::DIM),
    }
    .build(depth, (kept as f64).ln() / 3f64.ln(), kept, |children| {
        // Partial Fisher–Yates: the first `kept` entries become a uniform random subset.
        for i in 0..kept {
            let j = rng.random_range(i..cells);
            pool.swap(i, j);
        }
        children.extend_from_slice(&pool[..kept]);
        children.sort_unstable();
    })
}

/// The Vicsek fractal: the centre and the 2d face neighbours of a 3^d grid. D = ln 5/ln 3 =
/// 1.46497 in 2D, ln 7/ln 3 = 1.77124 in 3D.
///
/// # Errors
/// More than [`super::MAX_POINTS`] points.
pub fn vicsek<V: Vector>(depth: u32) -> Result<TestFractal<V>, FractalError> {
    let maps = grid_maps(3, V::DIM, |i| i.iter().filter(|&&k| k != 1).count() <= 1);
    deterministic("Vicsek fractal", maps, 1.0 / 3.0, centre(V::DIM), depth)
}

/// The Sierpinski triangle of unit side: D = ln 3/ln 2 = 1.58496.
///
/// # Errors
/// More than [`super::MAX_POINTS`] points (3^depth).
pub fn sierpinski_triangle(depth: u32) -> Result<TestFractal<DVec2>, FractalError> {
    let h = 3f64.sqrt() / 2.0;
    let maps = [DVec2::ZERO, DVec2::new(0.5, 0.0), DVec2::new(0.25, 0.5 * h)]
        .into_iter()
        .map(|t| Similarity::scale_shift(0.5, t))
        .collect();
    let centroid = DVec2::new(0.5, h / 3.0);
    deterministic("Sierpinski triangle", maps, 0.5, centroid, depth)
}

/// The right-angled Sierpinski gasket: the unit square's three half-size quarters other
/// than the upper right one, D = ln 3/ln 2 = 1.58496. Its copies sit in dyadic squares, so
/// grids of side 2^−j hold whole copies.
///
/// # Errors
/// More than [`super::MAX_POINTS`] points (3^depth).
pub fn sierpinski_gasket(depth: u32) -> Result<TestFractal<DVec2>, FractalError> {
    let maps = grid_maps(2, 2, |i| i != [1, 1]);
    deterministic("Sierpinski gasket", maps, 0.5, centre(2), depth)
}

/// The Sierpinski carpet: D = ln 8/ln 3 = 1.89279.
///
/// # Errors
/// More than [`super::MAX_POINTS`] points (8^depth).
pub fn sierpinski_carpet(depth: u32) -> Result<TestFractal<DVec2>, FractalError> {
    let maps = grid_maps(3, 2, |i| i != [1, 1]);
    deterministic("Sierpinski carpet", maps, 1.0 / 3.0, centre(2), depth)
}

/// The Menger sponge: D = ln 20/ln 3 = 2.72683.
///
/// # Errors
/// More than [`super::MAX_POINTS`] points (20^depth).
pub fn menger_sponge(depth: u32) -> Result<TestFractal<DVec3>, FractalError> {
    let maps = grid_maps(3, 3, |i| i.iter().filter(|&&k| k == 1).count() <= 1);
    deterministic("Menger sponge", maps, 1.0 / 3.0, centre(3), depth)
}

/// The Koch curve on the unit segment, as the midpoints of its 4^depth segments:
/// D = ln 4/ln 3 = 1.26186.
///
/// # Errors
/// More than [`super::MAX_POINTS`] points (4^depth).
pub fn koch_curve(depth: u32) -> Result<TestFractal<DVec2>, FractalError> {
    let third = 1.0 / 3.0;
    let turn = core::f64::consts::FRAC_PI_3;
    let tilted = |angle: f64, shift: DVec2| Similarity {
        ratio: third,
        rotation: Rotation::about_z(angle),
        shift,
    };
    let maps = vec![
        Similarity::scale_shift(third, DVec2::ZERO),
        tilted(turn, DVec2::new(third, 0.0)),
        tilted(-turn, DVec2::new(0.5, 3f64.sqrt() / 6.0)),
        Similarity::scale_shift(third, DVec2::new(2.0 * third, 0.0)),
    ];
    deterministic("Koch curve", maps, third, DVec2::new(0.5, 0.0), depth)
}

/// A straight segment of unit length along x, 2^depth evenly spaced points: D = 1.
///
/// # Errors
/// More than [`super::MAX_POINTS`] points.
pub fn line<V: Vector>(depth: u32) -> Result<TestFractal<V>, FractalError> {
    deterministic("line", grid_maps(2, 1, |_| true), 0.5, centre(1), depth)
}

/// A filled unit square in the xy plane, a 2^depth × 2^depth lattice in Z order: D = 2.
///
/// # Errors
/// More than [`super::MAX_POINTS`] points.
pub fn filled_square<V: Vector>(depth: u32) -> Result<TestFractal<V>, FractalError> {
    deterministic(
        "filled square",
        grid_maps(2, 2, |_| true),
        0.5,
        centre(2),
        depth,
    )
}

/// A filled unit cube, a 2^depth-per-side lattice in Z order: D = 3.
///
/// # Errors
/// More than [`super::MAX_POINTS`] points.
pub fn filled_cube(depth: u32) -> Result<TestFractal<DVec3>, FractalError> {
    deterministic(
        "filled cube",
        grid_maps(2, 3, |_| true),
        0.5,
        centre(3),
        depth,
    )
}

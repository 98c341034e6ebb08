//! The cell grid of the pair search, sized so that no particle far from the others can blow
//! it up.
//!
//! granular-core's [`CellGrid`] keeps positions outside its box in the edge cells and its
//! queries stay exact for them, so the box need not hold every particle: it only decides the
//! cost. The box spans the particles (the domain on periodic axes); when cells of the search
//! reach over it would exceed the budget of a few cells per particle — a handful of
//! particles flying off, say — it shrinks to the bulk between the 1/32 and 31/32 quantiles
//! on each free axis, and if that is still too many cells the cells grow (as granular-soft's
//! guard does) until the budget holds. Memory is then O(N) whatever the scene.

use granular_core::{CellGrid, Vector};
use granular_scene::boundary::Boundaries;

use crate::error::ContactError;

/// Cells per particle the grid may allocate.
const CELLS_PER_PARTICLE: usize = 4;

/// A grid for pairs closer than `reach` among `positions` in `boundaries`.
///
/// # Errors
/// A periodic axis shorter than 2 × `reach`: a pair could then meet through two images, and
/// the minimum image the grid returns would miss one.
pub(crate) fn pair_grid<V: Vector>(
    positions: &[V],
    reach: f64,
    boundaries: &Boundaries<V>,
) -> Result<CellGrid<V>, ContactError> {
    let periodic = if boundaries.any_periodic() {
        boundaries.periodic
    } else {
        [false; 3]
    };
    let (mut lo, mut hi) = bounding_box(positions);
    if let (Some((dlo, dhi)), true) = (boundaries.domain, boundaries.any_periodic()) {
        for axis in (0..V::DIM).filter(|&a| periodic[a]) {
            let length = dhi.get(axis) - dlo.get(axis);
            if length < 2.0 * reach {
                return Err(ContactError::PeriodicBoxTooSmall {
                    axis,
                    length,
                    reach,
                });
            }
            (lo[axis], hi[axis]) = (dlo.get(axis), dhi.get(axis));
        }
    }
    let budget = (CELLS_PER_PARTICLE * positions.len()).max(64) as f64;
    // Free axes are padded by the reach; periodic ones span the domain exactly.
    let pad = |lo: [f64; 3], hi: [f64; 3]| {
        let pad = |a: usize| if periodic[a] { 0.0 } else { reach };
        (
            V::from_fn(|a| lo[a] - pad(a)),
            V::from_fn(|a| hi[a] + pad(a)),
        )
    };
    let (mut lo_p, mut hi_p) = pad(lo, hi);
    if cells(lo_p, hi_p, reach) > budget {
        bulk_box(positions, periodic, &mut lo, &mut hi);
        (lo_p, hi_p) = pad(lo, hi);
    }
    let mut side = reach;
    while cells(lo_p, hi_p, side) > budget {
        side *= 1.25;
    }
    let mut grid = CellGrid::new(lo_p, hi_p, side, &periodic[..V::DIM])?;
    grid.rebuild(positions);
    Ok(grid)
}

/// Cells of side ≥ `side` over [lo, hi] (as f64: the product may exceed any integer).
fn cells<V: Vector>(lo: V, hi: V, side: f64) -> f64 {
    (0..V::DIM)
        .map(|a| ((hi.get(a) - lo.get(a)) / side).floor().max(1.0))
        .product()
}

/// Per-axis bounds of the positions (zeros beyond `V::DIM`).
fn bounding_box<V: Vector>(positions: &[V]) -> ([f64; 3], [f64; 3]) {
    let mut lo = [0.0; 3];
    let mut hi = [0.0; 3];
    for a in 0..V::DIM {
        (lo[a], hi[a]) = positions
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
                (l.min(p.get(a)), h.max(p.get(a)))
            });
        if lo[a] > hi[a] {
            (lo[a], hi[a]) = (0.0, 0.0);
        }
    }
    (lo, hi)
}

/// Narrows [lo, hi] on each free axis to the 1/32 and 31/32 quantiles of the positions.
fn bulk_box<V: Vector>(positions: &[V], periodic: [bool; 3], lo: &mut [f64; 3], hi: &mut [f64; 3]) {
    let n = positions.len();
    let k = n / 32;
    let mut x: Vec<f64> = Vec::with_capacity(n);
    for axis in (0..V::DIM).filter(|&a| !periodic[a]) {
        x.clear();
        x.extend(positions.iter().map(|p| p.get(axis)));
        lo[axis] = *x.select_nth_unstable_by(k, f64::total_cmp).1;
        hi[axis] = *x.select_nth_unstable_by(n - 1 - k, f64::total_cmp).1;
    }
}

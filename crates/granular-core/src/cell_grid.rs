//! A uniform cell grid for neighbour search, with optional periodic wrap per axis.
//!
//! Items are indices into a caller-owned slice of positions, kept in per-cell linked lists
//! (`head` per cell, `next` per item), so both a full rebuild (O(N + cells)) and a single
//! insertion (O(1), as a growing aggregate needs) are cheap.

use crate::error::ParameterError;
use crate::vector::Vector;

const EMPTY: u32 = u32::MAX;

/// Largest number of cells a grid may allocate (each costs 4 bytes).
pub const MAX_CELLS: usize = 1 << 28;

/// Uniform grid of cells of side at least a requested length over a box `[lo, hi)`.
///
/// On a periodic axis positions wrap into the box and separations are minimum images, which
/// are unique for query radii up to half the box length. On a non-periodic axis, positions
/// outside the box are kept in the edge cells, so queries stay exact for them too.
///
/// ```
/// use granular_core::CellGrid;
/// use glam::DVec2;
/// let positions = vec![DVec2::new(0.1, 0.1), DVec2::new(0.9, 0.1), DVec2::new(0.5, 0.5)];
/// let mut grid = CellGrid::new(DVec2::ZERO, DVec2::ONE, 0.25, [true, false]).unwrap();
/// grid.rebuild(&positions);
/// let mut near = Vec::new();
/// // Through the periodic x axis, 0.9 is 0.2 away from 0.1.
/// grid.for_each_within(DVec2::new(0.05, 0.1), 0.2, &positions, |j, _, _| near.push(j));
/// near.sort();
/// assert_eq!(near, vec![0, 1]);
/// ```
#[derive(Debug, Clone)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct CellGrid<V: Vector> {
    lo: V,
    extent: V,
    side: V,
    inv_side: V,
    dims: [usize; 3],
    periodic: [bool; 3],
    head: Vec<u32>,
    next: Vec<u32>,
    len: usize,
}

impl<V: Vector> CellGrid<V> {
    /// A grid over `[lo, hi)` whose cells have side ≥ `min_side` on every axis.
    ///
    /// # Errors
    /// Non-finite bounds, `hi ≤ lo` on an axis, `min_side ≤ 0`, or more than [`MAX_CELLS`]
    /// cells.
    pub fn new(
        lo: V,
        hi: V,
        min_side: f64,
        periodic: impl AsRef<[bool]>,
    ) -> Result<Self, ParameterError> {
        let min_side = crate::params::positive("cell side", min_side)?;
        if !lo.is_finite() || !hi.is_finite() {
            return Err(ParameterError::Inconsistent {
                what: format!("grid bounds must be finite, got {lo:?} .. {hi:?}"),
            });
        }
        let extent = hi - lo;
        if extent.min_element() <= 0.0 {
            return Err(ParameterError::Inconsistent {
                what: format!("grid upper corner {hi:?} must exceed lower corner {lo:?}"),
            });
        }
        let flags = periodic.as_ref();
        let mut periodic = [false; 3];
        let mut dims = [1usize; 3];
        let mut total = 1usize;
        for a in 0..V::DIM {
            periodic[a] = flags.get(a).copied().unwrap_or(false);
            let n = (extent.get(a) / min_side)
                .floor()
                .clamp(1.0, MAX_CELLS as f64) as usize;
            dims[a] = n;
            total = total.saturating_mul(n);
        }
        if total > MAX_CELLS {
            return Err(ParameterError::Inconsistent {
                what: format!(
                    "a grid of cell side {min_side} over {extent:?} needs {total} cells, more than {MAX_CELLS}"
                ),
            });
        }
        let side = V::from_fn(|a| extent.get(a) / dims[a] as f64);
        let inv_side = V::from_fn(|a| dims[a] as f64 / extent.get(a));
        Ok(Self {
            lo,
            extent,
            side,
            inv_side,
            dims,
            periodic,
            head: vec![EMPTY; total],
            next: Vec::new(),
            len: 0,
        })
    }

    /// Number of cells along each axis (1 on axes beyond `V::DIM`).
    #[must_use]
    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }

    /// Side of a cell along each axis.
    #[must_use]
    pub fn cell_side(&self) -> V {
        self.side
    }

    /// Number of items in the grid.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// True if the grid holds no item.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Separation `a − b`, as a minimum image on periodic axes.
    #[inline]
    #[must_use]
    pub fn separation(&self, a: V, b: V) -> V {
        let mut d = a - b;
        for axis in 0..V::DIM {
            if self.periodic[axis] {
                let l = self.extent.get(axis);
                d.set(axis, d.get(axis) - l * (d.get(axis) / l).round());
            }
        }
        d
    }

    #[inline]
    fn axis_cell(&self, axis: usize, x: f64) -> isize {
        ((x - self.lo.get(axis)) * self.inv_side.get(axis)).floor() as isize
    }

    #[inline]
    fn wrap(&self, axis: usize, c: isize) -> usize {
        let n = self.dims[axis] as isize;
        if self.periodic[axis] {
            c.rem_euclid(n) as usize
        } else {
            c.clamp(0, n - 1) as usize
        }
    }

    #[inline]
    fn linear(&self, c: [usize; 3]) -> usize {
        c[0] + self.dims[0] * (c[1] + self.dims[1] * c[2])
    }

    /// Linear index of the cell holding `p`.
    #[inline]
    #[must_use]
    pub fn cell_of(&self, p: V) -> usize {
        let mut c = [0usize; 3];
        for (axis, slot) in c.iter_mut().enumerate().take(V::DIM) {
            *slot = self.wrap(axis, self.axis_cell(axis, p.get(axis)));
        }
        self.linear(c)
    }

    /// Removes every item.
    pub fn clear(&mut self) {
        self.head.fill(EMPTY);
        self.next.clear();
        self.len = 0;
    }

    /// Clears the grid and inserts `positions[i]` as item `i` for every `i`.
    pub fn rebuild(&mut self, positions: &[V]) {
        self.clear();
        self.next.resize(positions.len(), EMPTY);
        for (i, &p) in positions.iter().enumerate() {
            self.link(i, p);
        }
        self.len = positions.len();
    }

    /// Inserts item `index` at `position`. Each index may be inserted once between clears.
    pub fn insert(&mut self, index: usize, position: V) {
        if self.next.len() <= index {
            self.next.resize(index + 1, EMPTY);
        }
        self.link(index, position);
        self.len += 1;
    }

    #[inline]
    fn link(&mut self, index: usize, position: V) {
        debug_assert!(
            index < EMPTY as usize,
            "cell grid holds at most 2^32 - 1 items"
        );
        let cell = self.cell_of(position);
        self.next[index] = self.head[cell];
        self.head[cell] = index as u32;
    }

    /// Items in one cell (by linear index).
    #[inline]
    pub fn cell_items(&self, cell: usize) -> impl Iterator<Item = usize> + '_ {
        let mut k = self.head[cell];
        core::iter::from_fn(move || {
            (k != EMPTY).then(|| {
                let i = k as usize;
                k = self.next[i];
                i
            })
        })
    }

    /// Per-axis inclusive cell ranges covering `[p − r, p + r]`; a periodic axis whose range
    /// would wrap onto itself is covered once, whole.
    fn ranges(&self, p: V, r: f64) -> [(isize, isize); 3] {
        let mut out = [(0isize, 0isize); 3];
        for (axis, range) in out.iter_mut().enumerate().take(V::DIM) {
            let n = self.dims[axis] as isize;
            let lo = self.axis_cell(axis, p.get(axis) - r);
            let hi = self.axis_cell(axis, p.get(axis) + r);
            *range = if self.periodic[axis] {
                if hi - lo + 1 >= n {
                    (0, n - 1)
                } else {
                    (lo, hi)
                }
            } else {
                (lo.clamp(0, n - 1), hi.clamp(0, n - 1))
            };
        }
        out
    }

    /// Calls `f(j, d, d²)` for every item `j` with `|positions[j] − p| ≤ r`, where
    /// `d = positions[j] − p` (a minimum image on periodic axes).
    pub fn for_each_within(&self, p: V, r: f64, positions: &[V], mut f: impl FnMut(usize, V, f64)) {
        let r2 = r * r;
        let [rx, ry, rz] = self.ranges(p, r);
        for cz in rz.0..=rz.1 {
            for cy in ry.0..=ry.1 {
                for cx in rx.0..=rx.1 {
                    let cell = self.linear([self.wrap(0, cx), self.wrap(1, cy), self.wrap(2, cz)]);
                    for j in self.cell_items(cell) {
                        let d = self.separation(positions[j], p);
                        let d2 = d.length_squared();
                        if d2 <= r2 {
                            f(j, d, d2);
                        }
                    }
                }
            }
        }
    }

    /// Calls `f(i, j, d, d²)` once for every unordered pair `i < j` of items with
    /// `|positions[i] − positions[j]| ≤ r`, where `d = positions[i] − positions[j]`.
    ///
    /// Visits each pair of neighbouring cells once when `r` does not exceed the cell side;
    /// for a larger `r` it falls back to one ball query per item, still exact.
    pub fn for_each_pair_within(
        &self,
        r: f64,
        positions: &[V],
        mut f: impl FnMut(usize, usize, V, f64),
    ) {
        let r2 = r * r;
        if r > self.side.min_element() {
            for (i, &p) in positions.iter().enumerate().take(self.next.len()) {
                self.for_each_within(p, r, positions, |j, d, d2| {
                    if j > i {
                        f(i, j, -d, d2);
                    }
                });
            }
            return;
        }
        let mut stencil = [0usize; 27];
        for cz in 0..self.dims[2] {
            for cy in 0..self.dims[1] {
                for cx in 0..self.dims[0] {
                    let c = [cx, cy, cz];
                    let here = self.linear(c);
                    if self.head[here] == EMPTY {
                        continue;
                    }
                    let count = self.upper_neighbours(c, &mut stencil);
                    for i in self.cell_items(here) {
                        let pi = positions[i];
                        for &cell in &stencil[..count] {
                            for j in self.cell_items(cell) {
                                if cell == here && j <= i {
                                    continue;
                                }
                                let d = self.separation(pi, positions[j]);
                                let d2 = d.length_squared();
                                if d2 <= r2 {
                                    if i < j {
                                        f(i, j, d, d2);
                                    } else {
                                        f(j, i, -d, d2);
                                    }
                                }
                            }
                        }
                    }
                }
            }
        }
    }

    /// Distinct neighbour cells of `c` (itself included) whose linear index is ≥ its own;
    /// returns how many were written.
    fn upper_neighbours(&self, c: [usize; 3], out: &mut [usize; 27]) -> usize {
        let here = self.linear(c);
        let mut count = 0;
        let span = |axis: usize| if axis < V::DIM { -1isize..=1 } else { 0..=0 };
        for dz in span(2) {
            for dy in span(1) {
                for dx in span(0) {
                    let mut n = [0usize; 3];
                    let mut inside = true;
                    for (axis, d) in [dx, dy, dz].into_iter().enumerate().take(V::DIM) {
                        let k = c[axis] as isize + d;
                        let nk = self.dims[axis] as isize;
                        if !self.periodic[axis] && !(0..nk).contains(&k) {
                            inside = false;
                        }
                        n[axis] = k.rem_euclid(nk) as usize;
                    }
                    if !inside {
                        continue;
                    }
                    let cell = self.linear(n);
                    if cell >= here && !out[..count].contains(&cell) {
                        out[count] = cell;
                        count += 1;
                    }
                }
            }
        }
        count
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DVec2, DVec3};
    use proptest::prelude::*;

    fn brute_pairs<V: Vector>(grid: &CellGrid<V>, pos: &[V], r: f64) -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        for i in 0..pos.len() {
            for j in i + 1..pos.len() {
                if grid.separation(pos[i], pos[j]).length_squared() <= r * r {
                    out.push((i, j));
                }
            }
        }
        out
    }

    fn grid_pairs<V: Vector>(grid: &CellGrid<V>, pos: &[V], r: f64) -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        grid.for_each_pair_within(r, pos, |i, j, d, d2| {
            assert!(i < j);
            assert!((d.length_squared() - d2).abs() <= 1e-12 * (1.0 + d2));
            out.push((i, j));
        });
        out.sort_unstable();
        let before = out.len();
        out.dedup();
        assert_eq!(before, out.len(), "a pair was reported twice");
        out
    }

    fn points2(n: usize) -> impl Strategy<Value = Vec<DVec2>> {
        prop::collection::vec((-0.5f64..10.5, -0.5f64..6.5), 0..n)
            .prop_map(|v| v.into_iter().map(|(x, y)| DVec2::new(x, y)).collect())
    }

    fn points3(n: usize) -> impl Strategy<Value = Vec<DVec3>> {
        prop::collection::vec((0.0f64..5.0, 0.0f64..4.0, 0.0f64..3.0), 0..n)
            .prop_map(|v| v.into_iter().map(|(x, y, z)| DVec3::new(x, y, z)).collect())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        #[test]
        fn pairs_2d_match_brute_force(
            pos in points2(120), r in 0.05f64..2.9, side in 0.3f64..3.0,
            px in any::<bool>(), py in any::<bool>(),
        ) {
            let mut grid = CellGrid::new(DVec2::ZERO, DVec2::new(10.0, 6.0), side, [px, py]).unwrap();
            grid.rebuild(&pos);
            prop_assert_eq!(grid_pairs(&grid, &pos, r), brute_pairs(&grid, &pos, r));
        }

        #[test]
        fn pairs_3d_match_brute_force(
            pos in points3(120), r in 0.05f64..1.4, side in 0.3f64..2.0,
            px in any::<bool>(), py in any::<bool>(), pz in any::<bool>(),
        ) {
            let mut grid = CellGrid::new(DVec3::ZERO, DVec3::new(5.0, 4.0, 3.0), side, [px, py, pz]).unwrap();
            grid.rebuild(&pos);
            prop_assert_eq!(grid_pairs(&grid, &pos, r), brute_pairs(&grid, &pos, r));
        }

        #[test]
        fn ball_query_matches_brute_force(
            pos in points2(100), q in (-1.0f64..11.0, -1.0f64..7.0), r in 0.0f64..4.0,
            side in 0.2f64..3.0, px in any::<bool>(), py in any::<bool>(),
        ) {
            let p = DVec2::new(q.0, q.1);
            let mut grid = CellGrid::new(DVec2::ZERO, DVec2::new(10.0, 6.0), side, [px, py]).unwrap();
            for (i, &x) in pos.iter().enumerate() {
                grid.insert(i, x);
            }
            let mut found = Vec::new();
            grid.for_each_within(p, r, &pos, |j, _, _| found.push(j));
            found.sort_unstable();
            let expected: Vec<usize> = (0..pos.len())
                .filter(|&j| grid.separation(pos[j], p).length_squared() <= r * r)
                .collect();
            prop_assert_eq!(found, expected);
        }
    }

    #[test]
    fn rejects_bad_geometry() {
        assert!(CellGrid::new(DVec2::ZERO, DVec2::new(1.0, 0.0), 0.1, [false; 2]).is_err());
        assert!(CellGrid::new(DVec2::ZERO, DVec2::ONE, 0.0, [false; 2]).is_err());
        assert!(CellGrid::new(DVec2::ZERO, DVec2::splat(f64::NAN), 0.1, [false; 2]).is_err());
        assert!(CellGrid::new(DVec3::ZERO, DVec3::splat(1e6), 1e-3, [false; 3]).is_err());
    }
}

//! The cell list of the event-driven engine: a uniform grid of cells at least one diameter
//! wide, each holding the indices of its particles in a small array, so a particle moves
//! between cells in O(1) at its cell-crossing event and every neighbour of a particle lies
//! in its own or an adjacent cell.
//!
//! The shared `granular_core::CellGrid` is rebuilt wholesale; an event-driven code moves
//! one particle at a time, hence this small structure of its own. Arrays in place rather
//! than linked lists: a cell's members are read with one load and the loads of the
//! neighbours' states overlap instead of waiting on one another.

use granular_core::Vector;

/// Members a cell holds in place; at η = 0.3 a cell of one diameter holds 0.6 on average
/// and more than 3 in well under 1 % of cases. Three keep a cell at 16 bytes, so the row of
/// three cells a scan reads mostly lies in one cache line (with seven, 32-byte cells,
/// always two: the scans of a 32 000-sphere gas then missed L2 a quarter more often).
const INLINE: usize = 3;

/// A power of two above the most in-place members a gather packs (27 full cells): write
/// positions masked with `SLOTS − 1` are unchanged, and the compiler sees that a row's
/// copy at a masked position stays inside [`ROOM`] without a bounds check.
const SLOTS: usize = 128;
const _: () = assert!(27 * INLINE < SLOTS);

/// Words in [`Near`]'s member array: any write position below [`SLOTS`] plus a row of
/// three whole-cell copies.
const ROOM: usize = SLOTS + 3 * INLINE + 1;

/// One cell: the first [`INLINE`] members, then the member count. The count comes last so
/// that the cell is copied into a gather as one 16-byte word: the members land in place
/// and the count after them, where the next cell's copy overwrites it.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C, align(16))]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
struct Cell {
    items: [u32; INLINE],
    len: u32,
}

impl Cell {
    /// The whole cell, members then count, as one value (a single 16-byte load).
    #[inline(always)]
    fn words(&self) -> [u32; INLINE + 1] {
        let mut w = [self.len; INLINE + 1];
        w[..INLINE].copy_from_slice(&self.items);
        w
    }
}

/// Cells around a cell as rows along x: the index offset of each row's first cell, and
/// the cells in a row (3, or 1 for a layer across x), so a gather walks a row of adjacent
/// cells with one bounds check.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
struct Rows {
    starts: Vec<isize>,
    width: usize,
}

/// Where a particle is: its cell coordinates (authoritative: set at crossings, never
/// recomputed from a position, so roundoff cannot put a particle in two minds), and a label
/// its owner gives it — the engine keeps the user's index of the particle there, read with
/// the coordinates at the particle's every event instead of from an array of its own.
///
/// The owner stores the places (the engine in each particle's agenda record, which every
/// event reads anyway) and hands them to the list's methods.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C, align(16))]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct Place {
    pub cell: [i32; 3],
    pub label: u32,
}

/// A uniform grid over `[lo, lo + n·side)`; on non-periodic axes the first and last cells
/// extend to ∓∞, so a particle outside the region still has a cell.
#[derive(Debug, Clone)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub(crate) struct CellList<V: Vector> {
    pub lo: V,
    pub side: V,
    pub dims: [i32; 3],
    pub periodic: [bool; 3],
    /// Up to [`INLINE`] members of each cell, stored in place (a quarter of a cache line per cell).
    cells: Vec<Cell>,
    /// Members beyond [`INLINE`], per cell (empty unless a cell overflows).
    spill: Vec<Vec<u32>>,
    /// The rows of the 3^d cells around an interior cell.
    stencil: Rows,
    /// The rows of the layer of 3^(d−1) cells at ∓1 (`[axis][0]`) and ±1 (`[axis][1]`)
    /// along each axis of an interior cell.
    layers: [[Rows; 2]; 3],
}

/// The rows of cells around a cell of a grid of `dims` cells: all 3^d of them, or only
/// those at `dir` along `axis` for `layer = Some((axis, dir))`.
fn stencil<V: Vector>(dims: [i32; 3], layer: Option<(usize, i32)>) -> Rows {
    let span = |a: usize| -> core::ops::RangeInclusive<i32> {
        match layer {
            _ if a >= V::DIM => 0..=0,
            Some((axis, dir)) if axis == a => dir..=dir,
            _ => -1..=1,
        }
    };
    let xs = span(0);
    let mut starts = Vec::new();
    for z in span(2) {
        for y in span(1) {
            starts.push((xs.start() + dims[0] * (y + dims[1] * z)) as isize);
        }
    }
    Rows {
        starts,
        width: xs.count(),
    }
}

impl<V: Vector> CellList<V> {
    /// Cells of side ≥ `min_side` over `[lo, hi)`, at most about `max_cells` of them.
    pub fn new(lo: V, hi: V, min_side: f64, periodic: [bool; 3], max_cells: usize) -> Self {
        let span = hi - lo;
        let mut side = min_side;
        let dims = loop {
            let mut dims = [1i32; 3];
            let mut total = 1usize;
            for (a, d) in dims.iter_mut().enumerate().take(V::DIM) {
                *d = ((span.get(a) / side).floor() as i32).clamp(1, 1 << 20);
                total = total.saturating_mul(*d as usize);
            }
            if total <= max_cells.max(1) {
                break dims;
            }
            side *= 1.25;
        };
        let side = V::from_fn(|a| span.get(a) / f64::from(dims[a]));
        let total = dims.iter().map(|&d| d as usize).product();
        Self {
            lo,
            side,
            dims,
            periodic,
            cells: vec![Cell::default(); total],
            spill: Vec::new(),
            stencil: stencil::<V>(dims, None),
            layers: core::array::from_fn(|a| [-1, 1].map(|dir| stencil::<V>(dims, Some((a, dir))))),
        }
    }

    /// Index of cell `c` if all its neighbours lie inside the grid without wrapping, so
    /// the fixed [`Self::stencil`] rows reach them.
    #[inline]
    fn interior(&self, c: [i32; 3]) -> Option<usize> {
        (0..V::DIM)
            .all(|a| c[a] >= 1 && c[a] <= self.dims[a] - 2)
            .then(|| self.index(c))
    }

    /// Coordinates of the cell holding `p` (clamped into the grid).
    pub fn coords_of(&self, p: V) -> [i32; 3] {
        let mut c = [0i32; 3];
        for (a, slot) in c.iter_mut().enumerate().take(V::DIM) {
            let k = ((p.get(a) - self.lo.get(a)) / self.side.get(a)).floor();
            *slot = (k.max(0.0) as i32).min(self.dims[a] - 1);
        }
        c
    }

    #[inline]
    pub fn index(&self, c: [i32; 3]) -> usize {
        (c[0] + self.dims[0] * (c[1] + self.dims[1] * c[2])) as usize
    }

    /// Inserts particles `0..positions.len()` at their positions and returns their places,
    /// each labelled with its index.
    pub fn fill(&mut self, positions: &[V]) -> Vec<Place> {
        let places: Vec<Place> = positions
            .iter()
            .enumerate()
            .map(|(i, &p)| Place {
                cell: self.coords_of(p),
                label: i as u32,
            })
            .collect();
        for (i, place) in places.iter().enumerate() {
            self.insert(self.index(place.cell), i as u32);
        }
        places
    }

    fn insert(&mut self, cell: usize, i: u32) {
        let total = self.cells.len();
        let c = &mut self.cells[cell];
        let len = c.len as usize;
        if len < INLINE {
            c.items[len] = i;
        } else {
            if self.spill.is_empty() {
                self.spill = vec![Vec::new(); total];
            }
            self.spill[cell].push(i);
        }
        c.len += 1;
    }

    fn remove(&mut self, cell: usize, i: u32) {
        let len = self.cells[cell].len as usize;
        let last = if len > INLINE {
            self.spill[cell].pop().unwrap_or(i)
        } else {
            self.cells[cell].items[len - 1]
        };
        self.cells[cell].len -= 1;
        if last == i {
            return;
        }
        let c = &mut self.cells[cell];
        if let Some(k) = c.items[..len.min(INLINE)].iter().position(|&j| j == i) {
            c.items[k] = last;
        } else if let Some(k) = self.spill[cell].iter().position(|&j| j == i) {
            self.spill[cell][k] = last;
        }
    }

    /// Moves particle `i`, at `place`, one cell along `axis` in direction `dir` (±1).
    /// Returns the shift (−L, 0 or +L along `axis`) to add to its position when it crossed
    /// a periodic boundary.
    pub fn step(&mut self, i: usize, place: &mut Place, axis: usize, dir: i32) -> f64 {
        let old = self.index(place.cell);
        self.remove(old, i as u32);
        let mut k = place.cell[axis] + dir;
        let mut shift = 0.0;
        let length = self.side.get(axis) * f64::from(self.dims[axis]);
        if k < 0 {
            k += self.dims[axis];
            shift = length;
        } else if k >= self.dims[axis] {
            k -= self.dims[axis];
            shift = -length;
        }
        place.cell[axis] = k;
        let new = self.index(place.cell);
        self.insert(new, i as u32);
        shift
    }

    /// Moves particle `i`, at `place`, to the cell holding position `p` (a jump, not a
    /// step: a particle crossing a sliding boundary lands anywhere along the flow).
    pub fn relocate(&mut self, i: usize, place: &mut Place, p: V) {
        let old = self.index(place.cell);
        self.remove(old, i as u32);
        place.cell = self.coords_of(p);
        let new = self.index(place.cell);
        self.insert(new, i as u32);
    }

    /// The particles cell by cell, cells in row-major order (x fastest), members in their
    /// order within a cell: `order[new] = old`, the permutation that numbers the particles
    /// in cell order. O(N + cells), no sort.
    pub fn cell_order(&self) -> Vec<u32> {
        let mut order = Vec::new();
        for (c, cell) in self.cells.iter().enumerate() {
            let len = cell.len as usize;
            order.extend_from_slice(&cell.items[..len.min(INLINE)]);
            if len > INLINE {
                order.extend_from_slice(&self.spill[c]);
            }
        }
        order
    }

    /// Follows a renumbering of the particles, `new_index[old] = new`: members are renamed
    /// in place (the places move with their owner's records).
    pub fn renumber(&mut self, new_index: &[u32]) {
        for cell in &mut self.cells {
            let len = (cell.len as usize).min(INLINE);
            for i in &mut cell.items[..len] {
                *i = new_index[*i as usize];
            }
        }
        for i in self.spill.iter_mut().flatten() {
            *i = new_index[*i as usize];
        }
    }

    /// Lower and upper face along `axis` of the cell at `place`; ∓∞ for the outer faces of
    /// the first and last cell of a non-periodic axis.
    #[inline]
    pub fn faces(&self, place: &Place, axis: usize) -> (f64, f64) {
        let k = place.cell[axis];
        let s = self.side.get(axis);
        let lo = self.lo.get(axis) + f64::from(k) * s;
        let hi = lo + s;
        if self.periodic[axis] {
            (lo, hi)
        } else {
            (
                if k == 0 { f64::NEG_INFINITY } else { lo },
                if k == self.dims[axis] - 1 {
                    f64::INFINITY
                } else {
                    hi
                },
            )
        }
    }

    /// Calls `f(j)` for every particle j ≠ i in the cells adjacent to i's `place` (each
    /// once).
    #[inline]
    pub fn for_each_neighbour(&self, i: usize, place: &Place, mut f: impl FnMut(usize)) {
        let mut near = Near::new();
        self.gather(place.cell, None, &mut near);
        for &j in near.members() {
            if j as usize != i {
                f(j as usize);
            }
        }
    }

    /// The layer of cells along `axis` that became adjacent when a particle at `place`
    /// stepped in direction `dir`; `None` beyond the edge of a non-periodic axis.
    #[inline]
    pub fn new_layer(&self, place: &Place, axis: usize, dir: i32) -> Option<i32> {
        let d = self.dims[axis];
        let layer = place.cell[axis] + dir;
        if self.periodic[axis] {
            Some(layer.rem_euclid(d))
        } else {
            (0..d).contains(&layer).then_some(layer)
        }
    }

    /// Whether the layers of cells along `axis` are distinct from one step to the next (a
    /// periodic axis needs four cells).
    #[inline]
    pub fn layers_distinct(&self, axis: usize) -> bool {
        !(self.periodic[axis] && self.dims[axis] < 4)
    }

    /// Collects the members of the cells adjacent to cell `c` (its own included, so a
    /// particle there is among them), or — with `only = Some((axis, layer))` — of the adjacent cells in
    /// layer `layer` along `axis`, into `near`. Returns true if the stencil wrapped around a
    /// periodic edge (the members then need the minimum image).
    ///
    /// Each cell is copied whole (one fixed-size copy, no branch on its length) and the
    /// write position advances by its length; an interior cell's stencil is walked row by
    /// row.
    #[inline]
    pub fn gather(&self, c: [i32; 3], only: Option<(usize, i32)>, near: &mut Near) -> bool {
        near.spill.clear();
        if let Some(base) = self.interior(c) {
            // The common case: fixed rows, no wrap-around, no clipping.
            let rows = match only {
                None => &self.stencil,
                Some((axis, layer)) => &self.layers[axis][usize::from(layer > c[axis])],
            };
            let (items, spill) = (&mut *near.items, &mut near.spill);
            let mut k = 0;
            if rows.width == 3 {
                for &o in &rows.starts {
                    k = self.append::<3>(base.wrapping_add_signed(o), k, items, spill);
                }
            } else {
                for &o in &rows.starts {
                    k = self.append::<1>(base.wrapping_add_signed(o), k, items, spill);
                }
            }
            near.len = k;
            return false;
        }
        let mut ranges = [[0i32; 3]; 3];
        let mut counts = [1usize; 3];
        let mut wraps = false;
        for a in 0..V::DIM {
            let d = self.dims[a];
            let (r, n) = match (d, self.periodic[a]) {
                _ if only.is_some_and(|(axis, _)| axis == a) => {
                    let layer = only.map_or(0, |o| o.1);
                    wraps |= self.periodic[a] && (layer - c[a]).abs() > 1;
                    ([layer, 0, 0], 1)
                }
                (1, _) => ([c[a], 0, 0], 1),
                (2, true) => {
                    wraps = true;
                    ([0, 1, 0], 2)
                }
                (_, true) => {
                    // Neighbouring layers with wrap-around, without a division.
                    let below = if c[a] == 0 { d - 1 } else { c[a] - 1 };
                    let above = if c[a] == d - 1 { 0 } else { c[a] + 1 };
                    wraps |= c[a] == 0 || c[a] == d - 1;
                    ([below, c[a], above], 3)
                }
                (_, false) => {
                    let lo = (c[a] - 1).max(0);
                    let hi = (c[a] + 1).min(d - 1);
                    ([lo, lo + 1, lo + 2], (hi - lo + 1) as usize)
                }
            };
            ranges[a] = r;
            counts[a] = n;
        }
        let (items, spill) = (&mut *near.items, &mut near.spill);
        let mut k = 0;
        let xs = &ranges[0][..counts[0]];
        // Three adjacent cells along x (no wrap there): one row, as in the interior.
        let row_of_three = counts[0] == 3 && xs[2] == xs[0] + 2;
        for &z in &ranges[2][..counts[2]] {
            for &y in &ranges[1][..counts[1]] {
                let row = self.dims[0] * (y + self.dims[1] * z);
                if row_of_three {
                    k = self.append::<3>((row + xs[0]) as usize, k, items, spill);
                } else {
                    for &x in xs {
                        k = self.append::<1>((row + x) as usize, k, items, spill);
                    }
                }
            }
        }
        near.len = k;
        wraps
    }

    /// Appends the members of the `W` adjacent cells from `first` on to `items` at
    /// position `k` and returns the next position. Each cell is copied whole (one 16-byte
    /// copy, no branch on its length; its count and unused slots land beyond the new
    /// position, where the next copy overwrites them); the members a crowded cell spilled
    /// go to `spill`. One bounds check per row (of the cells), none for the output.
    #[inline(always)]
    fn append<const W: usize>(
        &self,
        first: usize,
        k: usize,
        items: &mut [u32; ROOM],
        spill: &mut Vec<u32>,
    ) -> usize {
        debug_assert!(k < SLOTS && W <= 3);
        let row = &self.cells[first..first + W];
        let out = &mut items[k & (SLOTS - 1)..][..W * INLINE + 1];
        let mut n = 0;
        for (c, cell) in row.iter().enumerate() {
            out[n..n + INLINE + 1].copy_from_slice(&cell.words());
            let len = cell.len as usize;
            if len <= INLINE {
                n += len;
            } else {
                self.append_spilled(first + c, spill);
                n += INLINE;
            }
        }
        k + n
    }

    /// The members `cell` holds beyond its in-place ones, appended to `spill`; out of line,
    /// so the rare case does not take registers from the gather.
    #[cold]
    #[inline(never)]
    fn append_spilled(&self, cell: usize, spill: &mut Vec<u32>) {
        spill.extend_from_slice(&self.spill[cell]);
    }
}

/// The members of a stencil of at most 27 cells, gathered for a neighbour scan.
#[derive(Debug, Clone)]
pub(crate) struct Near {
    /// In-place members of the cells, packed; only `..len` is meaningful.
    items: Box<[u32; ROOM]>,
    len: usize,
    /// Members beyond the in-place ones of crowded cells.
    spill: Vec<u32>,
    /// Scratch for the scan: the members that touch, with their contact quadratics.
    touching: Vec<(u32, crate::engine::Quadratic)>,
}

impl Near {
    pub fn new() -> Self {
        Self {
            items: Box::new([0; ROOM]),
            len: 0,
            spill: Vec::new(),
            touching: Vec::new(),
        }
    }

    /// The in-place members, then the spilled ones.
    #[inline]
    pub fn members(&self) -> impl Iterator<Item = &u32> {
        self.items[..self.len].iter().chain(&self.spill)
    }

    /// The in-place members, the spilled ones, and the scan's scratch.
    #[inline]
    pub fn parts(&mut self) -> (&[u32], &[u32], &mut Vec<(u32, crate::engine::Quadratic)>) {
        (&self.items[..self.len], &self.spill, &mut self.touching)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    #[test]
    fn neighbours_through_periodic_edges_and_steps() {
        let mut c = CellList::<DVec2>::new(
            DVec2::ZERO,
            DVec2::splat(10.0),
            1.0,
            [true, false, false],
            1000,
        );
        assert_eq!(c.dims, [10, 10, 1]);
        let pos = [
            DVec2::new(0.5, 0.5),
            DVec2::new(9.5, 1.5),
            DVec2::new(5.0, 5.0),
        ];
        let mut places = c.fill(&pos);
        let mut seen = Vec::new();
        c.for_each_neighbour(0, &places[0], |j| seen.push(j));
        assert_eq!(seen, vec![1]); // across the periodic x edge, not the far one
        // Leaving cell 0 downwards along x wraps to cell 9 and shifts the position by +L.
        let shift = c.step(0, &mut places[0], 0, -1);
        assert!((shift - 10.0).abs() < 1e-12 && places[0].cell[0] == 9);
        // More members than fit in place spill over and come back out intact.
        let crowd: Vec<DVec2> = (0..20)
            .map(|k| DVec2::new(5.0 + 0.01 * f64::from(k), 5.5))
            .collect();
        let mut d = CellList::<DVec2>::new(DVec2::ZERO, DVec2::splat(10.0), 1.0, [false; 3], 1000);
        let mut crowded = d.fill(&crowd);
        let mut seen = Vec::new();
        d.for_each_neighbour(0, &crowded[0], |j| seen.push(j));
        seen.sort_unstable();
        assert_eq!(seen, (1..20).collect::<Vec<_>>());
        d.step(3, &mut crowded[3], 0, 1);
        d.step(3, &mut crowded[3], 0, -1);
        d.step(15, &mut crowded[15], 1, 1);
        let mut seen = Vec::new();
        d.for_each_neighbour(0, &crowded[0], |j| seen.push(j));
        seen.sort_unstable();
        assert_eq!(seen, (1..20).collect::<Vec<_>>());
        // Outer faces of a non-periodic axis are at infinity.
        let faces = c.faces(&places[0], 1);
        assert!(faces.0.is_infinite() && (faces.1 - 1.0).abs() < 1e-12);
    }

    /// Every gather, of all adjacent cells and of each new layer, against the members
    /// found by comparing the cell coordinates of all particles: each member exactly once,
    /// and the wrap flag set exactly when the stencil crosses a periodic edge.
    fn gathers_match_brute_force<V: Vector>(hi: V, periodic: [bool; 3], n: usize) {
        let mut cells = CellList::<V>::new(V::ZERO, hi, 1.0, periodic, 10_000);
        // A linear congruential sequence: crowded and empty cells alike.
        let mut x: u64 = 12_345;
        let mut uniform = || {
            x = x
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (x >> 11) as f64 / (1u64 << 53) as f64
        };
        let pos: Vec<V> = (0..n)
            .map(|_| V::from_fn(|a| uniform() * hi.get(a)))
            .collect();
        let places = cells.fill(&pos);
        let dims = cells.dims;
        let mut near = Near::new();
        let mut crowded = false;
        for i in 0..n {
            let ci = places[i].cell;
            let mut gathers = vec![None];
            for axis in 0..V::DIM {
                for dir in [-1, 1] {
                    if let Some(layer) = cells.new_layer(&places[i], axis, dir) {
                        gathers.push(Some((axis, layer)));
                    }
                }
            }
            for only in gathers {
                // Along each axis: the cells the stencil spans, and whether it crosses the edge.
                let spans = |a: usize, c: i32| -> bool {
                    match only {
                        Some((axis, layer)) if axis == a => c == layer,
                        _ => {
                            (c - ci[a]).abs() <= 1
                                || periodic[a] && (c - ci[a]).abs() == dims[a] - 1
                        }
                    }
                };
                let wraps = (0..V::DIM).any(|a| {
                    periodic[a]
                        && match only {
                            Some((axis, layer)) if axis == a => (layer - ci[a]).abs() > 1,
                            _ => {
                                dims[a] == 2
                                    || (dims[a] > 2 && (ci[a] == 0 || ci[a] == dims[a] - 1))
                            }
                        }
                });
                let expected: Vec<u32> = (0..n as u32)
                    .filter(|&j| (0..V::DIM).all(|a| spans(a, places[j as usize].cell[a])))
                    .collect();
                let found_wraps = cells.gather(ci, only, &mut near);
                crowded |= !near.spill.is_empty();
                let mut found: Vec<u32> = near.members().copied().collect();
                found.sort_unstable();
                assert_eq!(found, expected, "particle {i} in {ci:?}, {only:?}");
                assert_eq!(found_wraps, wraps, "particle {i} in {ci:?}, {only:?}");
            }
        }
        assert!(crowded, "no cell held more than {INLINE} members");
    }

    #[test]
    fn gathers_find_each_neighbour_once_in_2d_and_3d() {
        use glam::DVec3;
        gathers_match_brute_force(DVec3::new(7.0, 6.0, 5.0), [true, false, true], 400);
        gathers_match_brute_force(DVec3::new(4.0, 2.0, 3.0), [true, true, false], 100);
        gathers_match_brute_force(DVec2::new(8.0, 5.0), [true, true, false], 200);
        gathers_match_brute_force(DVec2::new(6.0, 2.0), [false, true, false], 60);
    }
}

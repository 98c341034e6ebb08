//! Neighbour search: a cell list builds a Verlet list (with a skin) in compressed rows,
//! rebuilt when some particle has moved more than half the skin; the Verlet list builds the
//! near list (with a thinner skin, [`near`](crate::near)) that the force pass reads.
//!
//! Each pair is stored once, in the row of its lower index, with partners sorted, so the
//! per-contact history of the old list carries over to the new one by a merge. Pairs that
//! meet through periodic or Lees–Edwards boundaries carry an image index; between rebuilds
//! positions are not wrapped, so the image of a pair stays valid, and its shift is
//! recomputed each step from the current sliding offset.
//!
//! A build sorts the particles into cells, with copies of their positions and radii in
//! cell order, and tests each pair of neighbouring cells once (a half stencil). Without
//! sliding boundaries the image through which one cell sees another follows from their
//! offset, so the test per candidate is a plain distance; under Lees–Edwards each candidate
//! takes its own minimum image. Found pairs go into their rows by a counting sort (each row,
//! a few entries, then sorted by partner): on the LAMMPS chute bed this halved the cost of a
//! build (232 M → 113 M instructions) against testing every candidate through the
//! general minimum image and sorting all pairs.
//!
//! Cells have side ≥ 2 a_max + skin, and a pair is kept when its gap is below the skin, so
//! polydisperse packings are handled exactly. The cost per particle grows like (a_max/a)^d
//! for the small ones: size ratios up to about 3 cost little; larger ratios stay correct
//! but scan more candidates.

use granular_core::Vector;
use granular_scene::Boundaries;

use crate::error::SoftError;
use crate::near::NearList;

/// Integer image of a pair: `[k_x, k_y, k_z]` periods (the flow component counted against
/// the sliding offset at the build time).
type Image = [i32; 3];

/// Distinct images a list can index (its image column holds bytes).
pub(crate) const IMAGES: usize = 256;

/// A Verlet list in compressed rows with per-pair history `H` (zero-sized when the law has
/// none).
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct VerletList<V, H> {
    skin: f64,
    pub(crate) start: Vec<u32>,
    pub(crate) partner: Vec<u32>,
    // The row (first particle) of each entry, so a pass over the entries needs no loop per
    // row, whose exits the branch predictor cannot learn.
    pub(crate) row: Vec<u32>,
    pub(crate) image: Vec<u8>,
    pub(crate) history: Vec<H>,
    // Whether `history[p]` holds entry p's history. An entry found apart at a force
    // evaluation is only marked here (a branch-free store), and its stale history then
    // stands for the default until the entry touches again or the list is rebuilt.
    pub(crate) history_live: Vec<bool>,
    old_start: Vec<u32>,
    old_partner: Vec<u32>,
    old_history: Vec<H>,
    images: Vec<Image>,
    pub(crate) shift: Vec<V>,
    pub(crate) velocity_shift: Vec<V>,
    reference: Vec<V>,
    cell_start: Vec<u32>,
    cell_items: Vec<u32>,
    cell_of: Vec<u32>,
    cell_x: Vec<V>,
    cell_radius: Vec<f64>,
    pairs: Vec<Pair>,
    // Scratch of a build: the next free slot of each cell, then of each row, in the
    // counting sorts; the rows' (partner, image) keys while they are sorted.
    fill: Vec<u32>,
    keys: Vec<u64>,
    built_at: f64,
    built_offset: f64,
    builds: u64,
    /// The entries within the near skin: what the force pass reads.
    pub(crate) near: NearList<V>,
}

/// Cell grid geometry of one build.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
struct Grid {
    lo: [f64; 3],
    inv_side: [f64; 3],
    n: [usize; 3],
}

impl Grid {
    #[inline]
    fn coords<V: Vector>(&self, p: V) -> [usize; 3] {
        let mut c = [0usize; 3];
        for (a, slot) in c.iter_mut().enumerate().take(V::DIM) {
            let x = ((p.get(a) - self.lo[a]) * self.inv_side[a]).floor();
            *slot = if x <= 0.0 {
                0
            } else {
                (x as usize).min(self.n[a] - 1)
            };
        }
        c
    }

    #[inline]
    fn linear(&self, c: [usize; 3]) -> usize {
        (c[2] * self.n[1] + c[1]) * self.n[0] + c[0]
    }
}

impl<V: Vector, H: Copy + Default> VerletList<V, H> {
    /// An empty list with this skin and near skin.
    pub(crate) fn new(skin: f64, near_skin: f64) -> Self {
        Self {
            skin,
            start: vec![0],
            partner: Vec::new(),
            row: Vec::new(),
            image: Vec::new(),
            history: Vec::new(),
            history_live: Vec::new(),
            old_start: vec![0],
            old_partner: Vec::new(),
            old_history: Vec::new(),
            images: vec![[0; 3]],
            shift: vec![V::ZERO; IMAGES],
            velocity_shift: vec![V::ZERO; IMAGES],
            reference: Vec::new(),
            cell_start: Vec::new(),
            cell_items: Vec::new(),
            cell_of: Vec::new(),
            cell_x: Vec::new(),
            cell_radius: Vec::new(),
            pairs: Vec::new(),
            fill: Vec::new(),
            keys: Vec::new(),
            built_at: 0.0,
            built_offset: 0.0,
            builds: 0,
            near: NearList::new(near_skin),
        }
    }

    /// The skin.
    pub(crate) fn skin(&self) -> f64 {
        self.skin
    }

    /// How many times the list was built.
    pub(crate) fn builds(&self) -> u64 {
        self.builds
    }

    /// The history of entry `p` (the default for an entry out of contact).
    pub(crate) fn history(&self, p: usize) -> H {
        match self.history_live.get(p) {
            Some(true) => self.history[p],
            _ => H::default(),
        }
    }

    /// Number of stored pairs.
    pub(crate) fn len(&self) -> usize {
        self.partner.len()
    }

    /// Relative drift of the sliding images since the build (0 without Lees–Edwards).
    pub(crate) fn image_drift(&self, b: &Boundaries<V>, t: f64) -> f64 {
        image_drift(b, t - self.built_at)
    }

    /// Recomputes the image shifts for time `t`.
    pub(crate) fn update_shifts(&mut self, b: &Boundaries<V>, t: f64) {
        let l = b.lengths();
        let (flow, rate) = match b.lees_edwards {
            Some(le) => (
                Some((le.flow_axis, le.gradient_axis)),
                le.shear_rate * l.get(le.gradient_axis),
            ),
            None => (None, 0.0),
        };
        let offset = self.built_offset + rate * (t - self.built_at);
        self.shift.clear();
        self.velocity_shift.clear();
        for k in &self.images {
            let mut s = V::from_fn(|a| f64::from(k[a]) * l.get(a));
            let mut w = V::ZERO;
            if let Some((f, g)) = flow {
                let kg = f64::from(k[g]);
                s.set(f, s.get(f) + kg * offset);
                w.set(f, kg * rate);
            }
            self.shift.push(s);
            self.velocity_shift.push(w);
        }
        // One slot per possible image index (a byte): the force pass then looks a shift up
        // without a bounds check.
        self.shift.resize(IMAGES, V::ZERO);
        self.velocity_shift.resize(IMAGES, V::ZERO);
    }

    /// The cut-off of the cell search: the largest contact distance plus the skin.
    fn cutoff(&self, radii: &[f64]) -> f64 {
        2.0 * radii.iter().copied().fold(0.0, f64::max) + self.skin
    }

    /// The order (new index → old index) of the particles by the linear index of their cell
    /// in the grid the next build will use.
    pub(crate) fn spatial_order(
        &self,
        positions: &[V],
        radii: &[f64],
        b: &Boundaries<V>,
    ) -> Result<Vec<u32>, SoftError> {
        let grid = self.grid(positions, self.cutoff(radii), b)?;
        let keys: Vec<u64> = positions
            .iter()
            .map(|&p| grid.linear(grid.coords(p)) as u64)
            .collect();
        Ok(crate::reorder::sorting_permutation(&keys))
    }

    /// Rebuilds the list for `positions` (already wrapped into periodic boxes) at time `t`,
    /// carrying the history of pairs that stay.
    ///
    /// `renumbered` (new index → index of the previous build) says how the particles were
    /// reordered since the previous build; a pair whose bodies swap places as first and
    /// second then carries `swap(history)`.
    pub(crate) fn build(
        &mut self,
        positions: &[V],
        radii: &[f64],
        b: &Boundaries<V>,
        t: f64,
        renumbered: Option<&[u32]>,
        swap: impl Fn(H) -> H,
    ) -> Result<(), SoftError> {
        let n = positions.len();
        let cutoff = self.cutoff(radii);
        let grid = self.grid(positions, cutoff, b)?;
        // Counting sort of particles into cells.
        let cells = grid.n[0] * grid.n[1] * grid.n[2];
        self.cell_start.clear();
        self.cell_start.resize(cells + 1, 0);
        self.cell_of.clear();
        for &p in positions {
            let c = grid.linear(grid.coords(p));
            self.cell_of.push(c as u32);
            self.cell_start[c + 1] += 1;
        }
        for c in 0..cells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.cell_items.clear();
        self.cell_items.resize(n, 0);
        // Positions and radii in cell order too: the search then reads each cell's members
        // as contiguous runs.
        self.cell_x.clear();
        self.cell_x.resize(n, V::ZERO);
        self.cell_radius.clear();
        self.cell_radius.resize(n, 0.0);
        self.fill.clear();
        self.fill.extend_from_slice(&self.cell_start[..cells]);
        let members = self.cell_of.iter().zip(positions).zip(radii);
        for (i, ((&c, &p), &r)) in members.enumerate() {
            let slot = &mut self.fill[c as usize];
            let k = *slot as usize;
            self.cell_items[k] = i as u32;
            self.cell_x[k] = p;
            self.cell_radius[k] = r;
            *slot += 1;
        }
        self.images.clear();
        self.images.push([0; 3]);
        self.pairs.clear();
        let lengths = b.lengths();
        let le = b.lees_edwards;
        let offset = b.shear_offset(t);
        // Half stencil: offsets whose first non-zero component, in axis order (the gradient
        // axis first under Lees–Edwards), is positive.
        let order: [usize; 3] = match le {
            Some(le) => {
                let mut o = [le.gradient_axis, 0, 0];
                let mut k = 1;
                for a in 0..V::DIM {
                    if a != le.gradient_axis {
                        o[k] = a;
                        k += 1;
                    }
                }
                o
            }
            None => [0, 1, 2],
        };
        let mut stencil: Vec<[i32; 3]> = Vec::new();
        let count = 3usize.pow(V::DIM as u32);
        for code in 0..count {
            let mut off = [0i32; 3];
            let mut c = code;
            for slot in off.iter_mut().take(V::DIM) {
                *slot = (c % 3) as i32 - 1;
                c /= 3;
            }
            let first = order[..V::DIM].iter().map(|&a| off[a]).find(|&o| o != 0);
            if first == Some(1) {
                stencil.push(off);
            }
        }
        let mut candidates: Vec<usize> = Vec::new();
        let cell_items = core::mem::take(&mut self.cell_items);
        let cell_start = core::mem::take(&mut self.cell_start);
        let mut found = Found {
            pairs: core::mem::take(&mut self.pairs),
            images: core::mem::take(&mut self.images),
            skin: self.skin,
            lengths: core::array::from_fn(|a| if a < V::DIM { lengths.get(a) } else { 0.0 }),
        };
        let (cell_x, cell_radius) = (&self.cell_x[..n], &self.cell_radius[..n]);
        let members = |cell: usize| {
            let run = cell_start[cell] as usize..cell_start[cell + 1] as usize;
            Members {
                index: &cell_items[run.clone()],
                x: &cell_x[run.clone()],
                radius: &cell_radius[run],
            }
        };
        for cz in 0..grid.n[2] {
            for cy in 0..grid.n[1] {
                for cx in 0..grid.n[0] {
                    let c = [cx, cy, cz];
                    let here = members(grid.linear(c));
                    if le.is_some() {
                        // Sliding images: the general test, image by image.
                        let items = here.index;
                        for (ka, &i) in items.iter().enumerate() {
                            for &j in &items[ka + 1..] {
                                found.consider(i as usize, j as usize, positions, radii, b, t);
                            }
                        }
                        for off in &stencil {
                            candidates.clear();
                            neighbour_cells::<V>(&grid, c, *off, b, &mut candidates);
                            for &other in &candidates {
                                for &i in items {
                                    for &j in members(other).index {
                                        found.consider(
                                            i as usize, j as usize, positions, radii, b, t,
                                        );
                                    }
                                }
                            }
                        }
                        continue;
                    }
                    found.same_cell(&here);
                    for off in &stencil {
                        if let Some((other, image)) = fixed_neighbour(&grid, c, *off, b) {
                            found.across(&here, &members(other), image);
                        }
                    }
                }
            }
        }
        self.cell_items = cell_items;
        self.cell_start = cell_start;
        self.pairs = found.pairs;
        self.images = found.images;
        let has_history = core::mem::size_of::<H>() > 0;
        if has_history {
            // Stale histories become the default they stand for before they are carried.
            for (h, &live) in self.history.iter_mut().zip(&self.history_live) {
                if !live {
                    *h = H::default();
                }
            }
        }
        // Rows, partners and near entries are numbered by u32.
        crate::error::fits_u32(self.pairs.len(), "Verlet-list entries")?;
        core::mem::swap(&mut self.start, &mut self.old_start);
        core::mem::swap(&mut self.partner, &mut self.old_partner);
        core::mem::swap(&mut self.history, &mut self.old_history);
        self.rows_from_pairs(n);
        // Every carried history is live; a fresh one is the default, which is live too.
        self.history_live.clear();
        self.history_live.resize(self.partner.len(), true);
        if has_history && let Some(perm) = renumbered {
            self.history.resize(self.partner.len(), H::default());
            self.carry_renumbered(perm, swap);
        } else if has_history {
            self.history.resize(self.partner.len(), H::default());
            let rows_old = self.old_start.len().saturating_sub(1).min(n);
            for i in 0..rows_old {
                let (a, ae) = (self.old_start[i] as usize, self.old_start[i + 1] as usize);
                let (p, pe) = (self.start[i] as usize, self.start[i + 1] as usize);
                carry_history(
                    &self.old_partner[a..ae],
                    &self.old_history[a..ae],
                    &self.partner[p..pe],
                    &mut self.history[p..pe],
                );
            }
        } else {
            self.history.resize(self.partner.len(), H::default());
        }
        self.reference.clear();
        self.reference.extend_from_slice(positions);
        self.built_at = t;
        self.built_offset = offset;
        self.builds += 1;
        self.update_shifts(b, t);
        self.build_near(positions, radii, t);
        Ok(())
    }

    /// Rebuilds the near list from this list at time `t` (its image shifts already at `t`).
    pub(crate) fn build_near(&mut self, positions: &[V], radii: &[f64], t: f64) {
        self.near.build(
            positions,
            radii,
            (&self.row, &self.partner, &self.image),
            &self.shift,
            &mut self.history_live,
            &self.reference,
            t,
        );
    }

    /// The rows of the found pairs: a counting sort by lower index, then each row (a few
    /// entries) sorted by partner, as the merge that carries histories needs. The history
    /// column is left empty.
    fn rows_from_pairs(&mut self, n: usize) {
        self.start.clear();
        self.start.resize(n + 1, 0);
        for &(lo, _, _) in &self.pairs {
            self.start[lo as usize + 1] += 1;
        }
        for i in 0..n {
            self.start[i + 1] += self.start[i];
        }
        let entries = self.pairs.len();
        self.keys.clear();
        self.keys.resize(entries, 0);
        self.fill.clear();
        self.fill.extend_from_slice(&self.start[..n]);
        for &(lo, hi, img) in &self.pairs {
            let slot = &mut self.fill[lo as usize];
            self.keys[*slot as usize] = (u64::from(hi) << 8) | u64::from(img);
            *slot += 1;
        }
        self.partner.clear();
        self.row.clear();
        self.image.clear();
        self.history.clear();
        for i in 0..n {
            let row = &mut self.keys[self.start[i] as usize..self.start[i + 1] as usize];
            row.sort_unstable();
            for &key in &*row {
                self.partner.push((key >> 8) as u32);
                self.image.push(key as u8);
                self.row.push(i as u32);
            }
        }
    }

    /// Carries history from the old rows into the new ones when the particles were
    /// renumbered (`perm`: new index → old index): each new pair looks itself up in the row
    /// of its lower old index.
    fn carry_renumbered(&mut self, perm: &[u32], swap: impl Fn(H) -> H) {
        let rows_old = self.old_start.len().saturating_sub(1);
        for a in 0..self.start.len() - 1 {
            let oa = perm[a];
            for p in self.start[a] as usize..self.start[a + 1] as usize {
                let ob = perm[self.partner[p] as usize];
                let (lo, hi, swapped) = if oa < ob {
                    (oa, ob, false)
                } else {
                    (ob, oa, true)
                };
                let lo = lo as usize;
                if lo >= rows_old {
                    continue;
                }
                let (s, e) = (self.old_start[lo] as usize, self.old_start[lo + 1] as usize);
                if let Ok(k) = self.old_partner[s..e].binary_search(&hi) {
                    let h = self.old_history[s + k];
                    self.history[p] = if swapped { swap(h) } else { h };
                }
            }
        }
    }

    /// The grid: periodic axes span the box in ≥ 3 cells; others span the particles.
    fn grid(&self, positions: &[V], cutoff: f64, b: &Boundaries<V>) -> Result<Grid, SoftError> {
        let mut lo = [0.0; 3];
        let mut extent = [0.0; 3];
        for a in 0..V::DIM {
            if b.periodic[a] {
                let (blo, bhi) = b.domain.unwrap_or((V::ZERO, V::ZERO));
                lo[a] = blo.get(a);
                extent[a] = bhi.get(a) - blo.get(a);
                if extent[a] < 3.0 * cutoff {
                    return Err(SoftError::PeriodicBoxTooSmall {
                        axis: a,
                        length: extent[a],
                        cutoff,
                    });
                }
            } else {
                let (mn, mx) = positions
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(mn, mx), p| {
                        (mn.min(p.get(a)), mx.max(p.get(a)))
                    });
                lo[a] = if mn.is_finite() { mn } else { 0.0 };
                extent[a] = if mx > mn { mx - mn } else { 0.0 };
            }
        }
        // At most ~2 cells per particle: a stray particle far away must not blow up memory.
        let limit = (2 * positions.len()).max(27) as f64;
        let mut side = cutoff;
        loop {
            let mut n = [1usize; 3];
            let mut total = 1.0;
            for a in 0..V::DIM {
                let least = if b.periodic[a] { 3 } else { 1 };
                n[a] = ((extent[a] / side).floor() as usize).max(least);
                total *= n[a] as f64;
            }
            let coarsest = (0..V::DIM).all(|a| n[a] <= if b.periodic[a] { 3 } else { 1 });
            if total <= limit || coarsest {
                let mut inv_side = [0.0; 3];
                for a in 0..V::DIM {
                    // Cells span the extent exactly (side ≥ the search side).
                    inv_side[a] = if extent[a] > 0.0 {
                        n[a] as f64 / extent[a]
                    } else {
                        0.0
                    };
                }
                return Ok(Grid { lo, inv_side, n });
            }
            side *= 1.25;
        }
    }
}

/// How far the sliding images have moved against each other over `elapsed` (0 without
/// Lees–Edwards): γ̇ L_gradient |elapsed|.
pub(crate) fn image_drift<V: Vector>(b: &Boundaries<V>, elapsed: f64) -> f64 {
    match b.lees_edwards {
        Some(le) => (le.shear_rate * b.lengths().get(le.gradient_axis) * elapsed).abs(),
        None => 0.0,
    }
}

/// Copies the history of keys present in both sorted rows from `old` to `new`.
pub(crate) fn carry_history<H: Copy>(old_keys: &[u32], old: &[H], new_keys: &[u32], new: &mut [H]) {
    let (mut a, mut p) = (0, 0);
    while a < old_keys.len() && p < new_keys.len() {
        match old_keys[a].cmp(&new_keys[p]) {
            core::cmp::Ordering::Less => a += 1,
            core::cmp::Ordering::Greater => p += 1,
            core::cmp::Ordering::Equal => {
                new[p] = old[a];
                a += 1;
                p += 1;
            }
        }
    }
}

/// The members of one cell: their indices, positions and radii (runs of the build's
/// cell-ordered copies).
struct Members<'a, V> {
    index: &'a [u32],
    x: &'a [V],
    radius: &'a [f64],
}

/// A pair found during a build: lower index, upper index, image index.
type Pair = (u32, u32, u8);

/// Pairs found during a build.
struct Found {
    pairs: Vec<Pair>,
    images: Vec<Image>,
    skin: f64,
    lengths: [f64; 3],
}

impl Found {
    /// Index of `image` in the build's image table (added if new; at most 27 without
    /// Lees–Edwards, so the search is short and runs once per pair of cells).
    fn image_index(&mut self, image: Image) -> u8 {
        match self.images.iter().position(|m| *m == image) {
            Some(p) => p as u8,
            None => {
                self.images.push(image);
                (self.images.len() - 1) as u8
            }
        }
    }

    /// Records `(i, j)` with image `k` (x_i − x_j − d = Σ k_a L_a e_a) in the row of the
    /// lower index, whose image is then `forward` or, for the upper one first, `backward`.
    #[inline(always)]
    fn record(&mut self, i: u32, j: u32, forward: u8, backward: u8) {
        self.pairs.push(if i < j {
            (i, j, forward)
        } else {
            (j, i, backward)
        });
    }

    /// Pairs within one cell (no image).
    #[inline]
    fn same_cell<V: Vector>(&mut self, cell: &Members<'_, V>) {
        let members = cell.index.iter().zip(cell.x).zip(cell.radius);
        for (ka, ((&i, &xi), &ri)) in members.enumerate() {
            let reach_i = ri + self.skin;
            let rest = cell.index.iter().zip(cell.x).zip(cell.radius).skip(ka + 1);
            for ((&j, &xj), &rj) in rest {
                let reach = reach_i + rj;
                if (xi - xj).length_squared() < reach * reach {
                    self.record(i, j, 0, 0);
                }
            }
        }
    }

    /// Pairs between a cell and a neighbour cell that its particles see through the fixed
    /// periodic image `image`. Boxes hold at least three cells of at least one cut-off per
    /// periodic axis, so a pair within the cut-off is seen through exactly one image, the
    /// one the cells' offset gives: no minimum-image search per pair.
    #[inline]
    fn across<V: Vector>(&mut self, cell: &Members<'_, V>, other: &Members<'_, V>, image: Image) {
        if other.index.is_empty() {
            return;
        }
        let shift = V::from_fn(|a| f64::from(image[a]) * self.lengths[a]);
        let (forward, backward) = if image == [0; 3] {
            (0, 0)
        } else {
            (
                self.image_index(image),
                self.image_index([-image[0], -image[1], -image[2]]),
            )
        };
        for ((&i, &xi), &ri) in cell.index.iter().zip(cell.x).zip(cell.radius) {
            let xi = xi - shift;
            let reach_i = ri + self.skin;
            for ((&j, &xj), &rj) in other.index.iter().zip(other.x).zip(other.radius) {
                let reach = reach_i + rj;
                if (xi - xj).length_squared() < reach * reach {
                    self.record(i, j, forward, backward);
                }
            }
        }
    }

    /// Records the pair if its gap is below the skin, through sliding (Lees–Edwards)
    /// images: the minimum image of the pair itself, and its integer image.
    fn consider<V: Vector>(
        &mut self,
        i: usize,
        j: usize,
        x: &[V],
        radii: &[f64],
        b: &Boundaries<V>,
        t: f64,
    ) {
        let Some(le) = b.lees_edwards else {
            return;
        };
        let reach = radii[i] + radii[j] + self.skin;
        let d = b.separation(x[i], x[j], t);
        if d.length_squared() >= reach * reach {
            return;
        }
        // Integer image: x_i − x_j − d = Σ k_a L_a e_a + k_g · offset along the flow.
        let mut rest = x[i] - x[j] - d;
        let mut k: Image = [0; 3];
        let g = le.gradient_axis;
        let lg = self.lengths[g];
        let kg = (rest.get(g) / lg).round();
        k[g] = kg as i32;
        rest.set(g, rest.get(g) - kg * lg);
        rest.set(
            le.flow_axis,
            rest.get(le.flow_axis) - kg * b.shear_offset(t),
        );
        for (a, slot) in k.iter_mut().enumerate().take(V::DIM) {
            let la = self.lengths[a];
            if la > 0.0 && b.periodic[a] {
                *slot += (rest.get(a) / la).round() as i32;
            }
        }
        let forward = self.image_index(k);
        let backward = self.image_index([-k[0], -k[1], -k[2]]);
        self.record(i as u32, j as u32, forward, backward);
    }
}

/// The cell at offset `off` from cell `c` without sliding boundaries, and the image through
/// which it is seen (`None` past a wall-bounded edge).
#[inline]
fn fixed_neighbour<V: Vector>(
    grid: &Grid,
    c: [usize; 3],
    off: [i32; 3],
    b: &Boundaries<V>,
) -> Option<(usize, Image)> {
    let mut target = [0usize; 3];
    let mut image: Image = [0; 3];
    for a in 0..V::DIM {
        let n = grid.n[a] as i32;
        let mut x = c[a] as i32 + off[a];
        if x < 0 || x >= n {
            if !b.periodic[a] {
                return None;
            }
            // Past the upper edge the neighbour is the copy one period up: x_j + L.
            image[a] = if x < 0 { -1 } else { 1 };
            x = x.rem_euclid(n);
        }
        target[a] = x as usize;
    }
    Some((grid.linear(target), image))
}

/// Cells at offset `off` from cell `c` (several under Lees–Edwards when crossing the
/// sliding boundary: the whole flow row, which the offset has shifted).
fn neighbour_cells<V: Vector>(
    grid: &Grid,
    c: [usize; 3],
    off: [i32; 3],
    b: &Boundaries<V>,
    out: &mut Vec<usize>,
) {
    let mut target = [0usize; 3];
    let mut crossing_flow = None;
    if let Some(le) = b.lees_edwards {
        let g = le.gradient_axis;
        if c[g] as i32 + off[g] >= grid.n[g] as i32 {
            if off[le.flow_axis] != 0 {
                return;
            }
            crossing_flow = Some(le.flow_axis);
        }
    }
    for a in 0..V::DIM {
        let n = grid.n[a] as i32;
        let mut x = c[a] as i32 + off[a];
        if x < 0 || x >= n {
            if !b.periodic[a] {
                return;
            }
            x = x.rem_euclid(n);
        }
        target[a] = x as usize;
    }
    match crossing_flow {
        None => out.push(grid.linear(target)),
        Some(f) => {
            for x in 0..grid.n[f] {
                target[f] = x;
                out.push(grid.linear(target));
            }
        }
    }
}

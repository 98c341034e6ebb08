//! Sparse fine cells near the aggregate: particle lists for exact nearest-particle distances,
//! and a distance map for cheap, nearly tight bounds.
//!
//! Fine cells live in sparse tiles ([`super::sparse`]); each cell holds one list head
//! (4 bytes) and one map value (1 byte), and the lists are chained through one `next` index
//! per particle.
//!
//! The map holds, at each cell centre, the distance to the nearest particle centre in units
//! of h/32, rounded down and clipped at R_map = [`map_radius`] cells: every new particle
//! lowers the cells whose centres lie within R_map of it. Since the distance to the
//! aggregate is 1-Lipschitz, a walker at x in the cell has distance at least
//! map·h/32 − |x − centre|: tight to within twice its offset from the cell centre, for one
//! lookup.

use granular_core::Vector;

use super::domain::Domain;
use super::sparse::{EMPTY, Pool, TILE_SHIFT, Tiles, wrap};

/// Map values are distances in units of h/[`MAP_UNITS`].
pub(crate) const MAP_UNITS: f64 = 32.0;

/// Radius of the distance map in fine cells: far enough to tighten the approach to the
/// aggregate, small enough that a new particle updates few cells (113 in 2D, 257 in 3D).
pub(crate) const fn map_radius(dim: usize) -> usize {
    if dim == 2 { 6 } else { 4 }
}

/// The clipped map value: nothing closer than R_map.
pub(crate) const fn map_clip(dim: usize) -> u8 {
    (map_radius(dim) * MAP_UNITS as usize) as u8
}

/// Particle lists and the distance map per fine cell.
#[derive(Debug, Clone)]
pub(crate) struct ContactGrid<V> {
    tiles: Tiles<V>,
    heads: Pool<u32>,
    map: Pool<u8>,
    /// Next particle in the same cell, per particle.
    pub next: Vec<u32>,
}

impl<V: Vector> ContactGrid<V> {
    /// An empty grid over the domain, with room for `capacity` particles.
    pub fn new(domain: &Domain<V>, capacity: usize) -> Self {
        Self {
            tiles: Tiles::new(domain),
            heads: Pool::new(Tiles::<V>::CELLS),
            map: Pool::new(Tiles::<V>::CELLS),
            next: Vec::with_capacity(capacity.min(super::RESERVE)),
        }
    }

    /// First particle of fine cell `f`, or [`EMPTY`].
    #[inline]
    pub fn head(&self, f: [usize; 3]) -> u32 {
        let tile = self.tiles.get(f);
        if tile == EMPTY {
            EMPTY
        } else {
            self.heads.get(tile, Tiles::<V>::local(f))
        }
    }

    /// Map value of fine cell `f` (the clip value where no tile exists).
    #[inline]
    pub fn map(&self, f: [usize; 3]) -> u8 {
        let tile = self.tiles.get(f);
        if tile == EMPTY {
            map_clip(V::DIM)
        } else {
            self.map.get(tile, Tiles::<V>::local(f))
        }
    }

    /// Tile and local index of fine cell `f`, creating the tile if needed.
    #[inline]
    fn slot(&mut self, f: [usize; 3]) -> (u32, usize) {
        let (tile, created) = self.tiles.get_or_create(f);
        if created {
            self.heads.push_tile(EMPTY);
            self.map.push_tile(map_clip(V::DIM));
        }
        (tile, Tiles::<V>::local(f))
    }

    /// Lowers the map around a new particle at `p`. The domain must reach [`map_radius`]
    /// cells beyond it on non-periodic axes.
    pub fn update_map(&mut self, p: V, domain: &Domain<V>) {
        let r = map_radius(V::DIM) as isize;
        let reach2 = (r * r) as f64;
        let units2 = MAP_UNITS * MAP_UNITS;
        // The particle in continuous fine-cell coordinates; cell k has its centre at k + ½.
        let mut pu = [0.0f64; 3];
        for (a, u) in pu.iter_mut().enumerate().take(V::DIM) {
            *u = p.get(a) / domain.h + domain.offset[a] as f64;
        }
        let base: [isize; 3] = core::array::from_fn(|a| pu[a].floor() as isize);
        let span = |a: usize| if a < V::DIM { -r..=r } else { 0..=0 };
        for o2 in span(2) {
            for o1 in span(1) {
                // Distances from unwrapped cell centres: the right periodic image.
                let mut g = [0usize; 3];
                let mut outer = 0.0;
                let mut inside = true;
                for (a, o) in [(1usize, o1), (2, o2)] {
                    if a >= V::DIM {
                        continue;
                    }
                    let k = base[a] + o;
                    outer += (k as f64 + 0.5 - pu[a]).powi(2);
                    match wrap(k, domain.n[a], domain.periodic[a]) {
                        Some(w) => g[a] = w,
                        None => inside = false,
                    }
                }
                if !inside || outer >= reach2 {
                    continue;
                }
                // The row's cells whose centres lie within R_map: |k + ½ − p| < half.
                let half = (reach2 - outer).sqrt();
                let first = (pu[0] - 0.5 - half).ceil() as isize;
                let last = (pu[0] - 0.5 + half).floor() as isize;
                let mut tile_of = (usize::MAX, 0u32);
                for k in first..=last {
                    let d2 = outer + (k as f64 + 0.5 - pu[0]).powi(2);
                    if d2 >= reach2 {
                        continue;
                    }
                    let Some(w) = wrap(k, domain.n[0], domain.periodic[0]) else {
                        continue;
                    };
                    g[0] = w;
                    // Consecutive cells of a row share a tile for eight cells at a time.
                    if tile_of.0 != w >> TILE_SHIFT {
                        tile_of = (w >> TILE_SHIFT, self.slot(g).0);
                    }
                    let value = self.map.get_mut(tile_of.1, Tiles::<V>::local(g));
                    // Only a closer particle lowers the value; the square root is taken then.
                    let now = f64::from(*value);
                    if d2 * units2 < now * now {
                        // Truncation rounds down, so the stored value stays a lower bound.
                        *value = (d2.sqrt() * MAP_UNITS) as u8;
                    }
                }
            }
        }
    }

    /// Adds particle `index` (the next one in growth order) to fine cell `f`.
    pub fn insert(&mut self, index: u32, f: [usize; 3]) {
        let (tile, local) = self.slot(f);
        debug_assert_eq!(self.next.len(), index as usize);
        let head = self.heads.get_mut(tile, local);
        self.next.push(*head);
        *head = index;
    }

    /// Follows a centred domain that doubled (old fine indices shifted by `shift`).
    pub fn grow_centred(&mut self, domain: &Domain<V>, shift: usize) {
        self.tiles.grow_centred(domain, shift);
    }

    /// Follows a substrate domain whose height doubled.
    pub fn grow_height(&mut self, domain: &Domain<V>) {
        self.tiles.grow_height(domain);
    }

    /// Heap bytes.
    pub fn bytes(&self) -> usize {
        self.tiles.bytes() + 4 * self.next.capacity() + self.heads.bytes() + self.map.bytes()
    }
}

//! The off-lattice growth loop: launch, jump, near-zone step, stick or rebound, record.
//!
//! Per move, a walker inside the launch surface looks up its coarsest unmarked pyramid
//! level. If there is one, nothing lies within that level's block, and the walker jumps to
//! a uniform point on the sphere of radius (block clearance − contact distance): the exact
//! first exit from a ball free of capture surfaces. Otherwise it gathers the particles of
//! the 3^d fine cells around it, whose nearest and second-nearest distances (with the
//! block's own clearance and the substrate) feed the near rule. All coordinates are relative
//! to the seed (or substrate origin), so precision does not depend on where the cluster sits.

use rand::{Rng, RngExt};

use crate::cluster::{GrowthStats, NO_PARENT};
use crate::error::AggregationError;
use crate::grid::tiles::{MAP_UNITS, map_clip, map_radius};
use crate::grid::{ContactGrid, Domain, EMPTY, Located, Metric, Pyramid, RESERVE};
use crate::launch::{Far, Geometry};
use crate::near::{Near, NearOutcome, NearRule, Obstacle};
use crate::paused::PausedGrowth;
use crate::progress::Reporter;
use crate::space::Space;

/// Neighbour offsets of a 3^d block (+1 so they stay unsigned), dimension by dimension.
const BLOCK2: [[usize; 3]; 9] = {
    let mut out = [[1; 3]; 9];
    let mut i = 0;
    while i < 9 {
        out[i] = [i % 3, i / 3, 1];
        i += 1;
    }
    out
};
const BLOCK3: [[usize; 3]; 27] = {
    let mut out = [[1; 3]; 27];
    let mut i = 0;
    while i < 27 {
        out[i] = [i % 3, (i / 3) % 3, i / 9];
        i += 1;
    }
    out
};

/// Below this map distance (in fine cells) the walker gathers exact distances.
const NEAR: f64 = 1.5;

/// Largest number of tiles the directory may address.
const MAX_DIRECTORY: usize = 1 << 30;

/// Tunable parameters of one growth.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Settings {
    /// Centre distance at contact (2a).
    pub contact: f64,
    /// Sticking probability per contact.
    pub sticking: f64,
    /// Distance a rejected walker is put back from the surface it touched.
    pub rebound: f64,
    /// Largest pyramid level consulted.
    pub max_levels: usize,
}

/// One growing aggregate.
#[derive(Debug)]
pub(crate) struct Engine<V: Space, G: Geometry<V>, N: NearRule<V>> {
    settings: Settings,
    rule: N,
    geometry: G,
    domain: Domain<V>,
    cells: ContactGrid<V>,
    pyramid: Pyramid<V>,
    /// Centres relative to the frame origin, in growth order.
    pub positions: Vec<V>,
    /// Parent per particle.
    pub parents: Vec<u32>,
    /// Particles of the 3^d fine cells around `block_cell`, while `block_valid`.
    block: Vec<(V, u32)>,
    block_cell: [usize; 3],
    block_valid: bool,
    hint: usize,
    /// Counts so far.
    pub stats: GrowthStats,
    substrate_axis_grows: bool,
}

/// Nearest and second-nearest particle of a gather.
struct Gathered<V> {
    d1: f64,
    index: u32,
    centre: V,
    d2: f64,
}

impl<V: Space, G: Geometry<V>, N: NearRule<V>> Engine<V, G, N> {
    /// An engine over `domain` (centred for radial growth, with `substrate_axis_grows`
    /// false; a substrate box otherwise), with room for `capacity` particles.
    pub fn new(
        settings: Settings,
        rule: N,
        geometry: G,
        domain: Domain<V>,
        capacity: usize,
        substrate_axis_grows: bool,
    ) -> Self {
        let cells = ContactGrid::new(&domain, capacity);
        let pyramid = Pyramid::new(&domain, Metric::Euclidean);
        Self {
            settings,
            rule,
            geometry,
            domain,
            cells,
            pyramid,
            positions: Vec::with_capacity(capacity.min(RESERVE)),
            parents: Vec::with_capacity(capacity.min(RESERVE)),
            block: Vec::with_capacity(64),
            block_cell: [0; 3],
            block_valid: false,
            hint: 1,
            stats: GrowthStats::default(),
            substrate_axis_grows,
        }
    }

    /// Heap bytes of everything the growth holds.
    pub fn bytes(&self) -> usize {
        self.positions.capacity() * core::mem::size_of::<V>()
            + self.parents.capacity() * 4
            + self.cells.bytes()
            + self.pyramid.bytes()
            + self.block.capacity() * core::mem::size_of::<(V, u32)>()
    }

    /// Adds a particle at `p` (relative frame) touching `parent`.
    ///
    /// # Errors
    /// [`AggregationError::TooLarge`] if the grids cannot grow further.
    pub fn attach(&mut self, p: V, parent: u32) -> Result<(), AggregationError> {
        let index = self.positions.len() as u32;
        self.geometry.record(p);
        // Grow first: the map update reaches map_radius cells beyond the particle.
        self.cover()?;
        let at = self.domain.locate(p);
        self.positions.push(p);
        self.parents.push(parent);
        self.cells.update_map(p, &self.domain);
        self.cells.insert(index, at.f);
        self.pyramid.insert(at.f);
        self.block_valid = false;
        Ok(())
    }

    /// Grows the box until walkers and their 3^d blocks stay inside it.
    fn cover(&mut self) -> Result<(), AggregationError> {
        let h = self.domain.h;
        let need = (self.geometry.extent() + 2.0 * h)
            .max(self.geometry.reach() + (map_radius(V::DIM) + 2) as f64 * h);
        loop {
            let have = if self.substrate_axis_grows {
                self.domain.height()
            } else {
                self.domain.half_width()
            };
            if need <= have {
                return Ok(());
            }
            let tiles: usize = (0..V::DIM).map(|a| self.domain.n[a] >> 2).product();
            if tiles > MAX_DIRECTORY {
                return Err(AggregationError::TooLarge {
                    what: format!("an extent of {need} needs more than {MAX_DIRECTORY} grid tiles"),
                });
            }
            // The grown box is checked before any of its grids is allocated.
            let mut grown = self.domain.clone();
            let shift = if self.substrate_axis_grows {
                grown.double_height();
                0
            } else {
                grown.double_centred()
            };
            grown.fits()?;
            self.domain = grown;
            if self.substrate_axis_grows {
                self.cells.grow_height(&self.domain);
                self.pyramid.grow_height(&self.domain);
            } else {
                self.cells.grow_centred(&self.domain, shift);
                self.pyramid.grow_centred(&self.domain, shift);
            }
        }
    }

    /// Grows until the aggregate holds `target` particles.
    ///
    /// # Errors
    /// [`AggregationError::TooLarge`] if the grids cannot grow further.
    pub fn run<R: Rng + ?Sized>(
        &mut self,
        target: usize,
        rng: &mut R,
        reporter: &mut Reporter<'_>,
    ) -> Result<(), AggregationError> {
        while self.positions.len() < target {
            let (p, parent) = self.walk(rng);
            self.attach(p, parent)?;
            let extent = self.geometry.extent();
            reporter.tick(self.positions.len(), || extent);
        }
        Ok(())
    }

    /// Walks walkers until one sticks; returns where and to what. The aggregate is left
    /// as it was: [`Self::attach`] adds the particle. Inlined into the growth loop, as
    /// when it had no other caller than [`Self::run`] (the probes are the second).
    #[inline(always)]
    pub fn walk<R: Rng + ?Sized>(&mut self, rng: &mut R) -> (V, u32) {
        let c = self.settings.contact;
        'walker: loop {
            self.stats.walkers += 1;
            let mut x = self.geometry.launch(rng);
            loop {
                self.stats.steps += 1;
                match self.geometry.far(x, rng) {
                    Far::Inside => {}
                    Far::Moved(y) => {
                        self.stats.returns += 1;
                        x = y;
                        continue;
                    }
                    Far::Lost => {
                        self.stats.lost += 1;
                        continue 'walker;
                    }
                }
                let at = self.domain.locate(x);
                let q = self.cells.map(at.f);
                let mapped = self.mapped_distance(&at, q);
                let mut bound = mapped;
                if q >= map_clip(V::DIM) {
                    // Nothing within the map radius: the pyramid knows farther.
                    bound = bound.max(self.pyramid.distance(
                        &self.domain,
                        &at,
                        self.settings.max_levels,
                        &mut self.hint,
                    ));
                }
                let outcome = if bound >= NEAR * self.domain.h {
                    self.free_move(x, bound - c, rng)
                } else {
                    self.near_step(x, &at, bound - c, rng)
                };
                match outcome {
                    NearOutcome::Moved(y) => x = self.geometry.wrap(y),
                    NearOutcome::Contact {
                        point,
                        parent,
                        normal,
                    } => {
                        if self.settings.sticking >= 1.0
                            || rng.random::<f64>() < self.settings.sticking
                        {
                            return (self.geometry.wrap(point), parent);
                        }
                        self.stats.rejected += 1;
                        x = self.rebound(point, normal);
                    }
                }
            }
        }
    }

    /// Lower bound on the distance from the walker to the nearest particle centre from the
    /// map value `q` of its cell: q·h/MAP_UNITS − |x − cell centre|.
    #[inline]
    fn mapped_distance(&self, at: &Located, q: u8) -> f64 {
        let mut off2 = 0.0;
        for a in 0..V::DIM {
            let d = at.u[a] - at.f[a] as f64 - 0.5;
            off2 += d * d;
        }
        (f64::from(q) * (1.0 / MAP_UNITS) - off2.sqrt()) * self.domain.h
    }

    /// A move with no particle within `free` of the walker's capture surface: an exact
    /// jump of that radius, unless the substrate is closer.
    #[inline]
    fn free_move<R: Rng + ?Sized>(&mut self, x: V, free: f64, rng: &mut R) -> NearOutcome<V> {
        match self.geometry.substrate(x) {
            Some((level, gap)) if gap < free => self.rule.step(
                x,
                &Near {
                    gap,
                    obstacle: Obstacle::Substrate { level },
                    clearance: free,
                    contact: self.settings.contact,
                    candidates: &[],
                    substrate: Some((level, gap)),
                },
                rng,
            ),
            _ => NearOutcome::Moved(x + V::direction(rng) * free),
        }
    }

    /// The near-zone move: exact nearest distances from the 3^d fine cells around the
    /// walker; `mapped` is the map's lower bound on the gap to the nearest particle.
    #[inline]
    fn near_step<R: Rng + ?Sized>(
        &mut self,
        x: V,
        at: &Located,
        mapped: f64,
        rng: &mut R,
    ) -> NearOutcome<V> {
        let c = self.settings.contact;
        let g = self.gather(x, at);
        let block = self.domain.block_clearance(at, 0) - c;
        let gap1 = if g.index == EMPTY {
            f64::INFINITY
        } else {
            g.d1.sqrt() - c
        };
        let gap2 = g.d2.sqrt() - c;
        let substrate = self.geometry.substrate(x);
        let gap_s = substrate.map_or(f64::INFINITY, |(_, gap)| gap);
        let (gap, obstacle, other) = if gap1 <= gap_s {
            (
                gap1,
                Obstacle::Particle {
                    centre: g.centre,
                    index: g.index,
                },
                gap2.min(gap_s),
            )
        } else {
            let level = substrate.map_or(0.0, |(level, _)| level);
            (gap_s, Obstacle::Substrate { level }, gap1)
        };

        if gap >= block {
            // Nothing within the block: the block and the map both bound the distance.
            let free = block.max(mapped).min(gap_s);
            return NearOutcome::Moved(x + V::direction(rng) * free);
        }
        let clearance = other.min(block);
        self.rule.step(
            x,
            &Near {
                gap,
                obstacle,
                clearance,
                contact: c,
                candidates: &self.block,
                substrate,
            },
            rng,
        )
    }

    /// Nearest and second-nearest centres (squared distances) in the 3^d fine cells around
    /// `at`. The block's particles are cached while the walker stays in the same fine cell
    /// (near a surface a walker takes many moves inside one cell).
    #[inline]
    fn gather(&mut self, x: V, at: &Located) -> Gathered<V> {
        if !(self.block_valid && self.block_cell == at.f) {
            self.fill_block(at);
        }
        let mut out = Gathered {
            d1: f64::INFINITY,
            index: EMPTY,
            centre: V::ZERO,
            d2: f64::INFINITY,
        };
        for &(p, j) in &self.block {
            let d2 = (p - x).length_squared();
            if d2 < out.d1 {
                out.d2 = out.d1;
                out.d1 = d2;
                out.index = j;
                out.centre = p;
            } else if d2 < out.d2 {
                out.d2 = d2;
            }
        }
        out
    }

    /// Collects the particles of the 3^d fine cells around `at`, as periodic images seen
    /// from the walker's cell.
    fn fill_block(&mut self, at: &Located) {
        self.block.clear();
        self.block_cell = at.f;
        self.block_valid = true;
        let offsets: &[[usize; 3]] = if V::DIM == 2 { &BLOCK2 } else { &BLOCK3 };
        'cell: for offset in offsets {
            let mut f = [0usize; 3];
            let mut shift = V::ZERO;
            for a in 0..V::DIM {
                // f + offset − 1, wrapping lateral periodic axes with an image shift.
                let mut k = at.f[a] + offset[a];
                let n = self.domain.n[a];
                if k == 0 {
                    if !self.domain.periodic[a] {
                        continue 'cell;
                    }
                    k = n;
                    shift.set(a, -(n as f64) * self.domain.h);
                } else if k > n {
                    if !self.domain.periodic[a] {
                        continue 'cell;
                    }
                    k = 1;
                    shift.set(a, n as f64 * self.domain.h);
                }
                f[a] = k - 1;
            }
            let mut j = self.cells.head(f);
            while j != EMPTY {
                self.block.push((self.positions[j as usize] + shift, j));
                j = self.cells.next[j as usize];
            }
        }
    }

    /// Where a walker whose contact at `point` was rejected goes on from: `rebound` out
    /// along the normal, halved while that lands inside another capture surface.
    fn rebound(&mut self, point: V, normal: V) -> V {
        let c = self.settings.contact;
        let mut d = self.settings.rebound;
        for _ in 0..40 {
            let y = self.geometry.wrap(point + normal * d);
            let at = self.domain.locate(y);
            let g = self.gather(y, &at);
            let clear_s = self.geometry.substrate(y).is_none_or(|(_, gap)| gap > 0.0);
            if g.d1 > c * c && clear_s {
                return y;
            }
            d *= 0.5;
        }
        point
    }

    /// The parents with the seed's marked.
    pub fn finish(self) -> (Vec<V>, Vec<u32>, GrowthStats) {
        (self.positions, self.parents, self.stats)
    }
}

impl<V: Space, G: Geometry<V>, N: NearRule<V>> Engine<V, G, N> {
    /// Places the seed at the origin.
    pub fn seed(&mut self) -> Result<(), AggregationError> {
        self.attach(V::ZERO, NO_PARENT)
    }

    /// Rebuilds the state of a paused growth: its particles attached again in growth order
    /// (which rebuilds the grids and the launch geometry exactly as they grew), its counts
    /// and the pyramid's hint.
    ///
    /// # Errors
    /// As [`Self::attach`].
    pub fn replay(&mut self, paused: &PausedGrowth<V>) -> Result<(), AggregationError> {
        for (&p, &parent) in paused.positions.iter().zip(&paused.parents) {
            self.attach(p, parent)?;
        }
        self.stats = paused.stats;
        self.hint = paused.hint;
        Ok(())
    }

    /// The pyramid's hint, which a paused growth keeps.
    pub fn hint(&self) -> usize {
        self.hint
    }
}

//! The box the grids cover, in units of fine cells, and how it grows with the aggregate.
//!
//! A point x maps to the fine-cell coordinate u_a = x_a / h + offset_a and the fine cell
//! f_a = ⌊u_a⌋. Every axis holds a multiple of 2^levels fine cells and the offsets are
//! multiples of 2^levels too, so the cell of level k is simply f >> k and all levels stay
//! aligned while the box grows.

use core::marker::PhantomData;

use granular_core::Vector;

use crate::error::AggregationError;

/// A fine cell and the point's position inside the box, in fine-cell units.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Located {
    /// Fine cell per axis (0 beyond the dimension).
    pub f: [usize; 3],
    /// Continuous fine-cell coordinate per axis.
    pub u: [f64; 3],
}

/// The covered box.
#[derive(Debug, Clone)]
pub(crate) struct Domain<V> {
    /// Fine cell side.
    pub h: f64,
    inv_h: f64,
    /// Fine cells per axis (1 beyond the dimension).
    pub n: [usize; 3],
    /// Fine-cell coordinate of the frame's zero.
    pub offset: [usize; 3],
    /// Periodic axes (lateral axes of a substrate).
    pub periodic: [bool; 3],
    /// Levels of the occupancy pyramid above the fine cells.
    pub levels: usize,
    /// Most levels the lateral period allows (substrate); a centred box has no such limit.
    max_levels: usize,
    _dim: PhantomData<V>,
}

/// Smallest box: 16 fine cells per axis, two pyramid levels.
const MIN_CELLS_LOG2: usize = 4;

/// Pyramid levels a substrate box starts with (fewer if the period allows fewer): the box
/// starts 16 fine cells tall and gains a level each time its height doubles, so the grids
/// follow the deposit's height instead of spanning a cube of the period.
const SUBSTRATE_START_LEVELS: usize = 2;

/// Largest heap, in bytes, that the dense grids (the tile directory and the distance
/// pyramid) may take: 4 GiB. A box that would need more is refused before it is allocated.
pub(crate) const MAX_DENSE_BYTES: f64 = 4_294_967_296.0;

impl<V: Vector> Domain<V> {
    /// A box centred on the origin, `2^MIN_CELLS_LOG2` fine cells of side `h` per axis.
    pub fn centred(h: f64) -> Self {
        let n = 1usize << MIN_CELLS_LOG2;
        let mut cells = [1; 3];
        let mut offset = [0; 3];
        for a in 0..V::DIM {
            cells[a] = n;
            offset[a] = n / 2;
        }
        Self {
            h,
            inv_h: 1.0 / h,
            n: cells,
            offset,
            periodic: [false; 3],
            levels: MIN_CELLS_LOG2 - 2,
            max_levels: usize::MAX,
            _dim: PhantomData,
        }
    }

    /// A box over a substrate: the lateral axes hold `lateral` cells of side `h` each (the
    /// period), periodic, and allow up to `max_levels` pyramid levels (each must divide the
    /// period); the last axis starts at zero and holds `4 · 2^levels` cells, with
    /// [`SUBSTRATE_START_LEVELS`] levels at first.
    pub fn substrate(h: f64, lateral: usize, max_levels: usize) -> Self {
        let levels = max_levels.min(SUBSTRATE_START_LEVELS);
        let mut cells = [1; 3];
        let mut periodic = [false; 3];
        for a in 0..V::DIM - 1 {
            cells[a] = lateral;
            periodic[a] = true;
        }
        cells[V::DIM - 1] = 4 << levels;
        Self {
            h,
            inv_h: 1.0 / h,
            n: cells,
            offset: [0; 3],
            periodic,
            levels,
            max_levels,
            _dim: PhantomData,
        }
    }

    /// The fine cell holding `x` (which must lie inside the box; periodic axes wrapped).
    #[inline]
    pub fn locate(&self, x: V) -> Located {
        let mut f = [0usize; 3];
        let mut u = [0.0f64; 3];
        for a in 0..V::DIM {
            let ua = x.get(a) * self.inv_h + self.offset[a] as f64;
            // Clamping only matters for a wrapped coordinate that rounded onto the period.
            let fa = (ua as usize).min(self.n[a] - 1);
            f[a] = fa;
            u[a] = ua;
        }
        Located { f, u }
    }

    /// Distance from the point to the outside of the 3^d block of level-`k` cells centred on
    /// its own (k = 0: fine cells): the cell side plus the gap to its own cell's nearest
    /// face. Nothing inside the block means nothing closer than this.
    #[inline]
    pub fn block_clearance(&self, at: &Located, k: usize) -> f64 {
        let side = (1usize << k) as f64;
        let inv_side = 1.0 / side;
        let mut frac_gap = 0.5f64;
        for a in 0..V::DIM {
            let lo = ((at.f[a] >> k) << k) as f64;
            let frac = ((at.u[a] - lo) * inv_side).clamp(0.0, 1.0);
            frac_gap = frac_gap.min(frac.min(1.0 - frac));
        }
        (1.0 + frac_gap) * side * self.h
    }

    /// Half-width of a centred box.
    pub fn half_width(&self) -> f64 {
        self.offset[0] as f64 * self.h
    }

    /// Height of a substrate box.
    pub fn height(&self) -> f64 {
        self.n[V::DIM - 1] as f64 * self.h
    }

    /// Doubles a centred box about the origin, adding one pyramid level; returns how many
    /// fine cells the old indices shift by along every axis.
    pub fn double_centred(&mut self) -> usize {
        let shift = self.n[0] / 2;
        for a in 0..V::DIM {
            self.n[a] *= 2;
            self.offset[a] += shift;
        }
        self.levels += 1;
        shift
    }

    /// Doubles the height of a substrate box (indices do not move), adding a pyramid level
    /// while the period allows: the height stays `4 · 2^levels` cells, a multiple of the
    /// coarsest cell.
    pub fn double_height(&mut self) {
        self.n[V::DIM - 1] *= 2;
        if self.levels < self.max_levels {
            self.levels += 1;
        }
    }

    /// Heap bytes of the dense grids over this box: the directory of tiles of 8^d cells
    /// (4 bytes a tile) and one byte per cell of every pyramid level. Computed in floating
    /// point, so that a box far too large to address still gets a number.
    pub fn dense_bytes(&self) -> f64 {
        let mut tiles = 4.0;
        for a in 0..V::DIM {
            tiles *= self.n[a].div_ceil(8) as f64;
        }
        let pyramid: f64 = (1..=self.levels)
            .map(|k| {
                (0..V::DIM)
                    .map(|a| (self.n[a] >> k) as f64)
                    .product::<f64>()
            })
            .sum();
        tiles + pyramid
    }

    /// Checks that the dense grids over this box fit [`MAX_DENSE_BYTES`].
    ///
    /// # Errors
    /// [`AggregationError::TooLarge`] naming the bytes and the box.
    pub fn fits(&self) -> Result<(), AggregationError> {
        let bytes = self.dense_bytes();
        if bytes <= MAX_DENSE_BYTES {
            return Ok(());
        }
        Err(AggregationError::TooLarge {
            what: format!(
                "grids of {:?} fine cells of side {} need {bytes:.3e} bytes, more than the \
                 {MAX_DENSE_BYTES:.3e} bytes allowed",
                &self.n[..V::DIM],
                self.h
            ),
        })
    }
}

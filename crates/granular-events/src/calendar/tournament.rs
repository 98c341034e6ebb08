//! A complete eight-way tree of event times, one leaf per particle.

use super::EventCalendar;

/// Eight sibling times, one cache line.
#[derive(Debug, Clone, Copy)]
#[repr(C, align(64))]
struct Block([f64; 8]);

/// An unused slot: later than any event, so it never wins a minimum.
const EMPTY: Block = Block([f64::INFINITY; 8]);

/// Leaves are the particles' event times, eight to a cache line; each inner node holds the
/// earliest time of its eight children, so the root block holds the eight earliest
/// subtrees and [`earliest`](EventCalendar::earliest) finds the particle by descending to
/// the first child equal to its parent.
///
/// Times only, not (time, particle) pairs: a node of 8 bytes rather than 16 and a branching
/// factor of eight rather than four, so for N = 32 000 the tree has 5 levels in 293 kB
/// instead of 8 levels in 680 kB, and an update touches at most one cache line per level.
/// An update writes the leaf and recomputes the minimum of the eight siblings level by
/// level, stopping at the first parent whose stored time is unchanged (its ancestors are
/// then unchanged too). The engine is memory bound, so each line the calendar does not
/// touch is an L2 miss saved (measured in docs/performance.md). No allocation after
/// construction, no stale entries. Ties go to the lowest particle index.
///
/// Times must not be NaN (checked in debug builds); the engine sets none.
#[derive(Debug, Clone)]
pub struct TournamentTree {
    particles: usize,
    /// All levels, leaves first: particle p is slot p % 8 of block p / 8; slot m % 8 of
    /// block m / 8 of level l + 1 is the minimum of block m of level l. The last level is
    /// a single block, the root's children.
    blocks: Vec<Block>,
    /// The index in `blocks` of each level's first block (0 for the leaves).
    offsets: Vec<usize>,
}

impl EventCalendar for TournamentTree {
    fn with_particles(particles: usize) -> Self {
        let mut offsets = vec![0];
        let mut len = particles.max(1).div_ceil(8);
        let mut total = len;
        while len > 1 {
            offsets.push(total);
            len = len.div_ceil(8);
            total += len;
        }
        // Every leaf at +∞, so every minimum above is +∞ too: consistent as built.
        Self {
            particles,
            blocks: vec![EMPTY; total],
            offsets,
        }
    }

    /// # Panics
    /// If `particle` is not below [`len`](EventCalendar::len).
    #[inline]
    fn set(&mut self, particle: usize, time: f64) {
        debug_assert!(!time.is_nan(), "event time of particle {particle} is NaN");
        assert!(
            particle < self.particles,
            "particle {particle} out of range (len {})",
            self.particles
        );
        let mut m = particle;
        let mut block = &mut self.blocks[m / 8];
        block.0[m % 8] = time;
        for &offset in &self.offsets[1..] {
            let earliest = block.min();
            m /= 8;
            block = &mut self.blocks[offset + m / 8];
            let parent = &mut block.0[m % 8];
            // Above an unchanged minimum nothing changes: stop early.
            if parent.to_bits() == earliest.to_bits() {
                break;
            }
            *parent = earliest;
        }
    }

    #[inline]
    fn earliest(&mut self) -> Option<(usize, f64)> {
        (self.particles > 0).then(|| {
            let root = self.offsets[self.offsets.len() - 1];
            let time = self.blocks[root].min();
            // Each node equals the minimum of its children, so a child equal to it exists;
            // the first keeps ties at the lowest index, and with all times +∞ the path of
            // first children ends at particle 0.
            let mut m = 0;
            for &offset in self.offsets.iter().rev() {
                m = 8 * m + self.blocks[offset + m].first_equal(time);
            }
            (m, time)
        })
    }

    /// # Panics
    /// If `particle` is not below [`len`](EventCalendar::len).
    #[inline]
    fn time_of(&self, particle: usize) -> f64 {
        assert!(
            particle < self.particles,
            "particle {particle} out of range (len {})",
            self.particles
        );
        self.blocks[particle / 8].0[particle % 8]
    }

    fn len(&self) -> usize {
        self.particles
    }
}

impl Block {
    /// The earliest of the eight: a tree of comparisons, three deep, without branches
    /// (`<` on non-NaN times maps to `minpd`/`minsd`).
    #[inline]
    fn min(&self) -> f64 {
        #[inline]
        fn min2(a: f64, b: f64) -> f64 {
            if b < a { b } else { a }
        }
        let [a, b, c, d, e, f, g, h] = self.0;
        min2(min2(min2(a, b), min2(c, d)), min2(min2(e, f), min2(g, h)))
    }

    /// The first slot whose time equals `time` (`==`, so −0 and +0 agree), from a mask of
    /// the eight comparisons rather than a scan whose exit branch would be unpredictable;
    /// slot 0 if none does (only a NaN could cause that).
    #[inline]
    #[allow(clippy::float_cmp)] // exact: a node is a copy of one of its children
    fn first_equal(&self, time: f64) -> usize {
        let mask = self
            .0
            .iter()
            .enumerate()
            .fold(0u32, |mask, (k, &t)| mask | (u32::from(t == time) << k));
        (mask.trailing_zeros() & 7) as usize
    }
}

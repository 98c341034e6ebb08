//! A complete eight-way tournament tree of event times, one leaf per particle.

use super::EventCalendar;

/// Eight sibling times, one cache line.
#[derive(Debug, Clone, Copy)]
#[repr(C, align(64))]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
struct Block([f64; 8]);

/// An unused slot: later than any event, so it never wins a minimum.
const EMPTY: Block = Block([f64::INFINITY; 8]);

/// Leaves are the particles' event times, eight to a cache line; each inner node holds the
/// earliest time of its eight children and whose it is, so the root block's earliest slot
/// is the earliest event.
///
/// The times are stored apart from the particles that hold them (blocks of eight `f64`, one
/// cache line; the winners of the inner nodes in blocks of eight `u32` beside them), so the
/// leaves — the level that misses the cache — take 8 bytes per particle rather than 16, and
/// the branching factor is eight rather than four: for N = 32 000 the tree has 5 levels in
/// 293 kB of times plus 18 kB of winners, where a four-way tree of (time, particle) nodes
/// has 8 levels in 680 kB. An update writes the leaf and replays the match of eight
/// siblings level by level (a branch-free tree of comparisons), stopping at the first
/// parent whose time and winner are unchanged (its ancestors are then unchanged too); the
/// earliest event is one match in the root block and one winner read. Without the winners
/// (times only) the earliest particle must be found by descending from the root, five
/// dependent reads and matches for N = 32 000 on the critical path of every event: fewer
/// instructions and cache misses in all, but no faster in the gas and three times slower
/// alone (measured in docs/performance.md). No allocation after construction, no stale
/// entries. Ties go to the lowest particle index.
///
/// Times must not be NaN (checked in debug builds); the engine sets none. At most 2³²
/// particles.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TournamentTree {
    particles: usize,
    /// All levels, leaves first: particle p is slot p % 8 of block p / 8; slot m % 8 of
    /// block m / 8 of level l + 1 is the earliest time in block m of level l. The last
    /// level is a single block, the root's children.
    blocks: Vec<Block>,
    /// For each inner block (those from `offsets[1]` on, in the same order), the particle
    /// whose time each slot holds.
    winners: Vec<[u32; 8]>,
    /// The index in `blocks` of each level's first block (0 for the leaves).
    offsets: Vec<usize>,
}

impl EventCalendar for TournamentTree {
    /// # Panics
    /// If `particles` exceeds 2³².
    fn with_particles(particles: usize) -> Self {
        let mut offsets = vec![0];
        let mut len = particles.max(1).div_ceil(8);
        let mut total = len;
        while len > 1 {
            offsets.push(total);
            len = len.div_ceil(8);
            total += len;
        }
        // Every time +∞, so every match is a tie, won by the first particle of the subtree
        // (node m of level l: particle m·8ˡ): consistent as built.
        let last = particles.saturating_sub(1);
        let bounds = offsets.iter().copied().chain([total]).collect::<Vec<_>>();
        let winners = (1..offsets.len())
            .flat_map(|l| {
                let span = 8usize.pow(l as u32);
                (0..bounds[l + 1] - bounds[l]).map(move |b| {
                    core::array::from_fn(|s| {
                        let first = ((8 * b + s) * span).min(last);
                        u32::try_from(first).expect("at most 2³² particles")
                    })
                })
            })
            .collect();
        Self {
            particles,
            blocks: vec![EMPTY; total],
            winners,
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
        // The block that changed: its index within its level and in `blocks`.
        let (mut b, mut at) = (particle / 8, particle / 8);
        self.blocks[at].0[particle % 8] = time;
        let inner = self.offsets.get(1).copied().unwrap_or(0);
        for (l, &offset) in self.offsets.iter().enumerate().skip(1) {
            let (earliest, slot) = self.blocks[at].earliest();
            let whose = if l == 1 {
                (8 * b + slot) as u32
            } else {
                self.winners[at - inner][slot]
            };
            let parent = offset + b / 8;
            let (t, w) = (
                &mut self.blocks[parent].0[b % 8],
                &mut self.winners[parent - inner][b % 8],
            );
            // Above an unchanged match nothing changes: stop early.
            if t.to_bits() == earliest.to_bits() && *w == whose {
                break;
            }
            (*t, *w) = (earliest, whose);
            (b, at) = (b / 8, parent);
        }
    }

    #[inline]
    fn earliest(&mut self) -> Option<(usize, f64)> {
        (self.particles > 0).then(|| {
            let root = self.offsets[self.offsets.len() - 1];
            let (time, slot) = self.blocks[root].earliest();
            let particle = match self.offsets.get(1) {
                Some(&inner) => self.winners[root - inner][slot] as usize,
                None => slot,
            };
            (particle, time)
        })
    }

    /// The winner of the root block's second-earliest slot: the earliest event outside the
    /// eighth of the particles that holds the earliest one, so the next event unless that
    /// eighth holds it too or the earliest event's processing predicts an earlier one.
    #[inline]
    fn likely_next(&self) -> Option<usize> {
        let root = self.offsets[self.offsets.len() - 1];
        let block = &self.blocks[root];
        let (_, first) = block.earliest();
        let mut second = Block(block.0);
        second.0[first] = f64::INFINITY;
        let (time, slot) = second.earliest();
        if time == f64::INFINITY {
            return None;
        }
        Some(match self.offsets.get(1) {
            Some(&inner) => self.winners[root - inner][slot] as usize,
            None => slot,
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
    /// The earliest of the eight and its slot, the first on ties: a tree of comparisons,
    /// three deep, without branches (`<` on non-NaN times maps to `minsd` and `cmov`).
    #[inline]
    fn earliest(&self) -> (f64, usize) {
        #[inline]
        fn first(a: (f64, usize), b: (f64, usize)) -> (f64, usize) {
            if b.0 < a.0 { b } else { a }
        }
        let t = &self.0;
        let pair = |k: usize| first((t[k], k), (t[k + 1], k + 1));
        first(first(pair(0), pair(2)), first(pair(4), pair(6)))
    }
}

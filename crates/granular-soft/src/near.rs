//! The near list: the entries of the Verlet list whose gap was below a thinner skin at its
//! last build, the only entries the force pass looks at.
//!
//! A Verlet list needs a skin thick enough that rebuilding it from the cells (the costly
//! part: sorting into cells, testing ~6 candidates per stored pair, carrying histories) is
//! rare; but then about half its entries are apart, and the force pass pays for measuring
//! them every step. The near list is a Verlet list of the Verlet list: rebuilt from it by one
//! flat pass when some particle has moved half the near skin, it holds the entries that can
//! touch before then. The argument is the Verlet list's own, one level down: a pair whose gap
//! exceeded the near skin at the near build cannot touch until the two have moved that far
//! together, and the engine rebuilds the near list before any particle has moved half of
//! it. Nothing is approximated: the force pass sees every touching pair.
//!
//! Displacements are measured once per step, from the near build's positions; the Verlet
//! list's own criterion uses them plus the largest displacement between its build and the
//! near build (the triangle inequality), so one pass over the particles serves both.

use granular_core::Vector;
use granular_scene::Boundaries;

use crate::neighbour::image_drift;

/// Entries per block of a near build (a power of two: the index into a block's scratch
/// then needs no bounds check).
const BLOCK: usize = 4096;

/// A near entry: its Verlet-list entry, its two particles and image, in one 16-byte record
/// so that the force pass streams through them.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct NearPair {
    pub(crate) entry: u32,
    pub(crate) i: u32,
    pub(crate) j: u32,
    pub(crate) image: u8,
}

/// The entries of a Verlet list within the near skin.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct NearList<V> {
    /// Near skin: an entry is kept when its gap is below it.
    skin: f64,
    /// The near entries, in increasing order of their Verlet-list entry.
    pub(crate) pairs: Vec<NearPair>,
    // Scratch of a build: one block's entries, kept ones first.
    block: Vec<NearPair>,
    /// Positions at the near build.
    reference: Vec<V>,
    built_at: f64,
    /// Largest displacement between the Verlet list's build and this one.
    lag: f64,
    builds: u64,
}

impl<V: Vector> NearList<V> {
    /// An empty near list with near skin `skin`.
    pub(crate) fn new(skin: f64) -> Self {
        Self {
            skin,
            pairs: Vec::new(),
            block: Vec::new(),
            reference: Vec::new(),
            built_at: 0.0,
            lag: 0.0,
            builds: 0,
        }
    }

    /// The near skin.
    pub(crate) fn skin(&self) -> f64 {
        self.skin
    }

    /// Number of near builds.
    pub(crate) fn builds(&self) -> u64 {
        self.builds
    }

    /// Number of near entries.
    pub(crate) fn len(&self) -> usize {
        self.pairs.len()
    }

    /// Largest displacement since the near build.
    pub(crate) fn max_displacement(&self, positions: &[V]) -> f64 {
        largest_displacement(positions, &self.reference)
    }

    /// Largest displacement between the Verlet list's build and the near build.
    pub(crate) fn lag(&self) -> f64 {
        self.lag
    }

    /// Relative drift of the sliding images since the near build (0 without Lees–Edwards).
    pub(crate) fn image_drift(&self, b: &Boundaries<V>, t: f64) -> f64 {
        image_drift(b, t - self.built_at)
    }

    /// Rebuilds from the Verlet list's columns at time `t`: `shift` holds the image shifts
    /// at `t`, `verlet_reference` the positions at the Verlet build. Entries left out are
    /// apart, so their stored histories are marked stale in `live`.
    #[allow(clippy::too_many_arguments)]
    #[inline(never)]
    pub(crate) fn build(
        &mut self,
        positions: &[V],
        radii: &[f64],
        columns: (&[u32], &[u32], &[u8]),
        shift: &[V],
        live: &mut [bool],
        verlet_reference: &[V],
        t: f64,
    ) {
        let (row, partner, image) = columns;
        let entries = row
            .len()
            .min(partner.len())
            .min(image.len())
            .min(live.len());
        let n = positions.len().min(radii.len());
        let (x, radii) = (&positions[..n], &radii[..n]);
        self.pairs.clear();
        self.block.resize(BLOCK, NearPair::default());
        let Some(block) = self.block.first_chunk_mut::<BLOCK>() else {
            return;
        };
        // Blocks of entries, compacted without a branch (about three entries in four stay,
        // in no order a branch predictor learns): every entry is written at the end of the
        // block's kept ones, which advances only for a kept entry.
        for base in (0..entries).step_by(BLOCK) {
            let run = base..(base + BLOCK).min(entries);
            let columns = row[run.clone()]
                .iter()
                .zip(&partner[run.clone()])
                .zip(&image[run.clone()])
                .zip(&mut live[run.clone()]);
            let mut k = 0;
            for (p, (((&i, &j), &img), live)) in run.zip(columns) {
                let (iu, ju) = (i as usize, j as usize);
                let (Some(&s), true) = (shift.get(img as usize), iu < n && ju < n) else {
                    continue;
                };
                let reach = radii[iu] + radii[ju] + self.skin;
                let r2 = (x[iu] - x[ju] - s).length_squared();
                // A NaN separation is kept: the force pass then ignores it and the run's
                // finiteness check reports the particle.
                let keep = r2 < reach * reach || r2.is_nan();
                block[k % BLOCK] = NearPair {
                    entry: p as u32,
                    i,
                    j,
                    image: img,
                };
                // Left out, the pair is apart: its stored history is stale.
                *live &= keep;
                k += usize::from(keep);
            }
            self.pairs.extend_from_slice(&block[..k]);
        }
        self.reference.clear();
        self.reference.extend_from_slice(positions);
        self.lag = largest_displacement(positions, verlet_reference);
        self.built_at = t;
        self.builds += 1;
    }
}

/// The largest distance between corresponding positions of `now` and `then`.
fn largest_displacement<V: Vector>(now: &[V], then: &[V]) -> f64 {
    now.iter()
        .zip(then)
        .map(|(&p, &r)| (p - r).length_squared())
        .fold(0.0, f64::max)
        .sqrt()
}

//! Mass around centres: what the sandbox and the sampled correlation function share.
//!
//! Distances from each centre to the points within the largest radius are binned on a
//! geometric series of radii; bin k holds the points with `edges[k−1] < d ≤ edges[k]` (bin 0
//! everything up to `edges[0]`, the centre itself included).

use granular_core::{Vector, rng};
use rand::RngExt;

use crate::error::FractalError;
use crate::geometry::SetGeometry;
use crate::tree::KdTree;

/// Centres are split round-robin into this many batches for the sampling error.
pub(crate) const BATCHES: usize = 8;

/// Geometric bin edges with O(1) lookup by squared distance.
#[derive(Debug, Clone)]
pub(crate) struct Bins {
    pub edges: Vec<f64>,
    pub squared: Vec<f64>,
    log2_first: f64,
    per_log2: f64,
}

/// log₂ x for positive normal x, to within 0.09: the exponent plus the mantissa taken as
/// linear (log₂(1 + m) ≈ m). Only a first guess; the stored edges decide.
#[inline]
fn rough_log2(x: f64) -> f64 {
    let bits = x.to_bits();
    let exponent = ((bits >> 52) & 0x7ff) as f64 - 1023.0;
    let mantissa = (bits & ((1u64 << 52) - 1)) as f64 / (1u64 << 52) as f64;
    exponent + mantissa
}

impl Bins {
    pub fn new(edges: Vec<f64>) -> Self {
        let n = edges.len();
        let squared: Vec<f64> = edges.iter().map(|e| e * e).collect();
        let log2_first = squared[0].log2();
        let per_log2 = (n - 1) as f64 / (squared[n - 1].log2() - log2_first);
        Self {
            edges,
            squared,
            log2_first,
            per_log2,
        }
    }

    /// The bin of squared distance `d2`, or `None` beyond the last edge.
    #[inline]
    pub fn of(&self, d2: f64) -> Option<usize> {
        let last = self.squared.len() - 1;
        if d2 > self.squared[last] {
            return None;
        }
        if d2 <= self.squared[0] {
            return Some(0);
        }
        // The ceiling by a cast (the guess is non-negative): `f64::ceil` is a call into libm
        // on targets without SSE4.1, and this lookup runs once per pair.
        let guess = ((rough_log2(d2) - self.log2_first) * self.per_log2).max(0.0);
        let whole = guess as usize;
        let mut k = (whole + usize::from((whole as f64) < guess)).min(last);
        while k > 0 && d2 <= self.squared[k - 1] {
            k -= 1;
        }
        while d2 > self.squared[k] {
            k += 1;
        }
        Some(k)
    }
}

/// Fewer valid centres than this at a scale and the scale is dropped.
pub(crate) const MIN_CENTRES: usize = 8;

/// Centres and how far each may reach.
#[derive(Debug, Clone)]
pub(crate) struct Centres {
    /// Indices of the centre points.
    pub index: Vec<usize>,
    /// For each centre, the largest bin whose ball stays inside the set's extent.
    pub reach: Vec<usize>,
    /// √(1 − n/N) for n centres drawn from N candidates (0 if all were taken).
    pub population: f64,
}

/// Centres drawn uniformly from the points whose smallest ball stays inside the set's
/// extent: all of them if `count` covers them, else a random subset.
pub(crate) fn sample_centres<V: Vector>(
    method: &'static str,
    geometry: &SetGeometry<V>,
    positions: &[V],
    bins: &Bins,
    count: usize,
    seed: u64,
) -> Result<Centres, FractalError> {
    sample_centres_by(method, positions, bins, count, seed, |p| {
        reach(geometry, p, &bins.edges)
    })
}

/// Centres drawn uniformly from the points with a reach, `reach(p)` being the largest bin
/// whose ball about `p` is allowed (`None`: the point is no centre).
pub(crate) fn sample_centres_by<V: Vector>(
    method: &'static str,
    positions: &[V],
    bins: &Bins,
    count: usize,
    seed: u64,
    reach: impl Fn(V) -> Option<usize>,
) -> Result<Centres, FractalError> {
    // One bit per point marks the candidates: a list of them would take 16 bytes a point.
    let mut is_candidate = vec![0u64; positions.len().div_ceil(64)];
    let mut total = 0;
    for (i, &p) in positions.iter().enumerate() {
        if reach(p).is_some() {
            is_candidate[i / 64] |= 1 << (i % 64);
            total += 1;
        }
    }
    if total < MIN_CENTRES {
        return Err(FractalError::TooFewCentres {
            method,
            got: total,
            min: MIN_CENTRES,
            radius: bins.edges[0],
        });
    }
    let candidates = (0..positions.len()).filter(|&i| is_candidate[i / 64] >> (i % 64) & 1 == 1);
    let (index, population): (Vec<usize>, f64) = if count >= total {
        (candidates.collect(), 0.0)
    } else {
        let chosen = partial_shuffle(total, count, seed);
        let mut index = vec![0; count];
        let mut by_rank: Vec<usize> = (0..count).collect();
        by_rank.sort_unstable_by_key(|&k| chosen[k]);
        let mut wanted = by_rank.iter().peekable();
        for (rank, i) in candidates.enumerate() {
            while let Some(&&k) = wanted.peek().filter(|&&&k| chosen[k] == rank) {
                index[k] = i;
                wanted.next();
            }
            if wanted.peek().is_none() {
                break;
            }
        }
        (index, (1.0 - count as f64 / total as f64).sqrt())
    };
    let reach = index
        .iter()
        .map(|&i| reach(positions[i]).unwrap_or(0))
        .collect();
    Ok(Centres {
        index,
        reach,
        population,
    })
}

/// The first `count` entries of 0‥`total` after the first `count` steps of a Fisher–Yates
/// shuffle (step i swaps entry i with a uniform entry of i‥`total`), in O(count) memory:
/// only the entries a swap has moved are stored.
fn partial_shuffle(total: usize, count: usize, seed: u64) -> Vec<usize> {
    let mut rng = rng::stream(seed, 0);
    let mut moved = std::collections::HashMap::with_capacity(2 * count);
    (0..count)
        .map(|i| {
            let j = rng.random_range(i..total);
            let at = |k: usize, moved: &std::collections::HashMap<usize, usize>| {
                moved.get(&k).copied().unwrap_or(k)
            };
            let (at_i, at_j) = (at(i, &moved), at(j, &moved));
            // Entry i is final after its step (later steps swap only entries above it).
            moved.insert(j, at_i);
            at_j
        })
        .collect()
}

/// The largest bin k whose ball of radius `edges[k]` around `p` stays inside the set's
/// extent, or `None` if not even the first does (see [`SetGeometry::inside`]).
fn reach<V: Vector>(geometry: &SetGeometry<V>, p: V, edges: &[f64]) -> Option<usize> {
    edges.iter().rposition(|&r| geometry.inside(p, r))
}

/// Calls `each(batch, histogram)` for every centre with the histogram of its distances, up
/// to the bin it reaches (the slice's length).
pub(crate) fn for_each_centre<V: Vector>(
    positions: &[V],
    tree: &KdTree<'_, V>,
    centres: &Centres,
    bins: &Bins,
    mut each: impl FnMut(usize, &[u64]),
) {
    let mut hist = vec![0u64; bins.edges.len()];
    for (j, (&c, &k)) in centres.index.iter().zip(&centres.reach).enumerate() {
        hist.fill(0);
        tree.shell_counts(positions[c], bins, k, &mut hist);
        each(j % BATCHES, &hist[..=k]);
    }
}

/// Per-batch sums of a per-bin quantity over the centres, with the number of centres that
/// reached each bin.
#[derive(Debug, Clone)]
pub(crate) struct BatchSums {
    pub sums: Vec<Vec<f64>>,
    pub counts: Vec<Vec<usize>>,
}

impl BatchSums {
    pub fn new(bins: usize, centres: usize) -> Self {
        let b = centres.min(BATCHES);
        Self {
            sums: vec![vec![0.0; bins]; b],
            counts: vec![vec![0; bins]; b],
        }
    }

    /// Adds one centre's values (as far as it reaches) to batch `b`.
    pub fn add(&mut self, b: usize, values: impl IntoIterator<Item = f64>) {
        for (k, v) in values.into_iter().enumerate() {
            self.sums[b][k] += v;
            self.counts[b][k] += 1;
        }
    }

    /// Means over all batches, and the number of centres behind each.
    pub fn overall(&self) -> (Vec<f64>, Vec<usize>) {
        let k = self.sums[0].len();
        (0..k)
            .map(|j| {
                let n: usize = self.counts.iter().map(|c| c[j]).sum();
                let s: f64 = self.sums.iter().map(|s| s[j]).sum();
                (s / n as f64, n)
            })
            .unzip()
    }

    /// Means of each batch (NaN where a batch has no centre).
    pub fn per_batch(&self) -> Vec<Vec<f64>> {
        self.sums
            .iter()
            .zip(&self.counts)
            .map(|(s, c)| s.iter().zip(c).map(|(&s, &n)| s / n as f64).collect())
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bins_put_edges_in_the_lower_bin() {
        let b = Bins::new(crate::scales::geometric(1.0, 8.0, 4)); // 1, 2, 4, 8
        let of = |d: f64| b.of(d * d);
        assert_eq!(of(0.0), Some(0));
        assert_eq!(of(1.0), Some(0));
        assert_eq!(of(1.0000001), Some(1));
        assert_eq!(of(2.0), Some(1));
        assert_eq!(of(3.9), Some(2));
        assert_eq!(of(8.0), Some(3));
        assert_eq!(of(8.0000001), None);
        // Against a linear search over many distances.
        for i in 1..2000 {
            let d = 0.0091 * f64::from(i);
            let expected = b.edges.iter().position(|&e| d <= e);
            assert_eq!(of(d), expected, "d = {d}");
        }
    }

    /// Against the shuffle of a whole list by swaps, with the same random stream.
    #[test]
    fn partial_shuffle_is_the_shuffle_of_the_whole_list() {
        for (total, count, seed) in [(10, 3, 1), (1000, 999, 2), (5000, 64, 3), (9, 9, 4)] {
            let mut list: Vec<usize> = (0..total).collect();
            let mut rng = rng::stream(seed, 0);
            for i in 0..count {
                let j = rng.random_range(i..total);
                list.swap(i, j);
            }
            assert_eq!(partial_shuffle(total, count, seed), list[..count]);
        }
    }
}

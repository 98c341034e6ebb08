//! A k-d tree of the points that counts whole nodes at once: the kernel of the sandbox, the
//! correlation function's exact pair counts and the fixed-mass balls.
//!
//! The points are reordered so that every node holds a contiguous run of them, with the
//! tight box around that run (median splits along the box's longest side, leaves of at most
//! [`LEAF`] points). A node whose distances from a centre all fall in one shell of a
//! geometric series is counted in one step instead of point by point; only nodes that a
//! shell edge cuts are opened. The box bounds are computed with the same floating-point
//! operations, in the same order, as a point's squared distance (a difference per axis,
//! squared and summed), and each of them is monotone, so every point's computed d² lies
//! between its node's computed bounds: a node assigned to one shell holds exactly the points
//! that a point-by-point count would put there.

use granular_core::Vector;

use crate::radial::Bins;

/// Largest number of points in a leaf of a tree whose points are copied in tree order.
const LEAF: usize = 12;

/// Largest number of points in a leaf of a tree read through its index (above
/// [`COPY_LIMIT`]): leaves gathered point by point cost little more when larger, and the
/// nodes of 6.4·10⁷ points take a quarter of the memory of leaves of [`LEAF`].
const LEAF_UNCOPIED: usize = 32;

/// One node: a run of points and the box holding them (indices as `u32`: the tree holds at
/// most 2³² points, and the nodes are the tree's largest part after the index).
#[derive(Debug, Clone, Copy)]
struct Node<V> {
    lo: V,
    hi: V,
    start: u32,
    end: u32,
    /// Index of the right child; the left child follows the node. 0 for a leaf.
    right: u32,
}

impl<V: Vector> Node<V> {
    fn len(&self) -> usize {
        (self.end - self.start) as usize
    }

    fn range(&self) -> core::ops::Range<usize> {
        self.start as usize..self.end as usize
    }

    fn right(&self) -> usize {
        self.right as usize
    }

    fn is_leaf(&self) -> bool {
        self.right == 0
    }

    /// Bounds on the computed squared distance of the node's points from `c`.
    #[inline]
    fn reach_from(&self, c: V) -> (f64, f64) {
        let near = (self.lo - c).max(c - self.hi).max(V::ZERO);
        let far = (c - self.lo).max(self.hi - c);
        (near.length_squared(), far.length_squared())
    }

    /// Bounds on the computed squared distance between the points of two nodes.
    #[inline]
    fn reach_to(&self, other: &Self) -> (f64, f64) {
        let near = (self.lo - other.hi).max(other.lo - self.hi).max(V::ZERO);
        let far = (self.hi - other.lo).max(other.hi - self.lo);
        (near.length_squared(), far.length_squared())
    }
}

/// What a shell query adds: a whole node (its index in the tree), or one point (its place
/// in the tree order).
enum Hit<'a, V> {
    Node(usize, &'a Node<V>),
    Point(usize),
}

/// Sets of up to this many points are copied in tree order (384 MiB of 3D points at most), so
/// that leaves read contiguous runs; a larger set is read through the index, which bounds the
/// tree's memory to the index and the nodes.
const COPY_LIMIT: usize = 1 << 24;

/// The tree: the points (in tree order if copied), their original indices, and the nodes
/// (root first).
#[derive(Debug, Clone)]
pub(crate) struct KdTree<'a, V> {
    positions: &'a [V],
    /// The points in tree order; empty above [`COPY_LIMIT`].
    points: Vec<V>,
    index: Vec<u32>,
    nodes: Vec<Node<V>>,
    /// Point weights in tree order (empty if the tree carries none).
    weights: Vec<f64>,
    /// Total weight of each node's points (empty if the tree carries no weights).
    node_weights: Vec<f64>,
}

impl<'a, V: Vector> KdTree<'a, V> {
    /// The tree of `positions` (at most 2³² points), in O(N log N).
    pub fn new(positions: &'a [V]) -> Self {
        Self::build(positions, positions.len() <= COPY_LIMIT)
    }

    /// The tree, with the points copied in tree order or not.
    fn build(positions: &'a [V], copy: bool) -> Self {
        let leaf = if copy { LEAF } else { LEAF_UNCOPIED };
        // Reserved to the exact bound: growing the vector would hold two copies at once.
        let mut nodes = Vec::with_capacity(node_bound(positions.len(), leaf));
        let (points, index) = if copy {
            let mut items: Vec<(V, u32)> = positions
                .iter()
                .enumerate()
                .map(|(i, &p)| (p, i as u32))
                .collect();
            split(&mut items, &|t: &(V, u32)| t.0, leaf, 0, &mut nodes);
            items.into_iter().unzip()
        } else {
            let mut index: Vec<u32> = (0..positions.len() as u32).collect();
            split(
                &mut index,
                &|&j: &u32| positions[j as usize],
                leaf,
                0,
                &mut nodes,
            );
            (Vec::new(), index)
        };
        Self {
            positions,
            points,
            index,
            nodes,
            weights: Vec::new(),
            node_weights: Vec::new(),
        }
    }

    /// The points of `node`, from the copy or gathered into `buffer`.
    #[inline]
    fn run<'b>(&'b self, node: &Node<V>, buffer: &'b mut Vec<V>) -> &'b [V] {
        if self.points.is_empty() {
            buffer.clear();
            buffer.extend(
                self.index[node.range()]
                    .iter()
                    .map(|&j| self.positions[j as usize]),
            );
            buffer
        } else {
            &self.points[node.range()]
        }
    }

    /// The tree of `positions` carrying `weights` (one per point): node weights are summed
    /// leaves first, so that a whole node adds its weight in one step.
    pub fn weighted(positions: &'a [V], weights: &[f64]) -> Self {
        let mut tree = Self::new(positions);
        tree.weights = tree.index.iter().map(|&j| weights[j as usize]).collect();
        tree.node_weights = vec![0.0; tree.nodes.len()];
        for i in (0..tree.nodes.len()).rev() {
            let node = tree.nodes[i];
            tree.node_weights[i] = if node.is_leaf() {
                tree.weights[node.range()].iter().sum()
            } else {
                tree.node_weights[i + 1] + tree.node_weights[node.right()]
            };
        }
        tree
    }

    /// Adds to `hist[k]` the number of points in shell k of `bins` around `c` (bin k: d² in
    /// (edges[k−1]², edges[k]²], bin 0 from 0), for the shells up to `last` inclusive.
    pub fn shell_counts(&self, c: V, bins: &Bins, last: usize, hist: &mut [u64]) {
        self.shells(c, bins, last, |k, hit| {
            hist[k] += match hit {
                Hit::Node(_, node) => node.len() as u64,
                Hit::Point(_) => 1,
            };
        });
    }

    /// As [`KdTree::shell_counts`], the weights of the points (a [`KdTree::weighted`] tree).
    pub fn shell_weights(&self, c: V, bins: &Bins, last: usize, hist: &mut [f64]) {
        self.shells(c, bins, last, |k, hit| {
            hist[k] += match hit {
                Hit::Node(i, _) => self.node_weights[i],
                Hit::Point(i) => self.weights[i],
            };
        });
    }

    /// Calls `add(k, hit)` for every node all in shell k and every other point in shell k,
    /// for the shells up to `last`.
    fn shells(&self, c: V, bins: &Bins, last: usize, mut add: impl FnMut(usize, Hit<'_, V>)) {
        let outer = bins.squared[last];
        let mut buffer = Vec::new();
        let mut stack = vec![0usize];
        while let Some(i) = stack.pop() {
            let node = &self.nodes[i];
            let (near, far) = node.reach_from(c);
            if near > outer {
                continue;
            }
            // far ≥ near lies in near's shell a exactly when far ≤ r_a²: one lookup a node.
            if far <= outer
                && let Some(a) = bins.of(near)
                && far <= bins.squared[a]
            {
                add(a, Hit::Node(i, node));
            } else if node.is_leaf() {
                for (k, &p) in self.run(node, &mut buffer).iter().enumerate() {
                    let d2 = (p - c).length_squared();
                    if d2 <= outer
                        && let Some(b) = bins.of(d2)
                    {
                        add(b, Hit::Point(node.start as usize + k));
                    }
                }
            } else {
                stack.push(node.right());
                stack.push(i + 1);
            }
        }
    }

    /// Calls `f(j, d², w)` for every point `j` (original index, weight w) with
    /// `inner` < d² ≤ `outer` from `c` (a [`KdTree::weighted`] tree).
    pub fn for_each_in_shell(
        &self,
        c: V,
        inner: f64,
        outer: f64,
        mut f: impl FnMut(usize, f64, f64),
    ) {
        let mut buffer = Vec::new();
        let mut stack = vec![0usize];
        while let Some(i) = stack.pop() {
            let node = &self.nodes[i];
            let (near, far) = node.reach_from(c);
            if near > outer || far <= inner {
                continue;
            }
            if node.is_leaf() {
                for (k, &p) in (node.start as usize..).zip(self.run(node, &mut buffer)) {
                    let d2 = (p - c).length_squared();
                    if d2 > inner && d2 <= outer {
                        f(self.index[k] as usize, d2, self.weights[k]);
                    }
                }
            } else {
                stack.push(node.right());
                stack.push(i + 1);
            }
        }
    }

    /// Adds 2 to `pairs[k]` for every unordered pair of distinct points at squared distance
    /// in shell k of `bins`, for the shells up to `last` inclusive (dual-tree traversal).
    pub fn pair_counts(&self, bins: &Bins, last: usize, pairs: &mut [f64]) {
        let outer = bins.squared[last];
        // Whole node pairs by shell; point pairs by edge, cumulatively (d² ≤ edge²).
        let mut nodes = vec![0u64; last + 1];
        let shell = |d2: f64| if d2 <= outer { bins.of(d2) } else { None };
        let mut within = PairTally::new(&bins.squared[..=last]);
        let (mut run_a, mut run_b) = (Vec::new(), Vec::new());
        let mut stack = vec![(0usize, 0usize)];
        while let Some((i, j)) = stack.pop() {
            let (a, b) = (&self.nodes[i], &self.nodes[j]);
            let (near, far) = a.reach_to(b);
            if near > outer {
                continue;
            }
            let first = shell(near).unwrap_or(0);
            if far <= bins.squared[first] {
                let n = if i == j {
                    a.len() * (a.len() - 1) / 2
                } else {
                    a.len() * b.len()
                };
                nodes[first] += n as u64;
            } else if a.is_leaf() && b.is_leaf() {
                let others = self.run(b, &mut run_b);
                within.start(first, shell(far).unwrap_or(last + 1));
                for (k, &p) in self.run(a, &mut run_a).iter().enumerate() {
                    within.add(p, if i == j { &others[k + 1..] } else { others });
                }
                within.finish();
            } else if i == j {
                stack.push((i + 1, i + 1));
                stack.push((a.right(), a.right()));
                stack.push((i + 1, a.right()));
            } else if b.is_leaf() || (!a.is_leaf() && a.len() >= b.len()) {
                stack.push((i + 1, j));
                stack.push((a.right(), j));
            } else {
                stack.push((i, j + 1));
                stack.push((i, b.right()));
            }
        }
        let (mut inner, mut all) = (0, 0);
        for (k, (&n, &w)) in nodes.iter().zip(&within.cumulative).enumerate() {
            // Pairs of leaf pairs that lie wholly within edge k, tallied once at the first.
            all += within.wholly_within[k];
            pairs[k] += 2.0 * (n + w + all - inner) as f64;
            inner = w + all;
        }
    }
}

/// Point pairs of leaf pairs counted by edge, cumulatively. A leaf pair whose squared
/// distances all lie in shells `first` ..= `beyond` (its bounds' shells; `beyond` past the
/// last edge if its far bound is) is compared only with the edges between: below edge
/// `first` it has no pair, and from edge `beyond` on it has all of them, tallied once in
/// `wholly_within[beyond]`. Comparing each d² with those few edges has no data-dependent
/// branch, which makes it faster than a shell lookup per pair.
struct PairTally<'a> {
    squared: &'a [f64],
    /// `cumulative[k]`: pairs with d² ≤ `squared[k]` compared with edge k.
    cumulative: Vec<u64>,
    /// `wholly_within[k]`: pairs of the leaf pairs all within edge k but not edge k − 1.
    wholly_within: Vec<u64>,
    /// The squared distances of the current leaf pair.
    d2: Vec<f64>,
    first: usize,
    beyond: usize,
}

impl<'a> PairTally<'a> {
    fn new(squared: &'a [f64]) -> Self {
        Self {
            squared,
            cumulative: vec![0; squared.len()],
            wholly_within: vec![0; squared.len()],
            d2: Vec::with_capacity(LEAF_UNCOPIED * LEAF_UNCOPIED),
            first: 0,
            beyond: 0,
        }
    }

    /// Starts a leaf pair whose d² lie in shells `first` ..= `beyond`.
    #[inline]
    fn start(&mut self, first: usize, beyond: usize) {
        self.d2.clear();
        (self.first, self.beyond) = (first, beyond);
    }

    /// Adds the pairs of `p` with each of `others` to the leaf pair.
    #[inline]
    fn add<V: Vector>(&mut self, p: V, others: &[V]) {
        self.d2
            .extend(others.iter().map(|&q| (p - q).length_squared()));
    }

    /// Tallies the leaf pair.
    #[inline]
    fn finish(&mut self) {
        let compared = self.first..self.beyond.min(self.squared.len());
        for (c, &edge) in self.cumulative[compared.clone()]
            .iter_mut()
            .zip(&self.squared[compared])
        {
            *c += self.d2.iter().map(|&d| u64::from(d <= edge)).sum::<u64>();
        }
        if let Some(w) = self.wholly_within.get_mut(self.beyond) {
            *w += self.d2.len() as u64;
        }
    }
}

/// The number of nodes of a tree of `n` points with leaves of at most `leaf` points if
/// every split happens (a split stops early only where all points coincide on its axis).
fn node_bound(n: usize, leaf: usize) -> usize {
    // Halving sizes n/2^k leave at most two distinct sizes per level, ⌊m/2⌋ and ⌈m/2⌉.
    let mut level = vec![(n, 1usize)];
    let mut total = 0;
    while !level.is_empty() {
        let mut next: Vec<(usize, usize)> = Vec::with_capacity(2);
        for (m, copies) in level {
            total += copies;
            if m > leaf {
                for half in [m / 2, m - m / 2] {
                    match next.iter_mut().find(|(size, _)| *size == half) {
                        Some((_, c)) => *c += copies,
                        None => next.push((half, copies)),
                    }
                }
            }
        }
        level = next;
    }
    total
}

/// Builds the subtree of `items` (which start at `offset` in the tree order, `at` giving an
/// item's position) into `nodes`, with leaves of at most `leaf` points.
fn split<V: Vector, T>(
    items: &mut [T],
    at: &impl Fn(&T) -> V,
    leaf: usize,
    offset: usize,
    nodes: &mut Vec<Node<V>>,
) {
    let (lo, hi) = items.iter().fold(
        (V::splat(f64::INFINITY), V::splat(f64::NEG_INFINITY)),
        |(l, h), t| (l.min(at(t)), h.max(at(t))),
    );
    let here = nodes.len();
    nodes.push(Node {
        lo,
        hi,
        start: offset as u32,
        end: (offset + items.len()) as u32,
        right: 0,
    });
    let extent = hi - lo;
    let axis = (0..V::DIM)
        .max_by(|&a, &b| extent.get(a).total_cmp(&extent.get(b)))
        .unwrap_or(0);
    if items.len() <= leaf || extent.get(axis) <= 0.0 {
        return;
    }
    let mid = items.len() / 2;
    // Finite coordinates (the estimators validate them): a plain comparison orders them,
    // cheaper than `total_cmp` (callgrind, the 2D 10⁶-particle DLA cluster: its tree 1.19·10⁹
    // → 0.90·10⁹ instructions, the whole sandbox estimate 3.44·10⁹ → 3.15·10⁹).
    items.select_nth_unstable_by(mid, |x, y| {
        at(x)
            .get(axis)
            .partial_cmp(&at(y).get(axis))
            .unwrap_or(core::cmp::Ordering::Equal)
    });
    let (left, right) = items.split_at_mut(mid);
    split(left, at, leaf, offset, nodes);
    nodes[here].right = nodes.len() as u32;
    split(right, at, leaf, offset + mid, nodes);
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DVec2, DVec3};
    use proptest::prelude::*;

    /// Shell of squared distance `d2` by a linear search over the squared edges.
    fn shell(squared: &[f64], d2: f64) -> Option<usize> {
        squared.iter().position(|&e| d2 <= e)
    }

    fn bins() -> Bins {
        Bins::new(crate::scales::geometric(0.05, 0.6, 7))
    }

    /// Points on a coarse lattice (many exact ties with the shell edges) and scattered.
    fn scene(raw: &[(u8, u8, u8)], lattice: bool) -> Vec<DVec3> {
        raw.iter()
            .map(|&(x, y, z)| {
                let v = DVec3::new(f64::from(x), f64::from(y), f64::from(z));
                if lattice {
                    (v / 16.0).floor() * 0.05
                } else {
                    v / 255.0
                }
            })
            .collect()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        /// Shell counts around every point and all pair counts equal the brute-force counts
        /// over every point and every pair.
        #[test]
        fn node_counts_equal_point_by_point_counts(
            raw in prop::collection::vec((any::<u8>(), any::<u8>(), any::<u8>()), 2..300),
            lattice in any::<bool>(),
            copy in any::<bool>(),
            last in 0usize..7,
        ) {
            let points = scene(&raw, lattice);
            let b = bins();
            // Both ways of reading the points: copied in tree order, or through the index.
            let tree = KdTree::build(&points, copy);
            let sq = &b.squared;
            for &c in points.iter().step_by(7) {
                let mut got = vec![0u64; 7];
                tree.shell_counts(c, &b, last, &mut got);
                let mut want = vec![0u64; 7];
                for &p in &points {
                    if let Some(k) = shell(&sq[..=last], (p - c).length_squared()) {
                        want[k] += 1;
                    }
                }
                prop_assert_eq!(got, want);
            }
            let mut got = vec![0.0; 7];
            tree.pair_counts(&b, last, &mut got);
            let mut want = vec![0.0; 7];
            for i in 0..points.len() {
                for j in i + 1..points.len() {
                    if let Some(k) = shell(&sq[..=last], (points[i] - points[j]).length_squared()) {
                        want[k] += 2.0;
                    }
                }
            }
            prop_assert_eq!(got, want);
        }
    }

    /// The reserved bound against the nodes a tree of distinct points builds.
    #[test]
    fn node_bound_is_the_node_count_of_distinct_points() {
        for n in [1, 12, 13, 100, 1000, 4097] {
            let points: Vec<DVec2> = (0..n)
                .map(|i| DVec2::new(f64::from(i), f64::from(i * 7 % 13)))
                .collect();
            for copy in [true, false] {
                let tree = KdTree::build(&points, copy);
                let leaf = if copy { LEAF } else { LEAF_UNCOPIED };
                assert_eq!(tree.nodes.len(), node_bound(n as usize, leaf), "{n} {copy}");
            }
        }
    }

    #[test]
    fn coincident_points_make_one_leaf() {
        let points = vec![DVec2::ONE; 100];
        let tree = KdTree::new(&points);
        assert_eq!(tree.nodes.len(), 1);
        let b = bins();
        let mut pairs = vec![0.0; 7];
        tree.pair_counts(&b, 6, &mut pairs);
        assert_eq!(pairs[0] as u64, 100 * 99);
    }
}

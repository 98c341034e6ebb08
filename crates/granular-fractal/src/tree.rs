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

/// Largest number of points in a leaf.
const LEAF: usize = 12;

/// One node: a run of points and the box holding them.
#[derive(Debug, Clone, Copy)]
struct Node<V> {
    lo: V,
    hi: V,
    start: usize,
    end: usize,
    /// Index of the right child; the left child follows the node. 0 for a leaf.
    right: usize,
    /// Total weight of the node's points (0 if the tree carries no weights).
    weight: f64,
}

impl<V: Vector> Node<V> {
    fn len(&self) -> usize {
        self.end - self.start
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

/// What a shell query adds: a whole node, or one point (its place in the tree order).
enum Hit<'a, V> {
    Node(&'a Node<V>),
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
}

impl<'a, V: Vector> KdTree<'a, V> {
    /// The tree of `positions` (at most 2³² points), in O(N log N).
    pub fn new(positions: &'a [V]) -> Self {
        Self::build(positions, positions.len() <= COPY_LIMIT)
    }

    /// The tree, with the points copied in tree order or not.
    fn build(positions: &'a [V], copy: bool) -> Self {
        let mut nodes = Vec::with_capacity(2 * positions.len() / LEAF + 1);
        let (points, index) = if copy {
            let mut items: Vec<(V, u32)> = positions
                .iter()
                .enumerate()
                .map(|(i, &p)| (p, i as u32))
                .collect();
            split(&mut items, &|t: &(V, u32)| t.0, 0, &mut nodes);
            items.into_iter().unzip()
        } else {
            let mut index: Vec<u32> = (0..positions.len() as u32).collect();
            split(&mut index, &|&j: &u32| positions[j as usize], 0, &mut nodes);
            (Vec::new(), index)
        };
        Self {
            positions,
            points,
            index,
            nodes,
            weights: Vec::new(),
        }
    }

    /// The points of `node`, from the copy or gathered into `buffer`.
    #[inline]
    fn run<'b>(&'b self, node: &Node<V>, buffer: &'b mut Vec<V>) -> &'b [V] {
        if self.points.is_empty() {
            buffer.clear();
            buffer.extend(
                self.index[node.start..node.end]
                    .iter()
                    .map(|&j| self.positions[j as usize]),
            );
            buffer
        } else {
            &self.points[node.start..node.end]
        }
    }

    /// The tree of `positions` carrying `weights` (one per point): node weights are summed
    /// leaves first, so that a whole node adds its weight in one step.
    pub fn weighted(positions: &'a [V], weights: &[f64]) -> Self {
        let mut tree = Self::new(positions);
        tree.weights = tree.index.iter().map(|&j| weights[j as usize]).collect();
        for i in (0..tree.nodes.len()).rev() {
            let node = tree.nodes[i];
            tree.nodes[i].weight = if node.is_leaf() {
                tree.weights[node.start..node.end].iter().sum()
            } else {
                tree.nodes[i + 1].weight + tree.nodes[node.right].weight
            };
        }
        tree
    }

    /// Adds to `hist[k]` the number of points in shell k of `bins` around `c` (bin k: d² in
    /// (edges[k−1]², edges[k]²], bin 0 from 0), for the shells up to `last` inclusive.
    pub fn shell_counts(&self, c: V, bins: &Bins, last: usize, hist: &mut [u64]) {
        self.shells(c, bins, last, |k, hit| {
            hist[k] += match hit {
                Hit::Node(node) => node.len() as u64,
                Hit::Point(_) => 1,
            };
        });
    }

    /// As [`KdTree::shell_counts`], the weights of the points (a [`KdTree::weighted`] tree).
    pub fn shell_weights(&self, c: V, bins: &Bins, last: usize, hist: &mut [f64]) {
        self.shells(c, bins, last, |k, hit| {
            hist[k] += match hit {
                Hit::Node(node) => node.weight,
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
            if far <= outer
                && let (Some(a), Some(b)) = (bins.of(near), bins.of(far))
                && a == b
            {
                add(a, Hit::Node(node));
            } else if node.is_leaf() {
                for (k, &p) in self.run(node, &mut buffer).iter().enumerate() {
                    let d2 = (p - c).length_squared();
                    if d2 <= outer
                        && let Some(b) = bins.of(d2)
                    {
                        add(b, Hit::Point(node.start + k));
                    }
                }
            } else {
                stack.push(node.right);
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
                for (k, &p) in (node.start..).zip(self.run(node, &mut buffer)) {
                    let d2 = (p - c).length_squared();
                    if d2 > inner && d2 <= outer {
                        f(self.index[k] as usize, d2, self.weights[k]);
                    }
                }
            } else {
                stack.push(node.right);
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
        let mut within = PairTally::new(&bins.squared[..=last]);
        let (mut run_a, mut run_b) = (Vec::new(), Vec::new());
        let mut stack = vec![(0usize, 0usize)];
        while let Some((i, j)) = stack.pop() {
            let (a, b) = (&self.nodes[i], &self.nodes[j]);
            let (near, far) = a.reach_to(b);
            if near > outer {
                continue;
            }
            if far <= outer
                && let (Some(x), Some(y)) = (bins.of(near), bins.of(far))
                && x == y
            {
                let n = if i == j {
                    a.len() * (a.len() - 1) / 2
                } else {
                    a.len() * b.len()
                };
                nodes[x] += n as u64;
            } else if a.is_leaf() && b.is_leaf() {
                let others = self.run(b, &mut run_b);
                for (k, &p) in self.run(a, &mut run_a).iter().enumerate() {
                    within.add(p, if i == j { &others[k + 1..] } else { others });
                }
            } else if i == j {
                stack.push((i + 1, i + 1));
                stack.push((a.right, a.right));
                stack.push((i + 1, a.right));
            } else if b.is_leaf() || (!a.is_leaf() && a.len() >= b.len()) {
                stack.push((i + 1, j));
                stack.push((a.right, j));
            } else {
                stack.push((i, j + 1));
                stack.push((i, b.right));
            }
        }
        let mut inner = 0;
        for (k, (&n, &w)) in nodes.iter().zip(&within.cumulative).enumerate() {
            pairs[k] += 2.0 * (n + w - inner) as f64;
            inner = w;
        }
    }
}

/// Point pairs counted by edge: `cumulative[k]` pairs with d² ≤ `squared[k]`. Comparing
/// each d² with every edge has no data-dependent branch, which makes it faster than a shell
/// lookup per pair for the few shells counted exactly.
struct PairTally<'a> {
    squared: &'a [f64],
    cumulative: Vec<u64>,
    d2: Vec<f64>,
}

impl<'a> PairTally<'a> {
    fn new(squared: &'a [f64]) -> Self {
        Self {
            squared,
            cumulative: vec![0; squared.len()],
            d2: Vec::with_capacity(LEAF),
        }
    }

    /// Tallies the pairs of `p` with each of `others`.
    #[inline]
    fn add<V: Vector>(&mut self, p: V, others: &[V]) {
        self.d2.clear();
        self.d2
            .extend(others.iter().map(|&q| (p - q).length_squared()));
        for (c, &edge) in self.cumulative.iter_mut().zip(self.squared) {
            *c += self.d2.iter().map(|&d| u64::from(d <= edge)).sum::<u64>();
        }
    }
}

/// Builds the subtree of `items` (which start at `offset` in the tree order, `at` giving an
/// item's position) into `nodes`.
fn split<V: Vector, T>(
    items: &mut [T],
    at: &impl Fn(&T) -> V,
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
        start: offset,
        end: offset + items.len(),
        right: 0,
        weight: 0.0,
    });
    let extent = hi - lo;
    let axis = (0..V::DIM)
        .max_by(|&a, &b| extent.get(a).total_cmp(&extent.get(b)))
        .unwrap_or(0);
    if items.len() <= LEAF || extent.get(axis) <= 0.0 {
        return;
    }
    let mid = items.len() / 2;
    items.select_nth_unstable_by(mid, |x, y| at(x).get(axis).total_cmp(&at(y).get(axis)));
    let (left, right) = items.split_at_mut(mid);
    split(left, at, offset, nodes);
    nodes[here].right = nodes.len();
    split(right, at, offset + mid, nodes);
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

//! Hierarchical distance grids: level k has cells 2^k fine cells wide, each level twice as
//! fine as the one above, and bounds the distance from a walker to the aggregate from below
//! in O(1) expected lookups.
//!
//! A cell of level k is *occupied* when a particle centre lies in it. Each cell stores the
//! distance from its centre to the centre of the nearest occupied cell of its level, in
//! sixteenths of the level's cell side, rounded down and clipped at [`reach`] cells. The
//! nearest particle centre p then lies in an occupied cell O, and for a walker x in cell C
//! the triangle inequality gives
//!
//! |x − p| ≥ |c(C) − c(O)| − |x − c(C)| − |p − c(O)| ≥ map(C)·s_k/16 − |x − c(C)| − (√d/2)·s_k,
//!
//! a bound that errs by about one cell side, at any distance up to [`reach`] cells. Cell
//! offsets are integers, so an insertion only copies precomputed values; and it stops at
//! the first level whose cell was already occupied, because every coarser cell holding it
//! is occupied too. One byte per cell; a value of zero means occupied.

use core::marker::PhantomData;

use granular_core::Vector;

use super::domain::{Domain, Located};
use super::sparse::wrap;

/// Radius, in cells of its level, over which a level knows distances: 8 in 2D (17² cells
/// per insertion), 4 in 3D (9³ cells per insertion).
pub(crate) const fn reach(dim: usize) -> usize {
    if dim == 2 { 8 } else { 4 }
}
/// Map values are distances in sixteenths of a cell side.
const UNITS: f64 = 16.0;
/// The clipped value: no occupied cell within [`reach`] cells (Euclidean), or within
/// Chebyshev distance `reach` (the clip then means `reach + 1` or more).
const fn clip(dim: usize) -> u8 {
    (reach(dim) * UNITS as usize) as u8
}

/// How cell offsets are measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Metric {
    /// Euclidean distances between cell centres (off-lattice growth).
    Euclidean,
    /// Chebyshev (max-norm) offsets between cells (lattice growth: square and cube jumps).
    Chebyshev,
}

#[derive(Debug, Clone)]
struct Level {
    dims: [usize; 3],
    map: Vec<u8>,
}

impl Level {
    fn new<V: Vector>(dims: [usize; 3]) -> Self {
        Self {
            dims,
            map: vec![clip(V::DIM); dims.iter().product()],
        }
    }

    #[inline]
    fn index(&self, c: [usize; 3]) -> usize {
        c[0] + self.dims[0] * (c[1] + self.dims[1] * c[2])
    }

    /// Lowers the map around a newly occupied cell `c`, wrapping periodic axes and dropping
    /// cells outside; `stamp` holds the value of every offset of the (2·reach + 1)^d cube.
    fn spread<V: Vector>(&mut self, c: [usize; 3], periodic: [bool; 3], stamp: &[u8]) {
        let r = reach(V::DIM) as isize;
        let side = (2 * r + 1) as usize;
        let span = |a: usize| if a < V::DIM { -r..=r } else { 0..=0 };
        let mut code = 0;
        for o2 in span(2) {
            for o1 in span(1) {
                let mut q = [0usize; 3];
                let mut inside = true;
                for (a, o) in [(1usize, o1), (2, o2)] {
                    if a < V::DIM {
                        match wrap(c[a] as isize + o, self.dims[a], periodic[a]) {
                            Some(w) => q[a] = w,
                            None => inside = false,
                        }
                    }
                }
                let row = &stamp[code..code + side];
                code += side;
                if !inside {
                    continue;
                }
                for (o0, &value) in (-r..=r).zip(row) {
                    if value >= clip(V::DIM) {
                        continue;
                    }
                    let Some(w) = wrap(c[0] as isize + o0, self.dims[0], periodic[0]) else {
                        continue;
                    };
                    q[0] = w;
                    let i = self.index(q);
                    if value < self.map[i] {
                        self.map[i] = value;
                    }
                }
            }
        }
    }

    /// Coordinates of every occupied cell.
    fn occupied(&self) -> Vec<[usize; 3]> {
        let (d0, d1) = (self.dims[0], self.dims[1]);
        self.map
            .iter()
            .enumerate()
            .filter(|&(_, &v)| v == 0)
            .map(|(i, _)| [i % d0, (i / d0) % d1, i / (d0 * d1)])
            .collect()
    }
}

/// The distance pyramid over a [`Domain`]: levels 1 ..= `domain.levels`.
#[derive(Debug, Clone)]
pub(crate) struct Pyramid<V> {
    /// Level k is `levels[k − 1]`.
    levels: Vec<Level>,
    periodic: [bool; 3],
    /// Map value of every cell offset in the (2·reach + 1)^d cube.
    stamp: Vec<u8>,
    metric: Metric,
    _dim: PhantomData<V>,
}

/// The best of the bounds `bound(k)` (value, clipped) over levels 1 ..= `top`, searched
/// from `hint` (the previous answer, updated): up while a level is clipped and a coarser
/// one says more, then one level down if the level was not clipped and a finer one, which
/// errs by half as much, says more.
#[inline]
fn best_level<T: PartialOrd + Copy>(
    top: usize,
    hint: &mut usize,
    bound: impl Fn(usize) -> (T, bool),
) -> T {
    let mut k = (*hint).clamp(1, top);
    let (mut best, mut clipped) = bound(k);
    while clipped && k < top {
        let (b, c) = bound(k + 1);
        if b <= best {
            break;
        }
        k += 1;
        best = b;
        clipped = c;
    }
    if !clipped && k > 1 {
        let (b, _) = bound(k - 1);
        if b > best {
            k -= 1;
            best = b;
        }
    }
    *hint = k;
    best
}

/// The occupied cells of the next coarser level, from those of a level (none if there is
/// no level below).
fn coarsened(cells: Option<&Vec<[usize; 3]>>) -> Vec<[usize; 3]> {
    let mut top: Vec<[usize; 3]> = cells
        .map(|cells| {
            cells
                .iter()
                .map(|c| [c[0] / 2, c[1] / 2, c[2] / 2])
                .collect()
        })
        .unwrap_or_default();
    top.sort_unstable();
    top.dedup();
    top
}

fn level_dims<V: Vector>(domain: &Domain<V>, k: usize) -> [usize; 3] {
    let mut dims = [1; 3];
    for (a, d) in dims.iter_mut().enumerate().take(V::DIM) {
        *d = domain.n[a] >> k;
    }
    dims
}

impl<V: Vector> Pyramid<V> {
    /// An empty pyramid with the domain's levels.
    pub fn new(domain: &Domain<V>, metric: Metric) -> Self {
        let r = reach(V::DIM) as isize;
        let side = 2 * r + 1;
        let stamp = (0..side.pow(V::DIM as u32))
            .map(|code| {
                let mut rest = code;
                let (mut d2, mut cheb) = (0isize, 0isize);
                for _ in 0..V::DIM {
                    let o = rest % side - r;
                    rest /= side;
                    d2 += o * o;
                    cheb = cheb.max(o.abs());
                }
                let d = match metric {
                    Metric::Euclidean => (d2 as f64).sqrt(),
                    Metric::Chebyshev => cheb as f64,
                };
                if d > r as f64 {
                    clip(V::DIM)
                } else {
                    // Rounded down: the stored value stays a lower bound.
                    ((d * UNITS) as u8).min(clip(V::DIM))
                }
            })
            .collect();
        Self {
            levels: (1..=domain.levels)
                .map(|k| Level::new::<V>(level_dims(domain, k)))
                .collect(),
            periodic: domain.periodic,
            stamp,
            metric,
            _dim: PhantomData,
        }
    }

    /// Records a particle centre in fine cell `f`.
    pub fn insert(&mut self, f: [usize; 3]) {
        for (k, level) in self.levels.iter_mut().enumerate() {
            let mut c = [0usize; 3];
            for a in 0..V::DIM {
                c[a] = f[a] >> (k + 1);
            }
            if level.map[level.index(c)] == 0 {
                break;
            }
            level.spread::<V>(c, self.periodic, &self.stamp);
        }
    }

    /// Lower bound on the distance from the walker at `at` to every particle centre, from
    /// level `k` (≥ 1); the second value tells whether the level was clipped.
    #[inline]
    fn bound(&self, domain: &Domain<V>, at: &Located, k: usize) -> (f64, bool) {
        let level = &self.levels[k - 1];
        let inv = 1.0 / (1usize << k) as f64;
        let mut c = [0usize; 3];
        let mut off2 = 0.0;
        for (a, ca) in c.iter_mut().enumerate().take(V::DIM) {
            *ca = at.f[a] >> k;
            let d = at.u[a] * inv - *ca as f64 - 0.5;
            off2 += d * d;
        }
        let value = level.map[level.index(c)];
        let half_diagonal = 0.5 * (V::DIM as f64).sqrt();
        let cells = f64::from(value) * (1.0 / UNITS) - off2.sqrt() - half_diagonal;
        (
            cells * domain.h * (1usize << k) as f64,
            value >= clip(V::DIM),
        )
    }

    /// Best lower bound on the distance to every particle centre over levels 1 ..= `max`,
    /// searched from `hint` (the previous step's best level), which is updated. Zero if
    /// there are no levels.
    #[inline]
    pub fn distance(&self, domain: &Domain<V>, at: &Located, max: usize, hint: &mut usize) -> f64 {
        let top = max.min(self.levels.len());
        if top == 0 {
            return 0.0;
        }
        best_level(top, hint, |k| self.bound(domain, at, k))
    }

    /// Lower bound on the Chebyshev distance, in sites, from the walker's site (fine cell
    /// `f`, cell side one site) to every occupied site, over levels 1 ..= `max`, searched
    /// from `hint`. Requires [`Metric::Chebyshev`].
    #[inline]
    pub fn chebyshev(&self, f: [usize; 3], max: usize, hint: &mut usize) -> i64 {
        debug_assert_eq!(self.metric, Metric::Chebyshev);
        let top = max.min(self.levels.len());
        if top == 0 {
            return 0;
        }
        let bound = |k: usize| -> (i64, bool) {
            let level = &self.levels[k - 1];
            let side = 1usize << k;
            let mut c = [0usize; 3];
            let mut gap = usize::MAX;
            for a in 0..V::DIM {
                c[a] = f[a] >> k;
                let lo = c[a] << k;
                gap = gap.min((f[a] - lo).min(lo + side - 1 - f[a]));
            }
            let value = level.map[level.index(c)];
            let cells = i64::from(value) / UNITS as i64;
            if cells == 0 {
                (0, false)
            } else {
                (
                    (cells - 1) * side as i64 + 1 + gap as i64,
                    value >= clip(V::DIM),
                )
            }
        };
        best_level(top, hint, bound)
    }

    /// Follows a centred domain that doubled (old indices shifted by `shift` fine cells):
    /// moves the occupancy of every level, adds the new top level, and recomputes the maps.
    pub fn grow_centred(&mut self, domain: &Domain<V>, shift: usize) {
        let mut occupied: Vec<Vec<[usize; 3]>> = Vec::with_capacity(self.levels.len() + 1);
        for (k, level) in self.levels.iter().enumerate() {
            let s = shift >> (k + 1);
            occupied.push(
                level
                    .occupied()
                    .into_iter()
                    .map(|mut c| {
                        for ca in c.iter_mut().take(V::DIM) {
                            *ca += s;
                        }
                        c
                    })
                    .collect(),
            );
        }
        occupied.push(coarsened(occupied.last()));
        self.levels = (1..=domain.levels)
            .map(|k| Level::new::<V>(level_dims(domain, k)))
            .collect();
        self.refill(&occupied);
    }

    /// Follows a substrate domain whose height doubled, and which may have gained a level:
    /// every map is rebuilt from the occupied cells (a new top level's from those of the
    /// old top).
    pub fn grow_height(&mut self, domain: &Domain<V>) {
        let mut occupied: Vec<Vec<[usize; 3]>> = self.levels.iter().map(Level::occupied).collect();
        if domain.levels > self.levels.len() {
            occupied.push(coarsened(occupied.last()));
        }
        self.levels = (1..=domain.levels)
            .map(|k| Level::new::<V>(level_dims(domain, k)))
            .collect();
        self.refill(&occupied);
    }

    fn refill(&mut self, occupied: &[Vec<[usize; 3]>]) {
        for (level, cells) in self.levels.iter_mut().zip(occupied) {
            for &c in cells {
                level.spread::<V>(c, self.periodic, &self.stamp);
            }
        }
    }

    /// Heap bytes.
    pub fn bytes(&self) -> usize {
        self.levels.iter().map(|l| l.map.capacity()).sum::<usize>() + self.stamp.capacity()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    #[test]
    fn bounds_never_exceed_true_distances() {
        // Brute force: every level's bound at many points must lie below the distance to
        // the nearest of a few scattered centres.
        let mut domain = Domain::<DVec2>::centred(1.0);
        for _ in 0..3 {
            domain.double_centred();
        }
        let mut pyramid = Pyramid::new(&domain, Metric::Euclidean);
        let centres = [
            DVec2::new(3.3, -7.1),
            DVec2::new(-40.0, 22.5),
            DVec2::new(10.0, 10.0),
        ];
        for &p in &centres {
            pyramid.insert(domain.locate(p).f);
        }
        let mut hint = 1;
        let mut tight = 0.0f64;
        for i in 0..4000 {
            let t = i as f64 * 0.37;
            let x = DVec2::new(60.0 * (t * 0.7).sin(), 60.0 * (t * 1.3).cos());
            let at = domain.locate(x);
            let d = centres
                .iter()
                .map(|&p| (p - x).length())
                .fold(f64::INFINITY, f64::min);
            for k in 1..=pyramid.levels.len() {
                let (b, _) = pyramid.bound(&domain, &at, k);
                assert!(
                    b <= d + 1e-12,
                    "level {k} at {x:?}: bound {b} > distance {d}"
                );
            }
            let b = pyramid.distance(&domain, &at, usize::MAX, &mut hint);
            assert!(b <= d + 1e-12);
            tight = tight.max(b / d);
        }
        assert!(tight > 0.5, "bounds are useless: best ratio {tight}");
    }
}

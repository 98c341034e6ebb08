//! The dielectric breakdown model (Niemeyer, Pietronero and Wiesmann 1984): Laplacian
//! growth on the square lattice with growth probability ∝ |∇u|^η.
//!
//! The potential solves ∇²u = 0 on the lattice with u = 0 on the aggregate and u = 1 on the
//! sites beyond an outer circle of radius R_out. Since u = 0 on the aggregate, the field
//! across the bond from an aggregate site to an empty neighbour is u at that neighbour, so
//! an empty perimeter site grows with probability ∝ u^η. η = 0 is Eden growth (every
//! perimeter site equally likely, no field needed), larger η grows sparser, down to D → 1.
//!
//! η = 1 is not lattice DLA step for step. u at a perimeter site is the chance that a
//! lattice walk from it reaches the outer circle before the aggregate, which weights the
//! site by its bonds to the aggregate; a DLA walker arriving from infinity instead joins
//! the first perimeter site it visits, whatever its number of aggregate neighbours, and
//! the Dirichlet circle at 2–2.2 R is not infinity. The two growth laws differ at the
//! lattice scale and agree only asymptotically: the same fractal dimension
//! (docs/validation.md measures both), not the same clusters.
//!
//! The Laplace equation is solved after every added site by conjugate gradients
//! preconditioned with one multigrid V-cycle, started from the previous solution, to a
//! relative tolerance: until the maximum-principle bound on the potential's error is below
//! the tolerance times the mean perimeter potential (see
//! [`DielectricBreakdown::tolerance`]), a bound that scales with the lattice. A solve that
//! cannot get there is an error. The outer circle follows the aggregate at 2 to 2.2 times
//! its radius (moved out as the aggregate grows; the grid doubles when the circle outgrows
//! it; [`DielectricBreakdown::outer_ratio`] changes the ratio), unless a fixed lattice
//! radius is given.

mod multigrid;

use glam::{DVec2, IVec2};
use granular_core::{ParameterError, params, rng};
use rand::RngExt;

use crate::Growth;
use crate::cluster::{Cluster, Geometry, GrowthStats, NO_PARENT};
use crate::error::{AggregationError, particle_count};
use crate::progress::{Progress, Reporter};

use multigrid::{FIXED, FREE, Multigrid};

/// Default outer-circle radius over aggregate radius when the lattice follows the aggregate.
pub const DEFAULT_OUTER_RATIO: f64 = 2.0;

/// Default relative tolerance of the Laplace solve: the bound on the potential's error,
/// relative to the mean perimeter potential (see [`DielectricBreakdown::tolerance`]).
pub const DEFAULT_TOLERANCE: f64 = 1e-2;

/// Most conjugate-gradient iterations of one Laplace solve.
pub const MAX_ITERATIONS: usize = 200;

/// Dielectric breakdown growth of `sites` sites on the square lattice with exponent η.
///
/// ```
/// use granular_aggregation::{DielectricBreakdown, Growth};
///
/// let eden = DielectricBreakdown::new(300, 0.0)?.seed(1).grow()?;
/// let dbm = DielectricBreakdown::new(300, 2.0)?.seed(1).grow()?;
/// // Larger η grows sparser: a larger radius of gyration for as many sites.
/// assert!(dbm.radius_of_gyration() > eden.radius_of_gyration());
/// # Ok::<(), granular_aggregation::AggregationError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DielectricBreakdown {
    sites: usize,
    eta: f64,
    seed: u64,
    tolerance: f64,
    outer_ratio: f64,
    lattice_radius: Option<usize>,
    progress_every: usize,
}

impl DielectricBreakdown {
    /// Growth of `sites` sites about a seed with exponent `eta` ≥ 0.
    ///
    /// # Errors
    /// `sites` = 0, η negative or not finite.
    pub fn new(sites: usize, eta: f64) -> Result<Self, AggregationError> {
        Ok(Self {
            sites: particle_count(sites)?,
            eta: params::non_negative("eta", eta)?,
            seed: 0,
            tolerance: DEFAULT_TOLERANCE,
            outer_ratio: DEFAULT_OUTER_RATIO,
            lattice_radius: None,
            progress_every: usize::MAX,
        })
    }

    /// The random seed.
    #[must_use]
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Relative tolerance of each Laplace solve (default [`DEFAULT_TOLERANCE`]): a solve
    /// stops when the maximum-principle bound on the potential's error, ε·(R_out + 1)² with
    /// ε the largest |u_i − mean of neighbours|, is below `tolerance` times the mean
    /// potential of the perimeter sites. The bound scales with the lattice, so the growth
    /// probabilities keep their accuracy as the aggregate grows: for η = 1 they are within
    /// a total-variation distance tolerance/(1 − tolerance) of the exact lattice solution's.
    /// A solve that cannot meet it within [`MAX_ITERATIONS`] iterations fails the growth
    /// with [`AggregationError::NotConverged`].
    ///
    /// # Errors
    /// A tolerance that is not finite and positive, or above 0.1.
    pub fn tolerance(mut self, tolerance: f64) -> Result<Self, AggregationError> {
        let t = params::positive("Laplace tolerance", tolerance)?;
        if t > 0.1 {
            return Err(ParameterError::OutOfRange {
                name: "Laplace tolerance",
                value: t,
                range: "(0, 0.1]",
            }
            .into());
        }
        self.tolerance = t;
        Ok(self)
    }

    /// Radius of the outer circle (u = 1 beyond) over the aggregate's radius, when the
    /// lattice follows the aggregate (default [`DEFAULT_OUTER_RATIO`]; the circle moves
    /// out to 1.1 times this ratio whenever the aggregate reaches the ratio).
    ///
    /// # Errors
    /// A ratio that is not finite or outside [1.5, 16].
    pub fn outer_ratio(mut self, ratio: f64) -> Result<Self, AggregationError> {
        if !(ratio.is_finite() && (1.5..=16.0).contains(&ratio)) {
            return Err(ParameterError::OutOfRange {
                name: "outer-circle ratio",
                value: ratio,
                range: "[1.5, 16]",
            }
            .into());
        }
        self.outer_ratio = ratio;
        Ok(self)
    }

    /// A fixed lattice: u = 1 beyond the circle of `radius` sites about the seed. Growth
    /// fails if the aggregate comes within two sites of it.
    ///
    /// # Errors
    /// A lattice too small for the number of sites: fewer than `sites` lattice sites inside
    /// the circle of half the radius (even a compact aggregate would reach the boundary).
    pub fn lattice_radius(mut self, radius: usize) -> Result<Self, AggregationError> {
        let half = radius as f64 / 2.0;
        let room = (core::f64::consts::PI * half * half) as usize;
        if radius < 8 || room < self.sites {
            return Err(AggregationError::LatticeTooSmall {
                what: format!(
                    "an outer radius of {radius} sites holds about {room} sites within half \
                     its radius, fewer than the {} asked for (and at least 8 is needed)",
                    self.sites
                ),
            });
        }
        if radius > 1 << 14 {
            return Err(AggregationError::TooLarge {
                what: format!("a lattice radius of {radius} sites exceeds 16384"),
            });
        }
        self.lattice_radius = Some(radius);
        Ok(self)
    }

    /// Calls the progress callback every `sites` sites.
    #[must_use]
    pub fn progress_every(mut self, sites: usize) -> Self {
        self.progress_every = sites.max(1);
        self
    }

    /// Grows the aggregate's field: the lattice, potential and sites.
    fn grow_field(
        &self,
        member: u64,
        progress: &mut dyn FnMut(&Progress),
        stats: &mut GrowthStats,
    ) -> Result<Field, AggregationError> {
        let mut rng = rng::stream(self.seed, member);
        let mut reporter = Reporter::new(self.progress_every, self.sites, progress);
        let mut field = match self.lattice_radius {
            Some(radius) => Field::new(
                (2 * (radius + 2)).next_power_of_two() + 1,
                radius as f64,
                self.eta != 0.0,
            ),
            None => Field::new(65, 16.0, self.eta != 0.0),
        };
        field.occupy(IVec2::ZERO, NO_PARENT);
        let mut weights = Vec::new();
        while field.sites.len() < self.sites {
            if self.lattice_radius.is_some() {
                if field.extent + 2.0 > field.r_out {
                    return Err(AggregationError::LatticeTooSmall {
                        what: format!(
                            "after {} sites the aggregate reached the outer circle of radius {}",
                            field.sites.len(),
                            field.r_out
                        ),
                    });
                }
            } else if field.extent + 2.0 > field.r_out / self.outer_ratio {
                // Keep the outer circle at the ratio times the aggregate's radius, with
                // 10 % slack so that it moves rarely.
                let r_out = 1.1 * self.outer_ratio * (field.extent + 2.0);
                if 2.0 * r_out + 3.0 > field.m as f64 {
                    field = field.doubled();
                }
                field.set_outer_radius(r_out);
            }
            if self.eta != 0.0 {
                stats.steps += field.solve(self.tolerance)? as u64;
            }
            let k = field.choose(self.eta, &mut weights, &mut rng);
            let point = field.perimeter[k];
            let (site, parent) = field.site_and_parent(point);
            field.occupy(site, parent);
            let extent = field.extent;
            reporter.tick(field.sites.len(), || extent);
        }
        stats.seconds = reporter.elapsed();
        Ok(field)
    }
}

impl Growth<DVec2> for DielectricBreakdown {
    fn grow_member(
        &self,
        member: u64,
        progress: &mut dyn FnMut(&Progress),
    ) -> Result<Cluster<DVec2>, AggregationError> {
        let mut stats = GrowthStats::default();
        let field = self.grow_field(member, progress, &mut stats)?;
        stats.walkers = field.sites.len() as u64;
        stats.memory_bytes = field.bytes();
        let positions = field.sites.iter().map(|s| s.as_dvec2()).collect();
        Ok(Cluster::from_relative(
            positions,
            field.parents,
            0.5,
            DVec2::ZERO,
            Geometry::Radial,
            stats,
        ))
    }
}

/// Mean potential over the perimeter points.
fn mean_potential(perimeter: &[usize], u: &[f64]) -> f64 {
    perimeter.iter().map(|&k| u[k]).sum::<f64>() / perimeter.len().max(1) as f64
}

/// The lattice, the potential and the aggregate.
#[derive(Debug, Clone)]
struct Field {
    /// Grid side, 2^p + 1; the seed sits at the centre.
    m: usize,
    /// Radius of the outer circle (u = 1 beyond).
    r_out: f64,
    mask: Vec<u8>,
    u: Vec<f64>,
    /// Particle index per grid point, or `u32::MAX`.
    owner: Vec<u32>,
    /// Empty grid points next to the aggregate.
    perimeter: Vec<usize>,
    /// Position of each grid point in `perimeter`, or `usize::MAX`.
    slot: Vec<usize>,
    sites: Vec<IVec2>,
    parents: Vec<u32>,
    extent: f64,
    /// The Laplace solver; none for η = 0, which needs no field.
    solver: Option<Multigrid>,
}

impl Field {
    /// An m × m grid (m = 2^p + 1) with u = 1 beyond `r_out` ≤ m/2 − 1 from the centre,
    /// with a Laplace solver if `field` is asked for.
    fn new(m: usize, r_out: f64, field: bool) -> Self {
        let c = (m / 2) as f64;
        let mut mask = vec![FREE; m * m];
        let mut u = vec![1.0; m * m];
        for j in 0..m {
            for i in 0..m {
                let r = ((i as f64 - c).powi(2) + (j as f64 - c).powi(2)).sqrt();
                let k = j * m + i;
                if r > r_out || i == 0 || j == 0 || i == m - 1 || j == m - 1 {
                    mask[k] = FIXED;
                } else {
                    u[k] = 0.5;
                }
            }
        }
        Self {
            m,
            r_out,
            mask,
            u,
            owner: vec![u32::MAX; m * m],
            perimeter: Vec::new(),
            slot: vec![usize::MAX; m * m],
            sites: Vec::new(),
            parents: Vec::new(),
            extent: 0.0,
            solver: field.then(|| Multigrid::new(m)),
        }
    }

    fn bytes(&self) -> usize {
        self.mask.capacity()
            + 8 * self.u.capacity()
            + 4 * self.owner.capacity()
            + 8 * self.slot.capacity()
            + self.sites.capacity() * 8
            + self.parents.capacity() * 4
            + self.perimeter.capacity() * 8
            + self.solver.as_ref().map_or(0, Multigrid::bytes)
    }

    #[inline]
    fn point(&self, s: IVec2) -> usize {
        let c = (self.m / 2) as i32;
        ((s.y + c) as usize) * self.m + (s.x + c) as usize
    }

    fn site_and_parent(&self, point: usize) -> (IVec2, u32) {
        let c = (self.m / 2) as i32;
        let site = IVec2::new((point % self.m) as i32 - c, (point / self.m) as i32 - c);
        // The oldest aggregate neighbour; the owner of an empty point is NO_PARENT.
        let parent = [point + 1, point - 1, point + self.m, point - self.m]
            .into_iter()
            .map(|k| self.owner[k])
            .min()
            .unwrap_or(NO_PARENT);
        (site, parent)
    }

    /// Adds site `s` to the aggregate.
    fn occupy(&mut self, s: IVec2, parent: u32) {
        let k = self.point(s);
        if self.slot[k] != usize::MAX {
            let at = self.slot[k];
            self.perimeter.swap_remove(at);
            if at < self.perimeter.len() {
                self.slot[self.perimeter[at]] = at;
            }
            self.slot[k] = usize::MAX;
        }
        self.mask[k] = FIXED;
        self.u[k] = 0.0;
        self.owner[k] = self.sites.len() as u32;
        self.sites.push(s);
        self.parents.push(parent);
        self.extent = self.extent.max(s.as_dvec2().length());
        for n in [k + 1, k - 1, k + self.m, k - self.m] {
            if self.mask[n] == FREE && self.slot[n] == usize::MAX {
                self.slot[n] = self.perimeter.len();
                self.perimeter.push(n);
            }
        }
    }

    /// Solves the Laplace equation until the potential's error bound is below `tol` times
    /// the mean perimeter potential; returns the iterations used.
    ///
    /// The bound is the discrete maximum principle: w(x) = (R'² − |x|²)/4 satisfies
    /// 4w − Σ_neighbours w = 1 exactly on the square lattice and is non-negative wherever the
    /// solve looks (R' = r_out + 1), so an iterate whose residual of 4u − Σu is at most ρ
    /// differs from the solution by at most ρ·w ≤ ρR'²/4 = ε·R'², where ε is the solver's
    /// largest |u_i − mean of neighbours|. With |δu| ≤ tol·ū at every perimeter site the
    /// η = 1 growth probabilities u_i/Σu move by a total-variation distance of at most
    /// tol/(1 − tol).
    ///
    /// # Errors
    /// [`AggregationError::NotConverged`] when [`MAX_ITERATIONS`] iterations, or a
    /// breakdown of conjugate gradients, leave the bound above the tolerance.
    fn solve(&mut self, tol: f64) -> Result<usize, AggregationError> {
        let Field {
            solver,
            mask,
            u,
            perimeter,
            r_out,
            sites,
            ..
        } = self;
        let Some(solver) = solver else {
            return Ok(0);
        };
        let reach2 = (*r_out + 1.0).powi(2);
        let mut used = 0;
        loop {
            let target = tol * mean_potential(perimeter, u) / reach2;
            let (iterations, worst) = solver.solve(mask, u, target, MAX_ITERATIONS - used);
            used += iterations;
            // The mean potential moved with the solution: check the bound against it.
            let allowed = tol * mean_potential(perimeter, u) / reach2;
            if worst <= allowed {
                return Ok(used);
            }
            if worst >= target || used >= MAX_ITERATIONS {
                return Err(AggregationError::NotConverged {
                    what: format!(
                        "the Laplace solve at {} sites stopped after {used} iterations with \
                         residual {worst:e}, above the {allowed:e} that relative tolerance \
                         {tol:e} needs on a lattice of outer radius {r_out}",
                        sites.len()
                    ),
                });
            }
        }
    }

    /// A perimeter point drawn with probability ∝ u^η.
    fn choose<R: rand::Rng + ?Sized>(
        &self,
        eta: f64,
        weights: &mut Vec<f64>,
        rng: &mut R,
    ) -> usize {
        let n = self.perimeter.len();
        if eta == 0.0 {
            return ((rng.next_u64() as u128 * n as u128) >> 64) as usize;
        }
        weights.clear();
        let mut total = 0.0;
        for &k in &self.perimeter {
            let w = self.u[k].max(0.0).powf(eta);
            total += w;
            weights.push(total);
        }
        if !(total > 0.0 && total.is_finite()) {
            // Every weight underflowed: the largest potential wins.
            return (0..n)
                .max_by(|&a, &b| self.u[self.perimeter[a]].total_cmp(&self.u[self.perimeter[b]]))
                .unwrap_or(0);
        }
        let target = rng.random::<f64>() * total;
        weights.partition_point(|&c| c <= target).min(n - 1)
    }

    /// Moves the outer circle out to `r_out` (free points there start at u = 1).
    fn set_outer_radius(&mut self, r_out: f64) {
        let r_out = r_out.min((self.m / 2) as f64 - 1.0);
        let c = (self.m / 2) as f64;
        let reach = r_out.ceil() as usize + 1;
        let lo = (self.m / 2).saturating_sub(reach).max(1);
        let hi = (self.m / 2 + reach).min(self.m - 2);
        for j in lo..=hi {
            for i in lo..=hi {
                let k = j * self.m + i;
                let r = ((i as f64 - c).powi(2) + (j as f64 - c).powi(2)).sqrt();
                if r <= r_out && r > self.r_out && self.owner[k] == u32::MAX {
                    self.mask[k] = FREE;
                    self.u[k] = 1.0;
                }
            }
        }
        self.r_out = r_out;
    }

    /// The same aggregate and potential on a grid twice as wide.
    fn doubled(&self) -> Self {
        let m = 2 * self.m - 1;
        let mut next = Field::new(m, self.r_out, self.solver.is_some());
        let shift = next.m / 2 - self.m / 2;
        for j in 0..self.m {
            for i in 0..self.m {
                let old = j * self.m + i;
                let new = (j + shift) * next.m + (i + shift);
                if self.mask[old] == FREE {
                    next.u[new] = self.u[old];
                }
            }
        }
        for (&s, &p) in self.sites.iter().zip(&self.parents) {
            next.occupy(s, p);
        }
        next
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Growth probabilities p_i ∝ u_i^η of the field's perimeter.
    fn probabilities(field: &Field, eta: f64) -> Vec<f64> {
        let w: Vec<f64> = field
            .perimeter
            .iter()
            .map(|&k| field.u[k].max(0.0).powf(eta))
            .collect();
        let total: f64 = w.iter().sum();
        w.iter().map(|x| x / total).collect()
    }

    /// Largest |u_i − mean of its four neighbours| over the free points, computed here
    /// from the definition (not by the solver).
    fn largest_residual(field: &Field) -> f64 {
        let m = field.m;
        (0..m * m)
            .filter(|&k| field.mask[k] == multigrid::FREE)
            .map(|k| {
                let mean =
                    0.25 * (field.u[k - 1] + field.u[k + 1] + field.u[k - m] + field.u[k + m]);
                (field.u[k] - mean).abs()
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn relative_tolerance_bounds_the_potential_and_the_growth_probabilities() {
        // Aggregates of 400 sites; the next step's field solved to the default relative
        // tolerance and to 10⁻⁷. The maximum principle bounds each potential's error by
        // ε·(R_out + 1)², ε its largest residual: the two potentials must lie within the
        // sum of their bounds everywhere, and for η = 1 the growth probabilities within a
        // total-variation distance tol/(1 − tol) plus the tight solve's share.
        for (eta, linear) in [(1.0, true), (2.0, false)] {
            let model = DielectricBreakdown::new(400, eta).unwrap().seed(601);
            let field = model
                .grow_field(0, &mut |_| {}, &mut GrowthStats::default())
                .unwrap();
            let (mut loose, mut tight) = (field.clone(), field);
            let tight_tol = 1e-7;
            loose.solve(DEFAULT_TOLERANCE).unwrap();
            tight.solve(tight_tol).unwrap();
            let reach2 = (loose.r_out + 1.0).powi(2);
            let bound = (largest_residual(&loose) + largest_residual(&tight)) * reach2;
            let gap = loose
                .u
                .iter()
                .zip(&tight.u)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            let (p, q) = (probabilities(&loose, eta), probabilities(&tight, eta));
            let tv = 0.5 * p.iter().zip(&q).map(|(a, b)| (a - b).abs()).sum::<f64>();
            let mean = mean_potential(&tight.perimeter, &tight.u);
            eprintln!(
                "η = {eta}: |δu| = {gap:.2e} ≤ bound {bound:.2e} (mean perimeter u {mean:.3e}); \
                 total-variation distance {tv:.2e} at tolerance {DEFAULT_TOLERANCE:e}"
            );
            assert!(
                gap <= bound,
                "η = {eta}: |δu| = {gap} above the bound {bound}"
            );
            if linear {
                let t = DEFAULT_TOLERANCE + tight_tol;
                assert!(tv <= t / (1.0 - t), "η = 1: {tv}");
            }
        }
    }

    /// The aggregate of `field` in a lattice whose outer circle has radius `r_out`, solved
    /// to a relative tolerance of 10⁻⁸.
    fn resolved(field: &Field, r_out: f64) -> Field {
        let m = (2 * (r_out.ceil() as usize + 2)).next_power_of_two() + 1;
        let mut wide = Field::new(m, r_out, true);
        for (&site, &parent) in field.sites.iter().zip(&field.parents) {
            wide.occupy(site, parent);
        }
        wide.solve(1e-8).unwrap();
        wide
    }

    /// Total-variation distance between the η = 1 growth probabilities of two fields of
    /// the same aggregate, perimeter sites matched by position.
    fn distance(a: &Field, b: &Field) -> f64 {
        let site = |f: &Field, k: usize| {
            let c = (f.m / 2) as i64;
            ((k % f.m) as i64 - c, (k / f.m) as i64 - c)
        };
        let pb: std::collections::HashMap<_, _> = b
            .perimeter
            .iter()
            .map(|&k| site(b, k))
            .zip(probabilities(b, 1.0))
            .collect();
        let pa = probabilities(a, 1.0);
        0.5 * a
            .perimeter
            .iter()
            .zip(&pa)
            .map(|(&k, p)| (p - pb[&site(a, k)]).abs())
            .sum::<f64>()
    }

    #[test]
    fn outer_circle_bias_falls_as_its_radius_doubles() {
        // The η = 1 growth probabilities of 400-site aggregates with the outer circle at
        // 2.2, 4.4 and 8.8 aggregate radii (the growth's circle lies between 2 and 2.2). The
        // circle's influence is a multipole correction falling as a power of R/R_out: each
        // doubling must shrink the change, and the changes extrapolated geometrically give
        // the bias of the default circle, which must stay within the total-variation budget
        // of the default solve (1 %).
        for seed in [611, 612] {
            let model = DielectricBreakdown::new(400, 1.0).unwrap().seed(seed);
            let field = model
                .grow_field(0, &mut |_| {}, &mut GrowthStats::default())
                .unwrap();
            let r = field.extent + 2.0;
            let fields: Vec<Field> = [2.2, 4.4, 8.8]
                .iter()
                .map(|k| resolved(&field, k * r))
                .collect();
            let near = distance(&fields[0], &fields[1]);
            let far = distance(&fields[1], &fields[2]);
            // Geometric extrapolation of the changes from their ratio.
            let bias = near / (1.0 - (far / near).min(0.9));
            eprintln!(
                "seed {seed}: TV(2.2R, 4.4R) = {near:.4}, TV(4.4R, 8.8R) = {far:.4}; \
                 bias of 2.2R ≈ {bias:.4}"
            );
            assert!(far < near, "doubling the circle must shrink its effect");
            assert!(bias < DEFAULT_TOLERANCE, "outer circle bias {bias}");
        }
    }
}

//! Geometric multigrid for the discrete Laplace equation on a square grid with Dirichlet
//! points anywhere (the aggregate at u = 0, outside the outer circle u = 1).
//!
//! The fine equation at a free point is 4u_i − Σ_neighbours u_j = 0. It is solved by
//! conjugate gradients preconditioned with one multigrid V-cycle: two red–black
//! Gauss–Seidel sweeps, full-weighting restriction of the residual to the grid of twice
//! the spacing (where the same 5-point operator needs 4× the restricted residual),
//! recursion, bilinear prolongation and two black–red sweeps (the adjoint order, which makes
//! the cycle a symmetric positive operator, as conjugate gradients need). A coarse point is
//! held at zero correction where its fine point or one of that point's neighbours is a
//! Dirichlet point, so coarse corrections never leak across a branch one site thick; what
//! the coarse grids cannot represent near the aggregate, conjugate gradients make up for.
//! Iterations stop when the largest residual |u_i − mean of neighbours| falls below the
//! tolerance.

/// Point kinds.
pub(crate) const FREE: u8 = 0;
/// Dirichlet point (value held).
pub(crate) const FIXED: u8 = 1;

#[derive(Debug, Clone)]
struct Level {
    m: usize,
    mask: Vec<u8>,
    /// Free points of each colour ((i + j) even, odd): loops run over these lists only.
    colours: [Vec<u32>; 2],
    e: Vec<f64>,
    rhs: Vec<f64>,
    res: Vec<f64>,
}

impl Level {
    fn new(m: usize) -> Self {
        Self {
            m,
            mask: vec![FIXED; m * m],
            colours: [Vec::new(), Vec::new()],
            e: vec![0.0; m * m],
            rhs: vec![0.0; m * m],
            res: vec![0.0; m * m],
        }
    }

    /// Rebuilds the colour lists from the mask.
    fn list_free(&mut self) {
        let m = self.m;
        for list in &mut self.colours {
            list.clear();
        }
        for j in 1..m - 1 {
            for i in 1..m - 1 {
                let k = j * m + i;
                if self.mask[k] == FREE {
                    self.colours[(i + j) % 2].push(k as u32);
                }
            }
        }
    }
}

/// The solver's grids for an m × m fine grid, m = 2^p + 1, and the conjugate-gradient
/// vectors.
#[derive(Debug, Clone)]
pub(crate) struct Multigrid {
    levels: Vec<Level>,
    r: Vec<f64>,
    z: Vec<f64>,
    p: Vec<f64>,
    q: Vec<f64>,
    zero: Vec<f64>,
}

/// Red–black Gauss–Seidel sweeps of 4e − Σ e = rhs at free points; `reverse` sweeps
/// black before red (the adjoint order, so that a V-cycle is symmetric).
fn smooth(
    m: usize,
    colours: &[Vec<u32>; 2],
    e: &mut [f64],
    rhs: &[f64],
    sweeps: usize,
    reverse: bool,
) {
    for _ in 0..sweeps {
        for c in 0..2 {
            let colour = if reverse { 1 - c } else { c };
            for &k in &colours[colour] {
                let k = k as usize;
                e[k] = 0.25 * (rhs[k] + e[k - 1] + e[k + 1] + e[k - m] + e[k + m]);
            }
        }
    }
}

/// Residual rhs − (4e − Σ e) at free points, zero elsewhere; returns its largest magnitude.
fn residual(m: usize, colours: &[Vec<u32>; 2], e: &[f64], rhs: &[f64], out: &mut [f64]) -> f64 {
    let mut worst = 0.0f64;
    out.fill(0.0);
    for list in colours {
        for &k in list {
            let k = k as usize;
            let r = rhs[k] - 4.0 * e[k] + e[k - 1] + e[k + 1] + e[k - m] + e[k + m];
            out[k] = r;
            worst = worst.max(r.abs());
        }
    }
    worst
}

impl Multigrid {
    /// Grids for an m × m fine grid (m = 2^p + 1, p ≥ 2).
    pub fn new(m: usize) -> Self {
        let mut levels = Vec::new();
        let mut size = m;
        while size >= 5 {
            levels.push(Level::new(size));
            size = (size - 1) / 2 + 1;
        }
        Self {
            levels,
            r: vec![0.0; m * m],
            z: vec![0.0; m * m],
            p: vec![0.0; m * m],
            q: vec![0.0; m * m],
            zero: vec![0.0; m * m],
        }
    }

    /// Heap bytes.
    pub fn bytes(&self) -> usize {
        let vectors = 8 * (self.r.capacity() + self.z.capacity() + self.p.capacity())
            + 8 * (self.q.capacity() + self.zero.capacity());
        let levels: usize = self
            .levels
            .iter()
            .map(|l| {
                l.mask.capacity()
                    + 4 * (l.colours[0].capacity() + l.colours[1].capacity())
                    + 8 * (l.e.capacity() + l.rhs.capacity() + l.res.capacity())
            })
            .sum();
        vectors + levels
    }

    /// Derives the coarse masks from the fine mask.
    fn coarsen_masks(&mut self, fine: &[u8]) {
        self.levels[0].mask.copy_from_slice(fine);
        for l in 1..self.levels.len() {
            let (upper, lower) = self.levels.split_at_mut(l);
            let f = &upper[l - 1];
            let c = &mut lower[0];
            for jc in 0..c.m {
                for ic in 0..c.m {
                    let edge = ic == 0 || jc == 0 || ic == c.m - 1 || jc == c.m - 1;
                    c.mask[jc * c.m + ic] = if edge {
                        FIXED
                    } else {
                        let k = 2 * jc * f.m + 2 * ic;
                        // Held wherever the fine point or a neighbour is: coarse corrections
                        // then never reach across a thin branch.
                        let any = [k, k - 1, k + 1, k - f.m, k + f.m]
                            .iter()
                            .any(|&q| f.mask[q] != FREE);
                        if any { FIXED } else { FREE }
                    };
                }
            }
        }
        for level in &mut self.levels {
            level.list_free();
        }
    }

    /// Solves 4u − Σu = 0 at the free points of `mask` (values at fixed points held), from
    /// the current `u`, by conjugate gradients preconditioned with one symmetric V-cycle,
    /// until the largest |u_i − mean of neighbours| is below `tol` or `max_iterations`
    /// iterations ran. Returns the iterations used and the final residual: the true
    /// residual of the returned `u`, recomputed from it, since the residual conjugate
    /// gradients update drifts below it at roundoff (a recurrence that reached `tol`
    /// restarts from the true residual).
    pub fn solve(
        &mut self,
        mask: &[u8],
        u: &mut [f64],
        tol: f64,
        max_iterations: usize,
    ) -> (usize, f64) {
        let m = self.levels[0].m;
        self.coarsen_masks(mask);
        let mut iterations = 0;
        loop {
            let worst = residual(m, &self.levels[0].colours, u, &self.zero, &mut self.r) * 0.25;
            if worst < tol || iterations >= max_iterations {
                return (iterations, worst);
            }
            let run = self.iterate(u, tol, max_iterations - iterations);
            if run == 0 {
                // Conjugate gradients broke down at once: nothing more to gain.
                return (iterations, worst);
            }
            iterations += run;
        }
    }

    /// Conjugate-gradient iterations from the residual in `r` until the updated residual's
    /// largest |u_i − mean of neighbours| is below `tol`, `max` iterations ran, or the
    /// iteration breaks down; returns the iterations run.
    fn iterate(&mut self, u: &mut [f64], tol: f64, max: usize) -> usize {
        let m = self.levels[0].m;
        self.precondition();
        self.p.copy_from_slice(&self.z);
        let mut rz = dot(&self.r, &self.z);
        let mut iterations = 0;
        while iterations < max {
            apply(m, &self.levels[0].colours, &self.p, &mut self.q);
            let pq = dot(&self.p, &self.q);
            if pq.partial_cmp(&0.0) != Some(core::cmp::Ordering::Greater) {
                break;
            }
            let alpha = rz / pq;
            let mut worst = 0.0f64;
            for list in &self.levels[0].colours {
                for &k in list {
                    let k = k as usize;
                    u[k] += alpha * self.p[k];
                    self.r[k] -= alpha * self.q[k];
                    worst = worst.max(self.r[k].abs());
                }
            }
            iterations += 1;
            if worst * 0.25 < tol {
                break;
            }
            self.precondition();
            let rz_next = dot(&self.r, &self.z);
            let beta = rz_next / rz;
            rz = rz_next;
            for (pk, zk) in self.p.iter_mut().zip(&self.z) {
                *pk = zk + beta * *pk;
            }
        }
        iterations
    }

    /// z = one symmetric V-cycle on A e = r from e = 0: the preconditioner.
    fn precondition(&mut self) {
        self.levels[0].rhs.copy_from_slice(&self.r);
        self.levels[0].e.fill(0.0);
        self.cycle(0);
        core::mem::swap(&mut self.z, &mut self.levels[0].e);
    }

    /// Full weighting of the residual of level `l − 1` into the right-hand side of level
    /// `l`, times 4 for the doubled spacing; clears level `l`'s correction.
    fn restrict_into(&mut self, l: usize) {
        let (upper, lower) = self.levels.split_at_mut(l);
        let fine_m = upper[l - 1].m;
        let r = &upper[l - 1].res;
        let c = &mut lower[0];
        c.rhs.fill(0.0);
        c.e.fill(0.0);
        for jc in 1..c.m - 1 {
            for ic in 1..c.m - 1 {
                let k = jc * c.m + ic;
                if c.mask[k] != FREE {
                    continue;
                }
                let f = 2 * jc * fine_m + 2 * ic;
                let w = 4.0 * r[f]
                    + 2.0 * (r[f - 1] + r[f + 1] + r[f - fine_m] + r[f + fine_m])
                    + r[f - fine_m - 1]
                    + r[f - fine_m + 1]
                    + r[f + fine_m - 1]
                    + r[f + fine_m + 1];
                c.rhs[k] = 4.0 * w / 16.0;
            }
        }
    }

    /// One V-cycle on the correction equation of level `l`: pre-smoothing red then black,
    /// post-smoothing black then red, so that the cycle is a symmetric operator.
    fn cycle(&mut self, l: usize) {
        let last = self.levels.len() - 1;
        if l == last {
            let level = &mut self.levels[l];
            smooth(level.m, &level.colours, &mut level.e, &level.rhs, 15, false);
            smooth(level.m, &level.colours, &mut level.e, &level.rhs, 15, true);
            return;
        }
        {
            let level = &mut self.levels[l];
            smooth(level.m, &level.colours, &mut level.e, &level.rhs, 2, false);
            residual(
                level.m,
                &level.colours,
                &level.e,
                &level.rhs,
                &mut level.res,
            );
        }
        self.restrict_into(l + 1);
        self.cycle(l + 1);
        let (upper, lower) = self.levels.split_at_mut(l + 1);
        let fine = &mut upper[l];
        prolong(&lower[0], fine.m, &mut fine.e, &fine.mask);
        smooth(fine.m, &fine.colours, &mut fine.e, &fine.rhs, 2, true);
    }
}

/// Scalar product.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// q = 4p − Σ p at free points (p is zero at fixed points), zero elsewhere.
fn apply(m: usize, colours: &[Vec<u32>; 2], p: &[f64], q: &mut [f64]) {
    q.fill(0.0);
    for list in colours {
        for &k in list {
            let k = k as usize;
            q[k] = 4.0 * p[k] - p[k - 1] - p[k + 1] - p[k - m] - p[k + m];
        }
    }
}

/// Adds the bilinear interpolation of the coarse correction to the free points of `e`.
fn prolong(coarse: &Level, m: usize, e: &mut [f64], mask: &[u8]) {
    let cm = coarse.m;
    for j in 1..m - 1 {
        for i in 1..m - 1 {
            let k = j * m + i;
            if mask[k] != FREE {
                continue;
            }
            let (jc, ic) = (j / 2, i / 2);
            let (fj, fi) = (j % 2, i % 2);
            let at = |a: usize, b: usize| coarse.e[a * cm + b];
            let v = match (fj, fi) {
                (0, 0) => at(jc, ic),
                (0, 1) => 0.5 * (at(jc, ic) + at(jc, ic + 1)),
                (1, 0) => 0.5 * (at(jc, ic) + at(jc + 1, ic)),
                _ => 0.25 * (at(jc, ic) + at(jc, ic + 1) + at(jc + 1, ic) + at(jc + 1, ic + 1)),
            };
            e[k] += v;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn annulus_potential_is_logarithmic() {
        // u = 0 on a disc of radius 4, u = 1 beyond radius 60: the continuum solution is
        // ln(r/4)/ln(60/4); the lattice one agrees to O(1/r²) away from the boundaries.
        let m = 129;
        let c = 64.0;
        let mut mask = vec![FREE; m * m];
        let mut u = vec![0.5; m * m];
        for j in 0..m {
            for i in 0..m {
                let r = ((i as f64 - c).powi(2) + (j as f64 - c).powi(2)).sqrt();
                let k = j * m + i;
                if r <= 4.0 {
                    mask[k] = FIXED;
                    u[k] = 0.0;
                } else if r >= 60.0 || i == 0 || j == 0 || i == m - 1 || j == m - 1 {
                    mask[k] = FIXED;
                    u[k] = 1.0;
                }
            }
        }
        let mut mg = Multigrid::new(m);
        let (cycles, res) = mg.solve(&mask, &mut u, 1e-10, 100);
        assert!(res < 1e-10, "residual {res} after {cycles} cycles");
        assert!(cycles < 40, "multigrid took {cycles} cycles");
        let mut worst = 0.0f64;
        for (i, j) in [(84usize, 64usize), (64, 94), (100, 100), (64, 30)] {
            let r = ((i as f64 - c).powi(2) + (j as f64 - c).powi(2)).sqrt();
            let exact = (r / 4.0).ln() / (60.0f64 / 4.0).ln();
            worst = worst.max((u[j * m + i] - exact).abs());
        }
        // The staircase boundaries shift the effective radii by about half a site.
        assert!(worst < 0.02, "largest deviation from ln r: {worst}");
    }
}

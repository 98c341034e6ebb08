//! The engine's nonlinear Gauss–Seidel on a local problem given by its matrix W.
//!
//! The engine keeps u = W r + q implicitly in the bodies' velocities; here u is a vector and
//! a change of contact α's impulse adds W's columns of α times the change. Each contact's
//! problem is solved exactly by [`solve_local`], with the same relaxation, order, stopping
//! rule and residual as the engine's solve ([`crate::solver`]), so that a step's problem gives
//! the step's impulses.

use granular_core::glam::DVec2;
use granular_core::rand::seq::SliceRandom;
use granular_core::{Friction, rng};

use crate::error::ContactError;
use crate::graph::{CoulombCone, Local};
use crate::local::{Delassus, solve_local};
use crate::problem::{LocalProblem, Reactions};
use crate::settings::Settings;
use crate::solver::ROUNDOFF;

/// What a solve of a [`LocalProblem`] reached.
#[derive(Debug, Clone, PartialEq)]
pub struct LocalSolve {
    /// The impulses r and velocities u = W r + q.
    pub reactions: Reactions,
    /// The engine's residual of r (docs/theory.md): the De Saxcé natural-map error with
    /// ρ_α = 1/w_n,α, relative to max(‖r‖, ‖ρ q⁰‖ over the closing contacts).
    pub residual: f64,
    /// Gauss–Seidel sweeps done.
    pub sweeps: usize,
    /// Whether the residual fell below the tolerance.
    pub converged: bool,
}

/// A contact's diagonal block and cone.
#[derive(Debug, Clone, Copy)]
struct Block {
    w: Delassus,
    cone: CoulombCone,
}

/// Relative size of the off-block-form part of a diagonal block accepted as roundoff.
const BLOCK_FORM: f64 = 1e-12;

impl LocalProblem {
    /// Solves the problem by the engine's nonlinear Gauss–Seidel from `start` (zero if
    /// none), with the settings' tolerance, iteration cap, relaxation and shuffling.
    ///
    /// The engine's exact local solver needs each diagonal block of W in the form of a disk
    /// or sphere contact, w_n ⊕ w_t I (what every problem the engine exports has).
    ///
    /// ```
    /// use granular_contact::{LocalProblem, Settings, SparseMatrix};
    /// // One disk (m = 1, q = 1/2) on a floor, approaching at 1 and sliding at 2, μ = 0.1:
    /// // r_n = 1 stops it, and friction takes μ r_n off the slip.
    /// let w = SparseMatrix::from_triplets(2, 2, vec![(0, 0, 1.0), (1, 1, 3.0)]);
    /// let problem = LocalProblem { dim: 2, w, q: vec![-1.0, 2.0], mu: vec![0.1], ..Default::default() };
    /// let solve = problem.solve(&Settings::new(1e-3), None)?;
    /// assert_eq!(solve.reactions.r, vec![1.0, -0.1]);
    /// assert!((solve.reactions.u[1] - 1.7).abs() < 1e-15 && solve.converged);
    /// # Ok::<(), granular_contact::ContactError>(())
    /// ```
    ///
    /// # Errors
    /// An invalid problem or settings, a diagonal block not of that form or with w_n ≤ 0,
    /// a start of the wrong length, or a diverging solve.
    pub fn solve(
        &self,
        settings: &Settings,
        start: Option<&[f64]>,
    ) -> Result<LocalSolve, ContactError> {
        settings.validate()?;
        self.validate()?;
        let blocks = self.blocks()?;
        let n = self.q.len();
        let mut r = match start {
            Some(s) if s.len() == n => s.to_vec(),
            Some(s) => {
                return Err(ContactError::InvalidProblem(format!(
                    "a start of {} impulses for {n} unknowns",
                    s.len()
                )));
            }
            None => vec![0.0; n],
        };
        let mut u = self.velocity(&r);
        let free_scale: f64 = blocks
            .iter()
            .enumerate()
            .map(|(a, b)| needed_squared(self.local(&self.q, a), b.w))
            .sum();
        let mut order: Vec<usize> = (0..blocks.len()).collect();
        let mut shuffle = settings.shuffle.map(|seed| rng::stream(seed, 0));
        let (tolerance, cap) = (settings.tolerance, settings.max_iterations);
        let (mut sweeps, mut residual) = (0, f64::INFINITY);
        while sweeps < cap {
            if let Some(rng) = &mut shuffle {
                order.shuffle(rng);
            }
            let (change, impulse) =
                self.sweep(&blocks, &order, settings.relaxation, &mut r, &mut u);
            sweeps += 1;
            let scale = impulse.max(free_scale).sqrt();
            let moved = if scale > 0.0 {
                change.sqrt() / scale
            } else {
                change.sqrt()
            };
            if moved <= tolerance || sweeps == cap || !moved.is_finite() {
                residual = self.residual(&blocks, &r, &u, free_scale);
                if !residual.is_finite() {
                    return Err(ContactError::Diverged {
                        time: 0.0,
                        residual,
                    });
                }
                if residual <= tolerance || change == 0.0 {
                    break;
                }
            }
        }
        Ok(LocalSolve {
            reactions: Reactions { r, u },
            residual,
            sweeps,
            converged: residual <= tolerance,
        })
    }

    /// The engine's residual of the impulses `r` (docs/theory.md), with u = W r + q.
    ///
    /// # Errors
    /// As [`solve`](Self::solve), for the problem and the length of `r`.
    pub fn residual_of(&self, r: &[f64]) -> Result<f64, ContactError> {
        self.validate()?;
        if r.len() != self.q.len() {
            return Err(ContactError::InvalidProblem(format!(
                "{} impulses for {} unknowns",
                r.len(),
                self.q.len()
            )));
        }
        let blocks = self.blocks()?;
        let free_scale: f64 = blocks
            .iter()
            .enumerate()
            .map(|(a, b)| needed_squared(self.local(&self.q, a), b.w))
            .sum();
        Ok(self.residual(&blocks, r, &self.velocity(r), free_scale))
    }

    /// Contact `a`'s part of the vector `x` in the contact frame (the tangent as a plane
    /// vector, its second component zero in 2D).
    fn local(&self, x: &[f64], a: usize) -> Local<DVec2> {
        let s = &x[a * self.dim..(a + 1) * self.dim];
        Local {
            normal: s[0],
            tangent: DVec2::new(s[1], if self.dim == 3 { s[2] } else { 0.0 }),
        }
    }

    fn store(&self, x: &mut [f64], a: usize, v: Local<DVec2>) {
        let s = &mut x[a * self.dim..(a + 1) * self.dim];
        s[0] = v.normal;
        s[1] = v.tangent.x;
        if self.dim == 3 {
            s[2] = v.tangent.y;
        }
    }

    /// Each contact's diagonal block as a [`Delassus`] block, and its cone.
    fn blocks(&self) -> Result<Vec<Block>, ContactError> {
        let d = self.dim;
        let mut dense = vec![0.0; d * d];
        (0..self.contacts())
            .map(|a| {
                dense.fill(0.0);
                for l in 0..d {
                    let col = a * d + l;
                    for k in self.w.p[col]..self.w.p[col + 1] {
                        let row = self.w.i[k];
                        if (a * d..(a + 1) * d).contains(&row) {
                            dense[(row - a * d) * d + l] = self.w.x[k];
                        }
                    }
                }
                let (wn, wt) = (dense[0], dense[d + 1]);
                let size = dense.iter().map(|v| v.abs()).fold(0.0, f64::max);
                let off: f64 = (0..d * d)
                    .filter(|&k| k % (d + 1) != 0)
                    .map(|k| dense[k].abs())
                    .chain((d == 3).then(|| (dense[8] - wt).abs()))
                    .fold(0.0, f64::max);
                if wn.is_nan() || wn <= 0.0 || off > BLOCK_FORM * size {
                    return Err(ContactError::InvalidProblem(format!(
                        "contact {a}: the diagonal block of W, {dense:?}, is not of a disk or \
                         sphere contact's form w_n ⊕ w_t I with w_n > 0"
                    )));
                }
                let cone = CoulombCone::new(Friction::new(self.mu[a])?);
                Ok(Block {
                    w: Delassus::from_compliances(wn, wt),
                    cone,
                })
            })
            .collect()
    }

    /// One sweep in `order`; returns Σ|Δr|² and Σ|r|².
    fn sweep(
        &self,
        blocks: &[Block],
        order: &[usize],
        relaxation: f64,
        r: &mut [f64],
        u: &mut [f64],
    ) -> (f64, f64) {
        let (mut change, mut impulse) = (0.0, 0.0);
        for &a in order {
            let b = blocks[a];
            let old = self.local(r, a);
            let q = self.local(u, a) - b.w.apply(old);
            let mut new = solve_local(b.w, q, b.cone);
            if relaxation.to_bits() != 1f64.to_bits() {
                new = new * relaxation + old * (1.0 - relaxation);
                if relaxation > 1.0 {
                    new = b.cone.project(new);
                }
            }
            let dr = new - old;
            let mut delta = [0.0; 3];
            self.store(&mut delta, 0, dr);
            for (l, &dl) in delta.iter().enumerate().take(self.dim) {
                if dl != 0.0 {
                    let col = a * self.dim + l;
                    for k in self.w.p[col]..self.w.p[col + 1] {
                        u[self.w.i[k]] += self.w.x[k] * dl;
                    }
                }
            }
            self.store(r, a, new);
            change += dr.length_squared();
            impulse += new.length_squared();
        }
        (change, impulse)
    }

    /// The engine's residual: √Σe_α² / max(‖r‖, √Σ needed²), e_α the De Saxcé error with
    /// ρ_α = 1/w_n, counted as 0 below ρ × 16ε × the magnitude of the terms of u_α.
    fn residual(&self, blocks: &[Block], r: &[f64], u: &[f64], free_scale: f64) -> f64 {
        let mut magnitude: Vec<f64> = self.q.iter().map(|v| v.abs()).collect();
        for (col, &rc) in r.iter().enumerate() {
            for k in self.w.p[col]..self.w.p[col + 1] {
                magnitude[self.w.i[k]] += (self.w.x[k] * rc).abs();
            }
        }
        let (mut error, mut impulse) = (0.0, 0.0);
        for (a, b) in blocks.iter().enumerate() {
            let (ra, ua) = (self.local(r, a), self.local(u, a));
            let rho = 1.0 / b.w.normal();
            let e = b.cone.residual(ua, ra, rho);
            let floor: f64 = rho
                * ROUNDOFF
                * magnitude[a * self.dim..(a + 1) * self.dim]
                    .iter()
                    .sum::<f64>();
            let e = if e <= floor && floor.is_finite() {
                0.0
            } else {
                e
            };
            error += e * e;
            impulse += ra.length_squared();
        }
        let scale = impulse.max(free_scale).sqrt();
        if scale > 0.0 {
            error.sqrt() / scale
        } else {
            error.sqrt()
        }
    }
}

/// |q⁰/w_n|² of a contact whose free motion closes it, 0 otherwise (as the engine's scale).
fn needed_squared(free: Local<DVec2>, w: Delassus) -> f64 {
    if free.normal < 0.0 {
        (free * (1.0 / w.normal())).length_squared()
    } else {
        0.0
    }
}

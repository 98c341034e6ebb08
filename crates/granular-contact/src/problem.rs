//! The frictional contact problem of one step in its local form, as FCLIB states it
//! (Acary, Brémond, Koziara, Pérignon 2014): find the impulses r and velocities u with
//!
//! u = W r + q,  per contact α: r_α ∈ K_α = {‖r_t‖ ≤ μ_α r_n},
//! û_α = (u_n + μ_α‖u_t‖, u_t) ∈ K_α*,  r_α ⊥ û_α,
//!
//! each contact's components stored normal first, then its tangential ones (one in 2D, two
//! in 3D). [`ContactDynamics::local_problem`](crate::ContactDynamics::local_problem) builds it
//! from a step; [`LocalProblem::solve`] solves it by the engine's Gauss–Seidel; with the
//! `fclib` feature, `export_fclib` and `import_fclib` write and read it in FCLIB's HDF5
//! layout (docs/theory.md gives the mapping).

use crate::error::ContactError;

/// A sparse matrix in compressed columns, FCLIB's `nz = −1` storage: the rows and values of
/// column k are `i[p[k]..p[k+1]]` and `x[p[k]..p[k+1]]`, rows increasing within a column.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SparseMatrix {
    /// Rows.
    pub m: usize,
    /// Columns.
    pub n: usize,
    /// Column starts, n + 1 of them (`p[0] = 0`, `p[n]` the number of stored entries).
    pub p: Vec<usize>,
    /// Row of each stored entry.
    pub i: Vec<usize>,
    /// Value of each stored entry.
    pub x: Vec<f64>,
}

impl SparseMatrix {
    /// The matrix of the triplets (row, column, value) of an m × n matrix, duplicates summed.
    ///
    /// ```
    /// use granular_contact::SparseMatrix;
    /// let a = SparseMatrix::from_triplets(2, 2, vec![(1, 0, 2.0), (0, 0, 1.0), (1, 0, 3.0)]);
    /// assert_eq!((a.p.as_slice(), a.i.as_slice(), a.x.as_slice()), (&[0, 2, 2][..], &[0, 1][..], &[1.0, 5.0][..]));
    /// ```
    #[must_use]
    pub fn from_triplets(m: usize, n: usize, mut triplets: Vec<(usize, usize, f64)>) -> Self {
        triplets.sort_unstable_by_key(|&(row, col, _)| (col, row));
        let mut p = vec![0; n + 1];
        let (mut i, mut x): (Vec<usize>, Vec<f64>) = (Vec::new(), Vec::new());
        let mut last = None;
        for (row, col, value) in triplets {
            if last == Some((row, col)) {
                if let Some(v) = x.last_mut() {
                    *v += value;
                }
                continue;
            }
            last = Some((row, col));
            p[col + 1] += 1;
            i.push(row);
            x.push(value);
        }
        for k in 0..n {
            p[k + 1] += p[k];
        }
        Self { m, n, p, i, x }
    }

    /// y += A x.
    pub fn multiply_add(&self, x: &[f64], y: &mut [f64]) {
        for (col, &xc) in x.iter().enumerate().take(self.n) {
            for k in self.p[col]..self.p[col + 1] {
                y[self.i[k]] += self.x[k] * xc;
            }
        }
    }

    /// Checks the storage: n + 1 increasing column starts, rows in range and increasing
    /// within each column, as many rows as values, finite values.
    ///
    /// # Errors
    /// [`ContactError::InvalidProblem`] naming the first inconsistency.
    pub fn validate(&self) -> Result<(), ContactError> {
        let bad = |what: String| Err(ContactError::InvalidProblem(what));
        if self.p.len() != self.n + 1 || self.p[0] != 0 {
            return bad(format!(
                "W has {} column starts for {} columns (or p[0] ≠ 0)",
                self.p.len(),
                self.n
            ));
        }
        let nnz = self.p[self.n];
        if self.i.len() != nnz || self.x.len() != nnz {
            return bad(format!(
                "W stores {} rows and {} values for {nnz} entries",
                self.i.len(),
                self.x.len()
            ));
        }
        for col in 0..self.n {
            let (start, end) = (self.p[col], self.p[col + 1]);
            if end < start {
                return bad(format!("W's column starts decrease at column {col}"));
            }
            let rows = &self.i[start..end];
            if rows.iter().any(|&r| r >= self.m) || rows.windows(2).any(|w| w[0] >= w[1]) {
                return bad(format!(
                    "W's column {col} has rows out of range or not increasing"
                ));
            }
        }
        if let Some(k) = self.x.iter().position(|v| !v.is_finite()) {
            return bad(format!("W's entry {k} is not finite ({})", self.x[k]));
        }
        Ok(())
    }
}

/// FCLIB's description of a problem (`/fclib_local/info`).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct ProblemInfo {
    /// A short title.
    pub title: String,
    /// What the problem is.
    pub description: String,
    /// Its mathematical properties.
    pub math_info: String,
}

/// A solution or a guess of a local problem: the impulses r and velocities u, in the
/// problem's contact order (FCLIB's `/solution` and `/guesses/k`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Reactions {
    /// Impulses, `dim` per contact, normal first.
    pub r: Vec<f64>,
    /// Velocities u = W r + q.
    pub u: Vec<f64>,
}

/// A frictional contact problem in local form (FCLIB's `fclib_local` without the optional
/// equality constraints R, V, s).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LocalProblem {
    /// Space dimension, 2 or 3: the components per contact.
    pub dim: usize,
    /// The Delassus operator W, (dim × contacts)².
    pub w: SparseMatrix,
    /// The free velocity q.
    pub q: Vec<f64>,
    /// The friction coefficient of each contact.
    pub mu: Vec<f64>,
    /// Title, description and mathematical information.
    pub info: Option<ProblemInfo>,
    /// The solution, if known.
    pub solution: Option<Reactions>,
    /// Initial guesses.
    pub guesses: Vec<Reactions>,
}

impl LocalProblem {
    /// Number of contacts.
    #[must_use]
    pub fn contacts(&self) -> usize {
        self.mu.len()
    }

    /// Checks the sizes and values: dim 2 or 3, W square of dim × contacts, q and any
    /// solution or guess of that length, μ ≥ 0, everything finite.
    ///
    /// # Errors
    /// [`ContactError::InvalidProblem`] naming the first inconsistency.
    pub fn validate(&self) -> Result<(), ContactError> {
        let bad = |what: String| Err(ContactError::InvalidProblem(what));
        if self.dim != 2 && self.dim != 3 {
            return bad(format!("space dimension {} (2 or 3)", self.dim));
        }
        let n = self.dim * self.contacts();
        if self.w.m != n || self.w.n != n || self.q.len() != n {
            return bad(format!(
                "W is {} × {} and q has {} entries for {} contacts in {}D",
                self.w.m,
                self.w.n,
                self.q.len(),
                self.contacts(),
                self.dim
            ));
        }
        self.w.validate()?;
        if let Some(k) = self.q.iter().position(|v| !v.is_finite()) {
            return bad(format!("q[{k}] is not finite ({})", self.q[k]));
        }
        if let Some(k) = self.mu.iter().position(|v| !(v.is_finite() && *v >= 0.0)) {
            return bad(format!(
                "μ[{k}] = {} is not a friction coefficient",
                self.mu[k]
            ));
        }
        for r in self.solution.iter().chain(&self.guesses) {
            if r.r.len() != n || r.u.len() != n {
                return bad(format!(
                    "a solution or guess has {} impulses and {} velocities for {n} unknowns",
                    r.r.len(),
                    r.u.len()
                ));
            }
        }
        Ok(())
    }

    /// u = W r + q.
    #[must_use]
    pub fn velocity(&self, r: &[f64]) -> Vec<f64> {
        let mut u = self.q.clone();
        self.w.multiply_add(r, &mut u);
        u
    }
}

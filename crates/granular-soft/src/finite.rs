//! Finiteness of the state columns.
//!
//! Each step, the force pass sums every force and rolling torque it adds to the columns
//! ([`Contributions`]); one test of that sum after the pass replaces a pass over the force
//! and torque columns. The sum is finite when every term is (a NaN or an infinity makes it
//! NaN or infinite, and nothing turns either back into a finite number), and the columns
//! are then sums of finite terms: finite unless they overflow. The spin torque of a
//! tangential force, (a n) × f_t, is finite when f = f_n n + f_t is (a unit n, a finite
//! radius), so only the rolling torque needs a sum of its own. When the test fails, the
//! slow path ([`StateColumns::first_non_finite`]) searches the columns for the first bad
//! particle; a sum that overflowed while every entry is finite finds none and reports none.
//!
//! Every column (positions and velocities too) is read once per call by the same fast test
//! (a column's sum), then the same search.

use granular_core::{Angular, Spin, Vector};

/// Whether every entry of a column of vectors is finite.
#[inline]
fn vectors_finite<V: Vector>(column: &[V]) -> bool {
    let mut acc = V::ZERO;
    for &c in column {
        acc += c;
    }
    acc.is_finite()
}

/// Whether every entry of a column of angular quantities is finite.
#[inline]
fn angulars_finite<A: Angular>(column: impl Iterator<Item = A>) -> bool {
    let mut acc = A::ZERO;
    for c in column {
        acc += c;
    }
    acc.is_finite()
}

/// The sum of every force and rolling torque a force pass adds to the columns: finite iff
/// every contribution is (or the sum overflowed, which only sends the check to its search).
/// Three additions per contact, beside a law of a few hundred operations, and no pass of
/// its own over the columns.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Contributions<V: Vector> {
    force: V,
    rolling_torque: V::Angular,
}

impl<V: Vector> Contributions<V> {
    /// No contribution yet.
    pub(crate) fn new() -> Self {
        Self {
            force: V::ZERO,
            rolling_torque: V::Angular::ZERO,
        }
    }

    /// A contact force, added to one body (and its opposite to the other).
    #[inline(always)]
    pub(crate) fn force(&mut self, f: V) {
        self.force += f;
    }

    /// A rolling torque, added to one body (and its opposite to the other).
    #[inline(always)]
    pub(crate) fn rolling_torque(&mut self, t: V::Angular) {
        self.rolling_torque += t;
    }

    /// The contributions of `other` too.
    #[inline(always)]
    pub(crate) fn add(&mut self, other: &Self) {
        self.force += other.force;
        self.rolling_torque += other.rolling_torque;
    }

    /// Whether every contribution was finite (false too when the sum overflowed).
    pub(crate) fn finite(&self) -> bool {
        self.force.is_finite() && self.rolling_torque.is_finite()
    }
}

/// The state columns of a step, all in the engine's numbering.
pub(crate) struct StateColumns<'a, V: Vector, S: Spin> {
    pub(crate) x: &'a [V],
    pub(crate) v: &'a [V],
    pub(crate) w: &'a [S::Omega<V>],
    pub(crate) force: &'a [V],
    pub(crate) torque: &'a [S::Omega<V>],
}

impl<V: Vector, S: Spin> StateColumns<'_, V, S> {
    /// The first particle with a non-finite entry, and which quantity it is, if any.
    pub(crate) fn first_non_finite(&self) -> Option<(usize, &'static str)> {
        let omega = |w: &S::Omega<V>| S::omega::<V>(*w);
        let spin_ok = !S::ROTATES
            || (angulars_finite(self.w.iter().map(omega))
                && angulars_finite(self.torque.iter().map(omega)));
        if vectors_finite(self.x) && vectors_finite(self.v) && vectors_finite(self.force) && spin_ok
        {
            return None;
        }
        let bad_v = |c: &[V]| c.iter().position(|p| !p.is_finite());
        let bad_w = |c: &[S::Omega<V>]| c.iter().position(|w| !omega(w).is_finite());
        let mut found: Option<(usize, &'static str)> = None;
        let mut keep = |hit: Option<usize>, what: &'static str| {
            if let Some(i) = hit
                && found.is_none_or(|(j, _)| i < j)
            {
                found = Some((i, what));
            }
        };
        keep(bad_v(self.force), "force");
        if S::ROTATES {
            keep(bad_w(self.torque), "torque");
            keep(bad_w(self.w), "angular velocity");
        }
        keep(bad_v(self.v), "velocity");
        keep(bad_v(self.x), "position");
        found
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;
    use granular_core::Spinning;

    #[test]
    fn a_sum_of_contributions_is_finite_iff_every_one_is() {
        let sum = |forces: &[DVec3], torques: &[DVec3]| {
            let mut c = Contributions::<DVec3>::new();
            forces.iter().for_each(|&f| c.force(f));
            torques.iter().for_each(|&t| c.rolling_torque(t));
            let mut total = Contributions::new();
            total.add(&c);
            total.finite()
        };
        let big = DVec3::splat(1e300);
        assert!(sum(&[big, -big, DVec3::ONE], &[big]));
        assert!(!sum(&[DVec3::ONE, DVec3::new(0.0, f64::NAN, 0.0)], &[]));
        assert!(!sum(&[DVec3::ONE], &[DVec3::new(0.0, 0.0, f64::INFINITY)]));
        // +∞ and −∞ meet as NaN: still not finite.
        let inf = DVec3::new(f64::INFINITY, 0.0, 0.0);
        assert!(!sum(&[inf, -inf], &[]));
    }

    #[test]
    fn finds_the_first_bad_particle_in_any_column() {
        let x = vec![DVec3::ONE; 4];
        let mut w = vec![DVec3::ZERO; 4];
        let cols = |w: &[DVec3]| {
            StateColumns::<DVec3, Spinning> {
                x: &x,
                v: &x,
                w,
                force: &x,
                torque: &x,
            }
            .first_non_finite()
        };
        assert_eq!(cols(&w), None);
        w[2].y = f64::INFINITY;
        assert_eq!(cols(&w), Some((2, "angular velocity")));
        w[1].z = f64::NAN;
        assert_eq!(cols(&w), Some((1, "angular velocity")));
        // Large but finite values are finite.
        w.iter_mut().for_each(|v| *v = DVec3::splat(1e300));
        assert_eq!(cols(&w), None);
    }
}

//! Finiteness of the state columns, checked once per step.
//!
//! The fast test sums a column: the sum is finite when every entry is (a NaN or an infinity
//! makes it NaN or infinite, and nothing turns either back into a finite number). A sum of
//! finite entries that overflows only sends the check to its second pass, which looks for
//! the first bad particle and, finding none, reports none. One addition per component and
//! no multiply per entry.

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

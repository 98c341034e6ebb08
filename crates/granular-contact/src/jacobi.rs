//! Projected Jacobi over the contacts of a step: every local problem is solved from the
//! same velocities, and the changes are applied together.
//!
//! Undamped, Jacobi overshoots wherever a body has several contacts. Each change is damped
//! by ω_α = 1/max(k_i, k_j), k the number of contacts of a movable body in the step (walls
//! do not count): with the Delassus operator scaled by its diagonal blocks, whose
//! off-diagonal blocks have norm ≤ 1 (Cauchy–Schwarz on a positive semi-definite W),
//! Gershgorin bounds the damped iteration's eigenvalues by
//! ω_α + (k_i − 1)/k_i + (k_j − 1)/k_j < 2, so the linear part converges (docs/theory.md).
//! A blend with ω ≤ 1 of two impulses in the cone stays in the cone.

use granular_core::{Spin, Vector};

use crate::contact::{Contact, Partner};
use crate::graph::Local;
use crate::law::ContactLaw;
use crate::solver::{Bodies, local, shifted};

/// Reusable buffers of the Jacobi solver.
#[derive(Debug, Clone, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct Jacobi<V> {
    damping: Vec<f64>,
    next: Vec<Local<V>>,
    count: Vec<u32>,
}

impl<V: Vector> Jacobi<V> {
    /// Sets the damping of each contact from the contact counts of its bodies.
    pub(crate) fn prepare(&mut self, contacts: &[Contact<V>], particles: usize, inv_mass: &[f64]) {
        self.count.clear();
        self.count.resize(particles, 0);
        let movable = |i: usize| inv_mass[i] > 0.0;
        for c in contacts {
            if movable(c.i) {
                self.count[c.i] += 1;
            }
            if let Partner::Particle(j) = c.partner
                && movable(j)
            {
                self.count[j] += 1;
            }
        }
        self.damping.clear();
        self.damping.extend(contacts.iter().map(|c| {
            let j = match c.partner {
                Partner::Particle(j) => self.count[j],
                Partner::Wall { .. } => 0,
            };
            1.0 / f64::from(self.count[c.i].max(j).max(1))
        }));
    }

    /// One damped Jacobi sweep; returns Σ|Δr|² and Σ|r|².
    pub(crate) fn sweep<S: Spin, L: ContactLaw<S>>(
        &mut self,
        contacts: &mut [Contact<V>],
        bodies: &mut Bodies<'_, V, S>,
    ) -> (f64, f64) {
        self.next.clear();
        for (c, &omega) in contacts.iter().zip(&self.damping) {
            let q = bodies.local_velocity::<L>(c) - c.w.apply(c.impulse);
            let new = local::<V, S, L>(c, q);
            self.next.push(c.impulse + (new - c.impulse) * omega);
        }
        let (mut change, mut impulse) = (0.0, 0.0);
        for (c, &new) in contacts.iter_mut().zip(&self.next) {
            let dr = new - c.impulse;
            bodies.apply::<L>(c, dr);
            c.impulse = new;
            change += dr.length_squared();
            impulse += shifted::<V, S, L>(c, new).length_squared();
        }
        (change, impulse)
    }
}

//! Renumbering the particles in cell order as they diffuse.
//!
//! An event reads the states of the particles in the adjacent cells. Numbered cell by cell
//! (row-major cell order, as at the start), those lie in a few short runs of memory; as the
//! particles diffuse, the numbering decorrelates from their positions and every neighbour
//! becomes a separate trip to memory. So every
//! [`DEFAULT_RENUMBER_EVERY`](super::DEFAULT_RENUMBER_EVERY) collisions per particle (by
//! default) the engine numbers them in cell order again. Measured (docs/performance.md,
//! § granular-events), the gain is within the noise: a neighbour's state is a whole cache
//! line whatever the numbering. It is kept so that neither a long run nor a scene numbered
//! at random can drift into the worst order, at +0.2 % instructions.
//!
//! Nothing is predicted again and no state is advanced: each state carries its own time,
//! so the records (states, predictions, counters, detector histories, cell places with the
//! user's indices) are only moved, the partners named by predictions and the members of
//! the cells renamed, and the calendar refilled with the same times. The trajectories are
//! the same bit for bit; only events at exactly equal times may come in another order (the
//! calendar breaks ties by index), which can swap the roles of i and j in a collision and
//! so move sums over collisions (the virial) by roundoff.

use granular_collision::CollisionLaw;
use granular_core::Spin;
use granular_scene::ParryVector;

use super::{EventDriven, EventKind, Kind};
use crate::calendar::EventCalendar;

/// `column[new] = old column[order[new]]`.
fn permute<T: Copy>(column: &mut Vec<T>, order: &[u32]) {
    if column.len() == order.len() {
        *column = order.iter().map(|&old| column[old as usize]).collect();
    }
}

impl<V: ParryVector, S: Spin, L: CollisionLaw<V, S>, Q: EventCalendar> EventDriven<V, S, L, Q> {
    /// Renumbers the particles in cell order when enough collisions have passed since the
    /// last time.
    #[inline]
    pub(super) fn renumber_if_due(&mut self) {
        if self.since_renumbered >= self.renumber_after {
            self.renumber();
        }
    }

    /// Numbers the particles in cell order (see the module documentation). Out of line:
    /// rare, and it would crowd the event loop it is called from.
    #[cold]
    #[inline(never)]
    fn renumber(&mut self) {
        self.since_renumbered = 0;
        let order = self.cells.cell_order();
        if order
            .iter()
            .enumerate()
            .all(|(new, &old)| new == old as usize)
        {
            return;
        }
        let mut new_index = vec![0u32; order.len()];
        for (new, &old) in order.iter().enumerate() {
            new_index[old as usize] = new as u32;
        }
        let times: Vec<f64> = order
            .iter()
            .map(|&old| self.queue.time_of(old as usize))
            .collect();
        permute(&mut self.state, &order);
        permute(&mut self.radius, &order);
        permute(&mut self.inv_mass, &order);
        permute(&mut self.inv_inertia, &order);
        permute(&mut self.omega, &order);
        permute(&mut self.collisions_high, &order);
        permute(&mut self.agenda, &order);
        permute(&mut self.tracks, &order);
        permute(&mut self.resting, &order);
        permute(&mut self.laws.material, &order);
        permute(&mut self.unwrap, &order);
        for a in &mut self.agenda {
            if a.kind == Kind::Pair {
                a.partner = new_index[a.partner as usize];
            }
            if a.second_kind == Kind::Pair {
                a.second_partner = new_index[a.second_partner as usize];
            }
        }
        for r in &mut self.rank {
            *r = new_index[*r as usize];
        }
        self.cells.renumber(&new_index);
        self.queue = Q::with_particles(order.len());
        for (i, &t) in times.iter().enumerate() {
            if t < f64::INFINITY {
                self.queue.set(i, t);
            }
        }
    }

    /// `kind` with the particles named as the scene numbers them.
    pub(super) fn in_user_numbering(&self, kind: EventKind) -> EventKind {
        let user = |i: usize| self.user(i);
        match kind {
            EventKind::Collision { i, j } => EventKind::Collision {
                i: user(i),
                j: user(j),
            },
            EventKind::WallCollision { particle, wall } => EventKind::WallCollision {
                particle: user(particle),
                wall,
            },
            EventKind::CellCrossing { particle } => EventKind::CellCrossing {
                particle: user(particle),
            },
            EventKind::Stale { particle } => EventKind::Stale {
                particle: user(particle),
            },
            EventKind::Recheck { particle } => EventKind::Recheck {
                particle: user(particle),
            },
        }
    }
}

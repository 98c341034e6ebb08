//! Event calendars: which particle has the earliest predicted event.
//!
//! The engine keeps one predicted event per particle (its earliest known one, see
//! [`crate::engine`]); a calendar only orders the particles by the time of that event.
//! Stale events — a partner collided since the prediction — are recognised by the engine
//! from per-particle collision counters when they come up, so a calendar never has to
//! search for them.
//!
//! Two implementations behind one trait:
//! - [`TournamentTree`] (the default): a complete eight-way tournament tree with one leaf
//!   per particle, eight sibling times per cache line, each inner node holding the
//!   earliest time of its children and (apart, beside it) whose it is; an update walks one
//!   leaf-to-root path and stops at the first unchanged parent, O(log₈ N) with no
//!   allocation and no stale entries, and the earliest event is read at the root;
//! - [`LazyHeap`]: a binary heap that pushes a new entry at every update and skips
//!   superseded entries (recognised by a per-particle version counter) when they reach the
//!   top — the textbook calendar with lazy deletion.

mod heap;
mod tournament;

pub use heap::LazyHeap;
pub use tournament::TournamentTree;

/// A priority queue of one time per particle.
pub trait EventCalendar: core::fmt::Debug + Send {
    /// A calendar for `particles` particles, every time `+∞` (no event).
    #[must_use]
    fn with_particles(particles: usize) -> Self
    where
        Self: Sized;

    /// Sets the time of particle `particle`'s next event (`+∞` for none).
    fn set(&mut self, particle: usize, time: f64);

    /// The particle with the earliest event and that time, or `None` if there are no
    /// particles. Ties go to either particle.
    #[must_use]
    fn earliest(&mut self) -> Option<(usize, f64)>;

    /// A particle likely to hold the event after the earliest one, or `None`: a hint for
    /// loading its records ahead of time, never needed for correctness (any answer is
    /// correct). The default gives none.
    #[must_use]
    fn likely_next(&self) -> Option<usize> {
        None
    }

    /// The time currently set for `particle`.
    #[must_use]
    fn time_of(&self, particle: usize) -> f64;

    /// Number of particles.
    #[must_use]
    fn len(&self) -> usize;

    /// True if the calendar holds no particles.
    #[must_use]
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Replays `ops` on a calendar and on a plain array, comparing the earliest time and,
    /// on ties, the particle: both calendars give the lowest index (the engine's
    /// trajectories do not depend on the calendar).
    fn agrees_with_scan<C: EventCalendar>(
        n: usize,
        ops: &[(usize, f64)],
    ) -> Result<(), TestCaseError> {
        let mut c = C::with_particles(n);
        let mut plain = vec![f64::INFINITY; n];
        for &(i, t) in ops {
            let i = i % n;
            c.set(i, t);
            plain[i] = t;
            let (p, tc) = c.earliest().expect("non-empty");
            let tmin = plain.iter().copied().fold(f64::INFINITY, f64::min);
            prop_assert_eq!(tc.to_bits(), tmin.to_bits());
            let first = plain.iter().position(|t| t.to_bits() == tmin.to_bits());
            prop_assert_eq!(Some(p), first);
            prop_assert_eq!(c.time_of(i).to_bits(), t.to_bits());
        }
        Ok(())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        // The minimum of an array under arbitrary updates is the independent answer.
        #[test]
        // n up to 600 spans one to four levels of the eight-way tree with partial last
        // blocks; a fifth of the updates clear a particle (+∞), as the engine does, and a
        // fifth set one of four times shared by many particles (exact ties).
        fn calendars_return_the_minimum(
            n in 1usize..600,
            ops in proptest::collection::vec(
                (0usize..600, prop_oneof![
                    3 => 0.0f64..1e3,
                    1 => Just(f64::INFINITY),
                    1 => (0u8..4).prop_map(f64::from),
                ]),
                1..1500,
            ),
        ) {
            agrees_with_scan::<TournamentTree>(n, &ops)?;
            agrees_with_scan::<LazyHeap>(n, &ops)?;
        }
    }

    /// Takes the earliest and sets it to +∞ until none is finite: the times in the order
    /// they came out.
    fn drain<C: EventCalendar>(c: &mut C) -> Vec<f64> {
        let mut out = Vec::new();
        while let Some((p, t)) = c.earliest().filter(|(_, t)| t.is_finite()) {
            assert_eq!(c.time_of(p).to_bits(), t.to_bits(), "particle {p}");
            out.push(t);
            c.set(p, f64::INFINITY);
        }
        out
    }

    // N = 8³ + 5: three full levels and a fourth begun, partial blocks at every level. The
    // times are set in a pseudo-random order (a permutation of the particles), p and
    // p + 500 sharing theirs; draining must give the sorted input.
    #[test]
    fn draining_gives_the_times_in_sorted_order() {
        let n = 8usize.pow(3) + 5;
        let time = |p: usize| ((p * 7_919) % 500) as f64 / 8.0 - 40.0;
        let mut tree = TournamentTree::with_particles(n);
        let mut heap = LazyHeap::with_particles(n);
        // p ↦ (5p + 3) mod 2¹⁰ is a permutation of 0..1024; keep those below n.
        let order = (0..1024usize)
            .map(|p| (5 * p + 3) % 1024)
            .filter(|&p| p < n);
        for p in order {
            tree.set(p, time(p));
            heap.set(p, time(p));
        }
        let mut sorted: Vec<f64> = (0..n).map(time).collect();
        sorted.sort_by(f64::total_cmp);
        let bits = |v: Vec<f64>| v.into_iter().map(f64::to_bits).collect::<Vec<_>>();
        assert_eq!(bits(drain(&mut tree)), bits(sorted.clone()));
        assert_eq!(bits(drain(&mut heap)), bits(sorted));
        // All +∞ again: still some particle, with +∞.
        assert!(
            tree.earliest()
                .is_some_and(|(p, t)| p < n && t.is_infinite())
        );
    }

    // Two particles at the same time, in different blocks and in one block, with later
    // times around them: both come out before any later time, the lower index first
    // (the engine's renumbering relies on ties going by index).
    #[test]
    fn ties_come_out_before_later_times() {
        for (a, b) in [(3usize, 300usize), (17, 18), (0, 519)] {
            let mut tree = TournamentTree::with_particles(520);
            for p in 0..520 {
                tree.set(p, 10.0 + p as f64);
            }
            tree.set(b, 2.5);
            tree.set(a, 2.5);
            tree.set(100, 2.75);
            let first = tree.earliest();
            tree.set(a, f64::INFINITY);
            let second = tree.earliest();
            tree.set(b, f64::INFINITY);
            assert_eq!(first, Some((a, 2.5)));
            assert_eq!(second, Some((b, 2.5)));
            assert_eq!(tree.earliest(), Some((100, 2.75)));
        }
    }

    // −0 and +0 are equal times: the descent compares with ==, not bits.
    #[test]
    fn signed_zeros_are_one_time() {
        let mut tree = TournamentTree::with_particles(70);
        tree.set(65, 0.0);
        tree.set(9, -0.0);
        let (p, t) = tree.earliest().expect("non-empty");
        assert!((p == 9 || p == 65) && t == 0.0);
    }

    /// The hint for the next event: in a tree of one block it is exactly the second
    /// earliest; in a deeper tree, the earliest outside the winner's eighth; none without a
    /// second finite time.
    #[test]
    fn likely_next_is_the_runner_up_outside_the_winners_eighth() {
        let mut small = TournamentTree::with_particles(8);
        for (p, t) in [3.0, 0.5, 7.0, 0.25, 9.0, 0.75, 2.0, 8.0]
            .into_iter()
            .enumerate()
        {
            small.set(p, t);
        }
        assert_eq!(small.earliest().map(|e| e.0), Some(3));
        assert_eq!(small.likely_next(), Some(1));
        // 1000 particles: the root's eight children hold 512 each.
        let mut tree = TournamentTree::with_particles(1000);
        tree.set(0, 1.0);
        assert_eq!(tree.likely_next(), None);
        tree.set(999, 3.0);
        tree.set(600, 2.0);
        tree.set(5, 1.5); // in the winner's eighth: not seen by the hint
        assert_eq!(tree.likely_next(), Some(600));
        assert_eq!(LazyHeap::with_particles(4).likely_next(), None);
    }

    #[test]
    fn empty_and_infinite() {
        let mut t = TournamentTree::with_particles(0);
        assert!(t.earliest().is_none() && t.is_empty());
        let mut t = TournamentTree::with_particles(3);
        assert!(t.earliest().is_some_and(|(p, t)| p < 3 && t.is_infinite()));
        let mut h = LazyHeap::with_particles(3);
        assert!(h.earliest().is_some_and(|(_, t)| t.is_infinite()));
        h.set(2, 1.0);
        h.set(2, f64::INFINITY);
        h.set(1, 5.0);
        assert_eq!(h.earliest().map(|(p, _)| p), Some(1));
    }
}

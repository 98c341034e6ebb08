//! A binary heap with lazy deletion.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use super::EventCalendar;

/// Every update pushes a new entry stamped with the particle's version counter; entries
/// whose stamp is older than the particle's current version were superseded and are
/// dropped when they reach the top. Simple and general, but the heap carries the stale
/// entries (a few per particle) and each update costs a push with its allocation-amortised
/// sift, so it is slower than [`TournamentTree`](super::TournamentTree) (measured in
/// docs/performance.md).
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LazyHeap {
    heap: BinaryHeap<Entry>,
    times: Vec<f64>,
    versions: Vec<u32>,
}

#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
struct Entry {
    time: f64,
    particle: u32,
    version: u32,
}

impl PartialEq for Entry {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Entry {
    /// Reversed: `BinaryHeap` is a max-heap and the earliest time must come first.
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .time
            .total_cmp(&self.time)
            .then(other.particle.cmp(&self.particle))
    }
}

impl LazyHeap {
    /// Stale plus live entries currently in the heap.
    #[must_use]
    pub fn entries(&self) -> usize {
        self.heap.len()
    }

    fn push(&mut self, particle: usize) {
        self.heap.push(Entry {
            time: self.times[particle],
            particle: particle as u32,
            version: self.versions[particle],
        });
    }
}

impl EventCalendar for LazyHeap {
    fn with_particles(particles: usize) -> Self {
        let mut h = Self {
            heap: BinaryHeap::with_capacity(2 * particles),
            times: vec![f64::INFINITY; particles],
            versions: vec![0; particles],
        };
        for p in 0..particles {
            h.push(p);
        }
        h
    }

    #[inline]
    fn set(&mut self, particle: usize, time: f64) {
        self.times[particle] = time;
        self.versions[particle] = self.versions[particle].wrapping_add(1);
        self.push(particle);
        // Superseded entries leave only when they reach the top; rebuild from the live
        // times when they outnumber the live ones three to one, so memory stays O(N).
        if self.heap.len() > 4 * self.times.len() + 64 {
            self.heap.clear();
            for p in 0..self.times.len() {
                self.push(p);
            }
        }
    }

    fn earliest(&mut self) -> Option<(usize, f64)> {
        while let Some(top) = self.heap.peek() {
            let p = top.particle as usize;
            if top.version == self.versions[p] {
                return Some((p, top.time));
            }
            self.heap.pop();
        }
        None
    }

    #[inline]
    fn time_of(&self, particle: usize) -> f64 {
        self.times[particle]
    }

    fn len(&self) -> usize {
        self.times.len()
    }
}

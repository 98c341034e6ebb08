//! Progress reports during long growths.

use std::time::Instant;

/// A snapshot of a growth in progress, passed to the progress callback.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Progress {
    /// Particles in the aggregate so far.
    pub particles: usize,
    /// Particles asked for.
    pub target: usize,
    /// Current extent: largest centre distance from the seed (radial) or largest height
    /// (deposition), in lattice units for lattice growth.
    pub radius: f64,
    /// Particles added per second since the start.
    pub rate: f64,
    /// Seconds since the start.
    pub elapsed: f64,
}

/// Calls the callback every `every` particles and at the end.
pub(crate) struct Reporter<'a> {
    every: usize,
    target: usize,
    start: Instant,
    callback: &'a mut dyn FnMut(&Progress),
}

impl core::fmt::Debug for Reporter<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Reporter")
            .field("every", &self.every)
            .field("target", &self.target)
            .finish_non_exhaustive()
    }
}

impl<'a> Reporter<'a> {
    pub fn new(every: usize, target: usize, callback: &'a mut dyn FnMut(&Progress)) -> Self {
        Self {
            every: every.max(1),
            target,
            start: Instant::now(),
            callback,
        }
    }

    /// Reports if `particles` is a multiple of the interval or the target.
    #[inline]
    pub fn tick(&mut self, particles: usize, radius: impl FnOnce() -> f64) {
        if particles.is_multiple_of(self.every) || particles == self.target {
            let elapsed = self.start.elapsed().as_secs_f64();
            (self.callback)(&Progress {
                particles,
                target: self.target,
                radius: radius(),
                rate: particles as f64 / elapsed.max(1e-9),
                elapsed,
            });
        }
    }

    /// Seconds since the start.
    pub fn elapsed(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }
}

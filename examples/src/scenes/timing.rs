//! Wall-clock and CPU time of a piece of work, for the speed columns of the scenes.

use std::time::{Duration, Instant};

/// Time the calling thread has spent on a CPU (the operating system's thread CPU clock,
/// through the `cpu-time` crate), which a loaded machine inflates far less than the wall
/// clock; `None` where the system has no such clock.
#[must_use]
pub fn on_cpu() -> Option<Duration> {
    cpu_time::ThreadTime::try_now()
        .ok()
        .map(|t| t.as_duration())
}

/// [`on_cpu`] in seconds; NaN where the thread CPU clock is unavailable.
#[must_use]
pub fn cpu_seconds() -> f64 {
    on_cpu().map_or(f64::NAN, |t| t.as_secs_f64())
}

/// Wall-clock and CPU seconds spent on a piece of work.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Wall-clock seconds.
    pub wall: f64,
    /// CPU seconds of the calling thread (NaN where the thread CPU clock is unavailable).
    pub cpu: f64,
}

/// Runs `work` and returns its result with the time it took.
pub fn timed<T>(work: impl FnOnce() -> T) -> (T, Timing) {
    let (wall, cpu) = (Instant::now(), cpu_seconds());
    let value = work();
    let timing = Timing {
        wall: wall.elapsed().as_secs_f64(),
        cpu: cpu_seconds() - cpu,
    };
    (value, timing)
}

//! Progress bars on standard error for the runs that take more than a few seconds.
//!
//! indicatif draws nothing when standard error is not a terminal, so logs, pipes and CI
//! see only the closing block.

use indicatif::{ProgressBar, ProgressStyle};

/// Resolution of a bar over simulated time: it counts thousandths of the run.
const TICKS: u64 = 1000;

/// A bar over `len` items, labelled `what`.
#[must_use]
pub fn bar(len: u64, what: &str) -> ProgressBar {
    let bar = ProgressBar::new(len);
    let style = ProgressStyle::with_template(
        "{msg:>12} [{wide_bar}] {pos}/{len} ({elapsed} elapsed, {eta} left)",
    )
    .unwrap_or_else(|_| ProgressStyle::default_bar());
    bar.set_style(style);
    bar.set_message(what.to_string());
    bar
}

/// A bar over simulated time from 0 to `t_end`.
#[derive(Debug, Clone)]
pub struct TimeBar {
    bar: ProgressBar,
    t_end: f64,
}

impl TimeBar {
    /// A bar for a run to simulated time `t_end`, labelled `what`.
    #[must_use]
    pub fn new(t_end: f64, what: &str) -> Self {
        let bar = bar(TICKS, what);
        let style = ProgressStyle::with_template(
            "{msg:>12} [{wide_bar}] {percent:>3}% ({elapsed} elapsed, {eta} left)",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar());
        bar.set_style(style);
        Self { bar, t_end }
    }

    /// Moves the bar to simulated time `t` (clamped to the run).
    pub fn set(&self, t: f64) {
        let fraction = if self.t_end > 0.0 {
            t / self.t_end
        } else {
            1.0
        };
        self.bar.set_position(ticks(fraction));
    }

    /// Clears the bar from the terminal.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

/// A fraction of the run in ticks, clamped to [0, TICKS]; NaN counts as 0.
fn ticks(fraction: f64) -> u64 {
    let clamped = if fraction.is_nan() {
        0.0
    } else {
        fraction.clamp(0.0, 1.0)
    };
    (clamped * TICKS as f64).round() as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_maps_to_ticks_clamped() {
        assert_eq!(ticks(0.5), 500);
        assert_eq!(ticks(-1.0), 0);
        assert_eq!(ticks(2.0), TICKS);
        assert_eq!(ticks(f64::NAN), 0);
        let bar = TimeBar::new(4.0, "test");
        bar.set(1.0);
        assert_eq!(bar.bar.position(), 250);
        bar.finish();
    }
}

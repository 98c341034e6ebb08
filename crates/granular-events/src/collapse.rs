//! Seeing inelastic collapse coming: infinitely many collisions in a finite time.
//!
//! A particle in a collapsing cluster (a ball bouncing to rest, McNamara–Young's row of
//! three) collides ever more often: its inter-collision times shrink geometrically and
//! sum to a finite time. An event-driven engine that does not notice grinds to a halt
//! (events at one instant) or, once gaps round to zero in f64, lets the cluster falsely
//! escape. The detector watches every collision of every particle for four signs:
//!
//! 1. **shrinking**: the interval Δ_k since the particle's previous collision has been
//!    smaller than Δ_{k−2} for at least `streak` collisions in a row (comparing with two
//!    back covers particles that alternate partners, like the middle one of three), and
//!    over that run the interval shrank by at least `factor`;
//! 2. **window**: more than `max_collisions` collisions within one time window of length
//!    `window` (fixed consecutive windows per particle; any sliding window holding more
//!    than twice that many contains a fixed one holding more than `max_collisions`);
//! 3. **roundoff**: intervals below the resolution of f64 time (4 ulp of t) — the regime
//!    where a naive code reports a false escape — counted with a leak (+2 for each, −1 for
//!    each resolved interval) reaching 2 × `roundoff_streak`;
//! 4. **stalled**: `stall_events` consecutive events at which the simulated time advanced
//!    by less than that resolution.
//!
//! What happens then is the [`CollapsePolicy`]. The defaults fire well before roundoff
//! matters and never on an elastic or a cooling gas (see docs/validation.md).
//!
//! Only dissipation makes a collapse: when the particle law and (if there are walls) the
//! wall law conserve energy ([`CollisionLaw::conserves_energy`]), the engine keeps no
//! per-particle history and runs only the stall guard (4.), counting consecutive
//! collisions without the time advancing.
//!
//! [`CollisionLaw::conserves_energy`]: granular_collision::CollisionLaw::conserves_energy

use granular_core::ParameterError;
use granular_core::params::{in_range, positive};

use crate::error::CollapseReason;

/// Thresholds of the collapse detector.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CollapseDetector {
    streak: u32,
    factor: f64,
    window: Option<(f64, u32)>,
    roundoff_streak: u32,
    stall_events: u64,
}

impl Default for CollapseDetector {
    /// Streak 24 (a random sequence of intervals has odds (1/12!)² ≈ 5·10⁻¹⁸ of such a run)
    /// and factor 10⁻³ (a ball with e = 0.9 is caught 66 bounces in, 0.1 % of t_tot before
    /// it ends; one with e = 0.5 after 24 bounces, long before roundoff), no window,
    /// roundoff streak 3 (Newton's cradle has one zero interval per ball), stall after
    /// 100 000 collisions.
    fn default() -> Self {
        Self {
            streak: 24,
            factor: 1e-3,
            window: None,
            roundoff_streak: 3,
            stall_events: 100_000,
        }
    }
}

impl CollapseDetector {
    /// A detector that never fires (for tests of what happens without one).
    #[must_use]
    pub fn disabled() -> Self {
        Self {
            streak: u32::MAX,
            factor: 0.0,
            window: None,
            roundoff_streak: u32::MAX,
            stall_events: u64::MAX,
        }
    }

    /// Fires after at least `streak` (≥ 2) consecutive collisions of one particle with
    /// Δ_k < Δ_{k−2} over which Δ shrank by `factor` ∈ (0, 1] or more.
    ///
    /// # Errors
    /// `streak` < 2 or `factor` outside (0, 1].
    pub fn shrinking(mut self, streak: u32, factor: f64) -> Result<Self, ParameterError> {
        if streak < 2 {
            return Err(ParameterError::OutOfRange {
                name: "collapse streak",
                value: f64::from(streak),
                range: "[2, ∞)",
            });
        }
        let factor = in_range("collapse shrink factor", factor, 0.0, 1.0, "(0, 1]")?;
        if factor <= 0.0 {
            return Err(ParameterError::OutOfRange {
                name: "collapse shrink factor",
                value: factor,
                range: "(0, 1]",
            });
        }
        self.streak = streak;
        self.factor = factor;
        Ok(self)
    }

    /// Also fires when a particle has more than `max_collisions` (≥ 1) collisions in one
    /// window of length `window` (> 0).
    ///
    /// # Errors
    /// A window that is not finite and positive, or `max_collisions` = 0.
    pub fn window(mut self, window: f64, max_collisions: u32) -> Result<Self, ParameterError> {
        let window = positive("collapse window", window)?;
        if max_collisions == 0 {
            return Err(ParameterError::NotPositive {
                name: "collisions per collapse window",
                value: 0.0,
            });
        }
        self.window = Some((window, max_collisions));
        Ok(self)
    }

    /// Fires when one particle's leaky count of sub-resolution intervals reaches
    /// 2 × `streak` (`streak` ≥ 2; e.g. `streak` of them in a row), or after `stall_events` (≥ 1) events without the time advancing.
    ///
    /// # Errors
    /// `streak` < 2 or `stall_events` = 0.
    pub fn roundoff(mut self, streak: u32, stall_events: u64) -> Result<Self, ParameterError> {
        if streak < 2 {
            return Err(ParameterError::OutOfRange {
                name: "roundoff streak",
                value: f64::from(streak),
                range: "[2, ∞)",
            });
        }
        if stall_events == 0 {
            return Err(ParameterError::NotPositive {
                name: "stall events",
                value: 0.0,
            });
        }
        self.roundoff_streak = streak;
        self.stall_events = stall_events;
        Ok(self)
    }

    /// Events without time advancing after which the run counts as stalled.
    #[must_use]
    pub fn stall_events(&self) -> u64 {
        self.stall_events
    }

    /// Records a collision of a particle at `time`; returns the criterion that fired.
    #[inline]
    ///
    /// `closing` is the distance the pair closed since the particle's previous collision
    /// (approach speed × interval) and `scale` the size of its coordinates: a closing below
    /// 64 ulp of the coordinates means the gaps are no longer resolved.
    pub(crate) fn record(
        &self,
        s: &mut Track,
        time: f64,
        closing: f64,
        scale: f64,
    ) -> Option<CollapseReason> {
        let dt = time - s.last;
        s.last = time;
        let unresolved =
            dt <= 4.0 * f64::EPSILON * time.abs() || closing <= 64.0 * f64::EPSILON * scale;
        // A leaky count: +2 per sub-resolution interval, −1 per resolved one, so a cluster
        // whose gaps rounded to zero (zero and non-zero intervals alternating) builds it
        // up, while Newton's cradle (one zero interval per ball) does not.
        if unresolved {
            s.roundoff = s.roundoff.saturating_add(2);
            if s.roundoff >= self.roundoff_streak.saturating_mul(2) {
                return Some(CollapseReason::Roundoff);
            }
        } else {
            s.roundoff = s.roundoff.saturating_sub(1);
        }
        if dt < s.dt2 && s.dt2.is_finite() {
            if s.streak == 0 {
                s.base = s.dt2;
            }
            s.streak = s.streak.saturating_add(1);
        } else {
            s.streak = 0;
        }
        s.dt2 = s.dt1;
        s.dt1 = dt;
        if s.streak >= self.streak && dt <= self.factor * s.base {
            return Some(CollapseReason::Shrinking);
        }
        if let Some((w, max)) = self.window {
            if time - s.window_start > w {
                s.window_start = time;
                s.window_count = 0;
            }
            s.window_count += 1;
            if s.window_count > max {
                return Some(CollapseReason::Window);
            }
        }
        None
    }
}

/// Per-particle history the detector keeps (52 bytes, aligned to one cache line: both
/// partners' histories are read and written at every collision, and at 56 bytes three in
/// four straddled two lines).
#[derive(Debug, Clone, Copy)]
#[repr(C, align(64))]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct Track {
    last: f64,
    dt1: f64,
    dt2: f64,
    /// The interval before the current shrinking run.
    base: f64,
    window_start: f64,
    window_count: u32,
    streak: u32,
    roundoff: u32,
}

impl Track {
    /// No collision yet.
    pub fn new() -> Self {
        Self {
            last: f64::NEG_INFINITY,
            dt1: f64::INFINITY,
            dt2: f64::INFINITY,
            base: f64::INFINITY,
            window_start: f64::NEG_INFINITY,
            window_count: 0,
            streak: 0,
            roundoff: 0,
        }
    }

    /// Time of the particle's last collision.
    #[inline]
    pub fn last(&self) -> f64 {
        self.last
    }

    /// Time of the collision before the last one (−∞ if none).
    #[inline]
    pub fn previous(&self) -> f64 {
        self.last - self.dt1
    }

    /// Forgets the history (after a particle was put to rest).
    pub fn reset(&mut self) {
        *self = Self::new();
    }
}

/// What the engine does when the detector fires.
///
/// The engine can also run a collapse-free model from the start
/// ([`EngineBuilder::tc_model`](crate::EngineBuilder::tc_model),
/// [`EngineBuilder::elastic_below`](crate::EngineBuilder::elastic_below), or a law with
/// velocity-dependent restitution such as
/// `PerfectSlip<ViscoelasticRestitution>`); docs/theory.md says what each changes.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[non_exhaustive]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum CollapsePolicy {
    /// Stop with [`EventsError::InelasticCollapse`](crate::EventsError::InelasticCollapse):
    /// no silent wrong answer.
    #[default]
    Fail,
    /// Switch on the TC model (Luding & McNamara 1998) with this duration t_c for the rest
    /// of the run: a collision is elastic if either partner collided less than t_c ago.
    Tc(f64),
    /// Switch on a velocity threshold for the rest of the run: collisions approaching
    /// slower than this speed are elastic.
    Threshold(f64),
    /// Put a collapsing particle that touches a fixed floor (a wall whose normal points
    /// against gravity) into resting contact: its normal velocity is set to zero and it
    /// slides on the floor under the tangential part of gravity until a collision lifts
    /// it off. A collapse away from a floor still fails.
    Rest,
}

impl CollapsePolicy {
    /// Checks the parameter of the policy.
    ///
    /// # Errors
    /// A TC duration or threshold speed that is not finite and positive.
    pub fn validated(self) -> Result<Self, ParameterError> {
        match self {
            Self::Tc(t) => positive("TC duration t_c", t).map(Self::Tc),
            Self::Threshold(v) => positive("threshold speed", v).map(Self::Threshold),
            other => Ok(other),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn geometric_series_fires_and_random_intervals_do_not() {
        let d = CollapseDetector::default();
        // Intervals 0.9^k: a bouncing ball with e = 0.9. The first collision has no interval,
        // the next two nothing to compare with two back, so the run starts at collision 3
        // with base Δ₁ = 0.9 and Δ_k = 0.9^k must reach 10⁻³ Δ₁: first at k = 67.
        let mut s = Track::new();
        let (mut t, mut dt, mut fired) = (0.0, 1.0, None);
        for k in 0..200 {
            t += dt;
            dt *= 0.9;
            if let Some(r) = d.record(&mut s, t, 1.0, 1.0) {
                fired = Some((k, r));
                break;
            }
        }
        assert_eq!(fired, Some((67, CollapseReason::Shrinking)));
        // Intervals from a fixed pseudo-random sequence in [0.5, 1.5): never fires.
        let mut s = Track::new();
        let mut t = 0.0;
        let mut x: u64 = 12345;
        for _ in 0..100_000 {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            t += 0.5 + (x >> 11) as f64 / (1u64 << 53) as f64;
            assert!(d.record(&mut s, t, 1.0, 1.0).is_none());
        }
    }

    #[test]
    fn bad_settings_are_rejected() {
        assert!(CollapseDetector::default().shrinking(1, 0.9).is_err());
        assert!(CollapseDetector::default().shrinking(10, 0.0).is_err());
        assert!(CollapseDetector::default().shrinking(10, 1.5).is_err());
        assert!(CollapseDetector::default().window(-1.0, 10).is_err());
        assert!(CollapseDetector::default().window(1.0, 0).is_err());
        assert!(CollapseDetector::default().roundoff(1, 10).is_err());
        assert!(CollapsePolicy::Tc(-1.0).validated().is_err());
        assert!(CollapsePolicy::Threshold(f64::NAN).validated().is_err());
    }
}

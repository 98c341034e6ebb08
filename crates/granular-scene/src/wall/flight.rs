//! Free flight of a particle and the time-of-impact answer.

use granular_core::Vector;

/// A particle in free flight: at time `t0` at `position` with `velocity`, accelerated by
/// uniform `gravity` (zero for none).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct Flight<V: Vector> {
    /// Start time.
    pub t0: f64,
    /// Centre at `t0`.
    pub position: V,
    /// Velocity at `t0`.
    pub velocity: V,
    /// Uniform acceleration.
    pub gravity: V,
    /// Radius.
    pub radius: f64,
}

impl<V: Vector> Flight<V> {
    /// Centre at time `t`.
    #[inline]
    #[must_use]
    pub fn position_at(&self, t: f64) -> V {
        let s = t - self.t0;
        self.position + self.velocity * s + self.gravity * (0.5 * s * s)
    }

    /// Velocity at time `t`.
    #[inline]
    #[must_use]
    pub fn velocity_at(&self, t: f64) -> V {
        self.velocity + self.gravity * (t - self.t0)
    }
}

/// Answer of a time-of-impact query.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Impact {
    /// First contact (gap reaching zero while approaching) at this time.
    At(f64),
    /// No contact before this time; ask again then. Returned at the query horizon, and by
    /// iterative searches that stopped early (they never skip a contact).
    NoneBefore(f64),
}

impl Impact {
    /// The time of impact, if there is one.
    #[must_use]
    pub fn time(self) -> Option<f64> {
        match self {
            Self::At(t) => Some(t),
            Self::NoneBefore(_) => None,
        }
    }
}

/// Relative tolerance of iterative contact searches, in units of the particle radius.
pub const GAP_TOLERANCE: f64 = 1e-12;

/// Smallest `s ∈ [0, s_max]` with `f(s) = c + b s + a s² = 0` crossing downwards (f' < 0),
/// or `s = 0` if `f(0) ≤ 0` and `f` decreases at once (`f'(0) < 0`, or `f'(0) = 0` and
/// `f'' < 0`: a sphere at rest on a floor under gravity); `None` if there is none.
#[must_use]
pub fn first_downward_root(c: f64, b: f64, a: f64, s_max: f64) -> Option<f64> {
    if c <= 0.0 && (b < 0.0 || (b == 0.0 && a < 0.0)) {
        return Some(0.0);
    }
    // Roots by the numerically stable formula; a downward crossing has f' = b + 2 a s < 0.
    let mut roots = [f64::NAN; 2];
    if a == 0.0 {
        if b != 0.0 {
            roots[0] = -c / b;
        }
    } else {
        let disc = b * b - 4.0 * a * c;
        if disc < 0.0 {
            return None;
        }
        let q = -0.5 * (b + b.signum() * disc.sqrt());
        if q == 0.0 {
            roots[0] = 0.0;
        } else {
            roots[0] = q / a;
            roots[1] = c / q;
        }
    }
    roots
        .into_iter()
        .filter(|s| s.is_finite() && *s >= 0.0 && *s <= s_max && b + 2.0 * a * s < 0.0)
        .min_by(f64::total_cmp)
}

/// First time in `[t0, horizon]` at which `gap(t)` reaches zero (to `tolerance`) from above,
/// found by conservative advancement: with `speed_bound(t, horizon)` ≥ |d gap/dt| on
/// `[t, horizon]`, a step of gap/bound can never jump over a root.
///
/// A particle starting in contact (gap ≤ tolerance) and approaching (`approaching(t0)`) hits
/// at `t0`; one in contact and separating is first let go, then tracked.
///
/// Every step is at least a few rounding steps of `t` long: late in a run (t·bound/gap of
/// 10¹³ and more) a step of gap/bound would round to nothing and time would stand still.
/// Within that many rounding steps the particle moves by bound·4 ulp(t), far below any
/// contact tolerance, so nothing physical is skipped.
pub fn conservative_advancement(
    t0: f64,
    horizon: f64,
    tolerance: f64,
    mut gap: impl FnMut(f64) -> f64,
    mut approaching: impl FnMut(f64) -> bool,
    speed_bound: impl Fn(f64, f64) -> f64,
) -> Impact {
    const MAX_STEPS: usize = 10_000;
    let mut t = t0;
    let mut g = gap(t);
    if g <= tolerance {
        if approaching(t) {
            return Impact::At(t);
        }
        // Separating from a contact: step until the gap opens beyond the tolerance. The gap
        // grows at least linearly at first, so doubling steps leave it in O(log) steps.
        let mut dt =
            (tolerance / speed_bound(t, horizon).max(f64::MIN_POSITIVE)).max(time_resolution(t));
        let mut k = 0;
        while g <= tolerance {
            t += dt;
            dt *= 2.0;
            k += 1;
            if t > horizon || k > 200 {
                return Impact::NoneBefore(t.min(horizon));
            }
            g = gap(t);
            if g <= tolerance && approaching(t) {
                return Impact::At(t);
            }
        }
    }
    for _ in 0..MAX_STEPS {
        let bound = speed_bound(t, horizon);
        if bound <= 0.0 {
            return Impact::NoneBefore(horizon);
        }
        t += (g / bound).max(time_resolution(t));
        if t >= horizon {
            return Impact::NoneBefore(horizon);
        }
        g = gap(t);
        if g <= tolerance {
            return Impact::At(t);
        }
    }
    Impact::NoneBefore(t)
}

/// The shortest step that still moves time on from `t`: four rounding steps of `t`.
fn time_resolution(t: f64) -> f64 {
    4.0 * f64::EPSILON * t.abs().max(f64::MIN_POSITIVE)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn late_in_a_run_time_still_advances() {
        // At t0 = 512 one rounding step of t is 1.1e-13; a gap of 1e-11 closing at 1e-3
        // under a loose speed bound of 1e3 asks for steps of 1e-14, which round to nothing.
        // The search must still make progress towards the contact at t0 + 1e-8.
        let t0 = 512.0;
        let contact = t0 + 1e-8;
        let gap = |t: f64| (1e-11 - 1e-3 * (t - t0)).max(0.0);
        let hit = conservative_advancement(t0, t0 + 1.0, 1e-15, gap, |_| true, |_, _| 1e3);
        match hit {
            Impact::At(t) => assert!(t > t0 && t <= contact + 1e-12, "{t}"),
            Impact::NoneBefore(t) => assert!(t > t0 && t <= contact, "no progress: {t}"),
        }
    }

    #[test]
    fn quadratic_roots() {
        // f = 1 − s²/2 ... falls through zero at √2.
        let s = first_downward_root(1.0, 0.0, -0.5, 10.0).unwrap();
        assert!((s - 2f64.sqrt()).abs() < 1e-15);
        // Moving away, no gravity: no root.
        assert!(first_downward_root(1.0, 1.0, 0.0, 10.0).is_none());
        // In contact and approaching: now.
        assert_eq!(first_downward_root(-1e-3, -1.0, 0.0, 1.0), Some(0.0));
        // In contact, separating, falling back under gravity: the later root.
        let s = first_downward_root(0.0, 1.0, -0.5, 10.0).unwrap();
        assert!((s - 2.0).abs() < 1e-15);
        // Beyond the horizon.
        assert!(first_downward_root(1.0, -1.0, 0.0, 0.5).is_none());
    }

    #[test]
    fn advancement_finds_first_root_of_oscillating_gap() {
        // gap = 1 − t + 0.9 sin(5t) first reaches 0 near the earliest root; compare with a
        // dense scan.
        let gap = |t: f64| 1.2 - 0.3 * t + 0.9 * (5.0 * t).sin();
        let bound = |_: f64, _: f64| 0.3 + 4.5;
        let hit = conservative_advancement(0.0, 20.0, 1e-12, gap, |_| true, bound)
            .time()
            .unwrap();
        let mut scan = 0.0;
        while gap(scan) > 0.0 {
            scan += 1e-6;
        }
        assert!((hit - scan).abs() < 2e-6, "{hit} vs {scan}");
    }
}

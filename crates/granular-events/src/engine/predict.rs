//! Predictions: when does a pair touch, when does a particle leave its cell.

use granular_core::Vector;
use granular_scene::wall::first_downward_root;

/// A particle's state at its own time `t` (delayed states: it is advanced only when it
/// takes part in an event), a bound on the time of its second predicted event and its
/// collision counter. Aligned to a cache line: a neighbour scan reads exactly one line per
/// neighbour in 3D, and finds there all it needs to date a pair prediction and to decide
/// whether the pair time may be news to the neighbour — the neighbour's agenda is read only
/// then.
#[derive(Debug, Clone, Copy)]
#[repr(C, align(64))]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct State<V> {
    pub pos: V,
    pub vel: V,
    pub t: f64,
    /// The time of the particle's second predicted event rounded up to f32 (its agenda
    /// holds it exactly): a pair time not below it is no news to the particle. Single
    /// precision is only a coarser filter, never a wrong one.
    pub event: f32,
    /// The low 32 bits of the particle's collision count, which date predictions (a
    /// prediction whose partner's counter moved is stale).
    pub own: u32,
}

/// The smallest f32 no less than `t` (+∞ beyond the f32 range): a bound for
/// [`State::event`].
#[inline]
pub(crate) fn bound_above(t: f64) -> f32 {
    let f = t as f32;
    if f64::from(f) < t { f.next_up() } else { f }
}

impl<V: Vector> State<V> {
    /// At `pos` with `vel` at time `t`, no event predicted.
    pub fn new(pos: V, vel: V, t: f64) -> Self {
        Self {
            pos,
            vel,
            t,
            event: f32::INFINITY,
            own: 0,
        }
    }

    /// Position and velocity at `now` under acceleration `g`.
    #[inline]
    pub fn at(&self, now: f64, g: V, gravity: bool) -> (V, V) {
        let s = now - self.t;
        if gravity {
            (
                self.pos + self.vel * s + g * (0.5 * s * s),
                self.vel + g * s,
            )
        } else {
            (self.pos + self.vel * s, self.vel)
        }
    }
}

/// Periodic minimum image along the periodic axes: positions stay within their cells, so
/// one shift by a box length suffices.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct Images<V> {
    /// Whether any axis is periodic.
    pub any: bool,
    pub length: V,
    /// Half the box length along the periodic axes, ∞ along the others: the axis flags
    /// folded into the bound a separation is compared with, so no pair tests a flag.
    bounds: V,
}

impl<V: Vector> Images<V> {
    /// Images through a box of `length` along the `periodic` axes.
    pub fn new(periodic: [bool; 3], length: V) -> Self {
        Self {
            any: periodic[..V::DIM].iter().any(|&p| p),
            length,
            bounds: V::from_fn(|a| {
                if periodic[a] {
                    0.5 * length.get(a)
                } else {
                    f64::INFINITY
                }
            }),
        }
    }

    /// The minimum image of the separation `d`.
    #[inline]
    pub fn nearest(&self, d: V) -> V {
        if self.any { self.wrap(d) } else { d }
    }

    /// The minimum image of `d` without the test for periodic axes (for scans that know
    /// they crossed a periodic edge): x − L where x > L/2, x + L (as x − (−L), the same
    /// rounding) where x < −L/2, else x (as x − 0, exact); one comparison per axis, a
    /// select rather than a branch on the separation.
    #[inline]
    pub fn wrap(&self, mut d: V) -> V {
        for a in 0..V::DIM {
            let x = d.get(a);
            let shift = if x.abs() > self.bounds.get(a) {
                self.length.get(a).copysign(x)
            } else {
                0.0
            };
            d.set(a, x - shift);
        }
        d
    }
}

/// Time from now until two spheres at separation `dr` (minimum image) with relative
/// velocity `dv` touch at distance `sigma`, or ∞. Relative motion is free flight also
/// under uniform gravity. A pair found overlapping and approaching collides at once
/// (s = 0): roundoff can leave a contact a few ulp inside, and waiting would let it sink.
#[cfg(test)]
pub(crate) fn pair_time<V: Vector>(dr: V, dv: V, sigma: f64) -> f64 {
    let q = Quadratic::of(dr, dv, sigma);
    if q.touches() { q.root() } else { f64::INFINITY }
}

/// The contact condition |dr + dv s|² = σ² of a pair as a quadratic in the time s from
/// now: b = dr·dv, c = |dr|² − σ², discriminant b² − |dv|² c. Split from its root so a
/// neighbour scan can compute it for every neighbour without a branch and take the square
/// root only for the pairs that touch.
#[derive(Debug, Clone, Copy, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct Quadratic {
    pub b: f64,
    pub c: f64,
    pub disc: f64,
}

impl Quadratic {
    #[inline]
    pub fn of<V: Vector>(dr: V, dv: V, sigma: f64) -> Self {
        let b = dr.dot(dv);
        let c = dr.length_squared() - sigma * sigma;
        Self {
            b,
            c,
            disc: b * b - dv.length_squared() * c,
        }
    }

    /// Whether the pair touches in the future: approaching, and overlapping already or
    /// with a real root. Non-short-circuit `&`/`|`: one well-predicted branch for the caller
    /// instead of a coin toss on the sign of b.
    #[inline]
    pub fn touches(&self) -> bool {
        (self.b < 0.0) & ((self.c <= 0.0) | (self.disc > 0.0))
    }

    /// Whether the pair is at contact distance now, to roundoff (|dr|² − σ² ≤ 10⁻⁹ σ²): for a
    /// pair parted by its last collision, the image it collided through. Another image of
    /// the same pair lies at least a box length minus two diameters away, so a parted pair
    /// may still meet through it (in a small periodic box, or across a sliding boundary).
    #[inline]
    pub fn at_contact(&self, sigma: f64) -> bool {
        self.c <= 1e-9 * sigma * sigma
    }

    /// The time of contact of a pair that [`touches`](Self::touches): 0 if it overlaps,
    /// else the smaller root as c/(−b + √disc), which avoids the cancellation of
    /// (−b − √disc)/|dv|².
    #[inline]
    pub fn root(&self) -> f64 {
        if self.c <= 0.0 {
            0.0
        } else {
            self.c / (self.disc.sqrt() - self.b)
        }
    }
}

/// Time from now until a coordinate `x` moving with `v` and acceleration `g` leaves
/// `[lo, hi]` (infinite faces are never crossed), and the direction (±1).
#[inline]
pub(crate) fn exit_time(x: f64, v: f64, g: f64, lo: f64, hi: f64, gravity: bool) -> (f64, i32) {
    if !gravity || g == 0.0 {
        if v > 0.0 && hi.is_finite() {
            return (((hi - x) / v).max(0.0), 1);
        }
        if v < 0.0 && lo.is_finite() {
            return (((lo - x) / v).max(0.0), -1);
        }
        return (f64::INFINITY, 0);
    }
    let up = if hi.is_finite() {
        first_downward_root(hi - x, -v, -0.5 * g, f64::INFINITY).unwrap_or(f64::INFINITY)
    } else {
        f64::INFINITY
    };
    let down = if lo.is_finite() {
        first_downward_root(x - lo, v, 0.5 * g, f64::INFINITY).unwrap_or(f64::INFINITY)
    } else {
        f64::INFINITY
    };
    if up <= down { (up, 1) } else { (down, -1) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    #[test]
    fn head_on_and_grazing_pairs() {
        // Gap 1 closing at speed 2: contact after 0.5.
        let t = pair_time(DVec2::new(3.0, 0.0), DVec2::new(-2.0, 0.0), 2.0);
        assert!((t - 0.5).abs() < 1e-15);
        // Impact parameter b = 1 with σ = 2: contact when x² + 1 = 4, x = √3, from x = 3.
        let t = pair_time(DVec2::new(3.0, 1.0), DVec2::new(-1.0, 0.0), 2.0);
        assert!((t - (3.0 - 3f64.sqrt())).abs() < 1e-14);
        // Miss (impact parameter above σ), receding, overlapping-and-approaching.
        assert!(pair_time(DVec2::new(3.0, 2.5), DVec2::new(-1.0, 0.0), 2.0).is_infinite());
        assert!(pair_time(DVec2::new(3.0, 0.0), DVec2::new(1.0, 0.0), 2.0).is_infinite());
        assert!(pair_time(DVec2::new(1.999, 0.0), DVec2::new(-1.0, 0.0), 2.0) == 0.0);
    }

    /// The f32 bound on a particle's second event time: never below the time (a filter
    /// that only admits more pairs), and the tightest such f32.
    #[test]
    fn second_event_bound_is_the_next_f32_up() {
        for t in [
            0.0,
            1.0 / 3.0,
            2.0 / 3.0,
            1.0,
            1e10 + 0.1,
            12_345.678_9,
            1e-40,
            3.4e38,
            3.5e38,
            f64::MAX,
        ] {
            let b = bound_above(t);
            assert!(f64::from(b) >= t, "{t}: {b}");
            assert!(f64::from(b.next_down()) < t, "{t}: {b} is not the tightest");
        }
        assert!(bound_above(f64::INFINITY).is_infinite());
        assert_eq!(bound_above(1.5).to_bits(), 1.5f32.to_bits());
    }

    #[test]
    fn minimum_image_shifts_by_one_length_exactly() {
        use glam::DVec3;
        // Periodic along x (L = 10) and z (L = 7.3), not along y.
        let length = DVec3::new(10.0, 4.0, 7.3);
        let images = Images::new([true, false, true], length);
        // The rule written out: x − L above L/2, x + L below −L/2, else x (bit for bit);
        // values at and next to ±L/2, signed zeros, a non-periodic axis left alone.
        let reference = |x: f64, a: usize| -> f64 {
            let (l, h) = (length.get(a), 0.5 * length.get(a));
            if a == 1 {
                x
            } else if x > h {
                x - l
            } else if x < -h {
                x + l
            } else {
                x
            }
        };
        let probes = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            3.65,
            -3.65,
            5.0,
            -5.0,
            5.0f64.next_up(),
            (-5.0f64).next_down(),
            3.65f64.next_up(),
            9.999,
            -9.999,
            0.1 + 0.2,
        ];
        for &x in &probes {
            for &y in &probes {
                let d = DVec3::new(x, y, x);
                let e = DVec3::new(reference(x, 0), reference(y, 1), reference(x, 2));
                let got = images.nearest(d);
                assert_eq!(
                    got.to_array().map(f64::to_bits),
                    e.to_array().map(f64::to_bits)
                );
                let within = images.wrap(d);
                assert_eq!(
                    within.to_array().map(f64::to_bits),
                    e.to_array().map(f64::to_bits)
                );
            }
        }
        // Without periodic axes nothing moves.
        let none = Images::new([false; 3], length);
        let d = DVec3::new(9.0, -9.0, 6.0);
        assert_eq!(none.nearest(d), d);
        assert_eq!(none.wrap(d), d);
    }

    #[test]
    fn cell_exit_with_and_without_gravity() {
        let (t, d) = exit_time(0.5, 2.0, 0.0, 0.0, 1.0, false);
        assert!((t - 0.25).abs() < 1e-15 && d == 1);
        // Thrown up at 1 under g = −4 from 0.5 in [0, 1]: apex 0.625, falls out at the
        // bottom when 0.5 + s − 2 s² = 0, s = (1 + √5)/4.
        let (t, d) = exit_time(0.5, 1.0, -4.0, 0.0, 1.0, true);
        assert!(
            (t - (1.0 + 5f64.sqrt()) / 4.0).abs() < 1e-14 && d == -1,
            "{t}"
        );
        assert!(
            exit_time(0.5, 1.0, 0.0, f64::NEG_INFINITY, f64::INFINITY, false)
                .0
                .is_infinite()
        );
    }
}

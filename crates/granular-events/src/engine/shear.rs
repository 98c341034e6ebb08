//! Lees–Edwards (sliding-brick) boundaries: uniform shear flow without walls.
//!
//! The periodic images above the box (along the gradient axis y) slide along the flow axis
//! x at +γ̇ L_y, those below at −γ̇ L_y: the image of particle j across the boundary sits at
//! r_j + k L_y ŷ + k Δ(t) x̂ with Δ(t) = γ̇ L_y t (mod L_x) and moves at v_j + k γ̇ L_y x̂
//! (k = ±1). Its relative position to i is still linear in time, so a pair's contact
//! condition stays the quadratic of free flight; only the images change:
//!
//! - across the sliding boundary the flow separation drifts without bound, so the pair may
//!   meet through any image along x: every image whose flow offset comes within σ while
//!   the gradient and vorticity separations allow contact is tried;
//! - the cells across the sliding boundary slide too, so a particle in a boundary row of
//!   cells takes the whole opposite row as neighbours (the cells adjacent through the
//!   boundary change with time, not only with the particle's moves);
//! - a particle leaving through the top re-enters at the bottom shifted by −Δ(t) along x
//!   and slowed by γ̇ L_y (the velocity of the image it becomes); its physical trajectory,
//!   and so every prediction involving it, is unchanged.
//!
//! Only particles in the two rows of cells along the sliding boundary take this path; the
//! stencil of every other particle stays within the box, where the plain scan is exact.

use granular_collision::CollisionLaw;
use granular_core::{Spin, Vector};
use granular_scene::{LeesEdwards, ParryVector};

use super::{Best, EventDriven, Kind, Quadratic, Slot};
use crate::calendar::EventCalendar;

/// The sliding boundary of an engine.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct Shear {
    pub rate: f64,
    pub flow: usize,
    pub gradient: usize,
    /// Box lengths.
    pub length: [f64; 3],
    /// The box's lower corner along the flow axis.
    pub flow_lo: f64,
    /// Whether each axis is periodic (the third, vorticity axis may be either).
    pub periodic: [bool; 3],
}

/// Images along the flow axis tried for one pair before the rest is left to a re-check.
const MAX_FLOW_IMAGES: f64 = 8.0;

impl Shear {
    pub fn new<V: Vector>(le: LeesEdwards, lo: V, hi: V, periodic: [bool; 3]) -> Self {
        let mut length = [0.0; 3];
        for (a, l) in length.iter_mut().enumerate().take(V::DIM) {
            *l = (hi - lo).get(a);
        }
        Self {
            rate: le.shear_rate,
            flow: le.flow_axis,
            gradient: le.gradient_axis,
            length,
            flow_lo: lo.get(le.flow_axis),
            periodic,
        }
    }

    /// Δ(t) = γ̇ L_y t mod L_x, the flow offset of the image above.
    #[inline]
    pub fn offset(&self, t: f64) -> f64 {
        (self.rate * self.length[self.gradient] * t).rem_euclid(self.length[self.flow])
    }

    /// The velocity of the image above relative to the box, γ̇ L_y.
    #[inline]
    pub fn image_speed(&self) -> f64 {
        self.rate * self.length[self.gradient]
    }

    /// The separation r_i − (image of r_j) nearest at time `t`, and the image's index k
    /// across the sliding boundary (the image of j sits k boxes above).
    pub fn nearest<V: Vector>(&self, d: V, t: f64) -> (V, f64) {
        let (g, f) = (self.gradient, self.flow);
        let lg = self.length[g];
        let k = (d.get(g) / lg).round();
        let mut d = d;
        if k != 0.0 {
            d.set(g, d.get(g) - k * lg);
            d.set(f, d.get(f) - k * self.offset(t));
        }
        for a in 0..V::DIM {
            if self.periodic[a] && a != g {
                let l = self.length[a];
                d.set(a, d.get(a) - l * (d.get(a) / l).round());
            }
        }
        (d, k)
    }

    /// Velocity of j's image k boxes above, relative to j: k γ̇ L_y along the flow.
    #[inline]
    pub fn image_velocity<V: Vector>(&self, k: f64) -> V {
        let mut v = V::ZERO;
        v.set(self.flow, k * self.image_speed());
        v
    }

    /// Time from now to the first contact at distance `sigma` of a pair with raw
    /// separation `d` (r_i − r_j in the box) and raw relative velocity `dv` at time `now`,
    /// through any image; with `Some(s)` of a re-check when images beyond those tried
    /// could still meet after s.
    pub fn pair_time<V: Vector>(&self, d: V, dv: V, sigma: f64, now: f64) -> (f64, Option<f64>) {
        let (dr, k) = self.nearest(d, now);
        let dv = dv - self.image_velocity::<V>(k);
        let f = self.flow;
        if k == 0.0 || dv.get(f) == 0.0 {
            // Within the box, or no drift along the flow: the nearest image is the one.
            let q = Quadratic::of(dr, dv, sigma);
            return (if q.touches() { q.root() } else { f64::INFINITY }, None);
        }
        // Contact needs |d_a + dv_a s| ≤ σ along every axis but the flow: a window of s.
        let (mut s_lo, mut s_hi) = (0.0f64, f64::INFINITY);
        for a in (0..V::DIM).filter(|&a| a != f) {
            let (x, v) = (dr.get(a), dv.get(a));
            if v == 0.0 {
                if x.abs() > sigma {
                    return (f64::INFINITY, None);
                }
            } else {
                let (t1, t2) = ((-sigma - x) / v, (sigma - x) / v);
                s_lo = s_lo.max(t1.min(t2));
                s_hi = s_hi.min(t1.max(t2));
            }
        }
        if s_lo > s_hi {
            return (f64::INFINITY, None);
        }
        // The flow images the drift carries through ±σ within the window, at most
        // MAX_FLOW_IMAGES of them (a re-check after the last).
        let (x, v, l) = (dr.get(f), dv.get(f), self.length[f]);
        let mut recheck = None;
        let cap = s_lo + MAX_FLOW_IMAGES * l / v.abs();
        if s_hi > cap {
            s_hi = cap;
            recheck = Some(cap);
        }
        let (xa, xb) = {
            let (a, b) = (x + v * s_lo, x + v * s_hi);
            (a.min(b), a.max(b))
        };
        let (m_lo, m_hi) = (((-sigma - xb) / l).ceil(), ((sigma - xa) / l).floor());
        let mut best = f64::INFINITY;
        let mut m = m_lo;
        while m <= m_hi {
            let mut image = dr;
            image.set(f, x + m * l);
            let q = Quadratic::of(image, dv, sigma);
            if q.touches() {
                best = best.min(q.root());
            }
            m += 1.0;
        }
        (best, recheck.filter(|&s| s < best))
    }
}

impl<V: ParryVector, S: Spin, L: CollisionLaw<V, S>, Q: EventCalendar> EventDriven<V, S, L, Q> {
    /// Pair predictions of particle `i` (at the current time) in a sheared scene: against
    /// its adjacent cells and, in a boundary row, the whole opposite row; each pair time
    /// offered to the partner when it is earlier than the partner's second event.
    pub(super) fn scan_sheared(&mut self, i: usize, mut best: Best) -> Best {
        let Some(shear) = self.shear else {
            return best;
        };
        let now = self.time;
        let candidates = self.sheared_neighbours(i, &shear);
        let me = self.state[i];
        for j in candidates {
            let j = j as usize;
            if j == i {
                continue;
            }
            let (pj, vj) = self.state[j].at(now, V::ZERO, false);
            let sigma = self.radius[i] + self.radius[j];
            let (s, recheck) = shear.pair_time(me.pos - pj, me.vel - vj, sigma, now);
            if let Some(r) = recheck {
                best.offer(Slot {
                    time: now + r,
                    partner: 0,
                    count: 0,
                    kind: Kind::Recheck,
                });
            }
            if s.is_finite() {
                best = self.offer_pair(i, j, now + s, best);
            }
        }
        best
    }

    /// Particle `i` (at the current time) just wrapped along the gradient by `shift` (−L_y
    /// leaving through the top): it becomes the image of itself k = −shift/L_y boxes up,
    /// shifted by −k Δ(t) along the flow and slowed by k γ̇ L_y, and moves to the cell it
    /// now lies in. Its physical trajectory is unchanged, so nothing else is predicted
    /// again; its own predictions follow (the caller's).
    pub(super) fn slide(&mut self, i: usize, shift: f64) {
        let Some(shear) = self.shear else {
            return;
        };
        let f = shear.flow;
        let k = -shift / shear.length[shear.gradient];
        let s = &mut self.state[i];
        let v_before = s.vel.length_squared();
        let x_old = s.pos.get(f);
        let x = x_old - k * shear.offset(self.time);
        let l = shear.length[f];
        let mut wrapped = shear.flow_lo + (x - shear.flow_lo).rem_euclid(l);
        if wrapped >= shear.flow_lo + l {
            wrapped = shear.flow_lo;
        }
        s.pos.set(f, wrapped);
        s.vel.set(f, s.vel.get(f) - k * shear.image_speed());
        let (pos, v_after) = (s.pos, s.vel.length_squared());
        if self.inv_mass[i] > 0.0 {
            self.kinetic += 0.5 * (v_after - v_before) / self.inv_mass[i];
        }
        // The continuous trajectory does not jump: what the position lost goes to the
        // unwrapping offset.
        if let Some(u) = self.unwrap.get_mut(i) {
            u.set(f, u.get(f) - (wrapped - x_old));
        }
        self.cells.relocate(i, &mut self.agenda[i].place, pos);
    }

    /// Whether particle `i` lies in the first or last row of cells along the gradient of
    /// a sheared scene (its stencil then reaches across the sliding boundary).
    #[inline]
    pub(super) fn in_sliding_row(&self, i: usize) -> bool {
        self.shear.is_some_and(|sh| {
            let row = self.agenda[i].place.cell[sh.gradient];
            row == 0 || row == self.cells.dims[sh.gradient] - 1
        })
    }

    /// The particles of the cells adjacent to i's and, when i's cell lies in the first or
    /// last row along the gradient, of the whole opposite row (sorted, each once).
    fn sheared_neighbours(&mut self, i: usize, shear: &Shear) -> Vec<u32> {
        let cell = self.agenda[i].place.cell;
        let mut out = Vec::new();
        self.cells.gather(cell, None, &mut self.near);
        out.extend(self.near.members());
        let (g, f) = (shear.gradient, shear.flow);
        let rows = self.cells.dims[g];
        let opposite = match cell[g] {
            0 => Some(rows - 1),
            c if c == rows - 1 => Some(0),
            _ => None,
        };
        if let Some(row) = opposite {
            // Every third flow cell: each gather covers it and its two flow neighbours.
            let mut c = cell;
            c[g] = row;
            let mut k = 0;
            while k < self.cells.dims[f] + 1 {
                c[f] = k.min(self.cells.dims[f] - 1);
                self.cells.gather(c, None, &mut self.near);
                out.extend(self.near.members());
                k += 3;
            }
        }
        out.sort_unstable();
        out.dedup();
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    fn shear() -> Shear {
        // Box 10 × 5, γ̇ = 0.1: the image above slides at 0.5 along x.
        let le = LeesEdwards {
            shear_rate: 0.1,
            flow_axis: 0,
            gradient_axis: 1,
        };
        Shear::new(le, DVec2::ZERO, DVec2::new(10.0, 5.0), [true, true, false])
    }

    /// Brute force: the earliest contact over the images m = −20..20 along x of the image
    /// one box above (offset γ̇ L_y t + m L_x, velocity γ̇ L_y), each a quadratic written
    /// out; the gradient image is fixed (the cells keep the pair in the boundary rows).
    fn brute(d: DVec2, dv: DVec2, sigma: f64, now: f64) -> f64 {
        let s = shear();
        let mut best = f64::INFINITY;
        {
            let k = 1.0;
            for m in -20..=20 {
                let shift = DVec2::new(k * s.rate * 5.0 * now + f64::from(m) * 10.0, k * 5.0);
                let rel = d - shift;
                let vel = dv - DVec2::new(k * s.rate * 5.0, 0.0);
                // |rel + vel s| = σ, smaller root, s ≥ 0, approaching.
                let (a, b, c) = (vel.dot(vel), rel.dot(vel), rel.dot(rel) - sigma * sigma);
                let disc = b * b - a * c;
                if b < 0.0 && disc > 0.0 && a > 0.0 {
                    let root = (-b - disc.sqrt()) / a;
                    if root >= 0.0 {
                        best = best.min(root);
                    }
                }
            }
        }
        best
    }

    #[test]
    fn pair_times_through_the_sliding_boundary_match_brute_force() {
        let s = shear();
        let mut rng = granular_core::rng::stream(5, 0);
        use rand::RngExt;
        let mut checked = 0;
        for _ in 0..4000 {
            // i near the top, j near the bottom: only sliding images can meet soon.
            // |d_y − L_y| > σ: no image overlaps at the start.
            let d = DVec2::new(rng.random_range(-9.0..9.0), rng.random_range(3.6..3.95));
            let dv = DVec2::new(rng.random_range(-2.0..2.0), rng.random_range(-0.5..0.5));
            let now = rng.random_range(0.0..50.0);
            let (t, recheck) = s.pair_time(d, dv, 1.0, now);
            let b = brute(d, dv, 1.0, now);
            if let Some(r) = recheck {
                // Beyond the images tried: the engine asks again, no earlier than stated.
                assert!(b >= r - 1e-9 || (t - b).abs() < 1e-9);
                continue;
            }
            if b.is_finite() {
                checked += 1;
            }
            assert!(
                (t - b).abs() <= 1e-9 * (1.0 + b.abs()) || (t.is_infinite() && b.is_infinite()),
                "d {d:?} dv {dv:?} now {now}: {t} vs {b}"
            );
        }
        assert!(checked > 200, "{checked}");
    }
}

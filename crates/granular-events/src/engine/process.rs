//! Processing collisions: impulses from the law, remedies, the collapse detector, resting
//! contacts.

use granular_collision::{Body, CollisionLaw, Outcome};
use granular_core::{Spin, UnitVector};
use granular_scene::wall::{Impact, conservative_advancement};
use granular_scene::{ParryVector, Wall};

use super::{Best, EventDriven, Kind, Slot};
use crate::calendar::EventCalendar;
use crate::collapse::CollapsePolicy;
use crate::error::{CollapseReason, EventsError};

impl<V: ParryVector, S: Spin, L: CollisionLaw<V, S>, Q: EventCalendar> EventDriven<V, S, L, Q> {
    /// Whether a collision of `i` (and `j`) approaching at `speed` is made elastic by the
    /// TC model or the velocity threshold.
    #[inline]
    fn forced_elastic(&self, i: usize, j: Option<usize>, speed: f64) -> bool {
        if let Some(tc) = self.tc.filter(|_| !self.tracks.is_empty()) {
            let recent = |k: usize| self.time - self.tracks[k].last() < tc;
            if recent(i) || j.is_some_and(recent) {
                return true;
            }
        }
        self.elastic_below.is_some_and(|v| speed < v)
    }

    /// The collision of `i` and `j`, now in contact; false if they do not approach (a
    /// graze: nothing changes).
    pub(super) fn pair_collision(&mut self, i: usize, j: usize) -> Result<bool, EventsError> {
        self.bring(i);
        self.bring(j);
        let raw = self.state[i].pos - self.state[j].pos;
        // Through a sliding boundary j's image moves at `kick` relative to j.
        let (dr, kick) = match &self.shear {
            None => (self.images.nearest(raw), None),
            Some(sh) => {
                let (dr, k) = sh.nearest(raw, self.time);
                (dr, (k != 0.0).then(|| sh.image_velocity::<V>(k)))
            }
        };
        let Some(n) = dr.try_normalize() else {
            // Coincident centres: no normal exists. Only reachable from a start overlap the
            // builder rejects, so report it as that overlap.
            return Err(EventsError::Overlap {
                i: self.user(i),
                j: self.user(j),
                overlap: self.radius[i] + self.radius[j],
                tolerance: 0.0,
            });
        };
        let (mut bi, mut bj) = (self.body(i), self.body(j));
        let ke_before = self.pair_energy(&bi, &bj);
        if let Some(kick) = kick {
            bj.velocity += kick;
        }
        let g_n = (bi.velocity - bj.velocity).dot(n);
        let straight = !(self.is_odd(i) || self.is_odd(j));
        if g_n > 0.0 || (g_n == 0.0 && straight) {
            // Touching without approach (or, for pairs in straight relative motion, exactly
            // tangent): no impulse, no collision. A straight pair can then not touch again
            // before one of them collides.
            if straight {
                self.part(i, j);
            }
            self.run.grazes += 1;
            self.predict(i);
            self.predict(j);
            return Ok(false);
        }
        let normal = UnitVector::new_unchecked(n);
        let law = self.laws.pair(i, j);
        let outcome: Outcome<V, S> = if self.forced_elastic(i, Some(j), -g_n) {
            law.collide_with_restitution(&bi, &bj, normal, 1.0)?
        } else {
            law.collide(&bi, &bj, normal)?
        };
        outcome.apply(&mut bi, &mut bj);
        let (impulse, dissipated) = (outcome.impulse, outcome.dissipated);
        if let Some(kick) = kick {
            bj.velocity -= kick;
        }
        self.drift(i, bi.velocity);
        self.drift(j, bj.velocity);
        self.state[i].vel = bi.velocity;
        self.state[j].vel = bj.velocity;
        self.omega[i] = bi.omega;
        self.omega[j] = bj.omega;
        self.kinetic += self.pair_energy(&bi, &bj) - ke_before;
        let virial = impulse.dot(dr);
        self.run.virial += virial;
        self.totals.virial += virial;
        for a in 0..V::DIM {
            for b in 0..V::DIM {
                self.totals.virial_tensor.0[a][b] += dr.get(a) * impulse.get(b);
            }
        }
        self.dissipate(dissipated);
        self.run.collisions += 1;
        self.since_renumbered += 1;
        self.count_collision(i);
        self.count_collision(j);
        // Left touching without a resolved normal speed (e = 0, or roundoff of it): the
        // pair is parted, so the contact is not taken again at once.
        let g_after = (bi.velocity - bj.velocity).dot(n);
        if straight && g_after.abs() <= 1e-9 * g_n.abs() {
            self.part(i, j);
        } else if !self.parted.is_empty() {
            self.parted[i] = super::NOT_PARTED;
            self.parted[j] = super::NOT_PARTED;
        }
        if !self.resting.is_empty() {
            self.after_hit_while_resting(i);
            self.after_hit_while_resting(j);
        }
        if self.tracks.is_empty() {
            self.check_stall_globally(i, Some(j))?;
        } else {
            self.check_collapse(i, Some(j), -g_n)?;
            self.check_collapse(j, Some(i), -g_n)?;
        }
        self.predict(i);
        self.predict(j);
        Ok(true)
    }

    /// Records `i` and `j` as parted (their counters as they are now).
    fn part(&mut self, i: usize, j: usize) {
        if self.parted.is_empty() {
            self.parted = vec![super::NOT_PARTED; self.state.len()];
        }
        self.parted[i] = (j as u32, self.state[j].own);
        self.parted[j] = (i as u32, self.state[i].own);
    }

    /// Carries g·Σ m v along when particle `i`'s velocity changes to `after`.
    #[inline]
    fn drift(&mut self, i: usize, after: V) {
        if self.has_gravity && self.inv_mass[i] > 0.0 {
            self.drift_power += self.gravity.dot(after - self.state[i].vel) / self.inv_mass[i];
        }
    }

    /// One more collision of particle `i`: its predictions dated before are stale.
    #[inline]
    fn count_collision(&mut self, i: usize) {
        let own = self.state[i].own.wrapping_add(1);
        self.state[i].own = own;
        if own == 0 {
            self.collisions_high[i] += 1;
        }
    }

    pub(super) fn wall_collision(&mut self, i: usize, w: usize) -> Result<(), EventsError> {
        self.bring(i);
        let c = self.walls[w].contact(self.state[i].pos, self.radius_of(i), self.time);
        let mut bi = self.body(i);
        let mut bw = Body::wall(c.wall_velocity);
        let ke_before = self.pair_energy(&bi, &bw);
        let g_n = (bi.velocity - c.wall_velocity).dot(c.normal);
        // Every wall contact the time-of-impact query reports is an impact, also one that
        // leaves at a roundoff speed: under gravity such a particle returns within a time
        // that rounds to zero, the resting contact the collapse detector must see.
        let normal = UnitVector::new_unchecked(c.normal);
        let law = self.laws.wall(i, self.walls[w].material);
        let outcome: Outcome<V, S> = if self.forced_elastic(i, None, -g_n) {
            law.collide_with_restitution(&bi, &bw, normal, 1.0)?
        } else {
            law.collide(&bi, &bw, normal)?
        };
        outcome.apply(&mut bi, &mut bw);
        let dissipated = outcome.dissipated;
        self.drift(i, bi.velocity);
        self.state[i].vel = bi.velocity;
        self.omega[i] = bi.omega;
        self.kinetic += self.pair_energy(&bi, &bw) - ke_before;
        self.dissipate(dissipated);
        self.run.wall_collisions += 1;
        self.count_collision(i);
        if !self.parted.is_empty() {
            self.parted[i] = super::NOT_PARTED;
        }
        if self.tracks.is_empty() {
            self.check_stall_globally(i, None)?;
        } else {
            self.check_collapse(i, None, -g_n)?;
        }
        self.predict(i);
        Ok(())
    }

    /// Counts `energy` as dissipated, in the interval and in the totals at once: totals
    /// summed call by call would depend on where the calls stopped.
    #[inline]
    fn dissipate(&mut self, energy: f64) {
        self.run.dissipated += energy;
        self.totals.dissipated += energy;
    }

    /// Translational kinetic energy of two bodies (walls have inverse mass 0).
    #[inline]
    fn pair_energy(&self, a: &Body<V, S>, b: &Body<V, S>) -> f64 {
        let e = |x: &Body<V, S>| {
            if x.inv_mass > 0.0 {
                0.5 * x.velocity.length_squared() / x.inv_mass
            } else {
                0.0
            }
        };
        e(a) + e(b)
    }

    /// Feeds the collision to the detector and applies the policy if it fires.
    fn check_collapse(
        &mut self,
        i: usize,
        partner: Option<usize>,
        speed: f64,
    ) -> Result<(), EventsError> {
        let now = self.time;
        let closing = speed * (now - self.tracks[i].last());
        let scale = self.state[i].pos.abs().max_element() + self.radius_of(i);
        let Some(reason) = self
            .detector
            .record(&mut self.tracks[i], now, closing, scale)
        else {
            return self.check_stall(i, partner);
        };
        match self.policy {
            CollapsePolicy::Fail => return Err(self.collapse(i, partner, reason)),
            CollapsePolicy::Tc(t_c) => {
                self.tc = Some(t_c);
                self.policy = CollapsePolicy::Fail;
            }
            CollapsePolicy::Threshold(v) => {
                self.elastic_below = Some(v);
                self.policy = CollapsePolicy::Fail;
            }
            CollapsePolicy::Rest => {
                if self.is_odd(i) {
                    // Already resting (or immovable): a particle collapsing onto it cannot
                    // rest there, and a collapse along the floor (against a side wall)
                    // resting cannot stop.
                    return Err(match partner {
                        Some(j) if !self.is_odd(j) => EventsError::CannotRest {
                            particle: self.user(j),
                            partner: Some(self.user(i)),
                            time: self.time,
                            reason,
                        },
                        _ => self.collapse(i, partner, reason),
                    });
                }
                if !self.put_to_rest(i) {
                    return Err(EventsError::CannotRest {
                        particle: self.user(i),
                        partner: partner.map(|k| self.user(k)),
                        time: self.time,
                        reason,
                    });
                }
            }
        }
        self.tracks[i].reset();
        Ok(())
    }

    /// The error for a collapse detected at a collision of `i` (and `partner`), naming the
    /// particles as the scene numbers them.
    fn collapse(&self, i: usize, partner: Option<usize>, reason: CollapseReason) -> EventsError {
        EventsError::InelasticCollapse {
            particles: core::iter::once(i)
                .chain(partner)
                .map(|k| self.user(k))
                .collect(),
            time: self.time,
            collisions: self.totals.all_collisions() + self.run.all_collisions(),
            reason,
        }
    }

    /// Counts collisions at which the time did not advance.
    fn check_stall(&mut self, i: usize, partner: Option<usize>) -> Result<(), EventsError> {
        let now = self.time;
        if now - self.tracks[i].previous() <= 4.0 * f64::EPSILON * now.abs() {
            self.stalled += 1;
            if self.stalled >= self.detector.stall_events() {
                return Err(self.collapse(i, partner, CollapseReason::Stalled));
            }
        } else {
            self.stalled = 0;
        }
        Ok(())
    }

    /// The stall guard without per-particle histories (energy-conserving laws): counts
    /// consecutive collisions at which the time did not advance since the previous one.
    fn check_stall_globally(
        &mut self,
        i: usize,
        partner: Option<usize>,
    ) -> Result<(), EventsError> {
        let now = self.time;
        if now - self.last_collision <= 4.0 * f64::EPSILON * now.abs() {
            self.stalled += 1;
            if self.stalled >= self.detector.stall_events() {
                return Err(self.collapse(i, partner, CollapseReason::Stalled));
            }
        } else {
            self.stalled = 0;
        }
        self.last_collision = now;
        Ok(())
    }

    /// Puts particle `i` into resting contact with a fixed floor it touches (normal against
    /// gravity); false if there is none.
    fn put_to_rest(&mut self, i: usize) -> bool {
        if !self.has_gravity {
            return false;
        }
        let (pos, a) = (self.state[i].pos, self.radius[i]);
        let floor = self.walls.iter().find_map(|w| {
            let c = w.contact(pos, a, self.time);
            (c.gap <= 1e-6 * a && w.motion().max_speed() == 0.0 && c.normal.dot(self.gravity) < 0.0)
                .then_some(c.normal)
        });
        let Some(n) = floor else {
            return false;
        };
        if self.resting.is_empty() {
            self.resting = vec![V::ZERO; self.state.len()];
        }
        self.resting[i] = n;
        let w = self.inv_mass[i];
        if w > 0.0 {
            // The floor now takes the normal part of gravity: Σ m g·a loses m (g·n)².
            self.drift_rate -= self.gravity.dot(n).powi(2) / w;
            self.absorb_normal_velocity(i, n);
        }
        true
    }

    /// A resting particle that was hit: lifted off if it now moves away from its floor,
    /// else the floor absorbs the normal velocity and it keeps resting.
    fn after_hit_while_resting(&mut self, i: usize) {
        let n = self.resting[i];
        if n.length_squared() == 0.0 {
            return;
        }
        let v = self.state[i].vel;
        let vn = v.dot(n);
        let w = self.inv_mass[i];
        if vn > 0.0 {
            self.resting[i] = V::ZERO;
            if w > 0.0 {
                self.drift_rate += self.gravity.dot(n).powi(2) / w;
            }
        } else if w > 0.0 {
            self.absorb_normal_velocity(i, n);
        }
    }

    /// The floor of normal `n` stops resting particle `i`'s motion into it: the kinetic
    /// energy of that motion counts as dissipated.
    fn absorb_normal_velocity(&mut self, i: usize, n: V) {
        let v = self.state[i].vel;
        let after = v - n * v.dot(n);
        let change = 0.5 * (after.length_squared() - v.length_squared()) / self.inv_mass[i];
        self.kinetic += change;
        self.dissipate(-change);
        self.drift(i, after);
        self.state[i].vel = after;
    }

    /// Pair times where a partner rests or is immovable under gravity (their relative
    /// acceleration is not zero, so the contact condition is a quartic): conservative
    /// advancement on the exact gap, up to the current best time or the look-ahead (then a
    /// re-check).
    pub(super) fn predict_accelerated_pairs(&mut self, i: usize, mut best: Best) -> Best {
        let now = self.time;
        let mut partners = Vec::new();
        self.cells
            .for_each_neighbour(i, &self.agenda[i].place, |j| {
                let both_pinned = self.pinned.get(i).is_some_and(|&p| p)
                    && self.pinned.get(j).is_some_and(|&p| p);
                if (self.is_odd(i) || self.is_odd(j)) && !both_pinned {
                    partners.push(j);
                }
            });
        for j in partners {
            let (gi, gj) = (self.accel(i), self.accel(j));
            let (si, sj) = (self.state[i], self.state[j]);
            let sigma = self.radius[i] + self.radius[j];
            let images = self.images;
            let rel = |t: f64| {
                let (pi, vi) = si.at(t, gi, true);
                let (pj, vj) = sj.at(t, gj, true);
                (images.nearest(pi - pj), vi - vj)
            };
            let horizon = best.second.time.min(now + self.lookahead);
            let impact = conservative_advancement(
                now,
                horizon,
                1e-12 * sigma,
                |t| rel(t).0.length() - sigma,
                |t| {
                    let (d, v) = rel(t);
                    d.dot(v) < 0.0
                },
                |t, t_end| rel(t).1.length().max(rel(t_end).1.length()),
            );
            match impact {
                Impact::At(t) => best.offer(Slot {
                    time: t,
                    partner: j as u32,
                    count: self.state[j].own,
                    kind: Kind::Pair,
                }),
                Impact::NoneBefore(t) => best.offer(Slot {
                    time: t,
                    partner: 0,
                    count: 0,
                    kind: Kind::Recheck,
                }),
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use glam::DVec2;
    use granular_collision::PerfectSlip;
    use granular_core::Restitution;
    use granular_scene::{ParticleInit, Scene};

    use crate::EventDriven;

    /// The collision count lives in 32 bits in the state and carries into a column written
    /// once per 2³² collisions: counting past 2³² − 1 gives 2³², not 0.
    #[test]
    fn collision_counts_carry_past_32_bits() {
        let inits = [0.0, 3.0].map(|x| ParticleInit::new(DVec2::new(x, 0.0), 0.5));
        let scene = Scene::<DVec2>::builder().particles(inits).build().unwrap();
        let mut engine = EventDriven::builder(scene, PerfectSlip::new(Restitution::ELASTIC))
            .build()
            .unwrap();
        let k = engine.rank[1] as usize;
        engine.state[k].own = u32::MAX - 1;
        engine.count_collision(k);
        assert_eq!(engine.collisions_of(1), Some(u64::from(u32::MAX)));
        engine.count_collision(k);
        assert_eq!(engine.collisions_of(1), Some(1 << 32));
        engine.count_collision(k);
        assert_eq!(engine.collisions_of(1), Some((1 << 32) + 1));
        assert_eq!(engine.collisions_of(0), Some(0));
    }
}

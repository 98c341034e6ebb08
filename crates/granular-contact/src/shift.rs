//! The unilateral condition each candidate contact obeys in a step, as a shift of its
//! normal velocity: every case is Signorini's graph 0 ≤ U_{k+1} + b ⊥ r_n ≥ 0.

use granular_core::{Spin, Vector};

use crate::contact::{Contact, Partner};
use crate::graph::Local;
use crate::law::{ContactLaw, MaterialPair};
use crate::solver::Bodies;
use granular_scene::MaterialId;

/// What fixes the shift b of a step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Shift {
    /// Step length.
    pub h: f64,
    /// θ of the θ-method.
    pub theta: f64,
    /// Overlaps deeper than this are closed within the step.
    pub overlap_tolerance: f64,
}

impl Shift {
    /// The shift b of a contact with start gap `gap`, start normal velocity `u_k` and
    /// restitution `e`:
    ///
    /// - keeping the end gap g_{k+1} = g_k + h((1 − θ)U_k + θU_{k+1}) ≥ 0 is
    ///   U_{k+1} + ((1 − θ)U_k + g_k/h)/θ ≥ 0 — an inactive candidate's condition, and an
    ///   active contact's too when it overlaps beyond the tolerance (left by an earlier
    ///   inexact solve), so that the overlap is closed within the step for every θ;
    /// - Newton's impact law U_{k+1} + e U_k⁻ ≥ 0, U_k⁻ = min(U_k, 0), for an active one.
    #[inline]
    #[must_use]
    pub fn bias(self, active: bool, gap: f64, u_k: f64, e: f64) -> f64 {
        let keep_gap = ((1.0 - self.theta) * u_k + gap / self.h) / self.theta;
        if !active {
            return keep_gap;
        }
        let newton = e * u_k.min(0.0);
        if gap < -self.overlap_tolerance {
            newton.min(keep_gap)
        } else {
            newton
        }
    }
}

/// The materials of the particles and the walls of a scene.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Materials<'a> {
    pub particles: &'a [MaterialId],
    pub walls: &'a [MaterialId],
}

impl Materials<'_> {
    #[inline]
    fn pair<V>(&self, c: &Contact<V>) -> MaterialPair {
        let (partner, wall) = match c.partner {
            Partner::Particle(j) => (self.particles[j], false),
            Partner::Wall { wall, .. } => (self.walls[wall], true),
        };
        MaterialPair {
            particle: self.particles[c.i],
            partner,
            wall,
        }
    }
}

/// Sets up the contacts of a step: their normal velocities U_k at the start (into
/// `start_normal`), gravity added to the velocities, which contacts are active, their shifts
/// b and free velocities q⁰ (U_free + b). `wall_velocity` holds each wall's velocity at
/// the start and the end of the step.
#[allow(clippy::too_many_arguments)]
pub(crate) fn prepare<V: Vector, S: Spin, L: ContactLaw<S>>(
    contacts: &mut [Contact<V>],
    law: &L,
    materials: Materials<'_>,
    shift: Shift,
    wall_velocity: &[(V, V)],
    gravity: Option<V>,
    start_normal: &mut Vec<f64>,
    bodies: &mut Bodies<'_, V, S>,
) {
    start_normal.clear();
    for c in contacts.iter_mut() {
        if let Partner::Wall { wall, .. } = c.partner {
            c.wall_velocity = wall_velocity[wall].0;
        }
        start_normal.push(bodies.contact_velocity::<L>(c).dot(c.normal));
    }
    if let Some(g) = gravity {
        for (v, &m) in bodies.velocity.iter_mut().zip(bodies.inv_mass) {
            if m > 0.0 {
                *v += g * shift.h;
            }
        }
    }
    let (h, theta) = (shift.h, shift.theta);
    for (c, &u_k) in contacts.iter_mut().zip(start_normal.iter()) {
        if let Partner::Wall { wall, .. } = c.partner {
            c.wall_velocity = wall_velocity[wall].1;
        }
        c.bias = 0.0;
        let free = bodies.local_velocity::<L>(c);
        c.active = c.gap + h * ((1.0 - theta) * u_k + theta * free.normal) <= 0.0;
        let pair = materials.pair(c);
        c.cone = law.cone(pair);
        let e = law.restitution(pair, (-u_k).max(0.0));
        c.bias = shift.bias(c.active, c.gap, u_k, e);
        if L::COHESIVE {
            // A cohesive contact holds its gap, U_{k+1} + ((1 − θ)U_k + g_k/h)/θ ≥ 0, with
            // any tension up to the threshold, whether or not its free motion closes it.
            let cohesion = law.cohesion(pair);
            c.hold = 0.0;
            if cohesion.force > 0.0 && c.gap <= cohesion.distance {
                c.hold = cohesion.force * h;
                if !c.active {
                    c.active = true;
                    c.bias = shift.bias(false, c.gap, u_k, e);
                }
            }
        }
        c.free = Local {
            normal: free.normal + c.bias,
            tangent: free.tangent,
        };
    }
}

//! Nonlinear Gauss–Seidel over the contacts of a step.
//!
//! The particle velocities always carry every impulse found so far, so the velocity at a
//! contact is read off its two bodies and the local problem of that contact is
//! u = W_αα (r − r_old) + u_current: solved exactly by [`solve_local`], the change of impulse
//! is applied to the bodies at once.

use granular_core::{Angular, Spin, Vector};

use crate::contact::{Contact, Partner};
use crate::graph::{ContactState, Local, SignoriniGraph};
use crate::jacobi::Jacobi;
use crate::law::ContactLaw;
use crate::local::{solve_local, solve_local_normal};
use crate::report::StepReport;

/// The bodies' velocities and their constant inverse masses and inertias.
#[derive(Debug)]
pub(crate) struct Bodies<'a, V: Vector, S: Spin> {
    pub velocity: &'a mut [V],
    pub omega: &'a mut [S::Omega<V>],
    pub inv_mass: &'a [f64],
    pub inv_inertia: &'a [S::InvInertia],
}

impl<V: Vector, S: Spin> Bodies<'_, V, S> {
    /// Contact-point velocity of i relative to its partner, g = v_i − v_j − (a_i ω_i + a_j ω_j) × n
    /// (the spin term only with friction: without it no torque ever acts).
    #[inline]
    pub fn contact_velocity<L: ContactLaw<S>>(&self, c: &Contact<V>) -> V {
        let mut g = self.velocity[c.i];
        let mut lever = S::omega::<V>(self.omega[c.i]) * c.arm_i;
        match c.partner {
            Partner::Particle(j) => {
                g -= self.velocity[j];
                if S::ROTATES && L::FRICTION {
                    lever += S::omega::<V>(self.omega[j]) * c.arm_j;
                }
            }
            Partner::Wall { .. } => g -= c.wall_velocity,
        }
        if S::ROTATES && L::FRICTION {
            g -= V::spin_velocity(lever, c.normal);
        }
        g
    }

    /// The sum of the magnitudes of the terms that make up the contact's shifted velocity,
    /// |v_i| + |v_j| + a_i|ω_i| + a_j|ω_j| + |b|: its floating-point resolution is
    /// about ε times this.
    #[inline]
    pub fn velocity_magnitude<L: ContactLaw<S>>(&self, c: &Contact<V>) -> f64 {
        let mut sum = self.velocity[c.i].length() + c.bias.abs();
        if S::ROTATES && L::FRICTION {
            sum += c.arm_i * S::omega::<V>(self.omega[c.i]).length();
        }
        match c.partner {
            Partner::Particle(j) => {
                sum += self.velocity[j].length();
                if S::ROTATES && L::FRICTION {
                    sum += c.arm_j * S::omega::<V>(self.omega[j]).length();
                }
            }
            Partner::Wall { .. } => sum += c.wall_velocity.length(),
        }
        sum
    }

    /// The rolling velocity of i on its partner: the part of ω_i − ω_j perpendicular to n
    /// (all of it in 2D; the twist about n is not resisted).
    #[inline]
    pub fn rolling_velocity(&self, c: &Contact<V>) -> V::Angular {
        let mut w = S::omega::<V>(self.omega[c.i]);
        if let Partner::Particle(j) = c.partner {
            w -= S::omega::<V>(self.omega[j]);
        }
        c.normal.cross(V::spin_velocity(w, c.normal))
    }

    /// How a moment impulse M on i (−M on the partner) changes the rolling velocity:
    /// Δω_r = (1/I_i + 1/I_j) M.
    #[inline]
    fn rolling_compliance(&self, c: &Contact<V>) -> f64 {
        let mut k = S::inv_inertia(self.inv_inertia[c.i]);
        if let Partner::Particle(j) = c.partner {
            k += S::inv_inertia(self.inv_inertia[j]);
        }
        k
    }

    /// Solves contact `c`'s rolling law for its current normal impulse (shifted by any
    /// cohesive hold) `normal`: the moment that stops the rolling if it lies within
    /// |M| ≤ μ_r a* r_n, else the bound against the rolling. Applies the change and returns
    /// the new moment.
    #[inline]
    pub fn roll(&mut self, c: &Contact<V>, normal: f64) -> V::Angular {
        let k = self.rolling_compliance(c);
        if k <= 0.0 {
            return c.moment;
        }
        let free = self.rolling_velocity(c) - c.moment * k;
        let stop = free * (-1.0 / k);
        let bound = c.rolling_arm * normal.max(0.0);
        let length = stop.length();
        let new = if length <= bound {
            stop
        } else {
            stop * (bound / length)
        };
        let dm = new - c.moment;
        let i = c.i;
        let wi = S::omega::<V>(self.omega[i]) + dm * S::inv_inertia(self.inv_inertia[i]);
        self.omega[i] = S::store_omega::<V>(wi);
        if let Partner::Particle(j) = c.partner {
            let wj = S::omega::<V>(self.omega[j]) - dm * S::inv_inertia(self.inv_inertia[j]);
            self.omega[j] = S::store_omega::<V>(wj);
        }
        new
    }

    /// The natural-map error of contact `c`'s rolling law, |M − Π(M − ω_r/k)|, over the
    /// reduced radius (an impulse, as the other errors).
    #[inline]
    pub fn rolling_error(&self, c: &Contact<V>, normal: f64) -> f64 {
        let k = self.rolling_compliance(c);
        if k <= 0.0 || c.rolling_arm <= 0.0 {
            return 0.0;
        }
        let x = c.moment - self.rolling_velocity(c) * (1.0 / k);
        let bound = c.rolling_arm * normal.max(0.0);
        let length = x.length();
        let projected = if length <= bound {
            x
        } else {
            x * (bound / length)
        };
        (c.moment - projected).length() / reduced_radius(c)
    }

    /// The contact velocity in the contact frame, its normal part shifted by the bias of the
    /// impact law.
    #[inline]
    pub fn local_velocity<L: ContactLaw<S>>(&self, c: &Contact<V>) -> Local<V> {
        let g = self.contact_velocity::<L>(c);
        let normal = g.dot(c.normal);
        Local {
            normal: normal + c.bias,
            tangent: if L::FRICTION {
                g - c.normal * normal
            } else {
                V::ZERO
            },
        }
    }

    /// Applies the impulse change `dr` (contact frame) to i, and its opposite to the partner.
    #[inline]
    pub fn apply<L: ContactLaw<S>>(&mut self, c: &Contact<V>, dr: Local<V>) {
        let dp = dr.join(c.normal);
        let i = c.i;
        self.velocity[i] += dp * self.inv_mass[i];
        // An impulse P at −a_i n spins i by (−a_i n × P)/I_i = a_i (P × n)/I_i; the opposite
        // impulse at +a_j n spins j by the same a_j (P × n)/I_j.
        let torque = if S::ROTATES && L::FRICTION {
            dr.tangent.cross(c.normal)
        } else {
            V::Angular::ZERO
        };
        if S::ROTATES && L::FRICTION {
            let wi = S::omega::<V>(self.omega[i])
                + torque * (c.arm_i * S::inv_inertia(self.inv_inertia[i]));
            self.omega[i] = S::store_omega::<V>(wi);
        }
        if let Partner::Particle(j) = c.partner {
            self.velocity[j] -= dp * self.inv_mass[j];
            if S::ROTATES && L::FRICTION {
                let wj = S::omega::<V>(self.omega[j])
                    + torque * (c.arm_j * S::inv_inertia(self.inv_inertia[j]));
                self.omega[j] = S::store_omega::<V>(wj);
            }
        }
    }
}

/// One Gauss–Seidel sweep over `contacts` in `order`; returns Σ|Δr|² and Σ|r|².
pub(crate) fn sweep<V: Vector, S: Spin, L: ContactLaw<S>>(
    contacts: &mut [Contact<V>],
    order: &[usize],
    relaxation: f64,
    bodies: &mut Bodies<'_, V, S>,
) -> (f64, f64) {
    let (mut change, mut impulse) = (0.0, 0.0);
    for &k in order {
        let c = &contacts[k];
        let u = bodies.local_velocity::<L>(c);
        let old = c.impulse;
        // The velocity this contact would see without its own impulse.
        let q = u - c.w.apply(old);
        let mut new = local::<V, S, L>(c, q);
        // Exactly 1 (the default) is plain Gauss–Seidel.
        if relaxation.to_bits() != 1f64.to_bits() {
            new = new * relaxation + old * (1.0 - relaxation);
            if relaxation > 1.0 {
                let hold = shifted::<V, S, L>(c, Local::ZERO).normal;
                new = c.cone.project(shifted::<V, S, L>(c, new));
                new.normal -= hold;
            }
        }
        let dr = new - old;
        bodies.apply::<L>(c, dr);
        if L::ROLLING && c.rolling_arm > 0.0 {
            let moment = bodies.roll(c, shifted::<V, S, L>(c, new).normal);
            let a = reduced_radius(c);
            change += (moment - c.moment).length_squared() / (a * a);
            impulse += moment.length_squared() / (a * a);
            contacts[k].moment = moment;
        }
        contacts[k].impulse = new;
        change += dr.length_squared();
        impulse += shifted::<V, S, L>(&contacts[k], new).length_squared();
    }
    (change, impulse)
}

/// Multiple of the machine epsilon below which a contact's error is roundoff.
pub(crate) const ROUNDOFF: f64 = 16.0 * f64::EPSILON;

/// The reduced radius a* = a_i a_j/(a_i + a_j) of a pair, a_i against a wall.
#[inline]
pub(crate) fn reduced_radius<V: Vector>(c: &Contact<V>) -> f64 {
    if c.arm_j > 0.0 {
        c.arm_i * c.arm_j / (c.arm_i + c.arm_j)
    } else {
        c.arm_i
    }
}

/// The exact solution of contact `c`'s local problem u = W r + q; a cohesive contact's is
/// solved for the shifted impulse r + hold n, which lies in the cone.
#[inline]
pub(crate) fn local<V: Vector, S: Spin, L: ContactLaw<S>>(c: &Contact<V>, q: Local<V>) -> Local<V> {
    let mut q = q;
    if L::COHESIVE {
        q.normal -= c.w.normal() * c.hold;
    }
    let mut r = if L::FRICTION {
        solve_local(c.w, q, c.cone)
    } else {
        Local {
            normal: solve_local_normal(c.w.normal(), q.normal),
            tangent: V::ZERO,
        }
    };
    if L::COHESIVE {
        r.normal -= c.hold;
    }
    r
}

/// The impulse of `c` shifted by its hold, the one that lies in the cone.
#[inline]
pub(crate) fn shifted<V: Vector, S: Spin, L: ContactLaw<S>>(
    c: &Contact<V>,
    r: Local<V>,
) -> Local<V> {
    if L::COHESIVE {
        Local {
            normal: r.normal + c.hold,
            tangent: r.tangent,
        }
    } else {
        r
    }
}

/// The residual of the current impulses (docs/theory.md):
/// √Σ e_α² / max(√Σ|r_α|², √Σ_{q⁰_n,α < 0}|ρ_α q⁰_α|²), ρ_α = 1/w_n, with
/// e_α = |r_α − Π_K(r_α − ρ_α û_α)|, counted as 0 when below ρ_α × 16ε × the velocity
/// magnitude of the contact: an error its velocities cannot resolve in floating point is
/// none.
pub(crate) fn residual<V: Vector, S: Spin, L: ContactLaw<S>>(
    contacts: &[Contact<V>],
    bodies: &Bodies<'_, V, S>,
) -> f64 {
    let (mut error, mut impulse, mut free) = (0.0, 0.0, 0.0);
    for c in contacts {
        let u = bodies.local_velocity::<L>(c);
        let rho = 1.0 / c.w.normal();
        let r = shifted::<V, S, L>(c, c.impulse);
        let e = if L::FRICTION {
            c.cone.residual(u, r, rho)
        } else {
            SignoriniGraph.residual(u.normal, r.normal, rho)
        };
        let floor = rho * ROUNDOFF * bodies.velocity_magnitude::<L>(c);
        // An overflowing magnitude resolves nothing: the error stays, and shows.
        let e = if e <= floor && floor.is_finite() {
            0.0
        } else {
            e
        };
        error += e * e;
        if L::ROLLING {
            let e = bodies.rolling_error(c, r.normal);
            error += e * e;
            let a = reduced_radius(c);
            impulse += c.moment.length_squared() / (a * a);
        }
        impulse += r.length_squared();
        free += needed_squared(c);
    }
    let scale = impulse.max(free).sqrt();
    if scale > 0.0 {
        error.sqrt() / scale
    } else {
        error.sqrt()
    }
}

/// |ρ q⁰|² of a contact whose free motion closes it, the square of the impulse that would stop
/// that motion; 0 for a contact that opens by itself. An open candidate's shift b is its gap
/// over h, up to the alert distance over h: counting it would inflate the scale by orders of
/// magnitude in a dense pile and loosen every tolerance with it.
#[inline]
pub(crate) fn needed_squared<V: Vector>(c: &Contact<V>) -> f64 {
    if c.free.normal < 0.0 {
        (c.free * (1.0 / c.w.normal())).length_squared()
    } else {
        0.0
    }
}

/// The deepest end-of-step overlap the current velocities lead to,
/// max_α −(g_α + h((1 − θ)U_k,α + θU_α)), 0 if none; `start_normal` holds U_k,α.
pub(crate) fn predicted_penetration<V: Vector, S: Spin, L: ContactLaw<S>>(
    contacts: &[Contact<V>],
    start_normal: &[f64],
    h: f64,
    theta: f64,
    bodies: &Bodies<'_, V, S>,
) -> f64 {
    contacts
        .iter()
        .zip(start_normal)
        .map(|(c, &u_k)| {
            let u = bodies.contact_velocity::<L>(c).dot(c.normal);
            -(c.gap + h * ((1.0 - theta) * u_k + theta * u))
        })
        .fold(0.0, f64::max)
}

/// Applies to each contact the previous step's impulse of the same pair (`warm`, sorted by
/// key like `contacts`) times `scale`, projected onto the contact's cone. An impulse is a force
/// times the step, so a step of another length starts from the old one scaled by
/// h_new/h_old.
pub(crate) fn warm_start<V: Vector, S: Spin, L: ContactLaw<S>>(
    contacts: &mut [Contact<V>],
    warm: &[(u64, V)],
    scale: f64,
    bodies: &mut Bodies<'_, V, S>,
) {
    let mut k = 0;
    for c in contacts {
        while k < warm.len() && warm[k].0 < c.key {
            k += 1;
        }
        if k < warm.len() && warm[k].0 == c.key {
            let mut r = c.cone.project(shifted::<V, S, L>(
                c,
                Local::split(warm[k].1 * scale, c.normal),
            ));
            r.normal -= shifted::<V, S, L>(c, Local::ZERO).normal;
            if !L::FRICTION {
                r.tangent = V::ZERO;
            }
            bodies.apply::<L>(c, r);
            c.impulse = r;
        }
    }
}

/// Sets each contact's state and counts them into `report`, with its largest cone
/// violation; a loaded contact slides when its slip exceeds `tolerance` × |q⁰|.
pub(crate) fn classify<V: Vector, S: Spin, L: ContactLaw<S>>(
    contacts: &mut [Contact<V>],
    tolerance: f64,
    bodies: &Bodies<'_, V, S>,
    report: &mut StepReport,
) {
    for c in contacts {
        let u = bodies.local_velocity::<L>(c);
        let r = shifted::<V, S, L>(c, c.impulse);
        c.state = c.cone.state(u, r, tolerance * c.free.length());
        match c.state {
            ContactState::Open => report.open += 1,
            ContactState::Sticking => report.sticking += 1,
            ContactState::Sliding => report.sliding += 1,
        }
        report.max_cone_violation = report.max_cone_violation.max(c.cone.violation(r));
    }
}

/// What a solve reached.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Outcome {
    pub iterations: usize,
    pub residual: f64,
    pub penetration: f64,
}

/// The stopping rules of a solve.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Stopping {
    pub tolerance: f64,
    pub max_iterations: usize,
    /// Largest predicted end-of-step overlap accepted (∞: none asked).
    pub depth: f64,
    pub relaxation: f64,
    pub h: f64,
    pub theta: f64,
}

/// The sweep a solve repeats.
#[derive(Debug)]
pub(crate) enum Sweeper<'a, V> {
    /// Nonlinear Gauss–Seidel in `order` (shuffled each sweep with `rng`), relaxed by ω.
    GaussSeidel {
        order: &'a mut [usize],
        rng: &'a mut Option<granular_core::Xoshiro256PlusPlus>,
    },
    /// Damped projected Jacobi.
    Jacobi(&'a mut Jacobi<V>),
}

/// Sweeps until the residual is below the tolerance and the predicted penetration below the
/// depth, or the iteration cap, or a sweep that changes nothing; `Err(residual)` when the
/// residual is not finite.
///
/// The exact residual costs a pass over the contacts; it is evaluated only once the sweep's
/// own change of impulse, |Δr|/scale, says the solve may have converged (a sweep that changes
/// nothing has solved every local problem, hence the global one).
pub(crate) fn solve<V: Vector, S: Spin, L: ContactLaw<S>>(
    contacts: &mut [Contact<V>],
    mut sweeper: Sweeper<'_, V>,
    stop: Stopping,
    start_normal: &[f64],
    bodies: &mut Bodies<'_, V, S>,
) -> Result<Outcome, f64> {
    use granular_core::rand::seq::SliceRandom;
    let free_scale = contacts.iter().map(needed_squared).sum::<f64>();
    let mut out = Outcome {
        iterations: 0,
        residual: f64::INFINITY,
        penetration: 0.0,
    };
    while out.iterations < stop.max_iterations {
        let (change, impulse) = match &mut sweeper {
            Sweeper::GaussSeidel { order, rng } => {
                if let Some(rng) = rng {
                    order.shuffle(rng);
                }
                sweep::<V, S, L>(contacts, order, stop.relaxation, bodies)
            }
            Sweeper::Jacobi(jacobi) => jacobi.sweep::<S, L>(contacts, bodies),
        };
        out.iterations += 1;
        let scale = impulse.max(free_scale).sqrt();
        let moved = if scale > 0.0 {
            change.sqrt() / scale
        } else {
            change.sqrt()
        };
        if moved <= stop.tolerance || out.iterations == stop.max_iterations || !moved.is_finite() {
            out.residual = residual::<V, S, L>(contacts, bodies);
            if !out.residual.is_finite() {
                return Err(out.residual);
            }
            if out.residual <= stop.tolerance {
                if stop.depth.is_finite() {
                    out.penetration = predicted_penetration::<V, S, L>(
                        contacts,
                        start_normal,
                        stop.h,
                        stop.theta,
                        bodies,
                    );
                }
                if out.penetration <= stop.depth {
                    break;
                }
            } else if change == 0.0 {
                // A sweep that changes no impulse at all is a fixed point in floating point:
                // the residual left is roundoff, and more sweeps cannot lower it.
                break;
            }
        }
    }
    Ok(out)
}

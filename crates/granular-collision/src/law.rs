//! The `CollisionLaw` trait and the kinematics every law shares.
//!
//! An impulse J on i at its contact point (−J on j) changes the contact-point velocity by
//! Δg = J_n/m* + J_t/m_t, with 1/m* = 1/m_i + 1/m_j for the normal part and
//! 1/m_t = 1/m* + a_i²/I_i + a_j²/I_j for the tangential part (docs/theory.md derives it).
//! Every law therefore reduces to choosing the normal and tangential impulse magnitudes.

use core::fmt::Debug;

use granular_core::{Spin, Spinning, UnitVector, Vector};

use crate::body::{Body, contact_velocity};
use crate::error::CollisionError;
use crate::outcome::{Outcome, Regime};

/// An impulse law for a binary collision of rigid bodies.
///
/// `S` is the spin model of the bodies. Laws that need rotation ([`Stick`](crate::Stick),
/// [`RoughSpheres`](crate::RoughSpheres), [`Coulomb`](crate::Coulomb)) implement this trait
/// only for [`Spinning`], so a frictional law cannot be applied to bodies without angular
/// state: it does not compile.
///
/// ```compile_fail
/// use granular_collision::{Body, CollisionLaw, Coulomb};
/// use granular_core::{Friction, Restitution, TangentialRestitution, UnitVector, glam::DVec2};
///
/// let law = Coulomb::new(Restitution::new(0.9)?, Friction::new(0.3)?, TangentialRestitution::new(0.0)?);
/// let i = Body::spinless(1.0, 0.5, DVec2::new(-1.0, 0.2))?; // no angular state
/// let j = Body::spinless(1.0, 0.5, DVec2::new(1.0, 0.0))?;
/// let n = UnitVector::new("normal", DVec2::X)?;
/// let _ = law.collide(&i, &j, n); // error: Coulomb is not a CollisionLaw<DVec2, Spinless>
/// # Ok::<(), granular_collision::CollisionError>(())
/// ```
pub trait CollisionLaw<V: Vector, S: Spin>: Copy + Debug + Send + Sync {
    /// The impulse for bodies `i` and `j` in contact, `normal` pointing from j to i, with
    /// their velocities just before the impact. A pair that is not approaching (g·n ≥ 0)
    /// gets [`Outcome::separating`].
    ///
    /// # Errors
    /// [`CollisionError::BothImmovable`] if both inverse masses are 0;
    /// [`CollisionError::InvalidBody`] for a negative or non-finite stored inverse mass,
    /// radius or inverse moment of inertia; [`CollisionError::NotFinite`] for non-finite
    /// velocities or spins.
    fn collide(
        &self,
        i: &Body<V, S>,
        j: &Body<V, S>,
        normal: UnitVector<V>,
    ) -> Result<Outcome<V, S>, CollisionError>;

    /// [`collide`](Self::collide) with the coefficient of normal restitution `e_n` in place
    /// of the law's, whatever the approach speed, and the law's tangential part unchanged
    /// (for Coulomb friction the cone then follows the normal impulse with `e_n`). For
    /// remedies of inelastic collapse that make a collision elastic in the normal direction
    /// only (the TC model, a velocity threshold: `e_n` = 1).
    ///
    /// # Errors
    /// As [`collide`](Self::collide).
    fn collide_with_restitution(
        &self,
        i: &Body<V, S>,
        j: &Body<V, S>,
        normal: UnitVector<V>,
        e_n: f64,
    ) -> Result<Outcome<V, S>, CollisionError>;

    /// The coefficient of normal restitution this law uses at approach speed
    /// `approach_speed` (for a Newton impact law in contact dynamics). In non-generic code,
    /// where the bodies do not fix `V` and `S`, call `law.normal().at(speed)` instead.
    #[must_use]
    fn restitution(&self, approach_speed: f64) -> f64;

    /// True if no collision under this law changes the kinetic energy (translational and
    /// rotational) of an approaching pair. An event-driven engine needs no collapse
    /// detector then: without dissipation there is no inelastic collapse. The default,
    /// false, is always safe.
    #[must_use]
    fn conserves_energy(&self) -> bool {
        false
    }

    /// [`collide`](Self::collide), then [`Outcome::apply`] to the two bodies.
    ///
    /// # Errors
    /// As [`collide`](Self::collide); the bodies are unchanged on error.
    #[inline]
    fn resolve(
        &self,
        i: &mut Body<V, S>,
        j: &mut Body<V, S>,
        normal: UnitVector<V>,
    ) -> Result<Outcome<V, S>, CollisionError> {
        let outcome = self.collide(i, j, normal)?;
        outcome.apply(i, j);
        Ok(outcome)
    }
}

/// The normal kinematics of an approaching pair.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Approach<V> {
    /// Unit normal from j to i.
    pub n: V,
    /// Contact-point velocity g.
    pub g: V,
    /// g·n, negative.
    pub g_n: f64,
    /// 1/m* = 1/m_i + 1/m_j, positive.
    pub inv_mass: f64,
    /// m*, kept to multiply rather than divide.
    pub mass: f64,
}

impl<V: Vector> Approach<V> {
    /// The approach speed |g·n|.
    #[inline]
    pub fn speed(&self) -> f64 {
        -self.g_n
    }

    /// Normal impulse magnitude −m*(1 + e) g_n, which makes g_n' = −e g_n.
    #[inline]
    pub fn normal_impulse(&self, e: f64) -> f64 {
        -(1.0 + e) * self.g_n * self.mass
    }

    /// Energy the normal impulse dissipates: ½ m* (1 − e²) g_n².
    #[inline]
    pub fn normal_dissipation(&self, e: f64) -> f64 {
        0.5 * (1.0 - e * e) * self.g_n * self.g_n * self.mass
    }
}

fn check(body: &'static str, quantity: &'static str, value: f64) -> Result<f64, CollisionError> {
    if value >= 0.0 && value.is_finite() {
        Ok(value)
    } else {
        Err(CollisionError::InvalidBody {
            body,
            quantity,
            value,
        })
    }
}

/// The normal kinematics, or `None` if the pair is not approaching.
#[inline]
pub(crate) fn approach<V: Vector, S: Spin>(
    i: &Body<V, S>,
    j: &Body<V, S>,
    normal: UnitVector<V>,
) -> Result<Option<Approach<V>>, CollisionError> {
    let inv_mass_i = check("i", "inverse mass", i.inv_mass)?;
    let inv_mass_j = check("j", "inverse mass", j.inv_mass)?;
    let inv_mass = inv_mass_i + inv_mass_j;
    if inv_mass <= 0.0 {
        return Err(CollisionError::BothImmovable {
            inv_mass_i,
            inv_mass_j,
        });
    }
    let g = contact_velocity(i, j, normal);
    if !g.is_finite() {
        return Err(CollisionError::NotFinite {
            quantity: "contact velocity",
            value: g.length(),
        });
    }
    let n = normal.get();
    let g_n = g.dot(n);
    Ok((g_n < 0.0).then_some(Approach {
        n,
        g,
        g_n,
        inv_mass,
        mass: 1.0 / inv_mass,
    }))
}

/// The tangential kinematics of an approaching pair of spinning bodies.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Slip<V> {
    /// Tangential contact-point velocity g_t = g − (g·n) n.
    pub g_t: V,
    /// 1/m_t = 1/m* + a_i²/I_i + a_j²/I_j.
    pub inv_mass: f64,
    /// m_t.
    pub mass: f64,
}

#[inline]
fn slip<V: Vector>(
    i: &Body<V, Spinning>,
    j: &Body<V, Spinning>,
    approach: &Approach<V>,
) -> Result<Slip<V>, CollisionError> {
    let a_i = check("i", "radius", i.radius)?;
    let a_j = check("j", "radius", j.radius)?;
    let k_i = check("i", "inverse moment of inertia", i.inv_inertia)?;
    let k_j = check("j", "inverse moment of inertia", j.inv_inertia)?;
    let inv_mass = approach.inv_mass + a_i * a_i * k_i + a_j * a_j * k_j;
    Ok(Slip {
        g_t: approach.g - approach.n * approach.g_n,
        inv_mass,
        mass: 1.0 / inv_mass,
    })
}

/// The impulse, or an error if it overflowed.
#[inline]
pub(crate) fn finite_impulse<V: Vector>(impulse: V) -> Result<V, CollisionError> {
    if impulse.is_finite() {
        Ok(impulse)
    } else {
        Err(CollisionError::NotFinite {
            quantity: "impulse",
            value: impulse.length(),
        })
    }
}

/// Normal and tangential kinematics of an approaching pair of spinning bodies.
pub(crate) type SpinningApproach<V> = (Approach<V>, Slip<V>);

/// The normal and tangential kinematics of an approaching pair of spinning bodies, or `None`
/// if it is not approaching.
#[inline]
pub(crate) fn spinning_approach<V: Vector>(
    i: &Body<V, Spinning>,
    j: &Body<V, Spinning>,
    normal: UnitVector<V>,
) -> Result<Option<SpinningApproach<V>>, CollisionError> {
    let Some(approach) = approach(i, j, normal)? else {
        return Ok(None);
    };
    let slip = slip(i, j, &approach)?;
    Ok(Some((approach, slip)))
}

/// Assembles the outcome of an impulse J = j_n n + j_t on spinning bodies.
#[inline]
pub(crate) fn spinning_outcome<V: Vector>(
    approach: &Approach<V>,
    j_n: f64,
    j_t: V,
    regime: Regime,
    dissipated: f64,
) -> Result<Outcome<V, Spinning>, CollisionError> {
    Ok(Outcome {
        impulse: finite_impulse(approach.n * j_n + j_t)?,
        // n × J_n = 0, so only the tangential part turns the bodies.
        spin_impulse: -approach.n.cross(j_t),
        regime,
        dissipated,
    })
}

/// The outcome of tangential restitution g_t' = −β g_t, g_n' = −e g_n on spinning bodies:
/// J = −m*(1 + e) g_n − m_t (1 + β) g_t.
#[inline]
pub(crate) fn restitution_outcome<V: Vector>(
    approach: &Approach<V>,
    slip: &Slip<V>,
    e: f64,
    beta: f64,
) -> Result<Outcome<V, Spinning>, CollisionError> {
    let j_n = approach.normal_impulse(e);
    let j_t = slip.g_t * (-(1.0 + beta) * slip.mass);
    let dissipated = approach.normal_dissipation(e)
        + 0.5 * (1.0 - beta * beta) * slip.g_t.length_squared() * slip.mass;
    spinning_outcome(approach, j_n, j_t, Regime::Sticking, dissipated)
}

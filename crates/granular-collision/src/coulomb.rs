//! Coulomb friction for rigid impacts: Walton's three-parameter law.

use granular_core::{Friction, Restitution, Spinning, TangentialRestitution, UnitVector, Vector};

use crate::body::Body;
use crate::error::CollisionError;
use crate::law::{CollisionLaw, restitution_outcome, spinning_approach, spinning_outcome};
use crate::normal::NormalRestitution;
use crate::outcome::{Outcome, Regime};

/// Walton's law (Walton & Braun 1986; Walton 1993): the tangential impulse is the sticking
/// one, J_t = −m_t (1 + β₀) g_t, while it lies inside the friction cone |J_t| ≤ μ |J_n|;
/// otherwise the contact slides throughout the impact and J_t = −μ |J_n| ĝ_t.
///
/// Written as an effective tangential restitution, β = min[β₀, −1 + μ (1 + e_n)(m*/m_t)
/// |g_n|/|g_t|] with m*/m_t = 1 + m*(a_i²/I_i + a_j²/I_j); for identical spheres
/// m*/m_t = 1 + 1/q and this is the textbook form β = min[β₀, −1 + μ(1+e_n)(1+1/q)|g_n|/|g_t|].
/// β₀ = 0 gives Coulomb friction with rolling at the end of a sticking impact, β₀ = −1
/// perfect slip, β₀ > 0 an elastic tangential recoil. Needs [`Spinning`] bodies.
///
/// ```
/// use granular_collision::{Body, CollisionLaw, Coulomb, Regime};
/// use granular_core::{Friction, InertiaFactor, Restitution, TangentialRestitution, UnitVector, glam::DVec3};
///
/// // A sphere hits the floor at 60° from the normal: it slides throughout the impact,
/// // since V_t/V_n = tan 60° > 3.5 μ (1 + e) = 1.26.
/// let (mu, e) = (0.2, 0.8);
/// let law = Coulomb::new(Restitution::new(e)?, Friction::new(mu)?, TangentialRestitution::new(0.0)?);
/// let (v_t, v_n) = (60f64.to_radians().sin(), 60f64.to_radians().cos());
/// let a = 0.01;
/// let mut ball = Body::spinning(1.0, a, InertiaFactor::SOLID_SPHERE, DVec3::new(v_t, 0.0, -v_n), DVec3::ZERO)?;
/// let mut floor = Body::wall(DVec3::ZERO);
/// let outcome = law.resolve(&mut ball, &mut floor, UnitVector::new("normal", DVec3::Z)?)?;
/// assert_eq!(outcome.regime, Regime::Sliding);
/// // Rigid-body theory: V_t' = V_t − μ(1+e)V_n, ω' = (5/2) μ (1+e) V_n / a.
/// assert!((ball.velocity.x - (v_t - mu * (1.0 + e) * v_n)).abs() < 1e-12);
/// assert!((ball.omega.y - 2.5 * mu * (1.0 + e) * v_n / a).abs() < 1e-9);
/// # Ok::<(), granular_collision::CollisionError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Coulomb<R = Restitution> {
    normal: R,
    mu: Friction,
    beta0: TangentialRestitution,
}

impl<R: NormalRestitution> Coulomb<R> {
    /// Walton's law with normal restitution `normal`, friction coefficient `mu` and
    /// sticking tangential restitution `beta0`.
    #[must_use]
    pub const fn new(normal: R, mu: Friction, beta0: TangentialRestitution) -> Self {
        Self { normal, mu, beta0 }
    }

    /// The normal restitution law.
    #[must_use]
    pub fn normal(&self) -> R {
        self.normal
    }

    /// The friction coefficient μ.
    #[must_use]
    pub fn friction(&self) -> Friction {
        self.mu
    }

    /// The tangential restitution β₀ of sticking impacts.
    #[must_use]
    pub fn sticking(&self) -> TangentialRestitution {
        self.beta0
    }
}

impl<V: Vector, R: NormalRestitution> CollisionLaw<V, Spinning> for Coulomb<R> {
    #[inline]
    fn collide(
        &self,
        i: &Body<V, Spinning>,
        j: &Body<V, Spinning>,
        normal: UnitVector<V>,
    ) -> Result<Outcome<V, Spinning>, CollisionError> {
        self.impact(i, j, normal, |speed| self.normal.at(speed))
    }

    #[inline]
    fn collide_with_restitution(
        &self,
        i: &Body<V, Spinning>,
        j: &Body<V, Spinning>,
        normal: UnitVector<V>,
        e_n: f64,
    ) -> Result<Outcome<V, Spinning>, CollisionError> {
        self.impact(i, j, normal, |_| e_n)
    }

    #[inline]
    fn restitution(&self, approach_speed: f64) -> f64 {
        self.normal.at(approach_speed)
    }
}

impl<R: NormalRestitution> Coulomb<R> {
    /// The impulse with normal restitution `e(approach speed)`.
    #[inline]
    fn impact<V: Vector>(
        &self,
        i: &Body<V, Spinning>,
        j: &Body<V, Spinning>,
        normal: UnitVector<V>,
        e: impl FnOnce(f64) -> f64,
    ) -> Result<Outcome<V, Spinning>, CollisionError> {
        let Some((approach, slip)) = spinning_approach(i, j, normal)? else {
            return Ok(Outcome::separating());
        };
        let e = e(approach.speed());
        let beta0 = self.beta0.get();
        let j_n = approach.normal_impulse(e);
        let cone = self.mu.get() * j_n;
        let g_t2 = slip.g_t.length_squared();
        // Walton's criterion |J_t(β₀)| ≤ μ J_n, squared to keep the sqrt off the sticking path.
        let stick = (1.0 + beta0) * slip.mass;
        if stick * stick * g_t2 <= cone * cone {
            return restitution_outcome(&approach, &slip, e, beta0);
        }
        // Sliding: g_t² > 0 here, and the scale s = μ J_n/|g_t| < m_t (1 + β₀) stays finite.
        let scale = cone / g_t2.sqrt();
        let j_t = slip.g_t * -scale;
        // ½ m_t (1 − β²)|g_t|² with 1 + β = s/m_t.
        let dissipated =
            approach.normal_dissipation(e) + 0.5 * scale * (2.0 - scale * slip.inv_mass) * g_t2;
        spinning_outcome(&approach, j_n, j_t, Regime::Sliding, dissipated)
    }
}

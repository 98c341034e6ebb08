//! What a collision law returns, and how it changes the bodies.

use granular_core::{Angular, Spin, Vector};

use crate::body::Body;

/// Which branch of a law set the tangential impulse.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Regime {
    /// The pair was not approaching (g·n ≥ 0): no impulse.
    Separating,
    /// The tangential impulse is the one that imposes the tangential restitution:
    /// g_t' = −β g_t with β = 0 ([`Stick`](crate::Stick)), β ([`RoughSpheres`](crate::RoughSpheres))
    /// or β₀ ([`Coulomb`](crate::Coulomb) inside the friction cone).
    Sticking,
    /// The tangential impulse is bounded by friction: |J_t| = μ |J_n| for
    /// [`Coulomb`](crate::Coulomb) outside the cone, 0 for [`PerfectSlip`](crate::PerfectSlip).
    Sliding,
}

/// The result of one binary collision.
///
/// The impulse `impulse` acts on body i at its contact point, −`impulse` on body j.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct Outcome<V: Vector, S: Spin> {
    /// Impulse J on body i (−J on body j).
    pub impulse: V,
    /// −n × J. The angular impulse about its own centre is `radius · spin_impulse` for both
    /// bodies, so ω_i += a_i/I_i · spin_impulse and ω_j += a_j/I_j · spin_impulse. `()`
    /// without spin.
    pub spin_impulse: S::Omega<V>,
    /// Which branch of the law applied.
    pub regime: Regime,
    /// Kinetic energy dissipated, ≥ 0 (0 for elastic perfect slip and separating pairs):
    /// ½ m*(1 − e_n²) g_n² + ½ m_t (1 − β²)|g_t|². Frame-independent; against a moving wall
    /// the body's kinetic energy also changes by the work the wall does.
    pub dissipated: f64,
}

// By hand: a derive would demand `S: PartialEq` of the marker, not of its stored types.
impl<V: Vector, S: Spin> PartialEq for Outcome<V, S> {
    fn eq(&self, other: &Self) -> bool {
        self.impulse == other.impulse
            && self.spin_impulse == other.spin_impulse
            && self.regime == other.regime
            && self.dissipated.to_bits() == other.dissipated.to_bits()
    }
}

impl<V: Vector, S: Spin> Outcome<V, S> {
    /// The outcome for a pair that is not approaching: no impulse, nothing dissipated.
    #[must_use]
    pub fn separating() -> Self {
        Self {
            impulse: V::ZERO,
            spin_impulse: S::store_omega::<V>(V::Angular::ZERO),
            regime: Regime::Separating,
            dissipated: 0.0,
        }
    }

    /// Normal component J·n of the impulse on i (≥ 0: contacts only push).
    #[inline]
    #[must_use]
    pub fn normal_impulse(&self, normal: granular_core::UnitVector<V>) -> f64 {
        self.impulse.dot(normal.get())
    }

    /// Applies the impulse: v_i += J/m_i, v_j −= J/m_j, ω_i += (a_i/I_i)(−n × J),
    /// ω_j += (a_j/I_j)(−n × J). Bodies of zero inverse mass or inertia are unchanged.
    #[inline]
    pub fn apply(&self, i: &mut Body<V, S>, j: &mut Body<V, S>) {
        i.velocity += self.impulse * i.inv_mass;
        j.velocity -= self.impulse * j.inv_mass;
        if S::ROTATES {
            let lever = S::omega::<V>(self.spin_impulse);
            let arm_i = i.radius * S::inv_inertia(i.inv_inertia);
            let arm_j = j.radius * S::inv_inertia(j.inv_inertia);
            i.omega = S::store_omega::<V>(i.angular_velocity() + lever * arm_i);
            j.omega = S::store_omega::<V>(j.angular_velocity() + lever * arm_j);
        }
    }
}

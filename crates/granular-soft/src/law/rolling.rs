//! Rolling resistance: a torque that opposes the relative rolling of two bodies in contact.

use granular_core::{Angular, ParameterError, Spinning, Vector, params};

use super::{ContactForce, Kinematics, PairProperties, Response, Stiffness};

/// A contact law `L` of spinning bodies plus the constant directional torque of rolling
/// resistance ("type A" of Ai, Chen, Rotter & Ooi, Powder Technol. 206, 269 (2011)):
///
/// M_r = −μ_r R* F_n ω̂_r on the first body (the opposite on the second),
///
/// with ω_r the rolling part of the relative spin ω₁ − ω₂ (its component perpendicular to
/// the normal: twisting about the normal is not resisted), F_n the normal force of `L`
/// (no torque while it is tensile) and R* the effective radius. The torque has the size of
/// a normal load acting μ_r R* ahead of the contact point, as for a sphere that deforms the
/// surface it rolls on.
///
/// On a plane, a sphere rolling without slipping then decelerates at (5/7) μ_r g and stops
/// after 7 v₀²/(10 μ_r g) (docs/theory.md). The torque does not vanish as ω_r → 0: at rest
/// it flips sign every step, a known trait of type A that leaves the body rocking by
/// ~μ_r R* F_n dt/I in angular velocity; laws with a rolling spring (type C) avoid it.
/// Without this wrapper a law has no rolling resistance and the engine measures no relative
/// spin ([`ContactForce::ROLLING`] is `false`).
///
/// ```
/// use granular_soft::law::{
///     CundallStrack, Frictional, LinearSpringDashpot, LinearVariant, RollingResistance,
///     TangentialStiffness,
/// };
/// let normal = LinearSpringDashpot::new(2000.0, 0.0, LinearVariant::Tensile)?;
/// let tangential = CundallStrack::new(TangentialStiffness::Constant(2000.0 * 2.0 / 7.0), 0.5, 0.5)?;
/// let law = RollingResistance::constant_torque(Frictional::new(normal, tangential), 0.05)?;
/// assert_eq!(law.coefficient(), 0.05);
/// assert!(RollingResistance::constant_torque(law.inner().clone(), -0.1).is_err());
/// # Ok::<(), granular_core::ParameterError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RollingResistance<L> {
    law: L,
    coefficient: f64,
}

impl<L> RollingResistance<L> {
    /// `law` with the constant directional rolling torque of coefficient μ_r ≥ 0 (type A).
    ///
    /// # Errors
    /// μ_r negative or not finite.
    pub fn constant_torque(law: L, coefficient: f64) -> Result<Self, ParameterError> {
        Ok(Self {
            law,
            coefficient: params::non_negative("rolling resistance μ_r", coefficient)?,
        })
    }

    /// The coefficient μ_r.
    #[must_use]
    pub fn coefficient(&self) -> f64 {
        self.coefficient
    }

    /// The law the torque is added to.
    #[must_use]
    pub fn inner(&self) -> &L {
        &self.law
    }
}

impl<V: Vector, L: ContactForce<V, Spinning>> ContactForce<V, Spinning> for RollingResistance<L> {
    type History = L::History;
    const TANGENTIAL: bool = L::TANGENTIAL;
    const ROLLING: bool = true;
    const NECK: bool = L::NECK;

    #[inline(always)]
    fn force(&self, c: &Kinematics<V>, h: &mut L::History, dt: f64) -> Response<V> {
        let mut response = self.law.force(c, h, dt);
        let load = response.normal.max(0.0);
        // ω_r = n × (ω × n): the relative spin without its twist about the normal (in 2D the
        // spin is normal to the plane, so this is ω itself).
        let n = c.normal;
        let rolling = n.cross(V::spin_velocity(c.relative_spin, n));
        let w2 = rolling.length_squared();
        if w2 > 0.0 && load > 0.0 {
            let size = self.coefficient * c.pair.effective_radius * load;
            response.rolling_torque = rolling * (-size / w2.sqrt());
        }
        response
    }

    fn elastic_energy(&self, overlap: f64, pair: &PairProperties, h: &L::History) -> f64 {
        self.law.elastic_energy(overlap, pair, h)
    }

    fn contact_time(&self, pair: &PairProperties, speed: f64) -> Option<f64> {
        self.law.contact_time(pair, speed)
    }

    /// The springs of the wrapped law: the constant torque has none.
    fn stiffness(&self, overlap: f64, pair: &PairProperties) -> Stiffness {
        self.law.stiffness(overlap, pair)
    }

    fn neck(&self, pair: &PairProperties) -> f64 {
        self.law.neck(pair)
    }

    #[inline]
    fn swap_bodies(h: L::History) -> L::History {
        L::swap_bodies(h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::law::{LinearSpringDashpot, LinearVariant};
    use glam::DVec3;

    #[test]
    fn torque_opposes_rolling_and_ignores_twist() {
        let normal = LinearSpringDashpot::new(100.0, 0.0, LinearVariant::Tensile).unwrap();
        let law = RollingResistance::constant_torque(normal, 0.2).unwrap();
        let mut c = Kinematics {
            normal: DVec3::Z,
            overlap: 0.01,
            rate: 0.0,
            tangential_velocity: DVec3::ZERO,
            // Rolling about y at 3, twisting about the normal at 5.
            relative_spin: DVec3::new(0.0, 3.0, 5.0),
            pair: PairProperties::wall(1.0, 0.5),
        };
        let r = <_ as ContactForce<DVec3, Spinning>>::force(&law, &c, &mut (), 0.0);
        // |M| = μ_r R* F_n = 0.2 · 0.5 · (100 · 0.01) = 0.1, along −ŷ.
        assert!((r.rolling_torque - DVec3::new(0.0, -0.1, 0.0)).length() < 1e-15);
        assert!((r.normal - 1.0).abs() < 1e-15);
        // No rolling, or no load: no torque.
        c.relative_spin = DVec3::new(0.0, 0.0, 5.0);
        let r = <_ as ContactForce<DVec3, Spinning>>::force(&law, &c, &mut (), 0.0);
        assert_eq!(r.rolling_torque, DVec3::ZERO);
        c.relative_spin = DVec3::Y;
        c.overlap = 0.0;
        let r = <_ as ContactForce<DVec3, Spinning>>::force(&law, &c, &mut (), 0.0);
        assert_eq!(r.rolling_torque, DVec3::ZERO);
    }
}

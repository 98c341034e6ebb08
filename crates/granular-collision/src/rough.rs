//! Rough spheres: a constant coefficient of tangential restitution.

use granular_core::{Restitution, Spinning, TangentialRestitution, UnitVector, Vector};

use crate::body::Body;
use crate::error::CollisionError;
use crate::law::{CollisionLaw, restitution_outcome, spinning_approach};
use crate::normal::NormalRestitution;
use crate::outcome::Outcome;

/// Rough spheres with a constant tangential restitution β ∈ [−1, 1]: g_n' = −e_n g_n,
/// g_t' = −β g_t, J = −m*(1 + e_n) g_n − m_t (1 + β) g_t.
///
/// β = −1 is perfect slip, β = 0 stick, β = +1 perfectly rough (the tangential contact
/// velocity reverses and, with e_n = 1, energy is conserved). Codes that write
/// e_t = −β have the opposite sign. Needs [`Spinning`] bodies.
///
/// ```
/// use granular_collision::{Body, CollisionLaw, RoughSpheres, contact_velocity};
/// use granular_core::{InertiaFactor, Restitution, TangentialRestitution, UnitVector, glam::DVec2};
///
/// // Perfectly rough elastic disks conserve kinetic energy and reverse g.
/// let law = RoughSpheres::new(Restitution::ELASTIC, TangentialRestitution::new(1.0)?);
/// let disk = |v, w| Body::spinning(2.0, 0.5, InertiaFactor::SOLID_DISK, v, w);
/// let (mut i, mut j) = (disk(DVec2::new(-1.0, 0.5), 3.0)?, disk(DVec2::new(0.5, 0.0), -1.0)?);
/// let n = UnitVector::new("normal", DVec2::X)?;
/// let g = contact_velocity(&i, &j, n);
/// let outcome = law.resolve(&mut i, &mut j, n)?;
/// let g_after = contact_velocity(&i, &j, n);
/// assert!((g_after - (-g)).length() < 1e-12);
/// assert!(outcome.dissipated.abs() < 1e-12);
/// # Ok::<(), granular_collision::CollisionError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RoughSpheres<R = Restitution> {
    normal: R,
    beta: TangentialRestitution,
}

impl<R: NormalRestitution> RoughSpheres<R> {
    /// Rough spheres with normal restitution `normal` and tangential restitution `beta`.
    #[must_use]
    pub const fn new(normal: R, beta: TangentialRestitution) -> Self {
        Self { normal, beta }
    }

    /// The normal restitution law.
    #[must_use]
    pub fn normal(&self) -> R {
        self.normal
    }

    /// The tangential restitution β.
    #[must_use]
    pub fn tangential(&self) -> TangentialRestitution {
        self.beta
    }
}

impl<V: Vector, R: NormalRestitution> CollisionLaw<V, Spinning> for RoughSpheres<R> {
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

    /// Elastic in the normal direction and β = ±1 (smooth or perfectly rough): the
    /// tangential relative velocity at contact keeps its magnitude.
    #[inline]
    fn conserves_energy(&self) -> bool {
        self.normal.is_elastic() && self.beta.get().abs() >= 1.0
    }
}

impl<R: NormalRestitution> RoughSpheres<R> {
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
        restitution_outcome(&approach, &slip, e, self.beta.get())
    }
}

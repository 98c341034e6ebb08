//! Stick: the tangential contact velocity vanishes after the collision.

use granular_core::{Restitution, Spinning, UnitVector, Vector};

use crate::body::Body;
use crate::error::CollisionError;
use crate::law::{CollisionLaw, restitution_outcome, spinning_approach};
use crate::normal::NormalRestitution;
use crate::outcome::Outcome;

/// Perfectly sticking (no-slip) spheres: g_n' = −e_n g_n and g_t' = 0, i.e.
/// J = −m*(1 + e_n) g_n − m_t g_t. The impulse acts at the contact point, so each body's
/// angular momentum about that point is conserved.
///
/// Needs [`Spinning`] bodies.
///
/// ```
/// use granular_collision::{Body, CollisionLaw, Stick, contact_velocity};
/// use granular_core::{InertiaFactor, Restitution, UnitVector, glam::DVec3};
///
/// // A sphere hits the floor (normal +z) obliquely without spin.
/// let law = Stick::new(Restitution::new(0.8)?);
/// let mut ball = Body::spinning(1.0, 0.1, InertiaFactor::SOLID_SPHERE, DVec3::new(1.0, 0.0, -2.0), DVec3::ZERO)?;
/// let mut floor = Body::wall(DVec3::ZERO);
/// let n = UnitVector::new("normal", DVec3::Z)?;
/// law.resolve(&mut ball, &mut floor, n)?;
/// // It leaves rolling: V_t' = V_t/(1 + q) = 5/7 m/s, no slip at the contact point.
/// assert!((ball.velocity.x - 5.0 / 7.0).abs() < 1e-12);
/// assert!((ball.velocity.z - 1.6).abs() < 1e-12);
/// assert!(contact_velocity(&ball, &floor, n).x.abs() < 1e-12);
/// # Ok::<(), granular_collision::CollisionError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Stick<R = Restitution> {
    normal: R,
}

impl<R: NormalRestitution> Stick<R> {
    /// Sticking collisions with normal restitution `normal`.
    #[must_use]
    pub const fn new(normal: R) -> Self {
        Self { normal }
    }

    /// The normal restitution law.
    #[must_use]
    pub fn normal(&self) -> R {
        self.normal
    }
}

impl<V: Vector, R: NormalRestitution> CollisionLaw<V, Spinning> for Stick<R> {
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

impl<R: NormalRestitution> Stick<R> {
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
        restitution_outcome(&approach, &slip, e(approach.speed()), 0.0)
    }
}

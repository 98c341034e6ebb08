//! Perfect slip: normal restitution only, no tangential impulse.

use granular_core::{Angular, Restitution, Spin, UnitVector, Vector};

use crate::body::Body;
use crate::error::CollisionError;
use crate::law::{CollisionLaw, approach, finite_impulse};
use crate::normal::NormalRestitution;
use crate::outcome::{Outcome, Regime};

/// Frictionless spheres: J = −m*(1 + e_n)(g·n) n, so g_n' = −e_n g_n and the tangential
/// velocities and all spins are unchanged.
///
/// Needs no angular state: it is a law for every spin model, and the cheapest one.
///
/// ```
/// use granular_collision::{Body, CollisionLaw, PerfectSlip};
/// use granular_core::{Restitution, UnitVector, glam::DVec2};
///
/// // Equal disks, head on along x, i on the right moving left.
/// let law = PerfectSlip::new(Restitution::ELASTIC);
/// let mut i = Body::spinless(1.0, 0.5, DVec2::new(-1.0, 0.3))?;
/// let mut j = Body::spinless(1.0, 0.5, DVec2::new(2.0, 0.0))?;
/// let n = UnitVector::new("normal", DVec2::X)?; // from j to i
/// let outcome = law.resolve(&mut i, &mut j, n)?;
/// // Elastic, equal masses: the normal velocities swap, the tangential ones stay.
/// assert_eq!(i.velocity, DVec2::new(2.0, 0.3));
/// assert_eq!(j.velocity, DVec2::new(-1.0, 0.0));
/// assert!(outcome.dissipated.abs() < 1e-15);
/// # Ok::<(), granular_collision::CollisionError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PerfectSlip<R = Restitution> {
    normal: R,
}

impl<R: NormalRestitution> PerfectSlip<R> {
    /// Perfect slip with normal restitution `normal`.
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

impl<V: Vector, S: Spin, R: NormalRestitution> CollisionLaw<V, S> for PerfectSlip<R> {
    #[inline]
    fn collide(
        &self,
        i: &Body<V, S>,
        j: &Body<V, S>,
        normal: UnitVector<V>,
    ) -> Result<Outcome<V, S>, CollisionError> {
        self.impact(i, j, normal, |speed| self.normal.at(speed))
    }

    #[inline]
    fn collide_with_restitution(
        &self,
        i: &Body<V, S>,
        j: &Body<V, S>,
        normal: UnitVector<V>,
        e_n: f64,
    ) -> Result<Outcome<V, S>, CollisionError> {
        self.impact(i, j, normal, |_| e_n)
    }

    #[inline]
    fn restitution(&self, approach_speed: f64) -> f64 {
        self.normal.at(approach_speed)
    }

    /// Elastic normal restitution: the tangential velocities and spins never change.
    #[inline]
    fn conserves_energy(&self) -> bool {
        self.normal.is_elastic()
    }
}

impl<R: NormalRestitution> PerfectSlip<R> {
    /// The impulse with normal restitution `e(approach speed)`.
    #[inline]
    fn impact<V: Vector, S: Spin>(
        &self,
        i: &Body<V, S>,
        j: &Body<V, S>,
        normal: UnitVector<V>,
        e: impl FnOnce(f64) -> f64,
    ) -> Result<Outcome<V, S>, CollisionError> {
        let Some(approach) = approach(i, j, normal)? else {
            return Ok(Outcome::separating());
        };
        let e = e(approach.speed());
        Ok(Outcome {
            impulse: finite_impulse(approach.n * approach.normal_impulse(e))?,
            spin_impulse: S::store_omega::<V>(V::Angular::ZERO),
            regime: Regime::Sliding,
            dissipated: approach.normal_dissipation(e),
        })
    }
}

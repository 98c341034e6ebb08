//! The normal part of a law: the coefficient of normal restitution as a function of the
//! approach speed.
//!
//! Every law of this crate is generic over it, so constant, viscoelastic and thresholded
//! restitution combine with perfect slip, stick, rough spheres and Coulomb friction alike.

use core::fmt::Debug;

use granular_core::Restitution;
use granular_core::params::non_negative;

use crate::error::CollisionError;

/// e_n as a function of the relative normal speed of approach |g·n| (≥ 0).
///
/// Implementations return a value in [0, 1] for every finite non-negative speed.
pub trait NormalRestitution: Copy + Debug + Send + Sync + 'static {
    /// The coefficient of normal restitution at approach speed `approach_speed`.
    #[must_use]
    fn at(&self, approach_speed: f64) -> f64;

    /// True if e_n = 1 at every approach speed: collisions under this law dissipate no
    /// normal energy. The default, false, is always safe (it only costs an event-driven
    /// engine its collapse detector).
    #[must_use]
    fn is_elastic(&self) -> bool {
        false
    }
}

/// A constant coefficient, whatever the speed.
///
/// ```
/// use granular_collision::NormalRestitution;
/// use granular_core::Restitution;
/// let e = Restitution::new(0.8)?;
/// assert_eq!(e.at(1e-9), 0.8);
/// assert_eq!(e.at(1e3), 0.8);
/// # Ok::<(), granular_core::ParameterError>(())
/// ```
impl NormalRestitution for Restitution {
    #[inline]
    fn at(&self, _approach_speed: f64) -> f64 {
        self.get()
    }

    #[inline]
    fn is_elastic(&self) -> bool {
        self.get() >= 1.0
    }
}

/// Elastic (e_n = 1) below an approach speed `v_min`, the inner law at and above it.
///
/// A standard remedy for inelastic collapse in event-driven simulations: slow collisions
/// (typically of particles resting on each other or on a floor) stop dissipating, so the
/// collision rate stays finite. It changes the physics only below `v_min`; choose `v_min`
/// well below the typical velocity fluctuations of the scene.
///
/// ```
/// use granular_collision::{NormalRestitution, Threshold};
/// use granular_core::Restitution;
/// let e = Threshold::new(Restitution::new(0.7)?, 1e-3)?;
/// assert_eq!(e.at(5e-4), 1.0);
/// assert_eq!(e.at(2e-3), 0.7);
/// # Ok::<(), granular_collision::CollisionError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Threshold<R> {
    inner: R,
    v_min: f64,
}

impl<R: NormalRestitution> Threshold<R> {
    /// Wraps `inner`, elastic below approach speed `v_min`.
    ///
    /// # Errors
    /// [`CollisionError::Parameter`] if `v_min` is negative or not finite.
    pub fn new(inner: R, v_min: f64) -> Result<Self, CollisionError> {
        Ok(Self {
            inner,
            v_min: non_negative("threshold speed v_min", v_min)?,
        })
    }

    /// The wrapped law.
    #[must_use]
    pub fn inner(&self) -> R {
        self.inner
    }

    /// The speed below which collisions are elastic.
    #[must_use]
    pub fn v_min(&self) -> f64 {
        self.v_min
    }
}

impl<R: NormalRestitution> NormalRestitution for Threshold<R> {
    #[inline]
    fn at(&self, approach_speed: f64) -> f64 {
        if approach_speed < self.v_min {
            1.0
        } else {
            self.inner.at(approach_speed)
        }
    }

    #[inline]
    fn is_elastic(&self) -> bool {
        self.inner.is_elastic()
    }
}

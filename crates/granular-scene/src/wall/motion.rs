//! Prescribed wall motion.

use granular_core::{ParameterError, Vector};

/// How a wall moves. The wall's offset from its rest pose at time t is `offset(t)`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub enum Motion<V: Vector> {
    /// At rest.
    Fixed,
    /// Constant velocity (a shearing wall): offset v t.
    Linear {
        /// The velocity.
        velocity: V,
    },
    /// Sinusoidal vibration (a vibrating plate): offset A sin(ωt + φ).
    Sinusoidal {
        /// Amplitude vector A (direction and size of the excursion).
        amplitude: V,
        /// Angular frequency ω = 2πf.
        angular_frequency: f64,
        /// Phase φ.
        phase: f64,
    },
}

impl<V: Vector> Motion<V> {
    /// Constant velocity.
    ///
    /// # Errors
    /// A non-finite velocity.
    pub fn linear(velocity: V) -> Result<Self, ParameterError> {
        if velocity.is_finite() {
            Ok(Self::Linear { velocity })
        } else {
            Err(ParameterError::NotFinite {
                name: "wall velocity",
                value: velocity.length(),
            })
        }
    }

    /// Vibration A sin(ωt + φ) of amplitude vector `amplitude` and frequency `frequency`
    /// (cycles per unit time).
    ///
    /// # Errors
    /// A non-finite amplitude or phase, or a frequency that is not positive.
    pub fn sinusoidal(amplitude: V, frequency: f64, phase: f64) -> Result<Self, ParameterError> {
        if !amplitude.is_finite() {
            return Err(ParameterError::NotFinite {
                name: "vibration amplitude",
                value: amplitude.length(),
            });
        }
        let frequency = granular_core::params::positive("vibration frequency", frequency)?;
        if !phase.is_finite() {
            return Err(ParameterError::NotFinite {
                name: "vibration phase",
                value: phase,
            });
        }
        Ok(Self::Sinusoidal {
            amplitude,
            angular_frequency: core::f64::consts::TAU * frequency,
            phase,
        })
    }

    /// Offset from the rest pose at time `t`.
    #[inline]
    #[must_use]
    pub fn offset(&self, t: f64) -> V {
        match *self {
            Self::Fixed => V::ZERO,
            Self::Linear { velocity } => velocity * t,
            Self::Sinusoidal {
                amplitude,
                angular_frequency,
                phase,
            } => amplitude * (angular_frequency * t + phase).sin(),
        }
    }

    /// Velocity at time `t`.
    #[inline]
    #[must_use]
    pub fn velocity(&self, t: f64) -> V {
        match *self {
            Self::Fixed => V::ZERO,
            Self::Linear { velocity } => velocity,
            Self::Sinusoidal {
                amplitude,
                angular_frequency,
                phase,
            } => amplitude * (angular_frequency * (angular_frequency * t + phase).cos()),
        }
    }

    /// Acceleration at time `t`.
    #[inline]
    #[must_use]
    pub fn acceleration(&self, t: f64) -> V {
        match *self {
            Self::Fixed | Self::Linear { .. } => V::ZERO,
            Self::Sinusoidal {
                amplitude,
                angular_frequency,
                phase,
            } => {
                amplitude
                    * (-angular_frequency
                        * angular_frequency
                        * (angular_frequency * t + phase).sin())
            }
        }
    }

    /// Largest wall speed along `direction` (unit) at any time.
    #[inline]
    #[must_use]
    pub fn max_speed_along(&self, direction: V) -> f64 {
        match *self {
            Self::Fixed => 0.0,
            Self::Linear { velocity } => velocity.dot(direction).abs(),
            Self::Sinusoidal {
                amplitude,
                angular_frequency,
                ..
            } => amplitude.dot(direction).abs() * angular_frequency,
        }
    }

    /// Largest wall speed at any time.
    #[inline]
    #[must_use]
    pub fn max_speed(&self) -> f64 {
        match *self {
            Self::Fixed => 0.0,
            Self::Linear { velocity } => velocity.length(),
            Self::Sinusoidal {
                amplitude,
                angular_frequency,
                ..
            } => amplitude.length() * angular_frequency,
        }
    }

    /// True if the wall moves along a straight line at constant speed (or not at all), so the
    /// relative motion of a particle in free flight is a polynomial.
    #[inline]
    #[must_use]
    pub fn is_uniform(&self) -> bool {
        !matches!(self, Self::Sinusoidal { .. })
    }
}

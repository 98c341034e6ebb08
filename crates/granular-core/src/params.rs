//! Validated physical parameters.
//!
//! Each type can only hold a value that makes physical sense, so a law or engine built from
//! them never meets a restitution of 1.3 or a negative radius. Constructors return a
//! [`ParameterError`] naming the bad value.

use crate::error::ParameterError;
use crate::vector::Vector;

fn finite(name: &'static str, value: f64) -> Result<f64, ParameterError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ParameterError::NotFinite { name, value })
    }
}

/// Checks that `value` is finite and strictly positive.
///
/// # Errors
/// [`ParameterError::NotFinite`] or [`ParameterError::NotPositive`], naming `name`.
pub fn positive(name: &'static str, value: f64) -> Result<f64, ParameterError> {
    let value = finite(name, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(ParameterError::NotPositive { name, value })
    }
}

/// Checks that `value` is finite and not negative.
///
/// # Errors
/// [`ParameterError::NotFinite`] or [`ParameterError::Negative`], naming `name`.
pub fn non_negative(name: &'static str, value: f64) -> Result<f64, ParameterError> {
    let value = finite(name, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(ParameterError::Negative { name, value })
    }
}

/// Checks that `value` is finite and lies in the closed interval `[lo, hi]`.
///
/// # Errors
/// [`ParameterError::NotFinite`] or [`ParameterError::OutOfRange`], naming `name`.
pub fn in_range(
    name: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    range: &'static str,
) -> Result<f64, ParameterError> {
    let value = finite(name, value)?;
    if (lo..=hi).contains(&value) {
        Ok(value)
    } else {
        Err(ParameterError::OutOfRange { name, value, range })
    }
}

macro_rules! scalar_param {
    ($(#[$doc:meta])* $name:ident, $label:literal, |$v:ident| $check:expr) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, PartialOrd)]
        #[cfg_attr(
            feature = "serde",
            derive(serde::Serialize, serde::Deserialize),
            serde(try_from = "f64", into = "f64")
        )]
        pub struct $name(f64);

        impl $name {
            /// Validates and wraps the value.
            ///
            /// # Errors
            /// A [`ParameterError`] naming the value when it is out of range or not finite.
            pub fn new(value: f64) -> Result<Self, ParameterError> {
                let $v = value;
                $check.map(Self)
            }

            /// The wrapped value.
            #[inline]
            #[must_use]
            pub const fn get(self) -> f64 {
                self.0
            }
        }

        impl TryFrom<f64> for $name {
            type Error = ParameterError;
            fn try_from(value: f64) -> Result<Self, ParameterError> {
                Self::new(value)
            }
        }

        impl From<$name> for f64 {
            fn from(p: $name) -> f64 {
                p.0
            }
        }

        impl core::fmt::Display for $name {
            fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                write!(f, "{} = {}", $label, self.0)
            }
        }
    };
}

scalar_param!(
    /// Normal coefficient of restitution e_n ∈ [0, 1]: the ratio of separating to approaching
    /// normal speed. e = 1 is elastic, e = 0 perfectly plastic.
    Restitution,
    "restitution",
    |v| in_range("restitution", v, 0.0, 1.0, "[0, 1]")
);

impl Restitution {
    /// An elastic collision, e = 1.
    pub const ELASTIC: Self = Self(1.0);
}

scalar_param!(
    /// Tangential coefficient of restitution β ∈ [−1, 1]: g_t' = −β g_t. β = −1 is perfect
    /// slip, β = 0 stick (tangential contact velocity vanishes), β = +1 perfectly rough.
    TangentialRestitution,
    "tangential restitution",
    |v| in_range("tangential restitution", v, -1.0, 1.0, "[-1, 1]")
);

scalar_param!(
    /// Coulomb friction coefficient μ ≥ 0.
    Friction,
    "friction",
    |v| non_negative("friction", v)
);

scalar_param!(
    /// A strictly positive, finite quantity (length, mass, density, modulus, time step).
    Positive,
    "value",
    |v| positive("value", v)
);

scalar_param!(
    /// Poisson's ratio ν ∈ (−1, 0.5]: the range where the bulk and shear moduli are positive.
    PoissonRatio,
    "Poisson ratio",
    |v| {
        let v = finite("Poisson ratio", v)?;
        if v > -1.0 && v <= 0.5 {
            Ok(v)
        } else {
            Err(ParameterError::OutOfRange {
                name: "Poisson ratio",
                value: v,
                range: "(-1, 0.5]",
            })
        }
    }
);

scalar_param!(
    /// Moment of inertia factor q = I/(m a²) ∈ (0, 1]: 1/2 for a solid disk, 2/5 for a solid
    /// sphere, 2/3 for a thin spherical shell, 1 for a thin ring.
    InertiaFactor,
    "inertia factor",
    |v| {
        let v = finite("inertia factor", v)?;
        if v > 0.0 && v <= 1.0 {
            Ok(v)
        } else {
            Err(ParameterError::OutOfRange {
                name: "inertia factor",
                value: v,
                range: "(0, 1]",
            })
        }
    }
);

impl InertiaFactor {
    /// Solid disk, q = 1/2.
    pub const SOLID_DISK: Self = Self(0.5);
    /// Solid sphere, q = 2/5.
    pub const SOLID_SPHERE: Self = Self(0.4);
    /// Thin spherical shell, q = 2/3.
    pub const SPHERICAL_SHELL: Self = Self(2.0 / 3.0);

    /// The solid body of dimension `V::DIM`: a disk in 2D, a sphere in 3D.
    #[must_use]
    pub fn solid<V: Vector>() -> Self {
        if V::DIM == 2 {
            Self::SOLID_DISK
        } else {
            Self::SOLID_SPHERE
        }
    }
}

/// Relative tolerance on the length of a [`UnitVector`].
pub const UNIT_TOLERANCE: f64 = 1e-9;

/// A unit vector, e.g. a contact normal.
///
/// Deserialising validates the vector as [`UnitVector::new`] does.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize), serde(transparent))]
pub struct UnitVector<V>(V);

#[cfg(feature = "serde")]
impl<'de, V: Vector> serde::Deserialize<'de> for UnitVector<V> {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let v = V::deserialize(deserializer)?;
        Self::new("unit vector", v).map_err(serde::de::Error::custom)
    }
}

impl<V: Vector> UnitVector<V> {
    /// Accepts `v` if it is finite and its length is 1 within [`UNIT_TOLERANCE`]; it is then
    /// renormalised so that roundoff does not accumulate.
    ///
    /// # Errors
    /// [`ParameterError::NotFinite`] or [`ParameterError::NotUnit`] naming `name`.
    pub fn new(name: &'static str, v: V) -> Result<Self, ParameterError> {
        if !v.is_finite() {
            return Err(ParameterError::NotFinite {
                name,
                value: v.length(),
            });
        }
        let length = v.length();
        if (length - 1.0).abs() > UNIT_TOLERANCE {
            return Err(ParameterError::NotUnit { name, length });
        }
        Ok(Self(v / length))
    }

    /// Normalises any finite non-zero vector.
    ///
    /// # Errors
    /// [`ParameterError::NotFinite`] or [`ParameterError::NotUnit`] (length 0) naming `name`.
    pub fn normalize(name: &'static str, v: V) -> Result<Self, ParameterError> {
        if !v.is_finite() {
            return Err(ParameterError::NotFinite {
                name,
                value: v.length(),
            });
        }
        v.try_normalize()
            .map(Self)
            .ok_or(ParameterError::NotUnit { name, length: 0.0 })
    }

    /// Wraps a vector the caller knows to be of unit length (e.g. from a geometric
    /// construction). Debug builds check it.
    #[inline]
    #[must_use]
    pub fn new_unchecked(v: V) -> Self {
        debug_assert!((v.length() - 1.0).abs() < 1e-6, "not a unit vector: {v:?}");
        Self(v)
    }

    /// The vector.
    #[inline]
    #[must_use]
    pub fn get(self) -> V {
        self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    #[test]
    fn restitution_bounds() {
        assert!(Restitution::new(0.0).is_ok());
        assert!(Restitution::new(1.0).is_ok());
        assert!(matches!(
            Restitution::new(1.2),
            Err(ParameterError::OutOfRange { value, .. }) if value.to_bits() == 1.2f64.to_bits()
        ));
        assert!(matches!(
            Restitution::new(f64::NAN),
            Err(ParameterError::NotFinite { .. })
        ));
        let msg = Restitution::new(-0.5).unwrap_err().to_string();
        assert!(msg.contains("restitution") && msg.contains("-0.5"), "{msg}");
    }

    #[test]
    fn other_bounds() {
        assert!(TangentialRestitution::new(-1.0).is_ok());
        assert!(TangentialRestitution::new(1.01).is_err());
        assert!(Friction::new(-0.1).is_err());
        assert!(Friction::new(f64::INFINITY).is_err());
        assert!(Positive::new(0.0).is_err());
        assert!(PoissonRatio::new(0.5).is_ok());
        assert!(PoissonRatio::new(-1.0).is_err());
        assert!(InertiaFactor::new(0.0).is_err());
        assert!(
            positive("radius", -1.0)
                .unwrap_err()
                .to_string()
                .contains("radius")
        );
    }

    #[test]
    fn unit_vectors() {
        assert!(UnitVector::new("normal", DVec2::new(0.6, 0.8)).is_ok());
        assert!(matches!(
            UnitVector::new("normal", DVec2::new(1.0, 1.0)),
            Err(ParameterError::NotUnit { .. })
        ));
        assert!(UnitVector::normalize("normal", DVec2::ZERO).is_err());
        assert!(UnitVector::normalize("normal", DVec2::new(f64::NAN, 0.0)).is_err());
        let n = UnitVector::normalize("normal", DVec2::new(3.0, 4.0)).unwrap();
        assert!((n.get().length() - 1.0).abs() < 1e-15);
    }
}

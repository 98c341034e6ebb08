//! Angular quantities: a scalar in 2D (rotation about the out-of-plane axis), a `DVec3` in 3D.

use core::fmt::Debug;
use core::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

use glam::DVec3;

/// An angular velocity, angular momentum or torque.
///
/// In 2D rotation is about the out-of-plane axis and the angular quantity is the scalar
/// z-component; in 3D it is a vector. Inertia is isotropic for disks and spheres, so an
/// angular quantity is only ever scaled by a scalar.
pub trait Angular:
    Copy
    + Debug
    + Default
    + PartialEq
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Neg<Output = Self>
    + Mul<f64, Output = Self>
    + AddAssign
    + SubAssign
    + crate::Serial
    + private::Sealed
{
    /// The zero angular quantity.
    const ZERO: Self;

    /// Scalar product (the 2D case is the product of the z-components).
    #[must_use]
    fn dot(self, other: Self) -> f64;

    /// Squared magnitude.
    #[inline]
    #[must_use]
    fn length_squared(self) -> f64 {
        self.dot(self)
    }

    /// Magnitude.
    #[inline]
    #[must_use]
    fn length(self) -> f64 {
        self.length_squared().sqrt()
    }

    /// True if every component is finite.
    #[must_use]
    fn is_finite(self) -> bool;

    /// Components as a slice-like array: 1 in 2D, 3 in 3D (for output).
    #[must_use]
    fn components(self) -> [f64; 3];
}

impl Angular for f64 {
    const ZERO: Self = 0.0;

    #[inline]
    fn dot(self, other: Self) -> f64 {
        self * other
    }

    #[inline]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }

    #[inline]
    fn components(self) -> [f64; 3] {
        [0.0, 0.0, self]
    }
}

impl Angular for DVec3 {
    const ZERO: Self = DVec3::ZERO;

    #[inline]
    fn dot(self, other: Self) -> f64 {
        DVec3::dot(self, other)
    }

    #[inline]
    fn is_finite(self) -> bool {
        DVec3::is_finite(self)
    }

    #[inline]
    fn components(self) -> [f64; 3] {
        self.to_array()
    }
}

mod private {
    pub trait Sealed {}
    impl Sealed for f64 {}
    impl Sealed for glam::DVec3 {}
}

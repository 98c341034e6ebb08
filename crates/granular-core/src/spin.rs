//! Whether bodies carry angular state, decided at compile time.
//!
//! A perfect-slip scene stores and integrates no angular velocity: [`Spinless`] makes the
//! angular columns zero-sized. Laws that need rotation (stick, Coulomb friction) are only
//! implemented for [`Spinning`], so the compiler rejects a frictional law on a spinless scene.

use core::fmt::Debug;

use crate::vector::Vector;

/// The spin model of a body or a scene: [`Spinless`] or [`Spinning`].
pub trait Spin: Copy + Debug + Default + Send + Sync + 'static + private::Sealed {
    /// Whether bodies rotate.
    const ROTATES: bool;
    /// Stored angular velocity: `()` without spin, `V::Angular` with it.
    type Omega<V: Vector>: Copy
        + Debug
        + Default
        + PartialEq
        + Send
        + Sync
        + 'static
        + crate::Serial;
    /// Stored inverse moment of inertia: `()` without spin, `f64` with it.
    type InvInertia: Copy + Debug + Default + PartialEq + Send + Sync + 'static + crate::Serial;

    /// The angular velocity (zero without spin).
    #[must_use]
    fn omega<V: Vector>(stored: Self::Omega<V>) -> V::Angular;
    /// Stores an angular velocity (dropped without spin).
    #[must_use]
    fn store_omega<V: Vector>(omega: V::Angular) -> Self::Omega<V>;
    /// The inverse moment of inertia (zero without spin: the body cannot be spun up).
    #[must_use]
    fn inv_inertia(stored: Self::InvInertia) -> f64;
    /// Stores an inverse moment of inertia (dropped without spin).
    #[must_use]
    fn store_inv_inertia(inv_inertia: f64) -> Self::InvInertia;
}

/// Bodies without angular state: translation only.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Spinless;

/// Bodies with angular velocity and (isotropic) moment of inertia.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Spinning;

impl Spin for Spinless {
    const ROTATES: bool = false;
    type Omega<V: Vector> = ();
    type InvInertia = ();

    #[inline]
    fn omega<V: Vector>((): ()) -> V::Angular {
        V::Angular::default()
    }
    #[inline]
    fn store_omega<V: Vector>(_: V::Angular) {}
    #[inline]
    fn inv_inertia((): ()) -> f64 {
        0.0
    }
    #[inline]
    fn store_inv_inertia(_: f64) {}
}

impl Spin for Spinning {
    const ROTATES: bool = true;
    type Omega<V: Vector> = V::Angular;
    type InvInertia = f64;

    #[inline]
    fn omega<V: Vector>(stored: V::Angular) -> V::Angular {
        stored
    }
    #[inline]
    fn store_omega<V: Vector>(omega: V::Angular) -> V::Angular {
        omega
    }
    #[inline]
    fn inv_inertia(stored: f64) -> f64 {
        stored
    }
    #[inline]
    fn store_inv_inertia(inv_inertia: f64) -> f64 {
        inv_inertia
    }
}

mod private {
    pub trait Sealed {}
    impl Sealed for super::Spinless {}
    impl Sealed for super::Spinning {}
}

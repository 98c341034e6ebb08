//! The `Vector` trait: one small seam over `glam::DVec2` and `glam::DVec3`.
//!
//! All generic code in the workspace is generic over `V: Vector` and monomorphises, so the
//! dimension is never a runtime branch. Every method is a one-line forward to glam or a
//! short formula; nothing here allocates.

use core::fmt::Debug;
use core::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

use glam::{DVec2, DVec3, IVec2, IVec3};
use rand::{Rng, RngExt};

use crate::angular::Angular;
use crate::lattice::Lattice;
use crate::rng::standard_normal_pair;

/// A position, velocity or force in 2D or 3D, in `f64`.
///
/// Sealed: implemented for [`DVec2`] and [`DVec3`] only.
///
/// ```
/// use granular_core::Vector;
/// use glam::DVec3;
///
/// let n = DVec3::X;
/// let omega = DVec3::Z;
/// // ω × r for r = n: a spin about z moves a point on the x axis along +y.
/// assert_eq!(<DVec3 as Vector>::spin_velocity(omega, n), DVec3::Y);
/// assert_eq!(<DVec3 as Vector>::DIM, 3);
/// ```
pub trait Vector:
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
    + Div<f64, Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign<f64>
    + crate::Serial
    + private::Sealed
{
    /// Number of spatial dimensions.
    const DIM: usize;
    /// The zero vector.
    const ZERO: Self;
    /// Angular velocity type: `f64` in 2D, `DVec3` in 3D.
    type Angular: Angular;
    /// Integer lattice vector (`IVec2` / `IVec3`, `i32` per axis: ±2.1·10⁹ sites, far beyond
    /// the ~5·10⁴-site radius of a 10⁸-particle 2D cluster).
    type Lattice: Lattice;

    /// Vector with every component equal to `value`.
    #[must_use]
    fn splat(value: f64) -> Self;
    /// Builds a vector from its components, `f(axis)` for axis in `0..DIM`.
    #[must_use]
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self;
    /// Component along `axis` (`axis < DIM`).
    #[must_use]
    fn get(self, axis: usize) -> f64;
    /// Sets the component along `axis` (`axis < DIM`).
    fn set(&mut self, axis: usize, value: f64);
    /// Unit vector along `axis` (`axis < DIM`).
    #[must_use]
    fn unit(axis: usize) -> Self {
        Self::from_fn(|a| if a == axis { 1.0 } else { 0.0 })
    }

    /// Scalar product.
    #[must_use]
    fn dot(self, other: Self) -> f64;
    /// Squared Euclidean length.
    #[must_use]
    fn length_squared(self) -> f64;
    /// Euclidean length.
    #[inline]
    #[must_use]
    fn length(self) -> f64 {
        self.length_squared().sqrt()
    }
    /// Unit vector along `self`, or `None` if its length is zero or not finite.
    #[must_use]
    fn try_normalize(self) -> Option<Self>;
    /// Component-wise minimum.
    #[must_use]
    fn min(self, other: Self) -> Self;
    /// Component-wise maximum.
    #[must_use]
    fn max(self, other: Self) -> Self;
    /// Component-wise absolute value.
    #[must_use]
    fn abs(self) -> Self;
    /// Largest component.
    #[must_use]
    fn max_element(self) -> f64;
    /// Smallest component.
    #[must_use]
    fn min_element(self) -> f64;
    /// True if every component is finite.
    #[must_use]
    fn is_finite(self) -> bool;

    /// Cross product `self × other`; in 2D the scalar z-component.
    #[must_use]
    fn cross(self, other: Self) -> Self::Angular;
    /// Velocity `ω × r` of a point at offset `r` on a body spinning with `omega`.
    #[must_use]
    fn spin_velocity(omega: Self::Angular, r: Self) -> Self;

    /// Components padded to three (z = 0 in 2D), for output.
    #[must_use]
    fn to_array3(self) -> [f64; 3];
    /// Lattice site containing the point: component-wise floor. Values beyond the `i32`
    /// range saturate; callers that can meet such values check the range first.
    #[must_use]
    fn floor_to_lattice(self) -> Self::Lattice;
    /// Point at the lattice site.
    #[must_use]
    fn from_lattice(site: Self::Lattice) -> Self;

    /// Uniformly distributed unit vector.
    #[must_use]
    fn random_unit<R: Rng + ?Sized>(rng: &mut R) -> Self;
    /// Uniformly distributed point in the unit ball.
    #[must_use]
    fn random_in_ball<R: Rng + ?Sized>(rng: &mut R) -> Self {
        let r = rng.random::<f64>().powf(1.0 / Self::DIM as f64);
        Self::random_unit(rng) * r
    }
    /// Vector of independent standard normal components (Box–Muller).
    #[must_use]
    fn gaussian<R: Rng + ?Sized>(rng: &mut R) -> Self;
}

impl Vector for DVec2 {
    const DIM: usize = 2;
    const ZERO: Self = DVec2::ZERO;
    type Angular = f64;
    type Lattice = IVec2;

    #[inline]
    fn splat(value: f64) -> Self {
        DVec2::splat(value)
    }
    #[inline]
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        DVec2::new(f(0), f(1))
    }
    #[inline]
    fn get(self, axis: usize) -> f64 {
        self[axis]
    }
    #[inline]
    fn set(&mut self, axis: usize, value: f64) {
        self[axis] = value;
    }
    #[inline]
    fn dot(self, other: Self) -> f64 {
        DVec2::dot(self, other)
    }
    #[inline]
    fn length_squared(self) -> f64 {
        DVec2::length_squared(self)
    }
    #[inline]
    fn try_normalize(self) -> Option<Self> {
        DVec2::try_normalize(self)
    }
    #[inline]
    fn min(self, other: Self) -> Self {
        DVec2::min(self, other)
    }
    #[inline]
    fn max(self, other: Self) -> Self {
        DVec2::max(self, other)
    }
    #[inline]
    fn abs(self) -> Self {
        DVec2::abs(self)
    }
    #[inline]
    fn max_element(self) -> f64 {
        DVec2::max_element(self)
    }
    #[inline]
    fn min_element(self) -> f64 {
        DVec2::min_element(self)
    }
    #[inline]
    fn is_finite(self) -> bool {
        DVec2::is_finite(self)
    }
    #[inline]
    fn cross(self, other: Self) -> f64 {
        self.perp_dot(other)
    }
    #[inline]
    fn spin_velocity(omega: f64, r: Self) -> Self {
        DVec2::new(-omega * r.y, omega * r.x)
    }
    #[inline]
    fn to_array3(self) -> [f64; 3] {
        [self.x, self.y, 0.0]
    }
    #[inline]
    fn floor_to_lattice(self) -> IVec2 {
        self.floor().as_ivec2()
    }
    #[inline]
    fn from_lattice(site: IVec2) -> Self {
        site.as_dvec2()
    }
    #[inline]
    fn random_unit<R: Rng + ?Sized>(rng: &mut R) -> Self {
        let phi = core::f64::consts::TAU * rng.random::<f64>();
        let (s, c) = phi.sin_cos();
        DVec2::new(c, s)
    }
    #[inline]
    fn gaussian<R: Rng + ?Sized>(rng: &mut R) -> Self {
        let (a, b) = standard_normal_pair(rng);
        DVec2::new(a, b)
    }
}

impl Vector for DVec3 {
    const DIM: usize = 3;
    const ZERO: Self = DVec3::ZERO;
    type Angular = DVec3;
    type Lattice = IVec3;

    #[inline]
    fn splat(value: f64) -> Self {
        DVec3::splat(value)
    }
    #[inline]
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        DVec3::new(f(0), f(1), f(2))
    }
    #[inline]
    fn get(self, axis: usize) -> f64 {
        self[axis]
    }
    #[inline]
    fn set(&mut self, axis: usize, value: f64) {
        self[axis] = value;
    }
    #[inline]
    fn dot(self, other: Self) -> f64 {
        DVec3::dot(self, other)
    }
    #[inline]
    fn length_squared(self) -> f64 {
        DVec3::length_squared(self)
    }
    #[inline]
    fn try_normalize(self) -> Option<Self> {
        DVec3::try_normalize(self)
    }
    #[inline]
    fn min(self, other: Self) -> Self {
        DVec3::min(self, other)
    }
    #[inline]
    fn max(self, other: Self) -> Self {
        DVec3::max(self, other)
    }
    #[inline]
    fn abs(self) -> Self {
        DVec3::abs(self)
    }
    #[inline]
    fn max_element(self) -> f64 {
        DVec3::max_element(self)
    }
    #[inline]
    fn min_element(self) -> f64 {
        DVec3::min_element(self)
    }
    #[inline]
    fn is_finite(self) -> bool {
        DVec3::is_finite(self)
    }
    #[inline]
    fn cross(self, other: Self) -> DVec3 {
        DVec3::cross(self, other)
    }
    #[inline]
    fn spin_velocity(omega: DVec3, r: Self) -> Self {
        omega.cross(r)
    }
    #[inline]
    fn to_array3(self) -> [f64; 3] {
        self.to_array()
    }
    #[inline]
    fn floor_to_lattice(self) -> IVec3 {
        self.floor().as_ivec3()
    }
    #[inline]
    fn from_lattice(site: IVec3) -> Self {
        site.as_dvec3()
    }
    #[inline]
    fn random_unit<R: Rng + ?Sized>(rng: &mut R) -> Self {
        // Archimedes: z is uniform on [-1, 1] for a uniform point on the sphere.
        let z = 2.0 * rng.random::<f64>() - 1.0;
        let phi = core::f64::consts::TAU * rng.random::<f64>();
        let rho = (1.0 - z * z).max(0.0).sqrt();
        let (s, c) = phi.sin_cos();
        DVec3::new(rho * c, rho * s, z)
    }
    #[inline]
    fn gaussian<R: Rng + ?Sized>(rng: &mut R) -> Self {
        let (a, b) = standard_normal_pair(rng);
        let (c, _) = standard_normal_pair(rng);
        DVec3::new(a, b, c)
    }
}

mod private {
    pub trait Sealed {}
    impl Sealed for glam::DVec2 {}
    impl Sealed for glam::DVec3 {}
}

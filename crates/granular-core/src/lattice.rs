//! Integer lattice vectors for lattice walks and box indices.

use core::fmt::Debug;
use core::hash::Hash;
use core::ops::{Add, Sub};

use glam::{IVec2, IVec3};

/// An integer lattice vector, `IVec2` or `IVec3`.
pub trait Lattice:
    Copy
    + Debug
    + Default
    + Eq
    + Hash
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + crate::Serial
    + private::Sealed
{
    /// Number of dimensions.
    const DIM: usize;
    /// The origin.
    const ZERO: Self;
    /// Component along `axis`.
    #[must_use]
    fn get(self, axis: usize) -> i32;
    /// Builds a site from its components.
    #[must_use]
    fn from_fn(f: impl FnMut(usize) -> i32) -> Self;
    /// The `2·DIM` nearest-neighbour steps (±1 along each axis).
    #[must_use]
    fn neighbour_steps() -> &'static [Self];
    /// Squared Euclidean norm, in `i64` so that it cannot overflow.
    #[inline]
    #[must_use]
    fn norm_squared(self) -> i64 {
        (0..Self::DIM).map(|a| i64::from(self.get(a)).pow(2)).sum()
    }
}

const STEPS2: [IVec2; 4] = [IVec2::X, IVec2::NEG_X, IVec2::Y, IVec2::NEG_Y];
const STEPS3: [IVec3; 6] = [
    IVec3::X,
    IVec3::NEG_X,
    IVec3::Y,
    IVec3::NEG_Y,
    IVec3::Z,
    IVec3::NEG_Z,
];

impl Lattice for IVec2 {
    const DIM: usize = 2;
    const ZERO: Self = IVec2::ZERO;
    #[inline]
    fn get(self, axis: usize) -> i32 {
        self[axis]
    }
    #[inline]
    fn from_fn(mut f: impl FnMut(usize) -> i32) -> Self {
        IVec2::new(f(0), f(1))
    }
    #[inline]
    fn neighbour_steps() -> &'static [Self] {
        &STEPS2
    }
}

impl Lattice for IVec3 {
    const DIM: usize = 3;
    const ZERO: Self = IVec3::ZERO;
    #[inline]
    fn get(self, axis: usize) -> i32 {
        self[axis]
    }
    #[inline]
    fn from_fn(mut f: impl FnMut(usize) -> i32) -> Self {
        IVec3::new(f(0), f(1), f(2))
    }
    #[inline]
    fn neighbour_steps() -> &'static [Self] {
        &STEPS3
    }
}

mod private {
    pub trait Sealed {}
    impl Sealed for glam::IVec2 {}
    impl Sealed for glam::IVec3 {}
}

//! [`Serial`]: the serde bound that the `serde` feature puts on the sealed types.

/// With the `serde` feature, `Serialize + DeserializeOwned`; without it, no bound.
///
/// The sealed vocabulary ([`Vector`](crate::Vector), [`Angular`](crate::Angular),
/// [`Lattice`](crate::Lattice) and the columns of [`Spin`](crate::Spin)) requires it, so
/// that generic scenes and engines serialise whatever their dimension and spin.
#[cfg(feature = "serde")]
pub trait Serial: serde::Serialize + serde::de::DeserializeOwned {}

#[cfg(feature = "serde")]
impl<T: serde::Serialize + serde::de::DeserializeOwned> Serial for T {}

/// With the `serde` feature, `Serialize + DeserializeOwned`; without it, no bound.
///
/// The sealed vocabulary ([`Vector`](crate::Vector), [`Angular`](crate::Angular),
/// [`Lattice`](crate::Lattice) and the columns of [`Spin`](crate::Spin)) requires it, so
/// that generic scenes and engines serialise whatever their dimension and spin.
#[cfg(not(feature = "serde"))]
pub trait Serial {}

#[cfg(not(feature = "serde"))]
impl<T: ?Sized> Serial for T {}

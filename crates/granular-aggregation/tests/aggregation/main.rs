//! The integration tests of granular-aggregation, one binary: each module is named after the
//! physics or the property it checks.

mod bad_input;
mod common;
mod contact_geometry;
mod determinism;
mod exact_return;
mod fractal_dimension;
mod growth_variants;
mod harmonic_measure;
mod isotropy;
mod lune_exit;
#[cfg(feature = "serde")]
mod resumable_growth;
mod substrate_memory;

//! The integration tests of granular-core, one binary: each module is named after the
//! physics or the property it checks.

mod vector_against_glam;

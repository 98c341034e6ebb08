//! The integration tests of granular-collision, one binary: each module is named after the
//! physics or the property it checks.

mod bad_input;
mod common;
mod head_on_collisions;
mod impulse_conservation_laws;
mod oblique_wall_impact;
mod viscoelastic_restitution;

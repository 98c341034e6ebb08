//! The integration tests of granular-scene, one binary: each module is named after the
//! physics or the property it checks.

mod bad_scene_input;
mod formats;
mod generators;
mod io_round_trip;
mod observables;
mod walls;

//! The integration tests of granular-events, one binary: each module is named after the
//! physics or the property it checks.

mod bad_input;
mod bouncing_ball_collapse;
mod calendars_and_gravity_gas;
mod common;
mod elastic_gas_observables;
mod haff_cooling;
mod hard_sphere_pressure;
mod mcnamara_young_collapse;
mod newtons_cradle;
mod resting_bed;
mod sampling_at_user_times;
mod sheared_reference;
mod spatial_renumbering;
mod species_laws;
mod uniform_shear;
mod walls_and_gravity;

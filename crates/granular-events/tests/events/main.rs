//! The integration tests of granular-events, one binary: each module is named after the
//! physics or the property it checks.

mod bad_input;
mod bouncing_ball_collapse;
mod box_faces_and_resting;
mod calendars_and_gravity_gas;
mod common;
mod contacts_without_approach;
mod differential;
mod elastic_gas_observables;
mod energy_under_gravity;
mod errors_halt_the_engine;
mod haff_cooling;
mod hard_sphere_pressure;
mod immovable_bodies;
mod index_arguments;
mod mcnamara_young_collapse;
mod newtons_cradle;
mod parry_contact_time;
mod periodic_images;
mod reference;
mod remedies_keep_friction;
mod resting_bed;
mod restitution_of_speed;
mod sampling_at_user_times;
mod sheared_reference;
mod spatial_renumbering;
mod species_laws;
mod step_limits;
mod uniform_shear;
mod viscoelastic_cooling;
mod walls_and_gravity;

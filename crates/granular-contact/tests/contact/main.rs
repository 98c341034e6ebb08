//! The integration tests of granular-contact, one binary: each module is named after the
//! physics or the property it checks.

mod bad_input;
mod bouncing_ball;
mod box_corner;
#[cfg(feature = "serde")]
mod checkpoint_restart;
mod cohesion;
mod detection;
mod failed_steps;
#[cfg(feature = "fclib")]
mod fclib_files;
mod graph_properties;
mod hard_packings;
mod incline;
mod local_problem;
mod materials;
mod newtons_cradle;
mod periodic_collision;
mod reference;
mod resting_column;
mod rolling_resistance;
mod settling_pile;
mod single_impact;
mod solvers;
mod vibrated_plate;

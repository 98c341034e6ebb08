//! The integration tests of granular-soft, one binary: each module is named after the
//! physics or the property it checks.

mod bad_input;
mod binary_mixture;
#[cfg(feature = "serde")]
mod checkpoint_restart;
mod chung_ooi;
mod cohesion_pull_off;
mod collision_invariants;
mod confined_stress;
mod contact_stress;
mod differential;
mod energy_conservation;
mod extreme_overlap;
mod failed_steps;
mod incline_friction;
mod insertion;
mod integrator_order;
mod jkr_pull_off;
mod linear_restitution;
mod monodisperse;
mod moving_wall;
mod neighbour_search;
mod non_finite_forces;
mod parry_walls;
mod reference;
mod resting_column;
mod rolling_materials;
mod rolling_resistance;
mod rotating_drum;
mod servo_piston;
mod spatial_order;
mod split_run;
mod step_limits;
mod turning_contact;
mod viscoelastic_restitution;
mod wall_loads;

//! The integration tests of granular-fractal, one binary: each module is named after the
//! physics or the property it checks.

mod box_counts_and_fit_ranges;
mod dla_cluster;
mod exact_fractal_dimensions;
mod frozen_core_sandbox;
mod multifractal_spectra;
mod point_set_files;
mod rigid_motion_invariance;

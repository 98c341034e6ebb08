//! 2D Couette shear of frictional soft disks: Lees–Edwards or rough walls.
//!
//! ```text
//! cargo run --release --example shear_cell -- [--boundary lees-edwards|walls] [--law linear|hertz]
//!     [--packing 0.7] [--shear-rate 1] [--restitution 0.8] [--friction 0.5]
//!     [--particles 1000] [--t-end 40] [--transient 10] [--contact-time 0.005] [--bins 16]
//!     [--bagnold true|false] [--seed 1] [--out DIR]
//! ```
//!
//! Prints the velocity profile's slope against the imposed rate, the granular temperature,
//! the shear stress and pressure from the contact virial plus the kinetic part, the effective
//! friction, and the stress ratio of a second run at twice the rate against Bagnold's 4;
//! writes `shear_cell_profile.svg`/`.csv`, `shear_cell_stress.svg`/`.csv` and
//! `shear_cell_snapshot.svg`. See docs/scenes/shear_cell.md.

use granular_examples::scenes::{
    example_main,
    shear_cell::{Options, run},
};

fn main() {
    example_main(
        "shear_cell",
        "2D Couette shear of frictional soft disks: Lees–Edwards or rough walls.",
        Options::validate,
        run,
    );
}

//! A vibro-fluidised bed of inelastic disks on a sinusoidally vibrating plate, event by
//! event: density and granular temperature against height, the barometric decay of the
//! dilute top and the hydrostatic balance.
//!
//! ```text
//! cargo run --release --example vibrated_bed -- [--particles N] [--width W] [--restitution E] [--wall-restitution E]
//!     [--amplitude A] [--frequency F] [--t-end T] [--transient T0] [--tc-duration TC] [--side-walls]
//!     [--seed S] [--out DIR]
//! ```
//!
//! Writes `profiles.svg` (n(z) with the barometric fit, T(z), T_x(z), T_z(z)),
//! `profiles.csv` and `snapshot.png`; see `granular_examples::scenes::vibrated_bed`.

use granular_examples::scenes::{
    example_main,
    vibrated_bed::{Options, run},
};

fn main() {
    example_main(
        "vibrated_bed",
        "A vibro-fluidised bed of inelastic disks on a sinusoidally vibrating plate, event by event: density and granular temperature against height, the barometric decay of the dilute top and the hydrostatic balance.",
        Options::validate,
        run,
    );
}

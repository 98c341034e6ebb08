//! A 2D rotating drum partly filled with frictional disks, poured in at a rate: the dynamic
//! angle of repose of the free surface against the Froude number Fr = Ω² R / g in the
//! rolling regime.
//!
//! ```text
//! cargo run --release --example rotating_drum -- [--froude 1e-4,3e-4,1e-3,3e-3,1e-2] [--radius R]
//!     [--particles N] [--friction MU] [--wall-friction MU_W] [--restitution E]
//!     [--contact-time TC] [--transient RAD] [--measure RAD] [--samples K] [--seed S] [--out DIR]
//! ```
//!
//! Writes `snapshot.png` (the bed at the end of the last run), `angle.svg` (angle against
//! Fr) and `angle.csv`; see `granular_examples::scenes::rotating_drum`.

use granular_examples::scenes::{
    example_main,
    rotating_drum::{Options, run},
};

fn main() {
    example_main(
        "rotating_drum",
        "A 2D rotating drum partly filled with frictional disks, poured in at a rate: the dynamic angle of repose of the free surface against the Froude number in the rolling regime.",
        Options::validate,
        run,
    );
}

//! The gallery of random-walk growth in 2D: off-lattice and square-lattice DLA, sticking
//! probability below one, deposition on a line, and the dielectric breakdown model with
//! η = 0, 1, 2 — one PNG each, coloured by growth order, and each one's fractal dimension
//! by box counting and by the radius of gyration (the density profile for the deposit).
//!
//! ```text
//! cargo run --release --example dla_gallery -- [--particles N] [--lattice-sites N] [--sticking P]
//!     [--eden-sites N] [--dbm1-sites N] [--dbm2-sites N] [--seed S] [--out DIR]
//! ```
//!
//! Writes `<model>.png` and `dimensions.csv`; see `granular_examples::scenes::dla_gallery`.

use granular_examples::scenes::{
    dla_gallery::{Options, run},
    example_main,
};

fn main() {
    example_main(
        "dla_gallery",
        "The gallery of random-walk growth in 2D: off-lattice and square-lattice DLA, sticking probability below one, deposition on a line, and the dielectric breakdown model with η = 0, 1, 2 — one PNG each, coloured by growth order, and each one's fractal dimension by box counting and by the radius of gyration (the density profile for the deposit).",
        |_: &Options| Ok(()),
        run,
    );
}

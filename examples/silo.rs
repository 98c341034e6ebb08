//! A flat-bottomed 2D silo of frictional disks by contact dynamics: the discharge rate
//! against the orifice width (Beverloo's law) and the closed floor's load against the fill
//! height (Janssen's saturation); `granular_examples::scenes::silo` describes the scene and
//! the measurements.
//!
//! ```text
//! cargo run --release --example silo [-- --width 24 --fill 24 --orifices 4,5,6,7.5,9.5
//!     --friction 0.5 --step 0.01 --tolerance 1e-3 --max-sweeps 1000 --transient 8
//!     --window 16 --janssen-width 8 --janssen-heights 8,16,32,48,72 --t-settle 20
//!     --seed 1 --fit-from 0 --rates DIR/rates.csv,... --no-janssen --reenter-at-rest
//!     --out DIR]
//! ```
//!
//! Writes `silo.png` (the discharge mid-window at the middle orifice width, disks coloured
//! by speed), `beverloo.svg` (W against D with the fit), `janssen.svg` (the floor pressure
//! against the fill height with the fit), `rates.csv` and `columns.csv`.

use granular_examples::scenes::{
    example_main,
    silo::{Options, run},
};

fn main() {
    example_main(
        "silo",
        "A 2D silo of frictional disks: Beverloo's discharge law and Janssen's floor load.",
        Options::validate,
        run,
    );
}

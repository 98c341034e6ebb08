//! A flat-bottomed 2D silo of frictional disks by contact dynamics: the discharge rate
//! against the orifice width (Beverloo's law) and the closed floor's load against the fill
//! height (Janssen's saturation); `granular_examples::scenes::silo` describes the scene and
//! the measurements.
//!
//! ```text
//! cargo run --release --example silo [-- --width 36 --fill 36 --orifices 4.5,6,7.5,9.5,12
//!     --friction 0.5 --step 0.01 --tolerance 1e-3 --max-sweeps 1000 --transient 15
//!     --window 30 --janssen-width 10 --janssen-heights 5,10,20,30,45,60 --t-settle 60
//!     --seed 1 --out DIR]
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

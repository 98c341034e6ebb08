//! A heap poured onto a rough floor by contact dynamics and by soft Hertz–Mindlin contacts,
//! with its angle of repose (`granular_examples::scenes::pile` describes the scene and the
//! measurement).
//!
//! ```text
//! cargo run --release --example pile [-- --method contact|soft|both --particles 600 --friction 0.5
//!     --columns 0 --t-end 150 --contact-step 0.01 --tolerance 1e-3 --correction 1e-6 --young 1e5
//!     --restitution 0.5 --snapshot-every 5 --seed 1 --out DIR]
//! ```
//!
//! Writes `pile_contact.svg`, `pile_soft.svg` (the final heaps), `profile_*.csv` (their
//! surface profiles), `steps_contact.csv` (the solver's account of every step) and the soft
//! run's VTK snapshots `soft_*.vtk` for ParaView.

use granular_examples::scenes::{
    example_main,
    pile::{Options, run},
};

fn main() {
    example_main(
        "pile",
        "A heap poured onto a rough floor by contact dynamics and by soft Hertz–Mindlin contacts, with its angle of repose.",
        Options::validate,
        run,
    );
}

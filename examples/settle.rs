//! A 3D bed of frictional spheres settling in a box under gravity, with VTK snapshots and
//! checkpoints (see `granular_examples::scenes::settle`).
//!
//! ```text
//! cargo run --release --example settle [-- --particles 1000 --t-end 8 --snapshots 6 --out DIR --seed S]
//!     [--base 10] [--periodic] [--lammps-data FILE] [--box-height H]
//!     [--checkpoint-every S] [--resume FILE] [--stop-at T]
//! ```
//!
//! `--periodic --lammps-data FILE` makes the bed of the `chute` example and of the LAMMPS
//! peer comparison (`benches/peers/make_chute_bed.sh` runs it). `--checkpoint-every S`
//! writes `settle.ckpt` every S seconds of simulated time; `--resume FILE` with the same
//! options continues the run and ends with the closing block of the uninterrupted one.

use granular_examples::scenes::{example_main, settle};

fn main() {
    example_main(
        "settle",
        "A 3D bed of frictional spheres settling in a box under gravity, with VTK snapshots and checkpoints",
        settle::validate,
        settle::run,
    );
}

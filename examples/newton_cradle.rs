//! Newton's cradle by event-driven, contact dynamics and soft (Hertz and linear) contacts.
//!
//! ```text
//! cargo run --release --example newton_cradle -- [--particles 3] [--restitution 1] [--speed 0.5]
//!     [--radius 0.0125] [--young 200e9] [--poisson 0.3] [--density 7850]
//!     [--steps-per-contact 1000] [--out DIR]
//! ```
//!
//! Prints each method's final velocities, momentum and energy errors; writes
//! `newton_cradle.svg`/`.csv` (final velocities) and `newton_cradle_pulse.svg`/`.csv` (the
//! soft chains against time). See docs/scenes/newton_cradle.md.

use granular_examples::scenes::{
    example_main,
    newton_cradle::{Options, run},
};

fn main() {
    example_main(
        "newton_cradle",
        "Newton's cradle by event-driven, contact dynamics and soft (Hertz and linear) contacts.",
        Options::validate,
        run,
    );
}

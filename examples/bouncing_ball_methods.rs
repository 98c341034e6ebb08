//! The lecture's three ways out of the inelastic collapse on one scene — event-driven with
//! a remedy (resting contact, TC model), soft potential (linear and Hertz–Kuwabara–Kono),
//! contact dynamics (Moreau–Jean with Newton's law) — against the analytic time to rest
//! t_tot = √(2h/g)(1+e)/(1−e), with the wall time of each.
//!
//! ```text
//! cargo run --release --example bouncing_ball_methods [-- --restitution 0.8 --height 1 --out DIR]
//! ```
//!
//! Further options: `--gravity --radius --tc-duration --contact-time --steps-per-contact
//! --contact-step --rest-height --samples` (times in units of t₀ = √(2h/g)); see
//! `docs/scenes/bouncing_ball_methods.md`. Writes `trajectories.svg` (height against time,
//! with the analytic apex envelope), `trajectories.csv` and `methods.csv`.

use granular_examples::scenes::{
    bouncing_ball_methods::{Options, run},
    example_main,
};

fn main() {
    example_main(
        "bouncing_ball_methods",
        "The lecture's three ways out of the inelastic collapse on one scene — event-driven with a remedy (resting contact, TC model), soft potential (linear and Hertz–Kuwabara–Kono), contact dynamics (Moreau–Jean with Newton's law) — against the analytic time to rest t_tot = √(2h/g)(1+e)/(1−e), with the wall time of each.",
        Options::validate,
        run,
    );
}

//! Steps the benches' 10⁴-disk contact-dynamics pile (`hexagonal_pile(100, 10⁻³)`) for a
//! fixed number of steps and prints the sweeps taken, so that an instruction count of the
//! whole run (callgrind) divided by the sweeps compares builds per Gauss–Seidel sweep.
//!
//! ```text
//! cargo build --release -p granular-benches --bin pile_sweeps
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null \
//!     target/release/pile_sweeps [STEPS]
//! ```

#![allow(missing_docs)]

use granular_benches::hexagonal_pile;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let steps: usize = match std::env::args().nth(1) {
        Some(s) => s.parse()?,
        None => 20,
    };
    let mut engine = hexagonal_pile(100, 1e-3)?;
    let (mut sweeps, mut contacts, mut contact_sweeps) = (0usize, 0usize, 0usize);
    for _ in 0..steps {
        let r = engine.step()?;
        sweeps += r.iterations;
        contacts += r.contacts;
        contact_sweeps += r.contacts * r.iterations;
    }
    println!("steps: {steps}");
    println!("sweeps: {sweeps}");
    println!("contact_sweeps: {contact_sweeps}");
    println!("mean_contacts: {}", contacts / steps.max(1));
    Ok(())
}

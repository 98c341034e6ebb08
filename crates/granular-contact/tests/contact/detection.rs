//! The candidate contacts: a particle far from the others does not blow up the cell grid,
//! and a periodic box shorter than twice the search reach (where one pair would meet
//! through two images) is refused.

use granular_contact::{ContactDynamics, ContactError, Frictionless, Settings};
use granular_core::glam::{DVec2, DVec3};
use granular_scene::{Engine, ParticleInit, Scene};

#[test]
fn one_escaping_particle_does_not_blow_up_the_grid() {
    // 4×4×4 touching spheres and one 2·10¹⁵ radii away: a grid over the bounding box with
    // about four cells per particle would need ~10¹⁰ cells.
    let mut inits: Vec<_> = (0..64)
        .map(|k| {
            let c = DVec3::new((k % 4) as f64, ((k / 4) % 4) as f64, (k / 16) as f64);
            ParticleInit::new(c * 1.0, 0.5).velocity(DVec3::new(0.0, 0.0, -0.1))
        })
        .collect();
    inits.push(ParticleInit::new(DVec3::new(1e15, 0.0, 0.0), 0.5).velocity(DVec3::X));
    let scene = Scene::<DVec3>::builder().particles(inits).build().unwrap();
    let mut engine = ContactDynamics::builder(
        scene,
        Frictionless::constant(0.0).unwrap(),
        Settings::new(1e-3),
    )
    .build()
    .unwrap();
    let start = std::time::Instant::now();
    let report = engine.advance_to(0.01).unwrap();
    let seconds = start.elapsed().as_secs_f64();
    eprintln!("65 spheres, one 2e15 radii away: 10 steps in {seconds:.2e} s");
    // Touching neighbours along the three axes: 3 × 4 × 4 × 3 = 144 pairs.
    assert_eq!(report.last.contacts, 144);
    // Microseconds of work; a grid of ~10⁸ cells (1 GB) takes tens of seconds to sweep.
    assert!(seconds < 2.0, "{seconds} s");
}

#[test]
fn periodic_box_shorter_than_twice_the_reach_is_refused() {
    // Radii 1 and the default alert 0.1: a pair is searched up to 2.1 apart, so a box of
    // side 4 < 4.2 could hold a pair that touches through both images along x.
    let scene = Scene::<DVec2>::builder()
        .domain(DVec2::ZERO, DVec2::new(4.0, 10.0))
        .periodic([true, false])
        // Touching directly and through the boundary.
        .particle(ParticleInit::new(DVec2::new(1.0, 5.0), 1.0))
        .particle(ParticleInit::new(DVec2::new(3.0, 5.0), 1.0))
        .build()
        .unwrap();
    let engine = ContactDynamics::builder(
        scene,
        Frictionless::constant(0.0).unwrap(),
        Settings::new(1e-3),
    )
    .build();
    assert!(
        matches!(
            engine,
            Err(ContactError::PeriodicBoxTooSmall { axis: 0, length: 4.0, reach })
                if (reach - 2.1).abs() < 1e-12
        ),
        "{engine:?}"
    );
}

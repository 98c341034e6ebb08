//! The resting-contact remedy on beds of inelastic disks between side walls under gravity.
//!
//! A single layer comes to rest on the floor: every disk ends in resting contact with its
//! centre at height a, the global minimum of the potential energy of disks above a floor
//! (the independent check), no pair overlapping beyond the roundoff tolerance. A bed of
//! several layers cannot: its upper disks collapse onto disks, not onto a floor, and the
//! policy stops with `EventsError::CannotRest` naming such a disk (docs/theory.md).

use glam::DVec2;
use granular_collision::PerfectSlip;
use granular_core::Restitution;
use granular_events::{CollapsePolicy, EventDriven, EventsError, START_TOLERANCE};
use granular_scene::wall::AxisBox;
use granular_scene::{Engine, ParticleInit, Scene, SceneWall};

const A: f64 = 0.5;
const G: f64 = 1.0;

/// `n` disks of radius A in rows of `per_row` across a box of width `width`, rows 1.5 apart
/// from height 1 with a little jitter, sideways speeds up to ±0.15, e = 0.7.
fn bed(
    n: usize,
    per_row: usize,
    width: f64,
) -> EventDriven<DVec2, granular_core::Spinless, PerfectSlip> {
    let inits = (0..n).map(|k| {
        let (col, row) = ((k % per_row) as f64, (k / per_row) as f64);
        let x = 0.6 + col * (width - 1.2) / (per_row as f64 - 1.0);
        let y = 1.0 + 1.5 * row + 0.37 * ((k * 7919) % 13) as f64 / 13.0;
        let vx = 0.3 * (((k * 104_729) % 17) as f64 / 17.0 - 0.5);
        ParticleInit::new(DVec2::new(x, y), A).velocity(DVec2::new(vx, 0.0))
    });
    let scene = Scene::<DVec2>::builder()
        .gravity(DVec2::new(0.0, -G))
        .wall(SceneWall::new(
            AxisBox::new(DVec2::ZERO, DVec2::new(width, 60.0)).unwrap(),
        ))
        .particles(inits)
        .build()
        .unwrap();
    let law = PerfectSlip::new(Restitution::new(0.7).unwrap());
    EventDriven::builder(scene, law)
        .on_collapse(CollapsePolicy::Rest)
        .build()
        .unwrap()
}

/// Largest overlap of any pair, relative to the contact distance 2a.
fn worst_overlap(positions: &[DVec2]) -> f64 {
    let mut worst: f64 = 0.0;
    for (i, p) in positions.iter().enumerate() {
        for q in &positions[i + 1..] {
            worst = worst.max((2.0 * A - p.distance(*q)) / (2.0 * A));
        }
    }
    worst
}

#[test]
fn a_single_layer_of_disks_comes_to_rest_on_the_floor() {
    let n = 24;
    let mut engine = bed(n, n, 36.0);
    let mut t = 0.0;
    while t < 400.0 {
        t += 20.0;
        engine.advance_to(t).unwrap();
        let p = engine.scene().particles();
        assert!(worst_overlap(p.positions()) <= START_TOLERANCE);
    }
    let p = engine.scene().particles();
    // Every disk rests on the floor: centre at height a, no vertical velocity — the
    // potential energy Σ m g y at its minimum n m g a for disks above a floor.
    let potential: f64 = (0..n).map(|i| p.mass(i) * G * p.positions()[i].y).sum();
    let minimum: f64 = (0..n).map(|i| p.mass(i) * G * A).sum();
    let resting = (0..n)
        .filter(|&i| engine.is_resting(i) == Some(true))
        .count();
    let vy = p.velocities().iter().map(|v| v.y.abs()).fold(0.0, f64::max);
    eprintln!(
        "{resting}/{n} resting after {} collisions; potential energy {potential:.12} vs minimum \
         {minimum:.12}; largest |v_y| {vy:.1e}; sideways kinetic energy left {:.3e}",
        engine.totals().all_collisions(),
        engine.kinetic_energy()
    );
    assert_eq!(resting, n);
    assert!((potential - minimum).abs() <= 1e-9 * minimum);
    assert!(vy < 1e-12);
}

#[test]
fn disks_collapsing_onto_disks_stop_with_a_clear_error() {
    // 30 disks in a box 6.3 wide: five layers. The lowest come to rest on the floor; the
    // first disk above them to collapse cannot rest and the run stops, within a bounded
    // number of collisions, with the state consistent at the time of the error.
    let n = 30;
    let mut engine = bed(n, 6, 6.3);
    let err = engine
        .advance_to(100.0)
        .expect_err("a pile cannot rest on the floor alone");
    let EventsError::CannotRest { particle, time, .. } = err else {
        panic!("expected CannotRest, got {err}");
    };
    let p = engine.scene().particles();
    let height = p.positions()[particle].y;
    eprintln!(
        "{err}\nheight of particle {particle}: {height:.6}; {} collisions; worst overlap {:.1e}",
        engine.totals().all_collisions(),
        worst_overlap(p.positions())
    );
    assert!((engine.time() - time).abs() <= f64::EPSILON * time);
    // The named disk is not on the floor: it lies on disks (at least a disk's height up).
    assert!(height > A + A);
    assert_eq!(engine.is_resting(particle), Some(false));
    assert!(worst_overlap(p.positions()) <= START_TOLERANCE);
}

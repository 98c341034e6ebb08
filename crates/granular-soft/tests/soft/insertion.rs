//! Particles poured in between steps ([`Pour`], [`SoftEngine::insert`]).
//!
//! - The count follows the rate exactly: after a call at time t the engine holds
//!   min(total, ⌊rate t⌋) poured particles, as long as the region has room.
//! - No poured sphere overlaps anything at insertion, checked by brute force over every
//!   particle and every box face, written out here.
//! - A pile grows: the height of the heap rises as the grains land, and at the end it holds
//!   them all, with a solid fraction between a loose and a dense disk packing.
//! - Insertion keeps the state of the particles present: a run that inserts a particle far
//!   away follows the same trajectory as one that does not (to 1e-12 relative, the roundoff
//!   of a changed summation order after the renumbering at the rebuild; a lost tangential
//!   spring would show as a difference of the order of the spring itself).
//! - An insertion that fails leaves the engine exactly as before: a refused call followed by
//!   a run gives bitwise the trajectory of a run without it.

use glam::DVec2;
use granular_core::Spinning;
use granular_scene::wall::{AxisBox, SceneWall};
use granular_scene::{Engine, Mass, ParticleInit, Scene};
use granular_soft::law::{
    CundallStrack, Frictional, LinearSpringDashpot, LinearVariant, TangentialStiffness,
};
use granular_soft::{Pour, SoftEngine, SoftError};

const WIDTH: f64 = 4.0;
const HEIGHT: f64 = 8.0;
const TC: f64 = 2e-3;
const G: f64 = 9.81;

fn law() -> Frictional<LinearSpringDashpot> {
    // m* = 0.02, about a disk of radius 0.08 at density 1.
    let normal =
        LinearSpringDashpot::from_restitution(0.3, TC, 0.02, LinearVariant::Clipped).unwrap();
    let tangential = CundallStrack::new(TangentialStiffness::Constant(2e3), 0.5, 0.5).unwrap();
    Frictional::new(normal, tangential)
}

fn empty_box() -> Scene<DVec2, Spinning> {
    Scene::<DVec2, Spinning>::builder()
        .gravity(DVec2::new(0.0, -G))
        .wall(SceneWall::new(
            AxisBox::new(DVec2::ZERO, DVec2::new(WIDTH, HEIGHT)).unwrap(),
        ))
        .build()
        .unwrap()
}

fn engine(
    scene: Scene<DVec2, Spinning>,
) -> SoftEngine<DVec2, Spinning, Frictional<LinearSpringDashpot>> {
    SoftEngine::builder(scene, law(), TC / 50.0)
        .skin(0.03)
        .build()
        .unwrap()
}

/// The surface gap of disk i to the nearest box face, from the box's corners.
fn box_gap(x: DVec2, a: f64) -> f64 {
    [x.x, WIDTH - x.x, x.y, HEIGHT - x.y]
        .into_iter()
        .fold(f64::INFINITY, f64::min)
        - a
}

#[test]
fn the_poured_count_follows_the_rate_and_no_poured_disk_overlaps() {
    let (rate, total) = (150.0, 60);
    let mut engine = engine(empty_box());
    let mut pour = Pour::new(
        DVec2::new(0.0, 6.0),
        DVec2::new(WIDTH, HEIGHT),
        0.06,
        0.1,
        rate,
        total,
    )
    .unwrap()
    .velocity(DVec2::new(0.0, -1.0))
    .unwrap()
    .seed(3);
    let mut checked = 0;
    for k in 1..=40 {
        let t = 0.0137 * k as f64;
        engine.advance_to(t).unwrap();
        pour.pour(&mut engine).unwrap();
        let expect = ((rate * t).floor() as usize).min(total);
        let p = engine.scene().particles();
        assert_eq!(p.len(), expect, "at t = {t}");
        assert_eq!(pour.inserted(), expect);
        // Brute force: every new disk against every other disk and the box.
        let (x, r) = (p.positions(), p.radii());
        for i in checked..p.len() {
            assert!(box_gap(x[i], r[i]) > 0.0, "disk {i} in a wall");
            for j in 0..p.len() {
                if j != i {
                    let gap = (x[i] - x[j]).length() - r[i] - r[j];
                    assert!(gap > 0.0, "disk {i} overlaps {j} by {gap} at insertion");
                }
            }
            assert!((p.velocities()[i] - DVec2::new(0.0, -1.0)).length() == 0.0);
        }
        checked = p.len();
    }
    assert_eq!(engine.scene().particles().len(), total);
}

#[test]
fn a_poured_pile_grows_and_holds_every_grain() {
    let (rate, total) = (60.0, 90);
    let mut engine = engine(empty_box());
    let mut pour = Pour::new(
        DVec2::new(1.5, 6.0),
        DVec2::new(2.5, 7.5),
        0.07,
        0.09,
        rate,
        total,
    )
    .unwrap()
    .seed(5);
    let mut heights = Vec::new();
    let mut t = 0.0;
    while t < 4.0 {
        t += 0.02;
        engine.advance_to(t).unwrap();
        pour.pour(&mut engine).unwrap();
        if (t / 0.5).fract() < 0.02 {
            // The heap: disks below the pour region moving slower than 5 % of the fall
            // speed from it.
            let p = engine.scene().particles();
            let top = p
                .positions()
                .iter()
                .zip(p.velocities())
                .zip(p.radii())
                .filter(|((x, v), _)| x.y < 5.0 && v.length() < 0.5)
                .map(|((x, _), a)| x.y + a)
                .fold(0.0, f64::max);
            heights.push(top);
        }
    }
    eprintln!("heap heights every 0.5: {heights:?}");
    assert!(
        heights.windows(2).all(|w| w[1] >= w[0] - 0.02),
        "{heights:?}"
    );
    assert!(heights.last().unwrap() > &(heights[1] + 0.3), "{heights:?}");
    let p = engine.scene().particles();
    assert_eq!(p.len(), total);
    let top = *heights.last().unwrap();
    // Every grain has landed in the heap (a disk on a frictional floor may still roll).
    let landed = p
        .positions()
        .iter()
        .zip(p.velocities())
        .zip(p.radii())
        .filter(|((x, v), a)| x.y + *a <= top && v.length() < 0.5)
        .count();
    assert_eq!(landed, total, "every grain in the heap");
    // Σ π a² over the area under the heap's top: below the densest disk packing (0.91),
    // above a loose random one (0.8) thinned by the rough top (the highest grain stands up
    // to a diameter, 0.18, above the mean surface of a bed 0.7 deep: × 0.75 ≈ 0.6), with
    // margin.
    let area: f64 = p.radii().iter().map(|a| std::f64::consts::PI * a * a).sum();
    let fraction = area / (WIDTH * top);
    eprintln!("heap top {top}, solid fraction under it {fraction}");
    assert!((0.45..0.91).contains(&fraction), "{fraction}");
}

/// A frictional heap of 12 disks in contact (tangential springs loaded) at t = 0.4.
fn heap() -> SoftEngine<DVec2, Spinning, Frictional<LinearSpringDashpot>> {
    let scene = Scene::<DVec2, Spinning>::builder()
        .gravity(DVec2::new(0.0, -G))
        .wall(SceneWall::new(
            AxisBox::new(DVec2::ZERO, DVec2::new(WIDTH, HEIGHT)).unwrap(),
        ))
        .particles((0..12).map(|i| {
            let (c, r) = ((i % 4) as f64, (i / 4) as f64);
            ParticleInit::new(DVec2::new(1.2 + 0.21 * c + 0.05 * r, 0.1 + 0.21 * r), 0.1)
                .mass(Mass::Given(0.03))
        }))
        .build()
        .unwrap();
    let mut e = engine(scene);
    e.advance_to(0.4).unwrap();
    e
}

#[test]
fn inserting_far_away_leaves_the_heap_on_its_trajectory() {
    let mut plain = heap();
    let mut poured = heap();
    let far = ParticleInit::new(DVec2::new(3.5, 7.5), 0.1);
    assert_eq!(poured.insert(&[far]).unwrap(), 12..13);
    plain.advance_to(0.6).unwrap();
    poured.advance_to(0.6).unwrap();
    let (a, b) = (plain.scene().particles(), poured.scene().particles());
    let mut worst: f64 = 0.0;
    for i in 0..12 {
        worst = worst.max((a.positions()[i] - b.positions()[i]).length() / 0.1);
        worst = worst.max((a.velocities()[i] - b.velocities()[i]).length());
        worst = worst.max((a.omegas()[i] - b.omegas()[i]).abs() * 0.1);
    }
    eprintln!("largest difference of the heap's state: {worst:.1e}");
    assert!(worst < 1e-12, "{worst}");
    // The inserted disk fell freely for 0.2 from rest.
    let y = b.positions()[12].y;
    assert!((y - (7.5 - 0.5 * G * 0.04)).abs() < 1e-9, "{y}");
}

#[test]
fn a_refused_insertion_changes_nothing() {
    let mut tried = heap();
    let mut plain = heap();
    let x0 = tried.scene().particles().positions()[3];
    let good = ParticleInit::new(DVec2::new(3.5, 7.5), 0.1);
    let overlapping = ParticleInit::new(x0 + DVec2::new(0.05, 0.0), 0.1);
    let err = tried.insert(&[good, overlapping]).unwrap_err();
    assert!(
        matches!(&err, SoftError::InsertionOverlap { index: 1, with, .. } if with == "particle 3"),
        "{err}"
    );
    let err = tried
        .insert(&[ParticleInit::new(DVec2::new(3.95, 7.0), 0.1)])
        .unwrap_err();
    assert!(err.to_string().contains("wall 0"), "{err}");
    assert_eq!(tried.scene().particles().len(), 12);
    tried.advance_to(0.6).unwrap();
    plain.advance_to(0.6).unwrap();
    let (a, b) = (plain.scene().particles(), tried.scene().particles());
    assert_eq!(a.positions(), b.positions());
    assert_eq!(a.velocities(), b.velocities());
    assert_eq!(plain.rebuilds(), tried.rebuilds());
}

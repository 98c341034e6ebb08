//! A run split into several `advance_to` calls, their statistics summed with `+=`, reports
//! what one call over the whole run reports: the same steps (the run's length over dt),
//! list rebuilds, and last-step contacts and overlap, on the same final state bit for bit.

use glam::DVec2;
use granular_core::Spinning;
use granular_scene::bits::column_bits;
use granular_scene::wall::Plane;
use granular_scene::{Engine, Material, ParticleInit, Scene, SceneWall};
use granular_soft::law::{DampedHertz, Frictional};
use granular_soft::{SoftEngine, SoftStats};

type Glass = SoftEngine<DVec2, Spinning, Frictional<DampedHertz>>;

const DT: f64 = 5e-8;

/// 12 frictional glass disks of 1 mm: six resting on a floor, in contact with it from the
/// start under gravity, and six beside them falling onto the floor at 0.5 m/s from 0.5 mm
/// above it: they land, the lists are rebuilt, and the resting disks' floor contacts last
/// to the end of the run.
fn engine() -> Glass {
    let glass = Material::new(2500.0, 63e9, 0.23, 0.8)
        .unwrap()
        .with_friction(0.4, 0.3)
        .unwrap();
    let inits = (0..12).map(|k| {
        let x = 1.1e-3 + 2.05e-3 * (k % 6) as f64;
        if k < 6 {
            ParticleInit::new(DVec2::new(x, 1e-3), 1e-3)
        } else {
            ParticleInit::new(DVec2::new(x + 15e-3, 1.5e-3), 1e-3).velocity(DVec2::new(0.0, -0.5))
        }
    });
    let scene = Scene::<DVec2, Spinning>::builder()
        .material(glass)
        .gravity(DVec2::new(0.0, -9.81))
        .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::Y).unwrap()))
        .particles(inits)
        .build()
        .unwrap();
    SoftEngine::from_materials(scene, DT, Frictional::hertz_mindlin)
        .unwrap()
        .build()
        .unwrap()
}

#[test]
fn summed_statistics_of_a_split_run_equal_the_whole_run() {
    let steps = 40_000u64;
    let mut whole = engine();
    let once = whole.advance_to(steps as f64 * DT).unwrap();

    // Uneven chunks ending on whole steps, as the chute example splits its run.
    let mut split = engine();
    let mut total = SoftStats::default();
    for end in [1, 7_000, 7_000, 19_999, 33_333, steps] {
        total += split.advance_to(end as f64 * DT).unwrap();
    }

    assert_eq!(once.steps, steps);
    assert!(
        once.rebuilds > 1 && once.wall_contacts >= 6,
        "the run should rebuild its lists and end in contact: {once:?}"
    );
    assert_eq!(total.steps, once.steps);
    assert_eq!(total.rebuilds, once.rebuilds);
    assert_eq!(split.rebuilds(), whole.rebuilds());
    assert_eq!(
        (total.contacts, total.wall_contacts),
        (once.contacts, once.wall_contacts)
    );
    assert_eq!(
        total.max_overlap_fraction.to_bits(),
        once.max_overlap_fraction.to_bits()
    );
    // Stops on the step grid are invisible to the run: the same steps of the same length
    // at the same times, so the same state to the last bit (a step lost or taken twice would
    // move a falling disk by 0.5 m/s · dt = 2.5e-8 m, 10⁻⁵ of its position).
    assert_eq!(
        column_bits(split.scene().particles()),
        column_bits(whole.scene().particles())
    );
    assert_eq!(split.time().to_bits(), whole.time().to_bits());
}

#[test]
fn a_call_without_steps_keeps_the_last_step_of_the_sum() {
    let mut engine = engine();
    let mut total = engine.advance_to(1_000.0 * DT).unwrap();
    let before = total;
    total += engine.advance_to(1_000.0 * DT).unwrap();
    assert_eq!(total, before);
}

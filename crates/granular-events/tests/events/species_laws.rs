//! A binary mixture: each material pair collides with its own restitution, taken from the
//! scene's materials with no code of the user's.

use glam::DVec2;
use granular_core::{Restitution, Vector};
use granular_events::{EventDriven, EventKind, EventsError};
use granular_scene::{Engine, Mass, Material, PairTable, ParticleInit, Scene, generate};

const E_A: f64 = 0.9;
const E_B: f64 = 0.5;

/// 36 disks on a square lattice in a periodic box, materials alternating A, B, with masses
/// 1 (A) and 3 (B), random velocities.
fn mixture() -> Scene<DVec2> {
    let side = 6;
    let a = 2.0;
    let inits = (0..side * side).map(|k| {
        let p = DVec2::new((k % side) as f64 + 0.5, (k / side) as f64 + 0.5) * a;
        let m = (k % 2) as u16;
        ParticleInit::new(p, 0.5)
            .material(m)
            .mass(Mass::Given(1.0 + 2.0 * f64::from(m)))
    });
    let mut scene = Scene::<DVec2>::builder()
        .material(Material::new(1.0, 1.0, 0.25, E_A).unwrap())
        .material(Material::new(1.0, 1.0, 0.25, E_B).unwrap())
        .domain(DVec2::ZERO, DVec2::splat(side as f64 * a))
        .periodic([true, true])
        .particles(inits)
        .build()
        .unwrap();
    let mut rng = granular_core::rng::stream(3, 0);
    generate::maxwell_boltzmann(scene.particles_mut(), 1.0, &mut rng).unwrap();
    scene
}

/// The restitution each pair must show, written out: the like pairs their material's own,
/// the unlike pair the geometric mean.
fn expected(a: u16, b: u16, unlike: f64) -> f64 {
    match (a, b) {
        (0, 0) => E_A,
        (1, 1) => E_B,
        _ => unlike,
    }
}

/// Runs 300 collisions event by event and checks, for each, g_n' = −e g_n along the line of
/// centres, the tangential relative velocity unchanged and momentum conserved (to 1e-12
/// relative: the impulse is one product of f64 values, so only roundoff separates them).
fn check_restitutions<L: granular_collision::CollisionLaw<DVec2, granular_core::Spinless>>(
    mut engine: EventDriven<DVec2, granular_core::Spinless, L>,
    unlike: f64,
) -> Result<[usize; 3], EventsError> {
    let l = 12.0;
    let mut seen = [0usize; 3];
    let materials = engine.scene().particles().materials().to_vec();
    let mut t_prev = 0.0;
    let mut prev = engine.scene().particles().clone();
    while seen.iter().sum::<usize>() < 300 {
        let event = engine.step(f64::MAX)?.expect("a gas keeps colliding");
        engine.advance_to(event.time)?;
        let now = engine.scene().particles().clone();
        if let EventKind::Collision { i, j } = event.kind {
            let dt = event.time - t_prev;
            let at = |k: usize| prev.positions()[k] + prev.velocities()[k] * dt;
            let mut d = at(i) - at(j);
            for a in 0..2 {
                d.set(a, d.get(a) - l * (d.get(a) / l).round());
            }
            let n = d.normalize();
            let (vi, vj) = (prev.velocities()[i], prev.velocities()[j]);
            let (wi, wj) = (now.velocities()[i], now.velocities()[j]);
            let g = vi - vj;
            let g_after = wi - wj;
            let e = expected(materials[i], materials[j], unlike);
            let scale = g.length();
            assert!(g.dot(n) < 0.0, "collision {i}-{j} not approaching");
            assert!(
                (g_after.dot(n) + e * g.dot(n)).abs() < 1e-12 * scale,
                "pair ({}, {}): e = {}, expected {e}",
                materials[i],
                materials[j],
                -g_after.dot(n) / g.dot(n)
            );
            let tangent = DVec2::new(-n.y, n.x);
            assert!((g_after.dot(tangent) - g.dot(tangent)).abs() < 1e-12 * scale);
            let (mi, mj) = (prev.mass(i), prev.mass(j));
            let p = vi * mi + vj * mj - wi * mi - wj * mj;
            assert!(p.length() < 1e-12 * scale * (mi + mj));
            seen[usize::from(materials[i] + materials[j])] += 1;
        }
        t_prev = event.time;
        prev = now;
    }
    Ok(seen)
}

#[test]
fn each_material_pair_collides_with_its_own_restitution() {
    let engine = EventDriven::from_materials(mixture())
        .unwrap()
        .build()
        .unwrap();
    let seen = check_restitutions(engine, (E_A * E_B).sqrt()).unwrap();
    // All three kinds of pair took part.
    assert!(seen.iter().all(|&k| k > 20), "{seen:?}");
}

#[test]
fn a_measured_pair_value_overrides_the_mixing_rule() {
    use granular_collision::PerfectSlip;
    let scene = mixture();
    let mut laws = PairTable::particle_pairs(scene.materials(), |a, b| {
        Restitution::new(a.pair(b).restitution).map(PerfectSlip::new)
    })
    .unwrap();
    // The unlike pair's measured value, far from the mixing rule's 0.67: the engine must
    // use it.
    laws.set_pair(0, 1, PerfectSlip::new(Restitution::new(0.2).unwrap()))
        .unwrap();
    let engine = EventDriven::builder(scene, PerfectSlip::new(Restitution::ELASTIC))
        .laws(laws)
        .build()
        .unwrap();
    let seen = check_restitutions(engine, 0.2).unwrap();
    assert!(seen[1] > 20, "{seen:?}");
}

#[test]
fn a_table_too_small_for_the_scene_is_refused() {
    use granular_collision::PerfectSlip;
    let law = PerfectSlip::new(Restitution::ELASTIC);
    let err = EventDriven::builder(mixture(), law)
        .laws(PairTable::uniform(law, 1))
        .build()
        .unwrap_err();
    assert!(
        matches!(
            err,
            EventsError::LawTable {
                material: 1,
                materials: 1,
                ..
            }
        ),
        "{err}"
    );
}

//! The engine against the brute-force reference (`reference`): random small scenes — 2D and
//! 3D, radii 1:3, random laws (linear or Hertz–Kuwabara–Kono normal laws with Cundall–Strack
//! friction, with or without rolling resistance; a different law at the walls), periodic
//! boxes of three to four and a half cut-offs on random axes, Lees–Edwards shear at random
//! rates, planes (one vibrating), boxes, a ball wall and a turning drum (whose surface
//! velocity Ω â × (p − c) and spin the reference computes itself) — stepped with symplectic
//! Euler (whose forces are those of the state the scene shows before the step). After each of
//! K steps the
//! engine's forces and torques equal the reference's to 1e-11 of the sum of the magnitudes of
//! the contact forces (moments) on each particle: both evaluate the same law on the same
//! state, so they differ by the roundoff of a few operations per contact, accumulated in the
//! tangential springs over K steps. Most draws agree to 1e-14; rare ones reach 3e-12 (a
//! grazing contact, whose force is a small difference of positions, turns the roundoff of
//! the image shift into a larger relative error), so the bound is 1e-11, still far below the
//! O(1) difference of a lost or mis-signed spring. The skin is thin and the particles fast, so the
//! lists are rebuilt (and the particles renumbered) several times in a case: a tangential
//! spring lost or mis-signed at a rebuild or a renumbering shows as a force difference of the
//! order of the spring itself.

use glam::{DVec2, DVec3};
use granular_core::{Angular, InertiaFactor, Spinning, rng};
use granular_scene::wall::{AxisBox, Drum, Motion, ParryVector, ParryWall, Plane, SceneWall};
use granular_scene::{Engine, Mass, ParticleInit, Scene, ball_volume};
use granular_soft::law::{
    ContactForce, CundallStrack, Frictional, HertzKuwabaraKono, LinearSpringDashpot, LinearVariant,
    RollingResistance, TangentialStiffness,
};
use granular_soft::{SoftEngine, SymplecticEuler};
use proptest::prelude::*;
use rand::RngExt;

use crate::reference::{Face, Geometry, Periodicity, Reference, State};

/// Force and torque agreement, relative to the sum of the contact magnitudes (see above).
const TOLERANCE: f64 = 1e-11;
const A_MAX: f64 = 0.5;
const SKIN: f64 = 0.02;
const DT: f64 = 5e-4;
const STEPS: usize = 40;

/// A resting parry ball as a wall (3D only here).
trait BallWall: ParryVector + Geometry {
    fn ball_wall(centre: Self, radius: f64) -> Option<SceneWall<Self>>;
}

impl BallWall for DVec2 {
    fn ball_wall(_: Self, _: f64) -> Option<SceneWall<Self>> {
        None
    }
}

impl BallWall for DVec3 {
    fn ball_wall(c: Self, radius: f64) -> Option<SceneWall<Self>> {
        let pose = parry3d_f64::math::Pose::translation(c.x, c.y, c.z);
        Some(SceneWall::new(ParryWall::<DVec3>::new(
            parry3d_f64::shape::Ball::new(radius),
            pose,
        )))
    }
}

/// What a random case is made of.
#[derive(Debug, Clone, Copy)]
struct Case {
    seed: u64,
    periodic: [bool; 3],
    sheared: bool,
    walls: u8,
}

/// A scene for `case`, and the reference's view of its box and walls.
/// A scene, its periodic box (if any) and its wall faces as the reference sees them.
type Built<V> = (Scene<V, Spinning>, Option<Periodicity<V>>, Vec<Face<V>>);

fn scene<V: BallWall>(case: &Case) -> Built<V> {
    let mut g = rng::stream(case.seed, 0);
    let cutoff = 2.0 * A_MAX + SKIN;
    let lengths = V::from_fn(|_| cutoff * g.random_range(3.05..4.5));
    // A drum (walls = 3) closes every axis: its cross-section, plus two planes in 3D.
    let drum = case.walls == 3;
    let periodic = if drum { [false; 3] } else { case.periodic };
    let any_periodic = periodic[..V::DIM].iter().any(|&p| p);
    let sheared = case.sheared && periodic[0] && periodic[1];
    let mut faces = Vec::new();
    let mut walls = Vec::new();
    let boxed = case.walls == 1 && !any_periodic;
    let drum_axis = V::moment(V::unit(0), V::unit(1));
    let drum_radius = 0.5 * lengths.get(0).min(lengths.get(1));
    let drum_centre = lengths * 0.5;
    if drum {
        let omega = g.random_range(-3.0..3.0);
        let d = Drum::new(drum_centre, drum_axis, drum_radius)
            .unwrap()
            .rotating(omega)
            .unwrap();
        faces.push(Face::Drum {
            centre: drum_centre,
            axis: drum_axis,
            radius: drum_radius,
            omega,
        });
        walls.push(SceneWall::new(d));
        for a in 2..V::DIM {
            let up = V::unit(a);
            let top = up * lengths.get(a);
            for (point, normal) in [(V::ZERO, up), (top, -up)] {
                faces.push(Face::Plane {
                    point,
                    normal,
                    motion: Motion::Fixed,
                });
                walls.push(SceneWall::new(Plane::new(point, normal).unwrap()));
            }
        }
    } else if boxed {
        let b = AxisBox::new(V::ZERO, lengths).unwrap();
        for f in b.faces() {
            faces.push(Face::Plane {
                point: f.point(),
                normal: f.normal(),
                motion: Motion::Fixed,
            });
        }
        walls.push(SceneWall::new(b));
    } else {
        for a in (0..V::DIM).filter(|&a| !periodic[a]) {
            let up = V::unit(a);
            // The lower plane of the first bounded axis vibrates along its normal.
            let motion = if faces.is_empty() {
                Motion::sinusoidal(up * 0.004, 5.0, 0.3).unwrap()
            } else {
                Motion::Fixed
            };
            let lower = Plane::new(V::ZERO, up).unwrap().moving(motion);
            let upper_point = up * lengths.get(a);
            let upper = Plane::new(upper_point, -up).unwrap();
            faces.push(Face::Plane {
                point: V::ZERO,
                normal: up,
                motion,
            });
            faces.push(Face::Plane {
                point: upper_point,
                normal: -up,
                motion: Motion::Fixed,
            });
            walls.push(SceneWall::new(lower));
            walls.push(SceneWall::new(upper));
        }
    }
    // A resting ball in the middle (3D only: the parry shape is built from its 3D form).
    let ball = (case.walls == 2 && V::DIM == 3).then(|| (lengths * 0.5, 0.6));
    if let Some((centre, radius)) = ball {
        faces.push(Face::Ball { centre, radius });
        walls.extend(V::ball_wall(centre, radius));
    }
    // Random sequential addition: overlaps of at most 2 % of the smaller radius.
    let mut x: Vec<V> = Vec::new();
    let mut r: Vec<f64> = Vec::new();
    for _ in 0..8000 {
        let a = g.random_range(A_MAX / 3.0..=A_MAX);
        let p = V::from_fn(|k| g.random_range(0.0..lengths.get(k)));
        let clear_of_walls = (0..V::DIM)
            .all(|k| periodic[k] || (p.get(k) > 0.98 * a && p.get(k) < lengths.get(k) - 0.98 * a))
            && ball.is_none_or(|(c, rb)| (p - c).length() > rb + 0.98 * a)
            && (!drum || V::off_axis(drum_axis, p - drum_centre).length() < drum_radius - 0.98 * a);
        let clear = x.iter().zip(&r).all(|(&q, &b)| {
            let mut d = p - q;
            for (k, _) in periodic
                .iter()
                .enumerate()
                .take(V::DIM)
                .filter(|(_, p)| **p)
            {
                let l = lengths.get(k);
                d.set(k, d.get(k) - l * (d.get(k) / l).round());
            }
            d.length() > a + b - 0.02 * a.min(b)
        });
        if clear_of_walls && clear {
            x.push(p);
            r.push(a);
        }
        if x.len() == 100 {
            break;
        }
    }
    let inertia = if V::DIM == 3 {
        InertiaFactor::SOLID_SPHERE
    } else {
        InertiaFactor::SOLID_DISK
    };
    let mut b = Scene::<V, Spinning>::builder().wall_tolerance(0.03);
    for w in walls {
        b = b.wall(w);
    }
    if any_periodic {
        b = b.domain(V::ZERO, lengths).periodic(&periodic[..V::DIM]);
    }
    let rate = g.random_range(0.2..2.0);
    if sheared {
        b = b.lees_edwards(rate, 0, 1);
    }
    for (&p, &a) in x.iter().zip(&r) {
        let v = V::from_fn(|_| g.random_range(-1.5..1.5));
        let w = V::Angular::default() + angular::<V>(&mut g) * (1.0 / a);
        b = b.particle(
            ParticleInit::new(p, a)
                .velocity(v)
                .omega(w)
                .mass(Mass::Given(ball_volume::<V>(a)))
                .inertia(inertia),
        );
    }
    let box_ = any_periodic.then_some(Periodicity {
        lengths,
        periodic,
        lees_edwards: sheared.then_some((rate, 0, 1)),
    });
    (b.build().unwrap(), box_, faces)
}

/// A random angular velocity of order one.
fn angular<V: Geometry>(g: &mut impl RngExt) -> V::Angular {
    let mut w = V::Angular::default();
    // Built from the moment of two random vectors, which covers both dimensions.
    let a = V::from_fn(|_| g.random_range(-1.0..1.0));
    let b = V::from_fn(|_| g.random_range(-1.0..1.0));
    w += V::moment(a, b);
    w
}

/// Steps the engine and the reference side by side; returns (Verlet rebuilds, contacts seen).
fn compare<V, L>(case: &Case, law: L, wall_law: L) -> Result<(u64, usize), TestCaseError>
where
    V: BallWall,
    L: ContactForce<V, Spinning>,
{
    let (scene, box_, faces) = scene::<V>(case);
    let mut reference = Reference::new(law.clone(), wall_law.clone(), box_, faces);
    let mut engine = SoftEngine::builder(scene, law, DT)
        .wall_law(wall_law)
        .integrator(SymplecticEuler)
        .skin(SKIN)
        .build()
        .map_err(|e| TestCaseError::fail(format!("build: {e}")))?;
    let (mut rebuilds, mut contacts) = (0, 0);
    for step in 0..STEPS {
        let p = engine.scene().particles();
        let (x, v, w) = (
            p.positions().to_vec(),
            p.velocities().to_vec(),
            p.omegas().to_vec(),
        );
        let state = State {
            x: &x,
            v: &v,
            w: &w,
            radius: p.radii(),
            inv_mass: p.inv_masses(),
        };
        let t = engine.time();
        let expect = reference.evaluate(&state, t, DT);
        let stats = engine
            .advance_to(t + DT)
            .map_err(|e| TestCaseError::fail(format!("step {step}: {e}")))?;
        rebuilds += stats.rebuilds;
        contacts += expect.contacts + expect.wall_contacts;
        let (f, tau) = (engine.forces(), engine.torques());
        for i in 0..x.len() {
            let df = (f[i] - expect.force[i]).length();
            prop_assert!(
                df <= TOLERANCE * expect.force_scale[i],
                "step {step}, particle {i}: force {:?} vs reference {:?} (scale {})",
                f[i],
                expect.force[i],
                expect.force_scale[i]
            );
            let dtau = Angular::length(tau[i] - expect.torque[i]);
            prop_assert!(
                dtau <= TOLERANCE * expect.torque_scale[i],
                "step {step}, particle {i}: torque {:?} vs reference {:?}",
                tau[i],
                expect.torque[i]
            );
        }
    }
    Ok((rebuilds, contacts))
}

/// A random law of kind `kind` (0 linear, 1 Hertz–Kuwabara–Kono with Mindlin, 2 linear with
/// rolling resistance), run through `compare`.
fn with_law<V: BallWall>(case: &Case, kind: u8) -> Result<(u64, usize), TestCaseError> {
    let mut g = rng::stream(case.seed, 1);
    let mut friction = |stiffness: TangentialStiffness| {
        let mu_s = g.random_range(0.1..0.8);
        let mu_d = mu_s * g.random_range(0.5..1.0);
        CundallStrack::new(stiffness, mu_s, mu_d)
            .unwrap()
            .with_damping(0.0, g.random_range(0.0..5.0))
            .unwrap()
    };
    let linear = |k: f64, gamma: f64| {
        LinearSpringDashpot::mass_scaled(k, gamma, LinearVariant::Clipped).unwrap()
    };
    match kind {
        0 => {
            let law = Frictional::new(
                linear(1e3, 10.0),
                friction(TangentialStiffness::Constant(250.0)),
            );
            let wall = Frictional::new(
                linear(1.5e3, 5.0),
                friction(TangentialStiffness::Constant(400.0)),
            );
            compare::<V, _>(case, law, wall)
        }
        1 => {
            let hkk = |e: f64| HertzKuwabaraKono::new(e, 2e-3).unwrap();
            let law = Frictional::new(hkk(3e4), friction(TangentialStiffness::Mindlin(1e4)));
            let wall = Frictional::new(hkk(5e4), friction(TangentialStiffness::Mindlin(2e4)));
            compare::<V, _>(case, law, wall)
        }
        _ => {
            let law = Frictional::new(
                linear(1e3, 10.0),
                friction(TangentialStiffness::Constant(250.0)),
            );
            let wall = Frictional::new(
                linear(1e3, 20.0),
                friction(TangentialStiffness::Constant(300.0)),
            );
            let law = RollingResistance::constant_torque(law, 0.1).unwrap();
            let wall = RollingResistance::constant_torque(wall, 0.05).unwrap();
            compare::<V, _>(case, law, wall)
        }
    }
}

proptest! {
    // Fixed draws: the same 32 scenes on every run, so a failure reproduces.
    #![proptest_config(ProptestConfig {
        cases: 32,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x736f_6674),
        ..ProptestConfig::default()
    })]

    #[test]
    fn forces_and_torques_equal_the_brute_force_reference(
        seed in any::<u64>(),
        three_d in any::<bool>(),
        kind in 0..3u8,
        periodic in 0..8u8,
        sheared in any::<bool>(),
        walls in 0..4u8,
    ) {
        let case = Case {
            seed,
            periodic: [periodic & 1 != 0, periodic & 2 != 0, periodic & 4 != 0],
            sheared,
            walls,
        };
        let (rebuilds, contacts) = if three_d {
            with_law::<DVec3>(&case, kind)?
        } else {
            with_law::<DVec2>(&case, kind)?
        };
        // The case must exercise what it claims: contacts, and list rebuilds under way.
        prop_assert!(contacts > 0, "no contacts in {case:?}");
        prop_assert!(rebuilds >= 2, "{rebuilds} rebuilds in {case:?}");
    }
}

#[test]
fn contact_forces_across_the_sliding_boundary() {
    // Box 6 × 6 (2D), periodic, sheared at γ̇ = 0.5 along x with gradient along y: the image of
    // a particle one period up sits offset(t) = γ̇ L_y t further along x and moves γ̇ L_y = 3
    // faster. Particle 1 near the bottom; particle 0 near the top touches the image of 1 at
    // +L_y, their line of centres at 45° (overlap 0.01), and moves at 3 x̂, with that image.
    // Both are so heavy (10¹⁵) that the contact force does not move them measurably
    // (displacement ≲ F t²/m = 4e-14 over the run). So the contact stays as placed: the force
    // on 0 is k ξ along the normal, exactly, for the whole run — while the offset grows by a
    // full period and particle 0 crosses the x boundary. A shift off its time, or a missing
    // velocity jump, would change the overlap, or feed the dashpot (γ = 20: 42 per unit of
    // closing speed) and the tangential spring (k_t = 300).
    let (l, rate, a, overlap) = (6.0, 0.5, 0.5, 0.01);
    let dist = 2.0 * a - overlap;
    let n = DVec2::new(1.0, 1.0).normalize();
    let x1 = DVec2::new(1.0, 0.6);
    let x0 = x1 + DVec2::new(0.0, l) - n * dist;
    let law = Frictional::new(
        LinearSpringDashpot::new(1e3, 20.0, LinearVariant::Tensile).unwrap(),
        CundallStrack::new(TangentialStiffness::Constant(300.0), 0.5, 0.5).unwrap(),
    );
    let particle = |x: DVec2, v: DVec2| ParticleInit::new(x, a).velocity(v).mass(Mass::Given(1e15));
    let scene = Scene::<DVec2, Spinning>::builder()
        .domain(DVec2::ZERO, DVec2::splat(l))
        .periodic([true, true])
        .lees_edwards(rate, 0, 1)
        .particle(particle(x0, DVec2::new(rate * l, 0.0)))
        .particle(particle(x1, DVec2::ZERO))
        .build()
        .unwrap();
    let mut engine = SoftEngine::builder(scene, law, 1e-3)
        .integrator(SymplecticEuler)
        .build()
        .unwrap();
    // The normal from the image (second body) to particle 0 is −n.
    let expected = -n * (1e3 * overlap);
    for k in 1..=10 {
        engine.advance_to(0.2 * f64::from(k)).unwrap();
        let f = engine.forces()[0];
        assert!(
            (f - expected).length() < 1e-9 * expected.length(),
            "t = {}: force {f:?}, expected {expected:?}",
            engine.time()
        );
        assert!((engine.forces()[1] + f).length() < 1e-12 * f.length());
    }
    eprintln!(
        "across the sliding boundary: force {:?} after a full period of offset, expected {expected:?}",
        engine.forces()[0]
    );
}

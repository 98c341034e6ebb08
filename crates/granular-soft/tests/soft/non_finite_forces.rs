//! A contact force that turns NaN stops the run at the step that produced it, naming the
//! particle and the force, for particle–particle and particle–wall contacts alike: the engine
//! is left at the last good step, where every column is finite and the overlap has not yet
//! passed the law's threshold, and a retry fails alike.

use glam::DVec3;
use granular_core::Spinning;
use granular_scene::wall::{Plane, SceneWall};
use granular_scene::{Engine, Mass, ParticleInit, Scene};
use granular_soft::law::{
    ContactForce, Kinematics, LinearSpringDashpot, LinearVariant, PairProperties, Response,
    Stiffness,
};
use granular_soft::{SoftEngine, SoftError};

/// A linear spring whose normal force turns NaN once the overlap exceeds a threshold.
#[derive(Debug, Clone, Copy)]
struct PoisonedForce {
    normal: LinearSpringDashpot,
    threshold: f64,
}

type Linear = LinearSpringDashpot;

impl ContactForce<DVec3, Spinning> for PoisonedForce {
    type History = ();
    const TANGENTIAL: bool = false;

    fn force(&self, c: &Kinematics<DVec3>, h: &mut (), dt: f64) -> Response<DVec3> {
        let mut r = <Linear as ContactForce<DVec3, Spinning>>::force(&self.normal, c, h, dt);
        if c.overlap > self.threshold {
            r.normal = f64::NAN;
        }
        r
    }

    fn elastic_energy(&self, overlap: f64, pair: &PairProperties, h: &()) -> f64 {
        <Linear as ContactForce<DVec3, Spinning>>::elastic_energy(&self.normal, overlap, pair, h)
    }

    fn contact_time(&self, pair: &PairProperties, speed: f64) -> Option<f64> {
        <Linear as ContactForce<DVec3, Spinning>>::contact_time(&self.normal, pair, speed)
    }

    fn stiffness(&self, overlap: f64, pair: &PairProperties) -> Stiffness {
        <Linear as ContactForce<DVec3, Spinning>>::stiffness(&self.normal, overlap, pair)
    }

    fn swap_bodies((): ()) {}
}

// k = 1e4, m* = 1/2 (pair) or 1 (wall), v = 0.5: the peak overlap v/ω₀ is 3.5e-3 or 5e-3,
// so the overlap passes the threshold 1e-3 on the way in, one step of v dt = 5e-5 at a time.
const THRESHOLD: f64 = 1e-3;
const DT: f64 = 1e-4;
const SPEED: f64 = 0.5;

fn law() -> PoisonedForce {
    PoisonedForce {
        normal: LinearSpringDashpot::new(1e4, 0.0, LinearVariant::Tensile).unwrap(),
        threshold: THRESHOLD,
    }
}

/// Runs to t = 10, expects the error at the step whose overlap first passed the threshold
/// and returns it with the overlap at the last good step.
fn fails_at_the_first_bad_step(
    mut engine: SoftEngine<DVec3, Spinning, PoisonedForce>,
    overlap: impl Fn(&SoftEngine<DVec3, Spinning, PoisonedForce>) -> f64,
) -> (usize, f64) {
    let e = engine.advance_to(10.0).unwrap_err();
    let SoftError::NonFinite {
        index,
        time,
        quantity,
    } = e
    else {
        panic!("{e}");
    };
    eprintln!("poisoned force: the {quantity} of particle {index} at t = {time}");
    assert_eq!(quantity, "force");
    // The engine stands at the step before the bad one, with every column finite.
    assert!((engine.time() - (time - DT)).abs() < 1e-12, "{time}");
    let p = engine.scene().particles();
    assert!(p.positions().iter().all(|x| x.is_finite()));
    assert!(p.velocities().iter().all(|v| v.is_finite()));
    // There the overlap is at most the threshold, and the next step (an approach of at most
    // v dt) takes it past.
    let last = overlap(&engine);
    assert!(last <= THRESHOLD, "overlap {last} at the last good step");
    assert!(
        last + SPEED * DT > THRESHOLD,
        "overlap {last} at the last good step"
    );
    let Err(SoftError::NonFinite { time: t2, .. }) = engine.advance_to(10.0) else {
        panic!("the retry did not fail alike");
    };
    assert_eq!(t2.to_bits(), time.to_bits());
    (index, time)
}

#[test]
fn a_nan_pair_force_stops_the_run_naming_the_particle() {
    // Sphere 1 at rest at x = 3, sphere 0 approaching from x = 0 at v: contact at t = 4.
    let scene = Scene::<DVec3, Spinning>::builder()
        .particle(
            ParticleInit::new(DVec3::ZERO, 0.5)
                .velocity(DVec3::new(SPEED, 0.0, 0.0))
                .mass(Mass::Given(1.0)),
        )
        .particle(ParticleInit::new(DVec3::new(3.0, 0.0, 0.0), 0.5).mass(Mass::Given(1.0)))
        .build()
        .unwrap();
    let engine = SoftEngine::builder(scene, law(), DT)
        .spatial_order(false)
        .build()
        .unwrap();
    let (index, time) = fails_at_the_first_bad_step(engine, |e| {
        let x = e.scene().particles().positions();
        1.0 - (x[1] - x[0]).length()
    });
    assert!(index <= 1);
    assert!(time > 4.0 && time < 4.01, "{time}");
}

#[test]
fn a_nan_wall_force_stops_the_run_naming_the_particle() {
    // A sphere 2 above a floor, moving down at v (no gravity): contact at t = 3.
    let scene = Scene::<DVec3, Spinning>::builder()
        .wall(SceneWall::new(Plane::new(DVec3::ZERO, DVec3::Z).unwrap()))
        .particle(
            ParticleInit::new(DVec3::new(0.0, 0.0, 2.0), 0.5)
                .velocity(DVec3::new(0.0, 0.0, -SPEED))
                .mass(Mass::Given(1.0)),
        )
        .build()
        .unwrap();
    let engine = SoftEngine::builder(scene, law(), DT).build().unwrap();
    let (index, time) =
        fails_at_the_first_bad_step(engine, |e| 0.5 - e.scene().particles().positions()[0].z);
    assert_eq!(index, 0);
    assert!(time > 3.0 && time < 3.01, "{time}");
}

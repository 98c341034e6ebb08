//! A run that fails leaves the engine at its last good step: the scene, the time and the
//! forces are those of a fresh engine advanced to that step (bitwise: the same arithmetic), and
//! a retry fails again in the same way. Non-finite values in any state column (the angular
//! velocity included) stop the run at the first step that produced them, naming the particle.

use glam::{DVec2, DVec3};
use granular_core::Spinning;
use granular_scene::{Engine, Mass, ParticleInit, Scene};
use granular_soft::law::{
    ContactForce, Kinematics, LinearSpringDashpot, LinearVariant, PairProperties, Response,
    Stiffness,
};
use granular_soft::{SoftEngine, SoftError};

fn pair(speed: f64) -> Scene<DVec2> {
    Scene::<DVec2>::builder()
        .particle(
            ParticleInit::new(DVec2::new(-0.5, 0.0), 0.5)
                .velocity(DVec2::new(0.5 * speed, 0.0))
                .mass(Mass::Given(1.0)),
        )
        .particle(
            ParticleInit::new(DVec2::new(0.5, 0.0), 0.5)
                .velocity(DVec2::new(-0.5 * speed, 0.0))
                .mass(Mass::Given(1.0)),
        )
        .build()
        .unwrap()
}

#[test]
fn overlap_too_large_leaves_the_last_good_step_and_a_retry_fails_alike() {
    // A soft spring hit hard (as in bad_input): the overlap passes 0.3 of the radius.
    let law = LinearSpringDashpot::new(1e2, 0.0, LinearVariant::Tensile).unwrap();
    let dt = 1e-3;
    let mut engine = SoftEngine::builder(pair(5.0), law, dt).build().unwrap();
    let first = engine.advance_to(1.0).unwrap_err();
    let SoftError::OverlapTooLarge { time, overlap, .. } = first else {
        panic!("{first}");
    };
    // The failed step ended at `time`; the engine stands one step before it.
    assert!(
        (engine.time() - (time - dt)).abs() < 1e-12,
        "engine at {}, failure at {time}",
        engine.time()
    );
    let mut fresh = SoftEngine::builder(pair(5.0), law, dt).build().unwrap();
    fresh.advance_to(engine.time()).unwrap();
    let (a, b) = (engine.scene().particles(), fresh.scene().particles());
    assert_eq!(a.positions(), b.positions());
    assert_eq!(a.velocities(), b.velocities());
    assert_eq!(engine.forces(), fresh.forces());
    // The last good step is within the allowed overlap.
    let gap = (a.positions()[1] - a.positions()[0]).length() - 1.0;
    assert!(-gap <= 0.3 * 0.5, "overlap {} at the last good step", -gap);
    // Retrying reproduces the failure exactly, from the same state.
    let again = engine.advance_to(1.0).unwrap_err();
    match again {
        SoftError::OverlapTooLarge {
            time: t2,
            overlap: o2,
            ..
        } => assert!(
            t2.to_bits() == time.to_bits() && o2.to_bits() == overlap.to_bits(),
            "{t2} {o2} vs {time} {overlap}"
        ),
        other => panic!("{other}"),
    }
    assert_eq!(
        engine.scene().particles().positions(),
        fresh.scene().particles().positions()
    );
}

/// A normal spring whose rolling torque turns NaN once the overlap exceeds a threshold: only
/// the angular velocities are poisoned, positions and velocities stay finite.
#[derive(Debug, Clone, Copy)]
struct PoisonedSpin {
    normal: LinearSpringDashpot,
    threshold: f64,
}

impl ContactForce<DVec3, Spinning> for PoisonedSpin {
    type History = ();
    const TANGENTIAL: bool = false;
    const ROLLING: bool = true;

    fn force(&self, c: &Kinematics<DVec3>, h: &mut (), dt: f64) -> Response<DVec3> {
        let mut r =
            <LinearSpringDashpot as ContactForce<DVec3, Spinning>>::force(&self.normal, c, h, dt);
        if c.overlap > self.threshold {
            r.rolling_torque = DVec3::splat(f64::NAN);
        }
        r
    }

    fn elastic_energy(&self, overlap: f64, pair: &PairProperties, h: &()) -> f64 {
        <LinearSpringDashpot as ContactForce<DVec3, Spinning>>::elastic_energy(
            &self.normal,
            overlap,
            pair,
            h,
        )
    }

    fn contact_time(&self, pair: &PairProperties, speed: f64) -> Option<f64> {
        <LinearSpringDashpot as ContactForce<DVec3, Spinning>>::contact_time(
            &self.normal,
            pair,
            speed,
        )
    }

    fn stiffness(&self, overlap: f64, pair: &PairProperties) -> Stiffness {
        <LinearSpringDashpot as ContactForce<DVec3, Spinning>>::stiffness(
            &self.normal,
            overlap,
            pair,
        )
    }

    fn swap_bodies((): ()) {}
}

#[test]
fn a_non_finite_angular_velocity_stops_the_run_naming_the_particle() {
    // Particle 1 at rest, particle 0 hits it; spin poisoned once the overlap passes 1e-3
    // (the peak overlap is v/ω₀ = 0.5 √(0.5/1e4) ≈ 3.5e-3).
    let scene = Scene::<DVec3, Spinning>::builder()
        .particle(ParticleInit::new(DVec3::new(5.0, 0.0, 0.0), 0.5).mass(Mass::Given(1.0)))
        .particle(ParticleInit::new(DVec3::new(3.0, 0.0, 0.0), 0.5).mass(Mass::Given(1.0)))
        .particle(
            ParticleInit::new(DVec3::new(0.0, 0.0, 0.0), 0.5)
                .velocity(DVec3::new(0.5, 0.0, 0.0))
                .mass(Mass::Given(1.0)),
        )
        .build()
        .unwrap();
    let law = PoisonedSpin {
        normal: LinearSpringDashpot::new(1e4, 0.0, LinearVariant::Tensile).unwrap(),
        threshold: 1e-3,
    };
    let dt = 1e-4;
    let mut engine = SoftEngine::builder(scene, law, dt)
        .spatial_order(false)
        .build()
        .unwrap();
    let e = engine.advance_to(10.0).unwrap_err();
    let SoftError::NonFinite { index, time, .. } = &e else {
        panic!("{e}");
    };
    eprintln!("poisoned spin: {e}");
    assert!(*index == 1 || *index == 2, "{e}");
    assert!(e.to_string().contains("torque"), "{e}");
    // At the last good step every column is finite, and the overlap is below the threshold
    // plus one step's approach (v dt = 5e-5).
    assert!((engine.time() - (time - dt)).abs() < 1e-12);
    let p = engine.scene().particles();
    assert!(p.omegas().iter().all(|w| w.is_finite()));
    assert!(p.positions().iter().all(|x| x.is_finite()));
    let gap = (p.positions()[2] - p.positions()[1]).length() - 1.0;
    assert!(-gap <= 1e-3 + 1e-4, "overlap {}", -gap);
    // Contact begins at t = 4 (gap 2 closed at 0.5); the overlap passes 1e-3 soon after.
    assert!(*time > 4.0 && *time < 4.01, "{time}");
    let Err(SoftError::NonFinite { time: t2, .. }) = engine.advance_to(10.0) else {
        panic!("the retry did not fail alike");
    };
    assert_eq!(t2.to_bits(), time.to_bits());
}

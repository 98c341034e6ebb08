//! FCLIB files: a step's local problem written and read back is the same problem, bit for
//! bit (W's storage, q, μ, the info, the solution and the guesses), in 2D and 3D; bad files
//! give errors that name the file and the dataset.

use std::path::PathBuf;

use granular_contact::{
    ContactDynamics, ContactError, LocalProblem, NewtonCoulomb, Reactions, Settings, export_fclib,
    import_fclib,
};
use granular_core::Spinning;
use granular_core::glam::{DVec2, DVec3};
use granular_scene::wall::{AxisBox, ParryVector, SceneWall};
use granular_scene::{ParticleInit, Scene};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("granular-contact-fclib-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// A small frictional pile of `n` bodies, stepped until it has contacts.
fn pile_problem<V: ParryVector>(n: usize) -> LocalProblem {
    let side = 2.2 * n as f64;
    let scene = Scene::<V, Spinning>::builder()
        .gravity(V::from_fn(|k| if k == 1 { -10.0 } else { 0.0 }))
        .wall(SceneWall::new(
            AxisBox::new(V::ZERO, V::splat(side)).unwrap(),
        ))
        .particles((0..n).map(|k| {
            let x = V::from_fn(|c| match c {
                0 => 1.05 + 0.3 * k as f64,
                1 => 1.05 + 2.1 * k as f64,
                _ => 1.1,
            });
            ParticleInit::new(x, 1.0)
        }))
        .build()
        .unwrap();
    let law = NewtonCoulomb::constant(0.0, 0.4).unwrap();
    let mut engine = ContactDynamics::builder(scene, law, Settings::new(0.01))
        .build()
        .unwrap();
    for _ in 0..100 {
        engine.step().unwrap();
    }
    engine.local_problem().unwrap()
}

fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

fn assert_bitwise_equal(a: &LocalProblem, b: &LocalProblem) {
    assert_eq!((a.dim, a.w.m, a.w.n), (b.dim, b.w.m, b.w.n));
    assert_eq!((&a.w.p, &a.w.i), (&b.w.p, &b.w.i));
    assert_eq!(bits(&a.w.x), bits(&b.w.x));
    assert_eq!(bits(&a.q), bits(&b.q));
    assert_eq!(bits(&a.mu), bits(&b.mu));
    assert_eq!(a.info, b.info);
    let reactions = |p: &LocalProblem| {
        p.solution
            .iter()
            .chain(&p.guesses)
            .map(|r| (bits(&r.r), bits(&r.u)))
            .collect::<Vec<_>>()
    };
    assert_eq!(reactions(a), reactions(b));
    assert_eq!(a.guesses.len(), b.guesses.len());
}

fn round_trip<V: ParryVector>(name: &str) {
    let mut problem = pile_problem::<V>(6);
    assert!(problem.contacts() > 5, "{} contacts", problem.contacts());
    let zero = vec![0.0; problem.q.len()];
    problem.guesses = vec![Reactions {
        u: problem.q.clone(),
        r: zero,
    }];
    let path = scratch(name);
    export_fclib(&path, &problem).unwrap();
    let back = import_fclib(&path).unwrap();
    assert_bitwise_equal(&problem, &back);
    assert_eq!(back.dim, V::DIM);
}

#[test]
fn a_step_problem_survives_the_file_bit_for_bit_2d() {
    round_trip::<DVec2>("pile2.h5");
}

#[test]
fn a_step_problem_survives_the_file_bit_for_bit_3d() {
    round_trip::<DVec3>("pile3.h5");
}

#[test]
fn a_file_that_is_not_hdf5_names_itself() {
    let path = scratch("not_hdf5.h5");
    std::fs::write(&path, b"not an HDF5 file").unwrap();
    match import_fclib(&path) {
        Err(ContactError::Fclib { file, dataset, .. }) => {
            assert!(file.ends_with("not_hdf5.h5"), "{file}");
            assert_eq!(dataset, "/");
        }
        other => panic!("expected an FCLIB error, got {other:?}"),
    }
}

#[test]
fn an_invalid_problem_is_not_written() {
    let mut problem = pile_problem::<DVec2>(3);
    problem.q[0] = f64::NAN;
    let path = scratch("nan.h5");
    let err = export_fclib(&path, &problem).unwrap_err();
    assert!(err.to_string().contains("q[0]"), "{err}");
    assert!(err.to_string().contains("nan.h5"), "{err}");
}

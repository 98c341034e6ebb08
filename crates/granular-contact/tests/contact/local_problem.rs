//! The local problem of a step, u = W r + q, against references written without the
//! engine's code.
//!
//! - W equals H M⁻¹ Hᵀ built densely from the geometry: H maps the bodies' velocities and
//!   spins to each contact's relative velocity in its frame, u_α = e·(v_i − a_i ω_i × n −
//!   v_j − a_j ω_j × n), and the impulses act through Hᵀ (virtual work). Tolerance 10⁻¹³ of
//!   max|W|: each entry is a sum of a few products, so roundoff is a few ε of it.
//! - The engine's Gauss–Seidel from zero (at most 2000 sweeps, converged or not) and the problem's solve from zero sweep the same
//!   contacts in the same order, so the impulses agree to the roundoff of the sweeps
//!   (10⁻⁹ of max|r|, well above 100 sweeps × 10⁻¹⁵), and the sweep counts agree.
//! - The engine's reported residual equals the problem's residual of the engine's impulses
//!   (the two differ only in which roundoff-level contact errors they floor: 10⁻³ of the
//!   tolerance).
//!
//! Scenes: 3–14 frictional disks or spheres of radii in [0.4, 0.8] in a box, gravity 10 along
//! −y, e ∈ [0, 0.5], μ ∈ [0, 1], settled for 40 steps of h = 0.02.

use granular_contact::{ContactDynamics, LocalProblem, NewtonCoulomb, Partner, Settings};
use granular_core::glam::{DVec2, DVec3};
use granular_core::rand::RngExt;
use granular_core::{Spinning, rng};
use granular_scene::wall::{AxisBox, ParryVector, SceneWall};
use granular_scene::{Engine, ParticleInit, Scene};
use proptest::prelude::*;

const H: f64 = 0.02;

/// The defaults, with at most 2000 sweeps and a capped solve accepted: a jammed frictional
/// pile may converge slowly, and the checks hold for any number of sweeps.
fn settings() -> Settings {
    Settings::new(H)
        .max_iterations(2000)
        .accept_unconverged(true)
}

/// The dimension-specific bits of the reference.
trait Space: ParryVector {
    /// The contact frame (n, t₁[, t₂]) the docs define.
    fn frame(n: Self) -> Vec<Self>;
    /// Angular components per body.
    const SPIN: usize;
    /// The velocity −a (ω × n) of unit spin about axis k.
    fn spin_column(k: usize, n: Self, arm: f64) -> Self;
}

impl Space for DVec2 {
    fn frame(n: Self) -> Vec<Self> {
        vec![n, DVec2::new(-n.y, n.x)]
    }
    const SPIN: usize = 1;
    fn spin_column(_: usize, n: Self, arm: f64) -> Self {
        // ω ẑ × n = ω (−n_y, n_x).
        -DVec2::new(-n.y, n.x) * arm
    }
}

impl Space for DVec3 {
    fn frame(n: Self) -> Vec<Self> {
        // Duff, Burgess, Christensen, Hery, Kensler, Liani, Villemin (2017).
        let s = 1f64.copysign(n.z);
        let a = -1.0 / (s + n.z);
        let b = n.x * n.y * a;
        vec![
            n,
            DVec3::new(1.0 + s * n.x * n.x * a, s * b, -s * n.x),
            DVec3::new(b, s + n.y * n.y * a, -n.y),
        ]
    }
    const SPIN: usize = 3;
    fn spin_column(k: usize, n: Self, arm: f64) -> Self {
        -DVec3::AXES[k].cross(n) * arm
    }
}

/// A settled random pile and its engine, built with `settings`.
fn settled<V: Space>(seed: u64, settings: Settings) -> ContactDynamics<V, Spinning, NewtonCoulomb> {
    let mut r = rng::stream(seed, 7);
    let side = if V::DIM == 2 { 6.0 } else { 3.5 };
    let n = 3 + (r.random::<f64>() * 12.0) as usize;
    let mut placed: Vec<(V, f64)> = Vec::new();
    let mut tries = 0;
    while placed.len() < n && tries < 10_000 {
        tries += 1;
        let a = 0.4 + 0.4 * r.random::<f64>();
        let x = V::from_fn(|_| a + (side - 2.0 * a) * r.random::<f64>());
        if placed.iter().all(|&(y, b)| (x - y).length() > a + b + 0.01) {
            placed.push((x, a));
        }
    }
    let scene = Scene::<V, Spinning>::builder()
        .gravity(V::from_fn(|k| if k == 1 { -10.0 } else { 0.0 }))
        .wall(SceneWall::new(
            AxisBox::new(V::ZERO, V::splat(side)).unwrap(),
        ))
        .particles(placed.iter().map(|&(x, a)| ParticleInit::new(x, a)))
        .build()
        .unwrap();
    let law = NewtonCoulomb::constant(0.5 * r.random::<f64>(), r.random::<f64>()).unwrap();
    let mut engine = ContactDynamics::builder(scene, law, settings)
        .build()
        .unwrap();
    for _ in 0..40 {
        engine.step().unwrap();
    }
    engine
}

/// H M⁻¹ Hᵀ, dense, from the engine's contacts and the scene's bodies.
fn dense_delassus<V: Space>(engine: &ContactDynamics<V, Spinning, NewtonCoulomb>) -> Vec<Vec<f64>> {
    let p = engine.scene().particles();
    let per_body = V::DIM + V::SPIN;
    let dofs = per_body * p.len();
    let contacts = engine.contacts();
    let mut h = vec![vec![0.0; dofs]; V::DIM * contacts.len()];
    for (a, c) in contacts.iter().enumerate() {
        let frame = V::frame(c.normal());
        let mut side = |b: usize, sign: f64, row: usize, e: V| {
            for k in 0..V::DIM {
                h[row][per_body * b + k] = sign * e.get(k);
            }
            for k in 0..V::SPIN {
                h[row][per_body * b + V::DIM + k] =
                    e.dot(V::spin_column(k, c.normal(), p.radii()[b]));
            }
        };
        for (l, &e) in frame.iter().enumerate() {
            side(c.particle(), 1.0, V::DIM * a + l, e);
            if let Partner::Particle(j) = c.partner() {
                side(j, -1.0, V::DIM * a + l, e);
            }
        }
    }
    let inv_m: Vec<f64> = (0..dofs)
        .map(|d| {
            let b = d / per_body;
            if d % per_body < V::DIM {
                p.inv_masses()[b]
            } else {
                p.inv_inertia(b)
            }
        })
        .collect();
    let rows = h.len();
    (0..rows)
        .map(|x| {
            (0..rows)
                .map(|y| (0..dofs).map(|d| h[x][d] * inv_m[d] * h[y][d]).sum())
                .collect()
        })
        .collect()
}

fn dense(problem: &LocalProblem) -> Vec<Vec<f64>> {
    let w = &problem.w;
    let mut out = vec![vec![0.0; w.n]; w.m];
    for (col, ends) in w.p.windows(2).enumerate() {
        for k in ends[0]..ends[1] {
            out[w.i[k]][col] = w.x[k];
        }
    }
    out
}

fn max_abs(x: impl IntoIterator<Item = f64>) -> f64 {
    x.into_iter().map(f64::abs).fold(0.0, f64::max)
}

fn check_delassus<V: Space>(seed: u64) -> Result<(), TestCaseError> {
    let engine = settled::<V>(seed, settings());
    let problem = engine.local_problem().unwrap();
    let reference = dense_delassus(&engine);
    let got = dense(&problem);
    let scale = max_abs(reference.iter().flatten().copied()).max(1e-300);
    for (x, row) in reference.iter().enumerate() {
        for (y, &want) in row.iter().enumerate() {
            prop_assert!(
                (got[x][y] - want).abs() <= 1e-13 * scale,
                "W[{x}][{y}] = {} against {want}",
                got[x][y]
            );
        }
    }
    Ok(())
}

fn check_same_impulses<V: Space>(seed: u64) -> Result<(), TestCaseError> {
    let settings = settings().warm_start(false);
    let mut engine = settled::<V>(seed, settings);
    let report = engine.step().unwrap();
    let problem = engine.local_problem().unwrap();
    prop_assume!(problem.contacts() > 0);
    let engine_r = problem.solution.clone().unwrap().r;
    let solve = problem.solve(&settings, None).unwrap();
    let scale = max_abs(engine_r.iter().copied());
    let diff = max_abs(engine_r.iter().zip(&solve.reactions.r).map(|(a, b)| a - b));
    prop_assert!(diff <= 1e-9 * scale, "impulses differ by {diff} of {scale}");
    prop_assert_eq!(solve.converged, report.converged);
    prop_assert!(
        solve.sweeps.abs_diff(report.iterations) <= 1,
        "{} sweeps against the engine's {}",
        solve.sweeps,
        report.iterations
    );
    Ok(())
}

fn check_residual<V: Space>(seed: u64) -> Result<(), TestCaseError> {
    let settings = settings();
    let mut engine = settled::<V>(seed, settings);
    let report = engine.step().unwrap();
    let problem = engine.local_problem().unwrap();
    let r = problem.solution.clone().unwrap().r;
    let residual = problem.residual_of(&r).unwrap();
    prop_assert!(
        (residual - report.residual).abs() <= 1e-3 * settings.tolerance_value(),
        "residual {residual} against the engine's {}",
        report.residual
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn delassus_operator_is_h_m_inverse_h_transpose_2d(seed in 0u64..1_000_000) {
        check_delassus::<DVec2>(seed)?;
    }

    #[test]
    fn delassus_operator_is_h_m_inverse_h_transpose_3d(seed in 0u64..1_000_000) {
        check_delassus::<DVec3>(seed)?;
    }

    #[test]
    fn problem_solve_gives_the_engine_impulses_2d(seed in 0u64..1_000_000) {
        check_same_impulses::<DVec2>(seed)?;
    }

    #[test]
    fn problem_solve_gives_the_engine_impulses_3d(seed in 0u64..1_000_000) {
        check_same_impulses::<DVec3>(seed)?;
    }

    #[test]
    fn engine_residual_is_the_problem_residual_of_its_impulses(seed in 0u64..1_000_000) {
        check_residual::<DVec2>(seed)?;
        check_residual::<DVec3>(seed)?;
    }
}

#[test]
fn diagonal_block_of_another_form_is_refused() {
    let w = granular_contact::SparseMatrix::from_triplets(
        2,
        2,
        vec![(0, 0, 1.0), (1, 1, 3.0), (0, 1, 0.5), (1, 0, 0.5)],
    );
    let problem = LocalProblem {
        dim: 2,
        w,
        q: vec![-1.0, 0.0],
        mu: vec![0.3],
        ..Default::default()
    };
    let err = problem.solve(&Settings::new(1.0), None).unwrap_err();
    assert!(err.to_string().contains("contact 0"), "{err}");
}

#[test]
fn inconsistent_sizes_are_refused() {
    let problem = LocalProblem {
        dim: 3,
        w: granular_contact::SparseMatrix::from_triplets(2, 2, vec![(0, 0, 1.0)]),
        q: vec![-1.0, 0.0],
        mu: vec![0.3],
        ..Default::default()
    };
    let err = problem.solve(&Settings::new(1.0), None).unwrap_err();
    assert!(err.to_string().contains("3D"), "{err}");
}

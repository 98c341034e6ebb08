//! The two solvers behind the solver seam, Gauss–Seidel and damped projected Jacobi, on the
//! same step of a 1000-disk pile: both must reach the same impulses.
//!
//! Reference: the frictionless impulses of a generic polydisperse 2D pile are unique (it is
//! isostatic: W has full rank on the loaded contacts), so two solves to a residual ε agree
//! to within ε times the conditioning; the velocities after the step are unique whatever
//! the rank (the projection of the free velocity onto the admissible set, Moreau 1988).

use std::time::Instant;

use granular_contact::{ContactDynamics, Frictionless, Partner, Settings, Solver};
use granular_core::glam::DVec2;
use granular_core::rand::RngExt;
use granular_core::{Spinless, rng};
use granular_scene::wall::{AxisBox, SceneWall};
use granular_scene::{Engine, ParticleInit, Scene};

type Pile = ContactDynamics<DVec2, Spinless, Frictionless>;

/// 1000 frictionless disks of radii in [0.8, 1] on a loose lattice 100 wide, settled for
/// 700 steps of h = 0.01 at tolerance 10⁻⁴ (the fall takes ≈ 650): a dense loaded pile.
fn settled_pile() -> Pile {
    let mut r = rng::stream(3, 0);
    let (n, width, spacing) = (1000usize, 100usize, 2.1);
    let rows = n.div_ceil(width);
    let hi = DVec2::new(spacing * width as f64, spacing * (rows as f64 + 2.0));
    let inits = (0..n).map(|k| {
        let (col, row) = ((k % width) as f64, (k / width) as f64);
        let radius = 0.8 + 0.2 * r.random::<f64>();
        let jitter = (spacing - 2.0 * radius) * (r.random::<f64>() - 0.5);
        ParticleInit::new(
            DVec2::new(spacing * (col + 0.5) + jitter, spacing * (row + 0.5)),
            radius,
        )
    });
    let scene = Scene::<DVec2>::builder()
        .gravity(DVec2::new(0.0, -1.0))
        .wall(SceneWall::new(AxisBox::new(DVec2::ZERO, hi).unwrap()))
        .particles(inits)
        .build()
        .unwrap();
    let settings = Settings::new(0.01)
        .tolerance(1e-4)
        .max_iterations(20_000)
        .position_correction(1e-6);
    let mut engine =
        ContactDynamics::builder(scene, Frictionless::constant(0.0).unwrap(), settings)
            .build()
            .unwrap();
    engine.advance_to(7.0).unwrap();
    engine
}

fn impulses(e: &Pile) -> Vec<((usize, Partner), f64)> {
    e.contacts()
        .iter()
        .map(|c| ((c.particle(), c.partner()), c.impulse().normal))
        .collect()
}

#[test]
fn gauss_seidel_and_jacobi_reach_the_same_impulses_on_a_1000_disk_pile() {
    let pile = settled_pile();
    let tolerance = 1e-8;
    let run = |solver: Solver, warm: bool| {
        let mut e = pile.clone();
        e.set_settings(
            Settings::new(0.01)
                .tolerance(tolerance)
                .max_iterations(1_000_000)
                .warm_start(warm)
                .solver(solver),
        )
        .unwrap();
        let start = Instant::now();
        let r = e.step().unwrap();
        (e, r, start.elapsed().as_secs_f64())
    };
    for warm in [true, false] {
        let (gs, r_gs, t_gs) = run(Solver::GaussSeidel, warm);
        let (jac, r_jac, t_jac) = run(Solver::Jacobi, warm);
        let (a, b) = (impulses(&gs), impulses(&jac));
        assert_eq!(a.len(), b.len());
        let norm = a.iter().map(|x| x.1 * x.1).sum::<f64>().sqrt();
        let diff = a
            .iter()
            .zip(&b)
            .map(|(x, y)| {
                assert_eq!(x.0, y.0);
                (x.1 - y.1).powi(2)
            })
            .sum::<f64>()
            .sqrt();
        let dv = gs
            .scene()
            .particles()
            .velocities()
            .iter()
            .zip(jac.scene().particles().velocities())
            .map(|(x, y)| (*x - *y).length())
            .fold(0.0, f64::max);
        eprintln!(
            "1000-disk pile, one step to 1e-8, warm start {warm}: {} contacts ({} loaded); Gauss–Seidel {} sweeps {:.1} ms, Jacobi {} sweeps {:.1} ms; impulses differ by {:.1e} relative, velocities by {:.1e} (g h = 1e-2)",
            r_gs.contacts,
            r_gs.sticking + r_gs.sliding,
            r_gs.iterations,
            t_gs * 1e3,
            r_jac.iterations,
            t_jac * 1e3,
            diff / norm,
            dv
        );
        assert!(r_gs.converged && r_jac.converged);
        // Two residuals of 10⁻⁸: the impulses agree to 10⁻⁸ times the conditioning of the
        // loaded network; 10⁻⁵ allows a conditioning of 10³.
        assert!(diff <= 1e-5 * norm, "impulses differ by {}", diff / norm);
        assert!(dv <= 1e-5 * 1e-2, "velocities differ by {dv}");
    }
}

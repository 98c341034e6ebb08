//! A resting column of N frictionless beads on a floor.
//!
//! Reference (docs/references.md §4): at rest each contact carries the weight above it, so over a
//! step of length h the impulse between bead i − 1 and bead i (the floor for i = 0) is
//! p_i = m g h (N − i), and nothing penetrates. Cold Gauss–Seidel needs O(N²) sweeps
//! (spectral radius cos²(π/(2N+1))); warm-started from the previous step it needs O(1).

use granular_contact::{ContactDynamics, Frictionless, Partner, Settings};
use granular_core::glam::DVec2;
use granular_scene::wall::{Plane, SceneWall};
use granular_scene::{Engine, Mass, ParticleInit, Scene};

const G: f64 = 9.81;
const A: f64 = 0.5;
const M: f64 = 2.0;
const H: f64 = 1e-3;

type Column = ContactDynamics<DVec2, granular_core::Spinless, Frictionless>;

fn column(n: usize, warm: bool, tolerance: f64) -> Column {
    column_with(
        n,
        Settings::new(H)
            .warm_start(warm)
            .tolerance(tolerance)
            .max_iterations(1_000_000),
    )
}

fn column_with(n: usize, settings: Settings) -> Column {
    let scene = Scene::<DVec2>::builder()
        .gravity(DVec2::new(0.0, -G))
        .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::Y).unwrap()))
        .particles((0..n).map(|i| {
            ParticleInit::new(DVec2::new(0.0, A + 2.0 * A * i as f64), A).mass(Mass::Given(M))
        }))
        .build()
        .unwrap();
    ContactDynamics::builder(scene, Frictionless::constant(0.0).unwrap(), settings)
        .build()
        .unwrap()
}

/// Impulse carried by the contact under bead i.
fn impulse_under(
    engine: &ContactDynamics<DVec2, granular_core::Spinless, Frictionless>,
    i: usize,
) -> f64 {
    engine
        .contacts()
        .iter()
        .find(|c| match c.partner() {
            Partner::Wall { .. } => c.particle() == i && i == 0,
            Partner::Particle(j) => j == i && c.particle() == i - 1,
        })
        .map_or(0.0, |c| c.impulse().normal)
}

#[test]
fn impulses_carry_the_weight_above() {
    let n = 20;
    let mut engine = column(n, true, 1e-12);
    let report = engine.advance_to(50.0 * H).unwrap();
    let mut worst: f64 = 0.0;
    for i in 0..n {
        let expected = M * G * H * (n - i) as f64;
        let error = (impulse_under(&engine, i) - expected).abs() / expected;
        worst = worst.max(error);
    }
    eprintln!(
        "column N = {n}: worst relative impulse error {worst:.2e}, max penetration {:.2e} a, last step {} iterations",
        report.max_penetration / A,
        report.last.iterations
    );
    assert!(
        worst < 1e-9,
        "impulses m g h (N − i): worst relative error {worst}"
    );
    assert!(report.max_penetration < 1e-9 * A);
    // Nothing moves.
    let v_max = engine
        .scene()
        .particles()
        .velocities()
        .iter()
        .map(|v| v.length())
        .fold(0.0, f64::max);
    assert!(v_max < 1e-9 * G * H, "{v_max}");
    assert_eq!(report.unconverged_steps, 0);
    assert_eq!(report.last.sliding + report.last.sticking, n);
}

#[test]
fn warm_start_keeps_iterations_bounded() {
    // Cold: every step costs O(N²) sweeps; warm: after the first (cold) step the median step
    // needs a handful of sweeps, whatever N.
    let mut cold_first = Vec::new();
    for n in [5usize, 10, 20, 40, 80] {
        let mut cold = column(n, false, 1e-8);
        let cold_report = cold.advance_to(5.0 * H).unwrap();
        let mut warm = column(n, true, 1e-8);
        let first = warm.step().unwrap().iterations;
        let mut later: Vec<usize> = (0..49).map(|_| warm.step().unwrap().iterations).collect();
        later.sort_unstable();
        let (median, max) = (later[later.len() / 2], later[later.len() - 1]);
        let mean = later.iter().sum::<usize>() as f64 / later.len() as f64;
        eprintln!(
            "column N = {n}: cold {} iterations/step (max over 5 steps); warm: first step {first}, then median {median}, mean {mean:.1}, max {max}",
            cold_report.max_iterations
        );
        cold_first.push(cold_report.max_iterations as f64);
        // O(1) at rest: a handful of sweeps, a small fraction of the cold cost.
        assert!(median <= 5, "warm start at rest: median {median} sweeps");
        assert!(
            mean < 0.1 * cold_report.max_iterations as f64,
            "warm mean {mean}"
        );
        assert_eq!(cold_report.unconverged_steps, 0);
    }
    // Cold cost grows like N² (docs/references.md §4): from N = 5 to 80, by more than 16^1.5.
    assert!(
        cold_first[4] / cold_first[0] > 16f64.powf(1.5),
        "{cold_first:?}"
    );
}

#[test]
fn frictional_column_of_spheres_in_3d() {
    // The same weights in 3D, with friction and spin on: the tangential impulses vanish by
    // symmetry and the normal ones are m g h (N − i).
    use granular_contact::NewtonCoulomb;
    use granular_core::Spinning;
    use granular_core::glam::DVec3;
    let n = 10;
    let scene = Scene::<DVec3, Spinning>::builder()
        .gravity(DVec3::new(0.0, -G, 0.0))
        .wall(SceneWall::new(Plane::new(DVec3::ZERO, DVec3::Y).unwrap()))
        .particles((0..n).map(|i| {
            ParticleInit::new(DVec3::new(0.0, A + 2.0 * A * i as f64, 0.0), A).mass(Mass::Given(M))
        }))
        .build()
        .unwrap();
    let settings = Settings::new(H).tolerance(1e-12).max_iterations(100_000);
    let mut engine =
        ContactDynamics::builder(scene, NewtonCoulomb::constant(0.0, 0.5).unwrap(), settings)
            .build()
            .unwrap();
    let report = engine.advance_to(20.0 * H).unwrap();
    let mut worst: f64 = 0.0;
    for c in engine.contacts() {
        let below = match c.partner() {
            Partner::Wall { .. } => 0,
            Partner::Particle(j) => j,
        };
        let expected = M * G * H * (n - below) as f64;
        worst = worst.max((c.impulse().normal - expected).abs() / expected);
        assert!(c.impulse().tangent.length() < 1e-12 * expected);
    }
    eprintln!(
        "3D frictional column N = {n}: worst relative impulse error {worst:.2e}, penetration {:.1e} a",
        report.max_penetration / A
    );
    assert!(worst < 1e-9);
    assert_eq!(report.last.sticking, n);
    assert!(report.max_penetration < 1e-9 * A);
}

#[test]
fn shuffled_and_over_relaxed_sweeps_reach_the_same_impulses() {
    // The frictionless column's impulses are unique, so every sweep order and relaxation
    // must find m g h (N − i). Over-relaxation at Young's optimum ω = 2/(1 + sin(π/(N+1)))
    // turns the O(N²) sweeps of Gauss–Seidel into O(N) on this tridiagonal problem.
    let n = 20;
    let cold = |settings: Settings| {
        let mut engine = column_with(n, settings);
        let r = engine.step().unwrap();
        assert!(r.converged);
        let worst = (0..n)
            .map(|i| {
                (impulse_under(&engine, i) - M * G * H * (n - i) as f64).abs()
                    / (M * G * H * (n - i) as f64)
            })
            .fold(0.0, f64::max);
        (r.iterations, worst)
    };
    let base = Settings::new(H)
        .warm_start(false)
        .tolerance(1e-10)
        .max_iterations(1_000_000);
    let omega = 2.0 / (1.0 + (std::f64::consts::PI / (n as f64 + 1.0)).sin());
    let (plain, e_plain) = cold(base);
    let (shuffled, e_shuffled) = cold(base.shuffle(11));
    let (sor, e_sor) = cold(base.relaxation(omega));
    let (under, e_under) = cold(base.relaxation(0.8));
    eprintln!(
        "column N = {n}, cold, to 1e-10: Gauss–Seidel {plain} sweeps, shuffled {shuffled}, SOR ω = {omega:.3} {sor}, ω = 0.8 {under}; worst impulse errors {e_plain:.1e} {e_shuffled:.1e} {e_sor:.1e} {e_under:.1e}"
    );
    for e in [e_plain, e_shuffled, e_sor, e_under] {
        assert!(e < 1e-7, "{e}");
    }
    assert!(sor * 5 < plain, "SOR {sor} vs Gauss–Seidel {plain}");
    assert!(under > plain, "under-relaxation is slower");
}

#[test]
fn penetration_bounds_hold_at_a_loose_tolerance() {
    // A cold column of 20 beads solved only to a residual of 10⁻²: alone the solve leaves
    // overlaps far above 10⁻⁹ a. The penetration criterion keeps sweeping until the
    // predicted end gaps are above −10⁻⁹ a, a lower bound of the true gaps (exact against the
    // floor, |d + δ| ≥ n·(d + δ) between beads); the projection instead moves the positions
    // afterwards. Both must leave at most 10⁻⁹ a, up to the roundoff of positions of order
    // 10 (10⁻¹⁵, i.e. 10⁻⁶ of the bound).
    let (n, depth) = (20, 1e-9 * A);
    let loose = Settings::new(H)
        .warm_start(false)
        .tolerance(1e-2)
        .max_iterations(1_000_000);
    let run = |settings: Settings| {
        let mut engine = column_with(n, settings);
        (0..5)
            .map(|_| engine.step().unwrap())
            .fold((0.0f64, 0.0f64, 0usize, 0usize), |acc, r| {
                (
                    acc.0.max(r.max_penetration),
                    acc.1.max(r.solver_penetration),
                    acc.2 + r.iterations,
                    acc.3 + r.correction_sweeps,
                )
            })
    };
    let alone = run(loose);
    let bounded = run(loose.penetration_tolerance(depth));
    let projected = run(loose.position_correction(depth));
    eprintln!(
        "column N = {n}, tolerance 1e-2, 5 cold steps, bound 1e-9 a: alone penetration {:.2e} a ({} sweeps); penetration criterion {:.2e} a ({} sweeps); projection {:.2e} a (solver left {:.2e} a, {} sweeps + {} projection sweeps)",
        alone.0 / A,
        alone.2,
        bounded.0 / A,
        bounded.2,
        projected.0 / A,
        projected.1 / A,
        projected.2,
        projected.3
    );
    assert!(
        alone.0 > 1e3 * depth,
        "the loose solve alone should overlap"
    );
    assert!(bounded.0 < depth * (1.0 + 1e-5), "{}", bounded.0 / A);
    assert!(projected.0 < depth * (1.0 + 1e-5), "{}", projected.0 / A);
    assert!(projected.3 > 0);
}

#[test]
fn overlaps_close_within_one_step_for_theta_one_and_one_half() {
    // A column whose beads overlap by 10⁻⁴ a (accepted at the start, then the tolerance is
    // tightened to the default 10⁻⁹ a): the step must reopen every overlap,
    // g_{k+1} = g_k + h((1 − θ)U_k + θU_{k+1}) ≥ 0, whatever θ. The exact solve leaves the
    // gaps at zero up to the roundoff of positions of order 10 (10⁻¹⁵, 10⁻⁶ of the bound).
    let (n, overlap) = (10usize, 1e-4 * A);
    for theta in [1.0, 0.5] {
        let scene = Scene::<DVec2>::builder()
            .gravity(DVec2::new(0.0, -G))
            .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::Y).unwrap()))
            .wall_tolerance(2.0 * overlap)
            .particles((0..n).map(|i| {
                let y = A - overlap + (2.0 * A - overlap) * i as f64;
                ParticleInit::new(DVec2::new(0.0, y), A).mass(Mass::Given(M))
            }))
            .build()
            .unwrap();
        let settings = Settings::new(H).theta(theta).tolerance(1e-12);
        let mut engine = ContactDynamics::builder(
            scene,
            Frictionless::constant(0.0).unwrap(),
            settings.overlap_tolerance(2.0 * overlap),
        )
        .build()
        .unwrap();
        engine.set_settings(settings).unwrap();
        let report = engine.step().unwrap();
        eprintln!(
            "column with overlaps 1e-4 a, θ = {theta}: after one step max penetration {:.2e} a",
            report.max_penetration / A
        );
        assert!(report.converged);
        assert!(
            report.max_penetration < 1e-9 * A,
            "θ = {theta}: {:.3e} a left",
            report.max_penetration / A
        );
    }
}

#[test]
fn shortened_last_step_starts_from_rescaled_impulses() {
    // advance_to ends on t with a step of h/2: the impulses at rest are m g h (N − i) per
    // step, so the previous step's, scaled by h_new/h_old, solve the short step at once —
    // and the next full step's from the short one's, scaled back. Unscaled they are off by
    // the whole impulse and cost as many sweeps as a cold start.
    let n = 20;
    let mut engine = column(n, true, 1e-10);
    engine.advance_to(20.0 * H).unwrap();
    let short = engine.advance_to(20.5 * H).unwrap();
    for i in 0..n {
        let expected = M * G * 0.5 * H * (n - i) as f64;
        let got = impulse_under(&engine, i);
        assert!(
            (got - expected).abs() < 1e-8 * expected,
            "{i}: {got} vs {expected}"
        );
    }
    let full = engine.advance_to(21.5 * H).unwrap();
    eprintln!(
        "column N = {n}: short last step {} sweeps, next full step {}",
        short.last.iterations, full.last.iterations
    );
    assert_eq!((short.steps, full.steps), (1, 1));
    assert!(short.last.iterations <= 5, "{}", short.last.iterations);
    assert!(full.last.iterations <= 5, "{}", full.last.iterations);
}

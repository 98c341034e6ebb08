//! 2D piles of frictional disks settling under gravity in a box.
//!
//! References: volume exclusion is exact in contact dynamics (Moreau 1994, Jean 1999): the
//! only overlap is the error of the solve, which the position projection removes
//! (post-stabilisation, Cline & Pai 2003; docs/theory.md), so the penetration stays below
//! a depth of 10⁻⁶ radii; the residual reaches the tolerance at every step; an
//! inelastic (e = 0), frictional pile loses its kinetic energy and comes to rest (no energy
//! source). The exact Moreau–Jean step with e = 0 is dissipative,
//! ΔE = Σ r·u⁺ − ½ rᵀWr ≤ 0 (docs/theory.md), and a pair correction of the positions keeps
//! the centre of mass, so the total energy never grows beyond the solver's error.

use granular_contact::{ContactDynamics, NewtonCoulomb, Settings};
use granular_core::glam::DVec2;
use granular_core::rand::RngExt;
use granular_core::{Spinning, rng};
use granular_scene::wall::{AxisBox, SceneWall};
use granular_scene::{Engine, ParticleInit, Scene, observables};

/// Smallest radius of the piles.
const A_MIN: f64 = 0.8;

/// `n` disks of radii in [0.8, 1] on a loose square lattice of spacing 2.1 in a box `width`
/// disks wide, jittered sideways so that the pile is disordered.
fn pile(n: usize, width: usize) -> Scene<DVec2, Spinning> {
    let mut rng = rng::stream(3, 0);
    let spacing = 2.1;
    let rows = n.div_ceil(width);
    let lo = DVec2::ZERO;
    let hi = DVec2::new(spacing * width as f64, spacing * (rows as f64 + 2.0));
    let inits = (0..n).map(|k| {
        let (col, row) = ((k % width) as f64, (k / width) as f64);
        let radius = A_MIN + (1.0 - A_MIN) * rng.random::<f64>();
        let jitter = (spacing - 2.0 * radius) * (rng.random::<f64>() - 0.5);
        ParticleInit::new(
            DVec2::new(spacing * (col + 0.5) + jitter, spacing * (row + 0.5)),
            radius,
        )
    });
    Scene::<DVec2, Spinning>::builder()
        .gravity(DVec2::new(0.0, -1.0))
        .wall(SceneWall::new(AxisBox::new(lo, hi).unwrap()))
        .particles(inits)
        .build()
        .unwrap()
}

/// Kinetic, rotational and potential energy (g = 1 along −y).
fn energies(engine: &ContactDynamics<DVec2, Spinning, NewtonCoulomb>) -> (f64, f64) {
    let p = engine.scene().particles();
    let kinetic = observables::kinetic_energy(p) + observables::rotational_energy(p);
    let potential: f64 = (0..p.len()).map(|i| p.mass(i) * p.positions()[i].y).sum();
    (kinetic, kinetic + potential)
}

/// What a settling run measured.
#[derive(Debug)]
struct Settled {
    penetration: f64,
    solver_penetration: f64,
    unconverged: usize,
    iterations: usize,
    correction_sweeps: usize,
    worst_gain: f64,
    peak: f64,
    last: f64,
}

fn settle(n: usize, width: usize, settings: Settings, steps: usize) -> Settled {
    let law = NewtonCoulomb::constant(0.0, 0.5).unwrap();
    let mut engine = ContactDynamics::builder(pile(n, width), law, settings)
        .build()
        .unwrap();
    let mut s = Settled {
        penetration: 0.0,
        solver_penetration: 0.0,
        unconverged: 0,
        iterations: 0,
        correction_sweeps: 0,
        worst_gain: 0.0,
        peak: 0.0,
        last: 0.0,
    };
    let mut previous_total = energies(&engine).1;
    for _ in 0..steps {
        let r = engine.step().unwrap();
        s.penetration = s.penetration.max(r.max_penetration);
        s.solver_penetration = s.solver_penetration.max(r.solver_penetration);
        s.unconverged += usize::from(!r.converged);
        s.iterations += r.iterations;
        s.correction_sweeps += r.correction_sweeps;
        let (kinetic, total) = energies(&engine);
        s.peak = s.peak.max(kinetic);
        s.worst_gain = s
            .worst_gain
            .max((total - previous_total) / previous_total.abs());
        previous_total = total;
    }
    s.last = energies(&engine).0;
    let r = engine.last_step();
    eprintln!(
        "pile N = {n}, h = {}, tol = {:e}: {steps} steps, {:.1} iterations/step, {:.1} correction sweeps/step, {} unconverged; max penetration {:.2e} a_min (solver alone {:.2e}); worst step energy gain {:.1e} (relative); kinetic energy peak {:.3e} → {:.3e}; last step: {} contacts, {} sticking, {} sliding, residual {:.1e}",
        settings.step(),
        settings.tolerance_value(),
        s.iterations as f64 / steps as f64,
        s.correction_sweeps as f64 / steps as f64,
        s.unconverged,
        s.penetration / A_MIN,
        s.solver_penetration / A_MIN,
        s.worst_gain,
        s.peak,
        s.last,
        r.contacts,
        r.sticking,
        r.sliding,
        r.residual
    );
    assert!(r.converged && r.residual <= settings.tolerance_value());
    s
}

#[test]
fn thousand_disk_pile_settles_without_penetration() {
    // 1000 disks, 100 wide and 10 deep. The solve stops at a residual of 10⁻³, which leaves
    // overlaps of ~10⁻⁴ a; the position projection removes them below 5·10⁻⁷ a_min.
    let settings = Settings::new(0.01)
        .tolerance(1e-3)
        .max_iterations(5000)
        .position_correction(5e-7 * A_MIN);
    let s = settle(1000, 100, settings, 3000);
    assert!(s.penetration < 1e-6 * A_MIN, "{}", s.penetration / A_MIN);
    // The projection had something to do: the solve alone leaves far more.
    assert!(s.solver_penetration > 1e-5 * A_MIN);
    assert_eq!(s.unconverged, 0, "every step reaches the tolerance");
    // Five decades of kinetic energy lost in 30 √(a/g) (the fall lasts ≈ 3).
    assert!(
        s.last < 1e-5 * s.peak,
        "kinetic energy {} of peak {}",
        s.last,
        s.peak
    );
    // No energy source: a step gains at most the solver's error, 10⁻³ of the impulses'
    // work m g h per step, far below 10⁻⁶ of the total.
    assert!(
        s.worst_gain < 1e-6,
        "energy gained in a step: {}",
        s.worst_gain
    );
}

#[test]
fn hundred_disk_pile_settles_at_a_tight_tolerance_alone() {
    // Without the projection the penetration is the solver's own: a tolerance of 10⁻⁵
    // keeps it below 10⁻⁶ a_min in a pile 4 deep.
    // Up to 1 % of the steps may stop at the cap: accepted, and counted.
    let settings = Settings::new(0.01)
        .tolerance(1e-5)
        .max_iterations(20_000)
        .accept_unconverged(true);
    let s = settle(100, 25, settings, 4000);
    assert!(s.penetration < 1e-6 * A_MIN, "{}", s.penetration / A_MIN);
    assert_eq!(s.correction_sweeps, 0);
    assert!(
        s.unconverged * 100 <= 4000,
        "{} steps did not converge",
        s.unconverged
    );
    assert!(
        s.worst_gain < 1e-7,
        "energy gained in a step: {}",
        s.worst_gain
    );
    assert!(
        s.last < 1e-6 * s.peak,
        "kinetic energy {} of peak {}",
        s.last,
        s.peak
    );
}

//! A heap poured onto a rough floor, and its angle of repose, by two methods.
//!
//! Frictional disks of radii uniform in [0.8, 1] (density 1, g = 1 along −y) stand in a
//! column (`columns` wide, on a loose jittered lattice) above the middle of a rough
//! floor — a row of immovable disks of radius ½, touching, so that grains cannot roll away
//! on it — and are released: the column empties onto the floor from the bottom up, like a
//! pour from a tube, and builds a heap between two far side walls. The same heap is built
//!
//! - by **contact dynamics** (granular-contact): rigid disks, Coulomb friction μ, e = 0,
//!   Moreau–Jean with θ = 1, solver tolerance `tolerance`, and the overlaps the inexact solve
//!   leaves removed each step by the position projection down to `correction` × a_min;
//!   it runs until the kinetic energy has fallen below 10⁻⁶ of its peak (or `t_max`);
//! - by **soft contacts** (granular-soft): Hertz normal force with Kuwabara–Kono damping
//!   (fitted to restitution `restitution` at unit impact speed) and a Mindlin tangential
//!   spring capped by Coulomb (μ_s = μ_d = μ), Young's modulus `young`, ν = 0.3, velocity
//!   Verlet with dt = t_c/25 at the fastest impact; it runs until the kinetic energy has
//!   fallen below 10⁻⁵ of its peak (or `t_max`), writing a VTK snapshot every `snapshot_every`.
//!
//! **Angle of repose** (one method for both): the free surface is the top y + a of the
//! highest grain in bins one diameter (2) wide, measured above the floor's top. From the
//! highest bin the surface is followed outwards on each side while it stays above 20 % of
//! the heap's height H; the bins of that flank between 0.2 H and 0.8 H (the rounded top and
//! the foot excluded) are fitted by least squares, h = c + s x, and the flank's angle is
//! atan |s|, with the standard error of the slope carried to the angle. The reported angle
//! is the mean of the two flanks. Rigid disks have no rolling resistance, so this is the
//! angle of a heap of round grains held by sliding friction alone (lower than sand's). The
//! angle of a poured heap also depends on how hard the stream lands: grains that arrive fast
//! run further down the flanks, so a taller (narrower) column leaves a flatter heap — 600
//! grains give 9.9° (contact) and 6.8° (soft) from a column 20 wide (falls of ≈ 60 a), 13.1°
//! and 14.4° from one 40 wide (≈ 30 a).

use std::fmt::Write as _;
use std::path::Path;
use std::str::FromStr;
use std::time::Instant;

use granular::contact::{self, ContactDynamics, Settings};
use granular::core::rand::RngExt;
use granular::core::{Spinning, rng};
use granular::prelude::*;
use granular::scene::wall::AxisBox;
use granular::scene::{Mass, Particles, io, observables};
use granular::soft::law::{
    CundallStrack, Frictional as SoftFrictional, HertzKuwabaraKono, PairProperties,
    TangentialStiffness,
};
use granular::soft::{SoftEngine, timestep};

use crate::{Report, svg};

/// Which method builds the heap.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Non-smooth contact dynamics of rigid disks.
    Contact,
    /// Soft Hertz–Mindlin contacts.
    Soft,
    /// Both, one after the other, on the same pour.
    Both,
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Contact => "contact",
            Self::Soft => "soft",
            Self::Both => "both",
        })
    }
}

impl FromStr for Method {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "contact" => Ok(Self::Contact),
            "soft" => Ok(Self::Soft),
            "both" => Ok(Self::Both),
            other => Err(format!(
                "--method must be contact, soft or both, not {other:?}"
            )),
        }
    }
}

/// Options of the scene.
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct Options {
    /// Which method(s) to run.
    #[arg(long, default_value_t = Options::default().method)]
    pub method: Method,
    /// Poured grains.
    #[arg(long = "particles", default_value_t = Options::default().n)]
    pub n: usize,
    /// Coulomb friction coefficient of every contact (grains and floor).
    #[arg(long = "friction", default_value_t = Options::default().mu)]
    pub mu: f64,
    /// Width of the pouring column, in grains; 0 picks √(2.5 n), a column 2.5 times wider
    /// than tall, whose fall (≈ 2.1 √(n/2.5) a) stays moderate.
    #[arg(long, default_value_t = Options::default().columns)]
    pub columns: usize,
    /// Seed of the radii and the jitter.
    #[arg(long, default_value_t = Options::default().seed)]
    pub seed: u64,
    /// Longest simulated time of each run (in √(a/g)).
    #[arg(long = "t-end", default_value_t = Options::default().t_max)]
    pub t_max: f64,
    /// Contact dynamics: time step.
    #[arg(long = "contact-step", default_value_t = Options::default().h)]
    pub h: f64,
    /// Contact dynamics: solver tolerance (relative residual, docs/theory.md).
    #[arg(long, default_value_t = Options::default().tolerance)]
    pub tolerance: f64,
    /// Contact dynamics: deepest overlap left after the position projection, in units of
    /// the smallest radius.
    #[arg(long, default_value_t = Options::default().correction)]
    pub correction: f64,
    /// Soft: Young's modulus of the grains (in ρ g a).
    #[arg(long, default_value_t = Options::default().young)]
    pub young: f64,
    /// Soft: restitution at unit impact speed (Kuwabara–Kono damping fitted to it).
    #[arg(long, default_value_t = Options::default().restitution)]
    pub restitution: f64,
    /// Soft: simulated time between VTK snapshots (0: only the final state).
    #[arg(long, default_value_t = Options::default().snapshot_every)]
    pub snapshot_every: f64,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            method: Method::Both,
            n: 600,
            mu: 0.5,
            columns: 0,
            seed: 1,
            t_max: 150.0,
            h: 0.01,
            tolerance: 1e-3,
            correction: 1e-6,
            young: 1e5,
            restitution: 0.5,
            snapshot_every: 5.0,
        }
    }
}

impl Options {
    /// A short version for the tour: 150 grains each way, a few seconds.
    #[must_use]
    pub fn tour() -> Self {
        Self {
            n: 150,
            snapshot_every: 10.0,
            ..Self::default()
        }
    }

    /// Checks the options the engines do not check themselves (μ, the step, the
    /// tolerance, the correction and e are checked by the engines, whose errors name them).
    ///
    /// # Errors
    /// The first option out of range, with its value.
    pub fn validate(&self) -> Result<(), String> {
        if self.n == 0 {
            return Err("--particles must be at least 1".into());
        }
        if !(self.snapshot_every.is_finite() && self.snapshot_every >= 0.0) {
            return Err(format!(
                "--snapshot-every must be a time ≥ 0, not {}",
                self.snapshot_every
            ));
        }
        if !(self.young.is_finite() && self.young > 0.0) {
            return Err(format!("--young must be positive, not {}", self.young));
        }
        if !(self.t_max.is_finite() && self.t_max > 0.0) {
            return Err(format!("--t-end must be positive, not {}", self.t_max));
        }
        Ok(())
    }
}

/// Runs the scene: `pile_contact.svg`, `pile_soft.svg`, the surface profiles
/// `profile_contact.csv` / `profile_soft.csv`, `steps_contact.csv`, and the soft run's
/// `soft_NNNN.vtk` snapshots into `out`.
///
/// # Errors
/// Invalid options (as the engines' errors), or a file that cannot be written.
pub fn run(options: &Options, out: &Path) -> Result<Report, Box<dyn std::error::Error>> {
    let pour = Pour::new(options);
    let mut report = Report::new();
    report
        .line("grains", options.n)
        .num("drop_height", pour.drop, 3)
        .num("mu", options.mu, 3)
        .line("column_width_grains", pour.columns)
        .num("floor_width", pour.hi.x, 4);
    if options.method != Method::Soft {
        run_contact(options, &pour, out, &mut report)?;
    }
    if options.method != Method::Contact {
        run_soft(options, &pour, out, &mut report)?;
    }
    Ok(report)
}

/// Smallest grain radius.
const A_MIN: f64 = 0.8;
/// Radius of the immovable floor disks; their tops are at y = 2 × this.
const FLOOR_RADIUS: f64 = 0.5;
/// Lattice spacing of the pouring column.
const SPACING: f64 = 2.1;

/// The initial state shared by both methods.
struct Pour {
    floor: Vec<ParticleInit<DVec2>>,
    grains: Vec<ParticleInit<DVec2>>,
    hi: DVec2,
    /// Height of the highest grain's fall, for the fastest impact.
    drop: f64,
    /// Width of the column, in grains.
    columns: usize,
}

impl Pour {
    fn new(options: &Options) -> Self {
        let n = options.n;
        let columns = if options.columns == 0 {
            ((2.5 * n as f64).sqrt().round() as usize).max(1)
        } else {
            options.columns
        }
        .min(n);
        let rows = n.div_ceil(columns);
        // The heap's base for a 20° angle at packing fraction 0.8: the floor is 1.6 times
        // wider, so that the foot never reaches the side walls.
        let mean_area = std::f64::consts::PI * (1.0 - A_MIN.powi(3)) / (3.0 * (1.0 - A_MIN));
        let heap_area = n as f64 * mean_area / 0.8;
        let base = (4.0 * heap_area / 20f64.to_radians().tan()).sqrt();
        let width = (1.6 * base).max(SPACING * columns as f64 + 20.0).ceil();
        let floor_top = 2.0 * FLOOR_RADIUS;
        let bottom = floor_top + 2.0;
        let top = bottom + SPACING * rows as f64;
        let hi = DVec2::new(width, top + 2.0);
        let floor = (0..(width / (2.0 * FLOOR_RADIUS)) as usize)
            .map(|k| {
                ParticleInit::new(
                    DVec2::new(FLOOR_RADIUS * (2 * k + 1) as f64, FLOOR_RADIUS),
                    FLOOR_RADIUS,
                )
                .mass(Mass::Infinite)
            })
            .collect();
        let mut rng = rng::stream(options.seed, 0);
        let left = 0.5 * width - 0.5 * SPACING * columns as f64;
        let grains = (0..n)
            .map(|k| {
                let radius = A_MIN + (1.0 - A_MIN) * rng.random::<f64>();
                let jitter = (SPACING - 2.0 * radius) * (rng.random::<f64>() - 0.5);
                let (col, row) = ((k % columns) as f64, (k / columns) as f64);
                ParticleInit::new(
                    DVec2::new(
                        left + SPACING * (col + 0.5) + jitter,
                        bottom + SPACING * (row + 0.5),
                    ),
                    radius,
                )
            })
            .collect();
        Self {
            floor,
            grains,
            hi,
            drop: top - floor_top,
            columns,
        }
    }

    fn scene(&self) -> Result<Scene<DVec2, Spinning>, Box<dyn std::error::Error>> {
        Ok(Scene::<DVec2, Spinning>::builder()
            .gravity(DVec2::new(0.0, -1.0))
            .wall(SceneWall::new(AxisBox::new(DVec2::ZERO, self.hi)?))
            .particles(self.floor.iter().copied())
            .particles(self.grains.iter().copied())
            .build()?)
    }

    /// Index of the first poured grain (the floor disks come first).
    fn first_grain(&self) -> usize {
        self.floor.len()
    }
}

fn run_contact(
    options: &Options,
    pour: &Pour,
    out: &Path,
    report: &mut Report,
) -> Result<(), Box<dyn std::error::Error>> {
    let started = Instant::now();
    let settings = Settings::new(options.h)
        .tolerance(options.tolerance)
        .max_iterations(5000)
        .position_correction(options.correction * A_MIN)
        // Steps at the cap are counted below, not an error.
        .accept_unconverged(true);
    let law = contact::NewtonCoulomb::constant(0.0, options.mu)?;
    let mut engine = ContactDynamics::builder(pour.scene()?, law, settings).build()?;
    let mut csv = String::from(
        "t,iterations,residual,contacts,sticking,sliding,solver_penetration,max_penetration,correction_sweeps,kinetic_energy\n",
    );
    let (mut steps, mut iterations, mut sweeps, mut unconverged) = (0usize, 0usize, 0usize, 0);
    let (mut peak, mut penetration, mut solver_penetration) = (0.0f64, 0.0f64, 0.0f64);
    let mut energy = 0.0;
    let bar = crate::progress::TimeBar::new(options.t_max, "contact pile");
    while engine.time() < options.t_max {
        let r = engine.step()?;
        bar.set(engine.time());
        steps += 1;
        iterations += r.iterations;
        sweeps += r.correction_sweeps;
        unconverged += usize::from(!r.converged);
        penetration = penetration.max(r.max_penetration);
        solver_penetration = solver_penetration.max(r.solver_penetration);
        let p = engine.scene().particles();
        energy = observables::kinetic_energy(p) + observables::rotational_energy(p);
        peak = peak.max(energy);
        writeln!(
            csv,
            "{},{},{:e},{},{},{},{:e},{:e},{},{:e}",
            engine.time(),
            r.iterations,
            r.residual,
            r.contacts,
            r.sticking,
            r.sliding,
            r.solver_penetration,
            r.max_penetration,
            r.correction_sweeps,
            energy
        )?;
        if energy < 1e-6 * peak {
            break;
        }
    }
    bar.finish();
    let seconds = started.elapsed().as_secs_f64();
    let last = engine.last_step();
    let heap = finish(
        "contact",
        "contact dynamics",
        options,
        engine.time(),
        engine.scene().particles(),
        pour,
        out,
    )?;
    std::fs::write(out.join("steps_contact.csv"), csv)?;
    let per_step = |x: usize| x as f64 / steps.max(1) as f64;
    report
        .num("contact_time", engine.time(), 4)
        .line("contact_steps", steps)
        .line("contact_at_rest", energy < 1e-6 * peak)
        .num("contact_mean_iterations", per_step(iterations), 4)
        .line("contact_unconverged_steps", unconverged)
        .num("contact_final_residual", last.residual, 3)
        .num(
            "contact_solver_penetration_over_a_min",
            solver_penetration / A_MIN,
            3,
        )
        .num("contact_mean_correction_sweeps", per_step(sweeps), 4)
        .num("contact_max_penetration_over_a_min", penetration / A_MIN, 3)
        .num("contact_kinetic_energy_peak", peak, 4)
        .num("contact_kinetic_energy_final", energy, 4);
    heap.report("contact", report);
    report.num("contact_seconds", seconds, 3);
    Ok(())
}

fn run_soft(
    options: &Options,
    pour: &Pour,
    out: &Path,
    report: &mut Report,
) -> Result<(), Box<dyn std::error::Error>> {
    let started = Instant::now();
    let poisson = 0.3;
    let shear = options.young / (2.0 * (1.0 + poisson));
    // Hertz and Mindlin effective moduli of two equal grains, and of a grain on a rigid body.
    let pair_young = options.young / (2.0 * (1.0 - poisson * poisson));
    let pair_shear = shear / (2.0 * (2.0 - poisson));
    let mean_radius = 0.5 * (1.0 + A_MIN);
    let mass = std::f64::consts::PI * mean_radius * mean_radius;
    let reference = PairProperties::new(mass, mean_radius, mass, mean_radius);
    let normal = HertzKuwabaraKono::fitted(pair_young, &reference, options.restitution, 1.0)?;
    let tangential =
        |g| CundallStrack::new(TangentialStiffness::Mindlin(g), options.mu, options.mu);
    let law = SoftFrictional::new(normal, tangential(pair_shear)?);
    // The floor disks and side walls are rigid: E* = E/(1 − ν²), G* = G/(2 − ν), same τ_d.
    let wall_law = SoftFrictional::new(
        HertzKuwabaraKono::new(
            options.young / (1.0 - poisson * poisson),
            normal.dissipative_time(),
        )?,
        tangential(shear / (2.0 - poisson))?,
    );
    let scene = pour.scene()?;
    let impact = (2.0 * pour.drop).sqrt() + 1.0;
    let contact_time = timestep::shortest_contact_time(&scene, &law, &wall_law, impact)
        .ok_or("the soft law has no contact time")?;
    let dt = contact_time / 25.0;
    let mut engine = SoftEngine::builder(scene, law, dt)
        .wall_law(wall_law)
        .impact_speed(impact)
        .build()?;
    let (mut peak, mut energy, mut written) = (0.0f64, 0.0, 0usize);
    let chunk = 0.5;
    let bar = crate::progress::TimeBar::new(options.t_max, "soft pile");
    while engine.time() < options.t_max {
        let t = (engine.time() + chunk).min(options.t_max);
        engine.advance_to(t)?;
        bar.set(t);
        let p = engine.scene().particles();
        energy = observables::kinetic_energy(p) + observables::rotational_energy(p);
        peak = peak.max(energy);
        if options.snapshot_every > 0.0
            && engine.time() >= options.snapshot_every * (written + 1) as f64
        {
            io::write_vtk_file(
                p,
                engine.time(),
                &out.join(format!("soft_{written:04}.vtk")),
            )?;
            written += 1;
        }
        if energy < 1e-5 * peak {
            break;
        }
    }
    bar.finish();
    let seconds = started.elapsed().as_secs_f64();
    let p = engine.scene().particles();
    let final_vtk = out.join("soft_final.vtk");
    io::write_vtk_file(p, engine.time(), &final_vtk)?;
    let heap = finish(
        "soft",
        "soft Hertz-Mindlin",
        options,
        engine.time(),
        p,
        pour,
        out,
    )?;
    report
        .num("soft_time", engine.time(), 4)
        .num("soft_dt", dt, 3)
        .line("soft_steps", engine.steps())
        .line("soft_at_rest", energy < 1e-5 * peak)
        .num("soft_kinetic_energy_peak", peak, 4)
        .num("soft_kinetic_energy_final", energy, 4)
        .line("soft_snapshots", written + 1)
        .line("soft_final_vtk", final_vtk.display());
    heap.report("soft", report);
    report.num("soft_seconds", seconds, 3);
    Ok(())
}

/// One flank's straight-line fit.
#[derive(Debug, Clone, Copy)]
struct Flank {
    angle: f64,
    error: f64,
    bins: usize,
}

/// The heap's free-surface profile and its angle of repose.
struct Heap {
    /// (bin centre, surface height above the floor's top).
    profile: Vec<(f64, f64)>,
    height: f64,
    left: Option<Flank>,
    right: Option<Flank>,
}

const BIN: f64 = 2.0;

impl Heap {
    /// The profile of the grains from `first` on, in bins of [0, width).
    fn measure(positions: &[DVec2], radii: &[f64], first: usize, width: f64) -> Self {
        let bins = (width / BIN).ceil() as usize;
        let floor_top = 2.0 * FLOOR_RADIUS;
        let mut top = vec![0.0f64; bins];
        for (x, &r) in positions[first..].iter().zip(&radii[first..]) {
            let b = ((x.x / BIN).floor().max(0.0) as usize).min(bins - 1);
            top[b] = top[b].max(x.y + r - floor_top);
        }
        let profile: Vec<(f64, f64)> = top
            .iter()
            .enumerate()
            .map(|(b, &y)| (BIN * (b as f64 + 0.5), y))
            .collect();
        let (peak, height) =
            top.iter().copied().enumerate().fold(
                (0, 0.0),
                |best, (b, y)| if y > best.1 { (b, y) } else { best },
            );
        let flank = |range: &mut dyn Iterator<Item = usize>| {
            let points: Vec<(f64, f64)> = range
                .take_while(|&b| top[b] > 0.2 * height)
                .filter(|&b| top[b] < 0.8 * height)
                .map(|b| profile[b])
                .collect();
            fit(&points)
        };
        Self {
            left: flank(&mut (0..=peak).rev()),
            right: flank(&mut (peak..bins)),
            profile,
            height,
        }
    }

    /// Mean of the two flanks' angles, if both were measured.
    fn angle(&self) -> Option<f64> {
        Some(0.5 * (self.left?.angle + self.right?.angle))
    }

    fn report(&self, method: &str, report: &mut Report) {
        report.num(&format!("{method}_heap_height"), self.height, 4);
        for (side, flank) in [("left", self.left), ("right", self.right)] {
            let name = format!("{method}_angle_{side}_deg");
            match flank {
                Some(f) => report.line(
                    &name,
                    format!(
                        "{:.2} ± {:.2} ({} bins)",
                        f.angle.to_degrees(),
                        f.error.to_degrees(),
                        f.bins
                    ),
                ),
                None => report.line(&name, "not measured (flank under 3 bins)"),
            };
        }
        match self.angle() {
            Some(a) => report.num(&format!("{method}_angle_of_repose_deg"), a.to_degrees(), 3),
            None => report.line(&format!("{method}_angle_of_repose_deg"), "not measured"),
        };
    }
}

/// Least-squares line through `points`: the angle of its slope and the standard error of
/// that angle; `None` with fewer than 3 points.
fn fit(points: &[(f64, f64)]) -> Option<Flank> {
    if points.len() < 3 {
        return None;
    }
    let m = points.len() as f64;
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), &(x, y)| (a + x / m, b + y / m));
    let (sxy, sxx) = points.iter().fold((0.0, 0.0), |(a, b), &(x, y)| {
        (a + (x - mx) * (y - my), b + (x - mx) * (x - mx))
    });
    let slope = sxy / sxx;
    let scatter: f64 = points
        .iter()
        .map(|&(x, y)| (y - my - slope * (x - mx)).powi(2))
        .sum();
    let slope_error = (scatter / (m - 2.0) / sxx).sqrt();
    Some(Flank {
        angle: slope.abs().atan(),
        // d atan(s)/ds = 1/(1 + s²).
        error: slope_error / (1.0 + slope * slope),
        bins: points.len(),
    })
}

/// Measures the final heap of `method`, writes its picture (grains coloured by speed, the
/// floor at the bottom of the colour map) and its surface profile as CSV.
fn finish(
    method: &str,
    label: &str,
    options: &Options,
    time: f64,
    particles: &Particles<DVec2, Spinning>,
    pour: &Pour,
    out: &Path,
) -> Result<Heap, Box<dyn std::error::Error>> {
    let (positions, radii) = (particles.positions(), particles.radii());
    let heap = Heap::measure(positions, radii, pour.first_grain(), pour.hi.x);
    let title = format!(
        "{label}, {} disks, mu = {}, t = {time:.1}",
        options.n, options.mu
    );
    let velocities = particles.velocities();
    let first = pour.first_grain();
    let speeds: Vec<f64> = velocities.iter().map(|v| v.length()).collect();
    let v_max = speeds[first..]
        .iter()
        .copied()
        .fold(0.0, f64::max)
        .max(1e-300);
    // Floor disks at the bottom of the colour map, grains from 0.25 (at rest) up.
    let colour: Vec<f64> = speeds
        .iter()
        .enumerate()
        .map(|(k, v)| {
            if k < first {
                0.0
            } else {
                0.25 + 0.75 * v / v_max
            }
        })
        .collect();
    let centres: Vec<(f64, f64)> = positions.iter().map(|x| (x.x, x.y)).collect();
    let top = (heap.height + 6.0).min(pour.hi.y);
    let angle = heap.angle().map_or("not measured".to_string(), |a| {
        format!("{:.1} deg", a.to_degrees())
    });
    std::fs::write(
        out.join(format!("pile_{method}.svg")),
        svg::circles(
            &format!("{title}: angle of repose {angle}"),
            (0.0, 0.0),
            (pour.hi.x, top),
            &centres,
            radii,
            &colour,
        ),
    )?;
    let mut csv = String::from("x,surface_height\n");
    for &(x, y) in &heap.profile {
        writeln!(csv, "{x},{y}")?;
    }
    std::fs::write(out.join(format!("profile_{method}.csv")), csv)?;
    Ok(heap)
}

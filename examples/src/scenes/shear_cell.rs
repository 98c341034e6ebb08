//! 2D Couette shear of frictional soft disks, with Lees–Edwards boundaries or between rough
//! walls.
//!
//! A 50:50 mixture of disks of diameters 1 and 1.4 (density 1, so lengths are in small
//! diameters and masses in ρ d²) at packing fraction φ is sheared at rate γ̇. Contacts are
//! linear spring–dashpots (restitution e, contact time t_c γ̇ ≪ 1: the rigid limit) with a
//! Cundall–Strack tangential spring k_t = 2/7 k_n capped by Coulomb friction μ.
//!
//! - `lees-edwards`: a periodic cell whose images above and below slide at ± γ̇ L_y; no walls,
//!   so the flow should be homogeneous simple shear u_x = γ̇ (y − L_y/2).
//! - `walls`: periodic in x between two rows of glued disks (immovable, diameter 1) moving
//!   at ± U, U = γ̇ h/2 with h the distance between the rows' centre lines.
//!
//! After a transient the example measures the velocity profile v_x(y) (binned), the
//! granular temperature, and the stress tensor from the contact virial plus the kinetic
//! part (docs/scenes/shear_cell.md derives it): shear stress σ_xy, pressure p and the
//! effective friction μ_eff = σ_xy / p; with walls also the stress the walls feel, which
//! momentum balance says equals the bulk stress. A second run at 2 γ̇ over the same strain
//! checks Bagnold's scaling σ ∝ γ̇².

use std::error::Error;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use granular::core::rand::seq::SliceRandom;
use granular::core::rng;
use granular::prelude::*;
use granular::scene::{Boundaries, Mass};
use granular::soft::SoftEngine;
use granular::soft::law::{
    ContactForce, CundallStrack, Frictional, HERTZ_TIME_FACTOR, HertzKuwabaraKono, Kinematics,
    LinearSpringDashpot, LinearVariant, NormalLaw, PairProperties, Response, Stiffness,
    TangentialStiffness, viscoelastic_restitution,
};

use crate::Report;
use crate::report::format_sig;
use crate::svg::{Plot, Series, Style};

/// Radii of the two species of flowing disks and of the wall disks.
const SMALL: f64 = 0.5;
const LARGE: f64 = 0.7;
const WALL: f64 = 0.5;

/// How the shear is imposed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Boundary {
    /// Sliding periodic images (Lees–Edwards): homogeneous shear, no walls.
    LeesEdwards,
    /// Two rough walls of glued disks moving at ± U.
    Walls,
}

/// An option whose values are a few names.
trait Choice: Copy + PartialEq + 'static {
    /// The option, for messages.
    const OPTION: &'static str;
    /// Each value with its name.
    const NAMES: &'static [(&'static str, Self)];

    fn parse(s: &str) -> Result<Self, String> {
        Self::NAMES
            .iter()
            .find_map(|&(name, value)| (name == s).then_some(value))
            .ok_or_else(|| {
                let names: Vec<&str> = Self::NAMES.iter().map(|(n, _)| *n).collect();
                format!("unknown {} {s:?} ({})", Self::OPTION, names.join(", "))
            })
    }

    fn name(self) -> &'static str {
        Self::NAMES
            .iter()
            .find_map(|&(name, value)| (value == self).then_some(name))
            .unwrap_or("?")
    }
}

impl Choice for Boundary {
    const OPTION: &'static str = "boundary";
    const NAMES: &'static [(&'static str, Self)] =
        &[("lees-edwards", Self::LeesEdwards), ("walls", Self::Walls)];
}

impl FromStr for Boundary {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        Self::parse(s)
    }
}

impl std::fmt::Display for Boundary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The normal contact law.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Law {
    /// Linear spring–dashpot (clipped), e and t_c given for a small–small pair; k_t = 2/7 k_n.
    Linear,
    /// Hertz with Kuwabara–Kono damping, E* and τ_d set so that a small–small impact at
    /// γ̇ d has contact time t_c and restitution e; Mindlin tangential stiffness (ν = 1/4).
    Hertz,
}

impl Choice for Law {
    const OPTION: &'static str = "law";
    const NAMES: &'static [(&'static str, Self)] =
        &[("linear", Self::Linear), ("hertz", Self::Hertz)];
}

impl FromStr for Law {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        Self::parse(s)
    }
}

impl std::fmt::Display for Law {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Options of the shear cell (lengths in small diameters, density 1).
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct Options {
    /// Lees–Edwards or walls.
    #[arg(long, default_value_t = Options::default().boundary)]
    pub boundary: Boundary,
    /// Normal contact law (both with a Cundall–Strack tangential spring and Coulomb's cap).
    #[arg(long, default_value_t = Options::default().law)]
    pub law: Law,
    /// Packing fraction φ of the flowing disks.
    #[arg(long, default_value_t = Options::default().packing)]
    pub packing: f64,
    /// Shear rate γ̇.
    #[arg(long, default_value_t = Options::default().shear_rate)]
    pub shear_rate: f64,
    /// Normal restitution e of a small–large collision.
    #[arg(long, default_value_t = Options::default().restitution)]
    pub restitution: f64,
    /// Coulomb friction μ (static = dynamic).
    #[arg(long, default_value_t = Options::default().friction)]
    pub friction: f64,
    /// Number of flowing disks requested (rounded to fill the lattice the run starts from).
    #[arg(long, default_value_t = Options::default().particles)]
    pub particles: usize,
    /// Simulated time.
    #[arg(long = "t-end", default_value_t = Options::default().time)]
    pub time: f64,
    /// Time discarded as transient before measuring.
    #[arg(long, default_value_t = Options::default().transient)]
    pub transient: f64,
    /// Binary contact time t_c (the stiffness), in the same units as 1/γ̇.
    #[arg(long, default_value_t = Options::default().contact_time)]
    pub contact_time: f64,
    /// Bins of the profiles across the gap.
    #[arg(long, default_value_t = Options::default().bins)]
    pub bins: usize,
    /// Also run at 2 γ̇ over the same strain and compare with Bagnold's σ ∝ γ̇².
    #[arg(long, default_value_t = Options::default().bagnold, action = clap::ArgAction::Set)]
    pub bagnold: bool,
    /// Seed of the random assignment of sizes.
    #[arg(long, default_value_t = Options::default().seed)]
    pub seed: u64,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            boundary: Boundary::LeesEdwards,
            law: Law::Linear,
            packing: 0.7,
            shear_rate: 1.0,
            restitution: 0.8,
            friction: 0.5,
            particles: 1000,
            time: 40.0,
            transient: 10.0,
            contact_time: 0.005,
            bins: 16,
            bagnold: true,
            seed: 1,
        }
    }
}

impl Options {
    /// The tour's version: 400 disks, strain 16 of which 6 transient.
    #[must_use]
    pub fn tour() -> Self {
        Self {
            particles: 400,
            time: 16.0,
            transient: 6.0,
            bins: 10,
            ..Self::default()
        }
    }

    /// Checks every option.
    ///
    /// # Errors
    /// The first option out of range, with its value.
    pub fn validate(&self) -> Result<(), String> {
        let positive = [
            ("shear-rate", self.shear_rate),
            ("t-end", self.time),
            ("contact-time", self.contact_time),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(format!("--{name} {value} must be positive and finite"));
            }
        }
        // Above 0.85 the starting lattice overlaps by more than the engine accepts.
        if !(self.packing > 0.05 && self.packing <= 0.85) {
            return Err(format!(
                "--packing {} must be in (0.05, 0.85]",
                self.packing
            ));
        }
        if !(self.restitution > 0.0 && self.restitution <= 1.0) {
            return Err(format!(
                "--restitution {} must be in (0, 1]",
                self.restitution
            ));
        }
        if !(self.friction.is_finite() && self.friction >= 0.0) {
            return Err(format!("--friction {} must be ≥ 0", self.friction));
        }
        if !(self.transient >= 0.0 && self.transient < self.time) {
            return Err(format!(
                "--transient {} must be in [0, --t-end {})",
                self.transient, self.time
            ));
        }
        if !(50..=200_000).contains(&self.particles) {
            return Err(format!(
                "--particles {} must be in 50..=200000",
                self.particles
            ));
        }
        // Four bins at least, so the central half between walls holds two for the slope.
        if !(4..=200).contains(&self.bins) {
            return Err(format!("--bins {} must be in 4..=200", self.bins));
        }
        // The stress is an average over many collisions only if the contact is short.
        if self.contact_time * self.shear_rate > 0.2 {
            return Err(format!(
                "--contact-time {} × --shear-rate {} = {} must be ≤ 0.2 (soft particles, not a flow of grains)",
                self.contact_time,
                self.shear_rate,
                self.contact_time * self.shear_rate
            ));
        }
        Ok(())
    }
}

/// Runs the shear cell (and the Bagnold comparison), writes `shear_cell_profile.svg`/`.csv`,
/// `shear_cell_stress.svg`/`.csv` and `shear_cell_snapshot.svg`, and returns the report.
///
/// # Errors
/// Invalid options or a failure of the soft engine.
pub fn run(options: &Options, out: &Path) -> Result<Report, Box<dyn Error>> {
    options.validate()?;
    let o = options;
    let m = measure(o, o.shear_rate)?;
    let files = write_outputs(out, o, &m)?;
    let mut report = describe(o, &m);
    if o.bagnold {
        compare_at_double_rate(&mut report, o, &m)?;
    }
    for f in files {
        report.line("file", f.display());
    }
    Ok(report)
}

/// The report lines of one run.
fn describe(o: &Options, m: &Measurement) -> Report {
    let mut report = Report::new();
    report
        .line("scene", "2D Couette shear of frictional soft disks")
        .line("boundary", o.boundary)
        .line("law", o.law)
        .line("particles", m.particles)
        .num("packing_fraction", m.packing, 4)
        .num("shear_rate", o.shear_rate, 4)
        .line(
            "restitution_range",
            format!(
                "{} .. {}",
                format_sig(m.restitution.0, 4),
                format_sig(m.restitution.1, 4)
            ),
        )
        .num("friction", o.friction, 3)
        .num("contact_time", o.contact_time, 3)
        .num("dt", m.dt, 3)
        .num("cell_width", m.width, 4)
        .num("cell_height", m.height, 4)
        .num("strain_measured", (o.time - o.transient) * o.shear_rate, 4)
        .line("samples", m.samples)
        .num("profile_slope", m.slope, 4)
        .num("profile_slope_over_imposed", m.slope / o.shear_rate, 4)
        .num("profile_rms_deviation_over_wall_speed", m.rms_deviation, 3);
    if let Some(slip) = m.wall_slip {
        report.num("wall_slip_fraction", slip, 3);
    }
    report
        .num("granular_temperature", m.temperature, 4)
        .num("shear_stress", m.shear_stress.0, 4)
        .num("shear_stress_stderr", m.shear_stress.1, 2)
        .num("pressure", m.pressure.0, 4)
        .num("pressure_stderr", m.pressure.1, 2)
        .num(
            "kinetic_share_of_pressure",
            m.kinetic_pressure / m.pressure.0,
            3,
        )
        .num("effective_friction", m.shear_stress.0 / m.pressure.0, 4)
        .num(
            "stress_asymmetry_over_shear",
            m.asymmetry / m.shear_stress.0,
            3,
        )
        .num("inertial_number", m.inertial_number, 4)
        .num(
            "bagnold_coefficient",
            m.shear_stress.0 / (o.shear_rate * o.shear_rate),
            4,
        );
    if let Some((tau, p)) = m.wall_stress {
        report
            .num("wall_shear_stress", tau, 4)
            .num("wall_pressure", p, 4)
            .num("wall_over_virial_shear_stress", tau / m.shear_stress.0, 4)
            .num("wall_over_virial_pressure", p / m.pressure.0, 4);
    }
    report
}

/// Runs again at 2 γ̇ over the same strain (same material) and adds the ratios Bagnold's
/// scaling predicts to be 4 (stresses, temperature) or 2 (profile slope).
fn compare_at_double_rate(
    report: &mut Report,
    o: &Options,
    m: &Measurement,
) -> Result<(), Box<dyn Error>> {
    let double = Options {
        shear_rate: 2.0 * o.shear_rate,
        time: 0.5 * o.time,
        transient: 0.5 * o.transient,
        bagnold: false,
        ..o.clone()
    };
    double.validate()?;
    let d = measure(&double, o.shear_rate)?;
    let ratio = d.shear_stress.0 / m.shear_stress.0;
    // Relative errors of independent means add in quadrature.
    let se = ratio
        * ((d.shear_stress.1 / d.shear_stress.0).powi(2)
            + (m.shear_stress.1 / m.shear_stress.0).powi(2))
        .sqrt();
    report
        .num("bagnold_shear_rate_2", double.shear_rate, 4)
        .num("bagnold_shear_stress_ratio", ratio, 4)
        .num("bagnold_shear_stress_ratio_stderr", se, 2)
        .line("bagnold_expected_ratio", 4)
        .num("bagnold_pressure_ratio", d.pressure.0 / m.pressure.0, 4)
        .num("bagnold_profile_slope_ratio", d.slope / m.slope, 4)
        // Bagnold with the shear rate the bulk actually has (walls let the flow slip):
        // σ/γ̇_bulk² should not change.
        .num(
            "bagnold_local_coefficient_ratio",
            (d.shear_stress.0 / (d.slope * d.slope)) / (m.shear_stress.0 / (m.slope * m.slope)),
            4,
        )
        .num(
            "bagnold_temperature_ratio",
            d.temperature / m.temperature,
            4,
        )
        .num(
            "bagnold_effective_friction_2",
            d.shear_stress.0 / d.pressure.0,
            4,
        );
    Ok(())
}

/// What one run measured.
#[derive(Debug, Clone)]
struct Measurement {
    particles: usize,
    packing: f64,
    /// Smallest and largest restitution over the pair types.
    restitution: (f64, f64),
    dt: f64,
    width: f64,
    height: f64,
    samples: usize,
    /// Fitted dv_x/dy (all bins with Lees–Edwards, the central half between walls).
    slope: f64,
    /// RMS deviation of the binned v_x from the imposed linear profile, over the wall speed
    /// γ̇ H/2.
    rms_deviation: f64,
    /// Velocity jump at the walls over U, from the central fit extrapolated to the walls.
    wall_slip: Option<f64>,
    temperature: f64,
    /// Mean and standard error.
    shear_stress: (f64, f64),
    pressure: (f64, f64),
    kinetic_pressure: f64,
    asymmetry: f64,
    inertial_number: f64,
    /// Shear stress and pressure on the walls.
    wall_stress: Option<(f64, f64)>,
    profile: Vec<ProfileBin>,
    /// (strain, contact shear stress, contact pressure) at each sample.
    series: Vec<(f64, f64, f64)>,
    /// The last state: centres (in the cell), radii and v_x of every disk, walls included.
    snapshot: Vec<(DVec2, f64, f64)>,
}

/// One bin of the profiles across the gap.
#[derive(Debug, Clone, Copy)]
struct ProfileBin {
    y: f64,
    velocity: f64,
    temperature: f64,
    packing: f64,
}

/// The starting configuration: flowing disks `0..flow`, then the wall disks.
#[derive(Debug, Clone)]
struct Cell {
    inits: Vec<ParticleInit<DVec2>>,
    flow: usize,
    bottom: std::ops::Range<usize>,
    top: std::ops::Range<usize>,
    width: f64,
    /// L_y with Lees–Edwards, the distance h between the wall rows' centre lines otherwise.
    height: f64,
}

impl Cell {
    /// Flowing disks on a triangular lattice (rows alternately shifted by half a spacing),
    /// sizes assigned at random half and half, the spacing set by φ; with walls a row of wall
    /// disks below and above.
    fn lattice(o: &Options) -> Self {
        let walls = o.boundary == Boundary::Walls;
        let row = 3f64.sqrt() / 2.0;
        let nx = ((o.particles as f64 / row).sqrt().round() as usize).max(4);
        let mut ny = ((o.particles as f64 / nx as f64).round() as usize).max(4);
        if !walls && ny % 2 == 1 {
            // A periodic triangular lattice needs an even number of rows.
            ny += 1;
        }
        let n = nx * ny;
        let mut radii: Vec<f64> = (0..n)
            .map(|i| if i < n / 2 { SMALL } else { LARGE })
            .collect();
        radii.shuffle(&mut rng::stream(o.seed, 0));
        let area: f64 = radii.iter().map(|a| std::f64::consts::PI * a * a).sum();
        // Rows between the walls: ny flowing rows and the two wall rows, ny + 1 spacings.
        let rows = if walls { ny + 1 } else { ny } as f64;
        let s = (area / (o.packing * nx as f64 * rows * row)).sqrt();
        let (width, height) = (nx as f64 * s, rows * row * s);
        let mut inits = Vec::with_capacity(n);
        for k in 0..ny {
            let y = if walls {
                (k + 1) as f64
            } else {
                k as f64 + 0.5
            } * row
                * s;
            for i in 0..nx {
                let x = (i as f64 + 0.25 + 0.5 * (k % 2) as f64) * s;
                inits.push(ParticleInit::new(DVec2::new(x, y), radii[k * nx + i]));
            }
        }
        let (mut bottom, mut top) = (n..n, n..n);
        if walls {
            // Touching wall disks, or nearly: gaps below a small disk's diameter.
            let count = (width / (2.0 * WALL)).floor() as usize;
            let spacing = width / count as f64;
            for (y, range) in [(0.0, &mut bottom), (height, &mut top)] {
                range.start = inits.len();
                for i in 0..count {
                    let p = DVec2::new((i as f64 + 0.5) * spacing, y);
                    inits.push(ParticleInit::new(p, WALL).mass(Mass::Infinite));
                }
                range.end = inits.len();
            }
        }
        Self {
            inits,
            flow: n,
            bottom,
            top,
            width,
            height,
        }
    }

    /// The scene: periodic in x (and y), sheared by Lees–Edwards when `shear` is given.
    fn scene(
        &self,
        o: &Options,
        shear: Option<f64>,
    ) -> Result<Scene<DVec2, Spinning>, Box<dyn Error>> {
        let builder = Scene::<DVec2, Spinning>::builder().particles(self.inits.iter().copied());
        let builder = match o.boundary {
            Boundary::LeesEdwards => {
                let b = builder.domain(DVec2::ZERO, DVec2::new(self.width, self.height));
                match shear {
                    Some(rate) => b.lees_edwards(rate, 0, 1),
                    None => b.periodic([true, true]),
                }
            }
            Boundary::Walls => builder
                .domain(
                    DVec2::new(0.0, -1.0),
                    DVec2::new(self.width, self.height + 1.0),
                )
                .periodic([true, false]),
        };
        Ok(builder.build()?)
    }

    /// Lets the lattice's overlaps (large neighbours at φ above 0.685) relax with strongly
    /// damped frictionless contacts, then sets the linear shear profile plus random
    /// velocities.
    fn relax_and_shear(
        mut self,
        o: &Options,
        law: LinearSpringDashpot,
        dt: f64,
    ) -> Result<Self, Box<dyn Error>> {
        let mut engine = SoftEngine::builder(self.scene(o, None)?, law, dt)
            .max_overlap(0.5)
            .build()?;
        engine.advance_to(200.0 * o.contact_time)?;
        let relaxed = engine.scene();
        let boundaries = *relaxed.boundaries();
        let (u, centre) = (o.shear_rate, 0.5 * self.height);
        // Random velocities of 0.3 γ̇ d per component on top of the profile: an ordered,
        // dilute start would otherwise slide layer past layer without a collision.
        let mut rng = rng::stream(o.seed, 1);
        for (i, init) in self.inits.iter_mut().enumerate() {
            let mut x = relaxed.particles().positions()[i];
            let mut v = DVec2::ZERO;
            boundaries.wrap(&mut x, &mut v, engine.time());
            let (a, b) = rng::standard_normal_pair(&mut rng);
            init.position = x;
            init.velocity = DVec2::new(u * (x.y - centre), 0.0) + DVec2::new(a, b) * (0.3 * u);
            init.omega = 0.0;
        }
        // Wall disks move at ± U = ± γ̇ h/2; they were immovable in the relaxation too.
        for i in self.bottom.clone().chain(self.top.clone()) {
            self.inits[i].velocity = DVec2::new(u * (self.inits[i].position.y - centre), 0.0);
        }
        Ok(self)
    }
}

/// The sums the contact virial needs, over the contacts of one recorded step.
#[derive(Debug, Default, Clone, Copy)]
struct ContactSums {
    /// Σ d_a f_b over contacts, d = x_i − x_j the branch vector, f the force on i: xx, xy,
    /// yx, yy.
    tensor: [f64; 4],
    contacts: u64,
    /// Contacts whose pair type was not recognised (a bug if ever non-zero).
    unmatched: u64,
}

/// A pair type: its effective mass and radius, and the sum of its radii.
#[derive(Debug, Clone, Copy)]
struct PairType {
    effective_mass: f64,
    effective_radius: f64,
    reach: f64,
}

/// Records Σ d ⊗ f while switched on. Shared between the law the engine holds and the scene.
#[derive(Debug)]
struct Probe {
    on: AtomicBool,
    types: Vec<PairType>,
    sums: Mutex<ContactSums>,
}

impl Probe {
    /// Pair types of every two radii of the scene (movable or not); the engine gives a
    /// contact only m* and R*, from which the branch length a_i + a_j − ξ follows.
    fn new(particles: &[(f64, f64)]) -> Self {
        let mut species: Vec<(f64, f64)> = Vec::new();
        for &(a, w) in particles {
            if !species
                .iter()
                .any(|&(b, v)| b.to_bits() == a.to_bits() && v.to_bits() == w.to_bits())
            {
                species.push((a, w));
            }
        }
        let mut types = Vec::new();
        for (k, &(a, wa)) in species.iter().enumerate() {
            for &(b, wb) in &species[k..] {
                if wa + wb > 0.0 {
                    types.push(PairType {
                        effective_mass: 1.0 / (wa + wb),
                        effective_radius: a * b / (a + b),
                        reach: a + b,
                    });
                }
            }
        }
        Self {
            on: AtomicBool::new(false),
            types,
            sums: Mutex::new(ContactSums::default()),
        }
    }

    fn start(&self) {
        if let Ok(mut s) = self.sums.lock() {
            *s = ContactSums::default();
        }
        self.on.store(true, Ordering::Relaxed);
    }

    fn stop(&self) -> ContactSums {
        self.on.store(false, Ordering::Relaxed);
        self.sums.lock().map(|s| *s).unwrap_or_default()
    }

    fn record(&self, c: &Kinematics<DVec2>, r: &Response<DVec2>) {
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs();
        let reach = self.types.iter().find_map(|t| {
            (close(c.pair.effective_mass, t.effective_mass)
                && close(c.pair.effective_radius, t.effective_radius))
            .then_some(t.reach)
        });
        let Ok(mut s) = self.sums.lock() else { return };
        let Some(reach) = reach else {
            s.unmatched += 1;
            return;
        };
        let d = c.normal * (reach - c.overlap);
        let f = c.normal * r.normal + r.tangential;
        s.tensor[0] += d.x * f.x;
        s.tensor[1] += d.x * f.y;
        s.tensor[2] += d.y * f.x;
        s.tensor[3] += d.y * f.y;
        s.contacts += 1;
    }
}

/// A contact law that also feeds a [`Probe`]; the force is the wrapped law's, unchanged.
#[derive(Debug, Clone)]
struct Probed<L> {
    law: L,
    probe: Arc<Probe>,
}

impl<L: ContactForce<DVec2, Spinning>> ContactForce<DVec2, Spinning> for Probed<L> {
    type History = L::History;
    const TANGENTIAL: bool = L::TANGENTIAL;

    #[inline(always)]
    fn force(&self, c: &Kinematics<DVec2>, history: &mut L::History, dt: f64) -> Response<DVec2> {
        let r = self.law.force(c, history, dt);
        if self.probe.on.load(Ordering::Relaxed) {
            self.probe.record(c, &r);
        }
        r
    }

    fn elastic_energy(&self, overlap: f64, pair: &PairProperties, history: &L::History) -> f64 {
        self.law.elastic_energy(overlap, pair, history)
    }

    fn contact_time(&self, pair: &PairProperties, speed: f64) -> Option<f64> {
        self.law.contact_time(pair, speed)
    }

    fn stiffness(&self, overlap: f64, pair: &PairProperties) -> Stiffness {
        self.law.stiffness(overlap, pair)
    }

    fn swap_bodies(history: L::History) -> L::History {
        L::swap_bodies(history)
    }
}

/// Mass-weighted moments of (y, v) in one bin, pooled over samples: enough for the mean
/// profile and for the velocity fluctuations about a straight line through the bin, so the
/// mean shear across a bin does not count as temperature.
#[derive(Debug, Default, Clone, Copy)]
struct BinSums {
    count: f64,
    area: f64,
    m: f64,
    my: f64,
    myy: f64,
    mv: DVec2,
    myv: DVec2,
    mvv: [f64; 4],
}

impl BinSums {
    fn add(&mut self, m: f64, a: f64, y: f64, v: DVec2) {
        self.count += 1.0;
        self.area += std::f64::consts::PI * a * a;
        self.m += m;
        self.my += m * y;
        self.myy += m * y * y;
        self.mv += v * m;
        self.myv += v * (m * y);
        self.mvv[0] += m * v.x * v.x;
        self.mvv[1] += m * v.x * v.y;
        self.mvv[2] += m * v.y * v.x;
        self.mvv[3] += m * v.y * v.y;
    }

    /// Σ m c_a c_b with c = v − (α + β y) the residual of the least-squares line of v on y.
    fn fluctuations(&self) -> [f64; 4] {
        if self.m <= 0.0 {
            return [0.0; 4];
        }
        let mean = self.mv / self.m;
        let syy = self.myy - self.my * self.my / self.m;
        let syv = self.myv - mean * self.my;
        let (sx, sy) = (syv.x, syv.y);
        let line = |a: f64, b: f64| if syy > 0.0 { a * b / syy } else { 0.0 };
        [
            self.mvv[0] - self.m * mean.x * mean.x - line(sx, sx),
            self.mvv[1] - self.m * mean.x * mean.y - line(sx, sy),
            self.mvv[2] - self.m * mean.y * mean.x - line(sy, sx),
            self.mvv[3] - self.m * mean.y * mean.y - line(sy, sy),
        ]
    }
}

/// Mean and standard error of `values` from ten consecutive blocks (correlated samples).
fn block_mean(values: &[f64]) -> (f64, f64) {
    let n = values.len();
    let mean = values.iter().sum::<f64>() / n.max(1) as f64;
    let blocks = 10.min(n);
    if blocks < 2 {
        return (mean, f64::NAN);
    }
    let size = n / blocks;
    let means: Vec<f64> = (0..blocks)
        .map(|b| values[b * size..(b + 1) * size].iter().sum::<f64>() / size as f64)
        .collect();
    let m = means.iter().sum::<f64>() / blocks as f64;
    let var = means.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (blocks - 1) as f64;
    (mean, (var / blocks as f64).sqrt())
}

/// Weighted least-squares line through (x, y, w): (intercept, slope).
fn fit_line(points: &[(f64, f64, f64)]) -> (f64, f64) {
    let (mut s, mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for &(x, y, w) in points {
        s += w;
        sx += w * x;
        sy += w * y;
        sxx += w * x * x;
        sxy += w * x * y;
    }
    let slope = (s * sxy - sx * sy) / (s * sxx - sx * sx);
    ((sy - slope * sx) / s, slope)
}

/// One run: build, relax, shear through the transient, then sample.
fn measure(o: &Options, material_rate: f64) -> Result<Measurement, Box<dyn Error>> {
    let mass = |a: f64| std::f64::consts::PI * a * a;
    let small_pair = PairProperties::new(mass(SMALL), SMALL, mass(SMALL), SMALL);
    // Every contact lasts at least about t_c (small–small is the lightest pair): 25 steps.
    let dt = o.contact_time / 25.0;
    let damped = LinearSpringDashpot::from_restitution(
        0.1,
        o.contact_time,
        small_pair.effective_mass,
        LinearVariant::Clipped,
    )?;
    let cell = Cell::lattice(o).relax_and_shear(o, damped, dt)?;
    let scene = cell.scene(o, Some(o.shear_rate))?;
    let p = scene.particles();
    let species: Vec<(f64, f64)> = p
        .radii()
        .iter()
        .copied()
        .zip(p.inv_masses().iter().copied())
        .collect();
    let probe = Arc::new(Probe::new(&species));
    let range = |e: &mut dyn Iterator<Item = f64>| {
        e.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), e| {
            (lo.min(e), hi.max(e))
        })
    };
    let pair = |t: &PairType| PairProperties {
        effective_mass: t.effective_mass,
        effective_radius: t.effective_radius,
    };
    match o.law {
        Law::Linear => {
            let normal = LinearSpringDashpot::from_restitution(
                o.restitution,
                o.contact_time,
                small_pair.effective_mass,
                LinearVariant::Clipped,
            )?;
            let e = range(
                &mut probe
                    .types
                    .iter()
                    .filter_map(|t| normal.restitution(t.effective_mass)),
            );
            let kt = TangentialStiffness::Constant(2.0 / 7.0 * normal.stiffness());
            let law = Frictional::new(normal, CundallStrack::new(kt, o.friction, o.friction)?);
            shear(o, &cell, scene, law, probe, dt, e)
        }
        Law::Hertz => {
            let (law, v) = hertz_mindlin(o, material_rate)?;
            let e = range(
                &mut probe
                    .types
                    .iter()
                    .map(|t| viscoelastic_restitution(law.normal.dissipation(&pair(t), v))),
            );
            shear(o, &cell, scene, law, probe, dt, e)
        }
    }
}

/// The Hertz–Kuwabara–Kono law of the base run and its reference speed v = γ̇ d: a
/// small–small impact at v lasts t_c and has restitution e. From t_c = F ξ_max/v
/// (F = [`HERTZ_TIME_FACTOR`]) and ξ_max = (15 m* v²/(16 E* √R*))^{2/5}:
/// E* = (15/16) m* v² / (√R* (t_c v/F)^{5/2}).
fn hertz_material(
    o: &Options,
    material_rate: f64,
) -> Result<(HertzKuwabaraKono, f64), Box<dyn Error>> {
    let mass = std::f64::consts::PI * SMALL * SMALL;
    let pair = PairProperties::new(mass, SMALL, mass, SMALL);
    let v = material_rate * 2.0 * SMALL;
    let young = 15.0 / 16.0 * pair.effective_mass * v * v
        / (pair.effective_radius.sqrt() * (o.contact_time * v / HERTZ_TIME_FACTOR).powf(2.5));
    Ok((
        HertzKuwabaraKono::fitted(young, &pair, o.restitution, v)?,
        v,
    ))
}

/// Poisson's ratio of the grains of the Hertz runs.
const POISSON: f64 = 0.25;

/// The Hertz–Kuwabara–Kono law of [`hertz_material`] with Mindlin's tangential spring, from
/// the grain material whose like pair has that E* (E = 2(1 − ν²) E*, ν = [`POISSON`]) and
/// Coulomb coefficient μ: its G* is the mixing rule's, E (1 − ν)/(2(2 − ν)) for like grains.
fn hertz_mindlin(
    o: &Options,
    material_rate: f64,
) -> Result<(Frictional<HertzKuwabaraKono>, f64), Box<dyn Error>> {
    let (normal, v) = hertz_material(o, material_rate)?;
    let young = 2.0 * (1.0 - POISSON * POISSON) * normal.elastic().effective_young();
    // The density is not read: the scene's masses are given.
    let grain = Material::new(1.0, young, POISSON, 1.0)?.with_friction(o.friction, o.friction)?;
    let law = Frictional::kuwabara_kono_mindlin(&grain.pair(&grain), normal.dissipative_time())?;
    Ok((law, v))
}

/// Shears `scene` with `law`: the transient, then the samples, then the statistics.
fn shear<N: NormalLaw>(
    o: &Options,
    cell: &Cell,
    scene: Scene<DVec2, Spinning>,
    law: Frictional<N>,
    probe: Arc<Probe>,
    dt: f64,
    restitution: (f64, f64),
) -> Result<Measurement, Box<dyn Error>> {
    let mass = |a: f64| std::f64::consts::PI * a * a;
    let law = Probed {
        law,
        probe: Arc::clone(&probe),
    };
    let mut engine = SoftEngine::builder(scene, law, dt).build()?;
    engine.advance_to(o.transient)?;
    let Samples {
        bins,
        series,
        asymmetric,
        tau_wall,
        p_wall,
    } = sample(&mut engine, &probe, o, cell)?;
    let samples = series.len();
    let snapshot = {
        let (p, t) = (engine.scene().particles(), engine.time());
        let boundaries = engine.scene().boundaries();
        (0..p.len())
            .map(|i| {
                let (mut x, mut v) = (p.positions()[i], p.velocities()[i]);
                boundaries.wrap(&mut x, &mut v, t);
                (x, p.radii()[i], v.x)
            })
            .collect()
    };
    let (width, height) = (cell.width, cell.height);
    let area = width * height;
    let bin_height = height / o.bins as f64;

    // Kinetic stress from the pooled fluctuations; the contact part from the series.
    let mut kinetic = [0.0; 4];
    let mut profile = Vec::with_capacity(o.bins);
    let mut fluctuation_energy = 0.0;
    let mut particle_samples = 0.0;
    for (k, b) in bins.iter().enumerate() {
        let r = b.fluctuations();
        for (sum, x) in kinetic.iter_mut().zip(r) {
            *sum += x / (samples as f64 * area);
        }
        fluctuation_energy += r[0] + r[3];
        particle_samples += b.count;
        if b.m > 0.0 {
            profile.push(ProfileBin {
                y: b.my / b.m,
                velocity: b.mv.x / b.m,
                temperature: (r[0] + r[3]) / (2.0 * b.count),
                packing: b.area / (samples as f64 * width * bin_height),
            });
        } else {
            profile.push(ProfileBin {
                y: (k as f64 + 0.5) * bin_height,
                velocity: f64::NAN,
                temperature: f64::NAN,
                packing: 0.0,
            });
        }
    }
    let temperature = fluctuation_energy / (2.0 * particle_samples);
    let contact =
        |f: fn(&(f64, f64, f64)) -> f64| block_mean(&series.iter().map(f).collect::<Vec<_>>());
    let (tau_c, tau_se) = contact(|s| s.1);
    let (p_c, p_se) = contact(|s| s.2);
    let tau_k = -0.5 * (kinetic[1] + kinetic[2]);
    let p_k = 0.5 * (kinetic[0] + kinetic[3]);
    let shear_stress = (tau_c + tau_k, tau_se);
    let pressure = (p_c + p_k, p_se);
    // The antisymmetric part (the kinetic part is symmetric), which the balance of torques
    // makes vanish on average.
    let asymmetry = asymmetric.iter().sum::<f64>() / asymmetric.len() as f64;

    // The profile against the imposed line u = γ̇ (y − H/2).
    let centre = 0.5 * height;
    let u_wall = o.shear_rate * centre;
    let fitted: Vec<(f64, f64, f64)> = profile
        .iter()
        .zip(&bins)
        .filter(|(b, s)| {
            s.m > 0.0
                && (o.boundary == Boundary::LeesEdwards || (b.y - centre).abs() < 0.25 * height)
        })
        .map(|(b, s)| (b.y, b.velocity, s.m))
        .collect();
    let (intercept, slope) = fit_line(&fitted);
    let deviations: Vec<f64> = profile
        .iter()
        .filter(|b| b.velocity.is_finite())
        .map(|b| (b.velocity - o.shear_rate * (b.y - centre)) / u_wall)
        .collect();
    let rms_deviation =
        (deviations.iter().map(|d| d * d).sum::<f64>() / deviations.len() as f64).sqrt();
    let wall_slip = (o.boundary == Boundary::Walls).then(|| {
        let at_top = intercept + slope * height;
        let at_bottom = intercept;
        0.5 * ((u_wall - at_top) + (at_bottom + u_wall)) / u_wall
    });
    let wall_stress =
        (o.boundary == Boundary::Walls).then(|| (block_mean(&tau_wall).0, block_mean(&p_wall).0));
    let mean_diameter = SMALL + LARGE;
    Ok(Measurement {
        particles: cell.flow,
        packing: cell.inits[..cell.flow]
            .iter()
            .map(|i| mass(i.radius))
            .sum::<f64>()
            / area,
        restitution,
        dt,
        width,
        height,
        samples,
        slope,
        rms_deviation,
        wall_slip,
        temperature,
        shear_stress,
        pressure,
        kinetic_pressure: p_k,
        asymmetry,
        inertial_number: o.shear_rate * mean_diameter / pressure.0.sqrt(),
        wall_stress,
        profile,
        series,
        snapshot,
    })
}

/// What the sampled steps collected.
#[derive(Debug, Clone)]
struct Samples {
    /// Kinetic moments per bin across the gap, pooled over samples.
    bins: Vec<BinSums>,
    /// (strain, contact shear stress, contact pressure) per sample.
    series: Vec<(f64, f64, f64)>,
    /// Antisymmetric contact stress (P_xy − P_yx)/2 per sample.
    asymmetric: Vec<f64>,
    /// Shear stress and pressure on the walls per sample (empty with Lees–Edwards).
    tau_wall: Vec<f64>,
    p_wall: Vec<f64>,
}

/// Samples every 0.02 of strain until `--t-end`: the contact virial over one recorded step,
/// the kinetic moments per bin, the forces on the walls.
fn sample<L: ContactForce<DVec2, Spinning>>(
    engine: &mut SoftEngine<DVec2, Spinning, L>,
    probe: &Probe,
    o: &Options,
    cell: &Cell,
) -> Result<Samples, Box<dyn Error>> {
    let dt = engine.dt();
    let every = ((0.02 / o.shear_rate / dt).round() as u64).max(1);
    let interval = every as f64 * dt;
    let count = ((o.time - engine.time()) / interval).floor() as usize;
    if count < 20 {
        return Err(format!(
            "--t-end − --transient = {} gives {count} samples; at least 20 are needed",
            o.time - o.transient
        )
        .into());
    }
    let boundaries: Boundaries<DVec2> = *engine.scene().boundaries();
    let area = cell.width * cell.height;
    let bin_height = cell.height / o.bins as f64;
    let mut out = Samples {
        bins: vec![BinSums::default(); o.bins],
        series: Vec::with_capacity(count),
        asymmetric: Vec::with_capacity(count),
        tau_wall: Vec::new(),
        p_wall: Vec::new(),
    };
    let bar = crate::progress::bar(count as u64, "sampling");
    for _ in 0..count {
        bar.inc(1);
        let t = engine.time();
        if every > 1 {
            engine.advance_to(t + interval - dt)?;
        }
        probe.start();
        engine.advance_to(t + interval)?;
        let sums = probe.stop();
        if sums.unmatched > 0 {
            return Err(format!("{} contacts of an unknown pair type", sums.unmatched).into());
        }
        let c = sums.tensor.map(|x| x / area);
        let now = engine.time();
        out.series.push((
            now * o.shear_rate,
            -0.5 * (c[1] + c[2]),
            0.5 * (c[0] + c[3]),
        ));
        out.asymmetric.push(0.5 * (c[1] - c[2]));
        let p = engine.scene().particles();
        for i in 0..cell.flow {
            let (mut x, mut v) = (p.positions()[i], p.velocities()[i]);
            boundaries.wrap(&mut x, &mut v, now);
            let k = ((x.y / bin_height).floor().max(0.0) as usize).min(o.bins - 1);
            out.bins[k].add(1.0 / p.inv_masses()[i], p.radii()[i], x.y, v);
        }
        if o.boundary == Boundary::Walls {
            let f = engine.forces();
            let sum = |r: &std::ops::Range<usize>| f[r.clone()].iter().copied().sum::<DVec2>();
            let (top, bottom) = (sum(&cell.top), sum(&cell.bottom));
            out.tau_wall.push(0.5 * (bottom.x - top.x) / cell.width);
            out.p_wall.push(0.5 * (top.y - bottom.y) / cell.width);
        }
    }
    bar.finish_and_clear();
    Ok(out)
}

/// Profiles (SVG with the imposed line, CSV) and the stress against strain (SVG, CSV).
fn write_outputs(out: &Path, o: &Options, m: &Measurement) -> Result<Vec<PathBuf>, Box<dyn Error>> {
    let centre = 0.5 * m.height;
    let mut plot = Plot::new(
        &format!(
            "Couette shear ({}), φ = {}, γ̇ = {}",
            o.boundary,
            format_sig(m.packing, 3),
            o.shear_rate
        ),
        "v_x / (γ̇ H/2)",
        "y / H",
    );
    let u_wall = o.shear_rate * centre;
    let measured = m
        .profile
        .iter()
        .filter(|b| b.velocity.is_finite())
        .map(|b| (b.velocity / u_wall, b.y / m.height))
        .collect();
    plot.add(Series::new("measured ⟨v_x⟩(y)", measured, Style::Points));
    plot.add(Series::new(
        "imposed γ̇ (y − H/2)",
        vec![(-1.0, 0.0), (1.0, 1.0)],
        Style::Dashed,
    ));
    let profile_svg = out.join("shear_cell_profile.svg");
    plot.write(&profile_svg)?;
    let mut csv =
        String::from("y,y_over_h,v_x,v_x_imposed,granular_temperature,packing_fraction\n");
    for b in &m.profile {
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{}",
            b.y,
            b.y / m.height,
            b.velocity,
            o.shear_rate * (b.y - centre),
            b.temperature,
            b.packing
        );
    }
    let profile_csv = out.join("shear_cell_profile.csv");
    std::fs::write(&profile_csv, csv)?;

    let mut plot = Plot::new("Contact stress against strain", "strain γ̇ t", "stress");
    plot.add(Series::new(
        "shear stress (contacts)",
        m.series.iter().map(|s| (s.0, s.1)).collect(),
        Style::Line,
    ));
    plot.add(Series::new(
        "pressure (contacts)",
        m.series.iter().map(|s| (s.0, s.2)).collect(),
        Style::Line,
    ));
    let stress_svg = out.join("shear_cell_stress.svg");
    plot.write(&stress_svg)?;
    let mut csv = String::from("strain,contact_shear_stress,contact_pressure\n");
    for s in &m.series {
        let _ = writeln!(csv, "{},{},{}", s.0, s.1, s.2);
    }
    let stress_csv = out.join("shear_cell_stress.csv");
    std::fs::write(&stress_csv, csv)?;

    // The last state, coloured by v_x from −γ̇H/2 (dark) to +γ̇H/2 (yellow).
    let centres: Vec<(f64, f64)> = m.snapshot.iter().map(|(x, _, _)| (x.x, x.y)).collect();
    let radii: Vec<f64> = m.snapshot.iter().map(|s| s.1).collect();
    let colour: Vec<f64> = m
        .snapshot
        .iter()
        .map(|s| 0.5 * (s.2 / u_wall + 1.0))
        .collect();
    let margin = if o.boundary == Boundary::Walls {
        1.0
    } else {
        0.0
    };
    let picture = crate::svg::circles(
        &format!(
            "Couette shear ({}) at strain {}, colour v_x",
            o.boundary,
            o.time * o.shear_rate
        ),
        (0.0, -margin),
        (m.width, m.height + margin),
        &centres,
        &radii,
        &colour,
    );
    let snapshot_svg = out.join("shear_cell_snapshot.svg");
    std::fs::write(&snapshot_svg, picture)?;
    Ok(vec![
        profile_svg,
        profile_csv,
        stress_svg,
        stress_csv,
        snapshot_svg,
    ])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::scene_options;

    #[test]
    fn mindlin_stiffness_is_the_like_grain_value() {
        // For like grains k_t/k_n = 8 G* √(R*ξ) / (2 E* √(R*ξ)) = 2(1 − ν)/(2 − ν)
        // (Mindlin 1949), 6/7 at ν = 1/4; the law once used G* = E*(1 − ν)/(2 − ν), twice this.
        let o = Options::default();
        let (law, _) = hertz_mindlin(&o, o.shear_rate).unwrap();
        let pair = PairProperties::new(1.0, SMALL, 1.0, SMALL);
        let xi = 1e-3 * SMALL;
        let kn = 2.0 * law.normal.elastic().effective_young() * (pair.effective_radius * xi).sqrt();
        let ratio = law.tangential.stiffness_at(xi, &pair) / kn;
        assert!((ratio - 6.0 / 7.0).abs() < 1e-12, "{ratio}");
        assert!((law.tangential.mu_static() - o.friction).abs() < 1e-15);
    }

    #[test]
    fn bin_fluctuations_exclude_the_mean_shear_across_the_bin() {
        // v = (2y + s·0.3, s·0.1) at y = 0, 1, 2, 3, each with s = +1 and s = −1: the noise
        // has zero mean and no correlation with y, so the residual about the fitted line is
        // the noise itself: Σ m c_x² = 8·0.09, Σ m c_x c_y = 8·0.03, Σ m c_y² = 8·0.01.
        let mut b = BinSums::default();
        for y in [0.0, 1.0, 2.0, 3.0] {
            for s in [1.0, -1.0] {
                b.add(1.0, 0.5, y, DVec2::new(2.0 * y + 0.3 * s, 0.1 * s));
            }
        }
        let r = b.fluctuations();
        for (got, want) in r.iter().zip([0.72, 0.24, 0.24, 0.08]) {
            assert!((got - want).abs() < 1e-12, "{r:?}");
        }
    }

    #[test]
    fn probe_finds_the_branch_length_of_a_wall_contact() {
        let m = std::f64::consts::PI * SMALL * SMALL;
        let probe = Probe::new(&[(SMALL, 1.0 / m), (LARGE, 0.5), (WALL, 0.0)]);
        // A small disk resting on a wall disk below it: branch (0, 1 − 0.01), force (0.5, 2).
        let contact = Kinematics {
            normal: DVec2::Y,
            overlap: 0.01,
            rate: 0.0,
            tangential_velocity: DVec2::ZERO,
            relative_spin: 0.0,
            pair: PairProperties::wall(m, SMALL * WALL / (SMALL + WALL)),
        };
        let response = Response {
            normal: 2.0,
            tangential: DVec2::new(0.5, 0.0),
            rolling_torque: 0.0,
        };
        probe.start();
        probe.record(&contact, &response);
        let s = probe.stop();
        assert_eq!(s.unmatched, 0);
        for (got, want) in s.tensor.iter().zip([0.0, 0.0, 0.99 * 0.5, 0.99 * 2.0]) {
            assert!((got - want).abs() < 1e-12, "{:?}", s.tensor);
        }
    }

    fn short(boundary: Boundary) -> Options {
        Options {
            boundary,
            particles: 300,
            time: 44.0,
            transient: 4.0,
            bins: 8,
            ..Options::default()
        }
    }

    #[test]
    fn lees_edwards_gives_linear_profile_and_bagnold_scaling() {
        let o = short(Boundary::LeesEdwards);
        let m = measure(&o, o.shear_rate).unwrap();
        // Homogeneous simple shear: the slope of ⟨v_x⟩(y) is the imposed rate.
        assert!(
            (m.slope / o.shear_rate - 1.0).abs() < 0.03,
            "slope {}",
            m.slope
        );
        // Torque balance: the stress is symmetric on average.
        assert!(m.asymmetry.abs() < 0.03 * m.shear_stress.0);
        // Bagnold: the same strain at twice the rate gives four times the stress; the
        // tolerance is three standard errors of the ratio at this size and length.
        let d = measure(
            &Options {
                shear_rate: 2.0,
                time: 22.0,
                transient: 2.0,
                ..o.clone()
            },
            o.shear_rate,
        )
        .unwrap();
        let ratio = d.shear_stress.0 / m.shear_stress.0;
        let se = ratio
            * ((d.shear_stress.1 / d.shear_stress.0).powi(2)
                + (m.shear_stress.1 / m.shear_stress.0).powi(2))
            .sqrt();
        eprintln!(
            "Lees–Edwards: slope/γ̇ {:.4}, asymmetry/τ {:.2e}, Bagnold ratio {ratio:.3} ± {se:.3}",
            m.slope / o.shear_rate,
            m.asymmetry / m.shear_stress.0
        );
        assert!(
            (ratio - 4.0).abs() < 3.0 * se.max(0.05),
            "ratio {ratio} ± {se}"
        );
    }

    #[test]
    fn walls_feel_the_stress_of_the_bulk() {
        // Momentum balance across the gap: the stress on the walls is the virial stress
        // of the flow between them, up to a boundary term that decays with run length.
        let o = short(Boundary::Walls);
        let m = measure(&o, o.shear_rate).unwrap();
        let (tau, p) = m.wall_stress.unwrap();
        eprintln!(
            "walls: wall/virial shear stress {:.4}, pressure {:.4}, slope/γ̇ {:.3}",
            tau / m.shear_stress.0,
            p / m.pressure.0,
            m.slope
        );
        assert!(
            (tau / m.shear_stress.0 - 1.0).abs() < 0.1,
            "{tau} vs {:?}",
            m.shear_stress
        );
        assert!(
            (p / m.pressure.0 - 1.0).abs() < 0.1,
            "{p} vs {:?}",
            m.pressure
        );
        // Rough walls drag the flow but let it slip: a positive slope below the imposed one.
        assert!(m.slope > 0.3 * 1.0 && m.slope < 1.0, "slope {}", m.slope);
    }

    #[test]
    fn hertz_material_has_the_asked_contact_time_and_restitution() {
        // The inverted E* must give back t_c from the crate's own Hertz contact time, and the
        // fitted damping e from the viscoelastic collision integral, for a small–small pair
        // at γ̇ d.
        let o = Options {
            law: Law::Hertz,
            ..Options::default()
        };
        let (law, v) = hertz_material(&o, o.shear_rate).unwrap();
        let m = std::f64::consts::PI * SMALL * SMALL;
        let pair = PairProperties::new(m, SMALL, m, SMALL);
        let t_c = NormalLaw::contact_time(&law, &pair, v).unwrap();
        assert!((t_c / o.contact_time - 1.0).abs() < 1e-12, "{t_c}");
        let e = viscoelastic_restitution(law.dissipation(&pair, v));
        assert!((e - o.restitution).abs() < 1e-6, "{e}");
    }

    #[test]
    fn bad_options_are_errors() {
        for bad in [
            ["--boundary", "box"],
            ["--packing", "0.95"],
            ["--transient", "50"],
            ["--contact-time", "0.5"],
            ["--law", "hooke"],
        ] {
            assert!(scene_options(&bad, Options::validate).is_err(), "{bad:?}");
        }
        assert!(scene_options(&[], Options::validate).is_ok());
    }
}

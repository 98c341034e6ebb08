//! A vibro-fluidised bed: inelastic disks on a sinusoidally vibrating plate, simulated event
//! by event.
//!
//! N disks of diameter d and mass m (units d = m = g = 1) rest in layers on a plate that
//! moves as A sin(ωt), periodic in x (or between side walls). The plate feeds energy in at
//! its collisions, the inelastic collisions between disks take it out, and after a
//! transient the bed reaches a steady state with a dense, cool lower part and a dilute, hot
//! gas above it. The event-driven engine is the classical method here (McNamara & Luding
//! 1998): collisions are instantaneous at these speeds, the plate is hit at the exact first
//! root of gap(t) = 0, and the TC model (Luding & McNamara 1998) keeps the dense layer
//! near the plate from collapsing.
//!
//! Measured, time-averaged over many periods at phases spread uniformly over the cycle:
//! number density n(z), granular temperature T(z) and its parts T_x, T_z against height, the
//! centre-of-mass height, and two checks against theory in the dilute top of the bed:
//!
//! - **barometric decay**: an ideal gas at temperature T_z in gravity has
//!   n(z) ∝ exp(−m g z / T_z); the fitted decay length ℓ is compared with T_z/(m g);
//! - **hydrostatic balance**: the steady z-momentum balance says the kinetic pressure
//!   n T_z equals the weight of the bed above, m g ∫_z^∞ n dz, wherever collisional
//!   momentum transfer is negligible (the dilute top).
//!
//! The physics and the measured output are in `docs/scenes/vibrated_bed.md`.

use std::fmt::Write as _;
use std::path::Path;

use granular::collision::PerfectSlip;
use granular::core::rng;
use granular::events::{CollapseDetector, EventDriven};
use granular::prelude::*;
use granular::scene::wall::{Motion, Plane};
use granular::scene::{Mass, generate, observables};

use crate::svg::{Plot, Series, Style, viridis};
use crate::{Report, png::Image};

/// Gravity, particle diameter and mass: the units of the scene.
const G: f64 = 1.0;
const DIAMETER: f64 = 1.0;
const MASS: f64 = 1.0;
/// Area of a disk.
const DISK_AREA: f64 = std::f64::consts::PI * 0.25 * DIAMETER * DIAMETER;
/// Height bins of the profiles, in diameters.
const BIN: f64 = 0.5;
/// Sampling interval in periods: 1/(8φ) with φ the golden ratio, so that the sampled phases
/// fill the cycle uniformly (an irrational step never locks onto the drive).
const SAMPLE_STEP: f64 = 1.0 / (8.0 * 1.618_033_988_749_895);
/// The dilute top where the ideal-gas laws are tested: area fraction below this.
const DILUTE: f64 = 0.05;
/// Bins with fewer particle samples than this are too noisy for the fit (±5 % in n).
const MIN_SAMPLES: f64 = 400.0;

/// Options of the vibrated bed.
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct Options {
    /// Number of disks.
    #[arg(long, default_value_t = Options::default().particles)]
    pub particles: usize,
    /// Width of the bed, in diameters.
    #[arg(long, default_value_t = Options::default().width)]
    pub width: f64,
    /// Restitution of disk–disk collisions.
    #[arg(long, default_value_t = Options::default().restitution)]
    pub restitution: f64,
    /// Restitution of disk–plate (and side-wall) collisions. Below 1 a disk that lands
    /// softly while the plate accelerates upwards locks onto it by infinitely many ever
    /// shorter bounces (chattering, Luck & Mehta 1993), which neither the TC model nor the
    /// threshold stops; hence an elastic plate by default.
    #[arg(long, default_value_t = Options::default().wall_restitution)]
    pub wall_restitution: f64,
    /// Vibration amplitude A, in diameters.
    #[arg(long, default_value_t = Options::default().amplitude)]
    pub amplitude: f64,
    /// Vibration frequency f (cycles per unit time √(d/g)).
    #[arg(long, default_value_t = Options::default().frequency)]
    pub frequency: f64,
    /// Total simulated time.
    #[arg(long = "t-end", default_value_t = Options::default().time)]
    pub time: f64,
    /// Transient before averaging starts.
    #[arg(long, default_value_t = Options::default().transient)]
    pub transient: f64,
    /// TC-model duration t_c: a collision is elastic if a partner collided less than t_c ago.
    #[arg(long = "tc-duration", default_value_t = Options::default().tc)]
    pub tc: f64,
    /// Collisions approaching slower than this speed (in √(g d)) are elastic: the remedy
    /// for a disk chattering on the plate, whose bounces shrink to nothing in the phase when
    /// the plate accelerates upwards.
    #[arg(long, default_value_t = Options::default().threshold)]
    pub threshold: f64,
    /// Side walls at x = 0 and x = width instead of periodic boundaries.
    #[arg(long)]
    pub side_walls: bool,
    /// Random seed of the initial velocities.
    #[arg(long, default_value_t = Options::default().seed)]
    pub seed: u64,
}

impl Default for Options {
    /// 360 disks, 6 layers at rest on a 60 d wide plate, e = 0.9, elastic plate,
    /// A = 0.1 d, f = 5 (Γ = 98.7, plate speed 3.14 √(gd)), 1000 time units of which 100
    /// transient (4500 periods averaged), t_c = 10⁻⁴, threshold 10⁻³ √(gd).
    fn default() -> Self {
        Self {
            particles: 360,
            width: 60.0,
            restitution: 0.9,
            wall_restitution: 1.0,
            amplitude: 0.1,
            frequency: 5.0,
            time: 1000.0,
            transient: 100.0,
            tc: 1e-4,
            threshold: 1e-3,
            side_walls: false,
            seed: 1,
        }
    }
}

impl Options {
    /// A short version for the tour: half the bed for a fifth of the time (still 800
    /// averaged periods).
    #[must_use]
    pub fn tour() -> Self {
        Self {
            particles: 180,
            width: 30.0,
            time: 200.0,
            transient: 40.0,
            ..Self::default()
        }
    }

    /// Checks every option.
    ///
    /// # Errors
    /// The first option out of range, with its value.
    pub fn validate(&self) -> Result<(), String> {
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(format!("--{name} must be finite and positive, got {v}"))
            }
        };
        positive("width", self.width)?;
        positive("amplitude", self.amplitude)?;
        positive("frequency", self.frequency)?;
        positive("t-end", self.time)?;
        positive("tc-duration", self.tc)?;
        positive("threshold", self.threshold)?;
        if self.particles == 0 {
            return Err("--particles must be at least 1".into());
        }
        if self.width < 4.0 * DIAMETER {
            return Err(format!("--width {} is below 4 diameters", self.width));
        }
        if !(self.transient.is_finite() && (0.0..self.time).contains(&self.transient)) {
            return Err(format!(
                "--transient {} must lie in [0, --t-end {})",
                self.transient, self.time
            ));
        }
        Ok(())
    }

    /// Angular frequency ω = 2πf.
    fn omega(&self) -> f64 {
        std::f64::consts::TAU * self.frequency
    }

    /// The dimensionless acceleration Γ = A ω² / g.
    #[must_use]
    pub fn gamma(&self) -> f64 {
        self.amplitude * self.omega().powi(2) / G
    }
}

/// Runs the bed, writes `profiles.svg`, `profiles.csv` and `snapshot.png` into `out`, and
/// returns the closing report.
///
/// # Errors
/// Invalid options, a failure of the engine (an inelastic collapse the TC model did not
/// prevent), or a file that cannot be written.
pub fn run(options: &Options, out: &Path) -> Result<Report, Box<dyn std::error::Error>> {
    options.validate()?;
    let o = options;
    let period = 1.0 / o.frequency;
    let mut bed = Bed::new(o)?;

    bed.advance_to(o.transient)?;
    let before = bed.totals();
    let step = SAMPLE_STEP * period;
    let samples = ((o.time - o.transient) / step).floor() as usize;
    let mut profile = Profile::new(-o.amplitude);
    let (mut com, mut temperature) = (0.0, 0.0);
    let bar = crate::progress::bar(samples as u64, "sampling");
    for k in 1..=samples {
        bed.advance_to(o.transient + k as f64 * step)?;
        bar.inc(1);
        let p = bed.engine.scene().particles();
        profile.add(p.positions(), p.velocities());
        com += observables::centre_of_mass(p).map_or(0.0, |c| c.y);
        temperature += observables::granular_temperature(p);
    }
    bar.finish_and_clear();
    let totals = bed.totals();
    let collisions = totals.all_collisions() - before.all_collisions();
    let wall_seconds = totals.wall_seconds - before.wall_seconds;
    let (com, temperature) = (com / samples as f64, temperature / samples as f64);

    let rows = profile.rows(o.width);
    let fit = Barometric::fit(&rows, o.restitution);
    write_csv(&rows, &out.join("profiles.csv"))?;
    profiles_svg(&rows, fit.as_ref(), o).write_to(&out.join("profiles.svg"))?;
    snapshot(&bed, o).write(&out.join("snapshot.png"))?;

    let mut r = Report::new();
    r.line("scene", "vibrated bed, event-driven, units d = m = g = 1")
        .line("particles", o.particles)
        .num("width", o.width, 4)
        .num("layers_at_rest", o.particles as f64 * DIAMETER / o.width, 3)
        .line(
            "boundaries",
            if o.side_walls {
                "side walls"
            } else {
                "periodic in x"
            },
        )
        .num("restitution", o.restitution, 3)
        .num("wall_restitution", o.wall_restitution, 3)
        .num("amplitude", o.amplitude, 4)
        .num("frequency", o.frequency, 4)
        .num("gamma", o.gamma(), 4)
        .num("plate_speed", o.amplitude * o.omega(), 4)
        .num("tc", o.tc, 3)
        .num("elastic_below_speed", o.threshold, 3)
        .num("periods_averaged", (o.time - o.transient) / period, 4)
        .line("samples", samples)
        .line("collisions_averaged", collisions)
        .num(
            "collisions_per_particle_per_unit_time",
            collisions as f64 / (o.particles as f64 * (o.time - o.transient)),
            4,
        )
        .num("wall_seconds", wall_seconds, 4)
        .num(
            "collisions_per_second",
            collisions as f64 / wall_seconds.max(1e-300),
            4,
        )
        .num(
            "events_per_second",
            (totals.events - before.events) as f64 / wall_seconds.max(1e-300),
            4,
        )
        .num("centre_of_mass_height", com, 4)
        .num("mean_temperature", mean_of(&rows, |r| r.t), 4)
        .num("mean_temperature_x", mean_of(&rows, |r| r.tx), 4)
        .num("mean_temperature_z", mean_of(&rows, |r| r.tz), 4)
        .num("mean_instantaneous_temperature", temperature, 4);
    match &fit {
        Some(f) => {
            r.line(
                "dilute_range_z",
                format!("{:.2} .. {:.2}", f.lower, f.upper),
            )
            .num("barometric_decay_length", f.length, 4)
            .num("barometric_decay_length_error", f.error, 2)
            .num("tz_over_mg", f.tz / (MASS * G), 4)
            .num("t_over_mg", f.t / (MASS * G), 4)
            .num(
                "decay_length_over_tz_over_mg",
                f.length * MASS * G / f.tz,
                4,
            )
            .num("kinetic_pressure_over_weight_above", f.pressure_ratio, 4)
            .num(
                "kinetic_pressure_over_weight_above_largest_deviation",
                f.pressure_deviation,
                3,
            )
            .num("enskog_pressure_over_weight_above", f.enskog_ratio, 4);
        }
        None => {
            r.line(
                "barometric_decay_length",
                "no dilute top with enough samples (raise --t-end or --amplitude)",
            );
        }
    }
    r.line("output", out.display());
    Ok(r)
}

type BedEngine = EventDriven<DVec2, Spinless, PerfectSlip>;

/// The bed: an event-driven engine and the options it was built from.
#[derive(Debug)]
struct Bed {
    engine: BedEngine,
    options: Options,
}

impl Bed {
    /// The disks dropped as a gas onto the plate: placed at random at area fraction 0.3
    /// above it, Maxwell–Boltzmann velocities at T = m g d.
    fn new(o: &Options) -> Result<Self, Box<dyn std::error::Error>> {
        let a = 0.5 * DIAMETER;
        let packing = 0.3;
        // Tall enough for a few more than N disks at this area fraction; the extra are
        // dropped.
        let height = 1.02 * o.particles as f64 * std::f64::consts::PI * a * a / (packing * o.width)
            + DIAMETER;
        let mut rng = rng::stream(o.seed, 0);
        let mut inits = generate::random_packing(
            DVec2::new(0.0, o.amplitude),
            DVec2::new(o.width, o.amplitude + height),
            a,
            packing,
            &mut rng,
        )?;
        inits.truncate(o.particles);
        let mut scene = scene(o, inits.into_iter().map(|p| p.mass(Mass::Given(MASS))))?;
        generate::maxwell_boltzmann(scene.particles_mut(), MASS * G * DIAMETER, &mut rng)?;
        Ok(Self {
            engine: engine(scene, o)?,
            options: o.clone(),
        })
    }

    /// Advances to simulated time `t`.
    fn advance_to(&mut self, t: f64) -> Result<(), Box<dyn std::error::Error>> {
        self.engine.advance_to(t)?;
        Ok(())
    }

    /// Counts since the start.
    fn totals(&self) -> granular::events::Stats {
        *self.engine.totals()
    }

    /// Height of the plate now.
    fn plate(&self) -> f64 {
        let o = &self.options;
        o.amplitude * (o.omega() * self.engine.time()).sin()
    }
}

/// The bed's scene: gravity, the plate, periodic in x or side walls.
fn scene(
    o: &Options,
    inits: impl IntoIterator<Item = ParticleInit<DVec2>>,
) -> Result<Scene<DVec2>, Box<dyn std::error::Error>> {
    let plate = Plane::new(DVec2::ZERO, DVec2::Y)?.moving(Motion::sinusoidal(
        DVec2::new(0.0, o.amplitude),
        o.frequency,
        0.0,
    )?);
    let mut builder = Scene::<DVec2>::builder()
        .gravity(DVec2::new(0.0, -G))
        .wall(SceneWall::new(plate))
        .particles(inits);
    if o.side_walls {
        builder = builder
            .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::X)?))
            .wall(SceneWall::new(Plane::new(
                DVec2::new(o.width, 0.0),
                -DVec2::X,
            )?));
    } else {
        // The grid's height: the cells above it extend to infinity, so a high flier is
        // still found, only less cheaply.
        let top = 20.0 * DIAMETER + 8.0 * o.particles as f64 * DIAMETER / o.width;
        builder = builder
            .domain(
                DVec2::new(0.0, -o.amplitude - DIAMETER),
                DVec2::new(o.width, top),
            )
            .periodic([true, false]);
    }
    Ok(builder.build()?)
}

/// The event-driven engine with the TC model and the velocity threshold.
fn engine(scene: Scene<DVec2>, o: &Options) -> Result<BedEngine, Box<dyn std::error::Error>> {
    let law = |e: f64| Restitution::new(e).map(PerfectSlip::new);
    Ok(EventDriven::builder(scene, law(o.restitution)?)
        .wall_law(law(o.wall_restitution)?)
        .tc_model(o.tc)
        .elastic_below(o.threshold)
        // With the TC model on, intervals stop shrinking near t_c, so a run of shrinking
        // intervals is a collapse only far below it; the default factor 10⁻³ would fire on
        // the bed's dense bottom layer long before the TC model acts.
        .collapse(
            CollapseDetector::default()
                .shrinking(24, 1e-3 * o.tc.min(1.0))?
                .roundoff(16, 100_000)?,
        )
        .build()?)
}

/// Time-averaged sums per height bin of the particle centres.
#[derive(Debug, Clone)]
struct Profile {
    /// Height of the lower edge of bin 0.
    base: f64,
    samples: usize,
    count: Vec<f64>,
    /// Σ v_x, Σ v_z, Σ v_x², Σ v_z² per bin.
    sums: Vec<[f64; 4]>,
}

/// One height bin of the averaged profile.
#[derive(Debug, Clone, Copy)]
struct Row {
    /// Bin centre.
    z: f64,
    /// Particle samples in the bin.
    count: f64,
    /// Number density (centres per unit area).
    n: f64,
    /// Granular temperature (T_x + T_z)/2 and its parts m⟨δv_x²⟩, m⟨δv_z²⟩.
    t: f64,
    tx: f64,
    tz: f64,
}

impl Profile {
    fn new(base: f64) -> Self {
        Self {
            base,
            samples: 0,
            count: Vec::new(),
            sums: Vec::new(),
        }
    }

    fn add(&mut self, positions: &[DVec2], velocities: &[DVec2]) {
        self.samples += 1;
        for (p, v) in positions.iter().zip(velocities) {
            let bin = ((p.y - self.base) / BIN).floor().max(0.0) as usize;
            if bin >= self.count.len() {
                self.count.resize(bin + 1, 0.0);
                self.sums.resize(bin + 1, [0.0; 4]);
            }
            self.count[bin] += 1.0;
            let s = &mut self.sums[bin];
            s[0] += v.x;
            s[1] += v.y;
            s[2] += v.x * v.x;
            s[3] += v.y * v.y;
        }
    }

    /// The averaged rows over a bed of `width`; empty bins are left out.
    fn rows(&self, width: f64) -> Vec<Row> {
        let area = width * BIN * self.samples.max(1) as f64;
        self.count
            .iter()
            .zip(&self.sums)
            .enumerate()
            .filter(|(_, (c, _))| **c > 0.0)
            .map(|(k, (&c, s))| {
                let (ux, uz) = (s[0] / c, s[1] / c);
                let tx = MASS * (s[2] / c - ux * ux).max(0.0);
                let tz = MASS * (s[3] / c - uz * uz).max(0.0);
                Row {
                    z: self.base + (k as f64 + 0.5) * BIN,
                    count: c,
                    n: c / area,
                    t: 0.5 * (tx + tz),
                    tx,
                    tz,
                }
            })
            .collect()
    }
}

/// Count-weighted mean of a column over the whole bed.
fn mean_of(rows: &[Row], f: impl Fn(&Row) -> f64) -> f64 {
    let total: f64 = rows.iter().map(|r| r.count).sum();
    rows.iter().map(|r| r.count * f(r)).sum::<f64>() / total.max(1.0)
}

/// The ideal-gas checks in the dilute top of the bed.
#[derive(Debug, Clone, Copy)]
struct Barometric {
    lower: f64,
    upper: f64,
    /// Fitted decay length ℓ of n ∝ exp(−z/ℓ) and its standard error.
    length: f64,
    error: f64,
    /// ln n at z = 0 of the fit.
    intercept: f64,
    /// Count-weighted T_z and T over the range.
    tz: f64,
    t: f64,
    /// Mean of n T_z / (m g ∫_z^∞ n) over the range, and its largest deviation from 1.
    pressure_ratio: f64,
    pressure_deviation: f64,
    /// The same with the Enskog pressure n T_z + n T (1 + e) φ χ(φ).
    enskog_ratio: f64,
}

/// Henderson's contact value of the pair correlation of hard disks at area fraction φ,
/// χ = (1 − 7φ/16)/(1 − φ)².
fn henderson(phi: f64) -> f64 {
    (1.0 - 7.0 * phi / 16.0) / ((1.0 - phi) * (1.0 - phi))
}

impl Barometric {
    /// Fits ln n = c − z/ℓ by least squares weighted with the samples per bin (the Poisson
    /// variance of ln n is 1/count) over the bins above the density maximum whose area
    /// fraction is below [`DILUTE`] and that hold at least [`MIN_SAMPLES`]; the standard
    /// error comes from the residuals (samples close in time are correlated, so the
    /// Poisson weights alone would understate it). `None` with fewer than 4 such bins.
    fn fit(rows: &[Row], restitution: f64) -> Option<Self> {
        let peak = rows
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.n.total_cmp(&b.1.n))?
            .0;
        let range: Vec<usize> = (peak..rows.len())
            .filter(|&k| rows[k].n * DISK_AREA < DILUTE && rows[k].count >= MIN_SAMPLES)
            .collect();
        if range.len() < 4 {
            return None;
        }
        let w: f64 = range.iter().map(|&k| rows[k].count).sum();
        let mean = |f: &dyn Fn(&Row) -> f64| {
            range
                .iter()
                .map(|&k| rows[k].count * f(&rows[k]))
                .sum::<f64>()
                / w
        };
        let (zm, ym) = (mean(&|r| r.z), mean(&|r| r.n.ln()));
        let sxx: f64 = range
            .iter()
            .map(|&k| rows[k].count * (rows[k].z - zm).powi(2))
            .sum();
        let sxy: f64 = range
            .iter()
            .map(|&k| rows[k].count * (rows[k].z - zm) * (rows[k].n.ln() - ym))
            .sum();
        let slope = sxy / sxx;
        let residual: f64 = range
            .iter()
            .map(|&k| rows[k].count * (rows[k].n.ln() - ym - slope * (rows[k].z - zm)).powi(2))
            .sum();
        let slope_error = (residual / (range.len() - 2) as f64 / sxx).sqrt();
        // Weight of the bed above each bin centre, per unit width: the bins above plus half
        // of this one.
        let mut above = vec![0.0; rows.len()];
        let mut acc = 0.0;
        for k in (0..rows.len()).rev() {
            above[k] = MASS * G * (acc + 0.5 * rows[k].n * BIN);
            acc += rows[k].n * BIN;
        }
        let ratios: Vec<f64> = range
            .iter()
            .map(|&k| rows[k].n * rows[k].tz / above[k])
            .collect();
        // The collisional part of the Enskog pressure of inelastic disks, (1 + e) φ χ(φ) n T.
        let collisional = |r: &Row| {
            let phi = r.n * DISK_AREA;
            (1.0 + restitution) * phi * henderson(phi) * r.n * r.t
        };
        let enskog_ratios: Vec<f64> = range
            .iter()
            .map(|&k| {
                let r = &rows[k];
                (r.n * r.tz + collisional(r)) / above[k]
            })
            .collect();
        Some(Self {
            lower: rows[range[0]].z,
            upper: rows[range[range.len() - 1]].z,
            length: -1.0 / slope,
            error: slope_error / (slope * slope),
            intercept: ym - slope * zm,
            tz: mean(&|r| r.tz),
            t: mean(&|r| r.t),
            pressure_ratio: ratios.iter().sum::<f64>() / ratios.len() as f64,
            pressure_deviation: ratios.iter().map(|r| (r - 1.0).abs()).fold(0.0, f64::max),
            enskog_ratio: enskog_ratios.iter().sum::<f64>() / enskog_ratios.len() as f64,
        })
    }
}

fn write_csv(rows: &[Row], path: &Path) -> std::io::Result<()> {
    let mut s = String::from("z,samples,number_density,area_fraction,T,T_x,T_z\n");
    for r in rows {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{}",
            r.z,
            r.count,
            r.n,
            r.n * DISK_AREA,
            r.t,
            r.tx,
            r.tz
        );
    }
    std::fs::write(path, s)
}

/// Two plots side by side in one SVG document.
#[derive(Debug)]
struct Panels(Vec<Plot>);

impl Panels {
    fn write_to(&self, path: &Path) -> std::io::Result<()> {
        let rendered: Vec<String> = self.0.iter().map(Plot::render).collect();
        let size = |s: &str, attribute: &str| -> f64 {
            let key = format!("{attribute}=\"");
            s.split_once(&key)
                .and_then(|(_, rest)| rest.split('"').next()?.parse().ok())
                .unwrap_or(0.0)
        };
        let width: f64 = rendered.iter().map(|s| size(s, "width")).sum();
        let height = rendered
            .iter()
            .map(|s| size(s, "height"))
            .fold(0.0, f64::max);
        let mut doc = format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}">"#
        );
        doc.push('\n');
        let mut x = 0.0;
        for s in &rendered {
            // Each plot is a complete <svg>; nested, it is placed by its x attribute.
            doc.push_str(&s.replacen("<svg ", &format!("<svg x=\"{x}\" "), 1));
            x += size(s, "width");
        }
        doc.push_str("</svg>\n");
        std::fs::write(path, doc)
    }
}

fn profiles_svg(rows: &[Row], fit: Option<&Barometric>, o: &Options) -> Panels {
    let title = format!(
        "N = {}, e = {}, A = {}, f = {} (Γ = {:.3})",
        o.particles,
        o.restitution,
        o.amplitude,
        o.frequency,
        o.gamma()
    );
    let mut density = Plot::new(
        &format!("number density, {title}"),
        "height z of the centre (d)",
        "n (centres per d²)",
    )
    .log(false, true);
    density.add(Series::new(
        "n(z), time-averaged",
        rows.iter().map(|r| (r.z, r.n)).collect(),
        Style::Points,
    ));
    let mut temperature = Plot::new(
        "granular temperature",
        "height z of the centre (d)",
        "T (m g d)",
    );
    for (label, f) in [
        ("T = (T_x + T_z)/2", (|r: &Row| r.t) as fn(&Row) -> f64),
        ("T_z = m⟨δv_z²⟩", |r: &Row| r.tz),
        ("T_x = m⟨δv_x²⟩", |r: &Row| r.tx),
    ] {
        temperature.add(Series::new(
            label,
            rows.iter()
                .filter(|r| r.count >= MIN_SAMPLES)
                .map(|r| (r.z, f(r)))
                .collect(),
            Style::Line,
        ));
    }
    if let Some(f) = fit {
        let line = |z: f64| (f.intercept - z / f.length).exp();
        density.add(Series::new(
            &format!("barometric fit, ℓ = {:.3}", f.length),
            vec![(f.lower, line(f.lower)), (f.upper, line(f.upper))],
            Style::Dashed,
        ));
        // The ideal-gas decay with the measured T_z, drawn from the fit's lower end.
        let l = f.tz / (MASS * G);
        density.add(Series::new(
            &format!("exp(−m g z/T_z), T_z/(m g) = {l:.3}"),
            vec![
                (f.lower, line(f.lower)),
                (f.upper, line(f.lower) * (-(f.upper - f.lower) / l).exp()),
            ],
            Style::Dashed,
        ));
        temperature.add(Series::new(
            "m g ℓ (barometric fit)",
            vec![
                (f.lower, MASS * G * f.length),
                (f.upper, MASS * G * f.length),
            ],
            Style::Dashed,
        ));
    }
    Panels(vec![density, temperature])
}

/// The bed at the final time: disks coloured by speed (viridis, fastest yellow), the plate
/// in grey at its current height.
fn snapshot(bed: &Bed, o: &Options) -> Image {
    let p = bed.engine.scene().particles();
    let scale = (900.0 / o.width).clamp(2.0, 16.0);
    let bottom = -o.amplitude - DIAMETER;
    // Up to the highest disk, but no taller than 3000 pixels (a rare high flier is left out).
    let top = (p.positions().iter().map(|x| x.y).fold(0.0, f64::max) + DIAMETER)
        .max(4.0 * o.particles as f64 / o.width)
        .min(bottom + 3000.0 / scale);
    let (w, h) = (
        (o.width * scale).ceil() as usize,
        ((top - bottom) * scale).ceil() as usize,
    );
    let mut image = Image::new(w, h, [255, 255, 255]);
    let to_px = |y: f64| (top - y) * scale;
    let plate = bed.plate();
    for row in to_px(plate).floor() as i64..image.height() as i64 {
        for x in 0..w as i64 {
            image.set(x, row, [110, 110, 110]);
        }
    }
    let speeds: Vec<f64> = p.velocities().iter().map(|v| v.length()).collect();
    let fastest = speeds.iter().copied().fold(1e-300, f64::max);
    for (x, s) in p.positions().iter().zip(&speeds) {
        let (r, g, b) = viridis(s / fastest);
        image.disk(x.x * scale, to_px(x.y), 0.5 * DIAMETER * scale, [r, g, b]);
    }
    image
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::scene_options;

    #[test]
    fn dilute_top_is_in_hydrostatic_balance_and_decays_barometrically() {
        // The tour's bed: 180 disks on a 30 d plate, 800 periods averaged.
        let o = Options::tour();
        let mut bed = Bed::new(&o).unwrap();
        bed.advance_to(o.transient).unwrap();
        let step = SAMPLE_STEP / o.frequency;
        let mut profile = Profile::new(-o.amplitude);
        let samples = ((o.time - o.transient) / step) as usize;
        for k in 1..=samples {
            bed.advance_to(o.transient + k as f64 * step).unwrap();
            let p = bed.engine.scene().particles();
            profile.add(p.positions(), p.velocities());
        }
        let rows = profile.rows(o.width);
        // Every disk is counted once per sample.
        let counted: f64 = rows.iter().map(|r| r.count).sum();
        assert!((counted - (samples * o.particles) as f64).abs() < 0.5);
        let fit = Barometric::fit(&rows, o.restitution).expect("a dilute top");
        eprintln!("{fit:?}");
        // Steady z-momentum balance: Enskog pressure = weight above, to the few per cent
        // that the sampling noise of the top bins allows.
        assert!((fit.enskog_ratio - 1.0).abs() < 0.05, "{fit:?}");
        // The ideal-gas barometric law with the measured T_z, within 15 % (the temperature
        // still varies over the fitted range).
        assert!(
            (fit.length * MASS * G / fit.tz - 1.0).abs() < 0.15,
            "{fit:?}"
        );
    }

    #[test]
    fn bad_options_are_refused() {
        let parse = |v: &[&str]| scene_options(v, Options::validate);
        assert!(parse(&[]).is_ok());
        assert!(parse(&["--amplitude", "-0.1"]).is_err());
        assert!(parse(&["--transient", "2000"]).is_err());
        assert!(parse(&["--width", "2"]).is_err());
        assert!(parse(&["--particles", "0"]).is_err());
        assert!(parse(&["--frequency", "nan"]).is_err());
        assert!(parse(&["--restitution", "1.5"]).is_ok_and(|o| build_fails(&o)));
    }

    /// A restitution outside [0, 1] passes the option parser and is refused by the law.
    fn build_fails(o: &Options) -> bool {
        Bed::new(o).is_err()
    }
}

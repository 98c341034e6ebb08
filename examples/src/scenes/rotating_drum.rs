//! A 2D rotating drum partly filled with frictional disks: the dynamic angle of repose of the
//! free surface against the rotation rate in the rolling regime.
//!
//! Disks of diameters uniform in [0.8, 1.2] (mean d = 1, density 1, g = 1 along −y) are
//! poured ([`Pour`]) into a drum of inner radius R (in d) standing still, and settle. The
//! drum then turns counter-clockwise at Ω, given by the Froude number Fr = Ω² R / g, from the
//! settled bed for each Fr in turn: after a transient rotation the bed flows steadily, a
//! thin layer rolling down an inclined free surface over a bed that turns with the drum.
//! Contacts are linear spring–dashpots (restitution `restitution`, contact time
//! `contact_time`) with Cundall–Strack friction μ between disks and μ_w at the drum (a
//! rougher drum keeps the bed from slipping as a block).
//!
//! **Angle of the free surface**, two methods on the same snapshots:
//!
//! - the principal axis of the bed: a flat-topped bed is a circular segment, symmetric about
//!   the perpendicular to its chord, so its second moment of area has its principal axes
//!   along and across the chord; the angle of the major axis is that of the surface (exact
//!   for a flat surface, the mean inclination for a curved one);
//! - a line fitted to the surface disks: along the principal axis, the middle 60 % of the
//!   chord is cut in bins two diameters wide; the highest disk of each bin (across the axis)
//!   is a surface disk, and a least-squares line through them gives the angle.
//!
//! The angle is averaged over `samples` snapshots spread over the measured rotation; its
//! statistical error is that of four block means, and half the difference of the two
//! methods is added in quadrature as the systematic part.

use std::fmt::Write as _;
use std::path::Path;

use granular::core::Spinning;
use granular::prelude::*;
use granular::scene::Mass;
use granular::scene::wall::{Drum, SceneWall};
use granular::soft::law::{
    CundallStrack, Frictional, LinearSpringDashpot, LinearVariant, TangentialStiffness,
};
use granular::soft::{Pour, SoftEngine};

use crate::png::Image;
use crate::svg::{Plot, Series, Style, viridis};
use crate::{Report, progress};

/// Gravity and the mean diameter: the units.
const G: f64 = 1.0;
const DIAMETER: f64 = 1.0;
/// Radii of the disks (diameters uniform in [0.8, 1.2]).
const A_MIN: f64 = 0.4;
const A_MAX: f64 = 0.6;

/// The law of the scene's contacts.
type Law = Frictional<LinearSpringDashpot>;
/// The engine of the scene.
type Drummer = SoftEngine<DVec2, Spinning, Law>;

/// Options of the rotating drum.
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct Options {
    /// Froude numbers Fr = Ω² R / g to run, comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = Options::default().froude)]
    pub froude: Vec<f64>,
    /// Inner radius of the drum, in mean diameters.
    #[arg(long, default_value_t = Options::default().radius)]
    pub radius: f64,
    /// Number of disks.
    #[arg(long, default_value_t = Options::default().particles)]
    pub particles: usize,
    /// Friction coefficient between disks.
    #[arg(long, default_value_t = Options::default().friction)]
    pub friction: f64,
    /// Friction coefficient between a disk and the drum.
    #[arg(long, default_value_t = Options::default().wall_friction)]
    pub wall_friction: f64,
    /// Restitution of head-on contacts.
    #[arg(long, default_value_t = Options::default().restitution)]
    pub restitution: f64,
    /// Contact time, in √(d/g).
    #[arg(long = "contact-time", default_value_t = Options::default().contact_time)]
    pub contact_time: f64,
    /// Rotation before the measurement, in radians.
    #[arg(long, default_value_t = Options::default().transient)]
    pub transient: f64,
    /// Rotation measured over, in radians.
    #[arg(long, default_value_t = Options::default().measure)]
    pub measure: f64,
    /// Snapshots measured per Froude number.
    #[arg(long, default_value_t = Options::default().samples)]
    pub samples: usize,
    /// Random seed of the pour.
    #[arg(long, default_value_t = Options::default().seed)]
    pub seed: u64,
}

impl Default for Options {
    /// 150 disks (45 % of the drum's area) in a drum of radius 10 d, μ = 0.5, μ_w = 1,
    /// e = 0.5, t_c = 0.05 √(d/g); Fr = 10⁻⁴ … 10⁻², each after 1 rad of transient over
    /// 2 rad in 64 snapshots.
    fn default() -> Self {
        Self {
            froude: vec![1e-4, 3e-4, 1e-3, 3e-3, 1e-2],
            radius: 10.0,
            particles: 150,
            friction: 0.5,
            wall_friction: 1.0,
            restitution: 0.5,
            contact_time: 0.05,
            transient: 1.0,
            measure: 2.0,
            samples: 64,
            seed: 1,
        }
    }
}

impl Options {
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
        if self.froude.is_empty() {
            return Err("--froude needs at least one value".into());
        }
        for &fr in &self.froude {
            positive("froude", fr)?;
        }
        positive("radius", self.radius)?;
        positive("friction", self.friction)?;
        positive("wall-friction", self.wall_friction)?;
        positive("contact-time", self.contact_time)?;
        positive("transient", self.transient)?;
        positive("measure", self.measure)?;
        if !(self.restitution > 0.0 && self.restitution <= 1.0) {
            return Err(format!(
                "--restitution must lie in (0, 1], got {}",
                self.restitution
            ));
        }
        if self.radius < 5.0 {
            return Err(format!("--radius {} is below 5 diameters", self.radius));
        }
        // Disks fill at most ~82 % of their area; beyond 70 % of the drum the bed has no
        // free surface to speak of.
        let fill = self.particles as f64 * 0.25 * DIAMETER * DIAMETER / self.radius.powi(2);
        if self.particles < 20 || fill > 0.7 * 0.82 {
            return Err(format!(
                "--particles {} must be at least 20 and fill at most 70 % of the drum",
                self.particles
            ));
        }
        if self.samples < 4 {
            return Err(format!("--samples {} is below 4", self.samples));
        }
        Ok(())
    }
}

/// The angle of the free surface at one Froude number.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Angle {
    /// The Froude number.
    pub froude: f64,
    /// Mean angle of the principal axis, degrees.
    pub principal: f64,
    /// Mean angle of the surface line, degrees.
    pub surface: f64,
    /// The reported angle: the mean of the two, degrees.
    pub angle: f64,
    /// Its error: block-mean statistics and half the methods' difference, degrees.
    pub error: f64,
}

/// Runs the drum, writes `snapshot.png` and `angle.svg` into `out`, and returns the closing
/// report.
///
/// # Errors
/// Invalid options, an engine failure, or a file that cannot be written.
pub fn run(options: &Options, out: &Path) -> Result<Report, Box<dyn std::error::Error>> {
    options.validate()?;
    let o = options;
    let settled = fill(o)?;
    let mut angles = Vec::new();
    let bar = progress::bar((o.froude.len() * o.samples) as u64, "turning");
    let mut last = None;
    for &fr in &o.froude {
        let (angle, engine) = turn(o, &settled, fr, &bar)?;
        angles.push(angle);
        last = Some(engine);
    }
    bar.finish_and_clear();
    if let Some(engine) = &last {
        snapshot(engine, o.radius).write(&out.join("snapshot.png"))?;
    }
    plot(&angles).write(&out.join("angle.svg"))?;
    let mut csv = String::from("froude,principal_deg,surface_deg,angle_deg,error_deg\n");
    for a in &angles {
        let _ = writeln!(
            csv,
            "{},{},{},{},{}",
            a.froude, a.principal, a.surface, a.angle, a.error
        );
    }
    std::fs::write(out.join("angle.csv"), csv)?;
    let mut report = Report::new();
    report
        .line("particles", o.particles)
        .num("drum_radius", o.radius, 4)
        .num("friction", o.friction, 3)
        .num("wall_friction", o.wall_friction, 3);
    for a in &angles {
        let key = format!("angle_fr_{:.0e}", a.froude)
            .replace('-', "m")
            .replace('.', "p");
        report.line(&key, format!("{:.2} ± {:.2} deg", a.angle, a.error));
    }
    // Each angle at least the one before, within their errors.
    let rising = angles
        .windows(2)
        .all(|w| w[1].angle + w[1].error >= w[0].angle - w[0].error);
    report.line("angle_non_decreasing_within_errors", rising);
    report.line("files", "snapshot.png angle.svg angle.csv");
    Ok(report)
}

/// The contact laws: disk–disk with μ, disk–drum with μ_w (a wall of infinite mass).
fn laws(o: &Options) -> Result<(Law, Law), Box<dyn std::error::Error>> {
    let mass = std::f64::consts::PI * 0.25 * DIAMETER * DIAMETER;
    let law = |m_eff: f64, mu: f64| -> Result<Law, Box<dyn std::error::Error>> {
        let normal = LinearSpringDashpot::from_restitution(
            o.restitution,
            o.contact_time,
            m_eff,
            LinearVariant::Clipped,
        )?;
        // k_t = 2/7 k_n, the ratio that gives normal and tangential oscillations of a
        // solid sphere the same period (a common DEM choice).
        let k_t = 2.0 / 7.0 * normal.stiffness();
        let tangential = CundallStrack::new(TangentialStiffness::Constant(k_t), mu, mu)?;
        Ok(Frictional::new(normal, tangential))
    };
    Ok((law(0.5 * mass, o.friction)?, law(mass, o.wall_friction)?))
}

/// A drum of radius R turning at `omega` about the origin.
fn drum(o: &Options, omega: f64) -> Result<Drum<DVec2>, Box<dyn std::error::Error>> {
    Ok(Drum::new(DVec2::ZERO, 1.0, o.radius)?.rotating(omega)?)
}

/// The engine for `scene` with the scene's laws and a step of t_c/50.
fn engine(
    o: &Options,
    scene: Scene<DVec2, Spinning>,
) -> Result<Drummer, Box<dyn std::error::Error>> {
    let (law, wall) = laws(o)?;
    Ok(SoftEngine::builder(scene, law, o.contact_time / 50.0)
        .wall_law(wall)
        .skin(0.2 * DIAMETER)
        .build()?)
}

/// Pours the disks into the resting drum from its upper half and lets them settle.
fn fill(o: &Options) -> Result<Scene<DVec2, Spinning>, Box<dyn std::error::Error>> {
    let scene = Scene::<DVec2, Spinning>::builder()
        .gravity(DVec2::new(0.0, -G))
        .wall(SceneWall::new(drum(o, 0.0)?))
        .build()?;
    let mut engine = engine(o, scene)?;
    let r = o.radius;
    // All the disks in 20 √(d/g); positions outside the drum are refused by the pour.
    let mut pour = Pour::new(
        DVec2::new(-0.7 * r, -0.2 * r),
        DVec2::new(0.7 * r, 0.7 * r),
        A_MIN,
        A_MAX,
        o.particles as f64 / 20.0,
        o.particles,
    )?
    .seed(o.seed);
    let bar = progress::TimeBar::new(60.0, "filling");
    while engine.time() < 60.0 {
        let t = engine.time() + 0.25;
        engine.advance_to(t)?;
        pour.pour(&mut engine)?;
        bar.set(t);
    }
    bar.finish();
    if pour.remaining() > 0 {
        return Err(format!("the drum took only {} disks", pour.inserted()).into());
    }
    Ok(engine.scene().clone())
}

/// The settled bed in a drum turning at Fr: the angle over the measured rotation, and the
/// engine at its end.
fn turn(
    o: &Options,
    settled: &Scene<DVec2, Spinning>,
    froude: f64,
    bar: &indicatif::ProgressBar,
) -> Result<(Angle, Drummer), Box<dyn std::error::Error>> {
    let omega = (froude * G / o.radius).sqrt();
    let p = settled.particles();
    let scene = Scene::<DVec2, Spinning>::builder()
        .gravity(DVec2::new(0.0, -G))
        .wall(SceneWall::new(drum(o, omega)?))
        // The settled bed presses into the drum by the contacts' overlaps.
        .wall_tolerance(0.05 * DIAMETER)
        .particles((0..p.len()).map(|i| {
            ParticleInit::new(p.positions()[i], p.radii()[i])
                .velocity(p.velocities()[i])
                .omega(p.omegas()[i])
                .mass(Mass::Given(1.0 / p.inv_masses()[i]))
        }))
        .build()?;
    let mut engine = engine(o, scene)?;
    let start = o.transient / omega;
    let step = o.measure / omega / o.samples as f64;
    let mut principal = Vec::with_capacity(o.samples);
    let mut surface = Vec::with_capacity(o.samples);
    for k in 1..=o.samples {
        engine.advance_to(start + step * k as f64)?;
        let x = engine.scene().particles().positions();
        let (theta, fit) = surface_angles(x);
        principal.push(theta.to_degrees());
        surface.push(fit.to_degrees());
        bar.inc(1);
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (a_p, a_s) = (mean(&principal), mean(&surface));
    let both: Vec<f64> = principal
        .iter()
        .zip(&surface)
        .map(|(a, b)| 0.5 * (a + b))
        .collect();
    let blocks: Vec<f64> = both.chunks(both.len().div_ceil(4)).map(mean).collect();
    let m = mean(&blocks);
    let var = blocks.iter().map(|b| (b - m).powi(2)).sum::<f64>() / (blocks.len() - 1) as f64;
    let stat = (var / blocks.len() as f64).sqrt();
    let error = stat.hypot(0.5 * (a_p - a_s));
    let angle = Angle {
        froude,
        principal: a_p,
        surface: a_s,
        angle: 0.5 * (a_p + a_s),
        error,
    };
    Ok((angle, engine))
}

/// The inclination (radians, positive rising to +x) of the bed's major principal axis and
/// of the line fitted to its surface disks.
#[must_use]
pub fn surface_angles(x: &[DVec2]) -> (f64, f64) {
    let n = x.len() as f64;
    let c = x.iter().fold(DVec2::ZERO, |s, &p| s + p) / n;
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for &p in x {
        let d = p - c;
        sxx += d.x * d.x;
        syy += d.y * d.y;
        sxy += d.x * d.y;
    }
    let theta = 0.5 * f64::atan2(2.0 * sxy, sxx - syy);
    // Along (u) and across (w, towards the free surface) the principal axis.
    let along = DVec2::new(theta.cos(), theta.sin());
    let across = DVec2::new(-along.y, along.x);
    let (lo, hi) = x
        .iter()
        .map(|&p| (p - c).dot(along))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), u| {
            (a.min(u), b.max(u))
        });
    let (u0, u1) = (lo + 0.2 * (hi - lo), hi - 0.2 * (hi - lo));
    let bins = (((u1 - u0) / (2.0 * DIAMETER)).floor() as usize).max(2);
    let mut top: Vec<Option<DVec2>> = vec![None; bins];
    for &p in x {
        let u = (p - c).dot(along);
        if !(u0..u1).contains(&u) {
            continue;
        }
        let b = (((u - u0) / (u1 - u0)) * bins as f64) as usize;
        let slot = &mut top[b.min(bins - 1)];
        if slot.is_none_or(|q| (p - c).dot(across) > (q - c).dot(across)) {
            *slot = Some(p);
        }
    }
    let pts: Vec<DVec2> = top.into_iter().flatten().collect();
    (theta, line_angle(&pts).unwrap_or(theta))
}

/// The inclination of the least-squares line y = a + b x through `pts`, if defined.
fn line_angle(pts: &[DVec2]) -> Option<f64> {
    if pts.len() < 2 {
        return None;
    }
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.x).sum::<f64>() / n,
        pts.iter().map(|p| p.y).sum::<f64>() / n,
    );
    let sxx: f64 = pts.iter().map(|p| (p.x - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.x - mx) * (p.y - my)).sum();
    (sxx > 0.0).then(|| (sxy / sxx).atan())
}

/// The bed at the end of the last run: disks coloured by speed, the drum in grey and the
/// fitted surface line (its principal axis through the centre of mass) in red.
fn snapshot(engine: &Drummer, radius: f64) -> Image {
    const SIZE: usize = 600;
    let scale = SIZE as f64 / (2.2 * radius);
    let to_px = |p: DVec2| {
        (
            0.5 * SIZE as f64 + p.x * scale,
            0.5 * SIZE as f64 - p.y * scale,
        )
    };
    let mut image = Image::new(SIZE, SIZE, [255, 255, 255]);
    for k in 0..4000 {
        let phi = std::f64::consts::TAU * k as f64 / 4000.0;
        let (px, py) = to_px(DVec2::new(phi.cos(), phi.sin()) * (radius + 0.15));
        image.disk(px, py, 0.03 * scale, [110, 110, 110]);
    }
    let p = engine.scene().particles();
    let vmax = p
        .velocities()
        .iter()
        .map(|v| v.length())
        .fold(1e-12, f64::max);
    for ((&x, &a), v) in p.positions().iter().zip(p.radii()).zip(p.velocities()) {
        let (r, g, b) = viridis(v.length() / vmax);
        let (px, py) = to_px(x);
        image.disk(px, py, a * scale, [r, g, b]);
    }
    let (theta, _) = surface_angles(p.positions());
    let c = p.positions().iter().fold(DVec2::ZERO, |s, &q| s + q) / p.len() as f64;
    let along = DVec2::new(theta.cos(), theta.sin());
    for k in -400..=400 {
        let (px, py) = to_px(c + along * (radius * k as f64 / 400.0));
        image.disk(px, py, 1.0, [220, 30, 30]);
    }
    image
}

/// The angle against Fr on a logarithmic axis, both methods and their mean.
fn plot(angles: &[Angle]) -> Plot {
    let mut plot = Plot::new(
        "rotating drum: dynamic angle of repose",
        "Froude number Ω²R/g",
        "angle of the free surface (degrees)",
    )
    .log(true, false);
    let pick = |f: fn(&Angle) -> f64| angles.iter().map(|a| (a.froude, f(a))).collect();
    plot.add(Series::new(
        "mean of the two",
        pick(|a| a.angle),
        Style::Line,
    ));
    plot.add(Series::new(
        "principal axis",
        pick(|a| a.principal),
        Style::Points,
    ));
    plot.add(Series::new(
        "surface line",
        pick(|a| a.surface),
        Style::Points,
    ));
    plot
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_flat_segment_tilted_by_a_known_angle_is_measured_at_that_angle() {
        // Points on a lattice filling the circular segment below y = 2 of a disk of radius
        // 10, turned by 25°: both methods return 25° (the surface fit to the lattice's
        // row spacing, the principal axis exactly up to the lattice's discreteness).
        let tilt = 25f64.to_radians();
        let (c, s) = (tilt.cos(), tilt.sin());
        let mut x = Vec::new();
        for i in -100..=100 {
            for j in -100..=20 {
                let p = DVec2::new(0.1 * i as f64, 0.1 * j as f64);
                if p.length() < 10.0 && p.y <= 2.0 {
                    x.push(DVec2::new(c * p.x - s * p.y, s * p.x + c * p.y));
                }
            }
        }
        let (theta, fit) = surface_angles(&x);
        assert!(
            (theta - tilt).abs().to_degrees() < 0.05,
            "{}",
            theta.to_degrees()
        );
        assert!(
            (fit - tilt).abs().to_degrees() < 0.5,
            "{}",
            fit.to_degrees()
        );
    }
}

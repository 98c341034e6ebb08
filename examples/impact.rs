//! One impact, measured: the Chung & Ooi harness and a contact-law calculator.
//!
//! ```text
//! cargo run --release --example impact -- [--law hooke|hertz|hertz-damped] [--young E]
//!     [--poisson NU] [--density RHO] [--radius R] [--radius2 R2] [--wall] [--speed V]
//!     [--angle DEG] [--spin W] [--restitution E] [--friction MU] [--dt-fraction F] [--out DIR]
//! ```
//!
//! A sphere (radius R) meets a second sphere (radius R2, default R, at rest) or, with
//! `--wall`, a rigid plane, at relative speed V inclined DEG from the normal, spinning at W
//! (rad/s, about the axis that drives its contact point along the tangential approach).
//! Laws: `hooke` (linear, with the Hertz contact time at this speed and restitution E),
//! `hertz` (elastic), `hertz-damped` (Kuwabara–Kono fitted to E at this speed); friction μ
//! adds a Mindlin (Hertz) or 2/7 k_n (hooke) tangential spring with a Coulomb cap.
//! The defaults are Chung & Ooi test 1, glass: E = 48 GPa, ν = 0.2, ρ = 2800, R = 10 mm,
//! two spheres at ±10 m/s. Prints contact time, peak force and overlap, normal and
//! tangential restitution, rebound angle and spin; writes `impact.csv`.

use std::io::Write;

use clap::Parser;
use granular::prelude::*;
use granular::scene::Material;
use granular::soft::VelocityVerlet;
use granular::soft::impact::{ImpactBody, ImpactOutcome, sphere_impact, wall_impact};
use granular::soft::law::{
    CundallStrack, Frictional, Hertz, HertzKuwabaraKono, LinearSpringDashpot, LinearVariant,
    NormalLaw, PairProperties, TangentialStiffness,
};
use granular_examples::{Output, Report, cli};

/// One impact, measured: the Chung & Ooi harness and a contact-law calculator.
#[derive(Debug, Parser)]
#[command(name = "impact")]
struct Cli {
    /// Contact law: hooke, hertz or hertz-damped
    #[arg(long, default_value = "hertz")]
    law: String,
    /// Young's modulus E (Pa)
    #[arg(long, default_value_t = 48e9)]
    young: f64,
    /// Poisson ratio ν
    #[arg(long, default_value_t = 0.2)]
    poisson: f64,
    /// Density ρ (kg/m³)
    #[arg(long, default_value_t = 2800.0)]
    density: f64,
    /// Radius R of the striking sphere (m)
    #[arg(long, default_value_t = 0.01)]
    radius: f64,
    /// Radius of the sphere at rest (m) [default: --radius]
    #[arg(long)]
    radius2: Option<f64>,
    /// A rigid plane instead of the second sphere
    #[arg(long)]
    wall: bool,
    /// Relative impact speed V (m/s)
    #[arg(long, default_value_t = 20.0)]
    speed: f64,
    /// Impact angle from the normal (degrees)
    #[arg(long, default_value_t = 0.0)]
    angle: f64,
    /// Spin W of the striking sphere (rad/s)
    #[arg(long, default_value_t = 0.0)]
    spin: f64,
    /// Normal restitution e, in (0, 1]
    #[arg(long, default_value_t = 1.0)]
    restitution: f64,
    /// Coulomb friction μ (0: no tangential force)
    #[arg(long, default_value_t = 0.0)]
    friction: f64,
    /// Time steps per contact time
    #[arg(long, default_value_t = 200.0)]
    dt_fraction: f64,
    #[command(flatten)]
    output: Output,
}

fn main() {
    if let Err(e) = run() {
        eprintln!("impact: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let cli = cli::parse::<Cli>();
    let out = cli.output.dir("impact")?;
    let Cli {
        law,
        young,
        poisson,
        density,
        radius,
        radius2,
        wall,
        speed,
        angle,
        spin,
        restitution,
        friction,
        dt_fraction: fraction,
        ..
    } = cli;
    let radius2 = radius2.unwrap_or(radius);

    let material = Material::new(density, young, poisson, restitution)?;
    let th = angle.to_radians();
    let (vt, vn) = (speed * th.sin(), speed * th.cos());
    let a = ImpactBody::sphere(radius, density)
        .velocity(DVec3::new(vt, 0.0, -vn))
        .omega(DVec3::new(0.0, spin, 0.0));
    let b = ImpactBody::sphere(radius2, density);
    // A rigid wall: E* = E/(1 − ν²), 1/G* = (2 − ν)/G.
    let (e_star, g_star, pair) = if wall {
        let g = material.shear_modulus();
        (
            young / (1.0 - poisson * poisson),
            g / (2.0 - poisson),
            PairProperties::wall(a.mass, radius),
        )
    } else {
        let p = material.pair(&material);
        (
            p.effective_young,
            p.effective_shear,
            PairProperties::new(a.mass, radius, b.mass, radius2),
        )
    };
    let hertz = Hertz::new(e_star)?;
    let outcome = match law.as_str() {
        "hertz" => simulate(
            hertz,
            TangentialStiffness::Mindlin(g_star),
            friction,
            wall,
            a,
            b,
            fraction,
        )?,
        "hertz-damped" => {
            let damped = HertzKuwabaraKono::fitted(e_star, &pair, restitution, vn)?;
            simulate(
                damped,
                TangentialStiffness::Mindlin(g_star),
                friction,
                wall,
                a,
                b,
                fraction,
            )?
        }
        "hooke" => {
            let tc = NormalLaw::contact_time(&hertz, &pair, vn)
                .ok_or("no contact time at zero normal speed")?;
            let linear = LinearSpringDashpot::from_restitution(
                restitution,
                tc,
                pair.effective_mass,
                LinearVariant::Clipped,
            )?;
            let kt = TangentialStiffness::Constant(2.0 / 7.0 * linear.stiffness());
            simulate(linear, kt, friction, wall, a, b, fraction)?
        }
        other => {
            return Err(format!("unknown --law {other:?} (hooke, hertz, hertz-damped)").into());
        }
    };

    // Rebound: relative velocity of the centres and of the contact points, along the final
    // normal and in the tangential plane.
    let n = outcome.normal;
    let (va, vb) = (outcome.velocity[0], outcome.velocity[1]);
    let rel = va - vb;
    let vn_out = rel.dot(n);
    let vt_out = (rel - n * vn_out).x;
    let contact = |v: DVec3, w: DVec3, r: DVec3| v + w.cross(r);
    let slip_in = contact(a.velocity, a.omega, -n * radius).x
        - if wall {
            0.0
        } else {
            contact(b.velocity, b.omega, n * radius2).x
        };
    let slip_out = contact(va, outcome.omega[0], -n * radius).x
        - if wall {
            0.0
        } else {
            contact(vb, outcome.omega[1], n * radius2).x
        };
    let e_n = vn_out / vn;
    let e_t = if slip_in.abs() > 0.0 {
        slip_out / slip_in
    } else {
        f64::NAN
    };
    let rebound_angle = vt_out.atan2(vn_out).to_degrees();

    let csv = out.join("impact.csv");
    let mut f = std::fs::File::create(&csv)?;
    writeln!(
        f,
        "law,wall,speed,angle_deg,contact_time,peak_force,peak_overlap,e_n,e_t,rebound_angle_deg,omega_y"
    )?;
    writeln!(
        f,
        "{law},{wall},{speed},{angle},{},{},{},{e_n},{e_t},{rebound_angle},{}",
        outcome.contact_time, outcome.peak_force, outcome.peak_overlap, outcome.omega[0].y
    )?;

    let mut report = Report::new();
    report
        .line("law", &law)
        .line("target", if wall { "rigid wall" } else { "sphere" })
        .num("contact_time", outcome.contact_time, 5)
        .num("peak_force", outcome.peak_force, 5)
        .num("peak_overlap", outcome.peak_overlap, 5)
        .num("normal_restitution", e_n, 5)
        .num("tangential_restitution", e_t, 5)
        .num("rebound_angle_deg", rebound_angle, 5)
        .num("angular_velocity", outcome.omega[0].y, 5)
        .line("csv", csv.display());
    report.print();
    Ok(())
}

fn simulate<N: NormalLaw>(
    normal: N,
    stiffness: TangentialStiffness,
    mu: f64,
    wall: bool,
    a: ImpactBody,
    b: ImpactBody,
    fraction: f64,
) -> Result<ImpactOutcome, Box<dyn std::error::Error>> {
    let law = Frictional::new(normal, CundallStrack::new(stiffness, mu, mu)?);
    Ok(if wall {
        wall_impact(law, VelocityVerlet::new(), a, fraction)?
    } else {
        sphere_impact(law, VelocityVerlet::new(), a, b, fraction)?
    })
}

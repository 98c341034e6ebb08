//! The discharge of the silo through its orifice, the disks that leave re-entering at the
//! top through a periodic vertical axis.

use granular::contact::{ContactDynamics, NewtonCoulomb, Settings};
use granular::core::rand::RngExt;
use granular::core::{Spinning, rng};
use granular::parry2d_f64::{math::Pose, shape::Cuboid};
use granular::prelude::*;

use super::Options;
use super::orifice::{StripSample, sample};
use crate::png::Image;
use crate::progress::TimeBar;
use crate::svg::viridis;

/// Smallest and largest disk radius, in mean diameters d (so ⟨2a⟩ = 1).
pub const RADII: (f64, f64) = (0.45, 0.55);
/// Spacing of the loose lattice the disks start on (≥ the largest diameter).
const SPACING: f64 = 1.12;
/// Free fall below the floor before a discharged disk re-enters at the top.
const FALL: f64 = 8.0;
/// Thickness of the floor blocks.
const FLOOR: f64 = 1.0;
/// Blocks of the steady window whose rates give the rate's error.
pub const BLOCKS: usize = 8;

/// The contact-dynamics engine of both silo scenes.
pub type Silo = ContactDynamics<DVec2, Spinning, NewtonCoulomb>;

/// Disks on a loose jittered lattice `columns` wide from `bottom` up, `n` of them.
pub fn lattice(n: usize, width: f64, bottom: f64, seed: u64) -> Vec<ParticleInit<DVec2>> {
    let columns = ((width / SPACING).floor() as usize).max(1);
    let left = 0.5 * (width - SPACING * columns as f64);
    let mut r = rng::stream(seed, 0);
    (0..n)
        .map(|k| {
            let radius = RADII.0 + (RADII.1 - RADII.0) * r.random::<f64>();
            let jitter = (SPACING - 2.0 * radius) * (r.random::<f64>() - 0.5);
            let (col, row) = ((k % columns) as f64, (k / columns) as f64);
            ParticleInit::new(
                DVec2::new(
                    left + SPACING * (col + 0.5) + jitter,
                    bottom + SPACING * (row + 0.5),
                ),
                radius,
            )
        })
        .collect()
}

/// Height of the lattice of `n` disks `width` wide.
pub fn lattice_height(n: usize, width: f64) -> f64 {
    let columns = ((width / SPACING).floor() as usize).max(1);
    SPACING * n.div_ceil(columns) as f64
}

/// The engine's settings for both scenes: Moreau–Jean θ = 1, the options' step and
/// tolerance, overlaps projected out down to 10⁻³ d; steps at the cap are counted.
pub fn settings(o: &Options) -> Settings {
    Settings::new(o.h)
        .tolerance(o.tolerance)
        .max_iterations(o.max_sweeps)
        .position_correction(1e-3)
        .accept_unconverged(true)
}

/// A silo `o.width` wide with a flat floor at y = 0 and a central orifice `orifice` wide
/// (in d), `n` disks above it, periodic along y with a fall of `FALL` below the floor.
/// Walls: 0 and 1 the sides, 2 and 3 the floor left and right of the orifice.
///
/// # Errors
/// Invalid options, as the scene's or the engine's errors.
pub fn silo(o: &Options, orifice: f64, n: usize) -> Result<Silo, Box<dyn std::error::Error>> {
    let w = o.width;
    let top = domain_top(n, w);
    let ledge = 0.5 * (w - orifice);
    let block = |x: f64| {
        SceneWall::new(ParryWall::<DVec2>::new(
            Cuboid::new(DVec2::new(0.5 * ledge, 0.5 * FLOOR)),
            Pose::from_translation(DVec2::new(x, -0.5 * FLOOR)),
        ))
    };
    let scene = Scene::<DVec2, Spinning>::builder()
        .gravity(DVec2::new(0.0, -1.0))
        .domain(DVec2::new(0.0, -FALL), DVec2::new(w, top))
        .periodic([false, true])
        .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::X)?))
        .wall(SceneWall::new(Plane::new(DVec2::new(w, 0.0), -DVec2::X)?))
        .wall(block(0.5 * ledge))
        .wall(block(w - 0.5 * ledge))
        .particles(lattice(n, w, 1.0, o.seed))
        .build()?;
    let law = NewtonCoulomb::constant(0.0, o.mu)?;
    Ok(ContactDynamics::builder(scene, law, settings(o)).build()?)
}

/// Top of the periodic domain: the lattice of `n` disks from 1 d above the floor, and 2 d.
fn domain_top(n: usize, width: f64) -> f64 {
    1.0 + lattice_height(n, width) + 2.0
}

/// The disks the orifice let through, and the solver's account of the run.
#[derive(Debug, Clone)]
pub struct Discharge {
    /// Orifice width D, in d.
    pub orifice: f64,
    /// Times at which a disk's centre crossed the floor level downwards.
    pub exits: Vec<f64>,
    /// Start and end of the steady window.
    pub window: (f64, f64),
    /// Steps taken.
    pub steps: usize,
    /// Gauss–Seidel sweeps over all steps.
    pub sweeps: usize,
    /// Steps that stopped at the sweep cap.
    pub unconverged: usize,
    /// Disks that re-entered at the top (set at rest there if the options ask for it).
    pub reentries: usize,
    /// The strip across the orifice at the floor level, sampled every step of the window.
    pub strip: Vec<StripSample>,
    /// The silo at the middle of the window, if asked for.
    pub snapshot: Option<Image>,
}

impl Discharge {
    /// Disks per unit time in [a, b).
    fn rate_in(&self, a: f64, b: f64) -> f64 {
        let count = self.exits.iter().filter(|&&t| t >= a && t < b).count();
        count as f64 / (b - a)
    }

    /// The steady rate W over the window and its statistical error: the standard error of
    /// the mean of the rates of `BLOCKS` equal blocks of the window (which also catches a
    /// drift across it), floored at the counting error √N / T of the N exits in the window
    /// of length T (so a run of identical blocks does not weigh infinitely).
    #[must_use]
    pub fn rate(&self) -> (f64, f64) {
        let (a, b) = self.window;
        let w = self.rate_in(a, b);
        let counting = (w / (b - a)).sqrt();
        (w, self.block_error().max(counting))
    }

    /// The standard error of the mean of the `BLOCKS` block rates, √(Σ (w_i − w̄)² / (n (n − 1))).
    #[must_use]
    pub fn block_error(&self) -> f64 {
        let rates = self.block_rates();
        let n = rates.len() as f64;
        let mean = rates.iter().sum::<f64>() / n;
        let ss: f64 = rates.iter().map(|r| (r - mean).powi(2)).sum();
        (ss / (n * (n - 1.0))).sqrt()
    }

    /// The rates of the window's `BLOCKS` equal blocks, in time order.
    #[must_use]
    pub fn block_rates(&self) -> Vec<f64> {
        let (a, b) = self.window;
        let edge = |i: usize| a + (b - a) * i as f64 / BLOCKS as f64;
        (0..BLOCKS)
            .map(|i| self.rate_in(edge(i), edge(i + 1)))
            .collect()
    }

    /// The longest interval without an exit inside the window (a clog shows as one).
    #[must_use]
    pub fn longest_pause(&self) -> f64 {
        let (a, b) = self.window;
        let inside: Vec<f64> = self
            .exits
            .iter()
            .copied()
            .filter(|&t| t >= a && t < b)
            .collect();
        let mut edges = vec![a];
        edges.extend(inside);
        edges.push(b);
        edges.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max)
    }
}

/// Runs the silo with orifice `orifice` for `o.transient + o.window` and records every exit.
///
/// # Errors
/// The engine's.
pub fn discharge(
    o: &Options,
    orifice: f64,
    n: usize,
    picture: bool,
) -> Result<Discharge, Box<dyn std::error::Error>> {
    let mut engine = silo(o, orifice, n)?;
    let end = o.transient + o.window;
    let bar = TimeBar::new(end, &format!("D = {orifice}"));
    let mut run = Discharge {
        orifice,
        exits: Vec::new(),
        window: (o.transient, end),
        steps: 0,
        sweeps: 0,
        unconverged: 0,
        reentries: 0,
        strip: Vec::new(),
        snapshot: None,
    };
    let ledge = 0.5 * (o.width - orifice);
    let mut before: Vec<f64> = heights(&engine);
    let middle = o.transient + 0.5 * o.window;
    while engine.time() < end {
        let r = engine.step()?;
        run.steps += 1;
        run.sweeps += r.iterations;
        run.unconverged += usize::from(!r.converged);
        let after = heights(&engine);
        // A centre that went from above the floor level to below it in one step, without
        // the periodic wrap (which jumps by the whole domain).
        let crossed = before
            .iter()
            .zip(&after)
            .filter(|&(&y0, &y1)| y0 >= 0.0 && y1 < 0.0 && y0 - y1 < 1.0)
            .count();
        run.exits
            .extend(std::iter::repeat_n(engine.time(), crossed));
        reenter(
            &mut engine,
            &before,
            &after,
            o.reenter_at_rest,
            &mut run.reentries,
        )?;
        if engine.time() >= o.transient {
            let p = engine.scene().particles();
            let (q, v, a) = (p.positions(), p.velocities(), p.radii());
            let strip = (ledge, o.width - ledge);
            run.strip.push(sample(engine.time(), q, v, a, strip));
        }
        before = after;
        if picture && run.snapshot.is_none() && engine.time() >= middle {
            run.snapshot = Some(snapshot(&engine, o.width, orifice, domain_top(n, o.width)));
        }
        bar.set(engine.time());
    }
    bar.finish();
    Ok(run)
}

/// Counts the disks that the periodic axis carried from below the floor to the top in the
/// last step (a jump up of more than 1 d) and, if `at_rest`, stops them there: they then
/// fall onto the free surface from the top of the domain alone, not with the speed they
/// gained below the orifice.
fn reenter(
    engine: &mut Silo,
    before: &[f64],
    after: &[f64],
    at_rest: bool,
    count: &mut usize,
) -> Result<(), Box<dyn std::error::Error>> {
    for (i, (y0, y1)) in before.iter().zip(after).enumerate() {
        if y1 - y0 > 1.0 {
            *count += 1;
            if at_rest {
                engine.set_velocity(i, DVec2::ZERO, 0.0)?;
            }
        }
    }
    Ok(())
}

fn heights(engine: &Silo) -> Vec<f64> {
    engine
        .scene()
        .particles()
        .positions()
        .iter()
        .map(|p| p.y)
        .collect()
}

/// The silo as a raster, 12 pixels per d, disks coloured by speed (viridis, to the fastest
/// disk above the floor), the floor grey.
fn snapshot(engine: &Silo, width: f64, orifice: f64, hi: f64) -> Image {
    const SCALE: f64 = 12.0;
    let p = engine.scene().particles();
    let lo = -FALL;
    let mut image = Image::new(
        (width * SCALE).ceil() as usize,
        ((hi - lo) * SCALE).ceil() as usize,
        [255, 255, 255],
    );
    let to_px = |y: f64| (hi - y) * SCALE;
    let ledge = 0.5 * (width - orifice);
    for row in to_px(0.0) as i64..to_px(-FLOOR) as i64 {
        for x in 0..image.width() as i64 {
            let xd = (x as f64 + 0.5) / SCALE;
            if xd < ledge || xd > width - ledge {
                image.set(x, row, [110, 110, 110]);
            }
        }
    }
    let fastest = p
        .positions()
        .iter()
        .zip(p.velocities())
        .filter(|(q, _)| q.y > 0.0)
        .map(|(_, v)| v.length())
        .fold(1e-300, f64::max);
    for ((q, v), r) in p.positions().iter().zip(p.velocities()).zip(p.radii()) {
        let (red, green, blue) = viridis(v.length() / fastest);
        image.disk(q.x * SCALE, to_px(q.y), r * SCALE, [red, green, blue]);
    }
    image
}

//! The closed silo at rest: the floor's load against the fill height.

use granular::contact::{ContactDynamics, NewtonCoulomb};
use granular::core::Spinning;
use granular::prelude::*;
use granular::scene::observables;
use granular::scene::wall::Motion;

use super::Options;
use super::discharge::{Silo, lattice, settings};
use crate::progress::TimeBar;

/// A settled column and what its floor and side walls carry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Column {
    /// Disks in the column.
    pub disks: usize,
    /// Their weight (per unit depth; g = 1).
    pub weight: f64,
    /// Fill height H: the mean over one-diameter bins of the top of the highest disk.
    pub height: f64,
    /// The floor's load (vertical force on the floor), averaged over `SAMPLES` steps after
    /// the settling time.
    pub floor: f64,
    /// The downward force the two side walls take (friction), averaged alike.
    pub sides: f64,
    /// Time at which the loads start to be averaged.
    pub settled_at: f64,
    /// Whether the column is quasi-static on its receding floor at the end.
    pub at_rest: bool,
}

impl Column {
    /// The floor pressure p = load / width.
    #[must_use]
    pub fn pressure(&self, width: f64) -> f64 {
        self.floor / width
    }
}

/// Steps over which the loads are averaged at the end of the settling time.
const SAMPLES: usize = 50;

/// Speed at which the floor recedes, in √(g d): slow enough that the column is
/// quasi-static (its kinetic energy ½ M v² is 10⁻⁶ of M g d), and any descent of the grains
/// along the walls makes the wall contacts slide, so that their friction is fully mobilised
/// upwards — Janssen's assumption — instead of left at whatever the landing set.
const FLOOR_SPEED: f64 = 1e-3;

/// A closed silo `width` wide: walls 0 the floor (y = 0, receding at `FLOOR_SPEED`),
/// 1 and 2 the sides.
fn closed(o: &Options, n: usize) -> Result<Silo, Box<dyn std::error::Error>> {
    let w = o.janssen_width;
    let floor =
        Plane::new(DVec2::ZERO, DVec2::Y)?.moving(Motion::linear(DVec2::new(0.0, -FLOOR_SPEED))?);
    let scene = Scene::<DVec2, Spinning>::builder()
        .gravity(DVec2::new(0.0, -1.0))
        .wall(SceneWall::new(floor))
        .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::X)?))
        .wall(SceneWall::new(Plane::new(DVec2::new(w, 0.0), -DVec2::X)?))
        .particles(lattice(n, w, 0.0, o.seed))
        .build()?;
    let law = NewtonCoulomb::constant(0.0, o.mu)?;
    Ok(ContactDynamics::builder(scene, law, settings(o)).build()?)
}

/// Disks for a lattice column that settles to about `height` d (packing ≈ 1.05 disks per
/// d² of mean diameter 1, measured in the default columns).
#[must_use]
pub fn disks_for(height: f64, width: f64) -> usize {
    ((1.05 * height * width).round() as usize).max(1)
}

/// Releases `n` disks from a loose lattice into the closed silo, lets them settle for
/// `t_settle` on the receding floor, and averages the walls' loads over `SAMPLES` more
/// steps. The column counts as at rest if its kinetic energy relative to the floor is
/// below 10⁻⁶ of its potential energy M g H/2 at the end.
///
/// # Errors
/// The engine's.
pub fn column(o: &Options, n: usize) -> Result<Column, Box<dyn std::error::Error>> {
    let mut engine = closed(o, n)?;
    let w = o.janssen_width;
    let p = engine.scene().particles();
    let weight: f64 = (0..n).map(|i| p.mass(i)).sum();
    let bar = TimeBar::new(o.t_settle, &format!("N = {n}"));
    while engine.time() < o.t_settle {
        engine.step()?;
        bar.set(engine.time());
    }
    bar.finish();
    let settled_at = engine.time();
    let (mut floor, mut sides) = (0.0, 0.0);
    for _ in 0..SAMPLES {
        engine.step()?;
        let f = engine.wall_forces();
        floor -= f[0].y;
        sides -= f[1].y + f[2].y;
    }
    let k = SAMPLES as f64;
    let height = fill_height(&engine, w);
    Ok(Column {
        disks: n,
        weight,
        height,
        floor: floor / k,
        sides: sides / k,
        settled_at,
        at_rest: energy_on_floor(&engine) < 1e-6 * weight * 0.5 * height,
    })
}

/// Kinetic energy in the frame of the receding floor, spin included.
fn energy_on_floor(engine: &Silo) -> f64 {
    let p = engine.scene().particles();
    let drift = DVec2::new(0.0, -FLOOR_SPEED);
    let translation: f64 = (0..p.len())
        .map(|i| 0.5 * p.mass(i) * (p.velocities()[i] - drift).length_squared())
        .sum();
    translation + observables::rotational_energy(p)
}
/// The mean over bins one diameter wide of the highest disk top y + a.
fn fill_height(engine: &Silo, width: f64) -> f64 {
    let bins = (width.floor() as usize).max(1);
    let mut top = vec![0.0f64; bins];
    let p = engine.scene().particles();
    for (q, r) in p.positions().iter().zip(p.radii()) {
        let b = ((q.x / width * bins as f64) as usize).min(bins - 1);
        top[b] = top[b].max(q.y + r);
    }
    top.iter().sum::<f64>() / bins as f64
}

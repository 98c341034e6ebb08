//! Seeded generators: lattice packings, random non-overlapping placement, Maxwell–Boltzmann
//! velocities.

use granular_core::{CellGrid, Spin, Vector};
use rand::{Rng, RngExt};

use crate::error::SceneError;
use crate::particles::{ParticleInit, Particles, ball_volume};

/// A lattice for [`lattice_packing`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum LatticeKind {
    /// Square (2D) or simple cubic (3D): packing π/4 ≈ 0.785 or π/6 ≈ 0.524 at contact.
    Cubic,
    /// Hexagonal (2D, packing π/(2√3) ≈ 0.907) or face-centred cubic (3D, π/(3√2) ≈ 0.740)
    /// at contact.
    Dense,
}

/// Centres of equal particles on a lattice with nearest-neighbour distance `spacing`, filling
/// the box `[lo, hi]` so that every particle of `radius` lies inside it.
///
/// # Errors
/// Non-positive radius or spacing < 2 × radius (overlaps), or a box too small for one
/// particle.
pub fn lattice_packing<V: Vector>(
    lo: V,
    hi: V,
    radius: f64,
    spacing: f64,
    kind: LatticeKind,
) -> Result<Vec<ParticleInit<V>>, SceneError> {
    let radius = granular_core::params::positive("radius", radius)?;
    let spacing = granular_core::params::positive("lattice spacing", spacing)?;
    if spacing < 2.0 * radius * (1.0 - 1e-12) {
        return Err(SceneError::Generator(format!(
            "lattice spacing {spacing} is below the diameter {}: particles would overlap",
            2.0 * radius
        )));
    }
    let inner_lo = lo + V::splat(radius);
    let inner_hi = hi - V::splat(radius);
    if (inner_hi - inner_lo).min_element() < 0.0 {
        return Err(SceneError::Generator(format!(
            "box {lo:?}..{hi:?} cannot hold a particle of radius {radius}"
        )));
    }
    // Conventional cell and basis: the dense 2D lattice is a rectangular cell (s, √3 s) with
    // two sites; fcc a cube of side √2 s with four.
    let (cell, basis): (V, Vec<V>) = match (kind, V::DIM) {
        (LatticeKind::Cubic, _) => (V::splat(spacing), vec![V::ZERO]),
        (LatticeKind::Dense, 2) => (
            V::from_fn(|a| {
                if a == 0 {
                    spacing
                } else {
                    spacing * 3f64.sqrt()
                }
            }),
            vec![
                V::ZERO,
                V::from_fn(|a| {
                    if a == 0 {
                        0.5 * spacing
                    } else {
                        0.5 * spacing * 3f64.sqrt()
                    }
                }),
            ],
        ),
        (LatticeKind::Dense, _) => {
            let a = spacing * 2f64.sqrt();
            let h = 0.5 * a;
            (
                V::splat(a),
                vec![
                    V::ZERO,
                    V::from_fn(|k| if k == 2 { 0.0 } else { h }),
                    V::from_fn(|k| if k == 1 { 0.0 } else { h }),
                    V::from_fn(|k| if k == 0 { 0.0 } else { h }),
                ],
            )
        }
    };
    let span = inner_hi - inner_lo;
    let counts: Vec<usize> = (0..V::DIM)
        .map(|a| (span.get(a) / cell.get(a)).floor() as usize + 1)
        .collect();
    let total: usize = counts.iter().product();
    let mut out = Vec::with_capacity(total * basis.len());
    for flat in 0..total {
        let mut rest = flat;
        let corner = V::from_fn(|a| {
            let k = rest % counts[a];
            rest /= counts[a];
            inner_lo.get(a) + k as f64 * cell.get(a)
        });
        for &b in &basis {
            let p = corner + b;
            let inside = (0..V::DIM).all(|a| p.get(a) <= inner_hi.get(a) + 1e-12 * spacing);
            if inside {
                out.push(ParticleInit::new(p, radius));
            }
        }
    }
    Ok(out)
}

/// Equal particles placed uniformly at random without overlap (random sequential addition)
/// in the box `[lo, hi]` until the packing fraction reaches `packing`.
///
/// Random sequential addition jams at φ ≈ 0.547 (disks) and φ ≈ 0.384 (spheres); in
/// practice it reaches 0.50 in 2D and 0.35 in 3D quickly and fails with an error beyond
/// (10⁴ failed tries in a row). For denser packings start from [`lattice_packing`] and let
/// an engine melt it.
///
/// # Errors
/// A packing fraction outside (0, 1), non-positive radius, or a target the method cannot
/// reach.
pub fn random_packing<V: Vector, R: Rng + ?Sized>(
    lo: V,
    hi: V,
    radius: f64,
    packing: f64,
    rng: &mut R,
) -> Result<Vec<ParticleInit<V>>, SceneError> {
    let radius = granular_core::params::positive("radius", radius)?;
    let packing = granular_core::params::in_range("packing fraction", packing, 0.0, 1.0, "(0, 1)")?;
    if packing <= 0.0 || packing >= 1.0 {
        return Err(granular_core::ParameterError::OutOfRange {
            name: "packing fraction",
            value: packing,
            range: "(0, 1)",
        }
        .into());
    }
    let span = hi - lo - V::splat(2.0 * radius);
    if span.min_element() <= 0.0 {
        return Err(SceneError::Generator(format!(
            "box {lo:?}..{hi:?} cannot hold a particle of radius {radius}"
        )));
    }
    let volume: f64 = (0..V::DIM).map(|a| (hi - lo).get(a)).product();
    let target = (packing * volume / ball_volume::<V>(radius)).round() as usize;
    // Cells of side ≥ 2a, about one per particle to place (a dilute gas in a large box must
    // not allocate a cell per diameter³).
    let per_particle = (volume / target.max(1) as f64).powf(1.0 / V::DIM as f64);
    let mut grid = CellGrid::new(lo, hi, (2.0 * radius).max(per_particle), [false; 3])?;
    let mut positions: Vec<V> = Vec::with_capacity(target);
    let mut failures = 0usize;
    let d2 = (2.0 * radius) * (2.0 * radius);
    while positions.len() < target {
        let p = lo + V::splat(radius) + V::from_fn(|a| rng.random::<f64>() * span.get(a));
        let mut free = true;
        grid.for_each_within(p, 2.0 * radius, &positions, |_, _, dd| free &= dd >= d2);
        if free {
            grid.insert(positions.len(), p);
            positions.push(p);
            failures = 0;
        } else {
            failures += 1;
            if failures > 10_000 {
                return Err(SceneError::Generator(format!(
                    "random sequential addition stalled at packing fraction {:.3} of {packing} asked",
                    positions.len() as f64 * ball_volume::<V>(radius) / volume
                )));
            }
        }
    }
    Ok(positions
        .into_iter()
        .map(|p| ParticleInit::new(p, radius))
        .collect())
}

/// Sets Maxwell–Boltzmann velocities at granular temperature `temperature` (T = m⟨v²⟩/d per
/// particle, in energy units) and removes the centre-of-mass velocity, so the total momentum
/// is zero. Immovable particles keep zero velocity. Angular velocities are left alone.
///
/// # Errors
/// A negative or non-finite temperature.
pub fn maxwell_boltzmann<V: Vector, S: Spin, R: Rng + ?Sized>(
    particles: &mut Particles<V, S>,
    temperature: f64,
    rng: &mut R,
) -> Result<(), SceneError> {
    let temperature = granular_core::params::non_negative("temperature", temperature)?;
    let inv_mass: Vec<f64> = particles.inv_masses().to_vec();
    let velocities = particles.velocities_mut();
    let mut momentum = V::ZERO;
    let mut total_mass = 0.0;
    for (v, &w) in velocities.iter_mut().zip(&inv_mass) {
        if w > 0.0 {
            *v = V::gaussian(rng) * (temperature * w).sqrt();
            momentum += *v / w;
            total_mass += 1.0 / w;
        } else {
            *v = V::ZERO;
        }
    }
    if total_mass > 0.0 {
        let drift = momentum / total_mass;
        for (v, &w) in velocities.iter_mut().zip(&inv_mass) {
            if w > 0.0 {
                *v -= drift;
            }
        }
    }
    Ok(())
}

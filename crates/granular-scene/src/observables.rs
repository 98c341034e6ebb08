//! Observables of a set of particles.

use granular_core::{Angular, Spin, Vector};

use crate::boundary::Boundaries;
use crate::particles::{Particles, ball_volume};

/// Translational kinetic energy Σ ½ m v².
#[must_use]
pub fn kinetic_energy<V: Vector, S: Spin>(p: &Particles<V, S>) -> f64 {
    p.velocities()
        .iter()
        .zip(p.inv_masses())
        .filter(|(_, w)| **w > 0.0)
        .map(|(v, w)| 0.5 * v.length_squared() / w)
        .sum()
}

/// Rotational kinetic energy Σ ½ I ω² (zero for spinless particles).
#[must_use]
pub fn rotational_energy<V: Vector, S: Spin>(p: &Particles<V, S>) -> f64 {
    if !S::ROTATES {
        return 0.0;
    }
    (0..p.len())
        .filter(|&i| p.inv_inertia(i) > 0.0)
        .map(|i| 0.5 * p.omega(i).length_squared() / p.inv_inertia(i))
        .sum()
}

/// Total linear momentum Σ m v (immovable particles excluded).
#[must_use]
pub fn momentum<V: Vector, S: Spin>(p: &Particles<V, S>) -> V {
    p.velocities()
        .iter()
        .zip(p.inv_masses())
        .filter(|(_, w)| **w > 0.0)
        .fold(V::ZERO, |acc, (v, w)| acc + *v / *w)
}

/// Total angular momentum about `origin`: Σ (r − origin) × m v + I ω.
#[must_use]
pub fn angular_momentum<V: Vector, S: Spin>(p: &Particles<V, S>, origin: V) -> V::Angular {
    let mut l = V::Angular::ZERO;
    for i in 0..p.len() {
        let w = p.inv_masses()[i];
        if w > 0.0 {
            l += (p.positions()[i] - origin).cross(p.velocities()[i]) * (1.0 / w);
        }
        let wi = p.inv_inertia(i);
        if wi > 0.0 {
            l += p.omega(i) * (1.0 / wi);
        }
    }
    l
}

/// Centre of mass (of the movable particles; `None` if there are none).
#[must_use]
pub fn centre_of_mass<V: Vector, S: Spin>(p: &Particles<V, S>) -> Option<V> {
    let (mut sum, mut mass) = (V::ZERO, 0.0);
    for (x, &w) in p.positions().iter().zip(p.inv_masses()) {
        if w > 0.0 {
            sum += *x / w;
            mass += 1.0 / w;
        }
    }
    (mass > 0.0).then(|| sum / mass)
}

/// Granular temperature T = Σ m |v − V|² / (d N) over the N movable particles, with V the
/// centre-of-mass velocity: the mean translational kinetic energy per degree of freedom,
/// times two.
#[must_use]
pub fn granular_temperature<V: Vector, S: Spin>(p: &Particles<V, S>) -> f64 {
    let movable: Vec<(V, f64)> = p
        .velocities()
        .iter()
        .zip(p.inv_masses())
        .filter(|(_, w)| **w > 0.0)
        .map(|(v, w)| (*v, 1.0 / w))
        .collect();
    if movable.is_empty() {
        return 0.0;
    }
    let mass: f64 = movable.iter().map(|(_, m)| m).sum();
    let drift = movable.iter().fold(V::ZERO, |acc, (v, m)| acc + *v * *m) / mass;
    let sum: f64 = movable
        .iter()
        .map(|(v, m)| m * (*v - drift).length_squared())
        .sum();
    sum / (V::DIM * movable.len()) as f64
}

/// Fraction of the volume `volume` occupied by the particles (overlaps counted twice).
#[must_use]
pub fn packing_fraction<V: Vector, S: Spin>(p: &Particles<V, S>, volume: f64) -> f64 {
    p.radii().iter().map(|&a| ball_volume::<V>(a)).sum::<f64>() / volume
}

/// Mean number of contacts per particle: pairs whose surface gap is at most `tolerance`
/// (through periodic boundaries at time `t`), times two, over N.
#[must_use]
pub fn coordination_number<V: Vector, S: Spin>(
    p: &Particles<V, S>,
    boundaries: &Boundaries<V>,
    tolerance: f64,
    t: f64,
) -> f64 {
    let n = p.len();
    if n == 0 {
        return 0.0;
    }
    let pos = p.positions();
    let radii = p.radii();
    let max_r = radii.iter().copied().fold(0.0, f64::max);
    let reach = 2.0 * max_r + tolerance.max(0.0);
    let mut contacts = 0usize;
    if boundaries.lees_edwards.is_none()
        && let Ok(grid) = boundaries.pair_grid(pos, reach)
    {
        grid.for_each_pair_within(reach, pos, |i, j, _, d2| {
            if d2.sqrt() - radii[i] - radii[j] <= tolerance {
                contacts += 1;
            }
        });
    } else {
        for i in 0..n {
            for j in i + 1..n {
                let d = boundaries.separation(pos[i], pos[j], t).length();
                if d - radii[i] - radii[j] <= tolerance {
                    contacts += 1;
                }
            }
        }
    }
    2.0 * contacts as f64 / n as f64
}

/// Mean squared displacement ⟨|r(t) − r(0)|²⟩ between two sets of *unwrapped* positions
/// (continuous trajectories, not folded back into a periodic box), equal in length.
///
/// ```
/// use granular_scene::observables::mean_squared_displacement;
/// use glam::DVec2;
/// let start = [DVec2::ZERO, DVec2::ONE];
/// let now = [DVec2::new(3.0, 4.0), DVec2::ONE];
/// assert_eq!(mean_squared_displacement(&start, &now), 12.5);
/// ```
#[must_use]
pub fn mean_squared_displacement<V: Vector>(start: &[V], now: &[V]) -> f64 {
    if start.is_empty() {
        return 0.0;
    }
    start
        .iter()
        .zip(now)
        .map(|(&a, &b)| (b - a).length_squared())
        .sum::<f64>()
        / start.len() as f64
}

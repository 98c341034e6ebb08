//! The kinetic part of the pressure tensor and the mean squared displacement: the
//! observables of a snapshot that every method computes the same way.

use granular_core::{Spin, Vector};

use crate::particles::Particles;

/// A `d × d` tensor in the first `d` rows and columns (zeros beyond).
pub type Tensor = [[f64; 3]; 3];

/// The kinetic (streaming) part of the pressure tensor, P^kin_ab = Σ m c_a c_b / V, with the
/// peculiar velocity c = v − u(r) relative to the flow field `flow` (e.g. the uniform shear
/// profile; `|_| V::ZERO` at rest). Immovable particles do not count.
///
/// Together with the collisional part (the virial Σ r_ij,a J_b over the collisions of an
/// interval, over V Δt) it makes the pressure tensor; its trace over d is ρ k T.
///
/// ```
/// use granular_scene::observables_stress::kinetic_pressure_tensor;
/// use granular_scene::{ParticleInit, Particles};
/// use glam::DVec2;
/// let mut p = Particles::<DVec2>::new();
/// p.push(ParticleInit::new(DVec2::ZERO, 0.5).velocity(DVec2::new(1.0, 2.0)), 1.0)?;
/// let m = p.mass(0);
/// let t = kinetic_pressure_tensor(&p, 4.0, |_| DVec2::ZERO);
/// assert!((t[0][1] - m * 2.0 / 4.0).abs() < 1e-15);
/// # Ok::<(), granular_scene::SceneError>(())
/// ```
#[must_use]
pub fn kinetic_pressure_tensor<V: Vector, S: Spin>(
    particles: &Particles<V, S>,
    volume: f64,
    flow: impl Fn(V) -> V,
) -> Tensor {
    let mut t = [[0.0; 3]; 3];
    for ((&x, &v), &w) in particles
        .positions()
        .iter()
        .zip(particles.velocities())
        .zip(particles.inv_masses())
    {
        if w > 0.0 {
            let c = v - flow(x);
            for (a, row) in t.iter_mut().enumerate().take(V::DIM) {
                for (b, entry) in row.iter_mut().enumerate().take(V::DIM) {
                    *entry += c.get(a) * c.get(b) / (w * volume);
                }
            }
        }
    }
    t
}

/// Mean squared displacement ⟨|r(t) − r(0)|²⟩ between two sets of *unwrapped* positions
/// (continuous trajectories, not folded back into a periodic box), equal in length.
///
/// ```
/// use granular_scene::observables_stress::mean_squared_displacement;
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

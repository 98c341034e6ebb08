//! New particles between steps: the columns, lists and integrator grow, histories stay.

use core::ops::Range;

use granular_core::Spin;
use granular_scene::ParticleInit;
use granular_scene::wall::ParryVector;

use super::{SoftEngine, uniform};
use crate::error::{SoftError, fits_u32};
use crate::integrator::Integrator;
use crate::law::ContactForce;

impl<V: ParryVector, S: Spin, L: ContactForce<V, S>, I: Integrator<V, S>> SoftEngine<V, S, L, I> {
    /// Adds `particles` at the current time, numbered after the present ones (the returned
    /// range of the scene's indices). Each must lie clear of every particle (existing, and
    /// those before it in `particles`) and of every wall: a strictly positive surface gap,
    /// checked against all of them. The engine's lists are rebuilt at once (carrying every
    /// tangential history) and the step check runs on the new state; the particles already
    /// present keep their state exactly. A new particle starts with no contact force.
    ///
    /// Called between steps (by the user, or by [`Pour`](crate::Pour)) rather than inside
    /// them, so a run without insertion pays nothing for it.
    ///
    /// # Errors
    /// More particles than u32 indices number, a particle the scene refuses (non-finite
    /// state, radius or mass not positive, an unknown material), one that overlaps a
    /// particle or wall ([`SoftError::InsertionOverlap`]), a material the engine has no law
    /// for or an integrator that cannot grow ([`SoftError::CannotInsert`]), or a step too
    /// large for the new state. On an error the engine is left exactly as before the call.
    pub fn insert(&mut self, particles: &[ParticleInit<V>]) -> Result<Range<usize>, SoftError> {
        let before = self.clone();
        let result = self.try_insert(particles);
        if result.is_err() {
            *self = before;
        }
        result
    }

    fn try_insert(&mut self, particles: &[ParticleInit<V>]) -> Result<Range<usize>, SoftError> {
        let n = self.x.len();
        fits_u32(n + particles.len(), "particles")?;
        if particles.is_empty() {
            return Ok(n..n);
        }
        for (k, init) in particles.iter().enumerate() {
            // A non-finite position or a bad radius is the scene's error, named as such by
            // its push.
            if init.position.is_finite() && init.radius > 0.0 && init.radius.is_finite() {
                self.check_clear(k, init)?;
            }
            self.admit_material(init.material)?;
            let density = self
                .scene
                .materials()
                .get(usize::from(init.material))
                .map(granular_scene::Material::density)
                .ok_or_else(|| SoftError::CannotInsert {
                    reason: format!("material {} is not in the scene", init.material),
                })?;
            self.scene.particles_mut().push(*init, density)?;
        }
        self.grow_columns(n);
        let (integrator, state) = self.parts();
        if !integrator.insert(&state, n) {
            return Err(SoftError::CannotInsert {
                reason: format!("the {} integrator cannot take new particles", I::NAME),
            });
        }
        self.rebuild(self.clock)?;
        self.sync();
        Ok(n..self.x.len())
    }

    /// An error unless `init` (number `k` of the batch) is clear of every particle of the
    /// scene and every wall surface at the current time.
    fn check_clear(&self, k: usize, init: &ParticleInit<V>) -> Result<(), SoftError> {
        let t = self.clock;
        let p = self.scene.particles();
        let (x, a) = (init.position, init.radius);
        for (j, (&xj, &aj)) in p.positions().iter().zip(p.radii()).enumerate() {
            let gap = self.boundaries.separation(x, xj, t).length() - a - aj;
            if gap <= 0.0 || gap.is_nan() {
                return Err(SoftError::InsertionOverlap {
                    index: k,
                    with: format!("particle {j}"),
                    gap,
                });
            }
        }
        for (surface, wall) in &self.surfaces {
            let gap = surface.contact(x, a, t).gap;
            if gap <= 0.0 || gap.is_nan() {
                return Err(SoftError::InsertionOverlap {
                    index: k,
                    with: format!("wall {wall}"),
                    gap,
                });
            }
        }
        Ok(())
    }

    /// Records the material of a new particle where the engine keeps materials; an error if
    /// the engine's one particle law is that of another material.
    fn admit_material(&mut self, material: granular_scene::MaterialId) -> Result<(), SoftError> {
        if self.mixed.is_none() && self.material.is_empty() {
            // One law for every contact, materials not read.
            return Ok(());
        }
        if self.mixed.is_none() && self.material.first() != Some(&material) {
            return Err(SoftError::CannotInsert {
                reason: format!(
                    "the engine holds the law of material {} alone, not of material {material}",
                    self.material[0]
                ),
            });
        }
        self.material.push(material);
        if let Err(at) = self.present.binary_search(&material) {
            self.present.insert(at, material);
        }
        Ok(())
    }

    /// Appends the engine's columns for the scene's particles from `first` on (numbered
    /// after the present ones internally too), with no force yet.
    fn grow_columns(&mut self, first: usize) {
        let zero_w = S::store_omega::<V>(granular_core::Angular::ZERO);
        let p = self.scene.particles();
        let new = first..p.len();
        self.x.extend_from_slice(&p.positions()[new.clone()]);
        self.v.extend_from_slice(&p.velocities()[new.clone()]);
        self.w.extend_from_slice(&p.omegas()[new.clone()]);
        self.radius.extend_from_slice(&p.radii()[new.clone()]);
        self.inv_mass
            .extend_from_slice(&p.inv_masses()[new.clone()]);
        self.inv_inertia
            .extend_from_slice(&p.inv_inertias()[new.clone()]);
        let count = new.len();
        self.force.resize(first + count, V::ZERO);
        self.prev_force.resize(first + count, V::ZERO);
        self.torque.resize(first + count, zero_w);
        self.prev_torque.resize(first + count, zero_w);
        if !self.order.is_empty() {
            self.order.extend(new.map(|i| i as u32));
        }
        self.uniform = uniform(&self.radius, &self.inv_mass);
    }
}

impl<V: ParryVector, S: Spin, L: ContactForce<V, S>, I: Integrator<V, S>> SoftEngine<V, S, L, I> {
    /// The separation a − b through the nearest periodic image at time `t`.
    pub(crate) fn separation(&self, a: V, b: V, t: f64) -> V {
        self.boundaries.separation(a, b, t)
    }

    /// The smallest surface gap of a sphere (centre `x`, radius `a`) to any wall at `t`
    /// (∞ without walls).
    pub(crate) fn wall_gap(&self, x: V, a: f64, t: f64) -> f64 {
        self.surfaces
            .iter()
            .map(|(s, _)| s.contact(x, a, t).gap)
            .fold(f64::INFINITY, f64::min)
    }
}

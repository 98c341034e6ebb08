//! Particles as a struct of arrays.

use granular_core::{InertiaFactor, Spin, Spinless, Vector};

use crate::error::SceneError;

/// Index of a [`Material`](crate::Material) in a scene's material table.
pub type MaterialId = u16;

/// How a particle's mass is given.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Mass {
    /// From the radius and the material density: ρπa² per unit thickness for a disk (2D),
    /// ρ(4/3)πa³ for a sphere (3D).
    FromDensity,
    /// This mass.
    Given(f64),
    /// Immovable (inverse mass 0): a fixed obstacle particle.
    Infinite,
}

/// Everything needed to add one particle.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct ParticleInit<V: Vector> {
    /// Centre.
    pub position: V,
    /// Velocity of the centre.
    pub velocity: V,
    /// Angular velocity (ignored by spinless scenes).
    pub omega: V::Angular,
    /// Radius.
    pub radius: f64,
    /// Mass.
    pub mass: Mass,
    /// Moment of inertia factor q = I/(m a²) (ignored by spinless scenes).
    pub inertia: InertiaFactor,
    /// Material.
    pub material: MaterialId,
}

impl<V: Vector> ParticleInit<V> {
    /// A particle at rest at `position` with `radius`, mass from the density of material 0,
    /// and the inertia of a solid disk (2D) or sphere (3D).
    #[must_use]
    pub fn new(position: V, radius: f64) -> Self {
        Self {
            position,
            velocity: V::ZERO,
            omega: V::Angular::default(),
            radius,
            mass: Mass::FromDensity,
            inertia: InertiaFactor::solid::<V>(),
            material: 0,
        }
    }

    /// With this velocity.
    #[must_use]
    pub fn velocity(mut self, velocity: V) -> Self {
        self.velocity = velocity;
        self
    }

    /// With this angular velocity.
    #[must_use]
    pub fn omega(mut self, omega: V::Angular) -> Self {
        self.omega = omega;
        self
    }

    /// With this mass.
    #[must_use]
    pub fn mass(mut self, mass: Mass) -> Self {
        self.mass = mass;
        self
    }

    /// With this moment of inertia factor.
    #[must_use]
    pub fn inertia(mut self, inertia: InertiaFactor) -> Self {
        self.inertia = inertia;
        self
    }

    /// Made of this material.
    #[must_use]
    pub fn material(mut self, material: MaterialId) -> Self {
        self.material = material;
        self
    }
}

/// Volume of a ball of radius `radius`: πa² (disk, 2D) or (4/3)πa³ (sphere, 3D).
#[inline]
#[must_use]
pub fn ball_volume<V: Vector>(radius: f64) -> f64 {
    if V::DIM == 2 {
        core::f64::consts::PI * radius * radius
    } else {
        4.0 / 3.0 * core::f64::consts::PI * radius.powi(3)
    }
}

/// Particles as a struct of arrays: one column per quantity.
///
/// Angular velocity and inverse moment of inertia are stored only when `S` is
/// [`Spinning`](granular_core::Spinning); for [`Spinless`] their columns are zero-sized.
///
/// Columns are reached through slices, so engines can sweep them at full speed, but the
/// number of particles only changes through [`Particles::push`].
#[derive(Debug, Clone, Default, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct Particles<V: Vector, S: Spin = Spinless> {
    position: Vec<V>,
    velocity: Vec<V>,
    radius: Vec<f64>,
    inv_mass: Vec<f64>,
    omega: Vec<S::Omega<V>>,
    inv_inertia: Vec<S::InvInertia>,
    material: Vec<MaterialId>,
}

impl<V: Vector, S: Spin> Particles<V, S> {
    /// No particles.
    #[must_use]
    pub fn new() -> Self {
        Self {
            position: Vec::new(),
            velocity: Vec::new(),
            radius: Vec::new(),
            inv_mass: Vec::new(),
            omega: Vec::new(),
            inv_inertia: Vec::new(),
            material: Vec::new(),
        }
    }

    /// Adds a particle whose mass is already resolved (`density` is used for
    /// [`Mass::FromDensity`]); returns its index.
    ///
    /// # Errors
    /// Non-finite state, radius ≤ 0, or a mass or density ≤ 0.
    pub fn push(&mut self, init: ParticleInit<V>, density: f64) -> Result<usize, SceneError> {
        let index = self.len();
        check_finite(index, "position", init.position.is_finite(), &init.position)?;
        check_finite(index, "velocity", init.velocity.is_finite(), &init.velocity)?;
        if S::ROTATES {
            check_finite(
                index,
                "angular velocity",
                granular_core::Angular::is_finite(init.omega),
                &init.omega,
            )?;
        }
        if !(init.radius > 0.0 && init.radius.is_finite()) {
            return Err(SceneError::NotPositive {
                index,
                what: "radius",
                value: init.radius,
            });
        }
        let mass = match init.mass {
            Mass::Given(m) => Some(m),
            Mass::FromDensity => Some(density * ball_volume::<V>(init.radius)),
            Mass::Infinite => None,
        };
        let inv_mass = match mass {
            Some(m) if m > 0.0 && m.is_finite() => 1.0 / m,
            Some(m) => {
                return Err(SceneError::NotPositive {
                    index,
                    what: "mass",
                    value: m,
                });
            }
            None => 0.0,
        };
        let inv_inertia = inv_mass / (init.inertia.get() * init.radius * init.radius);
        self.position.push(init.position);
        self.velocity.push(init.velocity);
        self.radius.push(init.radius);
        self.inv_mass.push(inv_mass);
        self.omega.push(S::store_omega::<V>(init.omega));
        self.inv_inertia.push(S::store_inv_inertia(inv_inertia));
        self.material.push(init.material);
        Ok(index)
    }

    /// Number of particles.
    #[inline]
    #[must_use]
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// True if there are none.
    #[inline]
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Centres.
    #[inline]
    #[must_use]
    pub fn positions(&self) -> &[V] {
        &self.position
    }
    /// Centres, mutable.
    #[inline]
    pub fn positions_mut(&mut self) -> &mut [V] {
        &mut self.position
    }
    /// Velocities.
    #[inline]
    #[must_use]
    pub fn velocities(&self) -> &[V] {
        &self.velocity
    }
    /// Velocities, mutable.
    #[inline]
    pub fn velocities_mut(&mut self) -> &mut [V] {
        &mut self.velocity
    }
    /// Radii.
    #[inline]
    #[must_use]
    pub fn radii(&self) -> &[f64] {
        &self.radius
    }
    /// Inverse masses (0 for immovable particles).
    #[inline]
    #[must_use]
    pub fn inv_masses(&self) -> &[f64] {
        &self.inv_mass
    }
    /// Stored angular velocities (zero-sized for spinless particles).
    #[inline]
    #[must_use]
    pub fn omegas(&self) -> &[S::Omega<V>] {
        &self.omega
    }
    /// Stored angular velocities, mutable.
    #[inline]
    pub fn omegas_mut(&mut self) -> &mut [S::Omega<V>] {
        &mut self.omega
    }
    /// Stored inverse moments of inertia (zero-sized for spinless particles).
    #[inline]
    #[must_use]
    pub fn inv_inertias(&self) -> &[S::InvInertia] {
        &self.inv_inertia
    }
    /// Material of each particle.
    #[inline]
    #[must_use]
    pub fn materials(&self) -> &[MaterialId] {
        &self.material
    }

    /// Positions and velocities together, mutable (for integrators).
    #[inline]
    pub fn kinematics_mut(&mut self) -> (&mut [V], &mut [V]) {
        (&mut self.position, &mut self.velocity)
    }

    /// Velocities and angular velocities together, mutable (for impulses).
    #[inline]
    pub fn velocities_and_omegas_mut(&mut self) -> (&mut [V], &mut [S::Omega<V>]) {
        (&mut self.velocity, &mut self.omega)
    }

    /// Mass of particle `i` (∞ for an immovable one).
    #[inline]
    #[must_use]
    pub fn mass(&self, i: usize) -> f64 {
        1.0 / self.inv_mass[i]
    }

    /// Angular velocity of particle `i` (zero for spinless particles).
    #[inline]
    #[must_use]
    pub fn omega(&self, i: usize) -> V::Angular {
        S::omega::<V>(self.omega[i])
    }

    /// Inverse moment of inertia of particle `i` (zero for spinless particles).
    #[inline]
    #[must_use]
    pub fn inv_inertia(&self, i: usize) -> f64 {
        S::inv_inertia(self.inv_inertia[i])
    }
}

fn check_finite(
    index: usize,
    what: &'static str,
    ok: bool,
    value: &dyn core::fmt::Debug,
) -> Result<(), SceneError> {
    if ok {
        Ok(())
    } else {
        Err(SceneError::NotFinite {
            index,
            what,
            value: format!("{value:?}"),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DVec2, DVec3};
    use granular_core::Spinning;

    #[test]
    fn masses_from_density_and_inertia() {
        let mut p = Particles::<DVec3, Spinning>::new();
        p.push(ParticleInit::new(DVec3::ZERO, 0.5), 2.0).unwrap();
        let m = 2.0 * 4.0 / 3.0 * core::f64::consts::PI * 0.125;
        assert!((p.mass(0) - m).abs() < 1e-14 * m);
        // Solid sphere: I = (2/5) m a².
        assert!((1.0 / p.inv_inertia(0) - 0.4 * m * 0.25).abs() < 1e-14);
        let mut q = Particles::<DVec2>::new();
        q.push(
            ParticleInit::new(DVec2::ZERO, 1.0).mass(Mass::Infinite),
            1.0,
        )
        .unwrap();
        assert_eq!(q.inv_masses()[0].to_bits(), 0f64.to_bits());
        assert_eq!(q.inv_inertia(0).to_bits(), 0f64.to_bits());
    }

    #[test]
    fn spinless_columns_are_zero_sized() {
        assert_eq!(core::mem::size_of::<<Spinless as Spin>::Omega<DVec3>>(), 0);
        assert_eq!(core::mem::size_of::<<Spinless as Spin>::InvInertia>(), 0);
    }

    #[test]
    fn rejects_bad_particles() {
        let mut p = Particles::<DVec2>::new();
        assert!(matches!(
            p.push(ParticleInit::new(DVec2::ZERO, -1.0), 1.0),
            Err(SceneError::NotPositive { what: "radius", .. })
        ));
        assert!(matches!(
            p.push(ParticleInit::new(DVec2::new(f64::NAN, 0.0), 1.0), 1.0),
            Err(SceneError::NotFinite {
                what: "position",
                ..
            })
        ));
        assert!(matches!(
            p.push(
                ParticleInit::new(DVec2::ZERO, 1.0).mass(Mass::Given(0.0)),
                1.0
            ),
            Err(SceneError::NotPositive { what: "mass", .. })
        ));
        assert!(p.is_empty());
    }
}

//! A scene: particles, materials, walls, gravity and boundaries.

use granular_core::{Spin, Spinless};

use crate::boundary::{Boundaries, LeesEdwards};
use crate::error::SceneError;
use crate::material::Material;
use crate::particles::{ParticleInit, Particles};
use crate::wall::{ParryVector, SceneWall, Wall};

/// Everything a granular engine simulates. Built by a [`SceneBuilder`], which validates it.
#[derive(Debug, Clone)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct Scene<V: ParryVector, S: Spin = Spinless> {
    particles: Particles<V, S>,
    materials: Vec<Material>,
    walls: Vec<SceneWall<V>>,
    gravity: Option<V>,
    boundaries: Boundaries<V>,
}

impl<V: ParryVector, S: Spin> Scene<V, S> {
    /// A builder.
    #[must_use]
    pub fn builder() -> SceneBuilder<V, S> {
        SceneBuilder::new()
    }

    /// The particles.
    #[must_use]
    pub fn particles(&self) -> &Particles<V, S> {
        &self.particles
    }

    /// The particles, mutable (engines advance them).
    pub fn particles_mut(&mut self) -> &mut Particles<V, S> {
        &mut self.particles
    }

    /// The material table (never empty).
    #[must_use]
    pub fn materials(&self) -> &[Material] {
        &self.materials
    }

    /// The walls.
    #[must_use]
    pub fn walls(&self) -> &[SceneWall<V>] {
        &self.walls
    }

    /// Uniform gravity, if any.
    #[must_use]
    pub fn gravity(&self) -> Option<V> {
        self.gravity
    }

    /// Domain and periodic boundaries.
    #[must_use]
    pub fn boundaries(&self) -> &Boundaries<V> {
        &self.boundaries
    }

    /// Material of particle `i`.
    #[must_use]
    pub fn material_of(&self, i: usize) -> &Material {
        &self.materials[usize::from(self.particles.materials()[i])]
    }
}

/// Builds a [`Scene`], rejecting NaN/∞, radius ≤ 0, particles outside the walls or the
/// periodic domain, unknown materials and — when asked — overlapping particles, each with an
/// error naming the particle(s).
///
/// ```
/// use granular_scene::{Material, ParticleInit, Scene, wall::{Plane, SceneWall}};
/// use glam::DVec2;
/// let scene = Scene::<DVec2>::builder()
///     .material(Material::new(2500.0, 1e7, 0.3, 0.9)?)
///     .gravity(DVec2::new(0.0, -9.81))
///     .wall(SceneWall::new(Plane::new(DVec2::ZERO, DVec2::Y)?))
///     .particle(ParticleInit::new(DVec2::new(0.0, 0.5), 0.01))
///     .reject_overlaps(0.0)
///     .build()?;
/// assert_eq!(scene.particles().len(), 1);
/// # Ok::<(), granular_scene::SceneError>(())
/// ```
#[derive(Debug, Clone)]
pub struct SceneBuilder<V: ParryVector, S: Spin = Spinless> {
    inits: Vec<ParticleInit<V>>,
    materials: Vec<Material>,
    walls: Vec<SceneWall<V>>,
    gravity: Option<V>,
    boundaries: Boundaries<V>,
    overlap_tolerance: Option<f64>,
    wall_tolerance: f64,
    _spin: core::marker::PhantomData<S>,
}

impl<V: ParryVector, S: Spin> Default for SceneBuilder<V, S> {
    fn default() -> Self {
        Self::new()
    }
}

impl<V: ParryVector, S: Spin> SceneBuilder<V, S> {
    /// An empty builder.
    #[must_use]
    pub fn new() -> Self {
        Self {
            inits: Vec::new(),
            materials: Vec::new(),
            walls: Vec::new(),
            gravity: None,
            boundaries: Boundaries::default(),
            overlap_tolerance: None,
            wall_tolerance: 0.0,
            _spin: core::marker::PhantomData,
        }
    }

    /// Adds a material; the first is material 0. Without any, the scene gets the unit
    /// material: density 1, E = 1, ν = 0.25, elastic, frictionless.
    #[must_use]
    pub fn material(mut self, material: Material) -> Self {
        self.materials.push(material);
        self
    }

    /// Uniform gravity (a zero vector means none: nothing is computed for it).
    #[must_use]
    pub fn gravity(mut self, gravity: V) -> Self {
        self.gravity = (gravity.length_squared() > 0.0 || !gravity.is_finite()).then_some(gravity);
        self
    }

    /// The domain `[lo, hi)`.
    #[must_use]
    pub fn domain(mut self, lo: V, hi: V) -> Self {
        self.boundaries.domain = Some((lo, hi));
        self
    }

    /// Periodic axes (the domain must be set).
    #[must_use]
    pub fn periodic(mut self, axes: impl AsRef<[bool]>) -> Self {
        for (slot, &p) in self.boundaries.periodic.iter_mut().zip(axes.as_ref()) {
            *slot = p;
        }
        self
    }

    /// Lees–Edwards shear at `shear_rate` with flow along `flow_axis` and gradient along
    /// `gradient_axis`; both axes become periodic.
    #[must_use]
    pub fn lees_edwards(mut self, shear_rate: f64, flow_axis: usize, gradient_axis: usize) -> Self {
        self.boundaries.lees_edwards = Some(LeesEdwards {
            shear_rate,
            flow_axis,
            gradient_axis,
        });
        if flow_axis < 3 && gradient_axis < 3 {
            self.boundaries.periodic[flow_axis] = true;
            self.boundaries.periodic[gradient_axis] = true;
        }
        self
    }

    /// Adds a wall.
    #[must_use]
    pub fn wall(mut self, wall: SceneWall<V>) -> Self {
        self.walls.push(wall);
        self
    }

    /// Adds a particle.
    #[must_use]
    pub fn particle(mut self, init: ParticleInit<V>) -> Self {
        self.inits.push(init);
        self
    }

    /// Adds particles.
    #[must_use]
    pub fn particles(mut self, inits: impl IntoIterator<Item = ParticleInit<V>>) -> Self {
        self.inits.extend(inits);
        self
    }

    /// Rejects pairs overlapping by more than `tolerance` (a length, ≥ 0).
    #[must_use]
    pub fn reject_overlaps(mut self, tolerance: f64) -> Self {
        self.overlap_tolerance = Some(tolerance);
        self
    }

    /// Allows particles to penetrate walls by up to `tolerance` (default 0).
    #[must_use]
    pub fn wall_tolerance(mut self, tolerance: f64) -> Self {
        self.wall_tolerance = tolerance;
        self
    }

    /// Validates and builds the scene.
    ///
    /// # Errors
    /// The first problem found, naming the particle(s), wall or value.
    pub fn build(self) -> Result<Scene<V, S>, SceneError> {
        self.check_boundaries()?;
        let mut materials = self.materials;
        if materials.is_empty() {
            materials.push(Material::new(1.0, 1.0, 0.25, 1.0)?);
        }
        if let Some(g) = self.gravity
            && !g.is_finite()
        {
            return Err(SceneError::Parameter(
                granular_core::ParameterError::NotFinite {
                    name: "gravity",
                    value: g.length(),
                },
            ));
        }
        granular_core::params::non_negative("wall tolerance", self.wall_tolerance)?;
        let mut particles = Particles::<V, S>::new();
        for (index, init) in self.inits.iter().enumerate() {
            let material = usize::from(init.material);
            let Some(m) = materials.get(material) else {
                return Err(SceneError::UnknownMaterial {
                    index,
                    material,
                    count: materials.len(),
                });
            };
            particles.push(*init, m.density())?;
        }
        for (w, wall) in self.walls.iter().enumerate() {
            if usize::from(wall.material) >= materials.len() {
                return Err(SceneError::UnknownWallMaterial {
                    wall: w,
                    material: usize::from(wall.material),
                    count: materials.len(),
                });
            }
            for (index, (&p, &a)) in particles
                .positions()
                .iter()
                .zip(particles.radii())
                .enumerate()
            {
                let gap = wall.contact(p, a, 0.0).gap;
                if gap < -self.wall_tolerance {
                    return Err(SceneError::OutsideWall {
                        index,
                        wall: w,
                        depth: -gap,
                    });
                }
            }
        }
        if let Some((lo, hi)) = self.boundaries.domain {
            for (index, &p) in particles.positions().iter().enumerate() {
                for axis in 0..V::DIM {
                    let x = p.get(axis);
                    if self.boundaries.periodic[axis] && !(lo.get(axis)..hi.get(axis)).contains(&x)
                    {
                        return Err(SceneError::OutsideDomain {
                            index,
                            axis,
                            value: x,
                        });
                    }
                }
            }
        }
        if let Some(tolerance) = self.overlap_tolerance {
            let tolerance = granular_core::params::non_negative("overlap tolerance", tolerance)?;
            check_overlaps(&particles, &self.boundaries, tolerance)?;
        }
        Ok(Scene {
            particles,
            materials,
            walls: self.walls,
            gravity: self.gravity,
            boundaries: self.boundaries,
        })
    }

    fn check_boundaries(&self) -> Result<(), SceneError> {
        let b = &self.boundaries;
        match b.domain {
            Some((lo, hi))
                if !lo.is_finite() || !hi.is_finite() || (hi - lo).min_element() <= 0.0 =>
            {
                return Err(SceneError::Boundary(format!(
                    "domain upper corner {hi:?} must exceed lower corner {lo:?}, both finite"
                )));
            }
            Some(_) => {}
            None if b.any_periodic() || b.lees_edwards.is_some() => {
                return Err(SceneError::Boundary(
                    "periodic and Lees–Edwards boundaries need a domain".into(),
                ));
            }
            None => {}
        }
        if let Some(le) = b.lees_edwards {
            if le.flow_axis >= V::DIM
                || le.gradient_axis >= V::DIM
                || le.flow_axis == le.gradient_axis
            {
                return Err(SceneError::Boundary(format!(
                    "Lees–Edwards needs two distinct axes below {}, got flow {} and gradient {}",
                    V::DIM,
                    le.flow_axis,
                    le.gradient_axis
                )));
            }
            if !le.shear_rate.is_finite() {
                return Err(SceneError::Boundary(format!(
                    "Lees–Edwards shear rate must be finite, got {}",
                    le.shear_rate
                )));
            }
        }
        Ok(())
    }
}

/// Finds the first pair overlapping by more than `tolerance`.
fn check_overlaps<V: ParryVector, S: Spin>(
    particles: &Particles<V, S>,
    boundaries: &Boundaries<V>,
    tolerance: f64,
) -> Result<(), SceneError> {
    let pos = particles.positions();
    let radii = particles.radii();
    if pos.len() < 2 {
        return Ok(());
    }
    let max_r = radii.iter().copied().fold(0.0, f64::max);
    // Pairs closer than 2 a_max include every overlapping one.
    let grid = boundaries.pair_grid(pos, 2.0 * max_r)?;
    let mut found = None;
    grid.for_each_pair_within(2.0 * max_r, pos, |i, j, _, d2| {
        let overlap = radii[i] + radii[j] - d2.sqrt();
        if overlap > tolerance && found.is_none_or(|(a, b, _)| (i, j) < (a, b)) {
            found = Some((i, j, overlap));
        }
    });
    match found {
        Some((i, j, overlap)) => Err(SceneError::Overlap {
            i,
            j,
            overlap,
            tolerance,
        }),
        None => Ok(()),
    }
}

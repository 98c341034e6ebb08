//! Pouring particles into a running simulation from a region, at a rate (LIGGGHTS
//! `fix pour`, MercuryDPM's insertion boundaries).

use granular_core::rand::RngExt;
use granular_core::{ParameterError, Spin, Vector, Xoshiro256PlusPlus, params, rng};
use granular_scene::wall::ParryVector;
use granular_scene::{MaterialId, ParticleInit};

use crate::SoftEngine;
use crate::error::SoftError;
use crate::integrator::Integrator;
use crate::law::ContactForce;

/// Draws of a position (and radius) per particle before a call gives up on it for now.
const DEFAULT_ATTEMPTS: usize = 200;

/// Pours spheres into an engine: uniformly at random in the box `[lo, hi]` (each whole
/// sphere inside it), radius uniform in `[a_min, a_max]`, of one material and initial
/// velocity, at `rate` particles per unit time from `start` on, up to `total`.
///
/// The user calls [`pour`](Self::pour) between steps (every so often: each call inserts
/// what has fallen due since the last one). Insertion is not part of the engine's step so
/// that a run without it pays nothing, and so that the user decides how often it happens
/// (each insertion rebuilds the engine's lists). A position is accepted only if the sphere
/// is clear of every particle that can reach the region and of every wall; a particle that
/// finds no room in the allowed number of draws waits for the next call, so the count
/// lags the rate only while the region is full.
///
/// ```
/// use glam::DVec2;
/// use granular_scene::{Engine, Scene, wall::{AxisBox, SceneWall}};
/// use granular_soft::{Pour, SoftEngine, law::{LinearSpringDashpot, LinearVariant}};
/// // An empty box; 100 disks per unit time fall due, 15 in all.
/// let scene = Scene::<DVec2>::builder()
///     .gravity(DVec2::new(0.0, -9.81))
///     .wall(SceneWall::new(AxisBox::new(DVec2::ZERO, DVec2::new(2.0, 4.0))?))
///     .build()?;
/// let law = LinearSpringDashpot::from_restitution(0.5, 1e-3, 1e-3, LinearVariant::Clipped)?;
/// let mut engine = SoftEngine::builder(scene, law, 2e-5).skin(0.01).build()?;
/// let mut pour = Pour::new(DVec2::new(0.0, 3.0), DVec2::new(2.0, 4.0), 0.04, 0.05, 100.0, 15)?;
/// engine.advance_to(0.1)?;
/// assert_eq!(pour.pour(&mut engine)?, 10);
/// engine.advance_to(0.2)?;
/// assert_eq!(pour.pour(&mut engine)?, 5); // the total is reached
/// assert_eq!(engine.scene().particles().len(), 15);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct Pour<V: Vector> {
    lo: V,
    hi: V,
    radius: (f64, f64),
    material: MaterialId,
    velocity: V,
    rate: f64,
    total: usize,
    start: f64,
    attempts: usize,
    inserted: usize,
    rng: Xoshiro256PlusPlus,
}

impl<V: Vector> Pour<V> {
    /// Spheres of radius uniform in `[a_min, a_max]` in the box `[lo, hi]`, `rate` per unit
    /// time from t = 0, `total` in all; material 0, at rest, seed 0.
    ///
    /// # Errors
    /// Non-finite corners, radii not positive or `a_min > a_max`, a rate not positive, or a
    /// box not wider than the largest sphere on some axis.
    pub fn new(
        lo: V,
        hi: V,
        a_min: f64,
        a_max: f64,
        rate: f64,
        total: usize,
    ) -> Result<Self, ParameterError> {
        if !lo.is_finite() || !hi.is_finite() {
            return Err(ParameterError::Inconsistent {
                what: format!("pour region corners must be finite, got {lo:?} and {hi:?}"),
            });
        }
        let a_min = params::positive("smallest poured radius", a_min)?;
        let a_max = params::positive("largest poured radius", a_max)?;
        if a_min > a_max {
            return Err(ParameterError::Inconsistent {
                what: format!("smallest poured radius {a_min} exceeds the largest {a_max}"),
            });
        }
        if (hi - lo).min_element() <= 2.0 * a_max {
            return Err(ParameterError::Inconsistent {
                what: format!(
                    "pour region {lo:?}..{hi:?} must be wider than a sphere of radius {a_max} on every axis"
                ),
            });
        }
        Ok(Self {
            lo,
            hi,
            radius: (a_min, a_max),
            material: 0,
            velocity: V::ZERO,
            rate: params::positive("pour rate", rate)?,
            total,
            start: 0.0,
            attempts: DEFAULT_ATTEMPTS,
            inserted: 0,
            rng: rng::stream(0, 0),
        })
    }

    /// Of material `material` of the scene (the mass follows from its density).
    #[must_use]
    pub fn material(mut self, material: MaterialId) -> Self {
        self.material = material;
        self
    }

    /// With initial velocity `velocity`.
    ///
    /// # Errors
    /// A non-finite velocity.
    pub fn velocity(mut self, velocity: V) -> Result<Self, ParameterError> {
        if !velocity.is_finite() {
            return Err(ParameterError::NotFinite {
                name: "pour velocity",
                value: velocity.length(),
            });
        }
        self.velocity = velocity;
        Ok(self)
    }

    /// Pouring from time `start` on (the first particle falls due at start + 1/rate).
    ///
    /// # Errors
    /// A non-finite start.
    pub fn start(mut self, start: f64) -> Result<Self, ParameterError> {
        if !start.is_finite() {
            return Err(ParameterError::NotFinite {
                name: "pour start",
                value: start,
            });
        }
        self.start = start;
        Ok(self)
    }

    /// The random positions and radii from stream 0 of `seed`.
    #[must_use]
    pub fn seed(mut self, seed: u64) -> Self {
        self.rng = rng::stream(seed, 0);
        self
    }

    /// Draws per particle and call before it waits for the next call (default 200).
    ///
    /// # Errors
    /// Zero attempts.
    pub fn attempts(mut self, attempts: usize) -> Result<Self, ParameterError> {
        if attempts == 0 {
            return Err(ParameterError::NotPositive {
                name: "pour attempts",
                value: 0.0,
            });
        }
        self.attempts = attempts;
        Ok(self)
    }

    /// Particles due by time `t`: ⌊rate (t − start)⌋, at most the total (the product is
    /// nudged up by 10⁻⁹ so that a time that should land on a whole count does despite
    /// rounding).
    #[must_use]
    pub fn due(&self, t: f64) -> usize {
        let count = (self.rate * (t - self.start) + 1e-9).floor();
        if count <= 0.0 {
            0
        } else {
            (count.min(self.total as f64)) as usize
        }
    }

    /// Particles inserted so far.
    #[must_use]
    pub fn inserted(&self) -> usize {
        self.inserted
    }

    /// Particles still to insert.
    #[must_use]
    pub fn remaining(&self) -> usize {
        self.total - self.inserted
    }
}

impl<V: ParryVector> Pour<V> {
    /// Inserts into `engine` the particles due at its current time and not inserted yet,
    /// each at a random position clear of everything; returns how many it inserted (fewer
    /// than due if the region is full).
    ///
    /// # Errors
    /// Those of [`SoftEngine::insert`]; the engine and the pour are then left as before.
    pub fn pour<S: Spin, L: ContactForce<V, S>, I: Integrator<V, S>>(
        &mut self,
        engine: &mut SoftEngine<V, S, L, I>,
    ) -> Result<usize, SoftError> {
        let t = granular_scene::Engine::time(engine);
        let want = self.due(t).saturating_sub(self.inserted);
        if want == 0 {
            return Ok(0);
        }
        let before = self.rng.clone();
        let mut nearby = self.nearby(engine, t);
        let mut batch = Vec::with_capacity(want);
        for _ in 0..want {
            let Some(init) = self.place(engine, &nearby, t) else {
                break;
            };
            nearby.push((init.position, init.radius));
            batch.push(init);
        }
        match engine.insert(&batch) {
            Ok(range) => {
                self.inserted += range.len();
                Ok(range.len())
            }
            Err(e) => {
                self.rng = before;
                Err(e)
            }
        }
    }

    /// The particles that can reach the region: centre within the region's circumscribed
    /// ball grown by the particle's radius and the largest poured one (periodic images by
    /// the engine's boundaries).
    fn nearby<S: Spin, L: ContactForce<V, S>, I: Integrator<V, S>>(
        &self,
        engine: &SoftEngine<V, S, L, I>,
        t: f64,
    ) -> Vec<(V, f64)> {
        let centre = (self.lo + self.hi) * 0.5;
        let reach = (self.hi - self.lo).length() * 0.5 + self.radius.1;
        let p = granular_scene::Engine::scene(engine).particles();
        p.positions()
            .iter()
            .zip(p.radii())
            .filter(|&(&x, &a)| engine.separation(centre, x, t).length() <= reach + a)
            .map(|(&x, &a)| (x, a))
            .collect()
    }

    /// A sphere at a random position in the region clear of `nearby` and of the walls, if
    /// one is found within the allowed draws.
    fn place<S: Spin, L: ContactForce<V, S>, I: Integrator<V, S>>(
        &mut self,
        engine: &SoftEngine<V, S, L, I>,
        nearby: &[(V, f64)],
        t: f64,
    ) -> Option<ParticleInit<V>> {
        let (a_min, a_max) = self.radius;
        for _ in 0..self.attempts {
            let a = if a_min < a_max {
                self.rng.random_range(a_min..=a_max)
            } else {
                a_min
            };
            let (lo, hi) = (self.lo, self.hi);
            let x = V::from_fn(|k| self.rng.random_range(lo.get(k) + a..hi.get(k) - a));
            let clear = nearby
                .iter()
                .all(|&(y, b)| engine.separation(x, y, t).length() > a + b)
                && engine.wall_gap(x, a, t) > 0.0;
            if clear {
                return Some(
                    ParticleInit::new(x, a)
                        .velocity(self.velocity)
                        .material(self.material),
                );
            }
        }
        None
    }
}

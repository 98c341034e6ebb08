//! Launching walkers and bringing back those that wander off.
//!
//! Radial growth launches uniformly on the sphere of radius R_l just outside the aggregate
//! (the harmonic measure of a sphere enclosing everything, seen from infinity, is uniform).
//! A walker beyond R_l is returned exactly: in 2D to the point given by the exterior
//! Poisson kernel, in 3D with probability R_l/r to the point given by the hitting law and
//! otherwise it escaped, which is the same as a fresh launch. Deposition launches uniformly
//! on the plane at height H_l above the highest particle and returns a walker above it by
//! the Cauchy law of the half-space, wrapped into the periodic cell. A kill ring exists only
//! to measure the bias it causes.

use granular_core::ParameterError;
use rand::{Rng, RngExt};

use crate::error::AggregationError;
use crate::space::Space;

/// How walkers start and what happens to one that wanders away from the aggregate.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Launch {
    /// Start on the launch sphere (or plane) just outside the aggregate and return a walker
    /// that crosses it exactly: unbiased, no kill ring.
    ExactReturn,
    /// Walkers crossing the sphere of `factor` times the launch radius are discarded and
    /// relaunched; inside it they walk by exact jumps. Biased (the discarded walkers would
    /// have come back, preferentially near where they left); kept for the speed-against-bias
    /// comparison. Radial growth only.
    KillRing {
        /// Kill radius over launch radius, > 1.
        factor: f64,
    },
}

impl Launch {
    /// Checks the rule for a growth with or without a substrate.
    ///
    /// # Errors
    /// A kill-ring factor that is not finite or not above 1; a kill ring on a substrate.
    pub(crate) fn checked(self, substrate: bool) -> Result<Self, AggregationError> {
        if let Launch::KillRing { factor } = self {
            if !(factor.is_finite() && factor > 1.0) {
                return Err(ParameterError::OutOfRange {
                    name: "kill-ring factor",
                    value: factor,
                    range: "(1, ∞)",
                }
                .into());
            }
            if substrate {
                return Err(AggregationError::Unsupported {
                    what: "a kill ring on a substrate",
                    why: "deposition returns walkers exactly through the wrapped Cauchy law"
                        .to_string(),
                });
            }
        }
        Ok(self)
    }
}

/// What the launch geometry says about a walker.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Far<V> {
    /// Inside the launch surface: the grids decide its move.
    Inside,
    /// Brought back (or jumped, inside a kill ring) to this point.
    Moved(V),
    /// Escaped or killed: launch a new walker.
    Lost,
}

/// The launch and return rule of one growth geometry.
pub(crate) trait Geometry<V: Space>: core::fmt::Debug {
    /// A new walker.
    fn launch<R: Rng + ?Sized>(&self, rng: &mut R) -> V;
    /// Checks whether the walker is beyond the launch surface and handles it if so.
    fn far<R: Rng + ?Sized>(&self, x: V, rng: &mut R) -> Far<V>;
    /// Wraps a position into the periodic cell.
    fn wrap(&self, x: V) -> V;
    /// The substrate contact level and the walker's gap above it.
    fn substrate(&self, x: V) -> Option<(f64, f64)>;
    /// Takes note of a new particle.
    fn record(&mut self, p: V);
    /// How far along the growth direction walkers that consult the grids can be.
    fn extent(&self) -> f64;
    /// How far along the growth direction particle centres are.
    fn reach(&self) -> f64;
}

/// Growth about a seed at the origin.
#[derive(Debug, Clone)]
pub(crate) struct Radial {
    contact: f64,
    margin: f64,
    rmax: f64,
    launch_radius: f64,
    kill: Option<f64>,
}

impl Radial {
    pub fn new(contact: f64, kill: Option<f64>) -> Self {
        // Launching one contact distance beyond the capture zone keeps launched walkers in
        // the far zone; any margin ≥ 0 is exact.
        let margin = contact;
        Self {
            contact,
            margin,
            rmax: 0.0,
            launch_radius: contact + margin,
            kill,
        }
    }
}

impl<V: Space> Geometry<V> for Radial {
    #[inline]
    fn launch<R: Rng + ?Sized>(&self, rng: &mut R) -> V {
        V::direction(rng) * self.launch_radius
    }

    #[inline]
    fn far<R: Rng + ?Sized>(&self, x: V, rng: &mut R) -> Far<V> {
        let r2 = x.length_squared();
        // A returned walker sits on the launch sphere up to roundoff; the slack keeps it
        // from being returned again (the grids cover well beyond the sphere).
        if r2 <= self.launch_radius * self.launch_radius * (1.0 + 1e-12) {
            return Far::Inside;
        }
        match self.kill {
            None => V::return_to_sphere(x, self.launch_radius, rng).map_or(Far::Lost, Far::Moved),
            Some(factor) => {
                let r = r2.sqrt();
                if r > factor * self.launch_radius {
                    Far::Lost
                } else {
                    // Every capture surface lies within rmax + contact of the origin.
                    Far::Moved(x + V::direction(rng) * (r - self.rmax - self.contact))
                }
            }
        }
    }

    #[inline]
    fn wrap(&self, x: V) -> V {
        x
    }

    #[inline]
    fn substrate(&self, _: V) -> Option<(f64, f64)> {
        None
    }

    fn record(&mut self, p: V) {
        self.rmax = self.rmax.max(p.length());
        self.launch_radius = self.rmax + self.contact + self.margin;
    }

    fn extent(&self) -> f64 {
        self.launch_radius
    }

    fn reach(&self) -> f64 {
        self.rmax
    }
}

/// Deposition on the line/plane x_last = 0, periodic with `width` along the other axes.
#[derive(Debug, Clone)]
pub(crate) struct Substrate {
    contact: f64,
    level: f64,
    width: f64,
    margin: f64,
    top: f64,
    launch_height: f64,
}

impl Substrate {
    /// Particles of radius `contact / 2` on a substrate of period `width`.
    pub fn new(contact: f64, width: f64) -> Self {
        let level = 0.5 * contact;
        Self {
            contact,
            level,
            width,
            margin: contact,
            top: level,
            launch_height: level + 2.0 * contact,
        }
    }
}

impl<V: Space> Geometry<V> for Substrate {
    #[inline]
    fn launch<R: Rng + ?Sized>(&self, rng: &mut R) -> V {
        let last = V::DIM - 1;
        V::from_fn(|a| {
            if a == last {
                self.launch_height
            } else {
                self.width * rng.random::<f64>()
            }
        })
    }

    #[inline]
    fn far<R: Rng + ?Sized>(&self, x: V, rng: &mut R) -> Far<V> {
        let last = V::DIM - 1;
        let height = x.get(last) - self.launch_height;
        if height <= 0.0 {
            return Far::Inside;
        }
        let mut y = x + V::plane_hit(height, rng);
        y.set(last, self.launch_height);
        Far::Moved(<Self as Geometry<V>>::wrap(self, y))
    }

    #[inline]
    fn wrap(&self, x: V) -> V {
        let mut y = x;
        for a in 0..V::DIM - 1 {
            let mut v = x.get(a).rem_euclid(self.width);
            // rem_euclid of a tiny negative value can round up to the period itself.
            if v >= self.width {
                v = 0.0;
            }
            y.set(a, v);
        }
        y
    }

    #[inline]
    fn substrate(&self, x: V) -> Option<(f64, f64)> {
        Some((self.level, x.get(V::DIM - 1) - self.level))
    }

    fn record(&mut self, p: V) {
        let top = p.get(V::DIM - 1);
        self.top = self.top.max(top);
        self.launch_height = self.launch_height.max(top + self.contact + self.margin);
    }

    fn extent(&self) -> f64 {
        self.launch_height
    }

    fn reach(&self) -> f64 {
        self.top
    }
}

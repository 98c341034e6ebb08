//! An infinite plane (a line in 2D) bounding a half-space.

use granular_core::{ParameterError, UnitVector, Vector};

use super::flight::{Flight, GAP_TOLERANCE, Impact, conservative_advancement, first_downward_root};
use super::motion::Motion;
use super::{Wall, WallContact};

/// The plane through `point` with unit `normal`; particles live on the side the normal
/// points to.
///
/// ```
/// use granular_scene::wall::{Flight, Plane, Wall};
/// use glam::DVec2;
/// // A floor at y = 0; a ball of radius 0.1 dropped from y = 1.1 under g = 1 touches after
/// // falling 1, at t = √2.
/// let floor = Plane::new(DVec2::ZERO, DVec2::Y).unwrap();
/// let flight = Flight { t0: 0.0, position: DVec2::new(0.0, 1.1), velocity: DVec2::ZERO,
///                       gravity: DVec2::new(0.0, -1.0), radius: 0.1 };
/// let t = floor.time_of_impact(&flight, 10.0).time().unwrap();
/// assert!((t - 2f64.sqrt()).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct Plane<V: Vector> {
    point: V,
    normal: V,
    motion: Motion<V>,
}

impl<V: Vector> Plane<V> {
    /// A fixed plane.
    ///
    /// # Errors
    /// A non-finite point, or a normal that is zero or not finite (it is normalised).
    pub fn new(point: V, normal: V) -> Result<Self, ParameterError> {
        if !point.is_finite() {
            return Err(ParameterError::NotFinite {
                name: "plane point",
                value: point.length(),
            });
        }
        let normal = UnitVector::normalize("plane normal", normal)?.get();
        Ok(Self {
            point,
            normal,
            motion: Motion::Fixed,
        })
    }

    /// With a prescribed motion.
    #[must_use]
    pub fn moving(mut self, motion: Motion<V>) -> Self {
        self.motion = motion;
        self
    }

    /// A point of the plane at rest.
    #[must_use]
    pub fn point(&self) -> V {
        self.point
    }

    /// The unit normal (towards the particles).
    #[must_use]
    pub fn normal(&self) -> V {
        self.normal
    }

    /// Signed distance of the centre from the plane at time `t`, minus `radius`.
    #[inline]
    #[must_use]
    pub fn gap(&self, centre: V, radius: f64, t: f64) -> f64 {
        self.normal.dot(centre - self.point - self.motion.offset(t)) - radius
    }
}

impl<V: Vector> Wall<V> for Plane<V> {
    #[inline]
    fn contact(&self, centre: V, radius: f64, t: f64) -> WallContact<V> {
        let gap = self.gap(centre, radius, t);
        WallContact {
            gap,
            normal: self.normal,
            point: centre - self.normal * (gap + radius),
            wall_velocity: self.motion.velocity(t),
        }
    }

    fn time_of_impact(&self, f: &Flight<V>, horizon: f64) -> Impact {
        let n = self.normal;
        if self.motion.is_uniform() {
            // gap(s) = gap(t0) + (v − w)·n s + ½ g·n s²: exact.
            let c = self.gap(f.position, f.radius, f.t0);
            let b = (f.velocity - self.motion.velocity(f.t0)).dot(n);
            let a = 0.5 * f.gravity.dot(n);
            return match first_downward_root(c, b, a, horizon - f.t0) {
                Some(s) => Impact::At(f.t0 + s),
                None => Impact::NoneBefore(horizon),
            };
        }
        // A vibrating plane: the gap is a quadratic minus a sinusoid, with as many roots as
        // the plate has cycles. Conservative advancement bounds the closing speed by
        // |v·n + g·n s| + A·n ω and never steps over the first root.
        let (vn, gn) = (f.velocity.dot(n), f.gravity.dot(n));
        let wall_speed = self.motion.max_speed_along(n);
        conservative_advancement(
            f.t0,
            horizon,
            GAP_TOLERANCE * f.radius,
            |t| self.gap(f.position_at(t), f.radius, t),
            |t| (f.velocity_at(t) - self.motion.velocity(t)).dot(n) < 0.0,
            |t, t_end| {
                (vn + gn * (t - f.t0))
                    .abs()
                    .max((vn + gn * (t_end - f.t0)).abs())
                    + wall_speed
            },
        )
    }

    #[inline]
    fn motion(&self) -> &Motion<V> {
        &self.motion
    }
}

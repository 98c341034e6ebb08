//! A drum: the inside of a circle (2D) or of an infinite circular cylinder (3D), which may
//! turn about its axis.

use granular_core::{Angular, ParameterError, Vector, params};

use super::flight::{Flight, GAP_TOLERANCE, Impact, conservative_advancement};
use super::motion::Motion;
use super::{Wall, WallContact};

/// The inside of a circle of `radius` about `centre` (2D), or of an infinite cylinder of
/// `radius` about the line through `centre` along `axis` (3D; close it with two planes).
/// Particles live inside.
///
/// A drum may turn about its axis at a constant angular velocity Ω ([`Drum::rotating`]).
/// The drum is symmetric about that axis, so turning leaves its geometry unchanged: the
/// rotation enters only through the velocity of its surface, Ω â × (p − c) at a contact
/// point p, plus the translation velocity of its [`Motion`]. Its geometry is never rotated.
///
/// ```
/// use granular_scene::wall::{Drum, Wall};
/// use glam::DVec2;
/// // A drum of radius 1 turning at Ω = 2 about the origin; a disk of radius 0.1 resting
/// // on its bottom touches the surface where it moves at Ω R = 2 along +x.
/// let drum = Drum::new(DVec2::ZERO, 1.0, 1.0).unwrap().rotating(2.0).unwrap();
/// let c = drum.contact(DVec2::new(0.0, -0.9), 0.1, 0.0);
/// assert!(c.gap.abs() < 1e-12 && (c.normal - DVec2::Y).length() < 1e-12);
/// assert!((c.wall_velocity - DVec2::new(2.0, 0.0)).length() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct Drum<V: Vector> {
    centre: V,
    axis: V::Angular,
    radius: f64,
    omega: f64,
    motion: Motion<V>,
}

impl<V: Vector> Drum<V> {
    /// A fixed drum. `axis` is the direction of the drum's axis: in 2D the out-of-plane
    /// scalar (only its sign matters: +1 is counter-clockwise positive), in 3D a vector
    /// (normalised here).
    ///
    /// # Errors
    /// A non-finite centre, a radius that is not positive, or a zero or non-finite axis.
    pub fn new(centre: V, axis: V::Angular, radius: f64) -> Result<Self, ParameterError> {
        if !centre.is_finite() {
            return Err(ParameterError::NotFinite {
                name: "drum centre",
                value: centre.length(),
            });
        }
        let radius = params::positive("drum radius", radius)?;
        let length = axis.length();
        if !(length.is_finite() && length > 0.0) {
            return Err(ParameterError::NotPositive {
                name: "drum axis length",
                value: length,
            });
        }
        Ok(Self {
            centre,
            axis: axis * (1.0 / length),
            radius,
            omega: 0.0,
            motion: Motion::Fixed,
        })
    }

    /// Turning at angular velocity `omega` (radians per unit time, right-handed about the
    /// axis).
    ///
    /// # Errors
    /// A non-finite `omega`.
    pub fn rotating(mut self, omega: f64) -> Result<Self, ParameterError> {
        if !omega.is_finite() {
            return Err(ParameterError::NotFinite {
                name: "drum angular velocity",
                value: omega,
            });
        }
        self.omega = omega;
        Ok(self)
    }

    /// With a prescribed translation of the whole drum.
    #[must_use]
    pub fn moving(mut self, motion: Motion<V>) -> Self {
        self.motion = motion;
        self
    }

    /// The centre at rest (a point of the axis).
    #[must_use]
    pub fn centre(&self) -> V {
        self.centre
    }

    /// The unit axis.
    #[must_use]
    pub fn axis(&self) -> V::Angular {
        self.axis
    }

    /// The inner radius.
    #[must_use]
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The angular velocity about the axis.
    #[must_use]
    pub fn omega(&self) -> f64 {
        self.omega
    }

    /// The angular velocity vector Ω â (a scalar in 2D).
    #[must_use]
    pub fn angular_velocity(&self) -> V::Angular {
        self.axis * self.omega
    }

    /// The part of `r` perpendicular to the axis: r − (r·â)â = −â × (â × r), which in 2D
    /// (â = ±ẑ) is r itself.
    #[inline]
    fn radial(&self, r: V) -> V {
        -V::spin_velocity(self.axis, V::spin_velocity(self.axis, r))
    }

    /// Velocity of the drum's material at `point` at time `t`: Ω â × (p − c(t)) plus the
    /// translation.
    #[inline]
    #[must_use]
    pub fn surface_velocity(&self, point: V, t: f64) -> V {
        let c = self.centre + self.motion.offset(t);
        V::spin_velocity(self.angular_velocity(), point - c) + self.motion.velocity(t)
    }

    /// Surface gap R − |r⊥| − a of a sphere of `radius` at `centre` at time `t`.
    #[inline]
    #[must_use]
    pub fn gap(&self, centre: V, radius: f64, t: f64) -> f64 {
        let r = self.radial(centre - self.centre - self.motion.offset(t));
        self.radius - r.length() - radius
    }
}

impl<V: Vector> Wall<V> for Drum<V> {
    #[inline]
    fn contact(&self, centre: V, radius: f64, t: f64) -> WallContact<V> {
        let c = self.centre + self.motion.offset(t);
        let r = self.radial(centre - c);
        let dist = r.length();
        // On the axis every direction is as near: take any radial one (x, or y if the axis
        // is along x).
        let out = r.try_normalize().unwrap_or_else(|| {
            let e = self.radial(V::unit(0));
            e.try_normalize().unwrap_or(V::unit(1))
        });
        let point = centre + out * (self.radius - dist);
        let wall_velocity = if self.omega == 0.0 {
            self.motion.velocity(t)
        } else {
            self.surface_velocity(point, t)
        };
        WallContact {
            gap: self.radius - dist - radius,
            normal: -out,
            point,
            wall_velocity,
        }
    }

    fn time_of_impact(&self, f: &Flight<V>, horizon: f64) -> Impact {
        // The gap is not a polynomial in time (a square root of one): conservative
        // advancement on the exact gap, with the closing speed bounded by the particle's
        // largest speed plus the wall's translation speed (turning does not move the
        // surface).
        let wall_speed = self.motion.max_speed();
        conservative_advancement(
            f.t0,
            horizon,
            GAP_TOLERANCE * f.radius,
            |t| self.gap(f.position_at(t), f.radius, t),
            |t| {
                let c = self.contact(f.position_at(t), f.radius, t);
                (f.velocity_at(t) - self.motion.velocity(t)).dot(c.normal) < 0.0
            },
            |t, t_end| f.velocity_at(t).length().max(f.velocity_at(t_end).length()) + wall_speed,
        )
    }

    #[inline]
    fn motion(&self) -> &Motion<V> {
        &self.motion
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DVec2, DVec3};

    #[test]
    fn cylinder_gap_ignores_the_axial_coordinate() {
        // Axis along x through (0, 1, 0), R = 2: a ball of radius 0.5 at (7, 1, 1) is 1 from
        // the axis, so its gap is 2 − 1 − 0.5 = 0.5 and the contact point is (7, 1, 2).
        let d = Drum::new(DVec3::Y, DVec3::X * 3.0, 2.0).unwrap();
        let c = d.contact(DVec3::new(7.0, 1.0, 1.0), 0.5, 0.0);
        assert!((c.gap - 0.5).abs() < 1e-14);
        assert!((c.normal + DVec3::Z).length() < 1e-14);
        assert!((c.point - DVec3::new(7.0, 1.0, 2.0)).length() < 1e-14);
    }

    #[test]
    fn surface_velocity_is_tangential_and_omega_r() {
        // Ω = 3 about +z in 3D, R = 2: at (2, 0, 5) the surface moves at (0, 6, 0).
        let d = Drum::new(DVec3::ZERO, DVec3::Z, 2.0)
            .unwrap()
            .rotating(3.0)
            .unwrap();
        let c = d.contact(DVec3::new(1.5, 0.0, 5.0), 0.5, 0.0);
        assert!((c.wall_velocity - DVec3::new(0.0, 6.0, 0.0)).length() < 1e-14);
        assert!(c.wall_velocity.dot(c.normal).abs() < 1e-14);
    }

    #[test]
    fn flight_across_a_disk_drum_hits_at_the_closed_form_time() {
        // From the centre at speed 2 along x, radius 0.1 in R = 1: touches at 0.9 / 2.
        let d = Drum::new(DVec2::ZERO, 1.0, 1.0).unwrap();
        let f = Flight {
            t0: 0.0,
            position: DVec2::ZERO,
            velocity: DVec2::new(2.0, 0.0),
            gravity: DVec2::ZERO,
            radius: 0.1,
        };
        let t = d.time_of_impact(&f, 10.0).time().unwrap();
        assert!((t - 0.45).abs() < 1e-10, "{t}");
    }

    #[test]
    fn bad_parameters_are_refused_by_name() {
        let e = Drum::new(DVec2::ZERO, 0.0, 1.0).unwrap_err();
        assert!(e.to_string().contains("drum axis"), "{e}");
        let e = Drum::new(DVec2::ZERO, 1.0, -1.0).unwrap_err();
        assert!(e.to_string().contains("drum radius"), "{e}");
        let e = Drum::new(DVec2::ZERO, 1.0, 1.0)
            .unwrap()
            .rotating(f64::NAN)
            .unwrap_err();
        assert!(e.to_string().contains("drum angular velocity"), "{e}");
    }
}

//! An axis-aligned box container holding the particles inside it.

use granular_core::{ParameterError, Vector};

use super::flight::{Flight, Impact};
use super::motion::Motion;
use super::plane::Plane;
use super::{Wall, WallContact};

/// The container `[lo, hi]`: particles live inside; each face is an inward-facing plane.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct AxisBox<V: Vector> {
    lo: V,
    hi: V,
    faces: Vec<Plane<V>>,
    motion: Motion<V>,
}

impl<V: Vector> AxisBox<V> {
    /// A fixed box.
    ///
    /// # Errors
    /// Non-finite corners, or `hi ≤ lo` on some axis.
    pub fn new(lo: V, hi: V) -> Result<Self, ParameterError> {
        if !lo.is_finite() || !hi.is_finite() {
            return Err(ParameterError::Inconsistent {
                what: format!("box corners must be finite, got {lo:?} and {hi:?}"),
            });
        }
        if (hi - lo).min_element() <= 0.0 {
            return Err(ParameterError::Inconsistent {
                what: format!("box upper corner {hi:?} must exceed lower corner {lo:?}"),
            });
        }
        let mut faces = Vec::with_capacity(2 * V::DIM);
        for axis in 0..V::DIM {
            faces.push(Plane::new(lo, V::unit(axis))?);
            faces.push(Plane::new(hi, -V::unit(axis))?);
        }
        Ok(Self {
            lo,
            hi,
            faces,
            motion: Motion::Fixed,
        })
    }

    /// With a prescribed motion of the whole box.
    #[must_use]
    pub fn moving(mut self, motion: Motion<V>) -> Self {
        self.motion = motion;
        self.faces = self.faces.into_iter().map(|f| f.moving(motion)).collect();
        self
    }

    /// Lower corner at rest.
    #[must_use]
    pub fn lo(&self) -> V {
        self.lo
    }

    /// Upper corner at rest.
    #[must_use]
    pub fn hi(&self) -> V {
        self.hi
    }

    /// The 2·DIM inward faces, ordered −x, +x, −y, +y(, −z, +z).
    #[must_use]
    pub fn faces(&self) -> &[Plane<V>] {
        &self.faces
    }
}

impl<V: Vector> Wall<V> for AxisBox<V> {
    /// The contact with the nearest face.
    fn contact(&self, centre: V, radius: f64, t: f64) -> WallContact<V> {
        self.faces
            .iter()
            .map(|f| f.contact(centre, radius, t))
            .min_by(|a, b| a.gap.total_cmp(&b.gap))
            .unwrap_or(WallContact {
                gap: f64::INFINITY,
                normal: V::unit(0),
                point: centre,
                wall_velocity: V::ZERO,
            })
    }

    fn time_of_impact(&self, flight: &Flight<V>, horizon: f64) -> Impact {
        let mut best = Impact::NoneBefore(horizon);
        let mut limit = horizon;
        for face in &self.faces {
            match face.time_of_impact(flight, limit) {
                Impact::At(t) => {
                    best = Impact::At(t);
                    limit = t;
                }
                Impact::NoneBefore(t) if t < limit => {
                    best = Impact::NoneBefore(t);
                    limit = t;
                }
                Impact::NoneBefore(_) => {}
            }
        }
        best
    }

    fn motion(&self) -> &Motion<V> {
        &self.motion
    }
}

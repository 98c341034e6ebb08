//! Walls driven by a force: a plane that moves along its normal as a piston of mass M,
//! pushed towards the particles by a constant force and back by their contacts, so that at
//! rest the particles bear the target force (a servo piston at a chosen pressure).

use granular_core::{ParameterError, params};
use granular_scene::wall::{Motion, ParryVector, Plane, SceneWall, Wall, WallKind};

use crate::error::SoftError;
use crate::wall_load::WallLoad;
use crate::walls::Surface;

/// A piston: the target force it pushes the particles with, along its plane's normal, and
/// its mass.
///
/// The plane moves along its normal n by s(t), M s̈ = F − F_p, F_p = −F_w·n the force the
/// particles exert back on it ([`WallLoad`]), integrated by velocity Verlet with the
/// engine's step. At rest the particles bear F: a pressure F/A on a wall of area A. The
/// piston is damped only through the contacts' dashpots.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Servo {
    force: f64,
    mass: f64,
}

impl Servo {
    /// A piston of mass `mass` pushing with `force` ≥ 0.
    ///
    /// # Errors
    /// A negative or non-finite force, or a mass not positive.
    pub fn new(force: f64, mass: f64) -> Result<Self, ParameterError> {
        Ok(Self {
            force: params::non_negative("servo force", force)?,
            mass: params::positive("servo mass", mass)?,
        })
    }

    /// The target force.
    #[must_use]
    pub fn force(&self) -> f64 {
        self.force
    }
}

/// A servo's state in the engine.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct Piston<V> {
    servo: Servo,
    /// The scene wall and its surface.
    wall: usize,
    surface: usize,
    point: V,
    normal: V,
    /// Displacement along the normal, its rate and its acceleration.
    s: f64,
    u: f64,
    a: f64,
}

impl<V: ParryVector> Piston<V> {
    /// The piston of scene wall `wall` (a fixed plane) and its surface index.
    pub(crate) fn new(
        servo: Servo,
        wall: usize,
        walls: &[SceneWall<V>],
        surfaces: &[(Surface<V>, usize)],
    ) -> Result<Self, SoftError> {
        let plane = match walls.get(wall).map(|w| &w.kind) {
            Some(WallKind::Plane(p)) if *p.motion() == Motion::Fixed => *p,
            _ => {
                return Err(ParameterError::Inconsistent {
                    what: format!("servo wall {wall} must be a fixed plane of the scene"),
                }
                .into());
            }
        };
        let surface = surfaces
            .iter()
            .position(|(_, w)| *w == wall)
            .ok_or_else(|| ParameterError::Inconsistent {
                what: format!("servo wall {wall} has no surface"),
            })?;
        Ok(Self {
            servo,
            wall,
            surface,
            point: plane.point(),
            normal: plane.normal(),
            s: 0.0,
            u: 0.0,
            a: 0.0,
        })
    }

    /// Moves the piston over a step `h` ending at `t` (the drift of velocity Verlet) and
    /// places its surface there, moving at the predicted velocity.
    pub(crate) fn drift(&mut self, surfaces: &mut [(Surface<V>, usize)], h: f64, t: f64) {
        self.s += self.u * h + 0.5 * self.a * h * h;
        let u = self.u + self.a * h;
        let velocity = self.normal * u;
        // Anchored so that the plane is at point + n s at time t and moves at u n.
        let anchor = self.point + self.normal * self.s - velocity * t;
        if let Ok(plane) = Plane::new(anchor, self.normal) {
            let motion = Motion::linear(velocity).unwrap_or(Motion::Fixed);
            surfaces[self.surface].0 = Surface::Plane(plane.moving(motion));
        }
    }

    /// The kick of velocity Verlet with the load the particles put on the wall at the end of
    /// the step.
    pub(crate) fn kick(&mut self, loads: &[WallLoad<V>], h: f64) {
        let back = -loads[self.wall].force.dot(self.normal);
        let a = (self.servo.force - back) / self.servo.mass;
        self.u += 0.5 * (self.a + a) * h;
        self.a = a;
    }

    /// Sets the acceleration from the load of the initial state.
    pub(crate) fn start(&mut self, loads: &[WallLoad<V>]) {
        let back = -loads[self.wall].force.dot(self.normal);
        self.a = (self.servo.force - back) / self.servo.mass;
    }

    /// Displacement along the normal since the start.
    pub(crate) fn displacement(&self) -> f64 {
        self.s
    }

    /// The scene wall.
    pub(crate) fn wall(&self) -> usize {
        self.wall
    }
}

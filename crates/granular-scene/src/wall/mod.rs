//! Walls: boundaries a particle can touch.
//!
//! Every wall answers two questions: a **contact query** (gap, normal and contact point for a
//! sphere of radius a, used by soft-potential and contact-dynamics engines) and a
//! **time-of-impact query** for a sphere in free flight (used by the event-driven engine).
//! Analytic [`Plane`]s and [`AxisBox`] containers are exact, also under uniform gravity; any
//! parry shape becomes a wall through [`ParryWall`]; a [`Drum`] holds particles inside a
//! circle or cylinder and may turn about its axis. Every wall may translate ([`Motion`]).

mod axis_box;
mod drum;
mod flight;
mod motion;
mod parry_wall;
mod plane;

pub use axis_box::AxisBox;
pub use drum::Drum;
pub use flight::{Flight, GAP_TOLERANCE, Impact, conservative_advancement, first_downward_root};
pub use motion::Motion;
pub use parry_wall::{ParryVector, ParryWall};
pub use plane::Plane;

use granular_core::Vector;

use crate::particles::MaterialId;

/// A particle's contact with a wall.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct WallContact<V: Vector> {
    /// Surface gap: distance from the sphere's surface to the wall, negative when they
    /// overlap.
    pub gap: f64,
    /// Unit normal at the contact, from the wall towards the particle centre.
    pub normal: V,
    /// Contact point on the wall surface.
    pub point: V,
    /// Velocity of the wall at the contact point.
    pub wall_velocity: V,
}

/// A boundary a particle can touch.
pub trait Wall<V: Vector> {
    /// Contact of a sphere of `radius` centred at `centre` at time `t`.
    #[must_use]
    fn contact(&self, centre: V, radius: f64, t: f64) -> WallContact<V>;

    /// First time in `[flight.t0, horizon]` at which the flying sphere touches the wall while
    /// approaching it.
    #[must_use]
    fn time_of_impact(&self, flight: &Flight<V>, horizon: f64) -> Impact;

    /// The wall's prescribed motion.
    #[must_use]
    fn motion(&self) -> &Motion<V>;
}

/// Any wall a scene can hold, with its material. Matching on the kind lets engines use the
/// analytic form of planes and boxes where it pays.
#[derive(Debug, Clone)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub enum WallKind<V: ParryVector> {
    /// A half-space.
    Plane(Plane<V>),
    /// An axis-aligned box that holds the particles inside it.
    Box(AxisBox<V>),
    /// A parry shape.
    Shape(ParryWall<V>),
    /// The inside of a circle or cylinder, possibly turning about its axis.
    Drum(Drum<V>),
}

/// A wall of a scene: its geometry and its material.
#[derive(Debug, Clone)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct SceneWall<V: ParryVector> {
    /// Geometry and motion.
    pub kind: WallKind<V>,
    /// Material (index into the scene's material table); 0 unless named.
    pub material: MaterialId,
    /// Whether the wall is rigid (E → ∞): true unless a material is named. Engines that
    /// build contact laws from materials then give a particle's contact with it the
    /// properties of [`Material::against_rigid`](crate::Material::against_rigid) instead of
    /// those of the pair with `material`.
    pub rigid: bool,
}

impl<V: ParryVector> SceneWall<V> {
    /// A rigid wall (E → ∞), of material 0 for engines that do not model rigidity.
    #[must_use]
    pub fn new(kind: impl Into<WallKind<V>>) -> Self {
        Self {
            kind: kind.into(),
            material: 0,
            rigid: true,
        }
    }

    /// Made of this material of the scene (no longer rigid).
    #[must_use]
    pub fn material(mut self, material: MaterialId) -> Self {
        self.material = material;
        self.rigid = false;
        self
    }
}

impl<V: ParryVector> SceneWall<V> {
    /// Whether the wall turns (a [`Drum`] with Ω ≠ 0): its surface velocity then varies from
    /// point to point, Ω × (p − c) plus the translation. Engines that model only
    /// translating walls refuse such a wall.
    #[must_use]
    pub fn is_rotating(&self) -> bool {
        matches!(&self.kind, WallKind::Drum(d) if d.omega() != 0.0)
    }
}

impl<V: ParryVector> From<Plane<V>> for WallKind<V> {
    fn from(w: Plane<V>) -> Self {
        Self::Plane(w)
    }
}
impl<V: ParryVector> From<AxisBox<V>> for WallKind<V> {
    fn from(w: AxisBox<V>) -> Self {
        Self::Box(w)
    }
}
impl<V: ParryVector> From<ParryWall<V>> for WallKind<V> {
    fn from(w: ParryWall<V>) -> Self {
        Self::Shape(w)
    }
}
impl<V: ParryVector> From<Drum<V>> for WallKind<V> {
    fn from(w: Drum<V>) -> Self {
        Self::Drum(w)
    }
}

impl<V: ParryVector> Wall<V> for SceneWall<V> {
    #[inline]
    fn contact(&self, centre: V, radius: f64, t: f64) -> WallContact<V> {
        match &self.kind {
            WallKind::Plane(w) => w.contact(centre, radius, t),
            WallKind::Box(w) => w.contact(centre, radius, t),
            WallKind::Shape(w) => w.contact(centre, radius, t),
            WallKind::Drum(w) => w.contact(centre, radius, t),
        }
    }

    #[inline]
    fn time_of_impact(&self, flight: &Flight<V>, horizon: f64) -> Impact {
        match &self.kind {
            WallKind::Plane(w) => w.time_of_impact(flight, horizon),
            WallKind::Box(w) => w.time_of_impact(flight, horizon),
            WallKind::Shape(w) => w.time_of_impact(flight, horizon),
            WallKind::Drum(w) => w.time_of_impact(flight, horizon),
        }
    }

    #[inline]
    fn motion(&self) -> &Motion<V> {
        match &self.kind {
            WallKind::Plane(w) => w.motion(),
            WallKind::Box(w) => w.motion(),
            WallKind::Shape(w) => w.motion(),
            WallKind::Drum(w) => w.motion(),
        }
    }
}

//! The load the particles put on each wall: force and torque, for the pressure on a piston
//! or a floor and the torque that drives a drum.

use granular_core::Vector;

/// Force and torque the particles exert on one scene wall (a box: on all its faces).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct WallLoad<V: Vector> {
    /// Σ of the contact forces on the wall (the opposite of those on the particles).
    pub force: V,
    /// Their torque about the origin of coordinates, Σ p × f over the contact points p on
    /// the wall surface, plus the rolling-resistance torques on the wall. About another
    /// point c it is `torque − c × force`.
    pub torque: V::Angular,
    /// Particle contacts with the wall.
    pub contacts: usize,
}

impl<V: Vector> Default for WallLoad<V> {
    fn default() -> Self {
        Self {
            force: V::ZERO,
            torque: V::Angular::default(),
            contacts: 0,
        }
    }
}

//! Kinematics computed from first principles, independently of the crate under test:
//! material velocities at the contact point, kinetic energy, momenta.

#![allow(dead_code)]

use granular_collision::Body;
use granular_core::glam::{DVec2, DVec3};
use granular_core::{Angular, Spin, Spinning, Vector};

/// Builds an angular quantity from three components (2D keeps the z-component).
pub trait FromComponents: Angular {
    fn from3(c: [f64; 3]) -> Self;
}

impl FromComponents for f64 {
    fn from3(c: [f64; 3]) -> Self {
        c[2]
    }
}

impl FromComponents for DVec3 {
    fn from3(c: [f64; 3]) -> Self {
        DVec3::from_array(c)
    }
}

/// Dimensions the generic tests run in.
pub trait Dim: Vector<Angular: FromComponents> {}
impl Dim for DVec2 {}
impl Dim for DVec3 {}

pub fn vec<V: Vector>(c: [f64; 3]) -> V {
    V::from_fn(|k| c[k])
}

/// Velocity of the material of each body at the contact point, i at −a_i n from its centre,
/// j at +a_j n: their difference is g.
pub fn contact_point_velocity<V: Vector, S: Spin>(i: &Body<V, S>, j: &Body<V, S>, n: V) -> V {
    let omega_i = S::omega::<V>(i.omega);
    let omega_j = S::omega::<V>(j.omega);
    let at_i = i.velocity + V::spin_velocity(omega_i, n * -i.radius);
    let at_j = j.velocity + V::spin_velocity(omega_j, n * j.radius);
    at_i - at_j
}

/// ½ m v² + ½ I ω² of a body of finite mass.
pub fn kinetic_energy<V: Vector, S: Spin>(b: &Body<V, S>) -> f64 {
    let translation = 0.5 * b.velocity.length_squared() / b.inv_mass;
    let k = S::inv_inertia(b.inv_inertia);
    let rotation = if k > 0.0 {
        0.5 * S::omega::<V>(b.omega).length_squared() / k
    } else {
        0.0
    };
    translation + rotation
}

/// Linear momentum m v of a body of finite mass.
pub fn momentum<V: Vector, S: Spin>(b: &Body<V, S>) -> V {
    b.velocity / b.inv_mass
}

/// Angular momentum I ω + m (r − c) × v about the contact point c, for a body whose centre
/// lies at `offset` = r − c from it (a_i n for i, −a_j n for j).
pub fn angular_momentum_about<V: Vector>(b: &Body<V, Spinning>, offset: V) -> V::Angular {
    b.omega * (1.0 / b.inv_inertia) + offset.cross(b.velocity) * (1.0 / b.inv_mass)
}

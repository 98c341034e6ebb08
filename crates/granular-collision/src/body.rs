//! A body as a collision law sees it: inverse mass, radius, inverse moment of inertia and
//! the velocities just before (or after) the impact.

use granular_core::params::positive;
use granular_core::{Angular, InertiaFactor, Spin, Spinless, Spinning, UnitVector, Vector};

use crate::error::CollisionError;

/// One partner of a binary collision.
///
/// Inverse quantities let a wall be an ordinary partner: `inv_mass = 0` and
/// `inv_inertia = 0` make a body immovable and unspinnable. The fields are public so that an
/// engine can fill them from its particle arrays without a check per collision; they must
/// then satisfy what the constructors guarantee (finite, not negative), and
/// [`CollisionLaw::collide`](crate::CollisionLaw::collide) rejects a body that does not.
///
/// With [`Spinless`] the angular fields are `()` and cost nothing; with [`Spinning`] they are
/// `V::Angular` (a scalar in 2D, a vector in 3D) and `f64`.
///
/// ```
/// use granular_collision::Body;
/// use granular_core::{InertiaFactor, Spinning, glam::DVec3};
///
/// // A solid steel ball, 1 cm radius, 32.9 g, rolling along x on a plane with normal z.
/// let v = DVec3::new(0.5, 0.0, 0.0);
/// let ball = Body::spinning(0.0329, 0.01, InertiaFactor::SOLID_SPHERE, v, DVec3::new(0.0, 50.0, 0.0))?;
/// let q = 2.0 / 5.0;
/// assert!((ball.inv_inertia - 1.0 / (q * 0.0329 * 0.01 * 0.01)).abs() < 1e-9 * ball.inv_inertia);
/// let floor: Body<DVec3, Spinning> = Body::wall(DVec3::ZERO);
/// assert!(floor.inv_mass == 0.0 && floor.inv_inertia == 0.0);
/// # Ok::<(), granular_collision::CollisionError>(())
/// ```
#[derive(Debug, Clone, Copy)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct Body<V: Vector, S: Spin> {
    /// 1/m; 0 for a wall or any body of infinite mass.
    pub inv_mass: f64,
    /// Radius a: the distance from the centre to the contact point along the normal (0 for a
    /// wall, whose `velocity` is then the wall's velocity at the contact point).
    pub radius: f64,
    /// 1/I = 1/(q m a²); 0 for a body that cannot be spun up. `()` without spin.
    pub inv_inertia: S::InvInertia,
    /// Velocity of the centre of mass.
    pub velocity: V,
    /// Angular velocity (scalar z-component in 2D). `()` without spin.
    pub omega: S::Omega<V>,
}

// By hand: a derive would demand `S: PartialEq` of the marker, not of its stored types.
impl<V: Vector, S: Spin> PartialEq for Body<V, S> {
    fn eq(&self, other: &Self) -> bool {
        self.inv_mass.to_bits() == other.inv_mass.to_bits()
            && self.radius.to_bits() == other.radius.to_bits()
            && self.inv_inertia == other.inv_inertia
            && self.velocity == other.velocity
            && self.omega == other.omega
    }
}

impl<V: Vector> Body<V, Spinless> {
    /// A body without angular state of mass `mass` and radius `radius`.
    ///
    /// # Errors
    /// A [`CollisionError::Parameter`] naming a mass or radius that is not finite and
    /// positive, or a velocity that is not finite.
    pub fn spinless(mass: f64, radius: f64, velocity: V) -> Result<Self, CollisionError> {
        Ok(Self {
            inv_mass: 1.0 / positive("mass", mass)?,
            radius: positive("radius", radius)?,
            inv_inertia: (),
            velocity: finite_velocity(velocity)?,
            omega: (),
        })
    }
}

impl<V: Vector> Body<V, Spinning> {
    /// A spinning body of mass `mass`, radius `radius` and inertia factor `q = I/(m a²)`
    /// (1/2 for a solid disk, 2/5 for a solid sphere, 2/3 for a thin shell).
    ///
    /// # Errors
    /// A [`CollisionError::Parameter`] naming a mass or radius that is not finite and
    /// positive, or a velocity or spin that is not finite.
    pub fn spinning(
        mass: f64,
        radius: f64,
        inertia: InertiaFactor,
        velocity: V,
        omega: V::Angular,
    ) -> Result<Self, CollisionError> {
        if !omega.is_finite() {
            return Err(granular_core::ParameterError::NotFinite {
                name: "angular velocity",
                value: omega.length(),
            }
            .into());
        }
        Ok(Self {
            inv_mass: 1.0 / positive("mass", mass)?,
            radius: positive("radius", radius)?,
            inv_inertia: inverse_inertia(mass, radius, inertia)?,
            velocity: finite_velocity(velocity)?,
            omega,
        })
    }
}

impl<V: Vector, S: Spin> Body<V, S> {
    /// An immovable, unspinnable partner (a wall, a fixed obstacle): inverse mass and inertia
    /// 0, radius 0, moving with `velocity` at the contact point (zero for a fixed wall).
    #[must_use]
    pub fn wall(velocity: V) -> Self {
        Self {
            inv_mass: 0.0,
            radius: 0.0,
            inv_inertia: S::store_inv_inertia(0.0),
            velocity,
            omega: S::store_omega::<V>(V::Angular::ZERO),
        }
    }

    /// The angular velocity (zero without spin).
    #[inline]
    #[must_use]
    pub fn angular_velocity(&self) -> V::Angular {
        S::omega::<V>(self.omega)
    }

    /// Velocity of this body's material at the point `offset` from its centre: v + ω × r.
    #[inline]
    #[must_use]
    pub fn point_velocity(&self, offset: V) -> V {
        self.velocity + V::spin_velocity(self.angular_velocity(), offset)
    }
}

/// Contact-point velocity g = v_i − v_j − (a_i ω_i + a_j ω_j) × n of body `i` relative to
/// body `j`, for the normal `n` pointing from j to i.
///
/// The contact point lies at −a_i n from the centre of i and at +a_j n from the centre of j,
/// so i's material there moves with v_i + ω_i × (−a_i n) and j's with v_j + ω_j × (a_j n).
/// The pair approaches when g·n < 0.
#[inline]
#[must_use]
pub fn contact_velocity<V: Vector, S: Spin>(
    i: &Body<V, S>,
    j: &Body<V, S>,
    normal: UnitVector<V>,
) -> V {
    let n = normal.get();
    let relative = i.velocity - j.velocity;
    if S::ROTATES {
        let lever = i.angular_velocity() * i.radius + j.angular_velocity() * j.radius;
        relative - V::spin_velocity(lever, n)
    } else {
        relative
    }
}

/// Inverse moment of inertia 1/I = 1/(q m a²) of a body of mass `mass`, radius `radius` and
/// inertia factor `q`.
///
/// # Errors
/// A [`CollisionError::Parameter`] naming a mass or radius that is not finite and positive,
/// or if 1/(q m a²) overflows.
pub fn inverse_inertia(
    mass: f64,
    radius: f64,
    inertia: InertiaFactor,
) -> Result<f64, CollisionError> {
    let mass = positive("mass", mass)?;
    let radius = positive("radius", radius)?;
    let inv = 1.0 / (inertia.get() * mass * radius * radius);
    if inv.is_finite() {
        Ok(inv)
    } else {
        Err(granular_core::ParameterError::NotFinite {
            name: "inverse moment of inertia",
            value: inv,
        }
        .into())
    }
}

fn finite_velocity<V: Vector>(velocity: V) -> Result<V, CollisionError> {
    if velocity.is_finite() {
        Ok(velocity)
    } else {
        Err(granular_core::ParameterError::NotFinite {
            name: "velocity",
            value: velocity.length(),
        }
        .into())
    }
}

//! Contact force laws: a normal law of overlap and overlap rate, optionally combined with a
//! tangential law that carries its own history.
//!
//! - [`LinearSpringDashpot`]: F = −k x − γ ẋ, with a tensile tail or clipped at zero;
//! - [`Hertz`]: F = A ξ^{3/2}, A = (4/3) E* √R*;
//! - [`HertzKuwabaraKono`]: F = A ξ^{3/2} + B √ξ ξ̇ (clipped at zero);
//! - [`DampedHertz`]: Hertz with the dashpot of Tsuji et al. that gives a chosen restitution;
//! - [`ConstantPull`]: any law plus the constant DMT adhesion 2π w R* while in contact;
//! - [`Jkr`]: the JKR force of adhesive elastic spheres, with the neck that holds them to a
//!   negative overlap and pulls off at (3/2) π w R*;
//! - [`Frictional`]: any normal law plus the [`CundallStrack`] tangential spring with a
//!   Coulomb cap (μ_s sticking, μ_d sliding);
//! - [`RollingResistance`]: any law of spinning bodies plus a rolling-resistance torque
//!   (the constant directional torque, "type A" of Ai et al. 2011);
//! - constructors from a pair's material properties ([`PairMaterial`](granular_scene::PairMaterial)):
//!   [`Frictional::hertz_mindlin`], [`Frictional::kuwabara_kono_mindlin`],
//!   [`CundallStrack::mindlin`], [`HertzKuwabaraKono::from_pair`], [`DampedHertz::from_pair`].
//!
//! Normal laws are history-free (`History = ()`): a frictionless scene stores nothing per
//! contact. Only [`Frictional`] stores a [`TangentialHistory`], and it needs rotating
//! particles ([`Spinning`](granular_core::Spinning)), so the compiler rejects a frictional
//! law on a spinless scene.

mod cohesion;
mod damped_hertz;
mod hertz;
mod jkr;
mod linear;
mod materials;
mod rolling;
mod tangential;

pub use cohesion::ConstantPull;
pub use damped_hertz::DampedHertz;
pub use hertz::{
    HERTZ_TIME_FACTOR, Hertz, HertzKuwabaraKono, viscoelastic_restitution,
    viscoelastic_restitution_series,
};
pub use jkr::{Jkr, NeckHistory};
pub use linear::{LinearSpringDashpot, LinearVariant, clipped_restitution_and_time};
pub use rolling::RollingResistance;
pub use tangential::{CundallStrack, Frictional, TangentialHistory, TangentialStiffness};

use granular_core::{ParameterError, Spin, Vector, params};

/// A restitution coefficient in (0, 1].
pub(crate) fn restitution(e: f64) -> Result<f64, ParameterError> {
    let e = params::in_range("restitution e", e, 0.0, 1.0, "(0, 1]")?;
    if e > 0.0 {
        Ok(e)
    } else {
        Err(ParameterError::OutOfRange {
            name: "restitution e",
            value: e,
            range: "(0, 1]",
        })
    }
}

/// What a law needs to know about the two bodies in contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairProperties {
    /// Effective mass m* = m₁m₂/(m₁+m₂) (m₁ against a wall).
    pub effective_mass: f64,
    /// Effective radius R* = R₁R₂/(R₁+R₂) (R₁ against a flat wall).
    pub effective_radius: f64,
}

impl PairProperties {
    /// Two particles of masses `m1`, `m2` and radii `r1`, `r2`.
    #[inline]
    #[must_use]
    pub fn new(m1: f64, r1: f64, m2: f64, r2: f64) -> Self {
        Self {
            effective_mass: m1 * m2 / (m1 + m2),
            effective_radius: r1 * r2 / (r1 + r2),
        }
    }

    /// A particle of mass `m` and radius `r` against a flat wall.
    #[inline]
    #[must_use]
    pub fn wall(m: f64, r: f64) -> Self {
        Self {
            effective_mass: m,
            effective_radius: r,
        }
    }
}

/// The springs and dashpots of a contact at one overlap, for the time-step check: the
/// derivatives of the force with respect to the overlap and its rate, and the same for the
/// tangential force with respect to the slip and its rate.
///
/// Rolling resistance of constant torque (type A) has no spring and adds nothing here.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Stiffness {
    /// Normal stiffness k_n = ∂F_n/∂ξ.
    pub normal: f64,
    /// Normal dashpot γ_n = ∂F_n/∂ξ̇.
    pub normal_damping: f64,
    /// Tangential stiffness k_t (zero without a tangential spring).
    pub tangential: f64,
    /// Tangential dashpot γ_t.
    pub tangential_damping: f64,
}

impl Stiffness {
    /// A normal spring k_n and dashpot γ_n, no tangential part.
    #[must_use]
    pub fn normal(stiffness: f64, damping: f64) -> Self {
        Self {
            normal: stiffness,
            normal_damping: damping,
            ..Self::default()
        }
    }
}

/// A normal force law: a function of overlap ξ ≥ 0 and overlap rate ξ̇ (positive while the
/// bodies approach).
pub trait NormalLaw: Copy + core::fmt::Debug + Send + Sync + 'static {
    /// Normal force on each body, positive when repulsive.
    #[must_use]
    fn normal_force(&self, overlap: f64, rate: f64, pair: &PairProperties) -> f64;

    /// Elastic energy stored at overlap ξ (the potential of the conservative part).
    #[must_use]
    fn elastic_energy(&self, overlap: f64, pair: &PairProperties) -> f64;

    /// Duration of a head-on collision at impact speed `speed` (`None` if it has none, e.g.
    /// a Hertz contact at zero speed).
    #[must_use]
    fn contact_time(&self, pair: &PairProperties, speed: f64) -> Option<f64>;

    /// The normal spring and dashpot at overlap ξ ≥ 0 (∂F/∂ξ and ∂F/∂ξ̇), for the time-step
    /// check. Required: a law that left it out would escape the check.
    #[must_use]
    fn stiffness(&self, overlap: f64, pair: &PairProperties) -> Stiffness;
}

/// The kinematics of one contact, as the engine measures it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics<V: Vector> {
    /// Unit normal, from the second body towards the first.
    pub normal: V,
    /// Overlap ξ > 0.
    pub overlap: f64,
    /// Overlap rate ξ̇ (positive while approaching).
    pub rate: f64,
    /// Tangential velocity of the first body's contact point relative to the second's (zero
    /// unless the law is [`ContactForce::TANGENTIAL`]).
    pub tangential_velocity: V,
    /// Relative angular velocity ω₁ − ω₂ (a wall does not spin; zero unless the law is
    /// [`ContactForce::ROLLING`]).
    pub relative_spin: V::Angular,
    /// Masses and radii.
    pub pair: PairProperties,
}

/// The force of a contact on its first body (the second receives the opposite).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Response<V: Vector> {
    /// Normal force, positive when repulsive (along [`Kinematics::normal`]).
    pub normal: f64,
    /// Tangential force on the first body.
    pub tangential: V,
    /// Rolling-resistance torque on the first body (the second receives the opposite; zero
    /// unless the law is [`ContactForce::ROLLING`]).
    pub rolling_torque: V::Angular,
}

/// A contact force law that the soft engine evaluates for every touching pair.
///
/// `S` is the spin model of the scene: history-free normal laws work for any `S`; laws with
/// tangential forces are only implemented for [`Spinning`](granular_core::Spinning).
pub trait ContactForce<V: Vector, S: Spin>: Clone + core::fmt::Debug + Send + Sync {
    /// State kept per contact between steps: `()` for history-free laws.
    type History: Copy + Default + PartialEq + core::fmt::Debug + Send + Sync + 'static;
    /// Whether the law has a tangential force (the engine then measures the tangential
    /// velocity and applies torques).
    const TANGENTIAL: bool;
    /// Whether the law resists rolling (the engine then measures the relative spin and
    /// applies [`Response::rolling_torque`]). Off unless a law says otherwise.
    const ROLLING: bool = false;
    /// Whether the law acts at negative overlap through a neck ([`neck`](Self::neck)), as
    /// adhesion of JKR type does. Off unless a law says otherwise; the pair pass then
    /// measures contact against the sum of the radii alone.
    const NECK: bool = false;

    /// The force on the first body; updates the contact's history over the step `dt`.
    fn force(&self, contact: &Kinematics<V>, history: &mut Self::History, dt: f64) -> Response<V>;

    /// Elastic energy stored in the contact (normal and tangential springs).
    #[must_use]
    fn elastic_energy(&self, overlap: f64, pair: &PairProperties, history: &Self::History) -> f64;

    /// Duration of a head-on collision at `speed`.
    #[must_use]
    fn contact_time(&self, pair: &PairProperties, speed: f64) -> Option<f64>;

    /// Every spring and dashpot of the contact at overlap ξ ≥ 0, for the time-step check the
    /// engine runs at each list rebuild. Required, with no default: a law that forgot its
    /// tangential spring would be integrated with a step too large for it, silently.
    #[must_use]
    fn stiffness(&self, overlap: f64, pair: &PairProperties) -> Stiffness;

    /// The largest gap (negative overlap) at which a contact of `pair` still carries force,
    /// for laws with [`NECK`](Self::NECK); the engine widens its neighbour lists by the
    /// largest over its pairs and hands the law every pair within it. The law keeps in its
    /// history whether the pair is joined. Zero by default.
    #[must_use]
    fn neck(&self, pair: &PairProperties) -> f64 {
        let _ = pair;
        0.0
    }

    /// The history as seen with the two bodies in the other order. The engine renumbers its
    /// particles in space now and then, and a pair's first body may become its second.
    /// Scalar or symmetric histories stay as they are; a history that holds a vector acting
    /// on the first body must be negated; a wrapper forwards to the law it wraps. There is
    /// deliberately no default: a wrapper that forgot to forward would corrupt the
    /// tangential springs silently at the first renumbering.
    #[must_use]
    fn swap_bodies(history: Self::History) -> Self::History;
}

impl<V: Vector, S: Spin, N: NormalLaw> ContactForce<V, S> for N {
    type History = ();
    const TANGENTIAL: bool = false;

    #[inline(always)]
    fn force(&self, c: &Kinematics<V>, (): &mut (), _dt: f64) -> Response<V> {
        Response {
            normal: self.normal_force(c.overlap, c.rate, &c.pair),
            tangential: V::ZERO,
            rolling_torque: V::Angular::default(),
        }
    }

    #[inline]
    fn elastic_energy(&self, overlap: f64, pair: &PairProperties, (): &()) -> f64 {
        NormalLaw::elastic_energy(self, overlap, pair)
    }

    #[inline]
    fn contact_time(&self, pair: &PairProperties, speed: f64) -> Option<f64> {
        NormalLaw::contact_time(self, pair, speed)
    }

    fn stiffness(&self, overlap: f64, pair: &PairProperties) -> Stiffness {
        NormalLaw::stiffness(self, overlap, pair)
    }

    #[inline]
    fn swap_bodies((): ()) {}
}

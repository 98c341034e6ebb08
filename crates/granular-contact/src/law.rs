//! The contact law: a Newton impact law in the normal direction, with or without Coulomb
//! friction.

use core::fmt::Debug;

use granular_collision::NormalRestitution;
use granular_core::{Friction, Restitution, Spin, Spinning};
use granular_scene::{MaterialId, PairTable};

use crate::error::ContactError;
use crate::graph::CoulombCone;

/// The materials of the two sides of a contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct MaterialPair {
    /// The particle's material.
    pub particle: MaterialId,
    /// The partner's material.
    pub partner: MaterialId,
    /// Whether the partner is a wall (particle–wall tables are not symmetric).
    pub wall: bool,
}

/// The law every contact of a scene obeys: the Newton impact law
/// 0 ≤ U_{k+1} + e U_k ⊥ P_n ≥ 0 with restitution e, and Coulomb's cone of coefficient μ,
/// both possibly depending on the materials that touch.
///
/// Implemented by [`Frictionless`] for any spin model and by [`NewtonCoulomb`] and
/// [`PairwiseNewtonCoulomb`] for [`Spinning`] scenes only: friction spins the bodies, so a
/// frictional law on a [`Spinless`](granular_core::Spinless) scene does not compile.
pub trait ContactLaw<S: Spin>: Clone + Debug + Send + Sync + 'static {
    /// Whether the law has friction; without it the tangential problem is never computed.
    const FRICTION: bool;

    /// Coefficient of normal restitution of `pair` at approach speed `approach_speed` ≥ 0.
    #[must_use]
    fn restitution(&self, pair: MaterialPair, approach_speed: f64) -> f64;

    /// The Coulomb cone of `pair` (the normal half-line for [`Frictionless`]).
    #[must_use]
    fn cone(&self, pair: MaterialPair) -> CoulombCone;

    /// Whether some contacts may pull ([`Cohesive`]); without it no contact does, at no cost.
    const COHESIVE: bool = false;

    /// Whether contacts resist rolling ([`Rolling`]); without it no rolling moment is
    /// computed.
    const ROLLING: bool = false;

    /// The rolling-resistance coefficient μ_r of `pair`: the rolling moment is bounded by
    /// μ_r a* r_n, a* the contact's reduced radius.
    #[must_use]
    fn rolling(&self, pair: MaterialPair) -> f64 {
        let _ = pair;
        0.0
    }

    /// The largest tensile force a contact of `pair` holds, and the gap below which it
    /// holds it (zero force: no cohesion).
    #[must_use]
    fn cohesion(&self, pair: MaterialPair) -> Cohesion {
        let _ = pair;
        Cohesion::NONE
    }
}

/// A constant tensile threshold: contacts closer than `distance` hold together with any
/// tension up to `force` (as LMGC90's IQS_MAC law), and open once more is needed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cohesion {
    /// Largest tensile force (≥ 0).
    pub force: f64,
    /// Gap below which a contact is cohesive (≥ 0).
    pub distance: f64,
}

impl Cohesion {
    /// No cohesion.
    pub const NONE: Self = Self {
        force: 0.0,
        distance: 0.0,
    };
}

/// Any law with a constant tensile threshold on every contact: the normal impulse may be
/// as low as −`force` × h on a contact whose gap is below `distance`, and Coulomb's cone
/// applies to the impulse shifted by that hold (docs/theory.md).
///
/// ```
/// use granular_contact::{Cohesive, NewtonCoulomb};
/// let law = Cohesive::new(NewtonCoulomb::constant(0.0, 0.5)?, 10.0, 1e-3)?;
/// assert!(Cohesive::new(NewtonCoulomb::constant(0.0, 0.5)?, -1.0, 1e-3).is_err());
/// # Ok::<(), granular_contact::ContactError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Cohesive<L> {
    law: L,
    cohesion: Cohesion,
}

impl<L> Cohesive<L> {
    /// `law` with contacts closer than `distance` holding up to the tensile `force`.
    ///
    /// # Errors
    /// A negative or non-finite force or distance.
    pub fn new(law: L, force: f64, distance: f64) -> Result<Self, ContactError> {
        let force = granular_core::params::non_negative("cohesive force", force)?;
        let distance = granular_core::params::non_negative("cohesion distance", distance)?;
        Ok(Self {
            law,
            cohesion: Cohesion { force, distance },
        })
    }
}

impl<S: Spin, L: ContactLaw<S>> ContactLaw<S> for Cohesive<L> {
    const FRICTION: bool = L::FRICTION;
    const COHESIVE: bool = true;

    #[inline]
    fn restitution(&self, pair: MaterialPair, approach_speed: f64) -> f64 {
        self.law.restitution(pair, approach_speed)
    }

    #[inline]
    fn cone(&self, pair: MaterialPair) -> CoulombCone {
        self.law.cone(pair)
    }

    #[inline]
    fn cohesion(&self, _: MaterialPair) -> Cohesion {
        self.cohesion
    }
}

/// Frictionless contacts: Signorini and the Newton impact law only.
///
/// ```
/// use granular_contact::Frictionless;
/// assert!(Frictionless::constant(0.5).is_ok());
/// assert!(Frictionless::constant(1.5).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frictionless<R = Restitution> {
    restitution: R,
}

impl<R: NormalRestitution> Frictionless<R> {
    /// With this restitution law (constant, viscoelastic, thresholded, … from
    /// granular-collision).
    #[must_use]
    pub fn new(restitution: R) -> Self {
        Self { restitution }
    }
}

impl Frictionless<Restitution> {
    /// With a constant restitution `e`.
    ///
    /// # Errors
    /// `e` outside [0, 1] or not finite.
    pub fn constant(e: f64) -> Result<Self, ContactError> {
        Ok(Self::new(Restitution::new(e)?))
    }
}

impl<S: Spin, R: NormalRestitution> ContactLaw<S> for Frictionless<R> {
    const FRICTION: bool = false;

    #[inline]
    fn restitution(&self, _: MaterialPair, approach_speed: f64) -> f64 {
        self.restitution.at(approach_speed)
    }

    #[inline]
    fn cone(&self, _: MaterialPair) -> CoulombCone {
        CoulombCone::FRICTIONLESS
    }
}

/// Contacts with Coulomb friction of coefficient μ, on spinning disks or spheres.
///
/// ```
/// use granular_contact::NewtonCoulomb;
/// assert!(NewtonCoulomb::constant(0.0, 0.5).is_ok());
/// assert!(NewtonCoulomb::constant(0.0, -0.5).unwrap_err().to_string().contains("-0.5"));
/// ```
///
/// Friction on a spinless scene is rejected by the compiler:
///
/// ```compile_fail
/// use granular_contact::{ContactDynamics, NewtonCoulomb, Settings};
/// use granular_core::glam::DVec2;
/// use granular_scene::{ParticleInit, Scene};
/// let scene = Scene::<DVec2>::builder().particle(ParticleInit::new(DVec2::ZERO, 1.0)).build().unwrap();
/// let law = NewtonCoulomb::constant(0.0, 0.5).unwrap();
/// let engine = ContactDynamics::builder(scene, law, Settings::new(1e-3)).build();
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonCoulomb<R = Restitution> {
    restitution: R,
    friction: Friction,
}

impl<R: NormalRestitution> NewtonCoulomb<R> {
    /// With this restitution law and friction coefficient.
    #[must_use]
    pub fn new(restitution: R, friction: Friction) -> Self {
        Self {
            restitution,
            friction,
        }
    }
}

impl NewtonCoulomb<Restitution> {
    /// With a constant restitution `e` and friction coefficient `mu`.
    ///
    /// # Errors
    /// `e` outside [0, 1], `mu` negative, or either not finite.
    pub fn constant(e: f64, mu: f64) -> Result<Self, ContactError> {
        Ok(Self::new(Restitution::new(e)?, Friction::new(mu)?))
    }
}

impl<R: NormalRestitution> ContactLaw<Spinning> for NewtonCoulomb<R> {
    const FRICTION: bool = true;

    #[inline]
    fn restitution(&self, _: MaterialPair, approach_speed: f64) -> f64 {
        self.restitution.at(approach_speed)
    }

    #[inline]
    fn cone(&self, _: MaterialPair) -> CoulombCone {
        CoulombCone::new(self.friction)
    }
}

/// Restitution and friction per material pair, from the scene's materials, through
/// granular-scene's [`PairTable`]: a pair of particles, or a particle and a wall (walls
/// carry a material too), takes [`Material::pair`](granular_scene::Material::pair) of the two
/// materials (geometric means of the restitutions and frictions). The cone's coefficient is the pair's dynamic friction: a Coulomb graph has one coefficient,
/// and the dynamic one is what a sliding contact feels. Any pair can be overridden.
///
/// ```
/// use granular_contact::PairwiseNewtonCoulomb;
/// use granular_scene::Material;
/// let ice = Material::new(900.0, 9e9, 0.33, 0.5)?.with_friction(0.1, 0.05)?;
/// let rubber = Material::new(1100.0, 0.05e9, 0.49, 0.6)?.with_friction(1.0, 0.8)?;
/// let law = PairwiseNewtonCoulomb::from_materials(&[ice, rubber])?;
/// assert!((law.particles().get(0, 1).1.mu() - (0.05f64 * 0.8).sqrt()).abs() < 1e-15);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct PairwiseNewtonCoulomb {
    particles: PairTable<(f64, CoulombCone)>,
    walls: PairTable<(f64, CoulombCone)>,
}

impl PairwiseNewtonCoulomb {
    /// From the materials of a scene ([`Scene::materials`](granular_scene::Scene::materials)).
    ///
    /// # Errors
    /// A mixed restitution or friction that is not a valid coefficient.
    pub fn from_materials(materials: &[granular_scene::Material]) -> Result<Self, ContactError> {
        let law = |e: f64, mu: f64| -> Result<(f64, CoulombCone), ContactError> {
            Ok((
                Restitution::new(e)?.get(),
                CoulombCone::new(Friction::new(mu)?),
            ))
        };
        let particles = PairTable::particle_pairs(materials, |a, b| {
            let p = a.pair(b);
            law(p.restitution, p.friction_dynamic)
        })?;
        let walls = PairTable::wall_pairs(materials, |p, w| {
            let m = p.pair(w);
            law(m.restitution, m.friction_dynamic)
        })?;
        Ok(Self { particles, walls })
    }

    /// Restitution and cone per pair of particle materials (symmetric).
    #[must_use]
    pub fn particles(&self) -> &PairTable<(f64, CoulombCone)> {
        &self.particles
    }

    /// Restitution and cone per (particle material, wall material).
    #[must_use]
    pub fn walls(&self) -> &PairTable<(f64, CoulombCone)> {
        &self.walls
    }

    /// Overrides the law of particles of materials `a` and `b` (a measured pair value).
    ///
    /// # Errors
    /// An invalid coefficient, or a material id out of range.
    pub fn set_particle_pair(
        &mut self,
        a: MaterialId,
        b: MaterialId,
        e: f64,
        mu: f64,
    ) -> Result<(), ContactError> {
        let law = (
            Restitution::new(e)?.get(),
            CoulombCone::new(Friction::new(mu)?),
        );
        self.particles
            .set_pair(a, b, law)
            .map_err(|_| ContactError::Unsupported("a material id beyond the scene's materials"))
    }

    /// Overrides the law of a particle of material `p` on a wall of material `w`.
    ///
    /// # Errors
    /// An invalid coefficient, or a material id out of range.
    pub fn set_wall_pair(
        &mut self,
        p: MaterialId,
        w: MaterialId,
        e: f64,
        mu: f64,
    ) -> Result<(), ContactError> {
        let law = (
            Restitution::new(e)?.get(),
            CoulombCone::new(Friction::new(mu)?),
        );
        self.walls
            .set_ordered(p, w, law)
            .map_err(|_| ContactError::Unsupported("a material id beyond the scene's materials"))
    }

    #[inline]
    fn entry(&self, pair: MaterialPair) -> (f64, CoulombCone) {
        let table = if pair.wall {
            &self.walls
        } else {
            &self.particles
        };
        *table.get(pair.particle, pair.partner)
    }
}

impl ContactLaw<Spinning> for PairwiseNewtonCoulomb {
    const FRICTION: bool = true;

    #[inline]
    fn restitution(&self, pair: MaterialPair, _: f64) -> f64 {
        self.entry(pair).0
    }

    #[inline]
    fn cone(&self, pair: MaterialPair) -> CoulombCone {
        self.entry(pair).1
    }
}

/// A frictional law with rolling resistance: a rolling-friction cone on the relative
/// rolling velocity of the two bodies, as LMGC90's rolling laws. The moment impulse M a
/// contact exerts against rolling is bounded by |M| ≤ μ_r a* r_n (a* = a_i a_j/(a_i + a_j),
/// the radius against a wall), and opposes the rolling while it rolls; a contact that does
/// not roll carries any moment within the bound (docs/theory.md).
///
/// ```
/// use granular_contact::{NewtonCoulomb, Rolling};
/// let law = Rolling::new(NewtonCoulomb::constant(0.0, 0.5)?, 0.05)?;
/// assert!(Rolling::new(NewtonCoulomb::constant(0.0, 0.5)?, -0.1).is_err());
/// # Ok::<(), granular_contact::ContactError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Rolling<L> {
    law: L,
    mu_r: f64,
}

impl<L> Rolling<L> {
    /// `law` with the rolling-resistance coefficient `mu_r` (dimensionless, ≥ 0).
    ///
    /// # Errors
    /// A negative or non-finite coefficient.
    pub fn new(law: L, mu_r: f64) -> Result<Self, ContactError> {
        let mu_r = granular_core::params::non_negative("rolling resistance", mu_r)?;
        Ok(Self { law, mu_r })
    }
}

impl<L: ContactLaw<Spinning>> ContactLaw<Spinning> for Rolling<L> {
    const FRICTION: bool = true;
    const COHESIVE: bool = L::COHESIVE;
    const ROLLING: bool = true;

    #[inline]
    fn restitution(&self, pair: MaterialPair, approach_speed: f64) -> f64 {
        self.law.restitution(pair, approach_speed)
    }

    #[inline]
    fn cone(&self, pair: MaterialPair) -> CoulombCone {
        self.law.cone(pair)
    }

    #[inline]
    fn cohesion(&self, pair: MaterialPair) -> Cohesion {
        self.law.cohesion(pair)
    }

    #[inline]
    fn rolling(&self, _: MaterialPair) -> f64 {
        self.mu_r
    }
}

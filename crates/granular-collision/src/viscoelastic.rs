//! Velocity-dependent restitution of viscoelastic spheres.
//!
//! Spheres whose contact force is the Hertz–Kuwabara–Kono law
//! F = m* ρ (ξ^{3/2} + (3/2) A ξ^{1/2} ξ̇), ρ = (4/3) E* √R* / m*, have a coefficient of
//! restitution that depends only on x = β v^{1/5}, β = (3/2) A ρ^{2/5} (scale ξ by
//! (v²/ρ)^{2/5} and t by that over v: the dimensionless equation has the single parameter
//! x). Its expansion for small x (Ramírez, Pöschel, Brilliantov & Schwager, PRE 60, 4465,
//! 1999; Schwager & Pöschel, PRE 78, 051304, 2008) is
//!
//! e(v) = 1 − C₁ x + C₂ x² ∓ …,  C₁ = 1.15344, C₂ = 0.79826.
//!
//! Quoting the series with a prefactor (3/2)^{3/5} in place of 3/2 and the same ρ makes
//! 1 − e 15% too small (the exact value is 17.6% larger than that): a known slip in the
//! literature, caught by this crate's test against a direct integration of the contact.

use granular_core::PoissonRatio;
use granular_core::params::{non_negative, positive};

use crate::error::CollisionError;
use crate::normal::NormalRestitution;

/// First coefficient of the small-dissipation series.
pub const C1: f64 = 1.15344;
/// Second coefficient of the small-dissipation series.
pub const C2: f64 = 0.79826;

/// Largest x = β v^{1/5} at which the two-term series is used as it stands: its minimum,
/// x = C₁/(2C₂). Beyond it the truncated series would rise back towards 1, which no
/// viscoelastic collision does, so the law holds e at the minimum value
/// [`ViscoelasticRestitution::MIN_RESTITUTION`] there.
pub const X_MINIMUM: f64 = C1 / (2.0 * C2);

/// x = β v^{1/5} up to which the two-term series agrees with a direct integration of the
/// Hertz–Kuwabara–Kono contact to 1·10⁻³ (measured by this crate's tests: 6·10⁻⁷ at
/// x = 0.01, 6·10⁻⁵ at 0.05, 5·10⁻⁴ at 0.1; the error grows like 0.5 x³). Beyond it the
/// truncated series overestimates e (by 4·10⁻³ at x = 0.2, 3·10⁻² at 0.4, 0.1 at 0.7) and is
/// a qualitative model only; [`ViscoelasticRestitution::ensure_accurate_up_to`] checks a
/// scene's speeds against it.
pub const X_ACCURATE: f64 = 0.1;

/// e_n(v) of viscoelastic spheres: 1 − C₁ β v^{1/5} + C₂ β² v^{2/5}, tending to 1 as v → 0.
///
/// One value describes one pair of species (it depends on their reduced mass and radius);
/// for a wall use the sphere's own mass and radius. Accurate to 10⁻³ while
/// β v^{1/5} ≤ [`X_ACCURATE`]; [`accurate_below`](Self::accurate_below) gives that speed and
/// [`ensure_accurate_up_to`](Self::ensure_accurate_up_to) checks a scene against it. Past the
/// series' minimum at x = [`X_MINIMUM`] the value is held at
/// [`MIN_RESTITUTION`](Self::MIN_RESTITUTION), so e never rises with speed.
///
/// ```
/// use granular_collision::{NormalRestitution, ViscoelasticRestitution};
///
/// // Two ice spheres (E* = 3.5 GPa, R = 1 cm → R* = 5 mm, m = 3.84 g → m* = 1.92 g),
/// // dissipative constant A = 1 µs.
/// let e = ViscoelasticRestitution::new(3.5e9, 5e-3, 1.92e-3, 1e-6)?;
/// assert!(e.at(0.0) == 1.0);
/// assert!(e.at(0.1) > e.at(1.0) && e.at(1.0) > e.at(10.0));
/// assert!(e.accurate_below() > 10.0);
/// e.ensure_accurate_up_to(10.0)?;
/// assert!(e.ensure_accurate_up_to(1e6).is_err());
/// # Ok::<(), granular_collision::CollisionError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ViscoelasticRestitution {
    /// β = (3/2) A ρ^{2/5}, in (time/length)^{1/5}.
    beta: f64,
}

impl ViscoelasticRestitution {
    /// The value the law holds beyond [`X_MINIMUM`]: 1 − C₁²/(4C₂) ≈ 0.583.
    pub const MIN_RESTITUTION: f64 = 1.0 - C1 * C1 / (4.0 * C2);

    /// From the material: effective modulus E* (1/E* = (1−ν_i²)/E_i + (1−ν_j²)/E_j, see
    /// [`effective_modulus`]), effective radius R* = a_i a_j/(a_i + a_j), effective mass
    /// m* = m_i m_j/(m_i + m_j), and the dissipative constant A (a time) of the
    /// Hertz–Kuwabara–Kono law.
    ///
    /// # Errors
    /// [`CollisionError::Parameter`] naming a modulus, radius or mass that is not finite and
    /// positive, or a dissipative constant that is negative or not finite.
    pub fn new(
        effective_modulus: f64,
        effective_radius: f64,
        effective_mass: f64,
        dissipative_constant: f64,
    ) -> Result<Self, CollisionError> {
        let e_star = positive("effective modulus E*", effective_modulus)?;
        let r_star = positive("effective radius R*", effective_radius)?;
        let m_star = positive("effective mass m*", effective_mass)?;
        let a = non_negative("dissipative constant A", dissipative_constant)?;
        let rho = 4.0 / 3.0 * e_star * r_star.sqrt() / m_star;
        Self::from_dissipation(1.5 * a * rho.powf(0.4))
    }

    /// From β = (3/2) A ρ^{2/5} directly (units (time/length)^{1/5}).
    ///
    /// # Errors
    /// [`CollisionError::Parameter`] if `beta` is negative or not finite.
    pub fn from_dissipation(beta: f64) -> Result<Self, CollisionError> {
        Ok(Self {
            beta: non_negative("viscoelastic dissipation β", beta)?,
        })
    }

    /// β = (3/2) A ρ^{2/5}.
    #[must_use]
    pub fn dissipation(&self) -> f64 {
        self.beta
    }

    /// The approach speed below which the series is accurate to 10⁻³, where
    /// β v^{1/5} = [`X_ACCURATE`] (infinite without dissipation).
    #[must_use]
    pub fn accurate_below(&self) -> f64 {
        (X_ACCURATE / self.beta).powi(5)
    }

    /// Checks that collisions up to approach speed `max_speed` stay where the series is
    /// accurate to 10⁻³.
    ///
    /// # Errors
    /// [`CollisionError::Parameter`] if `max_speed` is negative or not finite;
    /// [`CollisionError::BeyondSeries`] if β `max_speed`^{1/5} > [`X_ACCURATE`].
    pub fn ensure_accurate_up_to(&self, max_speed: f64) -> Result<(), CollisionError> {
        let speed = non_negative("maximum approach speed", max_speed)?;
        let x = self.beta * speed.powf(0.2);
        if x <= X_ACCURATE {
            Ok(())
        } else {
            Err(CollisionError::BeyondSeries {
                speed,
                x,
                limit: X_ACCURATE,
            })
        }
    }
}

impl NormalRestitution for ViscoelasticRestitution {
    #[inline]
    fn at(&self, approach_speed: f64) -> f64 {
        let x = (self.beta * approach_speed.max(0.0).powf(0.2)).min(X_MINIMUM);
        1.0 - x * (C1 - C2 * x)
    }
}

/// Effective modulus E* of two elastic bodies: 1/E* = (1 − ν_i²)/E_i + (1 − ν_j²)/E_j.
///
/// For a sphere on a rigid plane, E* = E/(1 − ν²) of the sphere alone.
///
/// # Errors
/// [`CollisionError::Parameter`] naming a Young's modulus that is not finite and positive.
pub fn effective_modulus(
    young_i: f64,
    poisson_i: PoissonRatio,
    young_j: f64,
    poisson_j: PoissonRatio,
) -> Result<f64, CollisionError> {
    let compliance_i = (1.0 - poisson_i.get().powi(2)) / positive("Young's modulus", young_i)?;
    let compliance_j = (1.0 - poisson_j.get().powi(2)) / positive("Young's modulus", young_j)?;
    Ok(1.0 / (compliance_i + compliance_j))
}

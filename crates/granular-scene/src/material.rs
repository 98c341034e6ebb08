//! Materials and the rule that combines two of them at a contact.

use granular_core::{Friction, ParameterError, PoissonRatio, Positive, Restitution};

/// A particle or wall material, all values validated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    density: Positive,
    young: Positive,
    poisson: PoissonRatio,
    restitution: Restitution,
    friction_static: Friction,
    friction_dynamic: Friction,
    friction_rolling: Friction,
}

impl Material {
    /// A material with density ρ, Young's modulus E, Poisson ratio ν, normal restitution e and
    /// no friction (sliding or rolling).
    ///
    /// # Errors
    /// A [`ParameterError`] naming the first invalid value.
    pub fn new(
        density: f64,
        young: f64,
        poisson: f64,
        restitution: f64,
    ) -> Result<Self, ParameterError> {
        Ok(Self {
            density: Positive::new(density).map_err(|e| rename(e, "density"))?,
            young: Positive::new(young).map_err(|e| rename(e, "Young's modulus"))?,
            poisson: PoissonRatio::new(poisson)?,
            restitution: Restitution::new(restitution)?,
            friction_static: Friction::new(0.0)?,
            friction_dynamic: Friction::new(0.0)?,
            friction_rolling: Friction::new(0.0)?,
        })
    }

    /// With static and dynamic Coulomb friction coefficients, μ_d ≤ μ_s.
    ///
    /// # Errors
    /// Negative or non-finite μ, or μ_d > μ_s.
    pub fn with_friction(
        mut self,
        mu_static: f64,
        mu_dynamic: f64,
    ) -> Result<Self, ParameterError> {
        let s = Friction::new(mu_static).map_err(|e| rename(e, "static friction"))?;
        let d = Friction::new(mu_dynamic).map_err(|e| rename(e, "dynamic friction"))?;
        if d > s {
            return Err(ParameterError::Inconsistent {
                what: format!(
                    "dynamic friction {} must not exceed static friction {}",
                    d.get(),
                    s.get()
                ),
            });
        }
        self.friction_static = s;
        self.friction_dynamic = d;
        Ok(self)
    }

    /// With rolling friction μ_r ≥ 0: the rolling-resistance torque of a contact is
    /// μ_r R* F_n (the constant directional torque, see the soft engine's
    /// `RollingResistance`), so μ_r is the lever arm of the normal load over R*.
    ///
    /// ```
    /// use granular_scene::Material;
    /// let steel = Material::new(7800.0, 200e9, 0.3, 0.9)?.with_rolling_friction(0.01)?;
    /// let rubber = Material::new(1100.0, 0.01e9, 0.49, 0.5)?.with_rolling_friction(0.04)?;
    /// // Geometric mean, as for sliding friction: √(0.01 · 0.04) = 0.02.
    /// assert!((steel.pair(&rubber).friction_rolling - 0.02).abs() < 1e-15);
    /// assert_eq!(steel.against_rigid().friction_rolling, 0.01);
    /// # Ok::<(), granular_core::ParameterError>(())
    /// ```
    ///
    /// # Errors
    /// μ_r negative or not finite.
    pub fn with_rolling_friction(mut self, mu_rolling: f64) -> Result<Self, ParameterError> {
        self.friction_rolling =
            Friction::new(mu_rolling).map_err(|e| rename(e, "rolling friction"))?;
        Ok(self)
    }

    /// Density ρ.
    #[must_use]
    pub fn density(&self) -> f64 {
        self.density.get()
    }
    /// Young's modulus E.
    #[must_use]
    pub fn young(&self) -> f64 {
        self.young.get()
    }
    /// Poisson ratio ν.
    #[must_use]
    pub fn poisson(&self) -> f64 {
        self.poisson.get()
    }
    /// Shear modulus G = E / (2(1 + ν)).
    #[must_use]
    pub fn shear_modulus(&self) -> f64 {
        self.young() / (2.0 * (1.0 + self.poisson()))
    }
    /// Normal restitution e.
    #[must_use]
    pub fn restitution(&self) -> f64 {
        self.restitution.get()
    }
    /// Static friction μ_s.
    #[must_use]
    pub fn friction_static(&self) -> f64 {
        self.friction_static.get()
    }
    /// Dynamic friction μ_d.
    #[must_use]
    pub fn friction_dynamic(&self) -> f64 {
        self.friction_dynamic.get()
    }
    /// Rolling friction μ_r.
    #[must_use]
    pub fn friction_rolling(&self) -> f64 {
        self.friction_rolling.get()
    }

    /// The properties of a contact between `self` and `other` (see [`PairMaterial`]).
    #[must_use]
    pub fn pair(&self, other: &Self) -> PairMaterial {
        let compliance = |m: &Self| (1.0 - m.poisson() * m.poisson()) / m.young();
        // Shear compliance of Mindlin's tangential stiffness: (2 − ν)/G.
        let shear = |m: &Self| (2.0 - m.poisson()) / m.shear_modulus();
        PairMaterial {
            effective_young: 1.0 / (compliance(self) + compliance(other)),
            effective_shear: 1.0 / (shear(self) + shear(other)),
            restitution: (self.restitution() * other.restitution()).sqrt(),
            friction_static: (self.friction_static() * other.friction_static()).sqrt(),
            friction_dynamic: (self.friction_dynamic() * other.friction_dynamic()).sqrt(),
            friction_rolling: (self.friction_rolling() * other.friction_rolling()).sqrt(),
        }
    }

    /// The properties of a contact between `self` and a rigid wall (E → ∞): E* = E/(1 − ν²),
    /// G* = G/(2 − ν), and the material's own restitution and friction (sliding and rolling).
    #[must_use]
    pub fn against_rigid(&self) -> PairMaterial {
        PairMaterial {
            effective_young: self.young() / (1.0 - self.poisson() * self.poisson()),
            effective_shear: self.shear_modulus() / (2.0 - self.poisson()),
            restitution: self.restitution(),
            friction_static: self.friction_static(),
            friction_dynamic: self.friction_dynamic(),
            friction_rolling: self.friction_rolling(),
        }
    }
}

/// Properties of a contact between two materials.
///
/// Elastic moduli combine as Hertz and Mindlin require: 1/E* = (1−ν₁²)/E₁ + (1−ν₂²)/E₂ and
/// 1/G* = (2−ν₁)/G₁ + (2−ν₂)/G₂. Restitution and friction (sliding and rolling) are not
/// material constants but pair properties; the rule here is the geometric mean for all of
/// them, so a like pair gets the material's own value, and a frictionless (or perfectly
/// plastic) partner makes the pair frictionless (or plastic). (LIGGGHTS asks for every pair's
/// value; MercuryDPM's default species mixing takes the arithmetic mean.) Users who measured
/// pair values set them per pair (`PairTable::set_pair`, the engines' pair-law overrides).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairMaterial {
    /// E*.
    pub effective_young: f64,
    /// G*.
    pub effective_shear: f64,
    /// √(e₁e₂).
    pub restitution: f64,
    /// √(μ_s1 μ_s2).
    pub friction_static: f64,
    /// √(μ_d1 μ_d2).
    pub friction_dynamic: f64,
    /// √(μ_r1 μ_r2).
    pub friction_rolling: f64,
}

fn rename(e: ParameterError, name: &'static str) -> ParameterError {
    match e {
        ParameterError::NotFinite { value, .. } => ParameterError::NotFinite { name, value },
        ParameterError::NotPositive { value, .. } => ParameterError::NotPositive { name, value },
        ParameterError::Negative { value, .. } => ParameterError::Negative { name, value },
        ParameterError::OutOfRange { value, range, .. } => {
            ParameterError::OutOfRange { name, value, range }
        }
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn like_pair_and_hertz_modulus() {
        // Glass of Chung & Ooi test 1: E = 48 GPa, ν = 0.2 → E* = E / (2(1 − ν²)) = 25 GPa.
        let glass = Material::new(2800.0, 48e9, 0.2, 0.9).unwrap();
        let p = glass.pair(&glass);
        assert!((p.effective_young - 25e9).abs() < 1e-3);
        assert!((p.restitution - 0.9).abs() < 1e-15);
        // Mindlin, like materials: G* = G/(2(2 − ν)) = E/(4(1 + ν)(2 − ν)) = 48/(4·1.2·1.8) GPa.
        assert!((p.effective_shear - 48e9 / 8.64).abs() < 1e-3);
        // Against a rigid wall: E* = E/(1 − ν²) = 50 GPa, G* = G/(2 − ν) = 20/1.8 GPa.
        let w = glass.against_rigid();
        assert!((w.effective_young - 50e9).abs() < 1e-3);
        assert!((w.effective_shear - 20e9 / 1.8).abs() < 1e-3);
    }

    #[test]
    fn validation_names_the_value() {
        let e = Material::new(-1.0, 1.0, 0.3, 0.5).unwrap_err();
        assert!(e.to_string().contains("density"), "{e}");
        let m = Material::new(1.0, 1.0, 0.3, 0.5).unwrap();
        let e = m.with_friction(0.3, 0.5).unwrap_err();
        assert!(e.to_string().contains("0.5"), "{e}");
        assert!(Material::new(1.0, 1.0, 0.7, 0.5).is_err());
        assert!(Material::new(1.0, 1.0, 0.3, 1.5).is_err());
        let e = m.with_rolling_friction(-0.1).unwrap_err();
        assert!(e.to_string().contains("rolling friction"), "{e}");
        assert!(m.with_rolling_friction(f64::NAN).is_err());
    }

    #[test]
    #[allow(clippy::float_cmp)] // a default and a copied value: exact
    fn rolling_friction_mixes_as_sliding_friction() {
        let a = Material::new(1.0, 1.0, 0.3, 0.5).unwrap();
        assert_eq!(a.friction_rolling(), 0.0);
        let a = a.with_rolling_friction(0.09).unwrap();
        let b = Material::new(1.0, 1.0, 0.3, 0.5)
            .unwrap()
            .with_rolling_friction(0.01)
            .unwrap();
        // √(0.09 · 0.01) = 0.03; a like pair and a rigid wall keep the material's own value.
        assert!((a.pair(&b).friction_rolling - 0.03).abs() < 1e-16);
        assert!((a.pair(&a).friction_rolling - 0.09).abs() < 1e-16);
        assert_eq!(a.against_rigid().friction_rolling, 0.09);
    }
}

//! Laws from material properties: the constructors a scene's [`PairMaterial`] feeds, so that
//! nobody computes E* or G* by hand.
//!
//! Each takes the pair's properties (from [`Material::pair`](granular_scene::Material::pair)
//! for two particles, [`Material::against_rigid`](granular_scene::Material::against_rigid) for
//! a rigid wall), which is the form the engine's per-material-pair tables call them in (see
//! [`SoftEngine::from_materials`](crate::SoftEngine::from_materials)).

use granular_core::ParameterError;
use granular_scene::PairMaterial;

use super::{
    CundallStrack, DampedHertz, Frictional, HertzKuwabaraKono, RollingResistance,
    TangentialStiffness,
};

impl CundallStrack {
    /// Mindlin's no-slip stiffness k_t = 8 G* √(R* ξ) with the pair's G*, and its μ_s, μ_d;
    /// no tangential dashpot.
    ///
    /// # Errors
    /// Never for a pair of validated materials; kept fallible for hand-made pairs.
    pub fn mindlin(pair: &PairMaterial) -> Result<Self, ParameterError> {
        Self::new(
            TangentialStiffness::Mindlin(pair.effective_shear),
            pair.friction_static,
            pair.friction_dynamic,
        )
    }
}

impl Frictional<DampedHertz> {
    /// Hertz–Mindlin as LIGGGHTS and MercuryDPM set it up from materials: the Hertz spring of
    /// the pair's E* with the dashpot that gives its restitution ([`DampedHertz`]), and
    /// Mindlin's tangential spring of its G* capped by its μ_s, μ_d
    /// ([`CundallStrack::mindlin`]).
    ///
    /// ```
    /// use granular_scene::Material;
    /// use granular_soft::law::{DampedHertz, Frictional};
    /// let glass = Material::new(2500.0, 63e9, 0.23, 0.9)?.with_friction(0.4, 0.3)?;
    /// let law = Frictional::<DampedHertz>::hertz_mindlin(&glass.pair(&glass))?;
    /// assert_eq!(law.normal.restitution(), 0.9);
    /// assert_eq!(law.tangential.mu_dynamic(), 0.3);
    /// # Ok::<(), granular_core::ParameterError>(())
    /// ```
    ///
    /// # Errors
    /// A pair restitution of 0.
    pub fn hertz_mindlin(pair: &PairMaterial) -> Result<Self, ParameterError> {
        Ok(Self::new(
            DampedHertz::from_pair(pair)?,
            CundallStrack::mindlin(pair)?,
        ))
    }
}

impl HertzKuwabaraKono {
    /// The pair's E* with dissipative constant τ_d ≥ 0 (its restitution then follows from
    /// the impact speed, see [`viscoelastic_restitution`](super::viscoelastic_restitution),
    /// and the pair's own restitution is not used).
    ///
    /// # Errors
    /// τ_d negative or not finite.
    pub fn from_pair(pair: &PairMaterial, dissipative_time: f64) -> Result<Self, ParameterError> {
        Self::new(pair.effective_young, dissipative_time)
    }
}

impl Frictional<HertzKuwabaraKono> {
    /// Hertz–Kuwabara–Kono of dissipative constant τ_d with Mindlin's tangential spring of
    /// the pair's G*, μ_s, μ_d.
    ///
    /// # Errors
    /// τ_d negative or not finite.
    pub fn kuwabara_kono_mindlin(
        pair: &PairMaterial,
        dissipative_time: f64,
    ) -> Result<Self, ParameterError> {
        Ok(Self::new(
            HertzKuwabaraKono::from_pair(pair, dissipative_time)?,
            CundallStrack::mindlin(pair)?,
        ))
    }
}

impl<L> RollingResistance<L> {
    /// `law` with the constant directional rolling torque of the pair's rolling friction
    /// μ_r (the geometric mean of the two materials', see
    /// [`PairMaterial`]).
    ///
    /// # Errors
    /// Never for a pair of validated materials; kept fallible for hand-made pairs.
    pub fn from_pair(law: L, pair: &PairMaterial) -> Result<Self, ParameterError> {
        Self::constant_torque(law, pair.friction_rolling)
    }
}

impl RollingResistance<Frictional<DampedHertz>> {
    /// Hertz–Mindlin ([`Frictional::hertz_mindlin`]) with the rolling resistance of the
    /// pair's μ_r: the rule for materials with rolling friction.
    ///
    /// ```
    /// use granular_scene::Material;
    /// use granular_soft::law::RollingResistance;
    /// let steel = Material::new(7800.0, 200e9, 0.3, 0.9)?
    ///     .with_friction(0.5, 0.4)?
    ///     .with_rolling_friction(0.01)?;
    /// let law = RollingResistance::hertz_mindlin(&steel.against_rigid())?;
    /// assert_eq!(law.coefficient(), 0.01);
    /// # Ok::<(), granular_core::ParameterError>(())
    /// ```
    ///
    /// # Errors
    /// As [`Frictional::hertz_mindlin`].
    pub fn hertz_mindlin(pair: &PairMaterial) -> Result<Self, ParameterError> {
        Self::from_pair(Frictional::hertz_mindlin(pair)?, pair)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::law::PairProperties;
    use granular_scene::Material;

    #[test]
    fn mindlin_over_hertz_stiffness_is_the_textbook_ratio() {
        // Like materials: the incremental normal stiffness dF/dξ = 2 E* √(R* ξ) and
        // k_t = 8 G* √(R* ξ) stand in the ratio 2(1 − ν)/(2 − ν) (Mindlin 1949; Johnson,
        // Contact Mechanics §7.2), independent of E.
        for nu in [0.0, 0.25, 0.3, 0.45] {
            let m = Material::new(1000.0, 7e9, nu, 0.8)
                .unwrap()
                .with_friction(0.5, 0.5)
                .unwrap();
            let pair = m.pair(&m);
            let law = Frictional::<DampedHertz>::hertz_mindlin(&pair).unwrap();
            let contact = PairProperties::wall(1e-3, 2e-3);
            let xi = 1e-6;
            let kt = law.tangential.stiffness_at(xi, &contact);
            let kn = 2.0 * law.normal.elastic().effective_young() * (2e-3 * xi).sqrt();
            let ratio = 2.0 * (1.0 - nu) / (2.0 - nu);
            assert!((kt / kn - ratio).abs() < 1e-12, "ν = {nu}: {}", kt / kn);
        }
    }

    #[test]
    fn the_pair_sets_every_constant() {
        let steel = Material::new(7800.0, 200e9, 0.3, 0.9)
            .unwrap()
            .with_friction(0.6, 0.4)
            .unwrap();
        let rubber = Material::new(1100.0, 0.05e9, 0.49, 0.4)
            .unwrap()
            .with_friction(0.9, 0.9)
            .unwrap();
        let pair = steel.pair(&rubber);
        let law = Frictional::<DampedHertz>::hertz_mindlin(&pair).unwrap();
        assert!((law.normal.restitution() - 0.6).abs() < 1e-15);
        assert!((law.tangential.mu_static() - (0.54f64).sqrt()).abs() < 1e-15);
        assert!((law.tangential.mu_dynamic() - (0.36f64).sqrt()).abs() < 1e-15);
        let hkk = Frictional::<HertzKuwabaraKono>::kuwabara_kono_mindlin(&pair, 1e-6).unwrap();
        assert!((hkk.normal.elastic().effective_young() - pair.effective_young).abs() < 1e-3);
        assert!(HertzKuwabaraKono::from_pair(&pair, -1.0).is_err());
    }
}

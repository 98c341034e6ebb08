//! The linear spring–dashpot F = θ(ξ)(k ξ + γ ξ̇) and its exact (e, t_c) mappings.

use core::f64::consts::PI;

use granular_core::{ParameterError, params};

use super::{NormalLaw, PairProperties, Stiffness};

/// How the linear law ends a contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinearVariant {
    /// The force k ξ + γ ξ̇ acts while ξ > 0, even when the dashpot makes it attractive near
    /// the end: the contact lasts t_c = π/(ω₀√(1−ζ²)) and e = exp(−πζ/√(1−ζ²)) exactly.
    Tensile,
    /// The force is clipped at zero (never attractive): the bodies separate when
    /// k ξ + γ ξ̇ = 0, before ξ returns to zero, so e is larger and t_c shorter than the
    /// tensile formulas (see [`clipped_restitution_and_time`]).
    Clipped,
}

/// Linear spring–dashpot: F = k ξ + (γ + m* γ_m) ξ̇ while ξ > 0.
///
/// The dashpot has an absolute part γ and a part γ_m per unit effective mass (LAMMPS's
/// `gran/hooke` γ_n, which makes e independent of the masses at fixed k/m*). With ω₀ = √(k/m*)
/// and ζ = γ_eff/(2√(k m*)):
///
/// ```
/// use granular_soft::law::{LinearSpringDashpot, LinearVariant};
/// // e = 0.5 and t_c = 1 ms for an effective mass of 1 g.
/// let law = LinearSpringDashpot::from_restitution(0.5, 1e-3, 1e-3, LinearVariant::Tensile)?;
/// assert!((law.restitution(1e-3).unwrap() - 0.5).abs() < 1e-12);
/// assert!((law.collision_time(1e-3).unwrap() - 1e-3).abs() < 1e-15);
/// # Ok::<(), granular_core::ParameterError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearSpringDashpot {
    stiffness: f64,
    damping: f64,
    damping_per_mass: f64,
    variant: LinearVariant,
    // The least force the variant allows (−∞ tensile, 0 clipped): one comparison per
    // contact instead of a branch on the variant.
    floor: f64,
}

/// The least normal force a variant allows.
fn floor(variant: LinearVariant) -> f64 {
    match variant {
        LinearVariant::Tensile => f64::NEG_INFINITY,
        LinearVariant::Clipped => 0.0,
    }
}

impl LinearSpringDashpot {
    /// Spring constant k and absolute dashpot γ.
    ///
    /// # Errors
    /// k ≤ 0, γ < 0 or non-finite values.
    pub fn new(
        stiffness: f64,
        damping: f64,
        variant: LinearVariant,
    ) -> Result<Self, ParameterError> {
        Ok(Self {
            stiffness: params::positive("spring constant k", stiffness)?,
            damping: params::non_negative("damping γ", damping)?,
            damping_per_mass: 0.0,
            variant,
            floor: floor(variant),
        })
    }

    /// Spring constant k and a dashpot per unit effective mass γ_m (force m* γ_m ξ̇), as in
    /// LAMMPS `gran/hooke` (its γ_n).
    ///
    /// # Errors
    /// k ≤ 0, γ_m < 0 or non-finite values.
    pub fn mass_scaled(
        stiffness: f64,
        damping_per_mass: f64,
        variant: LinearVariant,
    ) -> Result<Self, ParameterError> {
        Ok(Self {
            stiffness: params::positive("spring constant k", stiffness)?,
            damping: 0.0,
            damping_per_mass: params::non_negative("damping per mass γ_n", damping_per_mass)?,
            variant,
            floor: floor(variant),
        })
    }

    /// The law that gives restitution `e` and contact time `t_c` to a pair of effective mass
    /// `m*`, exactly, for either variant.
    ///
    /// Tensile: ζ = −ln e/√(π² + ln² e), k = m*(π² + ln² e)/t_c², γ = −2 m* ln e/t_c.
    /// Clipped: ζ is found from e by bisection on the closed-form e(ζ) of
    /// [`clipped_restitution_and_time`], then ω₀ from t_c; below e = e⁻² ≈ 0.135 the dashpot
    /// is overdamped (ζ > 1), which the clipped law allows.
    ///
    /// # Errors
    /// e outside (0, 1], t_c or m* not positive, or non-finite values.
    pub fn from_restitution(
        restitution: f64,
        contact_time: f64,
        effective_mass: f64,
        variant: LinearVariant,
    ) -> Result<Self, ParameterError> {
        let e = super::restitution(restitution)?;
        let tc = params::positive("contact time t_c", contact_time)?;
        let m = params::positive("effective mass m*", effective_mass)?;
        let (zeta, omega0) = match variant {
            LinearVariant::Tensile => {
                let l = e.ln();
                let zeta = -l / (PI * PI + l * l).sqrt();
                (zeta, (PI * PI + l * l).sqrt() / tc)
            }
            LinearVariant::Clipped => {
                let zeta = clipped_damping_ratio(e);
                let (_, tau) = clipped_restitution_and_time(zeta);
                (zeta, tau / tc)
            }
        };
        Self::new(m * omega0 * omega0, 2.0 * m * zeta * omega0, variant)
    }

    /// The law of spring constant `k` that gives restitution `e` to a pair of effective mass
    /// `m*`, exactly, for either variant: γ = 2 ζ √(k m*), with ζ(e) as in
    /// [`from_restitution`](Self::from_restitution); the contact then lasts π/(ω₀√(1−ζ²))
    /// (tensile), ω₀ = √(k/m*).
    ///
    /// # Errors
    /// e outside (0, 1], k or m* not positive, or non-finite values.
    pub fn from_stiffness(
        stiffness: f64,
        restitution: f64,
        effective_mass: f64,
        variant: LinearVariant,
    ) -> Result<Self, ParameterError> {
        let e = super::restitution(restitution)?;
        let k = params::positive("spring constant k", stiffness)?;
        let m = params::positive("effective mass m*", effective_mass)?;
        let zeta = match variant {
            LinearVariant::Tensile => {
                let l = e.ln();
                -l / (PI * PI + l * l).sqrt()
            }
            LinearVariant::Clipped => clipped_damping_ratio(e),
        };
        Self::new(k, 2.0 * zeta * (k * m).sqrt(), variant)
    }

    /// Spring constant k.
    #[must_use]
    pub fn stiffness(&self) -> f64 {
        self.stiffness
    }

    /// Effective dashpot γ + m* γ_m for a pair of effective mass m*.
    #[inline]
    #[must_use]
    pub fn damping(&self, effective_mass: f64) -> f64 {
        self.damping + effective_mass * self.damping_per_mass
    }

    /// The variant.
    #[must_use]
    pub fn variant(&self) -> LinearVariant {
        self.variant
    }

    /// Damping ratio ζ = γ/(2√(k m*)).
    #[must_use]
    pub fn damping_ratio(&self, effective_mass: f64) -> f64 {
        self.damping(effective_mass) / (2.0 * (self.stiffness * effective_mass).sqrt())
    }

    /// Undamped angular frequency ω₀ = √(k/m*).
    #[must_use]
    pub fn natural_frequency(&self, effective_mass: f64) -> f64 {
        (self.stiffness / effective_mass).sqrt()
    }

    /// Analytic normal restitution for effective mass m* (`None` for a tensile law at ζ ≥ 1,
    /// which never releases the bodies).
    #[must_use]
    pub fn restitution(&self, effective_mass: f64) -> Option<f64> {
        let zeta = self.damping_ratio(effective_mass);
        match self.variant {
            LinearVariant::Tensile => {
                (zeta < 1.0).then(|| (-PI * zeta / (1.0 - zeta * zeta).sqrt()).exp())
            }
            LinearVariant::Clipped => Some(clipped_restitution_and_time(zeta).0),
        }
    }

    /// Analytic duration of a collision for effective mass m* (independent of speed).
    #[must_use]
    pub fn collision_time(&self, effective_mass: f64) -> Option<f64> {
        let zeta = self.damping_ratio(effective_mass);
        let omega0 = self.natural_frequency(effective_mass);
        match self.variant {
            LinearVariant::Tensile => {
                (zeta < 1.0).then(|| PI / (omega0 * (1.0 - zeta * zeta).sqrt()))
            }
            LinearVariant::Clipped => Some(clipped_restitution_and_time(zeta).1 / omega0),
        }
    }
}

impl NormalLaw for LinearSpringDashpot {
    #[inline(always)]
    fn normal_force(&self, overlap: f64, rate: f64, pair: &PairProperties) -> f64 {
        let f = self.stiffness * overlap + self.damping(pair.effective_mass) * rate;
        // max(f, floor), written so that a NaN force stays NaN.
        if f < self.floor { self.floor } else { f }
    }

    #[inline]
    fn elastic_energy(&self, overlap: f64, _pair: &PairProperties) -> f64 {
        0.5 * self.stiffness * overlap * overlap
    }

    fn contact_time(&self, pair: &PairProperties, _speed: f64) -> Option<f64> {
        self.collision_time(pair.effective_mass)
    }

    fn stiffness(&self, _overlap: f64, pair: &PairProperties) -> Stiffness {
        Stiffness::normal(self.stiffness, self.damping(pair.effective_mass))
    }
}

/// Restitution e and dimensionless duration ω₀ t_c of a clipped linear contact with damping
/// ratio ζ, in closed form.
///
/// The overlap of the tensile law, x(t) = (v/ω) e^{−ζω₀t} sin ωt for ζ < 1, is followed until
/// the force k x + γ ẋ vanishes, where the clipped contact lets go:
/// tan ωt = −2ζω₀ω/(ω₀² − 2ζ²ω₀²); e = −ẋ/v there. For ζ > 1 the roots λ± = −ζω₀ ± ω₀√(ζ²−1)
/// give λ₋² e^{λ₋t} = λ₊² e^{λ₊t}, and ζ = 1 gives ω₀ t = 2, e = e⁻². Reproduces the
/// realised e that docs/references.md §3 quotes (0.2 → 0.325, 0.5 → 0.550, 0.9 → 0.902).
#[must_use]
pub fn clipped_restitution_and_time(zeta: f64) -> (f64, f64) {
    let z = zeta.max(0.0);
    if (z - 1.0).abs() < 1e-9 {
        return ((-2.0f64).exp(), 2.0);
    }
    if z < 1.0 {
        let w = (1.0 - z * z).sqrt();
        let theta = PI - (2.0 * z * w).atan2(1.0 - 2.0 * z * z);
        let t = theta / w;
        let e = (-z * t).exp() * (w * theta.cos() - z * theta.sin()).abs() / w;
        (e, t)
    } else {
        let s = (z * z - 1.0).sqrt();
        let (l1, l2) = (-z + s, -z - s);
        let t = (l2 * l2 / (l1 * l1)).ln() / (2.0 * s);
        let xdot = (l1 * (l1 * t).exp() - l2 * (l2 * t).exp()) / (l1 - l2);
        (xdot.abs(), t)
    }
}

/// ζ of the clipped law that realises restitution `e` (bisection; e(ζ) decreases).
fn clipped_damping_ratio(e: f64) -> f64 {
    if e >= 1.0 {
        return 0.0;
    }
    let mut hi = 1.0;
    while clipped_restitution_and_time(hi).0 > e && hi < 1e6 {
        hi *= 2.0;
    }
    let mut lo = 0.0;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if clipped_restitution_and_time(mid).0 > e {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-15 * hi {
            break;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tensile_zeta(e: f64) -> f64 {
        let l: f64 = e.ln();
        -l / (PI * PI + l * l).sqrt()
    }

    #[test]
    fn clipped_restitution_matches_the_quoted_values() {
        // docs/references.md §3: a tensile law designed for e = 0.2, 0.5, 0.8, 0.9 realises
        // 0.325, 0.550, 0.808, 0.902 once clipped (three digits quoted).
        for (e, clipped) in [(0.2, 0.325), (0.5, 0.550), (0.8, 0.808), (0.9, 0.902)] {
            let got = clipped_restitution_and_time(tensile_zeta(e)).0;
            assert!(
                (got - clipped).abs() < 6e-4,
                "e = {e}: clipped {got} vs {clipped}"
            );
        }
    }

    #[test]
    fn clipped_regimes_join_continuously() {
        // The under-, critically and over-damped branches meet at ζ = 1 (e → e⁻², ω₀t → 2).
        let (e_lo, t_lo) = clipped_restitution_and_time(1.0 - 1e-7);
        let (e_hi, t_hi) = clipped_restitution_and_time(1.0 + 1e-7);
        let (e1, t1) = clipped_restitution_and_time(1.0);
        assert!((e_lo - e1).abs() < 1e-5 && (e_hi - e1).abs() < 1e-5);
        assert!((t_lo - t1).abs() < 1e-5 && (t_hi - t1).abs() < 1e-5);
        // Undamped: half a period, elastic.
        let (e0, t0) = clipped_restitution_and_time(0.0);
        assert!((e0 - 1.0).abs() < 1e-15 && (t0 - PI).abs() < 1e-15);
    }

    #[test]
    fn mappings_invert_exactly() {
        for variant in [LinearVariant::Tensile, LinearVariant::Clipped] {
            for e in [0.05, 0.1, 0.5, 0.9, 1.0] {
                let law = LinearSpringDashpot::from_restitution(e, 2e-3, 0.7, variant).unwrap();
                assert!(
                    (law.restitution(0.7).unwrap() - e).abs() < 1e-10,
                    "{variant:?} {e}"
                );
                assert!((law.collision_time(0.7).unwrap() - 2e-3).abs() < 1e-13);
            }
        }
    }

    #[test]
    fn stiffness_and_restitution_give_the_tensile_formulas() {
        // k = 1e4, m* = 0.25, e = 0.3: ω₀ = 200, ζ = −ln e/√(π² + ln² e),
        // t_c = π/(ω₀ √(1 − ζ²)) (docs/references.md §3).
        let zeta = tensile_zeta(0.3);
        let law =
            LinearSpringDashpot::from_stiffness(1e4, 0.3, 0.25, LinearVariant::Tensile).unwrap();
        assert!((law.restitution(0.25).unwrap() - 0.3).abs() < 1e-12);
        let tc = PI / (200.0 * (1.0 - zeta * zeta).sqrt());
        assert!((law.collision_time(0.25).unwrap() - tc).abs() < 1e-14);
        let clipped =
            LinearSpringDashpot::from_stiffness(1e4, 0.3, 0.25, LinearVariant::Clipped).unwrap();
        assert!((clipped.restitution(0.25).unwrap() - 0.3).abs() < 1e-10);
        assert!(
            LinearSpringDashpot::from_stiffness(0.0, 0.3, 1.0, LinearVariant::Clipped).is_err()
        );
    }

    #[test]
    fn bad_parameters_are_named() {
        let t = LinearVariant::Tensile;
        assert!(
            LinearSpringDashpot::new(0.0, 1.0, t)
                .unwrap_err()
                .to_string()
                .contains("spring constant")
        );
        assert!(
            LinearSpringDashpot::new(1.0, -1.0, t)
                .unwrap_err()
                .to_string()
                .contains("-1")
        );
        assert!(LinearSpringDashpot::new(f64::NAN, 1.0, t).is_err());
        for e in [0.0, -0.1, 1.5, f64::NAN] {
            let err = LinearSpringDashpot::from_restitution(e, 1.0, 1.0, t).unwrap_err();
            assert!(err.to_string().contains("restitution"), "{err}");
        }
        assert!(LinearSpringDashpot::from_restitution(0.5, 0.0, 1.0, t).is_err());
    }
}

//! Hertz with the restitution-matched dashpot of Tsuji, Tanaka & Ishida (1992), in the form
//! LIGGGHTS and MercuryDPM use for their Hertz–Mindlin models.

use core::f64::consts::PI;

use granular_core::ParameterError;
use granular_scene::PairMaterial;

use super::{Hertz, NormalLaw, PairProperties, Stiffness};

/// Hertz with a dashpot that gives a chosen restitution at every impact speed and for every
/// pair of masses and radii:
///
/// F = (4/3) E* √R* ξ^{3/2} + γ_n ξ̇,  γ_n = −2 √(5/6) β √(S_n m*),  S_n = 2 E* √(R* ξ),
/// β = ln e / √(ln² e + π²).
///
/// The dashpot grows like ξ^{1/4}; the collision then has one dimensionless form for all
/// speeds, masses and radii, so e does not depend on them, and the factor √(5/6) makes it
/// equal to the e chosen (the unit tests integrate the collision to check it to 10⁻⁶). The
/// force is not clipped (LIGGGHTS' default): near the end of a contact it turns slightly
/// attractive, and that is the model whose restitution is e; clipping it would raise e.
///
/// ```
/// use granular_soft::law::{DampedHertz, NormalLaw, PairProperties};
/// let law = DampedHertz::from_restitution(1e9, 0.5)?;
/// let pair = PairProperties::new(1e-3, 1e-3, 1e-3, 1e-3);
/// // At rest the dashpot is silent: F = (4/3) E* √R* ξ^{3/2}.
/// let f = law.normal_force(1e-6, 0.0, &pair);
/// assert!((f - 4.0 / 3.0 * 1e9 * 5e-4f64.sqrt() * 1e-9).abs() < 1e-12);
/// # Ok::<(), granular_core::ParameterError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DampedHertz {
    elastic: Hertz,
    restitution: f64,
    // 2 √(5/6) (−β) ≥ 0: γ_n = this × √(S_n m*).
    damping: f64,
}

impl DampedHertz {
    /// With effective modulus E* and restitution e ∈ (0, 1].
    ///
    /// # Errors
    /// E* not positive, e outside (0, 1], or non-finite values.
    pub fn from_restitution(
        effective_young: f64,
        restitution: f64,
    ) -> Result<Self, ParameterError> {
        let e = super::restitution(restitution)?;
        let l = e.ln();
        let beta = l / (l * l + PI * PI).sqrt();
        Ok(Self {
            elastic: Hertz::new(effective_young)?,
            restitution: e,
            damping: -2.0 * (5.0f64 / 6.0).sqrt() * beta,
        })
    }

    /// For a contact of two materials (or a material and a wall): E* and e of the pair.
    ///
    /// # Errors
    /// A pair restitution of 0 (a perfectly plastic partner), which the dashpot cannot give.
    pub fn from_pair(pair: &PairMaterial) -> Result<Self, ParameterError> {
        Self::from_restitution(pair.effective_young, pair.restitution)
    }

    /// The elastic part.
    #[must_use]
    pub fn elastic(&self) -> Hertz {
        self.elastic
    }

    /// The restitution e the dashpot gives.
    #[must_use]
    pub fn restitution(&self) -> f64 {
        self.restitution
    }
}

impl NormalLaw for DampedHertz {
    #[inline(always)]
    fn normal_force(&self, overlap: f64, rate: f64, pair: &PairProperties) -> f64 {
        let e_star = self.elastic.effective_young();
        // √(R* ξ): S_n = 2 E* √(R* ξ) and the spring (4/3) E* √(R* ξ) ξ share it.
        let root = (pair.effective_radius * overlap).sqrt();
        let gamma = self.damping * (2.0 * e_star * root * pair.effective_mass).sqrt();
        4.0 / 3.0 * e_star * root * overlap + gamma * rate
    }

    #[inline]
    fn elastic_energy(&self, overlap: f64, pair: &PairProperties) -> f64 {
        self.elastic.elastic_energy(overlap, pair)
    }

    /// The elastic Hertz contact time: the dashpot lengthens a contact, so this bounds it from
    /// below (the safe side for the step check).
    fn contact_time(&self, pair: &PairProperties, speed: f64) -> Option<f64> {
        self.elastic.contact_time(pair, speed)
    }

    /// k_n = (3/2) A √ξ and the dashpot γ_n at ξ.
    fn stiffness(&self, overlap: f64, pair: &PairProperties) -> Stiffness {
        let overlap = overlap.max(0.0);
        let e_star = self.elastic.effective_young();
        let root = (pair.effective_radius * overlap).sqrt();
        let gamma = self.damping * (2.0 * e_star * root * pair.effective_mass).sqrt();
        Stiffness::normal(2.0 * e_star * root, gamma)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Restitution of a head-on collision under `law`, by RK4 on m* ξ̈ = −F(ξ, ξ̇) from
    /// ξ = 0, ξ̇ = v with `steps` steps per elastic contact time, ending where ξ returns to 0.
    fn restitution(law: &DampedHertz, pair: &PairProperties, v: f64, steps: f64) -> f64 {
        let h = law.contact_time(pair, v).unwrap() / steps;
        let acc = |x: f64, xd: f64| -law.normal_force(x.max(0.0), xd, pair) / pair.effective_mass;
        let (mut x, mut xd) = (0.0f64, v);
        loop {
            let (k1x, k1v) = (xd, acc(x, xd));
            let (k2x, k2v) = (
                xd + 0.5 * h * k1v,
                acc(x + 0.5 * h * k1x, xd + 0.5 * h * k1v),
            );
            let (k3x, k3v) = (
                xd + 0.5 * h * k2v,
                acc(x + 0.5 * h * k2x, xd + 0.5 * h * k2v),
            );
            let (k4x, k4v) = (xd + h * k3v, acc(x + h * k3x, xd + h * k3v));
            let xn = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            let vn = xd + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
            if xn <= 0.0 && x > 0.0 {
                let s = x / (x - xn);
                return -(xd + s * (vn - xd)) / v;
            }
            x = xn;
            xd = vn;
        }
    }

    #[test]
    fn restitution_is_the_one_chosen_at_any_speed_and_pair() {
        // RK4 at t_c/400 000: the integration error (which starts at the ξ^{1/4} singularity,
        // falls like the step: 5·10⁻⁷ at t_c/20 000) is far below the 10⁻⁶ asked.
        for e in [0.1, 0.5, 0.9] {
            let law = DampedHertz::from_restitution(2e9, e).unwrap();
            for (pair, v) in [
                (PairProperties::new(1e-3, 2e-3, 1e-3, 2e-3), 1.0),
                (PairProperties::new(5e-3, 4e-3, 2e-4, 1e-3), 0.05),
                (PairProperties::wall(0.1, 0.02), 7.0),
            ] {
                let got = restitution(&law, &pair, v, 400_000.0);
                eprintln!("e = {e}, v = {v}: {got} ({:.1e})", (got - e).abs());
                assert!((got - e).abs() < 1e-6, "e = {e}, v = {v}: {got}");
            }
        }
    }

    #[test]
    fn force_by_hand() {
        // E* = 1e9, R* = 1e-3, m* = 2e-3, ξ = 1e-5, ξ̇ = 0.3, e = 0.5:
        // √(R* ξ) = 1e-4, spring (4/3)·1e9·1e-4·1e-5 = 4/3, S_n = 2e5,
        // β = ln 0.5/√(ln² 0.5 + π²), γ_n = −2√(5/6) β √(2e5 · 2e-3) = −2√(5/6) β · 20.
        let law = DampedHertz::from_restitution(1e9, 0.5).unwrap();
        let pair = PairProperties::wall(2e-3, 1e-3);
        let l = 0.5f64.ln();
        let beta = l / (l * l + PI * PI).sqrt();
        let expect = 4.0 / 3.0 - 2.0 * (5.0f64 / 6.0).sqrt() * beta * 20.0 * 0.3;
        let got = law.normal_force(1e-5, 0.3, &pair);
        assert!((got - expect).abs() < 1e-12 * expect, "{got} vs {expect}");
        assert!(DampedHertz::from_restitution(1e9, 0.0).is_err());
        assert!(DampedHertz::from_restitution(-1.0, 0.5).is_err());
    }
}

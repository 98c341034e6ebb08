//! Hertz's elastic law and its Kuwabara–Kono viscoelastic extension.

use granular_core::{ParameterError, params};
use granular_scene::Material;

use super::{NormalLaw, PairProperties, Stiffness};

/// t_c v / ξ_max of an elastic Hertz collision: 2 ∫₀¹ (1 − x^{5/2})^{−1/2} dx
/// = (4/5) B(2/5, 1/2) (with ξ_max as below this is the familiar 2.868 prefactor).
pub const HERTZ_TIME_FACTOR: f64 = 2.943_275_184_324_705;

/// Hertz: F = A ξ^{3/2}, A = (4/3) E* √R*.
///
/// ```
/// use granular_soft::law::{Hertz, PairProperties};
/// // Two glass spheres (Chung & Ooi test 1): E = 48 GPa, ν = 0.2, R = 10 mm, ±10 m/s.
/// let e_star = 48e9 / (2.0 * (1.0 - 0.2 * 0.2));
/// let m = 2800.0 * 4.0 / 3.0 * std::f64::consts::PI * 0.01f64.powi(3);
/// let pair = PairProperties::new(m, 0.01, m, 0.01);
/// let law = Hertz::new(e_star)?;
/// assert!((law.peak_force(&pair, 20.0) - 10.70e3).abs() < 0.01e3);
/// # Ok::<(), granular_core::ParameterError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hertz {
    effective_young: f64,
}

impl Hertz {
    /// With effective modulus E*, 1/E* = (1−ν₁²)/E₁ + (1−ν₂²)/E₂ (a rigid wall: E* = E/(1−ν²)).
    ///
    /// # Errors
    /// E* not positive or not finite.
    pub fn new(effective_young: f64) -> Result<Self, ParameterError> {
        Ok(Self {
            effective_young: params::positive("effective modulus E*", effective_young)?,
        })
    }

    /// For a contact between two materials.
    ///
    /// # Errors
    /// Never for validated materials; kept fallible for symmetry.
    pub fn between(a: &Material, b: &Material) -> Result<Self, ParameterError> {
        Self::new(a.pair(b).effective_young)
    }

    /// A sphere of `material` against a rigid wall: E* = E/(1 − ν²).
    ///
    /// # Errors
    /// Never for a validated material.
    pub fn against_rigid(material: &Material) -> Result<Self, ParameterError> {
        Self::new(material.young() / (1.0 - material.poisson() * material.poisson()))
    }

    /// E*.
    #[must_use]
    pub fn effective_young(&self) -> f64 {
        self.effective_young
    }

    /// A = (4/3) E* √R*.
    #[inline]
    #[must_use]
    pub fn prefactor(&self, pair: &PairProperties) -> f64 {
        4.0 / 3.0 * self.effective_young * pair.effective_radius.sqrt()
    }

    /// Peak overlap of a head-on elastic impact at `speed`: ξ_max = (15 m* v²/(16 E* √R*))^{2/5}.
    #[must_use]
    pub fn peak_overlap(&self, pair: &PairProperties, speed: f64) -> f64 {
        (1.25 * pair.effective_mass * speed * speed / self.prefactor(pair)).powf(0.4)
    }

    /// Peak force A ξ_max^{3/2}.
    #[must_use]
    pub fn peak_force(&self, pair: &PairProperties, speed: f64) -> f64 {
        self.prefactor(pair) * self.peak_overlap(pair, speed).powf(1.5)
    }
}

impl NormalLaw for Hertz {
    #[inline(always)]
    fn normal_force(&self, overlap: f64, _rate: f64, pair: &PairProperties) -> f64 {
        self.prefactor(pair) * overlap * overlap.sqrt()
    }

    #[inline]
    fn elastic_energy(&self, overlap: f64, pair: &PairProperties) -> f64 {
        0.4 * self.prefactor(pair) * overlap * overlap * overlap.sqrt()
    }

    fn contact_time(&self, pair: &PairProperties, speed: f64) -> Option<f64> {
        (speed > 0.0 && speed.is_finite())
            .then(|| HERTZ_TIME_FACTOR * self.peak_overlap(pair, speed) / speed)
    }

    /// k = dF/dξ = (3/2) A √ξ = 2 E* √(R* ξ).
    fn stiffness(&self, overlap: f64, pair: &PairProperties) -> Stiffness {
        Stiffness::normal(1.5 * self.prefactor(pair) * overlap.max(0.0).sqrt(), 0.0)
    }
}

/// Hertz with Kuwabara–Kono dissipation: F = max(0, A ξ^{3/2} + B √ξ ξ̇), B = (3/2) A τ_d.
///
/// τ_d is the dissipative constant (a time, "A" in Brilliantov et al.), so the law reads
/// F = m* ρ (ξ^{3/2} + (3/2) τ_d √ξ ξ̇) with ρ = A/m*. The force is clipped at zero: the bodies
/// separate when it vanishes, which is the model whose restitution the series of
/// [`viscoelastic_restitution_series`] describes; e then falls with impact speed,
/// 1 − e ∝ v^{1/5}.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzKuwabaraKono {
    elastic: Hertz,
    dissipative_time: f64,
}

impl HertzKuwabaraKono {
    /// With effective modulus E* and dissipative constant τ_d ≥ 0.
    ///
    /// # Errors
    /// E* not positive, τ_d negative, or non-finite values.
    pub fn new(effective_young: f64, dissipative_time: f64) -> Result<Self, ParameterError> {
        Ok(Self {
            elastic: Hertz::new(effective_young)?,
            dissipative_time: params::non_negative("dissipative constant τ_d", dissipative_time)?,
        })
    }

    /// The τ_d that gives restitution `e` to a pair at impact speed `speed`, from an accurate
    /// integration of the dimensionless collision (see [`viscoelastic_restitution`]).
    ///
    /// # Errors
    /// e outside (0, 1], non-positive speed or E*, or an e too small to reach.
    pub fn fitted(
        effective_young: f64,
        pair: &PairProperties,
        restitution: f64,
        speed: f64,
    ) -> Result<Self, ParameterError> {
        let e = super::restitution(restitution)?;
        let v = params::positive("reference speed", speed)?;
        let elastic = Hertz::new(effective_young)?;
        let kappa = fit_kappa(e).ok_or_else(|| ParameterError::Inconsistent {
            what: format!("restitution {e} is below what the Kuwabara–Kono law can reach"),
        })?;
        let rho = elastic.prefactor(pair) / pair.effective_mass;
        let tau = kappa / (1.5 * rho.powf(0.4) * v.powf(0.2));
        Ok(Self {
            elastic,
            dissipative_time: tau,
        })
    }

    /// The elastic part.
    #[must_use]
    pub fn elastic(&self) -> Hertz {
        self.elastic
    }

    /// τ_d.
    #[must_use]
    pub fn dissipative_time(&self) -> f64 {
        self.dissipative_time
    }

    /// The dimensionless dissipation κ = β v^{1/5}, β = (3/2) τ_d ρ^{2/5}, ρ = A/m*: the one
    /// number e depends on.
    #[must_use]
    pub fn dissipation(&self, pair: &PairProperties, speed: f64) -> f64 {
        let rho = self.elastic.prefactor(pair) / pair.effective_mass;
        1.5 * self.dissipative_time * rho.powf(0.4) * speed.powf(0.2)
    }
}

impl NormalLaw for HertzKuwabaraKono {
    #[inline(always)]
    fn normal_force(&self, overlap: f64, rate: f64, pair: &PairProperties) -> f64 {
        let a = self.elastic.prefactor(pair);
        (a * overlap.sqrt() * (overlap + 1.5 * self.dissipative_time * rate)).max(0.0)
    }

    #[inline]
    fn elastic_energy(&self, overlap: f64, pair: &PairProperties) -> f64 {
        self.elastic.elastic_energy(overlap, pair)
    }

    fn contact_time(&self, pair: &PairProperties, speed: f64) -> Option<f64> {
        self.elastic.contact_time(pair, speed)
    }

    /// The elastic k = (3/2) A √ξ and the dashpot γ = ∂F/∂ξ̇ = (3/2) A τ_d √ξ.
    fn stiffness(&self, overlap: f64, pair: &PairProperties) -> Stiffness {
        let root = overlap.max(0.0).sqrt();
        let a = self.elastic.prefactor(pair);
        Stiffness::normal(1.5 * a * root, 1.5 * a * self.dissipative_time * root)
    }
}

/// The series e = 1 − C₁ κ + C₂ κ² (C₁ = 1.15344, C₂ = 0.79826) for the restitution of
/// viscoelastic spheres at dissipation κ = β v^{1/5} (docs/references.md §1; Schwager & Pöschel).
#[must_use]
pub fn viscoelastic_restitution_series(kappa: f64) -> f64 {
    1.0 - 1.15344 * kappa + 0.79826 * kappa * kappa
}

/// Restitution of the clipped Kuwabara–Kono law at dissipation κ, by RK4 integration of the
/// dimensionless collision x'' = −√x (x + κ x'), x(0) = 0, x'(0) = 1, until the force vanishes.
///
/// Lengths are in units of (v²/ρ)^{2/5} and times of that over v, so e depends on κ alone.
/// The step 10⁻⁴ (≈ 3·10⁴ steps per contact) gives e to better than 10⁻⁸.
#[must_use]
pub fn viscoelastic_restitution(kappa: f64) -> f64 {
    let kappa = kappa.max(0.0);
    let accel = |x: f64, v: f64| -> f64 {
        let x = x.max(0.0);
        (-x.sqrt() * (x + kappa * v)).min(0.0)
    };
    let h = 1e-4;
    let (mut x, mut v) = (0.0f64, 1.0f64);
    // The force is zero at x = 0; it becomes positive at once, so start after one step.
    for step in 0..10_000_000u32 {
        let (k1x, k1v) = (v, accel(x, v));
        let (k2x, k2v) = (
            v + 0.5 * h * k1v,
            accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v),
        );
        let (k3x, k3v) = (
            v + 0.5 * h * k2v,
            accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v),
        );
        let (k4x, k4v) = (v + h * k3v, accel(x + h * k3x, v + h * k3v));
        let xn = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        let vn = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        // The contact ends where x + κ x' (the force's sign) or x itself turns negative.
        let g0 = x + kappa * v;
        let g1 = xn + kappa * vn;
        if step > 0 && (g1 <= 0.0 || xn <= 0.0) {
            let s = if g1 <= 0.0 {
                g0 / (g0 - g1)
            } else {
                x / (x - xn)
            };
            return -(v + s * (vn - v));
        }
        x = xn;
        v = vn;
    }
    0.0
}

/// κ with `viscoelastic_restitution(κ) = e` (bisection; e(κ) decreases from 1 at κ = 0).
fn fit_kappa(e: f64) -> Option<f64> {
    if e >= 1.0 {
        return Some(0.0);
    }
    let mut hi = 0.1;
    while viscoelastic_restitution(hi) > e {
        hi *= 2.0;
        if hi > 1e3 {
            return None;
        }
    }
    let mut lo = 0.0;
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if viscoelastic_restitution(mid) > e {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_factor_matches_the_common_prefactor() {
        // docs/references.md §3: t_c = 2.868 (m*²/(R* E*² v))^{1/5}; with ξ_max substituted our
        // factor gives 2.9433 (15/16)^{2/5} = 2.8683.
        assert!((HERTZ_TIME_FACTOR * (15.0f64 / 16.0).powf(0.4) - 2.868).abs() < 5e-4);
    }

    #[test]
    fn elastic_collision_energy_balance() {
        // ½ m* v² = (2/5) F_max ξ_max (docs/references.md §3).
        let law = Hertz::new(2e9).unwrap();
        let pair = PairProperties::new(0.3, 0.02, 0.5, 0.03);
        let v = 1.7;
        let lhs = 0.5 * pair.effective_mass * v * v;
        let rhs = 0.4 * law.peak_force(&pair, v) * law.peak_overlap(&pair, v);
        assert!((lhs - rhs).abs() < 1e-12 * lhs);
    }

    #[test]
    fn restitution_follows_the_series_at_small_dissipation() {
        // The series runs in powers of √κ; with the force-free end of contact (delayed
        // recovery, Schwager & Pöschel 2008) the first term beyond C₂κ² is of order κ^{5/2}
        // with a coefficient ≈ 0.2, so the gap must shrink like κ^{5/2}.
        for kappa in [0.005, 0.01, 0.02] {
            let e = viscoelastic_restitution(kappa);
            let s = viscoelastic_restitution_series(kappa);
            assert!(
                (e - s).abs() < 0.3 * kappa.powf(2.5),
                "κ = {kappa}: {e} vs {s}"
            );
        }
        assert!((viscoelastic_restitution(0.0) - 1.0).abs() < 1e-8);
    }

    #[test]
    fn fit_reproduces_the_target() {
        let pair = PairProperties::wall(1e-3, 2.5e-3);
        for e in [0.2, 0.5, 0.9] {
            let law = HertzKuwabaraKono::fitted(100e9, &pair, e, 3.9).unwrap();
            let got = viscoelastic_restitution(law.dissipation(&pair, 3.9));
            assert!((got - e).abs() < 1e-9, "{e}: {got}");
        }
        assert!(HertzKuwabaraKono::fitted(1e9, &pair, 0.0, 1.0).is_err());
        assert!(
            HertzKuwabaraKono::new(1e9, -1.0)
                .unwrap_err()
                .to_string()
                .contains("τ_d")
        );
    }
}

//! The Cundall–Strack tangential spring with a Coulomb cap, and its pairing with a normal law.

use granular_core::{ParameterError, Spinning, Vector, params};

use super::{ContactForce, Kinematics, NormalLaw, PairProperties, Response, Stiffness};

/// Stiffness of the tangential spring.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TangentialStiffness {
    /// A constant k_t (with a linear normal law, k_t/k_n = 2/7 makes the tangential and
    /// normal periods of a sphere equal; Mindlin gives 2(1−ν)/(2−ν)).
    Constant(f64),
    /// Mindlin's no-slip stiffness k_t = 8 G* √(R* ξ) for Hertzian contacts, with
    /// 1/G* = (2−ν₁)/G₁ + (2−ν₂)/G₂.
    Mindlin(f64),
}

/// Cundall–Strack tangential spring: f_t = f_e − γ_t g_t, with the elastic part f_e built up
/// incrementally from the tangential slip velocity g_t, df_e = −k_t g_t dt, and the total
/// capped by Coulomb: |f_t| ≤ μ_s f_n while sticking, μ_d f_n while sliding.
///
/// The history is the elastic force itself, kept in the contact plane: each step it is
/// projected on the current tangent plane and rescaled to its former length, so it turns with
/// the contact instead of shrinking. Growing the force incrementally (rather than as k_t(ξ)
/// times a stored displacement) means a stiffening Mindlin spring does not create energy.
///
/// Sliding starts when the trial force exceeds μ_s f_n; the force is then held at μ_d f_n, and
/// sticking resumes once the trial force falls below μ_d f_n (the lecture's static and
/// dynamic friction).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CundallStrack {
    stiffness: TangentialStiffness,
    damping: f64,
    damping_per_mass: f64,
    // Whether either dashpot is non-zero.
    damped: bool,
    mu_static: f64,
    mu_dynamic: f64,
}

impl CundallStrack {
    /// With tangential stiffness, Coulomb coefficients μ_s ≥ μ_d ≥ 0 and no tangential
    /// damping.
    ///
    /// # Errors
    /// Stiffness not positive, μ negative, μ_d > μ_s, or non-finite values.
    pub fn new(
        stiffness: TangentialStiffness,
        mu_static: f64,
        mu_dynamic: f64,
    ) -> Result<Self, ParameterError> {
        match stiffness {
            TangentialStiffness::Constant(k) => {
                params::positive("tangential stiffness k_t", k)?;
            }
            TangentialStiffness::Mindlin(g) => {
                params::positive("effective shear modulus G*", g)?;
            }
        }
        let mu_s = params::non_negative("static friction μ_s", mu_static)?;
        let mu_d = params::non_negative("dynamic friction μ_d", mu_dynamic)?;
        if mu_d > mu_s {
            return Err(ParameterError::Inconsistent {
                what: format!(
                    "dynamic friction μ_d = {mu_d} must not exceed static friction μ_s = {mu_s}"
                ),
            });
        }
        Ok(Self {
            stiffness,
            damping: 0.0,
            damping_per_mass: 0.0,
            damped: false,
            mu_static: mu_s,
            mu_dynamic: mu_d,
        })
    }

    /// With a viscous tangential dashpot γ_t (absolute) plus γ_tm per unit effective mass
    /// (LAMMPS's γ_t).
    ///
    /// # Errors
    /// Negative or non-finite values.
    pub fn with_damping(
        mut self,
        damping: f64,
        damping_per_mass: f64,
    ) -> Result<Self, ParameterError> {
        self.damping = params::non_negative("tangential damping γ_t", damping)?;
        self.damping_per_mass =
            params::non_negative("tangential damping per mass", damping_per_mass)?;
        self.damped = self.damping > 0.0 || self.damping_per_mass > 0.0;
        Ok(self)
    }

    /// μ_s.
    #[must_use]
    pub fn mu_static(&self) -> f64 {
        self.mu_static
    }

    /// μ_d.
    #[must_use]
    pub fn mu_dynamic(&self) -> f64 {
        self.mu_dynamic
    }

    /// k_t at overlap ξ.
    #[inline(always)]
    #[must_use]
    pub fn stiffness_at(&self, overlap: f64, pair: &PairProperties) -> f64 {
        match self.stiffness {
            TangentialStiffness::Constant(k) => k,
            TangentialStiffness::Mindlin(g) => 8.0 * g * (pair.effective_radius * overlap).sqrt(),
        }
    }
}

/// Per-contact state of the tangential spring.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TangentialHistory<V> {
    /// Elastic tangential force on the first body.
    pub spring: V,
    /// Whether the contact slides (then μ_d caps it).
    pub sliding: bool,
}

/// A normal law with a Cundall–Strack tangential spring. Needs rotating particles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frictional<N> {
    /// The normal law.
    pub normal: N,
    /// The tangential law.
    pub tangential: CundallStrack,
}

impl<N: NormalLaw> Frictional<N> {
    /// `normal` with `tangential`.
    #[must_use]
    pub fn new(normal: N, tangential: CundallStrack) -> Self {
        Self { normal, tangential }
    }
}

impl<V: Vector, N: NormalLaw> ContactForce<V, Spinning> for Frictional<N> {
    type History = TangentialHistory<V>;
    const TANGENTIAL: bool = true;

    #[inline(always)]
    fn force(&self, c: &Kinematics<V>, h: &mut TangentialHistory<V>, dt: f64) -> Response<V> {
        let t = &self.tangential;
        let fn_ = self.normal.normal_force(c.overlap, c.rate, &c.pair);
        let n = c.normal;
        // Turn the stored force into the current tangent plane, keeping its length: project,
        // then rescale. The rescale is never skipped: a projection alone shortens the force by
        // δθ²/2 per step, ≈ π δθ per rotation of a rolling contact. With q = (f·n)²/|f|²
        // (sin² of the turn) the factor is 1/√(1 − q) = 1 + u, u = q/2 + 3q²/8 + 5q³/16 + …:
        // for the small turns of a step (q < 10⁻⁴) the series, whose first neglected term
        // 35q⁴/128 is below 3e-17, keeps u to its own relative precision — a factor rounded to
        // the grid of doubles near 1 would repeat the same rounding step after step at a
        // steady turn, a bias of up to 10⁻¹⁶ per step — and costs no square root. 1/|f|²
        // depends on the history alone, so its division does not wait for the normal.
        // A new or unturned spring (f·n = 0) gets q = 0 and keeps f exactly; the floor on
        // |f|² keeps q finite for a zero spring, so no branch tests for either.
        let mut spring = h.spring;
        let inv_old = 1.0 / spring.length_squared().max(f64::MIN_POSITIVE);
        let along = spring.dot(n);
        spring -= n * along;
        let q = along * along * inv_old;
        spring = if q < 1e-4 {
            spring + spring * (q * (0.5 + q * (0.375 + q * 0.3125)))
        } else if q < 1.0 {
            spring * (1.0 / (1.0 - q).sqrt())
        } else {
            V::ZERO
        };
        let g = c.tangential_velocity;
        spring -= g * (t.stiffness_at(c.overlap, &c.pair) * dt);
        let gamma = t.damping + t.damping_per_mass * c.pair.effective_mass;
        // Without a dashpot (LAMMPS's dampflag 0) the force is the spring itself: the test is
        // on a constant of the law, so the branch predicts.
        let mut ft = if t.damped { spring - g * gamma } else { spring };
        let load = fn_.max(0.0);
        let trial = ft.length_squared();
        let static_cap = t.mu_static * load;
        let dynamic_cap = t.mu_dynamic * load;
        let sliding = if h.sliding {
            trial > dynamic_cap * dynamic_cap
        } else {
            trial > static_cap * static_cap
        };
        if sliding {
            // Hold the force at μ_d f_n and put the spring where that force leaves it.
            ft = if trial > 0.0 {
                ft * (dynamic_cap / trial.sqrt())
            } else {
                V::ZERO
            };
            spring = ft + g * gamma;
        }
        *h = TangentialHistory { spring, sliding };
        Response {
            normal: fn_,
            tangential: ft,
            rolling_torque: V::Angular::default(),
        }
    }

    fn elastic_energy(&self, overlap: f64, pair: &PairProperties, h: &TangentialHistory<V>) -> f64 {
        let kt = self.tangential.stiffness_at(overlap, pair);
        let spring = if kt > 0.0 {
            0.5 * h.spring.length_squared() / kt
        } else {
            0.0
        };
        self.normal.elastic_energy(overlap, pair) + spring
    }

    fn contact_time(&self, pair: &PairProperties, speed: f64) -> Option<f64> {
        self.normal.contact_time(pair, speed)
    }

    fn stiffness(&self, overlap: f64, pair: &PairProperties) -> Stiffness {
        let t = &self.tangential;
        Stiffness {
            tangential: t.stiffness_at(overlap.max(0.0), pair),
            tangential_damping: t.damping + t.damping_per_mass * pair.effective_mass,
            ..self.normal.stiffness(overlap, pair)
        }
    }

    #[inline]
    fn swap_bodies(h: TangentialHistory<V>) -> TangentialHistory<V> {
        // The spring force on the other body is the opposite one.
        TangentialHistory {
            spring: -h.spring,
            sliding: h.sliding,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::law::{LinearSpringDashpot, LinearVariant};
    use glam::DVec3;

    fn law(mu_s: f64, mu_d: f64) -> Frictional<LinearSpringDashpot> {
        Frictional::new(
            LinearSpringDashpot::new(100.0, 0.0, LinearVariant::Tensile).unwrap(),
            CundallStrack::new(TangentialStiffness::Constant(10.0), mu_s, mu_d).unwrap(),
        )
    }

    fn kin(g: DVec3) -> Kinematics<DVec3> {
        Kinematics {
            normal: DVec3::Z,
            overlap: 0.01,
            rate: 0.0,
            tangential_velocity: g,
            relative_spin: DVec3::ZERO,
            pair: PairProperties::new(1.0, 1.0, 1.0, 1.0),
        }
    }

    #[test]
    fn static_then_dynamic_cap() {
        // f_n = k ξ = 1. μ_s = 0.5, μ_d = 0.3: the spring (k_t = 10) grows by 10·g·dt = 0.1
        // per step until it passes 0.5, then slides at 0.3.
        let l = law(0.5, 0.3);
        let mut h = TangentialHistory::default();
        let mut forces = Vec::new();
        for _ in 0..8 {
            let r = <Frictional<_> as ContactForce<DVec3, Spinning>>::force(
                &l,
                &kin(DVec3::X),
                &mut h,
                0.01,
            );
            forces.push(-r.tangential.x);
        }
        let expect = [0.1, 0.2, 0.3, 0.4, 0.5, 0.3, 0.3, 0.3];
        for (f, e) in forces.iter().zip(expect) {
            assert!((f - e).abs() < 1e-12, "{forces:?}");
        }
        assert!(h.sliding);
        // Reversing the slip unloads the spring: the contact sticks again.
        let r = <Frictional<_> as ContactForce<DVec3, Spinning>>::force(
            &l,
            &kin(-DVec3::X),
            &mut h,
            0.01,
        );
        assert!((r.tangential.x + 0.2).abs() < 1e-12 && !h.sliding);
    }

    #[test]
    fn history_turns_with_the_contact() {
        let l = law(1.0, 1.0);
        let mut h = TangentialHistory {
            spring: DVec3::new(0.3, 0.0, 0.0),
            sliding: false,
        };
        // The normal turns by 10° in the x–z plane; the spring keeps its length 0.3 and
        // becomes perpendicular to the new normal.
        let a = 10f64.to_radians();
        let mut c = kin(DVec3::ZERO);
        c.normal = DVec3::new(a.sin(), 0.0, a.cos());
        let r = <Frictional<_> as ContactForce<DVec3, Spinning>>::force(&l, &c, &mut h, 0.01);
        assert!((r.tangential.length() - 0.3).abs() < 1e-12);
        assert!(r.tangential.dot(c.normal).abs() < 1e-12);
    }

    #[test]
    fn rejects_inconsistent_friction() {
        let e = CundallStrack::new(TangentialStiffness::Constant(1.0), 0.3, 0.5).unwrap_err();
        assert!(e.to_string().contains("0.5"), "{e}");
        assert!(CundallStrack::new(TangentialStiffness::Constant(0.0), 0.3, 0.2).is_err());
        assert!(CundallStrack::new(TangentialStiffness::Mindlin(1.0), -0.1, -0.2).is_err());
    }
}

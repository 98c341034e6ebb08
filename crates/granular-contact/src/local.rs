//! One contact alone: its Delassus block and the exact solution of its Signorini–Coulomb
//! problem.

use granular_core::Vector;

use crate::graph::{CoulombCone, Local};

/// The Delassus block W of one contact: how an impulse r at the contact changes the
/// contact-point velocity, Δu = W r.
///
/// For disks and spheres with isotropic inertia the 2×2 (2D) or 3×3 (3D) block is exactly
/// W = w_n n⊗n + w_t (I − n⊗n): an impulse through the centres does not spin the bodies, and
/// a tangential one spins both by the same lever arm, so the normal and tangential parts
/// decouple (docs/theory.md derives it). With m the masses, a the radii and I the moments
/// of inertia,
///
/// w_n = 1/m_i + 1/m_j,  w_t = w_n + a_i²/I_i + a_j²/I_j.
///
/// ```
/// use granular_contact::Delassus;
/// // A solid disk (q = 1/2, m = 1, a = 1) on a fixed wall: w_n = 1, w_t = 1 + 1/q = 3.
/// let w = Delassus::between(1.0, 1.0, 2.0, 0.0, 0.0, 0.0);
/// assert_eq!((w.normal(), w.tangent()), (1.0, 3.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Delassus {
    normal: f64,
    tangent: f64,
}

impl Delassus {
    /// The block of a contact between body i and body j, from their inverse masses, radii
    /// (lever arms) and inverse moments of inertia (0 for an immovable body or a wall, and
    /// for spinless bodies).
    #[inline]
    #[must_use]
    pub fn between(
        inv_mass_i: f64,
        arm_i: f64,
        inv_inertia_i: f64,
        inv_mass_j: f64,
        arm_j: f64,
        inv_inertia_j: f64,
    ) -> Self {
        let normal = inv_mass_i + inv_mass_j;
        Self {
            normal,
            tangent: normal + arm_i * arm_i * inv_inertia_i + arm_j * arm_j * inv_inertia_j,
        }
    }

    /// The block w_n n⊗n + w_t (I − n⊗n) of these compliances.
    #[inline]
    #[must_use]
    pub(crate) fn from_compliances(normal: f64, tangent: f64) -> Self {
        Self { normal, tangent }
    }

    /// Normal compliance w_n.
    #[inline]
    #[must_use]
    pub fn normal(&self) -> f64 {
        self.normal
    }

    /// Tangential compliance w_t.
    #[inline]
    #[must_use]
    pub fn tangent(&self) -> f64 {
        self.tangent
    }

    /// W r.
    #[inline]
    #[must_use]
    pub fn apply<V: Vector>(&self, r: Local<V>) -> Local<V> {
        Local {
            normal: self.normal * r.normal,
            tangent: r.tangent * self.tangent,
        }
    }
}

/// Solves the one-contact problem u = W r + q, (u, r) on the Signorini–Coulomb graph of
/// `cone`, exactly.
///
/// `q` is the contact velocity the bodies would have without this contact's impulse (in the
/// Newton law, already shifted by e U_k). With the decoupled block of [`Delassus`] the
/// solution is unique and in closed form (w_n > 0 is required):
///
/// - q_n ≥ 0: the contact opens, r = 0;
/// - otherwise r_n = −q_n/w_n (u_n = 0), and the contact sticks, r_t = −q_t/w_t, if that
///   impulse lies in the cone, |q_t| ≤ μ w_t r_n;
/// - else it slides: r_t = −μ r_n q_t/|q_t|, against the slip u_t = q_t (1 − μ w_t r_n/|q_t|).
///
/// ```
/// use granular_contact::{solve_local, CoulombCone, Delassus, Local};
/// use granular_core::{Friction, glam::DVec2};
/// let w = Delassus::between(1.0, 1.0, 2.0, 0.0, 0.0, 0.0);
/// let cone = CoulombCone::new(Friction::new(0.2)?);
/// let q = Local { normal: -1.0, tangent: DVec2::new(1.0, 0.0) };
/// let r = solve_local(w, q, cone);
/// let u = w.apply(r) + q;
/// assert!(cone.residual(u, r, 1.0) < 1e-15 && u.tangent.x > 0.0); // it slides
/// # Ok::<(), granular_core::ParameterError>(())
/// ```
#[inline]
#[must_use]
pub fn solve_local<V: Vector>(w: Delassus, q: Local<V>, cone: CoulombCone) -> Local<V> {
    if q.normal >= 0.0 {
        return Local::ZERO;
    }
    let normal = -q.normal / w.normal;
    let bound = cone.mu() * normal;
    let slip = q.tangent.length();
    let tangent = if slip <= bound * w.tangent {
        q.tangent * (-1.0 / w.tangent)
    } else {
        q.tangent * (-bound / slip)
    };
    Local { normal, tangent }
}

/// The normal part of [`solve_local`] alone, for frictionless contacts: r_n = max(0, −q_n/w_n).
#[inline]
#[must_use]
pub fn solve_local_normal(w_normal: f64, q_normal: f64) -> f64 {
    (-q_normal / w_normal).max(0.0)
}

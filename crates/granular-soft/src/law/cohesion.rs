//! Cohesion: a constant pull while bodies touch, the Derjaguin–Muller–Toporov (DMT) limit of
//! adhesive elastic spheres.

use core::f64::consts::PI;

use granular_core::{ParameterError, Spin, Vector, params};

use super::{ContactForce, Kinematics, PairProperties, Response, Stiffness};

/// A contact law `L` plus the DMT adhesion of work of adhesion w (surface energy per area
/// of the interface, w = 2γ for like surfaces): while the bodies overlap, the normal force is
/// that of `L` minus the constant pull
///
/// F_adh = 2π w R*,
///
/// and nothing once they part (no neck at negative overlap: the DMT limit of stiff, small
/// spheres, Tabor parameter ≪ 1). A contact loaded in tension F then holds at the overlap
/// where L gives F_adh − F, so it pulls off at F = F_adh, the DMT pull-off force (the JKR
/// limit of soft, large spheres pulls off at (3/2) π w R* instead, through a neck this law
/// has not). Coulomb friction in `L` sees the load of `L`'s own normal force, adhesion
/// included in the contact's compression.
///
/// The adhesion adds −F_adh ξ to the contact's stored energy: continuous at contact, so an
/// elastic law with a pull still conserves energy.
///
/// ```
/// use granular_soft::law::{ConstantPull, ContactForce, Hertz, Kinematics, PairProperties};
/// use glam::DVec3;
/// let law = ConstantPull::dmt(Hertz::new(1e7)?, 0.05)?;
/// // Two spheres of radius 1 mm: R* = 0.5 mm, F_adh = 2π · 0.05 · 5e-4 ≈ 1.57e-4 N.
/// let pair = PairProperties::new(1e-5, 1e-3, 1e-5, 1e-3);
/// assert!((law.pull(&pair) - 2.0 * std::f64::consts::PI * 0.05 * 5e-4).abs() < 1e-18);
/// # Ok::<(), granular_core::ParameterError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantPull<L> {
    law: L,
    work_of_adhesion: f64,
}

impl<L> ConstantPull<L> {
    /// `law` with the DMT pull of work of adhesion w ≥ 0 (J/m²).
    ///
    /// # Errors
    /// w negative or not finite.
    pub fn dmt(law: L, work_of_adhesion: f64) -> Result<Self, ParameterError> {
        Ok(Self {
            law,
            work_of_adhesion: params::non_negative("work of adhesion w", work_of_adhesion)?,
        })
    }

    /// The pull F_adh = 2π w R* of a pair.
    #[inline]
    #[must_use]
    pub fn pull(&self, pair: &PairProperties) -> f64 {
        2.0 * PI * self.work_of_adhesion * pair.effective_radius
    }

    /// The work of adhesion w.
    #[must_use]
    pub fn work_of_adhesion(&self) -> f64 {
        self.work_of_adhesion
    }

    /// The law the pull is added to.
    #[must_use]
    pub fn inner(&self) -> &L {
        &self.law
    }
}

impl<V: Vector, S: Spin, L: ContactForce<V, S>> ContactForce<V, S> for ConstantPull<L> {
    type History = L::History;
    const TANGENTIAL: bool = L::TANGENTIAL;
    const ROLLING: bool = L::ROLLING;
    const NECK: bool = L::NECK;

    #[inline(always)]
    fn force(&self, c: &Kinematics<V>, h: &mut L::History, dt: f64) -> Response<V> {
        let mut response = self.law.force(c, h, dt);
        response.normal -= self.pull(&c.pair);
        response
    }

    fn elastic_energy(&self, overlap: f64, pair: &PairProperties, h: &L::History) -> f64 {
        self.law.elastic_energy(overlap, pair, h) - self.pull(pair) * overlap
    }

    fn contact_time(&self, pair: &PairProperties, speed: f64) -> Option<f64> {
        self.law.contact_time(pair, speed)
    }

    /// The springs of `L`: a constant pull has none.
    fn stiffness(&self, overlap: f64, pair: &PairProperties) -> Stiffness {
        self.law.stiffness(overlap, pair)
    }

    fn neck(&self, pair: &PairProperties) -> f64 {
        self.law.neck(pair)
    }

    #[inline]
    fn swap_bodies(h: L::History) -> L::History {
        L::swap_bodies(h)
    }
}

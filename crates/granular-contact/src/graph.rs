//! The contact laws as graphs: Signorini's unilateral condition and Coulomb's friction, each
//! with its projection, its proximal map and its residual.
//!
//! A contact law of rigid bodies is not a function but a *graph*, a set of admissible pairs
//! (velocity, impulse). Each graph here comes with
//!
//! - the **projection** onto its set of admissible impulses,
//! - the **proximal map** `r ↦ Π(r − ρ u)`, whose fixed points are exactly the pairs on the
//!   graph (for every ρ > 0), and
//! - the **residual** `|r − Π(r − ρ u)|`, zero on the graph and nowhere else.
//!
//! Impulses and velocities at one contact are written in its frame as a [`Local`]: a normal
//! component along the contact normal and a tangential vector perpendicular to it (a line in
//! 2D, a plane in 3D), so one code serves both dimensions.

use core::ops::{Add, Mul, Neg, Sub};

use granular_core::{Friction, Vector};

/// A velocity or impulse at one contact: its normal component and its tangential part.
///
/// The tangential part is a vector of the ambient space perpendicular to the contact normal;
/// no tangent basis is needed because the laws of disks and spheres are isotropic in the
/// tangent plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Local<V> {
    /// Component along the contact normal (positive: separating velocity, repulsive impulse).
    pub normal: f64,
    /// Part perpendicular to the normal.
    pub tangent: V,
}

impl<V: Vector> Local<V> {
    /// The zero vector.
    pub const ZERO: Self = Self {
        normal: 0.0,
        tangent: V::ZERO,
    };

    /// Splits the ambient vector `x` along the unit normal `n`.
    #[inline]
    #[must_use]
    pub fn split(x: V, n: V) -> Self {
        let normal = x.dot(n);
        Self {
            normal,
            tangent: x - n * normal,
        }
    }

    /// The ambient vector `normal · n + tangent`.
    #[inline]
    #[must_use]
    pub fn join(self, n: V) -> V {
        n * self.normal + self.tangent
    }

    /// Euclidean length.
    #[inline]
    #[must_use]
    pub fn length(self) -> f64 {
        (self.normal * self.normal + self.tangent.length_squared()).sqrt()
    }

    /// Squared Euclidean length.
    #[inline]
    #[must_use]
    pub fn length_squared(self) -> f64 {
        self.normal * self.normal + self.tangent.length_squared()
    }

    /// True if both parts are finite.
    #[inline]
    #[must_use]
    pub fn is_finite(self) -> bool {
        self.normal.is_finite() && self.tangent.is_finite()
    }
}

impl<V: Vector> Add for Local<V> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self {
            normal: self.normal + o.normal,
            tangent: self.tangent + o.tangent,
        }
    }
}

impl<V: Vector> Sub for Local<V> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self {
            normal: self.normal - o.normal,
            tangent: self.tangent - o.tangent,
        }
    }
}

impl<V: Vector> Neg for Local<V> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self {
            normal: -self.normal,
            tangent: -self.tangent,
        }
    }
}

impl<V: Vector> Mul<f64> for Local<V> {
    type Output = Self;
    #[inline]
    fn mul(self, s: f64) -> Self {
        Self {
            normal: self.normal * s,
            tangent: self.tangent * s,
        }
    }
}

/// Signorini's graph: 0 ≤ u ⊥ r ≥ 0 between a normal velocity (or gap) u and a normal
/// impulse r.
///
/// Bodies may separate freely (u > 0, r = 0) or stay in contact pushing on each other
/// (u = 0, r ≥ 0); they may not pull, nor approach while in contact.
///
/// ```
/// use granular_contact::SignoriniGraph;
/// // Approaching at u = −2 with no impulse is off the graph; r = 1, u = 0 is on it.
/// assert!(SignoriniGraph.residual(-2.0, 0.0, 1.0) > 0.0);
/// assert_eq!(SignoriniGraph.residual(0.0, 1.0, 1.0), 0.0);
/// assert_eq!(SignoriniGraph.project(-3.0), 0.0);
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SignoriniGraph;

impl SignoriniGraph {
    /// Projection onto the admissible impulses ℝ₊.
    #[inline]
    #[must_use]
    pub fn project(self, r: f64) -> f64 {
        r.max(0.0)
    }

    /// Proximal map `Π_{ℝ₊}(r − ρ u)`: its fixed points are the pairs on the graph.
    #[inline]
    #[must_use]
    pub fn proximal(self, u: f64, r: f64, rho: f64) -> f64 {
        self.project(r - rho * u)
    }

    /// Natural-map residual `|r − Π_{ℝ₊}(r − ρ u)|` = |min(r, ρu)|, zero exactly on the graph.
    #[inline]
    #[must_use]
    pub fn residual(self, u: f64, r: f64, rho: f64) -> f64 {
        (r - self.proximal(u, r, rho)).abs()
    }
}

/// Coulomb's graph for a given normal impulse r_n: the tangential impulse lies in the disk
/// |r_t| ≤ μ r_n (an interval in 2D), and points against the slip velocity when the contact
/// slides (|r_t| = μ r_n, u_t = −λ r_t with λ ≥ 0); a sticking contact (u_t = 0) may carry any
/// impulse of the disk.
///
/// ```
/// use granular_contact::CoulombGraph;
/// use granular_core::{Friction, glam::DVec2};
/// let c = CoulombGraph::new(Friction::new(0.5)?);
/// // The friction interval for r_n = 2 is [−1, 1].
/// assert_eq!(c.project(DVec2::new(3.0, 0.0), 2.0), DVec2::new(1.0, 0.0));
/// // Sliding along +x with the impulse at the bound against it: on the graph.
/// assert_eq!(c.residual(DVec2::new(0.1, 0.0), DVec2::new(-1.0, 0.0), 2.0, 1.0), 0.0);
/// # Ok::<(), granular_core::ParameterError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoulombGraph {
    mu: f64,
}

impl CoulombGraph {
    /// The graph of friction coefficient μ.
    #[must_use]
    pub fn new(mu: Friction) -> Self {
        Self { mu: mu.get() }
    }

    /// The friction coefficient μ.
    #[must_use]
    pub fn mu(&self) -> f64 {
        self.mu
    }

    /// Projection of `tangent` onto the disk |r_t| ≤ μ max(r_n, 0).
    #[inline]
    #[must_use]
    pub fn project<V: Vector>(&self, tangent: V, normal_impulse: f64) -> V {
        let radius = self.mu * normal_impulse.max(0.0);
        let length = tangent.length();
        if length <= radius {
            tangent
        } else {
            tangent * (radius / length)
        }
    }

    /// Proximal map `Π_{D(μ r_n)}(r_t − ρ u_t)`.
    #[inline]
    #[must_use]
    pub fn proximal<V: Vector>(&self, u_t: V, r_t: V, normal_impulse: f64, rho: f64) -> V {
        self.project(r_t - u_t * rho, normal_impulse)
    }

    /// Residual `|r_t − Π_{D(μ r_n)}(r_t − ρ u_t)|`, zero exactly on the graph.
    #[inline]
    #[must_use]
    pub fn residual<V: Vector>(&self, u_t: V, r_t: V, normal_impulse: f64, rho: f64) -> f64 {
        (r_t - self.proximal(u_t, r_t, normal_impulse, rho)).length()
    }
}

/// What a contact does in a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ContactState {
    /// No impulse: the bodies separate or stay apart.
    Open,
    /// Impulse inside the cone (or no slip): the contact point does not slide.
    Sticking,
    /// Impulse on the cone's mantle, against the slip velocity.
    Sliding,
}

/// The Signorini–Coulomb law of one contact as one graph, through De Saxcé's bipotential:
/// the impulse r lies in the Coulomb cone K_μ = {|r_t| ≤ μ r_n} and the *modified* velocity
/// û = (u_n + μ|u_t|, u_t) lies in the dual cone, orthogonal to r. Then
/// r = Π_{K_μ}(r − ρ û) for any ρ > 0 is the whole law — Signorini, stick and slip — in one
/// fixed point. In 2D the cone is a wedge of the (n, t) plane, in 3D the isotropic circular
/// cone.
///
/// ```
/// use granular_contact::{CoulombCone, Local};
/// use granular_core::{Friction, glam::DVec3};
/// let cone = CoulombCone::new(Friction::new(1.0)?);
/// // A point far outside the cone projects onto its mantle: |r_t| = μ r_n.
/// let r = cone.project(Local { normal: 0.0, tangent: DVec3::new(2.0, 0.0, 0.0) });
/// assert!((r.normal - 1.0).abs() < 1e-15 && (r.tangent.x - 1.0).abs() < 1e-15);
/// # Ok::<(), granular_core::ParameterError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoulombCone {
    /// The friction disk of each normal impulse: the cone's sections.
    sections: CoulombGraph,
}

impl CoulombCone {
    /// μ = 0: the normal half-line, Signorini alone.
    pub const FRICTIONLESS: Self = Self {
        sections: CoulombGraph { mu: 0.0 },
    };

    /// The cone of friction coefficient μ (μ = 0: the normal half-line, Signorini alone).
    #[must_use]
    pub fn new(mu: Friction) -> Self {
        Self {
            sections: CoulombGraph::new(mu),
        }
    }

    /// The friction coefficient μ.
    #[must_use]
    pub fn mu(&self) -> f64 {
        self.sections.mu
    }

    /// Euclidean projection onto K_μ: itself inside, zero in the polar cone, and onto the
    /// mantle in between.
    #[inline]
    #[must_use]
    pub fn project<V: Vector>(&self, x: Local<V>) -> Local<V> {
        let mu = self.mu();
        let t = x.tangent.length();
        if t <= mu * x.normal {
            x
        } else if mu * t <= -x.normal {
            Local::ZERO
        } else {
            let normal = (x.normal + mu * t) / (1.0 + mu * mu);
            Local {
                normal,
                tangent: x.tangent * (mu * normal / t),
            }
        }
    }

    /// De Saxcé's modified velocity û = (u_n + μ|u_t|, u_t).
    #[inline]
    #[must_use]
    pub fn de_saxce<V: Vector>(&self, u: Local<V>) -> Local<V> {
        Local {
            normal: u.normal + self.mu() * u.tangent.length(),
            tangent: u.tangent,
        }
    }

    /// Proximal map `Π_{K_μ}(r − ρ û)`.
    #[inline]
    #[must_use]
    pub fn proximal<V: Vector>(&self, u: Local<V>, r: Local<V>, rho: f64) -> Local<V> {
        self.project(r - self.de_saxce(u) * rho)
    }

    /// Residual `|r − Π_{K_μ}(r − ρ û)|`, zero exactly when (u, r) obeys Signorini and
    /// Coulomb.
    #[inline]
    #[must_use]
    pub fn residual<V: Vector>(&self, u: Local<V>, r: Local<V>, rho: f64) -> f64 {
        (r - self.proximal(u, r, rho)).length()
    }

    /// Alart–Curnier's residual: Signorini's on the normal part, then Coulomb's with the
    /// normal impulse it gives. Zero on the same pairs as [`residual`](Self::residual).
    #[must_use]
    pub fn alart_curnier_residual<V: Vector>(&self, u: Local<V>, r: Local<V>, rho: f64) -> f64 {
        let normal = SignoriniGraph.proximal(u.normal, r.normal, rho);
        let tangent = self.sections.proximal(u.tangent, r.tangent, normal, rho);
        (r - Local { normal, tangent }).length()
    }

    /// Distance of `r` from the cone (0 for an admissible impulse).
    #[inline]
    #[must_use]
    pub fn violation<V: Vector>(&self, r: Local<V>) -> f64 {
        (r - self.project(r)).length()
    }

    /// Classifies a pair on the graph: open without impulse; sticking when the impulse lies
    /// strictly inside the cone (the graph then forbids slip) or the slip is below
    /// `slip_tolerance`; sliding otherwise.
    #[inline]
    #[must_use]
    pub fn state<V: Vector>(&self, u: Local<V>, r: Local<V>, slip_tolerance: f64) -> ContactState {
        if r.normal <= 0.0 {
            ContactState::Open
        } else if r.tangent.length() < self.mu() * r.normal * (1.0 - 1e-9) {
            ContactState::Sticking
        } else if u.tangent.length() > slip_tolerance {
            ContactState::Sliding
        } else {
            ContactState::Sticking
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use granular_core::glam::{DVec2, DVec3};

    fn cone(mu: f64) -> CoulombCone {
        CoulombCone::new(Friction::new(mu).unwrap())
    }

    #[test]
    fn projection_onto_the_mantle_is_orthogonal() {
        // x − Π(x) must be normal to the mantle at Π(x): orthogonal to the generator (1, μ ê).
        let c = cone(0.7);
        let x = Local {
            normal: 0.3,
            tangent: DVec3::new(1.0, -2.0, 0.0),
        };
        let p = c.project(x);
        let t = p.tangent.length();
        assert!((t - 0.7 * p.normal).abs() < 1e-14);
        let d = x - p;
        let generator = Local {
            normal: 1.0,
            tangent: p.tangent / t * 0.7,
        };
        assert!((d.normal * generator.normal + d.tangent.dot(generator.tangent)).abs() < 1e-14);
        // Projections are idempotent.
        assert!((c.project(p) - p).length() < 1e-15);
    }

    #[test]
    fn polar_cone_projects_to_zero() {
        let c = cone(0.5);
        let x = Local {
            normal: -1.0,
            tangent: DVec2::new(0.0, 1.9),
        };
        assert_eq!(c.project(x), Local::ZERO);
        assert!((c.violation(x) - x.length()).abs() < 1e-15);
    }

    #[test]
    fn frictionless_cone_is_the_normal_half_line() {
        let c = cone(0.0);
        let p = c.project(Local {
            normal: 2.0,
            tangent: DVec2::new(3.0, 0.0),
        });
        assert_eq!(
            p,
            Local {
                normal: 2.0,
                tangent: DVec2::ZERO
            }
        );
    }
}

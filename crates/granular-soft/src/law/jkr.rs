//! Johnson–Kendall–Roberts adhesion: elastic spheres whose contact carries the surface
//! energy, with the neck that holds them together past zero overlap.

use core::f64::consts::PI;

use granular_core::{ParameterError, Spin, Vector, params};

use super::{ContactForce, HERTZ_TIME_FACTOR, Kinematics, PairProperties, Response, Stiffness};

/// Whether a JKR pair is joined by a contact (or its neck): set when the bodies first
/// touch (ξ ≥ 0), cleared when the neck snaps (ξ < ξ_c).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct NeckHistory {
    /// The pair is in contact, possibly through a neck at negative overlap.
    pub in_contact: bool,
}

/// The JKR normal force of adhesive elastic spheres (Johnson, Kendall & Roberts 1971), with
/// effective modulus E*, work of adhesion w (J/m², w = 2γ for like surfaces) and effective
/// radius R*. The contact radius a and the overlap ξ are related by
///
/// ξ = a²/R* − √(2π w a/E*),
///
/// and the normal force (positive when repulsive) is
///
/// F = 4E* a³/(3R*) − √(8π w E* a³).
///
/// A slow pull at imposed separation follows the stable branch (dξ/da > 0) through the
/// largest tension, the pull-off force F_c = (3/2) π w R* at ξ = −a²/(3R*), down to the
/// snap at dξ/da = 0: a_c³ = π w R*²/(8E*), ξ_c = −3a_c²/R* = −(3/4)(π² w² R*/E*²)^{1/3},
/// where the force is −(5/6) π w R* (docs/theory.md derives each). The law keeps a flag in
/// its history: the contact forms at ξ = 0 (a pair that has never touched feels nothing at
/// negative overlap) and breaks at ξ_c. At w = 0 it is Hertz's law.
///
/// The neck acts at negative overlap, so the law reports its reach
/// ([`ContactForce::neck`]) and the engine widens its neighbour lists by it.
///
/// ```
/// use granular_soft::law::{Jkr, PairProperties};
/// use std::f64::consts::PI;
/// let law = Jkr::new(1e7, 0.05)?;
/// let pair = PairProperties::new(1e-5, 1e-3, 1e-5, 1e-3);
/// // F_c = (3/2) π w R*, R* = 0.5 mm.
/// assert!((law.pull_off_force(&pair) - 1.5 * PI * 0.05 * 5e-4).abs() < 1e-18);
/// assert!(law.snap_overlap(&pair) < 0.0);
/// # Ok::<(), granular_core::ParameterError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jkr {
    effective_young: f64,
    work_of_adhesion: f64,
}

impl Jkr {
    /// With effective modulus E* > 0 and work of adhesion w ≥ 0.
    ///
    /// # Errors
    /// E* not positive, w negative, or either not finite.
    pub fn new(effective_young: f64, work_of_adhesion: f64) -> Result<Self, ParameterError> {
        Ok(Self {
            effective_young: params::positive("effective modulus E*", effective_young)?,
            work_of_adhesion: params::non_negative("work of adhesion w", work_of_adhesion)?,
        })
    }

    /// E*.
    #[must_use]
    pub fn effective_young(&self) -> f64 {
        self.effective_young
    }

    /// The work of adhesion w.
    #[must_use]
    pub fn work_of_adhesion(&self) -> f64 {
        self.work_of_adhesion
    }

    /// The pull-off force F_c = (3/2) π w R*, the largest tension the contact holds.
    #[must_use]
    pub fn pull_off_force(&self, pair: &PairProperties) -> f64 {
        1.5 * PI * self.work_of_adhesion * pair.effective_radius
    }

    /// The overlap ξ_c = −(3/4)(π² w² R*/E*²)^{1/3} < 0 at which the neck snaps under a
    /// pull at imposed separation.
    #[must_use]
    pub fn snap_overlap(&self, pair: &PairProperties) -> f64 {
        let (w, e) = (self.work_of_adhesion, self.effective_young);
        -0.75 * (PI * PI * w * w * pair.effective_radius / (e * e)).cbrt()
    }

    /// c = √(2π w/E*), the adhesive term of ξ(a) = a²/R* − c √a.
    fn neck_constant(&self) -> f64 {
        (2.0 * PI * self.work_of_adhesion / self.effective_young).sqrt()
    }

    /// √a on the stable branch for overlap ξ ≥ ξ_c: the largest root s of
    /// g(s) = s⁴/R* − c s − ξ. g is convex for s > 0, so Newton's method started where
    /// g ≥ 0 on the stable side descends monotonically onto the root. The start
    /// s₀ = (R* ξ⁺)^{1/4} + (R* c)^{1/3} has g(s₀) ≥ 0 (expand (u + v)⁴ ≥ u⁴ + 4uv³ + v⁴).
    fn root_contact_radius(&self, overlap: f64, radius: f64) -> f64 {
        let c = self.neck_constant();
        let mut s = (radius * overlap.max(0.0)).sqrt().sqrt() + (radius * c).cbrt();
        // Quadratic convergence needs a handful of steps; at the snap point the root is
        // double and the convergence linear, which 64 steps still take to roundoff.
        for _ in 0..64 {
            let s3 = s * s * s;
            let g = s3 * s / radius - c * s - overlap;
            let slope = 4.0 * s3 / radius - c;
            if g <= 0.0 || slope <= 0.0 {
                break;
            }
            let step = g / slope;
            s -= step;
            if step <= 1e-16 * s {
                break;
            }
        }
        s
    }

    /// The JKR force at overlap ξ on the stable branch (for ξ ≥ ξ_c), positive when
    /// repulsive.
    #[must_use]
    pub fn normal_force(&self, overlap: f64, pair: &PairProperties) -> f64 {
        let radius = pair.effective_radius;
        let s = self.root_contact_radius(overlap, radius);
        let s3 = s * s * s;
        // F = 4E* s⁶/(3R*) − √(8π w E*) s³, a = s².
        let k = (8.0 * PI * self.work_of_adhesion * self.effective_young).sqrt();
        s3 * (4.0 * self.effective_young * s3 / (3.0 * radius) - k)
    }

    /// G(a) = ∫ F dξ in terms of s = √a: (8E*/(15R*²)) s¹⁰ − (4E* c/(3R*)) s⁷ + (E* c²/2) s⁴.
    fn energy_primitive(&self, s: f64, radius: f64) -> f64 {
        let (e, c) = (self.effective_young, self.neck_constant());
        let s2 = s * s;
        let s4 = s2 * s2;
        8.0 * e * s4 * s4 * s2 / (15.0 * radius * radius)
            - 4.0 * e * c * s4 * s2 * s / (3.0 * radius)
            + 0.5 * e * c * c * s4
    }
}

impl<V: Vector, S: Spin> ContactForce<V, S> for Jkr {
    type History = NeckHistory;
    const TANGENTIAL: bool = false;
    const NECK: bool = true;

    #[inline]
    fn force(&self, c: &Kinematics<V>, h: &mut NeckHistory, _dt: f64) -> Response<V> {
        let none = Response {
            normal: 0.0,
            tangential: V::ZERO,
            rolling_torque: V::Angular::default(),
        };
        if c.overlap >= 0.0 {
            h.in_contact = true;
        } else if !h.in_contact || c.overlap < self.snap_overlap(&c.pair) {
            h.in_contact = false;
            return none;
        }
        Response {
            normal: self.normal_force(c.overlap, &c.pair),
            ..none
        }
    }

    /// ∫₀^ξ F dξ′: zero at the contact's formation (ξ = 0, a³ = R*²·2πw/E*), so the
    /// jump to −(4/3)π w R* at contact costs no energy; zero for a pair apart.
    fn elastic_energy(&self, overlap: f64, pair: &PairProperties, h: &NeckHistory) -> f64 {
        if overlap < 0.0 && !h.in_contact {
            return 0.0;
        }
        let radius = pair.effective_radius;
        let s = self.root_contact_radius(overlap, radius);
        let s_formed = (radius * self.neck_constant()).cbrt();
        self.energy_primitive(s, radius) - self.energy_primitive(s_formed, radius)
    }

    /// The elastic Hertz impact time of the same E* (adhesion only lengthens it).
    fn contact_time(&self, pair: &PairProperties, speed: f64) -> Option<f64> {
        let prefactor = 4.0 / 3.0 * self.effective_young * pair.effective_radius.sqrt();
        (speed > 0.0 && speed.is_finite()).then(|| {
            let peak = (1.25 * pair.effective_mass * speed * speed / prefactor).powf(0.4);
            HERTZ_TIME_FACTOR * peak / speed
        })
    }

    /// dF/dξ = (dF/ds)/(dξ/ds) = 2E* a (4s³/R* − 3c)/(4s³/R* − c), positive for ξ ≥ 0
    /// (2E* √(R* ξ) at w = 0, Hertz's); it diverges to −∞ at the snap, where no step
    /// limit follows from it (a negative stiffness is an instability, not an oscillation).
    fn stiffness(&self, overlap: f64, pair: &PairProperties) -> Stiffness {
        let radius = pair.effective_radius;
        let s = self.root_contact_radius(overlap, radius);
        let c = self.neck_constant();
        let q = 4.0 * s * s * s / radius;
        let k = 2.0 * self.effective_young * s * s * (q - 3.0 * c) / (q - c);
        Stiffness::normal(if k.is_nan() { 0.0 } else { k }, 0.0)
    }

    /// |ξ_c|: the neck holds the pair up to this gap.
    fn neck(&self, pair: &PairProperties) -> f64 {
        -self.snap_overlap(pair)
    }

    #[inline]
    fn swap_bodies(h: NeckHistory) -> NeckHistory {
        h
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;
    use granular_core::Spinless;

    fn force(law: &Jkr, overlap: f64, pair: PairProperties, h: &mut NeckHistory) -> f64 {
        let c = Kinematics {
            normal: DVec3::Z,
            overlap,
            rate: 0.0,
            tangential_velocity: DVec3::ZERO,
            relative_spin: DVec3::ZERO,
            pair,
        };
        <Jkr as ContactForce<DVec3, Spinless>>::force(law, &c, h, 0.0).normal
    }

    #[test]
    fn force_at_a_contact_radius_is_the_closed_form() {
        // Independent: pick a, evaluate ξ(a) and F(a) from the JKR relations directly.
        let (e, w, r) = (1e7, 0.05, 5e-4);
        let law = Jkr::new(e, w).unwrap();
        let pair = PairProperties::wall(1.0, r);
        let a_c = (PI * w * r * r / (8.0 * e)).cbrt();
        for &x in &[1.01, 1.1, 1.587, 2.0, 5.0, 30.0] {
            let a = a_c * x;
            let xi = a * a / r - (2.0 * PI * w * a / e).sqrt();
            let f = 4.0 * e * a * a * a / (3.0 * r) - (8.0 * PI * w * e * a * a * a).sqrt();
            let mut h = NeckHistory { in_contact: true };
            let got = force(&law, xi, pair, &mut h);
            // Roundoff of the root: a few ulps of the larger of the two terms of F.
            let scale = 4.0 * e * a * a * a / (3.0 * r);
            assert!((got - f).abs() < 1e-12 * scale, "a/a_c {x}: {got} vs {f}");
        }
    }

    #[test]
    #[allow(clippy::float_cmp)] // no force means exactly zero
    fn no_pull_before_contact_and_snap_past_the_neck() {
        let law = Jkr::new(1e7, 0.05).unwrap();
        let pair = PairProperties::wall(1.0, 5e-4);
        let xc = law.snap_overlap(&pair);
        let mut h = NeckHistory::default();
        assert_eq!(force(&law, 0.5 * xc, pair, &mut h), 0.0);
        assert!(force(&law, 0.0, pair, &mut h) < 0.0);
        assert!(h.in_contact);
        assert!(force(&law, 0.99 * xc, pair, &mut h) < 0.0);
        assert_eq!(force(&law, 1.01 * xc, pair, &mut h), 0.0);
        assert!(!h.in_contact);
        assert_eq!(force(&law, 0.5 * xc, pair, &mut h), 0.0);
    }
}

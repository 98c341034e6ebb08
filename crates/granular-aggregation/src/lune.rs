//! The exact 2D near-contact step: first exit from a lune.
//!
//! The walker at x has its nearest capture surface (a disc of radius c about a particle, or
//! the substrate line) at gap s, and every other capture surface farther than the safe
//! radius ρ > s. Brownian motion from x, stopped on leaving Ω = B(x, ρ) minus the obstacle,
//! exits either on the obstacle (the particle sticks there, exactly at contact) or on the
//! outer arc (the walk goes on from there). Ω is bounded by two circular arcs meeting at q₊
//! and q₋, so the Möbius map T(z) = (z − q₊)/(z − q₋) sends it to a wedge of opening θ with
//! its vertex at 0, and ζ = (e^{−iA} T)^{π/θ} to the upper half-plane, where the exit law
//! seen from a point is a Cauchy law on the real axis. Because x is the centre of the outer
//! circle, |x − q₊| = |x − q₋| and its image lies on the unit circle at ζ = e^{iβ}, so
//! the exit point is t = cos β + sin β tan(π(U − ½)): t > 0 on the obstacle, t < 0 on the
//! outer arc, and P(stick) = 1 − β/π. Mapping t back gives the exit point (derivation in
//! docs/theory.md).

use core::f64::consts::{PI, TAU};
use glam::{DVec2, DVec3};
use rand::{Rng, RngExt};

use crate::error::AggregationError;
use crate::near::{ExactRule, Near, NearOutcome, NearRule, Obstacle, contact_at};
use crate::space::Space;

/// The exact lune step of 2D growth (no minimum step).
#[derive(Debug, Clone, Copy, Default)]
pub struct Lune;

/// No exact near-contact step exists in 3D: the type has no values.
#[derive(Debug, Clone, Copy)]
pub enum Unavailable {}

impl ExactRule<DVec2> for Lune {
    fn exact() -> Result<Self, AggregationError> {
        Ok(Lune)
    }
}

impl ExactRule<DVec3> for Unavailable {
    fn exact() -> Result<Self, AggregationError> {
        Err(AggregationError::Unsupported {
            what: "the exact near-contact step in 3D",
            why: "the lune step rests on conformal maps, which exist only in 2D; \
                  use StepRule::Minimum(ε)"
                .to_string(),
        })
    }
}

impl NearRule<DVec3> for Unavailable {
    fn reach(&self) -> f64 {
        match *self {}
    }
    fn step<R: Rng + ?Sized>(
        &self,
        _: DVec3,
        _: &Near<'_, DVec3>,
        _: &mut R,
    ) -> NearOutcome<DVec3> {
        match *self {}
    }
}

/// Complex product of two points of the plane.
#[inline]
fn mul(a: DVec2, b: DVec2) -> DVec2 {
    DVec2::new(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x)
}

/// Complex quotient.
#[inline]
fn div(a: DVec2, b: DVec2) -> DVec2 {
    let inv = 1.0 / b.length_squared();
    DVec2::new(a.x * b.x + a.y * b.y, a.y * b.x - a.x * b.y) * inv
}

/// Argument of T(z) = (z − q₊)/(z − q₋).
#[inline]
fn arg_t(z: DVec2, qp: DVec2, qm: DVec2) -> f64 {
    let t = div(z - qp, z - qm);
    t.y.atan2(t.x)
}

/// Exit point of the lune in a local frame: corners `qp`, `qm`, walker `x`, a point `zc`
/// of the obstacle arc and a point `zo` of the outer arc. Returns the exit point and whether
/// it lies on the obstacle.
#[inline]
fn lune_exit<R: Rng + ?Sized>(
    x: DVec2,
    qp: DVec2,
    qm: DVec2,
    zc: DVec2,
    zo: DVec2,
    rng: &mut R,
) -> (DVec2, bool) {
    let (ac, ao, ax) = (arg_t(zc, qp, qm), arg_t(zo, qp, qm), arg_t(x, qp, qm));
    // The wedge runs from the obstacle ray A_c to the outer ray A_o through the walker's ray;
    // measure angles from A_c in whichever sense contains the walker.
    let mut theta = (ao - ac).rem_euclid(TAU);
    let mut phi = (ax - ac).rem_euclid(TAU);
    if phi > theta {
        theta = TAU - theta;
        phi = TAU - phi;
    }
    let beta = PI * phi / theta;
    let (sb, cb) = beta.sin_cos();
    let u: f64 = rng.random();
    let t = cb + sb * (PI * (u - 0.5)).tan();
    let captured = t > 0.0;
    let modulus = t.abs().powf(theta / PI);
    let angle = if captured { ac } else { ao };
    let (sa, ca) = angle.sin_cos();
    let w = DVec2::new(ca, sa) * modulus;
    // Inverse Möbius map: z = (q₊ − T q₋)/(1 − T).
    let z = div(qp - mul(w, qm), DVec2::new(1.0 - w.x, -w.y));
    (z, captured)
}

impl NearRule<DVec2> for Lune {
    fn reach(&self) -> f64 {
        0.0
    }

    #[inline]
    fn step<R: Rng + ?Sized>(
        &self,
        x: DVec2,
        near: &Near<'_, DVec2>,
        rng: &mut R,
    ) -> NearOutcome<DVec2> {
        let gap = near.gap;
        if gap <= 1e-14 * near.contact {
            return contact_at(x, near.obstacle, near.contact);
        }
        match near.obstacle {
            Obstacle::Particle { centre, .. } => {
                // Local frame in units of the contact distance c: capture circle |z| = 1,
                // walker at (D, 0). The outer radius is capped at D so that the outer circle
                // cuts the capture circle at a healthy angle.
                let c = near.contact;
                let d = x - centre;
                let dist = d.length();
                let big_d = dist / c;
                let rho = (near.clearance / c).min(big_d);
                let small = gap / c;
                if rho <= small * (1.0 + 1e-9) {
                    return NearOutcome::Moved(x + DVec2::direction(rng) * gap);
                }
                let cos0 = ((1.0 + (big_d - rho) * (big_d + rho)) / (2.0 * big_d)).min(1.0);
                let sin0 = ((1.0 - cos0) * (1.0 + cos0)).sqrt();
                let qp = DVec2::new(cos0, sin0);
                let qm = DVec2::new(cos0, -sin0);
                let (z, captured) = lune_exit(
                    DVec2::new(big_d, 0.0),
                    qp,
                    qm,
                    DVec2::X,
                    DVec2::new(big_d + rho, 0.0),
                    rng,
                );
                let e = d / dist;
                let local = DVec2::new(z.x * e.x - z.y * e.y, z.x * e.y + z.y * e.x);
                let point = centre + local * c;
                if captured {
                    contact_at(point, near.obstacle, c)
                } else {
                    NearOutcome::Moved(point)
                }
            }
            Obstacle::Substrate { level } => {
                // Local frame: the line is y = 0, the walker at (0, h); the disc of radius ρ
                // cuts it at ±w.
                let rho = near.clearance;
                if rho <= gap * (1.0 + 1e-9) {
                    return NearOutcome::Moved(x + DVec2::direction(rng) * gap);
                }
                let w = ((rho - gap) * (rho + gap)).sqrt();
                let (z, captured) = lune_exit(
                    DVec2::new(0.0, gap),
                    DVec2::new(w, 0.0),
                    DVec2::new(-w, 0.0),
                    DVec2::ZERO,
                    DVec2::new(0.0, gap + rho),
                    rng,
                );
                let point = DVec2::new(x.x + z.x, level + z.y);
                if captured {
                    contact_at(point, near.obstacle, near.contact)
                } else {
                    NearOutcome::Moved(point)
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use granular_core::rng::stream;

    #[test]
    fn walker_image_lies_on_the_unit_circle() {
        // |x − q₊| = |x − q₋| makes |T(x)| = 1, which the sampler relies on.
        let (big_d, rho) = (1.7f64, 1.2f64);
        let cos0 = (1.0 + big_d * big_d - rho * rho) / (2.0 * big_d);
        let sin0 = (1.0 - cos0 * cos0).sqrt();
        let (qp, qm) = (DVec2::new(cos0, sin0), DVec2::new(cos0, -sin0));
        let x = DVec2::new(big_d, 0.0);
        assert!((div(x - qp, x - qm).length() - 1.0).abs() < 1e-14);
        assert!((qp.length() - 1.0).abs() < 1e-15 && ((qp - x).length() - rho).abs() < 1e-14);
    }

    #[test]
    fn exits_lie_on_the_two_arcs() {
        let mut rng = stream(4, 0);
        let centre = DVec2::new(1.0e4, -3.0e3);
        let (c, clearance) = (2.0, 1.5);
        for k in 0..2000 {
            let dir = DVec2::from_angle(0.001 * k as f64);
            let gap = 0.01 + 1.4 * (k as f64 / 2000.0);
            let x = centre + dir * (c + gap);
            let near = Near {
                gap,
                obstacle: Obstacle::Particle { centre, index: 0 },
                clearance,
                contact: c,
                candidates: &[],
                substrate: None,
            };
            match Lune.step(x, &near, &mut rng) {
                NearOutcome::Contact { point, .. } => {
                    let r = (point - centre).length();
                    assert!((r / c - 1.0).abs() < 1e-12, "contact at {r}");
                    assert!((point - x).length() <= clearance.min(c + gap) * (1.0 + 1e-9));
                }
                NearOutcome::Moved(y) => {
                    let rho = clearance.min(c + gap);
                    if rho > gap * (1.0 + 1e-9) {
                        assert!(((y - x).length() / rho - 1.0).abs() < 1e-9);
                    }
                    assert!((y - centre).length() >= c * (1.0 - 1e-12));
                }
            }
        }
    }
}

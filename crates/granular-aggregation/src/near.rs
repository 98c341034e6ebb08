//! The step rule near the aggregate, where the walker may touch a particle during its move.
//!
//! Far from every particle the walker jumps to a uniform point on the largest sphere that
//! holds no capture surface (exact first exit). Near the aggregate one of two rules takes
//! over:
//!
//! - [`crate::lune::Lune`] (2D): the exact first exit from the disc of safe radius minus the
//!   nearest capture disc, by a conformal map to a half-plane. No minimum step: the walker
//!   either sticks exactly at contact or lands on the outer arc.
//! - [`MinimumStep`] (2D and 3D): when the gap to the nearest capture surface falls below ε,
//!   the walker moves by ε in a uniform direction and the move is cut at the first contact
//!   along it, so the particle sticks exactly at contact. ε sets the bias.

use rand::Rng;

use crate::cluster::NO_PARENT;
use crate::error::AggregationError;
use crate::space::Space;

/// The obstacle closest to the walker.
#[derive(Debug, Clone, Copy)]
pub enum Obstacle<V> {
    /// A particle of the aggregate: its centre (a periodic image if need be) and index.
    Particle {
        /// Centre in the walker's frame.
        centre: V,
        /// Index in growth order.
        index: u32,
    },
    /// The substrate: walker centres touch it at this value of the last coordinate.
    Substrate {
        /// Height of a centre at contact.
        level: f64,
    },
}

/// What the grids know around a walker in the near zone.
#[derive(Debug)]
pub struct Near<'a, V> {
    /// Gap from the walker to the nearest capture surface (centre distance minus the
    /// contact distance, or height above the substrate contact level).
    pub gap: f64,
    /// The obstacle with that gap.
    pub obstacle: Obstacle<V>,
    /// Every other capture surface is at least this far from the walker.
    pub clearance: f64,
    /// Centre distance at contact (twice the particle radius).
    pub contact: f64,
    /// Centres (periodic images where needed) of the walker's 3^d block of fine cells, with
    /// their indices: every particle a move of the rule's reach could touch.
    pub candidates: &'a [(V, u32)],
    /// Substrate contact level and the walker's gap to it, if there is a substrate.
    pub substrate: Option<(f64, f64)>,
}

/// The result of one near-zone move.
#[derive(Debug, Clone, Copy)]
pub enum NearOutcome<V> {
    /// The walker moved without touching anything.
    Moved(V),
    /// The walker touched a capture surface at `point` (exactly at contact distance from
    /// `parent`, or on the substrate level when `parent` is [`NO_PARENT`]); `normal` points
    /// away from what it touched.
    Contact {
        /// Walker centre at contact.
        point: V,
        /// Touched particle, or [`NO_PARENT`] for the substrate.
        parent: u32,
        /// Outward unit normal at contact.
        normal: V,
    },
}

/// A near-zone step rule.
pub trait NearRule<V: Space>: Copy + Send + Sync + core::fmt::Debug {
    /// How far beyond the contact distance a single move can reach.
    fn reach(&self) -> f64;
    /// One move of a walker at `x` whose nearest obstacle has `near.gap < near.clearance`.
    fn step<R: Rng + ?Sized>(&self, x: V, near: &Near<'_, V>, rng: &mut R) -> NearOutcome<V>;
}

/// A rule without parameters that exists only in some dimensions.
pub trait ExactRule<V: Space>: NearRule<V> {
    /// The rule, or why it does not exist in this dimension.
    ///
    /// # Errors
    /// [`AggregationError::Unsupported`] where no exact rule exists (3D).
    fn exact() -> Result<Self, AggregationError>;
}

/// Snaps a point that touched `obstacle` exactly onto its capture surface and gives the
/// outward normal there.
#[inline]
pub(crate) fn contact_at<V: Space>(
    point: V,
    obstacle: Obstacle<V>,
    contact: f64,
) -> NearOutcome<V> {
    match obstacle {
        Obstacle::Particle { centre, index } => {
            let d = point - centre;
            let normal = d / d.length();
            NearOutcome::Contact {
                point: centre + normal * contact,
                parent: index,
                normal,
            }
        }
        Obstacle::Substrate { level } => {
            let mut point = point;
            point.set(V::DIM - 1, level);
            NearOutcome::Contact {
                point,
                parent: NO_PARENT,
                normal: V::unit(V::DIM - 1),
            }
        }
    }
}

/// Moves of length ε near the aggregate, cut at the first contact (2D and 3D).
#[derive(Debug, Clone, Copy)]
pub struct MinimumStep {
    /// The minimum step ε.
    pub length: f64,
}

impl<V: Space> NearRule<V> for MinimumStep {
    fn reach(&self) -> f64 {
        self.length
    }

    #[inline]
    fn step<R: Rng + ?Sized>(&self, x: V, near: &Near<'_, V>, rng: &mut R) -> NearOutcome<V> {
        if near.gap <= 0.0 {
            return contact_at(x, near.obstacle, near.contact);
        }
        let u = V::direction(rng);
        if near.gap >= self.length {
            // Exact first exit from the ball that touches the nearest capture surface.
            return NearOutcome::Moved(x + u * near.gap.min(near.clearance));
        }
        let c2 = near.contact * near.contact;
        let mut t_hit = self.length;
        let mut hit = None;
        for &(centre, index) in near.candidates {
            // First root of |x + t u − centre|² = contact², the entry into the capture ball.
            let w = x - centre;
            let b = w.dot(u);
            if b >= 0.0 {
                continue; // moving away: the walker starts outside every capture ball
            }
            let disc = b * b - (w.length_squared() - c2);
            if disc < 0.0 {
                continue;
            }
            let t = (-b - disc.sqrt()).max(0.0);
            if t < t_hit {
                t_hit = t;
                hit = Some(Obstacle::Particle { centre, index });
            }
        }
        if let Some((level, gap)) = near.substrate {
            let down = -u.get(V::DIM - 1);
            if down > 0.0 && gap < t_hit * down {
                t_hit = gap / down;
                hit = Some(Obstacle::Substrate { level });
            }
        }
        match hit {
            Some(obstacle) => contact_at(x + u * t_hit, obstacle, near.contact),
            None => NearOutcome::Moved(x + u * self.length),
        }
    }
}

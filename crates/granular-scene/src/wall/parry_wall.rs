//! Any parry shape as a wall.

use std::sync::Arc;

use granular_core::Vector;

use super::flight::{Flight, GAP_TOLERANCE, Impact, conservative_advancement};
use super::motion::Motion;
use super::{Wall, WallContact};

/// The parry types of one dimension: implemented for `DVec2` (parry2d-f64) and `DVec3`
/// (parry3d-f64). Sealed.
pub trait ParryVector: Vector + private::Sealed {
    /// The shape trait object of this dimension (`dyn parry?d_f64::shape::Shape`).
    type Shape: ?Sized + Send + Sync + 'static;
    /// The pose (rotation and translation) of this dimension.
    type Pose: Copy + core::fmt::Debug + Send + Sync + 'static;

    /// Closest point of the shape's boundary to `point`, whether `point` is inside the
    /// shape, and a fallback outward normal used when `point` lies exactly on the surface.
    fn project(shape: &Self::Shape, pose: &Self::Pose, point: Self) -> (Self, bool, Option<Self>);

    /// First time in `[0, t_max]` at which a ball of `radius` at `centre` moving with
    /// `velocity` relative to the shape touches it while approaching.
    fn cast_ball(
        shape: &Self::Shape,
        pose: &Self::Pose,
        centre: Self,
        radius: f64,
        velocity: Self,
        t_max: f64,
    ) -> Option<f64>;

    /// The pose moved by `offset`.
    fn translated(pose: &Self::Pose, offset: Self) -> Self::Pose;
}

macro_rules! parry_impl {
    ($v:ty, $parry:ident) => {
        impl ParryVector for $v {
            type Shape = dyn $parry::shape::Shape;
            type Pose = $parry::math::Pose;

            fn project(
                shape: &Self::Shape,
                pose: &Self::Pose,
                point: Self,
            ) -> (Self, bool, Option<Self>) {
                let (proj, feature) = shape.project_point_and_get_feature(pose, point);
                let local = pose.inverse_transform_point(proj.point);
                let normal = shape
                    .feature_normal_at_point(0, feature, local)
                    .map(|n| pose.rotation * n);
                (proj.point, proj.is_inside, normal)
            }

            fn cast_ball(
                shape: &Self::Shape,
                pose: &Self::Pose,
                centre: Self,
                radius: f64,
                velocity: Self,
                t_max: f64,
            ) -> Option<f64> {
                let ball = $parry::shape::Ball::new(radius);
                let ball_pose = <$parry::math::Pose>::from_translation(centre);
                let options = $parry::query::ShapeCastOptions {
                    max_time_of_impact: t_max,
                    target_distance: 0.0,
                    stop_at_penetration: false,
                    compute_impact_geometry_on_penetration: false,
                };
                $parry::query::cast_shapes(
                    &ball_pose,
                    velocity,
                    &ball,
                    pose,
                    Self::ZERO,
                    shape,
                    options,
                )
                .ok()
                .flatten()
                .map(|hit| hit.time_of_impact)
            }

            fn translated(pose: &Self::Pose, offset: Self) -> Self::Pose {
                let mut p = *pose;
                p.translation += offset;
                p
            }
        }
    };
}

parry_impl!(glam::DVec2, parry2d_f64);
parry_impl!(glam::DVec3, parry3d_f64);

/// A parry shape with a pose, used as a wall. Particles may touch it from either side of its
/// boundary: solids (cuboids, balls, convex polyhedra) push particles out, open shapes
/// (polylines, triangle meshes, height fields) are thin sheets.
///
/// ```
/// use granular_scene::wall::{ParryWall, Wall};
/// use glam::DVec3;
/// use parry3d_f64::{math::Pose, shape::Cuboid};
/// let block = ParryWall::<DVec3>::new(Cuboid::new(DVec3::ONE), Pose::IDENTITY);
/// let c = block.contact(DVec3::new(0.0, 0.0, 3.0), 0.5, 0.0);
/// assert!((c.gap - 1.5).abs() < 1e-12 && (c.normal - DVec3::Z).length() < 1e-12);
/// ```
pub struct ParryWall<V: ParryVector> {
    shape: Arc<V::Shape>,
    pose: V::Pose,
    motion: Motion<V>,
}

impl<V: ParryVector> Clone for ParryWall<V> {
    fn clone(&self) -> Self {
        Self {
            shape: Arc::clone(&self.shape),
            pose: self.pose,
            motion: self.motion,
        }
    }
}

impl<V: ParryVector> core::fmt::Debug for ParryWall<V> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("ParryWall")
            .field("pose", &self.pose)
            .field("motion", &self.motion)
            .finish_non_exhaustive()
    }
}

impl ParryWall<glam::DVec2> {
    /// A fixed 2D wall of `shape` at `pose`.
    #[must_use]
    pub fn new(shape: impl parry2d_f64::shape::Shape, pose: parry2d_f64::math::Pose) -> Self {
        Self::from_arc(Arc::new(shape), pose)
    }
}

impl ParryWall<glam::DVec3> {
    /// A fixed 3D wall of `shape` at `pose`.
    #[must_use]
    pub fn new(shape: impl parry3d_f64::shape::Shape, pose: parry3d_f64::math::Pose) -> Self {
        Self::from_arc(Arc::new(shape), pose)
    }
}

impl<V: ParryVector> ParryWall<V> {
    /// A fixed wall of a shared shape.
    #[must_use]
    pub fn from_arc(shape: Arc<V::Shape>, pose: V::Pose) -> Self {
        Self {
            shape,
            pose,
            motion: Motion::Fixed,
        }
    }

    /// With a prescribed motion (a translation of the pose).
    #[must_use]
    pub fn moving(mut self, motion: Motion<V>) -> Self {
        self.motion = motion;
        self
    }

    /// The shape.
    #[must_use]
    pub fn shape(&self) -> &V::Shape {
        &self.shape
    }

    /// The pose at rest.
    #[must_use]
    pub fn pose(&self) -> &V::Pose {
        &self.pose
    }

    /// parry's ball cast misses the contact by up to ~10⁻⁷ of the time (the tolerance of
    /// its iterative cast: short of it on a face, past it at an edge); Newton's method on
    /// the exact gap along the straight relative path takes the time to the root. The gap's derivative is
    /// (v − u)·n (its gradient with respect to the centre is the contact normal), so one
    /// step is exact on a face and the steps converge quadratically at an edge or vertex.
    /// Along a line the distance to a convex shape is convex in time, so a step from
    /// before the root (gap > 0) does not overshoot it and one from past it lands before
    /// it; for a non-convex shape a step is kept only if it shrinks |gap|, so the answer
    /// is never worse than parry's.
    fn newton_to_contact(&self, f: &Flight<V>, relative: V, t_cast: f64) -> f64 {
        /// Enough for quadratic convergence from 10⁻⁷ to roundoff, with one to spare.
        const STEPS: usize = 4;
        let mut t = t_cast;
        let mut c = self.contact(f.position_at(t), f.radius, t);
        for _ in 0..STEPS {
            let rate = relative.dot(c.normal);
            if rate >= 0.0 || rate.is_nan() || c.gap == 0.0 {
                break;
            }
            let next = (t - c.gap / rate).max(f.t0);
            let cn = self.contact(f.position_at(next), f.radius, next);
            if cn.gap.is_nan() || cn.gap.abs() >= c.gap.abs() {
                break;
            }
            (t, c) = (next, cn);
        }
        t
    }

    #[inline]
    fn pose_at(&self, t: f64) -> V::Pose {
        match self.motion {
            Motion::Fixed => self.pose,
            _ => V::translated(&self.pose, self.motion.offset(t)),
        }
    }
}

impl<V: ParryVector> Wall<V> for ParryWall<V> {
    fn contact(&self, centre: V, radius: f64, t: f64) -> WallContact<V> {
        let pose = self.pose_at(t);
        let (closest, inside, fallback) = V::project(&self.shape, &pose, centre);
        let d = centre - closest;
        let dist = d.length();
        let (gap, normal) = match d.try_normalize() {
            Some(n) if inside => (-dist - radius, -n),
            Some(n) => (dist - radius, n),
            None => (-radius, fallback.unwrap_or(V::unit(V::DIM - 1))),
        };
        WallContact {
            gap,
            normal,
            point: closest,
            wall_velocity: self.motion.velocity(t),
        }
    }

    fn time_of_impact(&self, f: &Flight<V>, horizon: f64) -> Impact {
        let no_gravity = f.gravity.length_squared() == 0.0;
        if no_gravity && self.motion.is_uniform() {
            let relative = f.velocity - self.motion.velocity(f.t0);
            // parry's cast reports nothing for a ball that starts exactly touching and pressing
            // in; the contact query decides that case, as conservative advancement does.
            let now = self.contact(f.position, f.radius, f.t0);
            if now.gap <= GAP_TOLERANCE * f.radius && relative.dot(now.normal) < 0.0 {
                return Impact::At(f.t0);
            }
            let pose = self.pose_at(f.t0);
            return match V::cast_ball(
                &self.shape,
                &pose,
                f.position,
                f.radius,
                relative,
                horizon - f.t0,
            ) {
                Some(s) => Impact::At(self.newton_to_contact(f, relative, f.t0 + s)),
                None => Impact::NoneBefore(horizon),
            };
        }
        // Curved or vibrating relative motion: conservative advancement on the exact gap,
        // with the closing speed bounded by the particle's largest speed plus the wall's.
        let wall_speed = self.motion.max_speed();
        conservative_advancement(
            f.t0,
            horizon,
            GAP_TOLERANCE * f.radius,
            |t| self.contact(f.position_at(t), f.radius, t).gap,
            |t| {
                let c = self.contact(f.position_at(t), f.radius, t);
                (f.velocity_at(t) - c.wall_velocity).dot(c.normal) < 0.0
            },
            |t, t_end| f.velocity_at(t).length().max(f.velocity_at(t_end).length()) + wall_speed,
        )
    }

    fn motion(&self) -> &Motion<V> {
        &self.motion
    }
}

mod private {
    pub trait Sealed {}
    impl Sealed for glam::DVec2 {}
    impl Sealed for glam::DVec3 {}
}

//! A deliberately simple event-driven reference: all particles advanced together, every
//! pair tried against every periodic image (all 3^d offsets), every wall and every face of
//! every box, O(N²) work per event, no cells, no calendar, no delayed states. It shares no
//! prediction code with the engine: the contact times are its own root solves. Impulses
//! come from the collision law itself (the law is not what is under test here).

use granular_collision::{Body, CollisionLaw};
use granular_core::{Spin, UnitVector};
use granular_scene::wall::{Motion, WallKind};
use granular_scene::{ParryVector, Scene, Wall};

/// A collision the reference processed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Hit {
    /// Particles (scene numbering, lower first).
    Pair(usize, usize),
    /// A particle, the scene's wall and the face of a box.
    Wall(usize, usize, Option<usize>),
}

/// One wall surface of the reference: a plane (a plane wall or one face of a box), or any
/// other wall through its contact query.
#[derive(Debug, Clone)]
enum Surface<V: ParryVector> {
    Plane {
        point: V,
        normal: V,
        motion: Motion<V>,
    },
    Other(granular_scene::SceneWall<V>),
}

/// How the remedies of the engine make a collision elastic in the normal direction.
#[derive(Debug, Clone, Copy, Default)]
pub struct Remedies {
    /// The TC model's duration.
    pub tc: Option<f64>,
    /// The velocity threshold.
    pub elastic_below: Option<f64>,
}

/// The reference simulation.
pub struct Reference<V: ParryVector, S: Spin, L> {
    pub time: f64,
    pub x: Vec<V>,
    pub v: Vec<V>,
    pub w: Vec<S::Omega<V>>,
    radius: Vec<f64>,
    inv_mass: Vec<f64>,
    inv_inertia: Vec<S::InvInertia>,
    gravity: V,
    periodic: [bool; 3],
    lo: V,
    length: V,
    surfaces: Vec<(Surface<V>, usize, Option<usize>)>,
    law: L,
    wall_law: L,
    remedies: Remedies,
    last: Vec<f64>,
    /// Pairs whose last collision was with each other, while neither collided since: in
    /// straight relative motion and parted, they cannot touch again.
    parted: Vec<(usize, usize)>,
}

/// Smallest s in [0, ∞) at which c + b s + a s² crosses zero downwards, or 0 if it is ≤ 0
/// and decreasing now. Written out case by case, with the cancellation-free root.
fn downward_root(c: f64, b: f64, a: f64) -> Option<f64> {
    if c <= 0.0 && (b < 0.0 || (b == 0.0 && a < 0.0)) {
        return Some(0.0);
    }
    if a == 0.0 {
        return (b < 0.0).then(|| -c / b);
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return None;
    }
    let sq = disc.sqrt();
    // The two roots, the cancellation-free pair; the first downward crossing is the
    // smallest root s ≥ 0 at which the slope b + 2 a s is negative (with c ≤ 0 and b > 0,
    // a parabola under gravity coming back down).
    let q = -0.5 * (b + b.signum() * sq);
    let mut roots = [q / a, if q != 0.0 { c / q } else { f64::NAN }];
    roots.sort_by(f64::total_cmp);
    roots
        .into_iter()
        .find(|&s| s.is_finite() && s >= 0.0 && b + 2.0 * a * s < 0.0)
}

/// First downward zero of `gap` on [0, horizon] by conservative advancement with the
/// speed bound `bound` (|gap'| ≤ bound on the whole interval), refined by bisection.
fn first_zero(gap: impl Fn(f64) -> f64, bound: f64, horizon: f64, tol: f64) -> Option<f64> {
    let mut s = 0.0;
    let mut g = gap(s);
    // In contact now (just bounced): let the gap open first, in doubling steps.
    let mut dt = 1e-12;
    while g <= tol {
        s += dt;
        dt *= 2.0;
        if s > horizon {
            return None;
        }
        g = gap(s);
    }
    while s < horizon {
        let step = (g / bound).max(1e-14 * (1.0 + s));
        let next = s + step;
        let gn = gap(next);
        if gn <= tol {
            let (mut a, mut b) = (s, next);
            for _ in 0..100 {
                let m = 0.5 * (a + b);
                if gap(m) > tol { a = m } else { b = m }
            }
            return Some(b);
        }
        (s, g) = (next, gn);
    }
    None
}

impl<V: ParryVector, S: Spin, L: CollisionLaw<V, S>> Reference<V, S, L> {
    pub fn new(scene: &Scene<V, S>, law: L, wall_law: L, remedies: Remedies) -> Self {
        let p = scene.particles();
        let b = scene.boundaries();
        let (lo, hi) = b.domain.unwrap_or((V::ZERO, V::ZERO));
        let mut periodic = [false; 3];
        periodic[..V::DIM].copy_from_slice(&b.periodic[..V::DIM]);
        let mut surfaces = Vec::new();
        for (k, wall) in scene.walls().iter().enumerate() {
            match &wall.kind {
                WallKind::Plane(pl) => surfaces.push((
                    Surface::Plane {
                        point: pl.point(),
                        normal: pl.normal(),
                        motion: *pl.motion(),
                    },
                    k,
                    None,
                )),
                WallKind::Box(bx) => {
                    // The faces written out from the corners: −x, +x, −y, +y(, −z, +z).
                    for axis in 0..V::DIM {
                        for (f, (point, normal)) in
                            [(bx.lo(), V::unit(axis)), (bx.hi(), -V::unit(axis))]
                                .into_iter()
                                .enumerate()
                        {
                            surfaces.push((
                                Surface::Plane {
                                    point,
                                    normal,
                                    motion: *bx.motion(),
                                },
                                k,
                                Some(2 * axis + f),
                            ));
                        }
                    }
                }
                WallKind::Shape(_) | WallKind::Drum(_) => {
                    surfaces.push((Surface::Other(wall.clone()), k, None))
                }
            }
        }
        Self {
            time: 0.0,
            x: p.positions().to_vec(),
            v: p.velocities().to_vec(),
            w: p.omegas().to_vec(),
            radius: p.radii().to_vec(),
            inv_mass: p.inv_masses().to_vec(),
            inv_inertia: p.inv_inertias().to_vec(),
            gravity: scene.gravity().unwrap_or(V::ZERO),
            periodic,
            lo,
            length: hi - lo,
            surfaces,
            law,
            wall_law,
            remedies,
            last: vec![f64::NEG_INFINITY; p.len()],
            parted: Vec::new(),
        }
    }

    fn accel(&self, i: usize) -> V {
        if self.inv_mass[i] > 0.0 {
            self.gravity
        } else {
            V::ZERO
        }
    }

    /// Every periodic image offset: −L, 0, +L along each periodic axis.
    fn offsets(&self) -> Vec<V> {
        let mut out = vec![V::ZERO];
        for a in 0..V::DIM {
            if self.periodic[a] {
                let l = V::unit(a) * self.length.get(a);
                out = out.iter().flat_map(|&o| [o - l, o, o + l]).collect();
            }
        }
        out
    }

    /// Time from now to the first contact of i and j through any image, or None.
    fn pair_time(&self, i: usize, j: usize, horizon: f64) -> Option<f64> {
        if self.inv_mass[i] == 0.0 && self.inv_mass[j] == 0.0 {
            return None;
        }
        let parted = self.parted.contains(&(i, j));
        let sigma = self.radius[i] + self.radius[j];
        let dv = self.v[i] - self.v[j];
        let da = self.accel(i) - self.accel(j);
        let mut best: Option<f64> = None;
        // Every image the pair can reach within the horizon: along a periodic axis the
        // relative coordinate moves by at most B = |dv| H + |da| H²/2, so contact needs an
        // offset k L with |d + k L| ≤ σ + B.
        let h = if horizon.is_finite() { horizon } else { 1e3 };
        let d0 = self.x[i] - self.x[j];
        let mut images = vec![V::ZERO];
        for a in 0..V::DIM {
            if self.periodic[a] {
                let l = self.length.get(a);
                let reach = sigma + dv.get(a).abs() * h + 0.5 * da.get(a).abs() * h * h;
                let k_lo = ((-reach - d0.get(a)) / l).ceil() as i64;
                let k_hi = ((reach - d0.get(a)) / l).floor() as i64;
                images = images
                    .iter()
                    .flat_map(|&o| (k_lo..=k_hi).map(move |k| o + V::unit(a) * (k as f64 * l)))
                    .collect();
            }
        }
        for o in images {
            let dr = d0 + o;
            let c = dr.length_squared() - sigma * sigma;
            if parted && c <= 0.0 {
                // Parted through this image, still touching: only moving apart.
                continue;
            }
            let s = if da.length_squared() == 0.0 {
                // |dr + dv s|² − σ² = c + b s + a s².
                downward_root(c, 2.0 * dr.dot(dv), dv.length_squared())
            } else {
                // Relative parabola: a quartic, by advancement on the distance.
                let gap = |s: f64| (dr + dv * s + da * (0.5 * s * s)).length() - sigma;
                let h = horizon.min(1e3);
                first_zero(gap, dv.length() + da.length() * h, h, 1e-13 * sigma)
            };
            if let Some(s) = s {
                best = Some(best.map_or(s, |b: f64| b.min(s)));
            }
        }
        best
    }

    /// Time from now to the first impact of particle i on surface k, or None.
    fn wall_time(&self, i: usize, k: usize, horizon: f64) -> Option<f64> {
        let (x, v, g, a, t0) = (
            self.x[i],
            self.v[i],
            self.accel(i),
            self.radius[i],
            self.time,
        );
        match &self.surfaces[k].0 {
            Surface::Plane {
                point,
                normal,
                motion,
            } => match motion {
                Motion::Fixed | Motion::Linear { .. } => {
                    // gap(s) = (x + v s + g s²/2 − p − u (t0 + s))·n − a.
                    let u = motion.velocity(t0);
                    let c = (x - *point - motion.offset(t0)).dot(*normal) - a;
                    downward_root(c, (v - u).dot(*normal), 0.5 * g.dot(*normal))
                }
                Motion::Sinusoidal { .. } => {
                    let gap = |s: f64| {
                        let t = t0 + s;
                        (x + v * s + g * (0.5 * s * s) - *point - motion.offset(t)).dot(*normal) - a
                    };
                    let h = horizon.min(1e3);
                    let bound = v.length() + g.length() * h + motion.max_speed();
                    first_zero(gap, bound, h, 1e-13 * a)
                }
            },
            Surface::Other(wall) => {
                let gap = |s: f64| wall.contact(x + v * s + g * (0.5 * s * s), a, t0 + s).gap;
                let h = horizon.min(1e3);
                let bound = v.length() + g.length() * h + wall.motion().max_speed();
                first_zero(gap, bound, h, 1e-13 * a)
            }
        }
    }

    fn body(&self, i: usize) -> Body<V, S> {
        Body {
            inv_mass: self.inv_mass[i],
            radius: self.radius[i],
            inv_inertia: self.inv_inertia[i],
            velocity: self.v[i],
            omega: self.w[i],
        }
    }

    fn elastic(&self, i: usize, j: Option<usize>, speed: f64) -> bool {
        let recent = |k: usize| {
            self.remedies
                .tc
                .is_some_and(|tc| self.time - self.last[k] < tc)
        };
        recent(i) || j.is_some_and(recent) || self.remedies.elastic_below.is_some_and(|v| speed < v)
    }

    /// Processes the next collision if it comes before `limit`; returns its time and kind.
    pub fn step(&mut self, limit: f64) -> Option<(f64, Hit)> {
        let n = self.x.len();
        let mut best: Option<(f64, Hit, usize, usize)> = None;
        let mut horizon = limit - self.time;
        for i in 0..n {
            for j in i + 1..n {
                if let Some(s) = self.pair_time(i, j, horizon)
                    && best.is_none_or(|b| s < b.0)
                {
                    best = Some((s, Hit::Pair(i, j), i, j));
                    horizon = s;
                }
            }
            for k in 0..self.surfaces.len() {
                if let Some(s) = self.wall_time(i, k, horizon)
                    && best.is_none_or(|b| s < b.0)
                {
                    let (_, w, f) = self.surfaces[k];
                    best = Some((s, Hit::Wall(i, w, f), i, k));
                    horizon = s;
                }
            }
        }
        let (s, hit, i, k) = best?;
        if self.time + s > limit {
            return None;
        }
        self.advance(s);
        match hit {
            Hit::Pair(..) => self.collide(i, k),
            Hit::Wall(..) => self.hit_wall(i, k),
        }
        Some((self.time, hit))
    }

    /// All particles along their parabolas by s, wrapped into the box.
    fn advance(&mut self, s: f64) {
        for i in 0..self.x.len() {
            let g = self.accel(i);
            self.x[i] += self.v[i] * s + g * (0.5 * s * s);
            self.v[i] += g * s;
            for a in 0..V::DIM {
                if self.periodic[a] {
                    let (lo, l) = (self.lo.get(a), self.length.get(a));
                    let y = self.x[i].get(a);
                    self.x[i].set(a, lo + (y - lo).rem_euclid(l));
                }
            }
        }
        self.time += s;
    }

    /// The contact image of i and j: the one at distance σ.
    fn contact_separation(&self, i: usize, j: usize) -> V {
        let sigma = self.radius[i] + self.radius[j];
        self.offsets()
            .into_iter()
            .map(|o| self.x[i] - self.x[j] + o)
            .min_by(|a, b| {
                (a.length() - sigma)
                    .abs()
                    .total_cmp(&(b.length() - sigma).abs())
            })
            .unwrap_or(V::ZERO)
    }

    fn collide(&mut self, i: usize, j: usize) {
        let d = self.contact_separation(i, j);
        let n = d * (1.0 / d.length());
        let (mut bi, mut bj) = (self.body(i), self.body(j));
        let speed = -(bi.velocity - bj.velocity).dot(n);
        let normal = UnitVector::new_unchecked(n);
        let outcome = if self.elastic(i, Some(j), speed) {
            self.law.collide_with_restitution(&bi, &bj, normal, 1.0)
        } else {
            self.law.collide(&bi, &bj, normal)
        }
        .expect("a valid collision");
        outcome.apply(&mut bi, &mut bj);
        (self.v[i], self.w[i], self.v[j], self.w[j]) =
            (bi.velocity, bi.omega, bj.velocity, bj.omega);
        (self.last[i], self.last[j]) = (self.time, self.time);
        let straight = self.inv_mass[i] > 0.0 && self.inv_mass[j] > 0.0
            || self.gravity.length_squared() == 0.0;
        self.parted
            .retain(|&(a, b)| a != i && a != j && b != i && b != j);
        if straight {
            self.parted.push((i, j));
        }
    }

    fn hit_wall(&mut self, i: usize, k: usize) {
        let (normal, wall_velocity) = match &self.surfaces[k].0 {
            Surface::Plane { normal, motion, .. } => (*normal, motion.velocity(self.time)),
            Surface::Other(wall) => {
                let c = wall.contact(self.x[i], self.radius[i], self.time);
                (c.normal, c.wall_velocity)
            }
        };
        let (mut bi, mut bw) = (self.body(i), Body::wall(wall_velocity));
        let speed = -(bi.velocity - wall_velocity).dot(normal);
        let n = UnitVector::new_unchecked(normal);
        let outcome = if self.elastic(i, None, speed) {
            self.wall_law.collide_with_restitution(&bi, &bw, n, 1.0)
        } else {
            self.wall_law.collide(&bi, &bw, n)
        }
        .expect("a valid collision");
        outcome.apply(&mut bi, &mut bw);
        (self.v[i], self.w[i]) = (bi.velocity, bi.omega);
        self.last[i] = self.time;
        self.parted.retain(|&(a, b)| a != i && b != i);
    }

    /// Closest approach over all pairs and images, relative to the contact distance, and
    /// deepest wall penetration relative to the radius (positive: a violation).
    pub fn violations(
        &self,
        x: &[V],
        walls: &[granular_scene::SceneWall<V>],
        t: f64,
    ) -> (f64, f64) {
        let mut overlap: f64 = 0.0;
        for i in 0..x.len() {
            for j in i + 1..x.len() {
                let sigma = self.radius[i] + self.radius[j];
                for o in self.offsets() {
                    overlap = overlap.max((sigma - (x[i] - x[j] + o).length()) / sigma);
                }
            }
        }
        let mut depth: f64 = 0.0;
        for wall in walls {
            for (i, &p) in x.iter().enumerate() {
                depth = depth.max(-wall.contact(p, self.radius[i], t).gap / self.radius[i]);
            }
        }
        (overlap, depth)
    }
}

//! A deliberately simple force evaluation to test the engine against: every pair of
//! particles against every periodic image (k = −2..=2 periods on each periodic axis, with the
//! Lees–Edwards shift and velocity jump of its gradient index), every wall face, no lists, no
//! renumbering, no batching.
//!
//! It shares no force or geometry code with the engine: contact normals, overlaps, slip
//! velocities, images, wall gaps and torques are computed here from their definitions. What it
//! does share are the law objects' force functions (`ContactForce::force`, which also advances
//! a contact's tangential history): the law is the thing both evaluate, the bookkeeping around
//! it is what is tested. Walls are treated as the engine's laws define them: a body of
//! infinite mass whose effective radius is the particle's (R* = a).

use std::collections::HashMap;

use glam::{DVec2, DVec3};
use granular_core::{Angular, Spinning, Vector};
use granular_scene::wall::Motion;
use granular_soft::law::{ContactForce, Kinematics, PairProperties};

/// The cross products the reference needs, written out per dimension.
pub trait Geometry: Vector {
    /// ω × r: the velocity of a point at r on a body spinning at ω.
    fn spin_cross(omega: Self::Angular, r: Self) -> Self;
    /// r × f: the moment of f applied at r.
    fn moment(r: Self, f: Self) -> Self::Angular;
    /// The part of r perpendicular to the unit axis â: r − (r·â)â (in 2D, â = ±ẑ, r itself).
    fn off_axis(axis: Self::Angular, r: Self) -> Self;
}

impl Geometry for DVec2 {
    fn spin_cross(omega: f64, r: Self) -> Self {
        DVec2::new(-omega * r.y, omega * r.x)
    }
    fn moment(r: Self, f: Self) -> f64 {
        r.x * f.y - r.y * f.x
    }
    fn off_axis(_: f64, r: Self) -> Self {
        r
    }
}

impl Geometry for DVec3 {
    fn spin_cross(omega: DVec3, r: Self) -> Self {
        DVec3::new(
            omega.y * r.z - omega.z * r.y,
            omega.z * r.x - omega.x * r.z,
            omega.x * r.y - omega.y * r.x,
        )
    }
    fn moment(r: Self, f: Self) -> DVec3 {
        Self::spin_cross(r, f)
    }
    fn off_axis(axis: DVec3, r: Self) -> Self {
        r - axis * (r.x * axis.x + r.y * axis.y + r.z * axis.z)
    }
}

/// A wall face as the reference sees it.
#[derive(Debug, Clone)]
pub enum Face<V: Vector> {
    /// The half-space (x − p − offset(t))·n ≥ 0.
    Plane {
        point: V,
        normal: V,
        motion: Motion<V>,
    },
    /// The outside of a resting ball.
    Ball { centre: V, radius: f64 },
    /// The inside of a resting cylinder (a circle in 2D) about the line through `centre`
    /// along the unit `axis`, its material turning at `omega` about that axis.
    Drum {
        centre: V,
        axis: V::Angular,
        radius: f64,
        omega: f64,
    },
}

/// The periodic box: its lengths, which axes wrap, and the Lees–Edwards shear
/// (rate, flow axis, gradient axis).
#[derive(Debug, Clone, Copy)]
pub struct Periodicity<V> {
    pub lengths: V,
    pub periodic: [bool; 3],
    pub lees_edwards: Option<(f64, usize, usize)>,
}

/// The state of the particles, in the scene's numbering.
pub struct State<'a, V: Vector> {
    pub x: &'a [V],
    pub v: &'a [V],
    pub w: &'a [V::Angular],
    pub radius: &'a [f64],
    pub inv_mass: &'a [f64],
}

/// Forces and torques on each particle, and the scale of each (the sum of the magnitudes of
/// the contact forces and moments that went into it), for relative comparisons.
pub struct Evaluation<V: Vector> {
    pub force: Vec<V>,
    pub torque: Vec<V::Angular>,
    pub force_scale: Vec<f64>,
    pub torque_scale: Vec<f64>,
    pub contacts: usize,
    pub wall_contacts: usize,
}

/// The reference evaluator, with its own contact histories.
pub struct Reference<V: Geometry, L: ContactForce<V, Spinning>> {
    pub law: L,
    pub wall_law: L,
    pub box_: Option<Periodicity<V>>,
    pub faces: Vec<Face<V>>,
    pairs: HashMap<(usize, usize), L::History>,
    walls: HashMap<(usize, usize), L::History>,
}

impl<V: Geometry, L: ContactForce<V, Spinning>> Reference<V, L> {
    pub fn new(law: L, wall_law: L, box_: Option<Periodicity<V>>, faces: Vec<Face<V>>) -> Self {
        Self {
            law,
            wall_law,
            box_,
            faces,
            pairs: HashMap::new(),
            walls: HashMap::new(),
        }
    }

    /// The images (shift of the partner, velocity jump) at time `t`.
    fn images(&self, t: f64) -> Vec<(V, V)> {
        let Some(b) = self.box_ else {
            return vec![(V::ZERO, V::ZERO)];
        };
        let range = |a: usize| if b.periodic[a] { -2..=2 } else { 0..=0 };
        let mut out = Vec::new();
        let (rx, ry, rz) = (
            range(0),
            range(1),
            if V::DIM == 3 { range(2) } else { 0..=0 },
        );
        for kx in rx {
            for ky in ry.clone() {
                for kz in rz.clone() {
                    let k = [kx, ky, kz];
                    let mut shift = V::ZERO;
                    let mut jump = V::ZERO;
                    for (a, &ka) in k.iter().enumerate().take(V::DIM) {
                        shift.set(a, f64::from(ka) * b.lengths.get(a));
                    }
                    if let Some((rate, f, g)) = b.lees_edwards {
                        let lg = b.lengths.get(g);
                        let offset = (rate * lg * t).rem_euclid(b.lengths.get(f));
                        let kg = f64::from(k[g]);
                        shift.set(f, shift.get(f) + kg * offset);
                        jump.set(f, kg * rate * lg);
                    }
                    out.push((shift, jump));
                }
            }
        }
        out
    }

    /// The contact forces of `s` at time `t`, advancing every touching contact's history by
    /// `dt` and forgetting the histories of contacts that are apart.
    pub fn evaluate(&mut self, s: &State<'_, V>, t: f64, dt: f64) -> Evaluation<V> {
        let n = s.x.len();
        let mut e = Evaluation {
            force: vec![V::ZERO; n],
            torque: vec![V::Angular::ZERO; n],
            force_scale: vec![0.0; n],
            torque_scale: vec![0.0; n],
            contacts: 0,
            wall_contacts: 0,
        };
        let images = self.images(t);
        let mut pairs = HashMap::new();
        for i in 0..n {
            for j in i + 1..n {
                let mut touching = 0;
                for &(shift, jump) in &images {
                    let d = s.x[i] - s.x[j] - shift;
                    let dist = d.length();
                    let (ai, aj) = (s.radius[i], s.radius[j]);
                    if dist > ai + aj {
                        continue;
                    }
                    touching += 1;
                    let normal = d * (1.0 / dist);
                    let dv = s.v[i] - s.v[j] - jump;
                    let lever = s.w[i] * ai + s.w[j] * aj;
                    let kin = Kinematics {
                        normal,
                        overlap: ai + aj - dist,
                        rate: -dv.dot(normal),
                        tangential_velocity: dv
                            - normal * dv.dot(normal)
                            - V::spin_cross(lever, normal),
                        relative_spin: s.w[i] - s.w[j],
                        pair: PairProperties {
                            effective_mass: 1.0 / (s.inv_mass[i] + s.inv_mass[j]),
                            effective_radius: ai * aj / (ai + aj),
                        },
                    };
                    let mut h = self.pairs.remove(&(i, j)).unwrap_or_default();
                    let r = self.law.force(&kin, &mut h, dt);
                    pairs.insert((i, j), h);
                    let f = normal * r.normal + r.tangential;
                    e.force[i] += f;
                    e.force[j] -= f;
                    let ti = V::moment(normal * (-ai), r.tangential) + r.rolling_torque;
                    let tj = V::moment(normal * aj, -r.tangential) - r.rolling_torque;
                    e.torque[i] += ti;
                    e.torque[j] += tj;
                    for (k, a) in [(i, ai), (j, aj)] {
                        e.force_scale[k] += f.length();
                        e.torque_scale[k] += a * r.tangential.length() + r.rolling_torque.length();
                    }
                    e.contacts += 1;
                }
                assert!(
                    touching <= 1,
                    "particles {i} and {j} touch through {touching} images"
                );
            }
        }
        self.pairs = pairs;
        let mut walls = HashMap::new();
        for (k, face) in self.faces.iter().enumerate() {
            for i in 0..n {
                let a = s.radius[i];
                let (gap, normal, wall_velocity) = match face {
                    Face::Plane {
                        point,
                        normal,
                        motion,
                    } => (
                        (s.x[i] - *point - motion.offset(t)).dot(*normal) - a,
                        *normal,
                        motion.velocity(t),
                    ),
                    Face::Ball { centre, radius } => {
                        let d = s.x[i] - *centre;
                        let dist = d.length();
                        (dist - radius - a, d * (1.0 / dist), V::ZERO)
                    }
                    Face::Drum {
                        centre,
                        axis,
                        radius,
                        omega,
                    } => {
                        // The contact point is where the radial line through the centre
                        // meets the cylinder; the material there moves at Ω â × (p − c).
                        let d = V::off_axis(*axis, s.x[i] - *centre);
                        let dist = d.length();
                        let out = d * (1.0 / dist);
                        let p = s.x[i] + out * (radius - dist);
                        let surface = V::spin_cross(*axis * *omega, p - *centre);
                        (radius - dist - a, -out, surface)
                    }
                };
                let wall_spin = match face {
                    Face::Drum { axis, omega, .. } => *axis * *omega,
                    _ => V::Angular::default(),
                };
                if gap > 0.0 {
                    continue;
                }
                let dv = s.v[i] - wall_velocity;
                let kin = Kinematics {
                    normal,
                    overlap: -gap,
                    rate: -dv.dot(normal),
                    tangential_velocity: dv
                        - normal * dv.dot(normal)
                        - V::spin_cross(s.w[i] * a, normal),
                    relative_spin: s.w[i] - wall_spin,
                    pair: PairProperties {
                        effective_mass: 1.0 / s.inv_mass[i],
                        effective_radius: a,
                    },
                };
                let mut h = self.walls.remove(&(i, k)).unwrap_or_default();
                let r = self.wall_law.force(&kin, &mut h, dt);
                walls.insert((i, k), h);
                let f = normal * r.normal + r.tangential;
                e.force[i] += f;
                e.torque[i] += V::moment(normal * (-a), r.tangential) + r.rolling_torque;
                e.force_scale[i] += f.length();
                e.torque_scale[i] += a * r.tangential.length() + r.rolling_torque.length();
                e.wall_contacts += 1;
            }
        }
        self.walls = walls;
        e
    }
}

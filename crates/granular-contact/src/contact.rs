//! Candidate contacts of a step: sphere–sphere pairs found with a cell grid, sphere–wall
//! contacts through the scene's walls.

use granular_core::{Angular, Spin, Vector};
use granular_scene::wall::{ParryVector, SceneWall, Wall, WallKind};
use granular_scene::{Particles, Scene};

use crate::error::ContactError;
use crate::graph::{ContactState, CoulombCone, Local};
use crate::grid::pair_grid;
use crate::local::Delassus;

/// What particle i touches.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Partner {
    /// Another particle, of higher index.
    Particle(usize),
    /// A wall of the scene; `face` numbers the faces of a box (0 otherwise).
    Wall {
        /// The wall's index in the scene.
        wall: usize,
        /// The face of an [`AxisBox`](granular_scene::wall::AxisBox), ordered −x, +x, −y, …
        face: usize,
    },
}

/// One candidate contact of the current step, with its impulse once solved.
///
/// The normal points from the partner to particle i (for a wall: from the wall into the
/// particle); the impulse acts on i, its opposite on the partner.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct Contact<V: Vector> {
    pub(crate) key: u64,
    pub(crate) i: usize,
    pub(crate) partner: Partner,
    pub(crate) normal: V,
    pub(crate) arm_i: f64,
    pub(crate) arm_j: f64,
    pub(crate) w: Delassus,
    pub(crate) gap: f64,
    pub(crate) bias: f64,
    pub(crate) active: bool,
    pub(crate) wall_velocity: V,
    pub(crate) free: Local<V>,
    pub(crate) impulse: Local<V>,
    pub(crate) state: ContactState,
    pub(crate) cone: CoulombCone,
    /// The tensile impulse the contact may carry in this step (cohesive force × h; 0 for
    /// none): the impulse shifted by it, r + hold n, lies in the cone.
    pub(crate) hold: f64,
    /// The rolling-resistance bound per unit normal impulse, μ_r a* (0 without rolling
    /// resistance), and the moment impulse against rolling.
    pub(crate) rolling_arm: f64,
    pub(crate) moment: V::Angular,
}

impl<V: Vector> Contact<V> {
    /// Particle i.
    #[must_use]
    pub fn particle(&self) -> usize {
        self.i
    }

    /// What it touches.
    #[must_use]
    pub fn partner(&self) -> Partner {
        self.partner
    }

    /// Unit normal, from the partner to particle i.
    #[must_use]
    pub fn normal(&self) -> V {
        self.normal
    }

    /// Surface gap: at the start of the step while it is being solved, at its end afterwards
    /// (negative when the bodies overlap).
    #[must_use]
    pub fn gap(&self) -> f64 {
        self.gap
    }

    /// Whether the predicted gap closed, so that the Newton impact law applied.
    #[must_use]
    pub fn is_active(&self) -> bool {
        self.active
    }

    /// The impulse on particle i in the contact frame (normal component, tangential part).
    #[must_use]
    pub fn impulse(&self) -> Local<V> {
        self.impulse
    }

    /// The impulse on particle i as a vector.
    #[must_use]
    pub fn impulse_vector(&self) -> V {
        self.impulse.join(self.normal)
    }

    /// Open, sticking or sliding.
    #[must_use]
    pub fn state(&self) -> ContactState {
        self.state
    }

    /// The moment impulse on particle i against rolling (zero without rolling resistance;
    /// the opposite one acts on the partner).
    #[must_use]
    pub fn rolling_moment(&self) -> V::Angular {
        self.moment
    }

    /// The Coulomb cone of the contact's material pair.
    #[must_use]
    pub fn cone(&self) -> CoulombCone {
        self.cone
    }
}

const WALL_BIT: u64 = 1 << 31;

/// Sort key: particle i in the high half, the partner in the low half.
fn key(i: usize, partner: Partner) -> u64 {
    let low = match partner {
        Partner::Particle(j) => j as u64,
        Partner::Wall { wall, face } => WALL_BIT | ((wall as u64) << 8) | face as u64,
    };
    ((i as u64) << 32) | low
}

/// Largest particle count the contact keys can hold.
pub(crate) const MAX_PARTICLES: usize = 1 << 31;

fn new_contact<V: Vector>(
    i: usize,
    partner: Partner,
    normal: V,
    gap: f64,
    arms: (f64, f64),
    w: Delassus,
) -> Contact<V> {
    Contact {
        key: key(i, partner),
        i,
        partner,
        normal,
        arm_i: arms.0,
        arm_j: arms.1,
        w,
        gap,
        bias: 0.0,
        active: false,
        wall_velocity: V::ZERO,
        free: Local::ZERO,
        impulse: Local::ZERO,
        state: ContactState::Open,
        cone: CoulombCone::FRICTIONLESS,
        hold: 0.0,
        rolling_arm: 0.0,
        moment: V::Angular::ZERO,
    }
}

/// Gap of particle `i` to face `face` of wall `wall` at time `t`.
#[inline]
fn wall_gap<V: ParryVector>(
    wall: &SceneWall<V>,
    face: usize,
    centre: V,
    radius: f64,
    t: f64,
) -> f64 {
    match &wall.kind {
        WallKind::Plane(p) => p.gap(centre, radius, t),
        WallKind::Box(b) => b.faces()[face].gap(centre, radius, t),
        WallKind::Shape(_) | WallKind::Drum(_) => wall.contact(centre, radius, t).gap,
    }
}

/// Appends every pair and wall contact with surface gap below `alert` at time `t`, sorted by
/// key, skipping contacts that no impulse can change (both sides immovable).
pub(crate) fn detect<V: ParryVector, S: Spin>(
    scene: &Scene<V, S>,
    alert: f64,
    t: f64,
    out: &mut Vec<Contact<V>>,
) -> Result<(), ContactError> {
    out.clear();
    let p = scene.particles();
    detect_pairs(scene, alert, out)?;
    for (w, wall) in scene.walls().iter().enumerate() {
        for i in 0..p.len() {
            let inv_mass = p.inv_masses()[i];
            if inv_mass == 0.0 {
                continue;
            }
            let (centre, radius) = (p.positions()[i], p.radii()[i]);
            let block = Delassus::between(inv_mass, radius, p.inv_inertia(i), 0.0, 0.0, 0.0);
            let mut push = |face: usize, gap: f64, normal: V| {
                if gap < alert {
                    out.push(new_contact(
                        i,
                        Partner::Wall { wall: w, face },
                        normal,
                        gap,
                        (radius, 0.0),
                        block,
                    ));
                }
            };
            match &wall.kind {
                WallKind::Plane(plane) => push(0, plane.gap(centre, radius, t), plane.normal()),
                // Each face separately: a particle in a corner touches two (three) of them.
                WallKind::Box(b) => {
                    for (face, plane) in b.faces().iter().enumerate() {
                        push(face, plane.gap(centre, radius, t), plane.normal());
                    }
                }
                WallKind::Shape(_) | WallKind::Drum(_) => {
                    let c = wall.contact(centre, radius, t);
                    push(0, c.gap, c.normal);
                }
            }
        }
    }
    out.sort_unstable_by_key(|c| c.key);
    Ok(())
}

fn detect_pairs<V: ParryVector, S: Spin>(
    scene: &Scene<V, S>,
    alert: f64,
    out: &mut Vec<Contact<V>>,
) -> Result<(), ContactError> {
    let p: &Particles<V, S> = scene.particles();
    let n = p.len();
    if n < 2 {
        return Ok(());
    }
    let pos = p.positions();
    let radii = p.radii();
    let a_max = radii.iter().copied().fold(0.0, f64::max);
    let reach = 2.0 * a_max + alert;
    let grid = pair_grid(pos, reach, scene.boundaries())?;
    let inv_mass = p.inv_masses();
    grid.for_each_pair_within(reach, pos, |i, j, d, d2| {
        let distance = d2.sqrt();
        let gap = distance - radii[i] - radii[j];
        if gap < alert && inv_mass[i] + inv_mass[j] > 0.0 {
            // Coincident centres have no normal; any unit vector keeps the state finite.
            let normal = if distance > 0.0 {
                d / distance
            } else {
                V::unit(V::DIM - 1)
            };
            let block = Delassus::between(
                inv_mass[i],
                radii[i],
                p.inv_inertia(i),
                inv_mass[j],
                radii[j],
                p.inv_inertia(j),
            );
            out.push(new_contact(
                i,
                Partner::Particle(j),
                normal,
                gap,
                (radii[i], radii[j]),
                block,
            ));
        }
    });
    Ok(())
}

/// Recomputes every contact's gap at time `t` for the particles at `positions` (after they
/// moved); returns the largest overlap, 0 if none.
pub(crate) fn end_gaps<V: ParryVector, S: Spin>(
    contacts: &mut [Contact<V>],
    scene: &Scene<V, S>,
    positions: &[V],
    t: f64,
) -> f64 {
    let radii = scene.particles().radii();
    let boundaries = scene.boundaries();
    let mut penetration: f64 = 0.0;
    for c in contacts {
        c.gap = match c.partner {
            Partner::Particle(j) => {
                boundaries
                    .separation(positions[c.i], positions[j], t)
                    .length()
                    - radii[c.i]
                    - radii[j]
            }
            Partner::Wall { wall, face } => {
                wall_gap(&scene.walls()[wall], face, positions[c.i], radii[c.i], t)
            }
        };
        penetration = penetration.max(-c.gap);
    }
    penetration
}
